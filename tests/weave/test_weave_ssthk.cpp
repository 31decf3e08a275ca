// The recipe's [contact] ssthk (issue 11): the *CONTROL_CONTACT SSTHK a layer is woven under and
// made for. Default 0 (LS-DYNA's); a stored layer without it in its report reads as 1 (woven
// before the key existed); the weave deck states it; the weaver measures and removes
// penetrations with the contact thickness that SSTHK gives (0.4 x the shortest edge under 0).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/keyword_reader.h"
#include "plugin/loader.h"
#include "weaver.h"

namespace {

std::shared_ptr<weft::Registry> plugins() {
  static auto reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  return reg;
}

std::string recipe_error(const std::string& toml) {
  try {
    weft::weave::parse_recipe(toml, "r.toml");
  } catch (const weft::weave::RecipeError& e) {
    return e.what();
  }
  return "";
}

// 4 x 4 yarns, quarter, 8 elements per pitch (edges 0.125 mm along the yarns): about 0.3 s.
weft::weave::WovenLayer weave(const std::string& contact) {
  weft::weave::WeaveOptions o;
  o.registry = plugins();
  return weft::weave::weave("[weave]\nyarns = 4\n[membrane]\nextent = 0.01\n[contact]\n" + contact,
                            "small.toml", o);
}

}  // namespace

TEST(WeaveSsthk, recipe_key_defaults_to_lsdyna_and_refuses_other_values) {
  EXPECT_EQ(weft::weave::parse_recipe("", "r.toml").ssthk, 0);
  EXPECT_EQ(weft::weave::parse_recipe("[contact]\nssthk = 1\n", "r.toml").ssthk, 1);
  EXPECT_EQ(weft::weave::parse_recipe("[contact]\nssthk = 0\n", "r.toml").ssthk, 0);
  const std::string two = recipe_error("[contact]\nsfs = 0.1\nssthk = 2\n");
  EXPECT_NE(two.find("r.toml:3"), std::string::npos) << two;
  EXPECT_NE(two.find("[contact] ssthk"), std::string::npos) << two;
  EXPECT_NE(two.find("0..1"), std::string::npos) << two;
  const std::string half = recipe_error("[contact]\nssthk = 0.5\n");
  EXPECT_NE(half.find("[contact] ssthk"), std::string::npos) << half;
  EXPECT_NE(half.find("integer"), std::string::npos) << half;
}

TEST(WeaveSsthk, a_report_without_the_key_reads_as_the_ssthk_1_it_was_woven_under) {
  EXPECT_EQ(weft::weave::woven_ssthk(nlohmann::json::object()), 1);
  EXPECT_EQ(weft::weave::woven_ssthk({{"weaver_version", 2}}), 1);
  EXPECT_EQ(weft::weave::woven_ssthk({{"ssthk", 0}}), 0);
  EXPECT_EQ(weft::weave::woven_ssthk({{"ssthk", 1}}), 1);
  EXPECT_THROW(weft::weave::woven_ssthk({{"ssthk", 2}}), std::runtime_error);
  EXPECT_THROW(weft::weave::woven_ssthk({{"ssthk", "0"}}), std::runtime_error);
}

TEST(WeaveSsthk, the_control_card_reads_as_its_ssthk) {
  for (int s : {0, 1}) {
    const std::string deck = "*KEYWORD\n*CONTROL_TERMINATION\n1e-6,0\n" + weft::weave::control_contact_card(s) + "*END\n";
    const weft::Model m = weft::read_deck_text(deck, "cc.k", *plugins());
    EXPECT_TRUE(m.control_contact.given);
    EXPECT_EQ(m.control_contact.ssthk, s);
    EXPECT_DOUBLE_EQ(m.control_contact.slsfac, 0.1);
  }
}

