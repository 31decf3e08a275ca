// The element stable step against the critical step of the assembled, linearised model
// (Solver::critical_step: Lanczos on the element kernels' own forces, damping included).
// The target (issue 7) is dt_element / dt_critical < 1 (TSSFAC 1 stable) on random distorted
// meshes (aspect ratio to 20, skew to 60 degrees, kites from the elliptic square-to-disc map,
// slivers, randomly moved nodes that warp the faces), nu 0 to 0.49, every IHQ and ELFORM of
// hex8, and shells. An element-local estimate alone cannot meet it: it does not see the modes
// of free corners and edges of small blocks (nearly regular 3 x 3 x 3 blocks reach 1.05-1.10
// with nu > 0) nor all the coupling on distorted cells; the measured worst element ratios are
// asserted as bounds so that they cannot get worse unnoticed, and printed. What makes the step
// safe is the global step check of Solver::run (the last test): it measures this ratio on the
// model and scales the element steps below the critical step. On regular meshes the
// step stays within 10 % of the V / A_max / c step for aspect ratios to 4 (at 20 the linear
// bulk viscosity, scaled with V^(1/3), really lowers the critical step below 0.9 of it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "deck_builder.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "time/solver.h"

using weft::testing::DeckBuilder;
using weft::testing::plugins;
using weft::testing::quiet_run;

namespace {

struct MeshCase {
  int n = 3;               // cells per side
  double ax = 1, ay = 1, az = 1;  // cell lengths (aspect)
  double skew_deg = 0;     // x += tan(skew) y
  bool kite = false;       // xy square mapped onto the quarter disc (kites at the corner)
  double jitter = 0;       // random node moves, fraction of the smallest cell length
  double twist = 0;        // rotation of each z layer about z [rad per layer] (warped faces)
};

struct ElementCase {
  bool shell = false;
  int elform = 1, ihq = 4;
  double qm = 0.1, nu = 0.3;
};

std::string deck(const MeshCase& m, const ElementCase& e, std::mt19937_64& rng) {
  DeckBuilder d;
  d.line("*KEYWORD");
  d.line("*CONTROL_TERMINATION\n1e-6,0");
  d.line("*PART").line("p").line("1,1,1,0,1");
  if (e.shell)
    d.fmt("*SECTION_SHELL\n1,%d,1.0,1\n0.0001,0.0001,0.0001,0.0001", e.elform);
  else
    d.fmt("*SECTION_SOLID\n1,%d", e.elform);
  d.fmt("*HOURGLASS\n1,%d,%.6g", e.ihq, e.qm);
  d.fmt("*MAT_ELASTIC\n1,7800,200e9,%.6g", e.nu);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const int n = m.n, nz = e.shell ? 0 : m.n;
  auto id = [&](int i, int j, int k) { return 1 + (k * (n + 1) + j) * (n + 1) + i; };
  const double hmin = std::min({m.ax, m.ay, e.shell ? m.ax : m.az});
  d.line("*NODE");
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        double u = double(i) / n, v = double(j) / n;
        double x, y;
        if (m.kite) {
          x = u * std::sqrt(1 - 0.5 * v * v);
          y = v * std::sqrt(1 - 0.5 * u * u);
        } else {
          x = u;
          y = v;
        }
        x *= n * m.ax;
        y *= n * m.ay;
        double z = k * m.az;
        x += std::tan(m.skew_deg * M_PI / 180.0) * y;
        const double c = std::cos(m.twist * k), s = std::sin(m.twist * k);
        const double xr = c * x - s * y, yr = s * x + c * y;
        x = xr + m.jitter * hmin * uni(rng);
        y = yr + m.jitter * hmin * uni(rng);
        if (!e.shell) z += m.jitter * hmin * uni(rng);
        else z = m.jitter * hmin * uni(rng);  // a warped shell
        d.fmt("%d,%.17g,%.17g,%.17g", id(i, j, k), x, y, z);
      }
  if (e.shell) {
    d.line("*ELEMENT_SHELL");
    int el = 1;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        d.fmt("%d,1,%d,%d,%d,%d", el++, id(i, j, 0), id(i + 1, j, 0), id(i + 1, j + 1, 0),
              id(i, j + 1, 0));
  } else {
    d.line("*ELEMENT_SOLID");
    int el = 1;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          d.fmt("%d,1,%d,%d,%d,%d,%d,%d,%d,%d", el++, id(i, j, k), id(i + 1, j, k),
                id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1),
                id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1));
  }
  d.line("*END");
  return d.text();
}

