/// shell_membrane: *SECTION_SHELL ELFORM 1 (Hughes-Liu, read), 2 (Belytschko-Tsay), 5 (BT
/// membrane), all run as a 1-point corotational membrane in the Belytschko-Tsay local frame
/// (Belytschko, Lin & Tsay 1984, "Explicit algorithms for the nonlinear dynamics of shells",
/// CMAME 42; LS-DYNA theory manual, Belytschko-Tsay shell). One point through the thickness:
/// no bending stiffness, which is what the study's yarns (NIP = 1) and membrane use.
///
/// Local frame each cycle: e3 along the cross product of the diagonals, e1 along edge 1-2
/// projected onto the plane, e2 = e3 x e1. Stress stays in this frame (so a rigid motion
/// leaves it unchanged and AOPT = 0 material axes follow edge 1-2). A quadrilateral with
/// node 4 == node 3 is the constant-strain triangle (the same formulas reduce to it exactly).
///
/// Time centring: the strain rate is taken on the mid-step geometry x^{n-1/2} = x^n - dt/2 v
/// (a flat element in rigid rotation then gets exactly zero strain), turned from the mid-step
/// frame into the frame at x^n where the stress lives; forces B^T sigma t A at x^n.
///
/// Spin: the edge-1-2 frame turns with edge 1-2, not with the material; under shear the two
/// differ by O(shear strain), so plain Belytschko-Tsay stress depends on the node numbering and
/// an irregular patch is not uniform beyond first order. For isotropic materials (AOPT = -1)
/// the old stress is therefore turned by the material spin relative to the frame
/// (Hughes-Winget 1980 increment rotation, exact for rigid rotation) before the material call;
/// the patch test then holds to round-off. Materials with axes (AOPT 0, 2) keep their stress
/// fixed in the edge frame, as LS-DYNA's BT shell does, so that for fibre-aligned meshes
/// (yarns along edge 1-2) the fibre stress stays on the fibre.
///
/// Thickness: constant, LS-DYNA's default (*CONTROL_SHELL ISTUPD = 0); with ISTUPD = 1 the
/// thickness strain the plane-stress material returns changes it (t <- t exp(deps_zz)). Until
/// 2026-12 this element always updated it, whatever ISTUPD said: a yarn strip of the study's
/// MAT_003 pulled to 8 % carries 3.1 % more force with the default now
/// (tests/verification/test_shell_thickness.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "../common/shell_frame.h"
#include "membrane_pack.h"
#include "../common/shell_init.h"
#include "weft/element.h"
#include "weft/plugin.h"

namespace {

using weft::ElementBlock;
using weft::ElementConfig;
using weft::ElementInitBlock;
using weft::ElementTraits;
using weft::MaterialBatch;
using weft::MaterialInfo;
using weft::Status;

constexpr int kNpe = 4;

// Element state layout (doubles per element).
constexpr int kStT = 0;      // current thickness
constexpr int kStA0 = 1;     // initial area
constexpr int kStAngle = 2;  // material angle from local x to the a-axis [rad]
constexpr int kStHgX = 3;    // hourglass force of the last cycle, local x (stiffness: accumulated)
constexpr int kStHgY = 4;    // hourglass stiffness force, local y
constexpr int kStateSize = 5;

// Scratch: deps[6n], sig_old[6n], sound speed[n], material angle[n], alive fallback[n], then
// per element the mid-step area and the cosine and sine of the spin-correction angle.
constexpr int kScGeo = 3;
constexpr int kScratchSize = 6 + 6 + 1 + 1 + 1 + kScGeo;

using weft::shell::Frame;
using weft::shell::dot3;
using weft::shell::make_frame;

/// Characteristic length for the stable step (LS-DYNA ISDO = 0): A / longest side for
/// quadrilaterals, 2A / longest side for triangles.
// One square root for the longest side: sqrt is monotone and correctly rounded, so the root of
// the largest square is the largest root, to the bit.
inline double edge2(const double* x, int a, int b) {
  const double d[3] = {x[3 * b] - x[3 * a], x[3 * b + 1] - x[3 * a + 1],
                       x[3 * b + 2] - x[3 * a + 2]};
  return dot3(d, d);
}
inline double char_length(const double* x, double area, bool tri) {
  if (tri) {
    const double lmax = std::sqrt(std::max({edge2(x, 0, 1), edge2(x, 1, 2), edge2(x, 2, 0)}));
    return 2.0 * area / lmax;
  }
  const double lmax =
      std::sqrt(std::max({edge2(x, 0, 1), edge2(x, 1, 2), edge2(x, 2, 3), edge2(x, 3, 0)}));
  return area / lmax;
}

/// Plane-stress wave speed sqrt(E / (rho (1 - nu^2))).
inline double plate_speed(const MaterialInfo& m) {
  if (!(m.density > 0.0)) return 0.0;
  const double nu = std::min(std::fabs(m.poisson), 0.999999);
  return std::sqrt(m.youngs / (m.density * (1.0 - nu * nu)));
}

class ShellMembrane final : public weft::Element {
 public:
  static std::string summary() {
    return "1-point corotational membrane (Belytschko-Tsay local frame), NIP=1, no bending "
           "stiffness";
  }
  static std::string section_keyword() { return "*SECTION_SHELL"; }
  static std::vector<int32_t> elforms() { return {1, 2, 5}; }
  /// ELFORM 1 and 2 with NIP > 1 are bending shells (shell_bt); the membrane takes NIP = 1
  /// and every ELFORM 5 section.
  static bool serves(const weft::Params& s) {
    return s.get_or("ELFORM", 2) == 5 || s.get_or("NIP", 2) == 1;
  }

