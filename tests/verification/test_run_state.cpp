// The run state (time/run_state.h): taken mid-run and restored into a fresh solver of the same
// model, the run continues bitwise as the uninterrupted one (a plastic hex brick hitting a
// rigid wall with a plastic membrane tied to its top face: stress, history, erosion, ties,
// wall impulses); a state of another model, other plugins or versions, or of a failed run is
// refused naming the difference.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "deck_builder.h"
#include "io/keyword_reader.h"
#include "time/run_state.h"

using namespace weft;
using weft::testing::DeckBuilder;

namespace {

// shell_material: the membrane's *MAT_ card; fs: MAT_003 FS of the brick (erosion).
std::string deck(const std::string& shell_material = "*MAT_PLASTIC_KINEMATIC\n2,7800.0,2.0e11,0.3,3.0e8,2.0e9,0.0\n0,0,0,0",
                 double fs = 0.25, int endcyc = 240, int nx = 3) {
  const double lx = 3e-3, lz = 4e-3;
  DeckBuilder d;
  d.line("*KEYWORD");
  d.line("*CONTROL_TERMINATION").fmt("1.0,%d", endcyc);
  d.line("*PART").line("brick").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_PLASTIC_KINEMATIC").line("1,7800.0,2.0e11,0.3,3.0e8,2.0e9,0.0").fmt("0,0,%.9g,0", fs);
  d.line("*PART").line("membrane").line("2,2,2");
  d.line("*SECTION_SHELL").line("2,2,1.0,1").line("2.0e-4");
  d.line(shell_material);
  d.brick(nx, nx, 4, lx, lx, lz, 1);
  // The membrane on the brick's top face, nodes of its own, tied to the face.
  const int first = 10000, nshell = nx;
  d.line("*NODE");
  std::vector<int> top;
  for (int j = 0; j <= nshell; ++j)
    for (int i = 0; i <= nshell; ++i) {
      d.fmt("%d,%.17g,%.17g,%.17g", first + j * (nshell + 1) + i, lx * i / nshell, lx * j / nshell, lz);
      top.push_back(first + j * (nshell + 1) + i);
    }
  d.line("*ELEMENT_SHELL");
  for (int j = 0; j < nshell; ++j)
    for (int i = 0; i < nshell; ++i) {
      const int n1 = first + j * (nshell + 1) + i;
      d.fmt("%d,2,%d,%d,%d,%d", 5000 + j * nshell + i, n1, n1 + 1, n1 + nshell + 2, n1 + nshell + 1);
    }
  d.node_set(1, top);
  d.line("*CONTACT_TIED_NODES_TO_SURFACE").line("1,1,4,3").line("0,0").line("1,1");
  // Oblique impact on a stonewall at z = 0: plastic flow, wall impulses, a sheared membrane.
  d.line("*INITIAL_VELOCITY").line("0").line("40.0,0.0,-250.0");
  d.line("*RIGIDWALL_PLANAR").line("0,0,0").line("0,0,0,0,0,1,0.2");
  d.line("*END");
  return d.text();
}

Model model_of(const std::string& text) { return read_deck_text(text, "run_state.k", *weft::testing::plugins()); }

void expect_same_run(const Solver& a, const Solver& b) {
  ASSERT_EQ(a.cycle(), b.cycle());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.x(), b.x());  // bitwise: vector equality of doubles
  EXPECT_EQ(a.v(), b.v());
  EXPECT_EQ(a.mass(), b.mass());
  const RunState sa = a.take_state(), sb = b.take_state();
  ASSERT_EQ(sa.groups.size(), sb.groups.size());
  for (size_t g = 0; g < sa.groups.size(); ++g) {
    EXPECT_EQ(sa.groups[g].stress, sb.groups[g].stress) << "part " << sa.groups[g].part_id;
    EXPECT_EQ(sa.groups[g].material_state, sb.groups[g].material_state) << "part " << sa.groups[g].part_id;
    EXPECT_EQ(sa.groups[g].element_state, sb.groups[g].element_state) << "part " << sa.groups[g].part_id;
    EXPECT_EQ(sa.groups[g].alive, sb.groups[g].alive) << "part " << sa.groups[g].part_id;
    EXPECT_EQ(sa.groups[g].internal_energy, sb.groups[g].internal_energy) << "part " << sa.groups[g].part_id;
  }
  const Energies ea = a.energies(), eb = b.energies();
  EXPECT_EQ(ea.kinetic, eb.kinetic);
  EXPECT_EQ(ea.internal, eb.internal);
  EXPECT_EQ(ea.rigidwall, eb.rigidwall);
  EXPECT_EQ(ea.eroded_internal, eb.eroded_internal);
}

