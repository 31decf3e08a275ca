#include "extract.h"

#include "csv_table.h"
#include "extract_crater.h"
#include "extract_fabric.h"
#include "../post/h5_states.h"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace weft::gap {

namespace {

using Table = CsvTable;

bool read_csv(const std::string& path, Table& t, std::string& err) {
  try {
    t = read_csv_table(path);
    return true;
  } catch (const std::exception& e) {
    err = e.what();
    return false;
  }
}

// One time series (t, y) from glstat (whole table) or nodout (rows of one node).
bool series(const ObservableDef& o, const std::string& dir, const std::string& file,
            std::vector<double>& t, std::vector<double>& y, std::string& err) {
  Table tab;
  if (!read_csv(dir + "/" + file + ".csv", tab, err)) return false;
  const std::string column = o.text.at("column");
  const int c = tab.col(column), ct = tab.col("time");
  if (c < 0) {
    err = file + ".csv has no column '" + column + "'";
    return false;
  }
  const int cn = tab.col("node_id");
  const bool per_node = file == "nodout";
  const double node = per_node ? o.number.at("node") : 0;
  for (const auto& r : tab.rows) {
    if (per_node && r[cn] != node) continue;
    t.push_back(r[ct]);
    y.push_back(r[c]);
  }
  if (t.empty()) {
    err = per_node ? "nodout.csv has no rows of node " + std::to_string(static_cast<long long>(node))
                   : file + ".csv has no rows";
    return false;
  }
  return true;
}

// Half the range of y over the last `frac` of the time (at least the last two samples): how
// far a late-time value is from settled.
double settle_u(const std::vector<double>& t, const std::vector<double>& y, double frac) {
  const double t0 = t.back() - frac * (t.back() - t.front());
  double lo = y.back(), hi = y.back();
  for (size_t i = 0; i < y.size(); ++i)
    if (t[i] >= t0 || i + 2 >= y.size()) lo = std::min(lo, y[i]), hi = std::max(hi, y[i]);
  return 0.5 * (hi - lo);
}

// ---- d3plot.h5 ----
struct States {
  std::vector<double> x0;                    // [3n]
  std::vector<double> time;                  // per state, ascending
  std::vector<std::vector<double>> x;        // current coordinates per state
};

bool read_dataset(hid_t f, const std::string& name, std::vector<double>& out) {
  if (H5Lexists(f, name.c_str(), H5P_DEFAULT) <= 0) return false;
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (d < 0) return false;
  const hid_t sp = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  out.resize(static_cast<size_t>(n));
  const herr_t rc = H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(sp);
  H5Dclose(d);
  return rc >= 0;
}

bool read_states(const std::string& dir, States& s, std::string& err) {
  const std::string path = dir + "/d3plot.h5";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // a missing file is our message, not HDF5's dump
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    err = "cannot open " + path;
    return false;
  }
  bool ok = read_dataset(f, "/mesh/x0", s.x0);
  const auto names = ok ? weft::post::state_groups(f) : std::vector<std::pair<double, std::string>>{};
  for (const auto& [t, n] : names) {
    std::vector<double> x;
    if (!read_dataset(f, "/states/" + n + "/coordinates", x) || x.size() != s.x0.size()) {
      ok = false;
      break;
    }
    s.time.push_back(t);
    s.x.push_back(std::move(x));
  }
  H5Fclose(f);
  if (!ok || s.x.empty()) {
    err = path + ": no mesh/x0 or no readable state";
    return false;
  }
  return true;
}

// Taylor-rod geometry, rod along z, impact face at the bottom.
struct Rod {
  std::vector<int> surface;                  // nodes on the initial outer surface
  std::map<long long, std::vector<int>> lines;  // surface nodes by initial angle (axial lines)
  std::vector<int> rim;                      // surface nodes of the impact face
  double length0 = 0;
};

Rod rod_of(const States& s) {
  Rod r;
  const size_t n = s.x0.size() / 3;
  double rmax = 0, zmin = 1e300, zmax = -1e300;
  for (size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, std::hypot(s.x0[3 * i], s.x0[3 * i + 1]));
    zmin = std::min(zmin, s.x0[3 * i + 2]);
    zmax = std::max(zmax, s.x0[3 * i + 2]);
  }
  r.length0 = zmax - zmin;
  const double tol = 1e-6 * std::max(rmax, r.length0);
  for (size_t i = 0; i < n; ++i) {
    const double x = s.x0[3 * i], y = s.x0[3 * i + 1];
    if (std::hypot(x, y) < rmax - tol) continue;
    r.surface.push_back(static_cast<int>(i));
    r.lines[std::llround(std::atan2(y, x) * 1e6)].push_back(static_cast<int>(i));
    if (s.x0[3 * i + 2] < zmin + tol) r.rim.push_back(static_cast<int>(i));
  }
  return r;
}

