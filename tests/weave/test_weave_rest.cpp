// A woven layer starts at rest under the contact it is made for (issue 11): the weaver moves
// the nodes its relaxed contact left inside their partners out before the layer is written,
// measured with the contact thickness the layer's own contact takes. Under SSTHK 0 that
// thickness is 0.4 x each shell's shortest edge in the coordinates the layer is written with,
// so the caps must be those after the moves: made from the relaxed geometry, as the weaver did,
// they left the coarse 2 x 2 strip of tests/fabric (4 elements per pitch, 2 strips) with 32
// nodes up to 3.1e-7 m deep, which the contact pushed out at t = 0 with energy nothing had
// stored (the strip's tension run stopped on the energy check at cycle 53), while the report
// said max_penetration 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "time/solver.h"
#include "deck_builder.h"
#include "strip_2x2_recipe.h"
#include "weaver.h"

using weft::testing::kStrip2x2Recipe;
using weft::testing::plugins;

// The layer as written (patch, membrane, tie, yarn contact and its *CONTROL_CONTACT SSTHK 0),
// with no load, for 200 cycles: nothing may move and the yarn contact may make no energy. The
// old weaver's layer: 32 contact pairs at cycle 0, kinetic energy and a negative sliding
// energy (the contact's work on the model) of order 1e-8 J within the first cycles.
TEST(WeaveRest, a_layer_woven_under_ssthk_0_starts_at_rest_under_its_own_contact) {
  weft::weave::WeaveOptions o;
  o.registry = plugins();
  const weft::weave::WovenLayer L = weft::weave::weave(kStrip2x2Recipe, "strip_2x2.toml", o);
  const auto& rep = L.meta["report"];
  ASSERT_EQ(rep["ssthk"].get<int>(), 0);
  EXPECT_EQ(rep["max_penetration"].get<double>(), 0.0);
  const std::string deck = "*KEYWORD\n*CONTROL_TERMINATION\n1.0,200\n" + L.include_k + "*END\n";
  const weft::Model m = weft::read_deck_text(deck, "strip_2x2 layer", *plugins());
  weft::RunOptions ro;
  ro.write_files = false;
  ro.progress = 0;
  ro.threads = 1;
  double ke_max = 0.0, sliding_min = 0.0, ie_max = 0.0;
  ro.on_cycle = [&](const weft::Solver& s) {
    const weft::Energies e = s.energies();
    ke_max = std::max(ke_max, e.kinetic);
    ie_max = std::max(ie_max, e.internal + e.hourglass);
    sliding_min = std::min(sliding_min, e.sliding);
  };
  weft::Solver solver(m, plugins(), ro);
  const weft::RunResult r = solver.run();
  std::printf("strip_2x2 at rest, 200 cycles: max kinetic %.3g J, max internal %.3g J, least sliding %.3g J, "
              "removal rounds %d\n",
              ke_max, ie_max, sliding_min, rep.value("penetration_removal_rounds", 0));
  ASSERT_EQ(r.status, weft::RunResult::Status::completed) << r.message;
  EXPECT_EQ(r.cycles, 200);
  // Bounds far below the old layer's 1e-8 J and far above round-off of a model at rest.
  EXPECT_LT(ke_max, 1e-14);
  EXPECT_LT(ie_max, 1e-14);
  EXPECT_GT(sliding_min, -1e-14);
}
