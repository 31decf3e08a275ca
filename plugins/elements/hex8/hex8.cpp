/// hex8: *SECTION_SOLID ELFORM 1, the constant-stress one-point hexahedron, and ELFORM 2, the
/// selectively reduced (S/R) 8-point hexahedron.
///
/// ELFORM 1 (and 0).
/// Gradient operator: the uniform-strain (mean) gradient of Flanagan & Belytschko (1981), "A
/// uniform strain hexahedron and quadrilateral with orthogonal hourglass control", IJNME 17,
/// eq. (79): B_a = (1/V) dV/dx_a, which is exact for the trilinear hexahedron and passes the
/// patch test on any shape. Stress is kept in the global frame and rotated by the spin with the
/// Hughes-Winget (1980) increment rotation before the material call. Hourglass control follows
/// Flanagan-Belytschko (gamma vectors orthogonal to every linear field), viscous (IHQ 1-3) or
/// stiffness (IHQ 4-5), or (IHQ 6) an assumed-strain stiffness in the spirit of Belytschko &
/// Bindeman (1993), "Assumed strain stabilization of the eight node hexahedral element", CMAME
/// 105: the hourglass strains of modes 1-3 are read as the curvatures of three plates (normal
/// to grad xi, grad eta, grad zeta), only their in-plane strains are kept (no parasitic
/// transverse shear) and they carry plane stress with the elastic moduli, so pure bending and
/// twisting of a rectangular element are exact for any Poisson ratio and nothing locks as nu ->
/// 1/2; mode 4 carries a uniaxial strain (derivation and constants: assumed_strain_increment()).
/// Bulk viscosity and the stable step follow the LS-DYNA theory manual (sections "Artificial
/// bulk viscosity" and "Time step control", solid elements).
///
/// ELFORM 2: selectively reduced 8-point hexahedron (the mean-dilatation B-bar of Hughes 1980,
/// "Generalization of selective integration procedures to anisotropic and nonlinear media",
/// IJNME 15, in its rate form). At each of the 2x2x2 Gauss points g (xi = +-1/sqrt 3, weight 1)
/// the velocity gradient L_g = sum_a v_a (x) dN_a/dx(g) on the mid-step geometry is taken, and
/// its volumetric part is replaced by the element's mean one: D_g* = D_g - tr(D_g)/3 I +
/// tr(D)_bar/3 I, tr(D)_bar = sum_g tr(D_g) J_g / V (= (dV/dt)/V exactly, the ELFORM 1 rate),
/// so the material's return sees a uniform volumetric rate. Each point keeps its own stress
/// and material history (element-owned state), rotated with its own Hughes-Winget increment,
/// and the 8 points of an element go through the material as one batch of 8. Forces are the
/// B-bar ones at x^n: f_a = sum_g (dev sigma_g + p_bar I - q I) . dN_a/dx(g) J_g, p_bar the
/// J-weighted mean of tr(sigma_g)/3 (equal to sum_g Bbar_a^T sigma_g J_g). The fully integrated
/// deviatoric part has no zero-energy mode, so there is no hourglass control (IHQ, QM are
/// ignored). Mass, bulk viscosity (from tr(D)_bar) and the stable step are those of ELFORM 1.
/// Every Gauss point's Jacobian must stay positive (mid-step and x^n). The element's stress
/// and material state (what output, glstat/matsum and eps_p read) are the J-weighted volume
/// averages of the points' values (eps_p: the volume mean, not the maximum).
/// Status: verified at small strain (patch test, all 12 hourglass modes stiff, bending against
/// its closed form, rigid rotation, MAT_003 against ELFORM 1) and at large strain: a skewed
/// parallelepiped compressed to 35 % height, sheared (gamma 0.8) and turned 60 degrees agrees
/// with ELFORM 1 to round-off (1e-13; no kinematic, rotation, B-bar, state-offset or batch
/// layout error), and a copper column impact (3 x 3 x 12, 200 m/s, eps_p 1.2) agrees with
/// ELFORM 1 at QM 0.001 to 1.7 % in impact-face spread and 0.1 % in shortening. It is softer
/// than ELFORM 1 with the usual stiffness hourglass control (IHQ 4, QM 0.05), because that
/// control resists the non-uniform plastic flow of the impact end with elastic moduli; ELFORM
/// 2 has only the plastic tangent there. On the Taylor bar deck ELFORM 2 therefore follows
/// ELFORM 1 at QM 0.01/0.001 (not 0.05): the axis elements at the wall flatten to about 1/16
/// of their height (eps_p 3.2), and at TSSFAC 0.9 they go unstable (a growing cycle-to-cycle
/// oscillation through the thickness) and inverted at 54.5 us, as ELFORM 1 at QM 0.001 inverted
/// at 63 us, while TSSFAC 0.45 completed: that oscillation is the period-two thickness mode
/// of the flattened cells, whose critical step the bulk viscosity (length V^(1/3), far above
/// the thickness) lowers; with stable_step() counting that damping it completes at TSSFAC 0.9
/// (24138 cycles, energy ratio 0.999). That part is the coarse mesh at the frictionless
/// wall. NOT explained: the lead-plate example with ELFORM 2 inverts a bullet-nose element at
/// 3.55 us (cycle 50) while ELFORM 1 runs on; a guess to check is that a contact-loaded nose
/// element loses a Gauss-point Jacobian while its whole volume stays positive. describe()
/// warns in every run that uses ELFORM 2.
///
/// Time centring: at cycle n the core gives x^n, v^{n-1/2} and dt^{n-1/2}. The strain rate and
/// spin are evaluated on the mid-step geometry x^{n-1/2} = x^n - dt/2 v, which makes the strain
/// increment of a rigid rotation exactly zero and the Hughes-Winget rotation exactly the rigid
/// rotation (Cayley transform). Forces are B^T sigma at x^n.
///
/// Packs: ELFORM 1's strain pass runs over packs of kLanes elements side by side (hex8_pack.h:
/// the same template code as one element, lane by lane, so the bits are those of one element
/// at a time).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "hex8_pack.h"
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

// x86-64 with GCC or Clang: ELFORM 1's kernel also compiled for AVX2, picked at run time
// (Hex8::forces_avx2()).
#if defined(__x86_64__) && defined(__GNUC__)
#define WEFT_HEX8_AVX2 1
#else
#define WEFT_HEX8_AVX2 0
#endif

constexpr int kNpe = 8;
/// Elements per pack of the ELFORM 1 kernel (hex8_pack.h).
constexpr int kLanes = 4;

/// Node relabelings that are rotations of the reference cube taking node 0 to node a (LS-DYNA
/// numbering: 0-3 bottom face, 4-7 top face). The volume derivative formula is written for
/// node 0; a rotation of the labels keeps the volume, so it gives dV/dx_a for every node.
/// (Generated from the 12 proper rotations of the cube; checked against 2x2x2 Gauss.)
constexpr int kPerm[8][8] = {
    {0, 1, 2, 3, 4, 5, 6, 7}, {1, 0, 4, 5, 2, 3, 7, 6}, {2, 3, 0, 1, 6, 7, 4, 5},
    {3, 2, 6, 7, 0, 1, 5, 4}, {4, 5, 1, 0, 7, 6, 2, 3}, {5, 4, 7, 6, 1, 0, 3, 2},
    {6, 7, 3, 2, 5, 4, 0, 1}, {7, 6, 5, 4, 3, 2, 1, 0}};

/// Hourglass base vectors eta*zeta, zeta*xi, xi*eta, xi*eta*zeta at the nodes
/// (Flanagan-Belytschko 1981 eq. 61; LS-DYNA theory manual, hourglass control table).
constexpr double kGamma[4][8] = {{1, 1, -1, -1, -1, -1, 1, 1},
                                 {1, -1, -1, 1, -1, 1, 1, -1},
                                 {1, -1, 1, -1, 1, -1, 1, -1},
                                 {-1, 1, -1, 1, 1, -1, 1, -1}};

/// Natural coordinates xi, eta, zeta of the nodes (the kGamma rows are their products).
constexpr double kNat[3][8] = {{-1, 1, 1, -1, -1, 1, 1, -1},
                               {-1, -1, 1, 1, -1, -1, 1, 1},
                               {-1, -1, -1, -1, 1, 1, 1, 1}};

constexpr int kFaces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                              {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

// Element state layout (doubles per element).
constexpr int kStHg = 0;        // 12 hourglass stiffness forces Q[i*4 + mode], global frame
constexpr int kStV0 = 12;       // initial volume
constexpr int kStV = 13;        // current volume
constexpr int kStRelV = 14;     // relative volume V/V0
constexpr int kStQ = 15;        // bulk viscosity pressure of the previous cycle
constexpr int kStateSize = 16;

// Scratch: field-major arrays for the material batch, then per-element geometry kept from the
// strain pass for the force pass.
constexpr int kScRot = 0;       // 9: Hughes-Winget rotation of this step (row-major)
constexpr int kScTrD = 9;       // trace of D at mid-step [1/time]
constexpr int kScVh = 10;       // mid-step volume
constexpr int kScVn = 11;       // volume at x^n
constexpr int kScB = 12;        // 24: dV/dx_a at x^n, component-major b[i*8 + a]
constexpr int kScGeo = 36;
// Then the x^n and v of every full pack as the strain pass gathered them, pack-major (48 packs
// a pack of elements: 48 doubles an element) at a 32-byte boundary (the 49th double an element
// is room for the alignment), for the force pass to read instead of gathering them again.
constexpr int kScXV = 49;
constexpr int kScratchSize = 6 + 6 + 1 + 1 + kScGeo + kScXV;  // deps, sig_old, c, alive fallback, geo, xv

// ELFORM 2 element state layout: the ELFORM 1 volume entries, then the 8 Gauss points'
// stresses (6 each, global frame) and material histories (state_size each).
constexpr int kSrV0 = 0;
constexpr int kSrV = 1;
constexpr int kSrRelV = 2;
constexpr int kSrQ = 3;
constexpr int kSrSig = 4;   // 48: sigma of point g at kSrSig + 6 g
constexpr int kSrMat = 52;  // 8 * state_size: history of point g at kSrMat + g * state_size

// ELFORM 2 scratch, per element (element-major, stride kSrScratch).
constexpr int kSrDeps = 0;     // 48: B-bar strain increments of the 8 points
constexpr int kSrSigOld = 48;  // 48: rotated old stresses
constexpr int kSrSnd = 96;     // 8: sound speeds
constexpr int kSrVh = 104;     // 8: mid-step point volumes J_g (weight 1)
constexpr int kSrTrD = 112;    // mean volumetric rate tr(D)_bar [1/time]
constexpr int kSrVhSum = 113;  // mid-step volume
constexpr int kSrScratch = 114;

constexpr int kNgp = 8;

/// dN_a/dxi_j at Gauss point g, kDN[g][j][a]; point g sits at (xi_g, eta_g, zeta_g) / sqrt 3 of
/// node g, weight 1.
struct GaussTable {
  double dn[kNgp][3][8];
  GaussTable() {
    const double r = 1.0 / std::sqrt(3.0);
    for (int g = 0; g < kNgp; ++g)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 8; ++a) {
          double v = kNat[j][a] / 8.0;
          for (int k = 0; k < 3; ++k)
            if (k != j) v *= 1.0 + kNat[k][a] * kNat[k][g] * r;
          dn[g][j][a] = v;
        }
  }
};
const GaussTable& gauss() {
  static const GaussTable t;
  return t;
}

/// Spatial gradient of the shape functions at Gauss point g of the element with coordinates x
/// (component-major), dndx[i*8 + a] = dN_a/dx_i; returns det J (the point's volume, weight 1).
/// With dndx == nullptr only det J is computed.
inline double gp_gradient(const double* x, int g, double* dndx) {
  const auto& dn = gauss().dn[g];
  double jm[3][3];  // J_ij = dx_i / dxi_j
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int a = 0; a < 8; ++a) s += x[i * 8 + a] * dn[j][a];
      jm[i][j] = s;
    }
  const double c00 = jm[1][1] * jm[2][2] - jm[1][2] * jm[2][1];
  const double c01 = jm[1][2] * jm[2][0] - jm[1][0] * jm[2][2];
  const double c02 = jm[1][0] * jm[2][1] - jm[1][1] * jm[2][0];
  const double det = jm[0][0] * c00 + jm[0][1] * c01 + jm[0][2] * c02;
  if (!dndx || !(det > 0.0)) return det;
  // inv[j][i] = d xi_j / d x_i
  double inv[3][3];
  inv[0][0] = c00 / det;
  inv[1][0] = c01 / det;
  inv[2][0] = c02 / det;
  inv[0][1] = (jm[0][2] * jm[2][1] - jm[0][1] * jm[2][2]) / det;
  inv[1][1] = (jm[0][0] * jm[2][2] - jm[0][2] * jm[2][0]) / det;
  inv[2][1] = (jm[0][1] * jm[2][0] - jm[0][0] * jm[2][1]) / det;
  inv[0][2] = (jm[0][1] * jm[1][2] - jm[0][2] * jm[1][1]) / det;
  inv[1][2] = (jm[0][2] * jm[1][0] - jm[0][0] * jm[1][2]) / det;
  inv[2][2] = (jm[0][0] * jm[1][1] - jm[0][1] * jm[1][0]) / det;
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      dndx[i * 8 + a] = dn[0][a] * inv[0][i] + dn[1][a] * inv[1][i] + dn[2][a] * inv[2][i];
  return det;
}