double zmin_of(const std::vector<double>& x) {
  double z = 1e300;
  for (size_t i = 2; i < x.size(); i += 3) z = std::min(z, x[i]);
  return z;
}

// Mean and half-range over the rod's symmetry of a per-line / per-node radius.
Value mean_halfrange(const std::vector<double>& r) {
  Value v;
  if (r.empty()) {
    v.error = "no surface node";
    return v;
  }
  double s = 0, lo = r[0], hi = r[0];
  for (double q : r) s += q, lo = std::min(lo, q), hi = std::max(hi, q);
  v.value = s / static_cast<double>(r.size());
  v.u = 0.5 * (hi - lo);
  return v;
}

// Observable at one state.
Value taylor_at(const std::string& ex, const ObservableDef& o, const Rod& rod,
                const std::vector<double>& x) {
  Value v;
  if (ex == "taylor_final_length") {
    double zmax = -1e300;
    for (size_t i = 2; i < x.size(); i += 3) zmax = std::max(zmax, x[i]);
    v.value = zmax - zmin_of(x);
    return v;
  }
  if (ex == "taylor_foot_diameter") {
    std::vector<double> r;
    for (int i : rod.rim) r.push_back(2 * std::hypot(x[3 * i], x[3 * i + 1]));
    return mean_halfrange(r);
  }
  // width at height: per axial surface line, radius interpolated at z = zmin + h.
  const double h = o.number.count("height") ? o.number.at("height")
                                            : o.number.at("height_fraction") * rod.length0;
  const double z = zmin_of(x) + h;
  std::vector<double> w;
  for (const auto& [angle, nodes] : rod.lines) {
    std::vector<std::pair<double, double>> zr;
    for (int i : nodes) zr.emplace_back(x[3 * i + 2], std::hypot(x[3 * i], x[3 * i + 1]));
    std::sort(zr.begin(), zr.end());
    for (size_t k = 0; k + 1 < zr.size(); ++k)
      if (zr[k].first <= z && z <= zr[k + 1].first) {
        const double dz = zr[k + 1].first - zr[k].first;
        const double a = dz > 0 ? (z - zr[k].first) / dz : 0.0;
        w.push_back(2 * (zr[k].second + a * (zr[k + 1].second - zr[k].second)));
        break;
      }
  }
  if (w.empty()) v.error = "height " + std::to_string(h) + " m is above the deformed rod";
  else v = mean_halfrange(w);
  return v;
}

Value taylor(const ObservableDef& o, const std::string& dir) {
  States s;
  Value v;
  if (!read_states(dir, s, v.error)) return v;
  const Rod rod = rod_of(s);
  v = taylor_at(o.extractor, o, rod, s.x.back());
  if (!v.ok()) return v;
  // Late-time settling over the last 10 % of the run (at least the last two states).
  const double t0 = s.time.back() - 0.1 * (s.time.back() - s.time.front());
  double lo = v.value, hi = v.value;
  for (size_t k = 0; k < s.x.size(); ++k) {
    if (s.time[k] < t0 && k + 2 < s.x.size()) continue;
    const Value q = taylor_at(o.extractor, o, rod, s.x[k]);
    if (q.ok()) lo = std::min(lo, q.value), hi = std::max(hi, q.value);
  }
  v.u = std::hypot(v.u, 0.5 * (hi - lo));
  return v;
}

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

}  // namespace

const std::vector<std::string>& extractor_names() {
  static const std::vector<std::string> n = {
      "taylor_final_length", "taylor_foot_diameter", "taylor_width_at_height", "glstat_final",
      "glstat_max",          "glstat_min",           "nodout_final",           "nodout_max",
      "nodout_min",          "time_when",            "lead_crater",            "lead_remains",
      "fabric_broken_yarns", "fabric_first_break_time", "fabric_perforation_time", "perforated",
      "projectile_residual_velocity", "fabric_deflection_at", "fabric_yarn_break_time",
      "fabric_yarn_break_group", "fabric_layers_perforated"};
  return n;
}

