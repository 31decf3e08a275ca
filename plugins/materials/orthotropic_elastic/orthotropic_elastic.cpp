/// *MAT_ORTHOTROPIC_ELASTIC (*MAT_002) for membranes and shells (plane stress only): the fabric
/// membrane outside the woven patch (PHYSICS.md section 1.2). Hypoelastic: the strain increment
/// is rotated from the element frame into the material frame (a, b, c = shell normal) by the
/// material angle, multiplied by the plane-stress orthotropic stiffness, and the stress increment
/// is rotated back, so stress is stored in the element's corotational frame.
/// LS-DYNA Theory Manual, Material Model 2: compliance with nu_ab / E_a = nu_ba / E_b.
///
/// weft extension (card 5, not in LS-DYNA's *MAT_002; a deck with it does not run in LS-DYNA):
/// a de-crimping fibre response along a and b (woven fabric straightens its yarns before they
/// stretch; the study's remark at the end of section 2.3). EPCA > 0 makes the a-direction
/// stress a function of the total fibre strain e_a (summed from the rotated increments):
///   sigma_a(e) = RLOA EA e                        for e <= EPCA (compression included)
///   sigma_a(e) = RLOA EA EPCA + EA (e - EPCA)     for e >  EPCA
/// (bilinear, a kink at EPCA, continuous stress), likewise b with EPCB, RLOB, EB. It derives
/// from the potential W(e) = integral of sigma_a de, so whatever the path the work done is
/// W(e_end) - W(e_start): elastic work comes back on unloading. The update adds
/// sigma(e_new) - sigma(e_old) to the old stress (so initial stresses are kept, as the linear
/// law keeps them). PRBA must be 0 then (the fibre laws are uncoupled); shear as the linear law.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "../common/material_math.h"
#include "weft/plugin.h"

namespace {

using weft::matmath::PlaneRotation;

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

/// Plane-stress stiffness in the material frame from the deck's constants. LS-DYNA's PRBA is
/// nu_ba (the contraction along a under stress along b: eps_a = -nu_ba sigma_b / E_b), so the
/// major ratio is nu_ab = PRBA * EA / EB by symmetry of the compliance.
struct PlaneOrtho {
  double q11 = 0.0, q22 = 0.0, q12 = 0.0, q66 = 0.0;
  double det_factor = 0.0;  ///< 1 - nu_ab nu_ba: the stiffness is positive definite iff > 0

