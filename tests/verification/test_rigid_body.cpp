// Rigid bodies (*MAT_RIGID, *PART_INERTIA, *CONSTRAINED_NODAL_RIGID_BODY, *CONSTRAINED_EXTRA_NODES)
// through the real reader, the rigid material plugin and the solver, against closed forms:
//  - a free block with an asymmetric inertia tensor tumbling about a non-principal axis: the
//    angular momentum vector is conserved to round-off (1e-13 relative) and the kinetic energy
//    within 1e-6 (measured: ~1e-14) over 8 revolutions; the nodes stay rigid;
//  - rotation about a principal axis: the node angles equal the discrete solution
//    N * 2 atan(h w / 2) of the Cayley step to 1e-10 rad, and the exact w t within
//    w t (h w)^2 / 12 (the scheme's phase error);
//  - a constant force (*LOAD_BODY_Z): the centre follows z0 - g t^2 / 2 to round-off;
//  - CON1/CON2: a fixed translation stays fixed under load, a body with CON2 = 4 spins about z;
//  - *PART_INERTIA: mass, centre, inertia and velocity replace the mesh's;
//  - a nodal rigid body and extra nodes;
//  - a spinning rigid block hitting a free plate through penalty contact: total momentum exact
//    to round-off (1e-9 of the initial), energy error below 2 %;
//  - keyword errors naming file, line, keyword and field.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "deck_builder.h"
#include "rigid_block_deck.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "time/run_state.h"
#include "time/solver.h"

using weft::testing::DeckBuilder;
using weft::testing::plugins;
using weft::testing::quiet_run;
using namespace weft::testing::rigid_block;

namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

double node_distance(const weft::Solver& s, int64_t a, int64_t b) {
  const auto& x = s.x();
  const int64_t i = s.node_index(a), j = s.node_index(b);
  double d = 0.0;
  for (int k = 0; k < 3; ++k) d += (x[3 * i + k] - x[3 * j + k]) * (x[3 * i + k] - x[3 * j + k]);
  return std::sqrt(d);
}

}  // namespace

TEST(RigidBody, free_tumbling_conserves_angular_momentum_and_energy) {
  const double w = 100.0, h = 1e-4;  // h w = 0.01; 8 revolutions in 0.5 s
  DeckBuilder d = block(0.5, h);
  // Spin about the (1, 2, 3) axis through the centre: not a principal axis, the body tumbles.
  d.fmt("*INITIAL_VELOCITY_GENERATION\n1,2,%g,0.5,0,0\n0,0,0,1,2,3", w);
  weft::Model model = read(d);
  weft::Solver s(model, plugins(), quiet_run());
  auto b0 = s.rigid_bodies();
  ASSERT_EQ(b0.size(), 1u);
  double mass = 0.0;
  const Eigen::Matrix3d J = lumped_inertia(&mass);
  EXPECT_NEAR(b0[0].mass, mass, 1e-12 * mass);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(b0[0].inertia[k], J(k / 3, k % 3), 1e-12 * J.norm());
  const Eigen::Vector3d om0 = w * Eigen::Vector3d(1, 2, 3).normalized();
  const Eigen::Vector3d L0 = J * om0;
  EXPECT_LT((vec(b0[0].angular_momentum) - L0).norm(), 1e-12 * L0.norm());
  const double ke0 = 0.5 * om0.dot(J * om0) + 0.5 * mass * 0.25;
  EXPECT_NEAR(b0[0].kinetic, ke0, 1e-12 * ke0);
  EXPECT_NEAR(s.energies().kinetic, ke0, 1e-12 * ke0);
  const double d0 = node_distance(s, 1, 24);
  double worst_L = 0.0, worst_ke = 0.0, worst_rigid = 0.0, worst_om = 0.0;
  weft::RunOptions o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    worst_L = std::max(worst_L, (vec(b.angular_momentum) - L0).norm() / L0.norm());
    worst_ke = std::max(worst_ke, std::abs(b.kinetic - ke0) / ke0);
    worst_rigid = std::max(worst_rigid, std::abs(node_distance(sv, 1, 24) - d0) / d0);
    worst_om = std::max(worst_om, (vec(b.omega) - om0).norm() / w);
  };
  weft::Solver run(model, plugins(), o);
  const auto res = run.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_EQ(res.cycles, 5000);
  EXPECT_LT(worst_L, 1e-13);
  EXPECT_LT(worst_ke, 1e-6);
  EXPECT_LT(worst_rigid, 1e-12);
  // It does tumble: the angular velocity moves away from its initial direction.
  EXPECT_GT(worst_om, 0.05);
  // glstat's energy check sees no error; L = I(t) w with the rotated inertia.
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
  const auto b = run.rigid_bodies()[0];
  Eigen::Matrix3d I;
  for (int k = 0; k < 9; ++k) I(k / 3, k % 3) = b.inertia[k];
  EXPECT_LT((I * vec(b.omega) - vec(b.angular_momentum)).norm(), 1e-12 * L0.norm());
  // The centre moves with its velocity (0.5 m/s along x).
  EXPECT_NEAR(b.centre[0], 0.5 * res.time, 1e-12);
  std::printf("tumbling block, 8 revolutions, h w = 0.01: |dL|/|L| %.2e, |dKE|/KE %.2e, "
              "rigidity %.2e\n", worst_L, worst_ke, worst_rigid);
}

TEST(RigidBody, principal_axis_rotation_is_the_exact_discrete_solution) {
  const double w = 50.0, h = 2e-4;  // h w = 0.01
  DeckBuilder d = block(0.2, h);
  d.fmt("*INITIAL_VELOCITY_GENERATION\n1,2,%g,0,0,0\n0,0,0,0,0,1", w);
  weft::Model model = read(d);
  weft::Solver s(model, plugins(), quiet_run());
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const int64_t n = res.cycles;
  const int64_t i = s.node_index(24);  // corner (lx/2, ly/2, lz/2)
  const double ang = std::atan2(s.x()[3 * i + 1], s.x()[3 * i]) - std::atan2(kLy / 2, kLx / 2);
  auto wrap = [](double a) { return std::remainder(a, 2.0 * M_PI); };
  const double discrete = n * 2.0 * std::atan(0.5 * h * w);
  EXPECT_LT(std::abs(wrap(ang - discrete)), 1e-10);
  const double exact = w * s.time();
  EXPECT_LT(std::abs(wrap(ang - exact)), exact * (h * w) * (h * w) / 12.0 * 1.01 + 1e-10);
  EXPECT_NEAR(s.x()[3 * i + 2], kLz / 2, 1e-14);  // stays in its plane
  double mass = 0.0;
  const Eigen::Matrix3d J = lumped_inertia(&mass);
  EXPECT_NEAR(s.energies().kinetic, 0.5 * J(2, 2) * w * w, 1e-12 * J(2, 2) * w * w);
}

TEST(RigidBody, constant_force_gives_exact_uniform_acceleration) {
  const double g = 9.81, h = 1e-3;
  DeckBuilder d = block(0.3, h);
  d.line("*DEFINE_CURVE\n9\n0,1\n100,1");
  d.fmt("*LOAD_BODY_Z\n9,%g", g);
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,0,2,0,0\n0,0,0,0,0,0");
  weft::Model model = read(d);
  weft::Solver s(model, plugins(), quiet_run());
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const auto b = s.rigid_bodies()[0];
  const double t = s.time();
  EXPECT_NEAR(b.centre[2], -0.5 * g * t * t, 1e-12);
  EXPECT_NEAR(b.centre[0], 2.0 * t, 1e-12);
  // v^{n+1/2} after the last cycle's kick: -g (t + h/2).
  EXPECT_NEAR(b.velocity[2], -g * (t + 0.5 * h), 1e-11);
  // Kinetic energy at t^n = 1/2 M V^{n-1/2}.V^{n+1/2}, exactly the discrete value.
  const double n = static_cast<double>(res.cycles);
  const double ke = 0.5 * b.mass * (4.0 + g * g * h * h * (n * n - 0.25));
  EXPECT_NEAR(res.energies.kinetic, ke, 1e-11 * ke);
  // The energy error is the solver's booking of body-load work half a step ahead of the
  // kinetic energy (1/2 F h v of the last step, O(h / t): the same for a deformable block,
  // 2.7e-5 at its step of 1.2e-5); it is not the rigid body's.
  EXPECT_LT(std::abs(res.energy_error), 0.6 * h / t * 1.5);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.omega[k], 0.0, 1e-12);
}

