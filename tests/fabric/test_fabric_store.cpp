// The calibrated membrane constants stored with the layer (db/fabric/store.h; issue 11: "store
// the chosen constants with the layer"): a layer woven by weft-layers from the calibration
// recipe, the constants stored, the library opened again and the constants read back from the
// membrane material, the recipe (what a rebuild weaves) and the report.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "recipe.h"
#include "store.h"

namespace wf = weft::fabric;
using weft::db::LayerStore;

namespace {

const weft::db::Plugins& plugins() {
  static const weft::db::Plugins p = weft::db::load_plugins({WEFT_PLUGIN_BUILD_DIR});
  return p;
}

std::string scratch() {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path d = std::filesystem::path(WEFT_BINARY_DIR) / "tests" / "fabric" /
                                  (std::string(t->test_suite_name()) + "." + t->name());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const weft::MaterialCard* membrane(const weft::db::Layer& l) {
  for (const auto& m : l.model.materials)
    if (m.keyword == "*MAT_ORTHOTROPIC_ELASTIC" || m.keyword == "*MAT_002") return &m;
  return nullptr;
}

}  // namespace

TEST(MembraneStore, stored_constants_read_back_from_the_library) {
  const std::string dir = scratch();
  const std::string cmd = "cd '" + dir + "' && '" + std::string(WEFT_BINARY_DIR) + "/bin/weft-layers' --plugins '" +
                          WEFT_PLUGIN_BUILD_DIR + "' --db l.db weave '" + WEFT_SOURCE_DIR +
                          "/examples/woven_layer/calib_quarter_10x10.toml' > weave.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir + "/weave.log");
  const std::string name = "ct709_calib_quarter_10x10";
  // Ratios with more than 6 significant digits: the recipe must hold them to the last bit, so
  // a rebuild from it makes the stored card again (a %.6g recipe fails the EXPECT_EQs below).
  const wf::MembraneRatios r{0.79153867412345678, 0.11432718893212345, 0.012743396712345678};
  wf::MembraneConstants want;
  {
    LayerStore s(dir + "/l.db", plugins(), false);
    const weft::db::Layer before = s.get(name);
    const weft::MaterialCard* m0 = membrane(before);
    ASSERT_NE(m0, nullptr);
    want = wf::membrane_constants({name, "", before.report, before.recipe}, r);
    ASSERT_GT(std::fabs(m0->fields.get_or("EA", 0.0) / want.E - 1.0), 0.01);  // the store must change it
    // De-crimping ratios are refused: the recipe has no keys for them.
    wf::MembraneRatios nl = r;
    nl.crimp = 0.002;
    EXPECT_THROW(wf::store_membrane_constants(s, name, nl, {}), wf::WaveError);
    wf::store_membrane_constants(s, name, r, {{"speed", {{"fit", "theil-sen"}, {"half_window", 2}}}});
  }
  LayerStore s(dir + "/l.db", plugins(), false);
  const weft::db::Layer l = s.get(name);
  const weft::MaterialCard* m = membrane(l);
  ASSERT_NE(m, nullptr);
  EXPECT_NEAR(m->fields.get_or("RO", 0.0) / want.rho, 1.0, 1e-12);
  EXPECT_NEAR(m->fields.get_or("EA", 0.0) / want.E, 1.0, 1e-12);
  EXPECT_NEAR(m->fields.get_or("EB", 0.0) / want.E, 1.0, 1e-12);
  EXPECT_NEAR(m->fields.get_or("GAB", 0.0) / want.G, 1.0, 1e-12);
  const weft::weave::Recipe rec = weft::weave::parse_recipe(l.recipe, "stored recipe");
  EXPECT_EQ(rec.density_ratio, r.density);
  EXPECT_EQ(rec.modulus_ratio, r.modulus);
  EXPECT_EQ(rec.shear_ratio, r.shear);
  EXPECT_EQ(l.report.at("membrane_calibration").at("speed").at("fit"), "theil-sen");
  EXPECT_NEAR(l.report.at("membrane").at("E").get<double>() / want.E, 1.0, 1e-12);
}
