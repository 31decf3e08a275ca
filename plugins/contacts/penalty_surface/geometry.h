#pragma once
/// Geometry shared by the contact passes of penalty_surface: small vectors, the closest point
/// of a point on a segment (bilinear quad or triangle), segment areas, and a hashed uniform grid
/// of segment boxes (the bucket sort: O(n) build, O(1) lookups).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace penalty_surface {

struct V3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 load(const double* p, int32_t i) { return {p[3 * i], p[3 * i + 1], p[3 * i + 2]}; }


/// Closest point of a point on one segment.
struct Projection {
  double shape[4] = {0, 0, 0, 0};  ///< N_i at the closest point
  double xi = 0.0, eta = 0.0;      ///< natural coords (triangle: r, s)
  V3 point;                        ///< closest point on the segment
  V3 normal;                       ///< unit segment normal at the point (node order, RH rule)
  double distance = 0.0;           ///< |p - point|
  bool inside = false;             ///< the projection lies inside (not clamped to an edge)
};

/// Closest point on the straight edge a-b: parameter in [0, 1].
inline double edge_param(V3 p, V3 a, V3 b) {
  const V3 e = b - a;
  const double ee = dot(e, e);
  if (ee <= 0.0) return 0.0;
  return std::clamp(dot(p - a, e) / ee, 0.0, 1.0);
}

/// Triangle x = x1 + r (x2 - x1) + s (x3 - x1): plane projection, else the nearest edge.
inline void project_triangle(V3 p, const V3 (&x)[4], Projection& out) {
  const V3 e1 = x[1] - x[0], e2 = x[2] - x[0], d = p - x[0];
  const V3 n = cross(e1, e2);
  const double nn = norm(n);
  out.normal = nn > 0.0 ? (1.0 / nn) * n : V3{0, 0, 1};
  const double a11 = dot(e1, e1), a12 = dot(e1, e2), a22 = dot(e2, e2);
  const double b1 = dot(d, e1), b2 = dot(d, e2), det = a11 * a22 - a12 * a12;
  double r = 0.0, s = 0.0;
  if (det > 0.0) {
    r = (a22 * b1 - a12 * b2) / det;
    s = (a11 * b2 - a12 * b1) / det;
  }
  out.inside = det > 0.0 && r >= 0.0 && s >= 0.0 && r + s <= 1.0;
  if (!out.inside) {
    // Nearest of the three edges (corners (r, s) = (0,0), (1,0), (0,1)).
    const double cr[3] = {0, 1, 0}, cs[3] = {0, 0, 1};
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const int k2 = (k + 1) % 3;
      const double t = edge_param(p, x[k], x[k2]);
      const V3 c = x[k] + t * (x[k2] - x[k]);
      const double dist = norm(p - c);
      if (dist < best) {
        best = dist;
        r = cr[k] + t * (cr[k2] - cr[k]);
        s = cs[k] + t * (cs[k2] - cs[k]);
      }
    }
  }
  out.xi = r;
  out.eta = s;
  out.shape[0] = 1.0 - r - s;
  out.shape[1] = r;
  out.shape[2] = s;
  out.shape[3] = 0.0;
  out.point = x[0] + r * e1 + s * e2;
  out.distance = norm(p - out.point);
}

inline void bilinear_shape(double xi, double eta, double (&n)[4]) {
  n[0] = 0.25 * (1 - xi) * (1 - eta);
  n[1] = 0.25 * (1 + xi) * (1 - eta);
  n[2] = 0.25 * (1 + xi) * (1 + eta);
  n[3] = 0.25 * (1 - xi) * (1 + eta);
}

