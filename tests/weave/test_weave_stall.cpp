// A weave that stalls instead of settling stops (early where it is well above the tolerance) with
// an error naming the recipe entry.
// 4 elements per pitch on a 6 x 6 quarter patch (the study's yarn, all else default): the
// kinetic/internal energy ratio sits on a floor of about 1.1e-4, above the 1e-4 tolerance, from a
// few slowest periods after the lift on, while the hourglass energy grows linearly and the yarn
// contact's energy falls (the contact keeps the crossings vibrating through the strips'
// hourglass modes). Before, the weave ran to [relax] max_time and said to raise it or the
// damping. The same patch at 8 elements per pitch, and 4 x 4 at 4, settle.
#include <gtest/gtest.h>

#include <string>

#include "plugin/loader.h"
#include "weaver.h"

namespace {

std::string weave_error(const std::string& recipe) {
  static auto reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  weft::weave::WeaveOptions o;
  o.registry = reg;
  try {
    weft::weave::weave(recipe, "coarse.toml", o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Both stall cases are weaves under SSTHK 1 (the actual strip thickness), where the stall was
// found: under SSTHK 0 (the recipe default since issue 11) the same coarse weave settles, its
// crossings held by the 0.1 mm contact of the 0.25 mm edges (the small stand-in of
// examples/single_layer relaxes in 179 cycles).
TEST(Weave, a_stalled_relaxation_stops_naming_elements_per_pitch) {
  // Tolerance 7e-5: the floor (1.1e-4) is more than 1.5 x above it, so the weaver stops early.
  const std::string msg = weave_error(
      "[weave]\nyarns = 6\nelements_per_pitch = 4\n[membrane]\nextent = 0.02\n[relax]\ntolerance = 7e-5\n"
      "[contact]\nssthk = 1\n");
  ASSERT_FALSE(msg.empty()) << "the coarse weave settled: the test no longer sees a stall";
  EXPECT_NE(msg.find("coarse.toml: the weaving run does not settle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[weave] elements_per_pitch = 4 is too coarse"), std::string::npos) << msg;
  EXPECT_NE(msg.find("more [relax] max_time will not settle it"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("did not relax"), std::string::npos) << "ran to max_time: " << msg;
}

// At the default tolerance the floor is just above it (1.1 x): the weave runs on to max_time
// (a floor that close may dip under it and settle), and its error then names the entry too.
TEST(Weave, a_relaxation_unsettled_at_max_time_names_elements_per_pitch) {
  const std::string msg =
      weave_error("[weave]\nyarns = 6\nelements_per_pitch = 4\n[membrane]\nextent = 0.02\n[contact]\nssthk = 1\n");
  ASSERT_FALSE(msg.empty()) << "the coarse weave settled: the test no longer sees a stall";
  EXPECT_NE(msg.find("coarse.toml: the weaving run did not relax"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[weave] elements_per_pitch = 4 is too coarse"), std::string::npos) << msg;
}

TEST(Weave, the_same_patch_at_8_elements_per_pitch_settles) {
  EXPECT_EQ(weave_error("[weave]\nyarns = 6\nelements_per_pitch = 8\n[membrane]\nextent = 0.02\n"), "");
}
