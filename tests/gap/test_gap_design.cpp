// The design lattice ([diagnosis] design_step): the runs a diagnosis asks for, other than its
// answers, sit on fixed nodes, so a second self-test draw finds most of them in the cache. The
// stand-in model here counts distinct settings the way the run cache keys them (case,
// parameters, includes): "made" is a setting seen for the first time, "cached" a repeat.
#include <gtest/gtest.h>

#include <iostream>
#include <set>

#include "campaign.h"
#include "model.h"
#include "selftest.h"

using namespace weft::gap;
using json = nlohmann::json;

namespace {

class CountingModel : public GapModel {
 public:
  explicit CountingModel(const Campaign& c) : inner_(c) {}
  std::vector<Prediction> evaluate(const std::vector<Setting>& batch) override {
    std::vector<Prediction> out;
    for (const auto& s : batch) {
      std::string key = std::to_string(s.case_index);
      char b[40];
      for (const auto& [k, v] : s.params) {
        std::snprintf(b, sizeof b, "%.17g", v);
        key += ";" + k + "=" + b;
      }
      for (const auto& [k, v] : s.includes) key += ";" + k + "->" + v;
      if (seen_.insert(key).second) ++stats_.made;
      else ++stats_.cached;
      out.push_back(inner_.predict(s));
    }
    return out;
  }

 private:
  AnalyticTaylor inner_;
  std::set<std::string> seen_;
};

json two_draws(double design_step) {
  Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
  c.selftest.design_step = design_step;
  CountingModel m(c);
  SelftestOptions o;
  o.draws = 2;
  o.effects = {"wall_friction"};
  o.controls.clear();
  return selftest(c, m, o);
}

long long stage_runs(const json& trial, const std::string& part) {
  long long n = 0;
  for (const auto& [k, v] : trial["runs_by_stage"].items())
    if (k.find(part) != std::string::npos) n += v.get<long long>();
  return n;
}

}  // namespace

TEST(GapDesign, SecondDrawReusesTheLattice) {
  const json off = two_draws(0), on = two_draws(0.125);
  ASSERT_EQ(on["trials"].size(), 2u);
  for (const json* r : {&off, &on})
    for (const auto& t : (*r)["trials"]) {
      std::cout << "design_step " << (r == &on ? 0.125 : 0.0) << " draw " << t["draw"] << ": "
                << t["runs_made"] << " new runs " << t["runs_by_stage"].dump() << "\n";
      ASSERT_FALSE(t.contains("error")) << t["error"];
    }
  const auto& t0 = on["trials"][0];
  const auto& t1 = on["trials"][1];
  const long long made0 = t0["runs_made"], made1 = t1["runs_made"];
  const long long off1 = off["trials"][1]["runs_made"];
  // The stages that run on the lattice (calibration steps, u_num at the calibrated values,
  // screening) ask the second draw for few new nodes: most of its new runs are its own
  // experiments and the real runs at its answers.
  // The stepwise rescreen (diagnose.cpp 5a) is left out too: it runs at the lead's fitted values
  // on the lattice of the baseline plus the lead's parameter, cells that follow each draw's
  // answer (on the stand-in 580 of draw 1's 813 new runs), so it shares little between draws.
  const long long lattice1 = made1 - stage_runs(t1, "synthetic") - stage_runs(t1, "(fit)") -
                             stage_runs(t1, "stepwise screening");
  const long long lattice0 = made0 - stage_runs(t0, "synthetic") - stage_runs(t0, "(fit)") -
                             stage_runs(t0, "stepwise screening");
  EXPECT_LT(made1, made0) << "the second draw reuses the first one's lattice runs";
  EXPECT_LT(made1, off1) << "with the lattice the second draw costs fewer runs than without";
  EXPECT_LT(lattice1, lattice0 / 2) << "lattice runs of draw 1 vs draw 0";
  // Without the lattice each draw pays again for its calibrations (no sharing but the start).
  EXPECT_GT(stage_runs(off["trials"][1], "baseline calibration") - stage_runs(off["trials"][1], "(fit)"), 0);
  // The synthetic experiments are new in every draw (a draw's truth is its own).
  EXPECT_GT(stage_runs(t1, "synthetic"), 0);
  // Both draws still give a verdict with the lattice.
  for (const auto& t : on["trials"]) EXPECT_TRUE(t.contains("verdict"));
}
