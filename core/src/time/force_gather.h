#pragma once
// The nodal gather of the element forces (compute_forces, the step check's operator): node i
// sums the triplets elem_force[incidence[k] ..] for k in [inc_ptr[i], inc_ptr[i + 1]), in
// that order, starting from +0.
//
// Why grouped: a loop whose trip count is the node's incidence count (1 .. 8, changing from
// node to node at the mesh's edges and corners) ends in a mispredicted branch per node, and
// the compiler cannot unroll it. The nodes are taken here in groups of equal count, each
// group by a loop with the count fixed at compile time (fully unrolled, no branch per
// incidence). Each node's sum is the same sequence of additions as before, so the result
// keeps its bits; only the order in which nodes are visited changes, and nodes are
// independent.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace weft {

class ForceGather {
 public:
  /// Counts of up to kMax get their own unrolled loop; nodes with more take the generic one.
  static constexpr int kMax = 8;

  /// From the incidence lists of nn nodes (node i: incidence[inc_ptr[i] .. inc_ptr[i + 1])).
  /// The lists are copied in the visiting order, so the sum reads them as one stream.
  /// src_size: the length of the arrays sum() reads (the AVX2 loops read one double past a
  /// triplet: a node with a triplet at the very end goes to the generic loop).
  void build(const std::vector<int64_t>& inc_ptr, const std::vector<int64_t>& incidence,
             int64_t nn, size_t src_size) {
#if defined(__x86_64__)
    avx2_ = __builtin_cpu_supports("avx2");
#endif
    std::vector<int64_t> n_of(kMax + 2, 0);
    auto slot = [&](int64_t i) {
      const int64_t c = inc_ptr[i + 1] - inc_ptr[i];
      for (int64_t k = inc_ptr[i]; k < inc_ptr[i + 1]; ++k)
        if (static_cast<size_t>(incidence[k]) + 4 > src_size) return int64_t{kMax + 1};
      return c <= kMax ? c : kMax + 1;
    };
    for (int64_t i = 0; i < nn; ++i) n_of[slot(i)]++;
    start_.assign(kMax + 3, 0);
    for (int c = 0; c <= kMax + 1; ++c) start_[c + 1] = start_[c] + n_of[c];
    order_.assign(nn, 0);
    std::vector<int64_t> fill(start_.begin(), start_.end() - 1);
    for (int64_t i = 0; i < nn; ++i)  // ascending within a group
      order_[fill[slot(i)]++] = static_cast<int32_t>(i);
    flat_.clear();
    flat_.reserve(incidence.size());
    base_.assign(kMax + 3, 0);
    tail_ptr_.assign(1, 0);
    for (int c = 0; c <= kMax + 1; ++c) {
      base_[c] = static_cast<int64_t>(flat_.size());
      for (int64_t q = start_[c]; q < start_[c + 1]; ++q) {
        const int64_t i = order_[q];
        for (int64_t k = inc_ptr[i]; k < inc_ptr[i + 1]; ++k) flat_.push_back(incidence[k]);
        if (c == kMax + 1) tail_ptr_.push_back(static_cast<int64_t>(flat_.size()) - base_[c]);
      }
    }
  }

  /// out[3 i + c] = sum over node i's incidences of src[incidence[k] + c] (c = 0, 1, 2), from
  /// +0 in incidence order. Thread-count independent (each node summed by one thread).
  void sum(const double* src, double* out) const {
#pragma omp parallel
    {
#if defined(__x86_64__)
      if (avx2_) {
        groups_avx2(src, out);
      } else
#endif
      {
        group<0>(src, out);
        group<1>(src, out);
        group<2>(src, out);
        group<3>(src, out);
        group<4>(src, out);
        group<5>(src, out);
        group<6>(src, out);
        group<7>(src, out);
        group<8>(src, out);
      }
      static_assert(kMax == 8, "one group<C> per count up to kMax");
      const int64_t b = start_[kMax + 1], e = start_[kMax + 2];
      const int64_t* flat = flat_.data() + base_[kMax + 1];
#pragma omp for schedule(static) nowait
      for (int64_t q = b; q < e; ++q) {
        const int64_t i = order_[q];
        sum_node(src, flat + tail_ptr_[q - b], tail_ptr_[q - b + 1] - tail_ptr_[q - b], out + 3 * i);
      }
    }
  }

  /// Bytes held (the solver's memory line).
  size_t bytes() const {
    return order_.size() * sizeof(int32_t) +
           (start_.size() + base_.size() + tail_ptr_.size() + flat_.size()) * sizeof(int64_t);
  }

 private:
  template <int C>
  void group(const double* src, double* out) const {
    const int64_t b = start_[C], e = start_[C + 1];
    const int64_t* flat = flat_.data() + base_[C];
#pragma omp for schedule(static) nowait
    for (int64_t q = b; q < e; ++q) {
      const int64_t i = order_[q];
      sum_node(src, flat + (q - b) * C, C, out + 3 * i);
    }
  }

  /// One node's sum over its n incidences k[0 .. n), from +0 in that order (n is the constant
  /// C in group<C>, where the inlined loop unrolls; the count of each node in the last group).
  static inline void sum_node(const double* src, const int64_t* k, int64_t n, double* o) {
    double fx = 0, fy = 0, fz = 0;
    for (int64_t c = 0; c < n; ++c) {
      const double* f = src + k[c];
      fx += f[0];
      fy += f[1];
      fz += f[2];
    }
    o[0] = fx;
    o[1] = fy;
    o[2] = fz;
  }

#if defined(__x86_64__)
  /// The groups of counts 1 .. kMax with one 4-lane AVX2 addition per incidence (x, y, z and
  /// a discarded fourth lane, the next triplet's x): the same additions per component, so
  /// the same bits. flatten: group_v<C> is inlined here and compiled for AVX2 only here.
  __attribute__((target("avx2"), flatten)) void groups_avx2(const double* src,
                                                            double* out) const {
    group<0>(src, out);
    group_v<1>(src, out);
    group_v<2>(src, out);
    group_v<3>(src, out);
    group_v<4>(src, out);
    group_v<5>(src, out);
    group_v<6>(src, out);
    group_v<7>(src, out);
    group_v<8>(src, out);
  }
  template <int C>
  void group_v(const double* src, double* out) const {
    typedef double V __attribute__((vector_size(32)));
    const int64_t b = start_[C], e = start_[C + 1];
    const int64_t* flat = flat_.data() + base_[C];
#pragma omp for schedule(static) nowait
    for (int64_t q = b; q < e; ++q) {
      const int64_t i = order_[q];
      const int64_t* k = flat + (q - b) * C;
      V f = {0.0, 0.0, 0.0, 0.0};
      for (int c = 0; c < C; ++c) {
        V t;
        std::memcpy(&t, src + k[c], sizeof t);
        f += t;
      }
      out[3 * i] = f[0];
      out[3 * i + 1] = f[1];
      out[3 * i + 2] = f[2];
    }
  }
  bool avx2_ = false;
#endif

  std::vector<int32_t> order_;     // nodes by incidence count, ascending within a count
  std::vector<int64_t> start_;     // group c (count c, kMax + 1: more) is order_[start_[c] ..)
  std::vector<int64_t> flat_;      // the incidence lists in order_'s order
  std::vector<int64_t> base_;      // group c's lists start at flat_[base_[c]]
  std::vector<int64_t> tail_ptr_;  // the last group's lists, relative to base_[kMax + 1]
};

}  // namespace weft
