// weft-gap selftest's first draw (SelftestOptions::first_draw, `--first-draw`,
// WEFT_GAP_SELFTEST_FIRST_DRAW): a draw run alone must be the very draw the self-test makes in
// sequence (same truth, same noise, so the same diagnosis), or a slow draw resumed on its own
// would score a different experiment from the one its siblings were scored with.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "campaign.h"
#include "model.h"
#include "selftest.h"

using namespace weft::gap;
using json = nlohmann::json;

namespace {

const json& trial(const json& r, const std::string& label, int draw) {
  for (const auto& t : r["trials"])
    if (t["label"] == label && t["draw"] == draw) return t;
  throw std::runtime_error("no trial " + label + " draw " + std::to_string(draw));
}

// Every run fails: the self-test records each trial's truth and stops there (no diagnosis), so
// the truths of a solver campaign can be read without running the solver.
class NoSolver : public GapModel {
 public:
  std::vector<Prediction> evaluate(const std::vector<Setting>& batch) override {
    return std::vector<Prediction>(batch.size(), Prediction{{}, "no solver in this test"});
  }
};

}  // namespace

TEST(GapSelftestDraw, ADrawAloneIsTheDrawInSequence) {
  const Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
  SelftestOptions o;
  o.effects = {"rate_hardening", "wall_friction"};
  o.controls = {"null"};
  o.draws = 3;
  AnalyticTaylor m(c);
  const json seq = selftest(c, m, o);
  o.first_draw = 2;
  o.draws = 1;
  AnalyticTaylor m2(c);
  const json alone = selftest(c, m2, o);
  EXPECT_EQ(alone["first_draw"], 2);
  ASSERT_EQ(alone["trials"].size(), 3u);  // two effects and the null control, draw 2 only
  for (const auto& t : alone["trials"]) {
    EXPECT_EQ(t["draw"], 2);
    const json& s = trial(seq, t["label"], 2);
    EXPECT_EQ(t["truth"], s["truth"]) << t["label"];
    // the same noise too: the diagnosis of the same synthetic data ends the same
    for (const char* k : {"verdict", "verdict_effects", "ranking", "intervals", "shrinkage", "noncentrality"})
      EXPECT_EQ(t.value(k, json()), s.value(k, json())) << t["label"] << " " << k;
    // and it is not draw 0 under another name
    EXPECT_NE(t["truth"], trial(seq, t["label"], 0)["truth"]) << t["label"];
  }
  o.first_draw = -1;
  EXPECT_THROW(selftest(c, m2, o), std::runtime_error);
}

// The 1/10-bar campaign's rate-hardening truths (seed 1), the ones tools/weft-gap/README.md's
// "The 1/10 bar" reports: draws 0, 1, 2 at SRC 8.9e3, 4.5e3, 6.2e5, and draw 2 alone the same.
TEST(GapSelftestDraw, TaylorScaledDrawTwoAloneIsSrc6p2e5) {
  const Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/taylor_gap/campaign_scaled.toml");
  SelftestOptions o;
  o.effects = {"rate_hardening"};
  o.controls = {};
  o.detectability = false;
  o.draws = 3;
  NoSolver m;
  const json seq = selftest(c, m, o);
  ASSERT_EQ(seq["trials"].size(), 3u);
  const double want[3] = {8.9e3, 4.5e3, 6.2e5};
  for (int d = 0; d < 3; ++d) {
    const json& t = trial(seq, "rate_hardening", d);
    EXPECT_TRUE(t.contains("error"));
    char two[16];  // the README's two digits
    std::snprintf(two, sizeof two, "%.1e", t["truth"]["SRC"].get<double>());
    EXPECT_EQ(std::atof(two), want[d]) << "draw " << d << ": SRC " << t["truth"]["SRC"];
  }
  o.first_draw = 2;
  o.draws = 1;
  const json alone = selftest(c, m, o);
  ASSERT_EQ(alone["trials"].size(), 1u);
  EXPECT_EQ(alone["trials"][0]["draw"], 2);
  EXPECT_EQ(alone["trials"][0]["truth"], trial(seq, "rate_hardening", 2)["truth"]);
  EXPECT_NE(selftest_table(alone).find("from draw 2"), std::string::npos);
}

// A pair-control draw whose verdict attributes a true effect alone (a tie led by it, or it named
// without the other) records that effect's interval, so the draw's report can say what SRC it
// stated; the pair's own fit, where the verdict is the combination, overrides it.
TEST(GapSelftestDraw, PairControlRecordsTheAttributedTrueEffectsInterval) {
  const Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
  SelftestOptions o;
  o.effect_trials = false;
  o.effects = {"rate_hardening", "wall_friction"};
  o.controls = {"pair"};
  o.draws = 3;
  AnalyticTaylor m(c);
  const json r = selftest(c, m, o);
  int attributed = 0;
  for (const auto& t : r["trials"]) {
    ASSERT_EQ(t["kind"], "pair");
    for (const auto& a : t["attributions"]) {
      if (a["effects"].size() != 1) continue;
      const std::string e = a["effects"][0];
      if (e != "rate_hardening" && e != "wall_friction") continue;
      ++attributed;
      ASSERT_TRUE(t["intervals"].contains(e)) << "draw " << t["draw"] << " " << e;
      const auto& iv = t["intervals"][e];
      EXPECT_LE(iv["interval95"][0].get<double>(), iv["interval95"][1].get<double>());
      EXPECT_EQ(iv["true"], t["truth_effect_values"][e][iv["param"].get<std::string>()]);
    }
  }
  EXPECT_GT(attributed, 0) << "no pair draw attributed a true effect alone: the check checked nothing";
}
