// hex8 with ElementBlock::step_min_only: pass 3 bounds every element's stable step and pass 4
// computes the exact step only where an element could set the block's minimum. Checked here on
// blocks of random elements (mildly and strongly distorted, nearly flat, sliver-like, random
// velocities so the bulk viscosity's damping is on in some, off in others):
//  - the bounds themselves (the kernel's test hook WEFT_HEX8_STEP_BOUND=lower|upper writes
//    them for every element): lower <= exact <= upper, exact from the all-exact kernel;
//  - step_min_only as the core uses it: the block's minimum, the element attaining it and
//    every tie bitwise those of the all-exact call, every other value a lower bound of its
//    element's exact step, forces / stress / energies / element state bitwise the same.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "plugin/loader.h"
#include "weft/element.h"
#include "weft/material.h"

namespace {

/// Hypoelastic isotropic law: sigma += lambda tr(deps) I + 2 G deps, constant sound speed.
class Elastic final : public weft::Material {
 public:
  weft::MaterialInfo info() const override {
    weft::MaterialInfo m;
    m.density = kRho;
    m.youngs = kE;
    m.poisson = kNu;
    m.bulk = kE / (3.0 * (1.0 - 2.0 * kNu));
    m.shear = kE / (2.0 * (1.0 + kNu));
    return m;
  }
  weft::Status update(weft::MaterialBatch& b) const override {
    const double g = kE / (2.0 * (1.0 + kNu)), k = kE / (3.0 * (1.0 - 2.0 * kNu));
    const double lam = k - 2.0 * g / 3.0;
    for (int32_t i = 0; i < b.n; ++i) {
      const double* d = b.deps + 6 * i;
      const double* so = b.sig_old + 6 * i;
      double* sn = b.sig_new + 6 * i;
      const double tr = d[0] + d[1] + d[2];
      for (int j = 0; j < 3; ++j) sn[j] = so[j] + lam * tr + 2.0 * g * d[j];
      for (int j = 3; j < 6; ++j) sn[j] = so[j] + g * d[j];
      b.sound_speed[i] = std::sqrt((k + 4.0 * g / 3.0) / kRho);
    }
    return weft::Status::ok;
  }
  static constexpr double kRho = 8930.0, kE = 1.17e11, kNu = 0.35;
};

const weft::ElementFactory& factory() {
  static std::shared_ptr<weft::Registry> reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  const weft::ElementFactory* f = reg->find_element("hex8");
  if (!f) throw std::runtime_error("hex8.so not found in " WEFT_PLUGIN_BUILD_DIR);
  return *f;
}

weft::ElementConfig config(const weft::MaterialInfo& mi, const std::map<std::string, double>& hg) {
  weft::ElementConfig c;
  for (const auto& d : factory().spec.defs()) c.section.set(d.name, d.fallback);
  c.section.set("ELFORM", 1);
  const std::map<std::string, double> def = {{"IHQ", 4}, {"QM", 0.05}, {"IBQ", 0}, {"Q1", 1.5},
                                             {"Q2", 0.06}, {"QB", 0.1}, {"QW", 0.1}};
  for (const auto& [k, v] : def) c.hourglass.set(k, v);
  for (const auto& [k, v] : hg) c.hourglass.set(k, v);
  c.material = mi;
  return c;
}

/// An element made with WEFT_HEX8_STEP_BOUND set to hook ("" = unset) while it is created (the
/// constructor reads it).
std::shared_ptr<weft::Element> make_element(const weft::ElementConfig& c, const char* hook) {
  if (*hook)
    setenv("WEFT_HEX8_STEP_BOUND", hook, 1);
  else
    unsetenv("WEFT_HEX8_STEP_BOUND");
  auto el = factory().create(c);
  unsetenv("WEFT_HEX8_STEP_BOUND");
  return el;
}

/// The persistent arrays of a block of n separate elements (8 own nodes each).
struct State {
  int32_t n = 0;
  std::vector<int32_t> conn;
  std::vector<double> x0, x, v, force, stress, estate, sdt, ie, he, ms, mass;
  std::vector<uint8_t> alive;
};

/// Unit cube node a (LS-DYNA numbering).
std::array<double, 3> cube(int a) {
  static const int nat[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  return {double(nat[a][0]), double(nat[a][1]), double(nat[a][2])};
}

/// A random element of size h: kind 0 mild node jitter, 1 strong jitter, 2 nearly flat (a
/// random thickness ratio down to 1e-4, then jitter in-plane), 3 a long sliver (two lengths
/// 1e-3 of the third), 4 a random affine map (shear) with jitter; then a random rotation.
/// thin: the smallest of the scale factors (velocities scale with it, so no element turns over).
std::array<double, 24> random_hex(std::mt19937_64& rng, int kind, double h, double& thin) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::array<double, 3> scale = {1.0, 1.0, 1.0};
  double jitter = 0.02;
  double shear[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (kind == 1) jitter = 0.3;
  if (kind == 2) {
    scale[2] = std::pow(10.0, -4.0 * (0.5 + 0.5 * u(rng)));
    jitter = 0.15;
  }
  if (kind == 3) {
    scale[0] = scale[1] = 1e-3 * (1.5 + u(rng));
    jitter = 0.05;
  }
  if (kind == 4) {
    for (auto& r : shear)
      for (double& s : r) s += 0.8 * u(rng);
    jitter = 0.1;
  }
  thin = std::min({scale[0], scale[1], scale[2]});
  std::array<double, 24> x{};
  for (int a = 0; a < 8; ++a) {
    const auto p = cube(a);
    double q[3];
    for (int i = 0; i < 3; ++i) q[i] = (p[i] + jitter * u(rng)) * scale[i];
    for (int i = 0; i < 3; ++i)
      x[3 * a + i] = h * (shear[i][0] * q[0] + shear[i][1] * q[1] + shear[i][2] * q[2]);
  }
  // Random rotation (unit quaternion).
  double qw = u(rng), qx = u(rng), qy = u(rng), qz = u(rng);
  const double ql = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  qw /= ql, qx /= ql, qy /= ql, qz /= ql;
  const double r[3][3] = {{1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)},
                          {2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)},
                          {2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)}};
  for (int a = 0; a < 8; ++a) {
    const double p[3] = {x[3 * a], x[3 * a + 1], x[3 * a + 2]};
    for (int i = 0; i < 3; ++i) x[3 * a + i] = r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2];
  }
  return x;
}

