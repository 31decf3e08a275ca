#include "waves.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace weft::fabric {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> f;
  size_t a = 0;
  while (true) {
    const size_t b = line.find(',', a);
    f.push_back(line.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a));
    if (b == std::string_view::npos) break;
    a = b + 1;
  }
  return f;
}

bool to_double(std::string_view s, double& v) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t')) s.remove_suffix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Path coordinate and distance from the line of a point in the plane.
void project(LineSpec::Dir d, double x, double y, double& s, double& off) {
  if (d == LineSpec::Dir::x) {
    s = x;
    off = std::fabs(y);
  } else {
    s = (x + y) / std::sqrt(2.0);
    off = std::fabs(x - y) / std::sqrt(2.0);
  }
}

// Linear interpolation of (s, v) at q (q inside [s.front(), s.back()]).
double interp(const std::vector<double>& s, const std::vector<double>& v, double q) {
  const auto it = std::upper_bound(s.begin(), s.end(), q);
  if (it == s.begin()) return v.front();
  if (it == s.end()) return v.back();
  const size_t k = static_cast<size_t>(it - s.begin());
  const double f = (q - s[k - 1]) / (s[k] - s[k - 1]);
  return v[k - 1] + f * (v[k] - v[k - 1]);
}

// Exact integral of |f| for f linear from f0 to f1 over a length h.
double abs_linear(double f0, double f1, double h) {
  if (f0 * f1 >= 0.0) return 0.5 * h * (std::fabs(f0) + std::fabs(f1));
  // Changes sign: two triangles.
  return 0.5 * h * (f0 * f0 + f1 * f1) / (std::fabs(f0) + std::fabs(f1));
}

void check_profile(const std::vector<double>& s, const std::vector<double>& v, const char* what) {
  if (s.size() != v.size() || s.size() < 2)
    throw WaveError(std::string("cwpe: the ") + what + " profile needs at least 2 points of (s, v)");
  for (size_t k = 0; k < s.size(); ++k) {
    if (!std::isfinite(s[k]) || !std::isfinite(v[k]))
      throw WaveError(std::string("cwpe: the ") + what + " profile has a non-finite value at point " + std::to_string(k));
    if (k && !(s[k] > s[k - 1]))
      throw WaveError(std::string("cwpe: the ") + what + " profile's s does not increase at point " + std::to_string(k));
  }
}

}  // namespace

std::map<int64_t, NodeHistory> read_nodout_csv(const std::string& path, const std::set<int64_t>& only) {
  std::ifstream in(path);
  if (!in) throw WaveError(path + ": cannot open nodout history");
  std::string line;
  int ln = 0;
  // Column positions from the header, so that a file with more or reordered columns still reads.
  int c_t = -1, c_id = -1, c_u[3] = {-1, -1, -1};
  size_t need = 0;
  std::map<int64_t, NodeHistory> out;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line);
    if (c_t < 0) {
      for (size_t i = 0; i < f.size(); ++i) {
        std::string_view n = f[i];
        while (!n.empty() && (n.back() == '\r' || n.back() == ' ')) n.remove_suffix(1);
        if (n == "time") c_t = static_cast<int>(i);
        if (n == "node_id") c_id = static_cast<int>(i);
        if (n == "x_displacement") c_u[0] = static_cast<int>(i);
        if (n == "y_displacement") c_u[1] = static_cast<int>(i);
        if (n == "z_displacement") c_u[2] = static_cast<int>(i);
      }
      if (c_t < 0 || c_id < 0 || c_u[0] < 0 || c_u[1] < 0 || c_u[2] < 0)
        throw WaveError(path + ":" + std::to_string(ln) +
                        ": not a nodout header (needs time, node_id, x_displacement, y_displacement, z_displacement)");
      need = static_cast<size_t>(std::max({c_t, c_id, c_u[0], c_u[1], c_u[2]})) + 1;
      continue;
    }
    if (f.size() < need)
      throw WaveError(path + ":" + std::to_string(ln) + ": " + std::to_string(f.size()) + " columns, the header has " +
                      std::to_string(need) + " or more");
    double t, idv, u[3];
    if (!to_double(f[c_t], t) || !to_double(f[c_id], idv) || !to_double(f[c_u[0]], u[0]) ||
        !to_double(f[c_u[1]], u[1]) || !to_double(f[c_u[2]], u[2]))
      throw WaveError(path + ":" + std::to_string(ln) + ": a time, node id or displacement is not a number");
    const auto id = static_cast<int64_t>(std::llround(idv));
    if (!only.empty() && !only.count(id)) continue;
    NodeHistory& h = out[id];
    h.id = id;
    if (!h.t.empty() && t < h.t.back())
      throw WaveError(path + ":" + std::to_string(ln) + ": time goes back for node " + std::to_string(id));
    h.t.push_back(t);
    for (int k = 0; k < 3; ++k) h.u[k].push_back(u[k]);
  }
  if (c_t < 0) throw WaveError(path + ": empty (no nodout header)");
  for (int64_t id : only)
    if (!out.count(id)) throw WaveError(path + ": node " + std::to_string(id) + " has no history in the file");
  return out;
}

