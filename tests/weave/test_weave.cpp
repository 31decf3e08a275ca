// Weaving simulation (db/weave): small quarter weaves through the real reader, plugins and
// solver must interlace, relax and report figures within stated bounds of the recipe; the
// layer they make (patch + tied membrane) must read back through weft's reader and run.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"
#include "weaver.h"

namespace {

std::shared_ptr<weft::Registry> plugins() {
  static auto reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  return reg;
}

weft::weave::WovenLayer weave(const std::string& recipe) {
  weft::weave::WeaveOptions o;
  o.registry = plugins();
  return weft::weave::weave(recipe, "small.toml", o);
}

// 4 x 4 yarns, quarter, the study's yarn, 8 elements per pitch: about 0.3 s. Woven under SSTHK 1
// (the actual strip thickness), the setting these tests' bounds were measured with; the recipe
// default SSTHK 0 (0.05 mm contact on 0.125 mm edges) weaves a thinner layer with a tenth of
// the crimp (0.22 mm, 0.15 %: test_weave_ssthk.cpp).
std::string small(const std::string& extra = "") {
  return "[weave]\nyarns = 4\n[membrane]\nextent = 0.01\n[contact]\nssthk = 1\n" + extra;
}

// The layer include read back through weft's reader (with a wrapper that makes it a deck).
weft::Model read_layer(const weft::weave::WovenLayer& L, const std::string& extra = "") {
  const std::string deck = "*KEYWORD\n*CONTROL_TERMINATION\n1e-6,0\n" + L.include_k + extra + "*END\n";
  return weft::read_deck_text(deck, "layer.k", *plugins());
}

std::string recipe_error(const std::string& recipe) {
  try {
    weave(recipe);
  } catch (const weft::weave::RecipeError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// The lens of CT709: PHYSICS.md gives about 0.141 mm (inner) and 0.067 mm (outer) strip-centre
// thicknesses for 4 equal strips.
TEST(Weave, lens_strip_thickness_matches_the_study) {
  const double b = 0.952e-3, h = 0.15e-3;
  EXPECT_NEAR(weft::weave::lens_thickness(b, h, 0.0), h, 1e-12);
  EXPECT_NEAR(weft::weave::lens_thickness(b, h, b / 8), 0.141e-3, 0.002e-3);
  EXPECT_NEAR(weft::weave::lens_thickness(b, h, 3 * b / 8), 0.067e-3, 0.002e-3);
  // Two circular segments: area between the parabolic 2/3 b h and the rectangle b h.
  const double a = weft::weave::lens_area(b, h);
  EXPECT_GT(a, 2.0 / 3.0 * b * h);
  EXPECT_LT(a, 0.7 * b * h);
}

// Relaxed, interlaced, no interpenetration beyond half the thinnest strip (a node that deep is
// still on its own side of the other yarn's mid-surface), crimp and thickness within bounds of
// the recipe: amplitude about half the inner strip thickness gives a crimp of
// (pi A / p)^2 / 4 = 1.2 % (1.7 % measured once the contact's equilibrium penetration is moved
// out); a plain weave is about twice as thick as a yarn (2.25 h measured).
TEST(Weave, small_quarter_weave_relaxes_interlaced) {
  const auto L = weave(small());
  const auto& rep = L.meta["report"];
  std::printf("small weave: %s\n", rep.dump().c_str());
  const double h = 0.15e-3;
  const double t_min = rep["strip_thickness"][0].get<double>();
  EXPECT_LT(rep["final_ke_ratio"].get<double>(), 1e-4);
  EXPECT_LT(rep["max_penetration"].get<double>(), 0.5 * t_min);
  for (const char* c : {"crimp_warp", "crimp_weft"}) {
    EXPECT_GT(rep[c].get<double>(), 0.005) << c;
    EXPECT_LT(rep[c].get<double>(), 0.025) << c;
  }
  // Warps and wefts are the same yarn and the weave is symmetric in x and y.
  EXPECT_NEAR(rep["crimp_warp"].get<double>(), rep["crimp_weft"].get<double>(),
              0.05 * rep["crimp_warp"].get<double>());
  EXPECT_GT(rep["thickness"].get<double>(), 1.6 * h);
  EXPECT_LT(rep["thickness"].get<double>(), 2.6 * h);
  // Areal density: the lens area of two yarn systems per pitch, times (1 + crimp).
  const double lens = weft::weave::lens_area(0.952e-3, h);
  const double expect = 2 * 1440.0 * lens / 1e-3 * (1 + rep["crimp_warp"].get<double>());
  EXPECT_NEAR(rep["areal_density"].get<double>(), expect, 0.03 * expect);

  // Interlacing: at crossing (i, j) the warp j is above the weft i when i + j is even.
  weft::Model m = read_layer(L);
  std::map<int64_t, const weft::Node*> node;
  for (const auto& n : m.nodes) node[n.id] = &n;
  std::map<std::string, std::vector<int64_t>> yarn_nodes;
  std::map<int64_t, std::array<int64_t, 4>> conn;
  for (const auto& e : m.shells) conn[e.id] = {e.n[0], e.n[1], e.n[2], e.n[3]};
  // Mean z of each yarn's element nodes near each crossing centre.
  int checked = 0;
  for (const auto& wp : L.meta["yarns"]) {
    if (wp["direction"] != "warp") continue;
    for (const auto& wf : L.meta["yarns"]) {
      if (wf["direction"] != "weft") continue;
      const int j = std::stoi(wp["name"].get<std::string>().substr(2));
      const int i = std::stoi(wf["name"].get<std::string>().substr(2));
      auto mean_z = [&](const nlohmann::json& y) {
        double z = 0;
        int n = 0;
        for (int64_t eid : y["elements"]) {
          for (int64_t nid : conn[eid]) {
            const auto* nd = node[nid];
            if (std::hypot(nd->x[0] - i * 1e-3, nd->x[1] - j * 1e-3) < 0.2e-3) {
              z += nd->x[2];
              ++n;
            }
          }
        }
        return n ? z / n : NAN;
      };
      const double dz = mean_z(wp) - mean_z(wf);
      ASSERT_TRUE(std::isfinite(dz)) << wp["name"] << " x " << wf["name"];
      EXPECT_GT(((i + j) % 2 == 0 ? 1 : -1) * dz, 0.0) << wp["name"] << " over/under " << wf["name"];
      ++checked;
    }
  }
  EXPECT_EQ(checked, 16);
  // Parts with roles, yarn names of the study's Fig. 13.
  ASSERT_EQ(L.meta["parts"].size(), 3u);
  EXPECT_EQ(L.meta["parts"][2]["role"], "membrane");
  EXPECT_EQ(L.meta["yarns"][0]["name"], "Wp0");
}

// Edge 1-2 of a shell is its local x: the a axis of an AOPT 0 material (the elastic-brittle
// yarn's axial strain, the orthotropic membrane's axes) and, for the membrane, the frame its
// stress turns with. Every yarn shell has it along its yarn (a weft numbered across itself
// failed on its transverse strain), and the membrane has it along x beyond the warp ends and
// along y beyond the weft ends, the mirror image of each other (with x everywhere, the membrane
// beyond the weft ends gave way under shear: issue 11), all normals +z.
TEST(Weave, shell_edge_1_2_along_the_yarn_and_mirrored_in_the_membrane) {
  const auto L = weave(small());
  weft::Model m = read_layer(L);
  std::map<int64_t, const weft::Node*> node;
  for (const auto& n : m.nodes) node[n.id] = &n;
  std::map<int64_t, std::string> dir_of;
  for (const auto& y : L.meta["yarns"])
    for (int64_t eid : y["elements"]) dir_of[eid] = y["direction"];
  int yarn = 0, memb_x = 0, memb_y = 0;
  std::set<std::array<long, 4>> sides;  // membrane (centroid, edge direction) in um, for the mirror
  for (const auto& e : m.shells) {
    const auto* a = node[e.n[0]];
    const auto* b = node[e.n[1]];
    const auto* c = node[e.n[2]];
    const auto* d = node[e.n[3]];
    const double ex = b->x[0] - a->x[0], ey = b->x[1] - a->x[1];
    const double nz = (c->x[0] - a->x[0]) * (d->x[1] - b->x[1]) - (c->x[1] - a->x[1]) * (d->x[0] - b->x[0]);
    EXPECT_GT(nz, 0.0) << "shell " << e.id << " normal not +z";
    const double cx = 0.25 * (a->x[0] + b->x[0] + c->x[0] + d->x[0]), cy = 0.25 * (a->x[1] + b->x[1] + c->x[1] + d->x[1]);
    if (e.pid == 3) {
      const bool along_y = std::fabs(ey) > std::fabs(ex);
      if (std::fabs(std::fabs(cx) - std::fabs(cy)) < 1e-9) continue;  // on the diagonal: either
      EXPECT_EQ(along_y, std::fabs(cy) > std::fabs(cx)) << "membrane shell " << e.id << " at " << cx << ", " << cy;
      (along_y ? memb_y : memb_x)++;
      sides.insert({std::lround(cx * 1e6), std::lround(cy * 1e6), std::lround(ex * 1e6), std::lround(ey * 1e6)});
      continue;
    }
    auto it = dir_of.find(e.id);
    ASSERT_NE(it, dir_of.end()) << "shell " << e.id << " in no yarn";
    const bool weft = it->second == "weft";
    EXPECT_GT(std::fabs(weft ? ey : ex), 3.0 * std::fabs(weft ? ex : ey)) << it->second << " shell " << e.id;
    ++yarn;
  }
  EXPECT_GT(yarn, 100);
  EXPECT_GT(memb_x, 10);
  EXPECT_EQ(memb_x, memb_y);
  // The mirror image x <-> y of each membrane shell is a shell with the mirrored edge 1-2
  // (the diagonal cells of the corner region excepted: a cell on y = x is either).
  int unmatched = 0;
  for (const auto& s : sides)
    if (s[0] != s[1] && !sides.count({s[1], s[0], s[3], s[2]})) ++unmatched;
  EXPECT_EQ(unmatched, 0);
}

// Residual fraction: 0 writes no initial stress; 1 writes the relaxed stresses; 0.5 half.
TEST(Weave, residual_fraction_scales_the_relaxed_stress) {
  const auto l0 = weave(small("[layer]\nresidual_fraction = 0.0\n"));
  const auto l1 = weave(small("[layer]\nresidual_fraction = 1.0\n"));
  const auto lh = weave(small("[layer]\nresidual_fraction = 0.5\n"));
  const auto& r1 = l1.meta["report"];
  const double relaxed = r1["mean_axial_stress_relaxed"][0].get<double>();
  std::printf("relaxed mean axial stress warp %.4g Pa weft %.4g Pa\n", relaxed,
              r1["mean_axial_stress_relaxed"][1].get<double>());
  ASSERT_GT(relaxed, 1e6);  // the weave stretches the yarns: real tension
  EXPECT_EQ(l0.include_k.find("*INITIAL_STRESS_SHELL"), std::string::npos);
  EXPECT_TRUE(read_layer(l0).initial_stress_shell.empty());
  EXPECT_EQ(l0.meta["report"]["mean_axial_stress_written"][0].get<double>(), 0.0);
  // The written stresses, read back by weft's reader, average to the relaxed level.
  auto mean_written = [&](const weft::weave::WovenLayer& L, int dir) {
    const weft::Model m = read_layer(L);
    std::map<int64_t, int> dir_of;
    for (const auto& y : L.meta["yarns"])
      for (int64_t e : y["elements"]) dir_of[e] = y["direction"] == "warp" ? 0 : 1;
    double s = 0;
    int n = 0;
    for (const auto& st : m.initial_stress_shell)
      if (dir_of.count(st.eid) && dir_of[st.eid] == dir) {
        s += st.sigma[dir];
        ++n;
      }
    return n ? s / n : 0.0;
  };
  EXPECT_NEAR(mean_written(l1, 0), relaxed, 1e-6 * std::fabs(relaxed));
  EXPECT_NEAR(mean_written(lh, 0), 0.5 * relaxed, 1e-6 * std::fabs(relaxed));
  // The weave itself does not depend on the fraction.
  EXPECT_EQ(l0.meta["report"]["crimp_warp"], l1.meta["report"]["crimp_warp"]);
}

TEST(Weave, bad_recipes_name_the_entry_and_line) {
  struct Case {
    std::string recipe, expect;
  };
  const std::vector<Case> cases = {
      {"[weave]\nyarns = 4\ncolour = \"red\"\n", "small.toml:3: [weave] colour: unknown entry"},
      {"[weave]\nelements_per_pitch = 5\n", "small.toml:2: [weave] elements_per_pitch: = 5: must be even"},
      {"[yarn]\nwidth = 1.2e-3\n", "small.toml:2: [yarn] width: yarn width"},
      {"[layer]\nresidual_fraction = 1.5\n", "small.toml:2: [layer] residual_fraction: = 1.5: must be in [0, 1]"},
      {"[yarn]\nfailure_law = \"glass\"\n", "small.toml:2: [yarn] failure_law: = \"glass\": must be one of"},
      {"[contact]\nsfs = \"high\"\n", "small.toml:2: [contact] sfs: must be a number"},
      {"[membrane]\nextent = 0.002\n", "[membrane] extent: = 0.002 m: must be beyond the patch edge"},
      {"[yarn]\nplastic_fs = 0.05\n", "small.toml:2: [yarn] plastic_fs: only applies to failure_law = \"plastic_kinematic\""},
      {"[weeve]\nyarns = 4\n", "small.toml:1: weeve: unknown entry"},
      {"[weave\n", "small.toml"},
  };
  for (const auto& c : cases) {
    const std::string m = recipe_error(c.recipe);
    EXPECT_NE(m.find(c.expect), std::string::npos) << "recipe:\n" << c.recipe << "message:\n" << m;
  }
  // Every problem at once.
  const std::string two = recipe_error("[weave]\nstrips = 3\n[relax]\ntolerance = -1\n");
  EXPECT_NE(two.find("[weave] strips"), std::string::npos) << two;
  EXPECT_NE(two.find("[relax] tolerance"), std::string::npos) << two;
}

// The layer: woven patch + membrane tied to its edge, symmetry SPCs from the layer's node
// sets, an initial transverse velocity on the patch centre. Energy error within 2 %, z
// momentum conserved (nothing holds z: contact and ties pass forces between nodes).
void tied_layer_run(bool yarn_contact) {
  auto L = weave(small());
  if (!yarn_contact) {
    // Without the yarn-yarn contact block (it ends where the tie's comment begins).
    const size_t a = L.include_k.find("*CONTACT_AUTOMATIC_SINGLE_SURFACE");
    const size_t b = L.include_k.find("$ the yarn ends at the patch edge tied");
    ASSERT_NE(a, std::string::npos);
    L.include_k.erase(a, b - a);
  }
  const auto& sets = L.meta["sets"];
  std::vector<int64_t> centre;
  {
    const weft::Model m = read_layer(L);
    const int64_t n_patch = L.meta["report"]["patch_nodes"].get<int64_t>();
    for (const auto& n : m.nodes)
      if (n.id <= n_patch && std::hypot(n.x[0], n.x[1]) < 1.2e-3) centre.push_back(n.id);
  }
  ASSERT_FALSE(centre.empty());
  std::string extra = "*SET_NODE_LIST\n90\n";
  for (size_t i = 0; i < centre.size(); ++i)
    extra += std::to_string(centre[i]) + ((i % 8 == 7 || i + 1 == centre.size()) ? "\n" : ",");
  extra += "*INITIAL_VELOCITY\n90\n0,0,-30\n";
  extra += "*BOUNDARY_SPC_SET\n" + std::to_string(sets["sym_x0"]["id"].get<int>()) + ",0,1,0,0\n";
  extra += "*BOUNDARY_SPC_SET\n" + std::to_string(sets["sym_y0"]["id"].get<int>()) + ",0,0,1,0\n";
  const std::string deck = "*KEYWORD\n*CONTROL_TERMINATION\n10e-6,0\n" + L.include_k + extra + "*END\n";
  weft::Model model = weft::read_deck_text(deck, "layer_run.k", *plugins());
  weft::RunOptions o;
  o.write_files = false;
  o.progress = 0;
  auto pz = [](const weft::Solver& s) {
    double p = 0;
    for (int64_t i = 0; i < s.n_nodes(); ++i) p += s.mass()[i] * s.v()[3 * i + 2];
    return p;
  };
  double p0 = NAN, p_dev = 0.0;
  o.on_cycle = [&](const weft::Solver& s) {
    const double p = pz(s);
    if (std::isnan(p0)) p0 = p;
    p_dev = std::max(p_dev, std::fabs(p - p0));
  };
  weft::Solver solver(model, plugins(), o);
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  std::printf("tied layer: cycles %lld, energy error max %.4g, final %.4g, ratio %.5f, p_z %.6g -> "
              "max deviation %.3g\n",
              static_cast<long long>(r.cycles), r.energy_error_max, r.energy_error,
              r.energies.ratio(), p0, p_dev);
  EXPECT_LT(r.energy_error_max, 0.02);
  EXPECT_LT(p_dev, 1e-9 * std::fabs(p0));
  // The wave reached the membrane: it moves.
  double ke_membrane = 0;
  const int64_t n_patch = L.meta["report"]["patch_nodes"].get<int64_t>();
  for (int64_t id = n_patch + 1; id <= solver.n_nodes(); ++id) {
    const int64_t i = solver.node_index(id);
    if (i < 0) continue;
    const double* v = &solver.v()[3 * i];
    ke_membrane += 0.5 * solver.mass()[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
  EXPECT_GT(ke_membrane, 0.0);
}

TEST(Weave, tied_patch_and_membrane_conserve_energy_and_momentum) { tied_layer_run(false); }

// With the yarn-yarn contact on. It made energy (+0.68 of the largest energy within 30 cycles)
// until the weaver's penetration measure was the contact's own (edge and vertex contacts at the
// creases and crossing apexes were left in the layer: 3.1e-4 J pushed out at t = 0), and then
// +2.3 % until the contact took the segment whose envelope a node is deepest in (nodes over the
// crease of an inner and an outer strip jumped into contact).
TEST(Weave, tied_layer_with_yarn_contact_conserves_energy) { tied_layer_run(true); }

namespace {

// A three-strip patch: yarn 0 is two strips meeting in a convex crease along y (its
// cross-section is a roof, as a lens of flat strips is), yarn 1 a strip of two quads across it
// whose middle node line lies right over the crease, closer than the contact gap.
struct Roof {
  double w = 0.24e-3, rise = 0.12e-3, t = 0.1e-3, len = 1.0e-3, z0 = 0.08e-3;
  weft::weave::PatchGeometry g;
  Roof() {
    auto node = [&](double x, double y, double z, int yarn) {
      g.x.insert(g.x.end(), {x, y, z});
      g.node_yarn.push_back(yarn);
      g.node_thick.push_back(t);
    };
    // Yarn 0: nodes 0-5, eaves at z = -rise, ridge (x = 0) at z = 0.
    for (double y : {0.0, len}) {
      node(-w, y, -rise, 0);
      node(0.0, y, 0.0, 0);
      node(w, y, -rise, 0);
    }
    // Yarn 1: nodes 6-11 at height z0 over the ridge, across it, in the middle of the ridge.
    for (double y : {0.4 * len, 0.6 * len})
      for (double x : {-w, 0.0, w}) node(x, y, z0, 1);
    const int quads[4][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}, {6, 7, 10, 9}, {7, 8, 11, 10}};
    for (int q = 0; q < 4; ++q) {
      g.quads.insert(g.quads.end(), quads[q], quads[q] + 4);
      g.quad_thick.push_back(t);
      g.quad_yarn.push_back(q < 2 ? 0 : 1);
    }
  }
  // The patch as a deck: both yarns elastic shells under single-surface contact, at rest.
  std::string deck(bool hold = false) const {
    std::string d = "*KEYWORD\n*CONTROL_TERMINATION\n3e-6,0\n";
    d += "*PART\nyarn0\n1,1,1\n*PART\nyarn1\n2,1,1\n*SECTION_SHELL\n1,2,1.0,1\n";
    d += std::to_string(t) + "," + std::to_string(t) + "," + std::to_string(t) + "," + std::to_string(t) + "\n";
    d += "*MAT_ELASTIC\n1,1440.0,90e9,0.3\n*NODE\n";
    char buf[160];
    for (size_t i = 0; i < g.node_yarn.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%zu,%.17g,%.17g,%.17g\n", i + 1, g.x[3 * i], g.x[3 * i + 1], g.x[3 * i + 2]);
      d += buf;
    }
    d += "*ELEMENT_SHELL\n";
    for (int q = 0; q < 4; ++q) {
      std::snprintf(buf, sizeof buf, "%d,%d,%d,%d,%d,%d\n", q + 1, g.quad_yarn[q] + 1, g.quads[4 * q] + 1,
                    g.quads[4 * q + 1] + 1, g.quads[4 * q + 2] + 1, g.quads[4 * q + 3] + 1);
      d += buf;
    }
    d += "*SET_PART_LIST\n1\n1,2\n*CONTACT_AUTOMATIC_SINGLE_SURFACE\n1,0,2,0\n0,0,0,0,0,0,0,0\n0.1,0.1\n";
    // hold: yarn 1's middle nodes (over the ridge, ids 8 and 11) held in x and y. IGNORE 0
    // does not move a held node, so the penalty pushes them (along z: from the crease up).
    if (hold) d += "*SET_NODE_LIST\n1\n8,11\n*BOUNDARY_SPC_SET\n1,0,1,1,0\n";
    d += "*END\n";
    return d;
  }
  // The run's result: at rest, without contact forces, kinetic and sliding energy stay 0.
  weft::RunResult run(bool hold = false) const {
    weft::Model model = weft::read_deck_text(deck(hold), "roof.k", *plugins());
    weft::RunOptions o;
    o.write_files = false;
    o.progress = 0;
    weft::Solver solver(model, plugins(), o);
    return solver.run();
  }
};

}  // namespace

// The penetration the weaver removes is the one the contact finds. The node line of yarn 1 over
// the crease of yarn 0 projects into the interior of neither roof strip (it is beyond the ridge
// of both), so a measure of interior projections found nothing while the contact, whose shell
// surface is rounded by t/2 around every edge, pushed it with the depth gap - distance to the
// crease: 0.02 mm here. The written layer kept such pairs at every crossing apex and crease.
// (A deck run as it is now has such nodes moved onto the surface at t = 0 by IGNORE 0; the
// weaver's layers are written without them, so their runs move nothing.)
TEST(Weave, penetration_measure_sees_edge_contacts_the_contact_sees) {
  Roof roof;
  const double gap = roof.t;  // half the node's thickness and half the strip's
  // The contact sees it. Run as it is, IGNORE 0 moves the two nodes over the ridge onto the
  // roof's surface before the first cycle, by the depth the contact measures: its contact
  // thickness is t/2 + the node's t/2 capped by SSTHK 0 (the deck's default) at 0.4 x the
  // shortest edge of yarn 1's elements (0.2 len): 9e-5 m, not the weaver's t (its patch has no
  // SSTHK), so 1e-5 m deep where the weaver measures 2e-5 m.
  const weft::RunResult as_built = roof.run();
  const double tc = 0.5 * roof.t + 0.5 * std::min(roof.t, 0.4 * 0.2 * roof.len);
  ASSERT_EQ(as_built.initial_moves.size(), 2u);
  for (const auto& m : as_built.initial_moves) {
    EXPECT_TRUE(m.node == 8 || m.node == 11) << m.node;
    EXPECT_FALSE(m.held);
    EXPECT_NEAR(m.depth, tc - roof.z0, 1e-9 * gap) << "node " << m.node;
    EXPECT_NEAR(m.distance, tc - roof.z0, 1e-9 * gap) << "node " << m.node;
  }
  // Moved to the contact thickness (shells: t_c > 0, SSTHK 0 cap included), they are not
  // pushed: the patch stays at rest.
  EXPECT_EQ(as_built.status, weft::RunResult::Status::completed) << as_built.message;
  EXPECT_LT(as_built.energies.kinetic, 1e-25);
  EXPECT_LT(std::fabs(as_built.energies.sliding), 1e-25);
  // With those two nodes held (in x and y: not moved), at rest, the roof pushes yarn 1 away
  // with energy from nothing, and weft's energy check stops the run for it.
  const weft::RunResult before = roof.run(true);
  const double ke_before = before.energies.kinetic;
  std::printf("roof as built: kinetic %.4g J, sliding %.4g J, %s\n", ke_before,
              before.energies.sliding, before.message.c_str());
  EXPECT_GT(ke_before, 0.0);
  EXPECT_LT(before.energies.sliding, -0.5 * ke_before);
  // The weaver sees the same depth.
  EXPECT_NEAR(weft::weave::max_penetration(roof.g), gap - roof.z0, 1e-9 * gap);
  int moved = 0;
  const double largest = weft::weave::remove_penetrations(roof.g, moved);
  EXPECT_EQ(moved, 2);  // the two nodes over the ridge
  EXPECT_NEAR(largest, gap - roof.z0, 0.01 * gap);
  EXPECT_EQ(weft::weave::max_penetration(roof.g), 0.0);
  // And the moved patch stays at rest under the contact.
  const weft::RunResult after = roof.run();
  std::printf("roof after remove_penetrations: kinetic %.4g J, sliding %.4g J, %lld cycles\n",
              after.energies.kinetic, after.energies.sliding, static_cast<long long>(after.cycles));
  EXPECT_EQ(after.status, weft::RunResult::Status::completed) << after.message;
  EXPECT_TRUE(after.initial_moves.empty()) << "IGNORE 0 finds nothing left to move";
  EXPECT_GT(after.cycles, 50);
  EXPECT_LT(after.energies.kinetic, 1e-12 * ke_before);
  EXPECT_EQ(after.energies.sliding, 0.0);
}

// Measurement harness (skipped unless WEAVE_RECIPE names a recipe file): weaves it and prints
// the report, e.g. WEAVE_RECIPE=examples/woven_layer/quarter_10x10.toml build/tests/test_weave
// --gtest_filter=Weave.measure_recipe
TEST(Weave, measure_recipe) {
  const char* path = std::getenv("WEAVE_RECIPE");
  if (!path) GTEST_SKIP() << "WEAVE_RECIPE not set";
  std::FILE* f = std::fopen(path, "rb");
  ASSERT_TRUE(f) << path;
  std::string text;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  weft::weave::WeaveOptions o;
  o.registry = plugins();
  o.progress = [](const std::string& s) { std::printf("%s\n", s.c_str()); };
  const auto L = weft::weave::weave(text, path, o);
  std::printf("%s\ninclude: %zu bytes\n", L.meta["report"].dump(1).c_str(), L.include_k.size());
}