/// Signed volume of the trilinear hex by 2x2x2 Gauss (> 0 at every point: a valid element).
bool valid(const std::array<double, 24>& x) {
  const double g = 1.0 / std::sqrt(3.0);
  static const int nat[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  for (int p = 0; p < 8; ++p) {
    const double xi[3] = {nat[p][0] * g, nat[p][1] * g, nat[p][2] * g};
    double j[3][3] = {};
    for (int a = 0; a < 8; ++a)
      for (int k = 0; k < 3; ++k) {
        double d = nat[a][k] / 8.0;
        for (int m = 0; m < 3; ++m)
          if (m != k) d *= 1.0 + nat[a][m] * xi[m];
        for (int i = 0; i < 3; ++i) j[i][k] += x[3 * a + i] * d;
      }
    const double det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1]) -
                       j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0]) +
                       j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
    if (!(det > 0.0)) return false;
  }
  return true;
}

State make_state(std::mt19937_64& rng, int32_t n, double vmax, bool mass_scaled) {
  State s;
  s.n = n;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-3;
  for (int32_t e = 0; e < n; ++e) {
    std::array<double, 24> x;
    double thin = 1.0;
    do x = random_hex(rng, static_cast<int>(e % 5), h * (1.0 + 0.5 * u(rng)), thin);
    while (!valid(x));
    for (int a = 0; a < 8; ++a) {
      s.conn.push_back(8 * e + a);
      for (int i = 0; i < 3; ++i) {
        s.x0.push_back(x[3 * a + i]);
        s.v.push_back(vmax * thin * u(rng));
      }
    }
  }
  s.x = s.x0;
  s.force.assign(24 * n, 0.0);
  s.stress.assign(6 * n, 0.0);
  s.sdt.assign(n, 0.0);
  s.ie.assign(n, 0.0);
  s.he.assign(n, 0.0);
  s.ms.assign(n, 1.0);
  if (mass_scaled)
    for (double& m : s.ms) m = 1.0 + (u(rng) > 0.0 ? 3.0 * (1.0 + u(rng)) : 0.0);
  s.mass.assign(8 * n, 0.0);
  s.alive.assign(n, 1);
  return s;
}

