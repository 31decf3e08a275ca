// Two energy defects of solids found in issue 8's follow-up (both tests fail on the old code).
//
// 1. The first cycle of a fresh run is a half step (v^{1/2} = v^0 + dt/2 a^0): the discrete
//    work of the elements' forces of t^0 over it is dt/4 f^0.(v^0 + v^{1/2}), but the elements
//    book f^0 at cycle 1 in their trapezoid against the rate of v^{1/2}, i.e. as dt/2
//    f^0.v^{1/2}. Bulk viscosity (and viscous hourglass, and an initial stress) already act at
//    t^0, where the step is still 0, on an initial velocity field: the difference, dt/4
//    f^0.(v^{1/2} - v^0), is what Solver::Impl::book_first_half_step() now books. One brick,
//    base held, top nodes at -5 m/s (0.5 % strain per step, the bulk viscosity decelerates
//    them by 5 % in the first half step): the balance after the first cycle was -7.2e-3 of the
//    initial energy, now 7e-5 (bound 1e-3). (Before the KE^n sentinel fix that this branch
//    shares with rigid14, the same row showed +0.39: KE^1 = 1/2 v^{1/2}.M.v^{3/2} < 0 here, as
//    the top nodes reverse within one step, and a negative value was taken for 'none given'.)
// 2. hex8's stable step took the bulk viscosity's linear term at full strength in compression
//    and at half strength otherwise, so an element at rest, whose tr(D) has a round-off sign,
//    got a step that jumped by 3 % with the phase of its own volume oscillation: a step
//    modulated in phase with a mode pumps that mode. tests/data/decks/plate_impact.k with the
//    ball's prescribed motion along x instead of z stopped at 8.24e-4 s by the energy check
//    (+0.80): the one-element ball, free in y and z, had grown from 1e-34 J at 5e-5 s (x 20
//    per 550 cycles) while the step alternated 9.0e-8 / 9.27e-8; with Q2 = 0 (no jump) it ran
//    to the end. The linear term now ramps continuously from half strength at tr(D) >= 0 to
//    full strength at tr(D) <= -1e-6 c/l (round-off stays on the half side).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "deck_builder.h"
#include "run_deck.h"
#include "two_blocks_deck.h"
#include "io/keyword_reader.h"

namespace {

using weft::testing::DeckBuilder;
using weft::testing::plugins;

std::vector<std::vector<double>> rows_of(const std::filesystem::path& csv,
                                         std::vector<std::string>& cols) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) cols.push_back(f);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream rs(line);
    std::vector<double> v;
    for (std::string f; std::getline(rs, f, ',');) v.push_back(std::stod(f));
    rows.push_back(v);
  }
  return rows;
}

size_t col(const std::vector<std::string>& cols, const std::string& c) {
  for (size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == c) return i;
  ADD_FAILURE() << "no column " << c;
  return 0;
}

}  // namespace

TEST(EnergyFirstCycle, bulk_viscosity_of_an_initial_velocity_field_is_booked_over_the_half_step) {
  const double a = 0.01, v0 = -5.0;
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("2e-5,0");
  d.line("*DATABASE_GLSTAT").line("1e-12");
  d.line("*PART").line("brick").line("1,1,1,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,1,0.1");
  d.line("*MAT_ELASTIC").line("1,1000,1e9,0.3");
  d.brick(1, 1, 1, a, a, a, 1);
  d.node_set(1, {1, 2, 3, 4}).line("*BOUNDARY_SPC_SET").line("1,0,1,1,1");
  d.node_set(2, {5, 6, 7, 8});
  d.fmt("*INITIAL_VELOCITY\n2\n0,0,%g", v0);
  d.line("*END");
  const auto run = weft::testing::run_deck(d.text(), "energy_first_cycle");
  ASSERT_EQ(run.result.status, weft::RunResult::Status::completed);
  const auto& dir = run.dir;
  std::vector<std::string> cols;
  const auto g = rows_of(dir / "glstat.csv", cols);
  std::filesystem::remove_all(dir);
  ASSERT_GT(g.size(), 2u);
  const double e0 = 0.5 * 4 * (1000.0 * a * a * a / 8) * v0 * v0;
  const size_t tot = col(cols, "total_energy"), ext = col(cols, "external_work");
  EXPECT_NEAR(g[0][tot], e0, 1e-15);
  // After the first cycle (row 1): what the bulk viscosity's first half step left.
  const double first = (g[1][tot] - g[1][ext] - e0) / e0;
  std::printf("brick from -5 m/s: balance after the first cycle %.3g of the initial energy\n", first);
  EXPECT_LT(std::fabs(first), 1e-3);
}