TEST(RigidBody, con1_con2_hold_translation_and_rotation) {
  const double g = 9.81, w = 30.0, h = 2e-4;
  // CMO = 1, CON1 = 3 (z fixed), CON2 = 4 (rotations about x and y fixed).
  DeckBuilder d = block(0.1, h, "1,3,4");
  d.line("*DEFINE_CURVE\n9\n0,1\n100,1");
  d.fmt("*LOAD_BODY_Z\n9,%g", g);
  d.fmt("*INITIAL_VELOCITY_GENERATION\n1,2,%g,1,0,3\n0,0,0,1,1,1", w);
  weft::Model model = read(d);
  weft::Solver s(model, plugins(), quiet_run());
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const auto b = s.rigid_bodies()[0];
  EXPECT_NEAR(b.centre[2], 0.0, 1e-15);  // z held despite the load and VZ = 3
  EXPECT_NEAR(b.centre[0], 1.0 * s.time(), 1e-12);
  const double wz = w / std::sqrt(3.0);
  EXPECT_EQ(b.omega[0], 0.0);
  EXPECT_EQ(b.omega[1], 0.0);
  EXPECT_NEAR(b.omega[2], wz, 1e-12 * wz);
  // Fixed-axis rotation about z: the exact Cayley angle per step.
  const int64_t i = s.node_index(24);
  const double ang = std::atan2(s.x()[3 * i + 1] - b.centre[1], s.x()[3 * i] - b.centre[0]) -
                     std::atan2(kLy / 2, kLx / 2);
  EXPECT_LT(std::abs(std::remainder(ang - res.cycles * 2.0 * std::atan(0.5 * h * wz), 2 * M_PI)), 1e-10);
  EXPECT_NEAR(s.x()[3 * i + 2], kLz / 2, 1e-14);
}

TEST(RigidBody, part_inertia_overrides_mass_centre_inertia_and_velocity) {
  const double h = 1e-3;
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("0.2");
  d.fmt("*CONTROL_TIMESTEP\n%g,0.9", h);
  // Centre 0.01 m off the mesh centre; inertia diag(1, 2, 3); VT (1, 0, 0), VR (0, 0, 5).
  d.line("*PART_INERTIA").line("block").line("1,1,1");
  d.line("0.01,0,0,10.0,0,0").line("1,0,0,2,0,3").line("1,0,0,0,0,5");
  d.line("*SECTION_SOLID").line("1,1");
  d.fmt("*MAT_RIGID\n1,%g,2e11,0.3", kRho);
  d.brick(kNx, kNy, kNz, kLx, kLy, kLz, 1, 1, 1, -kLx / 2, -kLy / 2, -kLz / 2);
  weft::Model model = read(d);
  weft::Solver s(model, plugins(), quiet_run());
  auto b0 = s.rigid_bodies()[0];
  EXPECT_EQ(b0.mass, 10.0);
  EXPECT_EQ(b0.centre[0], 0.01);
  EXPECT_EQ(b0.inertia[0], 1.0);
  EXPECT_EQ(b0.inertia[4], 2.0);
  EXPECT_EQ(b0.inertia[8], 3.0);
  const double ke = 0.5 * 10.0 * 1.0 + 0.5 * 3.0 * 25.0;
  EXPECT_NEAR(s.energies().kinetic, ke, 1e-12 * ke);
  EXPECT_NEAR(s.summary().parts[0].mass, 10.0, 0.0);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const auto b = s.rigid_bodies()[0];
  EXPECT_NEAR(b.centre[0], 0.01 + s.time(), 1e-12);
  EXPECT_NEAR(b.omega[2], 5.0, 1e-12);
  EXPECT_NEAR(res.energies.kinetic, ke, 1e-10 * ke);
  // The nodes turn about *PART_INERTIA's centre, not the mesh's: node 1 at (-0.15, -0.1, -0.05).
  const int64_t i = s.node_index(1);
  const double th = res.cycles * 2.0 * std::atan(0.5 * h * 5.0);
  const double rx = -0.15 - 0.01, ry = -0.1;
  EXPECT_NEAR(s.x()[3 * i], b.centre[0] + std::cos(th) * rx - std::sin(th) * ry, 1e-11);
  EXPECT_NEAR(s.x()[3 * i + 1], b.centre[1] + std::sin(th) * rx + std::cos(th) * ry, 1e-11);
}

// A deformable elastic bar: the nodes of its two end faces form one *CONSTRAINED_NODAL_RIGID_BODY
// with an extra node set... (nodal rigid bodies take mass and inertia from their nodal masses).
TEST(RigidBody, nodal_rigid_body_spins_as_one_body) {
  const double w = 20.0;
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("0.01");
  d.line("*PART").line("bar").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_ELASTIC").line("1,7800,2e11,0.3");
  d.brick(1, 1, 1, 0.1, 0.1, 0.1, 1, 1, 1, -0.05, -0.05, -0.05);
  d.node_set(5, {1, 2, 3, 4, 5, 6, 7, 8});
  d.line("*CONSTRAINED_NODAL_RIGID_BODY").line("77,0,5");
  d.fmt("*INITIAL_VELOCITY_GENERATION\n1,2,%g,0,0,0\n0,0,0,1,1,0", w);
  weft::Model model = read(d);
  weft::Solver s(model, plugins(), quiet_run());
  const auto b0 = s.rigid_bodies();
  ASSERT_EQ(b0.size(), 1u);
  EXPECT_EQ(b0[0].id, 77);
  EXPECT_TRUE(b0[0].nodal);
  const double m = 7800 * 1e-3;
  EXPECT_NEAR(b0[0].mass, m, 1e-12 * m);
  // 8 point masses m/8 at (+-0.05)^3: Ixx = m (0.05^2 + 0.05^2) = m / 200.
  EXPECT_NEAR(b0[0].inertia[0], m / 200, 1e-12 * m / 200);
  const Eigen::Vector3d L0 = vec(b0[0].angular_momentum);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const auto b = s.rigid_bodies()[0];
  EXPECT_LT((vec(b.angular_momentum) - L0).norm(), 1e-12 * L0.norm());
  // The element sees a rigid rotation only: no internal energy worth the name.
  EXPECT_LT(res.energies.internal, 1e-9 * b.kinetic);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-8);
}

TEST(RigidBody, extra_nodes_join_the_body) {
  DeckBuilder d = block(0.01, 1e-4);
  // A free node 0.1 m beyond the block's +x face, made part of the rigid body.
  d.line("*NODE").line("500,0.25,0,0");
  d.line("*CONSTRAINED_EXTRA_NODES_NODE").line("1,500");
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,10,0,0,0\n0,0,0,0,0,1");
  weft::Model model = read(d);
  weft::Solver s(model, plugins(), quiet_run());
  EXPECT_EQ(s.rigid_bodies()[0].node_count, 25);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const int64_t i = s.node_index(500);
  const double th = res.cycles * 2.0 * std::atan(0.5 * 1e-4 * 10.0);
  EXPECT_NEAR(s.x()[3 * i], 0.25 * std::cos(th), 1e-12);
  EXPECT_NEAR(s.x()[3 * i + 1], 0.25 * std::sin(th), 1e-12);
}

