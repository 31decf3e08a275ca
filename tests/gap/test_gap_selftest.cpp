// weft-gap selftest on the analytic stand-in (examples/gap_analytic, its [selftest] table):
// seven withheld effects x five draws from their priors, truth on the finer "mesh", the CSV's
// noise; controls: no effect, two effects, an effect outside the catalogue. The thresholds are
// what a diagnosis that can be trusted must reach, not the scores of the day: a wrong name, a
// null control that sees a gap or an out-of-catalogue control that names something fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>

#include "campaign.h"
#include "synthetic.h"
#include "model.h"
#include "selftest.h"

using namespace weft::gap;
using json = nlohmann::json;

namespace {

using synth::stand_in;
json run_selftest(const Campaign& c, SelftestOptions o = {}) {
  AnalyticTaylor m(c);
  return selftest(c, m, o);
}

const json& control(const json& r, const std::string& kind) {
  for (const auto& c : r["controls"])
    if (c["kind"] == kind) return c;
  throw std::runtime_error("no control " + kind);
}

}  // namespace

TEST(GapSelftest, AnalyticScoresAndControls) {
  const Campaign c = stand_in();
  const json r = run_selftest(c);
  std::cout << selftest_table(r);
  ASSERT_GE(r["scores"].size(), 4u);
  int n = 0, det = 0, top1_det = 0, top3_det = 0, wrong = 0, iv_n = 0, iv_in = 0, effects_found = 0;
  for (const auto& s : r["scores"]) {
    EXPECT_EQ(s["draws"], 5);
    EXPECT_EQ(s["failed"], 0);
    n += s["draws"].get<int>(), det += s["detectable"].get<int>();
    top1_det += s["top1_detectable"].get<int>(), top3_det += s["top3_detectable"].get<int>();
    wrong += s["wrong_name"].get<int>();
    iv_n += s["interval_n"].get<int>(), iv_in += s["interval_inside"].get<int>();
    if (s["top1_detectable"].get<int>() > 0) {
      ++effects_found;
      // the fix found brings the held-out prediction close to the truth
      EXPECT_LT(s["true_rms_after"].get<double>(), 0.5 * s["true_rms_before"].get<double>()) << s["effect"];
    }
  }
  EXPECT_EQ(n, 35);
  EXPECT_GE(effects_found, 4) << "fewer than four effects were ever found";
  EXPECT_GE(det, 12) << "the priors make too few detectable draws to score anything";
  EXPECT_GE(top1_det, 0.8 * det) << "top-1 over detectable draws";
  EXPECT_GE(top3_det, 0.9 * det) << "top-3 over detectable draws";
  EXPECT_EQ(wrong, 0) << "a verdict named only wrong effects";
  ASSERT_GT(iv_n, 0);
  EXPECT_GE(iv_in, 0.8 * iv_n) << "95 % intervals that cover the truth too rarely";
  // effects whose signature the baseline re-tunes away (strength scale) must not be named
  for (const auto& s : r["scores"])
    if (s["effect"] == "strength_scale") { EXPECT_EQ(s["no_gap"], 5); }

  const json& null = control(r, "null");
  EXPECT_EQ(null["expected_verdicts"], 5) << null.dump();
  const json& out = control(r, "out_of_catalogue");
  EXPECT_EQ(out["wrong_name"], 0) << out.dump();
  EXPECT_EQ(out["expected_verdicts"], 5) << out.dump();
  // Two effects: never a wrong name; both named, or one where the other is undetectable once
  // the first is in the model (noise-free fit with that effect folded into the baseline).
  const json& pair = control(r, "pair");
  EXPECT_EQ(pair["wrong_name"], 0) << pair.dump();
  // At most one draw may miss, and only by the conservative answer "unexplained": with u_num
  // taken at the calibrated baseline (and the baseline refitted with it) draw 2, whose rate
  // hardening is undetectable beyond the friction, sits at the gap test's edge (rate hardening
  // alone: p 0.013 against alpha 0.01 but one |z| above the Bonferroni bound).
  EXPECT_GE(pair["expected_verdicts"], 4) << pair.dump();
  // A tie that holds both true effects (the stepwise step's rival: plastic anisotropy credited
  // within the 1-dof threshold of friction) counts as both named, like the control's score.
  int missed = 0;
  for (const auto& [v, n] : pair["verdicts"].items()) {
    const bool both_in_tie = v.rfind("tie", 0) == 0 && v.find(" rate_hardening") != std::string::npos &&
                             v.find(" wall_friction") != std::string::npos;
    if (v.rfind("named", 0) != 0 && !both_in_tie) {
      EXPECT_EQ(v, "unexplained") << pair.dump();
      missed += n.get<int>();
    }
  }
  EXPECT_EQ(missed, 5 - pair["expected_verdicts"].get<int>()) << pair.dump();
  bool both = false;
  for (const auto& t : r["trials"])
    if (t["kind"] == "pair" && t["true_named"] == 2) {
      both = true;
      EXPECT_TRUE(t["combination"].get<bool>());
      for (const auto& [e, iv] : t["intervals"].items()) EXPECT_TRUE(iv["inside"].get<bool>()) << e;
      EXPECT_LT(t["shrinkage"]["true_after"].get<double>(), 0.2 * t["shrinkage"]["true_before"].get<double>());
    }
  EXPECT_TRUE(both) << "no draw of the pair control named both effects";
}