  static weft::ParamSpec params() {
    weft::ParamSpec s;
    const double inf = std::numeric_limits<double>::infinity();
    s.add("ELFORM", "shell formulation: 1 Hughes-Liu, 2 Belytschko-Tsay, 5 BT membrane (all "
                    "run as the 1-point membrane)", "-", 1, 5, 2);
    s.add("SHRF", "transverse shear factor (not used: no transverse shear)", "-", 0, inf, 1);
    s.add("NIP", "integration points through the thickness (must be 1 for ELFORM 1, 2; "
                 "0 = 2)", "-", 0, 10, 2);
    s.add("PROPT", "printout option (not used)", "-", -inf, inf, 1);
    s.add("QR", "quadrature rule (not used)", "-", -inf, inf, 0);
    s.add("ICOMP", "composite angles flag (not used)", "-", 0, 1, 0);
    s.add("SETYP", "2D solid type (not used)", "-", -inf, inf, 1);
    s.add("T1", "shell thickness at node 1 (T2..T4 = T1 where 0; 0: from "
                "*ELEMENT_SHELL_THICKNESS on every node)", "length", 0, inf, 0);
    s.add("T2", "shell thickness at node 2", "length", 0, inf, 0);
    s.add("T3", "shell thickness at node 3", "length", 0, inf, 0);
    s.add("T4", "shell thickness at node 4", "length", 0, inf, 0);
    s.add("NLOC", "reference surface location (not used)", "-", -1, 1, 0);
    s.add("MAREA", "non-structural mass per area (not used)", "mass/length^2", 0, inf, 0);
    s.add("IDOF", "thickness field option (not used)", "-", -inf, inf, 0);
    s.add("EDGSET", "edge node set (not used)", "-", -inf, inf, 0);
    s.add("IHQ", "hourglass type: 0/1/2/3 viscous, 4/5 stiffness (membrane modes)", "-", 0, 10,
          0);
    s.add("QM", "membrane hourglass coefficient", "-", 0, inf, 0.1);
    s.add("IBQ", "bulk viscosity type (not used by shells)", "-", -inf, inf, 0);
    s.add("Q1", "quadratic bulk viscosity (not used by shells)", "-", 0, inf, 1.5);
    s.add("Q2", "linear bulk viscosity (not used by shells)", "-", 0, inf, 0.06);
    s.add("QB", "bending hourglass coefficient (not used: no bending)", "-", 0, inf, 0.1);
    s.add("QW", "warping hourglass coefficient (not used: no bending)", "-", 0, inf, 0.1);
    s.add("ISTUPD", "*CONTROL_SHELL ISTUPD: 0 (and 2) thickness constant, 1 (and 3) changed by "
                    "the membrane strain", "-", 0, 3, 0);
    return s;
  }

