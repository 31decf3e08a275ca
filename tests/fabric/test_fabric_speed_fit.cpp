// The fitted speed estimators beside the study's successive difference (db/fabric/waves.h
// SpeedFit): hand-made arrival profiles with a known speed, a known arrival noise and stations
// out of line with their neighbours (as the 60 x 60 reference's, examples/woven_layer/README.md),
// and a CWPE with a known answer under the Theil-Sen estimator.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>

#include "waves.h"

namespace wf = weft::fabric;

namespace {

// Stations every 1 mm from 1 to 25 mm.
std::vector<double> stations() {
  std::vector<double> s;
  for (int k = 1; k <= 25; ++k) s.push_back(k * 1e-3);
  return s;
}

// Arrival noise: a deterministic jitter of 0, +-2, +-4 ns at every station, plus the given
// stations shifted by a lot (late > 0, early < 0).
std::vector<double> arrivals(const std::vector<double>& s, const std::function<double(double)>& exact,
                             const std::map<size_t, double>& shifted) {
  std::vector<double> t;
  for (size_t k = 0; k < s.size(); ++k) {
    double tk = exact(s[k]) + 4e-9 * (static_cast<double>((k * 7) % 5) - 2.0) / 2.0;
    if (auto it = shifted.find(k); it != shifted.end()) tk += it->second;
    t.push_back(tk);
  }
  return t;
}

wf::SpeedOptions fit(wf::SpeedFit f, int w = 2) { return {f, w}; }

double max_rel_error(const wf::SpeedProfile& p, const std::function<double(double)>& truth,
                     const std::function<bool(double)>& where = [](double) { return true; }) {
  double e = 0.0;
  for (size_t k = 0; k < p.s.size(); ++k)
    if (where(p.s[k])) e = std::max(e, std::fabs(p.v[k] / truth(p.s[k]) - 1.0));
  return e;
}

}  // namespace

// 5000 m/s with +-4 ns of jitter, two stations 0.4 us late and one 0.15 us early. Theil-Sen over
// 5 stations: within 3 % at every station (the jitter alone moves a 3-station end window's
// slope by up to 2 %); the successive difference is off by more than 50 % next to the shifted
// stations, and so is the least-squares slope, which the shifted stations pull.
TEST(SpeedFit, theil_sen_recovers_a_constant_speed_through_arrival_noise) {
  const auto s = stations();
  const auto exact = [](double x) { return x / 5000.0; };
  const auto truth = [](double) { return 5000.0; };
  const auto t = arrivals(s, exact, {{4, 0.4e-6}, {14, 0.4e-6}, {19, -0.15e-6}});
  const wf::SpeedProfile ts = wf::speed_from_arrivals({}, s, t, fit(wf::SpeedFit::theil_sen));
  ASSERT_EQ(ts.s.size(), s.size());  // every station has a speed
  EXPECT_LT(max_rel_error(ts, truth), 0.03);
  const wf::SpeedProfile sd = wf::speed_from_arrivals({}, s, t, fit(wf::SpeedFit::successive));
  EXPECT_GT(max_rel_error(sd, truth), 0.5);
  const wf::SpeedProfile ls = wf::speed_from_arrivals({}, s, t, fit(wf::SpeedFit::least_squares));
  EXPECT_GT(max_rel_error(ls, truth), 0.5);
  // Jitter only: the least-squares slope recovers it too.
  const auto tj = arrivals(s, exact, {});
  EXPECT_LT(max_rel_error(wf::speed_from_arrivals({}, s, tj, fit(wf::SpeedFit::least_squares)), truth), 0.03);
}

