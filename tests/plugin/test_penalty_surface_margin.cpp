// penalty_surface's capture margin follows the reference geometry: MARGIN x a low percentile of
// the master segments' edges in the reference configuration (ContactStep::nodes.x0), fixed for
// the bind. It once followed the current smallest edge, so one distorted element (an edge a
// tenth of the others) cut the margin of the whole contact tenfold and the searches came ten
// times as often. The margin sets how often the search runs, never what force() finds: the
// search trigger (needs_search) bounds every pair's change of distance since its lists and
// boxes were made, whatever the margin. Both tests fail on the old rule (277 searches in 600
// cycles in the second); the first also on a trigger that lets a pair move further than the
// margin between searches (2 x the margin: the second test, whose force() checks and DEPTH
// rebuilds make up for much, passed with it).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "penalty_plugin.h"

namespace {

using weft::testing::Surface;

struct Field {
  const char* name;
  double value;
};

std::shared_ptr<weft::Contact> make(const std::vector<Field>& given, bool single) {
  weft::ContactConfig c;
  c.single_surface = single;
  weft::Params g;
  for (const auto& f : given) g.set(f.name, f.value);
  const auto errors = weft::testing::resolve_penalty(c, g);
  if (!errors.empty()) throw std::runtime_error(errors.front());
  return weft::testing::penalty_factory().create(c);
}

// Positions now (x), reference positions (x0, never moved), forces; unit masses.
struct Nodes {
  std::vector<double> x, x0, v, m, f;
  int32_t add(double px, double py, double pz) {
    x.insert(x.end(), {px, py, pz});
    x0.insert(x0.end(), {px, py, pz});
    v.insert(v.end(), {0, 0, 0});
    f.insert(f.end(), {0, 0, 0});
    m.push_back(1.0);
    return static_cast<int32_t>(m.size()) - 1;
  }
  int32_t n() const { return static_cast<int32_t>(m.size()); }
  weft::ContactStep step(double dt, int64_t cycle) {
    weft::ContactStep s;
    s.nodes.n_nodes = n();
    s.nodes.x = x.data();
    s.nodes.x0 = x0.data();
    s.nodes.v = v.data();
    s.mass = m.data();
    s.dt = dt;
    s.cycle = cycle;
    std::fill(f.begin(), f.end(), 0.0);
    s.force = f.data();
    return s;
  }
};

// A flat n x n sheet of unit squares at height z; returns the id of node (0, 0), node (i, j)
// = first + j (n + 1) + i.
int32_t add_sheet(Nodes& nd, Surface& s, int n, double z, double t, double k) {
  const int32_t first = nd.n();
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) s.add_node(nd.add(i, j, z), t);
  auto id = [&](int i, int j) { return first + j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) s.add_seg(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1), t, k);
  return first;
}

// One element distorted now (an edge of 0.05 where the reference edges are 1): the margin is
// still MARGIN x 1 = 0.25 of relative motion, not 0.25 x 0.05.
TEST(penalty_surface_margin, a_distorted_element_leaves_the_margin_at_the_reference_edges) {
  Nodes nd;
  Surface a, b;
  const int32_t first = add_sheet(nd, b, 4, 0.0, 0.2, 100.0);
  // The corner node (4, 4) pulled to 0.05 from node (3, 4): that edge 0.05 long now.
  const int32_t corner = first + 4 * 5 + 4;
  nd.x[3 * corner] = 3.05;
  const int32_t s = nd.add(1.5, 1.5, 0.3);
  a.add_node(s);
  auto c = make({{"MARGIN", 0.25}}, false);
  c->bind(a.view(), b.view());
  ASSERT_TRUE(c->needs_search(nd.step(0.0, 0)));
  ASSERT_EQ(c->search(nd.step(0.0, 0)), weft::Status::ok);
  // The slave node moving alone changes its distances by as much as it moves.
  nd.x[3 * s] += 0.2;
  EXPECT_FALSE(c->needs_search(nd.step(1e-3, 1))) << "margin below 0.2: not the reference edges";
  nd.x[3 * s] += 0.06;
  EXPECT_TRUE(c->needs_search(nd.step(1e-3, 2))) << "0.26 of motion past a margin of 0.25";
  // A search in the distorted geometry keeps the margin as it was.
  ASSERT_EQ(c->search(nd.step(1e-3, 2)), weft::Status::ok);
  nd.x[3 * s] -= 0.2;
  EXPECT_FALSE(c->needs_search(nd.step(1e-3, 3)));
  nd.x[3 * s] -= 0.06;
  EXPECT_TRUE(c->needs_search(nd.step(1e-3, 4)));
}