TEST(GapSelftest, ReproducibleFromItsSeed) {
  const Campaign c = stand_in();
  SelftestOptions o;
  o.effects = {"rate_hardening", "wall_friction"};
  o.draws = 2;
  o.controls = {"null"};
  const json a = run_selftest(c, o), b = run_selftest(c, o);
  ASSERT_EQ(a["trials"].size(), 6u);
  for (size_t i = 0; i < a["trials"].size(); ++i) {
    EXPECT_EQ(a["trials"][i]["truth"], b["trials"][i]["truth"]);
    EXPECT_EQ(a["trials"][i]["verdict"], b["trials"][i]["verdict"]);
  }
  o.seed = 7;
  const json d = run_selftest(c, o);
  EXPECT_NE(a["trials"][0]["truth"], d["trials"][0]["truth"]);
  // a trial's draw does not depend on which other trials run
  o.seed = -1;
  o.effects = {"wall_friction"};
  const json e = run_selftest(c, o);
  // (found by label and draw: the trials run draw by draw, every effect's draw 0 first)
  const json* wall0 = nullptr;
  for (const auto& t : a["trials"])
    if (t["label"] == "wall_friction" && t["draw"] == 0) wall0 = &t;
  ASSERT_NE(wall0, nullptr);
  EXPECT_EQ(e["trials"][0]["truth"], (*wall0)["truth"]);
}

TEST(GapSelftest, TruthIsMadeOnTheFinerDiscretisationWithTheEffectOn) {
  const Campaign c = stand_in();
  SelftestOptions o;
  o.effects = {"rate_hardening"};
  o.draws = 1;
  o.controls = {};
  const json r = run_selftest(c, o);
  const json& t = r["trials"][0];
  EXPECT_EQ(t["truth"]["MESH"], 0.5);     // mesh_refinement's setting
  EXPECT_EQ(t["truth"]["SRP"], 2.0);      // the effect's fixed companion
  const double src = t["truth"]["SRC"];
  EXPECT_GE(src, 1e3);
  EXPECT_LE(src, 1e8);
  const double sigy = t["truth"]["SIGY"];  // baseline drawn in the middle half of its prior
  EXPECT_GT(sigy, 1.5e8 + 0.25 * (7e8 - 1.5e8) - 1);
  EXPECT_LT(sigy, 1.5e8 + 0.75 * (7e8 - 1.5e8) + 1);
}

