// Wave speeds measured the study's way and CWPE (db/fabric/waves.h): hand-made profiles with a
// known answer, synthetic histories with a known speed, and a real orthotropic membrane run
// whose nodout.csv is read back and whose measured speeds must be sqrt(E/rho) and sqrt(G/rho).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "calibrate.h"
#include "deck_builder.h"
#include "impact.h"
#include "run_deck.h"
#include "io/keyword_reader.h"
#include "time/solver.h"
#include "waves.h"

namespace wf = weft::fabric;
using weft::testing::DeckBuilder;
using weft::testing::plugins;

// v = 1 + s against v_ref = 1 on [0, 1]: int |s| / int (1 + s) = 0.5 / 1.5.
TEST(Cwpe, linear_against_constant_is_one_third) {
  EXPECT_NEAR(wf::cwpe({0.0, 1.0}, {1.0, 2.0}, {0.0, 0.5, 1.0}, {1.0, 1.0, 1.0}), 1.0 / 3.0, 1e-14);
}

// v = s against 0.5: the difference changes sign mid-way; exact |.| gives 0.25 / 0.5 (the
// trapezoid rule on the two end points would give 0.5 / 0.5).
TEST(Cwpe, sign_change_inside_a_segment_is_integrated_exactly) {
  EXPECT_NEAR(wf::cwpe({0.0, 1.0}, {0.0, 1.0}, {0.0, 1.0}, {0.5, 0.5}), 0.5, 1e-14);
}

// Different grids, partial overlap: v = 2 on [0, 2], v_ref = 1 + s on [0.25, 1.5]. Common
// range [0.25, 1.5]: int |1 - s| = 0.28125 + 0.125 = 0.40625; int |v| = 2.5 -> 0.1625. The
// denominator is the model's speed: swapped, int |v_ref| = 2.34375 -> 0.173333...
TEST(Cwpe, common_range_and_the_models_speed_in_the_denominator) {
  const std::vector<double> s{0.0, 0.5, 1.0, 2.0}, v{2.0, 2.0, 2.0, 2.0};
  const std::vector<double> sr{0.25, 0.75, 1.5}, vr{1.25, 1.75, 2.5};
  EXPECT_NEAR(wf::cwpe(s, v, sr, vr), 0.40625 / 2.5, 1e-14);
  EXPECT_NEAR(wf::cwpe(sr, vr, s, v), 0.40625 / 2.34375, 1e-14);
  EXPECT_THROW(wf::cwpe({0.0, 1.0}, {1.0, 1.0}, {2.0, 3.0}, {1.0, 1.0}), wf::WaveError);
  EXPECT_THROW(wf::cwpe({0.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}, {1.0, 1.0}), wf::WaveError);
}

// Synthetic ramp histories u = v0 (t - s/c)+: the level is reached at s/c + level/v0, so the
// measured speed is c at every node; a change of speed at s = 3 mm shows as the mean of the
// two segments at that node (the study's averaging).
TEST(SpeedProfile, synthetic_front_gives_its_speed_and_nodes_average_neighbours) {
  const double v0 = 2.0, level = 1e-6;
  auto arrival = [](double s) { return s <= 3e-3 ? s / 5000.0 : 3e-3 / 5000.0 + (s - 3e-3) / 1000.0; };
  std::vector<wf::NodeHistory> h(6);
  for (int k = 0; k < 6; ++k) {
    h[k].id = 10 + k;
    h[k].x0 = {k * 1e-3, 0.0, 0.0};
    for (int i = 0; i <= 4000; ++i) {
      const double t = i * 2.5e-9;
      h[k].t.push_back(t);
      h[k].u[0].push_back(-v0 * std::max(0.0, t - arrival(k * 1e-3)));  // sign: |u| is used
      h[k].u[1].push_back(0.0);
      h[k].u[2].push_back(0.0);
    }
  }
  std::vector<const wf::NodeHistory*> line;
  for (auto& x : h) line.push_back(&x);
  const wf::SpeedProfile p = wf::speed_profile(line, wf::LineSpec::Dir::x, 0, level);
  ASSERT_EQ(p.v.size(), 6u);
  EXPECT_NEAR(p.v[0], 5000.0, 5.0);
  EXPECT_NEAR(p.v[2], 5000.0, 5.0);
  EXPECT_NEAR(p.v[3], 3000.0, 3.0);  // (5000 + 1000) / 2
  EXPECT_NEAR(p.v[5], 1000.0, 1.0);
  // A level no node reaches is an error, not a silent empty profile.
  EXPECT_THROW(wf::speed_profile(line, wf::LineSpec::Dir::x, 0, 1.0), wf::WaveError);
}