  static std::vector<std::string> check(const ElementConfig& c) {
    std::vector<std::string> errs;
    char buf[300];
    const double elform = c.section.get_or("ELFORM", 2);
    if (elform != 1 && elform != 2 && elform != 5) {
      std::snprintf(buf, sizeof buf,
                    "ELFORM = %g: shell_membrane runs ELFORM 1, 2 and 5 (as a 1-point membrane)",
                    elform);
      errs.emplace_back(buf);
    }
    if (elform == 1 || elform == 2) {
      const double nip = c.section.get_or("NIP", 2);
      if (nip != 1) {
        std::snprintf(buf, sizeof buf,
                      "NIP = %g%s: shell_membrane integrates one point through the thickness "
                      "(no bending stiffness); set NIP = 1",
                      nip, nip == 0 ? " (LS-DYNA default 2)" : "");
        errs.emplace_back(buf);
      }
    }
    // T1 = 0: the thickness comes from *ELEMENT_SHELL_THICKNESS (init refuses an element
    // without one on every node).
    for (const char* f : {"T1", "T2", "T3", "T4"}) {
      const double t = c.section.get_or(f, 0.0);
      if (!(t >= 0.0)) {
        std::snprintf(buf, sizeof buf, "%s = %g: thickness must be >= 0 (0 = T1)", f, t);
        errs.emplace_back(buf);
      }
    }
    const double ihq = c.hourglass.get_or("IHQ", 1);
    if (ihq != std::floor(ihq) || ihq < 0 || ihq > 5) {
      std::snprintf(buf, sizeof buf,
                    "IHQ = %g: hourglass type not implemented by shell_membrane; use IHQ = 1, 2, "
                    "3 (viscous) or 4, 5 (stiffness)",
                    ihq);
      errs.emplace_back(buf);
    }
    const double qm = c.hourglass.get_or("QM", 0.1);
    if (!(qm >= 0.0)) {
      std::snprintf(buf, sizeof buf, "QM = %g: must be >= 0", qm);
      errs.emplace_back(buf);
    }
    if (!(c.material.density > 0.0))
      errs.emplace_back("material density RO must be > 0 for shell_membrane (lumped mass)");
    if (!(c.material.youngs > 0.0))
      errs.emplace_back("material has no Young's modulus: shell_membrane cannot form a step");
    return errs;
  }

  explicit ShellMembrane(const ElementConfig& c)
      : elform_(static_cast<int>(c.section.get_or("ELFORM", 2))),
        ihq_(static_cast<int>(c.hourglass.get_or("IHQ", 1))),
        qm_(c.hourglass.get_or("QM", 0.1)),
        rho_(c.material.density),
        youngs_(c.material.youngs),
        c0_(plate_speed(c.material)),
        aopt_(c.material.aopt),
        update_thickness_(weft::shell::thickness_updates(c.section)) {
    if (ihq_ == 0) ihq_ = 1;  // LS-DYNA: IHQ 0 = default = 1
    stiffness_hg_ = ihq_ == 4 || ihq_ == 5;
    spin_correct_ = aopt_ < 0;
    // The scalar kernel on request: the reference the pack kernel is tested against.
    const char* sc = std::getenv("WEFT_MEMBRANE_SCALAR");
    packs_ = !(sc && sc[0] == '1');
    // AVX2 where the CPU has it (one 256-bit instruction per 4-lane operation instead of two
    // SSE2 ones); WEFT_MEMBRANE_SSE2=1 keeps the baseline instructions (the reference the AVX2
    // path is tested against).
    const char* s2 = std::getenv("WEFT_MEMBRANE_SSE2");
    avx2_ = packs_ && !(s2 && s2[0] == '1') && cpu_has_avx2();
    weft::shell::section_thickness(c.section, t_section_);
    for (int i = 0; i < 3; ++i) a_vector_[i] = c.material.a_vector[i];
  }

  ElementTraits traits() const override {
    ElementTraits t;
    t.section_keyword = section_keyword();
    t.elforms = elforms();
    t.nodes_per_element = kNpe;
    t.state_size = kStateSize;
    t.scratch_size = kScratchSize;
    t.is_shell = true;
    t.state_names = {"thickness", "area0", "material_angle", "hg_force_x", "hg_force_y"};
    return t;
  }

  std::string describe() const override {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "ELFORM %d read: 1-point corotational membrane (Belytschko-Tsay local frame), "
                  "NIP=1, no bending stiffness; stress %s; thickness %s; membrane hourglass "
                  "IHQ %d run as %s, QM = %g",
                  elform_,
                  spin_correct_ ? "follows the material spin (isotropic)"
                                : "fixed in the edge 1-2 frame (material axes)",
                  update_thickness_ ? "changed by the membrane strain (*CONTROL_SHELL ISTUPD 1)"
                                    : "constant (*CONTROL_SHELL ISTUPD 0)",
                  ihq_, stiffness_hg_ ? "stiffness" : "viscous", qm_);
    return buf;
  }

