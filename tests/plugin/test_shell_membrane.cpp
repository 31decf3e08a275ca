// shell_membrane plugin: the real .so through the real loader, driven like the core drives it
// (x^n, v^{n-1/2}, dt^{n-1/2}; first cycle dt = 0) with a test-local linear-elastic material.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "plugin/loader.h"
#include "weft/element.h"
#include "weft/material.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Hypoelastic isotropic law for the tests (the real material plugins are tested elsewhere).
/// Plane stress: sigma_zz = 0 and the thickness strain increment is returned in deps[2].
class MembraneTestElastic final : public weft::Material {
 public:
  MembraneTestElastic(double rho, double e, double nu) : rho_(rho), e_(e), nu_(nu) {}
  weft::MaterialInfo info() const override {
    weft::MaterialInfo m;
    m.density = rho_;
    m.youngs = e_;
    m.poisson = nu_;
    m.bulk = e_ / (3.0 * (1.0 - 2.0 * nu_));
    m.shear = e_ / (2.0 * (1.0 + nu_));
    m.aopt = aopt;
    for (int i = 0; i < 3; ++i) m.a_vector[i] = a_vector[i];
    return m;
  }
  weft::Status update(weft::MaterialBatch& b) const override {
    const double g = e_ / (2.0 * (1.0 + nu_)), c = e_ / (1.0 - nu_ * nu_);
    for (int32_t i = 0; i < b.n; ++i) {
      double* d = b.deps + 6 * i;
      const double* so = b.sig_old + 6 * i;
      double* sn = b.sig_new + 6 * i;
      sn[0] = so[0] + c * (d[0] + nu_ * d[1]);
      sn[1] = so[1] + c * (d[1] + nu_ * d[0]);
      sn[2] = 0.0;
      sn[3] = so[3] + g * d[3];
      sn[4] = so[4] + g * d[4];
      sn[5] = so[5] + g * d[5];
      d[2] = -nu_ / (1.0 - nu_) * (d[0] + d[1]);
      b.sound_speed[i] = plate_speed();
    }
    if (b.material_angle && b.n > 0) last_angle = b.material_angle[0];
    ++updates;
    return weft::Status::ok;
  }
  double plate_modulus() const { return e_ / (1.0 - nu_ * nu_); }
  double plate_speed() const { return std::sqrt(plate_modulus() / rho_); }
  double shear() const { return e_ / (2.0 * (1.0 + nu_)); }

  int32_t aopt = -1;
  double a_vector[3] = {1.0, 0.0, 0.0};
  mutable double last_angle = -99.0;
  mutable int updates = 0;

 private:
  double rho_, e_, nu_;
};

const weft::Registry& registry() {
  static std::shared_ptr<weft::Registry> reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  return *reg;
}

const weft::ElementFactory& factory() {
  const weft::ElementFactory* f = registry().find_element("shell_membrane");
  if (!f) throw std::runtime_error("shell_membrane.so not found in " WEFT_PLUGIN_BUILD_DIR);
  return *f;
}

/// Section/hourglass values the way the core builds them: spec defaults, then the deck's.
weft::ElementConfig make_config(const weft::MaterialInfo& mi, std::map<std::string, double> sec,
                                std::map<std::string, double> hg = {}) {
  weft::ElementConfig c;
  for (const auto& d : factory().spec.defs()) c.section.set(d.name, d.fallback);
  c.section.set("ELFORM", 2);
  c.section.set("NIP", 1);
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

/// One element group with core-owned arrays, as the solver holds them.
struct Group {
  std::shared_ptr<weft::Element> el;
  weft::ElementTraits tr;
  std::shared_ptr<MembraneTestElastic> mat;
  int32_t n = 0, npe = 0;
  std::vector<int32_t> conn;
  std::vector<double> x0, x, v, force, stress, mstate, estate, sdt, ie, he, scratch, ms, mass;
  std::vector<uint8_t> alive;
  double t = 0.0;
  int cycles = 0;
  int32_t bad = -1;

  Group(std::shared_ptr<MembraneTestElastic> m, const weft::ElementConfig& cfg,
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
  }
  weft::Status init(const double* thick = nullptr, const double* beta = nullptr,
                    const double* sig0 = nullptr) {
    weft::ElementInitBlock b;
    b.n = n;
    b.conn = conn.data();
    b.x0 = x0.data();
    std::vector<double> zero(n * 4, 0.0);
    b.thickness = thick ? thick : zero.data();
    b.beta = beta;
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
    b.mat_state = nullptr;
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
  /// Assembled nodal internal force [3 * nodes].
  std::vector<double> assembled() const {
    std::vector<double> f(x.size(), 0.0);
    for (int32_t e = 0; e < n; ++e)
      for (int a = 0; a < npe; ++a)
        for (int i = 0; i < 3; ++i) f[3 * conn[e * npe + a] + i] += force[(e * npe + a) * 3 + i];
    return f;
  }
  std::vector<double> global_stress() {
    std::vector<double> out(n * 6);
    weft::ElementBlock b = block(0.0);
    el->global_stress(b, out.data());
    return out;
  }
  std::vector<double> thickness() {
    std::vector<double> out(n);
    weft::ElementBlock b = block(0.0);
    el->thickness(b, out.data());
    return out;
  }
  double state(int32_t e, const std::string& name) const {
    const auto it = std::find(tr.state_names.begin(), tr.state_names.end(), name);
    if (it == tr.state_names.end()) throw std::runtime_error("no state " + name);
    return estate[e * tr.state_size + (it - tr.state_names.begin())];
  }
  /// Imposes x(t) up to t_end in equal steps with central-difference velocities; the very
  /// first cycle has dt = 0, as in the core.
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

/// Rotation matrix about a unit axis (Rodrigues), row-major.
std::array<double, 9> rotation(std::array<double, 3> ax, double th) {
  const double l = std::sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
  for (auto& a : ax) a /= l;
  const double c = std::cos(th), s = std::sin(th), k = 1.0 - c;
  const double x = ax[0], y = ax[1], z = ax[2];
  return {c + x * x * k,     x * y * k - z * s, x * z * k + y * s,
          y * x * k + z * s, c + y * y * k,     y * z * k - x * s,
          z * x * k - y * s, z * y * k + x * s, c + z * z * k};
}

std::array<double, 3> apply(const std::array<double, 9>& r, const double* p) {
  return {r[0] * p[0] + r[1] * p[1] + r[2] * p[2], r[3] * p[0] + r[4] * p[1] + r[5] * p[2],
          r[6] * p[0] + r[7] * p[1] + r[8] * p[2]};
}

/// R S R^T for a Voigt stress (xx yy zz xy yz zx).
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

double max_abs(const double* a, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) m = std::max(m, std::fabs(a[i]));
  return m;
}

// Yarn-like constants in t-mm-s-MPa units.
constexpr double kRho = 1.44e-9, kE = 90e3, kNu = 0.3, kT = 0.1;

std::shared_ptr<MembraneTestElastic> yarn() {
  return std::make_shared<MembraneTestElastic>(kRho, kE, kNu);
}

// ---------------------------------------------------------------------------------------------

TEST(ShellMembrane, registry_serves_elforms_1_2_5_and_describes_what_runs) {
  // With NIP = 1 (ELFORM 1, 2) and for ELFORM 5; NIP > 1 and ELFORM 16 go to shell_bt.
  weft::Params sec;
  sec.set("NIP", 1);
  for (int elform : {1, 2, 5}) {
    sec.set("ELFORM", elform);
    const weft::ElementFactory* f = registry().element_for("*SECTION_SHELL", elform, &sec);
    ASSERT_NE(f, nullptr) << elform;
    EXPECT_EQ(f->name, "shell_membrane");
  }
  sec.set("ELFORM", 16);
  const weft::ElementFactory* f16 = registry().element_for("*SECTION_SHELL", 16, &sec);
  ASSERT_NE(f16, nullptr);
  EXPECT_NE(f16->name, "shell_membrane");
  auto m = yarn();
  auto el = factory().create(make_config(m->info(), {{"T1", kT}}));
  EXPECT_NE(el->describe().find("1-point corotational membrane (Belytschko-Tsay local frame), "
                                "NIP=1, no bending stiffness"),
            std::string::npos)
      << el->describe();
  EXPECT_TRUE(el->traits().is_shell);
  EXPECT_EQ(el->traits().nodes_per_element, 4);
}

TEST(ShellMembrane, check_rejects_nip2_and_bad_fields_with_messages) {
  auto m = yarn();
  const auto& chk = factory().check;
  // The message users see for a Belytschko-Tsay deck left at LS-DYNA's NIP default.
  auto e = chk(make_config(m->info(), {{"T1", kT}, {"NIP", 2}}));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "NIP = 2: shell_membrane integrates one point through the thickness (no "
                  "bending stiffness); set NIP = 1");
  e = chk(make_config(m->info(), {{"T1", kT}, {"NIP", 2}, {"ELFORM", 1}}));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("NIP = 2"), std::string::npos);
  EXPECT_TRUE(chk(make_config(m->info(), {{"T1", kT}, {"NIP", 1}})).empty());
  // ELFORM 5 is a membrane in LS-DYNA too: NIP does not apply.
  EXPECT_TRUE(chk(make_config(m->info(), {{"T1", kT}, {"NIP", 2}, {"ELFORM", 5}})).empty());
  // T1 = 0: the thickness comes from *ELEMENT_SHELL_THICKNESS (init refuses an element that
  // has none on every node); a negative one is refused.
  EXPECT_TRUE(chk(make_config(m->info(), {{"T1", 0.0}})).empty());
  e = chk(make_config(m->info(), {{"T1", -1.0}}));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("T1 = -1"), std::string::npos) << e[0];
  e = chk(make_config(m->info(), {{"T1", kT}}, {{"IHQ", 6}}));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("IHQ = 6"), std::string::npos) << e[0];
  e = chk(make_config(m->info(), {{"T1", kT}, {"ELFORM", 16}}));
  ASSERT_FALSE(e.empty());
  EXPECT_NE(e[0].find("ELFORM = 16"), std::string::npos) << e[0];
}

