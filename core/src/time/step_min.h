#pragma once
// The smallest element step of one group (pick_dt's common case: no DT2MS mass scaling and no
// ERODE on the step, so the per-element loop only reads): over the live elements, de =
// stable_dt[e] * f * scale with f = 1 where mass_scale is 1 and sqrt(mass_scale) otherwise
// (sqrt(1) = 1 exactly, so f = sqrt(mass_scale) throughout gives the same bits), the smallest
// de and, among the elements with that de, the smallest id.
//
// Why: the general loop in pick_dt tests per element for mass scaling and erosion and keeps a
// running (min, id) through branches; on the membrane sheet it was 2 % of the cycle loop, for a
// pass over 17 bytes per element. The result is the one of that loop: a NaN step is never
// taken (a < b is false), the first step reaching the minimum sets the id and later equal steps
// only lower it, which is the minimum id over the elements whose step equals the minimum.
// Lane-wise (four running pairs, merged at the end) gives the same pair, since a minimum and a
// minimum id over ties do not depend on the order the elements are visited in.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace weft {

struct StepMin {
  double dt = std::numeric_limits<double>::infinity();
  int64_t id = std::numeric_limits<int64_t>::max();  // max: no live element with a finite step
};

namespace step_min_detail {
// One element into a running pair (the general loop's comparison).
inline void take(StepMin& m, double de, int64_t id) {
  if (de < m.dt) {
    m.dt = de;
    m.id = id;
  } else if (de == m.dt && id < m.id) {
    m.id = id;
  }
}
// Elements [b, e) one by one.
inline void scalar(StepMin& m, const double* sdt, const double* ms, const uint8_t* alive,
                   const int64_t* ids, double scale, int64_t b, int64_t e) {
  for (int64_t i = b; i < e; ++i) {
    if (!alive[i]) continue;
    const double f = ms[i] == 1.0 ? 1.0 : std::sqrt(ms[i]);
    take(m, sdt[i] * f * scale, ids[i]);
  }
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) inline StepMin avx2(const double* sdt, const double* ms,
                                                    const uint8_t* alive, const int64_t* ids,
                                                    double scale, int64_t n) {
  typedef double V __attribute__((vector_size(32)));
  typedef int64_t I __attribute__((vector_size(32)));
  const double inf = std::numeric_limits<double>::infinity();
  V mdt = {inf, inf, inf, inf};
  I mid = {INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX};
  const V vs = {scale, scale, scale, scale};
  const int64_t n4 = n & ~int64_t{3};
  for (int64_t i = 0; i < n4; i += 4) {
    V s, m;
    I id;
    std::memcpy(&s, sdt + i, sizeof s);
    std::memcpy(&m, ms + i, sizeof m);
    std::memcpy(&id, ids + i, sizeof id);
    const I live = {alive[i] ? -1 : 0, alive[i + 1] ? -1 : 0, alive[i + 2] ? -1 : 0,
                    alive[i + 3] ? -1 : 0};
    const V r = __builtin_ia32_sqrtpd256(m);  // correctly rounded, as std::sqrt
    const V de = s * r * vs;
    const I lt = (de < mdt) & live;
    const I eq = (de == mdt) & live & (id < mid);
    mdt = lt ? de : mdt;
    mid = (lt | eq) ? id : mid;
  }
  StepMin out;
  for (int k = 0; k < 4; ++k) {
    if (mid[k] == INT64_MAX) continue;  // lane never took an element
    take(out, mdt[k], mid[k]);
  }
  scalar(out, sdt, ms, alive, ids, scale, n4, n);
  return out;
}
#endif
}  // namespace step_min_detail

inline StepMin group_step_min(const double* sdt, const double* ms, const uint8_t* alive,
                              const int64_t* ids, double scale, int64_t n) {
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return step_min_detail::avx2(sdt, ms, alive, ids, scale, n);
#endif
  StepMin out;
  step_min_detail::scalar(out, sdt, ms, alive, ids, scale, 0, n);
  return out;
}

}  // namespace weft
