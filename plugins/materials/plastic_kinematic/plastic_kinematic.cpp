/// *MAT_PLASTIC_KINEMATIC (*MAT_003): bilinear von Mises elastic-plastic law with mixed
/// (kinematic/isotropic) hardening set by BETA, Cowper-Symonds scaling of the yield stress, and
/// erosion at the effective plastic strain FS. LS-DYNA Theory Manual, Material Model 3:
///   sigma_y = [1 + (rate / SRC)^(1/SRP)] (SIGY + BETA E_p eps_p),  E_p = E ETAN / (E - ETAN),
///   d(alpha) = (1 - BETA) (2/3) E_p d(eps_p^ij)   (back stress, deviatoric).
/// Integrated by radial return (solid); in plane stress the 3-D return is wrapped in a scalar
/// iteration on the thickness strain increment so that sigma_zz = 0.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../common/material_math.h"
#include "weft/plugin.h"

namespace {

using weft::matmath::IsoElastic;

// State layout per point (documented in info().state_names).
constexpr int32_t kEpsP = 0;        // effective plastic strain
constexpr int32_t kAlpha = 1;       // back stress, 6 Voigt components (tensor shear)
constexpr int32_t kRate = 7;        // effective strain rate of the last step [1/time]
constexpr int32_t kYield = 8;       // current yield stress sigma_y (rate scaling included)
// weft::ErosionCause of an eroded point (0 while it lives), so that the erosion log names the
// criterion as it does for MAT_024 FAIL and MAT_015 damage, also when *MAT_ADD_EROSION wraps
// the law (which keeps the inner law's cause: without one it could only say "material failure").
constexpr int32_t kCause = 9;
constexpr int32_t kStateSize = 10;

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

/// Result of one 3-D return for a given full strain increment.
struct ReturnPoint {
  double sig[6];
  double alpha[6];
  double eps_p;
  double rate;
  double yield;
};

class PlasticKinematic final : public weft::Material {
 public:
  static std::string summary() {
    return "*MAT_PLASTIC_KINEMATIC (*MAT_003): bilinear plasticity, mixed hardening BETA, "
           "Cowper-Symonds SRC/SRP, erosion at plastic strain FS";
  }
  static weft::MaterialKeyword keyword() {
    weft::MaterialKeyword k;
    k.keyword = "*MAT_PLASTIC_KINEMATIC";
    k.aliases = {"*MAT_003"};
    k.cards = {{"MID", "RO", "E", "PR", "SIGY", "ETAN", "BETA", "-"},
               {"SRC", "SRP", "FS", "VP", "-", "-", "-", "-"}};
    k.required_cards = 1;
    return k;
  }
  static weft::ParamSpec params() {
    const double inf = INFINITY;
    weft::ParamSpec s;
    s.add("RO", "mass density", "density", 0.0, inf, 0.0, true, false, true);
    s.add("E", "Young's modulus", "stress", 0.0, inf, 0.0, true, false, true);
    s.add("PR", "Poisson's ratio", "ratio", 0.0, 0.5, 0.0, false, true);
    s.add("SIGY", "initial yield stress", "stress", 0.0, inf, 0.0, true, false, true);
    s.add("ETAN", "tangent modulus of the uniaxial stress-strain curve (< E)", "stress", 0.0, inf,
          0.0);
    s.add("BETA", "hardening parameter: 0 kinematic, 1 isotropic", "ratio", 0.0, 1.0, 0.0);
    s.add("SRC", "Cowper-Symonds strain-rate parameter C; 0 = no rate effect", "1/time", 0.0, inf,
          0.0);
    s.add("SRP", "Cowper-Symonds strain-rate parameter P; 0 = no rate effect", "ratio", 0.0, inf,
          0.0);
    s.add("FS", "effective plastic strain for erosion; 0 = never", "strain", 0.0, inf, 0.0);
    s.add("VP", "rate formulation: 0 scale yield stress (1 viscoplastic: not implemented)", "flag",
          0.0, 1.0, 0.0);
    return s;
  }
  static std::vector<std::string> check(const weft::Params& p) {
    std::vector<std::string> e;
    if (!(p.get("ETAN") < p.get("E")))
      e.push_back(fmt("ETAN = %g must be less than E = %g", p.get("ETAN"), p.get("E")));
    if (p.get("VP") != 0.0)
      e.push_back(fmt("VP = %g: the viscoplastic formulation is not implemented (use VP = 0)",
                      p.get("VP")));
    return e;
  }