// Patch test (MacNeal-Harder style): an irregular 2x2 patch in a tilted plane, a linear
// displacement field imposed incrementally on every node. The 1-point gradient reproduces
// linear fields exactly, so every element must carry the same global stress (1e-9 relative:
// only round-off separates them) and the interior node must be in equilibrium (1e-9 of a
// typical nodal force). Both hourglass controls must stay silent (no hourglass energy).
TEST(ShellMembrane, patch_test_uniform_stress_and_interior_equilibrium) {
  const auto r = rotation({1.0, 2.0, 3.0}, 0.7);
  std::vector<double> p2 = {0, 0, 0.87, 0, 2, 0, 0, 1, 1.13, 0.91, 2, 1.08, 0, 2, 1, 2, 2, 2};
  std::vector<double> nodes;
  for (int k = 0; k < 9; ++k) {
    const double p[3] = {p2[2 * k], p2[2 * k + 1], 0.0};
    const auto q = apply(r, p);
    for (int i = 0; i < 3; ++i) nodes.push_back(q[i] + 5.0 * (i + 1));
  }
  const std::vector<int32_t> conn = {0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 7, 6, 4, 5, 8, 7};
  // In-plane displacement gradient (plane coordinates) with stretch, shear and rotation.
  const double g[2][2] = {{2e-4, 1.5e-4}, {0.5e-4, -1e-4}};
  for (int ihq : {1, 4}) {
    auto m = yarn();
    Group grp(m, make_config(m->info(), {{"T1", kT}}, {{"IHQ", ihq}}), nodes, conn);
    ASSERT_EQ(grp.init(), weft::Status::ok);
    auto pos = [&](double t, std::vector<double>& x) {
      for (int k = 0; k < 9; ++k) {
        const double u[3] = {t * (g[0][0] * p2[2 * k] + g[0][1] * p2[2 * k + 1]),
                             t * (g[1][0] * p2[2 * k] + g[1][1] * p2[2 * k + 1]), 0.0};
        const auto du = apply(r, u);
        for (int i = 0; i < 3; ++i) x[3 * k + i] = nodes[3 * k + i] + du[i];
      }
    };
    ASSERT_EQ(grp.drive(pos, 1.0, 40), weft::Status::ok);
    const auto sg = grp.global_stress();
    const double smax = max_abs(sg.data(), 6);
    ASSERT_GT(smax, 1.0);
    for (int e = 1; e < 4; ++e)
      for (int k = 0; k < 6; ++k)
        EXPECT_NEAR(sg[6 * e + k], sg[k], 1e-9 * smax) << "element " << e << " comp " << k;
    // Against small-strain plane stress: the increments add up to a hypoelastic (rotated,
    // logarithmic-like) measure, which differs from sym(g) by O(|g|) = 2e-4 relative.
    const double exx = g[0][0], eyy = g[1][1], gxy = g[0][1] + g[1][0];
    const double loc[6] = {m->plate_modulus() * (exx + kNu * eyy),
                           m->plate_modulus() * (eyy + kNu * exx), 0.0, m->shear() * gxy, 0.0,
                           0.0};
    const auto expect = rotate_voigt(r, loc);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(sg[k], expect[k], 2e-3 * smax) << k;
    const auto f = grp.assembled();
    const double fscale = smax * kT * 1.0;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[3 * 4 + i], 0.0, 1e-9 * fscale) << i;
    // Free body: the nodal forces of the patch balance (round-off level).
    for (int i = 0; i < 3; ++i) {
      double s = 0.0;
      for (int k = 0; k < 9; ++k) s += f[3 * k + i];
      EXPECT_NEAR(s, 0.0, 1e-9 * fscale);
    }
    EXPECT_LT(std::fabs(sum(grp.he)), 1e-12 * sum(grp.ie)) << "IHQ " << ihq;
    // Stored energy = 1/2 sigma:eps V for a linear path (to the same O(|g|) accuracy).
    const double area = 4.0;
    const double w = 0.5 * (loc[0] * exx + loc[1] * eyy + loc[3] * gxy) * area * kT;
    EXPECT_NEAR(sum(grp.ie), w, 2e-3 * w);
  }
}

