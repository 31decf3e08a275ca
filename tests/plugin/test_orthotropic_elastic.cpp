// *MAT_ORTHOTROPIC_ELASTIC (orthotropic_elastic.so): plane-stress orthotropic membrane.
// Closed forms: the compliance with nu_ab / EA = nu_ba / EB and its rotation by the material
// angle (Jones, Mechanics of Composite Materials, eq. 2.80-2.82). The law is linear, so the
// answers hold to round-off; 1e-10 relative covers inverting a 3x3 stiffness probed from the law.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "params/resolve.h"
#include "plugin/loader.h"
#include "weft/material.h"
#include "weft/registry.h"
#include "material_point.h"

namespace {

using namespace weft_test;  // the shared single-point harness (material_point.h)

// The study's "successful" membrane (PHYSICS.md 1.2): E = 0.3 x 90 GPa along a, density
// 0.8 x 1440, G/E = 0.0042; EB and PRBA chosen so nu_ab = PRBA EA/EB = 0.3.
constexpr double kRo = 1152.0, kEa = 27e9, kEb = 9e9, kPrba = 0.1, kGab = 0.0042 * 27e9;
constexpr double kNuAb = kPrba * kEa / kEb;
constexpr double kTol = 1e-10;

weft::Params membrane(std::initializer_list<std::pair<const char*, double>> extra = {}) {
  weft::Params p = given({{"RO", kRo}, {"EA", kEa}, {"EB", kEb}, {"PRBA", kPrba}, {"GAB", kGab}});
  for (const auto& [k, v] : extra) p.set(k, v);
  return p;
}

/// In-plane stiffness (xx, yy, xy) the law applies at material angle theta, probed by unit
/// strain increments; returns the compliance (its inverse), engineering shear.
std::array<std::array<double, 3>, 3> probed_compliance(double theta) {
  auto mat = create("orthotropic_elastic", membrane());
  double c[3][3];
  const int comp[3] = {0, 1, 3};
  for (int j = 0; j < 3; ++j) {
    Point p(mat, weft::StressMode::plane_stress);
    p.angle = &theta;
    Voigt d{};
    d[comp[j]] = 1e-4;
    p.step(d);
    for (int i = 0; i < 3; ++i) c[i][j] = p.sig[comp[i]] / 1e-4;
  }
  const double det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) -
                     c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
                     c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
  std::array<std::array<double, 3>, 3> s{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      s[i][j] = (c[r0][c0] * c[r1][c1] - c[r0][c1] * c[r1][c0]) / det;
    }
  return s;
}

TEST(OrthotropicElastic, registered_with_four_cards_and_the_weft_extension_card) {
  const auto& f = factory("orthotropic_elastic");
  EXPECT_EQ(registry().material_for_keyword("*MAT_002"), &f);
  EXPECT_EQ(registry().material_for_keyword("*MAT_ORTHOTROPIC_ELASTIC"), &f);
  // LS-DYNA's four cards, then card 5: weft's de-crimping extension (test_membrane_decrimp).
  ASSERT_EQ(f.keyword.cards.size(), 5u);
  for (const auto& card : f.keyword.cards) {
    EXPECT_EQ(card.size(), 8u);
    for (const auto& field : card)
      if (field != "MID" && field != "-") {
        EXPECT_NE(f.spec.find(field), nullptr) << field;
      }
  }
  EXPECT_EQ(f.keyword.cards[1][3], "AOPT");
}

TEST(OrthotropicElastic, membrane_only) {
  auto m = create("orthotropic_elastic", membrane());
  EXPECT_FALSE(m->supports(weft::StressMode::solid));
  EXPECT_TRUE(m->supports(weft::StressMode::plane_stress));
}

