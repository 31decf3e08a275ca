#pragma once
// Shared helpers of the layer-library tests: the plugins of this build, a scratch folder per
// test, the hand-made woven-like layer of tests/db/data and a generated flat layer of any size.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "weft/db/layer_store.h"

namespace dbtest {

inline const weft::db::Plugins& plugins() {
  static const weft::db::Plugins p = weft::db::load_plugins({WEFT_PLUGIN_BUILD_DIR});
  return p;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string data(const std::string& name) { return std::string(WEFT_TEST_DATA_DIR) + "/../db/data/" + name; }

// A fresh folder under the build tree named after the running test.
inline std::string scratch() {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path d =
      std::filesystem::path(WEFT_BINARY_DIR) / "tests" / "db" / (std::string(t->test_suite_name()) + "." + t->name());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

inline nlohmann::json woven_meta() { return nlohmann::json::parse(slurp(data("woven_strips.json"))); }
inline std::string woven_text() { return slurp(data("woven_strips.k")); }
inline std::string woven_recipe() { return slurp(data("woven_strips.toml")); }

// report_ssthk >= 0: the layer's report states that *CONTROL_CONTACT SSTHK (woven under it);
// -1: no "ssthk" in the report, as for layers woven before the recipe key existed.
inline void put_woven(weft::db::LayerStore& s, const std::string& name, int report_ssthk = -1,
                      const std::string& recipe = woven_recipe()) {
  weft::db::PutOptions o;
  o.source_name = data("woven_strips.k");
  nlohmann::json meta = woven_meta();
  if (report_ssthk >= 0) meta["report"]["ssthk"] = report_ssthk;
  s.put(name, recipe, woven_text(), meta, o);
}

// A flat yarn-like layer of nx x ny shells (0.1 mm), per-node thickness and a residual stress
// in every element that differs from element to element.
inline std::string grid_layer(int nx, int ny) {
  std::string s;
  s.reserve(static_cast<size_t>(nx) * ny * 200);
  s += "*PART\nflat yarn layer\n1,1,1\n*SECTION_SHELL\n1,5,1.0,1\n0.1e-3\n";
  s += "*MAT_YARN_ELASTIC_BRITTLE\n1,1440.0,90.0e9,0.0,0.04\n*NODE\n";
  char b[200];
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      std::snprintf(b, sizeof b, "%d,%.9g,%.9g,%.9g\n", 1 + j * (nx + 1) + i, i * 1e-4, j * 1e-4,
                    1e-6 * ((i * 7 + j * 3) % 11));
      s += b;
    }
  s += "*ELEMENT_SHELL_THICKNESS\n";
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n1 = 1 + j * (nx + 1) + i;
      std::snprintf(b, sizeof b, "%d,1,%d,%d,%d,%d\n%.6g,%.6g,%.6g,%.6g\n", 1 + j * nx + i, n1, n1 + 1,
                    n1 + nx + 2, n1 + nx + 1, 0.1e-3, 0.09e-3, 0.1e-3, 0.095e-3);
      s += b;
    }
  s += "*INITIAL_STRESS_SHELL\n";
  for (int e = 1; e <= nx * ny; ++e) {
    std::snprintf(b, sizeof b, "%d,1,1\n0.0,%.9g,%.9g,0.0,%.9g,0.0,0.0,0.0\n", e, 1e6 + e, 2e5 - e, 0.5 * e);
    s += b;
  }
  return s;
}

}  // namespace dbtest