TEST(GapSelftest, SelftestTableErrorsNameTheEntry) {
  const std::string base = R"(
[campaign]
name = "t"
model = "analytic:taylor"
[[baseline]]
name = "SIGY"
lo = 1e8
hi = 5e8
[[observable]]
name = "final_length"
extractor = "taylor_final_length"
[[case]]
name = "a"
split = "calibration"
parameters = { V0 = 100.0 }
[[effect]]
name = "rate"
param = { name = "SRC", lo = 1e3, hi = 1e8, scale = "log" }
off = { SRC = 0.0 }
[[effect]]
name = "mesh"
kind = "numerical"
set = { MESH = 0.5 }
)";
  const std::string csv = ::testing::TempDir() + "/gap_selftest_m.csv";
  {
    std::ofstream f(csv);
    f << "case,observable,value,u,unit\na,final_length,20.0,0.1,mm\n";
  }
  auto errors_of = [&](const std::string& extra) {
    try {
      parse_campaign(base + extra, "t.toml", ".", csv);
    } catch (const CampaignError& e) {
      std::string s;
      for (const auto& m : e.messages()) s += m + "\n";
      return s;
    }
    return std::string();
  };
  EXPECT_EQ(errors_of(""), "");
  EXPECT_EQ(errors_of("[selftest]\ndraws = 3\nout_of_catalogue = { TSOFT = 0.1 }\n"), "");
  EXPECT_NE(errors_of("[selftest]\neffects = [\"nope\"]\n").find("t.toml:25: [selftest]: effects: no effect 'nope'"),
            std::string::npos) << errors_of("[selftest]\neffects = [\"nope\"]\n");
  EXPECT_NE(errors_of("[selftest]\neffects = [\"mesh\"]\n").find("is numerical"), std::string::npos);
  EXPECT_NE(errors_of("[selftest]\ntruth_numerical = [\"rate\"]\n").find("not a numerical effect"), std::string::npos);
  EXPECT_NE(errors_of("[selftest]\nout_of_catalogue = { SRC = 1.0 }\n").find("switched by effect 'rate'"),
            std::string::npos);
  EXPECT_NE(errors_of("[selftest]\npair = [\"rate\"]\n").find("exactly two"), std::string::npos);
  EXPECT_NE(errors_of("[selftest]\ndraw = 3\n").find("unknown key 'draw'"), std::string::npos);
  EXPECT_NE(errors_of("[selftest]\ndraws = 0\n").find("draws must be >= 1"), std::string::npos);
  EXPECT_NE(errors_of("[selftest]\nout_of_catalogue_effect = \"mesh\"\n").find("physical"), std::string::npos);
  // extra_cases: probe cases only (a case with data has its own split)
  EXPECT_NE(errors_of("[selftest]\nextra_cases = [\"zz\"]\n").find("extra_cases: no case 'zz'"), std::string::npos);
  EXPECT_NE(errors_of("[selftest]\nextra_cases = [\"a\"]\n").find("'a' is not a probe case"), std::string::npos);
  const std::string probe = "[[case]]\nname = \"p\"\nsplit = \"probe\"\nparameters = { V0 = 300.0 }\n";
  EXPECT_EQ(errors_of(probe + "[selftest]\nextra_cases = [\"p\"]\n"), "");
  EXPECT_NE(errors_of(probe + "[selftest]\nextra_cases = [\"p\", \"p\"]\n").find("given twice"), std::string::npos);
}

