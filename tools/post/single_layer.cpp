// Single-layer impact summary. Definitions (weft's reading of the study's Fig. 14, which gives
// the quantities but not how they were measured):
//   - bullet velocity v(t) = -p_z / m of the bullet part (matsum z momentum; m = p0^2 / (2 KE0)
//     from the first row, exact for the uniform initial velocity), positive towards the fabric;
//     displacement = integral of v dt (trapezoidal over the matsum rows);
//   - ti: the first yarn break (cut through, broken_yarns.h); tp: the break of the last yarn to
//     break (the end of the fabric failure, the study's "full perforation"); the first eroded
//     yarn element is reported too (t_first_yarn_erosion);
//   - z(t): the fabric's transverse deflection = the largest -u_z of a node of a live yarn
//     element (roles yarn / yarn_nofail), from the d3plot states, linear between the two
//     states around t (the deck writes a state every 1 us: the bullet moves 0.3 mm in one);
//     zi = z(ti), zp = z(tp);
//   - epmax: the largest effective plastic strain of a live bullet element in the last state,
//     located by the element's centroid in the initial geometry: distance from the axis r0 (and
//     r0 / R, R the bullet radius) and height above the nose tip h0;
//   - perforated: in some state the whole bullet (its highest node) lies below the lowest node
//     of the yarns not broken at that time: it has passed the fabric that still holds (broken
//     yarn ends dragged along do not count); t_through is the first such state's time.
//     t_release (information only): when the bullet-fabric contact force (rcforc) last fell
//     below 1 % of its peak, if it stays there (broken ends sliding on the bullet keep it up);
//   - energy absorbed: the bullet's kinetic energy lost (whole bullet: x symmetry_factor), and
//     where it went (bullet internal energy, fabric parts internal + kinetic + eroded, sliding).
#include "single_layer.h"
#include "single_layer_svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "broken_yarns.h"
#include "fabric_png_run.h"
#include "h5_read.h"

namespace weft::post {

namespace {

using nlohmann::json;

struct Table {
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name, const std::string& path) const {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == name) return static_cast<int>(i);
    throw std::runtime_error(path + ": no column " + name);
  }
};

Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Table t;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ":1: empty file");
  size_t a = 0;
  for (size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) t.cols.push_back(line.substr(a, b - a));
  t.cols.push_back(line.substr(a));
  int ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    std::vector<double> r;
    a = 0;
    for (;;) {
      const size_t b = line.find(',', a);
      const std::string f = line.substr(a, b == std::string::npos ? std::string::npos : b - a);
      try {
        r.push_back(std::stod(f));
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(ln) + ": not a number: '" + f + "'");
      }
      if (b == std::string::npos) break;
      a = b + 1;
    }
    if (r.size() != t.cols.size())
      throw std::runtime_error(path + ":" + std::to_string(ln) + ": " + std::to_string(r.size()) +
                               " values for " + std::to_string(t.cols.size()) + " columns");
    t.rows.push_back(std::move(r));
  }
  return t;
}

double interp(const std::vector<double>& t, const std::vector<double>& y, double at) {
  if (t.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (at <= t.front()) return y.front();
  if (at >= t.back()) return y.back();
  const size_t k = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), at) - t.begin());
  const double w = (at - t[k - 1]) / (t[k] - t[k - 1]);
  return y[k - 1] + w * (y[k] - y[k - 1]);
}

json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

