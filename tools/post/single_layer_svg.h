#pragma once
// The bullet velocity history of single-layer runs as an SVG line chart (the study's Figs. 14-16
// report the bullet's velocity against time): one curve per run, read from the run's
// projectile.csv (written by summarize_single_layer), with the run's ti and tp marked.
#include <string>
#include <vector>

namespace weft::post {

struct VelocityCurve {
  std::string label;              // legend text
  std::vector<double> t, v;       // [s], [m/s]
  double ti = -1.0, tp = -1.0;    // first / last yarn break [s]; < 0: none (no mark)
};

// Reads time and velocity from a projectile.csv (header "time,velocity,..."). Throws
// std::runtime_error naming the file and the line for a missing column or a bad number.
VelocityCurve read_projectile_csv(const std::string& path, const std::string& label);

// The chart: time in us on x (0 to the largest end time), velocity in m/s on y (from a round
// value under the smallest velocity to one over the largest), ti as a circle and tp as a square
// on each curve. Throws std::invalid_argument for no curve, a curve with fewer than 2 points
// or t and v of different lengths.
std::string velocity_svg(const std::vector<VelocityCurve>& curves, const std::string& title);

}  // namespace weft::post