/// Hughes-Winget rotation Q = (I - A)^-1 (I + A), A = W dt/2, of the velocity gradient l, in
/// closed form Q = I + 2 (A + A^2) / (1 + |w|^2) with w the axial vector of A; returns
/// Q sig Q^T in Voigt form.
template <class T>
inline void hughes_winget(const T (&l)[3][3], double dt, const T* sig, T* q, T* out) {
  T am[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) am[i][j] = 0.25 * dt * (l[i][j] - l[j][i]);
  const T w2 = am[0][1] * am[0][1] + am[0][2] * am[0][2] + am[1][2] * am[1][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T a2 = 0.0;
      for (int k = 0; k < 3; ++k) a2 += am[i][k] * am[k][j];
      q[3 * i + j] = (i == j ? 1.0 : 0.0) + 2.0 * (am[i][j] + a2) / (1.0 + w2);
    }
  const T s[3][3] = {{sig[0], sig[3], sig[5]}, {sig[3], sig[1], sig[4]},
                     {sig[5], sig[4], sig[2]}};
  T qs[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T acc = 0.0;
      for (int k = 0; k < 3; ++k) acc += q[3 * i + k] * s[k][j];
      qs[i][j] = acc;
    }
  T r[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T acc = 0.0;
      for (int k = 0; k < 3; ++k) acc += qs[i][k] * q[3 * j + k];
      r[i][j] = acc;
    }
  out[0] = r[0][0]; out[1] = r[1][1]; out[2] = r[2][2];
  out[3] = 0.5 * (r[0][1] + r[1][0]);
  out[4] = 0.5 * (r[1][2] + r[2][1]);
  out[5] = 0.5 * (r[2][0] + r[0][2]);
}

/// dV/dx_a of the 8 nodes for one coordinate component, written for node 0 (Flanagan-Belytschko
/// 1981 eq. 79) and turned to node a by the relabeling kPerm[a], with y, z the two other
/// components in cyclic order. The 8 nodes are computed side by side (a lane loop the compiler
/// vectorises; the division by 12 in a loop of its own), each with the operations of the
/// one-node form in the same order, so the values are the same to the bit (25 % less time
/// than one node at a time).
template <class T>
inline void dvol8(const T* y, const T* z, T* out) {
  T t[kNpe];
  for (int a = 0; a < kNpe; ++a) {
    const int* p = kPerm[a];
    const T y2 = y[p[1]], y3 = y[p[2]], y4 = y[p[3]], y5 = y[p[4]], y6 = y[p[5]], y8 = y[p[7]];
    const T z2 = z[p[1]], z3 = z[p[2]], z4 = z[p[3]], z5 = z[p[4]], z6 = z[p[5]], z8 = z[p[7]];
    t[a] = y2 * ((z6 - z3) - (z4 - z5)) + y3 * (z2 - z4) + y4 * ((z3 - z8) - (z5 - z2)) +
           y5 * ((z8 - z6) - (z2 - z4)) + y6 * (z5 - z2) + y8 * (z4 - z5);
  }
  for (int a = 0; a < kNpe; ++a) out[a] = t[a] / 12.0;
}

/// x[i*8 + a] (component-major) -> b[i*8 + a] = dV/dx_{a,i}, returns the exact volume
/// (V = 1/3 sum x.dV/dx: the volume is homogeneous of degree 3 in the coordinates).
template <class T>
inline T volume_gradient(const T* x, T* b) {
  const T* X = x;
  const T* Y = x + 8;
  const T* Z = x + 16;
  dvol8(Y, Z, b);
  dvol8(Z, X, b + 8);
  dvol8(X, Y, b + 16);
  T v3 = 0.0;
  for (int a = 0; a < kNpe; ++a) v3 += b[a] * X[a] + b[8 + a] * Y[a] + b[16 + a] * Z[a];
  return v3 / 3.0;
}

/// Largest eigenvalue of a symmetric 3x3 matrix (trigonometric closed form).
inline double sym3_max_eig(const double (&a)[3][3]) {
  const double p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  const double q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
  if (p1 <= 1e-300) return std::max({a[0][0], a[1][1], a[2][2]});
  const double p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) +
                    (a[2][2] - q) * (a[2][2] - q) + 2.0 * p1;
  const double p = std::sqrt(p2 / 6.0);
  double b[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b[i][j] = (a[i][j] - (i == j ? q : 0.0)) / p;
  const double det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                     b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                     b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
  const double r = std::clamp(det / 2.0, -1.0, 1.0);
  return q + 2.0 * p * std::cos(std::acos(r) / 3.0);
}

/// Squared largest principal cosine between the range of the constant-stress patterns (the
/// three dV/dx_i vectors over the 8 nodes) and the range of the hourglass vectors gamma_m, in
/// closed form. The gamma_m are orthogonal to 1 and to the nodal coordinates x_j (FB81), so
/// (four of them, independent on a valid element) they span the orthogonal complement of L =
/// span{1, x, y, z}; hence cos^2 = 1 - (smallest squared principal cosine between the dV/dx and
/// L). The dV/dx are orthogonal to 1 (translation) and dV/dx_i . x_j = V delta_ij (Euler: V
/// changes by det(I + eps e_i e_j^T)), so with the centred coordinates X (8 x 3) and B the
/// dV/dx (8 x 3) those cosines are the eigenvalues of V^2 (B^T B)^-1 (X^T X)^-1, and
///   cos^2 = 1 - V^2 / lambda_max((X^T X)(B^T B)).
/// (Before: Gram-Schmidt of both sets, twice, and the eigenvalue of the 3 x 3 product of their
/// cross products; same value to round-off, a third of the stable step's cost.) If the gamma
/// were dependent (a degenerate shape) their range would be smaller than the complement of L
/// and this value an upper bound: a smaller, safe step.
// The sums X^T X, B^T B: coupling_sums() (a template, run over packs); the rest here.
inline double hourglass_coupling_cos2(const double (&sx)[3][3], const double (&sb)[3][3],
                                      double vn) {
  // lambda(X^T X B^T B) = lambda(L^T (B^T B) L) with X^T X = L L^T (Cholesky): a symmetric
  // matrix, whose eigenvalue is well conditioned where the product is far from normal.
  const double l00 = std::sqrt(sx[0][0]);
  const double l10 = sx[1][0] / l00, l20 = sx[2][0] / l00;
  const double l11 = std::sqrt(sx[1][1] - l10 * l10);
  const double l21 = (sx[2][1] - l20 * l10) / l11;
  const double l22 = std::sqrt(sx[2][2] - l20 * l20 - l21 * l21);
  if (!(l00 > 0.0) || !(l11 > 0.0) || !(l22 > 0.0)) return 1.0;
  const double lm[3][3] = {{l00, 0.0, 0.0}, {l10, l11, 0.0}, {l20, l21, l22}};
  double sl[3][3];  // (B^T B) L
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      sl[i][j] = sb[i][0] * lm[0][j] + sb[i][1] * lm[1][j] + sb[i][2] * lm[2][j];
  double m[3][3];  // L^T (B^T B) L
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = lm[0][i] * sl[0][j] + lm[1][i] * sl[1][j] + lm[2][i] * sl[2][j];
  const double lam = sym3_max_eig(m);
  if (!(lam > 0.0)) return 1.0;
  return std::clamp(1.0 - vn * vn / lam, 0.0, 1.0);
}

/// hourglass_coupling_cos2() (with sym3_max_eig()) for a pack of elements: lane by lane the
/// same operations in the same order, the square roots and divisions as packed instructions
/// (correctly rounded, so the bits of the scalar ones), acos and cos one lane at a time; the
/// branches of the scalar form become lane selects of values computed in every lane (a lane
/// whose value is not selected may compute NaN or inf there, never used).
template <int W>
inline weft_hex8::Pack<W> hourglass_coupling_cos2_pack(const weft_hex8::Pack<W> (&sx)[3][3],
                                                       const weft_hex8::Pack<W> (&sb)[3][3],
                                                       const weft_hex8::Pack<W>& vn) {
  using P = weft_hex8::Pack<W>;
  using weft_hex8::vsqrt;
  const P l00 = vsqrt(sx[0][0]);
  const P l10 = sx[1][0] / l00, l20 = sx[2][0] / l00;
  const P l11 = vsqrt(sx[1][1] - l10 * l10);
  const P l21 = (sx[2][1] - l20 * l10) / l11;
  const P l22 = vsqrt(sx[2][2] - l20 * l20 - l21 * l21);
  const P zero = 0.0;
  const P lm[3][3] = {{l00, zero, zero}, {l10, l11, zero}, {l20, l21, l22}};
  P sl[3][3];  // (B^T B) L
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      sl[i][j] = sb[i][0] * lm[0][j] + sb[i][1] * lm[1][j] + sb[i][2] * lm[2][j];
  P a[3][3];  // L^T (B^T B) L
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = lm[0][i] * sl[0][j] + lm[1][i] * sl[1][j] + lm[2][i] * sl[2][j];
  // sym3_max_eig(a)
  const P p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  const P q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
  const P p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) +
               (a[2][2] - q) * (a[2][2] - q) + 2.0 * p1;
  const P p = vsqrt(p2 / 6.0);
  P bm[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) bm[i][j] = (a[i][j] - (i == j ? q : zero)) / p;
  const P det = bm[0][0] * (bm[1][1] * bm[2][2] - bm[1][2] * bm[2][1]) -
                bm[0][1] * (bm[1][0] * bm[2][2] - bm[1][2] * bm[2][0]) +
                bm[0][2] * (bm[1][0] * bm[2][1] - bm[1][1] * bm[2][0]);
  const P half = det / 2.0;
  P cs;
  for (int l = 0; l < W; ++l) cs[l] = std::cos(std::acos(std::clamp(half[l], -1.0, 1.0)) / 3.0);
  const P lt = q + 2.0 * p * cs;
  const P v2 = vn * vn;
  P lam, out;
  for (int l = 0; l < W; ++l)
    lam[l] = p1[l] <= 1e-300 ? std::max({a[0][0][l], a[1][1][l], a[2][2][l]}) : lt[l];
  const P ratio = v2 / lam;
  for (int l = 0; l < W; ++l) {
    if (!(l00[l] > 0.0) || !(l11[l] > 0.0) || !(l22[l] > 0.0) || !(lam[l] > 0.0))
      out[l] = 1.0;
    else
      out[l] = std::clamp(1.0 - ratio[l], 0.0, 1.0);
  }
  return out;
}

/// lane-wise std::max (the same comparison: a unless a < b).
inline double vmax(double a, double b) { return std::max(a, b); }
template <int W>
inline weft_hex8::Pack<W> vmax(const weft_hex8::Pack<W>& a, const weft_hex8::Pack<W>& b) {
  weft_hex8::Pack<W> r;
  for (int l = 0; l < W; ++l) r.v[l] = std::max(a.v[l], b.v[l]);
  return r;
}

/// The sums over the 8 nodes the stable step needs (a template: one element or a pack), the
/// scalar rest in Hex8::stable_step_finish().
template <class T>
struct StepSums {
  T amax2;        // largest squared face-diagonal cross product (4 A^2) of the six faces
  T dots[4][4];   // gamma_m . gamma_k, k >= m (hourglass control only)
  T b2;           // |dV/dx|^2 (IHQ 4-5 stiffness, shared with the hourglass forces)
  T sx[3][3];     // X^T X of the centred coordinates (hourglass_coupling_cos2)
  T sb[3][3];     // B^T B of dV/dx
};

/// Lane l of a pack's sums.
template <class P>
inline StepSums<double> lane_sums(const StepSums<P>& s, int l) {
  using weft_hex8::lane;
  StepSums<double> r;
  r.amax2 = lane(s.amax2, l);
  r.b2 = lane(s.b2, l);
  for (int m = 0; m < 4; ++m)
    for (int k = 0; k < 4; ++k) r.dots[m][k] = lane(s.dots[m][k], l);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      r.sx[i][j] = lane(s.sx[i][j], l);
      r.sb[i][j] = lane(s.sb[i][j], l);
    }
  return r;
}

/// StepSums of the element(s) at x (component-major) with volume gradient bn; gam (the
/// hourglass vectors) nullptr: no hourglass control, only amax2. coupling false: sx, sb (only
/// the exact step's coupling cosine reads them) are left unset.
template <class T>
inline void step_sums(const T* x, const T* bn, const T (*gam)[8], StepSums<T>& out,
                      bool coupling = true) {
  // One square root for the six faces (in the finish): sqrt is monotone and correctly
  // rounded, so the root of the largest square is the largest root, to the bit.
  T amax2 = 0.0;
  for (const auto& f : kFaces) {
    T d1[3], d2[3];
    for (int i = 0; i < 3; ++i) {
      d1[i] = x[i * 8 + f[2]] - x[i * 8 + f[0]];
      d2[i] = x[i * 8 + f[3]] - x[i * 8 + f[1]];
    }
    const T cx = d1[1] * d2[2] - d1[2] * d2[1];
    const T cy = d1[2] * d2[0] - d1[0] * d2[2];
    const T cz = d1[0] * d2[1] - d1[1] * d2[0];
    amax2 = vmax(amax2, cx * cx + cy * cy + cz * cz);
  }
  out.amax2 = amax2;
  if (!gam) {
    out.b2 = T(0.0);  // unused without hourglass control; set so no caller reads an indeterminate value
    return;
  }
  for (int m = 0; m < 4; ++m)
    for (int k = 0; k < 4; ++k) out.dots[m][k] = 0.0;
  for (int a = 0; a < kNpe; ++a)  // the 10 sums side by side, each in node order
    for (int m = 0; m < 4; ++m)
      for (int k = m; k < 4; ++k) out.dots[m][k] += gam[m][a] * gam[k][a];
  T b2 = 0.0;
  for (int k = 0; k < 24; ++k) b2 += bn[k] * bn[k];
  out.b2 = b2;
  if (!coupling) return;
  T xc[3][8];
  for (int i = 0; i < 3; ++i) {
    T m = 0.0;
    for (int a = 0; a < kNpe; ++a) m += x[i * 8 + a];
    m /= 8.0;
    for (int a = 0; a < kNpe; ++a) xc[i][a] = x[i * 8 + a] - m;
  }
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      T dx = 0.0, db = 0.0;
      for (int a = 0; a < kNpe; ++a) {
        dx += xc[i][a] * xc[j][a];
        db += bn[i * 8 + a] * bn[j * 8 + a];
      }
      out.sx[i][j] = out.sx[j][i] = dx;
      out.sb[i][j] = out.sb[j][i] = db;
    }
}