void check_observable(const ObservableDef& o, std::vector<std::string>& errors) {
  const std::string entry = "observable '" + o.name + "'";
  const auto& n = extractor_names();
  if (std::find(n.begin(), n.end(), o.extractor) == n.end()) {
    std::string list;
    for (const auto& k : n) list += (list.empty() ? "" : ", ") + k;
    errors.push_back(entry + ": extractor '" + o.extractor + "' unknown (" + list + ")");
    return;
  }
  auto need_num = [&](const char* k) {
    if (!o.number.count(k)) errors.push_back(entry + ": " + o.extractor + " needs " + k + " (a number)");
  };
  auto need_text = [&](const char* k) {
    if (!o.text.count(k)) errors.push_back(entry + ": " + o.extractor + " needs " + k + " (a string)");
  };
  if (is_crater_extractor(o.extractor)) return check_crater_observable(o, errors);  // extract_crater.cpp
  if (is_fabric_extractor(o.extractor)) return check_fabric_observable(o, errors);  // extract_fabric.cpp
  std::vector<std::string> allowed;
  if (o.extractor == "taylor_width_at_height") {
    if (o.number.count("height") == o.number.count("height_fraction"))
      errors.push_back(entry + ": taylor_width_at_height needs exactly one of height, height_fraction");
    allowed = {"height", "height_fraction"};
  } else if (starts_with(o.extractor, "glstat_")) {
    need_text("column");
    allowed = {"column"};
  } else if (starts_with(o.extractor, "nodout_")) {
    need_text("column");
    need_num("node");
    allowed = {"column", "node"};
  } else if (o.extractor == "time_when") {
    need_text("file");
    need_text("column");
    need_num("value");
    if (o.text.count("file") && o.text.at("file") != "glstat" && o.text.at("file") != "nodout")
      errors.push_back(entry + ": time_when file = '" + o.text.at("file") + "': glstat or nodout");
    if (o.text.count("file") && o.text.at("file") == "nodout") need_num("node");
    allowed = {"file", "column", "value", "node"};
  }
  for (const auto& [k, v] : o.number)
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      errors.push_back(entry + ": option '" + k + "' is not one of " + o.extractor + "'s");
  for (const auto& [k, v] : o.text)
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      errors.push_back(entry + ": option '" + k + "' is not one of " + o.extractor + "'s");
}

std::string extractor_key(const ObservableDef& o) {
  std::ostringstream s;
  s.precision(17);
  s << o.extractor;
  for (const auto& [k, v] : o.number) s << ";" << k << "=" << v;
  for (const auto& [k, v] : o.text) s << ";" << k << "=" << v;
  return s.str();
}

Value extract(const ObservableDef& o, const std::string& dir) {
  if (starts_with(o.extractor, "taylor_")) return taylor(o, dir);
  if (is_crater_extractor(o.extractor)) return extract_crater(o, dir);
  if (is_fabric_extractor(o.extractor)) return extract_fabric(o, dir);
  Value v;
  std::vector<double> t, y;
  const std::string file = o.extractor == "time_when" ? o.text.at("file")
                           : starts_with(o.extractor, "glstat_") ? "glstat" : "nodout";
  if (!series(o, dir, file, t, y, v.error)) return v;
  const std::string kind = o.extractor.substr(o.extractor.find('_') + 1);
  if (o.extractor == "time_when") {
    // First crossing of the level, linearly interpolated; half a sample spacing bounds the
    // error of the interpolation for a smooth history.
    const double level = o.number.at("value");
    for (size_t i = 1; i < y.size(); ++i) {
      const double a = y[i - 1] - level, b = y[i] - level;
      if (a == 0.0 || a * b < 0 || b == 0.0) {
        const double f = a == b ? 0.0 : a / (a - b);
        v.value = t[i - 1] + f * (t[i] - t[i - 1]);
        v.u = 0.5 * (t[i] - t[i - 1]);
        return v;
      }
    }
    v.error = o.text.at("column") + " never reaches " + std::to_string(level);
    return v;
  }
  if (kind == "final") {
    v.value = y.back();
    v.u = settle_u(t, y, 0.05);
    return v;
  }
  // Extremum of sampled data: the true peak lies between the neighbouring samples; half the
  // larger step to a neighbour bounds how far it can be from the sampled one.
  const bool mx = kind == "max";
  size_t k = 0;
  for (size_t i = 1; i < y.size(); ++i)
    if (mx ? y[i] > y[k] : y[i] < y[k]) k = i;
  v.value = y[k];
  double d = 0;
  if (k > 0) d = std::max(d, std::abs(y[k] - y[k - 1]));
  if (k + 1 < y.size()) d = std::max(d, std::abs(y[k] - y[k + 1]));
  v.u = 0.5 * d;
  return v;
}

}  // namespace weft::gap
