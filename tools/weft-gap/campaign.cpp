#include "campaign.h"

#include "extract.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml.hpp>

namespace fs = std::filesystem;

namespace weft::gap {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& m : v) s += (s.empty() ? "" : "\n") + m;
  return s;
}

// Collects problems as "file:line: entry: text" so that one pass reports them all.
struct Checker {
  std::string file;
  std::vector<std::string> errors;
  void add(const toml::value& at, const std::string& entry, const std::string& text) {
    std::string where = file;
    const auto loc = at.location();
    if (loc.line() > 0) where += ":" + std::to_string(loc.line());
    errors.push_back(where + ": " + entry + ": " + text);
  }
  // Keys a table may hold; anything else is a typo the user should hear about.
  void only(const toml::value& t, const std::string& entry, std::set<std::string> keys) {
    if (!t.is_table()) return;
    for (const auto& [k, v] : t.as_table())
      if (!keys.count(k)) add(v, entry, "unknown key '" + k + "'");
  }
  bool number(const toml::value& t, const std::string& entry, const std::string& key, double& out,
              bool required) {
    if (!t.contains(key)) {
      if (required) add(t, entry, "'" + key + "' is required");
      return false;
    }
    const auto& v = t.at(key);
    if (v.is_floating()) out = v.as_floating();
    else if (v.is_integer()) out = static_cast<double>(v.as_integer());
    else {
      add(v, entry, "'" + key + "' must be a number");
      return false;
    }
    return true;
  }
  bool string(const toml::value& t, const std::string& entry, const std::string& key,
              std::string& out, bool required) {
    if (!t.contains(key)) {
      if (required) add(t, entry, "'" + key + "' is required");
      return false;
    }
    const auto& v = t.at(key);
    if (!v.is_string()) {
      add(v, entry, "'" + key + "' must be a string");
      return false;
    }
    out = v.as_string().str;
    return true;
  }
  void numbers(const toml::value& t, const std::string& entry, const std::string& key,
               std::map<std::string, double>& out) {
    if (!t.contains(key)) return;
    const auto& v = t.at(key);
    if (!v.is_table()) {
      add(v, entry, "'" + key + "' must be a table of name = number");
      return;
    }
    for (const auto& [k, x] : v.as_table()) {
      if (x.is_floating()) out[k] = x.as_floating();
      else if (x.is_integer()) out[k] = static_cast<double>(x.as_integer());
      else add(x, entry, key + "." + k + " must be a number");
    }
  }
  void strings(const toml::value& t, const std::string& entry, const std::string& key,
               std::map<std::string, std::string>& out) {
    if (!t.contains(key)) return;
    const auto& v = t.at(key);
    if (!v.is_table()) {
      add(v, entry, "'" + key + "' must be a table of name = \"text\"");
      return;
    }
    for (const auto& [k, x] : v.as_table()) {
      if (x.is_string()) out[k] = x.as_string().str;
      else add(x, entry, key + "." + k + " must be a string");
    }
  }
  const toml::array* array_of_tables(const toml::value& root, const std::string& key) {
    if (!root.contains(key)) return nullptr;
    const auto& v = root.at(key);
    if (!v.is_array()) {
      add(v, key, "must be an array of tables ([[" + key + "]])");
      return nullptr;
    }
    return &v.as_array();
  }
  ParamRange range(const toml::value& t, const std::string& entry) {
    ParamRange p;
    only(t, entry, {"name", "lo", "hi", "start", "scale"});
    string(t, entry, "name", p.name, true);
    const bool has_lo = number(t, entry, "lo", p.lo, true);
    const bool has_hi = number(t, entry, "hi", p.hi, true);
    std::string scale = "linear";
    string(t, entry, "scale", scale, false);
    if (scale != "linear" && scale != "log") add(t, entry, "scale = '" + scale + "': linear or log");
    p.log = scale == "log";
    if (has_lo && has_hi) {
      if (!(p.lo < p.hi)) add(t, entry, "lo must be below hi");
      if (p.log && p.lo <= 0) add(t, entry, "a log-scale range needs lo > 0");
      p.start = p.log ? std::sqrt(p.lo * p.hi) : 0.5 * (p.lo + p.hi);
      if (number(t, entry, "start", p.start, false) && (p.start < p.lo || p.start > p.hi))
        add(t, entry, "start outside [lo, hi]");
    }
    return p;
  }
};

