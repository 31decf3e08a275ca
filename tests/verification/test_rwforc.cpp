// rwforc.csv: the force history of each rigid wall (time/wall_forces.h).
//
// A 2 x 2 x 2 elastic block is thrown at a wall and bounces off. The wall force written every
// cycle (DT far below the step), integrated over time with the trapezoid rule, must equal the
// change of the block's momentum (matsum.csv, the same rows), component by component. The
// stonewall acts as a velocity kick I at t^n over the step dt_avg = (t^{n+1} - t^{n-1}) / 2, and
// the trapezoid rule over every cycle's row weights the force at t^n by exactly that dt_avg, so
// the two agree to round-off: tolerance 1e-9 of the momentum change (what is left is the
// %.17g text and the sum of ~100 terms). The rebound also has to be a real one: the momentum
// change lies between m v0 (the block stopped) and 2 m v0 (an elastic bounce).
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
#include "model/input_error.h"

namespace {

using weft::testing::DeckBuilder;
using weft::testing::plugins;

struct Csv {
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  size_t col(const std::string& n) const {
    for (size_t i = 0; i < cols.size(); ++i)
      if (cols[i] == n) return i;
    ADD_FAILURE() << "no column " << n;
    return 0;
  }
};

Csv read_csv(const std::filesystem::path& path) {
  Csv c;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line;
  if (!std::getline(in, line)) return c;
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) c.cols.push_back(f);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::vector<double> v;
    for (std::string f; std::getline(r, f, ',');) v.push_back(std::stod(f));
    EXPECT_EQ(v.size(), c.cols.size()) << path << ": " << line;
    c.rows.push_back(v);
  }
  return c;
}

constexpr double kA = 0.01, kRho = 1000.0, kV0 = 2.0;

// The block (side kA, centred on x = y = 0, its base at z = z0) moving at (vx, 0, -kV0).
DeckBuilder block(double z0, double vx) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.line("*PART").line("block").line("1,1,1,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  d.fmt("*MAT_ELASTIC\n1,%.10g,1e7,0.3", kRho);
  d.brick(2, 2, 2, kA, kA, kA, 1, 1, 1, -0.5 * kA, -0.5 * kA, z0);
  d.line("*CONTROL_TERMINATION").line("3e-3,0");
  d.fmt("*INITIAL_VELOCITY_GENERATION\n0,2,0,%.10g,0,%.10g\n0,0,0,0,0,0", vx, -kV0);
  // Every cycle: the step is ~4e-5 s.
  d.line("*DATABASE_MATSUM").line("1e-9");
  d.line("*DATABASE_RWFORC").line("1e-9,1");
  return d;
}

struct Integral {
  double impulse[4] = {0, 0, 0, 0};  // normal, x, y, z: trapezoid of the force over time
  double dp[3] = {0, 0, 0};          // momentum change of the block
  double peak_normal = 0.0;
  size_t rows = 0;
};

Integral run_and_integrate(const std::string& deck, const std::string& name, int wall) {
  const auto run = weft::testing::run_deck(deck, "rwforc_" + name);
  const auto& dir = run.dir;
  Integral in;
  const Csv rw = read_csv(dir / "rwforc.csv");
  const Csv ms = read_csv(dir / "matsum.csv");
  std::vector<double> t;
  std::vector<std::array<double, 4>> f;
  for (const auto& row : rw.rows) {
    if (static_cast<int>(row[rw.col("wall")]) != wall) continue;
    t.push_back(row[rw.col("time")]);
    f.push_back({row[rw.col("normal_force")], row[rw.col("x_force")], row[rw.col("y_force")],
                 row[rw.col("z_force")]});
    in.peak_normal = std::max(in.peak_normal, f.back()[0]);
  }
  in.rows = t.size();
  for (size_t i = 1; i < t.size(); ++i)
    for (int k = 0; k < 4; ++k) in.impulse[k] += 0.5 * (f[i][k] + f[i - 1][k]) * (t[i] - t[i - 1]);
  EXPECT_FALSE(ms.rows.empty());
  if (!ms.rows.empty()) {
    const char* mom[3] = {"x_momentum", "y_momentum", "z_momentum"};
    for (int k = 0; k < 3; ++k) in.dp[k] = ms.rows.back()[ms.col(mom[k])] - ms.rows.front()[ms.col(mom[k])];
    EXPECT_EQ(ms.rows.size(), t.size()) << "matsum and rwforc rows at the same times";
  }
  // The first and last rows carry no force (the block is in the air): the trapezoid then
  // weights every force by its own step (see the file comment).
  if (!f.empty()) {
    EXPECT_EQ(f.front()[0], 0.0);
    EXPECT_EQ(f.back()[0], 0.0) << "the run must end after the block has left the wall";
  }
  std::filesystem::remove_all(dir);
  return in;
}

}  // namespace

