#include "selftest.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "diagnose.h"

namespace weft::gap {

namespace {

using json = nlohmann::json;

double to_phys(const ParamRange& p, double x) {
  return p.log ? std::exp(std::log(p.lo) + x * std::log(p.hi / p.lo)) : p.lo + x * (p.hi - p.lo);
}
double to_x(const ParamRange& p, double v) {
  if (p.log) return v > 0 ? std::log(v / p.lo) / std::log(p.hi / p.lo) : 0.0;
  return (v - p.lo) / (p.hi - p.lo);
}

// FNV-1a: a per-trial seed that does not depend on which other trials run (std::hash may differ
// between library builds; this does not).
unsigned long long fnv(const std::string& s) {
  unsigned long long h = 1469598103934665603ull;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
  return h;
}

const Effect& find_effect(const Campaign& c, const std::string& n) {
  for (const auto& e : c.effects)
    if (e.name == n) return e;
  throw std::runtime_error("selftest: no effect '" + n + "' in the catalogue");
}

// The campaign with effect e always on, its parameter calibrated with the baseline: what is
// left of a two-effect truth once e is in.
Campaign fold(const Campaign& c, const Effect& e) {
  Campaign k = c;
  for (const auto& p : e.params) k.baseline.push_back(p);
  for (auto& cs : k.cases) {
    for (const auto& [n, v] : e.set) cs.parameters[n] = v;
    for (const auto& [n, f] : e.includes) cs.includes[n] = f;
  }
  return k;
}

struct Detect {
  double lambda = 0;
  bool detectable = false;
  json by_stage;  // new runs per stage of the detectability fit
};
// A baseline-only fit to noise-free data: its chi^2 is the gap test's noncentrality; the gap is
// detectable when the expected chi^2 (dof + lambda) passes the test's threshold, or the largest
// noise-free |z| passes the max-|z| bound.
Detect detect(const Campaign& clean, GapModel& model) {
  DiagnoseOptions go;
  go.gap_only = true;
  const auto rep = diagnose(clean, model, go).report;
  const auto& g = rep["gap_test"];
  Detect d;
  d.by_stage = rep["runs"]["by_stage"];
  d.lambda = g["chi2"].get<double>();
  const double dof = g["dof"].get<double>();
  const double crit = boost::math::quantile(boost::math::chi_squared(std::max(dof, 1.0)), 1 - clean.settings.alpha);
  d.detectable = d.lambda + dof > crit || g["max_abs_z"].get<double>() > g["z_bound"].get<double>();
  return d;
}

struct Trial {
  std::string kind;                      // effect, null, pair, out_of_catalogue
  std::vector<std::string> truth_effects;
  std::string label;                     // what the score table groups by
  int draw = 0;
  bool withhold = false;                 // out-of-catalogue by removing the effect
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? std::nan("") : std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

json selftest(const Campaign& c, GapModel& model, const SelftestOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const SelftestSettings& st = c.selftest;
  const int draws = opt.draws > 0 ? opt.draws : st.draws;
  const unsigned long long seed = opt.seed >= 0 ? static_cast<unsigned long long>(opt.seed) : st.seed;
  if (opt.first_draw < 0) throw std::runtime_error("selftest: first draw " + std::to_string(opt.first_draw) + " < 0");
  const int d0 = opt.first_draw, d1 = opt.first_draw + draws;
  std::vector<std::string> effects = !opt.effects.empty() ? opt.effects : st.effects;
  if (effects.empty())
    for (const auto& e : c.effects)
      if (e.available && !e.numerical) effects.push_back(e.name);
  for (const auto& n : effects) {
    const Effect& e = find_effect(c, n);
    if (!e.available || e.numerical || e.params.empty())
      throw std::runtime_error("selftest: effect '" + n + "' is not an available physical effect");
  }
  for (const auto& n : st.truth_numerical) find_effect(c, n);

  std::vector<Trial> trials;
  json skipped = json::array();  // asked-for controls the campaign cannot make (said, not hidden)
  if (opt.effect_trials)
    for (const auto& n : effects)
      for (int d = d0; d < d1; ++d) trials.push_back({"effect", {n}, n, d, false});
  if (opt.controls.count("null"))
    for (int d = d0; d < d1; ++d) trials.push_back({"null", {}, "control: no effect", d, false});
  if (opt.controls.count("pair")) {
    std::vector<std::string> pr = st.pair;
    if (pr.empty() && effects.size() >= 2) pr = {effects[0], effects[1]};
    if (pr.size() == 2)
      for (int d = d0; d < d1; ++d) trials.push_back({"pair", pr, "control: " + pr[0] + " + " + pr[1], d, false});
    else
      skipped.push_back("pair: fewer than two effects and no [selftest] pair");
  }
  if (opt.controls.count("out_of_catalogue")) {
    if (!st.out_of_catalogue.empty()) {
      std::string lab;
      for (const auto& [k, v] : st.out_of_catalogue) lab += (lab.empty() ? "" : ", ") + k + "=" + fmt(v);
      for (int d = d0; d < d1; ++d) trials.push_back({"out_of_catalogue", {}, "control: outside (" + lab + ")", d, false});
    } else if (!st.out_of_catalogue_effect.empty()) {
      const std::string& n = st.out_of_catalogue_effect;
      for (int d = d0; d < d1; ++d)
        trials.push_back({"out_of_catalogue", {n}, "control: outside (" + n + " withheld)", d, true});
    } else {
      skipped.push_back("out_of_catalogue: no [selftest] out_of_catalogue or out_of_catalogue_effect");
    }
  }

  // Draw by draw (every effect and control at draw 0, then draw 1...): a self-test stopped
  // early has scored every row, and each trial's seed does not depend on the order.
  std::stable_sort(trials.begin(), trials.end(), [](const Trial& a, const Trial& b) { return a.draw < b.draw; });
  // Which (case, observable) pairs carry data, with their relative uncertainty.
  struct Slot {
    int ci, oi;
    double rel;
  };
  std::vector<Slot> slots;
  std::vector<int> cases;
  for (const auto& m : c.measurements) {
    const int ci = c.case_index(m.case_name), oi = c.observable_index(m.observable);
    double rel = m.value != 0 ? m.u / std::abs(m.value) : 0;
    if (st.noise.count(m.observable)) rel = st.noise.at(m.observable);
    if (!(rel > 0))
      throw std::runtime_error("selftest: measurement " + m.where + " has no relative uncertainty (set [selftest] noise)");
    slots.push_back({ci, oi, rel});
    if (std::find(cases.begin(), cases.end(), ci) == cases.end()) cases.push_back(ci);
  }
  // [selftest] extra_cases: probe cases the synthetic experiments measure too (every observable
  // that has data, at that observable's median relative uncertainty), calibration cases of the
  // self-test's diagnoses.
  std::vector<int> extra;
  {
    std::map<int, std::vector<double>> rels;
    for (const auto& sl : slots) rels[sl.oi].push_back(sl.rel);
    for (const auto& n : st.extra_cases) {
      const int ci = c.case_index(n);
      if (ci < 0) throw std::runtime_error("selftest: extra case '" + n + "' is not a case of the campaign");
      extra.push_back(ci);
      cases.push_back(ci);
      for (auto& [oi, v] : rels) {
        std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
        slots.push_back({ci, oi, v[v.size() / 2]});
      }
    }
  }

  json out;
  json jt = json::array();
  for (const Trial& t : trials) {
    const long long made0 = model.stats().made;
    const auto tt0 = std::chrono::steady_clock::now();
    std::seed_seq sq{static_cast<unsigned>(seed), static_cast<unsigned>(t.draw),
                     static_cast<unsigned>(fnv(t.kind + "/" + t.label)),
                     static_cast<unsigned>(fnv(t.kind + "/" + t.label) >> 32)};
    std::mt19937_64 rng(sq);
    std::uniform_real_distribution<double> inner(0.25, 0.75), whole(0.0, 1.0);
    std::normal_distribution<double> nd(0.0, 1.0);
    // The truth: baseline inside the middle half of its prior (a calibration pinned at a bound
    // tests the bound, not the diagnosis), effects anywhere in theirs.
    std::map<std::string, double> truth;
    std::map<std::string, std::string> truth_inc;
    for (const auto& b : c.baseline) truth[b.name] = to_phys(b, inner(rng));
    json jtruth = json::object();
    for (const auto& n : t.truth_effects) {
      const Effect& e = find_effect(c, n);
      for (const auto& [k, v] : e.set) truth[k] = v;
      for (const auto& [k, v] : e.includes) truth_inc[k] = v;
      const auto& p = e.params.front();
      truth[p.name] = to_phys(p, whole(rng));
      jtruth[n] = {{p.name, truth[p.name]}};
    }
    if (t.kind == "out_of_catalogue" && !t.withhold)
      for (const auto& [k, v] : st.out_of_catalogue) truth[k] = v, jtruth["outside"][k] = v;
    for (const auto& n : st.truth_numerical) {
      const Effect& e = find_effect(c, n);
      for (const auto& [k, v] : e.set) truth[k] = v;
      for (const auto& [k, v] : e.includes) truth_inc[k] = v;
    }
    // The same truth with the withheld effect(s) off (the deck's defaults, the finer
    // discretisation kept): the effect-on minus effect-off observables say how large the effect
    // is against u_val, whatever re-tuning could mimic (the draw's effect size).
    std::map<std::string, double> truth_off = truth;
    std::map<std::string, std::string> truth_inc_off;
    for (const auto& n : t.truth_effects) {
      const Effect& e = find_effect(c, n);
      for (const auto& [k, v] : e.set) truth_off.erase(k);
      for (const auto& [k, v] : e.off) truth_off[k] = v;
    }
    if (t.kind == "out_of_catalogue" && !t.withhold)
      for (const auto& [k, v] : st.out_of_catalogue) truth_off.erase(k);
    for (const auto& n : st.truth_numerical) {
      const Effect& e = find_effect(c, n);
      for (const auto& [k, v] : e.set) truth_off[k] = v;
      for (const auto& [k, v] : e.includes) truth_inc_off[k] = v;
    }
    const bool with_off = t.kind != "null";
    std::vector<Setting> batch;
    for (int pass = 0; pass < (with_off ? 2 : 1); ++pass)
      for (int ci : cases) {
        Setting s{ci, c.cases[ci].parameters, c.cases[ci].includes};
        for (const auto& [k, v] : pass ? truth_off : truth) s.params[k] = v;
        for (const auto& [k, v] : pass ? truth_inc_off : truth_inc) s.includes[k] = v;
        batch.push_back(s);
      }
    const long long made_truth0 = model.stats().made;
    const auto pred = model.evaluate(batch);
    const long long truth_runs = model.stats().made - made_truth0;
    std::map<std::pair<int, int>, double> T, Toff;
    std::string fail, fail_off;
    for (size_t k = cases.size(); k < batch.size(); ++k) {
      if (!pred[k].ok()) {
        fail_off = "effect-off truth run of case '" + c.cases[batch[k].case_index].name + "' failed: " + pred[k].error;
        break;
      }
      for (size_t o = 0; o < pred[k].obs.size(); ++o)
        if (pred[k].obs[o].ok()) Toff[{batch[k].case_index, static_cast<int>(o)}] = pred[k].obs[o].value;
    }
    for (size_t k = 0; k < cases.size(); ++k) {
      if (!pred[k].ok()) {
        fail = "truth run of case '" + c.cases[batch[k].case_index].name + "' failed: " + pred[k].error;
        break;
      }
      for (size_t o = 0; o < pred[k].obs.size(); ++o)
        if (pred[k].obs[o].ok()) T[{batch[k].case_index, static_cast<int>(o)}] = pred[k].obs[o].value;
    }
    json rec = {{"kind", t.kind}, {"label", t.label}, {"draw", t.draw}, {"truth", truth},
                {"truth_effects", t.truth_effects}, {"truth_effect_values", jtruth}};
    rec["runs_by_stage"] = {{"synthetic experiments", truth_runs}};
    json measured_cases = json::array();
    for (int ci : cases) measured_cases.push_back(c.cases[ci].name);
    rec["synthetic_cases"] = measured_cases;
    Campaign cc = c;
    cc.measurements.clear();
    if (st.design_step >= 0) cc.settings.design_step = st.design_step;
    for (int ci : extra) cc.cases[ci].split = Split::calibration;
    Campaign clean = cc;
    for (const auto& sl : slots) {
      if (!fail.empty()) break;
      if (!T.count({sl.ci, sl.oi})) {
        fail = "truth of " + c.cases[sl.ci].name + "/" + c.observables[sl.oi].name + " has no value";
        break;
      }
      const double v = T[{sl.ci, sl.oi}], u = sl.rel * std::abs(v);
      cc.measurements.push_back({c.cases[sl.ci].name, c.observables[sl.oi].name, v + u * nd(rng), u, "selftest"});
      clean.measurements.push_back({c.cases[sl.ci].name, c.observables[sl.oi].name, v, u, "selftest (noise-free)"});
    }
    if (!fail.empty()) {
      rec["error"] = fail;
      jt.push_back(rec);
      if (opt.on_trial) opt.on_trial(rec);
      if (opt.progress) opt.progress(t.label + " draw " + std::to_string(t.draw) + ": " + fail);
      continue;
    }
    if (t.withhold) {
      auto rm = [&](Campaign& k) {
        k.effects.erase(std::remove_if(k.effects.begin(), k.effects.end(),
                                       [&](const Effect& e) { return e.name == t.truth_effects.front(); }),
                        k.effects.end());
      };
      rm(cc), rm(clean);
    }
    // Detectability: the effect-off model fitted to the noise-free truth; its chi^2 is the
    // noncentrality of the gap test.
    if (opt.detectability) {
      const Detect d = detect(clean, model);
      rec["noncentrality"] = d.lambda;
      rec["detectable"] = d.detectable;
      for (const auto& [k, v] : d.by_stage.items()) rec["runs_by_stage"]["detectability: " + k] = v;
      // Two effects: is each still detectable once the other is in the model?
      if (t.kind == "pair")
        for (size_t i = 0; i < 2; ++i) {
          const Detect dr = detect(fold(clean, find_effect(c, t.truth_effects[i])), model);
          rec["beyond"][t.truth_effects[i]] = {{"noncentrality", dr.lambda}, {"detectable", dr.detectable}};
          for (const auto& [k, v] : dr.by_stage.items()) {
            const std::string key = "detectability beyond one effect: " + k;
            rec["runs_by_stage"][key] = rec["runs_by_stage"].value(key, 0LL) + v.get<long long>();
          }
        }
    }
    const DiagnosisResult r = diagnose(cc, model);
    const json& rep = r.report;
    if (with_off) {
      // Effect size against the diagnoser's own u_val (its gap map), with the gap test's dof
      // and bound: "visible" when the effect-off model at the true baseline would fail the test
      // in expectation. Detectable (above) is stricter: visible beyond what re-tuning mimics.
      if (!fail_off.empty()) {
        rec["effect_size"] = {{"error", fail_off}};
      } else {
        std::map<std::pair<int, int>, double> uval;
        for (const auto& gm : rep["gap_map"])
          uval[{c.case_index(gm["case"]), c.observable_index(gm["observable"])}] = gm["u_val"].get<double>();
        double lam = 0, zm = 0;
        for (const auto& sl : slots) {
          const auto on = T.find({sl.ci, sl.oi}), off = Toff.find({sl.ci, sl.oi});
          const auto u = uval.find({sl.ci, sl.oi});
          if (on == T.end() || off == Toff.end() || u == uval.end()) continue;
          const double z = (on->second - off->second) / u->second;
          lam += z * z, zm = std::max(zm, std::abs(z));
        }
        const auto& g = rep["gap_test"];
        const double dof = g["dof"].get<double>();
        const double crit =
            boost::math::quantile(boost::math::chi_squared(std::max(dof, 1.0)), 1 - c.settings.alpha);
        rec["effect_size"] = {{"chi2", lam}, {"max_abs_z", zm},
                              {"visible", lam + dof > crit || zm > g["z_bound"].get<double>()}};
      }
    }
    for (const auto& [k, v] : rep["runs"]["by_stage"].items()) rec["runs_by_stage"]["diagnosis: " + k] = v;
    rec["verdict"] = r.verdict.kind;
    rec["verdict_effects"] = r.verdict.effects;
    rec["combination"] = rep["verdict"].value("combination", false);
    rec["ranking"] = rep.value("ranking", json::array());
    // What the attribution tried, in brief (why a verdict came out as it did).
    json tried = json::array();
    for (const auto& a : rep.value("attribution", json::array()))
      tried.push_back({{"effects", {a["effect"]}}, {"chi2_cal", a["chi2_calibration"]}, {"chi2_held", a["chi2_heldout"]},
                       {"explains", a["explains_gap"]}, {"away_from_off", a["away_from_off"]},
                       {"helps_heldout", a["helps_heldout"]}, {"p_all", a["p_value_all"]}});
    for (const auto& a : rep.value("pair_attribution", json::array()))
      tried.push_back({{"effects", a["effects"]}, {"chi2_cal", a["chi2_calibration"]}, {"chi2_held", a["chi2_heldout"]},
                       {"explains", a["explains_gap"]}, {"both_needed", a["both_needed"]},
                       {"helps_heldout", a["helps_heldout"]}, {"p_all", a["p_value_all"]}});
    rec["attributions"] = tried;
    // The stepwise step (diagnose.cpp 5a), in brief: from each lead, what its residual left,
    // which effects the rescreen credited beyond the threshold, and why it stopped.
    json sw = json::array();
    for (const auto& lead : rep.value("stepwise", json::array())) {
      json steps = json::array();
      for (const auto& st : lead["steps"]) {
        json b = {{"model", st["model"]}, {"chi2_cal", st["chi2_calibration"]}, {"chi2_held", st["chi2_heldout"]},
                  {"explains", st["explains_gap"]}};
        if (st.contains("rescreen")) {
          const auto& rs = st["rescreen"];
          b["residual_chi2_cal"] = rs.value("residual_chi2_calibration", 0.0);
          b["credit_threshold"] = rs.value("credit_threshold", 0.0);
          if (rs.contains("skipped")) b["rescreen_skipped"] = true;
          json cr = json::object();
          for (const auto& e : rs.value("effects", json::array())) cr[e["effect"].get<std::string>()] = e["credit_chi2"];
          if (!cr.empty()) b["credits"] = cr;
        }
        for (const char* k : {"added", "rivals", "stop"})
          if (st.contains(k)) b[k] = st[k];
        steps.push_back(b);
      }
      sw.push_back({{"lead", lead["lead"]}, {"steps", steps}});
    }
    if (!sw.empty()) rec["stepwise"] = sw;
    std::vector<std::string> rk = rec["ranking"].get<std::vector<std::string>>();
    const bool claims = r.verdict.kind == "named" || r.verdict.kind == "tie";
    if (t.kind == "effect") {
      const std::string& te = t.truth_effects.front();
      rec["top1"] = claims && !rk.empty() && rk[0] == te;
      rec["top3"] = std::find(rk.begin(), rk.begin() + std::min<size_t>(3, rk.size()), te) != rk.begin() + std::min<size_t>(3, rk.size());
      rec["wrong_name"] = claims && std::find(r.verdict.effects.begin(), r.verdict.effects.end(), te) == r.verdict.effects.end();
    } else if (t.kind == "pair") {
      int in = 0;
      for (const auto& te : t.truth_effects)
        in += std::find(r.verdict.effects.begin(), r.verdict.effects.end(), te) != r.verdict.effects.end();
      rec["true_named"] = in;
      rec["wrong_name"] = claims && in == 0;
    } else {
      rec["wrong_name"] = claims;
    }
    // The true effect's stated interval: from the single attribution, or the pair's.
    json intervals = json::object();
    auto take_interval = [&](const json& a) {
      for (const auto& te : t.truth_effects) {
        if (t.withhold) continue;
        const auto& p = find_effect(c, te).params.front();
        if (a.contains("parameters") && a["parameters"].contains(p.name)) {
          const auto iv = a["parameters"][p.name]["interval95"];
          const double lo = iv[0].get<double>(), hi = iv[1].get<double>(), tv = truth.at(p.name);
          // The width in the prior's scaled coordinate (1 = the whole prior): an interval that
          // spans the prior is "inside" by default and says nothing.
          const double w = std::clamp(to_x(p, hi), 0.0, 1.0) - std::clamp(to_x(p, lo), 0.0, 1.0);
          intervals[te] = {{"param", p.name}, {"true", tv}, {"value", a["parameters"][p.name]["value"]},
                           {"interval95", iv}, {"inside", lo <= tv && tv <= hi}, {"width_prior_fraction", w}};
        }
      }
    };
    // Shrinkage: the fix the verdict proposes, on the held-out split: predicted (rms z against
    // the noisy data) and true (rms of (S - truth) / u_val, noise-free).
    const json* fix = nullptr;
    if (claims && rec["combination"].get<bool>()) {
      // (the report itself, not a copy: fix must outlive the loop)
      if (rep.contains("pair_attribution"))
        for (const auto& pa : rep["pair_attribution"])
          if (pa["effects"][0] == r.verdict.effects[0] && pa["effects"][1] == r.verdict.effects[1]) fix = &pa;
    } else if (claims) {
      for (const auto& a : rep["attribution"])
        if (a["effect"] == r.verdict.effects[0]) fix = &a;
    }
    if (t.kind == "effect" && rep.contains("attribution")) {
      for (const auto& a : rep["attribution"])
        if (a["effect"] == t.truth_effects.front()) take_interval(a);
    } else if (t.kind == "pair") {
      // A true effect attributed alone (e.g. the dominant one of a tie) states its interval too;
      // the pair's fit, where it is the verdict, overrides it. (Not scored: the controls' rows
      // count verdicts; the interval is what the report of a control draw can quote.)
      if (rep.contains("attribution"))
        for (const auto& a : rep["attribution"])
          if (std::find(t.truth_effects.begin(), t.truth_effects.end(), a["effect"].get<std::string>()) !=
              t.truth_effects.end())
            take_interval(a);
      if (fix && rec["combination"].get<bool>()) take_interval(*fix);
    }
    rec["intervals"] = intervals;
    if (fix) {
      std::vector<double> tb, ta;
      for (const auto& gm : rep["gap_map"]) {
        if (gm["split"] != "heldout") continue;
        const std::string cn = gm["case"], on = gm["observable"];
        const auto tv = T.find({c.case_index(cn), c.observable_index(on)});
        const double uv = gm["u_val"].get<double>();
        const json& b = rep["baseline_predictions"][cn][on];
        const json& a = (*fix)["predictions"][cn][on];
        if (tv == T.end() || b.is_null() || a.is_null()) continue;
        tb.push_back((b.get<double>() - tv->second) / uv);
        ta.push_back((a.get<double>() - tv->second) / uv);
      }
      rec["shrinkage"] = {{"fix", r.verdict.effects},
                          {"pred_before", (*fix)["rms_z_heldout_before"]}, {"pred_after", (*fix)["rms_z_heldout_after"]},
                          {"true_before", tb.empty() ? json(nullptr) : json(rms(tb))},
                          {"true_after", ta.empty() ? json(nullptr) : json(rms(ta))}};
    }
    rec["runs_made"] = model.stats().made - made0;
    rec["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - tt0).count();
    if (opt.progress) {
      std::string v = r.verdict.kind;
      for (const auto& e : r.verdict.effects) v += " " + e;
      opt.progress(t.label + " draw " + std::to_string(t.draw) + ": " + v + " (" +
                   std::to_string(rec["runs_made"].get<long long>()) + " runs, " + fmt(rec["wall_s"].get<double>()) + " s)");
    }
    if (opt.on_trial) opt.on_trial(rec);
    jt.push_back(rec);
  }
  out["trials"] = jt;

  // ---- scores per withheld effect, and the controls
  json scores = json::array();
  for (const auto& n : effects) {
    if (!opt.effect_trials) break;  // the controls alone: no score rows of zero draws
    int nd = 0, det = 0, top1 = 0, top3 = 0, top1d = 0, top3d = 0, wrong = 0, nogap = 0, unexpl = 0, tie = 0;
    int iv_n = 0, iv_in = 0, failed = 0, vis = 0, iv_nd = 0, iv_ind = 0, nogap_right = 0, nogap_missed = 0;
    std::vector<double> pb, pa, tb, ta, width;
    for (const auto& r : jt) {
      if (r["kind"] != "effect" || r["label"] != n) continue;
      ++nd;
      if (r.contains("error")) {
        ++failed;
        continue;
      }
      const bool d = r.value("detectable", true);
      det += d;
      top1 += r["top1"].get<bool>(), top3 += r["top3"].get<bool>();
      top1d += d && r["top1"].get<bool>(), top3d += d && r["top3"].get<bool>();
      wrong += r["wrong_name"].get<bool>();
      nogap += r["verdict"] == "no gap", unexpl += r["verdict"] == "unexplained", tie += r["verdict"] == "tie";
      // "no gap" is right only where the draw is undetectable; on a detectable draw it is a miss.
      nogap_right += !d && r["verdict"] == "no gap", nogap_missed += d && r["verdict"] == "no gap";
      vis += r.contains("effect_size") && r["effect_size"].value("visible", false);
      if (r["intervals"].contains(n)) {
        const bool in = r["intervals"][n]["inside"].get<bool>();
        ++iv_n, iv_in += in;
        if (d) ++iv_nd, iv_ind += in;
        width.push_back(r["intervals"][n].value("width_prior_fraction", std::nan("")));
      }
      if (r.contains("shrinkage") && r["top1"].get<bool>()) {
        const auto& s = r["shrinkage"];
        pb.push_back(s["pred_before"]), pa.push_back(s["pred_after"]);
        if (!s["true_before"].is_null()) tb.push_back(s["true_before"]), ta.push_back(s["true_after"]);
      }
    }
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x;
      return v.empty() ? json(nullptr) : json(s / static_cast<double>(v.size()));
    };
    scores.push_back({{"effect", n}, {"draws", nd}, {"failed", failed}, {"detectable", det},
                      {"visible", vis}, {"top1", top1}, {"top3", top3}, {"top1_detectable", top1d},
                      {"top3_detectable", top3d}, {"wrong_name", wrong}, {"tie", tie}, {"no_gap", nogap},
                      {"no_gap_undetectable", nogap_right}, {"no_gap_detectable", nogap_missed},
                      {"right", top1d + nogap_right}, {"unexplained", unexpl},
                      {"interval_n", iv_n}, {"interval_inside", iv_in}, {"interval_n_detectable", iv_nd},
                      {"interval_inside_detectable", iv_ind}, {"interval_width_mean", mean(width)},
                      {"pred_rms_before", mean(pb)}, {"pred_rms_after", mean(pa)},
                      {"true_rms_before", mean(tb)}, {"true_rms_after", mean(ta)}});
  }
  out["scores"] = scores;
  json controls = json::array();
  std::vector<std::string> labels;
  for (const auto& r : jt)
    if (r["kind"] != "effect" && std::find(labels.begin(), labels.end(), r["label"]) == labels.end())
      labels.push_back(r["label"]);
  for (const auto& lab : labels) {
    json tally = json::object();
    int nd = 0, wrong = 0, det = 0, pass = 0;
    std::string kind;
    for (const auto& r : jt) {
      if (r["label"] != lab) continue;
      kind = r["kind"];
      ++nd;
      if (r.contains("error")) {
        tally["run failed"] = tally.value("run failed", 0) + 1;
        continue;
      }
      std::string v = r["verdict"];
      for (const auto& e : r["verdict_effects"]) v += " " + e.get<std::string>();
      tally[v] = tally.value(v, 0) + 1;
      wrong += r["wrong_name"].get<bool>();
      const bool d = r.value("detectable", true);
      det += d;
      // What the control must say: null "no gap"; outside the catalogue "unexplained" (or "no
      // gap" when the effect is undetectable); a pair: both named, or the dominant one.
      if (kind == "null") pass += r["verdict"] == "no gap";
      else if (kind == "out_of_catalogue") pass += r["verdict"] == "unexplained" || (!d && r["verdict"] == "no gap");
      else if (kind == "pair") {
        // Both named; or one named (or none) where the rest is undetectable beyond it.
        bool ok = r["true_named"].get<int>() == 2;
        const auto& ve = r["verdict_effects"];
        if (!ok && r.contains("beyond") && r["verdict"] == "named" && ve.size() == 1 && r["beyond"].contains(ve[0])) {
          // One named: right where the other is undetectable once it is in, or where it is the
          // dominant of the two (what remains with it in is the smaller remainder).
          const auto& bn = r["beyond"];
          const std::string named = ve[0];
          ok = !bn[named]["detectable"].get<bool>();
          for (const auto& [other, x] : bn.items())
            if (other != named && bn[named]["noncentrality"].get<double>() <= x["noncentrality"].get<double>()) ok = true;
        }
        if (!ok && r["verdict"] == "no gap") ok = !d;
        pass += ok;
      }
    }
    controls.push_back({{"control", lab}, {"kind", kind}, {"draws", nd}, {"detectable", det},
                        {"expected_verdicts", pass}, {"wrong_name", wrong}, {"verdicts", tally}});
  }
  out["controls"] = controls;
  out["controls_skipped"] = skipped;
  out["runs"] = {{"made", model.stats().made}, {"cached", model.stats().cached}, {"failed", model.stats().failed},
                 {"solver_wall_s", model.stats().wall_s}};
  out["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out["seed"] = seed;
  out["draws"] = draws;
  out["first_draw"] = d0;
  out["campaign"] = c.name;
  out["truth_numerical"] = st.truth_numerical;
  return out;
}

std::string selftest_table(const json& rep) {
  std::string s;
  char b[512];
  const int d0 = rep.value("first_draw", 0);
  std::snprintf(b, sizeof b, "weft-gap selftest: %s, %d draws per effect%s, seed %llu, truth on %s\n",
                rep["campaign"].get<std::string>().c_str(), rep["draws"].get<int>(),
                d0 > 0 ? (" from draw " + std::to_string(d0)).c_str() : "", rep["seed"].get<unsigned long long>(),
                rep["truth_numerical"].empty() ? "the diagnoser's discretisation"
                                               : ("+ " + rep["truth_numerical"].dump()).c_str());
  s += b;
  std::snprintf(b, sizeof b, "%-20s %5s %6s %9s %9s %5s %4s %9s %6s %9s %6s %5s  %-15s %-15s\n", "withheld effect",
                "draws", "detect", "top-1", "top-3 det", "wrong", "tie", "no-gap r/m", "unexpl", "in95 det", "width",
                "right", "pred rms z ho", "true rms ho");
  s += b;
  auto ratio = [](int a, int n) { return std::to_string(a) + "/" + std::to_string(n); };
  auto pair = [](const json& x, const json& y) {
    if (x.is_null()) return std::string("-");
    char q[64];
    std::snprintf(q, sizeof q, "%.2f -> %.2f", x.get<double>(), y.get<double>());
    return std::string(q);
  };
  int T1 = 0, N = 0, D = 0, T1d = 0, T3d = 0, W = 0, IND = 0, IVD = 0, R = 0, V = 0;
  auto width = [](const json& w) {
    if (w.is_null()) return std::string("-");
    char q[32];
    std::snprintf(q, sizeof q, "%.2f", w.get<double>());
    return std::string(q);
  };
  for (const auto& r : rep["scores"]) {
    const int n = r["draws"], d = r["detectable"], vis = r.value("visible", 0);
    std::snprintf(b, sizeof b, "%-20s %5d %6s %9s %9s %5d %4d %9s %6d %9s %6s %5s  %-15s %-15s\n",
                  r["effect"].get<std::string>().c_str(), n, (std::to_string(d) + " (" + std::to_string(vis) + ")").c_str(),
                  (ratio(r["top1"], n) + " (" + ratio(r["top1_detectable"], d) + ")").c_str(),
                  ratio(r["top3_detectable"], d).c_str(), r["wrong_name"].get<int>(), r["tie"].get<int>(),
                  (ratio(r["no_gap_undetectable"], n - d) + " " + std::to_string(r["no_gap_detectable"].get<int>())).c_str(),
                  r["unexplained"].get<int>(),
                  ratio(r["interval_inside_detectable"], r["interval_n_detectable"]).c_str(),
                  width(r["interval_width_mean"]).c_str(), ratio(r["right"], n).c_str(),
                  pair(r["pred_rms_before"], r["pred_rms_after"]).c_str(),
                  pair(r["true_rms_before"], r["true_rms_after"]).c_str());
    s += b;
    N += n, D += d, V += vis, T1 += r["top1"].get<int>();
    T1d += r["top1_detectable"].get<int>(), T3d += r["top3_detectable"].get<int>(), R += r["right"].get<int>();
    W += r["wrong_name"].get<int>(), IND += r["interval_inside_detectable"].get<int>(), IVD += r["interval_n_detectable"].get<int>();
  }
  std::snprintf(b, sizeof b, "%-20s %5d %6s %9s %9s %5d %4s %9s %6s %9s %6s %5s\n", "all", N,
                (std::to_string(D) + " (" + std::to_string(V) + ")").c_str(),
                (ratio(T1, N) + " (" + ratio(T1d, D) + ")").c_str(), ratio(T3d, D).c_str(), W, "", "", "",
                ratio(IND, IVD).c_str(), "", ratio(R, N).c_str());
  s += b;
  s += "  detect = draws whose effect the baseline cannot mimic (noise-free baseline fit fails the gap test in\n"
       "  expectation); in brackets: visible, the effect-on minus effect-off truth against u_val fails it;\n"
       "  top-1 = the verdict names the withheld effect first (in brackets: over detectable draws);\n"
       "  top-3 det = it is among the diagnoser's first three, over detectable draws; wrong = a verdict that\n"
       "  names only other effects; no-gap r/m = 'no gap' on undetectable draws (right) / on detectable ones\n"
       "  (missed); in95 det = true value inside the stated interval, detectable draws where it was attributed;\n"
       "  width = the interval's mean width as a fraction of the prior (scaled coordinate); right = top-1 on\n"
       "  detectable draws plus 'no gap' on undetectable ones; rms z ho = held-out rms before -> after the\n"
       "  verdict's fix (top-1 draws), predicted against the noisy data and true against the noise-free truth.\n";
  for (const auto& cc : rep["controls"]) {
    std::string v;
    for (const auto& [k, x] : cc["verdicts"].items()) v += (v.empty() ? "" : ", ") + k + " x" + std::to_string(x.get<int>());
    std::snprintf(b, sizeof b, "%-44s %d/%d as expected (detectable %d), wrong names %d: %s\n",
                  cc["control"].get<std::string>().c_str(), cc["expected_verdicts"].get<int>(), cc["draws"].get<int>(),
                  cc["detectable"].get<int>(), cc["wrong_name"].get<int>(), v.c_str());
    s += b;
  }
  for (const auto& k : rep.value("controls_skipped", json::array()))
    s += "control skipped: " + k.get<std::string>() + "\n";
  std::snprintf(b, sizeof b, "runs: %lld made, %lld from the cache; %.1f s solver time, %.1f s wall\n",
                rep["runs"]["made"].get<long long>(), rep["runs"]["cached"].get<long long>(),
                rep["runs"]["solver_wall_s"].get<double>(), rep["wall_s"].get<double>());
  s += b;
  return s;
}

}  // namespace weft::gap
