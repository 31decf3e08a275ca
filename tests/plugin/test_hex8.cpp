// hex8 plugin: the real .so through the real loader, driven like the core drives it (x^n,
// v^{n-1/2}, dt^{n-1/2}; first cycle dt = 0) with a test-local linear-elastic material.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "params/resolve.h"
#include "plugin/loader.h"
#include "weft/element.h"
#include "weft/material.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Hypoelastic isotropic law for the tests: sigma += lambda tr(deps) I + 2 G deps.
class SolidTestElastic final : public weft::Material {
 public:
  SolidTestElastic(double rho, double e, double nu) : rho_(rho), e_(e), nu_(nu) {}
  weft::MaterialInfo info() const override {
    weft::MaterialInfo m;
    m.density = rho_;
    m.youngs = e_;
    m.poisson = nu_;
    m.bulk = bulk();
    m.shear = shear();
    return m;
  }
  weft::Status update(weft::MaterialBatch& b) const override {
    const double g = shear(), lam = bulk() - 2.0 * g / 3.0;
    for (int32_t i = 0; i < b.n; ++i) {
      const double* d = b.deps + 6 * i;
      const double* so = b.sig_old + 6 * i;
      double* sn = b.sig_new + 6 * i;
      const double tr = d[0] + d[1] + d[2];
      for (int k = 0; k < 3; ++k) sn[k] = so[k] + lam * tr + 2.0 * g * d[k];
      for (int k = 3; k < 6; ++k) sn[k] = so[k] + g * d[k];  // engineering shear
      b.sound_speed[i] = wave_speed();
    }
    return weft::Status::ok;
  }
  double bulk() const { return e_ / (3.0 * (1.0 - 2.0 * nu_)); }
  double shear() const { return e_ / (2.0 * (1.0 + nu_)); }
  double p_modulus() const { return bulk() + 4.0 * shear() / 3.0; }
  double wave_speed() const { return std::sqrt(p_modulus() / rho_); }
  double rho() const { return rho_; }

 private:
  double rho_, e_, nu_;
};

const weft::Registry& registry() {
  static std::shared_ptr<weft::Registry> reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  return *reg;
}

const weft::ElementFactory& factory() {
  const weft::ElementFactory* f = registry().find_element("hex8");
  if (!f) throw std::runtime_error("hex8.so not found in " WEFT_PLUGIN_BUILD_DIR);
  return *f;
}

weft::ElementConfig make_config(const weft::MaterialInfo& mi,
                                std::map<std::string, double> hg = {},
                                std::map<std::string, double> sec = {}) {
  weft::ElementConfig c;
  for (const auto& d : factory().spec.defs()) c.section.set(d.name, d.fallback);
  c.section.set("ELFORM", 1);
  for (const auto& [k, v] : sec) c.section.set(k, v);
  c.hourglass.set("IHQ", 1);
  c.hourglass.set("QM", 0.1);
  c.hourglass.set("IBQ", 0);
  c.hourglass.set("Q1", 1.5);
  c.hourglass.set("Q2", 0.06);
  c.hourglass.set("QB", 0.1);
  c.hourglass.set("QW", 0.1);
  for (const auto& [k, v] : hg) c.hourglass.set(k, v);
  c.material = mi;
  return c;
}

struct Group {
  std::shared_ptr<weft::Element> el;
  weft::ElementTraits tr;
  std::shared_ptr<weft::Material> mat;
  int32_t n = 0, npe = 0;
  std::vector<int32_t> conn;
  std::vector<double> x0, x, v, force, stress, estate, sdt, ie, he, scratch, ms, mass, mstate;
  std::vector<uint8_t> alive;
  double t = 0.0;
  int cycles = 0;
  int32_t bad = -1;

  Group(std::shared_ptr<weft::Material> m, const weft::ElementConfig& cfg,
        std::vector<double> nodes, std::vector<int32_t> c)
      : mat(std::move(m)), conn(std::move(c)), x0(std::move(nodes)) {
    el = factory().create(cfg);
    tr = el->traits();
    npe = tr.nodes_per_element;
    n = static_cast<int32_t>(conn.size()) / npe;
    x = x0;
    v.assign(x0.size(), 0.0);
    force.assign(n * npe * 3, 0.0);
    stress.assign(n * 6, 0.0);
    estate.assign(n * tr.state_size, 0.0);
    sdt.assign(n, 0.0);
    ie.assign(n, 0.0);
    he.assign(n, 0.0);
    scratch.assign(n * tr.scratch_size, 0.0);
    ms.assign(n, 1.0);
    mass.assign(n * npe, 0.0);
    alive.assign(n, 1);
    const int32_t ms_size = mat->info().state_size;
    mstate.assign(static_cast<size_t>(n) * ms_size, 0.0);
    if (ms_size > 0) mat->init_state(n, mstate.data());
  }
  weft::Status init(const double* sig0 = nullptr) {
    weft::ElementInitBlock b;
    b.n = n;
    b.conn = conn.data();
    b.x0 = x0.data();
    b.initial_stress = sig0;
    b.stress = stress.data();
    b.elem_state = estate.data();
    b.nodal_mass = mass.data();
    b.stable_dt = sdt.data();
    b.material = mat.get();
    const weft::Status s = el->init(b);
    bad = b.bad_index;
    return s;
  }
  weft::ElementBlock block(double dt) {
    weft::ElementBlock b;
    b.n = n;
    b.conn = conn.data();
    b.nodes = weft::NodalView{static_cast<int32_t>(x.size() / 3), x.data(), v.data(), x0.data()};
    b.dt = dt;
    b.force = force.data();
    b.stress = stress.data();
    b.mat_state = mstate.empty() ? nullptr : mstate.data();
    b.elem_state = estate.data();
    b.alive = alive.data();
    b.stable_dt = sdt.data();
    b.internal_energy = ie.data();
    b.hourglass_energy = he.data();
    b.scratch = scratch.data();
    b.mass_scale = ms.data();
    b.material = mat.get();
    return b;
  }
  weft::Status cycle(double dt) {
    weft::ElementBlock b = block(dt);
    const weft::Status s = el->internal_forces(b);
    bad = b.bad_index;
    ++cycles;
    return s;
  }
  std::vector<double> assembled() const {
    std::vector<double> f(x.size(), 0.0);
    for (int32_t e = 0; e < n; ++e)
      for (int a = 0; a < npe; ++a)
        for (int i = 0; i < 3; ++i) f[3 * conn[e * npe + a] + i] += force[(e * npe + a) * 3 + i];
    return f;
  }
  double state(int32_t e, const std::string& name) const {
    const auto it = std::find(tr.state_names.begin(), tr.state_names.end(), name);
    if (it == tr.state_names.end()) throw std::runtime_error("no state " + name);
    return estate[e * tr.state_size + (it - tr.state_names.begin())];
  }
  weft::Status drive(const std::function<void(double, std::vector<double>&)>& pos, double t_end,
                     int steps) {
    if (cycles == 0) {
      pos(t, x);
      std::fill(v.begin(), v.end(), 0.0);
      if (const weft::Status s = cycle(0.0); s != weft::Status::ok) return s;
    }
    const double dt = (t_end - t) / steps;
    std::vector<double> xp;
    for (int k = 1; k <= steps; ++k) {
      xp = x;
      t += dt;
      pos(t, x);
      for (size_t i = 0; i < x.size(); ++i) v[i] = (x[i] - xp[i]) / dt;
      if (const weft::Status s = cycle(dt); s != weft::Status::ok) return s;
    }
    return weft::Status::ok;
  }
};

double sum(const std::vector<double>& a) {
  double s = 0.0;
  for (double x : a) s += x;
  return s;
}

double max_abs(const double* a, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::fabs(a[i]));
  return m;
}

std::array<double, 9> rotation(std::array<double, 3> ax, double th) {
  const double l = std::sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
  for (auto& a : ax) a /= l;
  const double c = std::cos(th), s = std::sin(th), k = 1.0 - c;
  const double x = ax[0], y = ax[1], z = ax[2];
  return {c + x * x * k,     x * y * k - z * s, x * z * k + y * s,
          y * x * k + z * s, c + y * y * k,     y * z * k - x * s,
          z * x * k - y * s, z * y * k + x * s, c + z * z * k};
}

std::array<double, 6> rotate_voigt(const std::array<double, 9>& r, const double* s) {
  const double m[3][3] = {{s[0], s[3], s[5]}, {s[3], s[1], s[4]}, {s[5], s[4], s[2]}};
  double o[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double acc = 0.0;
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) acc += r[3 * i + p] * m[p][q] * r[3 * j + q];
      o[i][j] = acc;
    }
  return {o[0][0], o[1][1], o[2][2], o[0][1], o[1][2], o[2][0]};
}

// Lead-like constants in t-mm-s-MPa units.
constexpr double kRho = 11.27e-9, kE = 17e3, kNu = 0.4;

std::shared_ptr<SolidTestElastic> lead() {
  return std::make_shared<SolidTestElastic>(kRho, kE, kNu);
}

/// Box [0,a]x[0,b]x[0,c] in LS-DYNA node order.
std::vector<double> box(double a, double b, double c) {
  return {0, 0, 0, a, 0, 0, a, b, 0, 0, b, 0, 0, 0, c, a, 0, c, a, b, c, 0, b, c};
}

/// An irregular single hexahedron (every face warped).
std::vector<double> irregular_hex() {
  return {0.02, -0.05, 0.01, 1.1, 0.03, -0.04, 1.05, 0.95, 0.06, -0.08, 1.02, -0.02,
          0.04, 0.07, 0.93, 0.97, -0.06, 1.08, 1.12, 1.04, 1.01, 0.05, 0.91, 1.05};
}

// LS-DYNA hourglass base vectors (eta zeta, zeta xi, xi eta, xi eta zeta).
constexpr double kGamma[4][8] = {{1, 1, -1, -1, -1, -1, 1, 1},
                                 {1, -1, -1, 1, -1, 1, 1, -1},
                                 {1, -1, 1, -1, 1, -1, 1, -1},
                                 {-1, 1, -1, 1, 1, -1, 1, -1}};

// ---------------------------------------------------------------------------------------------

TEST(Hex8, registry_serves_elform_1_0_2_and_describes_what_runs) {
  for (int elform : {1, 0, 2}) {
    const weft::ElementFactory* f = registry().element_for("*SECTION_SOLID", elform);
    ASSERT_NE(f, nullptr) << elform;
    EXPECT_EQ(f->name, "hex8");
  }
  auto m = lead();
  auto el = factory().create(make_config(m->info(), {{"IHQ", 4}}));
  EXPECT_NE(el->describe().find("constant-stress 1-point hexahedron"), std::string::npos);
  EXPECT_NE(el->describe().find("stiffness"), std::string::npos) << el->describe();
  auto el6 = factory().create(make_config(m->info(), {{"IHQ", 6}, {"QM", 1.0}}));
  EXPECT_NE(el6->describe().find("IHQ 6 run as assumed-strain stiffness"), std::string::npos)
      << el6->describe();
  EXPECT_FALSE(el->traits().is_shell);
  EXPECT_EQ(el->traits().nodes_per_element, 8);
  auto el2 = factory().create(make_config(m->info(), {{"IHQ", 4}}, {{"ELFORM", 2}}));
  EXPECT_NE(el2->describe().find("ELFORM 2 read: selectively reduced 8-point hexahedron"),
            std::string::npos)
      << el2->describe();
  EXPECT_NE(el2->describe().find("no hourglass control"), std::string::npos) << el2->describe();
  EXPECT_NE(el2->describe().find("IHQ 4"), std::string::npos) << el2->describe();
  // Element-owned state: 4 volume entries + 8 points x (6 stresses + material history).
  weft::MaterialInfo mi = m->info();
  mi.state_size = 9;
  auto el3 = factory().create(make_config(mi, {}, {{"ELFORM", 2}}));
  EXPECT_EQ(el3->traits().state_size, 4 + 8 * (6 + 9));
  EXPECT_EQ(el3->traits().state_names.size(), 4u + 8u * (6u + 9u));
}

