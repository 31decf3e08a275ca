#pragma once
// Named extractors: one observable from one weft run's output folder (glstat.csv, nodout.csv,
// matsum.csv, erosion.csv, d3plot.h5), each with a numerical uncertainty of the extraction
// itself (sampling, spread over the mesh's symmetry, late-time oscillation). Values are SI.
#include <string>
#include <vector>

#include "campaign.h"

namespace weft::gap {

struct Value {
  double value = 0, u = 0;
  std::string error;  // non-empty: no value (missing file, column, node...)
  bool ok() const { return error.empty(); }
};

// Extractor names and what they read:
//   taylor_final_length        max z - min z over all nodes, last state (rod along z)
//   taylor_foot_diameter       2 x mean final radius of the impact-face rim nodes
//   taylor_width_at_height     2 x mean radius of the outer surface at height (m) or
//                              height_fraction (of the initial length) above the impact face
//   glstat_final / glstat_max / glstat_min               column
//   nodout_final / nodout_max / nodout_min               node, column
//   time_when                  file (glstat|nodout), column, value, [node]: first crossing time
//   lead_crater / lead_remains dimension (Table 1 name) and options: extract_crater.h
//   fabric_broken_yarns, fabric_first_break_time, fabric_perforation_time, perforated,
//   projectile_residual_velocity, fabric_deflection_at (time): a bullet into a woven layer,
//                              options layer, bullet_part: extract_fabric.h
const std::vector<std::string>& extractor_names();
// Checks an observable's extractor and options (errors name the observable).
void check_observable(const ObservableDef& o, std::vector<std::string>& errors);
Value extract(const ObservableDef& o, const std::string& out_dir);
// Canonical text of an observable's definition (cache key of extracted values).
std::string extractor_key(const ObservableDef& o);

}  // namespace weft::gap