weft::ElementBlock block(State& s, const weft::Element& el, const weft::Material& mat,
                         std::vector<double>& scratch, double dt, bool min_only) {
  weft::ElementBlock b;
  b.n = s.n;
  b.conn = s.conn.data();
  b.nodes = weft::NodalView{static_cast<int32_t>(s.x.size() / 3), s.x.data(), s.v.data(),
                            s.x0.data()};
  b.dt = dt;
  b.force = s.force.data();
  b.stress = s.stress.data();
  b.elem_state = s.estate.data();
  b.alive = s.alive.data();
  b.stable_dt = s.sdt.data();
  b.internal_energy = s.ie.data();
  b.hourglass_energy = s.he.data();
  scratch.assign(static_cast<size_t>(s.n) * el.traits().scratch_size, 0.0);
  b.scratch = scratch.data();
  b.mass_scale = s.ms.data();
  b.material = &mat;
  b.step_min_only = min_only;
  return b;
}

struct Case {
  const char* name;
  std::map<std::string, double> hg;
  double vmax;  // random nodal speeds [m/s]: bulk viscosity damping in compressed elements
  bool mass_scaled;
};

/// Runs each block three cycles (dt 0, then two small steps with the nodes moved by v dt),
/// every call from the same state in all-exact, lower-hook, upper-hook and step_min_only form;
/// the all-exact call's state carries on. Returns the number of elements checked.
int check_case(const Case& c, uint64_t seed, int32_t n) {
  const Elastic mat;
  const weft::ElementConfig cfg = config(mat.info(), c.hg);
  auto exact_el = make_element(cfg, "");
  auto lower_el = make_element(cfg, "lower");
  auto upper_el = make_element(cfg, "upper");
  std::mt19937_64 rng(seed);
  State s = make_state(rng, n, c.vmax, c.mass_scaled);
  s.estate.assign(static_cast<size_t>(n) * exact_el->traits().state_size, 0.0);
  {
    weft::ElementInitBlock ib;
    ib.n = n;
    ib.conn = s.conn.data();
    ib.x0 = s.x0.data();
    ib.stress = s.stress.data();
    ib.elem_state = s.estate.data();
    ib.nodal_mass = s.mass.data();
    ib.stable_dt = s.sdt.data();
    ib.material = &mat;
    EXPECT_EQ(exact_el->init(ib), weft::Status::ok) << c.name;
  }
  std::vector<double> scratch;
  int checked = 0;
  for (int cyc = 0; cyc < 3; ++cyc) {
    const double dt = cyc == 0 ? 0.0 : 2e-8;
    if (cyc > 0)
      for (size_t i = 0; i < s.x.size(); ++i) s.x[i] += dt * s.v[i];
    State lo = s, hi = s, mo = s;
    {
      auto b = block(s, *exact_el, mat, scratch, dt, false);
      EXPECT_EQ(exact_el->internal_forces(b), weft::Status::ok) << c.name;
    }
    {
      auto b = block(lo, *lower_el, mat, scratch, dt, true);
      EXPECT_EQ(lower_el->internal_forces(b), weft::Status::ok) << c.name;
    }
    {
      auto b = block(hi, *upper_el, mat, scratch, dt, true);
      EXPECT_EQ(upper_el->internal_forces(b), weft::Status::ok) << c.name;
    }
    {
      auto b = block(mo, *exact_el, mat, scratch, dt, true);
      EXPECT_EQ(exact_el->internal_forces(b), weft::Status::ok) << c.name;
    }
    double dmin = std::numeric_limits<double>::infinity(), mmin = dmin;
    int32_t who = -1, mwho = -1, n_exact = 0;
    double worst_ratio = 1.0;
    for (int32_t e = 0; e < n; ++e) {
      const double ex = s.sdt[e];
      EXPECT_TRUE(std::isfinite(ex) && ex > 0.0) << c.name << " element " << e;
      EXPECT_LE(lo.sdt[e], ex) << c.name << " cycle " << cyc << " element " << e << " kind " << e % 5;
      EXPECT_GE(hi.sdt[e], ex) << c.name << " cycle " << cyc << " element " << e << " kind " << e % 5;
      EXPECT_GT(lo.sdt[e], 0.0) << c.name << " element " << e;  // finite bounds on all of these
      worst_ratio = std::max(worst_ratio, hi.sdt[e] / lo.sdt[e]);
      EXPECT_LE(mo.sdt[e], ex) << c.name << " element " << e;
      if (mo.sdt[e] == ex) ++n_exact;
      const double r = s.ms[e] == 1.0 ? 1.0 : std::sqrt(s.ms[e]);
      if (ex * r < dmin) dmin = ex * r, who = e;
      if (mo.sdt[e] * r < mmin) mmin = mo.sdt[e] * r, mwho = e;
      ++checked;
    }
    // Every element at the minimum (ties too) has its exact step; the others lie above it.
    EXPECT_EQ(mmin, dmin) << c.name << " cycle " << cyc;
    EXPECT_EQ(mwho, who) << c.name << " cycle " << cyc;
    for (int32_t e = 0; e < n; ++e) {
      const double r = s.ms[e] == 1.0 ? 1.0 : std::sqrt(s.ms[e]);
      if (mo.sdt[e] != s.sdt[e]) {
        EXPECT_GT(mo.sdt[e] * r, dmin) << c.name << " element " << e;
      }
    }
    EXPECT_GE(n_exact, 1);
    // The bounds bracket the step within the spread the hourglass term and the damping allow
    // (a + h against max(a, h)): far from trivial ones.
    EXPECT_LT(worst_ratio, 2.0) << c.name;
    // Nothing else changes with step_min_only.
    EXPECT_EQ(mo.force, s.force) << c.name;
    EXPECT_EQ(mo.stress, s.stress) << c.name;
    EXPECT_EQ(mo.estate, s.estate) << c.name;
    EXPECT_EQ(mo.ie, s.ie) << c.name;
    EXPECT_EQ(mo.he, s.he) << c.name;
  }
  return checked;
}

