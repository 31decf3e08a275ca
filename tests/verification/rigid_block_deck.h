#pragma once
// The rigid steel block of the rigid body tests (test_rigid_body.cpp, test_rigid_rotation.cpp,
// test_rigid_vector_motion.cpp): 0.3 x 0.2 x 0.1 m, 3 x 2 x 1 hexahedra, *MAT_RIGID part 1,
// centred at the origin, so that its principal axes are the global axes; and the closed forms
// those tests share (lumped-mass inertia, the ramp curve and its integral).
#include <Eigen/Dense>
#include <string>

#include "deck_builder.h"
#include "io/keyword_reader.h"

namespace weft::testing::rigid_block {

constexpr double kLx = 0.3, kLy = 0.2, kLz = 0.1;  // block edges [m]
constexpr int kNx = 3, kNy = 2, kNz = 1;
constexpr double kRho = 7800.0;

// The deck up to the block (no *END); mat_card2 / mat_card3: *MAT_RIGID's second and third
// cards (CMO CON1 CON2, then A1..V3 of a local system), left out when empty.
inline DeckBuilder block(double endtim, double dt, const std::string& mat_card2 = "",
                         const std::string& mat_card3 = "") {
  DeckBuilder d;
  d.line("*KEYWORD");
  // %g: a 17-digit ENDTIM (0.2 prints as 0.20000000000000001) runs into the 10-wide ENDCYC
  // field of this fixed-format line and ended such runs after 1-3 cycles.
  d.fmt("*CONTROL_TERMINATION\n%g", endtim);
  d.fmt("*CONTROL_TIMESTEP\n%.17g,0.9", dt);
  d.line("*PART").line("block").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_RIGID").fmt("1,%g,2e11,0.3", kRho);
  if (!mat_card2.empty()) d.line(mat_card2);
  if (!mat_card3.empty()) d.line(mat_card3);
  d.brick(kNx, kNy, kNz, kLx, kLy, kLz, 1, 1, 1, -kLx / 2, -kLy / 2, -kLz / 2);
  return d;
}

// Reads the deck with *END appended, through the real reader and the built plugins.
inline weft::Model read(const DeckBuilder& d, const std::string& name = "rigid.k") {
  return weft::read_deck_text(d.text() + "*END\n", name, *plugins());
}

// Lumped-mass inertia of the block about its centre: point masses (element mass / 8) at the
// nodes, computed here independently of the core; *mass (if given) gets their sum.
inline Eigen::Matrix3d lumped_inertia(double* mass = nullptr) {
  const double me = kRho * (kLx / kNx) * (kLy / kNy) * (kLz / kNz);
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  double m = 0.0;
  for (int k = 0; k < kNz; ++k)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i)
        for (int c = 0; c < 8; ++c) {
          const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
          const Eigen::Vector3d r(-kLx / 2 + kLx * (i + di) / kNx, -kLy / 2 + kLy * (j + dj) / kNy,
                                  -kLz / 2 + kLz * (k + dk) / kNz);
          J += me / 8 * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
          m += me / 8;
        }
  if (mass) *mass = m;
  return J;
}

// The load curve 0 -> w1 over [0, t1], then constant, and its integral from 0.
inline double ramp(double t, double t1, double w1) { return t < t1 ? w1 * t / t1 : w1; }
inline double ramp_integral(double t, double t1, double w1) {
  return t < t1 ? 0.5 * w1 * t * t / t1 : 0.5 * w1 * t1 + w1 * (t - t1);
}

}  // namespace weft::testing::rigid_block
