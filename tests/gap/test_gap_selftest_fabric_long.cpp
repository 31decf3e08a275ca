// weft-gap selftest on the fabric campaign (examples/single_layer_gap, its [selftest] table): weft
// makes the synthetic experiments on the same small single-layer stand-in with one fabric effect
// switched on at a value drawn from its prior (and the baseline drawn in the middle half of its
// prior), with Gaussian noise at the campaign's relative uncertainties; the diagnoser gets the
// effect-off model and the whole catalogue. Cheap version: the [selftest] effects (yarn-yarn
// friction) x 1 draw, plus the null control (the truth is the diagnoser's own model: the verdict
// must be "no gap"). Long: a diagnosis per draw, each run 5-40 s on a shared machine.
// Needs the layer: bash examples/single_layer_gap/prepare.sh (the ctest fixture
// gap_single_layer_prepare runs it). By default it uses the campaign's own cache and run folders
// (out/single_layer_gap/ of the source tree): the diagnoses run on the design lattice, so the
// real diagnosis's runs serve the draws. Environment: WEFT_GAP_SELFTEST_DIR (another folder for
// the cache and runs), WEFT_GAP_SELFTEST_DRAWS, WEFT_GAP_SELFTEST_FIRST_DRAW,
// WEFT_GAP_SELFTEST_EFFECTS (comma list, or none), WEFT_GAP_SELFTEST_CONTROLS (comma list of
// null, pair, out_of_catalogue, or none; default null), WEFT_GAP_SELFTEST_WORKERS (default 1).
// The score table is printed; asserted: no failed trial, the null control's "no gap" and no
// confident wrong name anywhere.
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

TEST(GapSelftestFabricLong, SingleLayerScores) {
  const std::string campaign = std::string(WEFT_SOURCE_DIR) + "/examples/single_layer_gap/campaign.toml";
  const std::string layer = std::string(WEFT_SOURCE_DIR) + "/out/single_layer_gap/layer_param.k";
  ASSERT_TRUE(std::filesystem::exists(layer))
      << layer << " is missing: run bash examples/single_layer_gap/prepare.sh (or ctest -R gap_single_layer_prepare)";
  Campaign c = load_campaign(campaign);
  std::string dir = std::filesystem::path(c.settings.cache).parent_path().string();
  if (const char* d = std::getenv("WEFT_GAP_SELFTEST_DIR"); d && *d) {
    dir = d;
    c.settings.cache = dir + "/cache.sqlite";
    c.settings.run_dir = dir + "/runs";
  }
  std::filesystem::create_directories(dir);
  c.settings.workers = 1;
  if (const char* w = std::getenv("WEFT_GAP_SELFTEST_WORKERS")) c.settings.workers = std::max(1, std::atoi(w));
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
    if (o.effects == std::vector<std::string>{"none"}) o.effects.clear(), o.effect_trials = false;
  }
  o.controls = {"null"};  // the pair and out-of-catalogue controls cost a diagnosis each more
  if (const char* k = std::getenv("WEFT_GAP_SELFTEST_CONTROLS")) {
    o.controls.clear();
    for (const auto& x : list(k))
      if (x != "none") o.controls.insert(x);
  }
  o.progress = [](const std::string& l) { std::cout << "  " << l << std::endl; };
  o.on_trial = [&dir](const nlohmann::json& t) {
    std::ofstream(dir + "/selftest_trials.jsonl", std::ios::app) << t.dump() << "\n";
  };
  const auto r = selftest(c, m, o);
  std::cout << selftest_table(r);
  for (const auto& t : r["trials"])
    std::cout << "  runs of " << t["label"].get<std::string>() << " draw " << t["draw"] << ": "
              << t.value("runs_by_stage", nlohmann::json::object()).dump() << "\n";
  std::ofstream(dir + "/selftest_report.json") << r.dump(1) << "\n";
  for (const auto& s : r["scores"]) EXPECT_EQ(s["failed"], 0) << s["effect"];
  for (const auto& k : r["controls"]) {
    EXPECT_EQ(k["wrong_name"], 0) << k.dump();
    if (k["kind"] == "null") { EXPECT_EQ(k["expected_verdicts"], k["draws"]) << k.dump(); }
  }
}
