#include "broken_yarns.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace weft::post {

namespace {

// Splits one CSV line (RFC 4180 quotes, as weft's CsvWriter writes them).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f(1);
  bool q = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        f.back() += '"';
        ++i;
      } else if (c == '"') {
        q = false;
      } else {
        f.back() += c;
      }
    } else if (c == '"') {
      q = true;
    } else if (c == ',') {
      f.emplace_back();
    } else if (c != '\r') {
      f.back() += c;
    }
  }
  return f;
}

// Parses "Wp12" / "Wf3": true with index and direction (0 warp, 1 weft).
bool parse_yarn(const std::string& s, long& index, int& dir) {
  if (s.size() < 3 || s[0] != 'W' || (s[1] != 'p' && s[1] != 'f')) return false;
  for (size_t i = 2; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  index = std::stol(s.substr(2));
  dir = s[1] == 'p' ? 0 : 1;
  return true;
}

}  // namespace

bool yarn_name_less(const std::string& a, const std::string& b) {
  long ia = 0, ib = 0;
  int da = 0, db = 0;
  const bool pa = parse_yarn(a, ia, da), pb = parse_yarn(b, ib, db);
  if (pa && pb) return ia != ib ? ia < ib : da < db;
  if (pa != pb) return pa;
  return a < b;
}

std::vector<ErosionEvent> read_erosion_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the erosion log");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ":1: empty file (no header)");
  const std::vector<std::string> want = {"time", "cycle", "element_id", "part_id", "criterion", "value"};
  if (split_csv(line) != want)
    throw std::runtime_error(path + ":1: header is not time,cycle,element_id,part_id,criterion,value: " + line);
  std::vector<ErosionEvent> ev;
  int ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    const auto f = split_csv(line);
    if (f.size() != want.size())
      throw std::runtime_error(path + ":" + std::to_string(ln) + ": " + std::to_string(f.size()) +
                               " fields, expected 6");
    ErosionEvent e;
    try {
      size_t used = 0;
      e.t = std::stod(f[0], &used);
      if (used != f[0].size()) throw std::invalid_argument("time");
      e.cycle = std::stoll(f[1]);
      e.element = std::stoll(f[2]);
      e.part = std::stoll(f[3]);
      e.criterion = f[4];
      e.value = f[5].empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(f[5]);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(ln) + ": not a number where one is expected: " + line);
    }
    ev.push_back(e);
  }
  return ev;
}

std::unordered_map<int64_t, std::string> yarn_map(const nlohmann::json& meta) {
  if (!meta.is_object() || !meta.contains("yarns") || !meta["yarns"].is_array())
    throw std::runtime_error("layer metadata: no \"yarns\" array (element -> yarn names)");
  std::unordered_map<int64_t, std::string> of;
  auto add = [&](int64_t id, const std::string& name) {
    auto [it, fresh] = of.emplace(id, name);
    if (!fresh)
      throw std::runtime_error("layer metadata: element " + std::to_string(id) + " is in yarn " +
                               it->second + " and in yarn " + name);
  };
  for (const auto& y : meta["yarns"]) {
    if (!y.contains("name") || !y["name"].is_string())
      throw std::runtime_error("layer metadata: a yarn without a name");
    const std::string name = y["name"];
    size_t n = 0;
    if (y.contains("elements") && y["elements"].is_array()) {
      for (const auto& e : y["elements"]) add(e.get<int64_t>(), name), ++n;
    } else if (y.contains("ranges") && y["ranges"].is_array()) {
      for (const auto& r : y["ranges"]) {
        if (!r.is_array() || r.size() != 2)
          throw std::runtime_error("layer metadata: yarn " + name + ": a range is not [first, last]");
        const int64_t a = r[0], b = r[1];
        if (b < a) throw std::runtime_error("layer metadata: yarn " + name + ": range last < first");
        for (int64_t id = a; id <= b; ++id) add(id, name), ++n;
      }
    }
    if (n == 0) throw std::runtime_error("layer metadata: yarn " + name + " has no element list or ranges");
  }
  return of;
}

namespace {

struct YarnTrack {
  YarnBreak b;
  bool broken = false;
  std::map<int64_t, int64_t> station_size;     // station -> elements
  std::map<int64_t, int64_t> station_eroded;   // station -> eroded so far
};

// Walks the log in time order and tracks each yarn's stations.
std::map<std::string, YarnTrack> track(const std::vector<ErosionEvent>& events,
                                       const std::unordered_map<int64_t, std::string>& yarn_of,
                                       const StationMap& station_of) {
  std::map<std::string, YarnTrack> by;
  if (!station_of.empty())
    for (const auto& [el, name] : yarn_of) {
      auto s = station_of.find(el);
      if (s == station_of.end())
        throw std::runtime_error("yarn " + name + ": element " + std::to_string(el) + " has no station");
      by[name].station_size[s->second]++;
    }
  std::vector<const ErosionEvent*> ev;
  for (const auto& e : events) ev.push_back(&e);
  std::stable_sort(ev.begin(), ev.end(), [](const ErosionEvent* a, const ErosionEvent* b) { return a->t < b->t; });
  for (const ErosionEvent* e : ev) {
    auto it = yarn_of.find(e->element);
    if (it == yarn_of.end()) continue;
    YarnTrack& y = by[it->second];
    if (y.b.eroded == 0) {
      y.b.yarn = it->second;
      y.b.first_erosion = e->t;
    }
    y.b.eroded++;
    if (y.broken) continue;
    bool cut = station_of.empty();
    if (!cut) {
      const int64_t st = station_of.at(e->element);
      cut = ++y.station_eroded[st] >= y.station_size[st];
    }
    if (cut) {
      y.broken = true;
      y.b.t = e->t;
      y.b.element = e->element;
    }
  }
  return by;
}

}  // namespace

