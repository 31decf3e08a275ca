// *BOUNDARY_PRESCRIBED_MOTION_RIGID rotations (DOF 5, 6, 7: the angular velocity component about
// the global x, y, z axis through the body's centre; model/rigid_motion.cpp) through the real
// reader and solver, against closed forms:
//  - VAD 0 about z: omega_z follows SF x curve at every half step to round-off; the node angles
//    are the integral of the curve (piecewise linear curve, kinks on step boundaries: exact);
//    the kinetic energy 1/2 w.I.w (I: the lumped-mass inertia computed here) equals the
//    external work booked for the constraint moment;
//  - VAD 2 about x with a free translation: the body's angle is SF x curve at every t^{n+1} and
//    its centre moves on with its initial velocity;
//  - VAD 1 about y from an initial spin: omega_y = w0 + SF a t^{n+1/2};
//  - z prescribed on a body whose x and y rotations CON2 holds: the same spin;
//  - two axes prescribed at once on a body spun about the third: each follows its curve and the
//    free component is the body's (the moment acts about the prescribed axes only).
// Fails if a rotation is read as a translation, the curve or SF is ignored, the work is not
// booked (the energy error would be 100 %), or the angle drifts (Cayley step: 1e-7 rad here).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "deck_builder.h"
#include "rigid_block_deck.h"
#include "io/keyword_reader.h"
#include "time/run_state.h"
#include "time/solver.h"

using weft::testing::DeckBuilder;
using weft::testing::plugins;
using weft::testing::quiet_run;
using namespace weft::testing::rigid_block;

// VAD 0 about z: spun up by a ramp (curve 0 -> 4 rad/s over 0.02 s, SF 2.5: 10 rad/s), then
// held at 10 rad/s. Every half step omega = (0, 0, SF f(t^{n+1/2})); the angle of the body
// (from its rotation matrix, which carries the nodes) is SF x the curve's integral; at the end
// the kinetic energy is 1/2 Izz w^2 with the lumped-mass Izz, and the external work booked for
// the constraint moment is that energy (the body started at rest).
TEST(RigidRotation, prescribed_angular_velocity_follows_curve_work_is_kinetic_energy) {
  const double h = 1e-4, t_end = 0.05;
  DeckBuilder d = block(t_end, h);
  d.line("*DEFINE_CURVE\n7\n0,0\n0.02,4\n1,4");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID_ID").line("4,spin").line("1,7,0,7,2.5");
  weft::Model model = read(d, "spin.k");
  double worst_w = 0.0, worst_xy = 0.0, worst_angle = 0.0, worst_node = 0.0;
  int cycles = 0;
  double t_prev = 0.0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    // after the position update: time() = t^{n+1}, omega at n+1/2, rotation at t^{n+1}
    const auto b = sv.rigid_bodies()[0];
    const double t1 = sv.time(), th = 0.5 * (t_prev + t1);
    t_prev = t1;
    ++cycles;
    worst_w = std::max(worst_w, std::abs(b.omega[2] - 2.5 * ramp(th, 0.02, 4.0)));
    worst_xy = std::max(worst_xy, std::abs(b.omega[0]) + std::abs(b.omega[1]));
    const double angle = std::atan2(b.rotation[3], b.rotation[0]);  // R(1,0), R(0,0)
    worst_angle = std::max(worst_angle, std::abs(angle - 2.5 * ramp_integral(t1, 0.02, 4.0)));
    // The corner node (-Lx/2, -Ly/2, -Lz/2) is on the body.
    const auto& x = sv.x();
    const double c = std::cos(angle), s = std::sin(angle);
    const double ex = c * (-kLx / 2) - s * (-kLy / 2), ey = s * (-kLx / 2) + c * (-kLy / 2);
    worst_node = std::max(worst_node, std::hypot(x[0] - ex, x[1] - ey) + std::abs(x[2] + kLz / 2));
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_GT(cycles, 400) << res.cycles << " " << res.time << " " << res.message;
  EXPECT_LT(worst_w, 1e-12);
  EXPECT_LT(worst_xy, 1e-12);
  EXPECT_LT(worst_angle, 1e-12);  // total angle 0.4 rad
  EXPECT_LT(worst_node, 1e-12);
  const double izz = lumped_inertia()(2, 2);
  const double ke = 0.5 * izz * 10.0 * 10.0;
  EXPECT_NEAR(res.energies.kinetic, ke, 1e-12 * ke);
  EXPECT_NEAR(res.energies.external_work, ke, 1e-12 * ke);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
  std::printf("prescribed spin: |w - SF f| %.2e rad/s over %d cycles, angle error %.2e rad, node %.2e m, "
              "KE %.6e J (1/2 Izz w^2 %.6e), external work %.6e J, energy error max %.2e\n",
              worst_w, cycles, worst_angle, worst_node, res.energies.kinetic, ke,
              res.energies.external_work, res.energy_error_max);
}