// IFLAG 0 (LS-DYNA's default) leaves the extra nodes out of the body's mass properties; weft
// always adds them (IFLAG 1), so an extra node that carries mass is refused unless IFLAG = 1.
TEST(RigidBody, extra_node_with_mass_needs_iflag_1) {
  for (int iflag : {0, 1}) {
    DeckBuilder d = block(0.01, 1e-4);
    d.line("*NODE").line("500,0.25,0,0");
    d.line("*ELEMENT_MASS").line("900,500,2.0");
    d.fmt("*CONSTRAINED_EXTRA_NODES_NODE\n1,500,%d", iflag);
    weft::Model model = read(d);
    if (iflag == 0) {
      try {
        weft::Solver s(model, plugins(), quiet_run());
        ADD_FAILURE() << "IFLAG 0 with a massive extra node was accepted";
      } catch (const weft::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("IFLAG = 0"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("node 500"), std::string::npos) << e.what();
      }
    } else {
      weft::Solver s(model, plugins(), quiet_run());
      double mass = 0.0;
      lumped_inertia(&mass);
      EXPECT_NEAR(s.rigid_bodies()[0].mass, mass + 2.0, 1e-9 * mass);
    }
  }
}

// A spinning rigid block (4x4x2 hexahedra, *MAT_RIGID, E and PR for the contact stiffness)
// hits a free aluminium shell plate off-centre through penalty contact. No external force acts:
// the plate's nodal momentum plus the body's M V stays the initial momentum to round-off.
TEST(RigidBody, rigid_block_hits_plate_momentum_exact_energy_balanced) {
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("2e-5,0");
  d.line("*PART").line("block").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_RIGID").line("1,7800,200e9,0.3");
  d.brick(4, 4, 2, 4e-3, 4e-3, 2e-3, 1, 1, 1, -1e-3, -2e-3, 0.55e-3);
  d.line("*PART").line("plate").line("2,2,2");
  d.line("*SECTION_SHELL").line("2,2,1.0,1").line("1e-3,1e-3,1e-3,1e-3");
  d.line("*MAT_ELASTIC").line("2,2700,70e9,0.33");
  d.shell_grid(12, 12, 12e-3, 12e-3, 2, 1001, 1001, -6e-3, -6e-3);
  // -50 m/s towards the plate and 2000 rad/s about x through the block's centre.
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,2000,0,0,-50\n1e-3,0,1.55e-3,1,0,0");
  d.line("*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE\n1,2,3,3\n0.0,0.0\n1.0,1.0");
  weft::Model model = read(d, "rigid_plate.k");
  auto momentum = [](const weft::Solver& s) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int64_t i = 0; i < s.n_nodes(); ++i)
      if (s.rigid_bodies()[0].node_count > 0 && i >= s.node_index(1001))  // plate nodes
        for (int k = 0; k < 3; ++k) p[k] += s.mass()[i] * s.v()[3 * i + k];
    const auto b = s.rigid_bodies()[0];
    for (int k = 0; k < 3; ++k) p[k] += b.mass * b.velocity[k];
    return p;
  };
  weft::Solver s0(model, plugins(), quiet_run());
  const Eigen::Vector3d p0 = momentum(s0);
  const double ke0 = s0.energies().kinetic;
  double worst = 0.0, plate_pz = 0.0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& s) {
    worst = std::max(worst, (momentum(s) - p0).norm());
    plate_pz = momentum(s)[2] - s.rigid_bodies()[0].mass * s.rigid_bodies()[0].velocity[2];
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_LT(worst, 1e-9 * p0.norm());
  // The impact happened: the plate took a good part of the block's momentum.
  EXPECT_LT(plate_pz, 0.2 * p0[2]);
  const auto b = s.rigid_bodies()[0];
  EXPECT_GT(b.velocity[2], -45.0);
  EXPECT_LT(std::abs(res.energy_error_max), 0.02);
  std::printf("rigid block on plate: |dp| %.2e of |p0| %.3e, block vz %.3f m/s, plate pz %.3e, "
              "KE %.4e -> %.4e, energy error max %.2e\n", worst, p0.norm(), b.velocity[2],
              plate_pz, ke0, res.energies.kinetic, res.energy_error_max);
}

TEST(RigidBody, non_rigid_initial_velocity_is_refused) {
  DeckBuilder d = block(0.01, 1e-4);
  d.node_set(3, {1, 2});
  d.line("*INITIAL_VELOCITY").line("3").line("5,0,0");
  weft::Model model = read(d, "nonrigid.k");
  try {
    weft::Solver s(model, plugins(), quiet_run());
    FAIL() << "accepted";
  } catch (const weft::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("nonrigid.k:"), std::string::npos) << m;
    EXPECT_NE(m.find("not a rigid-body velocity field"), std::string::npos) << m;
  }
}

// A spinning, moving rigid block with a deformable elastic bar attached (the bar's forces act
// on the body every cycle): a run stopped part-way, its state written to a file, read back and
// restored into a fresh solver, continues bitwise as the uninterrupted run (nodes, the body's
// centre, velocity, angular momentum and rotation, energies); so does a state taken at a cycle
// boundary. A state whose bodies differ from the run's is refused naming the body.
TEST(RigidBody, restart_with_rigid_body_is_bitwise_the_uninterrupted_run) {
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("3e-4");
  d.line("*PART").line("block").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_RIGID").line("1,7800,2e11,0.3");
  d.brick(1, 1, 1, 0.02, 0.02, 0.02, 1, 1, 1, -0.02, -0.01, -0.01);
  d.line("*PART").line("bar").line("2,1,2");
  d.line("*MAT_ELASTIC").line("2,2700,70e9,0.33");
  d.line("*NODE");
  int id = 101;
  for (int i = 1; i <= 6; ++i)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j) d.fmt("%d,%.17g,%.17g,%.17g", id++, 0.01 * i, -0.01 + 0.02 * j, -0.01 + 0.02 * k);
  auto face = [](int i) {
    if (i == 0) return std::array<int, 4>{2, 4, 8, 6};
    const int b = 101 + 4 * (i - 1);
    return std::array<int, 4>{b, b + 1, b + 3, b + 2};
  };
  d.line("*ELEMENT_SOLID");
  for (int i = 0; i < 6; ++i) {
    const auto a = face(i), c = face(i + 1);
    d.fmt("%d,2,%d,%d,%d,%d,%d,%d,%d,%d", 100 + i, a[0], c[0], c[1], a[1], a[3], c[3], c[2], a[2]);
  }
  // The block moves at 5 m/s and spins at 1000 rad/s about a skew axis through its centre
  // (about 170 cycles of 1.8 us: it turns by some 0.3 rad, the bar whips behind it).
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,1000,5,1,-2\n-0.01,0,0,0.3,0.5,0.8");
  const weft::Model model = read(d, "rigid_restart.k");

  weft::Solver whole(model, plugins(), quiet_run());
  const auto rw = whole.run();
  ASSERT_EQ(rw.status, weft::RunResult::Status::completed) << rw.message;
  const auto end = whole.rigid_bodies().at(0);
  // The case exercises what the state must carry: the body turned and was pulled by the bar.
  EXPECT_GT(std::abs(end.rotation[1]) + std::abs(end.rotation[2]), 0.05);
  EXPECT_GT(rw.energies.internal, 1e-4 * rw.energies.kinetic);
  EXPECT_GT(rw.cycles, 130);
  std::printf("rigid restart case: %lld cycles, R12 %.4f R13 %.4f, internal %.3e J\n",
              static_cast<long long>(rw.cycles), end.rotation[1], end.rotation[2], rw.energies.internal);

  auto expect_same = [](const weft::Solver& a, const weft::Solver& b) {
    ASSERT_EQ(a.cycle(), b.cycle());
    EXPECT_EQ(a.time(), b.time());
    EXPECT_EQ(a.x(), b.x());  // bitwise
    EXPECT_EQ(a.v(), b.v());
    const auto ra = a.rigid_bodies().at(0), rb = b.rigid_bodies().at(0);
    EXPECT_EQ(ra.centre, rb.centre);
    EXPECT_EQ(ra.velocity, rb.velocity);
    EXPECT_EQ(ra.angular_momentum, rb.angular_momentum);
    EXPECT_EQ(ra.rotation, rb.rotation);
    EXPECT_EQ(ra.kinetic, rb.kinetic);
    const auto ea = a.energies(), eb = b.energies();
    EXPECT_EQ(ea.kinetic, eb.kinetic);
    EXPECT_EQ(ea.internal, eb.internal);
  };
  // 1. Stopped at cycle 60 (velocities a half step ahead, the next pose pending), through a file.
  const std::string file = std::string(WEFT_BINARY_DIR) + "/tests/rigid_restart.state";
  {
    auto o = quiet_run();
    o.stop_when = [](const weft::Solver& s) { return s.cycle() >= 60; };
    weft::Solver first(model, plugins(), o);
    ASSERT_EQ(first.run().status, weft::RunResult::Status::completed);
    const weft::RunState st = first.take_state();
    EXPECT_TRUE(st.resumable) << st.not_resumable;
    EXPECT_GT(st.pending_dt, 0.0);
    ASSERT_EQ(st.rigid_bodies.size(), 1u);
    weft::write_run_state(st, file);
  }
  {
    weft::Solver second(model, plugins(), quiet_run());
    second.restore_state(weft::read_run_state(file));
    ASSERT_EQ(second.run().status, weft::RunResult::Status::completed);
    expect_same(whole, second);
  }
  // 2. Taken at a cycle boundary by a run that goes on.
  weft::RunState mid;
  {
    auto o = quiet_run();
    o.on_cycle = [&](const weft::Solver& s) {
      if (s.cycle() == 110) mid = s.take_state();
    };
    weft::Solver first(model, plugins(), o);
    ASSERT_EQ(first.run().status, weft::RunResult::Status::completed);
  }
  ASSERT_EQ(mid.cycle, 110);
  weft::Solver third(model, plugins(), quiet_run());
  third.restore_state(mid);
  ASSERT_EQ(third.run().status, weft::RunResult::Status::completed);
  expect_same(whole, third);
  // 3. Another body in the state: refused, naming it.
  weft::RunState other = mid;
  other.rigid_bodies[0].id = 7;
  weft::Solver fourth(model, plugins(), quiet_run());
  try {
    fourth.restore_state(other);
    ADD_FAILURE() << "accepted";
  } catch (const weft::RunStateError& e) {
    EXPECT_NE(std::string(e.what()).find("rigid body 1: rigid part 7 in the state, rigid part 1 in this run"),
              std::string::npos) << e.what();
  }
}

