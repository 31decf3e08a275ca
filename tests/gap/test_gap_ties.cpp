// Ties and rivals of the stepwise attribution (diagnose.cpp 5a; issue 12) on the analytic
// stand-in: where no single effect explains the gap, every eligible single is a lead (the true
// pair is tried even when a decoy fits best alone); a rival step is one whose own fit is within
// the 1-dof threshold of the one taken, not one whose linearised credit is; a stepwise tie names
// the case and observable that separate it, and measuring that case breaks it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "campaign.h"
#include "diagnose.h"
#include "model.h"
#include "report.h"
#include "synthetic.h"

using namespace weft::gap;
using json = nlohmann::json;

namespace {

std::string names(const Verdict& v) {
  std::string s = v.kind + ":";
  for (const auto& e : v.effects) s += " " + e;
  return s;
}

constexpr double kLr = 6.6349;  // chi2_1 at 1 - alpha, alpha 0.01 (the stand-in's campaign)

// Strong rate hardening with moderate friction: plastic anisotropy and hardening modulus each
// mimic parts of both, so one of them fits best alone.
const std::map<std::string, double> kPair = {{"SRC", 5e4}, {"SRP", 2}, {"FRIC", 0.2}};

// The stand-in with `measured` (a probe case) measured too, as a calibration case (the
// self-test's extra_cases), the usual noise.
Campaign with_case_measured(const std::map<std::string, double>& truth_in, unsigned seed, const std::string& measured) {
  Campaign c = synth::stand_in();
  for (auto& k : c.cases)
    if (k.name == measured) k.split = Split::calibration;
  auto truth = truth_in;
  truth["SIGY"] = 3e8;
  synth::synthesize(c, truth, seed,
                    {.with_probe = true, .rel = [&](const Case& k, size_t, const std::string& n) {
                       return k.split == Split::probe ? 0.0 : synth::stand_in_rel(n);
                     }});
  return c;
}

}  // namespace

TEST(GapTies, TheTruePairIsTriedWhereADecoyFitsBestAlone) {
  // Before: only the singles within the 1-dof threshold of the best single were leads, so where
  // anisotropy or hardening modulus fitted best alone (rate hardening alone 29 worse on seed 1)
  // the true pair was never calibrated: seeds 1-3 a tie of anisotropy, hardening modulus and
  // rate hardening (no friction), seeds 4-5 "named hardening_modulus plastic_anisotropy"; of
  // seeds 6-8 only 8 named the true pair.
  // Now every verdict of seeds 1-8 holds both true effects, and the combination taken is the
  // true pair in all but one (seed 6: hardening modulus + anisotropy 5.8 better on both splits,
  // the true pair tied with it; the case that separates them is the next test's).
  int decoy_best_alone = 0, taken_true = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    Campaign c = synth::stand_in();
    synth::synthesize(c, kPair, seed);
    AnalyticTaylor m(c);
    const DiagnosisResult r = diagnose(c, m);
    const auto& rep = r.report;
    // the case this test is about: no single explains, and a decoy fits best alone
    std::string best;
    double best_tot = 1e300;
    for (const auto& a : rep["attribution"]) {
      EXPECT_FALSE(a["explains_gap"].get<bool>()) << a["effect"] << " seed " << seed;
      const double t = a["chi2_calibration"].get<double>() + a["chi2_heldout"].get<double>();
      if (t < best_tot) best_tot = t, best = a["effect"];
    }
    decoy_best_alone += best != "rate_hardening" && best != "wall_friction";
    ASSERT_TRUE(r.verdict.kind == "named" || r.verdict.kind == "tie") << names(r.verdict) << " seed " << seed;
    const auto& v = r.verdict.effects;
    ASSERT_GE(v.size(), 2u) << names(r.verdict) << " seed " << seed;
    for (const char* e : {"rate_hardening", "wall_friction"})
      EXPECT_NE(std::find(v.begin(), v.end(), e), v.end()) << names(r.verdict) << " seed " << seed;
    if (r.verdict.kind == "named") EXPECT_EQ(v.size(), 2u) << names(r.verdict) << " seed " << seed;
    // the combination taken (its members come first)
    std::vector<std::string> taken(v.begin(), v.begin() + 2);
    std::sort(taken.begin(), taken.end());
    taken_true += taken == std::vector<std::string>{"rate_hardening", "wall_friction"};
  }
  EXPECT_GE(decoy_best_alone, 4);
  EXPECT_GE(taken_true, 7);
}

