#pragma once
// The eroding perforation of test_contact_cases as a deck of its own (a 3 mm steel cube at
// 600 m/s on a 1 mm plate of 16 x 16 x 2 elements, MAT_003 FS 0.3, edges held, contact 3
// *CONTACT_ERODING_SURFACE_TO_SURFACE), cut to `endcyc` cycles: the restart and energy-warning
// tests' eroding case. dtmin > 0: *CONTROL_TIMESTEP ERODE = 1 and that DTMIN (step erosion as
// well). extra: cards put before *END (*WEFT_ENERGY_CHECK). glstat every 1e-7 s.
#include <string>
#include <vector>

#include "deck_builder.h"

namespace weft::testing {

inline std::string eroding_plate(int endcyc, double dtmin, const std::string& extra = "") {
  constexpr int nx = 16, ny = 16, nz = 2;
  DeckBuilder d;
  d.line("*KEYWORD");
  d.fmt("*CONTROL_TERMINATION\n1.0,%d,%.9g", endcyc, dtmin);
  // A history row about every other cycle (the step is about 5.5e-8 s): the energy check
  // judges at these (without it the span of ENDTIM 1 s gives one row at the end).
  d.line("*DATABASE_GLSTAT").line("1e-7");
  if (dtmin > 0.0) d.line("*CONTROL_TIMESTEP").line("0.0,0.9,0,0.0,0.0,0,1");
  d.line("*PART").line("projectile").line("1,1,1,0,1");
  d.line("*PART").line("plate").line("2,1,2,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  d.line("*MAT_ELASTIC").line("1,7850,200e9,0.3");
  d.line("*MAT_PLASTIC_KINEMATIC").line("2,7850,200e9,0.3,300e6,1e9,1.0").line("0,0,0.3");
  d.brick(4, 4, 4, 3e-3, 3e-3, 3e-3, 1, 1, 1, -1.5e-3, -1.5e-3, 1e-3 + 0.05e-3);
  d.brick(nx, ny, nz, 8e-3, 8e-3, 1e-3, 2, 1001, 1001, -4e-3, -4e-3, 0.0);
  std::vector<int> edge;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        if (i == 0 || j == 0 || i == nx || j == ny) edge.push_back(1001 + (k * (ny + 1) + j) * (nx + 1) + i);
  d.node_set(1, edge);
  d.line("*BOUNDARY_SPC_SET").line("1,0,1,1,1,0,0,0");
  d.line("*INITIAL_VELOCITY_GENERATION").line("1,2,0,0,0,-600").line("0,0,0,0,0,0");
  d.line("*CONTACT_ERODING_SURFACE_TO_SURFACE_ID").line("3").line("1,2,3,3").line("0.0,0.0")
      .line("5,5").line("0,1,1");
  if (!extra.empty()) d.line(extra);
  d.line("*END");
  return d.text();
}

}  // namespace weft::testing