  PlaneOrtho(double ea, double eb, double prba, double gab) {
    const double nu_ab = prba * ea / eb;
    det_factor = 1.0 - nu_ab * prba;
    q11 = ea / det_factor;
    q22 = eb / det_factor;
    q12 = prba * ea / det_factor;  // = nu_ab EB / (1 - nu_ab nu_ba)
    q66 = gab;
  }
};

class OrthotropicElastic final : public weft::Material {
 public:
  static std::string summary() {
    return "*MAT_ORTHOTROPIC_ELASTIC (*MAT_002): orthotropic linear elastic membrane/shell "
           "(plane stress only; AOPT 0 or 2)";
  }
  static weft::MaterialKeyword keyword() {
    weft::MaterialKeyword k;
    k.keyword = "*MAT_ORTHOTROPIC_ELASTIC";
    k.aliases = {"*MAT_002"};
    k.cards = {{"MID", "RO", "EA", "EB", "EC", "PRBA", "PRCA", "PRCB"},
               {"GAB", "GBC", "GCA", "AOPT", "G", "SIGF", "-", "-"},
               {"XP", "YP", "ZP", "A1", "A2", "A3", "MACF", "IHIS"},
               {"V1", "V2", "V3", "D1", "D2", "D3", "BETA", "REF"},
               // weft extension: de-crimping fibre response (see the file comment).
               {"EPCA", "EPCB", "RLOA", "RLOB", "-", "-", "-", "-"}};
    // Cards 3 and 4 only matter for AOPT > 0 or a material angle; LS-DYNA still expects them,
    // but a membrane deck with AOPT 0 and BETA 0 is complete without them.
    k.required_cards = 2;
    return k;
  }
  static weft::ParamSpec params() {
    const double inf = INFINITY;
    weft::ParamSpec s;
    s.add("RO", "mass density", "density", 0.0, inf, 0.0, true, false, true);
    s.add("EA", "Young's modulus along the material a axis", "stress", 0.0, inf, 0.0, true,
          false, true);
    s.add("EB", "Young's modulus along the material b axis", "stress", 0.0, inf, 0.0, true,
          false, true);
    s.add("EC", "Young's modulus along c (shell normal); 0 = no thickness change", "stress", 0.0,
          inf, 0.0);
    s.add("PRBA", "Poisson's ratio nu_ba (eps_a = -nu_ba sigma_b / EB)", "ratio", -inf, inf, 0.0);
    s.add("PRCA", "Poisson's ratio nu_ca (thickness strain under sigma_a, with EC)", "ratio",
          -inf, inf, 0.0);
    s.add("PRCB", "Poisson's ratio nu_cb (thickness strain under sigma_b, with EC)", "ratio",
          -inf, inf, 0.0);
    s.add("GAB", "in-plane shear modulus G_ab", "stress", 0.0, inf, 0.0, true, false, true);
    s.add("GBC", "transverse shear modulus G_bc; 0 = GAB", "stress", 0.0, inf, 0.0);
    s.add("GCA", "transverse shear modulus G_ca; 0 = GAB", "stress", 0.0, inf, 0.0);
    s.add("AOPT", "material axes option: 0 element edge 1-2 + BETA, 2 global vector A1 A2 A3",
          "flag", -inf, inf, 0.0);
    s.add("G", "shear modulus for frequency-independent damping (not implemented: 0)", "stress",
          0.0, inf, 0.0);
    s.add("SIGF", "limit stress for frequency-independent damping (not implemented: 0)",
          "stress", 0.0, inf, 0.0);
    s.add("XP", "point for AOPT 1/4 (read, unused)", "length", -inf, inf, 0.0);
    s.add("YP", "point for AOPT 1/4 (read, unused)", "length", -inf, inf, 0.0);
    s.add("ZP", "point for AOPT 1/4 (read, unused)", "length", -inf, inf, 0.0);
    s.add("A1", "a-axis vector x component (AOPT 2)", "length", -inf, inf, 0.0);
    s.add("A2", "a-axis vector y component (AOPT 2)", "length", -inf, inf, 0.0);
    s.add("A3", "a-axis vector z component (AOPT 2)", "length", -inf, inf, 0.0);
    s.add("MACF", "material axes change flag (only 1 = no change)", "flag", 0.0, 4.0, 1.0);
    s.add("IHIS", "history initialisation flag (read, unused)", "flag", -inf, inf, 0.0);
    s.add("V1", "vector for AOPT 3 (read, unused)", "length", -inf, inf, 0.0);
    s.add("V2", "vector for AOPT 3 (read, unused)", "length", -inf, inf, 0.0);
    s.add("V3", "vector for AOPT 3 (read, unused)", "length", -inf, inf, 0.0);
    s.add("D1", "d vector for AOPT 2 (unused by shells: a is projected onto the plane)",
          "length", -inf, inf, 0.0);
    s.add("D2", "d vector for AOPT 2 (unused by shells)", "length", -inf, inf, 0.0);
    s.add("D3", "d vector for AOPT 2 (unused by shells)", "length", -inf, inf, 0.0);
    s.add("BETA", "material angle for AOPT 0, added to the element's angle", "degree", -inf, inf,
          0.0);
    s.add("REF", "use reference geometry for the axes (only 0)", "flag", 0.0, 0.0, 0.0);
    s.add("EPCA",
          "weft extension: de-crimping strain along a (EA applies beyond it, RLOA EA below; "
          "0 = linear)",
          "ratio", 0.0, inf, 0.0);
    s.add("EPCB", "weft extension: de-crimping strain along b (0 = linear)", "ratio", 0.0, inf,
          0.0);
    s.add("RLOA", "weft extension: stiffness below EPCA / EA, in (0, 1] (needs EPCA > 0)",
          "ratio", 0.0, 1.0, 0.0);
    s.add("RLOB", "weft extension: stiffness below EPCB / EB, in (0, 1] (needs EPCB > 0)",
          "ratio", 0.0, 1.0, 0.0);
    return s;
  }