  Status init(ElementInitBlock& b) const override {
    for (int32_t e = 0; e < b.n; ++e) {
      const int32_t* cn = b.conn + kNpe * e;
      const bool tri = cn[3] == cn[2];
      double x[12];
      for (int a = 0; a < kNpe; ++a)
        for (int i = 0; i < 3; ++i) x[3 * a + i] = b.x0[3 * cn[a] + i];
      Frame fr{};
      if (!make_frame(x, fr)) {
        b.bad_index = e;
        return Status::inverted;
      }
      // Thickness: mean of the nodal values (*ELEMENT_SHELL_THICKNESS over the section's).
      const double t =
          weft::shell::mean_thickness(b.thickness ? b.thickness + 4 * e : nullptr, t_section_, tri);
      if (!(t > 0.0)) {
        b.bad_index = e;
        return Status::failed;
      }
      const double angle =
          weft::shell::material_angle(aopt_, a_vector_, fr, b.beta ? b.beta[e] : 0.0);
      double* sig = b.stress + 6 * e;
      for (int k = 0; k < 6; ++k) sig[k] = 0.0;
      if (b.initial_stress) weft::shell::initial_stress_local(b.initial_stress + 6 * e, fr, sig);
      double* st = b.elem_state + kStateSize * e;
      st[kStT] = t;
      st[kStA0] = fr.area;
      st[kStAngle] = angle;
      st[kStHgX] = 0.0;
      st[kStHgY] = 0.0;
      const double m = rho_ * t * fr.area;
      for (int a = 0; a < kNpe; ++a)
        b.nodal_mass[kNpe * e + a] = tri ? (a < 3 ? m / 3.0 : 0.0) : m / 4.0;
      b.stable_dt[e] = c0_ > 0.0 ? char_length(x, fr.area, tri) / c0_
                                 : std::numeric_limits<double>::infinity();
    }
    return Status::ok;
  }

  Status internal_forces(ElementBlock& b) const override {
#if defined(__x86_64__)
    if (avx2_) return run_avx2(b);
#endif
    return packs_ ? run<kPack>(b) : run<1>(b);
  }

  /// The pack kernel compiled for AVX2, everything it calls inlined into it (flatten), so that
  /// no inline function of the shared headers is emitted twice under one name with two
  /// instruction sets. AVX2 without FMA (GCC's "avx2" target does not enable it, so nothing is
  /// contracted): the same IEEE operations in the same order, correctly rounded division and
  /// square root: every result keeps its bits (tests/plugin/test_shell_membrane.cpp runs both).
#if defined(__x86_64__)
  __attribute__((target("avx2"), flatten)) Status run_avx2(ElementBlock& b) const {
    return run<kPack>(b);
  }
  static bool cpu_has_avx2() { return __builtin_cpu_supports("avx2"); }
#else
  static bool cpu_has_avx2() { return false; }
#endif