std::vector<YarnBreak> yarn_breaks(const std::vector<ErosionEvent>& events,
                                   const std::unordered_map<int64_t, std::string>& yarn_of,
                                   const StationMap& station_of) {
  std::vector<YarnBreak> out;
  for (auto& [k, y] : track(events, yarn_of, station_of))
    if (y.broken) out.push_back(y.b);
  std::stable_sort(out.begin(), out.end(), [](const YarnBreak& a, const YarnBreak& b) {
    return a.t != b.t ? a.t < b.t : yarn_name_less(a.yarn, b.yarn);
  });
  return out;
}

std::map<std::string, int64_t> damaged_yarns(const std::vector<ErosionEvent>& events,
                                             const std::unordered_map<int64_t, std::string>& yarn_of,
                                             const StationMap& station_of) {
  std::map<std::string, int64_t> out;
  for (auto& [k, y] : track(events, yarn_of, station_of))
    if (!y.broken && y.b.eroded > 0) out[k] = y.b.eroded;
  return out;
}

StationMap stations_from_geometry(const std::unordered_map<int64_t, std::string>& yarn_of,
                                  const std::unordered_map<int64_t, std::array<double, 3>>& cl) {
  std::map<std::string, std::vector<std::pair<double, int64_t>>> along;  // yarn -> (s, element)
  std::map<std::string, double> len;
  for (const auto& [el, name] : yarn_of) {
    if (name.size() < 3 || name[0] != 'W' || (name[1] != 'p' && name[1] != 'f'))
      throw std::runtime_error("yarn " + name + ": not Wp<i> / Wf<i>, its direction is not known");
    auto c = cl.find(el);
    if (c == cl.end())
      throw std::runtime_error("yarn " + name + ": element " + std::to_string(el) + " is not in the mesh");
    along[name].push_back({name[1] == 'p' ? c->second[0] : c->second[1], el});
    len[name] = std::max(len[name], c->second[2]);
  }
  StationMap st;
  int64_t key = 0;
  for (auto& [name, v] : along) {
    std::sort(v.begin(), v.end());
    double last = -1e300;
    for (const auto& [s, el] : v) {
      if (s - last > 0.5 * len[name]) ++key;
      last = s;
      st[el] = key;
    }
  }
  return st;
}

std::vector<std::vector<YarnBreak>> group_breaks(const std::vector<YarnBreak>& breaks, double window) {
  if (!(window >= 0.0)) throw std::invalid_argument("group_breaks: window must be >= 0");
  std::vector<std::vector<YarnBreak>> groups;
  double t0 = 0.0;
  for (const auto& b : breaks) {  // breaks are in time order
    if (groups.empty() || b.t - t0 > window) {
      groups.emplace_back();
      t0 = b.t;
    }
    groups.back().push_back(b);
  }
  for (auto& g : groups)
    std::stable_sort(g.begin(), g.end(),
                     [](const YarnBreak& a, const YarnBreak& b) { return yarn_name_less(a.yarn, b.yarn); });
  return groups;
}

std::string sequence_string(const std::vector<YarnBreak>& breaks, double window) {
  std::string s;
  for (const auto& g : group_breaks(breaks, window)) {
    if (!s.empty()) s += " -> ";
    for (size_t i = 0; i < g.size(); ++i) s += (i ? ", " : "") + g[i].yarn;
  }
  return s;
}

std::unordered_map<int64_t, std::array<double, 3>> yarn_element_geometry(
    const std::unordered_map<int64_t, std::string>& yarn_of, const std::vector<double>& x0,
    const std::vector<int32_t>& conn, const std::vector<int64_t>& ids) {
  std::unordered_map<int64_t, std::array<double, 3>> geo;
  for (size_t e = 0; e < ids.size(); ++e) {
    auto y = yarn_of.find(ids[e]);
    if (y == yarn_of.end()) continue;
    const int ax = y->second.size() > 1 && y->second[1] == 'f' ? 1 : 0;
    double c[2] = {0, 0}, lo = 1e300, hi = -1e300;
    for (int k = 0; k < 4; ++k) {
      const double* p = &x0[3 * static_cast<size_t>(conn[4 * e + k])];
      c[0] += 0.25 * p[0];
      c[1] += 0.25 * p[1];
      lo = std::min(lo, p[ax]);
      hi = std::max(hi, p[ax]);
    }
    geo[ids[e]] = {c[0], c[1], hi - lo};
  }
  return geo;
}

FabricState fabric_state(double t, const std::vector<uint8_t>& alive, const std::vector<double>& x,
                         const std::vector<double>& u, const std::vector<int32_t>& conn,
                         const std::vector<int64_t>& part, const std::vector<int64_t>& ids,
                         const std::set<int64_t>& yarn_parts,
                         const std::unordered_map<int64_t, std::string>& yarn_of,
                         const std::map<std::string, double>& broke_at) {
  FabricState s;
  for (size_t e = 0; e < part.size(); ++e) {
    if (!alive[e] || !yarn_parts.count(part[e])) continue;
    for (int k = 0; k < 4; ++k) s.deflection = std::max(s.deflection, -u[3 * static_cast<size_t>(conn[4 * e + k]) + 2]);
    auto y = yarn_of.find(ids[e]);
    auto b = y == yarn_of.end() ? broke_at.end() : broke_at.find(y->second);
    if (b == broke_at.end() || b->second > t)
      for (int k = 0; k < 4; ++k) s.z_intact = std::min(s.z_intact, x[3 * static_cast<size_t>(conn[4 * e + k]) + 2]);
  }
  return s;
}

}  // namespace weft::post
