// *MAT_ELASTIC (elastic.so): closed-form single-point answers of linear elasticity.
// Tolerances: the law is linear and exact, so results agree with the closed forms to round-off;
// 1e-12 relative leaves room for a few additions of numbers of different size.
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

constexpr double kRo = 7850.0, kE = 210e9, kNu = 0.3;
constexpr double kTol = 1e-12;

std::shared_ptr<weft::Material> steel() {
  return create("elastic", given({{"RO", kRo}, {"E", kE}, {"PR", kNu}}));
}

TEST(Elastic, registered_under_keyword_and_alias) {
  const auto& f = factory("elastic");
  EXPECT_EQ(registry().material_for_keyword("*MAT_ELASTIC"), &f);
  EXPECT_EQ(registry().material_for_keyword("*MAT_001"), &f);
  ASSERT_EQ(f.keyword.cards.size(), 1u);
  EXPECT_EQ(f.keyword.cards[0].size(), 8u);
  EXPECT_EQ(f.keyword.cards[0][0], "MID");
  // Every card field except MID and "-" is declared (that is how the reader finds its spec).
  for (const auto& card : f.keyword.cards)
    for (const auto& field : card)
      if (field != "MID" && field != "-") {
        EXPECT_NE(f.spec.find(field), nullptr) << field;
      }
}

TEST(Elastic, uniaxial_stress_gives_E) {
  // Strain of a uniaxial stress state: exx = s/E, eyy = ezz = -nu s/E.
  Point p(steel(), weft::StressMode::solid);
  const double exx = 1e-3;
  ASSERT_EQ(p.step({exx, -kNu * exx, -kNu * exx, 0, 0, 0}), weft::Status::ok);
  EXPECT_NEAR(p.sig[0], kE * exx, kTol * kE * exx);
  for (int k = 1; k < 6; ++k) EXPECT_NEAR(p.sig[k], 0.0, kTol * kE * exx) << k;
}

TEST(Elastic, uniaxial_strain_gives_lambda_plus_2G) {
  Point p(steel(), weft::StressMode::solid);
  const double g = kE / (2 * (1 + kNu)), lambda = kE * kNu / ((1 + kNu) * (1 - 2 * kNu));
  const double exx = 1e-3;
  ASSERT_EQ(p.step({exx, 0, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_NEAR(p.sig[0], (lambda + 2 * g) * exx, kTol * kE * exx);
  EXPECT_NEAR(p.sig[1], lambda * exx, kTol * kE * exx);
  EXPECT_NEAR(p.sig[2], lambda * exx, kTol * kE * exx);
}

TEST(Elastic, engineering_shear_gives_G_gamma) {
  // deps carries engineering shear gamma = 2 eps, so tau = G gamma (not 2 G gamma).
  Point p(steel(), weft::StressMode::solid);
  const double g = kE / (2 * (1 + kNu));
  ASSERT_EQ(p.step({0, 0, 0, 1e-3, 2e-3, 3e-3}), weft::Status::ok);
  EXPECT_NEAR(p.sig[3], g * 1e-3, kTol * g * 1e-3);
  EXPECT_NEAR(p.sig[4], g * 2e-3, kTol * g * 1e-3);
  EXPECT_NEAR(p.sig[5], g * 3e-3, kTol * g * 1e-3);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(p.sig[k], 0.0);
}

TEST(Elastic, increments_accumulate_hypoelastically) {
  // sig_new = sig_old + C deps: 100 small steps equal one large one.
  Point a(steel(), weft::StressMode::solid), b(steel(), weft::StressMode::solid);
  const Voigt d = {1e-5, -2e-6, 3e-6, 4e-6, -1e-6, 2e-6};
  for (int i = 0; i < 100; ++i) a.step(d);
  Voigt d100;
  for (int k = 0; k < 6; ++k) d100[k] = 100 * d[k];
  b.step(d100);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a.sig[k], b.sig[k], 1e-10 * kE * 1e-3) << k;
}

TEST(Elastic, plane_stress_writes_thickness_strain) {
  // sigma_zz = 0 needs d eps_zz = -nu/(1-nu) (d eps_xx + d eps_yy); the in-plane stress is the
  // plane-stress Hooke law E/(1-nu^2) [1 nu; nu 1].
  Point p(steel(), weft::StressMode::plane_stress);
  const double exx = 1e-3, eyy = -4e-4;
  ASSERT_EQ(p.step({exx, eyy, 12345.0 /* must be overwritten */, 5e-4, 0, 0}), weft::Status::ok);
  EXPECT_NEAR(p.last_deps[2], -kNu / (1 - kNu) * (exx + eyy), kTol * exx);
  EXPECT_EQ(p.sig[2], 0.0);
  const double q = kE / (1 - kNu * kNu);
  EXPECT_NEAR(p.sig[0], q * (exx + kNu * eyy), kTol * kE * exx);
  EXPECT_NEAR(p.sig[1], q * (eyy + kNu * exx), kTol * kE * exx);
  EXPECT_NEAR(p.sig[3], kE / (2 * (1 + kNu)) * 5e-4, kTol * kE * exx);
}

TEST(Elastic, sound_speeds_solid_and_plane_stress) {
  const double k = kE / (3 * (1 - 2 * kNu)), g = kE / (2 * (1 + kNu));
  Point s(steel(), weft::StressMode::solid), m(steel(), weft::StressMode::plane_stress);
  s.step({0, 0, 0, 0, 0, 0});
  m.step({0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(s.sound_speed, std::sqrt((k + 4 * g / 3) / kRo), kTol * 6000);
  EXPECT_NEAR(m.sound_speed, std::sqrt(kE / (kRo * (1 - kNu * kNu))), kTol * 6000);
  const auto info = steel()->info();
  EXPECT_EQ(info.density, kRo);
  EXPECT_NEAR(info.bulk, k, kTol * k);
  EXPECT_NEAR(info.shear, g, kTol * g);
  EXPECT_EQ(info.state_size, 0);
}

TEST(Elastic, bad_poisson_ratio_message) {
  auto e = errors_for("elastic", given({{"RO", kRo}, {"E", kE}, {"PR", 0.6}}));
  EXPECT_TRUE(any_contains(e, "PR = 0.6 not in [0, 0.5)")) << joined(e);
  e = errors_for("elastic", given({{"RO", kRo}, {"E", kE}, {"PR", 0.5}}));
  EXPECT_TRUE(any_contains(e, "PR = 0.5 not in [0, 0.5)")) << joined(e);
}

TEST(Elastic, missing_modulus_and_beam_damping_are_refused) {
  auto e = errors_for("elastic", given({{"RO", kRo}, {"PR", kNu}}));
  EXPECT_TRUE(any_contains(e, "E is required")) << joined(e);
  e = errors_for("elastic", given({{"RO", kRo}, {"E", kE}, {"DA", 0.1}}));
  EXPECT_TRUE(any_contains(e, "DA = 0.1 not in [0, 0]")) << joined(e);
  // K is read and ignored (it belongs to *MAT_ELASTIC_FLUID): no message.
  e = errors_for("elastic", given({{"RO", kRo}, {"E", kE}, {"PR", kNu}, {"K", 1e9}}));
  EXPECT_TRUE(e.empty()) << joined(e);
}

}  // namespace
