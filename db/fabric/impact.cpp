#include "impact.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/keyword_reader.h"
#include "meshgen.h"
#include "weaver.h"
#include "recipe.h"

namespace weft::fabric {

namespace {

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return std::string(buf) + "\n";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw WaveError(path + ": cannot write");
}

double report_number(const nlohmann::json& r, const std::string& a, const std::string& b, const std::string& layer) {
  const nlohmann::json* j = &r;
  if (!j->contains(a)) throw WaveError("layer " + layer + ": the weave report has no '" + a + "'");
  j = &(*j)[a];
  if (!b.empty()) {
    if (!j->contains(b)) throw WaveError("layer " + layer + ": the weave report has no '" + a + "." + b + "'");
    j = &(*j)[b];
  }
  if (!j->is_number()) throw WaveError("layer " + layer + ": the weave report's '" + a + (b.empty() ? "" : "." + b) + "' is not a number");
  return j->get<double>();
}

Model read_include(const std::string& text, const std::string& name, const Registry& reg) {
  return read_deck_text(text + (text.empty() || text.back() == '\n' ? "" : "\n") + "*END\n", name, reg);
}

// The membrane: the one part whose material is *MAT_ORTHOTROPIC_ELASTIC (the weaver's far field).
int64_t membrane_material(const Model& m, const std::string& layer) {
  std::vector<int64_t> mids;
  for (const auto& mat : m.materials)
    if (mat.keyword == "*MAT_ORTHOTROPIC_ELASTIC" || mat.keyword == "*MAT_002") mids.push_back(mat.id);
  if (mids.size() != 1)
    throw WaveError("layer " + layer + ": expected one *MAT_ORTHOTROPIC_ELASTIC (the membrane far field), found " +
                    std::to_string(mids.size()));
  return mids[0];
}

}  // namespace

MembraneConstants membrane_constants(const LayerInput& layer, const MembraneRatios& r) {
  if (!(r.density > 0) || !(r.modulus > 0) || !(r.shear > 0))
    throw WaveError("membrane ratios must be > 0 (density " + std::to_string(r.density) + ", modulus " +
                    std::to_string(r.modulus) + ", shear " + std::to_string(r.shear) + ")");
  const weave::Recipe rec = weave::parse_recipe(layer.recipe_toml, layer.name + " (recipe)");
  MembraneConstants m;
  m.thickness = report_number(layer.report, "membrane", "thickness", layer.name);
  const double areal = report_number(layer.report, "areal_density", "", layer.name);
  // As the weaver does (weaver.cpp): the areal density ratio over the membrane's thickness.
  m.rho = r.density * areal / m.thickness;
  m.E = r.modulus * rec.youngs_modulus;
  m.G = r.shear * m.E;
  if (r.crimp < 0 || (r.crimp > 0 && !(r.low > 0 && r.low <= 1)))
    throw WaveError("de-crimping membrane: crimp strain must be >= 0 and the low-stiffness ratio in (0, 1] (crimp " +
                    std::to_string(r.crimp) + ", low " + std::to_string(r.low) + ")");
  if (r.crimp > 0) m.eps_c = r.crimp, m.r_low = r.low;
  return m;
}

std::string with_membrane(const std::string& include_k, int64_t mid, const MembraneConstants& m) {
  // Lines of the text; the material's block: keyword line, then card 1 (MID first), card 2.
  std::istringstream in(include_k);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  int done = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("*MAT_ORTHOTROPIC_ELASTIC", 0) != 0) continue;
    std::vector<size_t> cards;
    for (size_t k = i + 1; k < lines.size() && cards.size() < 5; ++k) {
      if (!lines[k].empty() && lines[k][0] == '*') break;
      if (lines[k].empty() || lines[k][0] == '$') continue;
      cards.push_back(k);
    }
    if (cards.size() < 2) continue;
    const std::string& c1 = lines[cards[0]];
    if (c1.find(',') == std::string::npos)
      throw WaveError("with_membrane: the *MAT_ORTHOTROPIC_ELASTIC card is in fixed format; expected free format");
    if (std::stoll(c1.substr(0, c1.find(','))) != mid) continue;
    // Card 1: MID RO EA EB EC PRBA PRCA PRCB; card 2: GAB GBC GCA AOPT ... (PRBA, EC, AOPT kept).
    auto fields = [](const std::string& s) {
      std::vector<std::string> f;
      std::stringstream ss(s);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      return f;
    };
    auto f1 = fields(c1), f2 = fields(lines[cards[1]]);
    f1.resize(std::max<size_t>(f1.size(), 8), "0");
    f2.resize(std::max<size_t>(f2.size(), 4), "0");
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", m.rho), f1[1] = b;
    std::snprintf(b, sizeof b, "%.9g", m.E), f1[2] = b, f1[3] = b;
    std::snprintf(b, sizeof b, "%.9g", m.G), f2[0] = b;
    // GBC and GCA: blank/0 means GAB in the plugin; keep them so.
    auto join = [](const std::vector<std::string>& f) {
      std::string s;
      for (size_t k = 0; k < f.size(); ++k) s += (k ? "," : "") + f[k];
      return s;
    };
    lines[cards[0]] = join(f1);
    lines[cards[1]] = join(f2);
    if (m.eps_c > 0) {
      // Card 5 (weft extension) needs cards 3 and 4 before it: AOPT 0 needs nothing from them.
      if (cards.size() < 4) {
        if (std::stod(f2[3]) != 0.0)
          throw WaveError("with_membrane: the membrane has AOPT " + f2[3] + " but no cards 3-4; cannot add card 5");
        std::string add = cards.size() < 3 ? "0,0,0,0,0,0,1,0\n0,0,0,0,0,0,0,0" : "0,0,0,0,0,0,0,0";
        lines[cards.back()] += "\n" + add;
        cards.resize(4, cards.back());
      }
      std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g,%.9g", m.eps_c, m.eps_c, m.r_low, m.r_low);
      if (cards.size() >= 5) lines[cards[4]] = b;
      else lines[cards.back()] += std::string("\n") + b;
    }
    ++done;
  }
  if (done != 1)
    throw WaveError("with_membrane: material " + std::to_string(mid) + " (*MAT_ORTHOTROPIC_ELASTIC) found " +
                    std::to_string(done) + " times in the layer include");
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

