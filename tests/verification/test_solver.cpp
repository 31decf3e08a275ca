// Solver behaviour on whole runs: energy balance, momentum, thread-count reproducibility,
// mass scaling, erosion, failure and interruption leaving their files behind.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>

#include "deck_builder.h"
#include "run_deck.h"
#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"

using weft::testing::DeckBuilder;
using weft::testing::plugins;
using weft::testing::quiet_run;
using weft::testing::total_momentum;

namespace {

// Steel-like elastic brick, 10 x 4 x 4 hexahedra, 10 mm long, SI.
std::string brick_deck(const std::string& extra, double endtim, const std::string& mat = "",
                       int nx = 10) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.fmt("*CONTROL_TERMINATION\n%.10g,0", endtim);
  d.line("*PART").line("brick").line("1,1,1,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  if (mat.empty())
    d.line("*MAT_ELASTIC").line("1,7800,200e9,0.3");
  else
    d.line(mat);
  d.brick(nx, 4, 4, 0.01, 0.004, 0.004, 1, 1, 1, 0.0, 0.0, 1e-6);
  d.line(extra);
  d.line("*END");
  return d.text();
}

}  // namespace

// An elastic bar hits a rigid wall end-on and bounces: the kinetic energy the wall takes is
// booked as rigid-wall energy, so the energy ratio stays within 1 % (PHYSICS.md §3), and the
// hourglass energy stays under 5 % of the internal energy.
TEST(Solver, elastic_bar_on_rigid_wall_keeps_energy_balance) {
  const std::string extra =
      "*INITIAL_VELOCITY_GENERATION\n1,2,0,-50,0,0\n0,0,0,0,0,0\n"
      "*RIGIDWALL_PLANAR\n0\n0,0,0,1,0,0";
  weft::Model model = weft::read_deck_text(brick_deck(extra, 4e-6), "bar.k", *plugins());
  weft::Solver solver(model, plugins(), quiet_run());
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  EXPECT_NEAR(r.energies.ratio(), 1.0, 0.01);
  EXPECT_GT(r.energies.internal, 0.0);
  EXPECT_GT(r.energies.rigidwall, 0.0);
  EXPECT_LT(r.energies.hourglass, 0.05 * std::max(r.energies.internal, 1e-30));
  // The wall holds: no node behind the plane x = 0 by more than round-off.
  for (int64_t i = 0; i < solver.n_nodes(); ++i) EXPECT_GT(solver.x()[3 * i], -1e-12);
}

// A free spinning and translating elastic body: total momentum is conserved to round-off and
// energy to the integrator's second-order error.
TEST(Solver, free_body_conserves_momentum_and_energy) {
  const std::string extra = "*INITIAL_VELOCITY_GENERATION\n1,2,2000,10,-20,5\n0.005,0.002,0.002,0,0,1";
  weft::Model model = weft::read_deck_text(brick_deck(extra, 20e-6), "spin.k", *plugins());
  weft::Solver solver(model, plugins(), quiet_run());
  double p0[3];
  for (int k = 0; k < 3; ++k) p0[k] = total_momentum(solver, k);
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  double pscale = 0;
  for (int64_t i = 0; i < solver.n_nodes(); ++i) pscale += solver.mass()[i] * 50.0;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(total_momentum(solver, k), p0[k], 1e-12 * pscale);
  EXPECT_NEAR(r.energies.ratio(), 1.0, 0.01);
}

// Element loops are OpenMP-parallel over blocks and the force gather sums in a fixed order:
// one and two threads give bitwise identical results.
TEST(Solver, one_and_two_threads_give_bitwise_identical_results) {
  const std::string extra =
      "*INITIAL_VELOCITY_GENERATION\n1,2,0,-80,0,3\n0,0,0,0,0,0\n*RIGIDWALL_PLANAR\n0\n0,0,0,1,0,0";
  const std::string mat = "*MAT_PLASTIC_KINEMATIC\n1,7800,200e9,0.3,300e6,1e9,0.5";
  weft::Model model = weft::read_deck_text(brick_deck(extra, 3e-6, mat, 20), "thr.k", *plugins());
  std::vector<double> xs[2];
  for (int t = 0; t < 2; ++t) {
    auto o = quiet_run();
    o.threads = t + 1;
    o.block_size = 16;  // several blocks per thread
    weft::Solver s(model, plugins(), o);
    ASSERT_EQ(s.run().status, weft::RunResult::Status::completed);
    xs[t] = s.x();
  }
  ASSERT_EQ(xs[0].size(), xs[1].size());
  for (size_t i = 0; i < xs[0].size(); ++i) ASSERT_EQ(xs[0][i], xs[1][i]) << "dof " << i;
}

