// *BOUNDARY_PRESCRIBED_MOTION_RIGID DOF 4 and 8: the motion of a rigid body's centre along a
// *DEFINE_VECTOR, and its rotation about that vector through the centre (model/rigid_motion.cpp),
// through the real reader and solver, against closed forms:
//  - DOF 4, VAD 0, along (1, 1, 0)/sqrt 2 (given by a tail and head off the origin): v . n is
//    SF x curve at every half step, the components across n keep the initial velocity, the
//    centre is at the curve's integral along n, and the work booked is the kinetic energy gained;
//  - DOF 4 in a *DEFINE_COORDINATE_VECTOR system (CID): the vector turns with the system;
//  - DOF 1 and DOF 4 at once, not orthogonal: v_x and v . n both follow their curves (the two
//    impulses are solved together; set one after the other, the second would undo the first);
//  - DOF 8 about an axis that is not a principal axis of the body: omega . n follows the curve,
//    the angular momentum across n stays what it was (the constraint moment acts about n
//    only), the work booked is the kinetic energy;
//  - refusals: no such vector, a zero vector, DOF 4 parallel to DOF 1 over the same time, three
//    directions in one plane, DOF 4 on a body whose CON1 holds translations, DOF -4.
// Fails if the vector is ignored (run as DOF 1), normalised wrongly, its CID dropped, the impulse
// not along n, or the work not booked.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "deck_builder.h"
#include "rigid_block_deck.h"
#include "io/keyword_reader.h"
#include "time/solver.h"

using weft::testing::DeckBuilder;
using weft::testing::plugins;
using weft::testing::quiet_run;
using namespace weft::testing::rigid_block;

