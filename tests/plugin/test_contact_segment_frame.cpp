// penalty_surface's frame-box bound (segment_frame.h): force() passes over a candidate segment
// whose bound shows it cannot outrank the best found, so the bound must never exceed the
// distance to the segment (else a nearer segment is skipped and the choice changes), and it
// should be tight where the old node-box and slab bounds were loose (a node beside a tilted
// segment). Checked on random sheared, tilted, twisted quads and triangles at random
// orientations against the closest point by projection (project_segment) and by sampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "geometry.h"
#include "segment_frame.h"

namespace {

using penalty_surface::V3;

// force()'s distance round-off at coordinates of magnitude 4: 64 ulps.
constexpr double kRoundOff = 64.0 * 2.220446049250313e-16 * 4.0;

V3 rotate(V3 a, double ax, double ay) {
  const V3 b{a.x, std::cos(ax) * a.y - std::sin(ax) * a.z, std::sin(ax) * a.y + std::cos(ax) * a.z};
  return {std::cos(ay) * b.x + std::sin(ay) * b.z, b.y, -std::sin(ay) * b.x + std::cos(ay) * b.z};
}

// The least distance from p to a 201 x 201 sample of the bilinear quad (or triangle) of
// nodes xs[seg]: an upper estimate of the true distance.
double sampled(V3 p, const double* xs, const int32_t* seg) {
  const V3 x[4] = {penalty_surface::load(xs, seg[0]), penalty_surface::load(xs, seg[1]),
                   penalty_surface::load(xs, seg[2]), penalty_surface::load(xs, seg[3])};
  double best = INFINITY;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 200; ++j) {
      const double xi = -1.0 + i / 100.0, eta = -1.0 + j / 100.0;
      double n[4];
      penalty_surface::bilinear_shape(xi, eta, n);
      const V3 y = n[0] * x[0] + n[1] * x[1] + n[2] * x[2] + n[3] * x[3];
      best = std::min(best, penalty_surface::norm(p - y));
    }
  return best;
}

TEST(ContactSegmentFrame, bound_never_exceeds_the_distance_and_is_tight_beside_tilted_segments) {
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0, tighter = 0;
  for (int c = 0; c < 4000; ++c) {
    const bool tri = c % 5 == 0;
    const bool flat = c % 7 == 1;
    const double shear = flat ? 0.0 : 0.3 * u(rng);
    const double twist = !flat && c % 3 == 0 ? 0.4 * u(rng) : 0.0;
    const double ax = 1.5 * u(rng), ay = 1.5 * u(rng);
    // A 0.5 x 0.5 segment (the bench's elements, in mm) offset from the origin by 3 (the
    // coordinates' magnitude sets the round-off).
    const V3 o{3.0, -2.0, 1.0};
    const V3 local[4] = {{-0.25 + shear * 0.25, -0.25, twist * 0.25},
                         {0.25 + shear * 0.25, -0.25, -twist * 0.25},
                         {0.25 - shear * 0.25, 0.25, twist * 0.25},
                         {-0.25 - shear * 0.25, 0.25, -twist * 0.25}};
    double xs[12];
    for (int i = 0; i < 4; ++i) {
      const V3 y = o + rotate(local[i], ax, ay);
      xs[3 * i] = y.x;
      xs[3 * i + 1] = y.y;
      xs[3 * i + 2] = y.z;
    }
    const int32_t seg[4] = {0, 1, 2, tri ? 2 : 3};
    penalty_surface::SegmentFrame f;
    penalty_surface::make_frame(xs, seg, 0.0, f);
    for (int q = 0; q < 10; ++q) {
      // Points within 0.6 of the segment's centre in its plane and 0.4 across it.
      const V3 p = o + rotate({0.6 * u(rng), 0.6 * u(rng), 0.4 * u(rng)}, ax, ay);
      penalty_surface::Projection pr;
      penalty_surface::project_segment(p, xs, seg, pr);
      const double bound = penalty_surface::frame_distance(p, f);
      // A lower bound of the projection's distance (up to the distance round-off force()
      // takes off every bound: 64 ulps of the coordinates).
      ASSERT_LE(bound, pr.distance + kRoundOff) << "case " << c << " point " << q;
      if (q == 0) {
        ASSERT_LE(bound, sampled(p, xs, seg) + kRoundOff) << "case " << c;
      }
      // The old bounds: the node box and the plane's slab.
      const double old = std::max(std::sqrt(penalty_surface::box_distance2(p, xs, seg)),
                                  penalty_surface::slab_distance(p, xs, seg));
      if (bound > old + 1e-3) ++tighter;
      ++checked;
      // A flat parallelogram's frame box is the parallelogram's own box in its frame: beside
      // an untwisted, unsheared quad the bound is the distance.
      if (!tri && flat) {
        EXPECT_NEAR(bound, pr.distance, 1e-12);
      }
    }
  }
  // Tilted segments: the frame box must see in-plane offsets that the node box misses.
  EXPECT_GT(tighter, checked / 10);
  std::printf("%d of %d points: the frame bound more than 1e-3 above the node box and slab\n",
              tighter, checked);
}

TEST(ContactSegmentFrame, degenerate_segment_bounds_nothing) {
  const double xs[12] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  const int32_t seg[4] = {0, 1, 2, 3};
  penalty_surface::SegmentFrame f;
  penalty_surface::make_frame(xs, seg, 0.0, f);
  EXPECT_EQ(penalty_surface::frame_distance({5, 5, 5}, f), 0.0);
}

}  // namespace