TEST(RigidBody, spc_on_rigid_node_is_refused) {
  DeckBuilder d = block(0.01, 1e-4);
  d.line("*BOUNDARY_SPC_NODE").line("1,0,1,1,1");
  weft::Model model = read(d);
  EXPECT_THROW(weft::Solver(model, plugins(), quiet_run()), weft::InputError);
}

// A geometric stonewall over all nodes (NSID 0) would kick the rigid nodes' velocities, which the
// body's step then overwrites: the wall would be silently ignored, so it is refused.
TEST(RigidBody, geometric_wall_on_rigid_nodes_is_refused) {
  DeckBuilder d = block(0.01, 1e-4);
  d.line("*RIGIDWALL_GEOMETRIC_FLAT").line("0,0,0").line("0,0,-0.2,0,0,1,0").line("1,0,0,1,1");
  weft::Model model = read(d);
  try {
    weft::Solver s(model, plugins(), quiet_run());
    FAIL() << "a geometric wall on rigid nodes was accepted";
  } catch (const weft::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("*RIGIDWALL_GEOMETRIC"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rigid body"), std::string::npos) << e.what();
  }
}

// Keyword errors: each names the file, the line of the field, the keyword and the field.
struct BadCard {
  std::string card2, card3, extra, field, needle;
  int line;  // deck line of the offending card
};

TEST(RigidBody, keyword_errors_name_file_line_keyword_field) {
  // Deck lines: 1 *KEYWORD, 2-3 termination, 4-5 timestep, 6-8 part, 9-10 section,
  // 11 *MAT_RIGID, 12 card 1, 13 card 2, 14 card 3.
  const BadCard cases[] = {
      {"2,0,0", "", "", "CMO", "CMO = 2", 13},
      {"-1,0,0", "", "", "CON1", "CON1 = 0: CMO = -1 needs the id of a *DEFINE_COORDINATE_", 13},
      {"-1,5,120000", "", "", "CON2", "CON2 = 120000 (CMO = -1) is not six 0/1 digits", 13},
      {"-1,5,1111111", "", "", "CON2", "CON2 = 1.11111e+06 (CMO = -1) is not six 0/1 digits", 13},
      {"1,8,0", "", "", "CON1", "CON1 = 8", 13},
      {"1,0,7.5", "", "", "CON2", "CON2 = 7.5", 13},
      {"0,0,0", "1.0", "", "LCO", "LCO = 1 not implemented", 14},
      {"0,0,0", "0,0,0,0,0,2", "", "V3", "V3 = 2 not implemented", 14},
  };
  for (const auto& c : cases) {
    DeckBuilder d = block(0.01, 1e-4, c.card2, c.card3);
    try {
      weft::ReadOptions ro;
      ro.validate = true;
      weft::read_deck_text(d.text() + "*END\n", "bad_rigid.k", *plugins(), ro);
      ADD_FAILURE() << c.needle << ": accepted";
    } catch (const weft::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("bad_rigid.k:" + std::to_string(c.line) + ": *MAT_RIGID"), std::string::npos) << m;
      EXPECT_NE(m.find(c.needle), std::string::npos) << m;
    }
  }
  {
    // N (coupling) on card 1.
    DeckBuilder d;
    d.line("*KEYWORD").line("*MAT_RIGID").line("1,7800,2e11,0.3,1");
    try {
      weft::ReadOptions ro;
      ro.validate = true;
      weft::read_deck_text(d.text() + "*END\n", "bad_n.k", *plugins(), ro);
      ADD_FAILURE() << "N accepted";
    } catch (const weft::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad_n.k:3: *MAT_RIGID 1: N = 1 not implemented"),
                std::string::npos) << e.what();
    }
  }
  struct KwCase {
    std::string text, needle;
  };
  const KwCase kw[] = {
      {"*PART_INERTIA\nblock\n1,1,1\n0,0,0,10,1,0\n1,0,0,1,0,1\n0,0,0,0,0,0\n",
       "kw.k:5: *PART_INERTIA 1: IRCS = 1 not implemented"},
      {"*PART_INERTIA\nblock\n1,1,1\n0,0,0,0,0,0\n1,0,0,1,0,1\n0,0,0,0,0,0\n",
       "kw.k:5: *PART_INERTIA 1: TM = 0"},
      {"*PART_INERTIA\nblock\n1,1,1\n0,0,0,1,0,0\n", "*PART_INERTIA 1: card 4 (IXX"},
      {"*CONSTRAINED_NODAL_RIGID_BODY\n7,3,5\n", "kw.k:3: *CONSTRAINED_NODAL_RIGID_BODY 7: CID = 3 not implemented"},
      {"*CONSTRAINED_NODAL_RIGID_BODY\n7,0,5,0,0,1\n", "kw.k:3: *CONSTRAINED_NODAL_RIGID_BODY 7: DRFLAG = 1 not implemented"},
      {"*CONSTRAINED_NODAL_RIGID_BODY\n7,0,5,0,0,0,1\n", "RRFLAG = 1 not implemented"},
      {"*CONSTRAINED_NODAL_RIGID_BODY\n7,0,5,9\n", "PNODE = 9 not implemented"},
      {"*CONSTRAINED_NODAL_RIGID_BODY_INERTIA\n7,0,5\n", "kw.k:2: *CONSTRAINED_NODAL_RIGID_BODY_INERTIA: option _INERTIA not implemented"},
      {"*CONSTRAINED_EXTRA_NODES_NODE\n0,5\n", "kw.k:3: *CONSTRAINED_EXTRA_NODES_NODE 0: PID = 0"},
  };
  for (const auto& c : kw) {
    try {
      weft::read_deck_text("*KEYWORD\n" + c.text + "*END\n", "kw.k", *plugins());
      ADD_FAILURE() << c.needle << ": accepted";
    } catch (const weft::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
    }
  }
}

