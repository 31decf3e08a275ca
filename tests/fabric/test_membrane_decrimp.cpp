// weft's de-crimping membrane (orthotropic_elastic card 5, EPCA EPCB RLOA RLOB; a weft
// extension, not in LS-DYNA's *MAT_002): along a fibre direction the stress is
//   sigma(e) = r E e                 for e <= e_c   (compression included)
//   sigma(e) = r E e_c + E (e - e_c)  for e >  e_c
// of the total fibre strain e. Checks: the uniaxial stress against this closed form, the
// elastic work against its potential and its return on unloading (no energy from nothing),
// the wave speed measured with the CWPE utility (waves.h) at small amplitude, sqrt(r E / rho),
// and on a strip stretched beyond e_c, sqrt(E / rho), the refusals, and the calibration's
// rewriting of a layer include (card 5 added).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "calibrate.h"
#include "deck_builder.h"
#include "impact.h"
#include "run_deck.h"
#include "io/keyword_reader.h"
#include "material_point.h"
#include "time/solver.h"
#include "waves.h"

namespace wf = weft::fabric;
using weft::testing::DeckBuilder;
using weft::testing::plugins;
using namespace weft_test;

namespace {

// Membrane: the study's density, EA = 27 GPa, EB = 13.5 GPa; a de-crimps at 0.1 % with a
// quarter of EA below it, b at 0.2 % with 0.4 EB.
constexpr double kRho = 1152.0, kEa = 27e9, kEb = 13.5e9, kG = 0.0042 * 27e9;
constexpr double kEpa = 1e-3, kRa = 0.25, kEpb = 2e-3, kRb = 0.4;

weft::Params decrimp(std::initializer_list<std::pair<const char*, double>> extra = {}) {
  weft::Params p = given({{"RO", kRho}, {"EA", kEa}, {"EB", kEb}, {"GAB", kG}, {"EPCA", kEpa},
                          {"EPCB", kEpb}, {"RLOA", kRa}, {"RLOB", kRb}});
  for (const auto& [k, v] : extra) p.set(k, v);
  return p;
}

// The closed forms of the file comment, and their potential W = integral sigma de.
double sigma_cf(double e, double E, double ec, double r) {
  return e <= ec ? r * E * e : r * E * ec + E * (e - ec);
}
double work_cf(double e, double E, double ec, double r) {
  if (e <= ec) return 0.5 * r * E * e * e;
  return 0.5 * r * E * ec * ec + r * E * ec * (e - ec) + 0.5 * E * (e - ec) * (e - ec);
}

}  // namespace

TEST(DecrimpMembrane, card_5_is_the_weft_extension) {
  const auto& f = factory("orthotropic_elastic");
  ASSERT_EQ(f.keyword.cards.size(), 5u);
  EXPECT_EQ(f.keyword.cards[4][0], "EPCA");
  EXPECT_EQ(f.keyword.cards[4][3], "RLOB");
  EXPECT_EQ(f.keyword.required_cards, 2);
  EXPECT_EQ(create("orthotropic_elastic", decrimp())->info().state_size, 2);
  // Without the extension the law keeps no history (the linear law as before).
  EXPECT_EQ(create("orthotropic_elastic", given({{"RO", kRho}, {"EA", kEa}, {"EB", kEb}, {"GAB", kG}}))
                ->info()
                .state_size,
            0);
}