TEST(Hex8, check_rejects_unimplemented_hourglass_and_elform) {
  auto m = lead();
  const auto& chk = factory().check;
  EXPECT_TRUE(chk(make_config(m->info())).empty());
  EXPECT_TRUE(chk(make_config(m->info(), {{"IHQ", 5}})).empty());
  EXPECT_TRUE(chk(make_config(m->info(), {{"IHQ", 6}, {"QM", 1.0}})).empty());
  EXPECT_TRUE(chk(make_config(m->info(), {}, {{"ELFORM", 0}})).empty());
  auto e = chk(make_config(m->info(), {{"IHQ", 7}}));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("IHQ = 7"), std::string::npos) << e[0];
  EXPECT_NE(e[0].find("not implemented"), std::string::npos) << e[0];
  EXPECT_TRUE(chk(make_config(m->info(), {{"IHQ", 4}}, {{"ELFORM", 2}})).empty());
  e = chk(make_config(m->info(), {}, {{"ELFORM", 3}}));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("ELFORM = 3"), std::string::npos) << e[0];
  e = chk(make_config(m->info(), {{"QM", -0.1}}));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("QM"), std::string::npos) << e[0];
}

// The distorted 8-element patch of the patch tests: a 2 x 2 x 2 cube of unit hexahedra with
// the interior node, three face centres and an edge midpoint moved (face nodes stay in their
// faces). Nodes 0-26, i fastest.
struct DistortedPatch {
  std::vector<double> nodes;
  std::vector<int32_t> conn;
  DistortedPatch() {
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          nodes.push_back(i);
          nodes.push_back(j);
          nodes.push_back(k);
        }
    move(13, 1.12, 0.93, 1.07);  // interior
    move(4, 1.1, 0.9, 0.0);      // bottom face centre (stays in its face)
    move(10, 0.92, 0.0, 1.1);    // front face centre
    move(14, 2.0, 1.05, 0.9);    // right face centre
    move(1, 1.1, 0.0, 0.0);      // an edge midpoint
    auto id = [](int i, int j, int k) { return i + 3 * j + 9 * k; };
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
          for (int c : {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                        id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
                        id(i, j + 1, k + 1)})
            conn.push_back(c);
  }
  void move(int id, double x, double y, double z) {
    nodes[3 * id] = x;
    nodes[3 * id + 1] = y;
    nodes[3 * id + 2] = z;
  }
};

// Patch test: 8 irregular hexahedra filling a cube (interior node and several face/edge nodes
// moved), a linear displacement field with stretch, shear and rotation imposed incrementally.
// The uniform-gradient operator reproduces linear fields exactly: every element carries the
// same stress (1e-9 relative, round-off) and the interior node has zero residual (1e-9 of a
// nodal force); the Flanagan-Belytschko hourglass vectors are orthogonal to the field, so no
// control (IHQ 1, 4, 6) makes hourglass energy. Bulk viscosity is off (Q1 = Q2 = 0) because
// its pressure depends on the element size, which is not uniform in an irregular patch.
TEST(Hex8, patch_test_uniform_stress_and_zero_interior_residual) {
  DistortedPatch patch;
  std::vector<double>& nodes = patch.nodes;
  const std::vector<int32_t>& conn = patch.conn;
  const double g[3][3] = {{2e-4, 1e-4, 0.5e-4}, {0.3e-4, -1e-4, 0.7e-4}, {-0.4e-4, 0.2e-4, 1.5e-4}};
  for (int ihq : {1, 4, 6}) {
    auto m = lead();
    Group grp(m, make_config(m->info(), {{"IHQ", ihq}, {"Q1", 0.0}, {"Q2", 0.0}}), nodes, conn);
    ASSERT_EQ(grp.init(), weft::Status::ok);
    auto pos = [&](double t, std::vector<double>& x) {
      for (int a = 0; a < 27; ++a)
        for (int i = 0; i < 3; ++i) {
          double u = 0.0;
          for (int j = 0; j < 3; ++j) u += g[i][j] * nodes[3 * a + j];
          x[3 * a + i] = nodes[3 * a + i] + t * u;
        }
    };
    ASSERT_EQ(grp.drive(pos, 1.0, 40), weft::Status::ok);
    const double smax = max_abs(grp.stress.data(), 6);
    ASSERT_GT(smax, 0.1);
    for (int e = 1; e < 8; ++e)
      for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(grp.stress[6 * e + k], grp.stress[k], 1e-9 * smax) << e << " " << k;
    // Small-strain reference; the hypoelastic sum differs by O(|g|) = 2e-4 relative.
    const double lam = m->bulk() - 2.0 * m->shear() / 3.0, mu = m->shear();
    const double tr = g[0][0] + g[1][1] + g[2][2];
    const double ref[6] = {lam * tr + 2 * mu * g[0][0], lam * tr + 2 * mu * g[1][1],
                           lam * tr + 2 * mu * g[2][2], mu * (g[0][1] + g[1][0]),
                           mu * (g[1][2] + g[2][1]),    mu * (g[2][0] + g[0][2])};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(grp.stress[k], ref[k], 2e-3 * smax) << k;
    const auto f = grp.assembled();
    const double fscale = smax * 1.0;  // stress x face area of one element
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[3 * 13 + i], 0.0, 1e-9 * fscale) << i;
    EXPECT_LT(std::fabs(sum(grp.he)), 1e-12 * sum(grp.ie)) << "IHQ " << ihq;
    // Relative volume follows det(I + g) (to O(|g|^2)).
    EXPECT_NEAR(grp.state(0, "relative_volume"), 1.0 + tr, 1e-7);
  }
}

// Rigid motion of an element's 8 nodes over t in [0, 1]: a quarter turn about `axis` through
// (0.5, 0.5, 0.5) and a drift of 0.2 along every axis.
static std::function<void(double, std::vector<double>&)> quarter_turn_and_drift(
    const std::vector<double>& nodes, const std::array<double, 3>& axis) {
  return [nodes, axis](double t, std::vector<double>& x) {
    const auto r = rotation(axis, 0.5 * kPi * t);
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) {
        double s = 0.0;
        for (int j = 0; j < 3; ++j) s += r[3 * i + j] * (nodes[3 * a + j] - 0.5);
        x[3 * a + i] = 0.5 + s + 0.2 * t;
      }
  };
}

// A stressed irregular hexahedron turned rigidly 90 degrees about a skew axis in 40 steps:
// the global stress must turn exactly as R sigma0 R^T (1e-10 relative: with the mid-step
// velocity gradient the Hughes-Winget increment is the exact rigid rotation), the volume stays
// and no hourglass energy appears (IHQ 1, 4, 6).
TEST(Hex8, rigid_rotation_rotates_stress_objectively) {
  const auto nodes = irregular_hex();
  const double sig0[6] = {80.0, -20.0, 35.0, 12.0, -7.0, 25.0};
  const std::array<double, 3> axis = {1.0, 2.0, 2.0};
  for (int ihq : {1, 4, 6}) {
    auto m = lead();
    Group grp(m, make_config(m->info(), {{"IHQ", ihq}, {"QM", ihq == 6 ? 1.0 : 0.1}}), nodes,
              {0, 1, 2, 3, 4, 5, 6, 7});
    ASSERT_EQ(grp.init(sig0), weft::Status::ok);
    const double v0 = grp.state(0, "volume0");
    const auto pos = quarter_turn_and_drift(nodes, axis);
    ASSERT_EQ(grp.drive(pos, 1.0, 40), weft::Status::ok);
    const auto expect = rotate_voigt(rotation(axis, 0.5 * kPi), sig0);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(grp.stress[k], expect[k], 1e-10 * 80.0) << k;
    EXPECT_NEAR(grp.state(0, "volume"), v0, 1e-12 * v0);
    EXPECT_NEAR(grp.he[0], 0.0, 1e-12 * 80.0 * v0) << "IHQ " << ihq;
  }
}

