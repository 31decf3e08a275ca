#pragma once
// The report's figures, as inline SVG text written here (no scripts, no fonts, no network), from
// a diagnosis' JSON report. Every mark carries a class (cell, bar, before, after) and a <title>
// with its numbers, so a reader hovering gets the value and a test can count the marks.
#include <nlohmann/json.hpp>
#include <string>

#include "campaign.h"

namespace weft::gap {

// Escapes text for HTML / SVG content and single- or double-quoted attributes.
std::string xml_escape(const std::string& s);

// Where: one cell per observable (row) x case (column), coloured by z = (S - D) / u_val at the
// calibrated baseline (blue: simulation low, red: high, white: within u_val; grey: no
// measurement). Columns carry their split.
std::string svg_gap_map(const Campaign& c, const nlohmann::json& report);

// Which: one bar per screened effect, its screening credit (chi^2 of the residual explained
// beyond re-tuning the baseline), on a log(1 + credit) axis with the significance threshold.
std::string svg_effect_ranking(const nlohmann::json& report);

// The "after" of the held-out figure: the attribution entry of the verdict's fix (single or
// pair), else of the best partial one; null when there is none. `label` says which.
const nlohmann::json* after_fix(const nlohmann::json& report, std::string& label);

// How far: per held-out measured value, z before (calibrated baseline) and after (the fix,
// recalibrated on the calibration split), against the band |z| <= 1 (the measurement within
// u_val) and the lines at |z| = 2.
std::string svg_heldout(const Campaign& c, const nlohmann::json& report);

}  // namespace weft::gap