TEST(DecrimpMembrane, uniaxial_fibre_stretch_follows_the_piecewise_closed_form) {
  // Along a (and, turned 90 degrees, along b): stretch in 400 equal steps to 4 e_c, then
  // back to -e_c (compression keeps the low stiffness). Every step against the closed form.
  for (int axis = 0; axis < 2; ++axis) {
    const double E = axis ? kEb : kEa, ec = axis ? kEpb : kEpa, r = axis ? kRb : kRa;
    Point p(create("orthotropic_elastic", decrimp()), weft::StressMode::plane_stress);
    const double theta = axis ? M_PI / 2 : 0.0;
    p.angle = &theta;  // b along element x
    double e = 0.0;
    auto go = [&](double target, int n) {
      const double de = (target - e) / n;
      for (int k = 0; k < n; ++k) {
        ASSERT_EQ(p.step({de, 0, 0, 0, 0, 0}), weft::Status::ok);
        e += de;
        const double s = sigma_cf(e, E, ec, r);
        ASSERT_NEAR(p.sig[0], s, 1e-9 * E * ec) << "axis " << axis << " e " << e;
        ASSERT_NEAR(p.sig[1], 0.0, 1e-9 * E * ec);
        ASSERT_NEAR(p.sig[3], 0.0, 1e-9 * E * ec);
      }
    };
    go(4 * ec, 400);
    EXPECT_NEAR(p.sig[0], r * E * ec + 3 * E * ec, 1e-9 * E * ec);  // 3.25 / 3.4 E e_c
    go(-ec, 500);
    EXPECT_NEAR(p.sig[0], -r * E * ec, 1e-9 * E * ec);
    EXPECT_NEAR(p.state[axis], -ec, 1e-15);  // the history is the fibre strain
  }
}

TEST(DecrimpMembrane, elastic_work_is_the_potential_and_comes_back_on_unloading) {
  // Work sum of mid-step stress x strain increment along a closed path in (e_a, e_b, gamma):
  // stretch a to 5 e_c, then b to 3 e_c with shear, unload a, unload b and shear. At the
  // peak the work is W_a + W_b + G gamma^2 / 2 to the trapezoid error of the kink's step;
  // around the closed path it is zero to round-off: each component is unloaded through the
  // strains it was loaded through (1000 equal steps each way), so a law whose stress depends
  // on the path (a lagged tangent, say) would leave about 1e-7 of the peak work here.
  Point p(create("orthotropic_elastic", decrimp()), weft::StressMode::plane_stress);
  double work = 0.0;
  std::array<double, 3> e{0, 0, 0};
  auto leg = [&](std::array<double, 3> to, int n) {
    const std::array<double, 3> d{(to[0] - e[0]) / n, (to[1] - e[1]) / n, (to[2] - e[2]) / n};
    for (int k = 0; k < n; ++k) {
      const Voigt s0 = p.sig;
      ASSERT_EQ(p.step({d[0], d[1], 0, d[2], 0, 0}), weft::Status::ok);
      work += 0.5 * ((s0[0] + p.sig[0]) * d[0] + (s0[1] + p.sig[1]) * d[1] + (s0[3] + p.sig[3]) * d[2]);
      for (int j = 0; j < 3; ++j) e[j] += d[j];
    }
  };
  const double g = 0.01;
  leg({5 * kEpa, 0, 0}, 1000);
  leg({5 * kEpa, 3 * kEpb, g}, 1000);
  const double w_peak = work_cf(5 * kEpa, kEa, kEpa, kRa) + work_cf(3 * kEpb, kEb, kEpb, kRb) + 0.5 * kG * g * g;
  EXPECT_NEAR(work / w_peak, 1.0, 1e-5) << "work " << work << " potential " << w_peak;
  leg({0, 3 * kEpb, g}, 1000);
  leg({0, 0, 0}, 1000);
  std::printf("peak work %.6g J/m^3 (potential %.6g), after the closed path %.3g J/m^3\n", w_peak, w_peak, work);
  EXPECT_LT(std::fabs(work), 1e-9 * w_peak);
  for (int k : {0, 1, 3}) EXPECT_NEAR(p.sig[k], 0.0, 1e-9 * kEa * kEpa);
}