  explicit PlasticKinematic(const weft::Params& p)
      : rho_(p.get("RO")),
        el_(p.get("E"), p.get("PR")),
        sigy_(p.get("SIGY")),
        beta_(p.get("BETA")),
        ep_mod_(p.get("E") * p.get("ETAN") / (p.get("E") - p.get("ETAN"))),
        src_(p.get("SRC")),
        srp_(p.get("SRP")),
        fs_(p.get("FS")) {}

  weft::MaterialInfo info() const override {
    weft::MaterialInfo m;
    m.density = rho_;
    m.youngs = el_.youngs;
    m.poisson = el_.poisson;
    m.bulk = el_.bulk;
    m.shear = el_.shear;
    m.state_size = kStateSize;
    m.eps_p_index = kEpsP;
    m.state_names = {"eps_p",    "alpha_xx", "alpha_yy", "alpha_zz", "alpha_xy",
                     "alpha_yz", "alpha_zx", "eps_rate", "sigma_y", "erosion_cause"};
    m.erosion_cause_index = kCause;
    if (fs_ > 0.0) {
      char b[64];
      std::snprintf(b, sizeof b, "eps_p >= FS %.6g", fs_);
      m.failure_criterion = b;
      m.failure_state_index = kEpsP;
    }
    return m;
  }

  void init_state(int32_t n, double* state) const override {
    for (int32_t i = 0; i < n; ++i) {
      double* st = state + i * kStateSize;
      for (int32_t k = 0; k < kStateSize; ++k) st[k] = 0.0;
      st[kYield] = sigy_;
    }
  }

  weft::Status update(weft::MaterialBatch& b) const override {
    const bool plane = b.mode == weft::StressMode::plane_stress;
    const double c = plane ? el_.plate_wave_speed(rho_) : el_.solid_wave_speed(rho_);
    int32_t i = 0;
    if (!plane) {
      // Solids: kLanes points at a time where all of them live (solid_pack(): the bits of
      // radial_return()); a pack with a dead point and the rest one point at a time.
      for (; i + kLanes <= b.n; i += kLanes) {
        bool all = true;
        for (int l = 0; l < kLanes; ++l) all = all && weft::matmath::point_alive(b.alive, i + l);
        if (all) {
          int32_t bad = -1;
          solid_pack(b, i, c, bad);
          if (bad >= 0) {
            b.bad_index = bad;
            return weft::Status::failed;
          }
          continue;
        }
        for (int l = 0; l < kLanes; ++l)
          if (!one_point(b, i + l, c, plane)) return weft::Status::failed;
      }
    }
    for (; i < b.n; ++i)
      if (!one_point(b, i, c, plane)) return weft::Status::failed;
    return weft::Status::ok;
  }

 private:
  static constexpr int kLanes = 4;

  /// update() for point i alone (false: its result is not finite, b.bad_index = i).
  bool one_point(weft::MaterialBatch& b, int32_t i, double c, bool plane) const {
    double* de = b.deps + 6 * i;
    const double* so = b.sig_old + 6 * i;
    double* sn = b.sig_new + 6 * i;
    double* st = b.state + i * kStateSize;
    b.sound_speed[i] = c;
    if (!weft::matmath::point_alive(b.alive, i)) {
      weft::matmath::zero6(sn);
      if (plane) de[2] = 0.0;
      return true;
    }
    ReturnPoint r;
    bool ok = true;
    if (plane) {
      ok = plane_stress_return(de, so, st, b.dt, r);
      r.sig[2] = 0.0;  // converged to round-off; make it exact
    } else {
      radial_return(de, so, st, b.dt, r);
    }
    ok = ok && weft::matmath::finite6(r.sig) && std::isfinite(r.eps_p);
    if (!ok) {
      b.bad_index = i;
      return false;
    }
    for (int k = 0; k < 6; ++k) {
      sn[k] = r.sig[k];
      st[kAlpha + k] = r.alpha[k];
    }
    st[kEpsP] = r.eps_p;
    st[kRate] = r.rate;
    st[kYield] = r.yield;
    // LS-DYNA erodes when the effective plastic strain reaches FS (FS = 0: never).
    if (fs_ > 0.0 && r.eps_p >= fs_) {
      if (b.alive) b.alive[i] = 0;
      st[kCause] = static_cast<double>(static_cast<int32_t>(weft::ErosionCause::plastic_strain));
      weft::matmath::zero6(sn);
    }
    return true;
  }


