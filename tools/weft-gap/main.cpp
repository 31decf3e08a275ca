// weft-gap: where a simulation misses the experiment, which effect of a catalogue causes it
// and how far the gap shrinks once it is added. See README.md (weft-gap) and
// ../shared/design/GAP_DIAGNOSIS.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "campaign.h"
#include "diagnose.h"
#include "extract.h"
#include "jobs.h"
#include "model.h"
#include "mpi_runner.h"
#include "report.h"
#include "selftest.h"

namespace fs = std::filesystem;
using namespace weft::gap;

namespace {

std::string default_weft() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("weft") : (self.parent_path() / "weft").string();
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void print_catalogue(const Campaign& c) {
  std::printf("%-22s %-9s %-10s %-32s %5s  %s\n", "effect", "kind", "state", "parameter [prior]", "cost",
              "description");
  for (const auto& e : c.effects) {
    std::string par;
    for (const auto& p : e.params)
      par += p.name + " [" + num(p.lo) + ", " + num(p.hi) + (p.log ? "] log" : "]");
    if (par.empty())
      for (const auto& [k, v] : e.set) par += k + "=" + num(v) + " ";
    if (par.empty())
      for (const auto& [k, v] : e.includes) par += k + " -> " + fs::path(v).filename().string() + " ";
    std::printf("%-22s %-9s %-10s %-32s %5.1f  %s\n", e.name.c_str(), e.numerical ? "numerical" : "physical",
                e.available ? "available" : "missing", par.c_str(), e.cost,
                e.available ? e.description.c_str() : ("UNAVAILABLE: " + e.unavailable_reason).c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  MpiRanks mpi(argc, argv);
  CLI::App app{"weft-gap: sim-to-real gap diagnosis over a campaign of weft runs"};
  app.require_subcommand(1);
  app.footer(MpiRanks::built()
                 ? "MPI: `mpirun -n N weft-gap run|diagnose|synth|selftest CAMPAIGN` spreads the solver runs over "
                   "N ranks ([run] workers at a time on each, rank 0 included); rank 0 alone writes the cache."
                 : "MPI: this weft-gap was built without MPI, so it cannot run as more than one rank "
                   "(rebuild with Open MPI installed for `mpirun -n N weft-gap ...`).");
  std::string file, weft = default_weft(), json_out, html_out;
  int workers = 0;
  long long max_new = -1;

  auto* check = app.add_subcommand("check", "read and check a campaign, print its summary and catalogue");
  check->add_option("campaign", file, "campaign TOML")->required();
  auto* ext = app.add_subcommand("extract", "every observable of a campaign from one weft output folder (no run)");
  std::string ext_dir;
  ext->add_option("campaign", file, "campaign TOML")->required();
  ext->add_option("--dir", ext_dir, "weft output folder (d3plot.h5, glstat.csv...)")->required();
  auto* run = app.add_subcommand("run", "run every case at the baseline's starting values (fills the cache)");
  run->add_option("campaign", file, "campaign TOML")->required();
  run->add_option("--weft", weft, "solver executable (default: weft next to weft-gap)");
  run->add_option("--workers", workers, "parallel solver processes (default: [run] workers)");
  run->add_option("--max-new-runs", max_new, "stop after this many new runs (testing resumption)");
  auto* diag = app.add_subcommand("diagnose", "the whole diagnosis; JSON report (and HTML)");
  diag->add_option("campaign", file, "campaign TOML")->required();
  diag->add_option("--weft", weft, "solver executable (default: weft next to weft-gap)");
  diag->add_option("--workers", workers, "parallel solver processes (default: [run] workers)");
  diag->add_option("--json", json_out, "write the JSON report here (default: stdout summary only)");
  diag->add_option("--html", html_out, "write a one-page HTML report here");
  bool surrogate = false;
  diag->add_flag("--surrogate", surrogate, "calibrate through a response surface ([diagnosis] surrogate)");
  std::string measured;
  diag->add_option("--measured", measured, "measured-data CSV instead of [campaign] measured");
  auto* synth = app.add_subcommand("synth", "synthetic measurements: the campaign's model with values set, plus noise");
  std::vector<std::string> sets, rel_u;
  std::string synth_out;
  unsigned seed = 1;
  synth->add_option("campaign", file, "campaign TOML")->required();
  synth->add_option("--weft", weft, "solver executable (default: weft next to weft-gap)");
  synth->add_option("--set", sets, "NAME=VALUE: a parameter of the truth (repeatable)");
  synth->add_option("--u", rel_u, "OBSERVABLE=REL: measure it with this relative uncertainty (repeatable)")->required();
  synth->add_option("--seed", seed, "noise seed");
  synth->add_option("-o", synth_out, "CSV to write (the measured-data format)")->required();
  auto* self = app.add_subcommand("selftest", "the diagnosis scored on synthetic experiments with a withheld effect");
  int st_draws = 0;
  int st_first_draw = 0;
  long long st_seed = -1;
  std::vector<std::string> st_effects;
  std::string st_controls = "null,pair,out_of_catalogue";
  bool st_no_detect = false;
  self->add_option("campaign", file, "campaign TOML (its [selftest] table)")->required();
  self->add_option("--weft", weft, "solver executable (default: weft next to weft-gap)");
  self->add_option("--workers", workers, "parallel solver processes (default: [run] workers)");
  self->add_option("--draws", st_draws, "draws per effect and control (default: [selftest] draws)");
  self->add_option("--first-draw", st_first_draw,
                   "index of the first draw (draws N .. N + draws - 1, each the same as in a run from 0)");
  self->add_option("--seed", st_seed, "seed of the draws and the noise (default: [selftest] seed)");
  self->add_option("--effects", st_effects, "effects to withhold (default: [selftest] effects, else all physical)")
      ->delimiter(',');
  self->add_option("--controls", st_controls, "comma list of null, pair, out_of_catalogue; or none");
  self->add_flag("--surrogate", surrogate, "calibrate through a response surface ([diagnosis] surrogate)");
  self->add_flag("--no-detectability", st_no_detect, "skip the noise-free baseline fit per trial");
  self->add_option("--json", json_out, "write the JSON report here");
  CLI11_PARSE(app, argc, argv);

  if (!MpiRanks::built() && MpiRanks::launcher_size() > 1) {
    // N copies of a serial campaign would run every case N times and race on the cache.
    std::cerr << "error: started as one of " << MpiRanks::launcher_size()
              << " MPI ranks, but this weft-gap was built without MPI (see --help)\n";
    return 1;
  }
  try {
    Campaign c = load_campaign(file, measured);
    if (workers > 0) c.settings.workers = workers;
    if (surrogate) c.settings.surrogate = true;
    if (!c.settings.weft.empty() && !run->count("--weft") && !diag->count("--weft") && !self->count("--weft"))
      weft = c.settings.weft;
    if (*check) {
      int cal = 0, held = 0, probe = 0;
      for (const auto& k : c.cases)
        (k.split == Split::calibration ? cal : k.split == Split::heldout ? held : probe)++;
      std::printf("campaign '%s' (%s): %zu cases (%d calibration, %d held out, %d probe), %zu observables, "
                  "%zu measurements, %zu baseline parameters, %zu effects\n",
                  c.name.c_str(), c.settings.model.c_str(), c.cases.size(), cal, held, probe,
                  c.observables.size(), c.measurements.size(), c.baseline.size(), c.effects.size());
      print_catalogue(c);
      return 0;
    }
    if (*ext) {
      // What the campaign's extractors read from a run made outside it (a check against
      // another post-processor, or a finer model than the campaign can afford to rerun).
      int bad = 0;
      for (const auto& o : c.observables) {
        const Value v = extract(o, ext_dir);
        const double f = unit_factor(o.unit);
        if (v.ok())
          std::printf("%-16s %-14s %14.6g +- %-12.4g %s\n", o.name.c_str(), o.extractor.c_str(), v.value / f,
                      v.u / f, o.unit.c_str());
        else
          std::printf("%-16s %-14s error: %s\n", o.name.c_str(), o.extractor.c_str(), v.error.c_str()), ++bad;
      }
      return bad ? 1 : 0;
    }
    if (mpi.size() > 1 && mpi.rank() != 0) {
      // A serving rank: it runs what rank 0 hands out and never opens the cache.
      if (*check) return 0;
      LocalPool pool(weft, c.settings.threads, c.settings.timeout_s, c.observables);
      mpi.serve(pool, c.settings.workers);
      return 0;
    }
    auto model = make_model(c, weft);
    if (auto* sm = dynamic_cast<SolverModel*>(model.get())) {
      sm->max_new_runs = max_new;
      if (mpi.size() > 1) sm->mpi = &mpi;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (*synth) {
      std::map<std::string, double> truth, rel;
      auto split_kv = [](const std::string& kv, std::map<std::string, double>& m) {
        const auto eq = kv.find('=');
        if (eq == std::string::npos) throw std::runtime_error("'" + kv + "': expected NAME=VALUE");
        m[kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
      };
      for (const auto& kv : sets) split_kv(kv, truth);
      for (const auto& kv : rel_u) split_kv(kv, rel);
      for (const auto& [o, r] : rel)
        if (c.observable_index(o) < 0) throw std::runtime_error("--u: no observable '" + o + "'");
      std::vector<Setting> batch;
      std::vector<int> idx;
      for (size_t i = 0; i < c.cases.size(); ++i) {
        if (c.cases[i].split == Split::probe) continue;
        Setting s;
        s.case_index = static_cast<int>(i);
        s.params = c.cases[i].parameters;
        s.includes = c.cases[i].includes;
        for (const auto& b : c.baseline) s.params[b.name] = b.start;
        for (const auto& [k, v] : truth) s.params[k] = v;
        batch.push_back(s);
        idx.push_back(static_cast<int>(i));
      }
      const auto pred = model->evaluate(batch);
      std::mt19937 rng(seed);
      std::normal_distribution<double> nd(0.0, 1.0);
      std::ofstream out(synth_out);
      out << "# synthetic: weft-gap synth " << file;
      for (const auto& kv : sets) out << " --set " << kv;
      for (const auto& kv : rel_u) out << " --u " << kv;
      out << " --seed " << seed << "\ncase,observable,value,u,unit,note\n";
      for (size_t k = 0; k < pred.size(); ++k) {
        if (!pred[k].ok()) throw std::runtime_error("case '" + c.cases[idx[k]].name + "': " + pred[k].error);
        for (const auto& [o, r] : rel) {
          const int oi = c.observable_index(o);
          const auto& v = pred[k].obs[oi];
          if (!v.ok()) throw std::runtime_error("case '" + c.cases[idx[k]].name + "' " + o + ": " + v.error);
          const double f = unit_factor(c.observables[oi].unit), u = r * std::abs(v.value);
          char line[256];
          std::snprintf(line, sizeof line, "%s,%s,%.6g,%.3g,%s,synthetic\n", c.cases[idx[k]].name.c_str(), o.c_str(),
                        (v.value + u * nd(rng)) / f, u / f, c.observables[oi].unit.c_str());
          out << line;
        }
      }
      std::printf("wrote %s\n", synth_out.c_str());
      return 0;
    }
    if (*run) {
      std::vector<Setting> batch;
      for (size_t i = 0; i < c.cases.size(); ++i) {
        Setting s;
        s.case_index = static_cast<int>(i);
        s.params = c.cases[i].parameters;
        s.includes = c.cases[i].includes;
        for (const auto& b : c.baseline) s.params[b.name] = b.start;
        batch.push_back(s);
      }
      const auto pred = model->evaluate(batch);
      for (size_t i = 0; i < pred.size(); ++i) {
        std::printf("%-16s", c.cases[i].name.c_str());
        if (!pred[i].ok()) std::printf(" FAILED: %s", pred[i].error.c_str());
        for (size_t o = 0; o < pred[i].obs.size(); ++o) {
          const auto& v = pred[i].obs[o];
          const double k = unit_factor(c.observables[o].unit);
          if (v.ok()) std::printf("  %s %.5g +- %.2g %s", c.observables[o].name.c_str(), v.value / k, v.u / k,
                                  c.observables[o].unit.c_str());
          else std::printf("  %s: %s", c.observables[o].name.c_str(), v.error.c_str());
        }
        std::printf("\n");
      }
      std::printf("runs: %lld made, %lld from the cache, %lld failed; %.1f s of solver time; %d rank(s)\n",
                  model->stats().made, model->stats().cached, model->stats().failed, model->stats().wall_s,
                  mpi.size());
      return 0;
    }
    if (*self) {
      SelftestOptions so;
      so.draws = st_draws;
      so.first_draw = st_first_draw;
      so.seed = st_seed;
      so.effects = st_effects;
      so.controls.clear();
      std::stringstream cs(st_controls);
      for (std::string x; std::getline(cs, x, ',');) {
        if (x == "none") continue;
        if (x != "null" && x != "pair" && x != "out_of_catalogue")
          throw std::runtime_error("--controls: '" + x + "' (null, pair, out_of_catalogue or none)");
        so.controls.insert(x);
      }
      so.detectability = !st_no_detect;
      so.progress = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
      const auto rep = selftest(c, *model, so);
      std::cout << selftest_table(rep);
      if (!json_out.empty()) {
        make_parent(json_out);
        std::ofstream(json_out) << rep.dump(1) << "\n";
      }
      return 0;
    }
    DiagnosisResult r = diagnose(c, *model);
    r.report["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << summary_text(c, r);
    if (!json_out.empty()) {
      make_parent(json_out);
      std::ofstream(json_out) << r.report.dump(1) << "\n";
    }
    if (!html_out.empty()) {
      make_parent(html_out);
      std::ofstream(html_out) << report_html(c, r);
    }
    return 0;
  } catch (const CampaignError& e) {
    for (const auto& m : e.messages()) std::cerr << "error: " << m << "\n";
    std::cerr << e.messages().size() << " error(s) in " << file << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