TEST(DecrimpMembrane, refuses_what_it_cannot_apply) {
  auto e = errors_for("orthotropic_elastic", decrimp({{"RLOA", 0.0}}));
  EXPECT_TRUE(any_contains(e, "EPCA > 0 needs RLOA")) << joined(e);
  e = errors_for("orthotropic_elastic", decrimp({{"EPCB", 0.0}}));
  EXPECT_TRUE(any_contains(e, "RLOB = 0.4 without EPCB")) << joined(e);
  e = errors_for("orthotropic_elastic", decrimp({{"PRBA", 0.1}}));
  EXPECT_TRUE(any_contains(e, "PRBA = 0.1 with the de-crimping extension")) << joined(e);
  e = errors_for("orthotropic_elastic", decrimp({{"RLOA", 1.5}}));
  EXPECT_FALSE(e.empty());  // out of (0, 1]
  e = errors_for("orthotropic_elastic", decrimp({{"EPCA", -1e-3}}));
  EXPECT_FALSE(e.empty());
  EXPECT_TRUE(errors_for("orthotropic_elastic", decrimp()).empty()) << joined(errors_for("orthotropic_elastic", decrimp()));
  // A deck: card 5 read by name; a de-crimping field on a card-2-only deck is impossible.
  const std::string deck =
      "*KEYWORD\n*MAT_ORTHOTROPIC_ELASTIC\n1,1152,27e9,27e9,0,0,0,0\n1.1e8,0,0,0\n0,0,0,0,0,0,1,0\n"
      "0,0,0,0,0,0,0,0\n0.001,0.001,0.25,0.25\n*END\n";
  const weft::Model m = weft::read_deck_text(deck, "card5.k", *plugins());
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].fields.get("EPCA"), 0.001);
  EXPECT_EQ(m.materials[0].fields.get("RLOB"), 0.25);
  const std::string bad = "*KEYWORD\n*MAT_ORTHOTROPIC_ELASTIC\n1,1152,27e9,27e9,0,0.1,0,0\n1.1e8,0,0,0\n0,0,0,0,0,0,1,0\n"
                          "0,0,0,0,0,0,0,0\n0.001,0.001,0.25,0.25\n*END\n";
  weft::ReadOptions o;
  o.validate = true;
  std::string msg;
  try {
    weft::read_deck_text(bad, "card5_prba.k", *plugins(), o);
  } catch (const weft::InputError& x) {
    for (const auto& s : x.messages()) msg += s + "\n";
  }
  EXPECT_NE(msg.find("PRBA = 0.1 with the de-crimping extension"), std::string::npos) << msg;
}

// Plane longitudinal wave along a in a strip (x = a; PRBA 0, so the free long edges do not
// matter), driven at x = 0 by a velocity step dv, histories in nodout.csv read back and the
// arrival of the displacement level timed by the CWPE utility (speed_profile).
// pre_rate 0: the strip at rest, dv = 1 m/s gives a strain dv / c_low = 4e-4 < e_c: the
//   front travels at sqrt(RLOA EA / rho).
// pre_rate > 0: every node starts with v = pre_rate (x - L/2) and both ends keep it, a
//   homogeneous stretch (uniform stress: no node accelerates), past e_c at t = e_c / pre_rate;
//   the step dv is added to the x = 0 end at t1 (strain 1.5 e_c). The law is affine beyond
//   e_c, so the difference u - pre_rate (x - L/2) t is a linear wave at sqrt(EA / rho); the
//   Lagrangian speed is that over sqrt(stretch) (hypoelastic rate form), 0.2 % at the end
//   strain 0.45 %, inside the 2 %.
class DecrimpWave : public ::testing::TestWithParam<int> {};

