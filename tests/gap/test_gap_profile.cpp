// The attributed effect's interval is a profile-likelihood interval (diagnose.cpp, issue 12), on
// the analytic stand-in (examples/gap_analytic) set up like the coarse Taylor self-test: rate
// hardening with SRP 5 and the SRC prior 1e3-1e9 1/s, four calibration shots at 89-250 m/s
// (final length at each, foot and profile at the two fastest), 1 % / 3 % noise. On that speed
// series alone SRC trades against SIGY: the Cowper-Symonds factor (rate / SRC)^(1/5) changes by
// 2.8^(1/5) = 1.23 over the series, so a re-tuned SIGY absorbs most of it. A rate series in the
// calibration split separates the two: the same four shots on a bar scaled by 1/10 (L0, D0 / 10)
// see ten times the strain rate at the same L_f / L0 of a rate-independent bar, so whatever
// changes with the size is rate hardening, not static strength. There the interval must be narrower than
// the prior and still hold the truth; on the speed series alone it must hold the truth too
// (wide is honest, a narrow wrong interval is not).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "campaign.h"
#include "diagnose.h"
#include "model.h"
#include "synthetic.h"

using namespace weft::gap;

namespace {

constexpr double kL0 = 23.47e-3, kD0 = 7.62e-3;
// The miniature bar of the rate series: 1/10 (L0 2.3 mm, D0 0.76 mm), ten times the strain rate.
// Why not 1/2: the lever is the rate ratio to the power 1/SRP = 1/5, so halving the bar moves the
// rate term by 2^0.2 = 1.15 and the interval stays wider than half the prior in about half the
// draws (widths 0.28-0.70 on the seeds below), where 10^0.2 = 1.58 separates it in every draw.
constexpr double kSmall = 0.1;

// The stand-in with the Taylor self-test's cases and rate-hardening prior; small_bar adds the
// same calibration shots on a bar scaled by kSmall (the rate series).
Campaign taylor_like(bool small_bar) {
  Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
  for (auto& e : c.effects)
    if (e.name == "rate_hardening") {
      e.params.front() = {"SRC", 1e3, 1e9, 1e6, true};
      e.set["SRP"] = 5;
    }
  c.cases.clear();
  auto add = [&](const std::string& n, double v, Split s, double scale) {
    Case k;
    k.name = n;
    k.series = scale == 1 ? "full-size" : "miniature";
    k.split = s;
    k.parameters = {{"V0", v}, {"L0", kL0 * scale}, {"D0", kD0 * scale}};
    k.regime = {{"velocity", v}, {"size", scale}};
    c.cases.push_back(k);
  };
  add("s089", 89, Split::calibration, 1);
  add("s123", 123, Split::heldout, 1);
  add("s153", 153, Split::calibration, 1);
  add("s183", 183, Split::heldout, 1);
  add("s204", 204, Split::heldout, 1);
  add("s210", 210, Split::calibration, 1);
  add("s250", 250, Split::calibration, 1);
  if (small_bar)
    for (double v : {89.0, 153.0, 210.0, 250.0})
      add("m" + std::to_string(static_cast<int>(v)), v, Split::calibration, kSmall);
  return c;
}

// Measurements from the stand-in with `truth` set (on the finer "mesh", as the self-test makes
// them), noise at 1 % on lengths and 3 % on diameters; foot and profile only where the Taylor
// data have them (the two fastest calibration shots of each bar).
void synthesize(Campaign& c, std::map<std::string, double> truth, unsigned seed) {
  synth::Synthetic how{.with_base_params = true, .mesh = 0.5};
  how.rel = [](const Case& k, size_t, const std::string& n) {
    const bool length = n == "final_length";
    const bool profile = k.parameters.at("V0") >= 210 && k.split == Split::calibration;
    return length ? 0.01 : profile ? 0.03 : 0.0;
  };
  synth::synthesize(c, truth, seed, how);
}

struct Interval {
  bool attributed = false;
  double lo = 0, hi = 0, width = 1;
  std::string method, verdict;
};

Interval src_interval(bool small_bar, double src, unsigned seed) {
  Campaign c = taylor_like(small_bar);
  synthesize(c, {{"SIGY", 3e8}, {"SRC", src}, {"SRP", 5}}, seed);
  AnalyticTaylor m(c);
  const DiagnosisResult r = diagnose(c, m);
  Interval out;
  out.verdict = r.verdict.kind;
  if (!r.report.contains("attribution")) return out;
  for (const auto& a : r.report["attribution"])
    if (a["effect"] == "rate_hardening") {
      const auto& p = a["parameters"]["SRC"];
      out.attributed = true;
      out.lo = p["interval95"].front().get<double>();
      out.hi = p["interval95"].back().get<double>();
      out.method = p["interval_method"].get<std::string>();
      out.width = std::log(out.hi / out.lo) / std::log(1e9 / 1e3);
    }
  return out;
}

}  // namespace