// A stressed element turned rigidly through 90 degrees about a skew axis in 50 steps: the
// corotational stress must not change (1e-10 relative: with the mid-step strain rate a rigid
// rotation gives exactly zero strain, so only round-off remains) and the global stress must
// turn with the element. The initial stress, given in the global frame, must arrive in the
// local frame (checked right after init, 1e-12 relative).
TEST(ShellMembrane, rigid_rotation_keeps_corotational_stress) {
  const auto r0 = rotation({0.3, -1.0, 0.4}, 0.9);
  const double sq[4][3] = {{0, 0, 0}, {1.2, 0, 0}, {1.2, 0.8, 0}, {0, 0.8, 0}};
  std::vector<double> nodes;
  for (const auto& p : sq) {
    const auto q = apply(r0, p);
    nodes.insert(nodes.end(), q.begin(), q.end());
  }
  const double sig_loc[6] = {120.0, -35.0, 0.0, 18.0, 0.0, 0.0};
  const auto sig0 = rotate_voigt(r0, sig_loc);
  auto m = yarn();
  Group grp(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3});
  ASSERT_EQ(grp.init(nullptr, nullptr, sig0.data()), weft::Status::ok);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(grp.stress[k], sig_loc[k], 1e-12 * 120.0) << k;

  const std::array<double, 3> axis = {1.0, 1.0, -0.5};
  const double c[3] = {0.3, 0.2, -0.1};
  auto pos = [&](double t, std::vector<double>& x) {
    const auto r = rotation(axis, 0.5 * kPi * t);
    for (int a = 0; a < 4; ++a) {
      const double d[3] = {nodes[3 * a] - c[0], nodes[3 * a + 1] - c[1], nodes[3 * a + 2] - c[2]};
      const auto q = apply(r, d);
      for (int i = 0; i < 3; ++i) x[3 * a + i] = c[i] + q[i] + 0.01 * t;  // plus a drift
    }
  };
  ASSERT_EQ(grp.drive(pos, 1.0, 50), weft::Status::ok);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(grp.stress[k], sig_loc[k], 1e-10 * 120.0) << k;
  const auto rend = rotation(axis, 0.5 * kPi);
  const auto expect = rotate_voigt(rend, sig0.data());
  const auto sg = grp.global_stress();
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(sg[k], expect[k], 1e-10 * 120.0) << k;
  EXPECT_NEAR(grp.thickness()[0], kT, 1e-13 * kT);
  EXPECT_NEAR(grp.he[0], 0.0, 1e-12 * 120.0 * kT);
}

// One element in uniaxial stress (lateral contraction lambda_y = lambda_x^-nu): the edge force
// must be sigma_xx * t * width with the current thickness and width (1e-10 relative: it is
// B^T sigma t A exactly), and sigma_xx must be E ln(lambda_x) (1e-6 relative: the mid-step
// increments sum to the logarithmic strain up to O(step^2)), sigma_yy ~ 0.
TEST(ShellMembrane, uniaxial_force_equals_stress_times_thickness_times_width) {
  auto m = yarn();
  const std::vector<double> nodes = {0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0};
  Group grp(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  const double lmax = 1.002;
  auto pos = [&](double t, std::vector<double>& x) {
    const double lx = 1.0 + (lmax - 1.0) * t, ly = std::pow(lx, -kNu);
    for (int a = 0; a < 4; ++a) {
      x[3 * a] = lx * nodes[3 * a];
      x[3 * a + 1] = ly * nodes[3 * a + 1];
      x[3 * a + 2] = 0.0;
    }
  };
  ASSERT_EQ(grp.drive(pos, 1.0, 200), weft::Status::ok);
  const double sxx = grp.stress[0];
  EXPECT_NEAR(sxx, kE * std::log(lmax), 1e-6 * sxx);
  EXPECT_NEAR(grp.stress[1], 0.0, 1e-6 * sxx);
  const double width = std::pow(lmax, -kNu) * 1.0;
  const double t = grp.thickness()[0];
  const auto f = grp.assembled();
  EXPECT_NEAR(f[3 * 1] + f[3 * 2], sxx * t * width, 1e-10 * sxx * t * width);
  EXPECT_NEAR(f[3 * 0] + f[3 * 3], -sxx * t * width, 1e-10 * sxx * t * width);
  EXPECT_NEAR(f[3 * 1 + 1] + f[3 * 2 + 1], 0.0, 1e-6 * sxx * t * width);
  // Through the core's sign convention: the internal force on the pulled edge points along +x
  // (the core subtracts it from the external force, so it resists the stretch).
  EXPECT_GT(f[3 * 1], 0.0);
}

// Plane stress: deps_zz = -nu/(1-nu)(deps_xx + deps_yy) from the material; with eps_yy = 0
// and *CONTROL_SHELL ISTUPD = 1 the thickness must follow t/t0 = lambda^(-nu/(1-nu)) (1e-7
// relative: log-strain summation error O(step^2) with 200 steps of 5e-5). With ISTUPD = 0,
// LS-DYNA's default, it stays t0 exactly.
TEST(ShellMembrane, thickness_decreases_by_plane_stress_contraction) {
  auto m = yarn();
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  {
    Group keep(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3});
    ASSERT_EQ(keep.init(), weft::Status::ok);
    auto pos = [&](double t, std::vector<double>& x) {
      for (int a = 0; a < 4; ++a) {
        x[3 * a] = (1.0 + 0.01 * t) * nodes[3 * a];
        x[3 * a + 1] = nodes[3 * a + 1];
        x[3 * a + 2] = 0.0;
      }
    };
    ASSERT_EQ(keep.drive(pos, 1.0, 200), weft::Status::ok);
    EXPECT_EQ(keep.thickness()[0], kT);
  }
  Group grp(m, make_config(m->info(), {{"T1", kT}, {"ISTUPD", 1}}), nodes, {0, 1, 2, 3});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  const double lmax = 1.01;
  auto pos = [&](double t, std::vector<double>& x) {
    for (int a = 0; a < 4; ++a) {
      x[3 * a] = (1.0 + (lmax - 1.0) * t) * nodes[3 * a];
      x[3 * a + 1] = nodes[3 * a + 1];
      x[3 * a + 2] = 0.0;
    }
  };
  ASSERT_EQ(grp.drive(pos, 1.0, 200), weft::Status::ok);
  const double expect = kT * std::pow(lmax, -kNu / (1.0 - kNu));
  EXPECT_NEAR(grp.thickness()[0], expect, 1e-7 * kT);
  EXPECT_NEAR(grp.state(0, "thickness"), expect, 1e-7 * kT);
  EXPECT_LT(grp.thickness()[0], kT);
}