// One quad 0.125 x 0.238 mm (a strip of the example's layer), 0.156 mm thick, and a thin one
// beside it (0.03 mm): under SSTHK 0 the thick one contacts at 0.4 x 0.125 = 0.05 mm, the thin
// one keeps its 0.03 mm; a node on both takes the largest limit of its quads, capped by its
// own thickness; under SSTHK 1 nothing changes.
TEST(WeaveSsthk, contact_geometry_limits_to_0_4_of_the_shortest_edge) {
  weft::weave::PatchGeometry g;
  const double a = 0.125e-3, b = 0.238e-3;
  for (double y : {0.0, b, 2 * b})
    for (double x : {0.0, a}) g.x.insert(g.x.end(), {x, y, 0.0});
  g.node_thick = {0.156e-3, 0.156e-3, 0.156e-3, 0.156e-3, 0.03e-3, 0.03e-3};
  g.node_yarn.assign(6, 0);
  g.quads = {0, 1, 3, 2, 2, 3, 5, 4};
  g.quad_thick = {0.156e-3, 0.03e-3};
  g.quad_yarn = {0, 0};
  const auto c0 = weft::weave::contact_geometry(g, 0);
  EXPECT_NEAR(c0.quad_thick[0], 0.4 * a, 1e-15);
  EXPECT_EQ(c0.quad_thick[1], 0.03e-3);
  for (int i : {0, 1, 2, 3}) EXPECT_NEAR(c0.node_thick[i], 0.4 * a, 1e-15) << i;
  for (int i : {4, 5}) EXPECT_EQ(c0.node_thick[i], 0.03e-3) << i;
  EXPECT_EQ(c0.x, g.x);
  const auto c1 = weft::weave::contact_geometry(g, 1);
  EXPECT_EQ(c1.quad_thick, g.quad_thick);
  EXPECT_EQ(c1.node_thick, g.node_thick);
}

// The same small weave under both settings: each states its SSTHK in the weave deck, the report
// and the include; the layer woven under 0 lies thinner (its crossings close to the 0.05 mm
// contact, not the strips' 0.1-0.16 mm) and has no penetration left of the contact it is made
// for, which the SSTHK 1 measure would see as penetrated.
TEST(WeaveSsthk, the_weave_runs_under_the_recipes_ssthk) {
  const auto L0 = weave("ssthk = 0\n");
  const auto L1 = weave("ssthk = 1\n");
  EXPECT_NE(L0.weave_deck.find(weft::weave::control_contact_card(0)), std::string::npos);
  EXPECT_NE(L1.weave_deck.find(weft::weave::control_contact_card(1)), std::string::npos);
  EXPECT_EQ(L0.meta["report"]["ssthk"], 0);
  EXPECT_EQ(L1.meta["report"]["ssthk"], 1);
  EXPECT_EQ(weft::weave::kWeaverVersion, L0.meta["report"]["weaver_version"].get<int>());
  EXPECT_NE(L0.include_k.find("woven under *CONTROL_CONTACT SSTHK 0"), std::string::npos);
  EXPECT_NE(L1.include_k.find("woven under *CONTROL_CONTACT SSTHK 1"), std::string::npos);
  const double t0 = L0.meta["report"]["thickness"], t1 = L1.meta["report"]["thickness"];
  std::printf("4 x 4 weave: thickness %.4g mm under SSTHK 0, %.4g mm under 1; crimp %.4g / %.4g; "
              "penetration left %.3g / %.3g m\n",
              t0 * 1e3, t1 * 1e3, L0.meta["report"]["crimp_warp"].get<double>(),
              L1.meta["report"]["crimp_warp"].get<double>(), L0.meta["report"]["max_penetration"].get<double>(),
              L1.meta["report"]["max_penetration"].get<double>());
  EXPECT_LT(t0, t1 - 0.05e-3);
  EXPECT_EQ(L0.meta["report"]["max_penetration"].get<double>(), 0.0);
  EXPECT_LT(L0.meta["report"]["final_ke_ratio"].get<double>(), 1e-4);
}