namespace {

double block_mass() { return kRho * kLx * kLy * kLz; }

// The message of the InputError that reading or setting up the deck gives ("" if none).
std::string refusal(const DeckBuilder& d, const std::string& name) {
  try {
    weft::Model model = read(d, name);
    weft::Solver s(model, plugins(), quiet_run());
  } catch (const weft::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// DOF 4 along the vector from (1, 2, 3) to (3, 4, 3): n = (1, 1, 0)/sqrt 2. Curve 0 -> 4 m/s
// over 0.02 s, SF 2.5 (10 m/s). Initial velocity (0.7, -0.7, 0.4): its part across n,
// (0.7, -0.7, 0.4), is free and stays; its part along n is 0 and is then prescribed.
TEST(RigidVectorMotion, translation_along_a_vector_follows_curve_across_is_free) {
  const double h = 1e-4, t_end = 0.05;
  DeckBuilder d = block(t_end, h);
  d.line("*DEFINE_VECTOR_TITLE").line("diagonal").line("12,1,2,3,3,4,3");
  d.line("*DEFINE_CURVE\n7\n0,0\n0.02,4\n1,4");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,4,0,7,2.5,12");
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,0,0.7,-0.7,0.4\n0,0,0,0,0,0");
  weft::Model model = read(d, "vec.k");
  const Eigen::Vector3d n = Eigen::Vector3d(1, 1, 0).normalized();
  const Eigen::Vector3d across(0.7, -0.7, 0.4);
  double worst_vn = 0.0, worst_across = 0.0, worst_x = 0.0;
  double t_prev = 0.0;
  int cycles = 0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    const double t1 = sv.time(), th = 0.5 * (t_prev + t1);
    t_prev = t1;
    ++cycles;
    const Eigen::Vector3d v(b.velocity[0], b.velocity[1], b.velocity[2]);
    worst_vn = std::max(worst_vn, std::abs(v.dot(n) - 2.5 * ramp(th, 0.02, 4.0)));
    worst_across = std::max(worst_across, (v - v.dot(n) * n - across).norm());
    const Eigen::Vector3d xe = 2.5 * ramp_integral(t1, 0.02, 4.0) * n + t1 * across;
    const Eigen::Vector3d xc(b.centre[0], b.centre[1], b.centre[2]);
    worst_x = std::max(worst_x, (xc - xe).norm());
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_GT(cycles, 400);
  EXPECT_LT(worst_vn, 1e-12);
  EXPECT_LT(worst_across, 1e-12);
  EXPECT_LT(worst_x, 1e-12);
  const double m = block_mass();
  const double dke = 0.5 * m * 10.0 * 10.0;  // the part along n, from 0; the rest unchanged
  EXPECT_NEAR(res.energies.kinetic, dke + 0.5 * m * across.squaredNorm(), 1e-10 * dke);
  EXPECT_NEAR(res.energies.external_work, dke, 1e-10 * dke);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
  std::printf("DOF 4: |v.n - SF f| %.2e m/s, across %.2e, centre %.2e m over %d cycles; work %.6e J "
              "(1/2 m (SF f)^2 %.6e), energy error max %.2e\n", worst_vn, worst_across, worst_x, cycles,
              res.energies.external_work, dke, res.energy_error_max);
}

// The same vector given in a local system: *DEFINE_COORDINATE_VECTOR 5 with its x axis along
// global (0, 0, 1) and y along global x; the *DEFINE_VECTOR CID 5 from the local origin to
// local (1, 0, 0) is global z. VAD 2: the centre's z is SF x curve, x and y stay 0.
TEST(RigidVectorMotion, vector_in_a_local_system_turns_with_it) {
  const double h = 1e-4;
  DeckBuilder d = block(0.03, h);
  d.line("*DEFINE_COORDINATE_VECTOR").line("5,0,0,1,1,0,0");
  d.line("*DEFINE_VECTOR").line("3,0,0,0,1,0,0,5");
  d.line("*DEFINE_CURVE\n9\n0,0\n0.01,0.002\n0.03,0.001");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,4,2,9,3.0,3");
  weft::Model model = read(d, "cid.k");
  auto u = [](double t) { return t <= 0.01 ? 0.2 * t : 0.002 - 0.05 * (std::min(t, 0.03) - 0.01); };
  double worst = 0.0, worst_xy = 0.0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    if (sv.time() > 0.03 - 0.5 * h) return;
    worst = std::max(worst, std::abs(b.centre[2] - 3.0 * u(sv.time())));
    worst_xy = std::max(worst_xy, std::abs(b.centre[0]) + std::abs(b.centre[1]));
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_LT(worst, 1e-13);
  EXPECT_LT(worst_xy, 1e-15);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
}

// DOF 1 (v_x = 2 m/s) and DOF 4 along n = (1, 1, 0)/sqrt 2 (v . n = 3 m/s) at once: v_y =
// sqrt 2 x 3 - 2, v_z free (initial 0.5).
TEST(RigidVectorMotion, global_axis_and_oblique_vector_at_once) {
  const double h = 1e-4;
  DeckBuilder d = block(0.01, h);
  d.line("*DEFINE_VECTOR").line("1,0,0,0,1,1,0");
  d.line("*DEFINE_CURVE\n2\n0,1\n1,1");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,1,0,2,2.0").line("1,4,0,2,3.0,1");
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,0,0,0,0.5\n0,0,0,0,0,0");
  weft::Model model = read(d, "two.k");
  double worst = 0.0;
  int cycles = 0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    ++cycles;
    worst = std::max(worst, std::abs(b.velocity[0] - 2.0) + std::abs(b.velocity[1] - (3.0 * std::sqrt(2.0) - 2.0)) +
                                std::abs(b.velocity[2] - 0.5));
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_GT(cycles, 50);
  EXPECT_LT(worst, 1e-12);
  const double m = block_mass();
  const double dke = 0.5 * m * (4.0 + std::pow(3.0 * std::sqrt(2.0) - 2.0, 2));
  EXPECT_NEAR(res.energies.external_work, dke, 1e-10 * dke);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
}

// DOF 8 about n = (1, 2, 2)/3 (not a principal axis of the 0.3 x 0.2 x 0.1 block), from rest,
// omega . n ramped to 10 rad/s. omega of a step is the inverse inertia at the pose at the step's
// start (the previous callback's) times L^{n+1/2}: its component along n is SF x curve at every
// half step; the angular momentum only gains a component along n (L - (L.n) n stays 0 to
// round-off, while omega itself is not along n: the body wobbles about the axis). As for two
// global axes on a tumbling body (test_rigid_rotation), omega is held over the step from the
// pose at its start and the work is booked with it, so with an inertia that turns the energy
// balance is first order in the step: checked by halving it.
struct ObliqueSpin {
  double worst_wn = 0.0, worst_L = 0.0, w_across = 0.0, L_n = 0.0, error = 0.0, kinetic = 0.0, work = 0.0;
  int cycles = 0;
};
ObliqueSpin oblique_spin(double h) {
  DeckBuilder d = block(0.04, h);
  d.line("*DEFINE_VECTOR").line("4,0,0,0,1,2,2");
  d.line("*DEFINE_CURVE\n7\n0,0\n0.02,4\n1,4");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,8,0,7,2.5,4");
  weft::Model model = read(d, "spin.k");
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 2) / 3.0;
  ObliqueSpin r;
  Eigen::Matrix3d I_start;
  double t_prev = 0.0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    const double t1 = sv.time(), th = 0.5 * (t_prev + t1);
    t_prev = t1;
    ++r.cycles;
    const Eigen::Vector3d L(b.angular_momentum[0], b.angular_momentum[1], b.angular_momentum[2]);
    const Eigen::Vector3d w = I_start.inverse() * L;
    r.worst_wn = std::max(r.worst_wn, std::abs(w.dot(n) - 2.5 * ramp(th, 0.02, 4.0)));
    r.worst_L = std::max(r.worst_L, (L - L.dot(n) * n).norm());
    r.w_across = std::max(r.w_across, (w - w.dot(n) * n).norm());
    r.L_n = L.dot(n);
    I_start = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(b.inertia.data());
  };
  weft::Solver s(model, plugins(), o);
  I_start = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.rigid_bodies()[0].inertia.data());
  const auto res = s.run();
  EXPECT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  r.error = std::abs(res.energy_error_max);
  r.kinetic = res.energies.kinetic;
  r.work = res.energies.external_work;
  return r;
}

