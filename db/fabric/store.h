#pragma once
// The calibrated membrane constants stored with the layer in the layer library (issue 11:
// "store the chosen constants with the layer"): the membrane material's RO, EA = EB, GAB in the
// stored model, the recipe's [membrane] ratios (so that `weft-layers rebuild` weaves them) and
// the report's "membrane" values and "membrane_calibration" (how they were found).
#include <nlohmann/json.hpp>
#include <string>

#include "impact.h"
#include "weft/db/layer_store.h"

namespace weft::fabric {

// Rewrites layer `name` in place (replacing the stored version). Linear ratios only: the
// recipe has no de-crimping keys, so ratios with crimp > 0 are refused. Throws WaveError when
// the layer has not exactly one membrane material or its recipe lacks a ratio line.
void store_membrane_constants(weft::db::LayerStore& store, const std::string& name, const MembraneRatios& r,
                              const nlohmann::json& how);

}  // namespace weft::fabric