/// Bilinear quad: Newton on (xi, eta) for min |x(xi, eta) - p|^2; a result outside [-1, 1]^2
/// is replaced by the nearest point of the four straight edges.
///
/// The Hessian of 1/2 |x - p|^2 is [[x,xi.x,xi, x,xi.x,eta - r.x,xieta], [.., x,eta.x,eta]]
/// (r = p - x; x,xixi = x,etaeta = 0 on a bilinear quad, x,xieta = (x1 - x2 + x3 - x4) / 4 the
/// twist). Gauss-Newton, which weft used, leaves out r.x,xieta: exact for a parallelogram,
/// quadratic on a flat quad (r is normal to it), but on a twisted quad it converges only
/// linearly at a rate |r| |x,xieta| / |x,xi|^2, and not at all where that reaches 1, that is
/// for a point a contact thickness off a segment twisted by a fraction of it. The 12 iterations
/// ran out, the projection counted as outside and the node was resolved on an edge, though it
/// lay over the segment (random points within 0.8 of a 2 x 2 quad whose corners are 0.3 off its
/// plane: 30 % wrong, distances up to 0.59 too long; stacked layers folding under a slug have
/// such segments). With the Hessian's twist term Newton is quadratic there too (0 wrong in
/// 20000 at twists 0.3 and 0.6; 1 % still at a twist of 1.0, the corners a whole half width
/// off the plane, where the early "clearly outside" exit below misjudges paths that leave
/// the segment and come back); where that Hessian is not positive definite (a point beyond the centre of curvature)
/// the Gauss-Newton matrix stands in. A step that raises |r|^2 (an overshoot on a strongly
/// twisted quad) is halved, checked at the next iterate's evaluation, so a step costs no extra
/// evaluation.
// A node just beyond the segment's boundary edge counts as over the segment: two bodies
// pressed together bulge by slightly different amounts, and an edge node that slid 1e-4 of
// an element off the other body's face would otherwise lose its support (a solid face takes
// edge contact only from outside). 1 % of the natural coordinate.
constexpr double kInsideTol = 1e-2;
inline void project_quad(V3 p, const V3 (&x)[4], Projection& out) {
  const V3 twist = 0.25 * ((x[0] - x[1]) + (x[2] - x[3]));  // x,xieta
  double xi = 0.0, eta = 0.0, dx = 0.0, de = 0.0, f_last = INFINITY;
  int halvings = 0;
  bool converged = false;
  for (int it = 0; it < 20; ++it) {
    double n[4];
    bilinear_shape(xi, eta, n);
    const V3 c = n[0] * x[0] + n[1] * x[1] + n[2] * x[2] + n[3] * x[3];
    const V3 r = p - c;
    const double f = dot(r, r);
    if (f > f_last * (1.0 + 1e-12) && halvings < 6) {
      // The last step overshot: go back half of it.
      dx *= 0.5;
      de *= 0.5;
      xi -= dx;
      eta -= de;
      ++halvings;
      continue;
    }
    f_last = f;
    halvings = 0;
    const V3 dxi = 0.25 * ((1 - eta) * (x[1] - x[0]) + (1 + eta) * (x[2] - x[3]));
    const V3 deta = 0.25 * ((1 - xi) * (x[3] - x[0]) + (1 + xi) * (x[2] - x[1]));
    const double a11 = dot(dxi, dxi), a12 = dot(dxi, deta), a22 = dot(deta, deta);
    double h12 = a12 - dot(r, twist);
    double det = a11 * a22 - h12 * h12;
    if (!(det > 1e-2 * a11 * a22)) {
      h12 = a12;
      det = a11 * a22 - a12 * a12;
    }
    if (!(det > 0.0)) break;
    const double b1 = dot(r, dxi), b2 = dot(r, deta);
    dx = (a22 * b1 - h12 * b2) / det;
    de = (a11 * b2 - h12 * b1) / det;
    xi += dx;
    eta += de;
    // Far outside the segment the iterate is of no use: the edges decide.
    if (std::abs(xi) > 4.0 || std::abs(eta) > 4.0) break;
    // Clearly outside: from the third iterate on, beyond the edge tolerance by more than four
    // times the last step. Newton steps shrink from there, so the projection would end outside
    // and the edges decide whatever the remaining iterations do. Halves the iterations on
    // stacked layers (a third of the projections are of candidates the node is not over).
    if (it >= 2 && (std::abs(xi) - 4.0 * std::abs(dx) > 1.0 + kInsideTol ||
                    std::abs(eta) - 4.0 * std::abs(de) > 1.0 + kInsideTol))
      break;
    // Natural coordinates are relative, but the residual p - c carries the round-off of the
    // coordinates themselves (|x| eps): far from the origin a step below 1e-13 is never
    // reached, so 1e-10 (Newton is quadratic here; a further step changes nothing).
    if (std::abs(dx) + std::abs(de) < 1e-10) {
      converged = true;
      break;
    }
  }
  out.inside = converged && std::abs(xi) <= 1.0 + kInsideTol && std::abs(eta) <= 1.0 + kInsideTol;
  if (out.inside) {
    xi = std::clamp(xi, -1.0, 1.0);
    eta = std::clamp(eta, -1.0, 1.0);
  } else {
    const double cx[4] = {-1, 1, 1, -1}, cy[4] = {-1, -1, 1, 1};
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
      const int k2 = (k + 1) % 4;
      const double t = edge_param(p, x[k], x[k2]);
      const double dist = norm(p - (x[k] + t * (x[k2] - x[k])));
      if (dist < best) {
        best = dist;
        xi = cx[k] + t * (cx[k2] - cx[k]);
        eta = cy[k] + t * (cy[k2] - cy[k]);
      }
    }
  }
  bilinear_shape(xi, eta, out.shape);
  out.xi = xi;
  out.eta = eta;
  out.point = out.shape[0] * x[0] + out.shape[1] * x[1] + out.shape[2] * x[2] +
              out.shape[3] * x[3];
  const V3 dxi = 0.25 * ((1 - eta) * (x[1] - x[0]) + (1 + eta) * (x[2] - x[3]));
  const V3 deta = 0.25 * ((1 - xi) * (x[3] - x[0]) + (1 + xi) * (x[2] - x[1]));
  const V3 nrm = cross(dxi, deta);
  const double nn = norm(nrm);
  out.normal = nn > 0.0 ? (1.0 / nn) * nrm : V3{0, 0, 1};
  out.distance = norm(p - out.point);
}

