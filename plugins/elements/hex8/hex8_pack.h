/// hex8: a pack of W elements' values side by side (one lane per element), for kernels written
/// once as templates over the value type (double: one element; Pack<W>: W elements).
///
/// Why: the constant-stress hexahedron's kernel is short sums over 8 nodes; one element at a
/// time the compiler can only vectorise across nodes, through the node relabelings (shuffles).
/// Across elements every operation is the same vertical one in each lane. Each operator works
/// lane by lane with the scalar operation (no reassociation, no fused multiply-add the scalar
/// code would not use), so a template instantiated with Pack<W> gives, in every lane, the bits
/// the double instantiation gives for that element: the results do not depend on the pack an
/// element falls into, on the block size or on the thread count.
#pragma once

#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// The operators must inline into the kernels: called, each returns its pack through memory
// and nothing vectorises across them (measured: 22 % of the Taylor run in the operators).
#define WEFT_HEX8_INLINE inline __attribute__((always_inline))

namespace weft_hex8 {

template <int W>
struct alignas(8 * W) Pack {
  double v[W];

  Pack() = default;
  // A broadcast constant (0.0, a time step): every lane the same value.
  WEFT_HEX8_INLINE Pack(double s) {  // NOLINT(google-explicit-constructor): written like a double in the kernels
    for (int l = 0; l < W; ++l) v[l] = s;
  }
  WEFT_HEX8_INLINE double& operator[](int l) { return v[l]; }
  WEFT_HEX8_INLINE double operator[](int l) const { return v[l]; }

  WEFT_HEX8_INLINE Pack& operator+=(const Pack& o) {
    for (int l = 0; l < W; ++l) v[l] += o.v[l];
    return *this;
  }
  WEFT_HEX8_INLINE Pack& operator-=(const Pack& o) {
    for (int l = 0; l < W; ++l) v[l] -= o.v[l];
    return *this;
  }
  WEFT_HEX8_INLINE Pack& operator*=(const Pack& o) {
    for (int l = 0; l < W; ++l) v[l] *= o.v[l];
    return *this;
  }
  WEFT_HEX8_INLINE Pack& operator/=(const Pack& o) {
    for (int l = 0; l < W; ++l) v[l] /= o.v[l];
    return *this;
  }
};

#define WEFT_HEX8_PACK_OP(OP)                                                   \
  template <int W>                                                              \
  WEFT_HEX8_INLINE Pack<W> operator OP(const Pack<W>& a, const Pack<W>& b) {              \
    Pack<W> r;                                                                  \
    for (int l = 0; l < W; ++l) r.v[l] = a.v[l] OP b.v[l];                      \
    return r;                                                                   \
  }                                                                             \
  template <int W>                                                              \
  WEFT_HEX8_INLINE Pack<W> operator OP(const Pack<W>& a, double b) {                      \
    Pack<W> r;                                                                  \
    for (int l = 0; l < W; ++l) r.v[l] = a.v[l] OP b;                           \
    return r;                                                                   \
  }                                                                             \
  template <int W>                                                              \
  WEFT_HEX8_INLINE Pack<W> operator OP(double a, const Pack<W>& b) {                      \
    Pack<W> r;                                                                  \
    for (int l = 0; l < W; ++l) r.v[l] = a OP b.v[l];                           \
    return r;                                                                   \
  }
WEFT_HEX8_PACK_OP(+)
WEFT_HEX8_PACK_OP(-)
WEFT_HEX8_PACK_OP(*)
WEFT_HEX8_PACK_OP(/)
#undef WEFT_HEX8_PACK_OP

template <int W>
WEFT_HEX8_INLINE Pack<W> operator-(const Pack<W>& a) {
  Pack<W> r;
  for (int l = 0; l < W; ++l) r.v[l] = -a.v[l];
  return r;
}

/// Lane-wise square root. sqrt is correctly rounded (IEEE 754), so the packed instruction gives
/// each lane the bits of std::sqrt; written with the intrinsic because the library call's errno
/// path keeps the compiler from packing the loop.
template <int W>
WEFT_HEX8_INLINE Pack<W> vsqrt(const Pack<W>& a) {
  Pack<W> r;
#if defined(__SSE2__)
  if constexpr (W % 2 == 0) {
    for (int l = 0; l < W; l += 2) _mm_storeu_pd(r.v + l, _mm_sqrt_pd(_mm_loadu_pd(a.v + l)));
    return r;
  }
#endif
  for (int l = 0; l < W; ++l) r.v[l] = std::sqrt(a.v[l]);
  return r;
}

/// Lane l of a value: the value itself for a double, its lane for a pack.
inline double lane(double x, int) { return x; }
template <int W>
inline double lane(const Pack<W>& x, int l) {
  return x.v[l];
}

}  // namespace weft_hex8