// A rigid plate of bending shells (shell_bt, NIP 3: nodes with rotational dofs) tumbling: the
// body takes the translational lumped masses (a flat body: Izz = Ixx + Iyy), the nodes'
// angular velocities follow the body's.
TEST(RigidBody, rigid_shell_plate_tumbles_freely) {
  const double h = 1e-4;
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("0.1");
  d.fmt("*CONTROL_TIMESTEP\n%g,0.9", h);
  d.line("*PART").line("plate").line("1,1,1");
  d.line("*SECTION_SHELL").line("1,2,1.0,3").line("2e-3,2e-3,2e-3,2e-3");
  d.line("*MAT_RIGID").line("1,7800,2e11,0.3");
  d.shell_grid(4, 2, 0.4, 0.2, 1, 1, 1, -0.2, -0.1);
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,40,0,0,0\n0,0,0,1,1,1");
  weft::Model model = read(d);
  weft::Solver s(model, plugins(), quiet_run());
  const auto b0 = s.rigid_bodies()[0];
  EXPECT_NEAR(b0.mass, 7800 * 0.4 * 0.2 * 2e-3, 1e-12);
  EXPECT_NEAR(b0.inertia[8], b0.inertia[0] + b0.inertia[4], 1e-12 * b0.inertia[8]);
  const Eigen::Vector3d L0 = vec(b0.angular_momentum);
  const double ke0 = b0.kinetic;
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const auto b = s.rigid_bodies()[0];
  EXPECT_LT((vec(b.angular_momentum) - L0).norm(), 1e-13 * L0.norm());
  EXPECT_NEAR(b.kinetic, ke0, 1e-10 * ke0);
  EXPECT_NEAR(res.energies.kinetic, ke0, 1e-10 * ke0);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-9);
}

// A deformable elastic bar shares its end nodes with a rigid block that starts at 5 m/s along
// the bar: the block drags the bar. No external force: the bar's nodal momentum plus the body's
// stays the initial one to round-off; the energy goes into the bar's strain without error.
TEST(RigidBody, rigid_block_drags_attached_deformable_bar) {
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("1e-4");
  d.line("*PART").line("block").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_RIGID").line("1,7800,2e11,0.3");
  d.brick(1, 1, 1, 0.02, 0.02, 0.02, 1, 1, 1, -0.02, -0.01, -0.01);
  // Bar x in [0, 0.1]: nodes 2, 4, 6, 8 of the block are its first face (x = 0).
  d.line("*PART").line("bar").line("2,1,2");
  d.line("*MAT_ELASTIC").line("2,2700,70e9,0.33");
  d.line("*NODE");
  int id = 101;
  for (int i = 1; i <= 10; ++i)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j) d.fmt("%d,%.17g,%.17g,%.17g", id++, 0.01 * i, -0.01 + 0.02 * j, -0.01 + 0.02 * k);
  auto face = [](int i) {  // node ids of the bar face x = 0.01 i (i = 0: the block's face)
    if (i == 0) return std::array<int, 4>{2, 4, 8, 6};
    const int b = 101 + 4 * (i - 1);
    return std::array<int, 4>{b, b + 1, b + 3, b + 2};
  };
  d.line("*ELEMENT_SOLID");
  for (int i = 0; i < 10; ++i) {
    const auto a = face(i), c = face(i + 1);
    d.fmt("%d,2,%d,%d,%d,%d,%d,%d,%d,%d", 100 + i, a[0], c[0], c[1], a[1], a[3], c[3], c[2], a[2]);
  }
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,0,5,0,0\n0,0,0,0,0,0");
  weft::Model model = read(d, "drag.k");
  auto momentum = [](const weft::Solver& s) {
    double p = 0.0;
    for (int64_t i = s.node_index(101); i < s.n_nodes(); ++i) p += s.mass()[i] * s.v()[3 * i];
    return p + s.rigid_bodies()[0].mass * s.rigid_bodies()[0].velocity[0];
  };
  weft::Solver s0(model, plugins(), quiet_run());
  const double p0 = momentum(s0);
  double worst = 0.0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& s) { worst = std::max(worst, std::abs(momentum(s) - p0)); };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_LT(worst, 1e-12 * std::abs(p0));
  EXPECT_LT(s.rigid_bodies()[0].velocity[0], 4.99);  // the bar holds the block back
  EXPECT_GT(res.energies.internal, 1e-3 * res.energies.kinetic);
  // The largest error is the impulsive start's (the block jumps to 5 m/s against a bar at
  // rest): 6.45e-3, reached within the first 0.2 us (measured by shortening ENDTIM); then it
  // stays near 6e-4.
  EXPECT_LT(std::abs(res.energy_error_max), 1e-2);
  EXPECT_LT(std::abs(res.energy_error), 2e-3);
  std::printf("rigid block dragging a bar: |dp|/p %.2e, block vx %.4f, internal %.3e J, "
              "energy error max %.2e, at the end %.2e\n", worst / std::abs(p0),
              s.rigid_bodies()[0].velocity[0], res.energies.internal, res.energy_error_max,
              res.energy_error);
}

TEST(RigidBody, part_inertia_of_deformable_part_is_refused) {
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("1e-4");
  d.line("*PART_INERTIA").line("block").line("1,1,1");
  d.line("0,0,0,10.0,0,0").line("1,0,0,2,0,3").line("0,0,0,0,0,0");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_ELASTIC").line("1,7800,2e11,0.3");
  d.brick(1, 1, 1, 0.1, 0.1, 0.1, 1);
  weft::Model model = read(d, "pi.k");
  try {
    weft::Solver s(model, plugins(), quiet_run());
    FAIL() << "accepted";
  } catch (const weft::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pi.k:7: *PART_INERTIA 1: *PART_INERTIA of a part that is not of *MAT_RIGID"),
              std::string::npos) << e.what();
  }
}