inline void project_segment(V3 p, const double* xs, const int32_t* seg, Projection& out) {
  V3 x[4];
  for (int k = 0; k < 4; ++k) x[k] = load(xs, seg[k]);
  if (seg[2] == seg[3]) project_triangle(p, x, out);
  else project_quad(p, x, out);
}

/// Squared distance of p to the axis-aligned box of the segment's nodes: a lower bound of the
/// distance to any point of the segment (a bilinear quad or a triangle lies in the convex hull
/// of its nodes), so a candidate whose bound exceeds a distance already found can be passed over
/// without its projection. Exact arithmetic on the coordinates (min, max, differences).
inline double box_distance2(V3 p, const double* xs, const int32_t* seg) {
  const double* a = xs + 3 * seg[0];
  const double* b = xs + 3 * seg[1];
  const double* c = xs + 3 * seg[2];
  const double* d = xs + 3 * seg[3];
  const double px[3] = {p.x, p.y, p.z};
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min(std::min(a[k], b[k]), std::min(c[k], d[k]));
    const double hi = std::max(std::max(a[k], b[k]), std::max(c[k], d[k]));
    const double e = px[k] < lo ? lo - px[k] : (px[k] > hi ? px[k] - hi : 0.0);
    s += e * e;
  }
  return s;
}

/// Squared distance of p to the box of a segment's nodes, and the box's squared diagonal.
inline double box_distance2(V3 p, const double* xs, const int32_t* seg, double& diag2) {
  const double px[3] = {p.x, p.y, p.z};
  double s = 0.0;
  diag2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double a = xs[3 * seg[0] + k], b = xs[3 * seg[1] + k], c = xs[3 * seg[2] + k],
                 d = xs[3 * seg[3] + k];
    const double lo = std::min(std::min(a, b), std::min(c, d));
    const double hi = std::max(std::max(a, b), std::max(c, d));
    const double e = px[k] < lo ? lo - px[k] : (px[k] > hi ? px[k] - hi : 0.0);
    s += e * e;
    diag2 += (hi - lo) * (hi - lo);
  }
  return s;
}