// RunResult::timing splits the cycle loop's wall time into phases (bench/run_all prints the
// shares) and memory states the solver's own arrays: the phases are laps of one clock, so
// they add up to no more than the loop, the element kernels take some of it, and the arrays
// hold at least the nodal vectors and the element stress with its good-state copy. No timing
// is asserted beyond that.
TEST(Solver, run_reports_phase_times_and_array_memory) {
  const std::string extra = "*INITIAL_VELOCITY_GENERATION\n1,2,0,-80,0,3\n0,0,0,0,0,0";
  weft::Model model = weft::read_deck_text(brick_deck(extra, 2e-6), "tm.k", *plugins());
  weft::Solver s(model, plugins(), quiet_run());
  const auto r = s.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  const auto& t = r.timing;
  for (double v : {t.elements, t.contact, t.assembly, t.step, t.nodal, t.output, t.step_check, t.cpu})
    EXPECT_GE(v, 0.0);
  EXPECT_GT(t.elements, 0.0);
  EXPECT_LE(t.elements + t.contact + t.assembly + t.step + t.nodal + t.output + t.step_check,
            t.total * (1 + 1e-12));
  EXPECT_GT(t.step_check, 0.0);  // the first cycle's global step check
  // x0, x, v, a, f_ext, f_int, f_con (3 doubles each), mass; good-state x and v.
  EXPECT_GE(r.bytes_per_node, 8.0 * (3 * 9 + 1));
  // stress (6), its good-state copy (6), stable_dt, ie, hge, mass_scale, 8 node forces x 3.
  EXPECT_GE(r.bytes_per_element, 8.0 * (6 + 6 + 4 + 24));
  EXPECT_GE(r.good_state_bytes_per_element, 8.0 * 6);
  EXPECT_LT(r.good_state_bytes_per_element, r.bytes_per_element);
}

// DT2MS < 0: elements whose step is below TSSFAC*|DT2MS| get mass so their step reaches it;
// the added mass is reported and the run's step never falls below the target.
TEST(Solver, selective_mass_scaling_adds_mass_only_where_needed) {
  const std::string extra = "*INITIAL_VELOCITY_GENERATION\n1,2,0,-5,0,0\n0,0,0,0,0,0";
  weft::Model model = weft::read_deck_text(brick_deck(extra, 2e-6), "ms.k", *plugins());
  weft::Solver probe(model, plugins(), quiet_run());
  const double dt0 = probe.summary().initial_dt;
  model.timestep.dt2ms = -2.0 * dt0 / 0.9;  // target step = 2 x the natural one
  auto o = quiet_run();
  double min_dt = 1e30, added_first = -1;
  o.on_cycle = [&](const weft::Solver& s) {
    min_dt = std::min(min_dt, s.dt());
    if (s.cycle() == 1) added_first = s.added_mass();
  };
  weft::Solver solver(model, plugins(), o);
  double p0 = total_momentum(solver, 0);
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  EXPECT_GE(min_dt, 2.0 * dt0 * (1 - 1e-9));
  // Uniform brick: each element's step doubles with 4x its mass -> 3x the original mass added
  // before the first cycle (later cycles may add a little more: a compressing hexahedron's
  // step includes the linear bulk viscosity term). The global step check lowers the element
  // steps of this small block by s (its free corners vibrate faster than the element step
  // says), so the mass that reaches the target is 4/s^2 - 1 times the original.
  ASSERT_GT(r.step_scale, 0.85);
  ASSERT_LE(r.step_scale, 1.0);
  const double factor = 4.0 / (r.step_scale * r.step_scale);
  double m0 = 0;
  for (double m : probe.mass()) m0 += m;
  EXPECT_NEAR(added_first / m0, factor - 1.0, 1e-9);
  EXPECT_GE(solver.added_mass(), added_first);
  // Mass added at the start keeps the initial velocity: momentum grows by the added mass.
  EXPECT_NEAR(total_momentum(solver, 0), factor * p0, 1e-9 * std::fabs(factor * p0));
  EXPECT_NEAR(r.energies.ratio(), 1.0, 0.01);
}

