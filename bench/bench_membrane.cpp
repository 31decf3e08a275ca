// Membrane kernel A/B in one process (bench/README.md, mem21): the membrane sheet of
// bench/run_all (bench_decks.h) run by the scalar kernel (WEFT_MEMBRANE_SCALAR=1, the
// reference) and by the lane packs, alternately, 1 thread, no step check, no output; prints
// the best CPU time of the cycle loop per element-cycle of each and the elements' share.
// Usage: bench_membrane [side=100] [cycles=500] [reps=3]
#include <cstdio>
#include <cstdlib>

#include "bench_decks.h"
#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"

int main(int argc, char** argv) {
  const int side = argc > 1 ? std::atoi(argv[1]) : 100;
  const int cycles = argc > 2 ? std::atoi(argv[2]) : 500;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 3;
  auto reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  const weft::Model model =
      weft::read_deck_text(weft::bench::membrane_deck(side, cycles), "membrane.k", *reg);
  double best[2] = {1e300, 1e300}, share[2] = {0, 0};
  for (int r = 0; r < reps; ++r)
    for (int scalar = 0; scalar < 2; ++scalar) {
      if (scalar)
        setenv("WEFT_MEMBRANE_SCALAR", "1", 1);
      else
        unsetenv("WEFT_MEMBRANE_SCALAR");
      weft::RunOptions o;
      o.write_files = false;
      o.progress = 0;
      o.threads = 1;
      o.step_check = false;
      weft::Solver s(model, reg, o);  // the element reads the switch when it is made
      const auto res = s.run();
      const double us = 1e6 * res.timing.cpu / (double(side) * side * res.cycles);
      if (us < best[scalar]) {
        best[scalar] = us;
        share[scalar] = res.timing.total > 0 ? res.timing.elements / res.timing.total : 0.0;
      }
    }
  unsetenv("WEFT_MEMBRANE_SCALAR");
  std::printf("membrane %d x %d, %d cycles, best of %d, CPU us per element-cycle (loop)\n", side,
              side, cycles, reps);
  std::printf("scalar kernel %.4f (elements %.1f %%)\npack kernel   %.4f (elements %.1f %%)\n"
              "ratio %.3fx\n",
              best[1], 100 * share[1], best[0], 100 * share[0], best[1] / best[0]);
  return 0;
}