TEST_P(DecrimpWave, measured_speed_is_sqrt_of_the_tangent_over_rho) {
  const bool pre = GetParam() == 1;
  const int nx = 120, ny = 2;
  const double length = 0.06, width = 2e-3, dv = 1.0;
  const double c_low = std::sqrt(kRa * kEa / kRho), c_high = std::sqrt(kEa / kRho);
  const double c = pre ? c_high : c_low;
  const double t1 = pre ? 5e-6 : 0.0;
  const double rate = pre ? 1.5 * kEpa / t1 : 0.0;
  const double end = t1 + 0.75 * length / c;
  DeckBuilder d;
  d.line("*KEYWORD");
  d.fmt("*CONTROL_TERMINATION\n%.10g,0", end);
  d.line("*PART").line("membrane").line("1,1,1");
  d.line("*SECTION_SHELL").line("1,2,1.0,1").line("1e-4,1e-4,1e-4,1e-4");
  d.line("*MAT_ORTHOTROPIC_ELASTIC").fmt("1,%.10g,%.10g,%.10g,0,0,0,0", kRho, kEa, kEb);
  d.fmt("%.10g,%.10g,%.10g,2", kG, kG, kG);
  d.line("0,0,0,1,0,0,1,0").line("0,0,0,0,0,0,0,0");
  d.fmt("%.10g,%.10g,%.10g,%.10g", kEpa, kEpb, kRa, kRb);
  d.shell_grid(nx, ny, length, width, 1, 1, 1, 0.0, -0.5 * width, 0);
  d.node_set(1, DeckBuilder::grid_column(nx, ny, 0));
  d.node_set(2, DeckBuilder::grid_column(nx, ny, nx));
  const double v_end = rate * 0.5 * length;  // |v| of the homogeneous stretch at the ends
  // The x = 0 end: -v_end, and from t1 the step dv (over 10 ns) the same way (more tension).
  d.line("*DEFINE_CURVE").line("1");
  if (pre) d.fmt("0.0,%.10g", -v_end).fmt("%.10g,%.10g", t1, -v_end);
  d.fmt("%.10g,%.10g", t1 + 1e-8, -v_end - dv).fmt("%.10g,%.10g", 1.0, -v_end - dv);
  d.line("*BOUNDARY_PRESCRIBED_MOTION_SET").line("1,1,0,1,1.0");
  if (pre) {
    d.line("*DEFINE_CURVE").line("2").line("0.0,1.0").line("1.0,1.0");
    d.line("*BOUNDARY_PRESCRIBED_MOTION_SET").fmt("2,1,0,2,%.10g", v_end);
    d.line("*INITIAL_VELOCITY_NODE");
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) d.fmt("%d,%.10g,0,0", 1 + j * (nx + 1) + i, rate * (length * i / nx - 0.5 * length));
  }
  d.line("*DATABASE_HISTORY_NODE");
  for (int i = 0; i <= nx; i += 5) d.fmt("%d", 1 + (ny / 2) * (nx + 1) + i);
  d.fmt("*DATABASE_NODOUT\n%.10g,0", 0.2 * (length / nx) / c_high);
  d.line("*END");
  const auto run = weft::testing::run_deck(d.text(), pre ? "fabric_pre" : "fabric_small");
  ASSERT_EQ(run.result.status, weft::RunResult::Status::completed);
  const auto& dir = run.dir;
  const weft::Model& model = *run.model;

  auto hist = wf::read_nodout_csv((dir / "nodout.csv").string());
  if (pre) {
    // The stretch did pass e_c: between the history nodes at 0.875 L and L (driven), which the
    // step never reaches by the end, the strain at the end is rate x end (> 1.5 e_c).
    const int64_t na = 1 + (ny / 2) * (nx + 1) + 105, nb = 1 + (ny / 2) * (nx + 1) + 120;
    const auto& ha = hist.at(na);
    const auto& hb = hist.at(nb);
    const double strain = (hb.u[0].back() - ha.u[0].back()) / (15 * length / nx);
    EXPECT_NEAR(strain, rate * hb.t.back(), 1e-3 * rate * hb.t.back());
    EXPECT_GT(strain, 1.5 * kEpa);
  }
  std::vector<wf::Candidate> cand;
  for (const auto& n : model.nodes) {
    auto it = hist.find(n.id);
    if (it == hist.end()) continue;
    it->second.x0 = n.x;
    cand.push_back({n.id, n.x});
    // The perturbation: the displacement less the homogeneous stretch's, and its clock from
    // t1 (the arrival level then times the step's front only).
    auto& h = it->second;
    wf::NodeHistory q;
    q.id = h.id;
    q.x0 = h.x0;
    for (size_t k = 0; k < h.t.size(); ++k) {
      if (h.t[k] < t1) continue;
      q.t.push_back(h.t[k]);
      q.u[0].push_back(h.u[0][k] - rate * (n.x[0] - 0.5 * length) * h.t[k]);
      q.u[1].push_back(h.u[1][k]);
      q.u[2].push_back(h.u[2][k]);
    }
    h = q;
  }
  wf::LineSpec line{wf::LineSpec::Dir::x, 0.01, 0.035, 0.005, 0.2e-3};
  std::vector<const wf::NodeHistory*> nodes;
  for (int64_t id : wf::line_nodes(cand, line)) nodes.push_back(&hist.at(id));
  ASSERT_EQ(nodes.size(), 6u);
  const wf::SpeedProfile p = wf::speed_profile(nodes, wf::LineSpec::Dir::x, 0, 0.1 * length / c * dv);
  ASSERT_EQ(p.v.size(), 6u);
  std::printf("%s: measured %.1f m/s, closed form %.1f m/s (low %.1f, full %.1f)\n",
              pre ? "pre-strained beyond e_c" : "small amplitude", p.mean(), c, c_low, c_high);
  EXPECT_NEAR(p.mean() / c, 1.0, 0.02) << "measured " << p.mean() << " m/s, closed form " << c;
  for (size_t k = 0; k < p.v.size(); ++k)
    EXPECT_NEAR(p.v[k] / c, 1.0, 0.03) << "node " << p.ids[k] << " at s " << p.s[k];
  if (!HasFailure()) std::filesystem::remove_all(dir);
}
INSTANTIATE_TEST_SUITE_P(SmallAndPrestrained, DecrimpWave, ::testing::Values(0, 1));