// VAD 2 about x (the angle from BIRTH; curve 0 -> 0.6 rad at 0.02 s -> 0.2 rad at 0.04 s, SF
// 1.5) with BIRTH 0.005 s: before BIRTH the body does not turn; from BIRTH on its angle is
// SF x (curve(t) - curve at BIRTH = 0) at every t^{n+1}; after DEATH (0.04 s) it keeps the last
// angular velocity. The centre moves freely with its initial velocity (0.5, -0.3, 0.2) m/s.
TEST(RigidRotation, prescribed_angle_reached_with_free_translation) {
  const double h = 1e-4, birth = 0.005, death = 0.04;
  DeckBuilder d = block(0.05, h);
  // Curve 0 before and at BIRTH, so that the angle starts at 0.
  d.line("*DEFINE_CURVE\n7\n0,0\n0.005,0\n0.02,0.6\n0.04,0.2\n1,0.2");
  d.fmt("*BOUNDARY_PRESCRIBED_MOTION_RIGID\n1,5,2,7,1.5,0,%g,%g", death, birth);
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,0,0.5,-0.3,0.2\n0,0,0,0,0,0");
  weft::Model model = read(d, "angle.k");
  auto theta = [&](double t) {
    if (t <= birth) return 0.0;
    if (t <= 0.02) return 1.5 * 0.6 * (t - birth) / (0.02 - birth);
    return 1.5 * (0.6 - 0.4 * (std::min(t, death) - 0.02) / 0.02);
  };
  double worst_angle = 0.0, worst_x = 0.0, angle_end = 0.0, last_rate = 0.0, rate_after = 0.0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    const double t = sv.time();
    const double angle = std::atan2(b.rotation[7], b.rotation[8]);  // R(2,1), R(2,2)
    // The step that ends at DEATH may end a round-off after it (t sums the steps) and is then
    // free: the window checked stops half a step before.
    if (t < death - 0.5 * h) {
      worst_angle = std::max(worst_angle, std::abs(angle - theta(t)));
      last_rate = b.omega[0];
    } else {
      rate_after = std::max(rate_after, std::abs(b.omega[0] - last_rate));
    }
    angle_end = angle;
    const double xe[3] = {0.5 * t, -0.3 * t, 0.2 * t};
    for (int k = 0; k < 3; ++k) worst_x = std::max(worst_x, std::abs(b.centre[k] - xe[k]));
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_LT(worst_angle, 1e-12);
  EXPECT_LT(worst_x, 1e-14);
  EXPECT_NEAR(last_rate, -1.5 * 0.4 / 0.02, 1e-9);  // the curve's last slope
  EXPECT_LT(rate_after, 1e-12);                      // free after DEATH, principal axis: steady
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
  std::printf("prescribed angle: |angle - SF u| %.2e rad (end %.4f rad), centre %.2e m, "
              "energy error max %.2e\n", worst_angle, angle_end, worst_x, res.energy_error_max);
}

// VAD 1 about y from an initial spin of 3 rad/s about y: omega_y(t^{n+1/2}) = 3 + SF a t^{n+1/2}
// with a = 40 rad/s^2 and SF -0.5.
TEST(RigidRotation, prescribed_angular_acceleration_from_initial_spin) {
  const double h = 1e-4;
  DeckBuilder d = block(0.04, h);
  d.line("*DEFINE_CURVE\n8\n0,40\n1,40");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,6,1,8,-0.5");
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,3,0,0,0\n0,0,0,0,1,0");
  weft::Model model = read(d, "alpha.k");
  double worst = 0.0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    worst = std::max(worst, std::abs(b.omega[1] - (3.0 - 20.0 * (sv.time() - 0.5 * h))));
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
  EXPECT_LT(res.energies.external_work, 0.0);  // the moment slows the body down
}

// CON2 = 4 holds the x and y rotations: z prescribed (VAD 0, constant 5 rad/s) spins the body
// about z alone; the work is the kinetic energy.
TEST(RigidRotation, prescribed_spin_with_con2_holding_the_other_axes) {
  DeckBuilder d = block(0.01, 1e-4, "1,0,4");
  d.line("*DEFINE_CURVE\n7\n0,5\n1,5");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,7,0,7");
  weft::Model model = read(d, "con2.k");
  weft::Solver s(model, plugins(), quiet_run());
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const auto b = s.rigid_bodies()[0];
  EXPECT_NEAR(b.omega[2], 5.0, 1e-12);
  EXPECT_EQ(b.omega[0], 0.0);
  EXPECT_EQ(b.omega[1], 0.0);
  const double ke = 0.5 * lumped_inertia()(2, 2) * 25.0;
  EXPECT_NEAR(res.energies.external_work, ke, 1e-12 * ke);
  EXPECT_NEAR(res.energies.kinetic, ke, 1e-12 * ke);
}

