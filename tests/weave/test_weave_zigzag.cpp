// A real weave that zig-zags (crimp23 "Zig-zag at the automatic damping"): the 6 x 6 quarter
// patch with [relax] initial_undulation = 0.4 at damping 2.6e6 1/s (the 10 x 10 example patch's
// automatic damping, 2 omega1) relaxes under the KE/IE tolerance with its yarn centre lines
// zig-zagging node to node (crimp 1.16 %, the 10 x 10 layer's 1.17 %); at three times that
// damping, 7.8e6, the yarns are clean cosines (crimp 0.67 %, the 10 x 10 layer's and the 3 x 3
// strip's). The first is refused by weft-layers and leaves no row in the library; the second is
// stored; the explicit [relax] accept_centre_line_zigzag writes the first and says so.
// About 2-5 s a weave on an idle core; the file weaves 5 times (9.5 s on the shared 2 cores).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "plugin/loader.h"
#include "weaver.h"

namespace {

std::string recipe(const std::string& damping, const std::string& extra = "") {
  return "[weave]\nyarns = 6\n[membrane]\nextent = 0.02\n[relax]\ninitial_undulation = 0.4\ndamping = " + damping +
         "\n" + extra;
}

std::string scratch() {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto d = std::filesystem::path(WEFT_BINARY_DIR) / "tests" / "weave" /
                 (std::string(t->test_suite_name()) + "." + t->name());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

struct Out {
  int rc = 0;
  std::string text;
};

Out layers(const std::string& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir + "' && '" + std::string(WEFT_BINARY_DIR) + "/bin/weft-layers' --plugins '" +
                          WEFT_PLUGIN_BUILD_DIR + "' --db layers.db " + args + " 2>&1";
  Out o;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) o.text.append(buf, n);
  const int st = pclose(p);
  o.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return o;
}

// Rows of the library's layers table, read with SQLite itself (not through the store).
int layer_rows(const std::string& db_path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return -1;
  }
  int n = -1;
  sqlite3_exec(db, "SELECT count(*) FROM layers", [](void* v, int, char** col, char**) {
    *static_cast<int*>(v) = std::atoi(col[0]);
    return 0;
  }, &n, nullptr);
  sqlite3_close(db);
  return n;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(WeaveZigzag, refused_without_a_row_and_stored_with_more_damping) {
  const std::string d = scratch();
  ASSERT_EQ(layers(d, "init").rc, 0);
  write(d + "/zigzag.toml", recipe("2.6e6"));
  const Out bad = layers(d, "weave zigzag.toml");
  EXPECT_NE(bad.rc, 0) << bad.text;
  // The message names the recipe file, a yarn and its position, the measured and the allowed
  // figure, and the fix.
  for (const char* s : {"zigzag.toml", "zig-zag node to node", "yarn W", " mm (", "where the yarn's own smooth shape allows",
                        "times the allowed", "Raise [relax] damping", "accept_centre_line_zigzag = true", "1.16 % warp"})
    EXPECT_NE(bad.text.find(s), std::string::npos) << s << "\n" << bad.text;
  EXPECT_EQ(bad.text.find("stored layer"), std::string::npos) << bad.text;
  EXPECT_EQ(layer_rows(d + "/layers.db"), 0);

  write(d + "/clean.toml", recipe("7.8e6"));
  const Out good = layers(d, "--json weave clean.toml");
  ASSERT_EQ(good.rc, 0) << good.text;
  const auto j = nlohmann::json::parse(good.text.substr(good.text.find('{')));
  const auto& c = j["report"]["centre_line"];
  EXPECT_LT(c["ratio"].get<double>(), 0.6) << c.dump();
  EXPECT_EQ(c["accepted"], "passed");
  EXPECT_NEAR(j["report"]["crimp_warp"].get<double>(), 0.0067, 0.0005);
  EXPECT_EQ(layer_rows(d + "/layers.db"), 1);
}

// Written anyway only when the recipe says so; the report and the stored recipe say it too.
TEST(WeaveZigzag, accepted_only_by_the_named_recipe_option) {
  weft::weave::WeaveOptions o;
  o.registry = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  const std::string text = recipe("2.6e6", "accept_centre_line_zigzag = true\n");
  const auto L = weft::weave::weave(text, "zigzag_accepted.toml", o);
  const auto& c = L.meta["report"]["centre_line"];
  EXPECT_GT(c["ratio"].get<double>(), 1.5) << c.dump();
  EXPECT_NE(c["accepted"].get<std::string>().find("accept_centre_line_zigzag"), std::string::npos);
  EXPECT_GT(L.meta["report"]["crimp_warp"].get<double>(), 0.011);  // the false crimp kept
  EXPECT_NE(L.recipe_toml.find("accept_centre_line_zigzag = true"), std::string::npos);
  // A non-boolean value is a recipe error naming the entry.
  try {
    weft::weave::parse_recipe(recipe("2.6e6", "accept_centre_line_zigzag = 1\n"), "bad.toml");
    ADD_FAILURE() << "accepted a number";
  } catch (const weft::weave::RecipeError& e) {
    EXPECT_NE(std::string(e.what()).find("[relax] accept_centre_line_zigzag: must be true or false"), std::string::npos)
        << e.what();
  }
}

// crimp23: "the strip's stall message came while the run was still settling". The 4 x 4 patch at
// u 0.4 and damping 2.6e6 ends its automatic max_time (2.37e-5 s) at KE/IE 1.1e-4, falling 29 % per
// window: the error says it is still settling and how much max_time it needs, not that more will
// not settle it; with the max_time it names the relaxation settles (and the centre-line check
// then refuses the zig-zag). About 2 s a weave.
TEST(WeaveZigzag, a_run_still_settling_at_max_time_is_told_the_max_time_it_needs) {
  weft::weave::WeaveOptions o;
  o.registry = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  const std::string base = "[weave]\nyarns = 4\n[membrane]\nextent = 0.02\n[relax]\ninitial_undulation = 0.4\ndamping = 2.6e6\n";
  std::string msg;
  try {
    weft::weave::weave(base, "settling.toml", o);
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  ASSERT_NE(msg.find("settling.toml: the weaving run did not relax"), std::string::npos) << msg;
  EXPECT_NE(msg.find("It is still settling"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("will not settle"), std::string::npos) << msg;
  const std::string key = "raise [relax] max_time to about ";
  const size_t at = msg.find(key);
  ASSERT_NE(at, std::string::npos) << msg;
  const double max_time = std::stod(msg.substr(at + key.size()));
  EXPECT_GT(max_time, 2.37e-5);
  EXPECT_LT(max_time, 1e-4);
  msg.clear();
  try {
    weft::weave::weave(base + "max_time = " + std::to_string(max_time) + "\n", "settling.toml", o);
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  EXPECT_EQ(msg.find("did not relax"), std::string::npos) << msg;
  EXPECT_NE(msg.find("zig-zag node to node"), std::string::npos) << msg;
}