// Three stacked single-surface sheets (jittered), one element of the middle one distorted
// (an edge a tenth of the reference one), moving under a velocity field that squeezes and
// shears the layers: the lazy search (needs_search, margin from the reference edges) against
// a search every cycle. Every cycle both give bitwise the same forces, pairs and energy (the
// segment choice does not depend on the lists: no contact missed across a search interval),
// and the lazy one searches under a sixth of the cycles (with the margin of the current
// smallest edge, 0.1 x the reference one, it searched every 1-3 cycles).
TEST(penalty_surface_margin, lazy_search_with_a_distorted_element_misses_no_contact) {
  Nodes nd;
  Surface a, b;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 10;
  int32_t middle = 0;
  for (int l = 0; l < 3; ++l) {
    const int32_t first = add_sheet(nd, a, n, 0.5 * l, 0.4, 100.0);
    if (l == 1) middle = first;
    for (int32_t i = first; i < nd.n(); ++i)
      for (int c = 0; c < 3; ++c) nd.x0[3 * i + c] = nd.x[3 * i + c] += 0.05 * u(rng);
  }
  // Node (5, 5) of the middle sheet pulled to a tenth of an edge from node (4, 5), now only:
  // the reference keeps it where it was.
  const int32_t p = middle + 5 * (n + 1) + 5, q = p - 1;
  for (int c = 0; c < 2; ++c) nd.x[3 * p + c] = nd.x[3 * q + c] + 0.1 * (nd.x0[3 * p + c] - nd.x0[3 * q + c]);
  const std::vector<double> start = nd.x;
  auto eager = make({{"DEPTH", 1.0}}, true);
  auto lazy = make({{"DEPTH", 1.0}}, true);
  eager->bind(a.view(), b.view());
  lazy->bind(a.view(), b.view());
  const double dt = 0.004;
  const int cycles = 600;
  int searches = 0, active = 0;
  for (int64_t cyc = 0; cyc < cycles; ++cyc) {
    const double t = cyc * dt;
    for (int32_t i = 0; i < nd.n(); ++i) {
      const double X = start[3 * i], Y = start[3 * i + 1], Z = start[3 * i + 2];
      nd.v[3 * i] = 2.4 * std::sin(0.9 * Y + 2.0 * t) * (Z - 0.5);
      nd.v[3 * i + 1] = 2.0 * std::cos(0.7 * X - 1.5 * t) * (Z - 0.5);
      nd.v[3 * i + 2] = -0.6 * std::sin(0.6 * X + 0.4 * Y + 3.0 * t) * (Z - 0.5);
    }
    weft::ContactStep se = nd.step(cyc == 0 ? 0.0 : dt, cyc);
    ASSERT_EQ(eager->search(se), weft::Status::ok);
    ASSERT_EQ(eager->force(se), weft::Status::ok);
    const std::vector<double> f_eager = nd.f;
    weft::ContactStep sl = nd.step(cyc == 0 ? 0.0 : dt, cyc);
    if (lazy->needs_search(sl)) {
      ++searches;
      ASSERT_EQ(lazy->search(sl), weft::Status::ok);
    }
    ASSERT_EQ(lazy->force(sl), weft::Status::ok);
    ASSERT_EQ(sl.active_pairs, se.active_pairs) << "cycle " << cyc;
    ASSERT_EQ(sl.sliding_energy, se.sliding_energy) << "cycle " << cyc;
    for (size_t k = 0; k < nd.f.size(); ++k) ASSERT_EQ(nd.f[k], f_eager[k]) << "cycle " << cyc << ", dof " << k;
    active += se.active_pairs;
    for (int32_t i = 0; i < nd.n(); ++i)
      for (int c = 0; c < 3; ++c) nd.x[3 * i + c] += dt * nd.v[3 * i + c];
  }
  EXPECT_GT(active, 50 * cycles);  // the layers were in contact most of the run
  EXPECT_LT(searches, cycles / 6) << searches;
  EXPECT_GT(searches, 3);
}

}  // namespace
