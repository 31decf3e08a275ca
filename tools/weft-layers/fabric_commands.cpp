#include "fabric_commands.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "calibrate.h"
#include "store.h"
#include "tension.h"
#include "io/keyword_reader.h"
#include "waves.h"

namespace wf = weft::fabric;
using nlohmann::json;

namespace {

int component_of(const std::string& s) {
  if (s == "x") return 0;
  if (s == "y") return 1;
  if (s == "z") return 2;
  throw wf::WaveError("--component '" + s + "': expected x, y or z");
}

// Histories of a run with coordinates from its deck; the candidates of a line are the nodes
// the nodout file holds.
struct LoadedRun {
  std::map<int64_t, wf::NodeHistory> hist;
  std::vector<wf::Candidate> cand;
};
LoadedRun load_run(const std::string& deck, const std::string& nodout, const weft::Registry& reg) {
  LoadedRun r;
  r.hist = wf::read_nodout_csv(nodout);
  const weft::Model m = weft::read_deck(deck, reg);
  for (const auto& n : m.nodes) {
    auto it = r.hist.find(n.id);
    if (it == r.hist.end()) continue;
    it->second.x0 = n.x;
    r.cand.push_back({n.id, n.x});
  }
  if (r.cand.size() != r.hist.size())
    throw wf::WaveError(nodout + ": " + std::to_string(r.hist.size() - r.cand.size()) + " node(s) are not in " + deck);
  return r;
}

wf::SpeedOptions speed_options(const FabricCommands& c) {
  wf::SpeedOptions o;
  o.fit = wf::parse_speed_fit(c.speed);
  o.half_window = c.half_window;
  return o;
}

wf::SpeedProfile profile_of(const LoadedRun& r, const wf::LineSpec& line, int comp, double level,
                            const wf::SpeedOptions& so) {
  std::vector<const wf::NodeHistory*> nodes;
  for (int64_t id : wf::line_nodes(r.cand, line)) nodes.push_back(&r.hist.at(id));
  return wf::speed_profile(nodes, line.dir, comp, level, so);
}

json profile_json(const wf::SpeedProfile& p) {
  return {{"node", p.ids}, {"s", p.s}, {"arrival", p.arrival}, {"v", p.v}, {"mean", p.mean()},
          {"unreached_stations", p.unreached}};
}

wf::LayerInput layer_input(weft::db::LayerStore& store, const std::string& name) {
  const weft::db::Layer l = store.get(name);
  if (l.recipe.empty()) throw wf::WaveError("layer " + name + ": no recipe stored (a woven layer is needed)");
  return {name, store.export_include(name), l.report, l.recipe};
}

// A run folder written by run_impact, with its run.json: read back instead of running again.
void save_run(const wf::ImpactRun& r) {
  json j = {{"t_fail", r.t_fail}, {"first_failed", r.first_failed}, {"line_x", r.line_x}, {"line_xy", r.line_xy},
            {"wall_s", r.wall_s}, {"cycles", r.result.cycles}, {"time", r.result.time},
            {"energy_error_max", r.result.energy_error_max}, {"elements", r.elements}, {"deck", r.deck_path}};
  std::ofstream(r.out_dir + "/run.json") << j.dump(2) << "\n";
}
wf::ImpactRun reload_run(const std::string& dir, const weft::Registry& reg) {
  std::ifstream in(dir + "/run.json");
  if (!in) throw wf::WaveError(dir + "/run.json: not found (not a finished calibrate-membrane run folder)");
  const json j = json::parse(in);
  wf::ImpactRun r;
  r.out_dir = dir;
  r.deck_path = dir + "/impact.k";
  r.t_fail = j.at("t_fail");
  r.first_failed = j.at("first_failed");
  r.line_x = j.at("line_x").get<std::vector<int64_t>>();
  r.line_xy = j.at("line_xy").get<std::vector<int64_t>>();
  r.wall_s = j.at("wall_s");
  r.result.cycles = j.at("cycles");
  r.result.time = j.at("time");
  r.result.energy_error_max = j.at("energy_error_max");
  r.elements = j.at("elements");
  const LoadedRun lr = load_run(r.deck_path, dir + "/nodout.csv", reg);
  r.hist = lr.hist;
  return r;
}

// The study's CWPE (section 2.3) beside weft's.
void print_table(const char* title, const wf::Comparison& c) {
  std::printf("%s\n", title);
  std::printf("  %-34s %8s %8s\n", "CWPE", "study", "weft");
  std::printf("  %-34s %8.3f %8.3f\n", "err^x_x  (along x, x-displacement)", 0.19, c.cwpe.x_x);
  std::printf("  %-34s %8.3f %8.3f\n", "err^x_z  (along x, z-displacement)", 0.068, c.cwpe.x_z);
  std::printf("  %-34s %8.3f %8.3f\n", "err^xy_x (along y=x, x-displ.)", 0.35, c.cwpe.xy_x);
  std::printf("  %-34s %8.3f %8.3f\n", "err^xy_z (along y=x, z-displ.)", 0.16, c.cwpe.xy_z);
  std::printf("  failure initiation: model %.3f us, reference %.3f us (|dt|/t_ref %.3f); objective %.4f\n",
              c.t_fail * 1e6, c.t_fail_ref * 1e6, c.dt_rel, c.objective);
}

json comparison_json(const wf::MembraneRatios& r, const wf::Comparison& c) {
  const char* names[4] = {"x_x", "x_z", "xy_x", "xy_z"};
  json prof = json::object();
  for (int k = 0; k < 4; ++k) prof[names[k]] = {{"model", profile_json(c.p[k])}, {"reference", profile_json(c.ref[k])}};
  return {{"ratios", {{"density", r.density}, {"modulus", r.modulus}, {"shear", r.shear}, {"crimp", r.crimp}, {"low", r.low}}},
          {"cwpe", {{"x_x", c.cwpe.x_x}, {"x_z", c.cwpe.x_z}, {"xy_x", c.cwpe.xy_x}, {"xy_z", c.cwpe.xy_z}}},
          {"t_fail", c.t_fail}, {"t_fail_ref", c.t_fail_ref}, {"dt_rel", c.dt_rel}, {"objective", c.objective},
          {"profiles", prof}};
}

void run_calibrate(const FabricCommands& c, const std::string& db_path, const weft::db::Plugins& plugins,
                   bool as_json) {
  namespace fs = std::filesystem;
  weft::db::LayerStore store(db_path, plugins, false);
  const wf::LayerInput patch = layer_input(store, c.patch);
  const wf::LayerInput ref = layer_input(store, c.reference);
  wf::ImpactOptions io;
  io.velocity = c.velocity;
  io.end_time = c.end_time;
  io.friction = c.friction;
  io.threads = c.threads;
  wf::CompareOptions co{c.level_x, c.level_z, c.weight, speed_options(c)};
  fs::create_directories(c.out);
  const auto w0 = std::chrono::steady_clock::now();
  wf::ImpactRun rref;
  if (!c.reference_run.empty()) {
    rref = reload_run(c.reference_run, *plugins.registry);
    std::fprintf(stderr, "reference: read back from %s (t_fail %.3f us)\n", c.reference_run.c_str(), rref.t_fail * 1e6);
  } else {
    std::fprintf(stderr, "reference %s: running ...\n", ref.name.c_str());
    rref = wf::run_impact(ref, nullptr, io, plugins.registry, c.out + "/reference");
    save_run(rref);
    std::fprintf(stderr, "reference: %lld elements, %lld cycles, %.1f s wall, t_fail %.3f us\n",
                 static_cast<long long>(rref.elements), static_cast<long long>(rref.result.cycles), rref.wall_s,
                 rref.t_fail * 1e6);
  }
  if (c.start.size() != 3) throw wf::WaveError("--start needs three values: density modulus shear");
  wf::MembraneRatios start{c.start[0], c.start[1], c.start[2]};
  if (c.nonlinear) {
    if (c.start_nonlinear.size() != 2) throw wf::WaveError("--start-nonlinear needs two values: crimp low");
    start.crimp = c.start_nonlinear[0];
    start.low = c.start_nonlinear[1];
  } else if (c.fix_linear) {
    throw wf::WaveError("--fix-linear without --nonlinear: nothing to search");
  }
  // The recipe's [membrane] has no de-crimping keys: a stored non-linear membrane would not
  // survive a rebuild of the layer, so it is not stored.
  if (c.nonlinear && c.store) throw wf::WaveError("--store with --nonlinear: the recipe cannot hold the de-crimping membrane");
  int n_eval = 0;
  std::ofstream log(c.out + "/evaluations.csv");
  log << "eval,density_ratio,modulus_ratio,shear_ratio,crimp_strain,low_ratio,cwpe_x_x,cwpe_x_z,cwpe_xy_x,cwpe_xy_z,t_fail,t_fail_ref,objective,wall_s\n";
  auto eval = [&](const wf::MembraneRatios& r) {
    char dir[64];
    std::snprintf(dir, sizeof dir, "/eval_%03d", n_eval++);
    wf::Evaluation e;
    e.r = r;
    const wf::ImpactRun run = wf::run_impact(patch, &r, io, plugins.registry, c.out + dir);
    save_run(run);
    e.c = wf::compare(run, rref, co);
    e.wall_s = run.wall_s;
    char row[512];
    std::snprintf(row, sizeof row, "%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.5f,%.5f,%.5f,%.5f,%.6g,%.6g,%.5f,%.1f", n_eval - 1,
                  r.density, r.modulus, r.shear, r.crimp, r.crimp > 0 ? r.low : 1.0, e.c.cwpe.x_x, e.c.cwpe.x_z, e.c.cwpe.xy_x, e.c.cwpe.xy_z, e.c.t_fail,
                  e.c.t_fail_ref, e.c.objective, e.wall_s);
    log << row << "\n" << std::flush;
    std::fprintf(stderr, "eval %s\n", row);
    return e;
  };
  std::vector<wf::Evaluation> evals;
  if (c.max_evals > 0) {
    wf::SearchOptions so;
    so.start = start;
    so.max_evals = c.max_evals;
    so.nonlinear = c.nonlinear;
    so.fix_linear = c.fix_linear;
    evals = wf::search_membrane(so, eval);
  } else {
    evals.push_back(eval(start));
  }
  size_t best = 0;
  for (size_t k = 1; k < evals.size(); ++k)
    if (evals[k].c.objective < evals[best].c.objective) best = k;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  json j = {{"patch", patch.name}, {"reference", ref.name}, {"velocity", c.velocity}, {"end_time", c.end_time},
            {"friction_bullet_yarn", c.friction}, {"level_x", c.level_x}, {"level_z", c.level_z},
            {"objective", "cwpe_x_x + cwpe_x_z + cwpe_xy_x + cwpe_xy_z + weight * |t_fail - t_fail_ref| / t_fail_ref"},
            {"weight", c.weight}, {"speed", {{"fit", c.speed}, {"half_window", c.half_window}}}, {"study", {{"x_x", 0.19}, {"x_z", 0.068}, {"xy_x", 0.35}, {"xy_z", 0.16}}},
            {"start", comparison_json(evals[0].r, evals[0].c)}, {"best", comparison_json(evals[best].r, evals[best].c)},
            {"evaluations", evals.size()}, {"reference_wall_s", rref.wall_s}, {"wall_s", wall}};
  std::ofstream(c.out + "/calibration.json") << j.dump(2) << "\n";
  if (as_json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_table("start constants (0.8 / 0.3 / 0.0042 unless --start)", evals[0].c);
    if (evals.size() > 1) {
      char t[200];
      std::snprintf(t, sizeof t, "calibrated (best of %zu): density %.4g, modulus %.4g, shear %.4g, crimp %.4g, low %.4g",
                    evals.size(), evals[best].r.density, evals[best].r.modulus, evals[best].r.shear,
                    evals[best].r.crimp, evals[best].r.crimp > 0 ? evals[best].r.low : 1.0);
      print_table(t, evals[best].c);
    }
    std::printf("wall time %.1f s (reference run %.1f s); results in %s/\n", wall, rref.wall_s, c.out.c_str());
  }
  if (c.store) {
    wf::store_membrane_constants(store, patch.name, evals[best].r,
                    {{"reference", ref.name}, {"objective", evals[best].c.objective}, {"evaluations", evals.size()},
                     {"speed", j["speed"]}, {"ratios", j["best"]["ratios"]},
                     {"cwpe", j["best"]["cwpe"]}, {"t_fail", evals[best].c.t_fail}, {"t_fail_ref", evals[best].c.t_fail_ref}});
    std::printf("stored the ratios with layer '%s' (membrane material, recipe [membrane], report)\n", patch.name.c_str());
  }
}

void run_waves(const FabricCommands& c, const weft::db::Plugins& plugins, bool as_json) {
  wf::LineSpec line;
  line.dir = wf::parse_dir(c.line);
  line.from = c.from;
  line.to = c.to;
  line.spacing = line.dir == wf::LineSpec::Dir::x ? c.spacing : c.spacing * std::sqrt(2.0);
  line.tolerance = 0.3 * c.spacing;
  const int comp = component_of(c.component);
  const LoadedRun a = load_run(c.deck, c.nodout, *plugins.registry);
  const wf::SpeedOptions so = speed_options(c);
  const wf::SpeedProfile p = profile_of(a, line, comp, c.level, so);
  json j = {{"line", c.line}, {"component", c.component}, {"level", c.level}, {"model", profile_json(p)}};
  wf::SpeedProfile q;
  const bool with_ref = !c.ref_nodout.empty();
  if (with_ref) {
    const LoadedRun b = load_run(c.ref_deck.empty() ? c.deck : c.ref_deck, c.ref_nodout, *plugins.registry);
    q = profile_of(b, line, comp, c.level, so);
    j["reference"] = profile_json(q);
    j["cwpe"] = wf::cwpe(p, q);
  }
  if (as_json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("# line %s, %s-displacement level %g m\n# node,s_m,arrival_s,v_m_per_s\n", c.line.c_str(), c.component.c_str(),
              c.level);
  for (size_t k = 0; k < p.s.size(); ++k)
    std::printf("%lld,%.6g,%.6g,%.6g\n", static_cast<long long>(p.ids[k]), p.s[k], p.arrival[k], p.v[k]);
  std::printf("# mean %.1f m/s; %d station(s) not reached\n", p.mean(), p.unreached);
  if (with_ref) std::printf("# reference mean %.1f m/s; CWPE %.4f\n", q.mean(), wf::cwpe(p, q));
}

// The CWPE of a calibration.json's start and best again from its stored arrivals under another
// speed estimator (no run): the stored profile keeps only the stations the successive
// estimator gave a speed, so a station it dropped (no increasing neighbour) is missing here too.
void run_reestimate(const FabricCommands& c, bool as_json) {
  const wf::SpeedOptions so = speed_options(c);
  const char* names[4] = {"x_x", "x_z", "xy_x", "xy_z"};
  json all = json::array();
  for (const std::string& path : c.calibration_json) {
    std::ifstream in(path);
    if (!in) throw wf::WaveError(path + ": cannot open");
    const json j = json::parse(in);
    json out = {{"file", path}, {"speed", {{"fit", c.speed}, {"half_window", c.half_window}}}};
    for (const char* which : {"start", "best"}) {
      const json& e = j.at(which);
      json row = {{"ratios", e.at("ratios")}, {"stored_cwpe", e.at("cwpe")}, {"t_fail", e.at("t_fail")},
                  {"t_fail_ref", e.at("t_fail_ref")}};
      double sum = 0.0;
      for (const char* n : names) {
        auto prof = [&](const char* who) {
          const json& p = e.at("profiles").at(n).at(who);
          return wf::speed_from_arrivals(p.at("node").get<std::vector<int64_t>>(), p.at("s").get<std::vector<double>>(),
                                         p.at("arrival").get<std::vector<double>>(), so);
        };
        const double v = wf::cwpe(prof("model"), prof("reference"));
        row["cwpe"][n] = v;
        sum += v;
      }
      row["cwpe_sum"] = sum;
      out[which] = row;
      if (!as_json)
        std::printf("%s %s (%s, w %d): x_x %.3f  x_z %.3f  xy_x %.3f  xy_z %.3f  sum %.3f  (stored %.3f %.3f %.3f %.3f)\n",
                    path.c_str(), which, c.speed.c_str(), c.half_window, row["cwpe"]["x_x"].get<double>(),
                    row["cwpe"]["x_z"].get<double>(), row["cwpe"]["xy_x"].get<double>(), row["cwpe"]["xy_z"].get<double>(),
                    sum, e["cwpe"]["x_x"].get<double>(), e["cwpe"]["x_z"].get<double>(), e["cwpe"]["xy_x"].get<double>(),
                    e["cwpe"]["xy_z"].get<double>());
    }
    all.push_back(out);
  }
  if (as_json) std::cout << all.dump(2) << "\n";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw wf::WaveError(path + ": cannot open the recipe");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void run_tension_cmd(const FabricCommands& c, const weft::db::Plugins& plugins, bool as_json) {
  namespace fs = std::filesystem;
  const std::string toml = slurp(c.recipe);
  fs::create_directories(c.tension_out);
  std::vector<wf::TensionResult> all;
  json j = {{"recipe", c.recipe}, {"runs", json::array()}};
  for (double sfs : c.sfs) {
    wf::TensionOptions o;
    o.sfs = sfs;
    o.strain_rate = c.rate;
    o.max_elongation = c.max_elongation;
    o.threads = c.threads;
    std::fprintf(stderr, "tension: SFS %g ...\n", sfs);
    wf::TensionResult r = wf::run_tension(toml, c.recipe, o, plugins.registry);
    char name[64];
    std::snprintf(name, sizeof name, "/sfs_%g", sfs);
    std::ofstream(c.tension_out + name + ".k") << r.deck;
    std::ofstream csv(c.tension_out + name + ".csv");
    csv << "time,elongation,sigma_over_E,kinetic_over_internal,failed_warp_elements\n";
    for (const auto& p : r.curve) {
      char row[200];
      std::snprintf(row, sizeof row, "%.6g,%.6g,%.6g,%.4g,%d", p.t, p.elongation, p.sigma_over_e, p.ke_over_ie, p.failed);
      csv << row << "\n";
    }
    j["runs"].push_back({{"sfs", r.sfs}, {"failure_elongation", r.failure_elongation},
                         {"sigma_over_E_at_failure", r.sigma_over_e_at_failure}, {"crimp_warp", r.crimp_warp},
                         {"half_length", r.half_length}, {"strain_rate", r.strain_rate},
                         {"max_kinetic_over_internal_loaded", r.max_ke_over_ie}, {"elements", r.elements},
                         {"cycles", r.cycles}, {"energy_error_max", r.energy_error_max}, {"note", r.note}, {"weave_s", r.weave_s}, {"wall_s", r.wall_s},
                         {"curve", std::string(name + 1) + ".csv"}, {"deck", std::string(name + 1) + ".k"}});
    all.push_back(std::move(r));
  }
  std::ofstream(c.tension_out + "/tension.svg") << wf::tension_svg(all);
  std::ofstream(c.tension_out + "/tension.json") << j.dump(2) << "\n";
  if (as_json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("warp strip tension (%s): study: the fabric fails at 4-5 %% elongation, a straight yarn at 3 %%\n", c.recipe.c_str());
  std::printf("  %6s %10s %12s %14s %10s %10s %9s\n", "SFS", "crimp", "fails at", "sigma/E there", "max KE/IE", "cycles", "wall s");
  for (const auto& r : all)
    std::printf("  %6g %10.4f %11.3f%% %14.4f %10.3g %10lld %9.1f\n", r.sfs, r.crimp_warp, 100 * r.failure_elongation,
                r.sigma_over_e_at_failure, r.max_ke_over_ie, static_cast<long long>(r.cycles), r.weave_s + r.wall_s);
  std::printf("curves: %s/sfs_*.csv, plot %s/tension.svg\n", c.tension_out.c_str(), c.tension_out.c_str());
}

}  // namespace

const FabricCommands& add_fabric_commands(CLI::App& app) {
  static FabricCommands c;  // the options bind to it; one instance per program
  c.waves = app.add_subcommand("waves", "wave speeds along a line from a run's nodout.csv (study section 2.3), CWPE against a reference run");
  c.waves->add_option("deck", c.deck, "the run's deck (node coordinates)")->required();
  c.waves->add_option("nodout", c.nodout, "the run's nodout.csv")->required();
  c.waves->add_option("--ref-nodout", c.ref_nodout, "reference run's nodout.csv: print CWPE = int|v - v_ref| / int|v|");
  c.waves->add_option("--ref-deck", c.ref_deck, "reference run's deck (default: the same deck)");
  c.waves->add_option("--line", c.line, "x (along x, y = 0) or xy (along y = x)")->capture_default_str();
  c.waves->add_option("--component", c.component, "displacement component x, y or z")->capture_default_str();
  c.waves->add_option("--level", c.level, "displacement level of the arrival [m]")->capture_default_str();
  c.waves->add_option("--from", c.from, "path coordinate of the first station [m]")->capture_default_str();
  c.waves->add_option("--to", c.to, "path coordinate of the last station [m]")->capture_default_str();
  c.waves->add_option("--spacing", c.spacing, "station spacing along x [m] (y = x: times sqrt 2)")->capture_default_str();
  const char* speed_help = "speed estimator: theil-sen (median slope of arrival vs distance over 2 w + 1 stations), "
                           "least-squares (the same, least-squares slope) or successive (the study's ds/dt between "
                           "successive stations, averaged at a station)";
  c.waves->add_option("--speed", c.speed, speed_help)->capture_default_str();
  c.waves->add_option("--half-window", c.half_window, "w: stations either side of the fitted estimators' window")->capture_default_str();

  c.calibrate = app.add_subcommand("calibrate-membrane",
                                   "bullet impact on a patch + membrane layer and on a woven reference: CWPE, failure time, search of the membrane ratios");
  c.calibrate->add_option("patch", c.patch, "layer with the small patch + membrane (in the library)")->required();
  c.calibrate->add_option("reference", c.reference, "woven reference layer of the same overall size")->required();
  c.calibrate->add_option("--out", c.out, "results folder")->capture_default_str();
  c.calibrate->add_option("--reference-run", c.reference_run, "reuse a finished reference run folder (its run.json)");
  c.calibrate->add_option("--max-evals", c.max_evals, "patch runs of the Nelder-Mead search (0: the start constants only)")->capture_default_str();
  c.calibrate->add_option("--start", c.start, "start ratios: density modulus shear")->expected(3)->capture_default_str();
  c.calibrate->add_option("--velocity", c.velocity, "bullet speed [m/s]")->capture_default_str();
  c.calibrate->add_option("--end-time", c.end_time, "[s]")->capture_default_str();
  c.calibrate->add_option("--friction", c.friction, "bullet-yarn friction FSk")->capture_default_str();
  c.calibrate->add_option("--level-x", c.level_x, "x-displacement level of the longitudinal arrival [m]")->capture_default_str();
  c.calibrate->add_option("--level-z", c.level_z, "z-displacement level of the transverse arrival [m]")->capture_default_str();
  c.calibrate->add_option("--weight", c.weight, "objective weight of |t_fail - t_fail_ref| / t_fail_ref")->capture_default_str();
  c.calibrate->add_option("--threads", c.threads, "solver threads (0: OpenMP's default)")->capture_default_str();
  c.calibrate->add_option("--speed", c.speed, speed_help)->capture_default_str();
  c.calibrate->add_option("--half-window", c.half_window, "w: stations either side of the fitted estimators' window")->capture_default_str();
  c.calibrate->add_flag("--store", c.store, "store the best ratios with the patch layer");
  c.calibrate->add_flag("--nonlinear", c.nonlinear,
                        "de-crimping membrane (weft extension, orthotropic_elastic card 5): also search the crimp strain and "
                        "the low/full stiffness ratio");
  c.calibrate->add_option("--start-nonlinear", c.start_nonlinear, "with --nonlinear: start crimp strain and low/full ratio")
      ->expected(2)->capture_default_str();
  c.calibrate->add_flag("--fix-linear", c.fix_linear, "with --nonlinear: hold density, modulus, shear at --start");

  c.reestimate = app.add_subcommand("cwpe-profiles",
                                    "CWPE of calibration.json files (start and best) again from their stored arrival times under --speed");
  c.reestimate->add_option("calibration", c.calibration_json, "calibration.json files")->required();
  c.reestimate->add_option("--speed", c.speed, speed_help)->capture_default_str();
  c.reestimate->add_option("--half-window", c.half_window, "w: stations either side of the fitted estimators' window")->capture_default_str();

  c.tension = app.add_subcommand("tension", "warp strip tension of a woven recipe (study Fig. 3): sigma/E vs elongation per SFS, failure elongation");
  c.tension->add_option("recipe", c.recipe, "recipe TOML (quarter symmetry; the patch is the strip)")->required();
  c.tension->add_option("--sfs", c.sfs, "yarn-yarn penalty scales, one run each")->capture_default_str();
  c.tension->add_option("--out", c.tension_out, "results folder")->capture_default_str();
  c.tension->add_option("--rate", c.rate, "elongation rate [1/s] (0: 2000 longitudinal transits per unit strain)")->capture_default_str();
  c.tension->add_option("--max-elongation", c.max_elongation, "stop here when nothing fails")->capture_default_str();
  c.tension->add_option("--threads", c.threads, "solver threads (0: OpenMP's default)")->capture_default_str();
  return c;
}

bool run_fabric_command(const FabricCommands& c, const std::string& db_path, const weft::db::Plugins& plugins,
                        bool as_json) {
  if (c.waves && c.waves->parsed()) {
    run_waves(c, plugins, as_json);
    return true;
  }
  if (c.calibrate && c.calibrate->parsed()) {
    run_calibrate(c, db_path, plugins, as_json);
    return true;
  }
  if (c.reestimate && c.reestimate->parsed()) {
    run_reestimate(c, as_json);
    return true;
  }
  if (c.tension && c.tension->parsed()) {
    run_tension_cmd(c, plugins, as_json);
    return true;
  }
  return false;
}
