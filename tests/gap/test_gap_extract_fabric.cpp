// The fabric extractors (tools/weft-gap/extract_fabric.cpp) on a synthetic single-layer run
// folder with known answers, laid out as examples/single_layer/run.sh leaves it (OUT/layer.json
// beside OUT/run/): three yarns of separate shells (Wp0 and Wf0 of 2 strips x 2 stations, Wp1
// of 2 strips at one station), a membrane shell, a one-hex bullet (part 10). Erosion: Wp0 is
// cut at 2 us (its first strip alone at 1 us is damage), Wp1 only damaged at 3 us, Wf0 cut at
// 5 us, a bullet element at 4.5 us (not a yarn). States at 0, 2, 4, 6 us. Each answer is chosen
// so that a wrong reading (counting damage, broken yarns' dragged ends, dead or membrane
// elements, the wrong glstat row) gives another number; then each input missing in turn.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "extract.h"
#include "extract_fabric.h"
#include "io/output.h"

using namespace weft::gap;
namespace fs = std::filesystem;

namespace {

constexpr double mm = 1e-3, us = 1e-6;
constexpr double kMass = 2e-3, kV0 = 300;  // bullet part 10 (kg, m/s towards -z)

struct Out {
  fs::path dir = fs::temp_directory_path() / ("weft_gap_fabric_" + std::to_string(::getpid()));
  fs::path run = dir / "run";
  Out() { fs::create_directories(run); }
  ~Out() { fs::remove_all(dir); }
};

// Element id -> erosion time (s); ids 1..11 shells, 100 the bullet hex.
const std::map<int64_t, double> kErode = {{1, 1 * us}, {2, 2 * us}, {9, 3 * us}, {100, 4.5 * us},
                                          {7, 4 * us}, {8, 5 * us}};

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

void write_layer(const fs::path& p) {
  write_text(p, R"({"parts": [{"id": 1, "role": "yarn"}, {"id": 3, "role": "membrane"}],
    "yarns": [{"name": "Wp0", "ranges": [[1, 4]]}, {"name": "Wf0", "ranges": [[5, 8]]},
              {"name": "Wp1", "ranges": [[9, 10]]}]})");
}

void write_erosion(const fs::path& p, bool cuts = true) {
  std::string s = "time,cycle,element_id,part_id,criterion,value\n";
  for (const auto& [e, t] : kErode) {
    if (!cuts && (e == 2 || e == 8)) continue;
    s += std::to_string(t) + "," + std::to_string(static_cast<int>(t / 1e-9)) + "," + std::to_string(e) + "," +
         (e == 100 ? "10" : "1") + ",test criterion,0.05\n";
  }
  write_text(p, s);
}

// glstat every 1 us, time_step (i + 1) ns: the row nearest a break gives its u.
void write_glstat(const fs::path& p, bool with_step = true) {
  std::string s = with_step ? "time,time_step,kinetic_energy\n" : "time,kinetic_energy\n";
  for (int i = 0; i <= 6; ++i) {
    char b[96];
    if (with_step) std::snprintf(b, sizeof b, "%.9g,%.9g,1\n", i * us, (i + 1) * 1e-9);
    else std::snprintf(b, sizeof b, "%.9g,1\n", i * us);
    s += b;
  }
  write_text(p, s);
}

// Bullet v = 300 - 10 i m/s at i us, i = 0..8, then 211 and 209 at 9 and 10 us (the last 10 %:
// value 209, u 1); part 1's rows in between must be ignored.
void write_matsum(const fs::path& p, bool with_pz = true) {
  std::string s = std::string("time,part_id,kinetic_energy,") + (with_pz ? "z_momentum\n" : "x_momentum\n");
  for (int i = 0; i <= 10; ++i) {
    const double v = i <= 8 ? kV0 - 10 * i : (i == 9 ? 211 : 209);
    char b[160];
    std::snprintf(b, sizeof b, "%.9g,1,5,7\n%.9g,10,%.17g,%.17g\n", i * us, i * us, 0.5 * kMass * v * v, -kMass * v);
    s += b;
  }
  write_text(p, s);
}

