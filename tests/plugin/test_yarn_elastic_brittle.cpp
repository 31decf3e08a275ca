// *MAT_YARN_ELASTIC_BRITTLE (yarn_elastic_brittle.so): weft's yarn law that erodes at a total
// axial strain EPSF along the yarn (material a) axis. Strains are sums of a few increments, so
// closed forms hold to round-off (1e-12 relative); the failure threshold is bracketed at
// 1e-6 of EPSF on either side.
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

// Twaron yarn (PHYSICS.md 1): RO 1440, E 90 GPa, PR 0.3, failure strain 0.04.
constexpr double kRo = 1440.0, kE = 90e9, kNu = 0.3, kEpsf = 0.04;

std::shared_ptr<weft::Material> yarn(double epsc = 0.0) {
  return create("yarn_elastic_brittle",
                given({{"RO", kRo}, {"E", kE}, {"PR", kNu}, {"EPSF", kEpsf}, {"EPSC", epsc}}));
}

/// Stretch to `fraction` of EPSF along direction (cx, cy) of the element frame, in 10 steps.
void stretch(Point& p, double cx, double cy, double fraction) {
  const double e = fraction * kEpsf / 10;
  for (int i = 0; i < 10; ++i)
    ASSERT_EQ(p.step({e * cx * cx, e * cy * cy, 0, 2 * e * cx * cy, 0, 0}), weft::Status::ok);
}

TEST(YarnElasticBrittle, registered_under_its_own_keyword) {
  const auto& f = factory("yarn_elastic_brittle");
  EXPECT_EQ(registry().material_for_keyword("*MAT_YARN_ELASTIC_BRITTLE"), &f);
  const std::vector<std::string> card = {"MID", "RO", "E", "PR", "EPSF", "EPSC", "-", "-"};
  ASSERT_EQ(f.keyword.cards.size(), 1u);
  EXPECT_EQ(f.keyword.cards[0], card);
  EXPECT_NE(f.summary.find("EPSF"), std::string::npos);
}

TEST(YarnElasticBrittle, elastic_before_failure) {
  // Plane stress Hooke's law and the thickness strain -nu/(1-nu)(exx + eyy), as MAT_001.
  Point p(yarn(), weft::StressMode::plane_stress);
  const double e = 0.01;
  ASSERT_EQ(p.step({e, 0, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_NEAR(p.sig[0], kE / (1 - kNu * kNu) * e, 1e-12 * kE * e);
  EXPECT_NEAR(p.sig[1], kE * kNu / (1 - kNu * kNu) * e, 1e-12 * kE * e);
  EXPECT_EQ(p.sig[2], 0.0);
  EXPECT_NEAR(p.last_deps[2], -kNu / (1 - kNu) * e, 1e-12 * e);
  EXPECT_NEAR(p.state[0], e, 1e-12 * e);
  EXPECT_NEAR(p.sound_speed, std::sqrt(kE / (kRo * (1 - kNu * kNu))), 1e-9);
}

TEST(YarnElasticBrittle, fails_at_EPSF_along_the_yarn_axis) {
  Point p(yarn(), weft::StressMode::plane_stress);
  stretch(p, 1, 0, 1 - 1e-6);
  EXPECT_EQ(p.alive, 1) << "failed below EPSF";
  EXPECT_GT(p.sig[0], 0.0);
  ASSERT_EQ(p.step({2e-6 * kEpsf, 0, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_EQ(p.alive, 0) << "did not fail at EPSF";
  EXPECT_GE(p.state[0], kEpsf);
  for (double s : p.sig) EXPECT_EQ(s, 0.0);
}

TEST(YarnElasticBrittle, does_not_fail_along_the_transverse_axis) {
  // Twice EPSF across the yarn leaves it intact (the axial strain is the Poisson-free a-a
  // component, here zero).
  Point p(yarn(), weft::StressMode::plane_stress);
  stretch(p, 0, 1, 2.0);
  EXPECT_EQ(p.alive, 1);
  EXPECT_NEAR(p.state[0], 0.0, 1e-15);
  EXPECT_GT(p.sig[1], 0.0);
}

TEST(YarnElasticBrittle, follows_the_material_angle) {
  // Yarn axis along element y: y fails, x does not. At 30 deg the axial strain is the rotated
  // component c^2 exx + s^2 eyy + c s gxy.
  const double quarter = std::numbers::pi / 2, th = std::numbers::pi / 6;
  Point y(yarn(), weft::StressMode::plane_stress), x(yarn(), weft::StressMode::plane_stress);
  y.angle = &quarter;
  x.angle = &quarter;
  stretch(y, 0, 1, 1 + 1e-6);
  stretch(x, 1, 0, 2.0);
  EXPECT_EQ(y.alive, 0);
  EXPECT_EQ(x.alive, 1);
  Point a(yarn(), weft::StressMode::plane_stress);
  a.angle = &th;
  stretch(a, std::cos(th), std::sin(th), 1 - 1e-6);
  EXPECT_EQ(a.alive, 1);
  EXPECT_NEAR(a.state[0], (1 - 1e-6) * kEpsf, 1e-12 * kEpsf);
  ASSERT_EQ(a.step({0, 4e-6 * kEpsf, 0, 0, 0, 0}), weft::Status::ok);  // s^2 = 1/4 of it axial
  EXPECT_EQ(a.alive, 0);
}

TEST(YarnElasticBrittle, solid_mode_uses_local_x_and_optional_compression_limit) {
  Point p(yarn(0.01), weft::StressMode::solid);
  ASSERT_EQ(p.step({-0.0099, 0, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_EQ(p.alive, 1);
  const double lambda = kE * kNu / ((1 + kNu) * (1 - 2 * kNu)), g = kE / (2 * (1 + kNu));
  EXPECT_NEAR(p.sig[0], -(lambda + 2 * g) * 0.0099, 1e-12 * kE * 0.01);
  ASSERT_EQ(p.step({-0.0002, 0, 0, 0, 0, 0}), weft::Status::ok);
  EXPECT_EQ(p.alive, 0);
  // EPSC = 0: no compressive failure however far it goes.
  Point q(yarn(), weft::StressMode::solid);
  q.step({-0.5, 0, 0, 0, 0, 0});
  EXPECT_EQ(q.alive, 1);
}

TEST(YarnElasticBrittle, bad_parameters_name_their_fields) {
  auto e = errors_for("yarn_elastic_brittle", given({{"RO", kRo}, {"E", kE}, {"PR", kNu}}));
  EXPECT_TRUE(any_contains(e, "EPSF is required")) << joined(e);
  e = errors_for("yarn_elastic_brittle",
                 given({{"RO", kRo}, {"E", kE}, {"PR", kNu}, {"EPSF", 0.0}}));
  EXPECT_TRUE(any_contains(e, "EPSF = 0 not in (0, inf]")) << joined(e);
  e = errors_for("yarn_elastic_brittle",
                 given({{"RO", kRo}, {"E", kE}, {"PR", 0.6}, {"EPSF", kEpsf}}));
  EXPECT_TRUE(any_contains(e, "PR = 0.6 not in [0, 0.5)")) << joined(e);
}

}  // namespace
