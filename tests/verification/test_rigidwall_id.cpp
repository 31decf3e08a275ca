// The _ID option of *RIGIDWALL_PLANAR and *RIGIDWALL_GEOMETRIC_* (model/wall_ids.h): the ID
// names the wall in rwforc.csv and in messages (with its HEADING), in free and fixed format;
// walls without _ID keep their input number; ids that clash are refused naming both cards.
// Fails if the ID line is skipped (rwforc would say 1 and 2), if the heading is lost, or if a
// duplicate runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "deck_builder.h"
#include "run_deck.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "time/solver.h"

namespace {

using weft::testing::DeckBuilder;
using weft::testing::plugins;

constexpr double kA = 0.01;

// A 2 x 2 x 2 elastic block (side kA, base at z = 0.001) falling at 2 m/s onto the plane z = 0.
DeckBuilder falling_block(bool rigid = false) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.line("*PART").line("block").line("1,1,1,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  if (rigid)
    d.line("*MAT_RIGID").line("1,1000,1e7,0.3");
  else
    d.line("*MAT_ELASTIC").line("1,1000,1e7,0.3");
  d.brick(2, 2, 2, kA, kA, kA, 1, 1, 1, -0.5 * kA, -0.5 * kA, 0.001);
  d.line("*CONTROL_TERMINATION").line("1e-3,0");
  if (rigid) d.line("*CONTROL_TIMESTEP").line("1e-5,0.9");
  d.line("*INITIAL_VELOCITY_GENERATION").line("0,2,0,0,0,-2").line("0,0,0,0,0,0");
  d.line("*DATABASE_RWFORC").line("1e-5,1");
  return d;
}

// Ids in the wall column of rwforc.csv, and the largest normal force of each.
std::map<int, double> run_walls(const DeckBuilder& d, const std::string& name) {
  const auto run = weft::testing::run_deck(d.text() + "*END\n", "rwid_" + name);
  const auto& dir = run.dir;
  std::map<int, double> peak;
  std::ifstream in(dir / "rwforc.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time,wall,normal_force,x_force,y_force,z_force");
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[3];
    for (auto& x : f) std::getline(ss, x, ',');
    const int w = std::stoi(f[1]);
    peak[w] = std::max(peak[w], std::stod(f[2]));
  }
  std::filesystem::remove_all(dir);
  return peak;
}