// d3plot.h5 through weft's own writer. through: the bullet ends below the intact Wp1 (1) or
// above it (0).
void write_d3plot(const fs::path& dir, bool through) {
  std::vector<double> x0;
  std::vector<int32_t> sconn, hconn;
  std::vector<int64_t> nid, sid, spid, hid = {100}, hpid = {10};
  auto node = [&](double x, double y, double z) {
    x0.insert(x0.end(), {x * mm, y * mm, z * mm});
    nid.push_back(static_cast<int64_t>(nid.size()) + 1);
    return static_cast<int32_t>(nid.size() - 1);
  };
  auto quad = [&](int64_t id, int64_t part, double xa, double xb, double ya, double yb) {
    for (auto [x, y] : {std::pair{xa, ya}, {xb, ya}, {xb, yb}, {xa, yb}}) sconn.push_back(node(x, y, 0));
    sid.push_back(id);
    spid.push_back(part);
  };
  quad(1, 1, 0, 1, 0, 0.5);  // Wp0 (along x): station x 0..1, strips y 0..0.5, 0.5..1
  quad(2, 1, 0, 1, 0.5, 1);
  quad(3, 1, 1, 2, 0, 0.5);  // station x 1..2
  quad(4, 1, 1, 2, 0.5, 1);
  quad(5, 1, 3, 3.5, 0, 1);  // Wf0 (along y): station y 0..1, strips x 3..3.5, 3.5..4
  quad(6, 1, 3.5, 4, 0, 1);
  quad(7, 1, 3, 3.5, 1, 2);  // station y 1..2
  quad(8, 1, 3.5, 4, 1, 2);
  quad(9, 1, 0, 1, 2, 2.5);  // Wp1: one station, two strips
  quad(10, 1, 0, 1, 2.5, 3);
  quad(11, 3, 5, 6, 0, 1);  // membrane
  const size_t n_shell_nodes = nid.size();
  for (double z : {1.0, 3.0})
    for (auto [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}) hconn.push_back(node(x, y, z));
  weft::MeshView mv;
  mv.n_nodes = static_cast<int64_t>(nid.size());
  mv.node_ids = nid.data();
  mv.x0 = x0.data();
  mv.families.push_back({"shell", 4, static_cast<int64_t>(sid.size()), sconn.data(), sid.data(), spid.data()});
  mv.families.push_back({"solid", 8, 1, hconn.data(), hid.data(), hpid.data()});
  weft::XdmfWriter w(dir.string(), "d3plot", mv);
  int64_t cycle = 0;
  for (int k = 0; k < 4; ++k) {
    const double t = 2 * k * us;
    std::vector<double> x = x0;
    auto shift = [&](int64_t elem, double dz) {  // elements' own nodes: 4 per shell, in id order
      for (int j = 0; j < 4; ++j) x[3 * (4 * (elem - 1) + j) + 2] += dz * mm;
    };
    const double defl[4] = {0, 1, 3, 4};  // Wf0's live strip 5: the fabric's deflection
    shift(5, -defl[k]);
    shift(11, k > 0 ? -30 : 0);  // membrane: not the fabric's yarns
    if (k >= 2) shift(9, -50);   // Wp1's strip, dead from 3 us
    if (k == 3) {
      shift(4, -20);  // Wp0's live strip, dragged: Wp0 broke at 2 us, its ends do not hold
      shift(10, -5);  // Wp1's live strip: the lowest intact yarn node, -5 mm
      for (size_t i = n_shell_nodes; i < nid.size(); ++i) x[3 * i + 2] += (through ? -13 : -6) * mm;
    }
    std::vector<uint8_t> sa(sid.size()), ha(1);
    for (size_t e = 0; e < sid.size(); ++e) sa[e] = !(kErode.count(sid[e]) && kErode.at(sid[e]) <= t);
    ha[0] = t < 4.5 * us;
    weft::StateView s;
    s.time = t;
    s.cycle = cycle++;
    s.x = x.data();
    weft::FamilyStateView fs_shell, fs_solid;
    fs_shell.alive = sa.data();
    fs_solid.alive = ha.data();
    s.families = {fs_shell, fs_solid};
    w.write_state(s);
  }
  w.close();
}

void write_all(const Out& o, bool through = true) {
  write_layer(o.dir / "layer.json");
  write_erosion(o.run / "erosion.csv");
  write_glstat(o.run / "glstat.csv");
  write_matsum(o.run / "matsum.csv");
  write_d3plot(o.run, through);
}

ObservableDef obs(const std::string& ex) {
  ObservableDef d;
  d.name = "x";
  d.extractor = ex;
  return d;
}