TEST(OrthotropicElastic, uniaxial_stress_along_a_gives_EA) {
  // Strains of sigma_a = S alone: eps_a = S/EA, eps_b = -nu_ab S/EA.
  Point p(create("orthotropic_elastic", membrane()), weft::StressMode::plane_stress);
  const double s = 100e6;
  ASSERT_EQ(p.step({s / kEa, -kNuAb * s / kEa, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_NEAR(p.sig[0], s, kTol * s);
  EXPECT_NEAR(p.sig[1], 0.0, kTol * s);
  EXPECT_NEAR(p.sig[3], 0.0, kTol * s);
  EXPECT_EQ(p.sig[2], 0.0);
}

TEST(OrthotropicElastic, uniaxial_stress_along_b_gives_EB_with_PRBA) {
  // PRBA is nu_ba: sigma_b = S alone gives eps_b = S/EB, eps_a = -PRBA S/EB.
  Point p(create("orthotropic_elastic", membrane()), weft::StressMode::plane_stress);
  const double s = 100e6;
  ASSERT_EQ(p.step({-kPrba * s / kEb, s / kEb, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_NEAR(p.sig[0], 0.0, kTol * s);
  EXPECT_NEAR(p.sig[1], s, kTol * s);
}

TEST(OrthotropicElastic, rotated_90_degrees_swaps_axes) {
  // a along element y: a uniaxial stress along element x is a stress along b.
  Point p(create("orthotropic_elastic", membrane()), weft::StressMode::plane_stress);
  const double theta = std::numbers::pi / 2, s = 100e6;
  p.angle = &theta;
  ASSERT_EQ(p.step({s / kEb, -kPrba * s / kEb, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_NEAR(p.sig[0], s, kTol * s);
  EXPECT_NEAR(p.sig[1], 0.0, kTol * s);
  EXPECT_NEAR(p.sig[3], 0.0, kTol * s);
}

TEST(OrthotropicElastic, rotated_30_degrees_matches_closed_form_compliance) {
  // Transformed reduced compliance S_bar (Jones eq. 2.82), theta from element x to a.
  const double th = std::numbers::pi / 6, c = std::cos(th), s = std::sin(th);
  const double s11 = 1 / kEa, s22 = 1 / kEb, s12 = -kNuAb / kEa, s66 = 1 / kGab;
  const double c2 = c * c, sn2 = s * s;
  const double b11 = s11 * c2 * c2 + (2 * s12 + s66) * sn2 * c2 + s22 * sn2 * sn2;
  const double b22 = s11 * sn2 * sn2 + (2 * s12 + s66) * sn2 * c2 + s22 * c2 * c2;
  const double b12 = s12 * (sn2 * sn2 + c2 * c2) + (s11 + s22 - s66) * sn2 * c2;
  const double b66 =
      2 * (2 * s11 + 2 * s22 - 4 * s12 - s66) * sn2 * c2 + s66 * (sn2 * sn2 + c2 * c2);
  const double p1 = 2 * s11 - 2 * s12 - s66, p2 = 2 * s22 - 2 * s12 - s66;
  const double b16 = p1 * s * c2 * c - p2 * sn2 * s * c;
  const double b26 = p1 * sn2 * s * c - p2 * s * c2 * c;
  const auto sb = probed_compliance(th);
  EXPECT_NEAR(sb[0][0], b11, kTol * b11);
  EXPECT_NEAR(sb[1][1], b22, kTol * b22);
  EXPECT_NEAR(sb[0][1], b12, kTol * std::fabs(b66));
  EXPECT_NEAR(sb[2][2], b66, kTol * b66);
  EXPECT_NEAR(sb[0][2], b16, kTol * std::fabs(b66));
  EXPECT_NEAR(sb[1][2], b26, kTol * std::fabs(b66));
  EXPECT_NEAR(sb[1][0], sb[0][1], kTol * std::fabs(b66));  // symmetric compliance
  // With the membrane's G/E = 0.0042 the off-axis modulus is shear-dominated: far below EB
  // (about 0.6 GPa against 9 GPa), which is why the membrane is soft on the diagonal.
  EXPECT_LT(1 / sb[0][0], 0.1 * kEb);
}

TEST(OrthotropicElastic, material_BETA_adds_to_element_angle_for_AOPT_0) {
  // AOPT 0 with BETA = 90 deg in the card behaves as material_angle = 90 deg.
  Point p(create("orthotropic_elastic", membrane({{"AOPT", 0}, {"BETA", 90}})),
          weft::StressMode::plane_stress);
  const double s = 100e6;
  ASSERT_EQ(p.step({s / kEb, -kPrba * s / kEb, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_NEAR(p.sig[0], s, kTol * s);
  EXPECT_NEAR(p.sig[1], 0.0, kTol * s);
}

TEST(OrthotropicElastic, thickness_strain_from_EC) {
  // eps_c = -(nu_ca sigma_a + nu_cb sigma_b) / EC; EC blank: no thickness change.
  Point p(create("orthotropic_elastic", membrane({{"EC", 5e9}, {"PRCA", 0.2}, {"PRCB", 0.4}})),
          weft::StressMode::plane_stress);
  const double s = 100e6;
  p.step({s / kEa, -kNuAb * s / kEa, 99.0, 0, 0, 0});
  EXPECT_NEAR(p.last_deps[2], -0.2 * s / 5e9, kTol * s / 5e9);
  Point q(create("orthotropic_elastic", membrane()), weft::StressMode::plane_stress);
  q.step({s / kEa, 0, 99.0, 0, 0, 0});
  EXPECT_EQ(q.last_deps[2], 0.0);
}

TEST(OrthotropicElastic, wave_speed_inputs) {
  // PHYSICS.md 3: membrane wave speeds sqrt(EA/rho) along a and sqrt(G/rho) in shear come from
  // info(); the stable-step speed is the plate speed along a, sqrt(EA / (rho (1 - nu_ab nu_ba))).
  auto m = create("orthotropic_elastic", membrane({{"AOPT", 2}, {"A1", 1}, {"A2", 1}}));
  const auto info = m->info();
  EXPECT_EQ(info.density, kRo);
  EXPECT_EQ(info.youngs, kEa);
  EXPECT_EQ(info.shear, kGab);
  EXPECT_NEAR(std::sqrt(info.youngs / info.density), 4841.23, 0.01);
  EXPECT_NEAR(std::sqrt(info.shear / info.density), 313.75, 0.01);
  EXPECT_EQ(info.aopt, 2);
  EXPECT_EQ(info.a_vector[0], 1.0);
  EXPECT_EQ(info.a_vector[1], 1.0);
  EXPECT_EQ(info.a_vector[2], 0.0);
  Point p(m, weft::StressMode::plane_stress);
  p.step({0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(p.sound_speed, std::sqrt(kEa / (kRo * (1 - kNuAb * kPrba))), 1e-12 * 5000);
}

TEST(OrthotropicElastic, unsupported_AOPT_is_refused) {
  auto e = errors_for("orthotropic_elastic", membrane({{"AOPT", 3}}));
  EXPECT_TRUE(any_contains(e, "AOPT = 3 not supported")) << joined(e);
  e = errors_for("orthotropic_elastic", membrane({{"AOPT", -1}}));
  EXPECT_TRUE(any_contains(e, "AOPT = -1")) << joined(e);
  e = errors_for("orthotropic_elastic", membrane({{"AOPT", 2}}));  // no A vector given
  EXPECT_TRUE(any_contains(e, "A1 A2 A3")) << joined(e);
  EXPECT_TRUE(errors_for("orthotropic_elastic", membrane({{"AOPT", 0}})).empty());
}

TEST(OrthotropicElastic, non_positive_definite_stiffness_is_refused) {
  // PRBA^2 EA/EB >= 1 makes 1 - nu_ab nu_ba <= 0.
  auto e = errors_for("orthotropic_elastic", membrane({{"PRBA", 0.6}}));
  EXPECT_TRUE(any_contains(e, "PRBA = 0.6")) << joined(e);
  EXPECT_TRUE(any_contains(e, "positive definite")) << joined(e);
  e = errors_for("orthotropic_elastic", membrane({{"EA", -1}}));
  EXPECT_TRUE(any_contains(e, "EA = -1 not in (0, inf]")) << joined(e);
  e = errors_for("orthotropic_elastic", membrane({{"G", 1e6}}));
  EXPECT_TRUE(any_contains(e, "G, SIGF")) << joined(e);
}

}  // namespace
