// Campaign TOML and measured-data CSV: a good campaign reads completely; every bad entry is an
// error that names the file, the line and the entry.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "campaign.h"

using namespace weft::gap;
namespace fs = std::filesystem;

namespace {

struct Dir {
  fs::path p;
  Dir() {
    p = fs::temp_directory_path() / ("weft_gap_campaign_" + std::to_string(::getpid()));
    fs::create_directories(p);
  }
  ~Dir() { fs::remove_all(p); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(p / name) << text; }
};

const char* kGood = R"(
[campaign]
name = "t"
model = "analytic:taylor"
measured = "m.csv"
parameters = { L0 = 0.02 }
[[baseline]]
name = "SIGY"
lo = 1e8
hi = 1e9
[[observable]]
name = "len"
extractor = "taylor_final_length"
unit = "mm"
[[case]]
name = "a"
split = "calibration"
parameters = { V0 = 100.0 }
[[case]]
name = "b"
split = "heldout"
parameters = { V0 = 200.0 }
[[case]]
name = "p"
split = "probe"
parameters = { V0 = 300.0 }
[[effect]]
name = "rate"
param = { name = "SRC", lo = 1e3, hi = 1e7, scale = "log" }
off = { SRC = 0.0 }
set = { SRP = 5.0 }
[[effect]]
name = "thermal"
unavailable = "no temperature in MAT_003"
)";

std::string all(const CampaignError& e) {
  std::string s;
  for (const auto& m : e.messages()) s += m + "\n";
  return s;
}

}  // namespace

TEST(GapCampaign, ReadsCasesSplitMeasurementsAndCatalogue) {
  Dir d;
  d.write("c.toml", kGood);
  d.write("m.csv", "# comment\ncase,observable,value,u,unit,note\na,len,18.5,0.2,mm,\"x, y\"\nb,len,0.0155,0.0002,m,\n");
  const Campaign c = load_campaign((d.p / "c.toml").string());
  ASSERT_EQ(c.cases.size(), 3u);
  EXPECT_EQ(c.cases[0].split, Split::calibration);
  EXPECT_EQ(c.cases[1].split, Split::heldout);
  EXPECT_EQ(c.cases[2].split, Split::probe);
  EXPECT_DOUBLE_EQ(c.cases[1].parameters.at("V0"), 200.0);
  EXPECT_DOUBLE_EQ(c.cases[1].parameters.at("L0"), 0.02);  // from [campaign] parameters
  ASSERT_EQ(c.measurements.size(), 2u);
  EXPECT_NEAR(c.measurements[0].value, 18.5e-3, 1e-15);  // mm -> m
  EXPECT_NEAR(c.measurements[0].u, 0.2e-3, 1e-15);
  EXPECT_NEAR(c.measurements[1].value, 0.0155, 1e-15);
  ASSERT_EQ(c.effects.size(), 2u);
  EXPECT_TRUE(c.effects[0].params[0].log);
  EXPECT_NEAR(c.effects[0].params[0].start, 1e5, 1e-6);  // geometric middle of a log prior
  EXPECT_FALSE(c.effects[1].available);
  EXPECT_DOUBLE_EQ(c.baseline[0].start, 5.5e8);
}

TEST(GapCampaign, BadEntriesAreErrorsNamingTheEntry) {
  Dir d;
  std::string t = kGood;
  t.replace(t.find("split = \"heldout\""), 17, "split = \"later\"");
  t.replace(t.find("extractor = \"taylor_final_length\""), 33, "extractor = \"taylor_lenght\"");
  t += "[[case]]\nname = \"a\"\nsplit = \"calibration\"\nparameters = { SIGY = 3e8 }\n";
  t += "[[effect]]\nname = \"fric\"\nparam = { name = \"FRIC\", lo = 0.5, hi = 0.1 }\n";
  d.write("c.toml", t);
  d.write("m.csv", "case,observable,value,u,unit\na,len,18.5,0,mm\nzz,len,1,1,mm\na,len,18,1,furlong\np,len,3,1,mm\n");
  try {
    load_campaign((d.p / "c.toml").string());
    FAIL() << "bad campaign accepted";
  } catch (const CampaignError& e) {
    const std::string m = all(e);
    EXPECT_NE(m.find("case 'b': split = 'later'"), std::string::npos) << m;
    EXPECT_NE(m.find("observable 'len': extractor 'taylor_lenght' unknown"), std::string::npos) << m;
    EXPECT_NE(m.find("case 'a': defined twice"), std::string::npos) << m;
    EXPECT_NE(m.find("sets baseline parameter 'SIGY'"), std::string::npos) << m;
    EXPECT_NE(m.find("effect 'fric' param: lo must be below hi"), std::string::npos) << m;
    EXPECT_NE(m.find("param 'FRIC' needs its off value"), std::string::npos) << m;
    EXPECT_NE(m.find("m.csv:2: a/len: u '0' must be a positive number"), std::string::npos) << m;
    EXPECT_NE(m.find("m.csv:3: zz/len: case 'zz' is not in the campaign"), std::string::npos) << m;
    EXPECT_NE(m.find("m.csv:4: a/len: unit 'furlong' unknown"), std::string::npos) << m;
    EXPECT_NE(m.find("m.csv:4: a/len: measured twice"), std::string::npos) << m;
    EXPECT_NE(m.find("m.csv:5: p/len: case 'p' is a probe case"), std::string::npos) << m;
    // file:line of the TOML entry
    EXPECT_NE(m.find("c.toml:"), std::string::npos) << m;
  }
}