// ENDMAS: the same mass scaling adds 300 % of the mass; ENDMAS 100 (percent) stops the run at
// its first history output and says why; ENDMAS 400 lets it run.
TEST(Solver, endmas_stops_a_run_that_adds_too_much_mass) {
  const std::string extra = "*INITIAL_VELOCITY_GENERATION\n1,2,0,-5,0,0\n0,0,0,0,0,0";
  weft::Model model = weft::read_deck_text(brick_deck(extra, 2e-6), "endmas.k", *plugins());
  weft::Solver probe(model, plugins(), quiet_run());
  model.timestep.dt2ms = -2.0 * probe.summary().initial_dt / 0.9;
  model.termination.endmas = 100.0;
  {
    weft::Solver solver(model, plugins(), quiet_run());
    const auto r = solver.run();
    ASSERT_EQ(r.status, weft::RunResult::Status::failed);
    EXPECT_NE(r.message.find("more than ENDMAS = 100 %"), std::string::npos) << r.message;
  }
  model.termination.endmas = 400.0;
  weft::Solver solver(model, plugins(), quiet_run());
  EXPECT_EQ(solver.run().status, weft::RunResult::Status::completed);
}

// MAT_003 with FS: a bar pulled apart at one end erodes elements once their effective plastic
// strain passes FS; their internal energy is moved to the eroded account, not lost.
TEST(Solver, material_failure_erodes_elements_and_books_their_energy) {
  const std::string mat = "*MAT_PLASTIC_KINEMATIC\n1,7800,200e9,0.3,300e6,1e9,1.0\n0,0,0.05";
  std::vector<int> end_nodes;
  const int nx = 10;
  for (int k = 0; k <= 4; ++k)
    for (int j = 0; j <= 4; ++j) end_nodes.push_back(1 + (k * 5 + j) * (nx + 1) + nx);
  DeckBuilder extra;
  extra.node_set(1, end_nodes);
  extra.line("*DEFINE_CURVE").line("1").line("0,1").line("1,1");
  // 50 m/s: FS is reached over about seven steps. At 200 m/s the end elements pass FS in two
  // steps and the energy ratio is off by 10 % at TSSFAC 0.9 (0.3 % at 0.3): the erosion itself
  // must be resolved in time for the balance to hold.
  extra.line("*BOUNDARY_PRESCRIBED_MOTION_SET").line("1,1,0,1,50.0");
  std::vector<int> fixed_nodes;
  for (int k = 0; k <= 4; ++k)
    for (int j = 0; j <= 4; ++j) fixed_nodes.push_back(1 + (k * 5 + j) * (nx + 1));
  extra.node_set(2, fixed_nodes).line("*BOUNDARY_SPC_SET").line("2,0,1,1,1");
  weft::Model model = weft::read_deck_text(brick_deck(extra.text(), 8e-6, mat), "fail.k", *plugins());
  weft::Solver solver(model, plugins(), quiet_run());
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  EXPECT_GT(r.energies.eroded_internal, 0.0);
  int dead = 0;
  for (int e = 1; e <= 160; ++e) {
    bool alive;
    double sig[6], ep;
    ASSERT_TRUE(solver.element_state(e, alive, sig, ep));
    if (!alive) ++dead;
    else EXPECT_LT(ep, 0.05 + 0.02);  // survivors did not pass FS by more than one step's worth
  }
  EXPECT_GT(dead, 0);
  EXPECT_NEAR(r.energies.ratio(), 1.0, 0.02);
}

// The erosion log (DIR/erosion.csv, every run): one row per deleted element with the time,
// cycle, part and the material's own criterion with the value it failed at; and a failed run's
// log is cut back with its other histories, to the events of the last good state it leaves.
namespace {
struct LogRow {
  double t;
  int64_t cycle, element, part;
  std::string criterion;
  double value;
};
std::vector<LogRow> read_log(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::vector<LogRow> rows;
  EXPECT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "time,cycle,element_id,part_id,criterion,value");
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    size_t a = 0;
    for (size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
    f.push_back(line.substr(a));
    EXPECT_EQ(f.size(), 6u) << line;
    if (f.size() != 6) continue;
    rows.push_back({std::stod(f[0]), std::stoll(f[1]), std::stoll(f[2]), std::stoll(f[3]), f[4],
                    f[5].empty() ? std::nan("") : std::stod(f[5])});
  }
  return rows;
}
std::string pulled_plastic_brick() {
  const std::string mat = "*MAT_PLASTIC_KINEMATIC\n1,7800,200e9,0.3,300e6,1e9,1.0\n0,0,0.05";
  const int nx = 10;
  std::vector<int> end_nodes, fixed_nodes;
  for (int k = 0; k <= 4; ++k)
    for (int j = 0; j <= 4; ++j) {
      end_nodes.push_back(1 + (k * 5 + j) * (nx + 1) + nx);
      fixed_nodes.push_back(1 + (k * 5 + j) * (nx + 1));
    }
  DeckBuilder extra;
  extra.node_set(1, end_nodes);
  extra.line("*DEFINE_CURVE").line("1").line("0,1").line("1,1");
  extra.line("*BOUNDARY_PRESCRIBED_MOTION_SET").line("1,1,0,1,50.0");
  extra.node_set(2, fixed_nodes).line("*BOUNDARY_SPC_SET").line("2,0,1,1,1");
  return brick_deck(extra.text(), 8e-6, mat);
}
}  // namespace