// Triangles as degenerate quads (node 4 == node 3): two triangles making a square patch under
// a linear field must carry the same stress as each other (1e-9 relative), the repeated slot
// gets no mass and no force, mass rho t A / 3 per distinct node (1e-14 relative), stable step
// 2A / longest side / c (1e-12), and no hourglass control acts on a triangle.
TEST(ShellMembrane, triangle_as_degenerate_quad) {
  auto m = yarn();
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  Group grp(m, make_config(m->info(), {{"T1", kT}}, {{"IHQ", 1}, {"QM", 0.15}}), nodes,
            {0, 1, 2, 2, 0, 2, 3, 3});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  const double mtri = kRho * kT * 0.5 / 3.0;
  for (int e = 0; e < 2; ++e) {
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(grp.mass[4 * e + a], mtri, 1e-14 * mtri);
    EXPECT_EQ(grp.mass[4 * e + 3], 0.0);
    EXPECT_NEAR(grp.sdt[e], (2.0 * 0.5 / std::sqrt(2.0)) / m->plate_speed(),
                1e-12 * grp.sdt[e]);
  }
  auto pos = [&](double t, std::vector<double>& x) {
    for (int a = 0; a < 4; ++a) {
      const double X = nodes[3 * a], Y = nodes[3 * a + 1];
      x[3 * a] = X + t * (3e-4 * X + 1e-4 * Y);
      x[3 * a + 1] = Y + t * (-0.5e-4 * X + 2e-4 * Y);
      x[3 * a + 2] = 0.0;
    }
  };
  ASSERT_EQ(grp.drive(pos, 1.0, 20), weft::Status::ok);
  const auto sg = grp.global_stress();
  const double smax = max_abs(sg.data(), 6);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(sg[6 + k], sg[k], 1e-9 * smax) << k;
  for (int e = 0; e < 2; ++e)
    for (int i = 0; i < 3; ++i) EXPECT_EQ(grp.force[(4 * e + 3) * 3 + i], 0.0);
  const auto f = grp.assembled();
  for (int i = 0; i < 3; ++i) {
    double s = 0.0;
    for (int k = 0; k < 4; ++k) s += f[3 * k + i];
    EXPECT_NEAR(s, 0.0, 1e-9 * smax * kT);
  }
  // An hourglass-shaped velocity on the triangles: no hourglass force, no hourglass energy.
  const double h[4] = {1, -1, 1, -1};
  for (int a = 0; a < 4; ++a) grp.v[3 * a] = 1.0 * h[a];
  ASSERT_EQ(grp.cycle(1e-9), weft::Status::ok);
  EXPECT_EQ(grp.he[0], 0.0);
  EXPECT_EQ(grp.he[1], 0.0);
}

// The in-plane hourglass mode of a single square, driven by velocity: the viscous control must
// resist it (internal force along the velocity at every node, since the core subtracts f_int)
// with the documented magnitude QM rho c t sqrt(A)/4 * (gamma . v) * gamma (1e-6 relative:
// the mid-step geometry differs from the square by dt*v/2 = 5e-10) and hourglass energy
// booked trapezoidally, (f_old + f_new)/2 . v dt: f . v dt / 2 on the first loaded step.
TEST(ShellMembrane, viscous_hourglass_resists_the_mode) {
  auto m = yarn();
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const double qm = 0.1;
  Group grp(m, make_config(m->info(), {{"T1", kT}}, {{"IHQ", 1}, {"QM", qm}}), nodes,
            {0, 1, 2, 3});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  ASSERT_EQ(grp.cycle(0.0), weft::Status::ok);
  const double h[4] = {1, -1, 1, -1}, vel = 1.0, dt = 1e-9;
  for (int a = 0; a < 4; ++a) grp.v[3 * a] = vel * h[a];
  ASSERT_EQ(grp.cycle(dt), weft::Status::ok);
  const double cv = qm * kRho * m->plate_speed() * kT * 1.0 / 4.0;
  double fv = 0.0;
  for (int a = 0; a < 4; ++a) {
    const double fx = grp.force[3 * a];
    EXPECT_GT(fx * grp.v[3 * a], 0.0) << a;
    EXPECT_NEAR(fx, cv * 4.0 * vel * h[a], 1e-6 * cv * 4.0 * vel) << a;
    fv += fx * grp.v[3 * a];
  }
  EXPECT_NEAR(grp.he[0], 0.5 * fv * dt, 1e-6 * fv * dt);
  EXPECT_GT(grp.he[0], 0.0);
}

// Stiffness control (IHQ 4): the hourglass displacement d*h imposed over 100 steps stores
// energy 1/2 f.u (1e-3 relative: gamma changes with the distorted geometry, O(d) = 1e-5),
// with the documented stiffness f = QM E t d h for the unit square; moving back releases it
// (energy and force back to < 1e-3 of their peak: the spring is conservative).
TEST(ShellMembrane, stiffness_hourglass_stores_energy) {
  auto m = yarn();
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const double qm = 0.05, d = 1e-5, h[4] = {1, -1, 1, -1};
  Group grp(m, make_config(m->info(), {{"T1", kT}}, {{"IHQ", 4}, {"QM", qm}}), nodes,
            {0, 1, 2, 3});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  auto pos = [&](double s, std::vector<double>& x) {
    x = nodes;
    for (int a = 0; a < 4; ++a) x[3 * a] += s * d * h[a];
  };
  ASSERT_EQ(grp.drive(pos, 1.0, 100), weft::Status::ok);
  double fu = 0.0;
  for (int a = 0; a < 4; ++a) {
    const double fx = grp.force[3 * a];
    EXPECT_NEAR(fx, qm * kE * kT * d * h[a], 1e-3 * qm * kE * kT * d) << a;
    fu += fx * d * h[a];
  }
  EXPECT_GT(fu, 0.0);
  const double e_peak = grp.he[0];
  EXPECT_NEAR(e_peak, 0.5 * fu, 1e-3 * 0.5 * fu);
  auto back = [&](double t, std::vector<double>& x) { pos(2.0 - t, x); };
  ASSERT_EQ(grp.drive(back, 2.0, 100), weft::Status::ok);
  EXPECT_LT(std::fabs(grp.he[0]), 1e-3 * e_peak);
  EXPECT_LT(max_abs(grp.force.data(), 12), 1e-3 * qm * kE * kT * d);
}