// x and z prescribed (constant 2 and -1 rad/s) on a body spun about y at 4 rad/s at t = 0: the
// body tumbles (its inertia in global axes turns with it, so the constraint moments vary) and
// the prescribed components hold; y keeps what the moments about x and z leave it: at t = 0 the
// axes are principal, so the first step's omega_y is the initial 4 rad/s. omega of a step is
// computed here from the pose at its start (the previous callback's rotation R) and L:
// R J^-1 R^T L with J the lumped inertia of the block (body frame = global at t = 0).
TEST(RigidRotation, two_axes_prescribed_third_free) {
  const double h = 1e-4;
  DeckBuilder d = block(0.02, h);
  d.line("*DEFINE_CURVE\n7\n0,2\n1,2");
  d.line("*DEFINE_CURVE\n8\n0,-1\n1,-1");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,5,0,7").line("1,7,0,8");
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,4,0,0,0\n0,0,0,0,1,0");
  weft::Model model = read(d, "two.k");
  const Eigen::Matrix3d Jinv = lumped_inertia().inverse();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  double worst = 0.0, first_y = 0.0, tilt = 0.0;
  bool first = true;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    const Eigen::Vector3d L(b.angular_momentum[0], b.angular_momentum[1], b.angular_momentum[2]);
    const Eigen::Vector3d w = R * Jinv * R.transpose() * L;
    worst = std::max(worst, std::abs(w[0] - 2.0) + std::abs(w[2] + 1.0));
    if (first) first_y = w[1];
    first = false;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = b.rotation[3 * i + j];
    tilt = std::max(tilt, std::abs(R(0, 1)) + std::abs(R(2, 1)));
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(first_y, 4.0, 1e-12);
  EXPECT_GT(tilt, 1e-2);  // the body does tumble: the inertia in global axes changes
  // omega is held over each step from the pose at its start, and the work is booked with it,
  // so with an inertia that turns the balance is first order in the step (h 1e-4: 9e-7).
  EXPECT_LT(std::abs(res.energy_error_max), 1e-5);
  std::printf("two axes prescribed: |w_P - target| %.2e rad/s, tilt of the y axis %.3f, energy "
              "error max %.2e\n", worst, tilt, res.energy_error_max);
}

// A run with a prescribed angle (VAD 2, about z) and a prescribed angular velocity (VAD 0,
// about x) stopped at cycle 60 and restarted from its state ends bitwise as the uninterrupted
// run: the prescribed rotation needs nothing beyond the body's state (L, R and the pending
// half of the last impulse's work).
TEST(RigidRotation, restart_with_prescribed_rotation_is_bitwise) {
  DeckBuilder d = block(0.015, 1e-4);
  d.line("*DEFINE_CURVE\n7\n0,0\n0.01,0.5\n1,0.8");
  d.line("*DEFINE_CURVE\n8\n0,1\n0.01,3\n1,3");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,7,2,7").line("1,5,0,8");
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,0,0.2,0,0\n0,0,0,0,0,0");
  const weft::Model model = read(d, "rot_restart.k");
  weft::Solver whole(model, plugins(), quiet_run());
  const auto rw = whole.run();
  ASSERT_EQ(rw.status, weft::RunResult::Status::completed) << rw.message;
  weft::RunState st;
  {
    auto o = quiet_run();
    o.stop_when = [](const weft::Solver& s) { return s.cycle() >= 60; };
    weft::Solver first(model, plugins(), o);
    ASSERT_EQ(first.run().status, weft::RunResult::Status::completed);
    st = first.take_state();
    EXPECT_TRUE(st.resumable) << st.not_resumable;
  }
  weft::Solver second(model, plugins(), quiet_run());
  second.restore_state(st);
  const auto r2 = second.run();
  ASSERT_EQ(r2.status, weft::RunResult::Status::completed) << r2.message;
  ASSERT_EQ(whole.cycle(), second.cycle());
  EXPECT_EQ(whole.x(), second.x());
  const auto a = whole.rigid_bodies().at(0), b = second.rigid_bodies().at(0);
  EXPECT_EQ(a.angular_momentum, b.angular_momentum);
  EXPECT_EQ(a.rotation, b.rotation);
  EXPECT_EQ(rw.energies.external_work, r2.energies.external_work);
  EXPECT_GT(rw.energies.external_work, 0.0);
}
