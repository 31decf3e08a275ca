#include "recipe.h"

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <toml.hpp>

namespace weft::weave {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& m : v) s += (s.empty() ? "" : "\n") + m;
  return s;
}

// Collects every problem as "name:line: [table] key: text" so that one pass reports them all.
struct Checker {
  std::string file;
  std::vector<std::string> errors;
  void add(const toml::value* at, const std::string& entry, const std::string& text) {
    std::string where = file;
    if (at) {
      const auto loc = at->location();
      if (loc.line() > 0) where += ":" + std::to_string(loc.line());
    }
    errors.push_back(where + ": " + entry + ": " + text);
  }
};

// One table of the recipe: reads its keys into the recipe and remembers which it knows.
class Table {
 public:
  Table(Checker& ck, const toml::value& root, const std::string& name) : ck_(ck), name_(name) {
    if (root.contains(name)) {
      t_ = &root.at(name);
      if (!t_->is_table()) {
        ck_.add(t_, "[" + name + "]", "must be a table");
        t_ = nullptr;
      }
    }
  }
  ~Table() = default;
  std::string entry(const std::string& key) const { return "[" + name_ + "] " + key; }
  const toml::value* find(const std::string& key) {
    known_.insert(key);
    if (!t_ || !t_->contains(key)) return nullptr;
    return &t_->at(key);
  }
  void number(const std::string& key, double& out, double lo, double hi, bool lo_open,
              const std::string& range_text) {
    const toml::value* v = find(key);
    if (!v) return;
    double x;
    if (v->is_floating()) x = v->as_floating();
    else if (v->is_integer()) x = static_cast<double>(v->as_integer());
    else {
      ck_.add(v, entry(key), "must be a number");
      return;
    }
    if (!std::isfinite(x) || (lo_open ? !(x > lo) : !(x >= lo)) || !(x <= hi)) {
      std::ostringstream os;
      os << "= " << x << ": must be " << range_text;
      ck_.add(v, entry(key), os.str());
      return;
    }
    out = x;
  }
  void integer(const std::string& key, int& out, int lo, int hi) {
    const toml::value* v = find(key);
    if (!v) return;
    if (!v->is_integer()) {
      ck_.add(v, entry(key), "must be an integer");
      return;
    }
    const auto x = v->as_integer();
    if (x < lo || x > hi) {
      ck_.add(v, entry(key),
              "= " + std::to_string(x) + ": must be " + std::to_string(lo) + ".." + std::to_string(hi));
      return;
    }
    out = static_cast<int>(x);
  }
  // A string that must be one of `choices`; returns the index chosen or -1.
  int choice(const std::string& key, const std::vector<std::string>& choices) {
    const toml::value* v = find(key);
    if (!v) return -1;
    if (!v->is_string()) {
      ck_.add(v, entry(key), "must be a string");
      return -1;
    }
    const std::string s = v->as_string().str;
    for (size_t i = 0; i < choices.size(); ++i)
      if (s == choices[i]) return static_cast<int>(i);
    std::string all;
    for (const auto& c : choices) all += (all.empty() ? "" : ", ") + ("\"" + c + "\"");
    ck_.add(v, entry(key), "= \"" + s + "\": must be one of " + all);
    return -1;
  }
  void boolean(const std::string& key, bool& out) {
    const toml::value* v = find(key);
    if (!v) return;
    if (!v->is_boolean()) ck_.add(v, entry(key), "must be true or false");
    else out = v->as_boolean();
  }
  void text(const std::string& key, std::string& out) {
    const toml::value* v = find(key);
    if (!v) return;
    if (!v->is_string()) ck_.add(v, entry(key), "must be a string");
    else out = v->as_string().str;
  }
  // Every key of the table that no reader asked for is a typo the user should hear about.
  void unknown_keys() {
    if (!t_) return;
    for (const auto& [k, v] : t_->as_table())
      if (!known_.count(k)) ck_.add(&v, entry(k), "unknown entry");
  }
  const toml::value* value() const { return t_; }

 private:
  Checker& ck_;
  std::string name_;
  const toml::value* t_ = nullptr;
  std::set<std::string> known_;
};

constexpr double kInf = INFINITY;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

RecipeError::RecipeError(const std::vector<std::string>& problems)
    : std::runtime_error(join(problems)), problems_(problems) {}

double lens_area(double b, double h) {
  return lens_mean_thickness(b, h, -0.5 * b, 0.5 * b) * b;
}

