// The 1/10 Taylor bar of examples/taylor_gap (taylor_gap_s10.k, campaign_scaled.toml) against the
// full bar, real weft runs of the coarse meshes at 210 m/s (four runs, about a second each).
// Physics: rate-independent plasticity has no length scale, so at the same impact speed a bar
// scaled by 1/10 (mesh and times) ends at the same L_f / L0, foot / D0 and profile; with
// Cowper-Symonds rate hardening its strain rate is 10 times higher and it deforms less, which is
// what makes the scaled shots a separating series for the rate effect. Also: an effect's include
// swap that no case's deck includes, or a case's own swap its deck lacks, is refused at load.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "campaign.h"
#include "model.h"

using namespace weft::gap;
namespace fs = std::filesystem;

namespace {

const std::string kDir = std::string(WEFT_SOURCE_DIR) + "/examples/taylor_gap";

struct Tmp {
  fs::path p = fs::temp_directory_path() / ("weft_gap_scaled_" + std::to_string(::getpid()));
  Tmp() { fs::create_directories(p); }
  ~Tmp() { fs::remove_all(p); }
};

// Initial length and diameter from the mesh files themselves (max - min of the node coordinates),
// so the comparison does not assume the scale it checks.
struct Extent {
  double length = 0, diameter = 0;
};
Extent extent(const std::string& mesh) {
  std::ifstream in(mesh);
  std::string line;
  bool nodes = false;
  double zlo = 1e300, zhi = -1e300, rmax = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '*') {
      nodes = line.rfind("*NODE", 0) == 0;
      continue;
    }
    if (!nodes || line.empty() || line[0] == '$') continue;
    std::istringstream ls(line);
    long id;
    double x, y, z;
    if (!(ls >> id >> x >> y >> z)) continue;
    zlo = std::min(zlo, z), zhi = std::max(zhi, z), rmax = std::max(rmax, std::hypot(x, y));
  }
  return {zhi - zlo, 2 * rmax};
}

}  // namespace

TEST(GapScaled, TenthScaleBarMatchesWithoutRateAndSeparatesRate) {
  Tmp tmp;
  Campaign c = load_campaign(kDir + "/campaign_scaled.toml");
  c.settings.cache = (tmp.p / "cache.sqlite").string();
  c.settings.run_dir = (tmp.p / "runs").string();
  c.settings.workers = 2;
  const Extent full = extent(kDir + "/mesh_coarse.k"), small = extent(kDir + "/mesh_coarse_s10.k");
  ASSERT_NEAR(small.length / full.length, 0.1, 1e-9);
  const int wg = c.case_index("wg210"), s10 = c.case_index("s10_210");
  ASSERT_GE(wg, 0);
  ASSERT_GE(s10, 0);
  ASSERT_EQ(c.cases[wg].parameters.at("V0"), c.cases[s10].parameters.at("V0"));
  const int len = c.observable_index("final_length"), foot = c.observable_index("foot_diameter"),
            width = c.observable_index("width_0p2L0");
  std::vector<Setting> batch;
  for (double src : {0.0, 1.0e4})
    for (int ci : {wg, s10}) {
      Setting s{ci, c.cases[ci].parameters, c.cases[ci].includes};
      s.params["SIGY"] = 4.0e8;
      s.params["SRC"] = src;
      batch.push_back(s);
    }
  SolverModel m(c, std::string(WEFT_BINARY_DIR) + "/bin/weft");
  const auto p = m.evaluate(batch);
  for (const auto& q : p) {
    ASSERT_TRUE(q.ok()) << q.error;
    for (const auto& v : q.obs) ASSERT_TRUE(v.ok()) << v.error;
  }
  // Nondimensional observables: L_f / L0, foot / D0, width at 0.2 L0 / D0.
  auto nd = [&](const Prediction& q, const Extent& e, int o) {
    return q.obs[o].value / (o == len ? e.length : e.diameter);
  };
  auto und = [&](const Prediction& q, const Extent& e, int o) {
    return q.obs[o].u / (o == len ? e.length : e.diameter);
  };
  // The bound: the two bars' own extraction u (late-time spread, symmetry spread) plus 1e-4 for
  // the round-off of a different time step sequence. The mesh's numerical uncertainty is far
  // larger (coarse -> medium at 210 m/s: 0.9 % of L0 on the length, 10 % of D0 on the foot,
  // tools/weft-gap/README.md), and it is the same for both bars (the same mesh, scaled), so a
  // scale-dependent term anywhere in the solver (an absolute tolerance, a length in a contact or
  // hourglass constant) shows up here well before it would be hidden by the mesh error.
  for (int o : {len, foot, width}) {
    const double a = nd(p[0], full, o), b = nd(p[1], small, o);
    const double tol = und(p[0], full, o) + und(p[1], small, o) + 1e-4;
    std::cout << "  " << c.observables[o].name << " / size, no rate: full " << a << ", 1/10 " << b
              << ", difference " << b - a << " (bound " << tol << ")\n";
    EXPECT_NEAR(a, b, tol) << c.observables[o].name;
  }
  // With SRC 1e4 s^-1 (SRP 5) the small bar, at 10 times the strain rate, is the stronger one:
  // it shortens less and spreads less than the full bar, by more than the mesh's own difference.
  const double lf = nd(p[2], full, len), ls = nd(p[3], small, len);
  const double ff = nd(p[2], full, foot), fs_ = nd(p[3], small, foot);
  std::cout << "  SRC 1e4: L_f / L0 full " << lf << ", 1/10 " << ls << "; foot / D0 full " << ff
            << ", 1/10 " << fs_ << "\n";
  EXPECT_GT(ls - lf, 0.009);  // 0.9 % of L0: the coarse -> medium step at this shot
  EXPECT_LT(fs_, ff);
  // Both bars stiffen with the rate term (a check that SRC reaches the runs at all).
  EXPECT_GT(lf, nd(p[0], full, len));
  EXPECT_GT(ls, nd(p[1], small, len));
}

