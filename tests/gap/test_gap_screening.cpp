// Screening against attribution on a Taylor-bar-like layout of the analytic stand-in (issue 12):
// three calibration shots (89, 153, 210 m/s), three held out, final lengths everywhere and the
// foot and profile at 210 m/s only (the Wilkins-Guinan data), Cowper-Symonds SRP = 5 with the
// Taylor campaign's prior. With five calibration values the linear screening credit of a strong
// rate effect can fall below the Bonferroni threshold while its own calibration explains the gap.
#include <gtest/gtest.h>

#include <random>

#include "campaign.h"
#include "diagnose.h"
#include "model.h"
#include "synthetic.h"

using namespace weft::gap;

namespace {

Campaign taylor_like() {
  Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
  std::vector<Case> cases;
  auto add = [&](const char* n, double v, Split s) {
    Case k;
    k.name = n, k.series = "stand-in", k.split = s;
    k.parameters = {{"V0", v}};
    k.regime = {{"velocity", v}};
    cases.push_back(k);
  };
  add("wg089", 89, Split::calibration);
  add("wg123", 123, Split::heldout);
  add("wg153", 153, Split::calibration);
  add("wg183", 183, Split::heldout);
  add("wg204", 204, Split::heldout);
  add("wg210", 210, Split::calibration);
  add("probe250", 250, Split::probe);
  c.cases = cases;
  for (auto& e : c.effects)
    if (e.name == "rate_hardening") {
      e.params.front() = ParamRange{"SRC", 1e3, 1e9, 1e6, true};
      e.set = {{"SRP", 5.0}};
    }
  return c;
}

void synthesize(Campaign& c, std::map<std::string, double> truth, unsigned seed, bool with_extra = false) {
  synth::Synthetic how{.with_probe = with_extra, .with_base_params = true, .mesh = 0.5};
  how.rel = [](const Case& k, size_t o, const std::string&) {
    if (o > 0 && k.name != "wg210") return 0.0;
    return 0.01 * (o == 1 ? 3 : 1);
  };
  synth::synthesize(c, truth, seed, how);
}

}  // namespace

// A strong rate effect whose strength rise lies beyond the top of SIGY's prior (SRC 1.5e3 at
// SIGY 350 MPa: about 770 MPa at 89 m/s, the prior ends at 700): the baseline fit is pinned at
// the bound. Before the fix the screening projected the pinned SIGY's direction out of the
// residual as "re-tuning" (which cannot go there), credited rate hardening 0.0-0.4 against a
// threshold of 10.6, and the verdict was "unexplained" with another effect as the best partial
// (the Taylor self-test's rate_hardening draws 0 and 1, SIGY at 600 MPa, its top). Now the
// pinned parameter leaves the projector, rate hardening passes the screening and its
// calibration explains the gap; strength_scale (SIGY x 1.25 reaches past the prior as well)
// may tie with it, nothing else may be named.
TEST(GapScreening, BaselinePinnedAtItsBoundDoesNotHideTheEffect) {
  for (unsigned seed : {1u, 2u, 3u}) {
    Campaign c = taylor_like();
    synthesize(c, {{"SIGY", 3.5e8}, {"SRC", 1.5e3}, {"SRP", 5}}, seed);
    AnalyticTaylor m(c);
    const auto r = diagnose(c, m);
    ASSERT_TRUE(r.report.contains("screening")) << "seed " << seed << ": " << r.verdict.kind;
    EXPECT_TRUE(r.report["baseline"]["parameters"]["SIGY"]["at_bound"].get<bool>()) << "seed " << seed;
    EXPECT_EQ(r.report["screening"]["baseline_pinned_at_bound"], nlohmann::json::array({"SIGY"})) << "seed " << seed;
    const nlohmann::json* rate = nullptr;
    for (const auto& s : r.report["screening"]["effects"])
      if (s["effect"] == "rate_hardening") rate = &s;
    ASSERT_NE(rate, nullptr);
    EXPECT_TRUE((*rate)["significant"].get<bool>()) << "seed " << seed << ": credit " << (*rate)["credit_chi2"]
                                                    << " threshold " << r.report["screening"]["credit_threshold"];
    ASSERT_TRUE(r.verdict.kind == "named" || r.verdict.kind == "tie") << "seed " << seed << ": " << r.verdict.kind;
    EXPECT_EQ(r.verdict.effects.front(), "rate_hardening") << "seed " << seed;
    for (const auto& e : r.verdict.effects)
      EXPECT_TRUE(e == "rate_hardening" || e == "strength_scale") << "seed " << seed << ": " << e;
  }
}

// The same layout with the truth inside the prior (SRC 1e6: a mild rate effect, SIGY free):
// nothing is pinned and the screening's projector is the whole baseline span, as before.
TEST(GapScreening, FreeBaselineKeepsItsWholeSpan) {
  Campaign c = taylor_like();
  synthesize(c, {{"SIGY", 3.0e8}, {"SRC", 3e3}, {"SRP", 5}}, 1);
  AnalyticTaylor m(c);
  const auto r = diagnose(c, m);
  ASSERT_FALSE(r.report["baseline"]["parameters"]["SIGY"]["at_bound"].get<bool>());
  if (r.report.contains("screening")) { EXPECT_TRUE(r.report["screening"]["baseline_pinned_at_bound"].empty()); }
}

namespace {
// The stand-in's own layout (examples/gap_analytic: nine shots, every observable), noise 0.5 %
// on the length and 1 % on the diameters, as test_gap_diagnose makes it.
Campaign stand_in_with(const std::map<std::string, double>& truth, unsigned seed, double noise = 1) {
  Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
  synth::Synthetic how{.with_base_params = true};
  how.rel = [noise](const Case&, size_t, const std::string& n) { return noise * synth::stand_in_rel(n); };
  synth::synthesize(c, truth, seed, how);
  return c;
}
}  // namespace

// Strong rate hardening (SRC 3e4, SRP 2) plus a softening step at 150 m/s that no effect of the
// catalogue switches (TSOFT 0.06-0.08), on the stand-in's nine shots with a quarter of its noise:
// rate hardening removes more than 90 % of the gap's excess chi^2 but leaves a significant rest,
// and no pair explains that rest. Before verdict step 6b this read "unexplained"; now rate
// hardening is named as the dominant cause, the rest said to be unexplained.
TEST(GapScreening, DominantEffectIsNamedWithTheRestUnexplained) {
  for (double ts : {0.06, 0.08})
    for (unsigned seed : {1u, 2u}) {
      Campaign c = stand_in_with({{"SIGY", 3e8}, {"SRC", 3e4}, {"SRP", 2}, {"TSOFT", ts}}, seed, 0.25);
      AnalyticTaylor m(c);
      const auto r = diagnose(c, m);
      const auto& v = r.report["verdict"];
      ASSERT_EQ(r.verdict.kind, "named") << "TSOFT " << ts << " seed " << seed << ": " << v.dump();
      EXPECT_EQ(r.verdict.effects, std::vector<std::string>{"rate_hardening"});
      EXPECT_TRUE(v.value("dominant", false)) << v.dump();
      EXPECT_GE(v["excess_chi2_removed"].get<double>(), 0.9);
      EXPECT_LT(v["excess_chi2_removed"].get<double>(), 1.0);
      for (const auto& a : r.report["attribution"])
        if (a["effect"] == "rate_hardening") { EXPECT_FALSE(a["explains_gap"].get<bool>()); }
    }
}
