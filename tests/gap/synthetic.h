#pragma once
// Synthetic "measurements" for the gap tests: the analytic stand-in's own predictions with a
// known truth set, plus Gaussian noise at each observable's stated uncertainty. One mechanism
// for every gap test; each test says which cases and observables it measures and how noisy.
#include <functional>
#include <map>
#include <random>
#include <string>

#include "campaign.h"
#include "model.h"

namespace weft::gap::synth {

struct Synthetic {
  bool with_probe = false;        // also the probe split's cases
  bool with_base_params = false;  // the campaign's base parameters under each case's own
  double mesh = 0.0;              // > 0: MESH set (the self-test's finer "mesh")
  // Relative uncertainty of observable o of case k (0: not measured there).
  std::function<double(const Case& k, size_t o, const std::string& name)> rel;
};

// Replaces c.measurements. The draws come in case order, then observable order, one per
// measurement made, so a seed gives the same noise whatever test builds the campaign.
inline void synthesize(Campaign& c, const std::map<std::string, double>& truth, unsigned seed,
                       const Synthetic& how) {
  AnalyticTaylor m(c);
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0, 1);
  c.measurements.clear();
  for (size_t i = 0; i < c.cases.size(); ++i) {
    const Case& k = c.cases[i];
    if (k.split == Split::probe && !how.with_probe) continue;
    Setting s{static_cast<int>(i), k.parameters, {}};
    if (how.with_base_params)
      for (const auto& [n, v] : c.base_params) s.params.emplace(n, v);
    for (const auto& [n, v] : truth) s.params[n] = v;
    if (how.mesh > 0.0) s.params["MESH"] = how.mesh;
    const Prediction p = m.predict(s);
    for (size_t o = 0; o < c.observables.size(); ++o) {
      const double r = how.rel(k, o, c.observables[o].name);
      if (r == 0.0) continue;
      const double u = r * p.obs[o].value;
      c.measurements.push_back({k.name, c.observables[o].name, p.obs[o].value + u * nd(rng), u, "synthetic"});
    }
  }
}

// The stand-in's usual noise: 0.5 % on the final length, 1 % on the diameters and widths.
inline double stand_in_rel(const std::string& name) {
  return name == "final_length" ? 0.005 : 0.01;
}

// The analytic stand-in's campaign (examples/gap_analytic), which most gap tests diagnose.
inline Campaign stand_in() {
  return load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
}

// Its measurements replaced by its own predictions with `truth` set (SIGY 300 MPa unless the
// truth says otherwise), plus the usual noise (stand_in_rel).
inline void synthesize(Campaign& c, std::map<std::string, double> truth, unsigned seed) {
  if (!truth.count("SIGY")) truth["SIGY"] = 3e8;
  synthesize(c, truth, seed, {.rel = [](const Case&, size_t, const std::string& n) { return stand_in_rel(n); }});
}

}  // namespace weft::gap::synth