  /// update() for the kLanes live solid points i0 .. i0 + kLanes - 1 side by side: the
  /// operations of radial_return() and effective_rate() in their order, lane by lane (loops
  /// over the lanes the compiler packs; sqrt and / are correctly rounded, pow runs one lane at a
  /// time), the yield test a lane select of values computed in every lane. Each point gets the
  /// bits of the one-point code. Writes the points in order and stops at the first whose
  /// result is not finite (bad: its index; the points before it are written, as the one-point
  /// loop leaves them).
  void solid_pack(weft::MaterialBatch& b, int32_t i0, double c, int32_t& bad) const {
    constexpr int W = kLanes;
    const double g = el_.shear, lam = el_.lambda;
    double sig[6][W], xi[6][W], al[6][W], de[6][W];
    double q[W], rate[W], f[W], eps[W], yold[W];
    for (int l = 0; l < W; ++l) {
      const double* d = b.deps + 6 * (i0 + l);
      const double* so = b.sig_old + 6 * (i0 + l);
      const double* st = b.state + (i0 + l) * kStateSize;
      for (int k = 0; k < 6; ++k) {
        de[k][l] = d[k];
        sig[k][l] = so[k];
        al[k][l] = st[kAlpha + k];
      }
      eps[l] = st[kEpsP];
    }
    for (int l = 0; l < W; ++l) {  // IsoElastic::add_increment
      const double vol = lam * (de[0][l] + de[1][l] + de[2][l]);
      sig[0][l] += vol + 2.0 * g * de[0][l];
      sig[1][l] += vol + 2.0 * g * de[1][l];
      sig[2][l] += vol + 2.0 * g * de[2][l];
      sig[3][l] += g * de[3][l];
      sig[4][l] += g * de[4][l];
      sig[5][l] += g * de[5][l];
    }
    for (int l = 0; l < W; ++l) {
      for (int k = 0; k < 6; ++k) xi[k][l] = sig[k][l] - al[k][l];
      const double mean = (xi[0][l] + xi[1][l] + xi[2][l]) / 3.0;
      xi[0][l] -= mean;
      xi[1][l] -= mean;
      xi[2][l] -= mean;
      q[l] = std::sqrt(1.5 * (xi[0][l] * xi[0][l] + xi[1][l] * xi[1][l] + xi[2][l] * xi[2][l] +
                              2.0 * (xi[3][l] * xi[3][l] + xi[4][l] * xi[4][l] +
                                     xi[5][l] * xi[5][l])));
    }
    if (b.dt > 0.0) {  // effective_rate()
      for (int l = 0; l < W; ++l) {
        const double m = (de[0][l] + de[1][l] + de[2][l]) / 3.0;
        const double a = de[0][l] - m, bb = de[1][l] - m, cc = de[2][l] - m;
        const double ee = a * a + bb * bb + cc * cc +
                          0.5 * (de[3][l] * de[3][l] + de[4][l] * de[4][l] + de[5][l] * de[5][l]);
        rate[l] = std::sqrt(2.0 / 3.0 * ee) / b.dt;
      }
    } else {
      for (int l = 0; l < W; ++l) rate[l] = 0.0;
    }
    for (int l = 0; l < W; ++l) f[l] = rate_factor(rate[l]);
    for (int l = 0; l < W; ++l) yold[l] = f[l] * (sigy_ + beta_ * ep_mod_ * eps[l]);
    const double kin = (1.0 - beta_) * ep_mod_;
    double ratio[W], epn[W], ynew[W];
    bool plastic[W];
    for (int l = 0; l < W; ++l) {
      plastic[l] = !(q[l] <= yold[l]);
      const double dl = (q[l] - yold[l]) / (3.0 * g + kin + f[l] * beta_ * ep_mod_);
      ratio[l] = dl / q[l];
      epn[l] = eps[l] + dl;
      ynew[l] = f[l] * (sigy_ + beta_ * ep_mod_ * epn[l]);
    }
    double sp[6][W], ap[6][W];
    for (int k = 0; k < 6; ++k)
      for (int l = 0; l < W; ++l) {
        sp[k][l] = sig[k][l] - 3.0 * g * ratio[l] * xi[k][l];
        ap[k][l] = al[k][l] + kin * ratio[l] * xi[k][l];
      }
    for (int l = 0; l < W; ++l) {
      const int32_t i = i0 + l;
      double* sn = b.sig_new + 6 * i;
      double* st = b.state + i * kStateSize;
      b.sound_speed[i] = c;
      const bool p = plastic[l];
      double r[6];
      for (int k = 0; k < 6; ++k) r[k] = p ? sp[k][l] : sig[k][l];
      const double e = p ? epn[l] : eps[l];
      if (!(weft::matmath::finite6(r) && std::isfinite(e))) {
        bad = i;
        return;
      }
      for (int k = 0; k < 6; ++k) {
        sn[k] = r[k];
        st[kAlpha + k] = p ? ap[k][l] : al[k][l];
      }
      st[kEpsP] = e;
      st[kRate] = rate[l];
      st[kYield] = p ? ynew[l] : yold[l];
      if (fs_ > 0.0 && e >= fs_) {
        if (b.alive) b.alive[i] = 0;
        st[kCause] = static_cast<double>(static_cast<int32_t>(weft::ErosionCause::plastic_strain));
        weft::matmath::zero6(sn);
      }
    }
  }