// dt_element / dt_critical of one case; < 0 when the mesh came out inverted (skipped).
double ratio(const MeshCase& m, const ElementCase& e, uint64_t seed,
             weft::CriticalStep* out = nullptr) {
  std::mt19937_64 rng(seed);
  try {
    weft::Model model = weft::read_deck_text(deck(m, e, rng), "cs.k", *plugins());
    weft::Solver s(model, plugins(), quiet_run());
    const weft::CriticalStep c = s.critical_step();
    EXPECT_TRUE(c.converged) << "Lanczos did not converge, residual " << c.residual;
    EXPECT_TRUE(c.notes.empty()) << c.notes.front();
    if (out) *out = c;
    return c.dt_element / c.dt_critical;
  } catch (const weft::InputError&) {
    return -1.0;  // an inverted element in the random geometry
  }
}

// A random case from the seed: shape family, distortion, element options.
void random_case(uint64_t seed, bool shell, MeshCase& m, ElementCase& e) {
  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  m = MeshCase{};
  m.n = 3;
  const int family = static_cast<int>(seed % 5);
  const double aspect = 1.0 + 19.0 * u01(rng);
  const int dir = static_cast<int>(u01(rng) * 3) % 3;
  (dir == 0 ? m.ax : dir == 1 ? m.ay : m.az) = family == 4 ? aspect : 1.0;  // slivers
  if (family == 1) m.skew_deg = 60.0 * u01(rng);
  if (family == 2) {
    m.kite = true;
    m.n = 4 + static_cast<int>(u01(rng) * 5);  // kites with diagonals 1/4.5 .. 1/8.5
  }
  if (family == 3) m.twist = 0.3 * u01(rng);
  m.jitter = (family == 0 ? 0.3 : 0.1) * u01(rng);
  m.ax *= 1e-3;
  m.ay *= 1e-3;
  m.az *= 1e-3;
  e = ElementCase{};
  e.shell = shell;
  e.nu = 0.49 * u01(rng);
  if (shell) {
    static const int forms[] = {1, 2, 5};
    e.elform = forms[seed % 3];
    e.ihq = 1 + static_cast<int>(seed / 3 % 5);
    e.qm = 0.01 + 0.14 * u01(rng);
  } else {
    e.elform = seed % 7 == 0 ? 2 : 1;
    e.ihq = 1 + static_cast<int>(seed / 5 % 6);
    e.qm = e.ihq == 6 ? 0.1 + 0.9 * u01(rng) : 0.01 + 0.14 * u01(rng);
  }
}

// Measured worst dt_element / dt_critical over the seeds below (TSSFAC 1), plus 3 %.
double bound(bool shell, int elform, int ihq) {
  if (shell) return 1.03 * 1.066;
  if (elform == 2) return 1.03 * 1.199;
  static const double worst[7] = {0, 1.068, 1.092, 1.141, 1.051, 1.120, 1.050};
  return 1.03 * worst[std::clamp(ihq, 1, 6)];
}

}  // namespace

