#pragma once
// A lower bound of the distance from a point to a master segment from a box in the segment's
// own frame, made once a cycle for each segment (penalty_surface.cpp, force(); issue 9, cont23).
//
// Why: force() passes over a candidate whose distance bound shows it cannot outrank the best
// found. The axis-aligned box of its nodes and the slab of its plane (geometry.h) miss the
// in-plane offset of a node from a tilted segment: on the bench's sagging layers the bound of
// most projected candidates was 25-250 um below their distance (12 layers, 300 cycles; the
// candidates lost by about as much). The frame box (plane normal n, two in-plane axes e1, e2
// along the segment's mean edges) sees that offset. Made from the four nodes in every
// candidate test it cost what it saved (bench/README.md, cont22); made once a cycle a test
// reads one contiguous record and makes three dot products.
//
// The bound is exact: a bilinear quad (or triangle) lies in the convex hull of its nodes, the
// hull in the box |(y - c).e_k| <= a_k (c the middle and a_k half the range of the node offsets
// along e_k), and the
// distance from p to that box, with e1, e2, n orthonormal, is sqrt(sum_k max(0, |(p - c).e_k|
// - a_k)^2). The extents are made a little larger (kFrameSlack of the node offsets and an
// absolute pad) than the computed offsets, so the round-off of the computed frame, offsets
// and bound stays below the distance round-off force() takes off every bound.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "geometry.h"

namespace penalty_surface {

struct SegmentFrame {
  double c[3];     // centre of the box
  double e[3][3];  // e1, e2 (in-plane), n (normal); orthonormal
  double a[3];     // half extents along e1, e2, n (infinite: no bound, a degenerate segment)
};

inline constexpr double kFrameSlack = 1e-12;

// The frame of segment seg (4 node indices, node 3 == node 4 a triangle) at positions xs;
// pad: an absolute length added to the extents (force() gives the distance round-off).
inline void make_frame(const double* xs, const int32_t* seg, double pad, SegmentFrame& f) {
  const V3 x1 = load(xs, seg[0]), x2 = load(xs, seg[1]), x3 = load(xs, seg[2]),
           x4 = load(xs, seg[3]);
  const bool tri = seg[2] == seg[3];
  const V3 c = tri ? (1.0 / 3.0) * (x1 + x2 + x3) : 0.25 * (x1 + x2 + x3 + x4);
  f.c[0] = c.x;
  f.c[1] = c.y;
  f.c[2] = c.z;
  V3 n = tri ? cross(x2 - x1, x3 - x1) : cross(x3 - x1, x4 - x2);
  const double nn = norm(n);
  // Mean xi edge (triangle: the first edge), made orthogonal to n.
  V3 t = tri ? x2 - x1 : (x2 + x3) - (x1 + x4);
  bool ok = nn > 0.0;
  V3 e1{}, e2{};
  if (ok) {
    n = (1.0 / nn) * n;
    t = t - dot(t, n) * n;
    const double tn = norm(t);
    ok = tn > 0.0;
    if (ok) {
      e1 = (1.0 / tn) * t;
      e2 = cross(n, e1);
    }
  }
  if (!ok) {
    const double inf = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      f.e[k][0] = f.e[k][1] = f.e[k][2] = 0.0;
      f.a[k] = inf;
    }
    return;
  }
  // The box's centre: the middle of the nodes' offset range along each axis (a warped quad's
  // centroid lies off the middle of its normal range, so a box about it would be looser).
  const V3 axes[3] = {e1, e2, n};
  const V3 nodes[4] = {x1, x2, x3, x4};
  V3 centre = c;
  double half[3];
  for (int k = 0; k < 3; ++k) {
    double lo = 0.0, hi = 0.0;
    for (const V3& xi : nodes) {
      const double o = dot(xi - c, axes[k]);
      lo = std::min(lo, o);
      hi = std::max(hi, o);
    }
    centre = centre + (0.5 * (lo + hi)) * axes[k];
    half[k] = 0.5 * (hi - lo);
  }
  f.c[0] = centre.x;
  f.c[1] = centre.y;
  f.c[2] = centre.z;
  for (int k = 0; k < 3; ++k) {
    f.e[k][0] = axes[k].x;
    f.e[k][1] = axes[k].y;
    f.e[k][2] = axes[k].z;
    // The slack covers the round-off of the offsets and of the shifted centre (a few ulps of
    // the coordinates; pad, the distance round-off, is 64 of them).
    f.a[k] = half[k] * (1.0 + kFrameSlack) + pad;
  }
}

// Lower bound of the distance from p to the segment of frame f (0 where p lies in its box).
inline double frame_distance(V3 p, const SegmentFrame& f) {
  const double d[3] = {p.x - f.c[0], p.y - f.c[1], p.z - f.c[2]};
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double o = std::abs(d[0] * f.e[k][0] + d[1] * f.e[k][1] + d[2] * f.e[k][2]) - f.a[k];
    if (o > 0.0) s += o * o;
  }
  return std::sqrt(s);
}

}  // namespace penalty_surface
