#pragma once
// The study's single-layer comparison run (section 2.3): the 6 mm lead bullet (weft-meshgen's
// "BALLE 22" stand-in, MAT_003 with Cowper-Symonds, PHYSICS.md section 1) strikes a woven layer
// (patch + orthotropic membrane far field, as weft::weave::weave makes it) at the centre of the
// quarter model; node histories along the x axis and the diagonal y = x are written to
// nodout.csv and the first yarn failure is timed.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "time/solver.h"
#include "waves.h"
#include "weft/registry.h"

namespace weft::fabric {

// A woven layer as the weaver writes it (or as the library exports it): the include, the
// weave's report (areal_density, membrane.thickness) and the recipe (the yarn's modulus).
struct LayerInput {
  std::string name;
  std::string include_k;
  nlohmann::json report;
  std::string recipe_toml;
};

// The study's three membrane ratios (section 2.3).
struct MembraneRatios {
  double density = 0.8;    // areal density of the membrane / areal density of the woven patch
  double modulus = 0.3;    // E of the membrane / E of the yarn
  double shear = 0.0042;   // G / E of the membrane
  // weft's de-crimping membrane (orthotropic_elastic card 5, EPCA = EPCB, RLOA = RLOB): the
  // fibre strain up to which the membrane has low * E, E beyond; crimp 0 = linear membrane.
  double crimp = 0.0;
  double low = 1.0;
};

struct MembraneConstants {
  double rho = 0, E = 0, G = 0, thickness = 0;
  double eps_c = 0, r_low = 0;  // de-crimping strain and low-stiffness ratio (0: linear)
};
MembraneConstants membrane_constants(const LayerInput& layer, const MembraneRatios& r);
// The include with the membrane material's cards 1-2 rewritten (RO, EA = EB, GAB; the rest as
// it was); with eps_c > 0 also card 5 (EPCA = EPCB, RLOA = RLOB; blank cards 3-4 added when
// the include has none, which is only valid for AOPT 0). Throws when the membrane's *MAT_ORTHOTROPIC_ELASTIC card is not found.
std::string with_membrane(const std::string& include_k, int64_t membrane_mid, const MembraneConstants& m);

struct ImpactOptions {
  double velocity = 300.0;   // bullet speed [m/s], towards -z
  double end_time = 40e-6;   // [s]
  double friction = 0.1;     // bullet-yarn FSk (study section 4.3)
  double gap = 20e-6;        // bullet tip above the layer's top surface [m]
  int bullet_radial = 3, bullet_circ = 8;  // weft-meshgen bullet cells (a coarse bullet)
  double line_to = 25e-3;    // measurement lines from 0 to here [m] (path length)
  double spacing = 1e-3;     // station spacing along x [m] (along y = x: times sqrt 2)
  double nodout_dt = 2e-8;   // history interval [s]
  double d3plot_dt = 5e-6;
  int threads = 0;
};

struct ImpactRun {
  std::string out_dir, deck_path;
  RunResult result;
  double wall_s = 0.0;
  double t_fail = -1.0;         // first yarn element eroded (-1: none by end_time)
  int64_t first_failed = 0;     // its element id
  std::map<int64_t, NodeHistory> hist;
  std::vector<int64_t> line_x, line_xy;  // station nodes, ordered along the line
  int64_t elements = 0;
};

// Writes DIR/layer.k (the include, membrane as given) and DIR/impact.k, runs it (weft's solver,
// in-process, results in DIR) and reads the histories back from DIR/nodout.csv.
ImpactRun run_impact(const LayerInput& layer, const MembraneRatios* ratios, const ImpactOptions& o,
                     std::shared_ptr<const Registry> registry, const std::string& out_dir);

// The speed profile of one line and component (0 x, 2 z) from a run's histories.
SpeedProfile run_profile(const ImpactRun& r, LineSpec::Dir dir, int comp, double level, const SpeedOptions& o = {});

}  // namespace weft::fabric