  static std::vector<std::string> check(const weft::Params& p) {
    std::vector<std::string> e;
    const double aopt = p.get("AOPT");
    if (aopt != 0.0 && aopt != 2.0)
      e.push_back(fmt("AOPT = %g not supported (weft implements AOPT 0 and 2)", aopt));
    if (aopt == 2.0) {
      const double a2 = p.get("A1") * p.get("A1") + p.get("A2") * p.get("A2") +
                        p.get("A3") * p.get("A3");
      if (!(a2 > 0.0)) e.push_back("AOPT = 2 needs a nonzero vector A1 A2 A3");
    }
    const double ea = p.get("EA"), eb = p.get("EB"), prba = p.get("PRBA");
    if (ea > 0.0 && eb > 0.0) {
      const PlaneOrtho q(ea, eb, prba, p.get("GAB"));
      if (!(q.det_factor > 0.0))
        e.push_back(fmt("PRBA = %g with EA/EB = %g: plane-stress stiffness not positive definite "
                        "(need PRBA^2 EA/EB < 1)",
                        prba, ea / eb));
    }
    // The de-crimping extension: both fields of a direction or neither.
    const char* dir[2] = {"a", "b"};
    const char* eps[2] = {"EPCA", "EPCB"};
    const char* rlo[2] = {"RLOA", "RLOB"};
    bool decrimp = false;
    for (int k = 0; k < 2; ++k) {
      const double ep = p.get(eps[k]), rl = p.get(rlo[k]);
      if (ep > 0.0) {
        decrimp = true;
        if (!(rl > 0.0))
          e.push_back(std::string(eps[k]) + " > 0 needs " + rlo[k] + " in (0, 1] (the " +
                      dir[k] + "-direction stiffness below the de-crimping strain / E" +
                      (k ? "B" : "A") + ")");
      } else if (rl != 0.0) {
        e.push_back(fmt((std::string(rlo[k]) + " = %g without " + eps[k] +
                         " > 0: a low stiffness needs a de-crimping strain (or leave it 0)")
                            .c_str(),
                        rl));
      }
    }
    if (decrimp && prba != 0.0)
      e.push_back(fmt("PRBA = %g with the de-crimping extension (EPCA/EPCB): the fibre laws are "
                      "uncoupled, PRBA must be 0",
                      prba));
    if (p.get("G") != 0.0 || p.get("SIGF") != 0.0)
      e.push_back("G, SIGF: frequency-independent damping is not implemented (leave them 0)");
    const double macf = p.get("MACF");
    if (macf != 0.0 && macf != 1.0)
      e.push_back(fmt("MACF = %g not supported (only 1: no axes change)", macf));
    return e;
  }

  explicit OrthotropicElastic(const weft::Params& p)
      : rho_(p.get("RO")),
        ea_(p.get("EA")),
        eb_(p.get("EB")),
        ec_(p.get("EC")),
        prca_(p.get("PRCA")),
        prcb_(p.get("PRCB")),
        gab_(p.get("GAB")),
        gbc_(p.get("GBC") > 0.0 ? p.get("GBC") : p.get("GAB")),
        gca_(p.get("GCA") > 0.0 ? p.get("GCA") : p.get("GAB")),
        aopt_(static_cast<int32_t>(p.get("AOPT"))),
        beta_(aopt_ == 0 ? p.get("BETA") * std::numbers::pi / 180.0 : 0.0),
        q_(ea_, eb_, p.get("PRBA"), gab_) {
    fib_[0] = {ea_, p.get("EPCA"), p.get("RLOA")};
    fib_[1] = {eb_, p.get("EPCB"), p.get("RLOB")};
    decrimp_ = fib_[0].eps_c > 0.0 || fib_[1].eps_c > 0.0;
    a_[0] = p.get("A1");
    a_[1] = p.get("A2");
    a_[2] = p.get("A3");
    const double emax = ea_ > eb_ ? ea_ : eb_;
    // Plate wave speed along the stiffer axis, Q_max / rho = E_max / (rho (1 - nu_ab nu_ba));
    // the shear wave sqrt(GAB / rho) only wins for an unusually stiff GAB.
    sound_speed_ = std::sqrt(std::fmax(emax / q_.det_factor, gab_) / rho_);
  }

