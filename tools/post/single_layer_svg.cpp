#include "single_layer_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace weft::post {

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// XML text: the labels may carry file names.
std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

// A tick step of 1, 2 or 5 x 10^k giving at most n + 1 intervals over `span` (an end time of
// 60.005 us still gets steps of 10, the overshoot is left to the axis end's tolerance).
double tick_step(double span, int n) {
  const double raw = span / (n + 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

// Linear interpolation of v at time at (clamped to the ends).
double at_time(const VelocityCurve& c, double at) {
  if (at <= c.t.front()) return c.v.front();
  for (size_t i = 1; i < c.t.size(); ++i)
    if (c.t[i] >= at) {
      const double w = (c.t[i] > c.t[i - 1]) ? (at - c.t[i - 1]) / (c.t[i] - c.t[i - 1]) : 1.0;
      return c.v[i - 1] + w * (c.v[i] - c.v[i - 1]);
    }
  return c.v.back();
}

}  // namespace

VelocityCurve read_projectile_csv(const std::string& path, const std::string& label) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty");
  int ct = -1, cv = -1, k = 0;
  {
    std::stringstream h(line);
    std::string f;
    while (std::getline(h, f, ',')) {
      if (f == "time") ct = k;
      if (f == "velocity") cv = k;
      ++k;
    }
  }
  if (ct < 0 || cv < 0) throw std::runtime_error(path + ":1: header has no 'time' and 'velocity' columns");
  VelocityCurve c;
  c.label = label;
  int ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    std::stringstream r(line);
    std::string f;
    double t = NAN, v = NAN;
    for (int i = 0; std::getline(r, f, ','); ++i) {
      if (i != ct && i != cv) continue;
      char* end = nullptr;
      const double x = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || *end != '\0' || !std::isfinite(x))
        throw std::runtime_error(path + ":" + std::to_string(ln) + ": bad number '" + f + "'");
      (i == ct ? t : v) = x;
    }
    if (!std::isfinite(t) || !std::isfinite(v))
      throw std::runtime_error(path + ":" + std::to_string(ln) + ": missing time or velocity");
    c.t.push_back(t);
    c.v.push_back(v);
  }
  return c;
}

std::string velocity_svg(const std::vector<VelocityCurve>& curves, const std::string& title) {
  if (curves.empty()) throw std::invalid_argument("velocity_svg: no curve");
  double tmax = 0.0, vmin = INFINITY, vmax = -INFINITY;
  for (const auto& c : curves) {
    if (c.t.size() != c.v.size() || c.t.size() < 2)
      throw std::invalid_argument("velocity_svg: curve '" + c.label + "' needs >= 2 points and as many t as v");
    tmax = std::max(tmax, *std::max_element(c.t.begin(), c.t.end()));
    vmin = std::min(vmin, *std::min_element(c.v.begin(), c.v.end()));
    vmax = std::max(vmax, *std::max_element(c.v.begin(), c.v.end()));
  }
  const double tus = tmax * 1e6;
  const double dt = tick_step(tus > 0 ? tus : 1.0, 6);
  const double t_hi = std::max(std::ceil(tus / dt - 1e-3) * dt, dt);  // 0.1 % of a step may overshoot
  const double span = std::max(vmax - vmin, 1.0);
  const double dv = tick_step(span, 5);
  const double v_lo = std::floor(vmin / dv) * dv, v_hi = std::max(std::ceil(vmax / dv) * dv, v_lo + dv);
  const double W = 680, H = 440, x0 = 70, y0 = 380, pw = 580, ph = 330;
  auto X = [&](double t_s) { return x0 + pw * (t_s * 1e6) / t_hi; };
  auto Y = [&](double v) { return y0 - ph * (v - v_lo) / (v_hi - v_lo); };
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(W) + "\" height=\"" + num(H) +
                  "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + num(W / 2) + "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" + esc(title) + "</text>\n";
  s += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(x0 + pw) + "\" y2=\"" + num(y0) +
       "\" stroke=\"black\"/>\n";
  s += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(x0) + "\" y2=\"" + num(y0 - ph) +
       "\" stroke=\"black\"/>\n";
  for (double v = 0; v <= t_hi + 1e-9 * dt; v += dt) {
    const double px = x0 + pw * v / t_hi;
    s += "<line x1=\"" + num(px) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(px) + "\" y2=\"" + num(y0 + 5) +
         "\" stroke=\"black\"/><text x=\"" + num(px) + "\" y=\"" + num(y0 + 18) + "\" text-anchor=\"middle\">" +
         num(v) + "</text>\n";
  }
  for (double v = v_lo; v <= v_hi + 1e-9 * dv; v += dv)
    s += "<line x1=\"" + num(x0 - 5) + "\" y1=\"" + num(Y(v)) + "\" x2=\"" + num(x0 + pw) + "\" y2=\"" + num(Y(v)) +
         "\" stroke=\"#dddddd\"/><text x=\"" + num(x0 - 8) + "\" y=\"" + num(Y(v) + 4) +
         "\" text-anchor=\"end\">" + num(v) + "</text>\n";
  s += "<text x=\"" + num(x0 + pw / 2) + "\" y=\"" + num(y0 + 38) + "\" text-anchor=\"middle\">time [us]</text>\n";
  s += "<text x=\"18\" y=\"" + num(y0 - ph / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " +
       num(y0 - ph / 2) + ")\">bullet velocity -p_z/m [m/s]</text>\n";
  for (size_t k = 0; k < curves.size(); ++k) {
    const auto& c = curves[k];
    const std::string col = colours[k % 6];
    std::string pts;
    for (size_t i = 0; i < c.t.size(); ++i) pts += num(X(c.t[i])) + "," + num(Y(c.v[i])) + " ";
    s += "<polyline class=\"velocity\" fill=\"none\" stroke=\"" + col + "\" stroke-width=\"1.5\" points=\"" + pts +
         "\"/>\n";
    if (c.ti >= 0)
      s += "<circle class=\"ti\" cx=\"" + num(X(c.ti)) + "\" cy=\"" + num(Y(at_time(c, c.ti))) +
           "\" r=\"4\" fill=\"none\" stroke=\"" + col + "\"/>\n";
    if (c.tp >= 0)
      s += "<rect class=\"tp\" x=\"" + num(X(c.tp) - 4) + "\" y=\"" + num(Y(at_time(c, c.tp)) - 4) +
           "\" width=\"8\" height=\"8\" fill=\"none\" stroke=\"" + col + "\"/>\n";
    // Legend at the lower left: the curves fall with time, so that corner is the emptiest.
    s += "<text x=\"" + num(x0 + 15) + "\" y=\"" + num(y0 - 12 - 16.0 * (curves.size() - 1 - k)) + "\" fill=\"" +
         col + "\">" + esc(c.label) + "</text>\n";
  }
  s += "<text x=\"" + num(x0 + pw - 5) + "\" y=\"" + num(y0 - ph + 15) +
       "\" text-anchor=\"end\" fill=\"#555555\">circle: ti (first yarn break), square: tp (last)</text>\n";
  s += "</svg>\n";
  return s;
}

}  // namespace weft::post