// Both controls on a yarn-strip-shaped element (0.125 x 0.238 mm, as the single-layer yarn
// strips: 1/8 of the 1 mm pitch along the yarn, 1/4 of the 0.952 mm lens across), turned out of
// the xy plane, the mode along an in-plane direction at 70 degrees to edge 1-2, against the
// published closed forms written in their own notation (Gamma = h for a rectangle):
//  viscous, Kosloff-Frazier as in the Radioss theory manual (shell hourglass modes):
//    f_I = QM rho c t sqrt(A) / 4 * (Gamma . v) Gamma_I;
//  stiffness, Belytschko-Lin-Tsay 1984 (LS-DYNA theory manual, Belytschko-Tsay shell):
//    Qdot = QM E t A (B_aI B_aI) / 8 * qdot, f_I = gamma_I Q, with B_aI B_aI = 1/l1^2 + 1/l2^2
//    for an l1 x l2 rectangle, so the aspect ratio enters only the stiffness form.
// 1e-5 relative (viscous: the mid-step geometry is off by dt v / 2; stiffness: gamma changes
// with the distortion, d / l1 = 1e-7; at d / l1 = 1e-5 that alone gives 1.7e-5).
TEST(ShellMembrane, hourglass_of_a_strip_matches_the_published_forms) {
  auto m = yarn();
  const double l1 = 0.125, l2 = 0.238, area = l1 * l2;
  const auto r = rotation({1.0, 2.0, 3.0}, 0.4);
  const double flat[12] = {0, 0, 0, l1, 0, 0, l1, l2, 0, 0, l2, 0};
  std::vector<double> nodes(12);
  for (int a = 0; a < 4; ++a) {
    const auto p = apply(r, flat + 3 * a);
    for (int i = 0; i < 3; ++i) nodes[3 * a + i] = p[i];
  }
  const double dir_flat[3] = {std::cos(70.0 * kPi / 180.0), std::sin(70.0 * kPi / 180.0), 0.0};
  const auto u = apply(r, dir_flat);
  const double h[4] = {1, -1, 1, -1};
  {
    const double qm = 0.1, vel = 1.0, dt = 1e-9;
    Group grp(m, make_config(m->info(), {{"T1", kT}}, {{"IHQ", 1}, {"QM", qm}}), nodes,
              {0, 1, 2, 3});
    ASSERT_EQ(grp.init(), weft::Status::ok);
    ASSERT_EQ(grp.cycle(0.0), weft::Status::ok);
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i) grp.v[3 * a + i] = vel * h[a] * u[i];
    ASSERT_EQ(grp.cycle(dt), weft::Status::ok);
    const double gv = 4.0 * vel;  // Gamma . v along u
    const double fmag = qm * kRho * m->plate_speed() * kT * std::sqrt(area) / 4.0 * gv;
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(grp.force[3 * a + i], fmag * h[a] * u[i], 1e-5 * fmag) << a << " " << i;
  }
  {
    const double qm = 0.05, d = 1e-7 * l1;
    Group grp(m, make_config(m->info(), {{"T1", kT}}, {{"IHQ", 4}, {"QM", qm}}), nodes,
              {0, 1, 2, 3});
    ASSERT_EQ(grp.init(), weft::Status::ok);
    auto pos = [&](double s, std::vector<double>& x) {
      x = nodes;
      for (int a = 0; a < 4; ++a)
        for (int i = 0; i < 3; ++i) x[3 * a + i] += s * d * h[a] * u[i];
    };
    ASSERT_EQ(grp.drive(pos, 1.0, 100), weft::Status::ok);
    const double bb = 1.0 / (l1 * l1) + 1.0 / (l2 * l2);
    const double fmag = qm * kE * kT * area * bb / 8.0 * (4.0 * d);
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(grp.force[3 * a + i], fmag * h[a] * u[i], 1e-5 * fmag) << a << " " << i;
  }
}

// The default (IHQ 1) viscous membrane hourglass of one yarn strip of the single-layer case, in
// SI, against numbers worked out by hand (examples/single_layer/README.md, "Hourglass"): strip
// 0.125 x 0.238 mm, t 0.1556 mm, RO 1440, E 90 GPa, PR 0.3, so c = sqrt(E / (RO (1 - PR^2)))
// = 8287.42 m/s and sqrt(A) = 0.172482 mm. The in-plane mode v_I = v h_I e1 at v = 0.01 m/s
// gives q = 4 v and, per node, |f| = QM RO c t sqrt(A) v = 3.2028e-4 N for QM 0.1; the node's
// lumped mass RO t A / 4 is braked at the rate
// 4 QM c / sqrt(A) = 1.9219e7 1/s. The force must not depend on the step (viscous: none of
// it is accumulated), and a density multiplier m (mass scaling) multiplies it by sqrt(m).
// Tolerance 1e-5: the mid-step geometry is off by dt v / 2 = 5e-11 m (4e-7 of l1).
TEST(ShellMembrane, viscous_hourglass_of_a_yarn_strip_in_si_units) {
  const double rho = 1440.0, e = 90e9, nu = 0.3, t = 0.1556e-3, l1 = 0.125e-3, l2 = 0.238e-3;
  auto m = std::make_shared<MembraneTestElastic>(rho, e, nu);
  const std::vector<double> nodes = {0, 0, 0, l1, 0, 0, l1, l2, 0, 0, l2, 0};
  const double h[4] = {1, -1, 1, -1}, vel = 0.01;
  const double f_hand = 3.2028e-4, rate_hand = 1.9219e7;  // worked out above, 5 digits
  auto force_at = [&](double dt, double mscale, double* rate) {
    Group grp(m, make_config(m->info(), {{"T1", t}}, {{"IHQ", 1}, {"QM", 0.1}}), nodes,
              {0, 1, 2, 3});
    EXPECT_EQ(grp.init(), weft::Status::ok);
    grp.ms[0] = mscale;
    EXPECT_EQ(grp.cycle(0.0), weft::Status::ok);
    for (int a = 0; a < 4; ++a) grp.v[3 * a] = vel * h[a];
    EXPECT_EQ(grp.cycle(dt), weft::Status::ok);
    for (int a = 0; a < 4; ++a) {
      EXPECT_NEAR(grp.force[3 * a] * h[a], grp.force[0], 1e-9 * std::fabs(grp.force[0])) << a;
      EXPECT_NEAR(grp.force[3 * a + 1], 0.0, 1e-9 * std::fabs(grp.force[0])) << a;
    }
    const double mnode = rho * t * l1 * l2 / 4.0;
    EXPECT_NEAR(grp.mass[0], mnode, 1e-12 * mnode);
    if (rate) *rate = grp.force[0] / (grp.mass[0] * vel);
    return grp.force[0];
  };
  double rate = 0.0;
  const double f1 = force_at(1e-9, 1.0, &rate);
  EXPECT_NEAR(f1, f_hand, 2e-4 * f_hand);  // the hand value has 5 digits
  EXPECT_NEAR(rate, rate_hand, 2e-4 * rate_hand);
  EXPECT_NEAR(force_at(1e-8, 1.0, nullptr), f1, 1e-5 * f1);
  EXPECT_NEAR(force_at(1e-9, 4.0, nullptr), 2.0 * f1, 1e-5 * f1);
}