/// P-wave modulus K + 4G/3 of the material (from E, nu when K, G are not given).
inline double p_modulus(const MaterialInfo& m) {
  double k = m.bulk, g = m.shear;
  if (k <= 0.0 && g <= 0.0 && m.youngs > 0.0) {
    k = m.youngs / (3.0 * (1.0 - 2.0 * std::min(m.poisson, 0.499999)));
    g = m.youngs / (2.0 * (1.0 + m.poisson));
  }
  return k + 4.0 * g / 3.0;
}

/// Elastic shear modulus and Lame lambda of the material (K, G when given, else E, nu). A
/// plastic law reports its elastic constants, so IHQ 6 uses the elastic moduli throughout.
inline void lame(const MaterialInfo& m, double& mu, double& lam) {
  if (m.bulk > 0.0 && m.shear > 0.0) {
    mu = m.shear;
    lam = m.bulk - 2.0 * m.shear / 3.0;
  } else if (m.youngs > 0.0) {
    const double nu = std::min(m.poisson, 0.499999);
    mu = m.youngs / (2.0 * (1.0 + nu));
    lam = m.youngs * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  } else {
    mu = 0.0;
    lam = 0.0;
  }
}

/// Nodal coordinates of one element, component-major (x[i * 8 + a]), from an interleaved array.
inline void gather(const int32_t* conn, const double* xs, double (&x)[24]) {
  for (int a = 0; a < kNpe; ++a)
    for (int i = 0; i < 3; ++i) x[i * 8 + a] = xs[3 * conn[a] + i];
}

/// Flanagan-Belytschko hourglass shape vectors gamma_m = Gamma_m - (Gamma_m . x_i / V) dV/dx_i
/// of the element at x (component-major) with volume gradient bn and volume vn.
// The 12 sums Gamma_m . x_i run side by side over the nodes (each in its own node order, so
// the values are those of one sum at a time).
template <class T>
inline void hourglass_vectors(const T* x, const T* bn, T vn, T (&gam)[4][8]) {
  T gx[4][3];
  for (int m = 0; m < 4; ++m)
    for (int i = 0; i < 3; ++i) gx[m][i] = 0.0;
  for (int a = 0; a < kNpe; ++a)
    for (int m = 0; m < 4; ++m)
      for (int i = 0; i < 3; ++i) gx[m][i] += kGamma[m][a] * x[i * 8 + a];
  for (int m = 0; m < 4; ++m)
    for (int i = 0; i < 3; ++i) gx[m][i] /= vn;
  for (int m = 0; m < 4; ++m)
    for (int a = 0; a < kNpe; ++a)
      gam[m][a] = kGamma[m][a] - gx[m][0] * bn[a] - gx[m][1] * bn[8 + a] - gx[m][2] * bn[16 + a];
}

/// Voigt (xx yy zz xy yz zx) -> symmetric 3x3, and back.
inline void voigt_to_mat(const double* s, double (&m)[3][3]) {
  m[0][0] = s[0]; m[1][1] = s[1]; m[2][2] = s[2];
  m[0][1] = m[1][0] = s[3];
  m[1][2] = m[2][1] = s[4];
  m[2][0] = m[0][2] = s[5];
}

class Hex8 final : public weft::Element {
 public:
  static std::string summary() {
    return "constant-stress 1-point hexahedron (Flanagan-Belytschko uniform gradient), "
           "hourglass control, bulk viscosity (ELFORM 1, 0); selectively reduced 8-point "
           "hexahedron, B-bar mean dilatation, no hourglass control (ELFORM 2)";
  }
  static std::string section_keyword() { return "*SECTION_SOLID"; }
  static std::vector<int32_t> elforms() { return {1, 0, 2}; }

  static weft::ParamSpec params() {
    weft::ParamSpec s;
    const double inf = std::numeric_limits<double>::infinity();
    s.add("ELFORM",
          "element formulation (1 = constant stress; 0 read as 1, old decks; 2 = selectively "
          "reduced 8-point, no hourglass control)",
          "-", 0, 2, 1);
    s.add("AET", "ambient element type (not used by hex8)", "-", 0, inf, 0);
    s.add("COHOFF", "cohesive offset (not used by hex8)", "-", -inf, inf, 0);
    s.add("GASKETT", "gasket thickness (not used by hex8)", "length", -inf, inf, 0);
    s.add("IHQ",
          "hourglass type: 0/1/2/3 viscous, 4/5 stiffness (Flanagan-Belytschko), 6 assumed-"
          "strain stiffness (Belytschko-Bindeman type, elastic moduli; QM = 1 for bending)",
          "-", 0, 10, 0);
    s.add("QM", "hourglass coefficient", "-", 0, inf, 0.1);
    s.add("IBQ", "bulk viscosity type (not used; Q1, Q2 always apply)", "-", -inf, inf, 0);
    s.add("Q1", "quadratic bulk viscosity coefficient", "-", 0, inf, 1.5);
    s.add("Q2", "linear bulk viscosity coefficient", "-", 0, inf, 0.06);
    s.add("QB", "bending hourglass coefficient (shells; not used by hex8)", "-", 0, inf, 0.1);
    s.add("QW", "warping hourglass coefficient (shells; not used by hex8)", "-", 0, inf, 0.1);
    return s;
  }

  static std::vector<std::string> check(const ElementConfig& c) {
    std::vector<std::string> errs;
    char buf[256];
    const double elform = c.section.get_or("ELFORM", 1);
    if (elform != 0 && elform != 1 && elform != 2) {
      std::snprintf(buf, sizeof buf,
                    "ELFORM = %g: hex8 runs ELFORM 1 (constant-stress hexahedron) and 2 "
                    "(selectively reduced 8-point hexahedron) only",
                    elform);
      errs.emplace_back(buf);
    }
    const double ihq = c.hourglass.get_or("IHQ", 1);
    if (ihq != std::floor(ihq) || ihq < 0 || ihq > 6) {
      std::snprintf(buf, sizeof buf,
                    "IHQ = %g: hourglass type not implemented by hex8; use IHQ = 1, 2, 3 "
                    "(viscous), 4, 5 (stiffness) or 6 (assumed-strain stiffness)",
                    ihq);
      errs.emplace_back(buf);
    }
    if (ihq == 6) {
      double mu = 0.0, lam = 0.0;
      lame(c.material, mu, lam);
      if (!(mu > 0.0) || !(lam + mu > 0.0))
        errs.emplace_back("IHQ = 6 needs the material's elastic shear modulus (G or E, nu)");
    }
    for (const char* f : {"QM", "Q1", "Q2"}) {
      const double v = c.hourglass.get_or(f, 0.0);
      if (!(v >= 0.0)) {
        std::snprintf(buf, sizeof buf, "%s = %g: must be >= 0", f, v);
        errs.emplace_back(buf);
      }
    }
    if (!(c.material.density > 0.0))
      errs.emplace_back("material density RO must be > 0 for hex8 (lumped mass rho*V/8)");
    if (!(p_modulus(c.material) > 0.0))
      errs.emplace_back("material has no stiffness (E/K/G): hex8 cannot form a stable step");
    return errs;
  }

  explicit Hex8(const ElementConfig& c)
      : elform_(static_cast<int>(c.section.get_or("ELFORM", 1))),
        ihq_(static_cast<int>(c.hourglass.get_or("IHQ", 1))),
        qm_(c.hourglass.get_or("QM", 0.1)),
        q1_(c.hourglass.get_or("Q1", 1.5)),
        q2_(c.hourglass.get_or("Q2", 0.06)),
        rho_(c.material.density),
        pmod_(p_modulus(c.material)),
        mstate_(std::max(0, c.material.state_size)),
        mnames_(c.material.state_names) {
    sr_ = elform_ == 2;
    if (ihq_ == 0) ihq_ = 1;  // LS-DYNA: IHQ 0 = default = 1
    stiffness_hg_ = ihq_ == 4 || ihq_ == 5 || ihq_ == 6;
    c0_ = rho_ > 0.0 ? std::sqrt(pmod_ / rho_) : 0.0;
    double lam = 0.0;
    lame(c.material, mu_, lam);
    lbar_ = lam + 2.0 * mu_ > 0.0 ? 2.0 * mu_ * lam / (lam + 2.0 * mu_) : 0.0;
    young_ = lam + mu_ > 0.0 ? mu_ * (3.0 * lam + 2.0 * mu_) / (lam + mu_) : 0.0;
#if WEFT_HEX8_AVX2
    // WEFT_HEX8_ISA=sse2 keeps the baseline code (to compare the two paths' results).
    __builtin_cpu_init();
    const char* isa = std::getenv("WEFT_HEX8_ISA");
    avx2_ = __builtin_cpu_supports("avx2") && !(isa && std::string(isa) == "sse2");
#endif
    if (const char* hook = std::getenv("WEFT_HEX8_STEP_BOUND")) {
      if (std::string(hook) == "lower") step_bound_hook_ = 1;
      if (std::string(hook) == "upper") step_bound_hook_ = 2;
    }
  }

  ElementTraits traits() const override {
    ElementTraits t;
    t.section_keyword = section_keyword();
    t.elforms = elforms();
    t.nodes_per_element = kNpe;
    t.is_shell = false;
    if (sr_) {
      // The material's state size comes with the ElementConfig the core creates the element
      // from (MaterialInfo::state_size), before it asks for the traits.
      t.state_size = kSrMat + kNgp * mstate_;
      t.scratch_size = kSrScratch;
      t.state_names = {"volume0", "volume", "relative_volume", "bulk_q"};
      for (int g = 0; g < kNgp; ++g)
        for (const char* c : {"xx", "yy", "zz", "xy", "yz", "zx"})
          t.state_names.push_back("gp" + std::to_string(g + 1) + "_sig_" + c);
      for (int g = 0; g < kNgp; ++g)
        for (int k = 0; k < mstate_; ++k) {
          std::string name = "gp";
          name += std::to_string(g + 1);
          name += '_';
          if (k < static_cast<int>(mnames_.size())) {
            name += mnames_[k];
          } else {
            name += 'h';
            name += std::to_string(k);
          }
          t.state_names.push_back(name);
        }
      return t;
    }
    t.state_size = kStateSize;
    t.scratch_size = kScratchSize;
    t.is_shell = false;
    for (int i = 0; i < 3; ++i)
      for (int m = 0; m < 4; ++m)
        t.state_names.push_back("hg_force_" + std::string(1, "xyz"[i]) + std::to_string(m + 1));
    t.state_names.push_back("volume0");
    t.state_names.push_back("volume");
    t.state_names.push_back("relative_volume");
    return t;
  }

  std::string describe() const override {
    char buf[800];
    if (sr_) {
      std::snprintf(buf, sizeof buf,
                    "ELFORM 2 read: selectively reduced 8-point hexahedron (2x2x2 Gauss "
                    "deviatoric, mean-dilatation B-bar pressure), Hughes-Winget stress rotation "
                    "per point; no hourglass control (none needed: IHQ %d, QM = %g ignored); "
                    "bulk viscosity Q1 = %g, Q2 = %g; element stress and eps_p output are the "
                    "volume means of the 8 points. Softer than ELFORM 1 with stiffness "
                    "hourglass control at a plastic impact end (no elastic hourglass term): very "
                    "flat elements there may need a smaller TSSFAC; the lead-plate example "
                    "inverts a contact-loaded element at 3.55 us with it (not explained yet)",
                    ihq_, qm_, q1_, q2_);
      return buf;
    }
    const char* hg = ihq_ == 6 ? "assumed-strain stiffness (Belytschko-Bindeman type: plate "
                                 "curvature strains of modes 1-3 in plane stress, uniaxial "
                                 "mode 4, elastic moduli, stored forces turned with the element)"
                     : stiffness_hg_ ? "Flanagan-Belytschko stiffness"
                                     : "Flanagan-Belytschko viscous";
    std::snprintf(buf, sizeof buf,
                  "ELFORM %d read: constant-stress 1-point hexahedron (Flanagan-Belytschko "
                  "uniform gradient), Hughes-Winget stress rotation; hourglass IHQ %d run as "
                  "%s, QM = %g; bulk viscosity Q1 = %g, Q2 = %g",
                  elform_, ihq_, hg, qm_, q1_, q2_);
    return buf;
  }

  Status init(ElementInitBlock& b) const override {
    if (sr_) return init_sr(b);
    for (int32_t e = 0; e < b.n; ++e) {
      double x[24], g[24];
      gather(b.conn + e * kNpe, b.x0, x);
      const double vol = volume_gradient(x, g);
      if (!(vol > 0.0)) {
        b.bad_index = e;
        return Status::inverted;
      }
      double* sig = b.stress + 6 * e;
      for (int k = 0; k < 6; ++k) sig[k] = b.initial_stress ? b.initial_stress[6 * e + k] : 0.0;
      double* st = b.elem_state + kStateSize * e;
      for (int k = 0; k < kStateSize; ++k) st[k] = 0.0;
      st[kStV0] = vol;
      st[kStV] = vol;
      st[kStRelV] = 1.0;
      for (int a = 0; a < kNpe; ++a) b.nodal_mass[e * kNpe + a] = rho_ * vol / 8.0;
      b.stable_dt[e] = stable_step(x, g, vol, c0_, 0.0);
    }
    return Status::ok;
  }