  weft::MaterialInfo info() const override {
    weft::MaterialInfo m;
    m.density = rho_;
    m.youngs = ea_ > eb_ ? ea_ : eb_;
    // Representative values for contact stiffness and hourglass control only.
    const double nu_ab = q_.q12 / q_.q22;
    m.poisson = ea_ >= eb_ ? nu_ab : q_.q12 / q_.q11;
    m.shear = gab_;
    m.bulk = m.youngs / (3.0 * (1.0 - 2.0 * std::fmin(m.poisson, 0.45)));
    // De-crimping: the total fibre strains along a and b (material frame) are history.
    m.state_size = decrimp_ ? 2 : 0;
    if (decrimp_) m.state_names = {"fibre_strain_a", "fibre_strain_b"};
    m.aopt = aopt_;
    m.a_vector[0] = a_[0];
    m.a_vector[1] = a_[1];
    m.a_vector[2] = a_[2];
    return m;
  }

  bool supports(weft::StressMode m) const override {
    return m == weft::StressMode::plane_stress;
  }

  weft::Status update(weft::MaterialBatch& b) const override {
    if (b.mode != weft::StressMode::plane_stress) {
      b.bad_index = 0;  // the core checks supports() at setup; this is a guard, not a path
      return weft::Status::failed;
    }
    for (int32_t i = 0; i < b.n; ++i) {
      double* de = b.deps + 6 * i;
      const double* so = b.sig_old + 6 * i;
      double* sn = b.sig_new + 6 * i;
      b.sound_speed[i] = sound_speed_;
      if (!weft::matmath::point_alive(b.alive, i)) {
        weft::matmath::zero6(sn);
        de[2] = 0.0;
        continue;
      }
      const double theta = (b.material_angle ? b.material_angle[i] : 0.0) + beta_;
      const PlaneRotation r(theta);
      double dm[6], ds[6], dse[6];
      r.strain_to_material(de, dm);
      if (decrimp_) {
        // Stress from the total fibre strain (path-independent: sigma = dW/de per fibre).
        double* e = b.state + 2 * i;
        for (int k = 0; k < 2; ++k) {
          const double e_new = e[k] + dm[k];
          ds[k] = fib_[k].stress(e_new) - fib_[k].stress(e[k]);
          e[k] = e_new;
        }
      } else {
        ds[0] = q_.q11 * dm[0] + q_.q12 * dm[1];
        ds[1] = q_.q12 * dm[0] + q_.q22 * dm[1];
      }
      ds[2] = 0.0;
      ds[3] = q_.q66 * dm[3];
      ds[4] = gbc_ * dm[4];
      ds[5] = gca_ * dm[5];
      // Thickness strain from the 3-D compliance row of c: eps_c = -(nu_ca s_a + nu_cb s_b)/EC.
      de[2] = ec_ > 0.0 ? -(prca_ * ds[0] + prcb_ * ds[1]) / ec_ : 0.0;
      r.stress_to_element(ds, dse);
      for (int k = 0; k < 6; ++k) sn[k] = so[k] + dse[k];
      sn[2] = 0.0;
      if (!weft::matmath::finite6(sn)) {
        b.bad_index = i;
        return weft::Status::failed;
      }
    }
    return weft::Status::ok;
  }

 private:
  double rho_, ea_, eb_, ec_, prca_, prcb_, gab_, gbc_, gca_;
  int32_t aopt_;
  double beta_;  ///< [rad], AOPT 0 only
  PlaneOrtho q_;
  /// Fibre law along one material axis (weft's de-crimping extension; eps_c 0 = linear E).
  struct Fibre {
    double e_full = 0.0, eps_c = 0.0, r_low = 0.0;
    double stress(double e) const {
      if (!(eps_c > 0.0)) return e_full * e;
      const double lo = r_low * e_full;
      return e <= eps_c ? lo * e : lo * eps_c + e_full * (e - eps_c);
    }
  };
  Fibre fib_[2];
  bool decrimp_ = false;
  double a_[3] = {1.0, 0.0, 0.0};
  double sound_speed_ = 0.0;
};

}  // namespace

WEFT_PLUGIN("orthotropic_elastic", "1.0.0", reg) {
  reg.material<OrthotropicElastic>("orthotropic_elastic");
}
