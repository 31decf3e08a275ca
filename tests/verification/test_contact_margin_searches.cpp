// Manual (disabled) count of penalty_surface's searches on the bench's bullet decks
// (bench/bench_decks.h, 1000 cycles), for bench/README.md:
//   test_contact_margin_searches --gtest_also_run_disabled_tests
// (the counts of an older build: build this test with its plugin source). WEFT_SEARCH_MARGIN
// sets MARGIN (default: the plugin's), WEFT_SEARCH_LAYERS = 3 or 12 runs that deck only; each
// run prints its CPU time.
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <regex>
#include <string>

#include "bench_decks.h"
#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"

namespace {

TEST(ContactMarginSearches, DISABLED_searches_per_1000_cycles_on_the_bullet_decks) {
  const auto reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  for (int layers : {3, 12}) {
    if (const char* only = std::getenv("WEFT_SEARCH_LAYERS"))
      if (std::atoi(only) != layers) continue;
    weft::Model model = weft::read_deck_text(weft::bench::bullet_deck(layers, 1000, true, nullptr, 0.0),
                                             "bullet.k", *reg);
    if (const char* mg = std::getenv("WEFT_SEARCH_MARGIN"))
      for (auto& c : model.contacts) c.fields.set("MARGIN", std::atof(mg));
    const std::clock_t t0 = std::clock();
    setenv("WEFT_CONTACT_STATS", "1", 1);
    ::testing::internal::CaptureStderr();
    {
      weft::RunOptions o;
      o.write_files = false;
      o.progress = 0;
      o.threads = 1;
      weft::Solver s(model, reg, o);
      const auto r = s.run();
      EXPECT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
    }
    const double cpu = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
    const std::string err = ::testing::internal::GetCapturedStderr();
    std::printf("%d layers: %.2f s CPU (run and setup)\n", layers, cpu);
    unsetenv("WEFT_CONTACT_STATS");
    // The plugin's line: full and incremental searches, ..., lists remade in force().
    const std::regex line("penalty_surface: ([0-9]+) full and ([0-9]+) incremental searches[^\n]*");
    int n = 0;
    for (std::sregex_iterator it(err.begin(), err.end(), line), end; it != end; ++it, ++n)
      std::printf("%d layers, contact %d (1000 cycles): %s\n", layers, n, (*it)[0].str().c_str());
    EXPECT_GT(n, 0);
  }
}

}  // namespace