TEST(GapTies, ARivalStepIsJudgedByItsOwnFit) {
  // Every rival of a step has a fit within the 1-dof threshold of the one taken (on both
  // splits); an effect credited within the threshold of the one taken whose fit is clearly
  // worse is not a rival (before: the credit alone made it one; SRC 5e4 + FRIC 0.2 seed 1, from
  // the anisotropy lead: rate hardening credited 53 beside hardening modulus's 58, its fit 9.8
  // worse, "rival step: rate_hardening").
  int credit_close_fit_far = 0, rivals_seen = 0;
  auto check = [&](const std::map<std::string, double>& truth, unsigned seed) {
    Campaign c = synth::stand_in();
    synth::synthesize(c, truth, seed);
    AnalyticTaylor m(c);
    const auto rep = diagnose(c, m).report;
    if (!rep.contains("stepwise")) return;
    for (const auto& lead : rep["stepwise"])
      for (const auto& st : lead["steps"]) {
        if (!st.contains("added")) continue;
        const std::string added = st["added"];
        std::map<std::string, double> credit;
        for (const auto& e : st["rescreen"]["effects"]) credit[e["effect"]] = e["credit_chi2"];
        double taken_tot = 0;
        for (const auto& t : st["tried"])
          if (t["effect"] == added) taken_tot = t["chi2_calibration"].get<double>() + t["chi2_heldout"].get<double>();
        std::vector<std::string> rivals;
        for (const auto& rv : st.value("rivals", json::array())) {
          ++rivals_seen;
          rivals.push_back(rv["effect"]);
          if (rv.contains("chi2_both_splits_minus_taken"))
            EXPECT_LT(rv["chi2_both_splits_minus_taken"].get<double>(), kLr) << rv.dump() << " seed " << seed;
        }
        for (const auto& t : st["tried"]) {
          if (t["effect"] == added || !t.contains("chi2_calibration")) continue;
          const double tot = t["chi2_calibration"].get<double>() + t["chi2_heldout"].get<double>();
          if (credit[t["effect"]] > credit[added] - kLr && tot - taken_tot >= kLr) {
            ++credit_close_fit_far;
            EXPECT_EQ(std::find(rivals.begin(), rivals.end(), t["effect"].get<std::string>()), rivals.end())
                << t.dump() << " seed " << seed;
          }
        }
      }
  };
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) check(kPair, seed);
  for (unsigned seed : {1u, 2u, 3u}) check({{"SRC", 2e4}, {"SRP", 2}, {"FRIC", 0.1}}, seed);
  for (unsigned seed : {7u, 10u}) check({{"TSOFT", 0.1}}, seed);
  EXPECT_GT(credit_close_fit_far, 0) << "the case this test is about did not occur";
  EXPECT_GT(rivals_seen, 0);
}

TEST(GapTies, AStepwiseTieNamesTheCaseThatSeparatesItAndThatCaseDoes) {
  // A stepwise tie gives the case and observable where the combination taken and its rival
  // differ most (before: only a tie of single effects had one), with what measuring that whole
  // case adds to their chi^2 difference (before a refit) and whether that can break the tie.
  // Where it can, the case is measured (synthetic, the usual noise, as a calibration case) and
  // the diagnosis run again: the true pair is still the combination taken, and in most draws the
  // tie is broken (the refit takes back part of the difference, so not in every one).
  int ties = 0, measured = 0, broken = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    Campaign c = synth::stand_in();
    synth::synthesize(c, kPair, seed);
    AnalyticTaylor m(c);
    const DiagnosisResult r = diagnose(c, m);
    if (r.verdict.kind != "tie") continue;
    ++ties;
    const auto& v = r.report["verdict"];
    ASSERT_TRUE(v.contains("separating")) << v.dump();
    const auto& sp = v["separating"];
    EXPECT_EQ(r.verdict.separating_case, sp["case"]);
    EXPECT_EQ(r.verdict.separating_observable, sp["observable"]);
    const double cd2 = sp["case_difference_chi2"], now = sp["chi2_difference_now"];
    EXPECT_GE(cd2, std::pow(sp["difference_sigma"].get<double>(), 2) - 1e-9);
    EXPECT_LT(now, kLr);  // a tie: the alternative within the threshold
    EXPECT_GE(sp["best_case_difference_chi2"].get<double>(), cd2);
    EXPECT_EQ(sp["may_separate"].get<bool>(), now + sp["best_case_difference_chi2"].get<double>() > kLr);
    if (!sp["may_separate"].get<bool>()) continue;
    ASSERT_EQ(c.cases[c.case_index(r.verdict.separating_case)].split, Split::probe) << v.dump();
    ++measured;
    Campaign c2 = with_case_measured(kPair, seed, r.verdict.separating_case);
    AnalyticTaylor m2(c2);
    const DiagnosisResult r2 = diagnose(c2, m2);
    ASSERT_GE(r2.verdict.effects.size(), 2u) << names(r2.verdict) << " seed " << seed;
    std::vector<std::string> taken(r2.verdict.effects.begin(), r2.verdict.effects.begin() + 2);
    std::sort(taken.begin(), taken.end());
    EXPECT_EQ(taken, (std::vector<std::string>{"rate_hardening", "wall_friction"})) << names(r2.verdict) << " seed " << seed;
    broken += r2.verdict.kind == "named";
    std::cout << "seed " << seed << ": " << names(r.verdict) << "; " << sp["observable"].get<std::string>() << " of "
              << sp["case"].get<std::string>() << " (" << sp["difference_sigma"].get<double>() << " sigma, case "
              << cd2 << ", now " << now << ") measured: " << names(r2.verdict) << "\n";
  }
  EXPECT_GT(ties, 0);
  EXPECT_GT(measured, 0);
  EXPECT_GE(2 * broken, measured);
}

TEST(GapTies, ATieNoSingleCaseCanBreakSaysSo) {
  // The softening step outside the catalogue (TSOFT 0.1): where thermal softening + friction
  // ties with thermal softening + anisotropy, the two differ by less than a sigma at every case
  // of the campaign, so no measurement of one more case can break the tie; the verdict, the text
  // summary and the HTML say so instead of sending the reader to measure it.
  int unbreakable = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    Campaign c = synth::stand_in();
    synth::synthesize(c, {{"TSOFT", 0.1}}, seed);
    AnalyticTaylor m(c);
    const DiagnosisResult r = diagnose(c, m);
    if (r.verdict.kind != "tie") continue;
    const auto& sp = r.report["verdict"]["separating"];
    if (sp["may_separate"].get<bool>()) continue;
    ++unbreakable;
    EXPECT_LT(sp["chi2_difference_now"].get<double>() + sp["best_case_difference_chi2"].get<double>(), kLr);
    EXPECT_NE(summary_text(c, r).find("no single case separates them"), std::string::npos) << summary_text(c, r);
    EXPECT_NE(report_html(c, r).find("measured, it still could not break the tie"), std::string::npos);
  }
  EXPECT_GT(unbreakable, 0) << "the case this test is about did not occur";
}