std::string refusal(Solver& s, const RunState& st) {
  try {
    s.restore_state(st);
  } catch (const RunStateError& e) {
    return e.what();
  }
  return "(not refused)";
}

}  // namespace

TEST(RunState, take_restore_continue_is_bitwise_the_uninterrupted_run) {
  const Model m = model_of(deck());
  Solver whole(m, weft::testing::plugins(), weft::testing::quiet_run());
  const RunResult rw = whole.run();
  ASSERT_EQ(rw.status, RunResult::Status::completed) << rw.message;
  // The case exercises what the state must carry.
  const RunState end = whole.take_state();
  double eps_max = 0.0;
  int eroded = 0;
  for (const auto& g : end.groups) {
    for (double e : g.eps_p) eps_max = std::max(eps_max, e);
    for (uint8_t a : g.alive) eroded += a == 0;
  }
  EXPECT_GT(eps_max, 0.01) << "no plastic flow: the test would not see the history";
  EXPECT_GT(eroded, 0) << "no erosion: the test would not see erosion flags";
  EXPECT_GT(end.ties.size(), 0u);
  EXPECT_GT(end.energies.rigidwall, 0.0);
  std::printf("whole run: %lld cycles, max eps_p %.4f, %d eroded, %zu tied nodes\n",
              static_cast<long long>(rw.cycles), eps_max, eroded, end.ties.size());

  // 1. Stopped by stop_when (the state of an ended run: velocities a half step ahead), written
  // to a file and read back, restored into a fresh solver and run to the end.
  const std::string file = std::string(WEFT_BINARY_DIR) + "/tests/run_state_stopped.state";
  {
    RunOptions o = weft::testing::quiet_run();
    o.stop_when = [](const Solver& s) { return s.cycle() >= 97; };
    Solver first(m, weft::testing::plugins(), o);
    ASSERT_EQ(first.run().status, RunResult::Status::completed);
    const RunState st = first.take_state();
    EXPECT_GT(st.pending_dt, 0.0);
    EXPECT_LT(st.cycle, rw.cycles);
    write_run_state(st, file);
  }
  {
    Solver second(m, weft::testing::plugins(), weft::testing::quiet_run());
    const auto notes = second.restore_state(read_run_state(file));
    EXPECT_TRUE(notes.empty());
    ASSERT_EQ(second.run().status, RunResult::Status::completed);
    expect_same_run(whole, second);
  }
  // 2. Taken at a cycle boundary from on_cycle (the run that took it goes on undisturbed).
  RunState mid;
  {
    RunOptions o = weft::testing::quiet_run();
    o.on_cycle = [&](const Solver& s) {
      if (s.cycle() == 150) mid = s.take_state();
    };
    Solver first(m, weft::testing::plugins(), o);
    ASSERT_EQ(first.run().status, RunResult::Status::completed);
    expect_same_run(whole, first);
  }
  ASSERT_EQ(mid.cycle, 150);
  EXPECT_EQ(mid.pending_dt, 0.0);
  Solver third(m, weft::testing::plugins(), weft::testing::quiet_run());
  third.restore_state(mid);
  ASSERT_EQ(third.run().status, RunResult::Status::completed);
  expect_same_run(whole, third);
}

