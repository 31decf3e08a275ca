#pragma once
// The corotational frame of a 4-node shell (or a degenerate triangle: node 4 = node 3) and the
// one-point in-plane gradient at its centre (Belytschko-Tsay 1984, eq. 14), shared by the
// membrane and the bending shell so both see the same frame, to the bit.
#include <cmath>

namespace weft::shell {

/// The frame of one element (T = double) or of a pack of elements side by side, one per lane
/// (T = a GCC vector of doubles, shell_membrane's membrane_pack.h): one text for both, so the
/// lanes compute what the scalar code computes, operation for operation.
template <class T>
struct FrameT {
  T e1[3], e2[3], e3[3];
  T xl[4], yl[4];  ///< local in-plane coordinates relative to node 1
  T bx[4], by[4];  ///< 2A dN/dx, 2A dN/dy at the centre
  T area;
};
using Frame = FrameT<double>;

inline double dot3(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// Lane l of a value and its assignment: the value itself for a double, its lane for a vector.
inline double lane(double x, int) { return x; }
template <class V>
inline double lane(const V& x, int l) {
  return x[l];
}
inline void set_lane(double& x, int, double s) { x = s; }
template <class V>
inline void set_lane(V& x, int l, double s) {
  x[l] = s;
}
/// Number of lanes of a value type.
template <class T>
inline constexpr int kLanes = static_cast<int>(sizeof(T) / sizeof(double));

/// Square root per lane. sqrt is correctly rounded (IEEE 754), so the packed instruction (with
/// -fno-math-errno) gives each lane the bits of std::sqrt.
inline double lanes_sqrt(double a) { return std::sqrt(a); }
template <class V>
inline V lanes_sqrt(V a) {
  V r;
  for (int l = 0; l < kLanes<V>; ++l) r[l] = __builtin_sqrt(a[l]);
  return r;
}

template <class T>
inline T dot3t(const T* a, const T* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// x[3*a + i]. e3 along the cross product of the diagonals, e1 along edge 1-2 projected into
/// the plane. ok[lane] = 0 where the element has no area or edge 1-2 has no length in the
/// plane (the frame is then garbage), 1 elsewhere.
template <class T>
inline void make_frame_t(const T* x, FrameT<T>& f, double* ok) {
  T d13[3], d24[3], r12[3];
  for (int i = 0; i < 3; ++i) {
    d13[i] = x[6 + i] - x[i];
    d24[i] = x[9 + i] - x[3 + i];
    r12[i] = x[3 + i] - x[i];
  }
  const T nrm[3] = {d13[1] * d24[2] - d13[2] * d24[1], d13[2] * d24[0] - d13[0] * d24[2],
                    d13[0] * d24[1] - d13[1] * d24[0]};
  const T nl = lanes_sqrt(dot3t(nrm, nrm));
  for (int i = 0; i < 3; ++i) f.e3[i] = nrm[i] / nl;
  const T r3 = dot3t(r12, f.e3);
  for (int i = 0; i < 3; ++i) f.e1[i] = r12[i] - r3 * f.e3[i];
  const T l1 = lanes_sqrt(dot3t(f.e1, f.e1));
  for (int i = 0; i < 3; ++i) f.e1[i] /= l1;
  f.e2[0] = f.e3[1] * f.e1[2] - f.e3[2] * f.e1[1];
  f.e2[1] = f.e3[2] * f.e1[0] - f.e3[0] * f.e1[2];
  f.e2[2] = f.e3[0] * f.e1[1] - f.e3[1] * f.e1[0];
  for (int a = 0; a < 4; ++a) {
    const T r[3] = {x[3 * a] - x[0], x[3 * a + 1] - x[1], x[3 * a + 2] - x[2]};
    f.xl[a] = dot3t(r, f.e1);
    f.yl[a] = dot3t(r, f.e2);
  }
  const T* X = f.xl;
  const T* Y = f.yl;
  f.area = 0.5 * ((X[2] - X[0]) * (Y[3] - Y[1]) + (X[1] - X[3]) * (Y[2] - Y[0]));
  f.bx[0] = Y[1] - Y[3]; f.bx[1] = Y[2] - Y[0]; f.bx[2] = Y[3] - Y[1]; f.bx[3] = Y[0] - Y[2];
  f.by[0] = X[3] - X[1]; f.by[1] = X[0] - X[2]; f.by[2] = X[1] - X[3]; f.by[3] = X[2] - X[0];
  for (int l = 0; l < kLanes<T>; ++l)
    ok[l] = lane(nl, l) > 0.0 && lane(l1, l) > 0.0 && lane(f.area, l) > 0.0 ? 1.0 : 0.0;
}

/// One element's frame; false when it has none (see make_frame_t).
inline bool make_frame(const double* x, Frame& f) {
  double ok;
  make_frame_t(x, f, &ok);
  return ok != 0.0;
}

/// Element output: the stress s (xx yy zz xy yz zx in the frame of the shell at nodes x) in the
/// global frame, S_ij = sum_pq (e_p)_i s_pq (e_q)_j; s as it is where the frame is degenerate.
inline void stress_to_global(const double* x, const double* s, double* o) {
  Frame fr{};
  if (!make_frame(x, fr)) {
    for (int k = 0; k < 6; ++k) o[k] = s[k];
    return;
  }
  const double sl[3][3] = {{s[0], s[3], s[5]}, {s[3], s[1], s[4]}, {s[5], s[4], s[2]}};
  const double* ev[3] = {fr.e1, fr.e2, fr.e3};
  auto comp = [&](int i, int j) {
    double acc = 0.0;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) acc += ev[p][i] * sl[p][q] * ev[q][j];
    return acc;
  };
  o[0] = comp(0, 0);
  o[1] = comp(1, 1);
  o[2] = comp(2, 2);
  o[3] = comp(0, 1);
  o[4] = comp(1, 2);
  o[5] = comp(2, 0);
}

}  // namespace weft::shell
