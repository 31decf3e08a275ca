// The smoothness check of the relaxed yarn centre lines (db/weave/centre_line.h): a clean cosine
// at the crimp of the example layers passes, a node-to-node zig-zag of the amplitude crimp23
// measured fails, on hand-made centre lines (no weave).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "centre_line.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPitch = 1.0e-3;

// A quarter patch's yarn of 10 yarns at 8 elements per pitch: s = 0 (symmetry plane) to the held
// end at 9.5 pitches, z = H cos(pi s / p) (zero at the held end) plus a zig-zag +e, -e, ...
std::vector<double> yarn(double H, double e, int epp = 8, int yarns = 10) {
  const double ds = kPitch / epp, L = (yarns - 0.5) * kPitch;
  const int n = static_cast<int>(std::lround(L / ds)) + 1;
  std::vector<double> z(n);
  for (int a = 0; a < n; ++a) z[a] = H * std::cos(kPi * a * ds / kPitch) + (a % 2 ? -e : e) * (a + 1 < n);
  return z;
}

// Cosine amplitude of a crimp c (centre-line length / projected - 1 of H cos(pi s / p) is
// (pi H / 2 p)^2 to first order).
double amplitude_of_crimp(double c) { return std::sqrt(c) * 2.0 * kPitch / kPi; }

}  // namespace

// The example layers' crimps: 0.15 % (layer_q10_1m.toml), 0.67 % (u 0.4 at damping 7.8e6),
// 1.05 % (the crimp candidate), and a 2.6 % one; 8 and 4 elements per pitch. A cosine sits at
// 1 / kCentreLineFactor of the allowed, whatever its amplitude.
TEST(WeaveCentreLine, clean_cosine_passes_at_the_examples_crimp) {
  for (double crimp : {0.0015, 0.0067, 0.0105, 0.026})
    for (int epp : {8, 4}) {
      const double H = amplitude_of_crimp(crimp);
      const auto m = weft::weave::measure_centre_line(yarn(H, 0.0, epp), kPitch / epp, kPitch, true);
      EXPECT_NEAR(m.amplitude, H, 1e-12) << crimp;
      EXPECT_NEAR(m.ratio, 1.0 / weft::weave::kCentreLineFactor, 1e-6) << "crimp " << crimp << " epp " << epp;
      EXPECT_LT(m.ratio, 1.0);
    }
  // A half-wave per pitch anywhere along (no symmetry plane), shifted: the same.
  std::vector<double> z;
  for (int a = 0; a < 153; ++a) z.push_back(5e-6 + 50e-6 * std::sin(kPi * (a * 0.125 + 0.3)));
  EXPECT_NEAR(weft::weave::measure_centre_line(z, 0.125e-3, kPitch, false).ratio, 1.0 / weft::weave::kCentreLineFactor, 0.01);
}

// crimp23 ("Zig-zag at the automatic damping", u 0.4): yarn Wp1 at x = 0.75 / 0.875 / 1.0 mm had
// z = 31.5 / 20.6 / 37.8 um where the cosine of amplitude 52 um has 36.8 / 48.0 / 52.0: the
// alternating part of the deviation (-5.2, -27.4, -14.2 um) is about 8.6 um. Superposed on
// that cosine it fails; those three heights alone give 28.1 um against an allowed 23.7.
TEST(WeaveCentreLine, node_to_node_zigzag_of_the_measured_amplitude_fails) {
  const double H = 52e-6;
  const auto m = weft::weave::measure_centre_line(yarn(H, 8.6e-6), 0.125e-3, kPitch, true);
  EXPECT_GT(m.ratio, 1.5);
  // The second difference at 0.875 mm of crimp23's heights against the cosine's allowance.
  const double allowed = weft::weave::kCentreLineFactor * 2.0 * (1.0 - std::cos(kPi / 8)) * H;
  EXPECT_GT(std::fabs(31.5e-6 - 2 * 20.6e-6 + 37.8e-6), allowed);
  // The threshold in terms of a zig-zag: e > (factor - 1) c H / 4 fails (c = 2 (1 - cos(pi/8))),
  // a third of that passes.
  const double c = 2.0 * (1.0 - std::cos(kPi / 8));
  const double e_limit = (weft::weave::kCentreLineFactor - 1.0) * c * H / 4.0;
  EXPECT_GT(weft::weave::measure_centre_line(yarn(H, 1.2 * e_limit), 0.125e-3, kPitch, true).ratio, 1.0);
  EXPECT_LT(weft::weave::measure_centre_line(yarn(H, e_limit / 3), 0.125e-3, kPitch, true).ratio, 1.0);
}

// The node on the symmetry plane is judged with its mirror neighbour: a kink there alone fails.
TEST(WeaveCentreLine, node_on_the_symmetry_plane_is_judged) {
  auto z = yarn(52e-6, 0.0);
  z[0] += 10e-6;
  const auto m = weft::weave::measure_centre_line(z, 0.125e-3, kPitch, true);
  EXPECT_EQ(m.node, 0);
  EXPECT_GT(m.ratio, 1.0);
  // Without the mirror the end node has no second difference; its neighbour's grows less.
  EXPECT_NE(weft::weave::measure_centre_line(z, 0.125e-3, kPitch, false).node, 0);
  // Straight yarns (round-off heights) pass.
  std::vector<double> flat(20, 0.0);
  flat[7] = 1e-13;
  EXPECT_EQ(weft::weave::measure_centre_line(flat, 0.125e-3, kPitch, true).ratio, 0.0);
}
