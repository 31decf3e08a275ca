// The "temperature" a material law declares in its state is written to d3plot.h5 / .xdmf as a
// cell field (io/state_fields.h), read back here with the HDF5 C API.
//
// One *MAT_JOHNSON_COOK cube (A = 90 MPa, B = 0: perfectly plastic; C = 0: no rate effect;
// TM = 1e5 K with M = 5: thermal softening below 1e-20) is crushed uniaxially to 20 % strain.
// Adiabatic heating by all of the plastic work (MAT_015: chi = 1) gives
//   T = TR + chi W_p / (RO CP),  W_p = A eps_p   (per unit volume, flow stress constant)
// checked at every state against the state's own eps_p (1e-9: the closed form is what the law
// integrates, step by step, with a constant flow stress); and eps_p itself against the crush of
// the box, |ln(L/L0)| - A/E (the plastic part of a uniaxial log strain, 2 %: the cube's elastic
// strain and the first cycles of the prescribed motion), so that W_p is the work the
// deformation did, not only a number the law wrote. A second, elastic cube in the same solid
// family declares no temperature and must read NaN.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../verification/deck_builder.h"
#include "../verification/run_deck.h"
#include "io/keyword_reader.h"

namespace {

using weft::testing::DeckBuilder;
using weft::testing::plugins;

constexpr double kRho = 8960.0, kG = 4.6e10, kA = 9.0e7, kCp = 383.0, kTr = 294.0;
constexpr double kEndTime = 2e-4, kVx = -10.0, kL = 0.01;

std::string deck() {
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").fmt("%g,", kEndTime);
  d.line("*DATABASE_BINARY_D3PLOT").line("2e-5");
  d.line("*PART").line("jc cube").line("1,1,1,1");
  d.line("*PART").line("elastic cube").line("2,1,2");
  d.line("*SECTION_SOLID").line("1,1");
  d.fmt("*MAT_JOHNSON_COOK\n1,%g,%g\n%g,0,1,0,5,1e5,%g,1\n%g,-1e9,1", kRho, kG, kA, kTr, kCp);
  d.line("*EOS_GRUNEISEN\n1,3940,1.49,0,0,2.02,0.47,0");
  d.line("*MAT_ELASTIC\n2,7800,2e11,0.3");
  d.brick(1, 1, 1, kL, kL, kL, 1);
  d.brick(1, 1, 1, kL, kL, kL, 2, 101, 2, 0.0, 0.0, 0.05);
  d.node_set(1, {1, 3, 5, 7}).line("*BOUNDARY_SPC_SET").line("1,0,1,0,0");  // x = 0
  d.node_set(2, {1, 2, 5, 6}).line("*BOUNDARY_SPC_SET").line("2,0,0,1,0");  // y = 0
  d.node_set(3, {1, 2, 3, 4}).line("*BOUNDARY_SPC_SET").line("3,0,0,0,1");  // z = 0
  d.node_set(4, {2, 4, 6, 8});
  d.line("*DEFINE_CURVE").line("1").line("0,1").line("1,1");
  d.fmt("*BOUNDARY_PRESCRIBED_MOTION_SET\n4,1,0,1,%.17g", kVx);
  d.line("*END");
  return d.text();
}

std::vector<double> read_doubles(hid_t file, const std::string& path) {
  std::vector<double> out;
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0) {
    ADD_FAILURE() << "no dataset " << path;
    return out;
  }
  const hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  const hid_t sp = H5Dget_space(ds);
  out.resize(static_cast<size_t>(H5Sget_simple_extent_npoints(sp)));
  EXPECT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0) << path;
  H5Sclose(sp);
  H5Dclose(ds);
  return out;
}

}  // namespace

TEST(StateFields, johnson_cook_temperature_in_d3plot_is_adiabatic_heating_by_plastic_work) {
  const auto run = weft::testing::run_deck(deck(), "state_fields");
  ASSERT_EQ(run.result.status, weft::RunResult::Status::completed);
  const auto& dir = run.dir;
  const weft::Solver& solver = *run.solver;
  const int64_t n2 = solver.node_index(2);  // on the moving face x = L
  ASSERT_GE(n2, 0);

  const hid_t f = H5Fopen((dir / "d3plot.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const std::vector<double> ids = [&] {
    std::vector<double> v;
    const hid_t ds = H5Dopen2(f, "/mesh/solid/element_ids", H5P_DEFAULT);
    std::vector<long long> e(2);
    H5Dread(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, e.data());
    H5Dclose(ds);
    for (auto x : e) v.push_back(static_cast<double>(x));
    return v;
  }();
  ASSERT_EQ(ids.size(), 2u);
  const size_t jc = ids[0] == 1.0 ? 0 : 1, el = 1 - jc;
  const double youngs = [] {
    const double k = 3940.0 * 3940.0 * kRho;  // Gruneisen C^2 RO
    return 9.0 * k * kG / (3.0 * k + kG);
  }();
  int states = 0;
  double t_last = kTr;
  for (int k = 0;; ++k) {
    const std::string sp = "/states/" + std::to_string(k);
    if (H5Lexists(f, sp.c_str(), H5P_DEFAULT) <= 0) break;
    ++states;
    const auto temp = read_doubles(f, sp + "/solid/temperature");
    const auto epsp = read_doubles(f, sp + "/solid/eps_p");
    const auto disp = read_doubles(f, sp + "/displacement");
    ASSERT_EQ(temp.size(), 2u);
    ASSERT_EQ(epsp.size(), 2u);
    EXPECT_TRUE(std::isnan(temp[el])) << "the elastic law declares no temperature";
    const double w_p = kA * epsp[jc];
    EXPECT_NEAR(temp[jc], kTr + w_p / (kRho * kCp), 1e-9 * (1.0 + w_p / (kRho * kCp))) << sp;
    const double stretch = (kL + disp[3 * n2]) / kL;
    const double eps_p_box = std::max(0.0, std::fabs(std::log(stretch)) - kA / youngs);
    if (eps_p_box > 0.05) { EXPECT_NEAR(epsp[jc] / eps_p_box, 1.0, 0.02) << sp; }
    t_last = temp[jc];
  }
  H5Fclose(f);
  EXPECT_GE(states, 5);
  // ~20 % plastic strain: about 5 K.
  EXPECT_GT(t_last - kTr, 4.0);
  std::ifstream x(dir / "d3plot.xdmf");
  std::stringstream ss;
  ss << x.rdbuf();
  EXPECT_NE(ss.str().find("<Attribute Name=\"temperature\" AttributeType=\"Scalar\" Center=\"Cell\">"),
            std::string::npos);
  EXPECT_NE(ss.str().find("d3plot.h5:/states/0/solid/temperature"), std::string::npos);
  std::filesystem::remove_all(dir);
}