std::string resolve(const std::string& dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(dir) / p).lexically_normal().string();
}

}  // namespace

std::set<std::string> template_include_names(const std::string& tpl) {
  std::set<std::string> names;
  std::ifstream in(tpl);
  std::string line;
  bool next = false;
  auto trimmed = [](const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r");
    return a == std::string::npos ? std::string() : s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
  };
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '*') {
      std::string kw = trimmed(line);
      for (auto& ch : kw) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      next = kw == "*INCLUDE";  // the rule of instantiate(): the first data line is the file
      continue;
    }
    if (!next || line.empty() || line[0] == '$' || trimmed(line).empty()) continue;
    names.insert(trimmed(line));
    next = false;
  }
  return names;
}

namespace {

// Splits one CSV line; double quotes protect commas ("a, b").
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) out.emplace_back();
    else out.back() += ch;
  }
  for (auto& s : out) {
    const auto a = s.find_first_not_of(" \t\r");
    const auto b = s.find_last_not_of(" \t\r");
    s = a == std::string::npos ? "" : s.substr(a, b - a + 1);
  }
  return out;
}

}  // namespace

CampaignError::CampaignError(std::vector<std::string> msgs)
    : std::runtime_error(join(msgs)), msgs_(std::move(msgs)) {}

const char* to_string(Split s) {
  switch (s) {
    case Split::calibration: return "calibration";
    case Split::heldout: return "heldout";
    case Split::probe: return "probe";
  }
  return "?";
}

int Campaign::case_index(const std::string& n) const {
  for (size_t i = 0; i < cases.size(); ++i)
    if (cases[i].name == n) return static_cast<int>(i);
  return -1;
}
int Campaign::observable_index(const std::string& n) const {
  for (size_t i = 0; i < observables.size(); ++i)
    if (observables[i].name == n) return static_cast<int>(i);
  return -1;
}

double unit_factor(const std::string& u) {
  static const std::map<std::string, double> f = {
      {"1", 1.0},    {"m", 1.0},    {"mm", 1e-3}, {"um", 1e-6}, {"s", 1.0},   {"ms", 1e-3},
      {"us", 1e-6},  {"m/s", 1.0},  {"J", 1.0},   {"N", 1.0},   {"Pa", 1.0},  {"MPa", 1e6},
      {"GPa", 1e9},  {"kg", 1.0},   {"g", 1e-3}};
  const auto it = f.find(u);
  return it == f.end() ? 0.0 : it->second;
}

void read_measurements(Campaign& c, const std::string& path, std::vector<std::string>& errors) {
  std::ifstream in(path);
  if (!in) {
    errors.push_back(path + ": cannot open the measured-data file");
    return;
  }
  std::string line;
  int n = 0;
  bool header = false;
  std::set<std::pair<std::string, std::string>> seen;
  while (std::getline(in, line)) {
    ++n;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto f = split_csv(line);
    const std::string where = path + ":" + std::to_string(n);
    if (!header) {
      if (f.size() < 5 || f[0] != "case" || f[1] != "observable" || f[2] != "value" || f[3] != "u" ||
          f[4] != "unit") {
        errors.push_back(where + ": header must start case,observable,value,u,unit");
        return;
      }
      header = true;
      continue;
    }
    if (f.size() < 5) {
      errors.push_back(where + ": expected case,observable,value,u,unit[,note]");
      continue;
    }
    Measurement m;
    m.case_name = f[0];
    m.observable = f[1];
    m.where = where;
    const std::string entry = where + ": " + f[0] + "/" + f[1];
    if (c.case_index(f[0]) < 0) errors.push_back(entry + ": case '" + f[0] + "' is not in the campaign");
    if (c.observable_index(f[1]) < 0)
      errors.push_back(entry + ": observable '" + f[1] + "' is not in the campaign");
    const double k = unit_factor(f[4]);
    if (k == 0.0) errors.push_back(entry + ": unit '" + f[4] + "' unknown");
    char* end = nullptr;
    m.value = std::strtod(f[2].c_str(), &end);
    if (f[2].empty() || *end) errors.push_back(entry + ": value '" + f[2] + "' is not a number");
    m.u = std::strtod(f[3].c_str(), &end);
    if (f[3].empty() || *end || !(m.u > 0))
      errors.push_back(entry + ": u '" + f[3] + "' must be a positive number (standard uncertainty)");
    m.value *= k;
    m.u *= k;
    if (!seen.insert({m.case_name, m.observable}).second)
      errors.push_back(entry + ": measured twice");
    const int ci = c.case_index(f[0]);
    if (ci >= 0 && c.cases[ci].split == Split::probe)
      errors.push_back(entry + ": case '" + f[0] + "' is a probe case (no data by definition)");
    c.measurements.push_back(m);
  }
  if (!header) errors.push_back(path + ": no header line (case,observable,value,u,unit[,note])");
}

