#include "extract_fabric.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "../post/broken_yarns.h"
#include "csv_table.h"
#include "../post/h5_read.h"

namespace weft::gap {

namespace {

using nlohmann::json;
namespace post = weft::post;

const std::vector<std::string> kNames = {"fabric_broken_yarns",     "fabric_first_break_time",
                                         "fabric_perforation_time", "perforated",
                                         "projectile_residual_velocity", "fabric_deflection_at",
                                         "fabric_yarn_break_time",  "fabric_yarn_break_group",
                                         "fabric_layers_perforated"};

std::string layer_path(const ObservableDef& o, const std::string& dir) {
  // layer_json: relative to the campaign file, made absolute when the campaign is read (one layer
  // for every run folder, wherever run_dir puts them: a self-test moves run_dir, and a path
  // relative to the run folder would then point elsewhere).
  if (o.text.count("layer_json")) return o.text.at("layer_json");
  const std::string p = o.text.count("layer") ? o.text.at("layer") : "../layer.json";
  return std::filesystem::path(p).is_absolute() ? p : dir + "/" + p;
}

json read_layer(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open the layer metadata " + path);
  json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not JSON (" + e.what() + ")");
  }
  if (!j.contains("parts") || !j.contains("yarns"))
    throw std::runtime_error(path + ": no \"parts\" or no \"yarns\" (weft-layers show --json)");
  return j;
}

int64_t bullet_part(const ObservableDef& o) {
  return o.number.count("bullet_part") ? static_cast<int64_t>(o.number.at("bullet_part")) : 10;
}

// What the yarn observables share: yarn names, yarn parts, the breaks (weft-post's reading).
struct Breaks {
  std::unordered_map<int64_t, std::string> yarn_of;
  std::set<int64_t> yarn_parts;
  std::vector<post::YarnBreak> breaks;
  size_t events = 0;
};

Breaks read_breaks(const ObservableDef& o, const std::string& dir, const post::H5& h) {
  Breaks b;
  const json layer = read_layer(layer_path(o, dir));
  for (const auto& p : layer["parts"]) {
    const std::string role = p.value("role", "");
    if (role == "yarn" || role == "yarn_nofail") b.yarn_parts.insert(p.at("id").get<int64_t>());
  }
  if (b.yarn_parts.empty()) throw std::runtime_error(layer_path(o, dir) + ": no part with role yarn");
  b.yarn_of = post::yarn_map(layer);
  const auto events = post::read_erosion_csv(dir + "/erosion.csv");
  b.events = events.size();
  // Stations from the initial geometry, as weft-post single-layer finds them.
  const auto x0 = h.read<double>("/mesh/x0", H5T_NATIVE_DOUBLE);
  const auto conn = h.read<int32_t>("/mesh/shell/connectivity", H5T_NATIVE_INT32);
  const auto id = h.read<int64_t>("/mesh/shell/element_ids", H5T_NATIVE_INT64);
  const auto geo = post::yarn_element_geometry(b.yarn_of, x0, conn, id);
  b.breaks = post::yarn_breaks(events, b.yarn_of, post::stations_from_geometry(b.yarn_of, geo));
  return b;
}

double step_at(const std::string& dir, double t);

// The broken-yarn sequence, one yarn at a time (the sequence is text; its yarns' places in it are
// numbers a gap map can weigh): the named yarn's break time, or the 1-based place of its group in
// the sequence (weft-post's grouping: simultaneous within `window`, default 0.5 us), 0 when it
// did not break. A name the layer does not have is an error (a typo would read as "not broken").
Value named_yarn(const ObservableDef& o, const std::string& dir, const Breaks& b) {
  const std::string& name = o.text.at("yarn");
  bool known = false;
  for (const auto& [e, y] : b.yarn_of) known |= y == name;
  if (!known) throw std::runtime_error(layer_path(o, dir) + ": no yarn '" + name + "'");
  if (o.extractor == "fabric_yarn_break_time") {
    for (const auto& k : b.breaks)
      if (k.yarn == name) return Value{k.t, step_at(dir, k.t), {}};
    return Value{0, 0, dir + "/erosion.csv: yarn " + name + " did not break"};
  }
  const double window = o.number.count("window") ? o.number.at("window") : 0.5e-6;
  const auto groups = post::group_breaks(b.breaks, window);
  for (size_t g = 0; g < groups.size(); ++g)
    for (const auto& k : groups[g])
      if (k.yarn == name) return Value{static_cast<double>(g + 1), 0, {}};
  return Value{0, 0, {}};
}

// One solver step at time t: glstat's time_step in the row nearest t.
double step_at(const std::string& dir, double t) {
  const CsvTable g = read_csv_table(dir + "/glstat.csv");
  const int ct = g.need("time"), cdt = g.need("time_step");
  if (g.rows.empty()) throw std::runtime_error(g.path + " has no rows");
  size_t k = 0;
  for (size_t i = 1; i < g.rows.size(); ++i)
    if (std::abs(g.rows[i][ct] - t) < std::abs(g.rows[k][ct] - t)) k = i;
  return g.rows[k][cdt];
}

Value residual_velocity(const ObservableDef& o, const std::string& dir) {
  const CsvTable m = read_csv_table(dir + "/matsum.csv");
  const int ct = m.need("time"), cp = m.need("part_id"), cke = m.need("kinetic_energy"), cpz = m.need("z_momentum");
  const int64_t bp = bullet_part(o);
  std::vector<double> t, pz, ke;
  for (const auto& r : m.rows)
    if (static_cast<int64_t>(r[cp]) == bp) t.push_back(r[ct]), pz.push_back(r[cpz]), ke.push_back(r[cke]);
  if (t.size() < 2)
    throw std::runtime_error(m.path + ": fewer than 2 rows of the bullet part " + std::to_string(bp));
  if (!(ke[0] > 0)) throw std::runtime_error(m.path + ": the bullet part " + std::to_string(bp) +
                                             " has no initial kinetic energy");
  const double mass = pz[0] * pz[0] / (2 * ke[0]);
  const double t0 = t.back() - 0.1 * (t.back() - t.front());
  double lo = -pz.back() / mass, hi = lo;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 || i + 2 >= t.size()) lo = std::min(lo, -pz[i] / mass), hi = std::max(hi, -pz[i] / mass);
  return Value{-pz.back() / mass, 0.5 * (hi - lo), {}};
}