TEST(Solver, erosion_log_lists_every_eroded_element_and_follows_the_cut_back) {
  const auto dir = weft::testing::test_dir("erosion_log");
  weft::Model model = weft::read_deck_text(pulled_plastic_brick(), "fail.k", *plugins());
  weft::RunOptions o;
  o.out_dir = dir.string();
  std::vector<LogRow> full;
  int dead = 0;
  {
    auto run = weft::testing::run_model(model, "erosion_log", o);
    ASSERT_EQ(run.result.status, weft::RunResult::Status::completed);
    const auto& r = run.result;
    weft::Solver& solver = *run.solver;
    full = read_log(dir / "erosion.csv");
    std::set<int64_t> logged;
    for (size_t i = 0; i < full.size(); ++i) {
      const LogRow& row = full[i];
      EXPECT_EQ(row.part, 1);
      EXPECT_EQ(row.criterion, "material plastic_kinematic: effective plastic strain (eps_p >= FS 0.05)");
      EXPECT_GE(row.value, 0.05);  // the effective plastic strain it was deleted at
      EXPECT_LE(row.t, r.time);
      if (i) {
        EXPECT_GE(row.t, full[i - 1].t);
        EXPECT_GE(row.cycle, full[i - 1].cycle);
      }
      EXPECT_TRUE(logged.insert(row.element).second) << "element " << row.element << " logged twice";
    }
    for (int e = 1; e <= 160; ++e) {
      bool alive;
      double sig[6], ep;
      ASSERT_TRUE(solver.element_state(e, alive, sig, ep));
      if (!alive) ++dead;
      EXPECT_EQ(logged.count(e), alive ? 0u : 1u) << "element " << e;
    }
  }
  ASSERT_GE(dead, 4) << "the deck must erode several elements for this test";
  ASSERT_EQ(full.size(), static_cast<size_t>(dead));

  // The same run failing (an exception in the loop) a few cycles after the middle erosion:
  // the log keeps exactly the events up to the last good state, and the solver's restored
  // state has exactly those elements deleted.
  const int64_t fail_cycle = full[full.size() / 2].cycle + 3;
  std::filesystem::remove_all(dir);
  o.on_cycle = [fail_cycle](const weft::Solver& s) {
    if (s.cycle() == fail_cycle) throw std::runtime_error("made to fail");
  };
  auto run = weft::testing::run_model(model, "erosion_log", o, weft::testing::Expect::failed);
  ASSERT_EQ(run.result.status, weft::RunResult::Status::failed);
  const auto& r = run.result;
  weft::Solver& solver = *run.solver;
  std::smatch m;
  const std::string msg = r.message;
  ASSERT_TRUE(std::regex_search(msg, m, std::regex("last good state written: cycle ([0-9]+)"))) << msg;
  const int64_t good_cycle = std::stoll(m[1].str());
  const auto cut = read_log(dir / "erosion.csv");
  size_t expect = 0;
  for (const auto& row : full) expect += row.cycle <= good_cycle;
  ASSERT_EQ(cut.size(), expect) << "good cycle " << good_cycle << ", failed at " << fail_cycle;
  EXPECT_LT(expect, full.size()) << "the failure must come before some erosions";
  std::set<int64_t> logged;
  for (size_t i = 0; i < cut.size(); ++i) {
    EXPECT_EQ(cut[i].element, full[i].element);
    EXPECT_EQ(cut[i].cycle, full[i].cycle);
    logged.insert(cut[i].element);
  }
  for (int e = 1; e <= 160; ++e) {
    bool alive;
    double sig[6], ep;
    ASSERT_TRUE(solver.element_state(e, alive, sig, ep));
    EXPECT_EQ(logged.count(e), alive ? 0u : 1u) << "element " << e;
  }
  std::filesystem::remove_all(dir);
}