namespace {
// A design lattice must have nodes on both ends of every prior: 1 / step an integer.
bool design_step_ok(double h) {
  if (h == 0) return true;
  if (!(h > 0 && h <= 0.5)) return false;
  const double n = std::round(1 / h);
  return std::abs(n * h - 1) < 1e-9;
}
}  // namespace

Campaign parse_campaign(const std::string& text, const std::string& file, const std::string& dir,
                        const std::string& measured_override) {
  Checker ck{file, {}};
  toml::value root;
  try {
    std::istringstream is(text);
    root = toml::parse(is, file);
  } catch (const std::exception& e) {
    throw CampaignError({file + ": " + e.what()});
  }
  Campaign c;
  c.file = file;
  c.dir = dir;
  ck.only(root, "campaign file", {"campaign", "run", "diagnosis", "baseline", "observable", "case", "effect",
                                     "selftest"});
  std::string measured, deck;
  if (root.contains("campaign")) {
    const auto& t = root.at("campaign");
    ck.only(t, "[campaign]", {"name", "deck", "measured", "model", "parameters"});
    ck.string(t, "[campaign]", "name", c.name, true);
    ck.string(t, "[campaign]", "deck", deck, false);
    ck.string(t, "[campaign]", "measured", measured, false);
    ck.string(t, "[campaign]", "model", c.settings.model, false);
    ck.numbers(t, "[campaign]", "parameters", c.base_params);
    if (c.settings.model != "solver" && c.settings.model != "analytic:taylor")
      ck.add(t.at("model"), "[campaign]", "model = '" + c.settings.model + "': solver or analytic:taylor");
  } else {
    ck.errors.push_back(file + ": [campaign] table missing");
  }
  Settings& s = c.settings;
  if (root.contains("run")) {
    const auto& t = root.at("run");
    ck.only(t, "[run]", {"workers", "threads", "timeout_s", "cache", "run_dir", "weft"});
    double w = s.workers, th = s.threads;
    ck.number(t, "[run]", "workers", w, false);
    ck.number(t, "[run]", "threads", th, false);
    ck.number(t, "[run]", "timeout_s", s.timeout_s, false);
    ck.string(t, "[run]", "cache", s.cache, false);
    ck.string(t, "[run]", "run_dir", s.run_dir, false);
    ck.string(t, "[run]", "weft", s.weft, false);
    s.workers = static_cast<int>(w);
    s.threads = static_cast<int>(th);
    if (s.workers < 1) ck.add(t, "[run]", "workers must be >= 1");
    if (s.threads < 1) ck.add(t, "[run]", "threads must be >= 1");
  }
  s.cache = resolve(dir, s.cache);
  s.run_dir = resolve(dir, s.run_dir);
  s.weft = resolve(dir, s.weft);
  if (root.contains("diagnosis")) {
    const auto& t = root.at("diagnosis");
    ck.only(t, "[diagnosis]", {"alpha", "parallel_cos", "top_k", "fd_step", "surrogate", "design_step"});
    if (t.contains("surrogate")) {
      if (t.at("surrogate").is_boolean()) s.surrogate = t.at("surrogate").as_boolean();
      else ck.add(t.at("surrogate"), "[diagnosis]", "surrogate must be true or false");
    }
    double k = s.top_k;
    ck.number(t, "[diagnosis]", "alpha", s.alpha, false);
    ck.number(t, "[diagnosis]", "parallel_cos", s.parallel_cos, false);
    ck.number(t, "[diagnosis]", "top_k", k, false);
    ck.number(t, "[diagnosis]", "fd_step", s.fd_step, false);
    ck.number(t, "[diagnosis]", "design_step", s.design_step, false);
    if (!design_step_ok(s.design_step))
      ck.add(t, "[diagnosis]", "design_step must be 0 (off) or 1/N for an integer N >= 2");
    s.top_k = static_cast<int>(k);
    if (!(s.alpha > 0 && s.alpha < 0.5)) ck.add(t, "[diagnosis]", "alpha must be in (0, 0.5)");
    if (!(s.parallel_cos > 0 && s.parallel_cos < 1)) ck.add(t, "[diagnosis]", "parallel_cos must be in (0, 1)");
    if (s.top_k < 1) ck.add(t, "[diagnosis]", "top_k must be >= 1");
  }
  std::set<std::string> names;
  if (const auto* a = ck.array_of_tables(root, "baseline")) {
    for (size_t i = 0; i < a->size(); ++i) {
      const std::string entry = "[[baseline]] #" + std::to_string(i + 1);
      ParamRange p = ck.range((*a)[i], entry);
      if (!p.name.empty() && !names.insert(p.name).second)
        ck.add((*a)[i], entry, "parameter '" + p.name + "' listed twice");
      c.baseline.push_back(p);
    }
  }
  if (const auto* a = ck.array_of_tables(root, "observable")) {
    for (size_t i = 0; i < a->size(); ++i) {
      const auto& t = (*a)[i];
      ObservableDef o;
      std::string entry = "[[observable]] #" + std::to_string(i + 1);
      ck.string(t, entry, "name", o.name, true);
      if (!o.name.empty()) entry = "observable '" + o.name + "'";
      ck.string(t, entry, "extractor", o.extractor, true);
      ck.string(t, entry, "unit", o.unit, false);
      if (unit_factor(o.unit) == 0.0) ck.add(t, entry, "unit '" + o.unit + "' unknown");
      for (const auto& [k, v] : t.as_table()) {
        if (k == "name" || k == "extractor" || k == "unit") continue;
        if (v.is_floating()) o.number[k] = v.as_floating();
        else if (v.is_integer()) o.number[k] = static_cast<double>(v.as_integer());
        else if (v.is_string()) o.text[k] = v.as_string().str;
        else ck.add(v, entry, "option '" + k + "' must be a number or a string");
      }
      if (c.observable_index(o.name) >= 0) ck.add(t, entry, "defined twice");
      // The fabric extractors' layer_json is a file of the campaign, like the deck and the data.
      if (auto it = o.text.find("layer_json"); it != o.text.end())
        it->second = fs::absolute(resolve(dir, it->second)).lexically_normal().string();
      if (auto it = o.text.find("layers_json"); it != o.text.end()) {  // one file per layer, ';' between
        std::string all;
        std::stringstream ss(it->second);
        for (std::string f; std::getline(ss, f, ';');)
          if (!f.empty()) all += (all.empty() ? "" : ";") + fs::absolute(resolve(dir, f)).lexically_normal().string();
        it->second = all;
      }
      check_observable(o, ck.errors);
      c.observables.push_back(o);
    }
  }
  if (c.observables.empty()) ck.errors.push_back(file + ": no [[observable]]");
  if (const auto* a = ck.array_of_tables(root, "case")) {
    for (size_t i = 0; i < a->size(); ++i) {
      const auto& t = (*a)[i];
      Case k;
      std::string entry = "[[case]] #" + std::to_string(i + 1);
      ck.string(t, entry, "name", k.name, true);
      if (!k.name.empty()) entry = "case '" + k.name + "'";
      ck.only(t, entry, {"name", "series", "deck", "split", "parameters", "includes", "regime"});
      ck.string(t, entry, "series", k.series, false);
      k.deck = deck;
      ck.string(t, entry, "deck", k.deck, false);
      if (c.settings.model == "solver") {
        if (k.deck.empty()) ck.add(t, entry, "no deck (set [campaign] deck or the case's deck)");
        k.deck = resolve(dir, k.deck);
        if (!k.deck.empty() && !fs::exists(k.deck)) ck.add(t, entry, "deck '" + k.deck + "' not found");
      }
      std::string split;
      if (ck.string(t, entry, "split", split, true)) {
        if (split == "calibration") k.split = Split::calibration;
        else if (split == "heldout") k.split = Split::heldout;
        else if (split == "probe") k.split = Split::probe;
        else ck.add(t.at("split"), entry, "split = '" + split + "': calibration, heldout or probe");
      }
      k.parameters = c.base_params;
      ck.numbers(t, entry, "parameters", k.parameters);
      ck.strings(t, entry, "includes", k.includes);
      for (auto& [n, f] : k.includes) f = resolve(dir, f);
      ck.numbers(t, entry, "regime", k.regime);
      if (c.case_index(k.name) >= 0) ck.add(t, entry, "defined twice");
      for (const auto& b : c.baseline)
        if (k.parameters.count(b.name))
          ck.add(t, entry, "sets baseline parameter '" + b.name + "', which the calibration owns");
      c.cases.push_back(k);
    }
  }
  if (c.cases.empty()) ck.errors.push_back(file + ": no [[case]]");
  if (const auto* a = ck.array_of_tables(root, "effect")) {
    for (size_t i = 0; i < a->size(); ++i) {
      const auto& t = (*a)[i];
      Effect e;
      std::string entry = "[[effect]] #" + std::to_string(i + 1);
      ck.string(t, entry, "name", e.name, true);
      if (!e.name.empty()) entry = "effect '" + e.name + "'";
      ck.only(t, entry, {"name", "description", "kind", "param", "off", "set", "includes", "cost",
                         "unavailable", "finer_set", "finer_includes", "ratio", "order"});
      ck.string(t, entry, "description", e.description, false);
      std::string kind = "physical";
      ck.string(t, entry, "kind", kind, false);
      if (kind != "physical" && kind != "numerical")
        ck.add(t, entry, "kind = '" + kind + "': physical or numerical");
      e.numerical = kind == "numerical";
      if (ck.string(t, entry, "unavailable", e.unavailable_reason, false)) e.available = false;
      ck.number(t, entry, "cost", e.cost, false);
      if (t.contains("param")) {
        const auto& p = t.at("param");
        if (p.is_table()) e.params.push_back(ck.range(p, entry + " param"));
        else if (p.is_array())
          for (const auto& q : p.as_array()) e.params.push_back(ck.range(q, entry + " param"));
        else ck.add(p, entry, "param must be a table or an array of tables");
      }
      ck.numbers(t, entry, "off", e.off);
      ck.numbers(t, entry, "set", e.set);
      ck.strings(t, entry, "includes", e.includes);
      for (auto& [n, f] : e.includes) f = resolve(dir, f);
      ck.numbers(t, entry, "finer_set", e.finer_set);
      ck.strings(t, entry, "finer_includes", e.finer_includes);
      for (auto& [n, f] : e.finer_includes) f = resolve(dir, f);
      ck.number(t, entry, "order", e.order, false);
      if (t.contains("ratio")) {
        const auto& r = t.at("ratio");
        if (r.is_floating() || r.is_integer()) {
          e.ratio = {r.is_floating() ? r.as_floating() : static_cast<double>(r.as_integer())};
        } else if (r.is_array()) {
          for (const auto& x : r.as_array()) {
            if (x.is_floating()) e.ratio.push_back(x.as_floating());
            else if (x.is_integer()) e.ratio.push_back(static_cast<double>(x.as_integer()));
            else ck.add(x, entry, "ratio: every entry must be a number");
          }
        } else {
          ck.add(r, entry, "ratio must be a number or an array of numbers (one per refinement step)");
        }
      }
      {
        const bool conv = e.has_finer() || !e.ratio.empty() || e.order != 0;
        if (conv && !e.numerical)
          ck.add(t, entry, "finer_set, finer_includes, ratio and order belong to a numerical effect");
        const size_t steps = e.has_finer() ? 2 : 1;
        for (double r : e.ratio)
          if (!(r > 1)) ck.add(t.at("ratio"), entry, "ratio: each refinement ratio must be > 1 (coarse size / fine size)");
        if (e.ratio.size() > 1 && e.ratio.size() != steps)
          ck.add(t.at("ratio"), entry, "ratio: " + std::to_string(e.ratio.size()) + " numbers for " +
                                           std::to_string(steps) + " refinement step(s)");
        if (e.has_finer() && e.ratio.empty())
          ck.add(t, entry, "a finer level needs 'ratio' (the refinement ratio of each step)");
        if (e.order < 0) ck.add(t.at("order"), entry, "order must be > 0 (the formal order) or absent");
      }
      if (e.available) {
        if (e.numerical && !e.params.empty())
          ck.add(t, entry, "a numerical effect has fixed settings (set/includes), no calibrated param");
        if (!e.numerical && e.params.size() != 1)
          ck.add(t, entry, "a physical effect needs exactly one calibrated param (screening is per parameter)");
        if (e.params.empty() && e.set.empty() && e.includes.empty())
          ck.add(t, entry, "switches nothing on (no param, set or includes)");
        for (const auto& p : e.params) {
          if (!e.off.count(p.name))
            ck.add(t, entry, "param '" + p.name + "' needs its off value in 'off'");
          for (const auto& b : c.baseline)
            if (b.name == p.name) ck.add(t, entry, "param '" + p.name + "' is a baseline parameter");
        }
      }
      for (const auto& o : c.effects)
        if (o.name == e.name) ck.add(t, entry, "defined twice");
      c.effects.push_back(e);
    }
  }
  // Include swaps name an *INCLUDE line of a deck template. A case's own swaps must be in its
  // template. An effect's swap applies to the cases whose template has that include and leaves
  // the others alone (runner.cpp), so a campaign can mix decks (the 1/10 Taylor bar with its own
  // mesh files beside the full bar: mesh_refinement swaps each bar's coarse mesh for its medium
  // one); a name no case's template has is a mistake, reported here rather than never applied.
  if (c.settings.model == "solver") {
    std::map<std::string, std::set<std::string>> names_of;
    auto names = [&names_of](const std::string& deck) -> const std::set<std::string>& {
      auto it = names_of.find(deck);
      if (it == names_of.end()) it = names_of.emplace(deck, template_include_names(deck)).first;
      return it->second;
    };
    for (const auto& k : c.cases)
      for (const auto& [n, f] : k.includes)
        if (fs::exists(k.deck) && !names(k.deck).count(n))
          ck.errors.push_back(file + ": case '" + k.name + "': include '" + n +
                              "' is not an *INCLUDE of its deck '" + k.deck + "'");
    for (const auto& e : c.effects)
      for (const auto* m : {&e.includes, &e.finer_includes})
        for (const auto& [n, f] : *m) {
          bool any = false;
          for (const auto& k : c.cases) any = any || (fs::exists(k.deck) && names(k.deck).count(n));
          if (!any && !c.cases.empty())
            ck.errors.push_back(file + ": effect '" + e.name + "': include '" + n +
                                "' is not an *INCLUDE of any case's deck");
        }
  }
  if (root.contains("selftest")) {
    const auto& t = root.at("selftest");
    const std::string entry = "[selftest]";
    SelftestSettings& st = c.selftest;
    ck.only(t, entry, {"effects", "truth_numerical", "draws", "seed", "noise", "pair", "out_of_catalogue",
                       "out_of_catalogue_effect", "design_step", "extra_cases"});
    auto names_of = [&](const std::string& key, std::vector<std::string>& out) {
      if (!t.contains(key)) return;
      const auto& v = t.at(key);
      if (!v.is_array()) {
        ck.add(v, entry, "'" + key + "' must be an array of effect names");
        return;
      }
      for (const auto& x : v.as_array()) {
        if (!x.is_string()) {
          ck.add(x, entry, "'" + key + "' entries must be effect names");
          continue;
        }
        const std::string n = x.as_string().str;
        const Effect* e = nullptr;
        for (const auto& f : c.effects)
          if (f.name == n) e = &f;
        if (!e) ck.add(x, entry, key + ": no effect '" + n + "' in the catalogue");
        else if (!e->available) ck.add(x, entry, key + ": effect '" + n + "' is unavailable");
        else if (key == "truth_numerical" && !e->numerical)
          ck.add(x, entry, key + ": '" + n + "' is not a numerical effect");
        else if (key != "truth_numerical" && e->numerical)
          ck.add(x, entry, key + ": '" + n + "' is numerical (withhold physical effects)");
        out.push_back(n);
      }
    };
    names_of("effects", st.effects);
    names_of("truth_numerical", st.truth_numerical);
    names_of("pair", st.pair);
    if (t.contains("pair") && st.pair.size() != 2) ck.add(t.at("pair"), entry, "pair needs exactly two effects");
    double d = st.draws, sd = st.seed;
    ck.number(t, entry, "draws", d, false);
    ck.number(t, entry, "seed", sd, false);
    if (d < 1) ck.add(t, entry, "draws must be >= 1");
    st.draws = static_cast<int>(d);
    st.seed = static_cast<unsigned>(sd);
    if (t.contains("design_step")) {
      ck.number(t, entry, "design_step", st.design_step, false);
      if (!design_step_ok(st.design_step))
        ck.add(t, entry, "design_step must be 0 (off) or 1/N for an integer N >= 2");
    }
    if (t.contains("extra_cases")) {
      const auto& v = t.at("extra_cases");
      if (!v.is_array()) ck.add(v, entry, "'extra_cases' must be an array of probe case names");
      else
        for (const auto& x : v.as_array()) {
          if (!x.is_string()) {
            ck.add(x, entry, "'extra_cases' entries must be case names");
            continue;
          }
          const std::string n = x.as_string().str;
          const int ci = c.case_index(n);
          if (ci < 0) ck.add(x, entry, "extra_cases: no case '" + n + "'");
          else if (c.cases[ci].split != Split::probe)
            ck.add(x, entry, "extra_cases: case '" + n + "' is not a probe case (it has its own data and split)");
          else if (std::find(st.extra_cases.begin(), st.extra_cases.end(), n) != st.extra_cases.end())
            ck.add(x, entry, "extra_cases: '" + n + "' given twice");
          else st.extra_cases.push_back(n);
        }
    }
    ck.numbers(t, entry, "noise", st.noise);
    for (const auto& [o, r] : st.noise) {
      if (c.observable_index(o) < 0) ck.add(t.at("noise"), entry, "noise: no observable '" + o + "'");
      if (!(r > 0)) ck.add(t.at("noise"), entry, "noise." + o + " must be > 0");
    }
    ck.numbers(t, entry, "out_of_catalogue", st.out_of_catalogue);
    for (const auto& [k, v] : st.out_of_catalogue)
      for (const auto& e : c.effects) {
        bool hit = e.off.count(k) || e.set.count(k) || e.finer_set.count(k);
        for (const auto& p : e.params) hit |= p.name == k;
        if (hit) ck.add(t.at("out_of_catalogue"), entry, "out_of_catalogue: '" + k + "' is switched by effect '" + e.name + "'");
      }
    std::vector<std::string> oce;
    if (t.contains("out_of_catalogue_effect")) {
      ck.string(t, entry, "out_of_catalogue_effect", st.out_of_catalogue_effect, false);
      for (const auto& f : c.effects)
        if (f.name == st.out_of_catalogue_effect) oce.push_back(f.name);
      if (oce.empty()) ck.add(t, entry, "out_of_catalogue_effect: no effect '" + st.out_of_catalogue_effect + "'");
      for (const auto& f : c.effects)
        if (f.name == st.out_of_catalogue_effect && (f.numerical || !f.available || f.params.empty()))
          ck.add(t, entry, "out_of_catalogue_effect: '" + f.name + "' must be an available physical effect");
      if (!st.out_of_catalogue.empty())
        ck.add(t, entry, "out_of_catalogue and out_of_catalogue_effect: give one");
    }
  }
  if (!measured_override.empty()) read_measurements(c, measured_override, ck.errors);
  else if (!measured.empty()) read_measurements(c, resolve(dir, measured), ck.errors);
  if (c.measurements.empty()) ck.errors.push_back(file + ": no measurements ([campaign] measured)");
  bool cal = false;
  for (const auto& m : c.measurements) {
    const int ci = c.case_index(m.case_name);
    if (ci >= 0 && c.cases[ci].split == Split::calibration) cal = true;
  }
  if (!c.measurements.empty() && !cal) ck.errors.push_back(file + ": no calibration case has data");
  if (!ck.errors.empty()) throw CampaignError(ck.errors);
  return c;
}

Campaign load_campaign(const std::string& path, const std::string& measured) {
  std::ifstream in(path);
  if (!in) throw CampaignError({path + ": cannot open the campaign file"});
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string dir = fs::path(path).parent_path().string();
  return parse_campaign(ss.str(), path, dir.empty() ? "." : dir, measured);
}

}  // namespace weft::gap