/// Lower bound of the distance of p to a segment from its plane: the segment (bilinear quad
/// or triangle) lies in the convex hull of its nodes, so within the slab lo <= (y - x1).n <= hi
/// (n the unit normal of the diagonals' cross product, triangle: of the edges'; lo, hi the
/// least and largest node offset from the plane through x1 along n, 0 included), and p lies at
/// least the distance of (p - x1).n from [lo, hi] from it. Where the box bound of a segment
/// tilted against the axes is loose (sagging fabric layers: a box as high as the segment is
/// wide) this is the distance to the plane less the segment's warp. 0 for a degenerate
/// segment.
inline double slab_distance(V3 p, const double* xs, const int32_t* seg) {
  const V3 x1 = load(xs, seg[0]), x2 = load(xs, seg[1]), x3 = load(xs, seg[2]),
           x4 = load(xs, seg[3]);
  V3 n = seg[2] == seg[3] ? cross(x2 - x1, x3 - x1) : cross(x3 - x1, x4 - x2);
  const double nn = norm(n);
  if (!(nn > 0.0)) return 0.0;
  n = (1.0 / nn) * n;
  const double o2 = dot(x2 - x1, n), o3 = dot(x3 - x1, n), o4 = dot(x4 - x1, n);
  const double lo = std::min({0.0, o2, o3, o4}), hi = std::max({0.0, o2, o3, o4});
  const double s = dot(p - x1, n);
  return s > hi ? s - hi : (s < lo ? lo - s : 0.0);
}

inline double segment_area(const double* xs, const int32_t* seg) {
  const V3 x1 = load(xs, seg[0]), x2 = load(xs, seg[1]), x3 = load(xs, seg[2]),
           x4 = load(xs, seg[3]);
  if (seg[2] == seg[3]) return 0.5 * norm(cross(x2 - x1, x3 - x1));
  return 0.5 * norm(cross(x3 - x1, x4 - x2));
}

/// Axis-aligned bounding box of a segment's nodes, b = (lo xyz, hi xyz); returns its largest
/// extent.
inline double segment_box(const double* x, const int32_t* sg, double (&b)[6]) {
  for (int d = 0; d < 3; ++d) {
    b[d] = INFINITY;
    b[3 + d] = -INFINITY;
  }
  for (int c = 0; c < 4; ++c)
    for (int d = 0; d < 3; ++d) {
      b[d] = std::min(b[d], x[3 * sg[c] + d]);
      b[3 + d] = std::max(b[3 + d], x[3 * sg[c] + d]);
    }
  double extent = 0.0;
  for (int d = 0; d < 3; ++d) extent = std::max(extent, b[3 + d] - b[d]);
  return extent;
}

/// Hashed uniform grid of axis-aligned segment boxes (spatial hashing keeps memory O(segments)
/// for any surface shape). The cell is the largest box extent / `split`, so a box touches at
/// most (split + 1)^3 cells and a point query visits one bucket. A point query tests every box
/// in its bucket: with split 1 a bucket of stacked layers holds the boxes of a whole box-size
/// cube (about 300 for 12 layers 1.3 t apart), with split 3 a tenth of them, for 64 entries a
/// box instead of 8 (penalty_surface's node search: the queries outnumber the boxes).
/// Within a bucket the segments are in increasing id (a segment in two cells of one bucket
/// comes twice, adjacently), whatever the cell size.
class SegmentGrid {
 public:
  /// boxes: [6 n] (lo xyz, hi xyz); segments with alive[g] == 0 (alive may be null) are left out.
  void build(const std::vector<double>& boxes, int32_t n, const uint8_t* alive, int split = 1) {
    build_over(boxes, split, [&](auto&& f) {
      for (int32_t g = 0; g < n; ++g)
        if (!(alive && !alive[g])) f(g);
    });
  }
  /// The same for the segments `ids` only (their boxes in `boxes`).
  void build_subset(const std::vector<double>& boxes, const std::vector<int32_t>& ids, int split = 1) {
    build_over(boxes, split, [&](auto&& f) {
      for (const int32_t g : ids) f(g);
    });
  }

  /// Calls f(g) for every segment whose box holds p (a segment may come twice: two of its
  /// cells can share a bucket).
  template <class F>
  void near_point(V3 p, F&& f) const {
    if (empty_) return;
    const double px[3] = {p.x, p.y, p.z};
    int64_t c[3];
    for (int d = 0; d < 3; ++d) c[d] = static_cast<int64_t>(std::floor((px[d] - origin_[d]) / cell_));
    const uint64_t h = hash(c[0], c[1], c[2]) & mask_;
    for (int32_t it = start_[h]; it < start_[h + 1]; ++it) {
      const int32_t g = items_[it];
      const double* b = &(*boxes_)[6 * g];
      if (px[0] >= b[0] && px[0] <= b[3] && px[1] >= b[1] && px[1] <= b[4] && px[2] >= b[2] &&
          px[2] <= b[5])
        f(g);
    }
  }

