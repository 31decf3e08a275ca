// The run state of a model with nodal rotational dofs (format 5): a bending plate (shell_bt,
// ELFORM 2, NIP 3, plastic) restarted mid-run continues bitwise as the uninterrupted run; the
// angular velocities and the mass-scaled rotary inertia travel with the state (the test sees a
// restart without them go elsewhere); states of another format are refused saying older or
// newer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "deck_builder.h"
#include "io/keyword_reader.h"
#include "time/run_state.h"

using namespace weft;
using weft::testing::DeckBuilder;

namespace {

constexpr int kNx = 10, kNy = 8;

// A steel plate 0.1 x 0.08 m, 2 mm, clamped (all six dofs) along x = 0 and simply supported
// (z held, rotations free) along y = 0, thrown at 40 m/s in z: it bends about both axes and
// twists, and the root yields (MAT_003, 250 MPa). DT2MS < 0 below every element's step adds
// mass and rotary inertia at cycle 0, so the state must carry the scaled inertia too.
std::string plate_deck(int endcyc) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.line("*CONTROL_TERMINATION").fmt("1.0,%d", endcyc);
  d.line("*CONTROL_TIMESTEP").line("0.0,0.9,0,0.0,-2.0e-6");
  d.line("*PART").line("plate").line("1,1,1");
  d.line("*SECTION_SHELL").line("1,2,0.8333333,3").line("2.0e-3,2.0e-3,2.0e-3,2.0e-3");
  d.line("*MAT_PLASTIC_KINEMATIC").line("1,7850.0,2.0e11,0.3,2.5e8,1.0e9,0.0").line("0,0,0,0");
  d.shell_grid(kNx, kNy, 0.1, 0.08, 1);
  d.node_set(1, DeckBuilder::grid_column(kNx, kNy, 0));
  d.line("*BOUNDARY_SPC_SET").line("1,0,1,1,1,1,1,1");
  std::vector<int> edge;
  for (int i = 1; i <= kNx; ++i) edge.push_back(1 + i);  // y = 0, x > 0
  d.node_set(2, edge);
  d.line("*BOUNDARY_SPC_SET").line("2,0,0,0,1,0,0,0");
  d.line("*INITIAL_VELOCITY").line("0").line("0.0,0.0,40.0");
  d.line("*END");
  return d.text();
}

Model model_of(const std::string& text) { return read_deck_text(text, "plate_restart.k", *weft::testing::plugins()); }

void expect_same_run(const Solver& a, const Solver& b) {
  ASSERT_EQ(a.cycle(), b.cycle());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.x(), b.x());  // bitwise
  EXPECT_EQ(a.v(), b.v());
  const RunState sa = a.take_state(), sb = b.take_state();
  EXPECT_EQ(sa.w, sb.w);
  EXPECT_EQ(sa.rot_inertia, sb.rot_inertia);
  ASSERT_EQ(sa.groups.size(), sb.groups.size());
  for (size_t g = 0; g < sa.groups.size(); ++g) {
    EXPECT_EQ(sa.groups[g].stress, sb.groups[g].stress);
    EXPECT_EQ(sa.groups[g].material_state, sb.groups[g].material_state);
    EXPECT_EQ(sa.groups[g].element_state, sb.groups[g].element_state);
    EXPECT_EQ(sa.groups[g].internal_energy, sb.groups[g].internal_energy);
  }
  const Energies ea = a.energies(), eb = b.energies();
  EXPECT_EQ(ea.kinetic, eb.kinetic);
  EXPECT_EQ(ea.internal, eb.internal);
  EXPECT_EQ(ea.hourglass, eb.hourglass);
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

}  // namespace

