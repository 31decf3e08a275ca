// The energy balance at t = 0 and after a first step under a load at full value.
//
// One elastic brick, its base fixed, its four top nodes pushed down by *LOAD_NODE_SET forces
// that are at full value from t = 0, with and without an initial velocity of the top nodes.
// - The glstat row at t^0 (cycle 0) is the state before any work: the initial kinetic energy,
//   no external work, energy ratio 1, error 0. It used to show 1/2 v^0.M.v^{1/2}, which holds
//   a quarter step of the load's work that no account had booked: +0.31 on the moving brick,
//   the figure a run stopped at cycle 0 reported.
// - The first cycle is a half step (v^{1/2} = v^0 + dt/2 a^0): the load's work over it is
//   1/2 (dt/2) f^0.(v^0 + v^{1/2}). Booked as f^0.v^{1/2} dt/2 the balance was off for the
//   rest of the run by 1/4 dt f^0.(v^{1/2} - v^0): -6.2 % from rest, -3.5 % moving. The
//   elements' own forces of t^0 (the bulk viscosity of the moving brick) have the same half
//   step, now booked by the core (Solver::Impl::book_first_half_step); the run takes a
//   constant step so that the changing step's error does not hide it (see brick()).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "deck_builder.h"
#include "run_deck.h"
#include "io/keyword_reader.h"

namespace {

using weft::testing::DeckBuilder;
using weft::testing::plugins;

std::string brick(double v0) {
  const double a = 0.01;
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("3e-5,0");
  // A constant step (LCTM curve 9 below the element step, 6.0e-6 s): the brick is crushed in
  // 6 cycles, and with the step free to follow the element (6.04 -> 6.34 us at cycle 2) the
  // central-difference error of the changing step (-1.9e-4 J at cycle 2) had cancelled the
  // unbooked first half step of the bulk viscosity at t^0 (+1.3e-4 J), so the moving brick
  // showed -9e-5 while its first cycle was wrong. At a constant step: moving +1.8e-3 without
  // the first-half-step booking (Solver::Impl::book_first_half_step), -1.3e-4 with it; at
  // rest -1.5e-4 either way. Bound 5e-4.
  d.line("*CONTROL_TIMESTEP").line("0,0,0,0,0,9");
  d.line("*DEFINE_CURVE").line("9").line("0,5e-6").line("1,5e-6");
  d.line("*DATABASE_GLSTAT").line("1e-12");
  d.line("*PART").line("brick").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_ELASTIC").line("1,1000,1e9,0.3");
  d.line("*NODE");
  for (int k = 0; k < 2; ++k)
    for (int c = 0; c < 4; ++c)
      d.fmt("%d,%.17g,%.17g,%.17g", 1 + 4 * k + c, (c == 1 || c == 2) ? a : 0.0, c >= 2 ? a : 0.0, k * a);
  d.line("*ELEMENT_SOLID").line("1,1,1,2,3,4,5,6,7,8");
  d.node_set(1, {1, 2, 3, 4}).line("*BOUNDARY_SPC_SET").line("1,0,1,1,1");
  d.node_set(2, {5, 6, 7, 8});
  d.line("*DEFINE_CURVE").line("7").line("0,1").line("1,1");
  d.line("*LOAD_NODE_SET").line("2,3,7,-100");
  if (v0 != 0.0) d.fmt("*INITIAL_VELOCITY\n2\n0,0,%.10g", v0);
  d.line("*END");
  return d.text();
}

struct Rows {
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  double at(size_t r, const std::string& c) const {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == c) return rows[r][i];
    ADD_FAILURE() << "no column " << c;
    return 0.0;
  }
};

Rows glstat_of(const std::string& deck, const std::string& tag, weft::RunResult& r) {
  const auto run = weft::testing::run_deck(deck, "energy_start_" + tag);
  const auto& dir = run.dir;
  r = run.result;
  Rows g;
  std::ifstream in(dir / "glstat.csv");
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) g.cols.push_back(f);
  while (std::getline(in, line)) {
    std::stringstream rs(line);
    std::vector<double> v;
    for (std::string f; std::getline(rs, f, ',');) v.push_back(std::stod(f));
    g.rows.push_back(v);
  }
  std::filesystem::remove_all(dir);
  return g;
}

}  // namespace

TEST(EnergyStart, row_at_t0_is_the_initial_state_and_a_full_load_from_t0_balances) {
  for (double v0 : {0.0, -5.0}) {
    SCOPED_TRACE("v0 = " + std::to_string(v0));
    weft::RunResult r;
    const Rows g = glstat_of(brick(v0), v0 == 0.0 ? "rest" : "moving", r);
    ASSERT_GT(g.rows.size(), 3u);
    EXPECT_EQ(g.at(0, "cycle"), 0.0);
    const double m_top = 4 * 1000.0 * 1e-6 / 8;  // the top nodes' lumped mass
    EXPECT_NEAR(g.at(0, "kinetic_energy"), 0.5 * m_top * v0 * v0, 1e-15);
    EXPECT_EQ(g.at(0, "external_work"), 0.0);
    EXPECT_EQ(g.at(0, "energy_ratio"), 1.0);
    EXPECT_EQ(g.at(0, "energy_error"), 0.0);
    // The load did work from the first cycle on, and the balance holds for the whole run.
    EXPECT_GT(g.at(1, "external_work"), 0.0);
    EXPECT_LT(std::fabs(r.energy_error), 5e-4) << "largest " << r.energy_error_max;
  }
}