TEST(Rwforc, planar_wall_force_integrates_to_the_block_momentum_change) {
  DeckBuilder d = block(0.001, 0.0);
  d.line("*RIGIDWALL_PLANAR").line("0").line("0,0,0,0,0,1,0");
  d.line("*END");
  const Integral in = run_and_integrate(d.text(), "planar", 1);
  ASSERT_GT(in.rows, 20u);
  const double m = kRho * kA * kA * kA;
  const double dpz = in.dp[2];
  EXPECT_GT(dpz, 1.05 * m * kV0) << "the block must bounce";
  EXPECT_LT(dpz, 2.0 * m * kV0 * (1 + 1e-9));
  EXPECT_NEAR(in.impulse[3], dpz, 1e-9 * dpz);
  EXPECT_NEAR(in.impulse[0], dpz, 1e-9 * dpz) << "normal +z: the normal force is the z force";
  EXPECT_NEAR(in.impulse[1], 0.0, 1e-12 * dpz);
  EXPECT_NEAR(in.impulse[2], 0.0, 1e-12 * dpz);
  EXPECT_GT(in.peak_normal, 0.0) << "force on the block, pushing it out of the wall";
}

// A tilted geometric flat wall with friction and a block sliding along it: the resultant has
// a tangential (friction) part, and every component integrates to the momentum change; the
// normal force integrates to the momentum change along the wall normal.
TEST(Rwforc, geometric_flat_wall_with_friction_integrates_every_component) {
  DeckBuilder d = block(0.002, 1.0);
  // Normal (0.2, 0, 1)/|.|: the tail at the origin, below the block's corner (x = -a/2,
  // z = 0.002 is 0.001 above the plane z = -0.2 x ... the lowest corner is at x = -a/2).
  d.line("*RIGIDWALL_GEOMETRIC_FLAT").line("0,0,0").line("0,0,0,0.2,0,1,0.3").line("0,1,0,0,0");
  d.line("*END");
  const Integral in = run_and_integrate(d.text(), "flat", 1);
  ASSERT_GT(in.rows, 20u);
  double dpmag = std::sqrt(in.dp[0] * in.dp[0] + in.dp[1] * in.dp[1] + in.dp[2] * in.dp[2]);
  ASSERT_GT(dpmag, 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(in.impulse[1 + k], in.dp[k], 1e-9 * dpmag) << "axis " << k;
  const double nl = std::sqrt(1.04);
  const double dpn = (0.2 * in.dp[0] + in.dp[2]) / nl;
  EXPECT_NEAR(in.impulse[0], dpn, 1e-9 * dpmag);
  // Friction takes x momentum (the block slides towards +x, the wall's tangential force
  // points to -x along the plane): the tangential impulse is not zero.
  const double dpt = (in.dp[0] - 0.2 * in.dp[2]) / nl;
  EXPECT_LT(dpt, -1e-3 * dpmag) << "friction must slow the sliding";
}

// Planar walls first, then geometric ones: two walls, each with its own rows.
TEST(Rwforc, walls_are_numbered_planar_then_geometric) {
  DeckBuilder d = block(0.001, 0.0);
  // A geometric sphere far away (wall 2, never touched) after a planar wall (wall 1).
  d.line("*RIGIDWALL_GEOMETRIC_SPHERE").line("0,0,0").line("1,1,1,1,1,2,0").line("0.01");
  d.line("*RIGIDWALL_PLANAR").line("0").line("0,0,0,0,0,1,0");
  d.line("*END");
  const Integral w1 = run_and_integrate(d.text(), "two1", 1);
  const Integral w2 = run_and_integrate(d.text(), "two2", 2);
  EXPECT_GT(w1.impulse[0], 0.0);
  EXPECT_EQ(w2.impulse[0], 0.0);
  EXPECT_EQ(w1.rows, w2.rows);
}

namespace {
std::string errors_of(const std::string& card) {
  DeckBuilder d = block(0.001, 0.0);
  d.line("*RIGIDWALL_PLANAR").line("0").line("0,0,0,0,0,1,0");
  std::string text = d.text();
  // Replace the RWFORC card of block() by `card`.
  const std::string mine = "*DATABASE_RWFORC\n1e-9,1\n";
  text.replace(text.find(mine), mine.size(), "*DATABASE_RWFORC\n" + card + "\n");
  try {
    weft::read_deck_text(text + "*END\n", "rw.k", *plugins());
  } catch (const weft::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Rwforc, keyword_reads_dt_and_refuses_binout_only_and_curves) {
  EXPECT_EQ(errors_of("2e-5,1"), "");
  EXPECT_EQ(errors_of("2e-5"), "");
  EXPECT_EQ(errors_of("2e-5,3"), "") << "BINARY 3: the CSV with a warning";
  const std::string bin2 = errors_of("2e-5,2");
  EXPECT_NE(bin2.find("rw.k:"), std::string::npos) << bin2;
  EXPECT_NE(bin2.find("BINARY = 2"), std::string::npos) << bin2;
  const std::string lcur = errors_of("2e-5,1,7");
  EXPECT_NE(lcur.find("LCUR"), std::string::npos) << lcur;
  const std::string neg = errors_of("-1.0,1");
  EXPECT_NE(neg.find("DT = -1.0 must be >= 0"), std::string::npos) << neg;
  const std::string bad = errors_of("1e-5,5");
  EXPECT_NE(bad.find("BINARY = 5"), std::string::npos) << bad;
  DeckBuilder d = block(0.001, 0.0);
  d.line("*END");
  const weft::Model m = weft::read_deck_text(d.text(), "rw.k", *plugins());
  EXPECT_EQ(m.output.rwforc_dt, 1e-9);
}
