// The energy check's warning and growth criteria on whole runs (time/energy_check.h), and their
// limits from the deck (*WEFT_ENERGY_CHECK, io/keywords_energy_check.h) and RunOptions (weft
// run's command line). The case is the cut-down eroding perforation (eroding_plate.h): in its
// 120 cycles the eroding contact books -0.86 J of sliding energy, about 3 % of the run's energy
// made from nothing, which the stop limit (10 %) never saw. It must warn, in the result and
// once on stderr, and go on; a restart continues the check.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "deck_builder.h"
#include "eroding_plate.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "time/run_state.h"

using namespace weft;

namespace {

Model deck(const std::string& extra, int endcyc = 120) {
  return read_deck_text(weft::testing::eroding_plate(endcyc, 0.0, extra), "warn.k", *weft::testing::plugins());
}

std::string read_error(const std::string& extra) {
  try {
    deck(extra);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read)";
}

RunResult run(const Model& m, RunOptions o = weft::testing::quiet_run()) {
  Solver s(m, weft::testing::plugins(), o);
  return s.run();
}

}  // namespace

TEST(EnergyWarning, the_deck_sets_the_limits_and_refuses_what_cannot_be) {
  EXPECT_FALSE(deck("").energy_check.given);
  const Model m = deck("*WEFT_ENERGY_CHECK\n0.2,0.02,0.005");
  ASSERT_TRUE(m.energy_check.given);
  EXPECT_EQ(m.energy_check.stop, 0.2);
  EXPECT_EQ(m.energy_check.warn, 0.02);
  EXPECT_EQ(m.energy_check.growth, 0.005);
  // Blank: the default; 0: off.
  const Model b = deck("*WEFT_ENERGY_CHECK\n,,0");
  EXPECT_EQ(b.energy_check.stop, 0.1);
  EXPECT_EQ(b.energy_check.warn, 0.01);
  EXPECT_EQ(b.energy_check.growth, 0.0);
  std::string e = read_error("*WEFT_ENERGY_CHECK\n-0.1");
  EXPECT_NE(e.find("warn.k:"), std::string::npos) << e;
  EXPECT_NE(e.find("*WEFT_ENERGY_CHECK"), std::string::npos) << e;
  EXPECT_NE(e.find("STOP = -0.1 must be >= 0"), std::string::npos) << e;
  e = read_error("*WEFT_ENERGY_CHECK\n0.05,0.08");
  EXPECT_NE(e.find("WARN = 0.08 is above STOP = 0.05"), std::string::npos) << e;
  e = read_error("*WEFT_ENERGY_CHECK\n0.1\n*WEFT_ENERGY_CHECK\n0.2");
  EXPECT_NE(e.find("a second *WEFT_ENERGY_CHECK"), std::string::npos) << e;
  e = read_error("*WEFT_ENERGY_CHECK\n0.1\n0.2");
  EXPECT_NE(e.find("one card expected (STOP WARN GROWTH)"), std::string::npos) << e;
}