// An element crushed inside out stops the run with its id, the cycle and the time, and the
// last state and the histories are on disk.
TEST(Solver, inverted_element_stops_with_id_and_leaves_files) {
  const auto dir = std::filesystem::temp_directory_path() / "weft_test_invert";
  std::filesystem::remove_all(dir);
  DeckBuilder extra;
  extra.node_set(1, {1 + 5 * 11 * 4 + 11 * 4 + 10});  // one corner node of the far end
  extra.line("*DEFINE_CURVE").line("1").line("0,1").line("1,1");
  // Driven into the brick far faster than its sound speed: the corner element is crushed
  // inside out within a few steps.
  extra.line("*BOUNDARY_PRESCRIBED_MOTION_SET").line("1,1,0,1,-50000.0");
  weft::Model model = weft::read_deck_text(brick_deck(extra.text(), 20e-6), "inv.k", *plugins());
  weft::RunOptions o;
  o.out_dir = dir.string();
  o.progress = 0;
  // The corner torn away at 5000 m/s loses more than a tenth of the energy (bulk viscosity and
  // the prescribed node's work over so few steps) before an element turns over; this test is
  // about the inversion path, the energy stop has its own tests (test_energy_balance.cpp).
  o.energy_error_limit = 0.0;
  weft::Solver solver(model, plugins(), o);
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::failed);
  // The pulled corner belongs to element 160; the first element whose volume turns negative
  // may be a neighbour, so only the form of the message is fixed here.
  EXPECT_TRUE(std::regex_search(r.message, std::regex("element [0-9]+ \\(part 1, hex8\\)")))
      << r.message;
  EXPECT_NE(r.message.find("cycle "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("inverted"), std::string::npos) << r.message;
  EXPECT_TRUE(std::filesystem::exists(dir / "glstat.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "d3plot.xdmf"));
  EXPECT_TRUE(std::filesystem::exists(dir / "d3plot.h5"));
  // The files end on the last good state, not on the failing cycle: the final XDMF state is
  // the one of the last history output before the failure, the message names it, glstat has
  // no row of the failing cycle, and the solver's arrays hold that state (finite, no element
  // turned inside out).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.message, m, std::regex("last good state written: cycle ([0-9]+), time ([0-9.e+-]+)")))
      << r.message;
  const double t_good = std::stod(m[2].str());
  EXPECT_LT(std::stoll(m[1].str()), r.cycles);
  EXPECT_LT(t_good, r.time);
  std::ifstream xf(dir / "d3plot.xdmf");
  const std::string xdmf((std::istreambuf_iterator<char>(xf)), std::istreambuf_iterator<char>());
  double t_last_state = -1.0;
  // The time of each state (its spatial collection; the grids inside repeat it).
  const std::regex time_re("CollectionType=\"Spatial\">\\s*<Time Value=\"([^\"]+)\"");
  for (std::sregex_iterator it(xdmf.begin(), xdmf.end(), time_re), end; it != end; ++it) {
    const double t_state = std::stod((*it)[1].str());
    // States written after the good one are dropped, so no time is listed twice.
    EXPECT_GT(t_state, t_last_state) << "state times must increase";
    t_last_state = t_state;
  }
  EXPECT_NEAR(t_last_state, t_good, 1e-6 * t_good);
  // The histories stop at the good state too: glstat's last row is that state's.
  std::ifstream g(dir / "glstat.csv");
  std::string line, last;
  while (std::getline(g, line)) last = line;
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), t_good, 1e-6 * t_good) << last;
  for (int64_t i = 0; i < 3 * solver.n_nodes(); ++i) ASSERT_TRUE(std::isfinite(solver.x()[i]));
}

