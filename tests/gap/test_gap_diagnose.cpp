// The diagnosis on the analytic Taylor stand-in (examples/gap_analytic), with synthetic
// "measurements" made by the stand-in itself with a known effect switched on and Gaussian noise
// at the stated uncertainty (0.5 % on length, 1 % on diameters): the right effect is named, a
// parallel rival makes a tie, no effect says "no gap", an effect outside the catalogue says
// "unexplained".
#include <gtest/gtest.h>

#include <random>

#include "campaign.h"
#include "diagnose.h"
#include "model.h"
#include "synthetic.h"

using namespace weft::gap;

namespace {

using synth::stand_in;
using synth::synthesize;

DiagnosisResult run(Campaign& c) {
  AnalyticTaylor m(c);
  return diagnose(c, m);
}

std::string names(const Verdict& v) {
  std::string s = v.kind + ":";
  for (const auto& e : v.effects) s += " " + e;
  return s;
}

const nlohmann::json* attribution(const DiagnosisResult& r, const std::string& e) {
  for (const auto& a : r.report["attribution"])
    if (a["effect"] == e) return &a;
  return nullptr;
}

}  // namespace

TEST(GapDiagnose, NamesRateHardeningAndBracketsItsConstant) {
  // The SRC interval is the profile-likelihood 95 % interval (diagnose.cpp): it may miss the
  // truth in 1 draw of 20, so 2 of the 3 seeds must bracket it (seed 3 misses: the truth sits at
  // delta chi^2 3.9 against 3.84, the edge at 3.07e4; the linearised interval, wider there by
  // luck, held it).
  int bracketed = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    Campaign c = stand_in();
    synthesize(c, {{"SRC", 3e4}, {"SRP", 2}}, seed);
    const DiagnosisResult r = run(c);
    ASSERT_EQ(r.verdict.kind, "named") << names(r.verdict) << " seed " << seed;
    EXPECT_EQ(r.verdict.effects, std::vector<std::string>{"rate_hardening"});
    const auto* a = attribution(r, "rate_hardening");
    ASSERT_NE(a, nullptr);
    const auto& src = (*a)["parameters"]["SRC"]["interval95"];
    EXPECT_EQ((*a)["parameters"]["SRC"]["interval_method"], "profile");
    bracketed += src.front().get<double>() < 3e4 && src.back().get<double>() > 3e4;
    // and never far off: within a factor 1.5 of the truth at its nearer edge
    EXPECT_LT(src.front().get<double>(), 4.5e4) << "seed " << seed;
    EXPECT_GT(src.back().get<double>(), 2e4) << "seed " << seed;
    // how far: the held-out gap shrinks to the noise level
    EXPECT_LT((*a)["rms_z_heldout_after"].get<double>(), 1.6);
    EXPECT_GT((*a)["rms_z_heldout_before"].get<double>(), 2.0);
    // the strength scale is a re-tuning of SIGY: the screening gives it (almost) nothing
    for (const auto& s : r.report["screening"]["effects"])
      if (s["effect"] == "strength_scale") { EXPECT_GT(s["mimicked_by_baseline"].get<double>(), 0.999); }
  }
  EXPECT_GE(bracketed, 2);
}

TEST(GapDiagnose, NamesFrictionAndHardeningByTheirSignatures) {
  Campaign c = stand_in();
  synthesize(c, {{"FRIC", 0.2}}, 4);
  DiagnosisResult r = run(c);
  EXPECT_EQ(names(r.verdict), "named: wall_friction");
  c = stand_in();
  synthesize(c, {{"ETAN", 5e8}}, 5);
  r = run(c);
  EXPECT_EQ(names(r.verdict), "named: hardening_modulus");
}

