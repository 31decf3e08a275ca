// Counts penalty_surface's searches on the bench's bullet decks (bench/bench_decks.h) and prints
// each run's CPU time and contact share, for bench/README.md (sections search15 and cont20):
//   build/bench/bench_searches [LAYERS] [MARGIN] [INCR] [CYCLES] [REPS] [WARM] [CUT]
// LAYERS 3 or 12 runs that deck only (0 or absent: both); MARGIN > 0 replaces the plugin's
// MARGIN; INCR 0 or 1 sets the incremental search, 2 runs INCR 0 and 1 alternately in this one
// process (the same-build comparison of search15); CYCLES (default 1000); REPS repeats (default
// 1); WARM 0 or 1 sets force()'s candidate order (cont21; absent: the plugin's); CUT 0 or 1
// how a full search cuts lists to 4 x DEPTH (csrch26: by key or by key bound; absent: the plugin's). The plugin prints its search counts (full / incremental searches, lists remade in force())
// on stderr at the end of each run (WEFT_CONTACT_STATS, set here). The counts of an older build:
// build this program with that build's plugin source.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench_decks.h"
#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"

int main(int argc, char** argv) {
  const int only = argc > 1 ? std::atoi(argv[1]) : 0;
  const double margin = argc > 2 ? std::atof(argv[2]) : 0.0;
  const int incr = argc > 3 ? std::atoi(argv[3]) : -1;
  const int cycles = argc > 4 ? std::atoi(argv[4]) : 1000;
  const int reps = argc > 5 ? std::atoi(argv[5]) : 1;
  const int warm = argc > 6 ? std::atoi(argv[6]) : -1;
  const int cut = argc > 7 ? std::atoi(argv[7]) : -1;
  const auto reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  setenv("WEFT_CONTACT_STATS", "1", 1);
  const std::vector<int> incrs = incr == 2 ? std::vector<int>{0, 1} : std::vector<int>{incr};
  int rc = 0;
  for (int layers : {3, 12}) {
    if (only && only != layers) continue;
    for (int rep = 0; rep < reps; ++rep)
      for (int in : incrs) {
        weft::Model model = weft::read_deck_text(
            weft::bench::bullet_deck(layers, cycles, true, nullptr, 0.0), "bullet.k", *reg);
        for (auto& c : model.contacts) {
          if (margin > 0.0) c.fields.set("MARGIN", margin);
          if (in >= 0) c.fields.set("INCR", in);
          if (warm >= 0) c.fields.set("WARM", warm);
          if (cut >= 0) c.fields.set("CUT", cut);
        }
        weft::RunOptions o;
        o.write_files = false;
        o.progress = 0;
        o.threads = 1;
        weft::Solver s(model, reg, o);
        const auto r = s.run();
        if (r.status != weft::RunResult::Status::completed) {
          std::fprintf(stderr, "%d layers: run did not complete: %s\n", layers, r.message.c_str());
          rc = 1;
        }
        std::printf("%d layers, INCR %s, %d cycles: CPU %.3f s, contact %.1f %% of the loop (wall), t %.17g, sliding %.17g\n",
                    layers, in < 0 ? "(plugin's)" : (in ? "1" : "0"), cycles, r.timing.cpu,
                    100.0 * r.timing.contact / r.timing.total, r.time, r.energies.sliding);
      }
  }
  return rc;
}
