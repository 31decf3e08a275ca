// Restart of an eroding solid contact after erosion (time/run_state.h, penalty_surface's
// history): a cube perforating a plate whose elements erode (MAT_003 FS), the run state taken
// at cycles after the first erosion, through a file and in memory, restored into a fresh
// solver and run on: positions, velocities, energies and the contact's sliding energy are
// bitwise the uninterrupted run's. Before format 7 the restored contact was bound to the deck's
// surfaces (no element eroded) and re-bound on the first cycle: every node was marked as
// re-bound and lost its segment, so the continued run went elsewhere (or, where erosion had
// exposed nodes the deck's surface lacks, the state was refused: "a contact node this
// interface does not" have).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "deck_builder.h"
#include "eroding_plate.h"
#include "io/keyword_reader.h"
#include "time/run_state.h"

using namespace weft;
using weft::testing::DeckBuilder;

namespace {

int dead(const RunState& s) {
  int n = 0;
  for (const auto& g : s.groups)
    for (uint8_t a : g.alive) n += a == 0;
  return n;
}

void expect_same(const Solver& a, const Solver& whole, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(a.cycle(), whole.cycle()) << what;
  EXPECT_EQ(a.x(), whole.x()) << what;
  EXPECT_EQ(a.v(), whole.v()) << what;
  EXPECT_EQ(a.energies().sliding, whole.energies().sliding) << what;
  EXPECT_EQ(a.energies().internal, whole.energies().internal) << what;
  EXPECT_EQ(a.energies().kinetic, whole.energies().kinetic) << what;
  EXPECT_EQ(a.energies().eroded_internal, whole.energies().eroded_internal) << what;
  // The energy check went on as in the uninterrupted run (format 7: warning, growth window).
  const EnergyCheck ca = a.take_state().energy_check, cw = whole.take_state().energy_check;
  EXPECT_EQ(std::memcmp(&ca, &cw, sizeof ca), 0) << what;
}

void restart_after_erosion_is_bitwise(double dtmin, const std::string& name) {
  const int endcyc = 120;
  const Model m = read_deck_text(weft::testing::eroding_plate(endcyc, dtmin), name + ".k", *weft::testing::plugins());
  // The uninterrupted run, and states at cycles after erosion has begun (each a cycle boundary
  // of the on_cycle hook).
  std::vector<RunState> states;
  int first_erosion = -1, pending_cycles = 0;
  RunOptions o = weft::testing::quiet_run();
  o.on_cycle = [&](const Solver& s) {
    RunState st = s.take_state();
    if (dead(st) == 0) return;
    const int c = static_cast<int>(s.cycle());
    if (first_erosion < 0) first_erosion = c;
    // A state between an erosion and the surface rebuild it calls for: the first two.
    const bool pending = !st.surface_pending.empty();
    pending_cycles += pending ? 1 : 0;
    if (c == first_erosion || c == first_erosion + 1 || c == first_erosion + 7 ||
        c == first_erosion + 20 || (pending && pending_cycles <= 2))
      states.push_back(std::move(st));
  };
  Solver whole(m, weft::testing::plugins(), o);
  const RunResult rw = whole.run();
  ASSERT_EQ(rw.status, RunResult::Status::completed) << rw.message;
  ASSERT_GE(first_erosion, 0) << "no element eroded: the test would not see an eroded surface";
  ASSERT_LT(first_erosion + 20, endcyc);
  ASSERT_GE(states.size(), 4u);
  if (dtmin > 0.0) {
    EXPECT_GT(pending_cycles, 0) << "no state between a step erosion and its rebuild";
  } else {
    EXPECT_EQ(pending_cycles, 0) << "material failure erodes before the contact of its cycle";
  }
  const RunState end = whole.take_state();
  std::printf("%s: first erosion at cycle %d, %d elements eroded at cycle %d, %d states with a rebuild "
              "pending, sliding energy %.6g\n",
              name.c_str(), first_erosion, dead(end), endcyc, pending_cycles, whole.energies().sliding);
  EXPECT_GT(dead(end), dead(states.front())) << "erosion goes on after the restarts";
  for (const RunState& st : states) {
    char what[160];
    std::snprintf(what, sizeof what, "%s: restarted at cycle %lld (%d eroded)", name.c_str(),
                  static_cast<long long>(st.cycle), dead(st));
    ASSERT_TRUE(st.resumable) << st.not_resumable;
    Solver again(m, weft::testing::plugins(), weft::testing::quiet_run());
    again.restore_state(st);
    const RunResult r = again.run();
    ASSERT_EQ(r.status, RunResult::Status::completed) << what << ": " << r.message;
    expect_same(again, whole, what);
  }
  // Through a file (the bytes of format 7), from the state after the first erosion.
  const std::string dir = std::string(WEFT_BINARY_DIR) + "/tests";
  std::filesystem::create_directories(dir);
  std::string file = dir;
  file += "/run_state_eroding_";
  file += name;
  file += ".state";
  write_run_state(states[1], file);
  Solver from_file(m, weft::testing::plugins(), weft::testing::quiet_run());
  from_file.restore_state(read_run_state(file));
  ASSERT_EQ(from_file.run().status, RunResult::Status::completed);
  expect_same(from_file, whole, "through the file " + file);
  std::filesystem::remove(file);
}

}  // namespace

// Erosion by material failure (MAT_003 FS): the contact surfaces are rebuilt in the cycle of
// the erosion, before the contact acts.
TEST(RunState, restart_of_an_eroding_contact_after_erosion_is_bitwise_the_uninterrupted_run) {
  restart_after_erosion_is_bitwise(0.0, "eroding_fs");
}

// 0.7: the first step erosion at cycle 4, four cycle boundaries with a rebuild pending (0.85
// stops the run: the step collapses).
constexpr double kDtmin = 0.7;
// With *CONTROL_TIMESTEP ERODE = 1 and DTMIN (*CONTROL_TERMINATION) an element whose step falls
// below DTMIN x the first step erodes in the step selection, after the contact of its cycle: the
// surfaces are rebuilt one cycle later (the lag written in run_state.h). A state taken between
// the erosion and the rebuild must rebuild the surfaces the uninterrupted run had bound.
TEST(RunState, restart_between_a_step_erosion_and_its_surface_rebuild_is_bitwise) {
  restart_after_erosion_is_bitwise(kDtmin, "eroding_dtmin");
}