// A linear velocity field (translation + rotation + uniform strain rate) on an irregular,
// tilted, prestressed quad: the hourglass vectors are orthogonal to it, so both controls must
// produce zero hourglass energy and leave the forces exactly those of QM = 0 (1e-12 relative).
TEST(ShellMembrane, linear_field_gives_no_hourglass_force) {
  const auto r = rotation({0.2, 1.0, 0.5}, 1.1);
  const double q[4][3] = {{0, 0, 0}, {1.2, 0.1, 0}, {1.0, 0.9, 0}, {-0.1, 1.1, 0}};
  std::vector<double> nodes;
  for (const auto& p : q) {
    const auto y = apply(r, p);
    nodes.insert(nodes.end(), y.begin(), y.end());
  }
  const double sig_loc[6] = {50, 20, 0, -10, 0, 0};
  const auto sig0 = rotate_voigt(r, sig_loc);
  for (int ihq : {1, 4}) {
    auto m = yarn();
    Group with(m, make_config(m->info(), {{"T1", kT}}, {{"IHQ", ihq}, {"QM", 0.15}}), nodes,
               {0, 1, 2, 3});
    Group none(m, make_config(m->info(), {{"T1", kT}}, {{"IHQ", ihq}, {"QM", 0.0}}), nodes,
               {0, 1, 2, 3});
    for (Group* g : {&with, &none}) {
      ASSERT_EQ(g->init(nullptr, nullptr, sig0.data()), weft::Status::ok);
      auto pos = [&](double t, std::vector<double>& x) {
        const auto rr = rotation({1.0, -0.3, 0.7}, 0.4 * t);
        for (int a = 0; a < 4; ++a) {
          const double* p = nodes.data() + 3 * a;
          const double s[3] = {p[0] * (1 + 1e-3 * t), p[1] * (1 - 5e-4 * t) + 2e-4 * t * p[0],
                               p[2]};
          const auto y = apply(rr, s);
          for (int i = 0; i < 3; ++i) x[3 * a + i] = y[i] + 0.5 * t;
        }
      };
      ASSERT_EQ(g->drive(pos, 1.0, 10), weft::Status::ok);
    }
    const double fmax = max_abs(none.force.data(), 12);
    ASSERT_GT(fmax, 0.0);
    for (int k = 0; k < 12; ++k) EXPECT_NEAR(with.force[k], none.force[k], 1e-12 * fmax) << k;
    EXPECT_NEAR(with.he[0], 0.0, 1e-12 * std::fabs(with.ie[0]) + 1e-300) << "IHQ " << ihq;
  }
}

// Stable step = characteristic length / plate wave speed, L = A / longest side for quads
// (LS-DYNA ISDO = 0): the unit square gives 1/c and a 2 x 0.5 rectangle 0.5/c, at init and
// after a cycle (closed forms, 1e-12 relative). Lumped mass rho t A / 4 (1e-14 relative).
TEST(ShellMembrane, stable_dt_and_mass_of_unit_elements) {
  auto m = yarn();
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                     0, 0, 0, 2, 0, 0, 2, 0.5, 0, 0, 0.5, 0};
  Group grp(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3, 4, 5, 6, 7});
  ASSERT_EQ(grp.init(), weft::Status::ok);
  const double c = m->plate_speed();
  EXPECT_NEAR(grp.sdt[0], 1.0 / c, 1e-12 / c);
  EXPECT_NEAR(grp.sdt[1], 0.5 / c, 1e-12 / c);
  for (int a = 0; a < 8; ++a) EXPECT_NEAR(grp.mass[a], kRho * kT / 4.0, 1e-14 * kRho * kT);
  std::fill(grp.sdt.begin(), grp.sdt.end(), 0.0);
  ASSERT_EQ(grp.cycle(0.0), weft::Status::ok);
  EXPECT_NEAR(grp.sdt[0], 1.0 / c, 1e-12 / c);
  EXPECT_NEAR(grp.sdt[1], 0.5 / c, 1e-12 / c);
  // Nothing moves on the first cycle (dt = 0): the stress stays the initial one.
  for (double s : grp.stress) EXPECT_EQ(s, 0.0);
}

// Thickness is the element mean of the nodal values, 0 meaning the section's T1..T4 (with
// T2..T4 = T1 where blank), exact to round-off.
TEST(ShellMembrane, thickness_from_nodes_or_section) {
  auto m = yarn();
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  Group grp(m, make_config(m->info(), {{"T1", 0.01}, {"T3", 0.03}}), nodes,
            {0, 1, 2, 3, 0, 1, 2, 3});
  const double th[8] = {0.01, 0.02, 0.03, 0.04, 0, 0, 0, 0};
  ASSERT_EQ(grp.init(th), weft::Status::ok);
  EXPECT_NEAR(grp.thickness()[0], 0.025, 1e-15);
  EXPECT_NEAR(grp.thickness()[1], (0.01 + 0.01 + 0.03 + 0.01) / 4.0, 1e-15);
  EXPECT_NEAR(grp.state(0, "area0"), 1.0, 1e-15);
}

// Material axes: AOPT 0 gives BETA from *ELEMENT_SHELL_THICKNESS; AOPT 2 the a-vector projected
// onto the element plane, measured from edge 1-2, plus BETA. The angle reaches the material
// batch. Exact trigonometry, 1e-12.
TEST(ShellMembrane, material_angle_from_aopt_and_beta) {
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  {
    auto m = yarn();
    m->aopt = 0;
    Group grp(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3});
    const double beta = 30.0;
    ASSERT_EQ(grp.init(nullptr, &beta), weft::Status::ok);
    EXPECT_NEAR(grp.state(0, "material_angle"), kPi / 6.0, 1e-12);
    ASSERT_EQ(grp.cycle(0.0), weft::Status::ok);
    EXPECT_NEAR(m->last_angle, kPi / 6.0, 1e-12);
  }
  {
    auto m = yarn();
    m->aopt = 2;
    m->a_vector[0] = 1.0;
    m->a_vector[1] = 1.0;
    m->a_vector[2] = 5.0;  // the normal component is projected away
    Group grp(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3});
    const double beta = 10.0;
    ASSERT_EQ(grp.init(nullptr, &beta), weft::Status::ok);
    EXPECT_NEAR(grp.state(0, "material_angle"), kPi / 4.0 + 10.0 * kPi / 180.0, 1e-12);
  }
}

// Simple shear v_x = gamma_dot y of a square whose edge 1-2 lies on the fixed bottom edge (so
// the edge frame does not turn). Isotropic material (AOPT -1): the stress follows the material
// spin, i.e. the Jaumann-rate hypoelastic answer sigma_xy = G sin(gamma), sigma_xx = -sigma_yy =
// G (1 - cos gamma) (Dienes 1979), to 1e-4 of G with 2000 steps to gamma = 0.5: the increment
// is added after the rotation (as LS-DYNA does), a first-order lag of about G gamma dgamma / 2
// = 0.6e-4 G here (400 steps give 3e-4 G). Material with axes (AOPT 0): stress fixed
// in the edge frame as in LS-DYNA's BT shell, so sigma_xy = G gamma and sigma_xx = 0 exactly.
TEST(ShellMembrane, simple_shear_spin_handling_by_material_axes) {
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const double gam = 0.5;
  auto pos = [&](double t, std::vector<double>& x) {
    x = nodes;
    for (int a = 0; a < 4; ++a) x[3 * a] += gam * t * nodes[3 * a + 1];
  };
  {
    auto m = yarn();
    Group grp(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3});
    ASSERT_EQ(grp.init(), weft::Status::ok);
    ASSERT_EQ(grp.drive(pos, 1.0, 2000), weft::Status::ok);
    const double g = m->shear();
    EXPECT_NEAR(grp.stress[3], g * std::sin(gam), 1e-4 * g);
    EXPECT_NEAR(grp.stress[0], g * (1.0 - std::cos(gam)), 1e-4 * g);
    EXPECT_NEAR(grp.stress[1], -g * (1.0 - std::cos(gam)), 1e-4 * g);
  }
  {
    auto m = yarn();
    m->aopt = 0;
    Group grp(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3});
    ASSERT_EQ(grp.init(), weft::Status::ok);
    ASSERT_EQ(grp.drive(pos, 1.0, 2000), weft::Status::ok);
    const double g = m->shear();
    EXPECT_NEAR(grp.stress[3], g * gam, 1e-12 * g);
    EXPECT_NEAR(grp.stress[0], 0.0, 1e-12 * g);
    EXPECT_NEAR(grp.stress[1], 0.0, 1e-12 * g);
  }
}