double arrival_time(const NodeHistory& h, int comp, double level) {
  const auto& u = h.u[comp];
  for (size_t k = 0; k < u.size(); ++k)
    if (std::fabs(u[k]) >= level) {
      if (k == 0) return h.t[0];
      const double a = std::fabs(u[k - 1]), b = std::fabs(u[k]);
      const double f = b > a ? (level - a) / (b - a) : 1.0;
      return h.t[k - 1] + f * (h.t[k] - h.t[k - 1]);
    }
  return -1.0;
}

LineSpec::Dir parse_dir(const std::string& s) {
  if (s == "x") return LineSpec::Dir::x;
  if (s == "xy") return LineSpec::Dir::xy;
  throw WaveError("line direction '" + s + "': expected x or xy");
}
const char* to_string(LineSpec::Dir d) { return d == LineSpec::Dir::x ? "x" : "xy"; }

std::vector<int64_t> line_nodes(const std::vector<Candidate>& nodes, const LineSpec& line) {
  if (!(line.spacing > 0) || !(line.to > line.from))
    throw WaveError("line " + std::string(to_string(line.dir)) + ": needs spacing > 0 and to > from");
  const int n = static_cast<int>(std::floor((line.to - line.from) / line.spacing + 1e-9)) + 1;
  std::vector<int64_t> ids;
  for (int k = 0; k < n; ++k) {
    const double sk = line.from + k * line.spacing;
    const double px = line.dir == LineSpec::Dir::x ? sk : sk / std::sqrt(2.0);
    const double py = line.dir == LineSpec::Dir::x ? 0.0 : sk / std::sqrt(2.0);
    int64_t best = -1;
    double bd = line.tolerance;
    for (const Candidate& c : nodes) {
      const double d = std::hypot(c.x0[0] - px, c.x0[1] - py);
      // Ties (a warp and a weft node at one crossing) go to the smaller id: deterministic.
      if (d < bd || (d == bd && best >= 0 && c.id < best)) {
        bd = d;
        best = c.id;
      }
    }
    if (best >= 0 && (ids.empty() || ids.back() != best)) ids.push_back(best);
  }
  if (ids.size() < 3)
    throw WaveError("line " + std::string(to_string(line.dir)) + " from " + std::to_string(line.from) + " to " +
                    std::to_string(line.to) + " m: only " + std::to_string(ids.size()) +
                    " stations have a node within " + std::to_string(line.tolerance) + " m");
  return ids;
}

double SpeedProfile::mean() const {
  if (s.size() < 2) return v.empty() ? kNaN : v[0];
  double a = 0.0;
  for (size_t k = 1; k < s.size(); ++k) a += 0.5 * (v[k] + v[k - 1]) * (s[k] - s[k - 1]);
  return a / (s.back() - s.front());
}

SpeedProfile speed_profile(const std::vector<const NodeHistory*>& nodes, LineSpec::Dir dir, int comp, double level,
                           const SpeedOptions& o) {
  if (comp < 0 || comp > 2) throw WaveError("speed_profile: component must be 0 (x), 1 (y) or 2 (z)");
  if (!(level > 0)) throw WaveError("speed_profile: the displacement level must be > 0");
  std::vector<double> s, t;
  std::vector<int64_t> ids;
  int unreached = 0;
  for (size_t k = 0; k < nodes.size(); ++k) {
    const double tk = arrival_time(*nodes[k], comp, level);
    if (tk < 0) {
      unreached = static_cast<int>(nodes.size() - k);
      break;
    }
    double sk, off;
    project(dir, nodes[k]->x0[0], nodes[k]->x0[1], sk, off);
    if (!s.empty() && !(sk > s.back()))
      throw WaveError("speed_profile: node " + std::to_string(nodes[k]->id) + " is not beyond node " +
                      std::to_string(ids.back()) + " along the line");
    s.push_back(sk);
    t.push_back(tk);
    ids.push_back(nodes[k]->id);
  }
  if (s.size() < 2)
    throw WaveError("speed_profile: the level " + std::to_string(level) + " m reached " + std::to_string(s.size()) +
                    " node(s) of the line; at least 2 are needed (lower the level or run longer)");
  return speed_from_arrivals(ids, s, t, o, unreached);
}

SpeedFit parse_speed_fit(const std::string& s) {
  if (s == "successive") return SpeedFit::successive;
  if (s == "least-squares") return SpeedFit::least_squares;
  if (s == "theil-sen") return SpeedFit::theil_sen;
  throw WaveError("speed estimator '" + s + "': expected successive, least-squares or theil-sen");
}
const char* to_string(SpeedFit f) {
  switch (f) {
    case SpeedFit::successive: return "successive";
    case SpeedFit::least_squares: return "least-squares";
    case SpeedFit::theil_sen: return "theil-sen";
  }
  return "?";
}