  /// W = 1: the scalar kernel (WEFT_MEMBRANE_SCALAR=1); W = kPack: pass 1 (frames, strain
  /// increment, spin) and pass 3 of whole packs of live quadrilaterals in lane packs of W
  /// elements. Both are the same templates (pass1, pass3, membrane_pack.h), instantiated for
  /// double and for Lanes<W>.
  template <int W>
  Status run(ElementBlock& b) const {
    using T = weft::shell::Lanes<W>;
    const int32_t n = b.n;
    const double dt = b.dt;
    double* deps = b.scratch;
    double* sig_old = deps + 6 * n;
    double* snd = sig_old + 6 * n;
    double* angle = snd + n;
    double* fallback_alive = angle + n;
    double* geo = fallback_alive + n;  // [kScGeo * n]: mid-step area, spin cos, spin sin
    uint8_t* alive = b.alive;
    if (!alive) {
      alive = reinterpret_cast<uint8_t*>(fallback_alive);
      for (int32_t e = 0; e < n; ++e) alive[e] = 1;
    }

    // The frames at x^n of the block, made in pass 1 and used again in pass 3 (same
    // coordinates, same frame): per thread, grown to the block size once.
    thread_local std::vector<Frame> frames;
    if (frames.size() < static_cast<size_t>(n)) frames.resize(static_cast<size_t>(n));

    // Pass 1: membrane strain increment in the frame at x^n; scratch only (an inverted
    // element leaves the persistent arrays untouched).
    for (int32_t e0 = 0; e0 < n; e0 += W) {
      const Status ps = pass1<T>(b, e0, std::min<int32_t>(W, n - e0), alive, frames.data());
      if (ps != Status::ok) return ps;
    }

    // Pass 2: the whole block through the material (plane stress: it returns deps_zz).
    MaterialBatch mb;
    mb.n = n;
    mb.mode = weft::StressMode::plane_stress;
    mb.dt = dt;
    mb.deps = deps;
    mb.sig_old = sig_old;
    mb.sig_new = b.stress;
    mb.state = b.mat_state;
    mb.sound_speed = snd;
    mb.alive = alive;
    mb.material_angle = angle;
    const Status ms = b.material->update(mb);
    if (ms != Status::ok) {
      b.bad_index = mb.bad_index;
      return ms;
    }

    // Pass 3: thickness, forces, hourglass, energies, stable step.
    for (int32_t e = 0; e < n; ++e) {
      if constexpr (W > 1) {
        // A whole pack of live quadrilaterals in lanes; any other element one at a time.
        bool whole = e % W == 0 && e + W <= n;
        for (int l = 0; whole && l < W; ++l)
          whole = alive[e + l] && b.conn[kNpe * (e + l) + 3] != b.conn[kNpe * (e + l) + 2];
        if (whole) {
          pass3<T>(b, e, false, frames.data(), deps, sig_old, snd, geo);
          e += W - 1;
          continue;
        }
      }
      if (!alive[e]) {
        double* f = b.force + 3 * kNpe * e;
        for (int k = 0; k < 3 * kNpe; ++k) f[k] = 0.0;
        // Eroded by its material in this call (pass 1 gave it a strain increment; one dead
        // before has de = 0): its force of the last cycle moved the nodes over this step, so
        // the internal energy gets that step's work of the stress ending at zero, as hex8
        // does (the balance lost the half step otherwise).
        const double* de = deps + 6 * e;
        const double* so = sig_old + 6 * e;
        double w = 0.0;
        for (int k = 0; k < 6; ++k) w += 0.5 * so[k] * de[k];
        if (w != 0.0) {
          const double t_old = b.elem_state[kStateSize * e + kStT];
          const double t_mid = update_thickness_ ? t_old * std::exp(0.5 * de[2]) : t_old;
          b.internal_energy[e] += w * geo[kScGeo * e] * t_mid;
        }
        b.stable_dt[e] = std::numeric_limits<double>::infinity();
        continue;
      }
      const bool tri = b.conn[kNpe * e + 3] == b.conn[kNpe * e + 2];
      pass3<double>(b, e, tri, frames.data(), deps, sig_old, snd, geo);
    }
    return Status::ok;
  }

  void global_stress(const ElementBlock& b, double* out) const override {
    for (int32_t e = 0; e < b.n; ++e) {
      const int32_t* cn = b.conn + kNpe * e;
      double x[12];
      for (int a = 0; a < kNpe; ++a)
        for (int i = 0; i < 3; ++i) x[3 * a + i] = b.nodes.x[3 * cn[a] + i];
      weft::shell::stress_to_global(x, b.stress + 6 * e, out + 6 * e);
    }
  }

  void thickness(const ElementBlock& b, double* out) const override {
    for (int32_t e = 0; e < b.n; ++e) out[e] = b.elem_state[kStateSize * e + kStT];
  }

 private:
  static constexpr int kPack = 4;