// Many random distorted meshes: the element step never exceeds the critical step.
TEST(CriticalStep, element_step_is_below_the_critical_step_on_random_distorted_hexahedra) {
  std::map<std::string, double> worst;
  int runs = 0;
  for (uint64_t seed = 1; seed <= 140; ++seed) {  // 4 x 35 shape families x options
    MeshCase m;
    ElementCase e;
    random_case(seed, false, m, e);
    const double r = ratio(m, e, seed);
    if (r < 0) continue;
    ++runs;
    char key[64];
    std::snprintf(key, sizeof key, "hex8 ELFORM %d IHQ %d", e.elform, e.elform == 2 ? 0 : e.ihq);
    worst[key] = std::max(worst[key], r);
    EXPECT_LT(r, bound(false, e.elform, e.ihq))
        << "seed " << seed << " ELFORM " << e.elform << " IHQ " << e.ihq << " QM " << e.qm << " nu " << e.nu << " aspect " << m.ax << "," << m.ay
                      << "," << m.az << " skew " << m.skew_deg << " kite " << m.kite << " n "
                      << m.n << " jitter " << m.jitter << " twist " << m.twist;
  }
  EXPECT_GT(runs, 120);
  for (const auto& [k, v] : worst) std::printf("max dt_element/dt_critical %-22s %.4f\n", k.c_str(), v);
}

TEST(CriticalStep, element_step_is_below_the_critical_step_on_random_distorted_shells) {
  std::map<std::string, double> worst;
  int runs = 0;
  for (uint64_t seed = 1; seed <= 45; ++seed) {
    MeshCase m;
    ElementCase e;
    random_case(seed, true, m, e);
    m.az = m.ax;
    const double r = ratio(m, e, seed);
    if (r < 0) continue;
    ++runs;
    char key[64];
    std::snprintf(key, sizeof key, "shell ELFORM %d", e.elform);
    worst[key] = std::max(worst[key], r);
    EXPECT_LT(r, bound(true, e.elform, e.ihq))
        << "seed " << seed << " ELFORM " << e.elform << " IHQ " << e.ihq << " nu " << e.nu << " kite " << m.kite << " skew " << m.skew_deg;
  }
  EXPECT_GT(runs, 35);
  for (const auto& [k, v] : worst) std::printf("max dt_element/dt_critical %-22s %.4f\n", k.c_str(), v);
}

// Regular meshes (boxes of aspect 1 to 20): the step stays within 10 % of V / (A_max c), the
// step of the 1-D wave across the thinnest cell, and below the critical step.
TEST(CriticalStep, regular_meshes_keep_the_thin_cell_wave_step) {
  for (int ihq : {1, 4, 6})
    for (double nu : {0.0, 0.3, 0.49})
      for (double aspect : {1.0, 4.0, 20.0}) {
        MeshCase m;
        m.n = 4;
        m.ax = 1e-3 * aspect;
        m.ay = 1e-3;
        m.az = 1e-3 * std::sqrt(aspect);
        ElementCase e;
        e.ihq = ihq;
        e.qm = ihq == 6 ? 1.0 : 0.1;
        e.nu = nu;
        weft::CriticalStep c;
        const double r = ratio(m, e, 1, &c);
        ASSERT_GT(r, 0.0);
        const double pmod = 200e9 * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
        const double dt_wave = 1e-3 / std::sqrt(pmod / 7800.0);  // V / A_max / c
        const double q = c.dt_element / dt_wave;
        std::printf("regular IHQ %d nu %.2f aspect %4.1f: dt_element / (V/A_max/c) = %.4f, "
                    "dt_element / dt_critical = %.4f\n",
                    ihq, nu, aspect, q, r);
        if (aspect <= 4.0) { EXPECT_GT(q, 0.9); }
        EXPECT_LE(q, 1.0 + 1e-12);
        if (nu == 0.0) { EXPECT_LT(r, 1.0 + 2e-3); }  // free-corner modes grow with nu (see top)
      }
}