// A degenerate (zero-area) element is reported as inverted with its block index, at init and
// in the cycle, and an eroded element writes zero force.
TEST(ShellMembrane, degenerate_element_is_reported_and_eroded_element_is_silent) {
  auto m = yarn();
  const std::vector<double> nodes = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  Group grp(m, make_config(m->info(), {{"T1", kT}}), nodes, {0, 1, 2, 3, 0, 1, 2, 3});
  ASSERT_EQ(grp.init(nullptr, nullptr, nullptr), weft::Status::ok);
  grp.alive[0] = 0;
  for (int a = 0; a < 4; ++a) grp.v[3 * a] = 0.1 * a;
  ASSERT_EQ(grp.cycle(1e-8), weft::Status::ok);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(grp.force[k], 0.0);
  // Collapse the square onto a line.
  grp.alive[0] = 1;
  for (int a = 0; a < 4; ++a) grp.x[3 * a + 1] = 0.0;
  std::fill(grp.v.begin(), grp.v.end(), 0.0);
  EXPECT_EQ(grp.cycle(1e-8), weft::Status::inverted);
  EXPECT_EQ(grp.bad, 0);
}

// ---------------------------------------------------------------------------------------------
// Lane packs (membrane_pack.h): the pack kernel must give the scalar kernel's results to the
// bit, whatever the lane an element falls in, on distorted warped quadrilaterals, triangles,
// eroded elements and block sizes that are not a multiple of the pack width (4).

