// penalty_surface's warm candidate order (WARM 1, the default: force() projects each slave
// node's segment of the last cycle first, then the rest of its list) against the list order
// (WARM 0). The segment choice is a strict order of the candidates and a candidate is passed
// over unprojected only where its bounds prove it cannot win, so the order may change which
// candidates get projected but never the choice: the runs must end bitwise the same
// (positions, velocities, sliding energy), on one and two threads, and the warm order must
// project fewer candidates (WEFT_CONTACT_STATS counts them). The deck: the bench's lead slug
// on 3 stacked layers (bench/bench_decks.h) with every node moved by a random offset (seeded),
// so the layers' nodes are no longer co-located and the candidates of a node are no longer
// exact ties decided by the id: the bounds and the ranks decide.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "bench_decks.h"
#include "contact_stats_run.h"
#include "deck_builder.h"
#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"

namespace {

struct End {
  std::vector<double> x, v;
  double sliding = 0.0;
  long long projected = 0;  // force()'s projections, summed over the contacts
  int stats_lines = 0;
};

End run(weft::Model model, bool warm, int threads) {
  for (auto& c : model.contacts) c.fields.set("WARM", warm ? 1.0 : 0.0);
  End e;
  auto got = weft::testing::run_with_contact_stats(model, weft::testing::plugins(), threads);
  e.x = std::move(got.x);
  e.v = std::move(got.v);
  e.sliding = got.energies.sliding;
  const std::string& err = got.stats;
  const std::regex line("([0-9]+) projections in force\\(\\)");
  for (std::sregex_iterator it(err.begin(), err.end(), line), end; it != end; ++it) {
    e.projected += std::stoll((*it)[1]);
    ++e.stats_lines;
  }
  return e;
}

void expect_same(const End& a, const End& b, const char* what) { weft::testing::expect_same_end(a, b, what); }

TEST(ContactWarmOrder, jittered_layers_choose_the_same_segments_in_either_order) {
  weft::Model model = weft::read_deck_text(weft::bench::bullet_deck(3, 60, true, nullptr, 0.0),
                                           "bullet3.k", *weft::testing::plugins());
  // Offsets of up to 8 % of the 0.5 mm elements in the plane and 4 % of the 0.325 mm layer
  // spacing across (the slug's face stays above the top layer: 0.05 mm gap).
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& n : model.nodes) {
    n.x[0] += 0.08 * weft::bench::kLayerH * u(rng);
    n.x[1] += 0.08 * weft::bench::kLayerH * u(rng);
    n.x[2] += 0.04 * 1.3 * weft::bench::kLayerT * u(rng);
  }
  const End list = run(model, false, 1);
  ASSERT_EQ(list.stats_lines, 2);  // both contacts reported
  EXPECT_GT(list.sliding, 0.0);    // the contacts worked
  const End warm = run(model, true, 1);
  expect_same(warm, list, "warm order, 1 thread");
  EXPECT_LT(warm.projected, list.projected);
  std::printf("projections in force(): %lld in list order, %lld in the warm order\n",
              list.projected, warm.projected);
  const End two = run(model, true, 2);
  expect_same(two, list, "warm order, 2 threads");
}

}  // namespace