TEST(RunState, restart_of_a_bending_plate_is_bitwise_the_uninterrupted_run) {
  const Model m = model_of(plate_deck(300));
  Solver whole(m, weft::testing::plugins(), weft::testing::quiet_run());
  const RunResult rw = whole.run();
  ASSERT_EQ(rw.status, RunResult::Status::completed) << rw.message;
  // The case exercises what the state must carry: rotations, scaled rotary inertia, plasticity.
  const RunState end = whole.take_state();
  ASSERT_EQ(end.w.size(), 3 * end.node_ids.size());
  ASSERT_EQ(end.rot_inertia.size(), end.node_ids.size());
  EXPECT_GT(whole.added_mass(), 0.0) << "no mass scaling: the rotary inertia would be the setup's";
  double eps_max = 0.0;
  for (double e : end.groups.at(0).eps_p) eps_max = std::max(eps_max, e);
  EXPECT_GT(eps_max, 1e-3) << "no plastic flow";
  std::printf("plate: %lld cycles, max |omega| %.4g rad/s, max eps_p %.4g, added mass %.4g kg\n",
              static_cast<long long>(rw.cycles), max_abs(end.w), eps_max, whole.added_mass());

  // 1. Stopped (the state of an ended run), through a file, restored into a fresh solver.
  const std::string dir = std::string(WEFT_BINARY_DIR) + "/tests";
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/run_state_plate.state";
  RunState stopped;
  {
    RunOptions o = weft::testing::quiet_run();
    o.stop_when = [](const Solver& s) { return s.cycle() >= 131; };
    Solver first(m, weft::testing::plugins(), o);
    ASSERT_EQ(first.run().status, RunResult::Status::completed);
    stopped = first.take_state();
    ASSERT_TRUE(stopped.resumable) << stopped.not_resumable;
    EXPECT_GT(max_abs(stopped.w), 1.0) << "the plate does not rotate at the restart";
    write_run_state(stopped, file);
  }
  {
    Solver second(m, weft::testing::plugins(), weft::testing::quiet_run());
    second.restore_state(read_run_state(file));
    ASSERT_EQ(second.run().status, RunResult::Status::completed);
    expect_same_run(whole, second);
  }
  // 2. Taken at a cycle boundary.
  RunState mid;
  {
    RunOptions o = weft::testing::quiet_run();
    o.on_cycle = [&](const Solver& s) {
      if (s.cycle() == 200) mid = s.take_state();
    };
    Solver first(m, weft::testing::plugins(), o);
    ASSERT_EQ(first.run().status, RunResult::Status::completed);
  }
  ASSERT_EQ(mid.cycle, 200);
  {
    Solver third(m, weft::testing::plugins(), weft::testing::quiet_run());
    third.restore_state(mid);
    ASSERT_EQ(third.run().status, RunResult::Status::completed);
    expect_same_run(whole, third);
  }
  // 3. What the comparison would see of a state without them: the angular velocities zeroed,
  // or the rotary inertia without its mass scaling, each leads elsewhere.
  {
    RunState no_w = stopped;
    std::fill(no_w.w.begin(), no_w.w.end(), 0.0);
    Solver s(m, weft::testing::plugins(), weft::testing::quiet_run());
    s.restore_state(no_w);
    ASSERT_EQ(s.run().status, RunResult::Status::completed);
    EXPECT_NE(s.x(), whole.x()) << "the run does not depend on the angular velocities";
  }
  {
    RunState unscaled = stopped;
    Solver fresh(m, weft::testing::plugins(), weft::testing::quiet_run());
    unscaled.rot_inertia = fresh.take_state().rot_inertia;  // setup's, before the scaling
    EXPECT_NE(unscaled.rot_inertia, stopped.rot_inertia);
    fresh.restore_state(unscaled);
    ASSERT_EQ(fresh.run().status, RunResult::Status::completed);
    EXPECT_NE(fresh.x(), whole.x()) << "the run does not depend on the scaled rotary inertia";
  }
}

TEST(RunState, a_state_without_the_rotational_dofs_of_this_run_is_refused) {
  const Model m = model_of(plate_deck(20));
  RunOptions o = weft::testing::quiet_run();
  Solver first(m, weft::testing::plugins(), o);
  ASSERT_EQ(first.run().status, RunResult::Status::completed);
  RunState st = first.take_state();
  st.w.clear();
  st.rot_inertia.clear();
  Solver s(m, weft::testing::plugins(), weft::testing::quiet_run());
  try {
    s.restore_state(st);
    ADD_FAILURE() << "a state without rotations was restored into a bending-shell run";
  } catch (const RunStateError& e) {
    EXPECT_NE(std::string(e.what()).find("this run has nodal rotational dofs (bending shells); the state has none"),
              std::string::npos)
        << e.what();
  }
}

// The format is the first field after the magic and the byte-order mark; a state of format 6
// (before the energy check's warning and growth state) or of a later weft is refused by read_run_state, not read field by field.
TEST(RunState, a_state_of_another_format_is_refused_as_older_or_newer) {
  const Model m = model_of(plate_deck(20));
  Solver s(m, weft::testing::plugins(), weft::testing::quiet_run());
  std::string bytes = run_state_bytes(s.take_state());
  const size_t at = std::strlen("WEFTSTATE\n") + sizeof(uint32_t);
  int32_t fmt = 0;
  std::memcpy(&fmt, bytes.data() + at, sizeof fmt);
  ASSERT_EQ(fmt, RunState::kFormat);
  ASSERT_EQ(RunState::kFormat, 7);
  EXPECT_NO_THROW(run_state_from_bytes(bytes, "same.state"));
  auto refusal = [&](int32_t f) {
    std::string b = bytes;
    std::memcpy(b.data() + at, &f, sizeof f);
    try {
      run_state_from_bytes(b, "other.state");
    } catch (const RunStateError& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  const std::string older = refusal(6), newer = refusal(8);
  EXPECT_NE(older.find("other.state: run state format 6 is older than this weft's (format 7"), std::string::npos) << older;
  EXPECT_NE(older.find("energy check's warning and growth state"), std::string::npos) << older;
  EXPECT_NE(newer.find("other.state: run state format 8 is newer than this weft's (format 7)"), std::string::npos) << newer;
}