  /// Effective strain rate of the increment: von Mises equivalent of the deviatoric total strain
  /// rate, sqrt(2/3 e'_ij e'_ij) / dt, which equals the axial rate in incompressible uniaxial
  /// flow (the rate Cowper-Symonds constants are fitted to).
  static double effective_rate(const double* de, double dt) {
    if (!(dt > 0.0)) return 0.0;
    const double m = (de[0] + de[1] + de[2]) / 3.0;
    const double a = de[0] - m, bb = de[1] - m, cc = de[2] - m;
    // Engineering shear gamma = 2 e_ij: e_ij e_ij counts each off-diagonal twice -> gamma^2 / 2.
    const double ee = a * a + bb * bb + cc * cc +
                      0.5 * (de[3] * de[3] + de[4] * de[4] + de[5] * de[5]);
    return std::sqrt(2.0 / 3.0 * ee) / dt;
  }

  double rate_factor(double rate) const {
    if (!(src_ > 0.0 && srp_ > 0.0) || !(rate > 0.0)) return 1.0;
    return 1.0 + std::pow(rate / src_, 1.0 / srp_);
  }

  /// 3-D radial return of the trial stress onto the mixed-hardening von Mises surface.
  /// With n = s_xi / |s_xi| (s_xi = dev(sig_trial - alpha)) and d(eps_p) = dl, the consistency
  /// condition q_trial - (3G + (1-BETA) E_p) dl = f (SIGY + BETA E_p (eps_p + dl)) is linear in
  /// dl, so the return is exact in one step (Simo & Hughes, Computational Inelasticity, 3.3).
  /// rate_given: the effective strain rate of the Cowper-Symonds factor (nullptr: the rate of
  /// this increment, effective_rate(de, dt)).
  void radial_return(const double* de, const double* so, const double* st, double dt,
                     ReturnPoint& r, const double* rate_given = nullptr) const {
    const double g = el_.shear;
    for (int k = 0; k < 6; ++k) r.sig[k] = so[k];
    el_.add_increment(de, r.sig);
    const double* alpha = st + kAlpha;
    double xi[6];
    for (int k = 0; k < 6; ++k) xi[k] = r.sig[k] - alpha[k];
    const double mean = (xi[0] + xi[1] + xi[2]) / 3.0;
    xi[0] -= mean;
    xi[1] -= mean;
    xi[2] -= mean;
    const double q = std::sqrt(1.5 * (xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2] +
                                      2.0 * (xi[3] * xi[3] + xi[4] * xi[4] + xi[5] * xi[5])));
    r.rate = rate_given ? *rate_given : effective_rate(de, dt);
    const double f = rate_factor(r.rate);
    const double eps_p = st[kEpsP];
    const double yield_old = f * (sigy_ + beta_ * ep_mod_ * eps_p);
    for (int k = 0; k < 6; ++k) r.alpha[k] = alpha[k];
    r.eps_p = eps_p;
    r.yield = yield_old;
    if (q <= yield_old) return;
    const double kin = (1.0 - beta_) * ep_mod_;
    const double dl = (q - yield_old) / (3.0 * g + kin + f * beta_ * ep_mod_);
    const double ratio = dl / q;
    for (int k = 0; k < 6; ++k) {
      r.sig[k] -= 3.0 * g * ratio * xi[k];
      r.alpha[k] += kin * ratio * xi[k];
    }
    r.eps_p = eps_p + dl;
    r.yield = f * (sigy_ + beta_ * ep_mod_ * r.eps_p);
  }