TEST(GapDiagnose, ParallelRivalMakesATieWithTheSeparatingCase) {
  Campaign c = stand_in();
  Effect visc;
  visc.name = "viscous_overstress";
  visc.description = "overstress SIGY VISC (v / 200)^0.55: nearly the rate term's shape";
  visc.params.push_back({"VISC", 0.05, 1.5, 0.5, false});
  visc.off["VISC"] = 0;
  c.effects.push_back(visc);
  synthesize(c, {{"SRC", 3e4}, {"SRP", 2}}, 1);
  const DiagnosisResult r = run(c);
  ASSERT_EQ(r.verdict.kind, "tie") << names(r.verdict);
  EXPECT_NE(std::find(r.verdict.effects.begin(), r.verdict.effects.end(), "rate_hardening"), r.verdict.effects.end());
  EXPECT_NE(std::find(r.verdict.effects.begin(), r.verdict.effects.end(), "viscous_overstress"),
            r.verdict.effects.end());
  EXPECT_FALSE(r.verdict.separating_case.empty());
  // the screening saw the two signatures as parallel
  bool parallel = false;
  for (const auto& s : r.report["screening"]["effects"])
    if (s["effect"] == "rate_hardening")
      for (const auto& p : s["parallel"]) parallel |= p["effect"] == "viscous_overstress";
  EXPECT_TRUE(parallel);
}

TEST(GapDiagnose, NullControlSaysNoGap) {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    Campaign c = stand_in();
    synthesize(c, {{"SIGY", 3.5e8}}, seed);
    const DiagnosisResult r = run(c);
    EXPECT_EQ(r.verdict.kind, "no gap") << names(r.verdict) << " seed " << seed;
  }
}

TEST(GapDiagnose, OutOfCatalogueControlSaysUnexplained) {
  for (unsigned seed : {1u, 2u, 3u}) {
    Campaign c = stand_in();
    synthesize(c, {{"TSOFT", 0.1}}, seed);
    const DiagnosisResult r = run(c);
    EXPECT_EQ(r.verdict.kind, "unexplained") << names(r.verdict) << " seed " << seed;
  }
}

TEST(GapDiagnose, UnavailableEffectsAreListedNotRun) {
  Campaign c = stand_in();
  synthesize(c, {{"SRC", 3e4}, {"SRP", 2}}, 1);
  const DiagnosisResult r = run(c);
  const auto& u = r.report["screening"]["unavailable"];
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0]["effect"], "wall_compliance");
  for (const auto& s : r.report["screening"]["effects"]) EXPECT_NE(s["effect"], "wall_compliance");
}

TEST(GapDiagnose, LargeNumericalUncertaintyIsNamedNotCalledAgreement) {
  // The same rate-hardening data, but a model whose refinement changes the length by about 2 %
  // (4x the measurement's 0.5 %): the gap hides in u_num, and the verdict says so.
  Campaign c = stand_in();
  for (auto& e : c.effects)
    if (e.name == "mesh_refinement") e.set["MESH"] = -5.0;
  synthesize(c, {{"SRC", 3e4}, {"SRP", 2}}, 1);
  const DiagnosisResult r = run(c);
  ASSERT_EQ(r.verdict.kind, "no gap") << names(r.verdict);
  EXPECT_TRUE(r.report["verdict"]["numerically_limited"].get<bool>());
  // with the model's own refinement ignored it is found (the control of the control)
  Campaign c2 = stand_in();
  synthesize(c2, {{"SRC", 3e4}, {"SRP", 2}}, 1);
  EXPECT_EQ(run(c2).verdict.kind, "named");
}

TEST(GapDiagnose, TwoEffectsAreNamedTogetherWhenNeitherAloneExplains) {
  // Strong rate hardening and strong wall friction: no single effect brings the gap within
  // u_val, the pair does and each of the two is needed.
  for (unsigned seed : {1u, 2u, 3u}) {
    Campaign c = stand_in();
    synthesize(c, {{"SRC", 2e4}, {"SRP", 2}, {"FRIC", 0.35}}, seed);
    const DiagnosisResult r = run(c);
    ASSERT_EQ(r.verdict.kind, "named") << names(r.verdict) << " seed " << seed;
    auto v = r.verdict.effects;
    std::sort(v.begin(), v.end());
    EXPECT_EQ(v, (std::vector<std::string>{"rate_hardening", "wall_friction"})) << " seed " << seed;
    EXPECT_TRUE(r.report["verdict"]["combination"].get<bool>());
    for (const auto& a : r.report["attribution"]) EXPECT_FALSE(a["explains_gap"].get<bool>() && a["helps_heldout"].get<bool>() && a["away_from_off"].get<bool>());
    bool found = false;
    for (const auto& p : r.report["pair_attribution"])
      if (p["explains_gap"].get<bool>() && p["both_needed"].get<bool>()) {
        found = true;
        EXPECT_LT(p["rms_z_heldout_after"].get<double>(), 1.6);
      }
    EXPECT_TRUE(found);
  }
}

