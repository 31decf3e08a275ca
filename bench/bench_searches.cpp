// Counts penalty_surface's searches on the bench's bullet decks (bench/bench_decks.h, 1000
// cycles) and prints each run's CPU time, for bench/README.md (section cont20):
//   build/bench/bench_searches [LAYERS] [MARGIN]
// LAYERS 3 or 12 runs that deck only (default both); MARGIN replaces the plugin's MARGIN. The
// plugin prints its search counts (full / incremental searches, lists remade in force()) on
// stderr at the end of each run (WEFT_CONTACT_STATS, set here). The counts of an older build:
// build this program with that build's plugin source.
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "bench_decks.h"
#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"

int main(int argc, char** argv) {
  const int only = argc > 1 ? std::atoi(argv[1]) : 0;
  const double margin = argc > 2 ? std::atof(argv[2]) : 0.0;
  const auto reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  setenv("WEFT_CONTACT_STATS", "1", 1);
  int rc = 0;
  for (int layers : {3, 12}) {
    if (only && only != layers) continue;
    weft::Model model = weft::read_deck_text(
        weft::bench::bullet_deck(layers, 1000, true, nullptr, 0.0), "bullet.k", *reg);
    if (margin > 0.0)
      for (auto& c : model.contacts) c.fields.set("MARGIN", margin);
    const std::clock_t t0 = std::clock();
    weft::RunOptions o;
    o.write_files = false;
    o.progress = 0;
    o.threads = 1;
    {
      weft::Solver s(model, reg, o);
      const auto r = s.run();
      if (r.status != weft::RunResult::Status::completed) {
        std::fprintf(stderr, "%d layers: run did not complete: %s\n", layers, r.message.c_str());
        rc = 1;
      }
    }
    const double cpu = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
    std::printf("%d layers: %.2f s CPU (run and setup)\n", layers, cpu);
  }
  return rc;
}