// Scoring honesty: each effect draw carries its effect size (the effect-on minus effect-off
// truth against the diagnoser's u_val) besides its detectability beyond re-tuning; "no gap" is
// split into right (undetectable draws) and missed (detectable ones); an [selftest] extra case
// is measured by the synthetic experiments and calibrated on.
TEST(GapSelftest, EffectSizeDetectabilityAndExtraCase) {
  Campaign c = stand_in();
  SelftestOptions o;
  o.effects = {"rate_hardening", "strength_scale", "beta"};
  o.draws = 3;
  o.controls = {"null"};
  const json r = run_selftest(c, o);
  int visible_not_detectable = 0;
  for (const auto& t : r["trials"]) {
    EXPECT_EQ(std::find(t["synthetic_cases"].begin(), t["synthetic_cases"].end(), "v400"), t["synthetic_cases"].end());
    if (t["kind"] == "null") {
      EXPECT_FALSE(t.contains("effect_size"));
      continue;
    }
    ASSERT_TRUE(t.contains("effect_size")) << t.dump();
    const double lam = t["effect_size"]["chi2"], nc = t["noncentrality"];
    EXPECT_GE(lam, 0);
    // a baseline refit can only lower what the effect-off model at the true baseline misses
    // (up to u_num, which the two fits take at their own calibrated values)
    EXPECT_LE(nc, 1.2 * lam + 1.0) << t["label"] << " draw " << t["draw"];
    if (t["detectable"].get<bool>()) { EXPECT_TRUE(t["effect_size"]["visible"].get<bool>()) << t.dump(); }
    visible_not_detectable += t["effect_size"]["visible"].get<bool>() && !t["detectable"].get<bool>();
    for (const auto& [n, iv] : t["intervals"].items()) {
      EXPECT_GE(iv["width_prior_fraction"].get<double>(), 0.0);
      EXPECT_LE(iv["width_prior_fraction"].get<double>(), 1.0);
    }
  }
  // strength_scale is SIGY x SCALE: visible, but re-tuning mimics it (so "no gap" is right)
  EXPECT_GE(visible_not_detectable, 1);
  for (const auto& s : r["scores"]) {
    EXPECT_EQ(s["no_gap_undetectable"].get<int>() + s["no_gap_detectable"].get<int>(), s["no_gap"].get<int>());
    EXPECT_EQ(s["right"].get<int>(), s["top1_detectable"].get<int>() + s["no_gap_undetectable"].get<int>());
    EXPECT_LE(s["interval_inside_detectable"].get<int>(), s["interval_n_detectable"].get<int>());
  }
  c.selftest.extra_cases = {"v400"};
  o.effects = {"rate_hardening"};
  o.draws = 1;
  o.controls = {};
  const json x = run_selftest(c, o);
  const json& cases = x["trials"][0]["synthetic_cases"];
  EXPECT_NE(std::find(cases.begin(), cases.end(), "v400"), cases.end()) << cases;
}

TEST(GapSelftest, SurrogateKeepsTheScores) {
  Campaign c = stand_in();
  SelftestOptions o;
  o.controls = {"null", "out_of_catalogue"};
  AnalyticTaylor md(c);
  const json d = selftest(c, md, o);
  c.settings.surrogate = true;
  AnalyticTaylor ms(c);
  const json s = selftest(c, ms, o);
  ASSERT_EQ(d["trials"].size(), s["trials"].size());
  int differ = 0;
  for (size_t i = 0; i < d["trials"].size(); ++i)
    differ += d["trials"][i]["verdict_effects"] != s["trials"][i]["verdict_effects"] ||
              d["trials"][i]["verdict"] != s["trials"][i]["verdict"];
  EXPECT_EQ(differ, 0);
  EXPECT_LT(s["runs"]["made"].get<long long>(), d["runs"]["made"].get<long long>());
  std::cout << "model evaluations: direct " << d["runs"]["made"] << ", surrogate " << s["runs"]["made"] << "\n";
}

TEST(GapSelftest, CatchesAnOverEagerDiagnoser) {
  // The self-test must be able to fail: a diagnoser whose tests run at alpha = 0.45 sees gaps in
  // noise, and the null control says so; the same draws at the campaign's alpha pass.
  Campaign c = stand_in();
  SelftestOptions o;
  o.effects = {"rate_hardening"};
  o.draws = 10;
  o.controls = {"null"};
  o.detectability = false;
  EXPECT_EQ(control(run_selftest(c, o), "null")["expected_verdicts"], 10);
  c.settings.alpha = 0.45;
  EXPECT_LT(control(run_selftest(c, o), "null")["expected_verdicts"].get<int>(), 8);
}
