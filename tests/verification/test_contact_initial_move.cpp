// LS-DYNA's IGNORE 0 (the default, the only value weft reads) at t = 0: the slave nodes a penalty
// contact finds inside its partner surface are moved onto it, at the contact thickness, before
// the first cycle, and listed (Solver::Impl::move_initial_penetrations, weft::InitialMoves). The
// reference geometry moves with them, so the run starts touching, unstrained, with no energy
// stored or booked. A node held by a constraint is listed and not moved; the penalty pushes it
// (the t = 0 warning of contact/initial_penetration.h names it).
//
// The deck is tests/verification/two_blocks_deck.h: the upper block's bottom nodes 1-9 start
// 1e-5 m inside the lower block (whose top face is z = 0), and the lower block's top nodes 122
// 123 126 127 1e-5 inside the upper one. Pass A (surface A's nodes) moves nodes 1-9 up by
// 1e-5 onto z = 0; on that geometry pass B finds the lower block's nodes touching the upper
// block's bottom face, not inside it: 9 nodes move, 4 do not need to. Before the move, weft
// pushed them all out with the penalty: sliding energy -4.977e-3 J after cycle 1 and
// -1.268e-2 J after cycle 2 (test_contact_initial_penetration's old reference), with the
// blocks flying apart.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/keyword_reader.h"
#include "run_deck.h"
#include "time/run_state.h"
#include "two_blocks_deck.h"

namespace {

using weft::testing::two_blocks_deck;

std::vector<std::vector<double>> glstat(const std::filesystem::path& dir) {
  std::ifstream in(dir / "glstat.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    rows.push_back(v);
  }
  return rows;
}

const weft::RunResult::InitialMove* find(const weft::RunResult& r, int64_t node) {
  for (const auto& m : r.initial_moves)
    if (m.node == node) return &m;
  return nullptr;
}

}  // namespace

TEST(ContactInitialMove, penetrating_nodes_are_moved_onto_the_surface_and_listed) {
  const double depth = 1e-5;
  auto run = weft::testing::run_deck(two_blocks_deck(depth, 0.0, "7,two blocks"), "initial_move");
  const auto rows = glstat(run.dir);
  std::filesystem::remove_all(run.dir);
  const weft::RunResult& r = run.result;
  // The list: nodes 1-9 of contact 7, each moved by the depth along +z (out of the lower block).
  ASSERT_EQ(r.initial_moves.size(), 9u);
  for (int64_t id = 1; id <= 9; ++id) {
    const auto* m = find(r, id);
    ASSERT_NE(m, nullptr) << "node " << id;
    EXPECT_EQ(m->contact, 7);
    EXPECT_FALSE(m->held);
    EXPECT_NEAR(m->distance, depth, 1e-9 * depth) << "node " << id;
    EXPECT_NEAR(m->d[2], depth, 1e-9 * depth) << "node " << id;
    EXPECT_NEAR(m->d[0], 0.0, 1e-9 * depth);
    EXPECT_NEAR(m->d[1], 0.0, 1e-9 * depth);
  }
  // One warning, the IGNORE 0 list (nothing is left penetrated for the t = 0 warning).
  ASSERT_EQ(r.warnings.size(), 1u);
  const std::string& w = r.warnings[0];
  EXPECT_NE(w.find("contact 7 'two blocks' (*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE), IGNORE 0: 9 "
                   "initially penetrating slave nodes moved onto the contact surface at t = 0"),
            std::string::npos) << w;
  EXPECT_NE(w.find("\n  node 1 moved 1e-05"), std::string::npos) << w;
  EXPECT_NE(w.find("\n  node 9 moved 1e-05"), std::string::npos) << w;
  EXPECT_EQ(w.find("node 122"), std::string::npos) << w;
  EXPECT_EQ(w.find("starts penetrated"), std::string::npos) << w;
  // After the move the gap is the contact thickness (0 for solid faces): the bottom nodes sit
  // on z = 0 within 1e-9 of the depth. Nothing pushes, so at the end they are still there.
  const auto& x = run.solver->x();
  for (int64_t id = 1; id <= 9; ++id) {
    const int64_t i = run.solver->node_index(id);
    EXPECT_NEAR(x[3 * i + 2], 0.0, 1e-9 * depth) << "node " << id;
  }
  // No energy anywhere: after cycles 1 and 2 the sliding energy is 0 (the push-out booked
  // -4.977e-3 and -1.268e-2 J), and the blocks stay at rest.
  ASSERT_GE(rows.size(), 3u);
  for (int c = 1; c <= 2; ++c) {
    EXPECT_EQ(rows[c][1], c);
    EXPECT_LT(std::fabs(rows[c][6]), 1e-9 * 4.977e-3) << "sliding energy, cycle " << c;
    EXPECT_LT(std::fabs(rows[c][3]), 1e-9 * 2.9e-3) << "kinetic energy, cycle " << c;
    EXPECT_LT(std::fabs(rows[c][4]), 1e-9 * 2.0e-3) << "internal energy, cycle " << c;
  }
  EXPECT_LT(std::fabs(r.energies.sliding), 1e-9 * 1.268e-2);
  EXPECT_LT(r.energies.kinetic, 1e-12);
}