TEST(GapCampaign, UnknownKeysAndMissingPiecesAreErrors) {
  Dir d;
  std::string t = kGood;
  t.replace(t.find("name = \"b\""), 10, "name = \"b\"\nsplt = \"x\"");
  t.replace(t.find("model = \"analytic:taylor\""), 25, "model = \"analytic:taylor\"\nworkers = 2");
  d.write("c.toml", t);
  d.write("m.csv", "case,observable,value,u,unit\nb,len,18.5,0.1,mm\n");
  try {
    load_campaign((d.p / "c.toml").string());
    FAIL() << "bad campaign accepted";
  } catch (const CampaignError& e) {
    const std::string m = all(e);
    EXPECT_NE(m.find("case 'b': unknown key 'splt'"), std::string::npos) << m;
    EXPECT_NE(m.find("[campaign]: unknown key 'workers'"), std::string::npos) << m;
    EXPECT_NE(m.find("no calibration case has data"), std::string::npos) << m;
  }
}

// The design lattice needs nodes on both ends of every prior: design_step 1/N or 0.
TEST(GapCampaign, DesignStepIsOneOverAnInteger) {
  Dir d;
  d.write("m.csv", "case,observable,value,u,unit\na,len,18.5,0.2,mm\n");
  d.write("c.toml", std::string(kGood) + "[diagnosis]\ndesign_step = 0.125\n");
  EXPECT_DOUBLE_EQ(load_campaign((d.p / "c.toml").string()).settings.design_step, 0.125);
  for (const char* bad : {"0.3", "-0.1", "0.75"}) {
    d.write("c.toml", std::string(kGood) + "[diagnosis]\ndesign_step = " + bad + "\n");
    try {
      load_campaign((d.p / "c.toml").string());
      ADD_FAILURE() << "design_step " << bad << " accepted";
    } catch (const CampaignError& e) {
      EXPECT_NE(all(e).find("design_step must be 0 (off) or 1/N"), std::string::npos) << all(e);
    }
  }
}

// The fabric extractors' layer_json is a file of the campaign: made absolute relative to the
// campaign file's folder when the campaign is read (a self-test moves run_dir, so a path relative
// to the run folder would point elsewhere).
TEST(GapCampaign, LayerJsonIsRelativeToTheCampaignFile) {
  Dir d;
  fs::create_directories(d.p / "sub");
  std::string text = kGood;
  const std::string obs = "extractor = \"taylor_final_length\"\n";
  text.replace(text.find(obs), obs.size(), "extractor = \"fabric_broken_yarns\"\nlayer_json = \"../meta/layer.json\"\n");
  d.write("sub/c.toml", text);
  d.write("sub/m.csv", "case,observable,value,u,unit\na,len,1,0.1,mm\n");
  const Campaign c = load_campaign((d.p / "sub" / "c.toml").string());
  ASSERT_EQ(c.observables.size(), 1u);
  const std::string got = c.observables[0].text.at("layer_json");
  EXPECT_TRUE(fs::path(got).is_absolute()) << got;
  EXPECT_EQ(fs::path(got), fs::absolute(d.p / "meta" / "layer.json").lexically_normal());
  // a pack's layers_json: each file of the list
  text = kGood;
  text.replace(text.find(obs), obs.size(), "extractor = \"fabric_layers_perforated\"\nlayers_json = \"a.json;../b.json\"\n");
  d.write("sub/c.toml", text);
  const Campaign p = load_campaign((d.p / "sub" / "c.toml").string());
  EXPECT_EQ(p.observables[0].text.at("layers_json"),
            fs::absolute(d.p / "sub" / "a.json").lexically_normal().string() + ";" +
                fs::absolute(d.p / "b.json").lexically_normal().string());
}