const Case kCases[] = {
    {"IHQ 4 QM 0.05 (Taylor bar)", {}, 30.0, false},
    {"IHQ 4 QM 0.05 at rest", {}, 0.0, false},
    {"IHQ 5 QM 0.15, strong bulk viscosity", {{"IHQ", 5}, {"QM", 0.15}, {"Q1", 3.0}, {"Q2", 1.0}}, 100.0, false},
    {"IHQ 1 QM 0.1 (viscous)", {{"IHQ", 1}, {"QM", 0.1}}, 30.0, false},
    {"IHQ 2 QM 0.3 (viscous), strong bulk viscosity", {{"IHQ", 2}, {"QM", 0.3}, {"Q1", 3.0}, {"Q2", 1.0}}, 100.0, false},
    {"no hourglass control", {{"QM", 0.0}}, 30.0, false},
    {"IHQ 4, mass-scaled elements", {}, 30.0, true},
};

TEST(Hex8StepBounds, lower_le_exact_le_upper_and_block_minimum_bitwise) {
  int total = 0;
  uint64_t seed = 20261222;
  for (const Case& c : kCases)
    for (int32_t n : {1, 3, 37, 200}) total += check_case(c, seed++, n);
  EXPECT_GT(total, 5000);
}

// Equal elements (23 copies of one distorted element on nodes of their own at the same places:
// every step the same bits): the minimum is a 23-fold tie, so step_min_only must compute every
// element exactly.
TEST(Hex8StepBounds, ties_all_exact) {
  const Elastic mat;
  const weft::ElementConfig cfg = config(mat.info(), {});
  auto el = make_element(cfg, "");
  std::mt19937_64 rng(7);
  const State one = make_state(rng, 1, 30.0, false);
  const int32_t n = 23;
  State s = make_state(rng, n, 0.0, false);
  for (int32_t e = 0; e < n; ++e)
    for (int k = 0; k < 24; ++k) {
      s.x0[24 * e + k] = one.x0[k];
      s.v[24 * e + k] = one.v[k];
    }
  s.x = s.x0;
  s.estate.assign(static_cast<size_t>(n) * el->traits().state_size, 0.0);
  weft::ElementInitBlock ib;
  ib.n = n;
  ib.conn = s.conn.data();
  ib.x0 = s.x0.data();
  ib.stress = s.stress.data();
  ib.elem_state = s.estate.data();
  ib.nodal_mass = s.mass.data();
  ib.stable_dt = s.sdt.data();
  ib.material = &mat;
  ASSERT_EQ(el->init(ib), weft::Status::ok);
  std::vector<double> scratch;
  for (int cyc = 0; cyc < 2; ++cyc) {
    const double dt = cyc == 0 ? 0.0 : 2e-8;
    if (cyc > 0)
      for (size_t i = 0; i < s.x.size(); ++i) s.x[i] += dt * s.v[i];
    State mo = s;
    auto b = block(s, *el, mat, scratch, dt, false);
    ASSERT_EQ(el->internal_forces(b), weft::Status::ok);
    auto bm = block(mo, *el, mat, scratch, dt, true);
    ASSERT_EQ(el->internal_forces(bm), weft::Status::ok);
    for (int32_t e = 0; e < n; ++e) {
      EXPECT_EQ(s.sdt[e], s.sdt[0]) << e;  // the tie itself
      EXPECT_EQ(mo.sdt[e], s.sdt[e]) << e;
    }
  }
}

}  // namespace