namespace {

// Largest |stress component| / E over the elements after `cycles` cycles of free flight at
// TSSFAC 1 (uniform velocity: any strain is a mode grown from round-off); -1 when the run failed.
double flight_strain(const MeshCase& m, const ElementCase& e, uint64_t seed, bool step_check,
                     int cycles, double* scale = nullptr) {
  std::mt19937_64 rng(seed);
  std::string text = deck(m, e, rng);
  const std::string term = "*CONTROL_TERMINATION\n1e-6,0";
  text.replace(text.find(term), term.size(),
               "*CONTROL_TERMINATION\n0," + std::to_string(cycles) + "\n*CONTROL_TIMESTEP\n0,1.0");
  text.replace(text.rfind("*END"), 4,
               "*INITIAL_VELOCITY_GENERATION\n1,2,0,31.0,-17.0,11.0\n0,0,0,0,0,0\n*END");
  try {
    weft::Model model = weft::read_deck_text(text, "flight.k", *plugins());
    weft::RunOptions o = quiet_run();
    o.step_check = step_check;
    o.energy_error_limit = 0.0;  // the unchecked runs are meant to blow up: let them
    weft::Solver s(model, plugins(), o);
    const weft::RunResult r = s.run();
    if (scale) *scale = r.step_scale;
    if (r.status != weft::RunResult::Status::completed) return -1.0;
    const int64_t ne = e.shell ? int64_t(m.n) * m.n : int64_t(m.n) * m.n * m.n;
    double worst = 0.0;
    for (int64_t id = 1; id <= ne; ++id) {
      bool alive;
      double sig[6], ep;
      if (!s.element_state(id, alive, sig, ep)) continue;
      for (double c : sig) worst = std::max(worst, std::fabs(c) / 200e9);
      if (!std::isfinite(sig[0])) return -1.0;
    }
    return worst;
  } catch (const weft::InputError&) {
    return -2.0;  // inverted in the random geometry
  }
}

}  // namespace

// The global step check (Solver::run, RunOptions::step_check) closes the gap the element steps
// leave: on the random meshes whose element step lies above the critical step, 2000 cycles of
// free flight at TSSFAC 1 stay undeformed with the check, and without it a mode grows (so the
// test can fail; measured on the first 8 such seeds: 6 of 8 grew to strains 3e-4 .. inverted
// without the check, all stayed below 2e-16 with it). Regular meshes keep their step within 10 % of V / A_max (the check's scale).
TEST(CriticalStep, global_step_check_makes_tssfac_1_stable_where_the_element_step_is_not) {
  int checked = 0, blew_up_unchecked = 0;
  double worst_ratio = 0.0;
  for (uint64_t seed = 1; seed <= 140 && checked < 5; ++seed) {
    MeshCase m;
    ElementCase e;
    random_case(seed, false, m, e);
    const double r = ratio(m, e, seed);
    if (r < 1.02) continue;  // only the cases the element step gets wrong
    ++checked;
    worst_ratio = std::max(worst_ratio, r);
    double scale = 0.0;
    const double with = flight_strain(m, e, seed, true, 2000, &scale);
    const double without = flight_strain(m, e, seed, false, 2000);
    std::printf("seed %3llu IHQ %d ELFORM %d nu %.2f: dt_element/dt_critical %.4f, scale %.4f, "
                "strain with check %.2e, without %.2e\n",
                static_cast<unsigned long long>(seed), e.ihq, e.elform, e.nu, r, scale, with,
                without);
    EXPECT_GE(with, 0.0) << "seed " << seed << ": the checked run failed";
    EXPECT_LT(with, 1e-9) << "seed " << seed;
    EXPECT_LT(scale, 1.0 / r);
    if (without < 0.0 || without > 1e-6) ++blew_up_unchecked;
  }
  EXPECT_GE(checked, 5);
  EXPECT_GE(blew_up_unchecked, 1) << "no unchecked run went unstable: the test shows nothing";
  // Regular block, nu 0: the check leaves the step alone (within 2 % + the margin).
  MeshCase reg;
  reg.n = 4;
  reg.ax = reg.ay = reg.az = 1e-3;
  ElementCase el;
  el.nu = 0.0;
  double scale = 0.0;
  EXPECT_LT(flight_strain(reg, el, 1, true, 500, &scale), 1e-9);
  EXPECT_GT(scale, 0.9);
  std::printf("regular block nu 0: scale %.4f; worst dt_element/dt_critical of the cases %.4f\n",
              scale, worst_ratio);
}