TEST(EnergyFirstCycle, plate_impact_deck_with_the_ball_moved_along_x_runs_to_its_end) {
  std::ifstream in(std::string(WEFT_TEST_DATA_DIR) + "/decks/plate_impact.k");
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string deck = ss.str();
  // *BOUNDARY_PRESCRIBED_MOTION_SET of node set 2 (the ball): DOF 3 -> DOF 1.
  const std::string z = "\n         2         3         0         8\n";
  const size_t at = deck.find(z);
  ASSERT_NE(at, std::string::npos) << "the corpus deck changed: update this test";
  deck.replace(at, z.size(), "\n         2         1         0         8\n");
  const auto run = weft::testing::run_deck(deck, "plate_impact_x");
  const auto& r = run.result;
  std::vector<std::string> cols;
  const auto m = rows_of(run.dir / "matsum.csv", cols);
  std::filesystem::remove_all(run.dir);
  ASSERT_EQ(r.status, weft::RunResult::Status::completed);
  EXPECT_LT(std::fabs(r.energy_error), 1e-4) << "largest " << r.energy_error_max;
  // The ball (part 2) flies free in y and z without contact: its internal energy stays at
  // round-off (it grew to 1.6e-3 J by 8e-4 s before).
  const size_t part = col(cols, "part_id"), ie = col(cols, "internal_energy");
  double ball_ie = 0.0;
  for (const auto& row : m)
    if (row[part] == 2.0) ball_ie = std::max(ball_ie, row[ie]);
  std::printf("plate_impact with x motion: energy error %.3g (largest %.3g), ball internal energy at most %.3g J\n",
              r.energy_error, r.energy_error_max, ball_ie);
  EXPECT_LT(ball_ie, 1e-20);
}

// 3. Contact forces at t^0. Two elastic blocks, the upper one (2 x 2 x 1 hexahedra) started
//    1e-5 m into the lower one (3 x 3 x 1, base held), both at rest: the penalty force acts at
//    t^0 and pushes them apart. The interface books that force at cycle 1 in its trapezoid as
//    -dt/2 F^0.v^{1/2}; its work over the first half step is dt/4 F^0.(v^0 + v^{1/2})
//    (Solver::Impl::book_first_half_step adds the difference to the interface's sliding energy
//    and, with *DATABASE_SLEOUT, to its surfaces'). The penetration's stored energy is not in
//    the initial total, so the sliding energy ends negative by what the blocks received, and
//    the balance total - (initial + external work) must stay at zero: -1.90e-3 J after the
//    first cycle before (38 % of the 4.96e-3 J of kinetic, internal and hourglass energy then),
//    -1.7e-5 J after; at the end -1.84e-3 J (8.4 % of the 0.022 J the contact released) before,
//    +4.4e-5 J (2.2e-3 of 0.020 J) after. Bounds: 1 % of the blocks' energy after cycle 1, 5e-3
//    of the released energy at the end. The same with the upper block at -5 m/s: -1.86e-3 J
//    (56 %) after cycle 1 before, +1.8e-5 J after.
//    IGNORE 0 now moves such nodes onto the surface before the first cycle (no force at t^0:
//    test_contact_initial_move.cpp), so the 13 penetrating nodes are held in x and y here: a
//    constraint keeps them where they are and the penalty pushes them along z at t^0, which is
//    the force whose booking this checks (figures above from before the hold).
TEST(EnergyFirstCycle, contact_force_of_an_initial_penetration_is_booked_over_the_half_step) {
  for (double vz : {0.0, -5.0}) {
    SCOPED_TRACE("vz " + std::to_string(vz));
    const auto run = weft::testing::run_deck(
        weft::testing::hold_xy(weft::testing::two_blocks_deck(1e-5, vz),
                               weft::testing::two_blocks_penetrating_nodes()),
        "energy_first_cycle_contact");
    EXPECT_EQ(run.result.initial_moves.size(), 13u);
    for (const auto& m : run.result.initial_moves) EXPECT_TRUE(m.held) << "node " << m.node;
    ASSERT_EQ(run.result.status, weft::RunResult::Status::completed);
    const auto& dir = run.dir;
    std::vector<std::string> cols, scols;
    const auto g = rows_of(dir / "glstat.csv", cols);
    const auto sl = rows_of(dir / "sleout.csv", scols);
    std::filesystem::remove_all(dir);
    ASSERT_GT(g.size(), 3u);
    ASSERT_FALSE(sl.empty());
    const size_t tot = col(cols, "total_energy"), ext = col(cols, "external_work"),
                 ke = col(cols, "kinetic_energy"), ie = col(cols, "internal_energy"),
                 hg = col(cols, "hourglass_energy"), sliding = col(cols, "sliding_interface_energy");
    const double e0 = g[0][tot];
    ASSERT_LT(g[1][sliding], 0.0) << "the contact must push the blocks apart at t = 0";
    const double first = g[1][tot] - g[1][ext] - e0;
    const double blocks = std::max(e0, g[1][ke] + g[1][ie] + g[1][hg]);
    const double last = g.back()[tot] - g.back()[ext] - e0, released = -g.back()[sliding];
    std::printf("blocks 1e-5 m into each other, vz %g: balance after the first cycle %.3g J (%.3g), at the end %.3g J (%.3g of the %.3g J released)\n",
                vz, first, first / blocks, last, last / released, released);
    EXPECT_LT(std::fabs(first), 1e-2 * blocks);
    EXPECT_LT(std::fabs(last), 5e-3 * released);
    // sleout: the two surfaces' work adds up to the interface's sliding energy.
    const size_t ea = col(scols, "surfa_energy"), eb = col(scols, "surfb_energy"),
                 et = col(scols, "total_energy");
    EXPECT_NEAR(sl.back()[ea] + sl.back()[eb], sl.back()[et], 1e-9 * released);
    EXPECT_NEAR(sl.back()[et], g.back()[sliding], 1e-9 * released);
  }
}