// Stations: along x the nearest node to each station; along y = x the nodes on the diagonal.
TEST(SpeedProfile, line_nodes_pick_the_nearest_node_per_station) {
  std::vector<wf::Candidate> c;
  int id = 1;
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i) c.push_back({id++, {i * 0.5e-3, j * 0.5e-3, 0.0}});
  wf::LineSpec lx{wf::LineSpec::Dir::x, 1e-3, 4e-3, 1e-3, 0.2e-3};
  EXPECT_EQ(wf::line_nodes(c, lx), (std::vector<int64_t>{3, 5, 7, 9}));
  wf::LineSpec ld{wf::LineSpec::Dir::xy, 0.0, 2.0 * std::sqrt(2.0) * 1e-3, std::sqrt(2.0) * 0.5e-3, 0.1e-3};
  EXPECT_EQ(wf::line_nodes(c, ld), (std::vector<int64_t>{1, 13, 25, 37, 49}));
}

// A uniform orthotropic membrane (MAT_002, EA = 2 EB, PRBA 0) driven at its edge x = 0: the
// displacement level's arrival along x, read from weft's nodout.csv, travels at
// sqrt(EA/rho) (x displacement: longitudinal) and sqrt(GAB/rho) (y displacement: in-plane
// shear; the nodes are held in x so that the shear wave is plane). Within 2 %.
class MembraneWave : public ::testing::TestWithParam<int> {};

TEST_P(MembraneWave, measured_speed_is_the_closed_form) {
  const bool shear = GetParam() == 1;
  const int nx = 120, ny = 2;
  const double length = 0.06, width = 2e-3;
  const double rho = 1152.0, ea = 27e9, eb = 13.5e9, gab = 0.0042 * 27e9;
  const double c = shear ? std::sqrt(gab / rho) : std::sqrt(ea / rho);
  DeckBuilder d;
  d.line("*KEYWORD");
  d.fmt("*CONTROL_TERMINATION\n%.10g,0", 0.75 * length / c);
  d.line("*PART").line("membrane").line("1,1,1");
  d.line("*SECTION_SHELL").line("1,2,1.0,1").line("1e-4,1e-4,1e-4,1e-4");
  d.line("*MAT_ORTHOTROPIC_ELASTIC").fmt("1,%.10g,%.10g,%.10g,%.10g,0,0,0", rho, ea, eb, eb);
  d.fmt("%.10g,%.10g,%.10g,2", gab, gab, gab);
  d.line("0,0,0,1,0,0").line("0,0,0,0,0,0,0");
  d.shell_grid(nx, ny, length, width, 1, 1, 1, 0.0, -0.5 * width, shear ? 1 : 0);
  d.node_set(1, DeckBuilder::grid_column(nx, ny, 0));
  d.line("*DEFINE_CURVE").line("1").line("0.0,1.0").line("1.0,1.0");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_SET").fmt("1,%d,0,1,1.0", shear ? 2 : 1);
  // History: the centre line j = ny/2, every fifth node.
  d.line("*DATABASE_HISTORY_NODE");
  for (int i = 0; i <= nx; i += 5) d.fmt("%d", 1 + (ny / 2) * (nx + 1) + i);
  d.fmt("*DATABASE_NODOUT\n%.10g,0", 0.2 * (length / nx) / std::sqrt(ea / rho));
  d.line("*END");
  const auto dir = weft::testing::test_dir(shear ? "fabric_shear" : "fabric_long");
  std::ofstream((dir / "plate.k").string()) << d.text();
  weft::RunOptions opt;
  opt.out_dir = dir.string();
  const auto run = weft::testing::run_deck(d.text(), "plate", opt);
  ASSERT_EQ(run.result.status, weft::RunResult::Status::completed);
  const weft::Model& model = *run.model;

  auto hist_map = wf::read_nodout_csv((dir / "nodout.csv").string());
  std::vector<wf::Candidate> cand;
  for (const auto& n : model.nodes)
    if (hist_map.count(n.id)) {
      hist_map[n.id].x0 = n.x;
      cand.push_back({n.id, n.x});
    }
  // Stations every 5 mm from 10 to 35 mm (away from the driven edge's start-up).
  wf::LineSpec line{wf::LineSpec::Dir::x, 0.01, 0.035, 0.005, 0.2e-3};
  std::vector<const wf::NodeHistory*> nodes;
  for (int64_t id : wf::line_nodes(cand, line)) nodes.push_back(&hist_map.at(id));
  ASSERT_EQ(nodes.size(), 6u);
  // Level: the displacement the 1 m/s drive gives 0.1 L/c behind the front, far enough behind
  // it that the front's numerical spread (lumped mass, central differences) does not matter.
  const wf::SpeedProfile p = wf::speed_profile(nodes, wf::LineSpec::Dir::x, shear ? 1 : 0, 0.1 * length / c);
  ASSERT_EQ(p.v.size(), 6u);
  std::printf("%s: measured %.1f m/s, closed form %.1f m/s\n", shear ? "shear" : "longitudinal", p.mean(), c);
  EXPECT_NEAR(p.mean() / c, 1.0, 0.02) << "measured " << p.mean() << " m/s, closed form " << c;
  for (size_t k = 0; k < p.v.size(); ++k)
    EXPECT_NEAR(p.v[k] / c, 1.0, 0.03) << "node " << p.ids[k] << " at s " << p.s[k] << " arrival " << p.arrival[k];
  if (!HasFailure()) std::filesystem::remove_all(dir);
}
INSTANTIATE_TEST_SUITE_P(LongitudinalAndShear, MembraneWave, ::testing::Values(0, 1));

