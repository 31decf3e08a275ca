// Initial penetrations of a penalty contact (contact/initial_penetration.h). LS-DYNA's penalty
// contacts with IGNORE 0 move nodes that start inside their partners onto the surface at t = 0
// and warn; weft pushes them out with the full penalty force and books that work as negative
// sliding energy, so a deck that starts penetrated runs differently: the core warns once per
// contact, from what penalty_surface's force() of t = 0 measured (the gap and contact thickness
// it pushes with).
//
// The deck is test_energy_first_cycle's: two elastic blocks, the upper (2 x 2 x 1 hexahedra,
// nodes 1-18, its bottom nodes 1-9) started 1e-5 m into the lower (3 x 3 x 1, nodes 101-132,
// top nodes 117-132, base held). Two-way surface to surface: surface A's 9 bottom nodes lie
// 1e-5 behind the lower block's top face, and the 4 top nodes of the lower block under the upper
// block's footprint (122 123 126 127) 1e-5 behind its bottom face. Solid faces have contact
// thickness 0. The same deck with the upper block 1e-5 m above the lower one has no warning.
//
// The check reads only: the glstat energies of the penetrated deck are those of the code before
// it (cycles 1 and 2 below, from the run before the check existed; when it was added, the weft
// CLI wrote bitwise identical glstat/sleout/rcforc/matsum files before and after, on 1 and 2
// threads, for both decks).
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
  const auto run = weft::testing::run_deck(blocks(1e-5), "initial_penetration_in");
  ASSERT_EQ(run.result.warnings.size(), 1u);
  const std::string& w = run.result.warnings[0];
  EXPECT_NE(w.find("contact 7 'two blocks' (*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE)"),
            std::string::npos) << w;
  EXPECT_NE(w.find("LS-DYNA with IGNORE 0 would move these nodes to the surface"), std::string::npos) << w;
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

  // The run is the one before the check: kinetic, internal, hourglass, sliding and total
  // energy after cycles 1 and 2 as that code wrote them (%.17g). Equal to 1e-13 here, so that
  // another compiler's rounding passes; a check that moved a node or changed a force by a
  // fraction of the penalty's would not.
  const auto rows = glstat_rows(run.dir);
  std::filesystem::remove_all(run.dir);
  ASSERT_GE(rows.size(), 4u);
  const double before[2][5] = {
      {0.0028985742476248686, 0.0020303298954350698, 3.1198511250893795e-05, -0.0049773051067844628,
       -1.7202452473630628e-05},
      {0.0069180576676650968, 0.0055068047746078957, 0.00030126320780072202, -0.012677155092720851,
       4.8970557352864125e-05}};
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