Value run(const Out& o, const std::string& ex, double time = -1) {
  ObservableDef d = obs(ex);
  if (time >= 0) d.number["time"] = time;
  std::vector<std::string> errors;
  check_observable(d, errors);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0]);
  return extract(d, o.run.string());
}

}  // namespace

TEST(GapExtractFabric, Registered) {
  for (const auto& n : fabric_extractor_names()) {
    const auto& all = extractor_names();
    EXPECT_NE(std::find(all.begin(), all.end(), n), all.end()) << n;
  }
  EXPECT_EQ(fabric_extractor_names().size(), 9u);
}

TEST(GapExtractFabric, KnownAnswers) {
  Out o;
  write_all(o);
  Value v = run(o, "fabric_broken_yarns");
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_EQ(v.value, 2);  // Wp0, Wf0; Wp1's lone strip is damage
  EXPECT_EQ(v.u, 0);
  v = run(o, "fabric_first_break_time");
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 2 * us, 1e-15);
  EXPECT_NEAR(v.u, 3e-9, 1e-18);  // glstat row at 2 us
  v = run(o, "fabric_perforation_time");
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 5 * us, 1e-15);
  EXPECT_NEAR(v.u, 6e-9, 1e-18);
  v = run(o, "projectile_residual_velocity");
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 209, 1e-9);
  EXPECT_NEAR(v.u, 1, 1e-9);
  v = run(o, "perforated");
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_EQ(v.value, 1);  // top at -10 mm, below Wp1's -5 mm (Wp0's -20 mm ends do not count)
  v = run(o, "fabric_deflection_at", 3 * us);
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 2 * mm, 1e-12);  // between 1 mm (2 us) and 3 mm (4 us)
  EXPECT_NEAR(v.u, 1 * mm, 1e-12);
  v = run(o, "fabric_deflection_at", 4 * us);
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 3 * mm, 1e-12);  // on a state (dead strip 9's -50 mm, membrane's -30 mm ignored)
  EXPECT_EQ(v.u, 0);
  v = run(o, "fabric_deflection_at", 6 * us);
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 20 * mm, 1e-12);  // deflection counts every live yarn node, as weft-post's z
}

TEST(GapExtractFabric, NotPerforated) {
  Out o;
  write_all(o, /*through=*/false);
  const Value v = run(o, "perforated");
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_EQ(v.value, 0);  // top at -3 mm, above Wp1's -5 mm
}

TEST(GapExtractFabric, LayerOptionAndBulletPart) {
  Out o;
  write_all(o);
  fs::rename(o.dir / "layer.json", o.dir / "meta.json");
  ObservableDef d = obs("fabric_broken_yarns");
  EXPECT_NE(extract(d, o.run.string()).error.find("layer.json"), std::string::npos);
  d.text["layer"] = "../meta.json";
  EXPECT_EQ(extract(d, o.run.string()).value, 2);
  d = obs("projectile_residual_velocity");
  d.number["bullet_part"] = 1;  // part 1: KE 5, p_z 7 in every row: m = 4.9, v = -7 / m
  const Value v = extract(d, o.run.string());
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, -7 / (49.0 / 10.0), 1e-12);
}

TEST(GapExtractFabric, NoBreak) {
  Out o;
  write_all(o);
  write_erosion(o.run / "erosion.csv", /*cuts=*/false);
  EXPECT_EQ(run(o, "fabric_broken_yarns").value, 0);
  const Value v = run(o, "fabric_first_break_time");
  EXPECT_FALSE(v.ok());
  EXPECT_NE(v.error.find("no yarn broke"), std::string::npos) << v.error;
}