// The search (calibrate.h) on an analytic objective with a known minimum inside the bounds:
// Nelder-Mead in log(ratio) must get close to it within the evaluation budget, and a minimum
// outside the bounds must give the bound.

TEST(CalibrateSearch, finds_a_known_minimum_and_respects_bounds) {
  auto objective = [](const wf::MembraneRatios& target) {
    return [target](const wf::MembraneRatios& r) {
      wf::Evaluation e;
      e.r = r;
      const double a = std::log(r.density / target.density), b = std::log(r.modulus / target.modulus),
                   c = std::log(r.shear / target.shear);
      e.c.objective = a * a + 2 * b * b + 0.5 * c * c;
      return e;
    };
  };
  wf::SearchOptions so;
  so.max_evals = 120;
  const auto ev = wf::search_membrane(so, objective({0.6, 0.45, 0.003}));
  ASSERT_EQ(ev.size(), 120u);
  auto best = std::min_element(ev.begin(), ev.end(), [](auto& x, auto& y) { return x.c.objective < y.c.objective; });
  EXPECT_NEAR(best->r.density, 0.6, 0.01);
  EXPECT_NEAR(best->r.modulus, 0.45, 0.01);
  EXPECT_NEAR(best->r.shear, 0.003, 0.0001);
  EXPECT_DOUBLE_EQ(ev[0].r.density, 0.8);  // the first evaluation is the start
  // Minimum beyond the upper modulus bound (1.0): the search stays on the bound.
  const auto ev2 = wf::search_membrane(so, objective({0.8, 3.0, 0.0042}));
  for (const auto& e : ev2) EXPECT_LE(e.r.modulus, 1.0 + 1e-12);
  auto best2 = std::min_element(ev2.begin(), ev2.end(), [](auto& x, auto& y) { return x.c.objective < y.c.objective; });
  EXPECT_NEAR(best2->r.modulus, 1.0, 0.01);
}

// The membrane constants follow the weaver's rule (areal density ratio over the membrane
// thickness, E ratio of the yarn's, G/E), and the include's membrane card is rewritten.

TEST(CalibrateMembrane, constants_and_the_rewritten_membrane_card) {
  wf::LayerInput l;
  l.name = "t";
  l.recipe_toml = "[yarn]\nyoungs_modulus = 90e9\n";
  l.report = {{"areal_density", 0.28}, {"membrane", {{"thickness", 3.5e-4}}}};
  const wf::MembraneConstants m = wf::membrane_constants(l, {0.5, 0.2, 0.01});
  EXPECT_NEAR(m.rho, 0.5 * 0.28 / 3.5e-4, 1e-9);
  EXPECT_NEAR(m.E, 18e9, 1.0);
  EXPECT_NEAR(m.G, 0.18e9, 1e-3);
  const std::string inc = "*MAT_ELASTIC\n2,1440,9e10,0.3\n*MAT_ORTHOTROPIC_ELASTIC\n$ c\n3,632.9,2.7e10,2.7e10,0.0,0.0,0.0,0.0\n1.134e8,0.0,0.0,0\n*NODE\n";
  const std::string out = wf::with_membrane(inc, 3, m);
  EXPECT_NE(out.find("3,400,1.8e+10,1.8e+10,0.0,0.0,0.0,0.0\n180000000,0.0,0.0,0\n"), std::string::npos) << out;
  EXPECT_NE(out.find("*MAT_ELASTIC\n2,1440,9e10,0.3\n"), std::string::npos);
  EXPECT_THROW(wf::with_membrane(inc, 4, m), wf::WaveError);
}
