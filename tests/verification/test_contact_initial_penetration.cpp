// Initial penetrations of a penalty contact that are left at the first force of t = 0
// (contact/initial_penetration.h). LS-DYNA's penalty contacts with IGNORE 0 move nodes that
// start inside their partners onto the surface at t = 0 and warn; so does weft
// (test_contact_initial_move.cpp), except for nodes a constraint holds: those the penalty pushes
// out with its full force and books that work as negative sliding energy, so such a deck runs
// differently and the core warns once per contact, from what penalty_surface's force() of t = 0
// measured (the gap and contact thickness it pushes with).
//
// The deck is test_energy_first_cycle's: two elastic blocks, the upper (2 x 2 x 1 hexahedra,
// nodes 1-18, its bottom nodes 1-9) started 1e-5 m into the lower (3 x 3 x 1, nodes 101-132,
// top nodes 117-132, base held). Two-way surface to surface: surface A's 9 bottom nodes lie
// 1e-5 behind the lower block's top face, and the 4 top nodes of the lower block under the upper
// block's footprint (122 123 126 127) 1e-5 behind its bottom face. Those 13 nodes are held in x
// and y (z free), so IGNORE 0 moves none of them and the penalty pushes all 13 along z. Solid
// faces have contact thickness 0. The same deck with the upper block 1e-5 m above the lower one
// has no warning.
//
// The check reads only, and so does the IGNORE 0 request where it moves nothing: the glstat
// energies of the held deck are those of the code before the moves existed (cycles 1 and 2
// below, from main at 65058fa, whose check had been shown to read only: bitwise identical
// glstat/sleout/rcforc/matsum before and after it, on 1 and 2 threads).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "deck_builder.h"
#include "run_deck.h"
#include "two_blocks_deck.h"

namespace {

// The upper block's bottom at z = -gap below the lower block's top (gap < 0: above it).
std::string blocks(double gap) { return weft::testing::two_blocks_deck(gap, 0.0, "7,two blocks"); }
// The same with the penetrating nodes held in x and y: IGNORE 0 leaves them to the penalty.
std::string held_blocks(double gap) {
  return weft::testing::hold_xy(blocks(gap), weft::testing::two_blocks_penetrating_nodes());
}

std::vector<std::string> glstat_rows(const std::filesystem::path& dir) {
  std::ifstream in(dir / "glstat.csv");
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(line);
  return rows;
}

struct SideSeen {
  int count = 0;
  long node = 0;
  double depth = 0.0;
};

// "<n> slave nodes of <who> inside ..., the deepest node <id> by <depth>"
bool side_of(const std::string& w, const std::string& who, SideSeen& s) {
  // Appended in parts: GCC 12 warns falsely (-Wrestrict) on "..." + std::string.
  std::string pattern = "([0-9]+) slave nodes? of ";
  pattern += who;
  pattern += " inside [^,]*, the deepest node ([0-9]+) by ([-+0-9.eE]+)";
  const std::regex re(pattern);
  std::smatch m;
  if (!std::regex_search(w, m, re)) return false;
  s.count = std::stoi(m[1]);
  s.node = std::stol(m[2]);
  s.depth = std::stod(m[3]);
  return true;
}

}  // namespace

TEST(ContactInitialPenetration, a_deck_that_starts_penetrated_gets_one_warning_with_count_and_depth) {
  const auto run = weft::testing::run_deck(held_blocks(1e-5), "initial_penetration_in");
  // The IGNORE 0 list first (13 held, none moved), then the warning of what the penalty pushes.
  ASSERT_EQ(run.result.warnings.size(), 2u);
  EXPECT_EQ(run.result.initial_moves.size(), 13u);
  for (const auto& m : run.result.initial_moves) EXPECT_TRUE(m.held) << "node " << m.node;
  EXPECT_NE(run.result.warnings[0].find("13 held by a constraint and not moved"), std::string::npos)
      << run.result.warnings[0];
  const std::string& w = run.result.warnings[1];
  EXPECT_NE(w.find("contact 7 'two blocks' (*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE) starts penetrated"),
            std::string::npos) << w;
  EXPECT_NE(w.find("LS-DYNA with IGNORE 0 would move these nodes to the surface"), std::string::npos) << w;
  EXPECT_NE(w.find("these it did not move (held by a constraint"), std::string::npos) << w;
  EXPECT_NE(w.find("books that work as negative sliding energy"), std::string::npos) << w;
  SideSeen a, b;
  ASSERT_TRUE(side_of(w, "surface A", a)) << w;
  EXPECT_EQ(a.count, 9);  // the upper block's bottom nodes
  EXPECT_GE(a.node, 1);
  EXPECT_LE(a.node, 9);
  EXPECT_NEAR(a.depth, 1e-5, 1e-9 * 1e-5);
  ASSERT_TRUE(side_of(w, "surface B", b)) << w;
  EXPECT_EQ(b.count, 4);  // the lower block's top nodes under the upper block
  EXPECT_TRUE(b.node == 122 || b.node == 123 || b.node == 126 || b.node == 127) << b.node;
  EXPECT_NEAR(b.depth, 1e-5, 1e-9 * 1e-5);
  EXPECT_NE(w.find("(contact thickness 0: solid faces)"), std::string::npos) << w;
  EXPECT_NE(w.find("(a solid face)"), std::string::npos) << w;

  // The run is the one before the moves: kinetic, internal, hourglass, sliding and total
  // energy after cycles 1 and 2 as that code wrote them (%.17g). Equal to 1e-13 here, so that
  // another compiler's rounding passes; a request or check that moved a node or changed a force
  // by a fraction of the penalty's would not.
  const auto rows = glstat_rows(run.dir);
  std::filesystem::remove_all(run.dir);
  ASSERT_GE(rows.size(), 4u);
  const double before[2][5] = {
      {0.0028715132138240861, 0.0027709959070284845, 4.2823782395724522e-05, -0.0056967400000481625,
       -1.1407096799867338e-05},
      {0.0068398233507025764, 0.005782015404121558, 0.00041448886944689102, -0.012981013149339544,
       5.5314474931480312e-05}};
  for (int r = 0; r < 2; ++r) {
    std::vector<double> v;
    std::stringstream ss(rows[2 + r]);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::stod(f));
    ASSERT_GE(v.size(), 15u);
    EXPECT_EQ(v[1], r + 1.0);  // cycle
    const double now[5] = {v[3], v[4], v[5], v[6], v[14]};
    for (int c = 0; c < 5; ++c)
      EXPECT_NEAR(now[c], before[r][c], 1e-13 * 0.0127) << "cycle " << r + 1 << ", energy " << c;
  }
}

TEST(ContactInitialPenetration, blocks_apart_by_more_than_the_contact_thickness_get_none) {
  const auto run = weft::testing::run_deck(blocks(-1e-5), "initial_penetration_out");
  std::filesystem::remove_all(run.dir);
  EXPECT_TRUE(run.result.warnings.empty()) << run.result.warnings[0];
}