TEST(RunState, a_state_of_another_run_is_refused_naming_the_difference) {
  const Model m = model_of(deck());
  RunOptions o = weft::testing::quiet_run();
  o.stop_when = [](const Solver& s) { return s.cycle() >= 20; };
  Solver first(m, weft::testing::plugins(), o);
  ASSERT_EQ(first.run().status, RunResult::Status::completed);
  const RunState st = first.take_state();
  EXPECT_FALSE(st.plugins.empty());
  for (const auto& p : st.plugins) EXPECT_FALSE(p.version.empty()) << p.name;

  // Another material plugin for the membrane.
  const Model other_mat = model_of(deck("*MAT_ELASTIC\n2,7800.0,2.0e11,0.3"));
  Solver s1(other_mat, weft::testing::plugins(), weft::testing::quiet_run());
  std::string msg = refusal(s1, st);
  EXPECT_NE(msg.find("part 2: material plugin 'plastic_kinematic' in the state, 'elastic' in this run"), std::string::npos) << msg;
  EXPECT_NE(msg.find("material plugin 'elastic'"), std::string::npos) << msg;
  // Another mesh.
  const Model other_mesh = model_of(deck(
      "*MAT_PLASTIC_KINEMATIC\n2,7800.0,2.0e11,0.3,3.0e8,2.0e9,0.0\n0,0,0,0", 0.25, 240, 2));
  Solver s2(other_mesh, weft::testing::plugins(), weft::testing::quiet_run());
  msg = refusal(s2, st);
  EXPECT_NE(msg.find("node ids differ"), std::string::npos) << msg;
  EXPECT_NE(msg.find("part 1: element ids differ"), std::string::npos) << msg;
  // Another plugin version.
  Solver s3(m, weft::testing::plugins(), weft::testing::quiet_run());
  RunState bumped = st;
  bumped.plugins[0].version = "99.0";
  msg = refusal(s3, bumped);
  EXPECT_NE(msg.find("version 99.0 wrote the state, this run has"), std::string::npos) << msg;
  // A state layout the plugin does not declare.
  RunState renamed = st;
  renamed.groups[0].material_state_names[0] = "damage";
  msg = refusal(s3, renamed);
  EXPECT_NE(msg.find("part 1: material history [damage"), std::string::npos) << msg;
  // The solver refused them all and is still the fresh one: the original state restores.
  EXPECT_NO_THROW(s3.restore_state(st));
  EXPECT_EQ(s3.cycle(), st.cycle + 1);  // the pending position update was completed

  // A failed run's state (its last good state) is for reading, not for continuing.
  RunOptions f = weft::testing::quiet_run();
  f.energy_error_limit = 0.1;
  f.stop_when = nullptr;
  Model dead = model_of(deck());
  dead.termination.dtmin = 0.999;  // the first step change below DTMIN x dt0 fails the run
  Solver failing(dead, weft::testing::plugins(), f);
  const RunResult rf = failing.run();
  if (rf.status == RunResult::Status::failed) {
    const RunState fs = failing.take_state();
    EXPECT_FALSE(fs.resumable);
    Solver s4(dead, weft::testing::plugins(), weft::testing::quiet_run());
    msg = refusal(s4, fs);
    EXPECT_NE(msg.find("the run cannot continue from this state"), std::string::npos) << msg;
  } else {
    ADD_FAILURE() << "the DTMIN run did not fail: " << rf.message;
  }
}

TEST(RunState, a_file_that_is_not_a_state_is_refused) {
  const std::string dir = std::string(WEFT_BINARY_DIR) + "/tests";
  std::filesystem::create_directories(dir);
  const Model m = model_of(deck());
  Solver s(m, weft::testing::plugins(), weft::testing::quiet_run());
  const std::string good = dir + "/run_state_file.state";
  write_run_state(s.take_state(), good);
  const RunState back = read_run_state(good);
  EXPECT_EQ(back.x, s.x());
  EXPECT_EQ(back.node_ids.size(), static_cast<size_t>(s.n_nodes()));
  // Truncated.
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir + "/run_state_cut.state", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    read_run_state(dir + "/run_state_cut.state");
    ADD_FAILURE() << "a truncated state was read";
  } catch (const RunStateError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/run_state_text.state") << "*KEYWORD\n*END\n";
  try {
    read_run_state(dir + "/run_state_text.state");
    ADD_FAILURE() << "a keyword file was read as a state";
  } catch (const RunStateError& e) {
    EXPECT_NE(std::string(e.what()).find("not a weft run state"), std::string::npos) << e.what();
  }
}

// The global step check runs at cycle 0 only (without step_check_interval), so the scale it put
// on the element steps must travel with the state: a restart past a scaled check would
// otherwise take the unscaled step, which the check had found above the critical step.
TEST(RunState, the_step_check_scale_travels_with_the_state) {
  const Model m = model_of(deck());
  RunOptions o = weft::testing::quiet_run();
  o.stop_when = [](const Solver& s) { return s.cycle() >= 20; };
  o.step_check = false;
  Solver first(m, weft::testing::plugins(), o);
  ASSERT_EQ(first.run().status, RunResult::Status::completed);
  RunState st = first.take_state();
  EXPECT_EQ(st.step_scale, 1.0);  // no step check
  st.step_scale = 0.625;  // a scale that differs from 1 by far more than round-off
  const std::string file = std::string(WEFT_BINARY_DIR) + "/tests/run_state_scale.state";
  write_run_state(st, file);
  const RunState back = read_run_state(file);
  EXPECT_EQ(back.step_scale, 0.625);
  // One cycle on from the state, with the scale and without: the step taken is 0.625 of the
  // unscaled one (both see the same positions, so the same element steps).
  const int64_t c0 = back.cycle + 1;  // restore completes the pending position update
  RunOptions one = weft::testing::quiet_run();
  one.stop_when = [c0](const Solver& s) { return s.cycle() >= c0 + 1; };
  Solver scaled(m, weft::testing::plugins(), one), plain(m, weft::testing::plugins(), one);
  scaled.restore_state(back);
  EXPECT_EQ(scaled.take_state().step_scale, 0.625);
  RunState unscaled = back;
  unscaled.step_scale = 1.0;
  plain.restore_state(unscaled);
  ASSERT_EQ(scaled.run().status, RunResult::Status::completed);
  ASSERT_EQ(plain.run().status, RunResult::Status::completed);
  ASSERT_EQ(scaled.cycle(), c0 + 1);
  EXPECT_NEAR(scaled.dt() / plain.dt(), 0.625, 1e-12);
}

