#include "centre_line.h"

#include <algorithm>
#include <cmath>

namespace weft::weave {

CentreLineMeasure measure_centre_line(const std::vector<double>& z, double ds, double pitch,
                                      bool mirrored_first, double factor, double flat) {
  CentreLineMeasure m;
  const int n = static_cast<int>(z.size());
  if (n < 3 && !(mirrored_first && n >= 2)) return m;
  const auto [lo, hi] = std::minmax_element(z.begin(), z.end());
  m.amplitude = 0.5 * (*hi - *lo);
  constexpr double kPi = 3.14159265358979323846;
  m.allowed = factor * 2.0 * (1.0 - std::cos(kPi * ds / pitch)) * m.amplitude;
  for (int a = mirrored_first ? 0 : 1; a + 1 < n; ++a) {
    const double prev = a == 0 ? z[1] : z[a - 1];
    const double d2 = std::fabs(prev - 2.0 * z[a] + z[a + 1]);
    if (m.node < 0 || d2 > m.second_difference) {
      m.node = a;
      m.second_difference = d2;
    }
  }
  m.ratio = m.amplitude > flat && m.allowed > 0.0 ? m.second_difference / m.allowed : 0.0;
  return m;
}

}  // namespace weft::weave