// The error text of setting up the solver on deck d ("" if it sets up).
std::string setup_error(const DeckBuilder& d, const std::string& name) {
  try {
    weft::Model model = weft::read_deck_text(d.text() + "*END\n", name, *plugins());
    weft::RunOptions o;
    o.write_files = false;
    o.progress = 0;
    weft::Solver s(model, plugins(), o);
  } catch (const weft::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Free format: planar wall ID 7 (its heading has a comma), then in the geometric order a flat
// wall without _ID far below (input number 2: the planar walls count first) and a far sphere
// ID 3. The rows carry 7, 2 and 3; wall 7 takes the block.
TEST(RigidWallId, ids_name_the_walls_in_rwforc) {
  DeckBuilder d = falling_block();
  d.line("*RIGIDWALL_GEOMETRIC_FLAT").line("0,0,0").line("0,0,-1,0,0,1,0").line("1,0,0,0,0");
  d.line("*RIGIDWALL_PLANAR_ID").line("7,floor, steel").line("0").line("0,0,0,0,0,1,0");
  d.line("*RIGIDWALL_GEOMETRIC_SPHERE_ID").line("3,far ball").line("0,0,0").line("1,1,1,1,1,2,0").line("0.01");
  const auto peak = run_walls(d, "free");
  std::set<int> ids;
  for (const auto& [w, f] : peak) ids.insert(w);
  EXPECT_EQ(ids, (std::set<int>{2, 3, 7}));
  EXPECT_GT(peak.at(7), 0.0);
  EXPECT_EQ(peak.at(3), 0.0);
  EXPECT_EQ(peak.at(2), 0.0);
}

// Fixed format: ID in columns 1-10, HEADING in 11-80; the heading shows in a message about the
// wall (a stonewall on a rigid body's nodes is refused, naming the wall).
TEST(RigidWallId, fixed_format_id_and_heading_in_messages) {
  DeckBuilder d = falling_block(true);
  d.line("*RIGIDWALL_PLANAR_ID").line("        12  base plate").line("0").line("0,0,0,0,0,1,0");
  const std::string m = setup_error(d, "fixed.k");
  EXPECT_NE(m.find("wall 12 'base plate'"), std::string::npos) << m;
  EXPECT_NE(m.find("*RIGIDWALL_PLANAR"), std::string::npos) << m;
}

TEST(RigidWallId, duplicate_and_missing_ids_refused) {
  {
    DeckBuilder d = falling_block();
    d.line("*RIGIDWALL_PLANAR_ID").line("5,a").line("0").line("0,0,0,0,0,1,0");
    d.line("*RIGIDWALL_GEOMETRIC_FLAT_ID").line("5,b").line("0,0,0").line("0,0,-1,0,0,1,0").line("1,0,0,0,0");
    const std::string m = setup_error(d, "dup.k");
    EXPECT_NE(m.find("rigid wall id 5 is also that of the ID of *RIGIDWALL_PLANAR at dup.k:"), std::string::npos) << m;
  }
  {
    // A wall without _ID is wall 1 by its place; a later ID 1 clashes with it.
    DeckBuilder d = falling_block();
    d.line("*RIGIDWALL_PLANAR").line("0").line("0,0,0,0,0,1,0");
    d.line("*RIGIDWALL_PLANAR_ID").line("1,b").line("0").line("0,0,-1,0,0,1,0");
    const std::string m = setup_error(d, "dup2.k");
    EXPECT_NE(m.find("(no _ID: numbered 1 by its place in the input)"), std::string::npos) << m;
  }
  {
    DeckBuilder d = falling_block();
    d.line("*RIGIDWALL_PLANAR_ID").line("0,nameless").line("0").line("0,0,0,0,0,1,0");
    EXPECT_NE(setup_error(d, "zero.k").find("ID = 0: a wall id > 0 is required with _ID"), std::string::npos);
  }
  {
    DeckBuilder d = falling_block();
    d.line("*RIGIDWALL_GEOMETRIC_FLAT_ID").line("-2").line("0,0,0").line("0,0,-1,0,0,1,0").line("1,0,0,0,0");
    EXPECT_NE(setup_error(d, "neg.k").find("ID = -2: a wall id > 0 is required with _ID"), std::string::npos);
  }
  // An _ID line with nothing after it names a wall that is not there: refused, not dropped.
  {
    DeckBuilder d = falling_block();
    d.line("*RIGIDWALL_PLANAR_ID").line("8,lonely");
    EXPECT_NE(setup_error(d, "lone.k").find("the ID line of wall 8 is not followed by its cards"), std::string::npos)
        << setup_error(d, "lone.k");
    DeckBuilder g = falling_block();
    g.line("*RIGIDWALL_GEOMETRIC_SPHERE_ID").line("9,lonely");
    EXPECT_NE(setup_error(g, "lone2.k").find("the ID line of wall 9 is not followed by its cards"), std::string::npos)
        << setup_error(g, "lone2.k");
  }
  // The accepted twin: distinct ids set up.
  DeckBuilder d = falling_block();
  d.line("*RIGIDWALL_PLANAR_ID").line("5,a").line("0").line("0,0,0,0,0,1,0");
  d.line("*RIGIDWALL_GEOMETRIC_FLAT_ID").line("6,b").line("0,0,0").line("0,0,-1,0,0,1,0").line("1,0,0,0,0");
  EXPECT_EQ(setup_error(d, "ok.k"), "");
}
