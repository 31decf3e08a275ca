// The energy check (time/energy_check.h) on synthetic energy histories with a known answer:
// energy made from nothing with zero initial energy, energy lost, a start-up transient, round-off
// at rest, and a conserved exchange between accounts; the warning limit, the growth criterion,
// and the check's state through the run state's bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "time/energy_check.h"
#include "time/run_state.h"
#include "time/solver.h"

namespace {

weft::Energies at(double kinetic, double internal, double initial = 0.0) {
  weft::Energies e;
  e.kinetic = kinetic;
  e.internal = internal;
  e.initial_total = initial;
  return e;
}

}  // namespace

// A body at rest (initial energy 0) that contact fills with internal and hourglass energy,
// booking the work as negative sliding energy: the total stays 0 and LS-DYNA's ratio would print
// 1.0, but the error is the energy made over the largest energy seen, i.e. 1.
TEST(EnergyCheck, energy_made_by_contact_from_rest_is_an_error_of_one) {
  weft::EnergyCheck check(1e-9, 0.1);
  weft::Energies e;
  for (int64_t cycle = 0; cycle <= 100; cycle += 10) {
    const double made = 1e3 * cycle;
    e = at(0.2 * made, 0.5 * made);
    e.hourglass = 0.3 * made;
    e.sliding = -made;
    check.observe(e, {0.0, -made}, cycle);
  }
  EXPECT_DOUBLE_EQ(e.total(), 0.0) << "the premise: the accounts add up to nothing";
  EXPECT_DOUBLE_EQ(e.ratio(), 1.0) << "the premise: the ratio sees nothing wrong";
  EXPECT_NEAR(check.error(), 1.0, 1e-12);
  EXPECT_TRUE(check.exceeded());
  EXPECT_EQ(check.worst_contact(), 1);
  EXPECT_NEAR(check.created(), 1e5, 1e-6);
}

// Energy lost without being booked (total falls below initial + external work): a negative
// error, stopped the same way.
TEST(EnergyCheck, energy_lost_is_a_negative_error_and_stops) {
  weft::EnergyCheck check(1e-9, 0.1);
  check.observe(at(100.0, 0.0, 100.0), {}, 0);
  for (int64_t cycle = 10; cycle <= 40; cycle += 10) check.observe(at(50.0, 20.0, 100.0), {}, cycle);
  EXPECT_NEAR(check.error(), -0.3, 1e-12);
  EXPECT_TRUE(check.exceeded());
  EXPECT_NEAR(check.max_abs_error(), 0.3, 1e-12);
}

// A model started from rest by a load shows an error of order one in its first cycle (half-step
// kinetic energy); it is gone a few cycles later and must not stop the run. The same error that
// stays for kPersistCycles does.
TEST(EnergyCheck, start_up_transient_does_not_stop_but_a_lasting_error_does) {
  weft::EnergyCheck check(1e-9, 0.1);
  weft::Energies e = at(0.5, 0.0);
  e.external_work = 1.0;
  check.observe(e, {}, 1);
  EXPECT_NEAR(check.error(), -0.5, 1e-12);
  EXPECT_FALSE(check.exceeded());
  e = at(6.0, 4.0);
  e.external_work = 10.0;
  check.observe(e, {}, 5);
  EXPECT_NEAR(check.error(), 0.0, 1e-12);
  EXPECT_FALSE(check.exceeded());
  EXPECT_NEAR(check.max_abs_error(), 0.5, 1e-12);

  weft::EnergyCheck lasting(1e-9, 0.1);
  for (int64_t cycle = 1; cycle < weft::EnergyCheck::kPersistCycles + 1; ++cycle) {
    lasting.observe(e = at(0.5, 0.0), {}, cycle);
    EXPECT_FALSE(lasting.exceeded()) << cycle;
  }
  lasting.observe(at(0.5, 0.0), {}, weft::EnergyCheck::kPersistCycles + 1);
  EXPECT_TRUE(lasting.exceeded());
}

// A body at rest whose energies are round-off: the model's floor is the scale, so the error is
// round-off too and nothing stops.
TEST(EnergyCheck, round_off_at_rest_is_measured_against_the_floor) {
  weft::EnergyCheck check(1e-3, 0.1);
  weft::Energies e = at(1e-20, 3e-20);
  e.sliding = -2e-20;
  for (int64_t cycle = 0; cycle < 200; cycle += 10) check.observe(e, {-2e-20}, cycle);
  EXPECT_LT(std::abs(check.error()), 1e-15);
  EXPECT_FALSE(check.exceeded());
  EXPECT_DOUBLE_EQ(check.scale(), 1e-3);
}