json summarize_single_layer(const SingleLayerOptions& o) {
  const std::string dir = o.run_dir;
  const double S = o.symmetry_factor;
  // Parts of the layer by role.
  std::set<int64_t> yarn_parts, layer_parts;
  if (!o.layer.contains("parts")) throw std::runtime_error("layer metadata: no \"parts\"");
  for (const auto& p : o.layer["parts"]) {
    const std::string role = p.value("role", "");
    const int64_t id = p.at("id").get<int64_t>();
    layer_parts.insert(id);
    if (role == "yarn" || role == "yarn_nofail") yarn_parts.insert(id);
  }
  if (yarn_parts.empty()) throw std::runtime_error("layer metadata: no part with role yarn");
  if (layer_parts.count(o.bullet_part))
    throw std::runtime_error("bullet part " + std::to_string(o.bullet_part) + " is a part of the layer");

  // ---- bullet history from matsum
  const std::string msp = dir + "/matsum.csv";
  const Table ms = read_table(msp);
  const int c_t = ms.col("time", msp), c_p = ms.col("part_id", msp), c_ke = ms.col("kinetic_energy", msp),
            c_ie = ms.col("internal_energy", msp), c_pz = ms.col("z_momentum", msp),
            c_hg = ms.col("hourglass_energy", msp), c_eie = ms.col("eroded_internal_energy", msp),
            c_ehg = ms.col("eroded_hourglass_energy", msp);
  std::vector<double> tb, pz, keb, ieb;
  std::map<int64_t, std::vector<double>> last_row;
  for (const auto& r : ms.rows) {
    const int64_t pid = static_cast<int64_t>(r[c_p]);
    last_row[pid] = r;
    if (pid != o.bullet_part) continue;
    tb.push_back(r[c_t]);
    pz.push_back(r[c_pz]);
    keb.push_back(r[c_ke]);
    ieb.push_back(r[c_ie]);
  }
  if (tb.size() < 2)
    throw std::runtime_error(msp + ": fewer than 2 rows for the bullet part " + std::to_string(o.bullet_part));
  if (!(keb[0] > 0.0)) throw std::runtime_error(msp + ": the bullet has no initial kinetic energy");
  const double mass = pz[0] * pz[0] / (2.0 * keb[0]);
  std::vector<double> vel(tb.size()), disp(tb.size(), 0.0);
  for (size_t i = 0; i < tb.size(); ++i) vel[i] = -pz[i] / mass;
  for (size_t i = 1; i < tb.size(); ++i) disp[i] = disp[i - 1] + 0.5 * (vel[i] + vel[i - 1]) * (tb[i] - tb[i - 1]);
  {
    std::ofstream pc(dir + "/projectile.csv");
    if (!pc) throw std::runtime_error(dir + "/projectile.csv: cannot write");
    pc << "time,velocity,displacement,kinetic_energy,internal_energy\n";
    char b[160];
    for (size_t i = 0; i < tb.size(); ++i) {
      std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g,%.9g,%.9g\n", tb[i], vel[i], disp[i], S * keb[i], S * ieb[i]);
      pc << b;
    }
  }

  // ---- broken yarns
  const auto events = read_erosion_csv(dir + "/erosion.csv");
  const auto yarn_of = yarn_map(o.layer);
  // Stations (cross-sections) of each yarn from the initial geometry of d3plot.h5's mesh.
  const H5 h(dir + "/d3plot.h5");
  const auto x0 = h.read<double>("/mesh/x0", H5T_NATIVE_DOUBLE);
  const auto sh_conn = h.read<int32_t>("/mesh/shell/connectivity", H5T_NATIVE_INT32);
  const auto sh_part = h.read<int64_t>("/mesh/shell/part_ids", H5T_NATIVE_INT64);
  const auto sh_id = h.read<int64_t>("/mesh/shell/element_ids", H5T_NATIVE_INT64);
  const auto geo = yarn_element_geometry(yarn_of, x0, sh_conn, sh_id);
  const StationMap stations = stations_from_geometry(yarn_of, geo);
  const auto breaks = yarn_breaks(events, yarn_of, stations);
  const auto damaged = damaged_yarns(events, yarn_of, stations);
  double t_first_erosion = std::numeric_limits<double>::quiet_NaN();
  for (const auto& e : events)
    if (yarn_of.count(e.element) && !(e.t >= t_first_erosion)) t_first_erosion = e.t;
  const std::string seq = sequence_string(breaks, o.window);
  double ti = std::numeric_limits<double>::quiet_NaN(), tp = ti;
  if (!breaks.empty()) {
    ti = breaks.front().t;
    tp = breaks.back().t;
  }
  int64_t eroded_yarn_elements = 0, eroded_bullet = 0;
  std::map<std::string, int64_t> criteria;
  for (const auto& e : events) {
    if (yarn_parts.count(e.part)) ++eroded_yarn_elements;
    if (e.part == o.bullet_part) ++eroded_bullet;
    criteria[e.criterion]++;
  }

  // ---- perforation from the contact force (or the deceleration)
  std::vector<double> tf, ff;
  if (o.bullet_contact != 0) {
    const std::string rp = dir + "/rcforc.csv";
    const Table rc = read_table(rp);
    const int r_t = rc.col("time", rp), r_id = rc.col("contact_id", rp), r_x = rc.col("x_force", rp),
              r_y = rc.col("y_force", rp), r_z = rc.col("z_force", rp);
    for (const auto& r : rc.rows)
      if (static_cast<int64_t>(r[r_id]) == o.bullet_contact) {
        tf.push_back(r[r_t]);
        ff.push_back(std::sqrt(r[r_x] * r[r_x] + r[r_y] * r[r_y] + r[r_z] * r[r_z]));
      }
    if (tf.empty())
      throw std::runtime_error(rp + ": no rows of contact " + std::to_string(o.bullet_contact));
  } else {
    for (size_t i = 1; i < tb.size(); ++i) {
      tf.push_back(tb[i]);
      ff.push_back(std::abs(vel[i] - vel[i - 1]) / std::max(1e-30, tb[i] - tb[i - 1]));
    }
  }
  const double fmax = *std::max_element(ff.begin(), ff.end());
  double t_release = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = ff.size(); i-- > 0;)
    if (ff[i] > 0.01 * fmax) {
      if (i + 1 < ff.size()) t_release = tf[i + 1];
      break;
    }
  const double t_end = tb.back();

  // ---- d3plot: deflection history and the bullet's plastic strain
  const auto st = h.states();
  if (st.empty()) throw std::runtime_error(h.path + ": no states");
  std::map<std::string, double> broke_at;
  for (const auto& b : breaks) broke_at[b.yarn] = b.t;
  // Nodes of the bullet (for its highest point).
  std::vector<int32_t> bullet_nodes;
  if (h.has("/mesh/solid/part_ids")) {
    const auto c = h.read<int32_t>("/mesh/solid/connectivity", H5T_NATIVE_INT32);
    const auto p = h.read<int64_t>("/mesh/solid/part_ids", H5T_NATIVE_INT64);
    for (size_t e = 0; e < p.size(); ++e)
      if (p[e] == o.bullet_part)
        for (int k = 0; k < 8; ++k) bullet_nodes.push_back(c[8 * e + k]);
    std::sort(bullet_nodes.begin(), bullet_nodes.end());
    bullet_nodes.erase(std::unique(bullet_nodes.begin(), bullet_nodes.end()), bullet_nodes.end());
  }
  if (bullet_nodes.empty())
    throw std::runtime_error(h.path + ": no solid element of the bullet part " + std::to_string(o.bullet_part));
  std::vector<double> tz, zz;
  double t_through = std::numeric_limits<double>::quiet_NaN();
  // Yarn strain per state (issue 11: which family carries the load): an element's along-yarn
  // strain is the stretch of its centre line along the yarn (the edge pair more nearly parallel
  // to x for a warp, y for a weft, in the initial geometry, gives the direction) minus 1, the
  // strain its one integration point sees; the mean stretch of the two along-yarn edges is kept
  // beside it: it exceeds the centre line's where the element is twisted (nodes alternately up
  // and down), a mode the 1-point membrane does not resist. A cross-section's strain is the mean
  // over its live elements (strips); a yarn's is the largest over its cross-sections (the
  // strips' own strains differ across the yarn: an edge strip can hinge alone).
  struct StrainEl {
    size_t e;
    int yarn;
    int64_t station;
    std::array<int32_t, 4> ends;  // edge 1 (ends[0], ends[1]), edge 2 (ends[2], ends[3])
    double l1, l2, lc;  // initial edge lengths, initial centre-line length
  };
  std::vector<std::string> yarn_names;
  std::map<std::string, int> yarn_index;
  std::vector<StrainEl> strain_els;
  // Length of the element's centre line along the yarn: from the middle of its across-yarn edge
  // at one end to the middle of the other (ends[0], ends[2] lie at one end).
  auto centre_len = [](const std::vector<double>& X, const std::array<int32_t, 4>& n) {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double m0 = 0.5 * (X[3 * static_cast<size_t>(n[0]) + k] + X[3 * static_cast<size_t>(n[2]) + k]);
      const double m1 = 0.5 * (X[3 * static_cast<size_t>(n[1]) + k] + X[3 * static_cast<size_t>(n[3]) + k]);
      d2 += (m1 - m0) * (m1 - m0);
    }
    return std::sqrt(d2);
  };
  for (size_t e = 0; e < sh_id.size(); ++e) {
    auto y = yarn_of.find(sh_id[e]);
    if (y == yarn_of.end()) continue;
    auto sit = stations.find(sh_id[e]);
    if (sit == stations.end()) continue;
    const int ax = y->second.size() > 1 && y->second[1] == 'f' ? 1 : 0;
    const int32_t* c = &sh_conn[4 * e];
    auto len = [&](int32_t a, int32_t b, double* along) {
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double d = x0[3 * static_cast<size_t>(b) + k] - x0[3 * static_cast<size_t>(a) + k];
        d2 += d * d;
        if (k == ax) *along = std::abs(d);
      }
      return std::sqrt(d2);
    };
    double a01 = 0, a32 = 0, a12 = 0, a03 = 0;
    const double l01 = len(c[0], c[1], &a01), l32 = len(c[3], c[2], &a32);
    const double l12 = len(c[1], c[2], &a12), l03 = len(c[0], c[3], &a03);
    if (!(l01 > 0 && l32 > 0 && l12 > 0 && l03 > 0)) continue;  // degenerate (triangle): skipped
    if (!yarn_index.count(y->second)) {
      yarn_index[y->second] = static_cast<int>(yarn_names.size());
      yarn_names.push_back(y->second);
    }
    StrainEl se0{e, yarn_index[y->second], sit->second, {c[0], c[1], c[3], c[2]}, l01, l32, 0.0};
    if (a12 / l12 + a03 / l03 > a01 / l01 + a32 / l32) se0 = {e, se0.yarn, se0.station, {c[1], c[2], c[0], c[3]}, l12, l03, 0.0};
    se0.lc = centre_len(x0, se0.ends);
    if (!(se0.lc > 0)) continue;
    strain_els.push_back(se0);
  }
  json ystrain = json::object();  // yarn -> [largest cross-section mean strain per state]
  json ydefl = json::object();    // yarn -> [largest -u_z of its live elements' nodes per state]
  json yedge = json::object();    // the same with the mean stretch of the two along-yarn edges
  for (const auto& n : yarn_names) ystrain[n] = json::array(), ydefl[n] = json::array(), yedge[n] = json::array();
  for (const auto& [t, g] : st) {
    const auto u = h.read<double>(g + "/displacement", H5T_NATIVE_DOUBLE);
    const auto x = h.read<double>(g + "/coordinates", H5T_NATIVE_DOUBLE);
    const auto alive = h.read<uint8_t>(g + "/shell/alive", H5T_NATIVE_UINT8);
    const auto [z, z_intact] = fabric_state(t, alive, x, u, sh_conn, sh_part, sh_id, yarn_parts, yarn_of, broke_at);
    double z_top = -std::numeric_limits<double>::infinity();
    for (int32_t n : bullet_nodes) z_top = std::max(z_top, x[3 * static_cast<size_t>(n) + 2]);
    if (!std::isfinite(t_through) && z_top < z_intact) t_through = t;
    tz.push_back(t);
    zz.push_back(z);
    std::map<std::pair<int, int64_t>, std::pair<double, int>> xs, xe;
    for (const auto& se : strain_els) {
      if (!alive[se.e]) continue;
      auto d = [&](int32_t a, int32_t b) {
        double d2 = 0.0;
        for (int k = 0; k < 3; ++k) {
          const double v = x[3 * static_cast<size_t>(b) + k] - x[3 * static_cast<size_t>(a) + k];
          d2 += v * v;
        }
        return std::sqrt(d2);
      };
      const double eps_edge = 0.5 * (d(se.ends[0], se.ends[1]) / se.l1 + d(se.ends[2], se.ends[3]) / se.l2) - 1.0;
      const double eps = centre_len(x, se.ends) / se.lc - 1.0;
      auto& acc = xs[{se.yarn, se.station}];
      acc.first += eps;
      acc.second += 1;
      auto& ae = xe[{se.yarn, se.station}];
      ae.first += eps_edge;
      ae.second += 1;
    }
    std::vector<double> ymax(yarn_names.size(), 0.0), emax(yarn_names.size(), 0.0), zmax(yarn_names.size(), 0.0);
    for (const auto& [k, v] : xs) ymax[k.first] = std::max(ymax[k.first], v.first / v.second);
    for (const auto& [k, v] : xe) emax[k.first] = std::max(emax[k.first], v.first / v.second);
    for (const auto& se : strain_els)
      if (alive[se.e])
        for (int k = 0; k < 4; ++k)
          zmax[se.yarn] = std::max(zmax[se.yarn], -u[3 * static_cast<size_t>(se.ends[k]) + 2]);
    for (size_t i = 0; i < yarn_names.size(); ++i) {
      // A cut yarn's loose ends (elements hanging off eroded neighbours) say nothing: null.
      auto bk = broke_at.find(yarn_names[i]);
      const bool cut = bk != broke_at.end() && bk->second <= t;
      ystrain[yarn_names[i]].push_back(cut ? json(nullptr) : json(ymax[i]));
      yedge[yarn_names[i]].push_back(cut ? json(nullptr) : json(emax[i]));
      ydefl[yarn_names[i]].push_back(cut ? json(nullptr) : json(zmax[i]));
    }
  }
  const bool perforated = std::isfinite(t_through);
  json ep = json::object();
  double epmax = std::numeric_limits<double>::quiet_NaN();
  if (h.has("/mesh/solid/part_ids")) {
    const auto so_conn = h.read<int32_t>("/mesh/solid/connectivity", H5T_NATIVE_INT32);
    const auto so_part = h.read<int64_t>("/mesh/solid/part_ids", H5T_NATIVE_INT64);
    const auto so_id = h.read<int64_t>("/mesh/solid/element_ids", H5T_NATIVE_INT64);
    const auto eps = h.read<double>(st.back().second + "/solid/eps_p", H5T_NATIVE_DOUBLE);
    const auto alive = h.read<uint8_t>(st.back().second + "/solid/alive", H5T_NATIVE_UINT8);
    double zmin = std::numeric_limits<double>::infinity(), rmax = 0.0;
    int64_t best = -1;
    for (size_t e = 0; e < so_part.size(); ++e) {
      if (so_part[e] != o.bullet_part) continue;
      for (int k = 0; k < 8; ++k) {
        const double* p = &x0[3 * static_cast<size_t>(so_conn[8 * e + k])];
        zmin = std::min(zmin, p[2]);
        rmax = std::max(rmax, std::hypot(p[0], p[1]));
      }
      if (alive[e] && (best < 0 || eps[e] > eps[best])) best = static_cast<int64_t>(e);
    }
    if (best >= 0) {
      double c[3] = {0, 0, 0};
      for (int k = 0; k < 8; ++k)
        for (int d = 0; d < 3; ++d) c[d] += x0[3 * static_cast<size_t>(so_conn[8 * best + k]) + d] / 8.0;
      epmax = eps[best];
      const double r0 = std::hypot(c[0], c[1]);
      ep = {{"value", epmax}, {"element", so_id[best]}, {"r0", r0}, {"r0_over_R", rmax > 0 ? r0 / rmax : 0.0},
            {"h0_above_tip", c[2] - zmin}, {"state_time", st.back().first}};
    }
  }
  if (!std::isfinite(epmax)) throw std::runtime_error(h.path + ": no live element of the bullet part " +
                                                      std::to_string(o.bullet_part));

  // ---- energies at the end (whole model: x S)
  const std::string gp = dir + "/glstat.csv";
  const Table gl = read_table(gp);
  const int g_ratio = gl.col("energy_ratio", gp), g_err = gl.col("energy_error", gp),
            g_sl = gl.col("sliding_interface_energy", gp), g_t = gl.col("time", gp);
  double rmin = 1e300, rmax = -1e300, emax = 0.0;
  for (const auto& r : gl.rows) {
    rmin = std::min(rmin, r[g_ratio]);
    rmax = std::max(rmax, r[g_ratio]);
    emax = std::max(emax, std::abs(r[g_err]));
  }
  double fabric = 0.0;
  for (int64_t pid : layer_parts) {
    auto it = last_row.find(pid);
    if (it == last_row.end()) continue;
    const auto& r = it->second;
    fabric += r[c_ie] + r[c_ke] + r[c_hg] + r[c_eie] + r[c_ehg];
  }
  const double ke0 = S * keb.front(), ke1 = S * keb.back();

  json s;
  s["fsk"] = o.fsk >= 0 ? json(o.fsk) : json(nullptr);
  s["run_dir"] = dir;
  s["end_time"] = t_end;
  s["bullet"] = {{"mass_whole", S * mass}, {"v0", vel.front()}, {"v_end", vel.back()},
                 {"displacement_end", disp.back()}, {"epmax", ep}, {"eroded_elements", eroded_bullet}};
  s["broken_yarns"] = {{"sequence", seq}, {"count", breaks.size()}, {"window", o.window},
                       {"definition", "a yarn breaks when one of its cross-sections (stations) has all its elements eroded; breaks within window of the first of a group are simultaneous"}};
  json dj = json::object();
  for (const auto& [k, n] : damaged) dj[k] = n;
  s["broken_yarns"]["damaged_not_cut"] = dj;
  s["t_first_yarn_erosion"] = num_or_null(t_first_erosion);
  json bl = json::array();
  for (const auto& b : breaks)
    bl.push_back({{"yarn", b.yarn}, {"t", b.t}, {"cut_by_element", b.element}, {"eroded_elements", b.eroded},
                  {"first_erosion", b.first_erosion}});
  s["broken_yarns"]["breaks"] = bl;
  s["ti"] = num_or_null(ti);
  s["tp"] = num_or_null(tp);
  s["zi"] = std::isfinite(ti) ? json(interp(tz, zz, ti)) : json(nullptr);
  s["zp"] = std::isfinite(tp) ? json(interp(tz, zz, tp)) : json(nullptr);
  s["z_max"] = *std::max_element(zz.begin(), zz.end());
  s["state_interval"] = tz.size() > 1 ? (tz.back() - tz.front()) / static_cast<double>(tz.size() - 1) : 0.0;
  s["perforated"] = perforated;
  s["t_release"] = num_or_null(t_release);
  s["t_through"] = num_or_null(t_through);
  s["residual_velocity"] = vel.back();
  s["energy"] = {{"bullet_ke0", ke0}, {"bullet_ke_end", ke1}, {"absorbed", ke0 - ke1},
                 {"bullet_internal_end", S * ieb.back()}, {"fabric_end", S * fabric},
                 {"sliding_end", S * gl.rows.back()[g_sl]}, {"energy_ratio_end", gl.rows.back()[g_ratio]},
                 {"energy_ratio_min", rmin}, {"energy_ratio_max", rmax}, {"energy_error_abs_max", emax},
                 {"glstat_end_time", gl.rows.back()[g_t]}};
  s["yarn_strain"] = {{"t", tz}, {"max_cross_section_mean", ystrain}, {"max_cross_section_mean_edges", yedge}, {"max_deflection", ydefl},
                      {"definition", "per state, the largest over a yarn's cross-sections of the mean over its live elements of the stretch of the element's centre line along the yarn (what the 1-point element's material sees), minus 1; _edges: the same with the mean stretch of the element's two along-yarn edges, which also sees the twist (out-of-plane hourglass) mode the 1-point membrane does not resist; null once the yarn is cut"}};
  s["eroded_yarn_elements"] = eroded_yarn_elements;
  json cj = json::object();
  for (const auto& [k, n] : criteria) cj[k] = n;
  s["erosion_criteria"] = cj;
  // The study's row for this FSk, if any.
  if (o.study.is_object() && o.fsk >= 0 && o.study.contains("cases")) {
    for (const auto& c : o.study["cases"])
      if (std::abs(c.at("fsk").get<double>() - o.fsk) < 1e-9) s["study"] = c;
  }
  // The bullet velocity history as a chart beside projectile.csv, ti and tp marked.
  {
    VelocityCurve c;
    c.t = tb;
    c.v = vel;
    c.ti = std::isfinite(ti) ? ti : -1.0;
    c.tp = std::isfinite(tp) ? tp : -1.0;
    c.label = (o.fsk >= 0 ? "FSk " + std::to_string(o.fsk).substr(0, 4) + ": " : std::string()) + seq;
    std::ofstream sv(dir + "/projectile.svg");
    if (!sv) throw std::runtime_error(dir + "/projectile.svg: cannot write");
    sv << velocity_svg({c}, "Bullet velocity, single layer (" + dir.substr(dir.find_last_of('/') + 1) + ")");
    // The PNG pictures (fabric_png_run.h): broken-yarn pattern, deformed fabric at ti and tp,
    // the velocity chart.
    if (o.figures) {
      SingleLayerFigures fig{dir, yarn_of, o.bullet_part, broke_at, c.ti, c.tp, o.pattern_time, c};
      fig.view_az = o.view_az;
      fig.view_el = o.view_el;
      fig.quarter = o.symmetry_factor == 4.0;  // a half model (2) is drawn as it is
      fig.velocity.label = seq.empty() ? std::string("no yarn broken") : seq;
      s["figures"] = write_single_layer_figures(fig);
    }
  }
  return s;
}