// The calibration's include rewrite: a membrane with cards 1-2 only gets cards 3-4 (AOPT 0
// needs nothing from them) and card 5; the deck reads back with the de-crimping fields, and a
// linear membrane (crimp 0) is left without card 5.
TEST(DecrimpMembrane, with_membrane_adds_card_5) {
  const std::string inc = "*MAT_ORTHOTROPIC_ELASTIC +\n3,465.8,1.9e10,1.9e10,0,0,0,0\n1.2e8,0,0,0\n";
  wf::MembraneConstants m;
  m.rho = 500, m.E = 2e10, m.G = 1e8, m.eps_c = 0.004, m.r_low = 0.3;
  const std::string out = wf::with_membrane(inc, 3, m);
  const weft::Model mo = weft::read_deck_text("*KEYWORD\n" + out + "*END\n", "inc.k", *plugins());
  ASSERT_EQ(mo.materials.size(), 1u);
  const auto& f = mo.materials[0].fields;
  EXPECT_EQ(f.get("RO"), 500);
  EXPECT_EQ(f.get("EA"), 2e10);
  EXPECT_EQ(f.get("EPCA"), 0.004);
  EXPECT_EQ(f.get("EPCB"), 0.004);
  EXPECT_EQ(f.get("RLOA"), 0.3);
  EXPECT_EQ(f.get("RLOB"), 0.3);
  // Again on its own output: card 5 is replaced, not added twice.
  m.eps_c = 0.002;
  const std::string again = wf::with_membrane(out, 3, m);
  const weft::Model m2 = weft::read_deck_text("*KEYWORD\n" + again + "*END\n", "inc2.k", *plugins());
  EXPECT_EQ(m2.materials[0].fields.get("EPCA"), 0.002);
  m.eps_c = 0.0;
  EXPECT_EQ(wf::with_membrane(inc, 3, m).find("0.3,0.3"), std::string::npos);
}
