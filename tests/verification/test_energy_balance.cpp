// The energy check on whole runs (time/energy_check.h): a run whose contact makes energy from a
// model at rest (zero initial energy, where LS-DYNA's ratio prints 1.0) stops, names the
// contact and the part, and leaves glstat with its energy_error column; a run that balances
// does not stop. Plus one run per output directory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "deck_builder.h"
#include "io/keyword_reader.h"
#include "time/solver.h"

using weft::testing::DeckBuilder;
using weft::testing::plugins;
using weft::testing::quiet_run;

namespace {

// Two steel blocks 4 x 4 x 2 mm, nothing moving. The upper one starts `overlap` into the lower
// one (negative: a gap), surface-to-surface penalty contact between them.
std::string stacked_blocks(double overlap, double endtim) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.fmt("*CONTROL_TERMINATION\n%.10g,0", endtim);
  d.line("*DATABASE_GLSTAT").line("1e-7");
  for (int p = 1; p <= 2; ++p) {
    d.line("*PART").fmt("block %d", p).fmt("%d,1,1,0,1", p);
  }
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  d.line("*MAT_ELASTIC").line("1,7800,200e9,0.3");
  d.brick(4, 4, 2, 4e-3, 4e-3, 2e-3, 1, 1, 1, 0, 0, 0);
  d.brick(4, 4, 2, 4e-3, 4e-3, 2e-3, 2, 1001, 1001, 0, 0, 2e-3 - overlap);
  d.line("*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE").line("1,2,3,3").line("0.0,0.0").line("1.0,1.0");
  d.line("*END");
  return d.text();
}

}  // namespace

// Initially penetrating blocks at rest: the penalty pushes them apart, and the work it does is
// booked as negative sliding energy, so the total stays 0 and the ratio 1.0. The error is the
// energy made over the largest energy seen: about 1. The run stops naming the contact.
// IGNORE 0 would move the penetrating nodes onto the surface at t = 0 (nothing pushes then), so
// every node is held in x and y: a constrained node is not moved, and the penalty pushes the
// blocks apart along z as before.
TEST(EnergyBalance, contact_that_sets_a_body_at_rest_in_motion_stops_the_run) {
  const auto dir = std::filesystem::temp_directory_path() / "weft_test_energy_made";
  std::filesystem::remove_all(dir);
  std::string deck = stacked_blocks(0.1e-3, 20e-6);
  {
    DeckBuilder d;
    std::vector<int> all;
    for (int base : {1, 1001})
      for (int k = 0; k < 75; ++k) all.push_back(base + k);  // 5 x 5 x 3 nodes a block
    d.node_set(1, all).line("*BOUNDARY_SPC_SET").line("1,0,1,1,0");
    deck.replace(deck.find("*END"), 4, d.text() + "*END");
  }
  weft::Model model = weft::read_deck_text(deck, "made.k", *plugins());
  weft::RunOptions o;
  o.out_dir = dir.string();
  o.progress = 0;
  weft::Solver solver(model, plugins(), o);
  EXPECT_EQ(solver.energies().total(), 0.0) << "the model starts with no energy at all";
  const auto r = solver.run();
  EXPECT_FALSE(r.initial_moves.empty()) << "the blocks start penetrated";
  for (const auto& m : r.initial_moves) EXPECT_TRUE(m.held) << "node " << m.node;
  ASSERT_EQ(r.status, weft::RunResult::Status::failed) << r.message;
  EXPECT_NE(r.message.find("energy error"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("contact 1 (*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE) made energy"),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("part "), std::string::npos) << r.message;
  EXPECT_GT(std::abs(r.energy_error_max), 0.5);
  EXPECT_LT(r.time, 20e-6) << "stopped before the end";
  // glstat carries the error next to the ratio, and the ratio alone would have said 1.
  std::ifstream g(dir / "glstat.csv");
  std::string header, row, last;
  std::getline(g, header);
  ASSERT_EQ(header.substr(header.rfind(',') + 1), "energy_error") << header;
  while (std::getline(g, row)) last = row;
  ASSERT_FALSE(last.empty());
  std::vector<double> cols;
  for (size_t a = 0, b; a <= last.size(); a = b + 1) {
    b = last.find(',', a);
    if (b == std::string::npos) b = last.size();
    cols.push_back(std::stod(last.substr(a, b - a)));
  }
  EXPECT_DOUBLE_EQ(cols[15], 1.0) << "energy_ratio: the ratio of a model with no initial energy";
  std::filesystem::remove_all(dir);
}

// The same blocks with a gap and the upper one moving down: contact stores and returns energy,
// the error stays small and the run completes.
TEST(EnergyBalance, contact_that_balances_does_not_stop) {
  std::string deck = stacked_blocks(-0.05e-3, 4e-6);
  deck.replace(deck.find("*END"), 4,
               "*INITIAL_VELOCITY_GENERATION\n2,2,0,0,0,-50\n0,0,0,0,0,0\n*END");
  weft::Model model = weft::read_deck_text(deck, "balanced.k", *plugins());
  weft::Solver solver(model, plugins(), quiet_run());
  const auto r = solver.run();
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  EXPECT_LT(r.energy_error_max, 0.02);
  EXPECT_GT(r.energies.sliding, 0.0) << "the contact acted";
}

// A second run on an output directory in use is refused, naming the process that holds it; the
// first run is not disturbed.
TEST(EnergyBalance, second_run_on_a_busy_output_directory_is_refused) {
  const auto dir = std::filesystem::temp_directory_path() / "weft_test_busy_out";
  std::filesystem::remove_all(dir);
  weft::Model model = weft::read_deck_text(stacked_blocks(-0.05e-3, 1e-6), "busy.k", *plugins());
  weft::RunOptions o;
  o.out_dir = dir.string();
  o.progress = 0;
  std::string refused;
  o.on_cycle = [&](const weft::Solver& s) {
    if (s.cycle() != 3) return;
    weft::RunOptions o2 = o;
    o2.on_cycle = nullptr;
    weft::Solver second(model, plugins(), o2);
    try {
      second.run();
    } catch (const std::runtime_error& e) {
      refused = e.what();
    }
  };
  weft::Solver first(model, plugins(), o);
  const auto r = first.run();
  EXPECT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  EXPECT_NE(refused.find("is in use by process"), std::string::npos) << "refusal: '" << refused << "'";
  EXPECT_FALSE(std::filesystem::exists(dir / "weft.lock")) << "the lock outlived the run";
  std::filesystem::remove_all(dir);
}
