#pragma once
// Lane packs of the membrane kernel: the per-element arithmetic of shell_frame.h's make_frame,
// of the strain increment and of the spin correction written once per lane of a pack of W
// elements ([component][lane] arrays, every statement a loop over the lanes), so that the
// compiler runs W elements per SIMD instruction set. Each lane performs the scalar kernel's
// operations in the scalar kernel's order (same association of every sum and product, no
// fused multiply-add: the plugins are built without -ffp-contract=fast targets that have
// FMA), and sqrt and division are correctly rounded in SIMD as in scalar code, so a lane's
// result is the scalar kernel's to the bit (tests/plugin/test_shell_membrane.cpp compares
// the two on random distorted quadrilaterals and triangles). atan2, cos and sin stay libm
// calls per lane: their vector forms round differently.
#include <cmath>

#include "../common/shell_frame.h"

namespace weft::shell {

template <int W>
struct FrameW {
  double e1[3][W], e2[3][W], e3[3][W];
  double xl[4][W], yl[4][W];
  double bx[4][W], by[4][W];
  double area[W];
};

/// W doubles as one GCC vector: +, -, *, / per lane, lowered to the SIMD width the target has
/// (two SSE2 instructions per operation on a 4-lane vector of the baseline x86-64).
/// (An attribute on an alias template is dropped by GCC: one specialisation per width.)
template <int W>
struct LanesOf;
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

template <int W>
inline Lanes<W> lanes_sqrt(Lanes<W> a) {
  Lanes<W> r;
  for (int l = 0; l < W; ++l) r[l] = __builtin_sqrt(a[l]);  // sqrtpd with -fno-math-errno
  return r;
}

template <int W>
inline Lanes<W> dot3v(const Lanes<W>* a, const Lanes<W>* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// make_frame for W lanes: x[3 a + i][lane]; ok[lane] = 0 where make_frame returns false, 1
/// elsewhere. The statements of make_frame, on lane vectors.
template <int W>
inline void make_frames(const double (&xa)[12][W], FrameW<W>& f, double (&ok)[W]) {
  using V = Lanes<W>;
  V x[12];
  for (int k = 0; k < 12; ++k) __builtin_memcpy(&x[k], xa[k], sizeof(V));
  V d13[3], d24[3], r12[3];
  for (int i = 0; i < 3; ++i) {
    d13[i] = x[6 + i] - x[i];
    d24[i] = x[9 + i] - x[3 + i];
    r12[i] = x[3 + i] - x[i];
  }
  const V nrm[3] = {d13[1] * d24[2] - d13[2] * d24[1], d13[2] * d24[0] - d13[0] * d24[2],
                    d13[0] * d24[1] - d13[1] * d24[0]};
  const V nl = lanes_sqrt<W>(dot3v<W>(nrm, nrm));
  V e3[3], e1[3], e2[3];
  for (int i = 0; i < 3; ++i) e3[i] = nrm[i] / nl;
  const V r3 = dot3v<W>(r12, e3);
  for (int i = 0; i < 3; ++i) e1[i] = r12[i] - r3 * e3[i];
  const V l1 = lanes_sqrt<W>(dot3v<W>(e1, e1));
  for (int i = 0; i < 3; ++i) e1[i] /= l1;
  e2[0] = e3[1] * e1[2] - e3[2] * e1[1];
  e2[1] = e3[2] * e1[0] - e3[0] * e1[2];
  e2[2] = e3[0] * e1[1] - e3[1] * e1[0];
  V X[4], Y[4];
  for (int a = 0; a < 4; ++a) {
    const V r[3] = {x[3 * a] - x[0], x[3 * a + 1] - x[1], x[3 * a + 2] - x[2]};
    X[a] = dot3v<W>(r, e1);
    Y[a] = dot3v<W>(r, e2);
  }
  const V area = 0.5 * ((X[2] - X[0]) * (Y[3] - Y[1]) + (X[1] - X[3]) * (Y[2] - Y[0]));
  auto put = [](double* d, V s) { __builtin_memcpy(d, &s, sizeof(V)); };
  for (int i = 0; i < 3; ++i) {
    put(f.e1[i], e1[i]);
    put(f.e2[i], e2[i]);
    put(f.e3[i], e3[i]);
  }
  for (int a = 0; a < 4; ++a) {
    put(f.xl[a], X[a]);
    put(f.yl[a], Y[a]);
  }
  put(f.area, area);
  put(f.bx[0], Y[1] - Y[3]);
  put(f.bx[1], Y[2] - Y[0]);
  put(f.bx[2], Y[3] - Y[1]);
  put(f.bx[3], Y[0] - Y[2]);
  put(f.by[0], X[3] - X[1]);
  put(f.by[1], X[0] - X[2]);
  put(f.by[2], X[1] - X[3]);
  put(f.by[3], X[2] - X[0]);
  for (int l = 0; l < W; ++l) ok[l] = nl[l] > 0.0 && l1[l] > 0.0 && area[l] > 0.0 ? 1.0 : 0.0;
}

/// One lane of a pack frame as a scalar Frame (what pass 3 of the kernel reads).
template <int W>
inline void lane_frame(const FrameW<W>& f, int l, Frame& o) {
  for (int i = 0; i < 3; ++i) {
    o.e1[i] = f.e1[i][l];
    o.e2[i] = f.e2[i][l];
    o.e3[i] = f.e3[i][l];
  }
  for (int a = 0; a < 4; ++a) {
    o.xl[a] = f.xl[a][l];
    o.yl[a] = f.yl[a][l];
    o.bx[a] = f.bx[a][l];
    o.by[a] = f.by[a][l];
  }
  o.area = f.area[l];
}

}  // namespace weft::shell
