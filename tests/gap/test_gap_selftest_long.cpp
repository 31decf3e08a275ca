// weft-gap selftest on the coarse Taylor bar (examples/taylor_gap, its [selftest] table): weft
// makes the experiments on the medium mesh with one effect drawn from its prior, the diagnoser
// runs the coarse bar with the whole catalogue. Long: a diagnosis per draw (a few hundred coarse
// runs), 5 effects x 5 draws + 15 control draws. WEFT_GAP_SELFTEST_DRAWS=N shrinks it. The score
// table is printed; the assertions are the controls' (no gap on the null, no confident wrong
// name anywhere); the scores are reported, not asserted, since what a coarse bar with six
// length measurements can resolve is the finding.
// Environment (so a shared machine can run it on idle CPU without editing the test):
// WEFT_GAP_SELFTEST_WORKERS (weft processes at a time, default 2), WEFT_GAP_SELFTEST_EFFECTS
// (comma list of withheld effects, default the [selftest] / every physical effect; none: the
// controls only) and
// WEFT_GAP_SELFTEST_CONTROLS (comma list of null, pair, out_of_catalogue, or none),
// WEFT_GAP_SELFTEST_DIR (the folder of its run cache, run folders and report.json; default
// build/test_gap_selftest_long: point it at a folder outside the build to keep the runs) and
// WEFT_GAP_SELFTEST_DESIGN_STEP (the diagnoses' design lattice, default the campaign's
// [selftest] design_step; 0: runs where the optimiser goes, as before the lattice) and
// WEFT_GAP_SELFTEST_CAMPAIGN (another campaign file, relative to the source tree or absolute,
// e.g. examples/taylor_gap/campaign_scaled.toml: the same bar with the 1/10 bar's shots).
// WEFT_GAP_SELFTEST_FIRST_DRAW=N: start at draw N (draws N .. N + DRAWS - 1; each draw's truth
// and noise are those of the same draw in a run from 0, so one slow draw can be run alone).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "campaign.h"
#include "model.h"
#include "selftest.h"

using namespace weft::gap;

TEST(GapSelftestLong, TaylorBarScores) {
  std::string campaign = std::string(WEFT_SOURCE_DIR) + "/examples/taylor_gap/campaign.toml";
  if (const char* f = std::getenv("WEFT_GAP_SELFTEST_CAMPAIGN"); f && *f)
    campaign = std::filesystem::path(f).is_absolute() ? std::string(f) : std::string(WEFT_SOURCE_DIR) + "/" + f;
  Campaign c = load_campaign(campaign);
  std::string dir = std::string(WEFT_BINARY_DIR) + "/test_gap_selftest_long";
  if (const char* d = std::getenv("WEFT_GAP_SELFTEST_DIR"); d && *d) dir = d;
  std::filesystem::create_directories(dir);
  c.settings.cache = dir + "/cache.sqlite";  // kept between runs: a rerun redoes nothing
  c.settings.run_dir = dir + "/runs";
  c.settings.workers = 2;
  if (const char* w = std::getenv("WEFT_GAP_SELFTEST_WORKERS")) c.settings.workers = std::max(1, std::atoi(w));
  if (const char* h = std::getenv("WEFT_GAP_SELFTEST_DESIGN_STEP")) c.selftest.design_step = std::atof(h);
  SolverModel m(c, std::string(WEFT_BINARY_DIR) + "/bin/weft");
  SelftestOptions o;
  if (const char* d = std::getenv("WEFT_GAP_SELFTEST_DRAWS")) o.draws = std::atoi(d);
  if (const char* d = std::getenv("WEFT_GAP_SELFTEST_FIRST_DRAW")) o.first_draw = std::atoi(d);
  auto list = [](const char* v) {
    std::vector<std::string> out;
    std::stringstream ss(v);
    for (std::string x; std::getline(ss, x, ',');)
      if (!x.empty()) out.push_back(x);
    return out;
  };
  if (const char* e = std::getenv("WEFT_GAP_SELFTEST_EFFECTS")) {
    o.effects = list(e);
    // "none": the controls alone (the pair control still takes its effects from [selftest] pair)
    if (o.effects == std::vector<std::string>{"none"}) o.effects.clear(), o.effect_trials = false;
  }
  if (const char* k = std::getenv("WEFT_GAP_SELFTEST_CONTROLS")) {
    o.controls.clear();
    for (const auto& x : list(k))
      if (x != "none") o.controls.insert(x);
  }
  o.progress = [](const std::string& l) { std::cout << "  " << l << std::endl; };
  // One line per finished trial (appended: a resumed self-test adds its trials again).
  o.on_trial = [&dir](const nlohmann::json& t) { std::ofstream(dir + "/trials.jsonl", std::ios::app) << t.dump() << "\n"; };
  const auto r = selftest(c, m, o);
  std::cout << selftest_table(r);
  for (const auto& t : r["trials"])
    std::cout << "  runs of " << t["label"].get<std::string>() << " draw " << t["draw"] << ": "
              << t.value("runs_by_stage", nlohmann::json::object()).dump() << "\n";
  std::ofstream(dir + "/report.json") << r.dump(1) << "\n";
  for (const auto& s : r["scores"]) EXPECT_EQ(s["failed"], 0) << s["effect"];
  for (const auto& k : r["controls"]) {
    EXPECT_EQ(k["wrong_name"], 0) << k.dump();
    if (k["kind"] == "null") { EXPECT_EQ(k["expected_verdicts"], k["draws"]) << k.dump(); }
  }
}
