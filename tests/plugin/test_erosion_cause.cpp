// A *MAT_PLASTIC_KINEMATIC cube pulled until its effective plastic strain reaches FS: the
// erosion log names the criterion the way MAT_024's FAIL is named ("effective plastic strain",
// then the law's own criterion with FS) and gives the plastic strain it was deleted at. With
// *MAT_ADD_EROSION around the law (a criterion that never triggers) the log must still name
// the law's criterion: the wrapper keeps the inner law's cause code, and a law that recorded
// none was logged as "material failure".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../verification/deck_builder.h"
#include "../verification/run_deck.h"
#include "io/keyword_reader.h"

namespace {

using weft::testing::DeckBuilder;
using weft::testing::plugins;

constexpr double kFs = 0.05;

// mat: the *MAT_ card(s); default MAT_003 with FS.
std::string cube(const std::string& extra_mat, std::string mat = "") {
  if (mat.empty()) {
    char b[120];
    std::snprintf(b, sizeof b, "*MAT_PLASTIC_KINEMATIC\n1,7800,200e9,0.3,300e6,1e9,1.0\n0,0,%g", kFs);
    mat = b;
  }
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("2e-5,");
  d.line("*PART").line("cube").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line(mat);
  if (!extra_mat.empty()) d.line(extra_mat);
  d.brick(1, 1, 1, 0.01, 0.01, 0.01, 1);
  d.node_set(1, {1, 3, 5, 7}).line("*BOUNDARY_SPC_SET").line("1,0,1,0,0");  // x = 0
  d.node_set(2, {1, 2, 5, 6}).line("*BOUNDARY_SPC_SET").line("2,0,0,1,0");  // y = 0
  d.node_set(3, {1, 2, 3, 4}).line("*BOUNDARY_SPC_SET").line("3,0,0,0,1");  // z = 0
  d.node_set(4, {2, 4, 6, 8});
  d.line("*DEFINE_CURVE").line("1").line("0,1").line("1,1");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_SET\n4,1,0,1,100.0");  // 1e4/s: FS after ~5 us
  d.line("*END");
  return d.text();
}

struct Logged {
  std::vector<std::string> criteria;
  std::vector<double> values;
  std::string cause;  // Solver::erosion_cause(1)
  double dt = 0.0;    // the run's step
};

Logged run(const std::string& deck, const std::string& tag) {
  const auto run = weft::testing::run_deck(deck, "erosion_cause_" + tag);
  const auto& dir = run.dir;
  const weft::Solver& s = *run.solver;
  Logged out;
  out.cause = s.erosion_cause(1);
  out.dt = s.dt();
  std::ifstream in(dir / "erosion.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time,cycle,element_id,part_id,criterion,value");
  while (std::getline(in, line)) {
    // time,cycle,element,part,criterion,value: the criterion has no comma here.
    std::vector<std::string> f;
    size_t a = 0;
    for (size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
    f.push_back(line.substr(a));
    EXPECT_EQ(f.size(), 6u) << line;
    if (f.size() != 6) continue;
    out.criteria.push_back(f[4]);
    out.values.push_back(f[5].empty() ? std::nan("") : std::stod(f[5]));
  }
  std::filesystem::remove_all(dir);
  return out;
}

}  // namespace

TEST(ErosionCause, plastic_kinematic_logs_effective_plastic_strain_at_fs_with_its_value) {
  const Logged l = run(cube(""), "mat003");
  ASSERT_EQ(l.criteria.size(), 1u);
  EXPECT_EQ(l.criteria[0], "material plastic_kinematic: effective plastic strain (eps_p >= FS 0.05)");
  // Deleted in the step it crossed FS: at FS or above by less than one step's increment of
  // the plastic strain (the axial rate 1e4/s x dt, 20 % margin for the step's variation).
  EXPECT_GE(l.values[0], kFs);
  EXPECT_LT(l.values[0], kFs + 1.2 * 1e4 * l.dt);
  EXPECT_EQ(l.cause, "effective plastic strain");
}

TEST(ErosionCause, plastic_kinematic_under_add_erosion_keeps_its_own_criterion) {
  // MXPRES 1e15: an *MAT_ADD_EROSION criterion that never triggers.
  const Logged l = run(cube("*MAT_ADD_EROSION\n1,0.0,1e15"), "mat003_add");
  ASSERT_EQ(l.criteria.size(), 1u);
  EXPECT_EQ(l.criteria[0], "material plastic_kinematic: effective plastic strain (eps_p >= FS 0.05)");
  EXPECT_GE(l.values[0], kFs);
  EXPECT_LT(l.values[0], kFs + 1.2 * 1e4 * l.dt);
  EXPECT_EQ(l.cause, "effective plastic strain");
}

// *MAT_ADD_EROSION on MAT_ELASTIC, which declares no failure variable of its own: the log
// must give the value of the wrapper's criterion that erased the element (it gave 'nan'). The
// cube is pulled along x at 1e4/s with its lateral faces free, so its largest principal
// strain is the axial one; MXEPS 0.01 is reached after about 1 us.
TEST(ErosionCause, add_erosion_on_elastic_logs_the_value_of_its_criterion) {
  const Logged l = run(cube("*MAT_ADD_EROSION\n1,0.0\n0,0,0,0.01", "*MAT_ELASTIC\n1,7800,200e9,0.3"),
                       "elastic_mxeps");
  ASSERT_EQ(l.criteria.size(), 1u);
  EXPECT_EQ(l.criteria[0], "material elastic: MXEPS (maximum principal strain)");
  ASSERT_TRUE(std::isfinite(l.values[0])) << "the value field must be the criterion's value";
  // The wrapper's strain is the integral of the rate (the logarithmic strain here): at MXEPS or
  // above by less than one step's increment (rate 1e4/s x dt, 20 % margin for the step).
  EXPECT_GE(l.values[0], 0.01);
  EXPECT_LT(l.values[0], 0.01 + 1.2 * 1e4 * l.dt);
  EXPECT_EQ(l.cause, "MXEPS (maximum principal strain)");
}

// The pressure criterion (MNPRES: erode at p <= MNPRES, a tension) logs the pressure. The
// pull starts at full speed, so the cube's first step is close to uniaxial strain (its sides
// have had no time to contract) and the tension passes MNPRES within that step: the value is
// at MNPRES or beyond by at most one step's pressure increment at the bulk modulus,
// K tr(D) dt with tr(D) <= 1e4/s (20 % margin for the step).
TEST(ErosionCause, add_erosion_pressure_criterion_logs_the_pressure) {
  const double mnpres = -2e8;
  const Logged l = run(cube("*MAT_ADD_EROSION\n1,0.0\n-2e8", "*MAT_ELASTIC\n1,7800,200e9,0.3"),
                       "elastic_mnpres");
  ASSERT_EQ(l.criteria.size(), 1u);
  EXPECT_EQ(l.criteria[0], "material elastic: MNPRES (minimum pressure)");
  ASSERT_TRUE(std::isfinite(l.values[0]));
  EXPECT_LE(l.values[0], mnpres);
  const double bulk = 200e9 / (3.0 * (1.0 - 2.0 * 0.3));
  EXPECT_GT(l.values[0], mnpres - 1.2 * bulk * 1e4 * l.dt);
}