std::vector<int32_t> bullet_nodes_of(const ObservableDef& o, const post::H5& h) {
  std::vector<int32_t> nodes;
  if (!h.has("/mesh/solid/part_ids")) throw std::runtime_error(h.path + ": no solid elements (the bullet)");
  const auto c = h.read<int32_t>("/mesh/solid/connectivity", H5T_NATIVE_INT32);
  const auto p = h.read<int64_t>("/mesh/solid/part_ids", H5T_NATIVE_INT64);
  for (size_t e = 0; e < p.size(); ++e)
    if (p[e] == bullet_part(o))
      for (int k = 0; k < 8; ++k) nodes.push_back(c[8 * e + k]);
  if (nodes.empty())
    throw std::runtime_error(h.path + ": no solid element of the bullet part " + std::to_string(bullet_part(o)));
  return nodes;
}

std::vector<std::string> split_layers(const std::string& v) {
  std::vector<std::string> out;
  std::stringstream ss(v);
  for (std::string x; std::getline(ss, x, ';');)
    if (!x.empty()) out.push_back(x);
  return out;
}

// A pack of layers (layers_json: one `weft-layers show --json` file per layer, ';' between them):
// how many layers the whole bullet has passed, each by `perforated`'s test against that layer's
// own intact yarns (its own yarn parts and breaks). A layer once passed stays passed.
Value layers_perforated(const ObservableDef& o, const std::string& dir, const post::H5& h) {
  struct Layer {
    Breaks b;
    std::map<std::string, double> broke_at;
    bool through = false;
  };
  std::vector<Layer> layers;
  for (const auto& f : split_layers(o.text.at("layers_json"))) {
    ObservableDef one = o;
    one.text.erase("layers_json");
    one.text["layer_json"] = f;
    Layer l;
    l.b = read_breaks(one, dir, h);
    for (const auto& k : l.b.breaks) l.broke_at[k.yarn] = k.t;
    layers.push_back(std::move(l));
  }
  const auto bullet = bullet_nodes_of(o, h);
  const auto conn = h.read<int32_t>("/mesh/shell/connectivity", H5T_NATIVE_INT32);
  const auto part = h.read<int64_t>("/mesh/shell/part_ids", H5T_NATIVE_INT64);
  const auto id = h.read<int64_t>("/mesh/shell/element_ids", H5T_NATIVE_INT64);
  const auto st = h.states();
  if (st.empty()) throw std::runtime_error(h.path + ": no states");
  for (const auto& [t, g] : st) {
    const auto alive = h.read<uint8_t>(g + "/shell/alive", H5T_NATIVE_UINT8);
    const auto x = h.read<double>(g + "/coordinates", H5T_NATIVE_DOUBLE);
    const auto u = h.read<double>(g + "/displacement", H5T_NATIVE_DOUBLE);
    double z_top = -std::numeric_limits<double>::infinity();
    for (int32_t n : bullet) z_top = std::max(z_top, x[3 * static_cast<size_t>(n) + 2]);
    for (auto& l : layers)
      if (!l.through)
        l.through = z_top < post::fabric_state(t, alive, x, u, conn, part, id, l.b.yarn_parts, l.b.yarn_of, l.broke_at).z_intact;
  }
  double n = 0;
  for (const auto& l : layers) n += l.through;
  return Value{n, 0, {}};
}

