#pragma once
// Membrane calibration (study section 2.3): the woven patch + membrane model against a larger
// woven reference of the same overall size, under the same bullet impact. The comparison is
// the study's four CWPE entries (propagation along x or y = x, displacement x or z) and the
// failure-initiation time; a bounded Nelder-Mead search over the three membrane ratios
// minimises  sum of the four CWPE + weight x |t_fail - t_fail_ref| / t_fail_ref.
#include <functional>
#include <string>
#include <vector>

#include "impact.h"

namespace weft::fabric {

struct Cwpe4 {
  double x_x = NAN, x_z = NAN, xy_x = NAN, xy_z = NAN;  // err^x_x, err^x_z, err^xy_x, err^xy_z
  double sum() const { return x_x + x_z + xy_x + xy_z; }
};

struct CompareOptions {
  double level_x = 1e-6;  // x-displacement level of the longitudinal arrival [m]
  double level_z = 1e-4;  // z-displacement level of the transverse arrival [m]
  double weight = 1.0;    // on the relative failure-time difference in the objective
  SpeedOptions speed;     // how v(s) is estimated from the arrivals (the study's: successive)
};

struct Comparison {
  Cwpe4 cwpe;
  SpeedProfile p[4], ref[4];  // x_x, x_z, xy_x, xy_z
  double t_fail = -1, t_fail_ref = -1;
  double dt_rel = NAN;        // |t_fail - t_fail_ref| / t_fail_ref (1 when only one model fails)
  double objective = NAN;
};

Comparison compare(const ImpactRun& model, const ImpactRun& ref, const CompareOptions& o);

struct SearchOptions {
  MembraneRatios start;
  MembraneRatios lo{0.3, 0.05, 1e-4, 1e-4, 0.02}, hi{2.0, 1.0, 0.1, 0.05, 1.0};
  bool nonlinear = false;   // also search the de-crimping strain and low-stiffness ratio
  bool fix_linear = false;  // hold density, modulus and shear at the start values
  int max_evals = 24;
  double initial_step = 0.25;  // of log(ratio) for the starting simplex
};

struct Evaluation {
  MembraneRatios r;
  Comparison c;
  double wall_s = 0;
};

// Bounded Nelder-Mead in log(ratio) over the free ratios (SearchOptions): `eval` runs the patch model for a set of ratios. Returns
// every evaluation in order (the best is the one with the smallest objective).
std::vector<Evaluation> search_membrane(const SearchOptions& o,
                                        const std::function<Evaluation(const MembraneRatios&)>& eval);

}  // namespace weft::fabric