TEST(GapScaled, IncludeSwapsNameAnIncludeOfSomeDeck) {
  Tmp tmp;
  std::string text;
  {
    std::ifstream in(kDir + "/campaign_scaled.toml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  // The campaign file is read from the example folder (its relative paths): write variants beside
  // nothing, with the deck paths made absolute.
  auto variant = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    for (const char* f : {"taylor_gap.k", "taylor_gap_s10.k", "wilkins_guinan_1973.csv"}) {
      const std::string q = std::string("\"") + f + "\"";
      for (auto k = t.find(q); k != std::string::npos; k = t.find(q, k + kDir.size() + 2))
        t.replace(k, q.size(), "\"" + kDir + "/" + f + "\"");
    }
    const auto path = tmp.p / "c.toml";
    std::ofstream(path) << t;
    return path.string();
  };
  EXPECT_NO_THROW(load_campaign(variant("", "")));
  const auto bad_effect = variant("\"mesh_coarse_s10.k\" = \"mesh_medium_s10.k\"",
                                  "\"mesh_coarse_s1.k\" = \"mesh_medium_s10.k\"");
  try {
    load_campaign(bad_effect);
    ADD_FAILURE() << "an effect include no deck has was accepted";
  } catch (const CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("effect 'mesh_refinement': include 'mesh_coarse_s1.k' is not an *INCLUDE of any case's deck"),
              std::string::npos)
        << e.what();
  }
  const auto bad_case = variant("deck = \"taylor_gap_s10.k\"\nsplit = \"probe\"\nparameters = { V0 = 89.0 }",
                                "deck = \"taylor_gap_s10.k\"\nsplit = \"probe\"\nincludes = { \"mesh_coarse.k\" = \"mesh_medium.k\" }\nparameters = { V0 = 89.0 }");
  try {
    load_campaign(bad_case);
    ADD_FAILURE() << "a case include its deck lacks was accepted";
  } catch (const CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("case 's10_089': include 'mesh_coarse.k' is not an *INCLUDE of its deck"),
              std::string::npos)
        << e.what();
  }
}