// Per state: the fabric's deflection, and whether the bullet is through the intact fabric.
Value from_states(const ObservableDef& o, const std::string& dir, const post::H5& h, const Breaks& b) {
  const auto st = h.states();
  if (st.empty()) throw std::runtime_error(h.path + ": no states");
  const auto conn = h.read<int32_t>("/mesh/shell/connectivity", H5T_NATIVE_INT32);
  const auto part = h.read<int64_t>("/mesh/shell/part_ids", H5T_NATIVE_INT64);
  const auto id = h.read<int64_t>("/mesh/shell/element_ids", H5T_NATIVE_INT64);
  const bool want_through = o.extractor == "perforated";
  std::vector<int32_t> bullet_nodes;
  if (want_through) {
    if (!h.has("/mesh/solid/part_ids")) throw std::runtime_error(h.path + ": no solid elements (the bullet)");
    const auto c = h.read<int32_t>("/mesh/solid/connectivity", H5T_NATIVE_INT32);
    const auto p = h.read<int64_t>("/mesh/solid/part_ids", H5T_NATIVE_INT64);
    for (size_t e = 0; e < p.size(); ++e)
      if (p[e] == bullet_part(o))
        for (int k = 0; k < 8; ++k) bullet_nodes.push_back(c[8 * e + k]);
    if (bullet_nodes.empty())
      throw std::runtime_error(h.path + ": no solid element of the bullet part " + std::to_string(bullet_part(o)));
  }
  std::map<std::string, double> broke_at;
  for (const auto& k : b.breaks) broke_at[k.yarn] = k.t;
  std::vector<double> tz, zz;
  for (const auto& [t, g] : st) {
    const auto alive = h.read<uint8_t>(g + "/shell/alive", H5T_NATIVE_UINT8);
    const auto x = h.read<double>(g + "/coordinates", H5T_NATIVE_DOUBLE);
    const auto u = h.read<double>(g + "/displacement", H5T_NATIVE_DOUBLE);
    const auto [z, z_intact] = post::fabric_state(t, alive, x, u, conn, part, id, b.yarn_parts, b.yarn_of, broke_at);
    if (want_through) {
      double z_top = -std::numeric_limits<double>::infinity();
      for (int32_t n : bullet_nodes) z_top = std::max(z_top, x[3 * static_cast<size_t>(n) + 2]);
      if (z_top < z_intact) return Value{1, 0, {}};
    }
    tz.push_back(t);
    zz.push_back(z);
  }
  if (want_through) return Value{0, 0, {}};
  // at = first_break / last_break: the study's zi / zp, the deflection at ti / tp (weft-post's
  // summary reads it the same way: interpolated between the states at the break time).
  double at = 0;
  if (auto a = o.text.find("at"); a != o.text.end()) {
    if (b.breaks.empty())
      throw std::runtime_error(dir + "/erosion.csv: no yarn broke, so there is no " + a->second + " to read the deflection at");
    at = a->second == "first_break" ? b.breaks.front().t : b.breaks.back().t;
  } else {
    at = o.number.at("time");
  }
  if (at < tz.front() || at > tz.back()) {
    std::ostringstream s;
    s << h.path << ": time " << at << " s is outside the states (" << tz.front() << " to " << tz.back() << " s)";
    throw std::runtime_error(s.str());
  }
  size_t k = static_cast<size_t>(std::lower_bound(tz.begin(), tz.end(), at) - tz.begin());
  if (k == 0 || tz[k] == at) return Value{zz[k], 0, {}};  // on a state: no interpolation
  const double w = (at - tz[k - 1]) / (tz[k] - tz[k - 1]);
  return Value{zz[k - 1] + w * (zz[k] - zz[k - 1]), 0.5 * std::abs(zz[k] - zz[k - 1]), {}};
}

}  // namespace