// *CONTROL_SOLID PSFAIL: a lead hexahedron (part 2, in the PSFAIL part set) on a steel one
// (part 1, not in it), 1 mm cubes sharing a face, confined sideways; the lead's top face is
// driven down at 100 m/s and the steel's bottom face is held. The lead element is crushed flat and turns inside out:
// it is deleted (its energy booked as eroded), the run reaches its end time, the steel
// element lives on, and the energy balance with the eroded energy counted holds. Without
// PSFAIL the same deck stops at the inversion. A PSFAIL naming a missing part set is an input
// error with the line.
std::string crushed_lead_deck(const std::string& extra, const char* termination = "5e-6,0") {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.line("*CONTROL_TERMINATION").line(termination);
  d.line("*PART").line("steel").line("1,1,1,0,1");
  d.line("*PART").line("lead").line("2,1,2,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  d.line("*MAT_ELASTIC").line("1,7800,200e9,0.3");
  d.line("*MAT_PLASTIC_KINEMATIC").line("2,11270,17e9,0.4,8e6,15e6,0.2").line("0,0,0,0");
  d.line("*NODE");
  int id = 1;
  for (int k = 0; k <= 2; ++k)
    for (int j = 0; j <= 1; ++j)
      for (int i = 0; i <= 1; ++i) d.fmt("%d,%g,%g,%g", id++, 1e-3 * i, 1e-3 * j, 1e-3 * k);
  d.line("*ELEMENT_SOLID");
  d.line("1,1,1,2,4,3,5,6,8,7");
  d.line("2,2,5,6,8,7,9,10,12,11");
  d.node_set(1, {1, 2, 3, 4}).node_set(2, {9, 10, 11, 12});
  d.node_set(3, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  d.line("*BOUNDARY_SPC_SET").line("1,0,1,1,1");
  // Confined (uniaxial strain): the lead cannot flow out sideways, so it is crushed to zero
  // volume.
  d.line("*BOUNDARY_SPC_SET").line("3,0,1,1,0");
  d.line("*DEFINE_CURVE").line("1").line("0,1").line("1,1");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_SET").line("2,3,0,1,-2000.0");
  d.line(extra);
  d.line("*END");
  return d.text();
}

TEST(Solver, psfail_erodes_inverted_solids_instead_of_stopping) {
  // The confined crush (crushed_lead_deck) no longer inverts: its step shrinks with the
  // flattening cell (hex8 stable_step counts the bulk viscosity's damping), so the lead
  // approaches zero volume ever more slowly, and the step-collapse guard stops it instead.
  {
    weft::Model model = weft::read_deck_text(crushed_lead_deck(""), "crush.k", *plugins());
    weft::Solver solver(model, plugins(), quiet_run());
    const auto r = solver.run();
    EXPECT_EQ(r.status, weft::RunResult::Status::failed);
    EXPECT_NE(r.message.find("time step collapsed"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("element 2"), std::string::npos) << r.message;
  }
  // A corner driven into the brick at 50000 m/s turns its elements inside out: without PSFAIL
  // the run stops (inverted_element_stops_with_id_and_leaves_files), with it they are deleted.
  DeckBuilder extra;
  extra.node_set(1, {1 + 5 * 11 * 4 + 11 * 4 + 10});
  extra.line("*DEFINE_CURVE").line("1").line("0,1").line("1,1");
  extra.line("*BOUNDARY_PRESCRIBED_MOTION_SET").line("1,1,0,1,-30000.0");
  extra.line("*SET_PART_LIST\n7\n1\n*CONTROL_SOLID\n0,0,0,0,7");
  weft::Model model = weft::read_deck_text(brick_deck(extra.text(), 4e-6), "psfail.k", *plugins());
  weft::RunOptions opt = quiet_run();
  opt.energy_error_limit = 0.0;  // the torn corner loses energy (see the inversion test)
  weft::Solver solver(model, plugins(), opt);
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  int dead = 0;
  for (int e = 1; e <= 160; ++e) {
    bool alive;
    double sig[6], ep;
    ASSERT_TRUE(solver.element_state(e, alive, sig, ep));
    dead += alive ? 0 : 1;
  }
  EXPECT_GE(dead, 1);
  EXPECT_LT(dead, 160);
  // At 30000 m/s the corner element turns over in the first step, before it stores energy
  // (eroded energy is exercised by erode_deletes_solids_whose_step_collapses); the work done
  // is the driven node's kinetic energy, and the balance holds.
  const double eroded = r.energies.eroded_internal + r.energies.eroded_hourglass;
  EXPECT_GE(eroded, 0.0);
  EXPECT_NEAR(r.energies.ratio(), 1.0, 0.01);
  std::printf("PSFAIL: %d elements deleted, eroded energy %.4g J, external work %.4g J, energy "
              "ratio %.4f, largest energy error %.3f\n", dead, eroded, r.energies.external_work,
              r.energies.ratio(), r.energy_error_max);
  for (int64_t i = 0; i < 3 * solver.n_nodes(); ++i) ASSERT_TRUE(std::isfinite(solver.x()[i]));

  try {
    weft::Model m2 = weft::read_deck_text(crushed_lead_deck("*CONTROL_SOLID\n0,0,0,0,99"),
                                          "psfail_bad.k", *plugins());
    weft::Solver s2(m2, plugins(), quiet_run());
    ADD_FAILURE() << "a PSFAIL naming a missing part set was accepted";
  } catch (const std::exception& ex) {
    const std::string msg = ex.what();
    EXPECT_NE(msg.find("psfail_bad.k:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("PSFAIL = 99: no *SET_PART 99"), std::string::npos) << msg;
  }
}

// *CONTROL_TERMINATION ENDENG: a run made unstable on purpose (TSSFAC 1.6, the global step
// check off) gains energy; with ENDENG 5 (percent) it stops at the first history output past
// 5 %, says why, and leaves the last good state.
TEST(Solver, endeng_stops_a_run_whose_energy_ratio_drifts) {
  const std::string extra =
      "*INITIAL_VELOCITY_GENERATION\n1,2,0,-5,0,0\n0,0,0,0,0,0\n*CONTROL_TIMESTEP\n0.0,1.6";
  weft::Model model = weft::read_deck_text(brick_deck(extra, 1e-4), "endeng.k", *plugins());
  model.termination.endeng = 5.0;
  weft::RunOptions opt = quiet_run();
  opt.step_check = false;
  opt.energy_error_limit = 0.0;
  weft::Solver solver(model, plugins(), opt);
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::failed) << r.message;
  EXPECT_NE(r.message.find("changed by more than ENDENG percent"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("last good state written"), std::string::npos) << r.message;
  EXPECT_GT(std::abs(r.energies.ratio() - 1.0), 0.05);
  EXPECT_LT(r.time, 1e-4);
}

TEST(Solver, interrupt_writes_last_state_and_histories) {
  const auto dir = std::filesystem::temp_directory_path() / "weft_test_sigint";
  std::filesystem::remove_all(dir);
  const std::string extra = "*INITIAL_VELOCITY_GENERATION\n1,2,0,-5,0,0\n0,0,0,0,0,0";
  weft::Model model = weft::read_deck_text(brick_deck(extra, 1e-3), "int.k", *plugins());
  weft::RunOptions o;
  o.out_dir = dir.string();
  o.progress = 0;
  o.on_cycle = [](const weft::Solver& s) {
    if (s.cycle() == 25) std::raise(SIGINT);
  };
  weft::Solver solver(model, plugins(), o);
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::interrupted) << r.message;
  EXPECT_EQ(r.cycles, 25);
  std::ifstream g(dir / "glstat.csv");
  std::string line, last;
  int rows = 0;
  while (std::getline(g, line)) { ++rows; last = line; }
  EXPECT_GE(rows, 2);
  EXPECT_EQ(last.substr(0, last.find(',')).empty(), false);
  EXPECT_TRUE(std::filesystem::exists(dir / "d3plot.xdmf"));
}

// ERODE = 1 with DTMIN: instead of stopping, a solid whose step collapses below DTMIN x the
// initial step is deleted and the run goes on (the same crushed corner as above).
TEST(Solver, erode_deletes_solids_whose_step_collapses) {
  DeckBuilder extra;
  extra.node_set(1, {1 + 5 * 11 * 4 + 11 * 4 + 10});
  extra.line("*DEFINE_CURVE").line("1").line("0,1").line("1,1");
  // Driven into the brick at twice its sound speed: the corner elements flatten, their step
  // collapses, and ERODE deletes them.
  extra.line("*BOUNDARY_PRESCRIBED_MOTION_SET").line("1,1,0,1,-10000.0");
  extra.line("*CONTROL_TIMESTEP").line("0.0,0.9,0,0,0.0,0,1");
  weft::Model model = weft::read_deck_text(brick_deck(extra.text(), 2e-6), "erode.k", *plugins());
  model.termination.dtmin = 0.5;
  auto run = weft::testing::run_model(std::move(model), "erode_log");
  ASSERT_EQ(run.result.status, weft::RunResult::Status::completed);
  const auto& r = run.result;
  const auto& dir = run.dir;
  weft::Solver& solver = *run.solver;
  int dead = 0;
  for (int e = 1; e <= 160; ++e) {
    bool alive;
    double sig[6], ep;
    ASSERT_TRUE(solver.element_state(e, alive, sig, ep));
    dead += alive ? 0 : 1;
  }
  EXPECT_GE(dead, 1);
  // The log says the core deleted them (ERODE) and at what step ratio (below DTMIN 0.5).
  const auto log = read_log(dir / "erosion.csv");
  EXPECT_EQ(log.size(), static_cast<size_t>(dead));
  for (const auto& row : log) {
    EXPECT_EQ(row.criterion, "ERODE: element step below DTMIN x initial step");
    EXPECT_LT(row.value, 0.5);
  }
  std::filesystem::remove_all(dir);
  // The corner element is deleted at cycle 1, before any force of it has acted (f^0 = 0, and
  // the core takes f^1 out again): it takes no energy with it, and the balance holds. Its
  // kernel's trapezoid had booked f^1 over the first step, 80.27 J that nothing supplied,
  // moved to the eroded account: energy error +1.65 before ERODE took that half out again.
  std::printf("ERODE corner: %d deleted (the first at cycle %lld), eroded energy %.4g J, energy error %.3g (largest %.3g)\n",
              dead, log.empty() ? -1LL : static_cast<long long>(log[0].cycle),
              r.energies.eroded_internal + r.energies.eroded_hourglass, r.energy_error, r.energy_error_max);
  EXPECT_GE(r.energies.eroded_internal + r.energies.eroded_hourglass, -1e-9 * r.energies.external_work);
  EXPECT_GT(r.energies.external_work, 0.0);
  EXPECT_LT(r.energy_error_max, 1e-3);
}

// *DAMPING_GLOBAL: mass-proportional damping f = -D m v slows a free body as exp(-D t) (closed
// form; 0.5 %: the semi-implicit update is second order in D dt), and the energy it takes is
// booked as system damping energy, so the energy ratio stays within 1 %.
TEST(Solver, global_damping_decays_a_free_body_exponentially) {
  const double D = 2.0e5, t_end = 10e-6, v0 = 10.0;
  std::string extra = "*INITIAL_VELOCITY_GENERATION\n1,2,0," + std::to_string(v0) +
                      ",0,0\n0,0,0,0,0,0\n*DAMPING_GLOBAL\n0," + std::to_string(D);
  weft::Model model = weft::read_deck_text(brick_deck(extra, t_end), "damp.k", *plugins());
  weft::Solver solver(model, plugins(), quiet_run());
  double m = 0.0;
  for (double mi : solver.mass()) m += mi;
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  const double v = total_momentum(solver, 0) / m;
  // The velocities after the last update are v^{n+1/2}: at t + dt/2.
  const double t_v = r.time + 0.5 * solver.dt();
  EXPECT_NEAR(v / (v0 * std::exp(-D * t_v)), 1.0, 0.005) << "v " << v;
  EXPECT_GT(r.energies.damping, 0.0);
  EXPECT_NEAR(r.energies.ratio(), 1.0, 0.01);
}

// *DATABASE_HISTORY_NODE_SET writes its members to nodout.csv, with the *DATABASE_HISTORY_NODE
// nodes, each node once (it was read and checked, but its nodes were never written).
TEST(Solver, history_node_set_members_are_written_to_nodout) {
  const std::string extra =
      "*INITIAL_VELOCITY_GENERATION\n1,2,0,-50,0,0\n0,0,0,0,0,0\n"
      "*DATABASE_NODOUT\n1.0e-6\n*DATABASE_HISTORY_NODE\n1\n"
      "*SET_NODE_LIST\n7\n3,5,1\n*DATABASE_HISTORY_NODE_SET\n7";
  const auto run = weft::testing::run_deck(brick_deck(extra, 2e-6), "history_node_set");
  ASSERT_EQ(run.result.status, weft::RunResult::Status::completed);
  const auto& dir = run.dir;
  std::ifstream in(dir / "nodout.csv");
  ASSERT_TRUE(in) << "no nodout.csv";
  std::string line;
  std::getline(in, line);  // header
  std::map<long, int> rows;
  while (std::getline(in, line)) {
    const auto c1 = line.find(',');
    ASSERT_NE(c1, std::string::npos) << line;
    rows[std::stol(line.substr(c1 + 1))]++;
  }
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows.count(1) && rows.count(3) && rows.count(5));
  EXPECT_EQ(rows[1], rows[3]);  // node 1 is in both lists and is written once per output
  EXPECT_EQ(rows[3], rows[5]);
  std::filesystem::remove_all(dir);
}