// *MAT_RIGID CMO = -1: CON2 = 101111 in the skew system CON1 = 7 (x' along (1, 1, 1)) leaves the
// body one freedom, translation along the local y' axis. Gravity (global -z) and an initial
// velocity (1, 2, 3) with a spin both have components across y': the body must move exactly
// along y' (no drift across it beyond round-off, no rotation), its momentum along y' must be
// the discrete M (v0.y' - g (ez.y') (t + h/2)) exactly, and the energy must balance. Fails if the
// local axes are ignored (the body would move along global y), if the digits are read in
// another order (another axis would be free), or if the held components leak back.
TEST(RigidBody, cmo_minus_1_frees_one_local_axis_only) {
  const double g = 9.81, h = 1e-3;
  DeckBuilder d = block(0.3, h, "-1,7,101111");
  d.line("*DEFINE_COORDINATE_VECTOR").line("7,1,1,1,-1,1,0");
  d.line("*DEFINE_CURVE\n9\n0,1\n100,1");
  d.fmt("*LOAD_BODY_Z\n9,%g", g);
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,40,1,2,3\n0,0,0,1,2,3");
  weft::Model model = read(d, "cmo_local.k");
  const Eigen::Vector3d ex = Eigen::Vector3d(1, 1, 1).normalized();
  const Eigen::Vector3d ez = ex.cross(Eigen::Vector3d(-1, 1, 0)).normalized();
  const Eigen::Vector3d ey = ez.cross(ex);
  const Eigen::Vector3d v0(1, 2, 3);
  double worst_across = 0.0, worst_p = 0.0, worst_om = 0.0, worst_node = 0.0, travel = 0.0;
  int64_t corner = -1;
  Eigen::Vector3d corner0;
  auto o = quiet_run();
  weft::Solver s0(model, plugins(), quiet_run());
  corner = s0.node_index(24);
  for (int k = 0; k < 3; ++k) corner0[k] = s0.x()[3 * corner + k];
  const auto b0 = s0.rigid_bodies()[0];
  EXPECT_LT((vec(b0.velocity) - v0.dot(ey) * ey).norm(), 1e-14);
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    const Eigen::Vector3d c = vec(b.centre);
    worst_across = std::max(worst_across, (c - c.dot(ey) * ey).norm());
    travel = std::max(travel, std::abs(c.dot(ey)));
    // v^{n+1/2} after the cycle's kick, at t^{n+1} = time(): t + h/2 with t = time() - h.
    const double p = b.mass * (v0.dot(ey) - g * Eigen::Vector3d::UnitZ().dot(ey) * (sv.time() - 0.5 * h));
    worst_p = std::max(worst_p, std::abs(b.mass * vec(b.velocity).dot(ey) - p) / std::abs(p));
    worst_om = std::max(worst_om, vec(b.omega).norm() + vec(b.angular_momentum).norm());
    Eigen::Vector3d u;
    for (int k = 0; k < 3; ++k) u[k] = sv.x()[3 * corner + k] - corner0[k];
    worst_node = std::max(worst_node, (u - c).norm());
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_GT(travel, 0.1);  // it did move along y'
  EXPECT_LT(worst_across, 1e-14);
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_EQ(worst_om, 0.0);
  EXPECT_LT(worst_node, 1e-14);
  // As for the free block under the same load (constant_force_gives_exact_uniform_acceleration):
  // the body-load work is booked half a step ahead of the kinetic energy, O(h / t).
  EXPECT_LT(std::abs(res.energy_error_max), 0.6 * h / s.time() * 1.5 + 1e-12);
  std::printf("CMO -1, free along y': drift across %.2e m over %.3f m, |dp|/p %.2e, energy error "
              "max %.2e (end %.2e)\n", worst_across, travel, worst_p, res.energy_error_max, res.energy_error);
}

// CMO = -1 with only the rotation about the local z' axis free (CON2 = 111110): the body spins
// about z' at the projection of its initial spin, the centre does not move, the energy is kept.
// Fails if the rotation is held in global axes (omega would be along global z).
TEST(RigidBody, cmo_minus_1_spins_about_the_local_axis) {
  const double h = 1e-4, w = 30.0;
  DeckBuilder d = block(0.05, h, "-1,7,111110");
  d.line("*DEFINE_COORDINATE_VECTOR").line("7,1,1,1,-1,1,0");
  d.fmt("*INITIAL_VELOCITY_GENERATION\n1,2,%g,1,2,3\n0,0,0,1,2,3", w);
  weft::Model model = read(d);
  const Eigen::Vector3d ex = Eigen::Vector3d(1, 1, 1).normalized();
  const Eigen::Vector3d ez = ex.cross(Eigen::Vector3d(-1, 1, 0)).normalized();
  weft::Solver s(model, plugins(), quiet_run());
  const double ke0 = s.rigid_bodies()[0].kinetic;
  const double wz = w * Eigen::Vector3d(1, 2, 3).normalized().dot(ez);
  EXPECT_LT((vec(s.rigid_bodies()[0].omega) - wz * ez).norm(), 1e-12 * std::abs(wz));
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  const auto b = s.rigid_bodies()[0];
  EXPECT_LT((vec(b.omega) - wz * ez).norm(), 1e-12 * std::abs(wz));
  EXPECT_LT(vec(b.centre).norm(), 1e-15);
  EXPECT_NEAR(b.kinetic, ke0, 1e-12 * ke0);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
}

// CMO = 1 in global axes, every code: CON1 = c holds those translations, CON2 = c those rotations,
// under loads along x, y and z and an initial velocity and spin with all components. Held
// components stay exactly 0 (the centre does not move along them), free ones move. Fails if a
// code maps to other axes or a held component picks up the load or the initial velocity.
TEST(RigidBody, cmo_1_codes_hold_the_global_axes_they_name) {
  const bool mask[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                           {1, 1, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 1}};
  for (int code = 0; code < 8; ++code) {
    for (int which = 0; which < 2; ++which) {
      const int con1 = which == 0 ? code : 0, con2 = which == 1 ? code : 0;
      DeckBuilder d = block(0.02, 1e-4, "1," + std::to_string(con1) + "," + std::to_string(con2));
      d.line("*DEFINE_CURVE\n9\n0,1\n100,1");
      d.line("*LOAD_BODY_X\n9,3").line("*LOAD_BODY_Y\n9,-5").line("*LOAD_BODY_Z\n9,7");
      d.line("*INITIAL_VELOCITY_GENERATION\n1,2,20,1,2,3\n0,0,0,1,2,3");
      weft::Model model = read(d);
      weft::Solver s(model, plugins(), quiet_run());
      const auto c0 = s.rigid_bodies()[0].centre;  // the mesh's centre, 0 to round-off
      const auto res = s.run();
      ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
      const auto b = s.rigid_bodies()[0];
      const std::string what = "CON1 " + std::to_string(con1) + " CON2 " + std::to_string(con2);
      for (int k = 0; k < 3; ++k) {
        const bool t_held = which == 0 && mask[code][k], r_held = which == 1 && mask[code][k];
        if (t_held) {
          EXPECT_EQ(b.velocity[k], 0.0) << what << " axis " << k;
          EXPECT_EQ(b.centre[k], c0[k]) << what << " axis " << k;
        } else {
          EXPECT_GT(std::abs(b.centre[k]), 1e-3) << what << " axis " << k;
        }
        if (r_held) {
          EXPECT_EQ(b.omega[k], 0.0) << what << " axis " << k;
        } else if (!(which == 1 && code == 7)) {
          EXPECT_GT(std::abs(b.omega[k]), 0.1) << what << " axis " << k;
        }
      }
    }
  }
}