// Contact history in the run state: SOFT = 1 keeps each contact episode's stiffness (SOFSCL
// m/dt^2 at its start), and friction its tangential spring, inside the plugin. Without them a
// restart gave a node already in contact the stiffness of the current step and pushed it out
// with energy from nothing (the lead plate example restarted at 51 us gained 48 J in two
// cycles). Two bricks pressed together with SOFT = 1 and friction, the state taken mid-episode
// (from a stopped run through a file, and at a cycle boundary), continue bitwise as the
// uninterrupted run; a state without the history of a SOFT = 1 contact is refused.
TEST(RunState, restart_mid_contact_with_soft_1_and_friction_is_bitwise_the_uninterrupted_run) {
  const double l = 3e-3, h = 2e-3, gap = 5e-5;
  DeckBuilder d;
  d.line("*KEYWORD");
  d.line("*CONTROL_TERMINATION").line("1.0,220");
  for (int pid : {1, 2}) {
    d.line("*PART").fmt("brick %d", pid).fmt("%d,1,1", pid);
  }
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_PLASTIC_KINEMATIC").line("1,7800.0,2.0e11,0.3,3.0e8,2.0e9,0.0").line("0,0,0,0");
  d.brick(3, 3, 2, l, l, h, 1);
  d.brick(2, 2, 2, 0.6 * l, 0.6 * l, h, 2, 1001, 1001, 0.2 * l, 0.3 * l, h + gap);
  d.line("*INITIAL_VELOCITY_GENERATION").line("2,2,0.0,30.0,0.0,-150.0").line("0,0,0,0,0,0");
  d.line("*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE_ID").line("7").line("1,2,3,3").line("0.3,0.3")
      .line("1.0,1.0").line("1,0.1");
  d.line("*END");
  const Model m = model_of(d.text());
  Solver whole(m, weft::testing::plugins(), weft::testing::quiet_run());
  ASSERT_EQ(whole.run().status, RunResult::Status::completed);
  // In contact, mid-episode, at the cycles the states are taken: records with in_contact set
  // and an episode stiffness.
  auto in_contact = [](const RunState& st) {
    int n = 0;
    const auto& h = st.contact_state.at(0);
    // Records after the header: 3 values in version 1, 4 from version 2 (the eroded flags).
    for (size_t r = h.at(0) == 1.0 ? 3 : 4; r + 22 <= h.size(); r += 22) n += h[r + 2] != 0.0 && h[r + 17] > 0.0;
    return n;
  };
  const std::string file = std::string(WEFT_BINARY_DIR) + "/tests/run_state_contact.state";
  {
    RunOptions o = weft::testing::quiet_run();
    o.stop_when = [](const Solver& s) { return s.cycle() >= 9; };  // contact in cycles 4-43
    Solver first(m, weft::testing::plugins(), o);
    ASSERT_EQ(first.run().status, RunResult::Status::completed);
    const RunState st = first.take_state();
    ASSERT_TRUE(st.resumable) << st.not_resumable;
    ASSERT_EQ(st.contact_state_saved.at(0), 1);
    EXPECT_GT(in_contact(st), 0) << "no node in contact: the test would not see the history";
    write_run_state(st, file);
  }
  {
    Solver second(m, weft::testing::plugins(), weft::testing::quiet_run());
    second.restore_state(read_run_state(file));
    ASSERT_EQ(second.run().status, RunResult::Status::completed);
    expect_same_run(whole, second);
    EXPECT_EQ(second.energies().sliding, whole.energies().sliding);
  }
  RunState mid;
  {
    RunOptions o = weft::testing::quiet_run();
    o.on_cycle = [&](const Solver& s) {
      if (s.cycle() == 30) mid = s.take_state();
    };
    Solver first(m, weft::testing::plugins(), o);
    ASSERT_EQ(first.run().status, RunResult::Status::completed);
  }
  EXPECT_GT(in_contact(mid), 0);
  Solver third(m, weft::testing::plugins(), weft::testing::quiet_run());
  third.restore_state(mid);
  ASSERT_EQ(third.run().status, RunResult::Status::completed);
  expect_same_run(whole, third);
  // Without the history of its SOFT = 1 contact the state is refused.
  RunState lost = mid;
  lost.contact_state[0].clear();
  lost.contact_state_saved[0] = 0;
  Solver fourth(m, weft::testing::plugins(), weft::testing::quiet_run());
  const std::string msg = refusal(fourth, lost);
  EXPECT_NE(msg.find("contact 7 uses SOFT = 1 and the state has no history of it"), std::string::npos) << msg;
}