std::string format_summary(const json& s) {
  std::string out;
  char b[256];
  const json st = s.contains("study") ? s["study"] : json();
  auto num = [](const json& j, const char* k, double scale) {
    return j.is_object() && j.contains(k) && j[k].is_number() ? j[k].get<double>() * scale
                                                              : std::numeric_limits<double>::quiet_NaN();
  };
  auto row = [&](const char* name, const char* unit, double w, double ref, const char* fmt) {
    char a[32], r[32];
    std::isfinite(w) ? std::snprintf(a, sizeof a, fmt, w) : std::snprintf(a, sizeof a, "-");
    std::isfinite(ref) ? std::snprintf(r, sizeof r, fmt, ref) : std::snprintf(r, sizeof r, "-");
    std::snprintf(b, sizeof b, "  %-28s %-6s %14s %14s\n", name, unit, a, r);
    out += b;
  };
  std::snprintf(b, sizeof b, "single layer, FSk = %s (run %s, to %.4g us)\n",
                s["fsk"].is_number() ? std::to_string(s["fsk"].get<double>()).substr(0, 4).c_str() : "?",
                s["run_dir"].get<std::string>().c_str(), s["end_time"].get<double>() * 1e6);
  out += b;
  std::snprintf(b, sizeof b, "  %-28s %-6s %14s %14s\n", "", "", "weft", "study");
  out += b;
  const std::string seq = s["broken_yarns"]["sequence"];
  out += "  broken-yarn sequence: weft  " + (seq.empty() ? std::string("(none)") : seq) + "\n";
  if (st.is_object() && st.contains("sequence"))
    out += "                        study " + st["sequence"].get<std::string>() + "\n";
  row("broken yarns (quarter)", "", s["broken_yarns"]["count"].get<double>(), num(st, "broken", 1), "%.0f");
  if (!s["broken_yarns"]["damaged_not_cut"].empty()) {
    std::string d;
    for (const auto& [k, n] : s["broken_yarns"]["damaged_not_cut"].items())
      d += (d.empty() ? "" : ", ") + k + " (" + std::to_string(n.get<int64_t>()) + ")";
    out += "  damaged, not cut (eroded elements): " + d + "\n";
  }
  if (s["t_first_yarn_erosion"].is_number()) {
    std::snprintf(b, sizeof b, "  first eroded yarn element at %.2f us\n", s["t_first_yarn_erosion"].get<double>() * 1e6);
    out += b;
  }
  auto jnum = [](const json& j) { return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN(); };
  row("ti failure initiation", "us", jnum(s["ti"]) * 1e6, num(st, "ti", 1e6), "%.2f");
  // The study calls tp "full perforation"; here it is the last yarn break, which can come without
  // the bullet getting through (the "perforated" line says whether it did).
  row("tp last yarn break", "us", jnum(s["tp"]) * 1e6, num(st, "tp", 1e6), "%.2f");
  row("zi deflection at ti", "mm", jnum(s["zi"]) * 1e3, num(st, "zi", 1e3), "%.2f");
  row("zp deflection at tp", "mm", jnum(s["zp"]) * 1e3, num(st, "zp", 1e3), "%.2f");
  const json& ep = s["bullet"]["epmax"];
  row("bullet epmax", "", jnum(ep["value"]), num(st, "epmax", 1), "%.3f");
  std::snprintf(b, sizeof b, "  %-28s        at r0 = %.2f mm (%.2f R) from the axis, %.2f mm above the tip\n", "",
                jnum(ep["r0"]) * 1e3, jnum(ep["r0_over_R"]), jnum(ep["h0_above_tip"]) * 1e3);
  out += b;
  row("residual velocity", "m/s", s["residual_velocity"].get<double>(), std::numeric_limits<double>::quiet_NaN(), "%.1f");
  row("energy absorbed (whole)", "J", s["energy"]["absorbed"].get<double>(), std::numeric_limits<double>::quiet_NaN(), "%.3f");
  // Yarn strain of the central yarns (largest cross-section mean, %) at every 10 us.
  if (s.contains("yarn_strain")) {
    const auto& ys = s["yarn_strain"];
    const auto& ts = ys["t"];
    const auto& m = ys["max_cross_section_mean"];
    std::string hdr = "  yarn strain % (largest cross-section mean, element centre lines) at t us:";
    std::vector<size_t> pick;
    for (double want = 10e-6; !ts.empty() && want <= ts.back().get<double>() + 1e-9; want += 10e-6) {
      size_t best = 0;
      for (size_t i = 0; i < ts.size(); ++i)
        if (std::abs(ts[i].get<double>() - want) < std::abs(ts[best].get<double>() - want)) best = i;
      pick.push_back(best);
    }
    for (size_t i : pick) {
      std::snprintf(b, sizeof b, " %6.1f", ts[i].get<double>() * 1e6);
      hdr += b;
    }
    out += hdr + "\n";
    for (const char* fam : {"Wp", "Wf"})
      for (int k = 0; k < 4; ++k) {
        const std::string n = fam + std::to_string(k);
        if (!m.contains(n)) continue;
        std::snprintf(b, sizeof b, "    %-4s", n.c_str());
        std::string line = b;
        for (size_t i : pick) {
          if (m[n][i].is_number()) std::snprintf(b, sizeof b, " %6.2f", m[n][i].get<double>() * 100.0);
          else std::snprintf(b, sizeof b, " %6s", "cut");
          line += b;
        }
        out += line + "\n";
      }
    if (ys.contains("max_deflection")) {
      out += "  yarn deflection mm (largest -u_z of its live nodes) at the same times:\n";
      const auto& dz = ys["max_deflection"];
      for (const char* n : {"Wp0", "Wf0", "Wp1", "Wf1"}) {
        if (!dz.contains(n)) continue;
        std::snprintf(b, sizeof b, "    %-4s", n);
        std::string line = b;
        for (size_t i : pick) {
          if (dz[n][i].is_number()) std::snprintf(b, sizeof b, " %6.2f", dz[n][i].get<double>() * 1e3);
          else std::snprintf(b, sizeof b, " %6s", "cut");
          line += b;
        }
        out += line + "\n";
      }
    }
  }
  char thr[48] = "";
  if (s["t_through"].is_number()) std::snprintf(thr, sizeof thr, " (bullet past the intact fabric at %.1f us)", s["t_through"].get<double>() * 1e6);
  std::snprintf(b, sizeof b, "  perforated: %s%s; energy ratio %.4f (min %.4f, max %.4f)\n",
                s["perforated"].get<bool>() ? "yes" : "no", thr, s["energy"]["energy_ratio_end"].get<double>(),
                s["energy"]["energy_ratio_min"].get<double>(), s["energy"]["energy_ratio_max"].get<double>());
  out += b;
  return out;
}

}  // namespace weft::post