  Status internal_forces(ElementBlock& b) const override {
    if (sr_) return internal_forces_sr(b);
    // Pass 4 (the exact steps where needed) is a call of its own: inlined into the flattened
    // force kernel it grew that function past GCC's inlining limits and slowed the kernel by
    // about 10 % (Taylor bar with all-exact steps; bench/results/hexdt26.md).
#if WEFT_HEX8_AVX2
    if (avx2_) {
      const Status s = forces_avx2(*this, b);
      if (s == Status::ok && step_bounds_mode(b)) steps_avx2(*this, b);
      return s;
    }
#endif
    const Status s = internal_forces_e1(b);
    if (s == Status::ok && step_bounds_mode(b)) exact_steps_pass(b);
    return s;
  }

#if WEFT_HEX8_AVX2
  /// ELFORM 1's kernel with every call it makes inlined (flatten) and compiled for AVX2: the
  /// packs of 4 lanes become one 256-bit instruction instead of two 128-bit ones. The same
  /// operations in the same order, each IEEE-rounded (no FMA: "avx2" does not enable it, so
  /// nothing is contracted), the same library calls: the bits of the SSE2 code (checked on
  /// the Taylor bar against WEFT_HEX8_ISA=sse2).
  __attribute__((target("avx2"), flatten)) static Status forces_avx2(const Hex8& h,
                                                                      ElementBlock& b) {
    return h.internal_forces_e1(b);
  }
  /// exact_steps_pass() compiled for AVX2 in the same way.
  __attribute__((target("avx2"), flatten)) static void steps_avx2(const Hex8& h, ElementBlock& b) {
    h.exact_steps_pass(b);
  }
#endif

  /// Pass 4 of ELFORM 1 with step_min_only, after internal_forces_e1(): the exact steps where
  /// an element could set the block's minimum (exact_steps_where_needed()). Its scratch as
  /// internal_forces_e1() laid it out; sig_old is free now (pass 3 was its last reader): it
  /// holds the list of those elements.
  [[gnu::flatten]] void exact_steps_pass(ElementBlock& b) const {
    const int32_t n = b.n;
    double* deps = b.scratch;
    double* sig_old = deps + 6 * n;
    const double* snd = sig_old + 6 * n;
    double* fallback_alive = sig_old + 7 * n;
    const double* geo = fallback_alive + n;
    const uint8_t* alive = b.alive ? b.alive : reinterpret_cast<const uint8_t*>(fallback_alive);
    exact_steps_where_needed<kLanes>(b, alive, deps, snd, geo, reinterpret_cast<int32_t*>(sig_old));
  }

  [[gnu::flatten]] Status internal_forces_e1(ElementBlock& b) const {
    const int32_t n = b.n;
    const double dt = b.dt;
    double* deps = b.scratch;
    double* sig_old = deps + 6 * n;
    double* snd = sig_old + 6 * n;
    double* fallback_alive = snd + n;
    double* geo = fallback_alive + n;
    // The full packs' x^n and v (kScXV): a short block (n < kLanes) has no full pack.
    weft_hex8::Pack<kLanes>* xv = nullptr;
    if (n >= kLanes) {
      const auto at = reinterpret_cast<std::uintptr_t>(geo + kScGeo * n);
      xv = reinterpret_cast<weft_hex8::Pack<kLanes>*>((at + 31) & ~static_cast<std::uintptr_t>(31));
    }
    uint8_t* alive = b.alive;
    if (!alive) {
      alive = reinterpret_cast<uint8_t*>(fallback_alive);
      for (int32_t e = 0; e < n; ++e) alive[e] = 1;
    }

    // Pass 1: strain increment and rotated old stress, kLanes elements at a time. Writes
    // scratch only, so an inverted element leaves every persistent array as it was (and the
    // core may erode it and run the block again: *CONTROL_SOLID PSFAIL).
    for (int32_t e0 = 0; e0 < n; e0 += kLanes) {
      const Status ps = strain_pack<kLanes>(b, e0, std::min<int32_t>(kLanes, n - e0), alive, deps,
                                            sig_old, geo, xv);
      if (ps != Status::ok) return ps;
    }

    // Pass 2: the whole block through the material at once.
    MaterialBatch mb;
    mb.n = n;
    mb.mode = weft::StressMode::solid;
    mb.dt = dt;
    mb.deps = deps;
    mb.sig_old = sig_old;
    mb.sig_new = b.stress;
    mb.state = b.mat_state;
    mb.sound_speed = snd;
    mb.alive = alive;
    mb.material_angle = nullptr;
    const Status ms = b.material->update(mb);
    if (ms != Status::ok) {
      b.bad_index = mb.bad_index;
      return ms;
    }

    // Pass 3: forces, bulk viscosity, hourglass, energies, stable step, kLanes elements at a
    // time.
    for (int32_t e0 = 0; e0 < n; e0 += kLanes)
      force_pack<kLanes>(b, e0, std::min<int32_t>(kLanes, n - e0), alive, deps, sig_old, snd, geo,
                         xv);
    // Pass 4 (step_min_only): exact_steps_pass(), called by internal_forces().
    return Status::ok;
  }

  /// The nodal coordinates and velocities of the elements e0 .. e0 + m - 1 into lanes 0 .. m - 1
  /// of the pack (coordinate i of node a at i * 8 + a); the spare lanes of a short last pack
  /// repeat its last element (computed, never written back).
  template <int W>
  static void gather_xv(const ElementBlock& b, int32_t e0, int32_t m, weft_hex8::Pack<W>* x,
                        weft_hex8::Pack<W>* v) {
    for (int l = 0; l < W; ++l) {
      const int32_t* conn = b.conn + (e0 + std::min<int32_t>(l, m - 1)) * kNpe;
      for (int a = 0; a < kNpe; ++a) {
        const double* xs = b.nodes.x + 3 * static_cast<int64_t>(conn[a]);
        const double* vs = b.nodes.v + 3 * static_cast<int64_t>(conn[a]);
        for (int i = 0; i < 3; ++i) {
          x[i * 8 + a][l] = xs[i];
          v[i * 8 + a][l] = vs[i];
        }
      }
    }
  }