TEST(GapDiagnose, SurrogateCalibrationAgreesWithDirectWithFewerRuns) {
  // The response-surface calibration confirms every step by a real run and takes the Jacobian
  // from real differences: the same verdict, values within a tenth of their 95 % half-width,
  // fewer calibration configurations.
  for (unsigned seed : {1u, 2u}) {
    Campaign c = stand_in();
    synthesize(c, {{"SRC", 3e4}, {"SRP", 2}}, seed);
    const DiagnosisResult d = run(c);
    c.settings.surrogate = true;
    const DiagnosisResult s = run(c);
    EXPECT_EQ(names(d.verdict), names(s.verdict));
    EXPECT_LT(s.report["runs"]["calibration_configs"].get<long long>(),
              d.report["runs"]["calibration_configs"].get<long long>());
    const auto* ad = attribution(d, "rate_hardening");
    const auto* as = attribution(s, "rate_hardening");
    ASSERT_TRUE(ad && as);
    for (const auto& [name, pd] : (*ad)["parameters"].items()) {
      const double half = 0.5 * (pd["interval95"][1].get<double>() - pd["interval95"][0].get<double>());
      EXPECT_NEAR((*as)["parameters"][name]["value"].get<double>(), pd["value"].get<double>(), 0.1 * half)
          << name << " seed " << seed;
    }
  }
}

TEST(GapDiagnose, UnexplainedWithNothingAboveThresholdStillReportsItsBestPartial) {
  // An effect outside the catalogue (thermal softening): where no effect passes the screening's
  // credit threshold, the best-credited physical effect is still calibrated (held-out before /
  // after) and reported as the best partial, marked below the threshold and never named; where
  // some effect passes, no attribution carries that mark.
  int partial_cases = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    Campaign c = stand_in();
    synthesize(c, {{"TSOFT", 0.1}}, seed);
    const DiagnosisResult r = run(c);
    ASSERT_EQ(r.verdict.kind, "unexplained") << names(r.verdict) << " seed " << seed;
    bool any_significant = false;
    std::string best_physical;
    double best_credit = 0;
    for (const auto& s : r.report["screening"]["effects"]) {
      any_significant = any_significant || s["significant"].get<bool>();
      if (s["ok"].get<bool>() && s["kind"] == "physical" && s["credit_chi2"].get<double>() > best_credit)
        best_credit = s["credit_chi2"].get<double>(), best_physical = s["effect"].get<std::string>();
    }
    const auto& att = r.report["attribution"];
    if (any_significant) {
      for (const auto& a : att) EXPECT_FALSE(a["below_credit_threshold"].get<bool>()) << "seed " << seed;
      continue;
    }
    ++partial_cases;
    ASSERT_FALSE(best_physical.empty()) << "seed " << seed;
    ASSERT_EQ(att.size(), 1u) << "seed " << seed;
    EXPECT_TRUE(att[0]["below_credit_threshold"].get<bool>());
    EXPECT_EQ(att[0]["effect"], best_physical);
    EXPECT_EQ(r.report["verdict"]["best_partial"], best_physical);
    EXPECT_TRUE(r.verdict.effects.empty());
    EXPECT_FALSE(r.report.contains("pair_attribution"));
    EXPECT_TRUE(att[0].contains("rms_z_heldout_before") && att[0].contains("rms_z_heldout_after"));
  }
  // The case this test is about must occur on the stand-in: remove every effect that could pass.
  if (partial_cases == 0) {
    Campaign c = stand_in();
    std::vector<Effect> keep;
    for (const auto& e : c.effects)
      if (e.name == "wall_friction" || e.name == "mesh_refinement" || !e.available) keep.push_back(e);
    c.effects = keep;
    synthesize(c, {{"TSOFT", 0.1}}, 1);
    const DiagnosisResult r = run(c);
    ASSERT_EQ(r.verdict.kind, "unexplained") << names(r.verdict);
    const auto& att = r.report["attribution"];
    ASSERT_EQ(att.size(), 1u);
    EXPECT_TRUE(att[0]["below_credit_threshold"].get<bool>());
    EXPECT_EQ(r.report["verdict"]["best_partial"], att[0]["effect"]);
  }
}
