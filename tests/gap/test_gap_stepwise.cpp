// The stepwise attribution (diagnose.cpp, step 5a; issue 12) on the analytic stand-in
// (examples/gap_analytic): after the lead effect is calibrated, the rest of the catalogue is
// screened again against what the lead leaves, and an effect credited beyond the threshold there
// joins when each member of the combination is needed. A second true effect that the first
// screening ranked beyond top_k is named; a single true effect gets no decoy beside it.
#include <gtest/gtest.h>

#include <algorithm>

#include "campaign.h"
#include "diagnose.h"
#include "model.h"
#include "synthetic.h"

using namespace weft::gap;

namespace {

using synth::stand_in;
using synth::synthesize;

std::string names(const Verdict& v) {
  std::string s = v.kind + ":";
  for (const auto& e : v.effects) s += " " + e;
  return s;
}

// The effect's place in the first screening (0 = first), -1 when it is not there.
int screening_rank(const nlohmann::json& rep, const std::string& e) {
  int k = 0;
  for (const auto& s : rep["screening"]["effects"]) {
    if (s["effect"] == e) return k;
    ++k;
  }
  return -1;
}

}  // namespace

TEST(GapStepwise, NamesASecondEffectThatTheFirstScreeningRankedBeyondTopK) {
  // Strong rate hardening with weak wall friction (FRIC 0.1): rate hardening's signature hides
  // friction's in the first screening (sixth, below the threshold, behind hardening modulus and
  // plastic anisotropy, which mimic parts of the two), so top_k = 3 never tried it, and the pair
  // search among the single fits' leaders named rate_hardening + plastic_anisotropy, a decoy.
  // Rescreened against rate hardening's residual, friction is credited beyond the threshold and
  // joins: both true effects are in the verdict every time. Plastic anisotropy (diameters only)
  // is friction's near-parallel rival on the stand-in at this small FRIC: where the rescreen
  // credits it within the 1-dof threshold of friction (all three seeds), the verdict is a tie,
  // never the decoy alone; with anisotropy out of the catalogue the pair is named.
  for (unsigned seed : {1u, 2u, 3u}) {
    Campaign c = stand_in();
    synthesize(c, {{"SRC", 2e4}, {"SRP", 2}, {"FRIC", 0.1}}, seed);
    AnalyticTaylor m(c);
    const DiagnosisResult r = diagnose(c, m);
    const auto& rep = r.report;
    // the case this test is about: friction beyond the first screening's top_k
    EXPECT_GE(screening_rank(rep, "wall_friction"), c.settings.top_k) << "seed " << seed;
    ASSERT_TRUE(r.verdict.kind == "named" || r.verdict.kind == "tie") << names(r.verdict) << " seed " << seed;
    const auto& v = r.verdict.effects;
    ASSERT_GE(v.size(), 2u) << names(r.verdict) << " seed " << seed;
    EXPECT_EQ(v[0], "rate_hardening") << names(r.verdict) << " seed " << seed;
    EXPECT_NE(std::find(v.begin(), v.end(), "wall_friction"), v.end()) << names(r.verdict) << " seed " << seed;
    if (r.verdict.kind == "named") {
      EXPECT_EQ(v.size(), 2u) << names(r.verdict) << " seed " << seed;
    } else {
      auto sv = v;
      std::sort(sv.begin(), sv.end());
      EXPECT_EQ(sv, (std::vector<std::string>{"plastic_anisotropy", "rate_hardening", "wall_friction"}))
          << names(r.verdict) << " seed " << seed;
    }
    EXPECT_TRUE(rep["verdict"].value("stepwise", false)) << "seed " << seed;
    // the step that added it: friction was credited in the rescreen and earned its place
    ASSERT_TRUE(rep.contains("stepwise"));
    bool added = false;
    for (const auto& lead : rep["stepwise"])
      for (const auto& st : lead["steps"])
        if (st.value("added", "") == "wall_friction") {
          added = true;
          EXPECT_EQ(lead["lead"], "rate_hardening");
          for (const auto& t : st["tried"])
            if (t["effect"] == "wall_friction") {
              EXPECT_GT(t["credit_chi2"].get<double>(), st["rescreen"]["credit_threshold"].get<double>());
              EXPECT_TRUE(t["earns_place"].get<bool>());
            }
        }
    EXPECT_TRUE(added) << "seed " << seed;
    // how far: the combination brings the held-out split to the noise level
    bool found = false;
    for (const auto& p : rep["pair_attribution"])
      if (p.value("stepwise", false) && p["explains_gap"].get<bool>()) {
        found = true;
        EXPECT_LT(p["rms_z_heldout_after"].get<double>(), 1.6) << "seed " << seed;
      }
    EXPECT_TRUE(found) << "seed " << seed;
  }
  for (unsigned seed : {1u, 2u, 3u}) {
    Campaign c = stand_in();
    c.effects.erase(std::remove_if(c.effects.begin(), c.effects.end(),
                                   [](const Effect& e) { return e.name == "plastic_anisotropy"; }),
                    c.effects.end());
    synthesize(c, {{"SRC", 2e4}, {"SRP", 2}, {"FRIC", 0.1}}, seed);
    AnalyticTaylor m(c);
    const DiagnosisResult r = diagnose(c, m);
    EXPECT_GE(screening_rank(r.report, "wall_friction"), c.settings.top_k) << "seed " << seed;
    EXPECT_EQ(names(r.verdict), "named: rate_hardening wall_friction") << "without anisotropy, seed " << seed;
  }
}

TEST(GapStepwise, AddsNoDecoyBesideASingleTrueEffect) {
  // One true effect at a time, the whole catalogue (decoys included) on offer: the stepwise
  // step rescreens the lead's residual and adds nothing, and the verdict names the one effect.
  // At least one draw per effect must have run the rescreen (a residual above the threshold),
  // else the test would only show that the rescreen was skipped.
  const std::vector<std::pair<std::string, std::map<std::string, double>>> truths = {
      {"rate_hardening", {{"SRC", 3e4}, {"SRP", 2}}},
      {"wall_friction", {{"FRIC", 0.2}}},
      {"hardening_modulus", {{"ETAN", 5e8}}},
      {"thermal_softening", {{"THERM", 0.2}}}};
  for (const auto& [effect, truth] : truths) {
    int rescreened = 0;
    for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
      Campaign c = stand_in();
      synthesize(c, truth, seed);
      AnalyticTaylor m(c);
      const DiagnosisResult r = diagnose(c, m);
      EXPECT_EQ(names(r.verdict), "named: " + effect) << "seed " << seed;
      ASSERT_TRUE(r.report.contains("stepwise")) << effect << " seed " << seed;
      for (const auto& lead : r.report["stepwise"]) {
        EXPECT_FALSE(lead.contains("combination")) << effect << " seed " << seed << ": " << lead.dump();
        for (const auto& st : lead["steps"]) {
          EXPECT_FALSE(st.contains("added")) << effect << " seed " << seed;
          if (st.contains("rescreen") && !st["rescreen"].contains("skipped")) ++rescreened;
        }
      }
    }
    EXPECT_GT(rescreened, 0) << effect;
  }
}