namespace {

// A spring chain with viscous dampers, fixed at its left end: the linearised model of
// time/critical_step.h without a mesh (y = K u + C u / tau).
weft::LinearisedModel spring_chain(int n, double k, double c, double spread) {
  weft::LinearisedModel lm;
  lm.ndof = 3 * n;
  lm.mass.assign(lm.ndof, 0.0);
  lm.free.assign(lm.ndof, 0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(1.0, 1.0 + spread);
  for (int i = 0; i < n; ++i) {
    lm.mass[3 * i] = u(rng);
    lm.free[3 * i] = i > 0 ? 1 : 0;
    lm.node_ids.push_back(i + 1);
  }
  lm.n_elements = n - 1;
  for (int e = 0; e + 1 < n; ++e) {
    lm.element_ids.push_back(e + 1);
    lm.element_parts.push_back(1);
  }
  lm.apply = [n, k, c](const std::vector<double>& uu, double tau, std::vector<double>& y,
                       std::vector<double>* share) {
    y.assign(uu.size(), 0.0);
    for (int e = 0; e + 1 < n; ++e) {
      const double d = uu[3 * (e + 1)] - uu[3 * e];
      const double f = (k + c / tau) * d;
      y[3 * e] -= f;
      y[3 * (e + 1)] += f;
      if (share) (*share)[e] = f * d;
    }
  };
  return lm;
}

}  // namespace

// accept_ratio (the run's global step check): one call gives the figures the check got from
// two (a one-step call, then a fixed-point call), to the bit, with fewer applications; where
// the first run proves dt_start, the call stops there as the one-step call did.
TEST(CriticalStep, accept_ratio_gives_the_two_call_figures_in_one_call) {
  for (const double start_factor : {0.5, 0.999, 1.2}) {
    const weft::LinearisedModel lm = spring_chain(200, 1e6, 2.0, 0.5);
    // The start at a fraction of the chain's critical step (default options: converged).
    const double dt_ref = weft::estimate_critical_step(lm, 1e-3, {}).dt_critical;
    ASSERT_GT(dt_ref, 0.0);
    const double dt0 = start_factor * dt_ref;
    weft::CriticalStepOptions co;
    co.lanczos_steps = 20;
    co.restarts = 2;
    co.tolerance = 1e-3;
    co.damped_only = true;
    co.fixed_point_tolerance = 1e-3;
    co.fixed_point_steps = 1;
    weft::CriticalStep two = weft::estimate_critical_step(lm, dt0, co);
    int applications = two.iterations;
    const bool proven =
        dt0 * std::sqrt(1.0 + two.residual) / two.dt_critical <= weft::kStepMargin;
    if (!proven) {
      co.fixed_point_steps = 6;
      two = weft::estimate_critical_step(lm, dt0, co);
      applications += two.iterations;
    }
    co.fixed_point_steps = 6;
    co.accept_ratio = weft::kStepMargin;
    const weft::CriticalStep one = weft::estimate_critical_step(lm, dt0, co);
    SCOPED_TRACE("start factor " + std::to_string(start_factor));
    EXPECT_EQ(one.dt_critical, two.dt_critical);
    EXPECT_EQ(one.residual, two.residual);
    EXPECT_EQ(one.element_id, two.element_id);
    EXPECT_EQ(one.node_id, two.node_id);
    EXPECT_EQ(proven, start_factor < 0.9);
    if (proven)
      EXPECT_EQ(one.iterations, applications);
    else
      EXPECT_LT(one.iterations, applications);
    EXPECT_GT(one.dt_critical, 0.0);
  }
}