  /// Calls f(g) for every segment whose box overlaps the box q (duplicates possible).
  template <class F>
  void near_box(const double (&q)[6], F&& f) const {
    if (empty_) return;
    int64_t c0[3], c1[3];
    cells(q, c0, c1);
    for (int64_t i = c0[0]; i <= c1[0]; ++i)
      for (int64_t j = c0[1]; j <= c1[1]; ++j)
        for (int64_t k = c0[2]; k <= c1[2]; ++k) {
          const uint64_t h = hash(i, j, k) & mask_;
          for (int32_t it = start_[h]; it < start_[h + 1]; ++it) {
            const int32_t g = items_[it];
            const double* b = &(*boxes_)[6 * g];
            if (b[0] <= q[3] && q[0] <= b[3] && b[1] <= q[4] && q[1] <= b[4] && b[2] <= q[5] &&
                q[2] <= b[5])
              f(g);
          }
        }
  }

 private:
  template <class Each>
  void build_over(const std::vector<double>& boxes, int split, Each&& each) {
    boxes_ = &boxes;
    double lo[3] = {INFINITY, INFINITY, INFINITY};
    double extent = 0.0;
    int32_t n_alive = 0;
    each([&](int32_t g) {
      ++n_alive;
      const double* b = &boxes[6 * g];
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], b[d]);
        extent = std::max(extent, b[3 + d] - b[d]);
      }
    });
    empty_ = n_alive == 0;
    if (empty_) return;
    cell_ = extent > 0.0 ? extent / std::max(split, 1) : 1.0;
    for (int d = 0; d < 3; ++d) origin_[d] = lo[d];
    // About 4 buckets per occupied cell: a box of extent e has (e / cell + 1)^3 cells, on a
    // surface about (e / cell + 1)^2 of them its own (the neighbours share the rest).
    const uint64_t per_box = static_cast<uint64_t>((std::max(split, 1) + 1) * (std::max(split, 1) + 1));
    uint64_t buckets = 64;
    while (buckets < per_box * static_cast<uint64_t>(n_alive)) buckets <<= 1;
    mask_ = buckets - 1;
    start_.assign(buckets + 1, 0);
    // Counting sort into buckets: count, prefix sum, fill.
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) {
        for (uint64_t b = 0; b < buckets; ++b) start_[b + 1] += start_[b];
        items_.assign(static_cast<size_t>(start_[buckets]), -1);
        fill_.assign(start_.begin(), start_.end() - 1);
      }
      each([&](int32_t g) {
        int64_t c0[3], c1[3];
        cells(&boxes[6 * g], c0, c1);
        for (int64_t i = c0[0]; i <= c1[0]; ++i)
          for (int64_t j = c0[1]; j <= c1[1]; ++j)
            for (int64_t q = c0[2]; q <= c1[2]; ++q) {
              const uint64_t h = hash(i, j, q) & mask_;
              if (pass == 0) ++start_[h + 1];
              else items_[fill_[h]++] = g;
            }
      });
    }
  }

  static uint64_t hash(int64_t i, int64_t j, int64_t k) {
    return static_cast<uint64_t>(i) * 73856093ULL ^ static_cast<uint64_t>(j) * 19349663ULL ^
           static_cast<uint64_t>(k) * 83492791ULL;
  }
  void cells(const double* b, int64_t (&c0)[3], int64_t (&c1)[3]) const {
    for (int d = 0; d < 3; ++d) {
      c0[d] = static_cast<int64_t>(std::floor((b[d] - origin_[d]) / cell_));
      c1[d] = static_cast<int64_t>(std::floor((b[3 + d] - origin_[d]) / cell_));
    }
  }
  const std::vector<double>* boxes_ = nullptr;
  double origin_[3] = {0, 0, 0};
  double cell_ = 1.0;
  uint64_t mask_ = 0;
  bool empty_ = true;
  std::vector<int32_t> start_;  // [buckets + 1] CSR offsets
  std::vector<int32_t> items_;  // segment ids
  std::vector<int32_t> fill_;
};

}  // namespace penalty_surface
