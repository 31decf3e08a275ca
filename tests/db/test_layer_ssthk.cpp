// A woven layer's export states the *CONTROL_CONTACT SSTHK it was woven under (issue 11), so
// that a master deck stating another is refused by weft's reader, naming both places; layers
// stored before the recipe key existed (no "ssthk" in their report) export as SSTHK 1; a layer
// without a recipe (imported, not woven) leaves the setting to the master deck.
#include <filesystem>
#include <fstream>

#include "db_test_util.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"

using weft::db::LayerStore;
using namespace dbtest;

namespace {

const std::string kCard0 = "*CONTROL_CONTACT\n0.1,0,1,0,1,0,1,0\n0,0,0,0,0,0,0,0\n";
const std::string kCard1 = "*CONTROL_CONTACT\n0.1,0,1,0,1,0,1,0\n0,0,0,0,0,1,0,0\n";

// The store's export of `name` written as layer.k next to a master deck main.k that includes it
// after `master_cards`; returns the reader's errors (none: empty) and the model's SSTHK.
std::vector<std::string> read_master(const std::string& dir, const LayerStore& s, const std::string& name,
                                     const std::string& master_cards, int* ssthk = nullptr) {
  std::ofstream(dir + "/layer.k") << s.export_include(name);
  std::ofstream(dir + "/main.k") << "*KEYWORD\n*CONTROL_TERMINATION\n1e-6,0\n" + master_cards +
                                        "*INCLUDE\nlayer.k\n*END\n";
  try {
    const weft::Model m = weft::read_deck(dir + "/main.k", *plugins().registry);
    if (ssthk) *ssthk = m.control_contact.ssthk;
  } catch (const weft::InputError& e) {
    return e.messages();
  }
  return {};
}

}  // namespace

TEST(LayerSsthk, export_states_the_woven_ssthk_and_legacy_layers_read_as_1) {
  const std::string dir = scratch();
  LayerStore s(dir + "/l.db", plugins(), true);
  put_woven(s, "legacy");  // its report has no "ssthk": woven before the key
  nlohmann::json meta = woven_meta();
  meta["report"]["ssthk"] = 0;
  weft::db::PutOptions o;
  o.source_name = data("woven_strips.k");
  s.put("thin", woven_recipe() + "\n[contact]\nssthk = 0\n", woven_text(), meta, o);
  EXPECT_EQ(s.get("thin").report["ssthk"], 0);  // kept in the library's report
  const std::string legacy = s.export_include("legacy"), thin = s.export_include("thin");
  EXPECT_NE(legacy.find(kCard1), std::string::npos) << legacy.substr(legacy.find("*CONTROL_CONTACT") - 200, 400);
  EXPECT_EQ(legacy.find(kCard0), std::string::npos);
  EXPECT_NE(thin.find(kCard0), std::string::npos);
  EXPECT_NE(thin.find("woven under *CONTROL_CONTACT SSTHK 0"), std::string::npos);
  // A layer without a recipe was not woven here: the master deck decides.
  s.put("imported", "", woven_text(), woven_meta(), o);
  EXPECT_EQ(s.export_include("imported").find("\n*CONTROL_CONTACT\n"), std::string::npos);
  // A report with a bad value is an error, not a guess.
  meta["report"]["ssthk"] = 3;
  s.put("bad", woven_recipe(), woven_text(), meta, o);
  EXPECT_THROW(s.export_include("bad"), weft::db::DbError);
}

TEST(LayerSsthk, a_master_deck_stating_another_ssthk_is_refused_naming_both_places) {
  const std::string dir = scratch();
  LayerStore s(dir + "/l.db", plugins(), true);
  put_woven(s, "thin", 0);
  put_woven(s, "legacy");
  // Same setting (blank fields at their defaults): accepted.
  int ssthk = -1;
  auto e = read_master(dir, s, "thin", "*CONTROL_CONTACT\n0.1\n0,0,0,0,0,0\n", &ssthk);
  EXPECT_TRUE(e.empty()) << e.front();
  EXPECT_EQ(ssthk, 0);
  // No *CONTROL_CONTACT in the master: the layer's applies (the legacy layer's SSTHK 1 too).
  ssthk = -1;
  e = read_master(dir, s, "legacy", "", &ssthk);
  EXPECT_TRUE(e.empty()) << e.front();
  EXPECT_EQ(ssthk, 1);
  // The master states SSTHK 1 for a layer woven under 0: refused, naming both files.
  e = read_master(dir, s, "thin", kCard1);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find(dir + "/layer.k:"), std::string::npos) << e[0];
  EXPECT_NE(e[0].find(dir + "/main.k:"), std::string::npos) << e[0];
  EXPECT_NE(e[0].find("(SSTHK 1 vs 0)"), std::string::npos) << e[0];
  // And the other way round.
  e = read_master(dir, s, "legacy", kCard0);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("(SSTHK 0 vs 1)"), std::string::npos) << e[0];
}

// The export read back into a library keeps its SSTHK (the card goes into the report); a
// *CONTROL_CONTACT other than the one an export writes stays the master deck's and is refused.
TEST(LayerSsthk, an_exported_layer_imports_again_with_its_ssthk) {
  const std::string dir = scratch();
  LayerStore s(dir + "/l.db", plugins(), true);
  put_woven(s, "thin", 0);
  const std::string text = s.export_include("thin");
  nlohmann::json bare = woven_meta();
  bare["report"].erase("ssthk");
  s.put("again", woven_recipe(), text, bare);
  EXPECT_EQ(s.get("again").report["ssthk"], 0);
  EXPECT_NE(s.export_include("again").find(kCard0), std::string::npos);
  // The card and a report that disagree: an error, not a guess.
  nlohmann::json one = woven_meta();
  one["report"]["ssthk"] = 1;
  EXPECT_THROW(s.put("clash", woven_recipe(), text, one), weft::db::DbError);
  // Another card 1 (SLSFAC 0.05): not a layer's.
  std::string other = text;
  other.replace(other.find("\n0.1,0,1,0,1,0,1,0\n"), 20, "\n0.05,0,1,0,1,0,1,0\n");
  EXPECT_THROW(s.put("other", woven_recipe(), other, bare), weft::InputError);
}