TEST(ContactInitialMove, a_node_held_by_an_spc_is_listed_and_not_moved) {
  // Node 5 (the middle of the upper block's bottom) held in x: IGNORE 0 leaves it 1e-5 deep.
  const double depth = 1e-5;
  const std::string deck = weft::testing::hold_xy(two_blocks_deck(depth, 0.0, "7,two blocks"), {5});
  auto run = weft::testing::run_deck(deck, "initial_move_held");
  std::filesystem::remove_all(run.dir);
  const weft::RunResult& r = run.result;
  const auto* m5 = find(r, 5);
  ASSERT_NE(m5, nullptr);
  EXPECT_TRUE(m5->held);
  EXPECT_EQ(m5->why, "SPC or *NODE TC");
  EXPECT_EQ(m5->distance, 0.0);
  EXPECT_NEAR(m5->depth, depth, 1e-9 * depth);
  for (int64_t id : {1, 2, 3, 4, 6, 7, 8, 9}) {
    const auto* m = find(r, id);
    ASSERT_NE(m, nullptr) << "node " << id;
    EXPECT_FALSE(m->held) << "node " << id;
    EXPECT_NEAR(m->distance, depth, 1e-9 * depth) << "node " << id;
  }
  // The list says so, and the t = 0 warning of what is left names node 5 at its full depth:
  // it was not moved, the penalty pushes it.
  std::string all;
  for (const auto& w : r.warnings) all += w + "\n";
  EXPECT_NE(all.find("\n  node 5 penetrating 1e-05 not moved: held (SPC or *NODE TC)"), std::string::npos) << all;
  EXPECT_NE(all.find("1 held by a constraint and not moved"), std::string::npos) << all;
  // Still dented by node 5, the upper block's bottom face has the lower block's top nodes
  // 122 123 126 127 (under the middle of its four segments) inside it by a quarter of the
  // depth: pass B moves them down by that, so node 5 is left 3/4 of the depth deep.
  for (int64_t id : {122, 123, 126, 127}) {
    const auto* m = find(r, id);
    ASSERT_NE(m, nullptr) << "node " << id;
    EXPECT_FALSE(m->held);
    EXPECT_NEAR(m->distance, 0.25 * depth, 1e-3 * depth) << "node " << id;
    EXPECT_LT(m->d[2], 0.0) << "node " << id;
  }
  EXPECT_EQ(r.initial_moves.size(), 13u);
  EXPECT_NE(all.find("1 slave node of surface A inside surface B, the deepest node 5 by 7.5"),
            std::string::npos) << all;
  EXPECT_NE(all.find("these it did not move (held by a constraint"), std::string::npos) << all;
  EXPECT_LT(r.energies.sliding, 0.0) << "the penalty pushes the held node out";
}

TEST(ContactInitialMove, blocks_that_do_not_start_penetrated_move_nothing) {
  auto run = weft::testing::run_deck(two_blocks_deck(-1e-5, 0.0, "7,two blocks"), "initial_move_none");
  std::filesystem::remove_all(run.dir);
  EXPECT_TRUE(run.result.initial_moves.empty());
  EXPECT_TRUE(run.result.warnings.empty()) << run.result.warnings[0];
}

// A restart does not move again: the state carries the moved geometry (x and x0), and a run
// restored from a state taken after its first cycle goes on bitwise as the uninterrupted run
// (restore_state makes the contact surfaces again from the moved reference geometry: with the
// deck's, their stiffness differed and so did the run, in the last bits).
// Node 5 held, so the penalty acts on the held node and the restart has something to carry.
TEST(ContactInitialMove, a_restart_does_not_move_again_and_goes_on_bitwise) {
  const std::string deck = weft::testing::hold_xy(two_blocks_deck(1e-5, 0.0, "7,two blocks"), {5});
  weft::Model model = weft::read_deck_text(deck, "initial_move_restart.k", *weft::testing::plugins());
  weft::Solver whole(model, weft::testing::plugins(), weft::testing::quiet_run());
  const weft::RunResult rw = whole.run();
  ASSERT_EQ(rw.status, weft::RunResult::Status::completed) << rw.message;
  EXPECT_EQ(rw.initial_moves.size(), 13u);
  weft::RunState mid;
  {
    auto o = weft::testing::quiet_run();
    o.on_cycle = [&](const weft::Solver& s) {
      if (s.cycle() == 5) mid = s.take_state();
    };
    weft::Solver first(model, weft::testing::plugins(), o);
    ASSERT_EQ(first.run().status, weft::RunResult::Status::completed);
  }
  ASSERT_EQ(mid.cycle, 5);
  weft::Solver second(model, weft::testing::plugins(), weft::testing::quiet_run());
  second.restore_state(mid);
  const weft::RunResult r2 = second.run();
  ASSERT_EQ(r2.status, weft::RunResult::Status::completed) << r2.message;
  EXPECT_TRUE(r2.initial_moves.empty());
  for (const auto& w : r2.warnings) EXPECT_EQ(w.find("IGNORE 0"), std::string::npos) << w;
  ASSERT_EQ(whole.x().size(), second.x().size());
  for (size_t j = 0; j < whole.x().size(); ++j) ASSERT_EQ(whole.x()[j], second.x()[j]) << j;
  EXPECT_EQ(whole.energies().sliding, second.energies().sliding);
  EXPECT_EQ(whole.energies().kinetic, second.energies().kinetic);
}