ImpactRun run_impact(const LayerInput& layer, const MembraneRatios* ratios, const ImpactOptions& o,
                     std::shared_ptr<const Registry> registry, const std::string& out_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  ImpactRun run;
  run.out_dir = out_dir;
  std::string include = layer.include_k;
  const Model lm = read_include(include, layer.name + ".k", *registry);
  if (ratios) include = with_membrane(include, membrane_material(lm, layer.name), membrane_constants(layer, *ratios));
  write_file(out_dir + "/layer.k", include);

  // Top of the layer, largest ids (the bullet's ids go above them).
  int64_t max_node = 0, max_elem = 0;
  double z_top = -1e30, t_max = 0.0;
  for (const auto& n : lm.nodes) max_node = std::max(max_node, n.id);
  std::map<int64_t, const Node*> by_id;
  for (const auto& n : lm.nodes) by_id[n.id] = &n;
  for (const auto& s : lm.shells) {
    max_elem = std::max(max_elem, s.id);
    for (int k = 0; k < 4; ++k) {
      const double t = s.thickness[k];
      t_max = std::max(t_max, t);
      z_top = std::max(z_top, by_id.at(s.n[k])->x[2] + 0.5 * t);
    }
  }
  auto pow10_above = [](int64_t v) {
    int64_t p = 1;
    while (p <= v) p *= 10;
    return p;
  };
  const int64_t node0 = pow10_above(max_node), elem0 = pow10_above(max_elem);
  constexpr int64_t kBulletPid = 901;

  mesh::BulletParams bp;
  bp.mm_to_units = 1e-3;
  bp.tip_z = z_top + o.gap;
  bp.n_radial = o.bullet_radial;
  bp.n_circ = o.bullet_circ;
  bp.symmetry = mesh::Symmetry::quarter;
  const mesh::HexMesh bullet = mesh::make_bullet(bp);
  mesh::WriteOptions wo;
  wo.ids = {node0, elem0, 901};
  wo.pid = kBulletPid, wo.secid = kBulletPid, wo.mid = kBulletPid, wo.hgid = kBulletPid;
  wo.heading = "lead bullet";
  wo.density = 11270.0;
  std::ostringstream bk;
  mesh::write_keyword(bk, bullet, wo);
  write_file(out_dir + "/bullet.k", bk.str());

  // Measurement lines: stations along x (y = 0) and along y = x, over every layer node.
  std::vector<Candidate> cand;
  for (const auto& n : lm.nodes) cand.push_back({n.id, n.x});
  // The first station is one spacing out: the node at the origin is on both symmetry planes
  // and never moves in x.
  LineSpec lx{LineSpec::Dir::x, o.spacing, o.line_to, o.spacing, 0.3 * o.spacing};
  LineSpec ld{LineSpec::Dir::xy, o.spacing * std::sqrt(2.0), o.line_to, o.spacing * std::sqrt(2.0), 0.3 * o.spacing};
  run.line_x = line_nodes(cand, lx);
  run.line_xy = line_nodes(cand, ld);

  std::string d;
  d += "*KEYWORD\n*TITLE\n" + layer.name + ": lead bullet impact (weft-layers calibrate-membrane)\n";
  d += "$ made by weft::fabric::run_impact; units kg, m, s. The study's section 2.3 comparison run.\n";
  d += "*CONTROL_TERMINATION\n" + fmt("%.9g,0", o.end_time);
  d += "*CONTROL_TIMESTEP\n0.0,0.9\n";
  // The included layer's yarn-yarn single surface contact under the SSTHK the layer was woven
  // with (its report; layers from before the recipe key: 1), card 1 at LS-DYNA's defaults.
  d += weave::control_contact_card(weave::woven_ssthk(layer.report));
  d += "*DATABASE_GLSTAT\n" + fmt("%.9g,0", o.end_time / 200);
  d += "*DATABASE_NODOUT\n" + fmt("%.9g,0", o.nodout_dt);
  d += "*DATABASE_BINARY_D3PLOT\n" + fmt("%.9g,0", o.d3plot_dt);
  d += "$ histories: stations along x, then along y = x (nodes " + std::to_string(run.line_x.size()) + " + " +
       std::to_string(run.line_xy.size()) + ")\n*DATABASE_HISTORY_NODE\n";
  std::vector<int64_t> hist = run.line_x;
  for (int64_t id : run.line_xy)
    if (std::find(hist.begin(), hist.end(), id) == hist.end()) hist.push_back(id);
  for (size_t k = 0; k < hist.size(); k += 8) {
    std::string row;
    for (size_t j = k; j < std::min(hist.size(), k + 8); ++j) row += (j > k ? "," : "") + std::to_string(hist[j]);
    d += row + "\n";
  }
  d += "$ symmetry planes of the quarter layer (the layer's node sets 1: x = 0, 2: y = 0)\n";
  d += "*BOUNDARY_SPC_SET\n1,0,1,0,0\n*BOUNDARY_SPC_SET\n2,0,0,1,0\n";
  d += "$ lead (PHYSICS.md section 1, study Table 2): MAT_003, BETA 0.2, Cowper-Symonds 600/3, no erosion\n";
  d += "*SECTION_SOLID\n" + fmt("%lld,1", static_cast<long long>(kBulletPid));
  d += "*MAT_PLASTIC_KINEMATIC\n" + fmt("%lld,11270.0,1.7e10,0.4,8.0e6,1.5e7,0.2", static_cast<long long>(kBulletPid));
  d += "600.0,3.0,0.0,0.0\n";
  d += "*HOURGLASS\n" + fmt("%lld,4,0.05", static_cast<long long>(kBulletPid));
  d += "*INITIAL_VELOCITY_GENERATION\n" + fmt("%lld,2,0.0,0.0,0.0,%.9g,0,0", static_cast<long long>(kBulletPid), -o.velocity);
  d += "0.0,0.0,0.0,0.0,0.0,0.0,0,0\n";
  d += "$ bullet (part, A) against the yarns (part set 1, B): eroding penalty contact, SOFT 1, FSk\n";
  d += "*CONTACT_ERODING_SURFACE_TO_SURFACE\n" + fmt("%lld,1,3,2", static_cast<long long>(kBulletPid));
  d += fmt("%.6g,%.6g,0.0,0.0,0.0,0,0.0,1e20", o.friction, o.friction);
  d += "1.0,1.0\n0,1,1\n1,0.1\n";
  d += "*INCLUDE\nlayer.k\n*INCLUDE\nbullet.k\n*END\n";
  run.deck_path = out_dir + "/impact.k";
  write_file(run.deck_path, d);

  const Model model = read_deck(run.deck_path, *registry);
  run.elements = static_cast<int64_t>(model.shells.size() + model.solids.size());
  RunOptions ro;
  ro.out_dir = out_dir;
  ro.threads = o.threads;
  ro.progress = 0;
  double eroded_seen = 0.0;
  // The first yarn failure: eroded energy appears (the bullet does not erode: FS 0, no DTMIN).
  ro.on_cycle = [&](const Solver& s) {
    if (run.t_fail >= 0) return;
    const Energies e = s.energies();
    const double er = e.eroded_internal + e.eroded_kinetic + e.eroded_hourglass;
    if (er > eroded_seen) {
      eroded_seen = er;
      const ElementValues ev = s.element_values();
      for (size_t k = 0; k < ev.ids.size(); ++k)
        if (!ev.alive[k] && ev.parts[k] != kBulletPid) {
          run.t_fail = s.time();
          run.first_failed = ev.ids[k];
          break;
        }
    }
  };
  const auto w0 = std::chrono::steady_clock::now();
  Solver solver(model, registry, ro);
  run.result = solver.run();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  if (run.result.status != RunResult::Status::completed)
    throw WaveError(layer.name + ": the impact run failed: " + run.result.message + " (deck " + run.deck_path + ")");
  run.hist = read_nodout_csv(out_dir + "/nodout.csv", std::set<int64_t>(hist.begin(), hist.end()));
  for (auto& [id, h] : run.hist) h.x0 = by_id.at(id)->x;
  return run;
}

SpeedProfile run_profile(const ImpactRun& r, LineSpec::Dir dir, int comp, double level, const SpeedOptions& o) {
  std::vector<const NodeHistory*> nodes;
  for (int64_t id : dir == LineSpec::Dir::x ? r.line_x : r.line_xy) nodes.push_back(&r.hist.at(id));
  return speed_profile(nodes, dir, comp, level, o);
}

}  // namespace weft::fabric