TEST(RigidVectorMotion, rotation_about_an_oblique_vector_moment_along_it_only) {
  const ObliqueSpin a = oblique_spin(1e-4), b = oblique_spin(5e-5);
  EXPECT_GT(a.cycles, 350);
  EXPECT_LT(a.worst_wn, 1e-12);
  EXPECT_LT(a.worst_L, 1e-12 * std::abs(a.L_n));
  EXPECT_GT(a.w_across, 0.1);  // not a principal axis: a wrong axis would show
  EXPECT_GT(a.kinetic, 0.0);
  EXPECT_LT(a.error, 3e-5);
  EXPECT_LT(b.error, 0.6 * a.error);  // first order: halves with the step
  EXPECT_NEAR(a.work, a.kinetic, 3e-5 * a.kinetic);
  std::printf("DOF 8: |w.n - SF f| %.2e rad/s, |L across n| %.2e (L.n %.4e), |w across n| up to %.3f rad/s, "
              "KE %.6e J, work %.6e J, energy error max %.2e (h 1e-4), %.2e (h 5e-5)\n", a.worst_wn, a.worst_L,
              a.L_n, a.w_across, a.kinetic, a.work, a.error, b.error);
}

TEST(RigidVectorMotion, what_cannot_be_run_is_refused) {
  const std::string curve = "*DEFINE_CURVE\n2\n0,1\n1,1";
  {
    DeckBuilder d = block(0.01, 1e-4);
    d.line(curve).line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,4,0,2,1.0,33");
    const std::string m = refusal(d, "novec.k");
    EXPECT_NE(m.find("novec.k:"), std::string::npos) << m;
    EXPECT_NE(m.find("VID = 33: no *DEFINE_VECTOR 33"), std::string::npos) << m;
  }
  {
    DeckBuilder d = block(0.01, 1e-4);
    d.line(curve).line("*DEFINE_VECTOR").line("3,1,1,1,1,1,1");
    const std::string m = refusal(d, "zero.k");
    EXPECT_NE(m.find("no direction"), std::string::npos) << m;
  }
  {
    DeckBuilder d = block(0.01, 1e-4);
    d.line(curve).line("*DEFINE_VECTOR").line("3,0,0,0,-2,0,0");
    d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,1,0,2,1.0").line("1,4,0,2,1.0,3");
    const std::string m = refusal(d, "twice.k");
    EXPECT_NE(m.find("prescribed twice"), std::string::npos) << m;
  }
  {
    DeckBuilder d = block(0.01, 1e-4);
    d.line(curve).line("*DEFINE_VECTOR").line("3,0,0,0,1,1,0");
    d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,1,0,2,1.0").line("1,2,0,2,1.0").line("1,4,0,2,1.0,3");
    const std::string m = refusal(d, "plane.k");
    EXPECT_NE(m.find("over-determined"), std::string::npos) << m;
  }
  {
    // Held axes first, the vector later: the check sees the set whatever the order.
    DeckBuilder d = block(0.01, 1e-4);
    d.line(curve).line("*DEFINE_VECTOR").line("3,0,0,0,1,1,0");
    d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,4,0,2,1.0,3").line("1,1,0,2,1.0").line("1,2,0,2,1.0");
    const std::string m = refusal(d, "plane2.k");
    EXPECT_NE(m.find("over-determined"), std::string::npos) << m;
  }
  {
    DeckBuilder d = block(0.01, 1e-4, "1,4,0");  // CON1 4: x and y translations held
    d.line(curve).line("*DEFINE_VECTOR").line("3,0,0,0,0,0,1");
    d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,4,0,2,1.0,3");
    const std::string m = refusal(d, "con1.k");
    EXPECT_NE(m.find("CON1"), std::string::npos) << m;
  }
  {
    DeckBuilder d = block(0.01, 1e-4);
    d.line(curve).line("*DEFINE_VECTOR").line("3,0,0,0,0,0,1");
    d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,-4,0,2,1.0,3");
    const std::string m = refusal(d, "neg.k");
    EXPECT_NE(m.find("DOF = -4"), std::string::npos) << m;
    EXPECT_NE(m.find("not implemented"), std::string::npos) << m;
  }
  {
    DeckBuilder d = block(0.01, 1e-4);
    d.line(curve).line("*DEFINE_VECTOR_NODES").line("3,1,2");
    const std::string m = refusal(d, "nodes.k");
    EXPECT_NE(m.find("*DEFINE_VECTOR"), std::string::npos) << m;
  }
}