// The eroding run makes about 3 % of its energy: warned by default, not stopped; silent with
// the deck's WARN at 5 %; warned again when the run's options set 1 % over the deck's 5 %;
// stopped by a deck STOP of 2 %.
TEST(EnergyWarning, three_percent_made_by_an_eroding_contact_warns_and_the_limits_apply) {
  const RunResult r = run(deck(""));
  ASSERT_EQ(r.status, RunResult::Status::completed) << r.message;
  std::printf("eroding plate, 120 cycles: energy error %+.4g (largest %.3g, lasting %.3g, growth over 10 outputs %.3g)\n",
              r.energy_error, r.energy_error_max, r.energy_error_lasting, r.energy_error_growth);
  EXPECT_GT(r.energy_error, 0.02) << "the premise: the case makes a few per cent";
  EXPECT_LT(r.energy_error, 0.1) << "the premise: the stop limit does not see it";
  ASSERT_TRUE(r.energy_warning);
  EXPECT_NE(r.energy_warning_text.find("beyond the warning limit 0.01 for 20 cycles"), std::string::npos)
      << r.energy_warning_text;
  EXPECT_NE(r.energy_warning_text.find("contact 3 (*CONTACT_ERODING_SURFACE_TO_SURFACE) made energy"),
            std::string::npos) << r.energy_warning_text;
  int in_warnings = 0;
  for (const auto& w : r.warnings) in_warnings += w == r.energy_warning_text;
  EXPECT_EQ(in_warnings, 1) << "said once, in the run's warnings";

  const Model quiet = deck("*WEFT_ENERGY_CHECK\n0.1,0.05");
  const RunResult q = run(quiet);
  ASSERT_EQ(q.status, RunResult::Status::completed) << q.message;
  EXPECT_FALSE(q.energy_warning) << q.energy_warning_text;
  EXPECT_EQ(q.energy_error, r.energy_error) << "the limits change nothing of the run";
  RunOptions o = weft::testing::quiet_run();
  o.energy_warning_limit = 0.01;
  EXPECT_TRUE(run(quiet, o).energy_warning) << "the run's options override the deck";

  const RunResult s = run(deck("*WEFT_ENERGY_CHECK\n0.02,0.01"));
  EXPECT_EQ(s.status, RunResult::Status::failed);
  EXPECT_NE(s.message.find("beyond the limit 0.02: the energy balance is lost"), std::string::npos) << s.message;
}

// A state taken after the warning carries it (format 7): the restarted run reports it as given
// before the restart and does not warn again; one taken before it warns at the same cycle as
// the uninterrupted run. The check's bytes at the end are the uninterrupted run's.
TEST(EnergyWarning, a_restart_continues_the_check) {
  const Model m = deck("", 160);
  std::vector<RunState> states;
  bool seen_warned = false;
  RunOptions o = weft::testing::quiet_run();
  o.on_cycle = [&](const Solver& s) {
    if (s.cycle() == 8) states.push_back(s.take_state());
    if (!seen_warned && s.cycle() % 5 == 0) {
      RunState st = s.take_state();
      if (st.energy_check.warned()) {
        seen_warned = true;
        states.push_back(std::move(st));
      }
    }
  };
  Solver whole(m, weft::testing::plugins(), o);
  const RunResult rw = whole.run();
  ASSERT_EQ(rw.status, RunResult::Status::completed) << rw.message;
  ASSERT_TRUE(rw.energy_warning);
  ASSERT_EQ(states.size(), 2u) << "no state after the warning: the run warned too late";
  const EnergyCheck end = whole.take_state().energy_check;
  std::printf("warned at cycle %lld (error %+.4g); states at cycles %lld and %lld\n",
              static_cast<long long>(end.warned_cycle()), end.warned_error(),
              static_cast<long long>(states[0].cycle), static_cast<long long>(states[1].cycle));
  ASSERT_FALSE(states[0].energy_check.warned());
  for (const RunState& st : states) {
    Solver again(m, weft::testing::plugins(), weft::testing::quiet_run());
    again.restore_state(st);
    const RunResult r = again.run();
    ASSERT_EQ(r.status, RunResult::Status::completed) << r.message;
    ASSERT_TRUE(r.energy_warning) << "restart at cycle " << st.cycle;
    const EnergyCheck c = again.take_state().energy_check;
    EXPECT_EQ(c.warned_cycle(), end.warned_cycle());
    EXPECT_EQ(std::memcmp(&c, &end, sizeof c), 0) << "restart at cycle " << st.cycle;
    if (st.energy_check.warned()) {
      EXPECT_EQ(r.energy_warning_text.rfind("before the restart: ", 0), 0u) << r.energy_warning_text;
      EXPECT_TRUE(r.warnings.empty() || r.warnings.back() != r.energy_warning_text) << "warned again";
    } else {
      EXPECT_EQ(r.energy_warning_text, rw.energy_warning_text);
    }
  }
  // The limits are the restarted run's: a state that had warned keeps its warning, but a run
  // restored with the warning off from a state before it says nothing.
  RunOptions off = weft::testing::quiet_run();
  off.energy_warning_limit = 0.0;
  Solver later(m, weft::testing::plugins(), off);
  later.restore_state(states[0]);
  EXPECT_FALSE(later.run().energy_warning);
}
