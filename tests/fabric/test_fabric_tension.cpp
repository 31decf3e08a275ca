// Warp strip tension (db/fabric/tension.h, study Fig. 3), a small fast case: a 4 x 4 yarn strip
// (quarter 2 x 2, coarse yarn mesh). What must hold whatever the SFS: the strip first
// de-crimps (the yarn carries almost nothing while the elongation is below the crimp), then
// the yarn stretches with the fabric; the first warp element fails at the yarn's failure
// strain, so the fabric fails at an elongation above EPSF (by about the de-crimping) and the
// yarn strain there is near EPSF; the pull is quasi-static while the yarns carry load.
#include <gtest/gtest.h>

#include "deck_builder.h"
#include "strip_2x2_recipe.h"
#include "tension.h"

namespace wf = weft::fabric;
using weft::testing::plugins;

// Woven and pulled under the recipe default SSTHK 0 (LS-DYNA's). Until weaver version 4 this
// strip's run stopped at cycle 53 on the energy check (contact 1 made energy): the weaver had
// removed its initial penetrations against the 0.4 x edge caps of the geometry before the
// removal moved the nodes, so it started with 32 nodes up to 3.1e-7 m deep under its own
// contact (tests/weave/test_weave_rest.cpp); the test was pinned to SSTHK 1 meanwhile.

TEST(Tension, strip_decrimps_then_fails_above_the_yarn_failure_strain) {
  wf::TensionOptions o;
  o.max_elongation = 0.07;
  o.samples = 140;
  o.strain_rate = 7906.0 / 2e-3 / 4000.0;  // 4000 transits of the 2 mm half-length per unit strain
  const wf::TensionResult r = wf::run_tension(weft::testing::strip_2x2_recipe_failing_at(0.04), "strip_2x2.toml", o,
                                              plugins());
  std::printf("crimp %.4f, fails at elongation %.4f, sigma/E there %.4f, max KE/IE loaded %.3g, %lld cycles\n",
              r.crimp_warp, r.failure_elongation, r.sigma_over_e_at_failure, r.max_ke_over_ie,
              static_cast<long long>(r.cycles));
  ASSERT_GT(r.crimp_warp, 0.002);
  ASSERT_GE(r.failure_elongation, 0.0) << "no warp element failed by 7 % elongation";
  EXPECT_GT(r.failure_elongation, 0.04);
  EXPECT_LT(r.failure_elongation, 0.04 + 4 * r.crimp_warp);
  EXPECT_GT(r.sigma_over_e_at_failure, 0.03);
  EXPECT_LT(r.sigma_over_e_at_failure, 0.0405);
  EXPECT_LT(r.max_ke_over_ie, 0.05);
  // The run ends by its own stop after the first failure, not by the energy check, and keeps
  // its energy balance (weaver version 3 under SSTHK 0: stopped at cycle 53, error 0.48). The
  // largest error, 0.015, comes after the first failure, as the broken warp snaps back through
  // the contact (the same strip stopped 4 samples of 400 after it, weft-layers tension: 6e-4).
  EXPECT_TRUE(r.note.empty()) << r.note;
  EXPECT_LT(r.energy_error_max, 0.03);
  // De-crimping: at half the crimp the yarn strain is a small fraction of the elongation.
  const wf::TensionPoint* half = nullptr;
  for (const auto& p : r.curve)
    if (!half && p.elongation >= 0.5 * r.crimp_warp) half = &p;
  ASSERT_NE(half, nullptr);
  EXPECT_LT(half->sigma_over_e, 0.25 * half->elongation) << "at elongation " << half->elongation;
}