TEST(GapProfile, RateSeriesNarrowsTheRateHardeningIntervalAndKeepsTheTruth) {
  int narrow_series = 0, narrow_speeds = 0, n = 0;
  for (double src : {5e3, 3e4}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      const Interval a = src_interval(false, src, seed), b = src_interval(true, src, seed);
      std::cout << "  SRC " << src << " seed " << seed << ": speeds only [" << a.lo << ", " << a.hi << "] width "
                << a.width << " (" << a.verdict << "); with the 1/10 bar [" << b.lo << ", " << b.hi
                << "] width " << b.width << " (" << b.verdict << ")\n";
      ASSERT_TRUE(b.attributed) << "seed " << seed;
      EXPECT_EQ(b.method, "profile");
      // the truth inside, with and without the rate series
      EXPECT_LE(b.lo, src) << "seed " << seed;
      EXPECT_GE(b.hi, src) << "seed " << seed;
      if (a.attributed) {
        EXPECT_LE(a.lo, src) << "speeds only, seed " << seed;
        EXPECT_GE(a.hi, src) << "speeds only, seed " << seed;
        narrow_speeds += a.width < 0.5;
      }
      // narrower than the prior where the series separates the effect
      EXPECT_LT(b.width, 0.5) << "seed " << seed;
      narrow_series += b.width < 0.5;
      ++n;
    }
  }
  std::cout << "  narrower than half the prior: speeds only " << narrow_speeds << " / " << n
            << ", with the rate series " << narrow_series << " / " << n << "\n";
}

// The profile's points are reported, its minimum is the fit's, and an interval reaching a prior
// end says so (the strength scale on the same data: a re-tuning of SIGY, flat over its prior).
TEST(GapProfile, ProfilePointsAndOpenEnds) {
  Campaign c = taylor_like(true);
  synthesize(c, {{"SIGY", 3e8}, {"SRC", 3e4}, {"SRP", 5}}, 7);
  AnalyticTaylor m(c);
  const DiagnosisResult r = diagnose(c, m);
  bool seen = false;
  for (const auto& a : r.report["attribution"]) {
    if (a["effect"] != "rate_hardening") continue;
    seen = true;
    const auto& pr = a["parameters"]["SRC"]["profile"];
    ASSERT_TRUE(pr.contains("points"));
    // 9 nodes (k / 8), the fit, and one more point at each closed edge
    EXPECT_GE(pr["points"].size(), 10u);
    EXPECT_LE(pr["points"].size(), 12u);
    double dmin = 1e300;
    for (const auto& p : pr["points"]) dmin = std::min(dmin, p["delta_chi2"].get<double>());
    EXPECT_EQ(dmin, 0.0);
    EXPECT_NEAR(pr["threshold"].get<double>(), 3.841, 1e-3);
    // the fit itself is inside its interval; the weakest rate hardening (SRC 1e9) is ruled
    // out, so the high end is closed, and an open end is one that reaches the prior's
    const double v = a["parameters"]["SRC"]["value"].get<double>();
    EXPECT_LE(pr["interval95"].front().get<double>(), v);
    EXPECT_GE(pr["interval95"].back().get<double>(), v);
    EXPECT_EQ(pr["open_low"].get<bool>(), pr["interval95"].front().get<double>() <= 1e3 * (1 + 1e-9));
    EXPECT_FALSE(pr["open_high"].get<bool>());
    // the baseline is re-tuned along the profile: SIGY falls as SRC falls (more rate strength)
    const auto& pts = pr["points"];
    EXPECT_LT(pts.front()["baseline"]["SIGY"].get<double>(), pts.back()["baseline"]["SIGY"].get<double>());
  }
  EXPECT_TRUE(seen);
}