// Kinetic energy turned into internal, stored penalty and friction energy, exactly: no error.
// And a limit of 0 never stops, whatever the error.
TEST(EnergyCheck, conserved_exchange_is_no_error_and_limit_zero_never_stops) {
  weft::EnergyCheck check(1e-9, 0.1);
  for (int64_t cycle = 0; cycle <= 100; ++cycle) {
    const double f = cycle / 100.0;
    weft::Energies e = at(10.0 * (1 - f), 7.0 * f, 10.0);
    e.sliding = 2.0 * f;
    e.hourglass = 1.0 * f;
    check.observe(e, {2.0 * f}, cycle);
  }
  EXPECT_NEAR(check.error(), 0.0, 1e-14);
  EXPECT_FALSE(check.exceeded());
  weft::EnergyCheck off(1e-9, 0.0);
  for (int64_t cycle = 0; cycle <= 100; cycle += 10) off.observe(at(100.0, 0.0, 1.0), {}, cycle);
  EXPECT_NEAR(off.error(), 0.99, 1e-12);
  EXPECT_FALSE(off.exceeded());
}

// ---- warning and growth (EnergyLimits) ----------------------------------------------------

namespace {

// A moving body (initial kinetic energy 100) whose internal energy grows by `made_per_output`
// at each history output (every 10 cycles) with nothing booking it: energy made from nothing.
weft::Energies making(int output, double made_per_output) {
  weft::Energies e = at(100.0, made_per_output * output, 100.0);
  return e;
}

}  // namespace

// 3 % of the energy made slowly over 200 outputs: the stop limit (0.1) never sees it and the
// growth over 10 outputs (0.15 %) is below the growth limit, so the run goes on, but the
// warning limit (1 %) does: it warns once, at the first output past kPersistCycles above it.
TEST(EnergyCheck, three_percent_made_slowly_warns_and_does_not_stop) {
  weft::EnergyCheck check(1e-9, weft::EnergyLimits{});
  int64_t first_over = -1;
  for (int k = 0; k <= 200; ++k) {
    const int64_t cycle = 10 * k;
    const double err = check.observe(making(k, 3.0 / 200), {}, cycle);
    if (first_over < 0 && err > 0.01) first_over = cycle;
    EXPECT_FALSE(check.stop()) << "cycle " << cycle << " error " << err;
    if (check.warned()) {
      EXPECT_GE(check.warned_cycle() - first_over, weft::EnergyCheck::kPersistCycles);
    }
  }
  EXPECT_NEAR(check.error(), 3.0 / 103.0, 1e-12);
  ASSERT_TRUE(check.warned());
  EXPECT_EQ(check.warned_cycle(), first_over + weft::EnergyCheck::kPersistCycles);
  EXPECT_GT(check.warned_error(), 0.01);
  EXPECT_LT(check.growth_max(), 0.05);
  EXPECT_GT(check.growth_max(), 0.0) << "the error rose steadily: the window saw it";
  // With the warning off the same run says nothing.
  weft::EnergyCheck quiet(1e-9, weft::EnergyLimits{0.1, 0.0, 0.05});
  for (int k = 0; k <= 200; ++k) quiet.observe(making(k, 3.0 / 200), {}, 10 * k);
  EXPECT_FALSE(quiet.warned());
  EXPECT_FALSE(quiet.stop());
}

// 6 % made within 10 outputs (0.6 % each) and going on: the growth criterion (5 %) stops the
// run at about 6 %, before the stop limit of 10 % would.
TEST(EnergyCheck, energy_made_fast_and_steadily_stops_on_growth) {
  weft::EnergyCheck check(1e-9, weft::EnergyLimits{});
  int stopped_at = -1;
  for (int k = 0; k <= 100 && stopped_at < 0; ++k) {
    check.observe(making(k, 0.6), {}, 10 * k);
    if (check.stop()) stopped_at = k;
  }
  ASSERT_EQ(stopped_at, weft::EnergyCheck::kGrowthOutputs + 1)
      << "the first output with 10 rises behind it (the first rise is from output 1 to 2)";
  EXPECT_TRUE(check.growing());
  EXPECT_FALSE(check.exceeded());
  EXPECT_GT(check.error(), 0.05);
  EXPECT_LT(check.error(), 0.08);
  // A stop limit of 0: the check never stops the run, by growth neither.
  weft::EnergyCheck never(1e-9, weft::EnergyLimits{0.0, 0.01, 0.01});
  for (int k = 0; k <= 100; ++k) never.observe(making(k, 0.6), {}, 10 * k);
  EXPECT_FALSE(never.stop());
  EXPECT_TRUE(never.warned());
  // Growth off: only the stop limit, at 10 % for 20 cycles.
  weft::EnergyCheck no_growth(1e-9, weft::EnergyLimits{0.1, 0.01, 0.0});
  int k = 0;
  for (; k <= 100 && !no_growth.stop(); ++k) no_growth.observe(making(k, 0.6), {}, 10 * k);
  EXPECT_TRUE(no_growth.exceeded());
  EXPECT_GT(no_growth.error(), 0.1);
}