/// A group of n unconnected random elements: quadrilaterals distorted by up to 30 % of the
/// edge in the plane and 10 % out of it, every eleventh a triangle (node 4 = node 3): most packs
/// of 4 hold quadrilaterals only (run in lanes), the others are run one element at a time.
struct RandomMesh {
  std::vector<double> nodes;
  std::vector<int32_t> conn;
};
RandomMesh random_mesh(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double sq[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  RandomMesh m;
  for (int e = 0; e < n; ++e) {
    const double ox = 3.0 * e, oy = 0.5 * u(rng);
    for (int a = 0; a < 4; ++a) {
      m.nodes.push_back(ox + sq[a][0] + 0.3 * u(rng));
      m.nodes.push_back(oy + sq[a][1] + 0.3 * u(rng));
      m.nodes.push_back(0.1 * u(rng));
    }
    const int32_t b = 4 * e;
    if (e % 11 == 2)
      m.conn.insert(m.conn.end(), {b, b + 1, b + 2, b + 2});
    else
      m.conn.insert(m.conn.end(), {b, b + 1, b + 2, b + 3});
  }
  return m;
}

/// The same element group run by the scalar kernel (WEFT_MEMBRANE_SCALAR=1) and the packs
/// (AVX2 where the CPU has it; sse2: the baseline instructions, WEFT_MEMBRANE_SSE2=1).
std::unique_ptr<Group> make_group(bool scalar, std::shared_ptr<MembraneTestElastic> m,
                                  const weft::ElementConfig& cfg, const RandomMesh& mesh,
                                  bool sse2 = false) {
  if (scalar) setenv("WEFT_MEMBRANE_SCALAR", "1", 1);
  if (sse2) setenv("WEFT_MEMBRANE_SSE2", "1", 1);
  auto g = std::make_unique<Group>(m, cfg, mesh.nodes, mesh.conn);
  unsetenv("WEFT_MEMBRANE_SCALAR");
  unsetenv("WEFT_MEMBRANE_SSE2");
  return g;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TEST(ShellMembrane, pack_kernel_matches_the_scalar_kernel_bitwise) {
  struct Variant {
    int32_t aopt;
    int ihq;
    int istupd;
  };
  const Variant variants[] = {{-1, 1, 0}, {-1, 4, 1}, {0, 1, 1}, {0, 5, 0}};
  for (const int n : {1, 3, 4, 5, 7, 13, 130}) {
    for (const Variant& var : variants) {
      SCOPED_TRACE("n " + std::to_string(n) + " aopt " + std::to_string(var.aopt) + " ihq " +
                   std::to_string(var.ihq));
      const RandomMesh mesh = random_mesh(n, 1000u + static_cast<uint32_t>(n));
      auto m = yarn();
      m->aopt = var.aopt;
      const auto cfg = make_config(m->info(), {{"T1", kT}, {"ISTUPD", var.istupd}},
                                   {{"IHQ", var.ihq}});
      auto gs = make_group(true, m, cfg, mesh);
      auto gp = make_group(false, m, cfg, mesh);
      auto g2 = make_group(false, m, cfg, mesh, true);  // the packs in SSE2
      ASSERT_EQ(gs->init(), weft::Status::ok);
      ASSERT_EQ(gp->init(), weft::Status::ok);
      ASSERT_EQ(g2->init(), weft::Status::ok);
      // Eroded before the run: every thirteenth element, and one made to look inverted (a dead
      // element's geometry is not looked at).
      for (int e = 4; e < n; e += 13) gs->alive[e] = gp->alive[e] = 0;
      if (n > 4) {
        for (int a = 0; a < 4; ++a)  // onto a line: zero area
          gs->x[3 * mesh.conn[4 * 4 + a] + 1] = gs->x[3 * mesh.conn[4 * 4 + a] + 2] = 0.0;
        gp->x = gs->x;
      }
      for (int e = 4; e < n; e += 13) g2->alive[e] = 0;
      g2->x = gs->x;
      std::mt19937 rng(7u + static_cast<uint32_t>(n));
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      const double dt = 2e-8;
      for (int c = 0; c < 25; ++c) {
        const double step = c == 0 ? 0.0 : dt;  // first cycle dt = 0, as in the core
        for (size_t i = 0; i < gs->v.size(); ++i) gs->v[i] = 200.0 * u(rng);
        if (c == 12 && n > 2) gs->alive[1] = 0;  // eroded in the run
        gp->v = g2->v = gs->v;
        gp->alive = g2->alive = gs->alive;
        ASSERT_EQ(gs->cycle(step), weft::Status::ok);
        ASSERT_EQ(gp->cycle(step), weft::Status::ok);
        ASSERT_EQ(g2->cycle(step), weft::Status::ok);
        for (const Group* o : {gp.get(), g2.get()}) {
          ASSERT_TRUE(same_bits(gs->force, o->force)) << "cycle " << c;
          ASSERT_TRUE(same_bits(gs->stress, o->stress)) << "cycle " << c;
          ASSERT_TRUE(same_bits(gs->sdt, o->sdt)) << "cycle " << c;
          ASSERT_TRUE(same_bits(gs->ie, o->ie)) << "cycle " << c;
        }
        ASSERT_TRUE(same_bits(gs->force, gp->force)) << "cycle " << c;
        ASSERT_TRUE(same_bits(gs->stress, gp->stress)) << "cycle " << c;
        ASSERT_TRUE(same_bits(gs->estate, gp->estate)) << "cycle " << c;
        ASSERT_TRUE(same_bits(gs->sdt, gp->sdt)) << "cycle " << c;
        ASSERT_TRUE(same_bits(gs->ie, gp->ie)) << "cycle " << c;
        ASSERT_TRUE(same_bits(gs->he, gp->he)) << "cycle " << c;
        for (size_t i = 0; i < gs->x.size(); ++i) gs->x[i] += step * gs->v[i];
        gp->x = g2->x = gs->x;
      }
      // The run did something: stress, hourglass work and a spin-turned stress.
      EXPECT_GT(max_abs(gp->stress.data(), 6 * n), 0.0);
      EXPECT_GT(max_abs(gp->he.data(), n), 0.0);
    }
  }
}

// The first inverted element in block order is reported by both kernels, wherever it sits in
// its pack and whatever the later lanes hold.
TEST(ShellMembrane, pack_kernel_reports_the_first_inverted_element_in_block_order) {
  for (const int bad : {0, 2, 3, 5, 8}) {
    for (const bool scalar : {true, false}) {
      const RandomMesh mesh = random_mesh(10, 99u);
      auto m = yarn();
      auto g = make_group(scalar, m, make_config(m->info(), {{"T1", kT}}), mesh);
      ASSERT_EQ(g->init(), weft::Status::ok);
      ASSERT_EQ(g->cycle(0.0), weft::Status::ok);
      // Collapse element bad and the one after it (same or next pack).
      for (int e : {bad, bad + 1})
        for (int a = 0; a < 4; ++a)  // onto a line: zero area
          g->x[3 * mesh.conn[4 * e + a] + 1] = g->x[3 * mesh.conn[4 * e + a] + 2] = 0.0;
      EXPECT_EQ(g->cycle(1e-8), weft::Status::inverted) << "scalar " << scalar;
      EXPECT_EQ(g->bad, bad) << "scalar " << scalar;
    }
  }
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------------
// Frozen bits. The scalar kernel (WEFT_MEMBRANE_SCALAR=1) and the lane packs are one template
// (membrane_pack.h) instantiated for double and for a 4-lane vector, so the pack test above
// shows that the lanes lower to the scalar operations, but no longer that the arithmetic is
// what it was: a product regrouped or a sum reordered in the template changes both paths alike.
// These hashes of every output array after a fixed run were recorded from the two separate
// kernels of 6e18b2e; any change of a result bit fails here, so a change of the arithmetic
// must be deliberate (and the hash re-recorded, saying why). Only +, -, *, / and sqrt are
// involved (no spin correction: AOPT 0; constant thickness: no exp; the stiffness hourglass
// turns by cos(0), sin(0)), all correctly rounded in IEEE 754, and the inputs come from
// mt19937's raw integers (fixed by the standard), so the bits do not depend on the libm or
// the standard library.
uint64_t fnv_mix(uint64_t h, const std::vector<double>& a) {
  for (double d : a) {
    uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    for (int k = 0; k < 8; ++k) {
      h ^= (u >> (8 * k)) & 0xffu;
      h *= 0x100000001b3ull;
    }
  }
  return h;
}

uint64_t frozen_run_hash(int ihq, bool scalar, int32_t aopt = 0, int istupd = 0,
                         bool sse2 = false) {
  std::mt19937 rng(4242u);
  auto u = [&rng]() { return static_cast<double>(rng()) * 0x1p-31 - 1.0; };  // exact, [-1, 1)
  const double sq[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  RandomMesh mesh;
  const int n = 23;  // five whole packs and a tail of three
  for (int e = 0; e < n; ++e) {
    for (int a = 0; a < 4; ++a) {
      mesh.nodes.push_back(3.0 * e + sq[a][0] + 0.3 * u());
      mesh.nodes.push_back(sq[a][1] + 0.3 * u());
      mesh.nodes.push_back(0.1 * u());
    }
    const int32_t b = 4 * e;
    if (e % 7 == 3)
      mesh.conn.insert(mesh.conn.end(), {b, b + 1, b + 2, b + 2});
    else
      mesh.conn.insert(mesh.conn.end(), {b, b + 1, b + 2, b + 3});
  }
  auto m = yarn();
  m->aopt = aopt;
  const auto cfg = make_config(m->info(), {{"T1", kT}, {"ISTUPD", istupd}}, {{"IHQ", ihq}});
  auto g = make_group(scalar, m, cfg, mesh, sse2);
  if (g->init() != weft::Status::ok) return 0;
  g->alive[9] = 0;
  const double dt = 2e-8;
  for (int c = 0; c < 12; ++c) {
    const double step = c == 0 ? 0.0 : dt;
    for (double& vi : g->v) vi = 200.0 * u();
    if (g->cycle(step) != weft::Status::ok) return 0;
    for (size_t i = 0; i < g->x.size(); ++i) g->x[i] += step * g->v[i];
  }
  uint64_t h = 0xcbf29ce484222325ull;
  for (const auto* a : {&g->force, &g->stress, &g->estate, &g->sdt, &g->ie, &g->he})
    h = fnv_mix(h, *a);
  return h;
}

TEST(ShellMembrane, kernel_results_are_the_frozen_bits_of_the_separate_kernels) {
  for (const bool scalar : {true, false}) {
    SCOPED_TRACE(scalar ? "scalar" : "packs");
    EXPECT_EQ(frozen_run_hash(1, scalar), 0x3e2c901a97108d25ull);  // viscous hourglass
    EXPECT_EQ(frozen_run_hash(5, scalar), 0x525be4f4dbf419e7ull);  // stiffness hourglass
  }
  // The packs in SSE2 (where the default packs run AVX2): the same bits.
  EXPECT_EQ(frozen_run_hash(1, false, 0, 0, true), 0x3e2c901a97108d25ull);
  EXPECT_EQ(frozen_run_hash(5, false, 0, 0, true), 0x525be4f4dbf419e7ull);
  // The hash sees a change in the last bit of any one output (so the test can fail).
  std::vector<double> a = {1.0, 2.0}, b = a;
  b[1] = std::nextafter(b[1], 3.0);
  EXPECT_NE(fnv_mix(0xcbf29ce484222325ull, a), fnv_mix(0xcbf29ce484222325ull, b));
}

}  // namespace