namespace {

// Point masses of a brick of hexahedra as the lumped mass matrix gives them: each element's
// mass / 8 at each of its corners (computed here, independently of the core).
struct PointMass {
  double m;
  Eigen::Vector3d x;
};
std::vector<PointMass> brick_points(int nx, int ny, int nz, double lx, double ly, double lz,
                                    Eigen::Vector3d x0, double rho) {
  std::vector<PointMass> out;
  const double me = rho * (lx / nx) * (ly / ny) * (lz / nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (int c = 0; c < 8; ++c)
          out.push_back({me / 8, x0 + Eigen::Vector3d(lx * (i + (c & 1)) / nx, ly * (j + ((c >> 1) & 1)) / ny,
                                                      lz * (k + ((c >> 2) & 1)) / nz)});
  return out;
}
void mass_props(const std::vector<PointMass>& p, double& M, Eigen::Vector3d& c, Eigen::Matrix3d& J) {
  M = 0.0;
  c.setZero();
  for (const auto& q : p) {
    M += q.m;
    c += q.m * q.x;
  }
  c /= M;
  J.setZero();
  for (const auto& q : p) {
    const Eigen::Vector3d r = q.x - c;
    J += q.m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
}

// Block A (part 1, rigid_block) and block B (part 2: 2x1x1 hexahedra, 0.2 x 0.1 x 0.1 m, apart
// from A) with *MAT_RIGID 2.
DeckBuilder two_blocks(double endtim, double dt, const std::string& merge) {
  DeckBuilder d = block(endtim, dt);
  d.line("*PART").line("block B").line("2,1,2");
  d.fmt("*MAT_RIGID\n2,%g,2e11,0.3", kRho);
  d.brick(2, 1, 1, 0.2, 0.1, 0.1, 2, 101, 101, 0.25, 0.05, 0.02);
  d.line("*CONSTRAINED_RIGID_BODIES").line(merge);
  return d;
}

}  // namespace

// *CONSTRAINED_RIGID_BODIES: block B joins block A's body. The merged body's mass, centre and
// inertia are the sums of the two blocks' point masses about the combined centre (computed
// here from the geometry); spinning about a skew axis it tumbles freely with its angular
// momentum conserved to round-off and its kinetic energy kept, and B's nodes stay at fixed
// distances from A's. Fails if the parts stay two bodies, if B's mass or its offset from the
// combined centre is left out of the inertia, or if B's nodes are not moved with the body.
TEST(RigidBody, constrained_rigid_bodies_merge_into_one_body) {
  const double w = 60.0, h = 1e-4;
  DeckBuilder d = two_blocks(0.3, h, "1,2");
  d.line("*SET_PART_LIST").line("5").line("1,2");
  d.fmt("*INITIAL_VELOCITY_GENERATION\n5,1,%g,0.2,0,0\n0,0,0,1,2,3", w);
  weft::Model model = read(d, "merge.k");
  std::vector<PointMass> pts = brick_points(kNx, kNy, kNz, kLx, kLy, kLz,
                                            Eigen::Vector3d(-kLx / 2, -kLy / 2, -kLz / 2), kRho);
  const auto pb = brick_points(2, 1, 1, 0.2, 0.1, 0.1, Eigen::Vector3d(0.25, 0.05, 0.02), kRho);
  pts.insert(pts.end(), pb.begin(), pb.end());
  double M;
  Eigen::Vector3d c;
  Eigen::Matrix3d J;
  mass_props(pts, M, c, J);
  weft::Solver s0(model, plugins(), quiet_run());
  const auto b0 = s0.rigid_bodies();
  ASSERT_EQ(b0.size(), 1u);
  EXPECT_EQ(b0[0].id, 1);
  EXPECT_EQ(b0[0].node_count, 24 + 12);
  EXPECT_NEAR(b0[0].mass, M, 1e-12 * M);
  EXPECT_LT((vec(b0[0].centre) - c).norm(), 1e-14);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(b0[0].inertia[k], J(k / 3, k % 3), 1e-12 * J.norm()) << k;
  // The summary books the merged body's mass on the lead part, none on the constrained one.
  const auto sum = s0.summary();
  ASSERT_EQ(sum.parts.size(), 2u);
  EXPECT_NEAR(sum.parts[0].mass + sum.parts[1].mass, M, 1e-12 * M);
  const Eigen::Vector3d L0 = vec(b0[0].angular_momentum);
  const double ke0 = b0[0].kinetic;
  // The initial spin about (1, 2, 3) through the origin: L about the combined centre = J w.
  const Eigen::Vector3d om0 = w * Eigen::Vector3d(1, 2, 3).normalized();
  EXPECT_LT((L0 - J * om0).norm(), 1e-12 * L0.norm());
  double worst_L = 0.0, worst_ke = 0.0, worst_rigid = 0.0;
  const double dist0 = node_distance(s0, 1, 112);
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    worst_L = std::max(worst_L, (vec(b.angular_momentum) - L0).norm() / L0.norm());
    worst_ke = std::max(worst_ke, std::abs(b.kinetic - ke0) / ke0);
    worst_rigid = std::max(worst_rigid, std::abs(node_distance(sv, 1, 112) - dist0) / dist0);
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_LT(worst_L, 1e-13);
  EXPECT_LT(worst_ke, 1e-6);
  EXPECT_LT(worst_rigid, 1e-12);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-10);
  // It turned: node 112 (a corner of B) is far from where it started.
  const int64_t i = s.node_index(112);
  EXPECT_GT(std::abs(s.x()[3 * i + 2] - 0.12), 0.05);
  std::printf("merged blocks tumbling: |dL|/|L| %.2e, |dKE|/KE %.2e, rigidity %.2e, energy error "
              "max %.2e\n", worst_L, worst_ke, worst_rigid, res.energy_error_max);
}

// IFLAG with a *PART_INERTIA lead: 1 keeps TM, the centre and the inertia of the card; 0 adds
// block B (parallel axes about the combined centre). Fails if IFLAG is ignored either way.
TEST(RigidBody, constrained_rigid_bodies_iflag_with_part_inertia) {
  for (int iflag : {0, 1}) {
    DeckBuilder d;
    d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("0.01");
    d.line("*PART_INERTIA").line("block").line("1,1,1");
    d.line("0,0,0,100.0,0,0").line("1,0,0,2,0,3").line("0,0,0,0,0,0");
    d.line("*SECTION_SOLID").line("1,1");
    d.fmt("*MAT_RIGID\n1,%g,2e11,0.3", kRho);
    d.brick(kNx, kNy, kNz, kLx, kLy, kLz, 1, 1, 1, -kLx / 2, -kLy / 2, -kLz / 2);
    d.line("*PART").line("block B").line("2,1,2");
    d.fmt("*MAT_RIGID\n2,%g,2e11,0.3", kRho);
    d.brick(2, 1, 1, 0.2, 0.1, 0.1, 2, 101, 101, 0.25, 0.05, 0.02);
    d.fmt("*CONSTRAINED_RIGID_BODIES\n1,2,%d", iflag);
    weft::Model model = read(d);
    weft::Solver s(model, plugins(), quiet_run());
    const auto b = s.rigid_bodies();
    ASSERT_EQ(b.size(), 1u);
    if (iflag == 1) {
      EXPECT_EQ(b[0].mass, 100.0);
      EXPECT_EQ(b[0].centre[0], 0.0);
      EXPECT_EQ(b[0].inertia[0], 1.0);
      EXPECT_EQ(b[0].inertia[8], 3.0);
    } else {
      double Mb;
      Eigen::Vector3d cb;
      Eigen::Matrix3d Jb;
      mass_props(brick_points(2, 1, 1, 0.2, 0.1, 0.1, Eigen::Vector3d(0.25, 0.05, 0.02), kRho), Mb, cb, Jb);
      const double M = 100.0 + Mb;
      const Eigen::Vector3d c = Mb * cb / M;
      auto shift = [](double m, const Eigen::Vector3d& e) {
        return Eigen::Matrix3d(m * (e.squaredNorm() * Eigen::Matrix3d::Identity() - e * e.transpose()));
      };
      const Eigen::Matrix3d J = Eigen::Vector3d(1, 2, 3).asDiagonal().toDenseMatrix() + shift(100.0, -c) +
                                Jb + shift(Mb, cb - c);
      EXPECT_NEAR(b[0].mass, M, 1e-12 * M);
      EXPECT_LT((vec(b[0].centre) - c).norm(), 1e-15);
      for (int k = 0; k < 9; ++k) EXPECT_NEAR(b[0].inertia[k], J(k / 3, k % 3), 1e-12 * J.norm()) << k;
    }
  }
}

// Merges that cannot be: a deformable part, a part merged twice, a loop; each names the card.
TEST(RigidBody, constrained_rigid_bodies_errors_name_the_card) {
  struct Case {
    std::string merge, needle;
  };
  const Case cases[] = {
      {"1,3", "PIDC = 3 is not a part of *MAT_RIGID"},
      {"1,2\n3,2", "PIDL = 3 is not a part of *MAT_RIGID"},
      {"1,2\n1,2", "PIDC = 2 is merged into part 1 'block' already (merr.k:"},
      {"1,2\n2,1", "close a loop"},
      {"1,2,2", "IFLAG = 2 not in {0, 1}"},
  };
  for (const auto& c : cases) {
    DeckBuilder d = two_blocks(0.01, 1e-4, c.merge);
    d.line("*PART").line("soft").line("3,1,3");
    d.line("*MAT_ELASTIC").line("3,7800,2e11,0.3");
    d.brick(1, 1, 1, 0.1, 0.1, 0.1, 3, 201, 201, 1.0, 0, 0);
    try {
      weft::Model model = read(d, "merr.k");
      weft::Solver s(model, plugins(), quiet_run());
      ADD_FAILURE() << c.needle << ": accepted";
    } catch (const weft::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("merr.k:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("*CONSTRAINED_RIGID_BODIES"), std::string::npos) << e.what();
    }
  }
}

namespace {

// A rigid block (part 1) with a 10-element elastic bar (part 2) attached to its +x face, as in
// rigid_block_drags_attached_deformable_bar.
DeckBuilder block_with_bar(double endtim) {
  DeckBuilder d;
  d.line("*KEYWORD").fmt("*CONTROL_TERMINATION\n%g", endtim);
  d.line("*PART").line("block").line("1,1,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*MAT_RIGID").line("1,7800,2e11,0.3");
  d.brick(1, 1, 1, 0.02, 0.02, 0.02, 1, 1, 1, -0.02, -0.01, -0.01);
  d.line("*PART").line("bar").line("2,1,2");
  d.line("*MAT_ELASTIC").line("2,2700,70e9,0.33");
  d.line("*NODE");
  int id = 101;
  for (int i = 1; i <= 10; ++i)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j) d.fmt("%d,%.17g,%.17g,%.17g", id++, 0.01 * i, -0.01 + 0.02 * j, -0.01 + 0.02 * k);
  auto face = [](int i) {
    if (i == 0) return std::array<int, 4>{2, 4, 8, 6};
    const int b = 101 + 4 * (i - 1);
    return std::array<int, 4>{b, b + 1, b + 3, b + 2};
  };
  d.line("*ELEMENT_SOLID");
  for (int i = 0; i < 10; ++i) {
    const auto a = face(i), c = face(i + 1);
    d.fmt("%d,2,%d,%d,%d,%d,%d,%d,%d,%d", 100 + i, a[0], c[0], c[1], a[1], a[3], c[3], c[2], a[2]);
  }
  return d;
}

}  // namespace

// *BOUNDARY_PRESCRIBED_MOTION_RIGID_ID, VAD 0: the block's x velocity follows SF x curve (a
// ramp to 2 m/s over 20 us, SF 2.5: 5 m/s) from BIRTH 5 us to DEATH 80 us while it pulls the
// elastic bar; before BIRTH it moves with its initial 1 m/s, after DEATH it is free (the bar
// pulls it back). Checked every cycle: v^{n+1/2} = SF f(t^{n+1/2}) to round-off in the window; y
// and z stay 0. The work of the prescribed motion is external work: the energy balances (the
// bar's strain energy and kinetic energy come from it). Fails if the curve is not followed, if
// BIRTH/DEATH are ignored, or if the work is not booked (the energy error would be ~100 %).
TEST(RigidBody, prescribed_motion_rigid_velocity_follows_curve_energy_balanced) {
  DeckBuilder d = block_with_bar(1.2e-4);
  d.line("*DEFINE_CURVE\n7\n0,0\n2e-5,2\n1,2");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID_ID").line("3,pull the bar").line("1,1,0,7,2.5,0,8e-5,5e-6");
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,0,1,0,0\n0,0,0,0,0,0");
  weft::Model model = read(d, "bpmr.k");
  double worst = 0.0, worst_yz = 0.0, before = 0.0, after_death = 0.0;
  int in_window = 0;
  auto o = quiet_run();
  double t_prev = 0.0;
  o.on_cycle = [&](const weft::Solver& sv) {
    // on_cycle runs after the position update: time() = t^{n+1}, velocity = v^{n+1/2}.
    const auto b = sv.rigid_bodies()[0];
    const double t1 = sv.time(), th = 0.5 * (t_prev + t1);
    t_prev = t1;
    worst_yz = std::max(worst_yz, std::abs(b.velocity[1]) + std::abs(b.velocity[2]));
    if (t1 >= 5e-6 && t1 <= 8e-5) {
      ++in_window;
      worst = std::max(worst, std::abs(b.velocity[0] - 2.5 * ramp(th, 2e-5, 2.0)));
    } else if (t1 < 5e-6) {
      before = std::max(before, std::abs(b.velocity[0] - 2.5 * ramp(th, 2e-5, 2.0)));
    } else {
      after_death = std::max(after_death, std::abs(b.velocity[0] - 5.0));
    }
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_GT(in_window, 20);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_yz, 1e-12);    // round-off of the bar's forces
  EXPECT_GT(before, 0.1);        // free before BIRTH: not on the curve
  EXPECT_GT(after_death, 1e-3);  // free after DEATH: the stretched bar slows it
  EXPECT_GT(res.energies.external_work, 0.0);
  EXPECT_GT(res.energies.internal, 1e-3 * res.energies.kinetic);
  // As in rigid_block_drags_attached_deformable_bar, the largest error is the impulsive start
  // of the block against the bar at rest (6.3e-3 in the first microseconds); the balance at the
  // end is 5e-5. Without the prescribed work booked it would be of order 1.
  EXPECT_LT(std::abs(res.energy_error_max), 1e-2);
  EXPECT_LT(std::abs(res.energy_error), 5e-4);
  std::printf("prescribed rigid velocity: |v - SF f| %.2e m/s over %d cycles, external work %.4e J, "
              "internal %.3e J, energy error max %.2e (end %.2e)\n", worst, in_window,
              res.energies.external_work, res.energies.internal, res.energy_error_max, res.energy_error);
}

// VAD 2 (displacement from the initial position) and VAD 1 (acceleration) of a free rigid block:
// the centre is at SF u(t) at every t^{n+1}; the velocity is v0 + SF a (t + h/2). The energy
// balances to round-off. Fails if either is read as a velocity or the offsets are wrong.
TEST(RigidBody, prescribed_motion_rigid_displacement_and_acceleration) {
  const double h = 1e-4;
  DeckBuilder d = block(0.05, h);
  d.line("*DEFINE_CURVE\n7\n0,0\n0.02,0.01\n0.05,-0.02");
  d.line("*DEFINE_CURVE\n8\n0,3\n1,3");
  d.line("*BOUNDARY_PRESCRIBED_MOTION_RIGID").line("1,2,2,7,2.0").line("1,3,1,8,-1.5");
  d.line("*INITIAL_VELOCITY_GENERATION\n1,2,0,0,0,0.4\n0,0,0,0,0,0");
  weft::Model model = read(d, "bpmr2.k");
  weft::Solver s0(model, plugins(), quiet_run());
  const auto c0 = s0.rigid_bodies()[0].centre;
  auto u = [](double t) { return t < 0.02 ? 0.01 * t / 0.02 : 0.01 - 0.03 * (t - 0.02) / 0.03; };
  double worst_u = 0.0, worst_a = 0.0;
  auto o = quiet_run();
  o.on_cycle = [&](const weft::Solver& sv) {
    const auto b = sv.rigid_bodies()[0];
    worst_u = std::max(worst_u, std::abs(b.centre[1] - c0[1] - 2.0 * u(sv.time())));
    worst_a = std::max(worst_a, std::abs(b.velocity[2] - (0.4 - 4.5 * (sv.time() - 0.5 * h))));
  };
  weft::Solver s(model, plugins(), o);
  const auto res = s.run();
  ASSERT_EQ(res.status, weft::RunResult::Status::completed) << res.message;
  EXPECT_LT(worst_u, 1e-15);
  EXPECT_LT(worst_a, 1e-13);
  EXPECT_LT(std::abs(res.energy_error_max), 1e-9);
  std::printf("prescribed rigid displacement / acceleration: |x - SF u| %.2e m, |v - v(t)| %.2e m/s, "
              "energy error max %.2e\n", worst_u, worst_a, res.energy_error_max);
}