  /// Pass 1 of ELFORM 1 for the m <= W elements e0 .. e0 + m - 1 side by side: the mid-step
  /// and x^n volume gradients, the velocity gradient, the strain increment and the
  /// Hughes-Winget rotation; a short last pack repeats its last element in the spare lanes
  /// (computed, not written). A dead element gets de = 0 and its stress as the old one (its
  /// lane's values are not used: it may be inverted). The first live element with a
  /// non-positive volume, in element order, stops the pass.
  template <int W>
  // always_inline: inlined whole into internal_forces_e1() and forces_avx2() (flatten alone
  // stops at GCC's stack-frame growth limit and would leave the AVX2 path calling SSE2 code).
  [[gnu::flatten, gnu::always_inline]] inline Status strain_pack(ElementBlock& b, int32_t e0, int32_t m, const uint8_t* alive, double* deps,
                     double* sig_old, double* geo, weft_hex8::Pack<W>* xv) const {
    using P = weft_hex8::Pack<W>;
    const double dt = b.dt;
    P xl[24], vl[24], xh[24], bh[24], bn[24], sig[6];
    // A full pack gathers into its place in scratch (the force pass reads it there).
    P* x = m == W && xv ? xv + 48 * (e0 / W) : xl;
    P* v = m == W && xv ? x + 24 : vl;
    gather_xv(b, e0, m, x, v);
    for (int l = 0; l < W; ++l) {
      const int32_t e = e0 + std::min<int32_t>(l, m - 1);
      for (int k = 0; k < 6; ++k) sig[k][l] = b.stress[6 * e + k];
    }
    for (int k = 0; k < 24; ++k) xh[k] = x[k] - 0.5 * dt * v[k];
    const P vh = volume_gradient(xh, bh);
    const P vn = volume_gradient(x, bn);
    // Velocity gradient L_ij = sum_a v_ai dN_a/dx_j on the mid-step geometry (each sum in node
    // order).
    P lg[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) lg[i][j] = 0.0;
    for (int a = 0; a < kNpe; ++a)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) lg[i][j] += v[i * 8 + a] * bh[j * 8 + a];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) lg[i][j] /= vh;
    P rot[9], so[6];  // Hughes-Winget rotation (kept for the hourglass forces), rotated stress
    hughes_winget(lg, dt, sig, rot, so);
    for (int l = 0; l < m; ++l) {
      const int32_t e = e0 + l;
      double* de = deps + 6 * e;
      double* soe = sig_old + 6 * e;
      double* gs = geo + kScGeo * e;
      if (!alive[e]) {
        for (int k = 0; k < 6; ++k) { de[k] = 0.0; soe[k] = b.stress[6 * e + k]; }
        gs[kScVn] = 0.0;  // no geometry this cycle (pass 3 reads it as: dead before the call)
        continue;
      }
      if (!(vh[l] > 0.0) || !(vn[l] > 0.0)) {
        b.bad_index = e;
        return Status::inverted;
      }
      de[0] = lg[0][0][l] * dt;
      de[1] = lg[1][1][l] * dt;
      de[2] = lg[2][2][l] * dt;
      de[3] = (lg[0][1][l] + lg[1][0][l]) * dt;  // engineering shear gamma = 2 D dt
      de[4] = (lg[1][2][l] + lg[2][1][l]) * dt;
      de[5] = (lg[2][0][l] + lg[0][2][l]) * dt;
      gs[kScTrD] = lg[0][0][l] + lg[1][1][l] + lg[2][2][l];
      gs[kScVh] = vh[l];
      gs[kScVn] = vn[l];
      for (int k = 0; k < 24; ++k) gs[kScB + k] = bn[k][l];
      for (int k = 0; k < 9; ++k) gs[kScRot + k] = rot[k][l];
      for (int k = 0; k < 6; ++k) soe[k] = so[k][l];
    }
    return Status::ok;
  }

  /// Pass 3 of ELFORM 1 for the m <= W elements e0 .. e0 + m - 1: the sums over the nodes
  /// (hourglass vectors and velocities, the stable step's sums, the hourglass nodal forces)
  /// side by side in a pack, the per-element rest (bulk viscosity, stress forces, energies,
  /// hourglass resistance, the stable step's finish) one lane at a time, each in the order of
  /// one element at a time. Spare and dead lanes are computed and not used.
  template <int W>
  [[gnu::flatten, gnu::always_inline]] inline void force_pack(ElementBlock& b, int32_t e0, int32_t m, const uint8_t* alive,
                  double* deps, const double* sig_old, const double* snd,
                  const double* geo, const weft_hex8::Pack<W>* xv) const {
    using P = weft_hex8::Pack<W>;
    const double dt = b.dt;
    const bool hg = qm_ > 0.0;
    // x^n and v: a full pack's from the strain pass (the same values: the nodes do not move
    // between the passes), a short pack's gathered again.
    P xl[24], vl[24], bn[24], vn;
    const P* x = xl;
    const P* v = vl;
    if (m == W && xv) {
      x = xv + 48 * (e0 / W);
      v = x + 24;
    } else {
      gather_xv(b, e0, m, xl, vl);
    }
    for (int l = 0; l < W; ++l) {
      const int32_t e = e0 + std::min<int32_t>(l, m - 1);
      const double* gs = geo + kScGeo * e;
      for (int k = 0; k < 24; ++k) bn[k][l] = gs[kScB + k];
      vn[l] = gs[kScVn];
    }
    // x^n's hourglass vectors serve both the hourglass forces and the step.
    P gam[4][8], qdot[3][4];
    StepSums<P> sums;
    // Bounds only (step_bounds()): the exact steps come in pass 4, for the elements that need
    // them; the coupling sums are the exact step's alone.
    const bool bounds = step_bounds_mode(b);
    if (hg) {
      hourglass_vectors(x, bn, vn, gam);
      hourglass_rates(v, gam, qdot);
      step_sums(x, bn, gam, sums, !bounds);
    } else {
      step_sums<P>(x, bn, nullptr, sums);
    }
    P res[3][4];  // each live lane's hourglass resistance (zero elsewhere)
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 4; ++k) res[i][k] = 0.0;
    double ehg[W] = {};
    StepStart starts[W]{};
    for (int l = 0; l < W; ++l) starts[l].done = true;
    // The step's start for the whole pack (stable_step_start_pack(): the same bits) except
    // for IHQ 6, whose stiffness bound is scalar code. Unused lanes keep lane 0's values.
    const bool pack_start = ihq_ != 6;
    bool live[W] = {};
    P pc = snd[e0], ptrd = geo[kScGeo * e0 + kScTrD], plv = 1.0, pvn = vn;
    for (int l = 0; l < m; ++l) {
      const int32_t e = e0 + l;
      double* f = b.force + 3 * kNpe * e;
      const double* gs = geo + kScGeo * e;
      if (!alive[e]) {
        // An element its material eroded in this call (pass 1 gave it a strain increment; one
        // dead before has de = 0): its force of the last cycle moved the nodes over this step
        // (the kinetic energy has that work), so its internal energy gets the step's work of
        // that stress and bulk viscosity ending at zero, the trapezoid to the force it no
        // longer applies. Without it the energy balance lost that half step (-2.1 % on the
        // pressure-eroded column of tests/verification/test_loads.cpp).
        // Its hourglass forces of the last cycle did work over the step too: the trapezoid of
        // the stored resistance to zero goes to its hourglass energy (hourglass_last_half()).
        const double* de = deps + 6 * e;
        const double* so = sig_old + 6 * e;
        if (gs[kScVn] > 0.0) {  // alive in pass 1: eroded by this call's material update
          double w = 0.0;
          for (int k = 0; k < 6; ++k) w += 0.5 * so[k] * de[k];
          double* st = b.elem_state + kStateSize * e;
          b.internal_energy[e] += (w - 0.5 * st[kStQ] * gs[kScTrD] * dt) * gs[kScVh];
          st[kStQ] = 0.0;
          if (hg) hourglass_last_half(b, e, gs + kScB, gs[kScVn], gs + kScRot, st + kStHg);
        }
        for (int k = 0; k < 3 * kNpe; ++k) f[k] = 0.0;
        b.stable_dt[e] = std::numeric_limits<double>::infinity();
        continue;
      }
      const double* bne = gs + kScB;
      const double vne = gs[kScVn], vh = gs[kScVh], trd = gs[kScTrD];
      const double mscale = b.mass_scale ? b.mass_scale[e] : 1.0;
      double c = snd[e];
      if (!(c > 0.0) || !std::isfinite(c)) c = c0_;
      // A density multiplier m scales rho to m*rho and c to c/sqrt(m) for the viscous terms;
      // the stable step is written unscaled (the core applies sqrt(m)).
      const double rho_s = rho_ * mscale;
      const double c_s = c / std::sqrt(mscale);

      // Bulk viscosity, compression only (LS-DYNA theory manual: q = rho l (Q1^2 l eps_kk^2 -
      // Q2 c eps_kk), l = V^(1/3)).
      const double lv = std::cbrt(vne);  // also the viscous length of stable_step_finish()
      const double qb =
          trd < 0.0 ? rho_s * lv * (q1_ * q1_ * lv * trd * trd - q2_ * c_s * trd) : 0.0;

      const double* s = b.stress + 6 * e;
      const double sxx = s[0] - qb, syy = s[1] - qb, szz = s[2] - qb;
      const double sxy = s[3], syz = s[4], szx = s[5];
      for (int a = 0; a < kNpe; ++a) {
        const double bx = bne[a], by = bne[8 + a], bz = bne[16 + a];
        f[3 * a + 0] = sxx * bx + sxy * by + szx * bz;
        f[3 * a + 1] = sxy * bx + syy * by + syz * bz;
        f[3 * a + 2] = szx * bx + syz * by + szz * bz;
      }

      // Internal energy: trapezoidal stress work on the mid-step volume, plus the bulk
      // viscosity work (LS-DYNA counts it as internal energy).
      const double* de = deps + 6 * e;
      const double* so = sig_old + 6 * e;
      double w = 0.0;
      for (int k = 0; k < 6; ++k) w += 0.5 * (so[k] + s[k]) * de[k];
      // The viscous pressure's work is booked trapezoidally over the step, (q_old + q_new)/2,
      // like the stress work: q^n acts over (x^{n+1} - x^{n-1})/2 in the central-difference
      // energy balance, and booking q^n against the old rate alone overstates the dissipation
      // of high-frequency content by several percent near the stability limit.
      double* st = b.elem_state + kStateSize * e;
      b.internal_energy[e] += (w - 0.5 * (st[kStQ] + qb) * trd * dt) * vh;
      st[kStQ] = qb;

      if (hg) {
        double qd[3][4], rs[3][4];
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 4; ++k) qd[i][k] = qdot[i][k][l];
        ehg[l] = hourglass_resistance(bne, vne, rho_s, c_s, sums.b2[l], gs + kScRot, st + kStHg,
                                      dt, qd, rs);
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 4; ++k) res[i][k][l] = rs[i][k];
      }

      st[kStV] = vne;
      st[kStRelV] = st[kStV0] > 0.0 ? vne / st[kStV0] : 1.0;

      if (pack_start) {
        live[l] = true;
        pc[l] = c;
        ptrd[l] = trd;
        plv[l] = lv;
        pvn[l] = vne;
      } else {
        starts[l] = stable_step_start(lane_sums(sums, l), bne, vne, c, trd, lv);
      }
    }
    if (bounds) {
      P lo, hi;
      step_bounds_pack<W>(sums, pvn, pc, ptrd, plv, lo, hi);
      // Kept for pass 4 where nothing reads them any more: the upper bound in the element's
      // stable_dt, the lower one over its strain increment (this lane's last read was above).
      for (int l = 0; l < m; ++l)
        if (live[l]) {
          b.stable_dt[e0 + l] = hi[l];
          deps[6 * (e0 + l)] = lo[l];
        }
    } else {
      if (pack_start) stable_step_start_pack<W>(sums, pvn, pc, ptrd, plv, live, starts);
      // The steps' Newton iterations side by side (a dead or spare lane: done, its value unused).
      double dts[W];
      for (int l = m; l < W; ++l) starts[l] = starts[0];
      stable_step_newton<W>(starts, dts);
      for (int l = 0; l < m; ++l)
        if (alive[e0 + l]) b.stable_dt[e0 + l] = dts[l];
    }
    if (!hg) return;
    // Hourglass nodal forces res . gamma: the 24 sums over the modes side by side, each in
    // mode order.
    P fh[kNpe][3];
    for (int a = 0; a < kNpe; ++a)
      for (int i = 0; i < 3; ++i) fh[a][i] = 0.0;
    for (int k = 0; k < 4; ++k)
      for (int a = 0; a < kNpe; ++a)
        for (int i = 0; i < 3; ++i) fh[a][i] += res[i][k] * gam[k][a];
    for (int l = 0; l < m; ++l) {
      const int32_t e = e0 + l;
      if (!alive[e]) continue;
      double* f = b.force + 3 * kNpe * e;
      for (int a = 0; a < kNpe; ++a)
        for (int i = 0; i < 3; ++i) f[3 * a + i] += fh[a][i][l];
      b.hourglass_energy[e] += ehg[l];
    }
  }

  void global_stress(const ElementBlock& b, double* out) const override {
    for (int32_t k = 0; k < 6 * b.n; ++k) out[k] = b.stress[k];
  }

  void thickness(const ElementBlock& b, double* out) const override {
    for (int32_t e = 0; e < b.n; ++e) out[e] = 0.0;
  }

 private:
  /// Flanagan-Belytschko hourglass velocities q_i,mode = sum_a v_ai gamma_mode,a of the
  /// element(s) with velocities v (component-major) and hourglass vectors gam (the 12 sums side
  /// by side, each in node order). gamma_a = Gamma_a - (Gamma . x_i) dN_a/dx_i is orthogonal
  /// to every linear velocity field, so rigid motion and uniform strain produce no hourglass
  /// force on any element shape (FB81 eq. 65).
  template <class T>
  static void hourglass_rates(const T* v, const T (&gam)[4][8], T (&qdot)[3][4]) {
    for (int i = 0; i < 3; ++i)
      for (int m = 0; m < 4; ++m) qdot[i][m] = 0.0;
    for (int a = 0; a < kNpe; ++a)
      for (int i = 0; i < 3; ++i)
        for (int m = 0; m < 4; ++m) qdot[i][m] += v[i * 8 + a] * gam[m][a];
  }

  /// Generalized hourglass resistance res (per direction and mode) of one element from its
  /// hourglass velocities qdot; updates the stored resistance hgq, returns the step's
  /// hourglass work. b2 = |dV/dx|^2 (StepSums::b2). The nodal forces are res . gamma
  /// (force_pack()).
  double hourglass_resistance(const double* bn, double vn, double rho_s, double c_s, double b2,
                              const double* rot, double* hgq, double dt,
                              const double (&qdot)[3][4], double (&res)[3][4]) const {
    double ehg = 0.0;
    if (!stiffness_hg_) {
      // Viscous: a_h = QM rho c V^(2/3) / 4 (LS-DYNA theory manual, hourglass type 1 scale).
      // The energy is the trapezoidal work of the previous and the new resistance over the
      // step (the previous one is kept in hgq), for the same reason as the bulk viscosity.
      const double ah = qm_ * rho_s * c_s * std::cbrt(vn * vn) / 4.0;
      for (int i = 0; i < 3; ++i)
        for (int m = 0; m < 4; ++m) {
          res[i][m] = ah * qdot[i][m];
          ehg += 0.5 * (hgq[i * 4 + m] + res[i][m]) * qdot[i][m] * dt;
          hgq[i * 4 + m] = res[i][m];
        }
    } else if (ihq_ == 6) {
      assumed_strain_increment(bn, vn, qdot, dt, rot, hgq, res, ehg);
    } else {
      // Stiffness (FB81 eq. 77-78 form): dQ = k qdot dt, k = QM (K + 4G/3) V (dN/dx)^2 / 8,
      // accumulated in the global frame and turned with the element (Hughes-Winget Q).
      const double kh = qm_ * pmod_ * b2 / (8.0 * vn);
      for (int m = 0; m < 4; ++m) {
        double old[3];
        for (int i = 0; i < 3; ++i)
          old[i] = rot[3 * i + 0] * hgq[0 * 4 + m] + rot[3 * i + 1] * hgq[1 * 4 + m] +
                   rot[3 * i + 2] * hgq[2 * 4 + m];
        for (int i = 0; i < 3; ++i) {
          res[i][m] = old[i] + kh * qdot[i][m] * dt;
          // Trapezoidal work: exact for a linear spring over the step.
          ehg += 0.5 * (old[i] + res[i][m]) * qdot[i][m] * dt;
          hgq[i * 4 + m] = res[i][m];
        }
      }
    }
    return ehg;
  }

  /// The hourglass work of element e's last step when its material erodes it: the resistance
  /// stored at the last cycle (turned with the element for the stiffness forms, as
  /// hourglass() turns it) acted over this step's hourglass velocities and ends at zero, so its
  /// trapezoid is 1/2 Q_old . qdot dt. Without it that half step was in the kinetic energy and
  /// in no account. Clears the stored resistance.
  void hourglass_last_half(ElementBlock& b, int32_t e, const double* bn, double vn,
                           const double* rot, double* hgq) const {
    double x[24], v[24];
    gather(b.conn + e * kNpe, b.nodes.x, x);
    for (int a = 0; a < kNpe; ++a) {
      const int32_t nd = b.conn[e * kNpe + a];
      for (int i = 0; i < 3; ++i) v[i * 8 + a] = b.nodes.v[3 * nd + i];
    }
    double gam[4][8];
    hourglass_vectors(x, bn, vn, gam);
    double ehg = 0.0;
    for (int m = 0; m < 4; ++m) {
      double old[3];
      for (int i = 0; i < 3; ++i)
        old[i] = stiffness_hg_ ? rot[3 * i + 0] * hgq[0 * 4 + m] + rot[3 * i + 1] * hgq[1 * 4 + m] +
                                     rot[3 * i + 2] * hgq[2 * 4 + m]
                               : hgq[i * 4 + m];
      for (int i = 0; i < 3; ++i) {
        double qdot = 0.0;
        for (int a = 0; a < kNpe; ++a) qdot += v[i * 8 + a] * gam[m][a];
        ehg += 0.5 * old[i] * qdot * b.dt;
      }
    }
    for (int k = 0; k < 12; ++k) hgq[k] = 0.0;
    b.hourglass_energy[e] += ehg;
  }

  /// IHQ 6: assumed-strain hourglass stiffness. Our derivation, after the idea of Belytschko &
  /// Bindeman (1993): write the hourglass part of the velocity as v = sum_m u_m h_m with h_m =
  /// eta zeta, zeta xi, xi eta, xi eta zeta, u_m = qdot_m / 8 (the amplitude of the nodal
  /// pattern Gamma_m, and qdot = gamma . v its work conjugate to the force Q: f = Q gamma), and
  /// grad h_m with the mean gradients g_n = grad xi_n = sum_a xi_n,a dN_a/dx. Modes 1-3 give
  /// strains linear in one natural coordinate xi_k: L_k = sum u_m (x) g_n over the two modes m
  /// that contain xi_k (n the third index). The terms linear in xi_k are the curvature of the
  /// plate of constant xi_k (normal n_k = g_k/|g_k|): keep its in-plane strain e = P sym(L_k) P,
  /// P = I - n_k n_k, drop the transverse shear (parasitic: shear locking in bending) and carry
  /// plane stress (sigma_nn = 0), energy density mu e:e + lbar/2 (tr e)^2, lbar = 2 mu lambda /
  /// (lambda + 2 mu), integrated with int xi_k^2 dV = V/3. For a rectangular element this is
  /// exact for pure bending (the anticlastic strain is the element's own mode, so a beam gets
  /// E and a plate E/(1-nu^2)) and for pure twist, and no term grows with the bulk modulus, so
  /// nothing locks as nu -> 1/2. Mode 4 (xi eta zeta) gives strains bilinear in two coordinates;
  /// only the normal strain u_4 . g_k is kept, with Young's modulus (int = V/9). The
  /// energy W(u) = 1/2 u.K_u u is written with the gradients of x^n, so it is the same in every
  /// rotated frame (isotropic moduli): the increment dQ = QM K_u du / 8 (du = qdot dt / 8) is
  /// added to the stored force turned with the element by the Hughes-Winget rotation, as IHQ 4
  /// does: a rigid rotation (qdot = 0) only turns the stored force, a linear field gives none.
  void assumed_strain_increment(const double* bn, double vn, const double (&qdot)[3][4],
                                double dt, const double* rot, double* hgq,
                                double (&res)[3][4], double& ehg) const {
    double g[3][3];  // g[n][i] = d xi_n / d x_i (mean)
    for (int n = 0; n < 3; ++n)
      for (int i = 0; i < 3; ++i) {
        double s = 0.0;
        for (int a = 0; a < kNpe; ++a) s += kNat[n][a] * bn[i * 8 + a];
        g[n][i] = s / vn;
      }
    double du[4][3], dw[4][3] = {};  // mode amplitude increments and dW/du
    for (int m = 0; m < 4; ++m)
      for (int i = 0; i < 3; ++i) du[m][i] = qdot[i][m] * dt / 8.0;
    for (int k = 0; k < 3; ++k) {
      double e[3][3] = {};
      for (int m = 0; m < 3; ++m) {
        if (m == k) continue;
        const int n = 3 - k - m;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) e[i][j] += 0.5 * (du[m][i] * g[n][j] + du[m][j] * g[n][i]);
      }
      const double gk = std::sqrt(g[k][0] * g[k][0] + g[k][1] * g[k][1] + g[k][2] * g[k][2]);
      if (!(gk > 0.0)) continue;
      const double nk[3] = {g[k][0] / gk, g[k][1] / gk, g[k][2] / gk};
      double p[3][3], pe[3][3], ein[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p[i][j] = (i == j ? 1.0 : 0.0) - nk[i] * nk[j];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double s = 0.0;
          for (int l = 0; l < 3; ++l) s += p[i][l] * e[l][j];
          pe[i][j] = s;
        }
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double s = 0.0;
          for (int l = 0; l < 3; ++l) s += pe[i][l] * p[l][j];
          ein[i][j] = s;
        }
      const double tr = ein[0][0] + ein[1][1] + ein[2][2];
      double sg[3][3];  // plane-stress "stress" of the curvature, times V/3
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          sg[i][j] = vn / 3.0 * (2.0 * mu_ * ein[i][j] + lbar_ * tr * p[i][j]);
      for (int m = 0; m < 3; ++m) {
        if (m == k) continue;
        const int n = 3 - k - m;
        for (int i = 0; i < 3; ++i)
          dw[m][i] += sg[i][0] * g[n][0] + sg[i][1] * g[n][1] + sg[i][2] * g[n][2];
      }
    }
    for (int k = 0; k < 3; ++k) {
      const double s =
          vn / 9.0 * young_ * (du[3][0] * g[k][0] + du[3][1] * g[k][1] + du[3][2] * g[k][2]);
      for (int i = 0; i < 3; ++i) dw[3][i] += s * g[k][i];
    }
    for (int m = 0; m < 4; ++m) {
      double old[3];
      for (int i = 0; i < 3; ++i)
        old[i] = rot[3 * i + 0] * hgq[0 * 4 + m] + rot[3 * i + 1] * hgq[1 * 4 + m] +
                 rot[3 * i + 2] * hgq[2 * 4 + m];
      for (int i = 0; i < 3; ++i) {
        res[i][m] = old[i] + qm_ * dw[m][i] / 8.0;
        ehg += 0.5 * (old[i] + res[i][m]) * qdot[i][m] * dt;
        hgq[i * 4 + m] = res[i][m];
      }
    }
  }

  /// ELFORM 2 initialisation: volume, lumped mass rho V / 8, every Gauss point's Jacobian
  /// positive, the initial stress given to each point, each point's history from the material.
  Status init_sr(ElementInitBlock& b) const {
    const int ss = kSrMat + kNgp * mstate_;
    for (int32_t e = 0; e < b.n; ++e) {
      double x[24], g[24];
      gather(b.conn + e * kNpe, b.x0, x);
      const double vol = volume_gradient(x, g);
      bool ok = vol > 0.0;
      for (int p = 0; p < kNgp && ok; ++p) ok = gp_gradient(x, p, nullptr) > 0.0;
      if (!ok) {
        b.bad_index = e;
        return Status::inverted;
      }
      double* sig = b.stress + 6 * e;
      for (int k = 0; k < 6; ++k) sig[k] = b.initial_stress ? b.initial_stress[6 * e + k] : 0.0;
      double* st = b.elem_state + static_cast<int64_t>(ss) * e;
      for (int k = 0; k < ss; ++k) st[k] = 0.0;
      st[kSrV0] = vol;
      st[kSrV] = vol;
      st[kSrRelV] = 1.0;
      for (int p = 0; p < kNgp; ++p)
        for (int k = 0; k < 6; ++k) st[kSrSig + 6 * p + k] = sig[k];
      if (mstate_ > 0 && b.material) b.material->init_state(kNgp, st + kSrMat);
      for (int a = 0; a < kNpe; ++a) b.nodal_mass[e * kNpe + a] = rho_ * vol / 8.0;
      b.stable_dt[e] = stable_step(x, g, vol, c0_, 0.0);
    }
    return Status::ok;
  }

  /// ELFORM 2 internal forces (formulation in the file header).
  Status internal_forces_sr(ElementBlock& b) const {
    const int32_t n = b.n;
    const double dt = b.dt;
    const int ss = kSrMat + kNgp * mstate_;
    auto is_alive = [&](int32_t e) { return !b.alive || b.alive[e] != 0; };

    // Pass 1: B-bar strain increments and rotated old stresses of every point of the block,
    // every Jacobian checked. Writes scratch only, so an inverted element leaves every
    // persistent array as it was (and the core may erode it and run the block again: *CONTROL_SOLID PSFAIL).
    for (int32_t e = 0; e < n; ++e) {
      double* sc = b.scratch + static_cast<int64_t>(kSrScratch) * e;
      if (!is_alive(e)) continue;
      const double* st = b.elem_state + static_cast<int64_t>(ss) * e;
      double x[24], xh[24], v[24];
      for (int a = 0; a < kNpe; ++a) {
        const int32_t nd = b.conn[e * kNpe + a];
        for (int i = 0; i < 3; ++i) {
          x[i * 8 + a] = b.nodes.x[3 * nd + i];
          v[i * 8 + a] = b.nodes.v[3 * nd + i];
          xh[i * 8 + a] = x[i * 8 + a] - 0.5 * dt * v[i * 8 + a];
        }
      }
      double l[kNgp][3][3], trd_sum = 0.0, vh_sum = 0.0;
      for (int p = 0; p < kNgp; ++p) {
        double dndx[24];
        const double jh = gp_gradient(xh, p, dndx);
        if (!(jh > 0.0) || !(gp_gradient(x, p, nullptr) > 0.0)) {
          b.bad_index = e;
          return Status::inverted;
        }
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            double s = 0.0;
            for (int a = 0; a < kNpe; ++a) s += v[i * 8 + a] * dndx[j * 8 + a];
            l[p][i][j] = s;
          }
        sc[kSrVh + p] = jh;
        vh_sum += jh;
        trd_sum += (l[p][0][0] + l[p][1][1] + l[p][2][2]) * jh;
      }
      const double trd = trd_sum / vh_sum;  // = (dV/dt) / V at mid-step
      sc[kSrTrD] = trd;
      sc[kSrVhSum] = vh_sum;
      for (int p = 0; p < kNgp; ++p) {
        const double (&lp)[3][3] = l[p];
        const double shift = (trd - (lp[0][0] + lp[1][1] + lp[2][2])) / 3.0;
        double* de = sc + kSrDeps + 6 * p;
        de[0] = (lp[0][0] + shift) * dt;
        de[1] = (lp[1][1] + shift) * dt;
        de[2] = (lp[2][2] + shift) * dt;
        de[3] = (lp[0][1] + lp[1][0]) * dt;  // engineering shear gamma = 2 D dt
        de[4] = (lp[1][2] + lp[2][1]) * dt;
        de[5] = (lp[2][0] + lp[0][2]) * dt;
        double q[9];
        hughes_winget(lp, dt, st + kSrSig + 6 * p, q, sc + kSrSigOld + 6 * p);
      }
    }

    // Pass 2, per element: its 8 points through the material as one batch, then B-bar forces,
    // bulk viscosity, energies, averages for output, stable step.
    for (int32_t e = 0; e < n; ++e) {
      double* f = b.force + 3 * kNpe * e;
      double* sc = b.scratch + static_cast<int64_t>(kSrScratch) * e;
      double* st = b.elem_state + static_cast<int64_t>(ss) * e;
      if (!is_alive(e)) {
        for (int k = 0; k < 3 * kNpe; ++k) f[k] = 0.0;
        b.stable_dt[e] = std::numeric_limits<double>::infinity();
        continue;
      }
      uint8_t pa[kNgp];
      for (int p = 0; p < kNgp; ++p) pa[p] = 1;
      MaterialBatch mb;
      mb.n = kNgp;
      mb.mode = weft::StressMode::solid;
      mb.dt = dt;
      mb.deps = sc + kSrDeps;
      mb.sig_old = sc + kSrSigOld;
      mb.sig_new = st + kSrSig;
      mb.state = st + kSrMat;
      mb.sound_speed = sc + kSrSnd;
      mb.alive = pa;
      mb.material_angle = nullptr;
      const Status ms = b.material->update(mb);
      if (ms != Status::ok) {
        b.bad_index = e;
        return ms;
      }
      bool eroded = false;
      for (int p = 0; p < kNgp; ++p) eroded = eroded || pa[p] == 0;
      if (eroded) {
        // One point at its failure criterion deletes the element (as the material does for
        // a one-point element).
        // Its force of the last cycle (the points' stresses and the bulk viscosity) moved the
        // nodes over this step, and the kinetic energy has that work: the internal energy gets
        // the trapezoid of that force to zero, booked the way the live element books its
        // step (the points' old stresses on their B-bar increments and mid-step volumes, the
        // viscous pressure on the element's volumetric rate), as ELFORM 1 does. Without it the
        // balance lost that half step (-3.7e-2 on the bar of test_erosion_energy).
        double w = 0.0;
        for (int p = 0; p < kNgp; ++p) {
          const double* de = sc + kSrDeps + 6 * p;
          const double* so = sc + kSrSigOld + 6 * p;
          double wp = 0.0;
          for (int k = 0; k < 6; ++k) wp += 0.5 * so[k] * de[k];
          w += wp * sc[kSrVh + p];
        }
        b.internal_energy[e] += w - 0.5 * st[kSrQ] * sc[kSrTrD] * dt * sc[kSrVhSum];
        st[kSrQ] = 0.0;
        if (b.alive) b.alive[e] = 0;
        for (int k = 0; k < 6 * kNgp; ++k) st[kSrSig + k] = 0.0;
        for (int k = 0; k < 6; ++k) b.stress[6 * e + k] = 0.0;
        for (int k = 0; k < 3 * kNpe; ++k) f[k] = 0.0;
        b.stable_dt[e] = std::numeric_limits<double>::infinity();
        continue;
      }

      double x[24];
      gather(b.conn + e * kNpe, b.nodes.x, x);
      double dndx[kNgp][24], jn[kNgp], vn = 0.0, pbar = 0.0;
      for (int p = 0; p < kNgp; ++p) {
        jn[p] = gp_gradient(x, p, dndx[p]);
        vn += jn[p];
        const double* sg = st + kSrSig + 6 * p;
        pbar += (sg[0] + sg[1] + sg[2]) / 3.0 * jn[p];
      }
      pbar /= vn;
      const double trd = sc[kSrTrD];
      const double mscale = b.mass_scale ? b.mass_scale[e] : 1.0;
      double c = 0.0;
      for (int p = 0; p < kNgp; ++p) c = std::max(c, sc[kSrSnd + p]);
      if (!(c > 0.0) || !std::isfinite(c)) c = c0_;
      const double rho_s = rho_ * mscale;
      const double c_s = c / std::sqrt(mscale);
      // Bulk viscosity as ELFORM 1, from the element's volumetric rate.
      const double le3 = std::cbrt(vn);
      const double qb =
          trd < 0.0 ? rho_s * le3 * (q1_ * q1_ * le3 * trd * trd - q2_ * c_s * trd) : 0.0;

      for (int k = 0; k < 3 * kNpe; ++k) f[k] = 0.0;
      double avg[6] = {0, 0, 0, 0, 0, 0};
      double w = 0.0;
      for (int p = 0; p < kNgp; ++p) {
        const double* sg = st + kSrSig + 6 * p;
        const double dp = pbar - qb - (sg[0] + sg[1] + sg[2]) / 3.0;
        const double sxx = (sg[0] + dp) * jn[p], syy = (sg[1] + dp) * jn[p],
                     szz = (sg[2] + dp) * jn[p];
        const double sxy = sg[3] * jn[p], syz = sg[4] * jn[p], szx = sg[5] * jn[p];
        const double* g = dndx[p];
        for (int a = 0; a < kNpe; ++a) {
          const double bx = g[a], by = g[8 + a], bz = g[16 + a];
          f[3 * a + 0] += sxx * bx + sxy * by + szx * bz;
          f[3 * a + 1] += sxy * bx + syy * by + syz * bz;
          f[3 * a + 2] += szx * bx + syz * by + szz * bz;
        }
        for (int k = 0; k < 6; ++k) avg[k] += sg[k] * jn[p];
        // Trapezoidal stress work of the point on its mid-step volume.
        const double* de = sc + kSrDeps + 6 * p;
        const double* so = sc + kSrSigOld + 6 * p;
        double wp = 0.0;
        for (int k = 0; k < 6; ++k) wp += 0.5 * (so[k] + sg[k]) * de[k];
        w += wp * sc[kSrVh + p];
      }
      for (int k = 0; k < 6; ++k) b.stress[6 * e + k] = avg[k] / vn;
      if (mstate_ > 0 && b.mat_state) {
        double* ms_e = b.mat_state + static_cast<int64_t>(mstate_) * e;
        for (int k = 0; k < mstate_; ++k) {
          double s = 0.0;
          for (int p = 0; p < kNgp; ++p) s += st[kSrMat + p * mstate_ + k] * jn[p];
          ms_e[k] = s / vn;
        }
      }
      b.internal_energy[e] += w - 0.5 * (st[kSrQ] + qb) * trd * dt * sc[kSrVhSum];
      st[kSrQ] = qb;
      st[kSrV] = vn;
      st[kSrRelV] = st[kSrV0] > 0.0 ? vn / st[kSrV0] : 1.0;

      double bx[24];
      volume_gradient(x, bx);
      b.stable_dt[e] = stable_step(x, bx, vn, c, trd);
    }
    return Status::ok;
  }

  /// Element stable step (no TSSFAC; unscaled density, the core applies sqrt(mass scale)) of the
  /// constant-stress element at x (component-major) with dV/dx = bn, volume vn, sound speed c and
  /// volumetric rate trd.
  double stable_step(const double* x, const double* bn, double vn, double c, double trd) const {
    StepSums<double> sums;
    if (!sr_ && qm_ > 0.0) {
      double gam[4][8];
      hourglass_vectors(x, bn, vn, gam);
      step_sums(x, bn, gam, sums);
    } else {
      step_sums<double>(x, bn, nullptr, sums);
    }
    return stable_step_finish(sums, bn, vn, c, trd, -1.0);
  }

  /// The stable step from the element's StepSums (the pack kernel computes those for a pack).
  // lvis: cbrt(vn) where the caller has it (< 0: computed here).
  double stable_step_finish(const StepSums<double>& sums, const double* bn, double vn, double c,
                            double trd, double lvis) const {
    const StepStart st = stable_step_start(sums, bn, vn, c, trd, lvis);
    double dt;
    stable_step_newton<1>(&st, &dt);
    return dt;
  }

  /// Where the step's Newton iteration starts (or, done, the step itself).
  struct StepStart {
    double w1, wh, ca, cc, cos2, dt0, s;
    bool done;
    double dt;  // when done
  };

  StepStart stable_step_start(const StepSums<double>& sums, const double* bn, double vn,
                              double c, double trd, double lvis) const {
    StepStart out{};
    out.done = true;
    out.dt = std::numeric_limits<double>::infinity();
    if (!(c > 0.0) || !(vn > 0.0)) return out;
    // Stiffness of the constant-stress part: the 1-D wave across the thinnest cell,
    // omega^2 = (2c / L)^2, L = V / A_max, exact for a mesh of equal parallelepipeds.
    const double amax = 0.5 * std::sqrt(sums.amax2);
    const double w1 = 4.0 * c * c * amax * amax / (vn * vn);
    // Damping ratio of that mode from the bulk viscosity q = rho l (Q1^2 l tr(D)^2 - Q2 c
    // tr(D)), l = V^(1/3), linearised: xi = (l / L) (Q2 + 2 Q1^2 l |tr D| / c) in compression.
    // At rest it acts on the compressed half of a period-two oscillation only, which is worth
    // half of it (xi = Q2 l / 2L; exact for the one-sided scalar recurrence). Between the two
    // the linear term ramps continuously, from half strength at tr(D) >= 0 to full strength at
    // tr(D) <= -kQ2Ramp c / l (1e-6: round-off is far below, any real compression above, so
    // a compressed element keeps the full strength): a step that jumps by 3 % (cube) with the
    // sign of tr(D) follows
    // the element's own volume oscillation near rest (the round-off sign of tr(D) picks it),
    // and a step modulated in phase with a mode pumps it: a free one-element ball of
    // tests/data/decks/plate_impact.k grew from 1e-34 J to the energy check's limit (x 20 per
    // 550 cycles) with the step alternating 9.0e-8 / 9.27e-8. With the ramp the modulation is
    // proportional to the mode's own amplitude while it is below the ramp, so round-off no
    // longer seeds a growing mode. (A ramp of 1e-3 c / l gave 9 % fewer cycles on the Taylor
    // bar: slowly compressed cells got the half strength; full strength everywhere cost thin
    // cells at rest up to 13 % of their step.)
    // The l / L factor
    // is what the LS-DYNA form L / (Q + sqrt(Q^2 + c^2)) leaves out: on a thin cell the
    // viscosity, scaled with V^(1/3), damps the thickness mode much more than Q2 suggests, and
    // with lagged velocities damping lowers the critical step (dt = 2/omega (sqrt(1 + xi^2) -
    // xi)). This was most of the gap on the kites of the mapped-disc Taylor bar.
    if (lvis < 0.0) lvis = std::cbrt(vn);
    const double leff = 2.0 * c / std::sqrt(w1);
    constexpr double kQ2Ramp = 1e-6;
    const double comp = trd < 0.0 ? std::fabs(trd) : 0.0;
    const double lin = 0.5 + 0.5 * std::min(1.0, comp * lvis / (kQ2Ramp * c));
    const double xi = (lvis / leff) * (q2_ * lin + 2.0 * q1_ * q1_ * lvis * comp / c);
    // Hourglass control: the largest frequency of its stiffness (IHQ 4-6) or the rate of its
    // viscosity (IHQ 1-3) on the element's lumped mass, from the Gram matrix of the gamma
    // vectors (row-sum bound of its largest eigenvalue). For a parallelepiped the gamma vectors
    // are orthogonal to the dV/dx patterns of the constant-stress part, so the two sets of modes
    // do not add (the step is the smaller of the two); on a distorted element they couple: the
    // largest eigenvalue of a P_A + h P_B (P projectors onto the two ranges) is
    // (a + h)/2 + sqrt((a - h)^2/4 + a h cos^2), cos the largest principal cosine between them.
    double wh = 0.0, ch = 0.0, cos2 = 0.0;
    if (!sr_ && qm_ > 0.0) {
      double gram = 0.0;  // max row sum of |gamma_m . gamma_n| >= lambda_max of the Gram matrix
      double dots[4][4];  // symmetric: gamma_m . gamma_k and gamma_k . gamma_m are the same sum
      for (int m = 0; m < 4; ++m)
        for (int k = m; k < 4; ++k) dots[m][k] = dots[k][m] = std::fabs(sums.dots[m][k]);
      for (int m = 0; m < 4; ++m) {
        double row = 0.0;
        for (int k = 0; k < 4; ++k) row += dots[m][k];
        gram = std::max(gram, row);
      }
      const double mnode = rho_ * vn / 8.0;
      if (stiffness_hg_) {
        double kmax;
        if (ihq_ == 6) {
          double g[3][3];  // g[n][i] = mean d xi_n / d x_i
          for (int n = 0; n < 3; ++n)
            for (int i = 0; i < 3; ++i) {
              double sum = 0.0;
              for (int a = 0; a < kNpe; ++a) sum += kNat[n][a] * bn[i * 8 + a];
              g[n][i] = sum / vn;
            }
          double lam_k[3];
          for (int k = 0; k < 3; ++k) {
            const int n1 = (k + 1) % 3, n2 = (k + 2) % 3;
            double g11 = 0, g22 = 0, g12 = 0;
            for (int i = 0; i < 3; ++i) {
              g11 += g[n1][i] * g[n1][i];
              g22 += g[n2][i] * g[n2][i];
              g12 += g[n1][i] * g[n2][i];
            }
            lam_k[k] = 0.5 * (g11 + g22) + std::sqrt(0.25 * (g11 - g22) * (g11 - g22) + g12 * g12);
          }
          double kap = 0.0;
          for (int m = 0; m < 3; ++m) {
            double sum = 0.0;
            for (int k = 0; k < 3; ++k)
              if (k != m) sum += lam_k[k];
            kap = std::max(kap, 2.0 * vn / 3.0 * (mu_ + lbar_) * sum);
          }
          double gsum = 0.0;
          for (int n = 0; n < 3; ++n)
            for (int i = 0; i < 3; ++i) gsum += g[n][i] * g[n][i];
          kap = std::max(kap, vn / 9.0 * young_ * gsum);
          kmax = qm_ / 64.0 * kap * gram;
        } else {
          kmax = qm_ * pmod_ * sums.b2 / (8.0 * vn) * gram;
        }
        wh = kmax / mnode;
      } else {
        const double ah = qm_ * rho_ * c * std::cbrt(vn * vn) / 4.0;
        ch = 2.0 * ah * gram / mnode;
      }
      cos2 = hourglass_coupling_cos2(sums.sx, sums.sb, vn);
    }
    auto combo = [cos2](double a, double h) {
      return 0.5 * (a + h) + std::sqrt(0.25 * (a - h) * (a - h) + a * h * cos2);
    };
    // Critical step of the pair with its damping: 4/dt^2 = lambda(K + 2C/dt) (z = -1 crossing,
    // see core/src/time/critical_step.h). In s = 1/dt: 2 s = sqrt(lambda(s)), lambda(s) =
    // combo(w1 + A s, wh + C s), A = 4 xi sqrt(w1), C = ch, solved by Newton's method from one
    // fixed-point step s1 = sqrt(lambda(s0)) / 2 off the undamped s0 (g(s) = sqrt(lambda(s))/2
    // grows with s, so the fixed-point iterates climb to the root from below). The fixed-point
    // iteration alone contracts only by about g'(s) ~ xi per step: 10-40 dependent
    // sqrt/divide pairs per element and cycle to 1e-14 (half the Taylor-bar run time); Newton
    // takes 2-4. Where Newton does not settle (a derivative <= 0, non-finite values) the
    // fixed-point iteration finishes from where it stands.
    const double w1s = std::sqrt(w1);
    const double ca = 4.0 * xi * w1s, cc = ch;
    const double dt0 = 2.0 / std::sqrt(combo(w1, wh));
    out.dt = dt0;
    if ((ca == 0.0 && cc == 0.0) || !(dt0 > 0.0) || !std::isfinite(dt0)) return out;  // undamped
    out.done = false;
    out.w1 = w1;
    out.wh = wh;
    out.ca = ca;
    out.cc = cc;
    out.cos2 = cos2;
    out.dt0 = dt0;
    out.s = 0.5 * std::sqrt(combo(w1 + ca / dt0, wh + cc / dt0));
    return out;
  }

  /// stable_step_start() for a pack (every IHQ but 6, which force_pack() starts lane by
  /// lane): lane by lane the same operations in the same order, as packed instructions where
  /// they are correctly rounded (+ - * / sqrt), cbrt, acos and cos one lane at a time, so each
  /// live lane gets the bits of the scalar start; a lane with live[l] false is left as it is.
  template <int W>
  void stable_step_start_pack(const StepSums<weft_hex8::Pack<W>>& sums,
                              const weft_hex8::Pack<W>& vn, const weft_hex8::Pack<W>& c,
                              const weft_hex8::Pack<W>& trd, const weft_hex8::Pack<W>& lvis,
                              const bool* live, StepStart* out) const {
    using P = weft_hex8::Pack<W>;
    using weft_hex8::vsqrt;
    P w1, wh, ca, cc;
    step_rates_pack<W>(sums, vn, c, trd, lvis, w1, wh, ca, cc);
    P cos2 = 0.0;
    if (!sr_ && qm_ > 0.0) cos2 = hourglass_coupling_cos2_pack<W>(sums.sx, sums.sb, vn);
    auto combo = [&cos2](const P& a, const P& h) {
      return 0.5 * (a + h) + vsqrt(0.25 * (a - h) * (a - h) + a * h * cos2);
    };
    const P dt0 = 2.0 / vsqrt(combo(w1, wh));
    const P s = 0.5 * vsqrt(combo(w1 + ca / dt0, wh + cc / dt0));
    for (int l = 0; l < W; ++l) {
      if (!live[l]) continue;
      StepStart& o = out[l];
      o = StepStart{};
      o.done = true;
      o.dt = std::numeric_limits<double>::infinity();
      if (!(c[l] > 0.0) || !(vn[l] > 0.0)) continue;
      o.dt = dt0[l];
      if ((ca[l] == 0.0 && cc[l] == 0.0) || !(dt0[l] > 0.0) || !std::isfinite(dt0[l])) continue;
      o.done = false;
      o.w1 = w1[l];
      o.wh = wh[l];
      o.ca = ca[l];
      o.cc = cc[l];
      o.cos2 = cos2[l];
      o.dt0 = dt0[l];
      o.s = s[l];
    }
  }

  /// The parts of stable_step_start_pack() that do not need the coupling cosine: the
  /// constant-stress frequency^2 w1, the hourglass one wh (stiffness) or its viscous rate cc,
  /// and the bulk-viscosity rate ca (lambda(s) = combo(w1 + ca s, wh + cc s), s = 1/dt).
  template <int W>
  void step_rates_pack(const StepSums<weft_hex8::Pack<W>>& sums, const weft_hex8::Pack<W>& vn,
                       const weft_hex8::Pack<W>& c, const weft_hex8::Pack<W>& trd,
                       const weft_hex8::Pack<W>& lvis, weft_hex8::Pack<W>& w1,
                       weft_hex8::Pack<W>& wh, weft_hex8::Pack<W>& ca,
                       weft_hex8::Pack<W>& cc) const {
    using P = weft_hex8::Pack<W>;
    using weft_hex8::vsqrt;
    const P amax = 0.5 * vsqrt(sums.amax2);
    w1 = 4.0 * c * c * amax * amax / (vn * vn);
    const P leff = 2.0 * c / vsqrt(w1);
    constexpr double kQ2Ramp = 1e-6;  // stable_step_start()'s
    P comp;
    for (int l = 0; l < W; ++l) comp[l] = trd[l] < 0.0 ? std::fabs(trd[l]) : 0.0;
    const P ramp = comp * lvis / (kQ2Ramp * c);
    P lin;
    for (int l = 0; l < W; ++l) lin[l] = std::min(1.0, ramp[l]);
    lin = 0.5 + 0.5 * lin;
    const P xi = (lvis / leff) * (q2_ * lin + 2.0 * q1_ * q1_ * lvis * comp / c);
    wh = 0.0;
    P ch = 0.0;
    if (!sr_ && qm_ > 0.0) {
      P gram = 0.0;
      P dots[4][4];
      for (int m = 0; m < 4; ++m)
        for (int k = m; k < 4; ++k)
          for (int l = 0; l < W; ++l) dots[m][k][l] = dots[k][m][l] = std::fabs(sums.dots[m][k][l]);
      for (int m = 0; m < 4; ++m) {
        P row = 0.0;
        for (int k = 0; k < 4; ++k) row += dots[m][k];
        gram = vmax(gram, row);
      }
      const P mnode = rho_ * vn / 8.0;
      if (stiffness_hg_) {
        const P kmax = qm_ * pmod_ * sums.b2 / (8.0 * vn) * gram;
        wh = kmax / mnode;
      } else {
        const P v2 = vn * vn;
        P cb;
        for (int l = 0; l < W; ++l) cb[l] = std::cbrt(v2[l]);
        const P ah = qm_ * rho_ * c * cb / 4.0;
        ch = 2.0 * ah * gram / mnode;
      }
    }
    const P w1s = vsqrt(w1);
    ca = 4.0 * xi * w1s;
    cc = ch;
  }

  /// Lower and upper bounds lo <= dt <= hi of the exact step (stable_step_start() and
  /// stable_step_newton()) from what the step needs but its coupling cosine.
  /// Why they hold. The exact step is 1/s*, s* > 0 the root of 4 s^2 = lambda(s) with
  /// lambda(s) = combo(a(s), h(s)), a = w1 + ca s, h = wh + cc s (all >= 0) and
  ///   combo(a, h) = (a + h)/2 + sqrt((a - h)^2/4 + a h cos2),  0 <= cos2 <= 1.
  /// (i) max(a, h) <= combo(a, h) <= a + h: at cos2 = 0 the root is |a - h|/2, at cos2 = 1 it
  /// is (a + h)/2, and combo grows with cos2.
  /// (ii) combo is the largest eigenvalue of a P_A + h P_B (P projectors, stable_step_start()),
  /// so it is positively homogeneous of degree 1 and non-decreasing in a and h; then
  /// lambda(s)/s = combo(w1/s + ca, wh/s + cc) does not grow with s and lambda(s)/s^2
  /// strictly falls: 4 s^2 = lambda(s) has exactly one positive root, and s < s* exactly
  /// where 4 s^2 < lambda(s). The same holds for the bracketing functions of (i), which are of
  /// the same kind (a + h; max(a, h), whose root is the larger of the roots of a and of h).
  /// (iii) A function above lambda everywhere has its root at or above s*, one below at or
  /// below it: s_hi = root of 4 s^2 = (w1 + wh) + (ca + cc) s, s_lo = max(root of 4 s^2 = w1 +
  /// ca s, root of 4 s^2 = wh + cc s), each (b + sqrt(b^2 + 16 k))/8, and 1/s_hi <= dt <=
  /// 1/s_lo. Undamped (ca = cc = 0) the exact step is 2/sqrt(combo(w1, wh)), inside the same
  /// bracket by (i).
  /// Rounding: the exact step comes out of Newton's method to |ds| <= 1e-15 s (or the
  /// fixed-point iteration to 1e-14, contracting by less than 1/2), the bounds from a few
  /// correctly rounded operations; the factors 1 -+ 1e-9 cover both by five orders. A lane
  /// whose bounds are not finite and ordered gets [0, inf] (it always gets its exact step).
  /// tests/plugin/test_hex8_step_bounds.cpp checks lo <= exact <= hi on random, distorted and
  /// nearly flat elements.
  template <int W>
  void step_bounds_pack(const StepSums<weft_hex8::Pack<W>>& sums, const weft_hex8::Pack<W>& vn,
                        const weft_hex8::Pack<W>& c, const weft_hex8::Pack<W>& trd,
                        const weft_hex8::Pack<W>& lvis, weft_hex8::Pack<W>& lo,
                        weft_hex8::Pack<W>& hi) const {
    using P = weft_hex8::Pack<W>;
    using weft_hex8::vsqrt;
    P w1, wh, ca, cc;
    step_rates_pack<W>(sums, vn, c, trd, lvis, w1, wh, ca, cc);
    const P cs = ca + cc;
    const P s_hi = 0.125 * (cs + vsqrt(cs * cs + 16.0 * (w1 + wh)));
    const P s_a = 0.125 * (ca + vsqrt(ca * ca + 16.0 * w1));
    const P s_h = 0.125 * (cc + vsqrt(cc * cc + 16.0 * wh));
    lo = (1.0 - 1e-9) / s_hi;
    hi = (1.0 + 1e-9) / vmax(s_a, s_h);
    for (int l = 0; l < W; ++l)
      if (!(lo[l] > 0.0) || !std::isfinite(lo[l]) || !(hi[l] >= lo[l])) {
        lo[l] = 0.0;
        hi[l] = std::numeric_limits<double>::infinity();
      }
  }

  /// Pass 3 wrote bounds (step_bounds_pack()), the upper one of element e in stable_dt[e], the
  /// lower one in lo[6 e] (over its strain increment): here M = the block's smallest upper
  /// bound times sqrt(mass scale) (as pick_dt() scales), and every live element whose lower
  /// bound, scaled the same, is not strictly above M (1 + 1e-12) gets its exact step; the
  /// others keep their lower bound. The block's smallest exact step is <= M (its element's
  /// upper bound is), so each element at or near the minimum (ties included) is computed
  /// exactly, and each bound written is above the minimum by more than the rounding of
  /// pick_dt()'s product with step_scale: the block's minimum and the element attaining it are
  /// those of all-exact steps, to the bit. list: room for b.n indices.
  template <int W>
  void exact_steps_where_needed(
      ElementBlock& b, const uint8_t* alive, const double* lo, const double* snd,
      const double* geo, int32_t* list) const {
    const int32_t n = b.n;
    auto scale = [&b](int32_t e) {
      const double ms = b.mass_scale ? b.mass_scale[e] : 1.0;
      return ms == 1.0 ? 1.0 : std::sqrt(ms);
    };
    double mlim = std::numeric_limits<double>::infinity();
    for (int32_t e = 0; e < n; ++e)
      if (alive[e]) mlim = std::min(mlim, b.stable_dt[e] * scale(e));
    const double thr = mlim * (1.0 + 1e-12);
    int32_t k = 0;
    for (int32_t e = 0; e < n; ++e) {
      if (!alive[e]) continue;
      const double lo_e = lo[6 * e];
      if (step_bound_hook_ != 0) {  // test hook: the bound itself everywhere
        if (step_bound_hook_ == 1) b.stable_dt[e] = lo_e;
        continue;
      }
      if (lo_e * scale(e) > thr)
        b.stable_dt[e] = lo_e;
      else
        list[k++] = e;  // its upper bound in stable_dt until exact_step_pack() writes the step
    }
    for (int32_t j = 0; j < k; j += W)
      exact_step_pack<W>(b, list + j, std::min<int32_t>(W, k - j), snd, geo);
  }

  /// The exact steps of the m <= W elements ids[0 .. m-1] side by side, from the same inputs
  /// and by the same calls as force_pack() (hourglass vectors, StepSums,
  /// stable_step_start_pack(), stable_step_newton()): lane by lane the bits force_pack() gives
  /// when it computes every step. Spare lanes repeat the last element (not written).
  template <int W>
  [[gnu::flatten, gnu::always_inline]] inline void exact_step_pack(ElementBlock& b,
                                                                  const int32_t* ids, int32_t m,
                                                                  const double* snd,
                                                                  const double* geo) const {
    using P = weft_hex8::Pack<W>;
    P x[24], bn[24], vn, pc, ptrd, plv;
    for (int l = 0; l < W; ++l) {
      const int32_t e = ids[std::min<int32_t>(l, m - 1)];
      const int32_t* conn = b.conn + e * kNpe;
      for (int a = 0; a < kNpe; ++a) {
        const double* xs = b.nodes.x + 3 * static_cast<int64_t>(conn[a]);
        for (int i = 0; i < 3; ++i) x[i * 8 + a][l] = xs[i];
      }
      const double* gs = geo + kScGeo * e;
      for (int k = 0; k < 24; ++k) bn[k][l] = gs[kScB + k];
      vn[l] = gs[kScVn];
      double c = snd[e];
      if (!(c > 0.0) || !std::isfinite(c)) c = c0_;
      pc[l] = c;
      ptrd[l] = gs[kScTrD];
      plv[l] = std::cbrt(gs[kScVn]);
    }
    StepSums<P> sums;
    if (qm_ > 0.0) {
      P gam[4][8];
      hourglass_vectors(x, bn, vn, gam);
      step_sums(x, bn, gam, sums);
    } else {
      step_sums<P>(x, bn, nullptr, sums);
    }
    StepStart starts[W]{};
    bool live[W] = {};
    for (int l = 0; l < W; ++l) {
      starts[l].done = true;
      live[l] = l < m;
    }
    stable_step_start_pack<W>(sums, vn, pc, ptrd, plv, live, starts);
    for (int l = m; l < W; ++l) starts[l] = starts[0];
    double dts[W];
    stable_step_newton<W>(starts, dts);
    for (int l = 0; l < m; ++l) b.stable_dt[ids[l]] = dts[l];
  }

  /// Bounds and pass 4 instead of every exact step (ElementBlock::step_min_only; IHQ 6 starts
  /// its steps lane by lane in force_pack() and keeps them exact).
  bool step_bounds_mode(const ElementBlock& b) const { return b.step_min_only && ihq_ != 6; }

  /// The steps of W elements from their StepStart, the Newton iterations side by side (each
  /// lane stops where its own iteration stops, so every lane has the bits of W = 1).
  template <int W>
  static void stable_step_newton(const StepStart* st, double* dt) {
    using P = weft_hex8::Pack<W>;
    P w1, wh, ca, cc, cos2, s;
    bool active[W], settled[W];
    for (int l = 0; l < W; ++l) {
      const StepStart& t = st[l].done ? st[0] : st[l];  // a done lane computes a copy, unused
      w1[l] = t.w1;
      wh[l] = t.wh;
      ca[l] = t.ca;
      cc[l] = t.cc;
      cos2[l] = t.cos2;
      s[l] = t.s;
      active[l] = !st[l].done;
      settled[l] = false;
    }
    for (int it = 0; it < 8; ++it) {
      bool any = false;
      for (int l = 0; l < W; ++l) any = any || active[l];
      if (!any) break;
      const P a = w1 + ca * s, h = wh + cc * s;
      const P r = weft_hex8::vsqrt(0.25 * (a - h) * (a - h) + a * h * cos2);
      const P lam = 0.5 * (a + h) + r;
      const P quot = (0.25 * (a - h) * (ca - cc) + 0.5 * cos2 * (ca * h + a * cc)) / r;
      P sel;
      for (int l = 0; l < W; ++l) sel[l] = r[l] > 0.0 ? quot[l] : 0.5 * std::fabs(ca[l] - cc[l]);
      const P dlam = 0.5 * (ca + cc) + sel;
      const P sq = weft_hex8::vsqrt(lam);
      const P fs = 2.0 * s - sq, dfs = 2.0 - 0.5 * dlam / sq;
      const P ds = fs / dfs;
      for (int l = 0; l < W; ++l) {
        if (!active[l]) continue;
        if (!(dfs[l] > 0.0) || !std::isfinite(fs[l])) {
          active[l] = false;
          continue;
        }
        s[l] -= ds[l];
        settled[l] = std::fabs(ds[l]) <= 1e-15 * s[l];  // quadratic: the next step is round-off
        if (settled[l]) active[l] = false;
      }
    }
    for (int l = 0; l < W; ++l) {
      const StepStart& t = st[l];
      if (t.done) {
        dt[l] = t.dt;
      } else if (!settled[l] || !(s[l] > 0.0)) {
        // Newton did not settle: the fixed-point iteration finishes from the undamped step.
        const double c2 = t.cos2;
        auto combo = [c2](double a, double h) {
          return 0.5 * (a + h) + std::sqrt(0.25 * (a - h) * (a - h) + a * h * c2);
        };
        double d = t.dt0;
        for (int it = 0; it < 60; ++it) {
          const double dn = 2.0 / std::sqrt(combo(t.w1 + t.ca / d, t.wh + t.cc / d));
          const bool done = std::fabs(dn - d) <= 1e-14 * d;
          d = dn;
          if (done) break;
        }
        dt[l] = d;
      } else {
        dt[l] = 1.0 / s[l];
      }
    }
  }

  int elform_;
  int ihq_;
  double qm_, q1_, q2_, rho_, pmod_;
  int mstate_ = 0;
  std::vector<std::string> mnames_;
  bool sr_ = false;
  double mu_ = 0.0, lbar_ = 0.0, young_ = 0.0;
  double c0_ = 0.0;
  bool stiffness_hg_ = false;
  bool avx2_ = false;  // the CPU runs AVX2: ELFORM 1 through forces_avx2()
  // WEFT_HEX8_STEP_BOUND=lower|upper (tests only): with step_min_only every live element
  // gets that bound instead of its step (tests/plugin/test_hex8_step_bounds.cpp).
  int step_bound_hook_ = 0;
};

}  // namespace

WEFT_PLUGIN("hex8", "1.0.0", reg) { reg.element<Hex8>("hex8"); }
