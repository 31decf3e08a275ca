#pragma once
// weft-gap selftest: the diagnosis checked on experiments whose cause is known. Each trial makes
// synthetic measurements with the campaign's own model: the baseline parameters drawn inside
// their prior, one effect (or two, or one outside the catalogue, or none) switched on at a value
// drawn from its prior, on the finer discretisation of [selftest] truth_numerical, with Gaussian
// noise of the campaign's own relative uncertainty at every measured (case, observable). The
// diagnoser then gets the effect-off model and the whole catalogue (every other effect is a
// decoy) and its verdict is scored against the truth.
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "campaign.h"
#include "model.h"

namespace weft::gap {

struct SelftestOptions {
  int draws = 0;                          // 0: [selftest] draws
  // The first draw's index: draws first_draw .. first_draw + draws - 1. A trial's truth and noise
  // come from (seed, draw index, label) alone, so draw N run by itself is the draw N of a run
  // from 0 (a long self-test can be resumed, or one slow draw run alone).
  int first_draw = 0;
  long long seed = -1;                    // < 0: [selftest] seed
  std::vector<std::string> effects;       // empty: [selftest] effects, else every physical effect
  bool effect_trials = true;              // false: the controls only (no withheld-effect rows)
  std::set<std::string> controls = {"null", "pair", "out_of_catalogue"};
  // Per trial, a baseline-only fit to the noise-free truth says whether the gap is detectable at
  // all (its expected chi^2 above the gap test's threshold); costs one calibration per trial.
  bool detectability = true;
  std::function<void(const std::string&)> progress;  // one line per finished trial
  // Each finished trial's record (as in the report's "trials"), so that a long self-test
  // stopped early still leaves what it scored.
  std::function<void(const nlohmann::json&)> on_trial;
};

// report: "trials" (one record each: truth, verdict, ranking, interval, shrinkage),
// "scores" (per withheld effect), "controls", "runs", "wall_s".
nlohmann::json selftest(const Campaign& c, GapModel& model, const SelftestOptions& opt);
// The score table of a selftest report, as printed by `weft-gap selftest`.
std::string selftest_table(const nlohmann::json& report);

}  // namespace weft::gap