bool is_fabric_extractor(const std::string& e) {
  return std::find(kNames.begin(), kNames.end(), e) != kNames.end();
}

const std::vector<std::string>& fabric_extractor_names() { return kNames; }

void check_fabric_observable(const ObservableDef& o, std::vector<std::string>& errors) {
  const std::string entry = "observable '" + o.name + "'";
  const bool at = o.extractor == "fabric_deflection_at";
  const bool at_break = at && o.text.count("at");
  if (at && o.number.count("time") == at_break)
    errors.push_back(entry + ": fabric_deflection_at needs time (a number, s) or at (\"first_break\" or \"last_break\"), one of them");
  if (at_break && o.text.at("at") != "first_break" && o.text.at("at") != "last_break")
    errors.push_back(entry + ": at = \"" + o.text.at("at") + "\" is not \"first_break\" (zi, at ti) or \"last_break\" (zp, at tp)");
  const bool pack = o.extractor == "fabric_layers_perforated";
  if (pack && !o.text.count("layers_json"))
    errors.push_back(entry + ": fabric_layers_perforated needs layers_json (the layers' files, ';' between them)");
  if (pack && (o.text.count("layer") || o.text.count("layer_json")))
    errors.push_back(entry + ": fabric_layers_perforated reads layers_json, one file per layer, not layer / layer_json");
  const bool named = o.extractor == "fabric_yarn_break_time" || o.extractor == "fabric_yarn_break_group";
  if (named && !o.text.count("yarn")) errors.push_back(entry + ": " + o.extractor + " needs yarn (a yarn name: Wp0, Wf1, ...)");
  if (o.number.count("window") && !(o.number.at("window") > 0))
    errors.push_back(entry + ": window must be > 0 (s)");
  for (const auto& [k, v] : o.number)
    if (k != "bullet_part" && !(at && k == "time") && !(o.extractor == "fabric_yarn_break_group" && k == "window"))
      errors.push_back(entry + ": option '" + k + "' is not one of " + o.extractor + "'s");
  for (const auto& [k, v] : o.text)
    if (k != "layer" && k != "layer_json" && !(at && k == "at") && !(named && k == "yarn") && !(pack && k == "layers_json"))
      errors.push_back(entry + ": option '" + k + "' is not one of " + o.extractor + "'s");
  if (o.text.count("layer") && o.text.count("layer_json"))
    errors.push_back(entry + ": layer (relative to the run folder) and layer_json (relative to the campaign file) "
                     "name the same file two ways; give one");
}

Value extract_fabric(const ObservableDef& o, const std::string& dir) {
  try {
    if (o.extractor == "projectile_residual_velocity") return residual_velocity(o, dir);
    const post::H5 h(dir + "/d3plot.h5");
    if (o.extractor == "fabric_layers_perforated") return layers_perforated(o, dir, h);
    const Breaks b = read_breaks(o, dir, h);
    if (o.extractor == "fabric_broken_yarns") return Value{static_cast<double>(b.breaks.size()), 0, {}};
    if (o.extractor == "fabric_yarn_break_time" || o.extractor == "fabric_yarn_break_group")
      return named_yarn(o, dir, b);
    if (o.extractor == "fabric_first_break_time" || o.extractor == "fabric_perforation_time") {
      if (b.breaks.empty())
        return Value{0, 0, dir + "/erosion.csv: no yarn broke (" + std::to_string(b.events) + " erosion events)"};
      const double t = o.extractor == "fabric_first_break_time" ? b.breaks.front().t : b.breaks.back().t;
      return Value{t, step_at(dir, t), {}};
    }
    return from_states(o, dir, h, b);
  } catch (const std::exception& e) {
    return Value{0, 0, e.what()};
  }
}

}  // namespace weft::gap