double lens_thickness(double b, double h, double u) {
  const double s = 0.5 * h;  // sagitta of each circular segment
  const double r = (0.25 * b * b + s * s) / (2.0 * s);
  if (std::fabs(u) >= 0.5 * b) return 0.0;
  return std::max(0.0, 2.0 * (std::sqrt(r * r - u * u) - (r - s)));
}

double lens_mean_thickness(double b, double h, double u0, double u1) {
  // Composite Simpson; the lens is smooth inside, its edge has a finite slope.
  const int n = 400;
  const double du = (u1 - u0) / n;
  double acc = lens_thickness(b, h, u0) + lens_thickness(b, h, u1);
  for (int i = 1; i < n; ++i) acc += (i % 2 ? 4.0 : 2.0) * lens_thickness(b, h, u0 + i * du);
  return acc * du / 3.0 / (u1 - u0);
}

Recipe parse_recipe(const std::string& toml_text, const std::string& name) {
  Checker ck{name, {}};
  toml::value root;
  try {
    std::istringstream is(toml_text);
    root = toml::parse(is, name);
  } catch (const std::exception& e) {
    throw RecipeError({name + ": " + e.what()});
  }
  Recipe r;
  r.text = toml_text;
  const std::set<std::string> tables = {"layer", "weave", "yarn", "contact", "membrane", "relax"};
  if (root.is_table())
    for (const auto& [k, v] : root.as_table())
      if (!tables.count(k)) ck.add(&v, k, "unknown entry (tables: [layer] [weave] [yarn] [contact] [membrane] [relax])");

  {
    Table t(ck, root, "layer");
    t.text("name", r.name);
    t.number("nofail_ring", r.nofail_ring, 0.0, kInf, false, ">= 0 (pitches)");
    t.number("residual_fraction", r.residual_fraction, 0.0, 1.0, false, "in [0, 1]");
    t.number("nominal_areal_density", r.nominal_areal_density, 0.0, kInf, true, "> 0 (kg/m^2)");
    t.unknown_keys();
  }
  const toml::value* at_pitch = nullptr;
  const toml::value* at_yarns = nullptr;
  const toml::value* at_ring = nullptr;
  {
    Table t(ck, root, "weave");
    const int s = t.choice("symmetry", {"quarter", "half", "full"});
    if (s >= 0) r.symmetry = static_cast<Symmetry>(s);
    t.integer("yarns", r.yarns, 2, 100000);
    at_yarns = t.find("yarns");
    t.number("pitch", r.pitch, 0.0, kInf, true, "> 0 (m)");
    at_pitch = t.find("pitch");
    t.integer("elements_per_pitch", r.elements_per_pitch, 2, 1000);
    if (r.elements_per_pitch % 2)
      ck.add(t.find("elements_per_pitch"), t.entry("elements_per_pitch"),
             "= " + std::to_string(r.elements_per_pitch) +
                 ": must be even (a node at every crossing centre and midway between crossings)");
    t.integer("strips", r.strips, 2, 64);
    if (r.strips % 2)
      ck.add(t.find("strips"), t.entry("strips"),
             "= " + std::to_string(r.strips) +
                 ": must be even (the yarn on a symmetry plane keeps half of its strips)");
    const int st = t.choice("strip_thickness", {"area", "centre"});
    if (st >= 0) r.strip_thickness = static_cast<StripThickness>(st);
    t.unknown_keys();
  }
  const toml::value* at_width = nullptr;
  {
    Table t(ck, root, "yarn");
    t.number("width", r.width, 0.0, kInf, true, "> 0 (m)");
    at_width = t.find("width");
    t.number("height", r.height, 0.0, kInf, true, "> 0 (m)");
    t.number("density", r.density, 0.0, kInf, true, "> 0 (kg/m^3)");
    t.number("youngs_modulus", r.youngs_modulus, 0.0, kInf, true, "> 0 (Pa)");
    t.number("poisson", r.poisson, 0.0, 0.5, false, "in [0, 0.5)");
    if (r.poisson >= 0.5) ck.add(t.find("poisson"), t.entry("poisson"), "must be below 0.5");
    const int fl = t.choice("failure_law", {"yarn_elastic_brittle", "plastic_kinematic"});
    if (fl >= 0) r.failure_law = static_cast<FailureLaw>(fl);
    t.number("failure_strain", r.failure_strain, 0.0, 1.0, true, "in (0, 1]");
    t.number("compressive_failure_strain", r.compressive_failure_strain, 0.0, 1.0, false, "in [0, 1] (0: none)");
    t.number("plastic_fs", r.plastic_fs, 0.0, kInf, false, ">= 0 (0: never erodes)");
    if (r.failure_law != FailureLaw::plastic_kinematic && t.find("plastic_fs"))
      ck.add(t.find("plastic_fs"), t.entry("plastic_fs"),
             "only applies to failure_law = \"plastic_kinematic\"");
    if (r.failure_law != FailureLaw::yarn_elastic_brittle && t.find("compressive_failure_strain"))
      ck.add(t.find("compressive_failure_strain"), t.entry("compressive_failure_strain"),
             "only applies to failure_law = \"yarn_elastic_brittle\"");
    if (r.height >= r.width)
      ck.add(t.find("height") ? t.find("height") : t.value(), t.entry("height"),
             "must be below the width (the lens is flat: study Fig. 2b)");
    t.unknown_keys();
  }
  if (r.width > r.pitch)
    ck.add(at_width ? at_width : at_pitch, at_width ? "[yarn] width" : "[weave] pitch",
           "yarn width " + num(r.width) + " m is more than the pitch " + num(r.pitch) +
               " m: neighbouring yarns would overlap");
  {
    Table t(ck, root, "contact");
    t.number("sfs", r.sfs, 0.0, kInf, true, "> 0");
    t.number("friction", r.friction, 0.0, kInf, false, ">= 0");
    t.number("vdc", r.vdc, 0.0, 100.0, false, "in [0, 100] (% critical)");
    // *CONTROL_CONTACT SSTHK of the weave and of every run of the layer (weaver.h).
    t.integer("ssthk", r.ssthk, 0, 1);
    t.unknown_keys();
  }
  const double half_patch = (r.yarns - 0.5) * r.pitch;
  {
    Table t(ck, root, "membrane");
    t.number("extent", r.extent, 0.0, kInf, true, "> 0 (m)");
    if (r.extent <= half_patch * (1 + 1e-9))
      ck.add(t.find("extent") ? t.find("extent") : at_yarns, t.entry("extent"),
             "= " + num(r.extent) + " m: must be beyond the patch edge at " + num(half_patch) +
                 " m ((yarns - 0.5) x pitch)");
    t.number("first_size", r.first_size, 0.0, kInf, false, ">= 0 (m; 0: one pitch)");
    t.number("grading", r.grading, 1.0, 10.0, false, "in [1, 10]");
    t.number("density_ratio", r.density_ratio, 0.0, kInf, true, "> 0");
    t.number("modulus_ratio", r.modulus_ratio, 0.0, kInf, true, "> 0");
    t.number("shear_ratio", r.shear_ratio, 0.0, kInf, true, "> 0");
    t.number("poisson", r.membrane_poisson, -1.0, 0.5, true, "in (-1, 0.5)");
    t.number("thickness", r.membrane_thickness, 0.0, kInf, false, ">= 0 (m; 0: the layer thickness)");
    t.unknown_keys();
  }
  {
    Table t(ck, root, "relax");
    t.number("tolerance", r.tolerance, 0.0, 1.0, true, "in (0, 1]");
    t.number("damping", r.damping, 0.0, kInf, false, ">= 0 (1/s; 0: automatic)");
    t.number("lift_time", r.lift_time, 0.0, kInf, false, ">= 0 (s; 0: automatic)");
    t.number("max_time", r.max_time, 0.0, kInf, false, ">= 0 (s; 0: automatic)");
    t.number("clearance", r.clearance, 1.0, 10.0, false, "in [1, 10]");
    t.number("initial_undulation", r.initial_undulation, 0.0, 1.0, false, "in [0, 1)");
    if (r.initial_undulation >= 1.0)
      ck.add(t.find("initial_undulation"), t.entry("initial_undulation"),
             "must be below 1 (the lift must stretch the yarns)");
    t.number("tssfac", r.tssfac, 0.0, 1.0, true, "in (0, 1]");
    t.number("contact_damping", r.contact_damping, 0.0, 100.0, false, "in [0, 100] (% critical)");
    t.boolean("accept_centre_line_zigzag", r.accept_centre_line_zigzag);
    t.unknown_keys();
  }
  if (r.nofail_ring >= r.yarns - 0.5) {
    at_ring = root.contains("layer") && root.at("layer").contains("nofail_ring")
                  ? &root.at("layer").at("nofail_ring")
                  : nullptr;
    ck.add(at_ring, "[layer] nofail_ring",
           "= " + num(r.nofail_ring) + " pitches covers the whole patch of " +
               std::to_string(r.yarns) + " yarns: nothing could fail");
  }
  if (!ck.errors.empty()) throw RecipeError(ck.errors);
  return r;
}

}  // namespace weft::weave