TEST(GapExtractFabric, MissingInputsNamed) {
  auto err = [](const Out& o, const std::string& ex, double t = -1) { return run(o, ex, t).error; };
  {
    Out o;
    write_all(o);
    fs::remove(o.run / "erosion.csv");
    EXPECT_NE(err(o, "fabric_broken_yarns").find("erosion.csv"), std::string::npos);
    EXPECT_NE(err(o, "perforated").find("erosion.csv"), std::string::npos);
  }
  {
    Out o;
    write_all(o);
    write_glstat(o.run / "glstat.csv", /*with_step=*/false);
    const std::string e = err(o, "fabric_perforation_time");
    EXPECT_NE(e.find("glstat.csv"), std::string::npos) << e;
    EXPECT_NE(e.find("time_step"), std::string::npos) << e;
  }
  {
    Out o;
    write_all(o);
    write_matsum(o.run / "matsum.csv", /*with_pz=*/false);
    EXPECT_NE(err(o, "projectile_residual_velocity").find("z_momentum"), std::string::npos);
    fs::remove(o.run / "matsum.csv");
    EXPECT_NE(err(o, "projectile_residual_velocity").find("matsum.csv"), std::string::npos);
  }
  {
    Out o;
    write_all(o);
    fs::remove(o.run / "d3plot.h5");
    EXPECT_NE(err(o, "fabric_deflection_at", 3 * us).find("d3plot.h5"), std::string::npos);
    EXPECT_NE(err(o, "fabric_broken_yarns").find("d3plot.h5"), std::string::npos);
  }
  {
    Out o;
    write_all(o);
    const std::string e = err(o, "fabric_deflection_at", 7 * us);
    EXPECT_NE(e.find("outside the states"), std::string::npos) << e;
    ObservableDef d = obs("perforated");
    d.number["bullet_part"] = 7;
    EXPECT_NE(extract(d, o.run.string()).error.find("bullet part 7"), std::string::npos);
  }
}

TEST(GapExtractFabric, OptionsChecked) {
  std::vector<std::string> errors;
  check_observable(obs("fabric_deflection_at"), errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("needs time"), std::string::npos);
  errors.clear();
  ObservableDef d = obs("fabric_broken_yarns");
  d.number["time"] = 1e-6;
  d.text["column"] = "x";
  check_observable(d, errors);
  EXPECT_EQ(errors.size(), 2u);
}

// zi / zp: fabric_deflection_at at = first_break / last_break reads the deflection at ti / tp.
// ti = 2 us is on a state (Wf0's strip 1 mm down, u 0); tp = 5 us lies halfway between the 4 us
// state (3 mm) and the 6 us one (20 mm, Wp0's dragged strip counts): 11.5 mm, u half the change
// 8.5 mm. A reading at the wrong break (or at a fixed time) gives another number.
TEST(GapExtractFabric, DeflectionAtTheBreaks) {
  Out o;
  write_all(o);
  ObservableDef d = obs("fabric_deflection_at");
  d.text["at"] = "first_break";
  std::vector<std::string> errors;
  check_observable(d, errors);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0]);
  Value v = extract(d, o.run.string());
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 1 * mm, 1e-12);
  EXPECT_EQ(v.u, 0);
  d.text["at"] = "last_break";
  v = extract(d, o.run.string());
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 11.5 * mm, 1e-12);
  EXPECT_NEAR(v.u, 8.5 * mm, 1e-12);
  // the same as a fixed time at the break
  const Value at5 = run(o, "fabric_deflection_at", 5 * us);
  EXPECT_NEAR(at5.value, v.value, 1e-15);
  // no yarn broke: no ti to read it at, an error naming why
  write_erosion(o.run / "erosion.csv", /*cuts=*/false);
  v = extract(d, o.run.string());
  EXPECT_FALSE(v.ok());
  EXPECT_NE(v.error.find("no yarn broke"), std::string::npos) << v.error;
}

// layer_json: the layer file as given (the campaign reader makes it absolute, relative to the
// campaign file), whatever folder the run is in.
TEST(GapExtractFabric, LayerJsonOption) {
  Out o;
  write_all(o);
  fs::rename(o.dir / "layer.json", o.dir / "meta.json");
  ObservableDef d = obs("fabric_broken_yarns");
  d.text["layer_json"] = (o.dir / "meta.json").string();
  EXPECT_EQ(extract(d, o.run.string()).value, 2);
  d.text["layer_json"] = (o.dir / "none.json").string();
  EXPECT_NE(extract(d, o.run.string()).error.find("none.json"), std::string::npos);
}

TEST(GapExtractFabric, AtAndLayerOptionsChecked) {
  auto errors_of = [](const ObservableDef& d) {
    std::vector<std::string> e;
    check_observable(d, e);
    return e;
  };
  ObservableDef d = obs("fabric_deflection_at");
  d.text["at"] = "first_break";
  d.number["time"] = 1e-6;  // both: which one?
  auto e = errors_of(d);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("one of them"), std::string::npos) << e[0];
  d.number.clear();
  d.text["at"] = "middle";
  e = errors_of(d);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("\"middle\""), std::string::npos) << e[0];
  d = obs("fabric_broken_yarns");
  d.text["at"] = "first_break";  // only fabric_deflection_at reads it
  EXPECT_EQ(errors_of(d).size(), 1u);
  d.text.clear();
  d.text["layer"] = "../layer.json";
  d.text["layer_json"] = "layer.json";
  e = errors_of(d);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("give one"), std::string::npos) << e[0];
}

