// penalty_surface's cut of a full search's candidate lists (CUT 1, the default: a node held by
// more than 4 x DEPTH boxes keeps those of least distance bound, unprojected) against the cut
// by the projected distance (CUT 0). force() checks every cut list against the least bound or
// distance it left out before it trusts the list's choice and remakes the list by distance
// where the check fails, and the segment choice is a strict order of the candidates, so the
// cut may change which lists get remade and how many projections are made, never the choice:
// the runs must end bitwise the same (positions, velocities, sliding energy) and CUT 1 must
// project fewer candidates to fill its lists (WEFT_CONTACT_STATS counts them). The decks: the
// bench's lead slug on 3 stacked layers (bench/bench_decks.h), as built (co-located nodes:
// exact ties decided by the id) and with every node moved by a random offset (seeded: the
// bounds and the ranks decide), each with DEPTH 2 (the default: lists of 8) and DEPTH 1
// (lists of 4, so that most lists of the layers are cut and many fail their check).
#include <gtest/gtest.h>

#include <cstdio>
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
  long long fill = 0;      // projections filling cut lists, summed over the contacts
  long long remade = 0;    // lists remade in force()
  int stats_lines = 0;
};

End run(weft::Model model, bool by_bound, double depth, int threads) {
  for (auto& c : model.contacts) {
    c.fields.set("CUT", by_bound ? 1.0 : 0.0);
    c.fields.set("DEPTH", depth);
  }
  End e;
  auto got = weft::testing::run_with_contact_stats(model, weft::testing::plugins(), threads);
  e.x = std::move(got.x);
  e.v = std::move(got.v);
  e.sliding = got.energies.sliding;
  const std::string& err = got.stats;
  const std::regex line("([0-9]+) lists remade in force\\(\\), [0-9]+ projections in force\\(\\), ([0-9]+) filling cut lists");
  for (std::sregex_iterator it(err.begin(), err.end(), line), end; it != end; ++it) {
    e.remade += std::stoll((*it)[1]);
    e.fill += std::stoll((*it)[2]);
    ++e.stats_lines;
  }
  return e;
}

weft::Model layers(bool jitter) {
  weft::Model model = weft::read_deck_text(weft::bench::bullet_deck(3, 80, true, nullptr, 0.0),
                                           "bullet3.k", *weft::testing::plugins());
  if (jitter) {
    // As test_contact_warm_order: up to 8 % of the 0.5 mm elements in the plane, 4 % of the
    // 0.325 mm layer spacing across.
    std::mt19937 rng(20261222);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& n : model.nodes) {
      n.x[0] += 0.08 * weft::bench::kLayerH * u(rng);
      n.x[1] += 0.08 * weft::bench::kLayerH * u(rng);
      n.x[2] += 0.04 * 1.3 * weft::bench::kLayerT * u(rng);
    }
  }
  return model;
}

void same_choice(bool jitter, double depth) {
  const weft::Model model = layers(jitter);
  const End key = run(model, false, depth, 1);
  ASSERT_EQ(key.stats_lines, 2);  // both contacts reported
  EXPECT_GT(key.sliding, 0.0);    // the contacts worked
  EXPECT_GT(key.fill, 0);         // lists were cut
  const End bound = run(model, true, depth, 1);
  weft::testing::expect_same_end(bound, key, "cut by bound, 1 thread");
  EXPECT_LT(bound.fill, key.fill);
  std::printf("%s, DEPTH %g: fill projections %lld by distance, %lld by bound; lists remade in "
              "force() %lld, %lld\n", jitter ? "jittered" : "co-located", depth, key.fill,
              bound.fill, key.remade, bound.remade);
  const End two = run(model, true, depth, 2);
  weft::testing::expect_same_end(two, key, "cut by bound, 2 threads");
}

TEST(ContactListCut, co_located_layers_choose_the_same_segments_either_cut) { same_choice(false, 2.0); }
TEST(ContactListCut, jittered_layers_choose_the_same_segments_either_cut) { same_choice(true, 2.0); }
TEST(ContactListCut, short_lists_choose_the_same_segments_either_cut) { same_choice(true, 1.0); }

}  // namespace