// Simple shear v_x = gamma_dot y of a unit cube: the Hughes-Winget rotation must integrate the
// Jaumann rate, whose hypoelastic answer is sigma_xy = G sin(gamma), sigma_xx = -sigma_yy =
// G (1 - cos gamma) (Dienes 1979); to 1e-4 of G with 2000 steps to gamma = 0.5: the increment
// is added after the rotation (as LS-DYNA does), a first-order lag of about G gamma dgamma / 2
// = 0.6e-4 G here (400 steps give 3e-4 G).
TEST(Hex8, simple_shear_follows_jaumann_rate) {
  auto m = lead();
  const auto nodes = box(1, 1, 1);
  Group grp(m, make_config(m->info(), {{"QM", 0.0}}), nodes, {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  const double gam = 0.5;
  auto pos = [&](double t, std::vector<double>& x) {
    x = nodes;
    for (int a = 0; a < 8; ++a) x[3 * a] += gam * t * nodes[3 * a + 1];
  };
  ASSERT_EQ(grp.drive(pos, 1.0, 2000), weft::Status::ok);
  const double g = m->shear();
  EXPECT_NEAR(grp.stress[3], g * std::sin(gam), 1e-4 * g);
  EXPECT_NEAR(grp.stress[0], g * (1.0 - std::cos(gam)), 1e-4 * g);
  EXPECT_NEAR(grp.stress[1], -g * (1.0 - std::cos(gam)), 1e-4 * g);
  EXPECT_NEAR(grp.stress[2], 0.0, 1e-12 * g);
}

// Viscous control (IHQ 1) against the x-velocity mode v = V Gamma_1 of a unit cube: the
// internal force must point along the velocity at every node (the core subtracts it, so the
// mode is resisted), with the documented magnitude a_h (Gamma.v) Gamma, a_h = QM rho c V^(2/3)/4
// (1e-6 relative: the mid-step cube is distorted by dt v/2 = 5e-10), and hourglass energy
// f.v dt > 0. The mode is strain free, so the stress stays ~0.
TEST(Hex8, viscous_hourglass_opposes_velocity) {
  auto m = lead();
  const double qm = 0.1, vel = 1.0, dt = 1e-9;
  Group grp(m, make_config(m->info(), {{"IHQ", 1}, {"QM", qm}}), box(1, 1, 1),
            {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  ASSERT_EQ(grp.cycle(0.0), weft::Status::ok);
  for (int a = 0; a < 8; ++a) grp.v[3 * a] = vel * kGamma[0][a];
  ASSERT_EQ(grp.cycle(dt), weft::Status::ok);
  const double ah = qm * kRho * m->wave_speed() / 4.0;
  double fv = 0.0;
  for (int a = 0; a < 8; ++a) {
    const double fx = grp.force[3 * a];
    EXPECT_GT(fx * grp.v[3 * a], 0.0) << a;
    EXPECT_NEAR(fx, ah * 8.0 * vel * kGamma[0][a], 1e-6 * ah * 8.0 * vel) << a;
    fv += fx * grp.v[3 * a];
  }
  EXPECT_GT(grp.he[0], 0.0);
  // Trapezoidal booking (f_old + f_new)/2 . v dt, with no resistance before this step.
  EXPECT_NEAR(grp.he[0], 0.5 * fv * dt, 1e-6 * fv * dt);
  EXPECT_LT(max_abs(grp.stress.data(), 6), 1e-6 * kE * 1e-9 * vel);
}

// Stiffness control (IHQ 4): the mode displacement d Gamma_3 (xi eta, in z) imposed in 100
// steps stores energy 1/2 f.u (1e-3 relative: gamma moves with the distortion, O(d) = 1e-5)
// with the documented stiffness f = QM (K + 4G/3) (3/2) d Gamma for the unit cube; unloading
// releases it (energy and force back below 1e-3 of the peak).
TEST(Hex8, stiffness_hourglass_stores_energy) {
  auto m = lead();
  const double qm = 0.05, d = 1e-5;
  Group grp(m, make_config(m->info(), {{"IHQ", 4}, {"QM", qm}}), box(1, 1, 1),
            {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  const auto nodes = box(1, 1, 1);
  auto pos = [&](double s, std::vector<double>& x) {
    x = nodes;
    for (int a = 0; a < 8; ++a) x[3 * a + 2] += s * d * kGamma[2][a];
  };
  ASSERT_EQ(grp.drive(pos, 1.0, 100), weft::Status::ok);
  const double fref = qm * m->p_modulus() * 1.5 * d;
  double fu = 0.0;
  for (int a = 0; a < 8; ++a) {
    const double fz = grp.force[3 * a + 2];
    EXPECT_NEAR(fz, fref * kGamma[2][a], 1e-3 * fref) << a;
    fu += fz * d * kGamma[2][a];
  }
  EXPECT_GT(fu, 0.0);
  const double e_peak = grp.he[0];
  EXPECT_NEAR(e_peak, 0.5 * fu, 1e-3 * 0.5 * fu);
  auto back = [&](double t, std::vector<double>& x) { pos(2.0 - t, x); };
  ASSERT_EQ(grp.drive(back, 2.0, 100), weft::Status::ok);
  EXPECT_LT(std::fabs(grp.he[0]), 1e-3 * e_peak);
  EXPECT_LT(max_abs(grp.force.data(), 24), 1e-3 * fref);
}

// A linear velocity field (translation, spin, uniform strain rate) on an irregular prestressed
// hexahedron: every hourglass control (IHQ 1, 4, and 6 with QM 1) must give zero hourglass
// energy and forces identical to QM = 0 (1e-12 relative), i.e. no hourglass force.
TEST(Hex8, linear_field_gives_no_hourglass_force) {
  const auto nodes = irregular_hex();
  const double sig0[6] = {30, -10, 5, 4, -2, 8};
  for (int ihq : {1, 4, 6}) {
    auto m = lead();
    Group with(m, make_config(m->info(), {{"IHQ", ihq}, {"QM", ihq == 6 ? 1.0 : 0.15}}), nodes,
               {0, 1, 2, 3, 4, 5, 6, 7});
    Group none(m, make_config(m->info(), {{"IHQ", ihq}, {"QM", 0.0}}), nodes,
               {0, 1, 2, 3, 4, 5, 6, 7});
    for (Group* g : {&with, &none}) {
      ASSERT_EQ(g->init(sig0), weft::Status::ok);
      auto pos = [&](double t, std::vector<double>& x) {
        const auto r = rotation({1.0, -0.3, 0.7}, 0.4 * t);
        for (int a = 0; a < 8; ++a) {
          const double* p = nodes.data() + 3 * a;
          const double s[3] = {p[0] * (1 + 1e-3 * t) + 3e-4 * t * p[2],
                               p[1] * (1 - 5e-4 * t) + 2e-4 * t * p[0], p[2] * (1 + 2e-4 * t)};
          for (int i = 0; i < 3; ++i)
            x[3 * a + i] = r[3 * i] * s[0] + r[3 * i + 1] * s[1] + r[3 * i + 2] * s[2] + 0.5 * t;
        }
      };
      ASSERT_EQ(g->drive(pos, 1.0, 10), weft::Status::ok);
    }
    const double fmax = max_abs(none.force.data(), 24);
    ASSERT_GT(fmax, 0.0);
    for (int k = 0; k < 24; ++k) EXPECT_NEAR(with.force[k], none.force[k], 1e-12 * fmax) << k;
    EXPECT_NEAR(with.he[0], 0.0, 1e-12 * std::fabs(with.ie[0])) << "IHQ " << ihq;
  }
}

// Stable step of a box at rest: the thickness mode omega = 2c/L, L = V / largest face area,
// damped by the linear bulk viscosity at half strength (it acts in compression only) with
// damping ratio xi = Q2/2 V^(1/3)/L, so dt = L/c (sqrt(1 + xi^2) - xi); the viscous hourglass
// modes of a box are orthogonal to it and slower. Unit cube and 1 x 1 x 0.5 box, at init and
// after a cycle; lumped mass rho V / 8. Closed forms, 1e-12 relative.
TEST(Hex8, stable_dt_and_mass_of_unit_elements) {
  auto m = lead();
  std::vector<double> nodes = box(1, 1, 1);
  for (double x : box(1, 1, 0.5)) nodes.push_back(x);
  for (int a = 0; a < 8; ++a) nodes[24 + 3 * a] += 3.0;  // second box beside the first
  Group grp(m, make_config(m->info()), nodes,
            {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  const double c = m->wave_speed();
  auto expected = [c](double len, double vol) {
    const double xi = 0.5 * 0.06 * std::cbrt(vol) / len;
    return len / c * (std::sqrt(1.0 + xi * xi) - xi);
  };
  EXPECT_NEAR(grp.sdt[0], expected(1.0, 1.0), 1e-12 / c);
  EXPECT_NEAR(grp.sdt[1], expected(0.5, 0.5), 1e-12 / c);
  for (int a = 0; a < 8; ++a) {
    EXPECT_NEAR(grp.mass[a], kRho / 8.0, 1e-14 * kRho);
    EXPECT_NEAR(grp.mass[8 + a], kRho * 0.5 / 8.0, 1e-14 * kRho);
  }
  std::fill(grp.sdt.begin(), grp.sdt.end(), 0.0);
  ASSERT_EQ(grp.cycle(0.0), weft::Status::ok);
  EXPECT_NEAR(grp.sdt[0], expected(1.0, 1.0), 1e-12 / c);
  EXPECT_NEAR(grp.sdt[1], expected(0.5, 0.5), 1e-12 / c);
}

// Uniform compression of a unit cube at rate -r in each direction: bulk viscosity
// q = rho l (Q1^2 l tr(D)^2 - Q2 c tr(D)), l = V^(1/3), must enter the face force as
// (sigma_xx - q) * area, its work (q_old + q)/2 |tr D| dt V (trapezoidal, q_old = 0 on the
// first loaded step) must be counted in the internal energy, and the
// step must shrink to L/c (sqrt(1 + xi^2) - xi) with the linearised damping ratio
// xi = (l/L) (Q2 + 2 Q1^2 l |tr D| / c), l = L = 1 here (all 1e-10 relative;
// the strain rate is taken on the mid-step geometry, which the reference reproduces).
TEST(Hex8, bulk_viscosity_in_compression) {
  auto m = lead();
  const double q1 = 1.5, q2 = 0.06, rate = 1e3, dt = 1e-8;
  Group grp(m, make_config(m->info(), {{"Q1", q1}, {"Q2", q2}, {"QM", 0.0}}), box(1, 1, 1),
            {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  ASSERT_EQ(grp.cycle(0.0), weft::Status::ok);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) grp.v[3 * a + i] = -rate * grp.x0[3 * a + i];
  ASSERT_EQ(grp.cycle(dt), weft::Status::ok);
  const double d = -rate / (1.0 + 0.5 * rate * dt);  // each normal rate on the mid-step cube
  const double tr = 3.0 * d, c = m->wave_speed(), vh = std::pow(1.0 + 0.5 * rate * dt, 3);
  const double q = kRho * 1.0 * (q1 * q1 * 1.0 * tr * tr - q2 * c * tr);
  ASSERT_GT(q, 0.0);
  const double lam = m->bulk() - 2.0 * m->shear() / 3.0;
  const double sxx = lam * tr * dt + 2.0 * m->shear() * d * dt;
  EXPECT_NEAR(grp.stress[0], sxx, 1e-10 * std::fabs(sxx));
  // Face x = 1: nodes 1, 2, 5, 6.
  const double fx = grp.force[3 * 1] + grp.force[3 * 2] + grp.force[3 * 5] + grp.force[3 * 6];
  EXPECT_NEAR(fx, (sxx - q) * 1.0, 1e-10 * std::fabs(sxx - q));
  const double w = (0.5 * 3.0 * sxx * d * dt - 0.5 * q * tr * dt) * vh;
  EXPECT_NEAR(grp.ie[0], w, 1e-10 * std::fabs(w));
  const double xi = q2 + 2.0 * q1 * q1 * 1.0 * std::fabs(tr) / c;
  EXPECT_NEAR(grp.sdt[0], (std::sqrt(1.0 + xi * xi) - xi) / c, 1e-10 * grp.sdt[0]);
  EXPECT_LT(grp.sdt[0], 1.0 / c);
}

// An element turned inside out is reported as Status::inverted with its block index, at init
// and in the cycle, and the cycle leaves the persistent arrays as they were (the core may erode
// it and run the block again: *CONTROL_SOLID PSFAIL). An eroded element writes zero force.
TEST(Hex8, inverted_element_returns_status_and_index) {
  auto m = lead();
  std::vector<double> nodes;
  for (int e = 0; e < 3; ++e)
    for (int a = 0; a < 8; ++a) {
      const auto b = box(1, 1, 1);
      nodes.push_back(b[3 * a] + 2.0 * e);
      nodes.push_back(b[3 * a + 1]);
      nodes.push_back(b[3 * a + 2]);
    }
  std::vector<int32_t> conn(24);
  for (int k = 0; k < 24; ++k) conn[k] = k;
  {
    Group grp(m, make_config(m->info()), nodes, conn);
    const double sig0[18] = {5, 5, 5, 0, 0, 0, 5, 5, 5, 0, 0, 0, 5, 5, 5, 0, 0, 0};
    ASSERT_EQ(grp.init(sig0), weft::Status::ok);
    ASSERT_EQ(grp.cycle(0.0), weft::Status::ok);
    const auto stress_before = grp.stress;
    const auto state_before = grp.estate;
    for (int a = 4; a < 8; ++a) grp.x[3 * (16 + a) + 2] = -1.0;  // top of element 2 below bottom
    EXPECT_EQ(grp.cycle(1e-9), weft::Status::inverted);
    EXPECT_EQ(grp.bad, 2);
    EXPECT_EQ(grp.stress, stress_before);
    EXPECT_EQ(grp.estate, state_before);
    // An eroded element is skipped: no inversion report, zero force.
    grp.alive[2] = 0;
    EXPECT_EQ(grp.cycle(1e-9), weft::Status::ok);
    for (int k = 0; k < 24; ++k) EXPECT_EQ(grp.force[2 * 24 + k], 0.0);
  }
  {
    auto bad = nodes;
    for (int a = 4; a < 8; ++a) bad[3 * (8 + a) + 2] = -1.0;  // element 1 inverted from the start
    Group grp(m, make_config(m->info()), bad, conn);
    EXPECT_EQ(grp.init(), weft::Status::inverted);
    EXPECT_EQ(grp.bad, 1);
  }
}

// ---------------------------------------------------------------------------------------------
// IHQ 6 (assumed-strain stiffness hourglass control).

/// Beam [0,len] x [0,1] x [0,1] (length x, thickness y, width z), nel elements along x, ONE
/// element through the thickness and the width.
struct Beam {
  std::vector<double> nodes;
  std::vector<int32_t> conn;
  int nx = 0;
  int32_t id(int i, int j, int k) const { return i + (nx + 1) * (j + 2 * k); }
};

Beam beam(int nel, double len) {
  Beam bm;
  bm.nx = nel;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i <= nel; ++i) {
        bm.nodes.push_back(len * i / nel);
        bm.nodes.push_back(j);
        bm.nodes.push_back(k);
      }
  for (int i = 0; i < nel; ++i)
    for (int c : {bm.id(i, 0, 0), bm.id(i + 1, 0, 0), bm.id(i + 1, 1, 0), bm.id(i, 1, 0),
                  bm.id(i, 0, 1), bm.id(i + 1, 0, 1), bm.id(i + 1, 1, 1), bm.id(i, 1, 1)})
      bm.conn.push_back(c);
  return bm;
}

// The three kinds of IHQ 6 mode on a unit cube (QM = 1, lead E and nu = 0.4), each imposed as a
// nodal displacement d Gamma in 100 steps and taken back in 100: bending (x-motion, xi eta),
// resisted as a plate curvature in plane stress, Q = E/(1 - nu^2) d / 6; twist (z-motion, xi
// eta), in-plane shear of two plates, Q = G d / 3; mode 4 (x-motion, xi eta zeta), uniaxial, Q
// = E d / 18 (nodal force Q Gamma_a; closed forms of hourglass() for V = 1, half-sides 1/2).
// 1e-3 relative: gamma and the gradients move with the O(d) = 1e-5 distortion. The energy at
// the peak is the stored 1/2 f.u, and it comes back to ~0 (below 1e-3 of the peak, together
// with the force) when the mode is reversed: stiffness, not dissipation.
TEST(Hex8, ihq6_mode_stiffness_and_energy_returns) {
  auto m = lead();
  const double d = 1e-5, e = kE, g = m->shear();
  struct Case {
    int dir, mode;
    double q;
  };
  const Case cases[] = {{0, 2, e / (1.0 - kNu * kNu) * d / 6.0}, {2, 2, g * d / 3.0},
                        {0, 3, e * d / 18.0}};
  for (const Case& c : cases) {
    Group grp(m, make_config(m->info(), {{"IHQ", 6}, {"QM", 1.0}}), box(1, 1, 1),
              {0, 1, 2, 3, 4, 5, 6, 7});
    ASSERT_EQ(grp.init(), weft::Status::ok);
    const auto nodes = box(1, 1, 1);
    auto pos = [&](double s, std::vector<double>& x) {
      x = nodes;
      for (int a = 0; a < 8; ++a) x[3 * a + c.dir] += s * d * kGamma[c.mode][a];
    };
    ASSERT_EQ(grp.drive(pos, 1.0, 100), weft::Status::ok);
    // Expected generalized forces Q[dir][mode]; nodal force f_ai = sum_mode Q[i][mode] Gamma.
    double q[3][4] = {};
    q[c.dir][c.mode] = c.q;
    if (c.dir == 0 && c.mode == 2) q[2][0] = kNu * c.q;  // Poisson: z-motion eta zeta, same plate
    if (c.dir == 2 && c.mode == 2) {
      // The twist mode's in-plane shears are shared: with x-motion eta zeta (plate normal to
      // eta) and y-motion zeta xi (plate normal to xi); each gets half: G d / 6.
      q[0][0] = g * d / 6.0;
      q[1][1] = g * d / 6.0;
    }
    double fu = 0.0;
    for (int a = 0; a < 8; ++a) {
      for (int i = 0; i < 3; ++i) {
        double fe = 0.0;
        for (int md = 0; md < 4; ++md) fe += q[i][md] * kGamma[md][a];
        EXPECT_NEAR(grp.force[3 * a + i], fe, 1e-3 * c.q) << c.dir << c.mode << " node " << a;
      }
      fu += grp.force[3 * a + c.dir] * d * kGamma[c.mode][a];
    }
    const double e_peak = grp.he[0];
    EXPECT_NEAR(e_peak, 0.5 * fu, 1e-3 * 0.5 * fu) << c.dir << c.mode;
    auto back = [&](double t, std::vector<double>& x) { pos(2.0 - t, x); };
    ASSERT_EQ(grp.drive(back, 2.0, 100), weft::Status::ok);
    EXPECT_LT(std::fabs(grp.he[0]), 1e-3 * e_peak) << c.dir << c.mode;
    EXPECT_LT(max_abs(grp.force.data(), 24), 1e-3 * c.q) << c.dir << c.mode;
  }
}

// All twelve modes at once on the irregular hexahedron, driven out and back along the same
// path (a displacement d * sum of every Gamma in every direction with varied weights): the
// energy peaks at 1/2 f.u (1e-3) and returns below 1e-3 of the peak. QM scales the stiffness
// linearly (QM 0.5 gives half the force, 1e-9 relative).
TEST(Hex8, ihq6_hourglass_cycle_on_irregular_hex_returns_its_energy) {
  auto m = lead();
  const auto nodes = irregular_hex();
  const double d = 1e-5;
  auto pos = [&](double s, std::vector<double>& x) {
    x = nodes;
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i)
        for (int md = 0; md < 4; ++md)
          x[3 * a + i] += s * d * (1.0 + 0.3 * i - 0.2 * md) * kGamma[md][a];
  };
  std::vector<double> f1;
  for (double qm : {1.0, 0.5}) {
    Group grp(m, make_config(m->info(), {{"IHQ", 6}, {"QM", qm}, {"Q1", 0.0}, {"Q2", 0.0}}),
              nodes, {0, 1, 2, 3, 4, 5, 6, 7});
    ASSERT_EQ(grp.init(), weft::Status::ok);
    ASSERT_EQ(grp.drive(pos, 1.0, 100), weft::Status::ok);
    // Hourglass part of the force: the total minus that of QM = 0 on the same path.
    Group ref(m, make_config(m->info(), {{"IHQ", 6}, {"QM", 0.0}, {"Q1", 0.0}, {"Q2", 0.0}}),
              nodes, {0, 1, 2, 3, 4, 5, 6, 7});
    ASSERT_EQ(ref.init(), weft::Status::ok);
    ASSERT_EQ(ref.drive(pos, 1.0, 100), weft::Status::ok);
    std::vector<double> fh(24);
    double fu = 0.0;
    std::vector<double> x1;
    x1.assign(24, 0.0);
    pos(1.0, x1);
    for (int k = 0; k < 24; ++k) {
      fh[k] = grp.force[k] - ref.force[k];
      fu += fh[k] * (x1[k] - nodes[k]);
    }
    if (qm == 1.0) {
      f1 = fh;
    } else {
      const double fmax = max_abs(f1.data(), 24);
      for (int k = 0; k < 24; ++k) EXPECT_NEAR(fh[k], 0.5 * f1[k], 1e-9 * fmax) << k;
    }
    const double e_peak = grp.he[0];
    ASSERT_GT(e_peak, 0.0);
    EXPECT_NEAR(e_peak, 0.5 * fu, 1e-3 * e_peak) << "QM " << qm;
    auto back = [&](double t, std::vector<double>& x) { pos(2.0 - t, x); };
    ASSERT_EQ(grp.drive(back, 2.0, 100), weft::Status::ok);
    EXPECT_LT(std::fabs(grp.he[0]), 1e-3 * e_peak) << "QM " << qm;
  }
}

// Objectivity of the stored IHQ 6 force: an irregular hexahedron is put in a hourglass mode
// (x-motion xi eta and z-motion eta zeta, 20 steps), then the deformed shape is turned rigidly
// 90 degrees about a skew axis with a translation (40 steps). A rigid motion has no hourglass
// velocity, so nothing is added: every nodal force must be the first one turned, R f0 (1e-9 of
// |f0|), and the stored energy stays (1e-9).
TEST(Hex8, ihq6_stored_force_turns_with_rigid_rotation) {
  auto m = lead();
  const auto nodes = irregular_hex();
  const double d = 1e-4;
  std::vector<double> xd = nodes;
  for (int a = 0; a < 8; ++a) {
    xd[3 * a + 0] += d * kGamma[2][a];
    xd[3 * a + 2] += 0.5 * d * kGamma[0][a];
  }
  Group grp(m, make_config(m->info(), {{"IHQ", 6}, {"QM", 1.0}, {"Q1", 0.0}, {"Q2", 0.0}}),
            nodes, {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  auto deform = [&](double s, std::vector<double>& x) {
    for (int k = 0; k < 24; ++k) x[k] = nodes[k] + s * (xd[k] - nodes[k]);
  };
  ASSERT_EQ(grp.drive(deform, 1.0, 20), weft::Status::ok);
  // The hourglass force alone (the stress of this strain-free mode is O(d^2)).
  const std::vector<double> f0 = grp.force;
  const double e0 = grp.he[0];
  const double fmax = max_abs(f0.data(), 24);
  ASSERT_GT(fmax, 0.0);
  ASSERT_GT(e0, 0.0);
  const std::array<double, 3> axis = {1.0, 2.0, 2.0};
  auto turn = [&](double t, std::vector<double>& x) {
    const double th = 0.5 * kPi * (t - 1.0);
    const auto r = rotation(axis, th);
    for (int a = 0; a < 8; ++a)
      for (int i = 0; i < 3; ++i) {
        double s = 0.0;
        for (int j = 0; j < 3; ++j) s += r[3 * i + j] * (xd[3 * a + j] - 0.5);
        x[3 * a + i] = 0.5 + s + 0.2 * (t - 1.0);
      }
  };
  ASSERT_EQ(grp.drive(turn, 2.0, 40), weft::Status::ok);
  const auto r = rotation(axis, 0.5 * kPi);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) {
      double s = 0.0;
      for (int j = 0; j < 3; ++j) s += r[3 * i + j] * f0[3 * a + j];
      EXPECT_NEAR(grp.force[3 * a + i], s, 1e-9 * fmax) << a << " " << i;
    }
  EXPECT_NEAR(grp.he[0], e0, 1e-9 * e0);
}

/// End moment M = -sum f_x (y - 1/2) over the nodes of the face x = len, and the largest
/// resultant at the nodes strictly inside the length, of the assembled internal force.
std::pair<double, double> end_moment_and_interior_residual(const Group& grp, const Beam& bm) {
  const auto f = grp.assembled();
  double mom = 0.0, res = 0.0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j) {
      mom -= f[3 * bm.id(bm.nx, j, k)] * (j - 0.5);
      for (int i = 1; i < bm.nx; ++i)
        for (int c = 0; c < 3; ++c) res = std::max(res, std::fabs(f[3 * bm.id(i, j, k) + c]));
    }
  return {mom, res};
}

// Pure bending, ONE element through the thickness: the exact 3-D pure-bending field
// (Timoshenko & Goodier: u_x = -k x y', u_y = k (x^2 + nu (y'^2 - z'^2)) / 2, u_z = nu k y' z',
// x y' z' from the centroid, k = 1e-6/mm) imposed in 10 steps on a 10 x 1 x 1 beam of 10
// cubes and of 5 elements 2 x 1 x 1. IHQ 6 QM 1 must hold it in equilibrium (every node
// strictly inside the length free of force: below 1e-3 of the end moment; measured 5e-5 to
// 4e-4, growing with nu and linearly with k: the linearized field is not exactly strain free
// under the O(k L) rotation, and the constant-stress part answers that) with the end moment of
// Euler-Bernoulli M = E I k, I = 1/12, to 1e-3, for
// nu = 0, 0.3 and 0.45, and store the bending energy M k L / 2 as hourglass energy (1e-3). In
// IHQ 4 the same curvature needs a moment of 9 QM (cubes) and 27 QM (2:1 elements) times E I k
// for nu = 0: QM 0.05 (the lead deck) is 2.2x too soft on cubes and QM 0.1 is 2.7x too stiff
// on 2:1 elements; its stiffness goes with the element's sum of squared gradients, not with the
// bending length, so no single QM is right on both meshes.
TEST(Hex8, ihq6_pure_bending_one_element_through_thickness_is_exact) {
  const double kap = 1e-6, len = 10.0, inertia = 1.0 / 12.0;
  auto run = [&](int nel, double nu, std::map<std::string, double> hg, double* he = nullptr) {
    auto m = std::make_shared<SolidTestElastic>(kRho, kE, nu);
    const Beam bm = beam(nel, len);
    hg["Q1"] = 0.0;
    hg["Q2"] = 0.0;
    Group grp(m, make_config(m->info(), hg), bm.nodes, bm.conn);
    EXPECT_EQ(grp.init(), weft::Status::ok);
    auto pos = [&](double t, std::vector<double>& x) {
      for (size_t a = 0; a < bm.nodes.size() / 3; ++a) {
        const double px = bm.nodes[3 * a] - 0.5 * len, py = bm.nodes[3 * a + 1] - 0.5,
                     pz = bm.nodes[3 * a + 2] - 0.5, k = kap * t;
        x[3 * a] = bm.nodes[3 * a] - k * px * py;
        x[3 * a + 1] = bm.nodes[3 * a + 1] + 0.5 * k * (px * px + nu * (py * py - pz * pz));
        x[3 * a + 2] = bm.nodes[3 * a + 2] + nu * k * py * pz;
      }
    };
    EXPECT_EQ(grp.drive(pos, 1.0, 10), weft::Status::ok);
    auto [mom, res] = end_moment_and_interior_residual(grp, bm);
    if (he) *he = sum(grp.he);
    return std::array<double, 2>{mom / (kE * inertia * kap), res / std::fabs(mom)};
  };
  for (int nel : {10, 5})
    for (double nu : {0.0, 0.3, 0.45}) {
      double he = 0.0;
      const auto r = run(nel, nu, {{"IHQ", 6}, {"QM", 1.0}}, &he);
      std::printf("[ ihq6 bending ] %d elements, nu %.2f: M / EIk = %.6f, residual %.1e\n", nel,
                  nu, r[0], r[1]);
      EXPECT_NEAR(r[0], 1.0, 1e-3) << nel << " elements, nu " << nu;
      EXPECT_LT(r[1], 1e-3) << nel << " elements, nu " << nu;
      const double w = 0.5 * kE * inertia * kap * kap * len;
      EXPECT_NEAR(he, w, 1e-3 * w) << nel << " elements, nu " << nu;
    }
  const double soft = run(10, 0.0, {{"IHQ", 4}, {"QM", 0.05}})[0];
  const double stiff = run(5, 0.0, {{"IHQ", 4}, {"QM", 0.1}})[0];
  std::printf("[ ihq6 bending ] IHQ 4: QM 0.05 on cubes M / EIk = %.4f, QM 0.1 on 2:1 %.4f\n",
              soft, stiff);
  EXPECT_NEAR(soft, 9.0 * 0.05, 0.02);
  EXPECT_NEAR(stiff, 27.0 * 0.1, 0.05);
  EXPECT_NEAR(stiff / run(10, 0.0, {{"IHQ", 4}, {"QM", 0.1}})[0], 3.0, 0.05);
}

/// Cantilever 10 x 1 x 1 (nel elements, root face x = 0 clamped, tip shear load p on the face
/// x = 10 in -y), settled statically by damped central-difference steps of the element alone
/// (dynamic relaxation, mass-proportional damping at the first bending frequency). Returns the
/// tip deflection (mean of the four tip nodes, positive down).
double cantilever_tip(int nel, double nu, std::map<std::string, double> hg) {
  const double len = 10.0, p = 1e-3;
  auto m = std::make_shared<SolidTestElastic>(kRho, kE, nu);
  const Beam bm = beam(nel, len);
  hg["Q1"] = 0.0;
  hg["Q2"] = 0.0;
  Group grp(m, make_config(m->info(), hg), bm.nodes, bm.conn);
  EXPECT_EQ(grp.init(), weft::Status::ok);
  const size_t nn = bm.nodes.size() / 3;
  std::vector<double> mass(nn, 0.0), fext(3 * nn, 0.0);
  for (int32_t e = 0; e < grp.n; ++e)
    for (int a = 0; a < 8; ++a) mass[bm.conn[8 * e + a]] += grp.mass[8 * e + a];
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j) fext[3 * bm.id(nel, j, k) + 1] = -p / 4.0;
  // Half the element step: on a mesh one element thick the corner nodes belong to one element,
  // whose free breathing mode (omega^2 = 12 K / rho for a cube) is above 2 c_p / L for nu > 0.12;
  // L / c_p itself is unstable there at nu = 0.3 (whatever the hourglass control).
  const double dt = 0.5 * *std::min_element(grp.sdt.begin(), grp.sdt.end());
  const double omega1 = 3.516 * std::sqrt(kE / (12.0 * kRho)) / (len * len);
  const double c = omega1;  // damping ratio 1/2 for the exact first mode
  EXPECT_EQ(grp.cycle(0.0), weft::Status::ok);
  for (int step = 0; step < 24000; ++step) {
    const auto f = grp.assembled();
    for (size_t a = 0; a < nn; ++a) {
      const bool root = bm.nodes[3 * a] == 0.0;
      for (int i = 0; i < 3; ++i) {
        double& v = grp.v[3 * a + i];
        if (root) {
          v = 0.0;
          continue;
        }
        const double acc = (fext[3 * a + i] - f[3 * a + i]) / mass[a];
        v = ((1.0 - 0.5 * c * dt) * v + dt * acc) / (1.0 + 0.5 * c * dt);
        grp.x[3 * a + i] += dt * v;
      }
    }
    if (grp.cycle(dt) != weft::Status::ok) {
      ADD_FAILURE() << "cycle failed at step " << step;
      return 0.0;
    }
  }
  double tip = 0.0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j) {
      const int32_t a = bm.id(nel, j, k);
      tip -= 0.25 * (grp.x[3 * a + 1] - bm.nodes[3 * a + 1]);
    }
  return tip;
}

// Cantilever, ONE element through the thickness, IHQ 6 QM 1 against beam theory. Reference:
// Timoshenko beam, delta = P L^3 / (3 E I) + P L / (k G A), k = 5/6 (the shear term is 0.6 %
// (nu = 0) and 0.8 % (nu = 0.3) of the bending term). Measured (see the report in the test
// output): within 3 % on 10 cubes and on 5 elements 2 x 1 x 1, for nu = 0 and 0.3; the
// remaining error is the one-point discretization of a linearly varying moment (piecewise
// constant curvature) and, for nu = 0.3, the clamped root holding the Poisson contraction;
// asserted to 5 %. IHQ 4 QM 0.05 (the lead deck's) deflects about twice as far on cubes, and
// IHQ 4 QM 0.1 is far too stiff on 2 x 1 x 1 elements; asserted as more than 30 % off.
TEST(Hex8, ihq6_cantilever_one_element_thick_matches_beam_theory) {
  const double len = 10.0, p = 1e-3, inertia = 1.0 / 12.0;
  for (int nel : {10, 5})
    for (double nu : {0.0, 0.3}) {
      const double g = kE / (2.0 * (1.0 + nu));
      const double ref = p * len * len * len / (3.0 * kE * inertia) + p * len / (5.0 / 6.0 * g);
      const double tip = cantilever_tip(nel, nu, {{"IHQ", 6}, {"QM", 1.0}});
      std::printf("[ ihq6 cantilever ] %d elements, nu %.1f: tip / Timoshenko = %.4f\n", nel, nu,
                  tip / ref);
      EXPECT_NEAR(tip / ref, 1.0, 0.05) << nel << " elements, nu " << nu;
    }
  const double ref0 = p * len * len * len / (3.0 * kE * inertia) + p * len / (5.0 / 6.0 * kE / 2);
  const double soft = cantilever_tip(10, 0.0, {{"IHQ", 4}, {"QM", 0.05}}) / ref0;
  const double stiff = cantilever_tip(5, 0.0, {{"IHQ", 4}, {"QM", 0.1}}) / ref0;
  std::printf("[ ihq6 cantilever ] IHQ 4: QM 0.05 on cubes %.3f, QM 0.1 on 2:1 %.3f\n", soft,
              stiff);
  EXPECT_GT(soft, 1.3);
  EXPECT_LT(stiff, 0.7);
}

// ---------------------------------------------------------------------------------------------
// ELFORM 2: selectively reduced 8-point hexahedron.

/// Points' stress of element e of an ELFORM 2 group, from the element-owned state.
std::array<double, 6> gp_stress(const Group& grp, int32_t e, int g) {
  static const char* c[6] = {"xx", "yy", "zz", "xy", "yz", "zx"};
  std::array<double, 6> s{};
  for (int k = 0; k < 6; ++k)
    s[k] = grp.state(e, "gp" + std::to_string(g + 1) + "_sig_" + c[k]);
  return s;
}

/// Box mesh nx x ny x nz of [0,lx]x[0,ly]x[0,lz], LS-DYNA node order.
struct BoxMesh {
  std::vector<double> nodes;
  std::vector<int32_t> conn;
  int nx = 0, ny = 0, nz = 0;
  int32_t id(int i, int j, int k) const { return i + (nx + 1) * (j + (ny + 1) * k); }
};

BoxMesh box_mesh(int nx, int ny, int nz, double lx, double ly, double lz) {
  BoxMesh m;
  m.nx = nx;
  m.ny = ny;
  m.nz = nz;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        m.nodes.push_back(lx * i / nx);
        m.nodes.push_back(ly * j / ny);
        m.nodes.push_back(lz * k / nz);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (int c : {m.id(i, j, k), m.id(i + 1, j, k), m.id(i + 1, j + 1, k), m.id(i, j + 1, k),
                      m.id(i, j, k + 1), m.id(i + 1, j, k + 1), m.id(i + 1, j + 1, k + 1),
                      m.id(i, j + 1, k + 1)})
          m.conn.push_back(c);
  return m;
}

// Patch test, ELFORM 2, on the distorted 8-element patch of the ELFORM 1 test (interior node
// and face/edge nodes moved): a linear displacement field (stretch, shear, rotation) imposed in
// 40 steps. Every Gauss point of every element must carry the same stress (1e-9 relative: the
// isoparametric gradient reproduces linear fields and the B-bar mean dilatation of a uniform
// rate is that rate), the element stress is that stress, the interior node has zero residual
// (1e-9 of a nodal force) and no hourglass energy is booked at all (exactly 0; IHQ 4 given and
// ignored).
TEST(Hex8, elform2_patch_test_uniform_stress_at_every_point_and_zero_interior_residual) {
  DistortedPatch patch;
  std::vector<double>& nodes = patch.nodes;
  const std::vector<int32_t>& conn = patch.conn;
  const double g[3][3] = {{2e-4, 1e-4, 0.5e-4}, {0.3e-4, -1e-4, 0.7e-4}, {-0.4e-4, 0.2e-4, 1.5e-4}};
  auto m = lead();
  Group grp(m, make_config(m->info(), {{"IHQ", 4}, {"QM", 0.1}, {"Q1", 0.0}, {"Q2", 0.0}},
                           {{"ELFORM", 2}}),
            nodes, conn);
  ASSERT_EQ(grp.init(), weft::Status::ok);
  auto pos = [&](double t, std::vector<double>& x) {
    for (int a = 0; a < 27; ++a)
      for (int i = 0; i < 3; ++i) {
        double u = 0.0;
        for (int j = 0; j < 3; ++j) u += g[i][j] * nodes[3 * a + j];
        x[3 * a + i] = nodes[3 * a + i] + t * u;
      }
  };
  ASSERT_EQ(grp.drive(pos, 1.0, 40), weft::Status::ok);
  const double smax = max_abs(grp.stress.data(), 6);
  ASSERT_GT(smax, 0.1);
  double worst = 0.0;
  for (int e = 0; e < 8; ++e) {
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(grp.stress[6 * e + k], grp.stress[k], 1e-9 * smax) << e << " " << k;
      worst = std::max(worst, std::fabs(grp.stress[6 * e + k] - grp.stress[k]));
    }
    for (int p = 0; p < 8; ++p) {
      const auto sp = gp_stress(grp, e, p);
      for (int k = 0; k < 6; ++k) {
        EXPECT_NEAR(sp[k], grp.stress[k], 1e-9 * smax) << e << " point " << p << " " << k;
        worst = std::max(worst, std::fabs(sp[k] - grp.stress[k]));
      }
    }
  }
  const double lam = lead()->bulk() - 2.0 * lead()->shear() / 3.0, mu = lead()->shear();
  const double tr = g[0][0] + g[1][1] + g[2][2];
  const double ref[6] = {lam * tr + 2 * mu * g[0][0], lam * tr + 2 * mu * g[1][1],
                         lam * tr + 2 * mu * g[2][2], mu * (g[0][1] + g[1][0]),
                         mu * (g[1][2] + g[2][1]),    mu * (g[2][0] + g[0][2])};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(grp.stress[k], ref[k], 2e-3 * smax) << k;
  const auto f = grp.assembled();
  double res = 0.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f[3 * 13 + i], 0.0, 1e-9 * smax) << i;
    res = std::max(res, std::fabs(f[3 * 13 + i]));
  }
  std::printf("[ elform2 patch ] point stress spread %.1e, interior residual %.1e (of %.3g)\n",
              worst / smax, res / smax, smax);
  EXPECT_EQ(sum(grp.he), 0.0);
  EXPECT_GT(sum(grp.ie), 0.0);
  EXPECT_NEAR(grp.state(0, "relative_volume"), 1.0 + tr, 1e-7);
}

// ELFORM 2 has no zero-energy mode: each of the 12 hourglass displacements d Gamma_m (mode m,
// direction i) imposed in 10 steps on a unit cube stores internal energy 1/2 f.u (1e-3
// relative) with positive stiffness, and books no hourglass energy (exactly 0, though IHQ 4
// QM 0.1 is given). Closed forms (2x2x2 Gauss of the deviatoric energy G e:e of the exact
// trilinear field; the B-bar removes its volumetric part, whose element mean is 0): mode 1 in
// x (u_x = d eta zeta: two shears) 4/3 G d^2, mode 1 in y (a normal strain and a shear) 14/9 G
// d^2, mode 4 in x (xi eta zeta) 20/27 G d^2. ELFORM 1 without hourglass control (QM 0) gives
// 0 for all 12 on the cube: the test fails on a 1-point element. The irregular hexahedron must also resist
// all 12 modes (1/2 f.u = stored energy, no hourglass energy).
TEST(Hex8, elform2_hourglass_modes_store_internal_energy_without_hourglass_energy) {
  const double d = 1e-5;
  const double g = lead()->shear();
  for (int shape = 0; shape < 2; ++shape) {
    const auto nodes = shape == 0 ? box(1, 1, 1) : irregular_hex();
    for (int mode = 0; mode < 4; ++mode)
      for (int dir = 0; dir < 3; ++dir) {
        auto m = lead();
        Group grp(m, make_config(m->info(), {{"IHQ", 4}, {"QM", 0.1}, {"Q1", 0.0}, {"Q2", 0.0}},
                                 {{"ELFORM", 2}}),
                  nodes, {0, 1, 2, 3, 4, 5, 6, 7});
        Group one(m, make_config(m->info(), {{"IHQ", 4}, {"QM", 0.0}, {"Q1", 0.0}, {"Q2", 0.0}}),
                  nodes, {0, 1, 2, 3, 4, 5, 6, 7});
        auto pos = [&](double t, std::vector<double>& x) {
          x = nodes;
          for (int a = 0; a < 8; ++a) x[3 * a + dir] += t * d * kGamma[mode][a];
        };
        for (Group* gr : {&grp, &one}) {
          ASSERT_EQ(gr->init(), weft::Status::ok);
          ASSERT_EQ(gr->drive(pos, 1.0, 10), weft::Status::ok);
        }
        double fu = 0.0, fu1 = 0.0;
        for (int a = 0; a < 8; ++a) {
          fu += grp.force[3 * a + dir] * d * kGamma[mode][a];
          fu1 += one.force[3 * a + dir] * d * kGamma[mode][a];
        }
        const std::string what = std::string(shape ? "irregular" : "cube") + " mode " +
                                 std::to_string(mode + 1) + " dir " + std::to_string(dir);
        EXPECT_GT(fu, 0.0) << what;
        EXPECT_EQ(grp.he[0], 0.0) << what;
        EXPECT_NEAR(grp.ie[0], 0.5 * fu, 1e-3 * 0.5 * fu) << what;
        // ELFORM 1 with no control: no resistance at all on the cube (round-off of the O(d^2)
        // stress; on the irregular shape Gamma has a linear part the mean strain sees).
        if (shape == 0) {
          EXPECT_LT(std::fabs(fu1), 1e-6 * fu) << what;
        }
        if (shape == 0) {
          double ref = -1.0;
          if (mode == 0 && dir == 0) ref = 4.0 / 3.0 * g * d * d;
          if (mode == 0 && dir == 1) ref = 14.0 / 9.0 * g * d * d;
          if (mode == 3 && dir == 0) ref = 20.0 / 27.0 * g * d * d;
          if (ref > 0.0) {
            std::printf("[ elform2 modes ] %s: energy / closed form = %.6f\n", what.c_str(),
                        grp.ie[0] / ref);
            EXPECT_NEAR(grp.ie[0], ref, 1e-3 * ref) << what;
          }
        }
      }
  }
}

// Pure bending, ELFORM 2 with n elements through the thickness (beam 10 x 1 x 1, nu = 0, the
// exact field u_x = -k x y, u_y = k x^2 / 2 from the centroid, k = 1e-6/mm, in 10 steps). The
// nodal interpolant is exact for u_x and piecewise linear for u_y, so every element carries
// the parasitic shear gamma_xy = -k (x - x_c) (shear locking) and the B-bar keeps only the
// element-mean dilatation. Closed form of the stored energy over the beam-theory energy
// W = E I k^2 L / 2 (= M_eff / (E I k), M_eff = 2 W / (k L)): 1 - 1/(3 n^2) + L_e^2 / (2 h^2)
// (deviatoric part exact, the linear part of the dilatation across each layer lost, shear
// G L_e^2 / 12 per unit volume), h = 1 the depth and L_e the element length: 1.0417 for 20 x 2
// cubes, 1.0104 for 40 x 4 cubes, 1.4167 for 10 x 2 elements 1 x 0.5 (shear locking of long
// elements). Asserted to 1e-3; ELFORM 1 + IHQ 6 QM 1 on the 20 x 2 mesh is printed for
// comparison (its internal + hourglass energy).
TEST(Hex8, elform2_pure_bending_energy_matches_closed_form_with_shear_locking) {
  const double kap = 1e-6, len = 10.0, inertia = 1.0 / 12.0;
  auto run = [&](int nx, int ny, std::map<std::string, double> hg,
                 std::map<std::string, double> sec, double* res_out = nullptr) {
    auto m = std::make_shared<SolidTestElastic>(kRho, kE, 0.0);
    const BoxMesh bm = box_mesh(nx, ny, 1, len, 1.0, 1.0);
    hg["Q1"] = 0.0;
    hg["Q2"] = 0.0;
    Group grp(m, make_config(m->info(), hg, sec), bm.nodes, bm.conn);
    EXPECT_EQ(grp.init(), weft::Status::ok);
    auto pos = [&](double t, std::vector<double>& x) {
      for (size_t a = 0; a < bm.nodes.size() / 3; ++a) {
        const double px = bm.nodes[3 * a] - 0.5 * len, py = bm.nodes[3 * a + 1] - 0.5,
                     k = kap * t;
        x[3 * a] = bm.nodes[3 * a] - k * px * py;
        x[3 * a + 1] = bm.nodes[3 * a + 1] + 0.5 * k * px * px;
        x[3 * a + 2] = bm.nodes[3 * a + 2];
      }
    };
    EXPECT_EQ(grp.drive(pos, 1.0, 10), weft::Status::ok);
    if (res_out) {
      const auto f = grp.assembled();
      double res = 0.0;
      for (int k = 0; k <= 1; ++k)
        for (int j = 0; j <= ny; ++j)
          for (int i = 1; i < nx; ++i)
            for (int c = 0; c < 3; ++c) res = std::max(res, std::fabs(f[3 * bm.id(i, j, k) + c]));
      *res_out = res;
    }
    return (sum(grp.ie) + sum(grp.he)) / (0.5 * kE * inertia * kap * kap * len);
  };
  struct Case {
    int nx, ny;
  };
  for (const Case c : {Case{20, 2}, Case{40, 4}, Case{10, 2}}) {
    const double le = len / c.nx, n = c.ny;
    const double ref = 1.0 - 1.0 / (3.0 * n * n) + le * le / 2.0;
    double res = 0.0;
    const double r = run(c.nx, c.ny, {}, {{"ELFORM", 2}}, &res);
    std::printf("[ elform2 bending ] %d x %d: M_eff / EIk = %.5f, closed form %.5f, interior "
                "residual %.2e of E I k\n",
                c.nx, c.ny, r, ref, res / (kE * inertia * kap));
    EXPECT_NEAR(r, ref, 1e-3 * ref) << c.nx << " x " << c.ny;
  }
  const double r6 = run(20, 2, {{"IHQ", 6}, {"QM", 1.0}}, {});
  std::printf("[ elform2 bending ] ELFORM 1 IHQ 6 QM 1, 20 x 2: M_eff / EIk = %.5f\n", r6);
}

// A stressed irregular hexahedron turned rigidly 90 degrees about a skew axis in 40 steps,
// ELFORM 2: the element stress and the stress of each of the 8 points turn exactly as
// R sigma0 R^T (1e-10 relative: each point's Hughes-Winget increment is the exact rigid
// rotation), the volume stays and no energy is made.
TEST(Hex8, elform2_rigid_rotation_rotates_every_point_stress_objectively) {
  const auto nodes = irregular_hex();
  const double sig0[6] = {80.0, -20.0, 35.0, 12.0, -7.0, 25.0};
  const std::array<double, 3> axis = {1.0, 2.0, 2.0};
  auto m = lead();
  Group grp(m, make_config(m->info(), {}, {{"ELFORM", 2}}), nodes, {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(grp.init(sig0), weft::Status::ok);
  const double v0 = grp.state(0, "volume0");
  const auto pos = quarter_turn_and_drift(nodes, axis);
  ASSERT_EQ(grp.drive(pos, 1.0, 40), weft::Status::ok);
  const auto expect = rotate_voigt(rotation(axis, 0.5 * kPi), sig0);
  double worst = 0.0;
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(grp.stress[k], expect[k], 1e-10 * 80.0) << k;
  for (int p = 0; p < 8; ++p) {
    const auto sp = gp_stress(grp, 0, p);
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(sp[k], expect[k], 1e-10 * 80.0) << "point " << p << " " << k;
      worst = std::max(worst, std::fabs(sp[k] - expect[k]));
    }
  }
  std::printf("[ elform2 rotation ] worst point stress error %.1e of 80\n", worst);
  EXPECT_NEAR(grp.state(0, "volume"), v0, 1e-12 * v0);
  EXPECT_EQ(grp.he[0], 0.0);
  EXPECT_NEAR(grp.ie[0], 0.0, 1e-10 * 80.0 * v0);
}

// Plastic: MAT_003 lead of the lead-plate deck (t-mm-s: E 17 GPa, nu 0.4, SIGY 8 MPa, ETAN 15
// MPa, BETA 0.2, Cowper-Symonds 600/3) in one cube compressed along z to 5 % at 500/s in 200
// steps with isochoric lateral stretch (a homogeneous field, far beyond the yield strain 4.7e-4).
// ELFORM 1 and ELFORM 2 see the same strain at every point, so the stress-strain curve, the
// effective plastic strain (ELFORM 2: volume mean of its points) and the internal energy must
// agree to 1e-6 relative at every step.
TEST(Hex8, elform2_plastic_uniaxial_compression_matches_elform1) {
  const auto& mf = *registry().find_material("plastic_kinematic");
  weft::Params given;
  for (const auto& [k, v] : std::map<std::string, double>{{"RO", 11.27e-9}, {"E", 17e3},
                                                          {"PR", 0.4}, {"SIGY", 8.0},
                                                          {"ETAN", 15.0}, {"BETA", 0.2},
                                                          {"SRC", 600.0}, {"SRP", 3.0}})
    given.set(k, v);
  std::vector<std::string> errs;
  const weft::Params mp = weft::resolve_params(mf.spec, given, mf.check, errs);
  ASSERT_TRUE(errs.empty());
  std::shared_ptr<weft::Material> mat = mf.create(mp);
  const auto nodes = box(1, 1, 1);
  Group g1(mat, make_config(mat->info(), {{"IHQ", 4}, {"QM", 0.05}}), nodes,
           {0, 1, 2, 3, 4, 5, 6, 7});
  Group g2(mat, make_config(mat->info(), {}, {{"ELFORM", 2}}), nodes, {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(g1.init(), weft::Status::ok);
  ASSERT_EQ(g2.init(), weft::Status::ok);
  const double t_end = 1e-4, eps_end = 0.05;
  auto pos = [&](double t, std::vector<double>& x) {
    const double lz = 1.0 - eps_end * t / t_end, lx = 1.0 / std::sqrt(lz);
    for (int a = 0; a < 8; ++a) {
      x[3 * a] = lx * nodes[3 * a];
      x[3 * a + 1] = lx * nodes[3 * a + 1];
      x[3 * a + 2] = lz * nodes[3 * a + 2];
    }
  };
  double worst = 0.0, worst_ep = 0.0, worst_ie = 0.0;
  for (int step = 0; step < 200; ++step) {
    const double t1 = t_end * (step + 1) / 200.0;
    ASSERT_EQ(g1.drive(pos, t1, 1), weft::Status::ok);
    ASSERT_EQ(g2.drive(pos, t1, 1), weft::Status::ok);
    const double smax = max_abs(g1.stress.data(), 6);
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(g2.stress[k], g1.stress[k], 1e-6 * smax) << "step " << step << " " << k;
      worst = std::max(worst, std::fabs(g2.stress[k] - g1.stress[k]) / smax);
    }
    const double ep1 = g1.mstate[0], ep2 = g2.mstate[0];
    EXPECT_NEAR(ep2, ep1, 1e-6 * std::max(ep1, 1e-12)) << "step " << step;
    if (ep1 > 0.0) worst_ep = std::max(worst_ep, std::fabs(ep2 - ep1) / ep1);
    EXPECT_NEAR(g2.ie[0], g1.ie[0], 1e-6 * std::fabs(g1.ie[0])) << "step " << step;
    if (g1.ie[0] != 0.0) worst_ie = std::max(worst_ie, std::fabs(g2.ie[0] / g1.ie[0] - 1.0));
  }
  // Beyond yield: plastic strain of the order of the imposed strain, deviatoric stress at
  // the (rate-scaled, hardened) yield stress.
  const double* s = g1.stress.data();
  const double ep = g1.mstate[0];
  std::printf("[ elform2 plastic ] eps_p %.4f, sigma_zz - sigma_xx = %.4f MPa; worst "
              "ELFORM 2 vs 1: stress %.1e, eps_p %.1e, internal energy %.1e\n",
              ep, s[2] - s[0], worst, worst_ep, worst_ie);
  EXPECT_GT(ep, 0.045);
  EXPECT_LT(s[2] - s[0], -8.0);
  for (int p = 0; p < 8; ++p)
    EXPECT_NEAR(g2.state(0, "gp" + std::to_string(p + 1) + "_eps_p"), ep, 1e-6 * ep) << p;
  EXPECT_EQ(g2.he[0], 0.0);
}

}  // namespace

namespace {

/// MAT_003 copper of the Taylor bar deck (SI: RO 8930, E 117 GPa, nu 0.35, SIGY 400 MPa, ETAN
/// 100 MPa, BETA 1, no rate effect).
std::shared_ptr<weft::Material> copper_mat003() {
  const auto& mf = *registry().find_material("plastic_kinematic");
  weft::Params given;
  for (const auto& [k, v] : std::map<std::string, double>{{"RO", 8930.0}, {"E", 1.17e11},
                                                          {"PR", 0.35}, {"SIGY", 4.0e8},
                                                          {"ETAN", 1.0e8}, {"BETA", 1.0},
                                                          {"FS", 1e20}})
    given.set(k, v);
  std::vector<std::string> errs;
  const weft::Params mp = weft::resolve_params(mf.spec, given, mf.check, errs);
  if (!errs.empty()) throw std::runtime_error(errs.front());
  return mf.create(mp);
}

// Large homogeneous deformation, ELFORM 2 against ELFORM 1 (MAT_003 copper): a skewed
// parallelepiped (2 x 0.5 x 1.5 mm-ish, sheared edges) compressed along z to 35 % of its
// height (ln strain -1.05) with isochoric lateral stretch, sheared by gamma = 0.8 and turned
// 60 degrees about a skew axis, in 2000 steps over 100 us (bulk viscosity on). The velocity
// field is affine, so every Gauss point sees the element's velocity gradient exactly: stress,
// eps_p (every point and the mean), internal energy and nodal forces must agree with ELFORM 1
// to 1e-8 relative at every step, and ELFORM 1 books no hourglass energy.
TEST(Hex8, elform2_large_homogeneous_compression_shear_rotation_matches_elform1) {
  std::shared_ptr<weft::Material> mat = copper_mat003();
  const double a[3][3] = {{2e-3, 0.3e-3, 0.2e-3}, {0.1e-3, 0.5e-3, -0.15e-3}, {0.0, 0.1e-3, 1.5e-3}};
  const auto cube = box(1, 1, 1);
  std::vector<double> nodes(24);
  for (int n = 0; n < 8; ++n)
    for (int i = 0; i < 3; ++i) {
      double s = 0.0;
      for (int j = 0; j < 3; ++j) s += a[i][j] * cube[3 * n + j];
      nodes[3 * n + i] = s;
    }
  Group g1(mat, make_config(mat->info(), {{"IHQ", 4}, {"QM", 0.05}}), nodes,
           {0, 1, 2, 3, 4, 5, 6, 7});
  Group g2(mat, make_config(mat->info(), {}, {{"ELFORM", 2}}), nodes, {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(g1.init(), weft::Status::ok);
  ASSERT_EQ(g2.init(), weft::Status::ok);
  const double t_end = 1e-4;
  const std::array<double, 3> axis = {1.0, -2.0, 1.5};
  auto pos = [&](double t, std::vector<double>& x) {
    const double s = t / t_end, lz = 1.0 - 0.65 * s, lx = 1.0 / std::sqrt(lz), gam = 0.8 * s;
    const auto r = rotation(axis, kPi / 3.0 * s);
    for (int n = 0; n < 8; ++n) {
      const double* p = &nodes[3 * n];
      const double u[3] = {lx * p[0] + gam * lz * p[2], lx * p[1], lz * p[2]};
      for (int i = 0; i < 3; ++i)
        x[3 * n + i] = r[3 * i] * u[0] + r[3 * i + 1] * u[1] + r[3 * i + 2] * u[2];
    }
  };
  const int steps = 2000;
  double worst_s = 0.0, worst_f = 0.0, worst_ep = 0.0, worst_ie = 0.0;
  for (int step = 0; step < steps; ++step) {
    const double t1 = t_end * (step + 1) / steps;
    ASSERT_EQ(g1.drive(pos, t1, 1), weft::Status::ok) << step;
    ASSERT_EQ(g2.drive(pos, t1, 1), weft::Status::ok) << step;
    const double smax = max_abs(g1.stress.data(), 6), fmax = max_abs(g1.force.data(), 24);
    for (int k = 0; k < 6; ++k)
      worst_s = std::max(worst_s, std::fabs(g2.stress[k] - g1.stress[k]) / smax);
    for (int k = 0; k < 24; ++k)
      worst_f = std::max(worst_f, std::fabs(g2.force[k] - g1.force[k]) / fmax);
    const double ep1 = g1.mstate[0];
    if (ep1 > 0.0) {
      worst_ep = std::max(worst_ep, std::fabs(g2.mstate[0] - ep1) / ep1);
      for (int p = 0; p < 8; ++p)
        worst_ep = std::max(
            worst_ep, std::fabs(g2.state(0, "gp" + std::to_string(p + 1) + "_eps_p") - ep1) / ep1);
    }
    if (g1.ie[0] != 0.0) worst_ie = std::max(worst_ie, std::fabs(g2.ie[0] / g1.ie[0] - 1.0));
  }
  const double ep = g1.mstate[0];
  std::printf("[ elform2 large homogeneous ] eps_p %.3f, relative volume %.6f; worst ELFORM 2 "
              "vs 1: stress %.1e, force %.1e, eps_p %.1e, internal energy %.1e\n",
              ep, g2.state(0, "relative_volume"), worst_s, worst_f, worst_ep, worst_ie);
  EXPECT_GT(ep, 1.0);
  EXPECT_LT(worst_s, 1e-8);
  EXPECT_LT(worst_f, 1e-8);
  EXPECT_LT(worst_ep, 1e-8);
  EXPECT_LT(worst_ie, 1e-8);
  EXPECT_LT(std::fabs(g1.he[0]), 1e-10 * g1.ie[0]);
  EXPECT_EQ(g2.he[0], 0.0);
}

}  // namespace


namespace {

/// Quarter model of a square copper column (n x n x nz cubes of side h, symmetry planes x = 0
/// and y = 0) hitting a frictionless rigid wall at z = 0 at speed v0, run by central
/// differences with the element's own stable step (TSSFAC 0.9) to t_end. Returns the current
/// length (top centre node z), the radial position of the outer corner of the impact face and
/// the final energy ratio (kinetic + internal + hourglass over the initial kinetic energy of
/// the nodes off the wall; the wall layer is stopped at t = 0).
struct ImpactResult {
  double length = 0.0, spread = 0.0, energy_ratio = 0.0, ep_max = 0.0;
  int cycles = 0;
};
ImpactResult column_impact(int elform, double qm, int n, int nz, double h, double v0,
                           double t_end) {
  std::shared_ptr<weft::Material> mat = copper_mat003();
  const BoxMesh bm = box_mesh(n, n, nz, n * h, n * h, nz * h);
  Group g(mat, make_config(mat->info(), {{"IHQ", 4}, {"QM", qm}}, {{"ELFORM", elform}}),
          bm.nodes, bm.conn);
  EXPECT_EQ(g.init(), weft::Status::ok);
  const size_t nn = bm.nodes.size() / 3;
  std::vector<double> m(nn, 0.0);
  for (int32_t e = 0; e < g.n; ++e)
    for (int a = 0; a < 8; ++a) m[g.conn[8 * e + a]] += g.mass[8 * e + a];
  auto constrain = [&](std::vector<double>& v) {
    for (size_t a = 0; a < nn; ++a) {
      if (bm.nodes[3 * a] == 0.0) v[3 * a] = 0.0;
      if (bm.nodes[3 * a + 1] == 0.0) v[3 * a + 1] = 0.0;
      if (bm.nodes[3 * a + 2] == 0.0) v[3 * a + 2] = 0.0;  // on the wall from the start
    }
  };
  for (size_t a = 0; a < nn; ++a) g.v[3 * a + 2] = -v0;
  constrain(g.v);
  double ke0 = 0.0;
  for (size_t a = 0; a < nn; ++a) ke0 += 0.5 * m[a] * g.v[3 * a + 2] * g.v[3 * a + 2];
  EXPECT_EQ(g.cycle(0.0), weft::Status::ok);
  double t = 0.0;
  ImpactResult r;
  while (t < t_end) {
    double dt = std::numeric_limits<double>::infinity();
    for (double d : g.sdt) dt = std::min(dt, 0.9 * d);
    const auto f = g.assembled();
    for (size_t k = 0; k < g.v.size(); ++k) g.v[k] -= dt * f[k] / m[k / 3];
    constrain(g.v);
    for (size_t k = 0; k < g.x.size(); ++k) g.x[k] += dt * g.v[k];
    t += dt;
    const weft::Status s = g.cycle(dt);
    EXPECT_EQ(s, weft::Status::ok) << "ELFORM " << elform << " at t = " << t;
    if (s != weft::Status::ok) break;
  }
  double ke = 0.0;
  for (size_t a = 0; a < nn; ++a)
    for (int i = 0; i < 3; ++i) ke += 0.5 * m[a] * g.v[3 * a + i] * g.v[3 * a + i];
  r.length = g.x[3 * bm.id(0, 0, nz) + 2];
  r.spread = g.x[3 * bm.id(n, 0, 0)];
  r.energy_ratio = (ke + sum(g.ie) + sum(g.he)) / ke0;
  for (int32_t e = 0; e < g.n; ++e) r.ep_max = std::max(r.ep_max, g.mstate[9 * e]);
  r.cycles = g.cycles;
  return r;
}

// Non-homogeneous large strain: a 3 x 3 x 12 quarter copper column (0.4 mm cubes) hits a
// frictionless wall at 200 m/s and is run 6 us (impact-face strains beyond 50 %). The 1-point
// element's result depends on its hourglass stiffness (elastic moduli, QM), which resists the
// non-uniform flow of the impact end; ELFORM 2 has no such term, so it is compared with
// ELFORM 1 at QM 0.001 (hourglass stiffness too small to matter): length change within 2 %,
// impact-face spread within 3 % (measured 1.7 %), largest eps_p within 10 %, energy conserved to 1 % in both, and ELFORM
// 1 QM 0.05 is printed to show the hourglass stiffening.
TEST(Hex8, elform2_column_impact_large_strain_matches_elform1_without_hourglass_stiffness) {
  const double h = 0.4e-3, v0 = 200.0, t_end = 6e-6;
  const ImpactResult r2 = column_impact(2, 0.0, 3, 12, h, v0, t_end);
  const ImpactResult r1 = column_impact(1, 0.001, 3, 12, h, v0, t_end);
  const ImpactResult r1s = column_impact(1, 0.05, 3, 12, h, v0, t_end);
  std::printf("[ elform2 column impact ] L0 4.8 mm, face corner x0 1.2 mm:\n"
              "  ELFORM 2:          L %.4f mm, face corner %.4f mm, eps_p max %.3f, energy "
              "ratio %.4f, %d cycles\n"
              "  ELFORM 1 QM 0.001: L %.4f mm, face corner %.4f mm, eps_p max %.3f, energy "
              "ratio %.4f\n"
              "  ELFORM 1 QM 0.05:  L %.4f mm, face corner %.4f mm, eps_p max %.3f, energy "
              "ratio %.4f\n",
              r2.length * 1e3, r2.spread * 1e3, r2.ep_max, r2.energy_ratio, r2.cycles,
              r1.length * 1e3, r1.spread * 1e3, r1.ep_max, r1.energy_ratio, r1s.length * 1e3,
              r1s.spread * 1e3, r1s.ep_max, r1s.energy_ratio);
  EXPECT_GT(r2.ep_max, 0.5);
  EXPECT_NEAR(r2.length, r1.length, 0.02 * (4.8e-3 - r1.length));
  EXPECT_NEAR(r2.spread, r1.spread, 0.03 * r1.spread);
  EXPECT_NEAR(r2.ep_max, r1.ep_max, 0.1 * r1.ep_max);
  EXPECT_NEAR(r2.energy_ratio, 1.0, 0.01);
  EXPECT_NEAR(r1.energy_ratio, 1.0, 0.01);
}

}  // namespace

namespace {

// ELFORM 1 runs its kernel over packs of elements side by side (plugins/elements/hex8/
// hex8_pack.h), lane by lane the operations of one element. What can go wrong is the packing:
// a lane gathered from or scattered to the wrong element, a spare lane of a short last pack
// written, a dead element's lane leaking into its neighbours, the pack's sums differing from
// the one-element ones. So: 11 randomly distorted, moving, pre-stressed elements in one block
// (not a multiple of the pack width, two of them dead) must give, element by element, the bits
// each gives alone in a block of one (where it sits in lane 0 of a pack of copies), whichever
// block position it has; and at rest the cycle's stable step must be the bits of init()'s,
// which runs the one-element instantiation of the same templates.
std::vector<double> distorted_hex(std::mt19937& rng, double shift) {
  std::uniform_real_distribution<double> u(-0.22, 0.22);
  std::vector<double> x = box(1.0 + 0.5 * u(rng), 1.0 + 0.5 * u(rng), 0.4 + u(rng));
  const auto r = rotation({u(rng) + 0.3, u(rng) - 0.2, 1.0}, 4.0 * u(rng));
  for (int a = 0; a < 8; ++a) {
    double p[3];
    for (int i = 0; i < 3; ++i) p[i] = x[3 * a + i] + u(rng);
    for (int i = 0; i < 3; ++i)
      x[3 * a + i] = r[3 * i] * p[0] + r[3 * i + 1] * p[1] + r[3 * i + 2] * p[2] + shift;
  }
  return x;
}

struct PackCase {
  std::vector<double> x;                    // 8 nodes per element, own nodes
  std::vector<double> v;
  std::vector<double> sig0;
};

PackCase pack_case(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PackCase c;
  for (int e = 0; e < n; ++e) {
    const auto xe = distorted_hex(rng, 3.0 * e);
    c.x.insert(c.x.end(), xe.begin(), xe.end());
    for (int k = 0; k < 24; ++k) c.v.push_back(2.0e3 * u(rng));
    for (int k = 0; k < 6; ++k) c.sig0.push_back(5.0 * u(rng));
  }
  return c;
}

// Runs elements idx of the case (in that order) as one block for `cycles` cycles; returns, per
// element of idx, everything the kernel writes (forces, stress, element state, step, energies).
std::vector<std::vector<double>> run_block(const weft::ElementConfig& cfg, const PackCase& pc,
                                           const std::vector<int>& idx,
                                           const std::vector<int>& dead, int cycles,
                                           bool moving, std::vector<double>* init_dt = nullptr,
                                           std::vector<double>* cycle_dt = nullptr) {
  std::vector<double> nodes;
  std::vector<int32_t> conn;
  std::vector<double> sig0;
  for (size_t k = 0; k < idx.size(); ++k) {
    const int e = idx[k];
    nodes.insert(nodes.end(), pc.x.begin() + 24 * e, pc.x.begin() + 24 * e + 24);
    for (int a = 0; a < 8; ++a) conn.push_back(static_cast<int32_t>(8 * k + a));
    sig0.insert(sig0.end(), pc.sig0.begin() + 6 * e, pc.sig0.begin() + 6 * e + 6);
  }
  Group g(lead(), cfg, nodes, conn);
  EXPECT_EQ(g.init(sig0.data()), weft::Status::ok);
  if (init_dt) *init_dt = g.sdt;
  for (size_t k = 0; k < idx.size(); ++k)
    if (std::find(dead.begin(), dead.end(), idx[k]) != dead.end()) g.alive[k] = 0;
  if (moving)
    for (size_t k = 0; k < idx.size(); ++k)
      for (int j = 0; j < 24; ++j) g.v[24 * k + j] = pc.v[24 * idx[k] + j];
  const double dt = 2.0e-7;
  for (int c = 0; c < cycles; ++c) {
    EXPECT_EQ(g.cycle(moving ? dt : 0.0), weft::Status::ok);
    if (cycle_dt && c == 0) *cycle_dt = g.sdt;
    for (size_t i = 0; i < g.x.size(); ++i) g.x[i] += dt * g.v[i];
  }
  std::vector<std::vector<double>> out(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    auto& o = out[k];
    o.insert(o.end(), g.force.begin() + 24 * k, g.force.begin() + 24 * k + 24);
    o.insert(o.end(), g.stress.begin() + 6 * k, g.stress.begin() + 6 * k + 6);
    o.insert(o.end(), g.estate.begin() + g.tr.state_size * k,
             g.estate.begin() + g.tr.state_size * (k + 1));
    o.push_back(g.sdt[k]);
    o.push_back(g.ie[k]);
    o.push_back(g.he[k]);
  }
  return out;
}

TEST(Hex8, pack_kernel_gives_each_element_its_own_bits_in_any_block_position) {
  const int n = 11;  // two packs of 4 and a short one of 3
  const PackCase pc = pack_case(n, 20261221u);
  SolidTestElastic m0(kRho, kE, kNu);
  std::vector<int> order(n), reversed(n);
  for (int e = 0; e < n; ++e) order[e] = e, reversed[e] = n - 1 - e;
  const std::vector<int> dead = {5, 9};
  for (const double ihq : {1.0, 4.0, 6.0}) {
    SCOPED_TRACE("IHQ " + std::to_string(ihq));
    const auto cfg = make_config(m0.info(), {{"IHQ", ihq}, {"QM", 0.1}});
    const auto block = run_block(cfg, pc, order, dead, 3, true);
    const auto back = run_block(cfg, pc, reversed, dead, 3, true);
    int compared = 0;
    for (int e = 0; e < n; ++e) {
      SCOPED_TRACE("element " + std::to_string(e));
      const bool is_dead = std::find(dead.begin(), dead.end(), e) != dead.end();
      const auto alone = run_block(cfg, pc, {e}, is_dead ? std::vector<int>{e} : std::vector<int>{},
                                   3, true)[0];
      ASSERT_EQ(block[e].size(), alone.size());
      for (size_t k = 0; k < alone.size(); ++k) {
        // Bitwise (NaN would fail both): the same operations on the same inputs.
        EXPECT_EQ(block[e][k], alone[k]) << "entry " << k;
        EXPECT_EQ(back[n - 1 - e][k], alone[k]) << "entry " << k << " (reversed block)";
        ++compared;
      }
      if (is_dead) {
        for (int k = 0; k < 24; ++k) EXPECT_EQ(block[e][k], 0.0);
        EXPECT_TRUE(std::isinf(block[e][30 + 16]));  // stable step of a dead element
      } else {
        // A live element that moves has forces and a finite positive step.
        EXPECT_GT(max_abs(block[e].data(), 24), 0.0);
        EXPECT_GT(block[e][30 + 16], 0.0);
        EXPECT_TRUE(std::isfinite(block[e][30 + 16]));
      }
    }
    EXPECT_EQ(compared, n * static_cast<int>(block[0].size()));
    // At rest (no velocity, dt 0: tr D = 0) the first cycle's step is init()'s to the bit.
    std::vector<double> dt_init, dt_cycle;
    run_block(cfg, pc, order, {}, 1, false, &dt_init, &dt_cycle);
    ASSERT_EQ(dt_init.size(), static_cast<size_t>(n));
    for (int e = 0; e < n; ++e) EXPECT_EQ(dt_cycle[e], dt_init[e]) << "element " << e;
  }
}

}  // namespace
