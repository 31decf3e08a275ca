#include "tension.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>

#include "io/keyword_reader.h"
#include "recipe.h"
#include "time/solver.h"
#include "weaver.h"

namespace weft::fabric {

namespace {

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

std::string with_sfs(const std::string& toml, double sfs) {
  const std::regex re("(^|\\n)(sfs\\s*=\\s*)[^\\n#]*");
  std::smatch m;
  if (std::regex_search(toml, m, re))  // (a "$2" + digits format string would read as group $20)
    return m.prefix().str() + m[1].str() + m[2].str() + num(sfs) + m.suffix().str();
  // No sfs line: add it to [contact] (or add the table).
  const std::regex tab("(^|\\n)\\[contact\\][^\\n]*");
  if (std::regex_search(toml, tab))
    return std::regex_replace(toml, tab, "$&\nsfs = " + num(sfs), std::regex_constants::format_first_only);
  return toml + "\n[contact]\nsfs = " + num(sfs) + "\n";
}

}  // namespace

TensionResult run_tension(const std::string& recipe_toml, const std::string& recipe_name, const TensionOptions& o,
                          std::shared_ptr<const Registry> registry) {
  const std::string toml = o.sfs >= 0 ? with_sfs(recipe_toml, o.sfs) : recipe_toml;
  const weave::Recipe rec = weave::parse_recipe(toml, recipe_name);
  if (rec.symmetry != weave::Symmetry::quarter)
    throw std::runtime_error(recipe_name + ": the strip tension needs a quarter-symmetry recipe ([weave] symmetry = \"quarter\")");
  TensionResult res;
  res.sfs = rec.sfs;
  weave::WeaveOptions wo;
  wo.registry = registry;
  wo.threads = o.threads;
  const auto w0 = std::chrono::steady_clock::now();
  const weave::WovenLayer layer = weave::weave(toml, recipe_name, wo);
  res.weave_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  res.crimp_warp = layer.meta.at("report").at("crimp_warp");
  const double L = layer.meta.at("report").at("patch_half_size");
  res.half_length = L;

  // The patch as woven: its nodes and yarn shells (the membrane part is left out).
  const std::string inc = layer.include_k + "*END\n";
  const Model lm = read_deck_text(inc, recipe_name + " (woven layer)", *registry);
  std::set<int64_t> patch_parts;
  for (const auto& p : layer.meta.at("parts"))
    if (p.at("role") != "membrane") patch_parts.insert(p.at("id").get<int64_t>());
  std::map<int64_t, int> elem_dir;  // element -> 0 warp, 1 weft (failing part only)
  for (const auto& y : layer.meta.at("yarns")) {
    const int dir = y.at("direction") == "warp" ? 0 : 1;
    for (const auto& e : y.at("elements")) elem_dir[e.get<int64_t>()] = dir;
  }
  std::map<int64_t, const Node*> node;
  for (const auto& n : lm.nodes) node[n.id] = &n;
  std::set<int64_t> used;
  std::set<int64_t> warp_nodes;
  for (const auto& s : lm.shells) {
    if (!patch_parts.count(s.pid)) continue;
    for (int64_t n : s.n) {
      used.insert(n);
      if (elem_dir.count(s.id) && elem_dir[s.id] == 0) warp_nodes.insert(n);
    }
  }
  const double tol = 1e-6 * L;
  std::vector<int64_t> grip, sym_x, sym_y;
  for (int64_t id : used) {
    const auto& x = node.at(id)->x;
    if (warp_nodes.count(id) && x[0] > L - tol) grip.push_back(id);
    if (std::fabs(x[0]) < tol) sym_x.push_back(id);
    if (std::fabs(x[1]) < tol) sym_y.push_back(id);
  }
  if (grip.empty()) throw std::logic_error("run_tension: no warp end at x = L");

  // Pull: quasi-static when the pull time is long against the longitudinal transit L/c.
  const double c = std::sqrt(rec.youngs_modulus / rec.density);
  const double rate = o.strain_rate > 0 ? o.strain_rate : c / L / 2000.0;  // 2000 transits per unit strain
  res.strain_rate = rate;
  const double v_grip = rate * L;
  const double t_end = o.max_elongation / rate;
  const double t_ramp = 0.1 * t_end;  // smooth start (velocity ramp), the displacement lags by rate t_ramp / 2

  std::string d = "*KEYWORD\n*TITLE\n" + recipe_name + ": warp strip tension (weft-layers tension)\n";
  d += "$ made by weft::fabric::run_tension; units kg, m, s. Study section 2.2, Fig. 3.\n";
  d += "*CONTROL_TERMINATION\n" + num(t_end) + ",0\n*CONTROL_TIMESTEP\n0.0," + num(rec.tssfac) + "\n";
  // The strip's single surface contact under the SSTHK it was woven with (the recipe's
  // [contact] ssthk), card 1 at LS-DYNA's defaults.
  d += weave::control_contact_card(rec.ssthk);
  d += "*PART\nyarn\n1,1,1\n*PART\nyarn_nofail\n2,1,2\n*SECTION_SHELL\n1,2,1.0,1\n";
  d += num(rec.height) + "," + num(rec.height) + "," + num(rec.height) + "," + num(rec.height) + "\n";
  if (rec.failure_law == weave::FailureLaw::yarn_elastic_brittle) {
    d += "*MAT_YARN_ELASTIC_BRITTLE\n1," + num(rec.density) + "," + num(rec.youngs_modulus) + "," + num(rec.poisson) + "," +
         num(rec.failure_strain) + "," + num(rec.compressive_failure_strain) + "\n";
  } else {
    d += "*MAT_PLASTIC_KINEMATIC\n1," + num(rec.density) + "," + num(rec.youngs_modulus) + "," + num(rec.poisson) + "," +
         num(rec.youngs_modulus * rec.failure_strain) + ",0.0,0.0\n0.0,0.0," + num(rec.plastic_fs) + ",0\n";
  }
  d += "$ the grips' ring of yarn never fails (the weaver's yarn_nofail part)\n";
  d += "*MAT_ELASTIC\n2," + num(rec.density) + "," + num(rec.youngs_modulus) + "," + num(rec.poisson) + "\n";
  d += "*NODE\n";
  for (int64_t id : used) {
    const auto& x = node.at(id)->x;
    d += std::to_string(id) + "," + num(x[0]) + "," + num(x[1]) + "," + num(x[2]) + "\n";
  }
  d += "*ELEMENT_SHELL_THICKNESS\n";
  int64_t ne = 0;
  for (const auto& s : lm.shells) {
    if (!patch_parts.count(s.pid)) continue;
    const int pid = s.pid == 1 ? 1 : 2;
    d += std::to_string(s.id) + "," + std::to_string(pid) + "," + std::to_string(s.n[0]) + "," + std::to_string(s.n[1]) +
         "," + std::to_string(s.n[2]) + "," + std::to_string(s.n[3]) + "\n";
    d += num(s.thickness[0]) + "," + num(s.thickness[1]) + "," + num(s.thickness[2]) + "," + num(s.thickness[3]) + "\n";
    ++ne;
  }
  res.elements = ne;
  auto set = [&](int sid, const std::vector<int64_t>& ids) {
    d += "*SET_NODE_LIST\n" + std::to_string(sid) + "\n";
    for (size_t k = 0; k < ids.size(); k += 8) {
      for (size_t j = k; j < std::min(ids.size(), k + 8); ++j) d += (j > k ? "," : "") + std::to_string(ids[j]);
      d += "\n";
    }
  };
  set(1, sym_x);
  set(2, sym_y);
  set(3, grip);
  d += "*BOUNDARY_SPC_SET\n1,0,1,0,0\n*BOUNDARY_SPC_SET\n2,0,0,1,0\n";
  d += "$ grips: held in y and z, pulled in x at " + num(v_grip) + " m/s after a linear ramp of " + num(t_ramp) + " s\n";
  d += "*BOUNDARY_SPC_SET\n3,0,0,1,1\n";
  d += "*DEFINE_CURVE\n1\n0.0,0.0\n" + num(t_ramp) + ",1.0\n" + num(10 * t_end) + ",1.0\n";
  d += "*BOUNDARY_PRESCRIBED_MOTION_SET\n3,1,0,1," + num(v_grip) + "\n";
  d += "*SET_PART_LIST\n1\n1,2\n";
  d += "*CONTACT_AUTOMATIC_SINGLE_SURFACE\n1,0,2,0\n" + num(rec.friction) + "," + num(rec.friction) + ",0,0," +
       num(rec.vdc) + ",0,0,0\n" + num(rec.sfs) + "," + num(rec.sfs) + "\n";
  d += "*END\n";
  res.deck = d;

  const Model model = read_deck_text(d, recipe_name + " (tension deck)", *registry);
  RunOptions ro;
  ro.write_files = false;
  ro.progress = 0;
  ro.threads = o.threads;
  // Warp elements away from the grips (the failing part): their mean axial stress is sigma.
  std::set<int64_t> measured;
  for (const auto& s : lm.shells)
    if (s.pid == 1 && elem_dir.count(s.id) && elem_dir[s.id] == 0) measured.insert(s.id);
  const double dt_sample = t_end / o.samples;
  double next = 0.0;
  int failed_before = 0;
  ro.on_cycle = [&](const Solver& s) {
    if (s.time() < next) return;
    next += dt_sample;
    const ElementValues ev = s.element_values();
    double sum = 0.0;
    int n = 0, failed = 0;
    for (size_t k = 0; k < ev.ids.size(); ++k) {
      if (!measured.count(ev.ids[k])) continue;
      if (!ev.alive[k]) {
        ++failed;
        continue;
      }
      sum += ev.stress[6 * k];  // sigma_xx: warps run along x
      ++n;
    }
    double ux = 0.0;
    for (int64_t id : grip) {
      const int64_t i = s.node_index(id);
      ux += s.x()[3 * i] - node.at(id)->x[0];
    }
    ux /= static_cast<double>(grip.size());
    const Energies e = s.energies();
    TensionPoint p{s.time(), ux / L, n ? sum / n / rec.youngs_modulus : 0.0, e.internal > 0 ? e.kinetic / e.internal : 0.0,
                   failed};
    res.curve.push_back(p);
    if (failed > 0 && failed_before == 0) {
      res.failure_elongation = p.elongation;
      // sigma/E just before: the last sample without a failure.
      res.sigma_over_e_at_failure = res.curve.size() > 1 ? res.curve[res.curve.size() - 2].sigma_over_e : p.sigma_over_e;
    }
    failed_before = failed;
  };
  // Stop a few samples after the first failure: the curve's drop is shown, the rest (yarns
  // snapping back through the contact) is not needed.
  double t_failed = -1.0;
  ro.stop_when = [&](const Solver& s) {
    if (res.failure_elongation >= 0 && t_failed < 0) t_failed = s.time();
    return t_failed >= 0 && s.time() > t_failed + 4 * dt_sample;
  };
  const auto r0 = std::chrono::steady_clock::now();
  Solver solver(model, registry, ro);
  const RunResult rr = solver.run();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
  res.cycles = rr.cycles;
  // A run stopped by the energy check after the first failure (the broken yarn snapping back
  // through the contact) has measured what it is for; the stop is kept as a note.
  if (rr.status != RunResult::Status::completed) {
    if (res.failure_elongation < 0)
      throw std::runtime_error(recipe_name + ": the tension run failed: " + rr.message);
    res.note = "stopped after the first failure: " + rr.message;
  }
  res.energy_error_max = rr.energy_error_max;
  // Quasi-static: while the yarns carry load (sigma/E above a quarter of its largest value, up
  // to the first failure). During de-crimping the internal energy is nearly 0 and the strip
  // moves with the grip, so kinetic/internal says nothing there.
  double peak = 0.0;
  for (const auto& p : res.curve)
    if (!p.failed) peak = std::max(peak, p.sigma_over_e);
  for (const auto& p : res.curve)
    if (!p.failed && p.sigma_over_e > 0.25 * peak) res.max_ke_over_ie = std::max(res.max_ke_over_ie, p.ke_over_ie);
  return res;
}

std::string tension_svg(const std::vector<TensionResult>& r) {
  const double W = 640, H = 440, x0 = 70, y0 = 380, pw = 540, ph = 330;
  double xmax = 0.01, ymax = 0.01;
  for (const auto& t : r)
    for (const auto& p : t.curve) xmax = std::max(xmax, p.elongation), ymax = std::max(ymax, p.sigma_over_e);
  xmax = std::ceil(xmax * 100) / 100;
  ymax = std::ceil(ymax * 100) / 100;
  auto X = [&](double v) { return x0 + pw * v / xmax; };
  auto Y = [&](double v) { return y0 - ph * v / ymax; };
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(W) + "\" height=\"" + num(H) +
                  "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + num(W / 2) + "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">Warp strip tension: yarn strain sigma/E vs fabric elongation (study Fig. 3)</text>\n";
  // Axes and ticks every 0.01.
  s += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(x0 + pw) + "\" y2=\"" + num(y0) + "\" stroke=\"black\"/>\n";
  s += "<line x1=\"" + num(x0) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(x0) + "\" y2=\"" + num(y0 - ph) + "\" stroke=\"black\"/>\n";
  for (double v = 0; v <= xmax + 1e-9; v += 0.01)
    s += "<line x1=\"" + num(X(v)) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(X(v)) + "\" y2=\"" + num(y0 + 5) +
         "\" stroke=\"black\"/><text x=\"" + num(X(v)) + "\" y=\"" + num(y0 + 18) + "\" text-anchor=\"middle\">" + num(v) + "</text>\n";
  for (double v = 0; v <= ymax + 1e-9; v += 0.01)
    s += "<line x1=\"" + num(x0 - 5) + "\" y1=\"" + num(Y(v)) + "\" x2=\"" + num(x0) + "\" y2=\"" + num(Y(v)) +
         "\" stroke=\"black\"/><text x=\"" + num(x0 - 8) + "\" y=\"" + num(Y(v) + 4) + "\" text-anchor=\"end\">" + num(v) + "</text>\n";
  s += "<text x=\"" + num(x0 + pw / 2) + "\" y=\"" + num(y0 + 38) + "\" text-anchor=\"middle\">fabric relative elongation</text>\n";
  s += "<text x=\"18\" y=\"" + num(y0 - ph / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " + num(y0 - ph / 2) + ")\">sigma/E in the warp yarn</text>\n";
  for (size_t k = 0; k < r.size(); ++k) {
    const char* col = colours[k % 5];
    std::string pts;
    for (const auto& p : r[k].curve) pts += num(X(p.elongation)) + "," + num(Y(p.sigma_over_e)) + " ";
    s += "<polyline fill=\"none\" stroke=\"" + std::string(col) + "\" stroke-width=\"1.5\" points=\"" + pts + "\"/>\n";
    if (r[k].failure_elongation >= 0)
      s += "<circle cx=\"" + num(X(r[k].failure_elongation)) + "\" cy=\"" + num(Y(r[k].sigma_over_e_at_failure)) +
           "\" r=\"4\" fill=\"none\" stroke=\"" + col + "\"/>\n";
    char lab[160];
    std::snprintf(lab, sizeof lab, "SFS %g: fails at %.2f %% elongation", r[k].sfs, 100 * r[k].failure_elongation);
    s += "<text x=\"" + num(x0 + 15) + "\" y=\"" + num(y0 - ph + 15 + 16 * k) + "\" fill=\"" + col + "\">" +
         (r[k].failure_elongation >= 0 ? std::string(lab) : "SFS " + num(r[k].sfs) + ": no failure") + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace weft::fabric
