// penalty_surface's incremental search (INCR 1: a search remakes only the boxes and candidate
// lists of what moved since they were made) against a full search every cycle (INCR 0,
// BSORT 1): the segment choice is a strict order of the candidates, so lists that hold other
// far segments choose the same, and the runs end bitwise the same (positions, velocities,
// sliding energy), on one and two threads. Two decks: the bench's lead slug on 3 stacked
// layers (co-located layer nodes: exact ties; friction) and the single-layer stand-in (woven
// quarter layer of 6 x 6 yarns, strips of two thicknesses, eroding contacts, yarns that break).
// Each run reports its searches (WEFT_CONTACT_STATS): the incremental runs must have made
// incremental ones, the reference none.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench_decks.h"
#include "contact_stats_run.h"
#include "deck_builder.h"
#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"
#include "weaver.h"

namespace {

struct End {
  std::vector<double> x, v;
  double sliding = 0.0, eroded = 0.0;
  long long full = 0, incremental = 0;  // searches, summed over the contacts
};

End run(weft::Model model, bool incremental, int threads) {
  for (auto& c : model.contacts) {
    c.fields.set("INCR", incremental ? 1.0 : 0.0);
    if (!incremental) c.fields.set("BSORT", 1.0);
  }
  End e;
  auto got = weft::testing::run_with_contact_stats(model, weft::testing::plugins(), threads);
  e.x = std::move(got.x);
  e.v = std::move(got.v);
  e.sliding = got.energies.sliding;
  e.eroded = got.energies.eroded_internal + got.energies.eroded_kinetic;
  const std::string& err = got.stats;
  const std::regex line("penalty_surface: ([0-9]+) full and ([0-9]+) incremental searches");
  for (std::sregex_iterator it(err.begin(), err.end(), line), end; it != end; ++it) {
    e.full += std::stoll((*it)[1]);
    e.incremental += std::stoll((*it)[2]);
  }
  return e;
}

void expect_same(const End& a, const End& b, const char* what) { weft::testing::expect_same_end(a, b, what); }

[[maybe_unused]] void compare(const weft::Model& model) {
  const End ref = run(model, false, 1);
  EXPECT_GT(ref.sliding, 0.0);  // the contacts worked
  EXPECT_EQ(ref.incremental, 0);
  EXPECT_GT(ref.full, 70);  // every cycle
  const End one = run(model, true, 1);
  EXPECT_GT(one.incremental, 0);
  expect_same(one, ref, "incremental, 1 thread");
  const End two = run(model, true, 2);
  expect_same(two, ref, "incremental, 2 threads");
}

#ifndef WEFT_INCR_WOVEN
TEST(ContactIncremental, bullet_on_layers_is_bitwise_the_same_as_a_full_search_every_cycle) {
  compare(weft::read_deck_text(weft::bench::bullet_deck(3, 80, true, nullptr, 0.0), "bullet3.k",
                               *weft::testing::plugins()));
}
#else

// The single-layer stand-in (examples/single_layer/small: its master deck, bullet mesh and
// recipe, cut to 4 x 4 yarns and an 8 mm membrane), the bullet at 1000 m/s for 8 us: yarn
// strips erode (re-binds of the eroding contacts: full searches again after each). About
// 30 s of CPU: label long (test_contact_incremental_woven).
TEST(ContactIncremental, woven_layer_with_erosion_is_bitwise_the_same_as_a_full_search_every_cycle) {
  namespace fs = std::filesystem;
  const fs::path src = fs::path(WEFT_SOURCE_DIR) / "examples" / "single_layer";
  std::ifstream rf(src / "small" / "layer_q6_small.toml");
  ASSERT_TRUE(rf.good());
  std::stringstream rs;
  rs << rf.rdbuf();
  std::string recipe = rs.str();
  auto set = [&](const std::string& from, const std::string& to) {
    const size_t at = recipe.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    recipe.replace(at, from.size(), to);
  };
  set("extent = 0.03", "extent = 0.008");
  set("yarns = 6", "yarns = 4");
  weft::weave::WeaveOptions wo;
  wo.registry = weft::testing::plugins();
  const auto layer = weft::weave::weave(recipe, "layer_q6_small.toml", wo);
  const fs::path dir = fs::temp_directory_path() / ("weft_incr_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "layer.k") << "*KEYWORD\n" << layer.include_k << "*END\n";
  std::ofstream(dir / "deck.k") << "*KEYWORD\n*PARAMETER\n"
                                << "R fsk            0.1\nR endtim      8.0e-6\nR vz         -1000.0\n"
                                << "*INCLUDE\nlayer.k\n*INCLUDE\n"
                                << (src / "small" / "bullet_mesh_small.k").string()
                                << "\n*INCLUDE\n" << (src / "single_layer.k").string()
                                << "\n*END\n";
  const weft::Model model = weft::read_deck((dir / "deck.k").string(), *weft::testing::plugins());
  fs::remove_all(dir);
  const End one = run(model, true, 1);
  EXPECT_GT(one.incremental, 0);
  ASSERT_GT(one.eroded, 0.0);  // yarn strips broke: re-binds
  const End ref = run(model, false, 1);
  expect_same(one, ref, "incremental, 1 thread");
  const End two = run(model, true, 2);
  expect_same(two, ref, "incremental, 2 threads");
}
#endif

}  // namespace
