// The coarse 2 x 2 woven strip (quarter symmetry, 4 elements per pitch, 2 strips per yarn) at the
// recipe default SSTHK 0: the layer of tests/weave/test_weave_rest.cpp (it must start at rest
// under its own contact) and, with a yarn failure law, of tests/fabric/test_fabric_tension.cpp.
#pragma once

#include <string>

namespace weft::testing {

inline const char* const kStrip2x2Recipe = R"(
[layer]
name = "strip_2x2"
[weave]
symmetry = "quarter"
yarns = 2
elements_per_pitch = 4
strips = 2
[contact]
sfs = 0.1
friction = 0.2
[membrane]
extent = 0.004
[relax]
tolerance = 3e-4
)";

// The same strip with a yarn that fails at `failure_strain` (yarn_elastic_brittle).
inline std::string strip_2x2_recipe_failing_at(double failure_strain) {
  return std::string(kStrip2x2Recipe) + "[yarn]\nfailure_law = \"yarn_elastic_brittle\"\nfailure_strain = " +
         std::to_string(failure_strain) + "\n";
}

}  // namespace weft::testing