// A clean run: a start-up transient of order one at the first output (half-step kinetic
// energy), then round-off of 1e-5 either way. Neither warns nor stops; the largest error is
// the transient, the largest lasting one the round-off.
TEST(EnergyCheck, clean_run_with_a_transient_neither_warns_nor_stops) {
  weft::EnergyCheck check(1e-9, weft::EnergyLimits{});
  weft::Energies e = at(0.5, 0.0);
  e.external_work = 1.0;
  check.observe(e, {}, 1);
  for (int k = 1; k <= 300; ++k) {
    const double f = k / 300.0;
    const double noise = (k % 7 < 3 ? 1e-5 : -1e-5) * 10.0;
    e = at(10.0 * (1 - f) + noise, 10.0 * f);
    e.external_work = 10.0;
    check.observe(e, {}, 10 * k);
    EXPECT_FALSE(check.stop()) << k;
  }
  EXPECT_FALSE(check.warned());
  EXPECT_NEAR(check.max_abs_error(), 0.5, 1e-12);
  EXPECT_LT(check.lasting_max(), 2e-5);
  // An error of 5 % at one output only (a crush's first contact cycle): no warning either.
  weft::EnergyCheck spike(1e-9, weft::EnergyLimits{});
  for (int k = 0; k <= 50; ++k) spike.observe(at(100.0, k == 20 ? 5.0 : 0.0, 100.0), {}, 10 * k);
  EXPECT_FALSE(spike.warned());
  EXPECT_FALSE(spike.stop());
  EXPECT_NEAR(spike.max_abs_error(), 5.0 / 105.0, 1e-12);
}

// The check's state travels with the run state (format 7): a check restored from the bytes of
// a run state part-way continues exactly as the uninterrupted one (same warning cycle, same
// stop, same every field), and takes the limits of the run it is restored into.
TEST(EnergyCheck, a_restored_check_continues_as_the_uninterrupted_one) {
  auto run = [](weft::EnergyCheck& c, int from, int to) {
    for (int k = from; k < to && !c.stop(); ++k) c.observe(making(k, k < 40 ? 0.05 : 0.8), {}, 10 * k);
  };
  weft::EnergyCheck whole(1e-9, weft::EnergyLimits{});
  run(whole, 0, 200);
  ASSERT_TRUE(whole.warned());
  ASSERT_TRUE(whole.growing()) << "the test wants the growth window across the restart";
  for (int split : {25, 45, 47}) {
    weft::EnergyCheck first(1e-9, weft::EnergyLimits{});
    run(first, 0, split);
    weft::RunState s;
    s.energy_check = first;
    const weft::RunState back = weft::run_state_from_bytes(weft::run_state_bytes(s), "check.state");
    weft::EnergyCheck resumed = back.energy_check;
    run(resumed, split, 200);
    EXPECT_EQ(std::memcmp(&resumed, &whole, sizeof whole), 0) << "split at output " << split;
    EXPECT_EQ(resumed.warned_cycle(), whole.warned_cycle());
    EXPECT_EQ(resumed.error(), whole.error());
    // A check restored fresh (what a format-6 state had: no window, no warning) goes elsewhere.
    weft::EnergyCheck fresh(1e-9, weft::EnergyLimits{});
    run(fresh, split, 200);
    EXPECT_NE(std::memcmp(&fresh, &whole, sizeof whole), 0) << split;
  }
  weft::EnergyCheck limits = whole;
  limits.set_limits({0.2, 0.05, 0.0});
  EXPECT_EQ(limits.limit(), 0.2);
  EXPECT_EQ(limits.warn_limit(), 0.05);
  EXPECT_EQ(limits.growth_limit(), 0.0);
  EXPECT_EQ(limits.warned_cycle(), whole.warned_cycle()) << "a warning given stays given";
}

// A run with the stop off (limit 0: the weaver's runs) saved and restarted with a limit: the
// restarted check must judge against the new limit from its own outputs on, not carry a stretch
// "above 0" that began at the saved run's first output (which stopped a restarted weave at once).
TEST(EnergyCheck, restart_with_a_limit_after_a_run_without_one_does_not_stop_at_once) {
  weft::EnergyCheck off(1e-9, 0.0);
  for (int64_t cycle = 0; cycle <= 100; cycle += 10) off.observe(at(100.0, 1e-3, 100.0), {}, cycle);
  EXPECT_FALSE(off.exceeded());
  weft::EnergyCheck restarted = off;  // the run state's bytes
  restarted.set_limits(weft::EnergyLimits{0.1, 0.01, 0.05});
  restarted.observe(at(100.0, 1e-3, 100.0), {}, 110);
  EXPECT_FALSE(restarted.stop()) << "error 1e-5 against a stop limit of 0.1";
  // ...while a lasting error above the new limit still stops it.
  for (int64_t cycle = 120; cycle <= 160; cycle += 10) restarted.observe(at(100.0, 30.0, 100.0), {}, cycle);
  EXPECT_TRUE(restarted.exceeded());
}