// The sequence one yarn at a time: Wp0 cut at 2 us, Wf0 at 5 us ("Wp0 -> Wf0"), Wp1 only damaged.
TEST(GapExtractFabric, NamedYarnTimesAndPlaces) {
  Out o;
  write_all(o);
  auto named = [&o](const std::string& ex, const std::string& yarn, double window = -1) {
    ObservableDef d = obs(ex);
    d.text["yarn"] = yarn;
    if (window > 0) d.number["window"] = window;
    std::vector<std::string> errors;
    check_observable(d, errors);
    EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0]);
    return extract(d, o.run.string());
  };
  Value v = named("fabric_yarn_break_time", "Wf0");
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_NEAR(v.value, 5 * us, 1e-15);
  EXPECT_NEAR(v.u, 6e-9, 1e-18);  // glstat row at 5 us
  v = named("fabric_yarn_break_time", "Wp0");
  EXPECT_NEAR(v.value, 2 * us, 1e-15);
  v = named("fabric_yarn_break_time", "Wp1");  // damage, not a break
  EXPECT_FALSE(v.ok());
  EXPECT_NE(v.error.find("did not break"), std::string::npos) << v.error;
  EXPECT_EQ(named("fabric_yarn_break_group", "Wp0").value, 1);
  EXPECT_EQ(named("fabric_yarn_break_group", "Wf0").value, 2);
  EXPECT_EQ(named("fabric_yarn_break_group", "Wp1").value, 0);
  // a window of 4 us makes the two breaks simultaneous ("Wp0, Wf0")
  EXPECT_EQ(named("fabric_yarn_break_group", "Wf0", 4 * us).value, 1);
  v = named("fabric_yarn_break_group", "Wp7");  // not in the layer: an error, not "not broken"
  EXPECT_FALSE(v.ok());
  EXPECT_NE(v.error.find("no yarn 'Wp7'"), std::string::npos) << v.error;
  std::vector<std::string> errors;
  check_observable(obs("fabric_yarn_break_time"), errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("needs yarn"), std::string::npos) << errors[0];
}

// A pack of two "layers": the run's yarns (layer.json, passed: the bullet's top at -10 mm is below
// Wp1's -5 mm) and a second layer made of the membrane shell's part 3 as a yarn (its nodes at
// -30 mm from 2 us on, below the bullet: not passed). One of two; the first twice, two; a
// bullet that stops at -3 mm, none.
TEST(GapExtractFabric, LayersPerforatedCountsEachLayer) {
  Out o;
  write_all(o);
  write_text(o.dir / "second.json", R"({"parts": [{"id": 3, "role": "yarn"}],
    "yarns": [{"name": "Wp0", "ranges": [[11, 11]]}]})");
  auto count = [&o](const std::string& files) {
    ObservableDef d = obs("fabric_layers_perforated");
    d.text["layers_json"] = files;
    std::vector<std::string> errors;
    check_observable(d, errors);
    EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0]);
    return extract(d, o.run.string());
  };
  const std::string first = (o.dir / "layer.json").string(), second = (o.dir / "second.json").string();
  Value v = count(first + ";" + second);
  ASSERT_TRUE(v.ok()) << v.error;
  EXPECT_EQ(v.value, 1);
  EXPECT_EQ(count(first + ";" + first).value, 2);
  EXPECT_EQ(count(second).value, 0);
  write_d3plot(o.run, /*through=*/false);
  EXPECT_EQ(count(first + ";" + second).value, 0);
  v = count(first + ";" + (o.dir / "none.json").string());
  EXPECT_FALSE(v.ok());
  EXPECT_NE(v.error.find("none.json"), std::string::npos) << v.error;
  std::vector<std::string> errors;
  ObservableDef d = obs("fabric_layers_perforated");
  d.text["layer_json"] = first;  // one layer file where the pack needs its list
  check_observable(d, errors);
  EXPECT_EQ(errors.size(), 2u);
}
