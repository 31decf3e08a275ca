#pragma once
// The membrane kernel's per-element arithmetic written once, as templates over the value type:
// T = double runs one element (the scalar kernel, WEFT_MEMBRANE_SCALAR=1, and the elements
// that do not fill a pack), T = Lanes<W> runs W elements side by side, one per lane of a GCC
// vector, so that the compiler issues one SIMD instruction for W elements. The vector
// operators act lane by lane with the scalar operation, in the order the text gives (same
// association of every sum and product; no fused multiply-add: the plugins are built without
// -ffp-contract=fast targets that have FMA), and sqrt and division are correctly rounded in
// SIMD as in scalar code, so every lane holds the bits the double instantiation gives for its
// element: results do not depend on the pack an element falls into (tests/plugin/
// test_shell_membrane.cpp compares the two paths, and compares both with frozen bits, since a
// regrouping in this one text would change both alike). exp stays a libm
// call per lane: its vector forms round differently.
#include <cmath>
#include <cstring>

#include "../common/shell_frame.h"

namespace weft::shell {

/// W doubles as one GCC vector: +, -, *, / per lane, lowered to the SIMD width the target has
/// (two SSE2 instructions per operation on a 4-lane vector of the baseline x86-64).
/// (An attribute on an alias template is dropped by GCC: one specialisation per width.)
template <int W>
struct LanesOf;
template <>
struct LanesOf<1> {
  typedef double type;  // one lane: the scalar kernel
};
template <>
struct LanesOf<2> {
  typedef double type __attribute__((vector_size(16)));
};
template <>
struct LanesOf<4> {
  typedef double type __attribute__((vector_size(32)));
};
template <>
struct LanesOf<8> {
  typedef double type __attribute__((vector_size(64)));
};
template <int W>
using Lanes = typename LanesOf<W>::type;

/// kLanes<T> consecutive doubles as one value.
template <class T>
inline T load_lanes(const double* p) {
  T r;
  std::memcpy(&r, p, sizeof(T));
  return r;
}

/// One lane of a frame as a scalar Frame (kept per element for pass 3).
template <class T>
inline void lane_frame(const FrameT<T>& f, int l, Frame& o) {
  for (int i = 0; i < 3; ++i) {
    o.e1[i] = lane(f.e1[i], l);
    o.e2[i] = lane(f.e2[i], l);
    o.e3[i] = lane(f.e3[i], l);
  }
  for (int a = 0; a < 4; ++a) {
    o.xl[a] = lane(f.xl[a], l);
    o.yl[a] = lane(f.yl[a], l);
    o.bx[a] = lane(f.bx[a], l);
    o.by[a] = lane(f.by[a], l);
  }
  o.area = lane(f.area, l);
}
/// The inverse: element l of the pack takes the scalar frame o.
template <class T>
inline void set_lane_frame(FrameT<T>& f, int l, const Frame& o) {
  for (int i = 0; i < 3; ++i) {
    set_lane(f.e1[i], l, o.e1[i]);
    set_lane(f.e2[i], l, o.e2[i]);
    set_lane(f.e3[i], l, o.e3[i]);
  }
  for (int a = 0; a < 4; ++a) {
    set_lane(f.xl[a], l, o.xl[a]);
    set_lane(f.yl[a], l, o.yl[a]);
    set_lane(f.bx[a], l, o.bx[a]);
    set_lane(f.by[a], l, o.by[a]);
  }
  set_lane(f.area, l, o.area);
}

/// Membrane strain increment over dt in the frame at x^n (engineering shear in de3): the rate
/// on the mid-step frame fh from the velocities v[3 a + i], turned into the frame fn,
/// D_n = M D_h M^T with M_ab = e^n_a . e^h_b.
template <class T>
inline void strain_increment(const FrameT<T>& fh, const FrameT<T>& fn, const T* v, double dt,
                             T& de0, T& de1, T& de3) {
  T d11 = T{}, d22 = T{}, d12 = T{};
  for (int a = 0; a < 4; ++a) {
    const T vx = dot3t(v + 3 * a, fh.e1), vy = dot3t(v + 3 * a, fh.e2);
    d11 += fh.bx[a] * vx;
    d22 += fh.by[a] * vy;
    d12 += fh.by[a] * vx + fh.bx[a] * vy;
  }
  const T inv2a = 1.0 / (2.0 * fh.area);
  d11 *= inv2a;
  d22 *= inv2a;
  d12 *= 0.5 * inv2a;
  const T m11 = dot3t(fn.e1, fh.e1), m12 = dot3t(fn.e1, fh.e2);
  const T m21 = dot3t(fn.e2, fh.e1), m22 = dot3t(fn.e2, fh.e2);
  const T dn11 = m11 * m11 * d11 + 2.0 * m11 * m12 * d12 + m12 * m12 * d22;
  const T dn22 = m21 * m21 * d11 + 2.0 * m21 * m22 * d12 + m22 * m22 * d22;
  const T dn12 = m11 * m21 * d11 + (m11 * m22 + m12 * m21) * d12 + m12 * m22 * d22;
  de0 = dn11 * dt;
  de1 = dn22 * dt;
  de3 = 2.0 * dn12 * dt;
}

/// Arguments (sy, sx) of the in-plane angle atan2(sy, sx) by which the stress components,
/// written in the frame at x^{n-1} (fp), must turn to be written in the frame at x^n (fn) when
/// the stress follows the material spin: the 2x2 block of P = F_n^T Q F_{n-1}, Q the
/// Hughes-Winget rotation of the mid-step spin. The spin comes from the membrane velocity
/// gradient on the mid-step frame fh; the normal fibre is taken to turn with the surface (no
/// transverse shear), which gives the out-of-plane spin components.
template <class T>
inline void spin_args(const FrameT<T>& fp, const FrameT<T>& fh, const FrameT<T>& fn,
                      const T* v, double dt, T& sy, T& sx) {
  const T inv2a = 1.0 / (2.0 * fh.area);
  T l[3][2] = {{T{}, T{}}, {T{}, T{}}, {T{}, T{}}};  // dv_i/dx_beta in the mid-step frame
  const T* eh[3] = {fh.e1, fh.e2, fh.e3};
  for (int a = 0; a < 4; ++a)
    for (int i = 0; i < 3; ++i) {
      const T vi = dot3t(v + 3 * a, eh[i]);
      l[i][0] += fh.bx[a] * vi * inv2a;
      l[i][1] += fh.by[a] * vi * inv2a;
    }
  // A = W dt / 2 with W_12 = (L_12 - L_21)/2, W_13 = -L_31, W_23 = -L_32.
  T am[3][3];
  for (auto& r : am)
    for (auto& c : r) c = T{};
  am[0][1] = 0.25 * dt * (l[0][1] - l[1][0]);
  am[0][2] = -0.5 * dt * l[2][0];
  am[1][2] = -0.5 * dt * l[2][1];
  am[1][0] = -am[0][1];
  am[2][0] = -am[0][2];
  am[2][1] = -am[1][2];
  const T w2 = am[0][1] * am[0][1] + am[0][2] * am[0][2] + am[1][2] * am[1][2];
  T q[3][3];  // Q = I + 2 (A + A^2) / (1 + |w|^2), the Cayley form of Hughes-Winget
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T a2 = T{};
      for (int k = 0; k < 3; ++k) a2 += am[i][k] * am[k][j];
      q[i][j] = (i == j ? 1.0 : 0.0) + 2.0 * (am[i][j] + a2) / (1.0 + w2);
    }
  const T* en[2] = {fn.e1, fn.e2};
  const T* ep[2] = {fp.e1, fp.e2};
  T m1[2][3], m2[3][2];
  for (int i = 0; i < 3; ++i)
    for (int al = 0; al < 2; ++al) {
      m1[al][i] = dot3t(en[al], eh[i]);
      m2[i][al] = dot3t(eh[i], ep[al]);
    }
  T p[2][2];
  for (int al = 0; al < 2; ++al)
    for (int be = 0; be < 2; ++be) {
      T acc = T{};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) acc += m1[al][i] * q[i][j] * m2[j][be];
      p[al][be] = acc;
    }
  // Nearest rotation of the 2x2 block (it is one exactly unless the plane warps).
  sy = p[1][0] - p[0][1];
  sx = p[0][0] + p[1][1];
}

}  // namespace weft::shell