// 6000 m/s to a kink at 12 mm, 2500 m/s beyond, the same jitter, a station 0.4 us late and one
// 0.3 us early. Theil-Sen: within 3 % of the local speed at every station 3 mm or more from the
// kink (a window of 5 reaches 2 mm either side), and the profile drops through the mean of the
// two speeds between 11 and 13 mm. The successive difference misses by more than 50 %.
TEST(SpeedFit, theil_sen_recovers_two_speeds_and_places_the_kink) {
  const auto s = stations();
  const double kink = 12e-3;
  const auto exact = [&](double x) { return x <= kink ? x / 6000.0 : kink / 6000.0 + (x - kink) / 2500.0; };
  const auto truth = [&](double x) { return x <= kink ? 6000.0 : 2500.0; };
  const auto away = [&](double x) { return std::fabs(x - kink) >= 3e-3 - 1e-9; };
  const auto t = arrivals(s, exact, {{4, 0.4e-6}, {19, -0.3e-6}});
  const wf::SpeedProfile ts = wf::speed_from_arrivals({}, s, t, fit(wf::SpeedFit::theil_sen));
  ASSERT_EQ(ts.s.size(), s.size());
  EXPECT_LT(max_rel_error(ts, truth, away), 0.03);
  double cross = NAN;
  for (size_t k = 1; k < ts.s.size(); ++k)
    if (ts.v[k - 1] > 4250.0 && ts.v[k] <= 4250.0) {
      cross = ts.s[k];
      break;
    }
  EXPECT_GE(cross, 11e-3 - 1e-9);
  EXPECT_LE(cross, 13e-3 + 1e-9);
  const wf::SpeedProfile sd = wf::speed_from_arrivals({}, s, t, fit(wf::SpeedFit::successive));
  EXPECT_GT(max_rel_error(sd, truth, away), 0.5);
}

// Model 5000 m/s, reference 4000 m/s, each with one station far out of line (no jitter). Theil-
// Sen over 5 stations: 6 of the 10 pairwise slopes of a window with one such station are exact,
// so its median is, and the speeds are 5000 and 4000 everywhere: CWPE = 1000 / 5000 = 0.2. The
// successive difference gives another answer (the shifted stations' spikes).
TEST(SpeedFit, cwpe_of_two_constant_speeds_through_shifted_stations) {
  const auto s = stations();
  std::vector<double> tm, tr;
  for (double x : s) tm.push_back(x / 5000.0), tr.push_back(x / 4000.0);
  tm[6] += 0.3e-6;
  tr[11] += 0.5e-6;
  tr[20] -= 0.2e-6;
  const auto ts = fit(wf::SpeedFit::theil_sen);
  const wf::SpeedProfile pm = wf::speed_from_arrivals({}, s, tm, ts), pr = wf::speed_from_arrivals({}, s, tr, ts);
  for (double v : pm.v) EXPECT_NEAR(v, 5000.0, 1e-6);
  for (double v : pr.v) EXPECT_NEAR(v, 4000.0, 1e-6);
  EXPECT_NEAR(wf::cwpe(pm, pr), 0.2, 1e-12);
  const auto sd = fit(wf::SpeedFit::successive);
  const double c_sd = wf::cwpe(wf::speed_from_arrivals({}, s, tm, sd), wf::speed_from_arrivals({}, s, tr, sd));
  EXPECT_GT(std::fabs(c_sd - 0.2), 0.1) << c_sd;
}

// The successive estimator of speed_from_arrivals is the study's: segment speeds averaged at a
// station, a segment whose times do not increase left out; a station with none dropped.
TEST(SpeedFit, successive_is_the_studys_average_of_the_two_segments) {
  const std::vector<double> s{1e-3, 2e-3, 3e-3, 4e-3}, t{1e-6, 2e-6, 1.5e-6, 2.5e-6};
  const wf::SpeedProfile p = wf::speed_from_arrivals({7, 8, 9, 10}, s, t, fit(wf::SpeedFit::successive));
  ASSERT_EQ(p.v.size(), 4u);
  EXPECT_NEAR(p.v[0], 1000.0, 1e-9);
  EXPECT_NEAR(p.v[1], 1000.0, 1e-9);  // (1000 + no speed) / 1
  EXPECT_NEAR(p.v[2], 1000.0, 1e-9);  // (no speed + 1000) / 1
  EXPECT_EQ(p.ids[3], 10);
  // Arrival going back everywhere: no window has a slope > 0, an error rather than an empty profile.
  EXPECT_THROW(wf::speed_from_arrivals({}, {1e-3, 2e-3, 3e-3}, {3e-6, 2e-6, 1e-6}, fit(wf::SpeedFit::theil_sen)),
               wf::WaveError);
  EXPECT_THROW(wf::speed_from_arrivals({}, s, t, fit(wf::SpeedFit::theil_sen, 0)), wf::WaveError);
  EXPECT_THROW(wf::parse_speed_fit("median"), wf::WaveError);
  EXPECT_EQ(wf::parse_speed_fit("theil-sen"), wf::SpeedFit::theil_sen);
  EXPECT_STREQ(wf::to_string(wf::parse_speed_fit("least-squares")), "least-squares");
}