  /// Plane stress: find the thickness strain increment dzz with sigma_zz(dzz) = 0 after the
  /// 3-D return; writes dzz into de[2]. The Cowper-Symonds rate depends on dzz too, and with it
  /// inside the iteration sigma_zz(dzz) need not be monotonic: the yield radius can grow with
  /// dzz many times faster than the elastic stiffness (small increments at a high rate; it
  /// failed to converge in the triangle of tests/data/decks/plate_impact.k). So the rate is
  /// held while dzz is found, then updated from the new dzz, a fixed point on the rate (a few
  /// passes; where it does not settle, the rate of the elastic guess is kept, which leaves the
  /// point on its yield surface with sigma_zz = 0 for that rate).
  bool plane_stress_return(double* de, const double* so, const double* st, double dt,
                           ReturnPoint& r) const {
    const bool rated = src_ > 0.0 && srp_ > 0.0;
    de[2] = el_.plane_stress_dzz(de[0], de[1], so[2]);
    double rate = effective_rate(de, dt);
    if (!plane_stress_at_rate(de, so, st, dt, rate, r)) return false;
    if (!rated) return true;
    const double z_first = de[2];
    const ReturnPoint first = r;
    for (int pass = 0; pass < 8; ++pass) {
      const double next = effective_rate(de, dt);
      if (std::fabs(next - rate) <= 1e-12 * std::fmax(rate, 1e-300)) return true;
      rate = next;
      if (!plane_stress_at_rate(de, so, st, dt, rate, r)) break;
    }
    de[2] = z_first;
    r = first;
    return true;
  }

  /// sigma_zz(dzz) = 0 at a given rate: continuous and increasing in dzz (its slope is the
  /// elastic-plastic tangent C_zzzz >= K > 0), so a secant iteration kept inside a sign bracket
  /// converges in a few steps from de[2], the elastic guess.
  bool plane_stress_at_rate(double* de, const double* so, const double* st, double dt,
                            double rate, ReturnPoint& r) const {
    const double stiff = el_.lambda + 2.0 * el_.shear;
    double z0 = de[2];
    radial_return(de, so, st, dt, r, &rate);
    double r0 = r.sig[2];
    const double scale = std::fmax(r.yield, std::fmax(std::fabs(r.sig[0]), std::fabs(r.sig[1])));
    const double tol = 1e-12 * scale;
    if (std::fabs(r0) <= tol) return true;
    double lo = 0.0, hi = 0.0;  // latest dzz with sigma_zz < 0 and > 0
    bool has_lo = false, has_hi = false;
    auto bracket = [&](double z, double res) {
      if (res < 0.0) {
        lo = z;
        has_lo = true;
      } else {
        hi = z;
        has_hi = true;
      }
    };
    bracket(z0, r0);
    double z1 = z0 - r0 / stiff;
    for (int it = 0; it < 40; ++it) {
      de[2] = z1;
      radial_return(de, so, st, dt, r, &rate);
      const double r1 = r.sig[2];
      if (std::fabs(r1) <= tol) return true;
      bracket(z1, r1);
      double z2 = (r1 != r0) ? z1 - r1 * (z1 - z0) / (r1 - r0) : z1 - r1 / stiff;
      if (has_lo && has_hi) {
        const double a = std::fmin(lo, hi), bnd = std::fmax(lo, hi);
        if (!(z2 > a && z2 < bnd)) z2 = 0.5 * (lo + hi);  // secant left the bracket: bisect
      }
      z0 = z1;
      r0 = r1;
      z1 = z2;
    }
    // Not converged to round-off after 40 steps: accept a small residual, refuse a large one.
    return std::fabs(r.sig[2]) <= 1e-6 * scale;
  }

  double rho_;
  IsoElastic el_;
  double sigy_, beta_, ep_mod_, src_, srp_, fs_;
};

}  // namespace

WEFT_PLUGIN("plastic_kinematic", "1.0.0", reg) {
  reg.material<PlasticKinematic>("plastic_kinematic");
}