  /// Pass 1 for the elements e0 .. e0 + nl - 1 (nl <= kLanes<T>) as one pack (T = double: one
  /// element). Lanes past nl and dead elements run on a unit square at rest and are
  /// discarded. The first failing element in block order is reported.
  template <class T>
  Status pass1(ElementBlock& b, int32_t e0, int nl, const uint8_t* alive, Frame* frames) const {
    constexpr int W = weft::shell::kLanes<T>;
    using weft::shell::load_lanes;
    const int32_t n = b.n;
    const double dt = b.dt;
    double* deps = b.scratch;
    double* sig_old = deps + 6 * n;
    double* angle = sig_old + 6 * n + n;
    double* geo = angle + 2 * n;
    unsigned char act[W];
    for (int l = 0; l < W; ++l) act[l] = l < nl && alive[e0 + l];
    for (int l = 0; l < nl; ++l) {
      const int32_t e = e0 + l;
      double* de = deps + 6 * e;
      const double* sig = b.stress + 6 * e;
      for (int k = 0; k < 6; ++k) {
        de[k] = 0.0;
        sig_old[6 * e + k] = sig[k];
      }
      angle[e] = b.elem_state[kStateSize * e + kStAngle];
    }
    if (W == 1 && !act[0]) return Status::ok;  // nothing to discard
    alignas(64) double xa[12][W], va[12][W];
    constexpr double kSquare[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    for (int l = 0; l < W; ++l) {
      if (act[l]) {
        const int32_t* cn = b.conn + kNpe * (e0 + l);
        for (int a = 0; a < kNpe; ++a)
          for (int i = 0; i < 3; ++i) {
            xa[3 * a + i][l] = b.nodes.x[3 * cn[a] + i];
            va[3 * a + i][l] = b.nodes.v[3 * cn[a] + i];
          }
      } else {
        for (int k = 0; k < 12; ++k) {
          xa[k][l] = kSquare[k];
          va[k][l] = 0.0;
        }
      }
    }
    T x[12], v[12], xh[12];
    for (int k = 0; k < 12; ++k) {
      x[k] = load_lanes<T>(xa[k]);
      v[k] = load_lanes<T>(va[k]);
      xh[k] = x[k] - 0.5 * dt * v[k];
    }
    weft::shell::FrameT<T> fh, fn, fp;
    double okh[W], okn[W], okp[W];
    weft::shell::make_frame_t(xh, fh, okh);
    weft::shell::make_frame_t(x, fn, okn);
    const bool spin = spin_correct_ && dt > 0.0;
    if (spin) {
      T xp[12];
      for (int k = 0; k < 12; ++k) xp[k] = x[k] - dt * v[k];
      weft::shell::make_frame_t(xp, fp, okp);
    }
    for (int l = 0; l < W; ++l)
      if (act[l] && (okh[l] == 0.0 || okn[l] == 0.0 || (spin && okp[l] == 0.0))) {
        b.bad_index = e0 + l;
        return Status::inverted;
      }
    // Strain rate in the mid-step frame, turned into the frame at x^n.
    T de0, de1, de3;
    weft::shell::strain_increment(fh, fn, v, dt, de0, de1, de3);
    // The spin angle theta = atan2(sy, sx) enters only through cos theta = sx / r and
    // sin theta = sy / r (r = |(sx, sy)|): formed so, in lanes, in place of atan2, cos and sin
    // per element in libm (5 % of a membrane run). The same rotation; the bits differ from
    // cos(atan2(sy, sx)) in the last place. r = 0 (no spin information): no turn, as
    // atan2(0, 0) = 0 gave.
    T cs{}, sn{};
    if (spin) {
      T sy{}, sx{};
      weft::shell::spin_args(fp, fh, fn, v, dt, sy, sx);
      const T r = weft::shell::lanes_sqrt(sx * sx + sy * sy);
      cs = sx / r;
      sn = sy / r;
      for (int l = 0; l < W; ++l)
        if (weft::shell::lane(r, l) == 0.0) {
          weft::shell::set_lane(cs, l, 1.0);
          weft::shell::set_lane(sn, l, 0.0);
        }
    }
    for (int l = 0; l < W; ++l) {
      if (!act[l]) continue;
      const int32_t e = e0 + l;
      weft::shell::lane_frame(fn, l, frames[e]);
      double* de = deps + 6 * e;
      de[0] = weft::shell::lane(de0, l);
      de[1] = weft::shell::lane(de1, l);
      de[3] = weft::shell::lane(de3, l);  // engineering shear
      geo[kScGeo * e] = weft::shell::lane(fh.area, l);
      geo[kScGeo * e + 1] = 1.0;
      geo[kScGeo * e + 2] = 0.0;
      if (spin) {
        const double c = weft::shell::lane(cs, l), s = weft::shell::lane(sn, l);
        geo[kScGeo * e + 1] = c;
        geo[kScGeo * e + 2] = s;
        rotate_in_plane(sig_old + 6 * e, c, s);
      }
    }
    return Status::ok;
  }

  /// Pass 3 for the live elements e0 .. e0 + kLanes<T> - 1 (T = double: one element, which
  /// may be a triangle; a pack holds quadrilaterals only): thickness, forces, hourglass,
  /// energies, stable step (exp per lane from libm).
  template <class T>
  void pass3(ElementBlock& b, int32_t e0, bool tri, const Frame* frames, const double* deps,
             const double* sig_old, const double* snd, const double* geo) const {
    constexpr int W = weft::shell::kLanes<T>;
    using weft::shell::lane;
    using weft::shell::set_lane;
    const double dt = b.dt;
    T x[12], v[12];
    for (int l = 0; l < W; ++l) {
      const int32_t* cn = b.conn + kNpe * (e0 + l);
      for (int a = 0; a < kNpe; ++a)
        for (int i = 0; i < 3; ++i) {
          set_lane(x[3 * a + i], l, b.nodes.x[3 * cn[a] + i]);
          set_lane(v[3 * a + i], l, b.nodes.v[3 * cn[a] + i]);
        }
    }
    weft::shell::FrameT<T> fr;
    T de[6], so[6], s[6], t_old, t_new, t_mid, geo0, hgx, hgy, ms, c;
    for (int l = 0; l < W; ++l) {
      const int32_t e = e0 + l;
      weft::shell::set_lane_frame(fr, l, frames[e]);  // made in pass 1 at these coordinates
      double* st = b.elem_state + kStateSize * e;
      for (int k = 0; k < 6; ++k) {
        set_lane(de[k], l, deps[6 * e + k]);
        set_lane(so[k], l, sig_old[6 * e + k]);
        set_lane(s[k], l, b.stress[6 * e + k]);
      }
      // ISTUPD 1: true-strain thickness update; 0: the thickness strain changes only the
      // stress state (plane stress), not the section.
      const double to = st[kStT], d2 = deps[6 * e + 2];
      const double tn = update_thickness_ ? to * std::exp(d2) : to;
      set_lane(t_old, l, to);
      set_lane(t_new, l, tn);
      set_lane(t_mid, l, update_thickness_ ? to * std::exp(0.5 * d2) : to);
      st[kStT] = tn;
      set_lane(geo0, l, geo[kScGeo * e]);
      set_lane(hgx, l, st[kStHgX]);
      set_lane(hgy, l, st[kStHgY]);
      set_lane(ms, l, b.mass_scale ? b.mass_scale[e] : 1.0);
      double cl = snd[e];
      if (!(cl > 0.0) || !std::isfinite(cl)) cl = c0_;
      set_lane(c, l, cl);
    }
    T w = T{};
    for (int k = 0; k < 6; ++k) w += 0.5 * (so[k] + s[k]) * de[k];
    const T die = w * geo0 * t_mid;
    // f_a = B_a^T sigma t A with B = b/(2A): the area cancels.
    T fl[4][2];
    for (int a = 0; a < kNpe; ++a) {
      fl[a][0] = 0.5 * t_new * (fr.bx[a] * s[0] + fr.by[a] * s[3]);
      fl[a][1] = 0.5 * t_new * (fr.bx[a] * s[3] + fr.by[a] * s[1]);
    }
    const bool hg = !tri && qm_ > 0.0;
    T ehg = T{}, rx = T{}, ry = T{};
    if (hg) {
      // Membrane hourglass mode h = (1,-1,1,-1), made orthogonal to linear fields:
      // gamma_a = h_a - (h.x) dN_a/dx - (h.y) dN_a/dy (Belytschko-Tsay 1984 eq. 31;
      // Flanagan-Belytschko 1981).
      constexpr double h[4] = {1.0, -1.0, 1.0, -1.0};
      T hx = T{}, hy = T{};
      for (int a = 0; a < kNpe; ++a) {
        hx += h[a] * fr.xl[a];
        hy += h[a] * fr.yl[a];
      }
      const T inv2a = 1.0 / (2.0 * fr.area);
      T gam[4], qx = T{}, qy = T{};
      for (int a = 0; a < kNpe; ++a) {
        gam[a] = h[a] - (hx * fr.bx[a] + hy * fr.by[a]) * inv2a;
        qx += gam[a] * weft::shell::dot3t(v + 3 * a, fr.e1);
        qy += gam[a] * weft::shell::dot3t(v + 3 * a, fr.e2);
      }
      if (!stiffness_hg_) {
        // Viscous: QM rho c t sqrt(A) / 4, the solid's QM rho c V^(2/3) / 4 with the
        // membrane's cross-section t sqrt(A); density multiplier m: rho c -> sqrt(m) rho c.
        const T cv = qm_ * rho_ * weft::shell::lanes_sqrt(ms) * c * t_new *
                     weft::shell::lanes_sqrt(fr.area) / 4.0;
        rx = cv * qx;
        ry = cv * qy;
        // Trapezoidal work of the previous and the new resistance (kept in kStHgX/Y): the
        // resistance at cycle n acts over (x^{n+1} - x^{n-1})/2, so booking it against the
        // old velocity alone overstates the dissipation of high-frequency content.
        ehg = 0.5 * ((hgx + rx) * qx + (hgy + ry) * qy) * dt;
      } else {
        // Stiffness: k = QM E t A (B.B) / 8 (Belytschko-Tsay 1984 membrane form),
        // accumulated in the corotational frame; trapezoidal work.
        T b2 = T{};
        for (int a = 0; a < kNpe; ++a) b2 += fr.bx[a] * fr.bx[a] + fr.by[a] * fr.by[a];
        const T kh = qm_ * youngs_ * t_new * b2 / (32.0 * fr.area);
        // The stored mode forces turn with the stress (same spin correction).
        T ct, sn;
        for (int l = 0; l < W; ++l) {
          set_lane(ct, l, geo[kScGeo * (e0 + l) + 1]);
          set_lane(sn, l, geo[kScGeo * (e0 + l) + 2]);
        }
        const T ox = ct * hgx - sn * hgy;
        const T oy = sn * hgx + ct * hgy;
        rx = ox + kh * qx * dt;
        ry = oy + kh * qy * dt;
        ehg = 0.5 * ((ox + rx) * qx + (oy + ry) * qy) * dt;
      }
      for (int a = 0; a < kNpe; ++a) {
        fl[a][0] += gam[a] * rx;
        fl[a][1] += gam[a] * ry;
      }
    }
    if (tri) {
      // The repeated node: its share belongs to node 3; keep slot 4 empty.
      fl[2][0] += fl[3][0];
      fl[2][1] += fl[3][1];
      fl[3][0] = fl[3][1] = T{};
    }
    // Characteristic length (LS-DYNA ISDO = 0): area / longest side for quadrilaterals,
    // 2 area / longest side for triangles (char_length, in its order).
    T l2[4];
    for (int a = 0; a < 4; ++a) {
      const int bnode = (tri && a == 2) ? 0 : (a + 1) % 4;  // triangle: edges 1-2, 2-3, 3-1
      T d[3];
      for (int i = 0; i < 3; ++i) d[i] = x[3 * bnode + i] - x[3 * a + i];
      l2[a] = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    }
    T m2;
    for (int l = 0; l < W; ++l)
      set_lane(m2, l,
               tri ? std::max({lane(l2[0], l), lane(l2[1], l), lane(l2[2], l)})
                   : std::max({lane(l2[0], l), lane(l2[1], l), lane(l2[2], l), lane(l2[3], l)}));
    const T lm = weft::shell::lanes_sqrt(m2);
    // Unscaled: the core applies sqrt(m).
    const T sdt = (tri ? 2.0 * fr.area / lm : fr.area / lm) / c;
    for (int l = 0; l < W; ++l) {
      const int32_t e = e0 + l;
      b.internal_energy[e] += lane(die, l);
      if (hg) {
        double* st = b.elem_state + kStateSize * e;
        st[kStHgX] = lane(rx, l);
        st[kStHgY] = lane(ry, l);
        b.hourglass_energy[e] += lane(ehg, l);
      }
      double* f = b.force + 3 * kNpe * e;
      for (int a = 0; a < kNpe; ++a)
        for (int i = 0; i < 3; ++i)
          f[3 * a + i] = lane(fl[a][0], l) * lane(fr.e1[i], l) + lane(fl[a][1], l) * lane(fr.e2[i], l);
      b.stable_dt[e] = lane(sdt, l);
    }
  }

  /// sigma' = R sigma R^T for the in-plane components, R the rotation by theta (c = cos theta,
  /// sn = sin theta); the transverse pair (zx, yz) turns as a vector.
  static void rotate_in_plane(double* s, double c, double sn) {
    const double xx = s[0], yy = s[1], xy = s[3], yz = s[4], zx = s[5];
    s[0] = c * c * xx - 2.0 * c * sn * xy + sn * sn * yy;
    s[1] = sn * sn * xx + 2.0 * c * sn * xy + c * c * yy;
    s[3] = c * sn * (xx - yy) + (c * c - sn * sn) * xy;
    s[5] = c * zx - sn * yz;
    s[4] = sn * zx + c * yz;
  }

  int elform_;
  int ihq_;
  double qm_, rho_, youngs_, c0_;
  int32_t aopt_;
  bool stiffness_hg_ = false;
  bool update_thickness_ = false;  // *CONTROL_SHELL ISTUPD 1 (3)
  bool spin_correct_ = true;  // isotropic: stress follows the material spin (see top)
  bool packs_ = true;         // pass 1 in lane packs (false: WEFT_MEMBRANE_SCALAR=1)
  bool avx2_ = false;         // the packs in AVX2 (run_avx2)
  double t_section_[4] = {0, 0, 0, 0};
  double a_vector_[3] = {1, 0, 0};
};

}  // namespace

WEFT_PLUGIN("shell_membrane", "1.0.0", reg) { reg.element<ShellMembrane>("shell_membrane"); }