namespace {

// Slope dt/ds of stations a..b (inclusive) by the chosen fit.
double window_slope(const std::vector<double>& s, const std::vector<double>& t, size_t a, size_t b, SpeedFit f) {
  if (f == SpeedFit::least_squares) {
    double ms = 0.0, mt = 0.0;
    for (size_t k = a; k <= b; ++k) ms += s[k], mt += t[k];
    ms /= static_cast<double>(b - a + 1);
    mt /= static_cast<double>(b - a + 1);
    double num = 0.0, den = 0.0;
    for (size_t k = a; k <= b; ++k) num += (s[k] - ms) * (t[k] - mt), den += (s[k] - ms) * (s[k] - ms);
    return num / den;
  }
  std::vector<double> sl;
  for (size_t i = a; i <= b; ++i)
    for (size_t j = i + 1; j <= b; ++j) sl.push_back((t[j] - t[i]) / (s[j] - s[i]));
  std::sort(sl.begin(), sl.end());
  const size_t m = sl.size();
  return m % 2 ? sl[m / 2] : 0.5 * (sl[m / 2 - 1] + sl[m / 2]);
}

}  // namespace

SpeedProfile speed_from_arrivals(const std::vector<int64_t>& ids, const std::vector<double>& s,
                                 const std::vector<double>& t, const SpeedOptions& o, int unreached) {
  if (s.size() != t.size() || (!ids.empty() && ids.size() != s.size()))
    throw WaveError("speed_from_arrivals: s, arrival and node lists differ in length");
  if (s.size() < 2)
    throw WaveError("speed_profile: the level reached " + std::to_string(s.size()) +
                    " node(s) of the line; at least 2 are needed (lower the level or run longer)");
  for (size_t k = 1; k < s.size(); ++k)
    if (!(s[k] > s[k - 1])) throw WaveError("speed_from_arrivals: s does not increase at station " + std::to_string(k));
  if (o.fit != SpeedFit::successive && o.half_window < 1)
    throw WaveError("speed estimator " + std::string(to_string(o.fit)) + ": the half window must be >= 1 station");
  SpeedProfile p;
  p.unreached = unreached;
  const size_t n = s.size();
  p.segment_v.resize(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) {
    const double dt = t[k + 1] - t[k];
    p.segment_v[k] = dt > 0 ? (s[k + 1] - s[k]) / dt : kNaN;
  }
  for (size_t k = 0; k < n; ++k) {
    double vk = kNaN;
    if (o.fit == SpeedFit::successive) {
      double sum = 0.0;
      int m = 0;
      if (k > 0 && std::isfinite(p.segment_v[k - 1])) sum += p.segment_v[k - 1], ++m;
      if (k + 1 < n && std::isfinite(p.segment_v[k])) sum += p.segment_v[k], ++m;
      if (m) vk = sum / m;
    } else {
      const size_t w = static_cast<size_t>(o.half_window);
      const size_t a = k >= w ? k - w : 0, b = std::min(n - 1, k + w);
      const double slope = window_slope(s, t, a, b, o.fit);
      if (slope > 0 && std::isfinite(slope)) vk = 1.0 / slope;
    }
    if (!std::isfinite(vk)) continue;
    p.ids.push_back(ids.empty() ? static_cast<int64_t>(k) : ids[k]);
    p.s.push_back(s[k]);
    p.arrival.push_back(t[k]);
    p.v.push_back(vk);
  }
  if (p.s.size() < 2)
    throw WaveError("speed_profile: fewer than 2 nodes of the line have a usable arrival-time difference");
  return p;
}

double cwpe(const std::vector<double>& s, const std::vector<double>& v, const std::vector<double>& s_ref,
            const std::vector<double>& v_ref) {
  check_profile(s, v, "model");
  check_profile(s_ref, v_ref, "reference");
  const double a = std::max(s.front(), s_ref.front()), b = std::min(s.back(), s_ref.back());
  if (!(b > a)) throw WaveError("cwpe: the two profiles have no common range of s");
  // Breakpoints of both profiles inside [a, b]: between them both are linear, so is v - v_ref.
  std::vector<double> q{a, b};
  for (double x : s)
    if (x > a && x < b) q.push_back(x);
  for (double x : s_ref)
    if (x > a && x < b) q.push_back(x);
  std::sort(q.begin(), q.end());
  q.erase(std::unique(q.begin(), q.end()), q.end());
  double num = 0.0, den = 0.0;
  for (size_t k = 1; k < q.size(); ++k) {
    const double h = q[k] - q[k - 1];
    const double v0 = interp(s, v, q[k - 1]), v1 = interp(s, v, q[k]);
    const double r0 = interp(s_ref, v_ref, q[k - 1]), r1 = interp(s_ref, v_ref, q[k]);
    num += abs_linear(v0 - r0, v1 - r1, h);
    den += abs_linear(v0, v1, h);
  }
  if (!(den > 0)) throw WaveError("cwpe: the model's speed integrates to 0 over the common range");
  return num / den;
}

}  // namespace weft::fabric
