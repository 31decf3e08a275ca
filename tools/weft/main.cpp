// weft: run, check and list plugins. A thin main over libweft-core.
#include <algorithm>
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include <filesystem>
#include <fstream>

#include "io/dynain.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "plugin/loader.h"
#include "time/run_state.h"
#include "time/solver.h"

namespace {

// OpenMP threads that wait at a barrier spin for a long while by default (libgomp: about
// 300,000 spins). On a machine where other processes hold the cores, the spinning thread burns
// the time slice its descheduled partner needs: the Taylor bar (20 us) took 27-38 s on 2
// threads against 2.0-3.4 s on one, at a load average of 13 on 2 cores; a short spin (10,000)
// still lost 2.5x; a passive wait ran even with one thread. So weft waits passively unless the
// user set OMP_WAIT_POLICY or GOMP_SPINCOUNT. libgomp reads its environment when it is loaded,
// before main, so the setting takes effect by executing weft again once.
void set_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  execv("/proc/self/exe", argv);
  // Not reached unless exec failed (no /proc): run on with the default policy.
}

std::shared_ptr<weft::Registry> registry_or_die(const std::vector<std::string>& dirs) {
  std::vector<std::string> notes;
  auto reg = weft::load_registry(dirs, &notes);
  for (const auto& n : notes) std::cerr << "weft: plugin refused: " << n << "\n";
  if (reg->materials().empty() && reg->elements().empty())
    std::cerr << "weft: no plugins found (searched --plugins, WEFT_PLUGIN_PATH and the build/"
                 "install plugin directory)\n";
  return reg;
}

void print_summary(const weft::ModelSummary& s, const weft::Model& m) {
  std::printf("model: %s\n", m.title.empty() ? m.deck.c_str() : m.title.c_str());
  std::printf("nodes %lld, elements %lld\n", static_cast<long long>(s.nodes),
              static_cast<long long>(s.elements));
  std::printf("%8s  %-24s %-16s %-20s %10s %14s %12s\n", "part", "title", "element", "material",
              "elements", "mass", "min dt_e");
  for (const auto& p : s.parts)
    std::printf("%8lld  %-24s %-16s %-20s %10lld %14.6e %12.4e\n", static_cast<long long>(p.id),
                p.title.substr(0, 24).c_str(), p.element.c_str(), p.material.c_str(),
                static_cast<long long>(p.elements), p.mass, p.min_dt);
  for (const auto& n : s.element_notes) std::printf("%s\n", n.c_str());
  std::printf("initial dt %.4e (TSSFAC x min element step, element %lld), estimated cycles %.0f\n",
              s.initial_dt, static_cast<long long>(s.controlling_element), s.estimated_cycles);
}

}  // namespace

int main(int argc, char** argv) {
  set_wait_policy(argv);
  CLI::App app{"weft: explicit solver for ballistic impact on woven fabric (LS-DYNA decks)"};
  app.require_subcommand(1);
  std::vector<std::string> plugin_dirs;
  bool strict = false, allow_unsupported = false, list_keywords = false;
  const char* strict_help = "every warning of the input is an error";
  const char* allow_help =
      "input weft does not implement (unknown keywords, refused options and fields) is a "
      "warning and the run goes on without it: for trying a deck, not for results";

  auto* run = app.add_subcommand("run", "run a keyword deck");
  std::string deck, out = "out";
  int threads = 0;
  double energy_error_limit = 0.1, energy_warning_limit = 0.01, energy_growth_limit = 0.05;
  bool no_step_check = false;
  int64_t step_check_interval = 0;
  std::string save_state, restart;
  double endtim = 0.0;
  run->add_option("deck", deck, "keyword deck (.k)")->required();
  run->add_option("--out", out, "output directory (XDMF/HDF5 states, CSV histories)");
  run->add_option("--threads", threads, "OpenMP threads (0: default)");
  run->add_option("--plugins", plugin_dirs, "extra plugin directory (searched first)");
  run->add_flag("--strict", strict, strict_help);
  run->add_flag("--allow-unsupported", allow_unsupported, allow_help);
  // Given, they override the deck's *WEFT_ENERGY_CHECK (docs/energy-check.md).
  auto* stop_opt = run->add_option("--energy-error-limit", energy_error_limit,
                  "stop when |energy error| (energy made or lost / largest energy of the run) "
                  "exceeds this for 20 cycles; 0: never (default: *WEFT_ENERGY_CHECK STOP, else 0.1)");
  auto* warn_opt = run->add_option("--energy-warning-limit", energy_warning_limit,
                  "warn (log and end report) when |energy error| exceeds this for 20 cycles; 0: "
                  "never (default: *WEFT_ENERGY_CHECK WARN, else 0.01)");
  auto* growth_opt = run->add_option("--energy-growth-limit", energy_growth_limit,
                  "stop when |energy error|, above the warning limit, rose at each of the last 10 "
                  "history outputs and by more than this over them; 0: never (default: "
                  "*WEFT_ENERGY_CHECK GROWTH, else 0.05)");
  run->add_flag("--no-step-check", no_step_check,
                 "take the element steps as they are (LS-DYNA's way) instead of checking them "
                 "against the critical step of the assembled model at the first cycle");
  run->add_option("--step-check-interval", step_check_interval,
                  "repeat the global step check every N cycles (0: only at the first cycle)");
  run->add_option("--save-state", save_state,
                  "write the whole run state to FILE when the run ends (normal termination, "
                  "interrupt, or the last good state of a failed run, which --restart refuses)");
  run->add_option("--restart", restart,
                  "continue from a run state written by --save-state: the deck is set up as "
                  "usual, the state replaces it (it must be the same model) and the run goes "
                  "on to the deck's ENDTIM; histories and states start afresh in --out");
  auto* endtim_opt = run->add_option("--endtim", endtim,
                  "end time instead of the deck's *CONTROL_TERMINATION ENDTIM (a restart that "
                  "goes further than the deck, a short trial run)");

  auto* check = app.add_subcommand("check", "parse and validate a deck, print a model summary");
  check->add_option("deck", deck, "keyword deck (.k)");
  check->add_option("--plugins", plugin_dirs, "extra plugin directory (searched first)");
  check->add_flag("--strict", strict, strict_help);
  check->add_flag("--allow-unsupported", allow_unsupported, allow_help);
  check->add_flag("--keywords", list_keywords,
                  "print every keyword, option and field weft reads and what it does with each "
                  "(the reader's own table), then exit");
  bool critical = false;
  check->add_flag("--critical-step", critical,
                  "estimate the critical step of the linearised model (element kernels with "
                  "hourglass and bulk viscosity, lumped mass, SPCs; Lanczos) and compare it "
                  "with the step weft takes");

  auto* plugins = app.add_subcommand("plugins", "list plugins and their parameters");
  std::string describe;
  plugins->add_option("--describe", describe, "show one plugin's parameters");
  plugins->add_option("--plugins", plugin_dirs, "extra plugin directory (searched first)");

  CLI11_PARSE(app, argc, argv);

  auto reg = registry_or_die(plugin_dirs);
  if (*plugins) {
    auto show_spec = [](const weft::ParamSpec& spec) {
      for (const auto& d : spec.defs()) {
        std::string range = weft::ParamSpec::range_error(d, std::nan(""));
        range = range.substr(range.find(" not in ") + 8);
        std::printf("    %-8s %-48s %-14s %-22s default %g%s\n", d.name.c_str(), d.meaning.c_str(),
                    d.unit.c_str(), range.c_str(), d.fallback, d.required ? " (required)" : "");
      }
    };
    bool found = describe.empty();
    for (const auto& [name, f] : reg->materials()) {
      if (!describe.empty() && describe != name) continue;
      found = true;
      std::printf("material %-22s %s", name.c_str(), f.keyword.keyword.c_str());
      for (const auto& a : f.keyword.aliases) std::printf(" %s", a.c_str());
      std::printf("\n    %s\n    from %s\n", f.summary.c_str(), f.file.c_str());
      if (!describe.empty()) {
        for (size_t c = 0; c < f.keyword.cards.size(); ++c) {
          std::printf("    card %zu:", c + 1);
          for (const auto& fld : f.keyword.cards[c]) std::printf(" %s", fld.c_str());
          std::printf("\n");
        }
        // What the core hands the law besides its card (MaterialContext).
        if (f.keyword.eos != weft::MaterialKeyword::EosUse::none)
          std::printf("    equation of state: %s (*PART EOSID: *EOS_GRUNEISEN, *EOS_LINEAR_POLYNOMIAL; "
                      "pressure from the EOS, deviatoric stress from the law)\n",
                      f.keyword.eos == weft::MaterialKeyword::EosUse::required ? "required" : "optional");
        for (const auto& cf : f.keyword.curve_fields) {
          const bool table = std::find(f.keyword.table_fields.begin(), f.keyword.table_fields.end(), cf) !=
                             f.keyword.table_fields.end();
          std::printf("    %s: a *DEFINE_CURVE%s id\n", cf.c_str(), table ? " or *DEFINE_TABLE" : "");
        }
        show_spec(f.spec);
      }
    }
    for (const auto& [name, f] : reg->elements()) {
      if (!describe.empty() && describe != name) continue;
      found = true;
      std::printf("element  %-22s %s ELFORM", name.c_str(), f.section_keyword.c_str());
      for (int e : f.elforms) std::printf(" %d", e);
      std::printf("\n    %s\n    from %s\n", f.summary.c_str(), f.file.c_str());
      if (!describe.empty()) show_spec(f.spec);
    }
    for (const auto& [name, f] : reg->contacts()) {
      if (!describe.empty() && describe != name) continue;
      found = true;
      std::printf("contact  %-22s", name.c_str());
      for (const auto& k : f.keywords) std::printf(" %s", k.c_str());
      std::printf("\n    %s\n    from %s\n", f.summary.c_str(), f.file.c_str());
      if (!describe.empty()) show_spec(f.spec);
    }
    if (!found) {
      std::fprintf(stderr, "weft: no plugin named '%s'\n", describe.c_str());
      return 1;
    }
    return 0;
  }

  if (*check && list_keywords) {
    std::fputs(weft::keyword_table(*reg).c_str(), stdout);
    return 0;
  }
  if (deck.empty()) {
    std::fprintf(stderr, "weft check: a deck is required (or --keywords)\n");
    return 1;
  }

  weft::Model model;
  try {
    weft::ReadOptions ro;
    ro.strict = strict;
    ro.allow_unsupported = allow_unsupported;
    // Reading and validation report together, so a deck's errors come in one round.
    ro.validate = true;
    ro.runnable = true;
    model = weft::read_deck(deck, *reg, ro);
    for (const auto& w : model.warnings) std::cerr << "warning: " << w << "\n";
    if (endtim_opt->count() > 0) {
      if (!(endtim > 0.0)) {
        std::fprintf(stderr, "error: --endtim %g: the end time must be > 0\n", endtim);
        return 2;
      }
      std::printf("note: --endtim %.6e replaces the deck's ENDTIM %.6e\n", endtim, model.termination.endtim);
      model.termination.endtim = endtim;
    }
    weft::RunOptions opt;
    opt.out_dir = out;
    opt.threads = threads;
    if (stop_opt->count() > 0) opt.energy_error_limit = energy_error_limit;
    if (warn_opt->count() > 0) opt.energy_warning_limit = energy_warning_limit;
    if (growth_opt->count() > 0) opt.energy_growth_limit = energy_growth_limit;
    opt.step_check = !no_step_check;
    opt.step_check_interval = step_check_interval;
    // Owned through a pointer so that the run can be ended before _Exit below.
    auto solver_owner = std::make_unique<weft::Solver>(model, reg, opt);
    weft::Solver& solver = *solver_owner;
    print_summary(solver.summary(), model);
    if (*check && critical) {
      const weft::CriticalStep c = solver.critical_step();
      std::printf("critical step (linearised about the initial state, stiffness + damping): "
                  "%.6e\n", c.dt_critical);
      std::printf("critical step (stiffness only, 2/omega_max): %.6e  omega_max %.6e rad/time\n",
                  c.dt_stiffness_only, c.omega_max);
      std::printf("min element step %.6e (element %lld); step taken TSSFAC %.3g x %.6e = %.6e\n",
                  c.dt_element, static_cast<long long>(c.element_controlling), c.tssfac,
                  c.dt_element, c.dt_taken);
      std::printf("dt_taken / dt_critical = %.4f  (element step / dt_critical = %.4f: above 1 "
                  "means TSSFAC 1 is unstable)\n",
                  c.dt_taken / c.dt_critical, c.dt_element / c.dt_critical);
      std::printf("the mode lives at element %lld (part %lld, %.1f %% of its strain energy), "
                  "node %lld; %lld free dofs, %d operator applications, residual %.1e%s\n",
                  static_cast<long long>(c.element_id), static_cast<long long>(c.element_part),
                  100.0 * c.element_share, static_cast<long long>(c.node_id),
                  static_cast<long long>(c.free_dofs), c.iterations, c.residual,
                  c.converged ? "" : " (NOT converged)");
      const double scale = std::min(1.0, weft::kStepMargin * c.dt_critical / c.dt_element);
      std::printf("weft run's global step check scales the element steps by %.4f here "
                  "(TSSFAC 1 at %.2f of the critical step; --no-step-check: 1)\n",
                  scale, weft::kStepMargin);
      for (const auto& n : c.notes) std::printf("note: %s\n", n.c_str());
      return c.dt_taken < c.dt_critical ? 0 : 3;
    }
    if (*check) return 0;
    if (model.springback.given && model.springback.psid != 0) {
      bool found = false;
      for (const auto& ps : model.part_sets) found = found || ps.id == model.springback.psid;
      if (!found) {
        std::cerr << "error: " << model.springback.loc.file << ":" << model.springback.loc.line
                  << ": *INTERFACE_SPRINGBACK_LSDYNA: PSID = " << model.springback.psid
                  << ": part set does not exist\n";
        return 1;
      }
    }
    if (!restart.empty()) {
      // A full restart with the same deck (LS-DYNA's r= with the input deck): everything the
      // deck sets up is replaced by the state, so only a state of the same model fits; the
      // refusal lists every difference.
      try {
        const weft::RunState st = weft::read_run_state(restart);
        for (const auto& n : solver.restore_state(st)) std::printf("note: restart: %s\n", n.c_str());
        std::printf("restarted from %s at cycle %lld, t = %.6e\n", restart.c_str(),
                    static_cast<long long>(solver.cycle()), solver.time());
        if (model.termination.endtim > 0 && solver.time() >= model.termination.endtim)
          std::printf("note: restart: the state is at or past the deck's ENDTIM %.6e: one cycle "
                      "is run\n", model.termination.endtim);
      } catch (const weft::RunStateError& e) {
        std::fprintf(stderr, "error: --restart %s: %s\n", restart.c_str(), e.what());
        return 2;
      }
    }
    std::fflush(stdout);
    const weft::RunResult r = solver.run();
    const auto& e = r.energies;
    std::printf("%s after %lld cycles at t = %.6e\n",
                r.status == weft::RunResult::Status::completed ? "normal termination"
                : r.status == weft::RunResult::Status::interrupted ? "interrupted"
                                                                    : "error termination",
                static_cast<long long>(r.cycles), r.time);
    if (!r.message.empty()) std::printf("%s\n", r.message.c_str());
    std::printf("energies: kinetic %.6e internal %.6e hourglass %.6e sliding %.6e external work "
                "%.6e rigid wall %.6e eroded %.6e  energy ratio %.5f  energy error %+.2e (largest "
                "%.2e)  added mass %.4e\n",
                e.kinetic, e.internal, e.hourglass, e.sliding, e.external_work, e.rigidwall,
                e.eroded_internal + e.eroded_kinetic + e.eroded_hourglass, e.ratio(),
                r.energy_error, r.energy_error_max, solver.added_mass());
    // The energy check's warning, in the end report too: a run that made a few per cent of its
    // energy from nothing must not end looking like a clean one.
    if (r.energy_warning)
      std::printf("WARNING: energy balance: %s\n", r.energy_warning_text.c_str());
    if (r.step_checks > 0)
      std::printf("global step check (%d): min element step / critical step %.4f, element steps "
                  "scaled by %.4f\n",
                  r.step_checks, r.step_ratio_max, r.step_scale);
    {
      // Where the run's wall time went (bench/run_all reads these two lines).
      const auto& tm = r.timing;
      const double ec = static_cast<double>(solver.summary().elements) * static_cast<double>(r.cycles);
      const auto pc = [&](double v) { return tm.total > 0.0 ? 100.0 * v / tm.total : 0.0; };
      std::printf("timing: %.3f s in the cycle loop, %.4f us per element-cycle (CPU %.3f s, %.4f us); "
                  "elements %.1f %%, contact %.1f %%, rest %.1f %% (assembly %.1f, step %.1f, nodal "
                  "%.1f, output %.1f, step check %.1f)\n",
                  tm.total, ec > 0.0 ? 1e6 * tm.total / ec : 0.0, tm.cpu,
                  ec > 0.0 ? 1e6 * tm.cpu / ec : 0.0, pc(tm.elements), pc(tm.contact),
                  pc(tm.rest()), pc(tm.assembly), pc(tm.step), pc(tm.nodal), pc(tm.output),
                  pc(tm.step_check));
      struct rusage ru {};
      getrusage(RUSAGE_SELF, &ru);
      std::printf("memory: solver arrays %.0f bytes per element, %.0f bytes per node (good-state "
                  "copy included: %.0f bytes per element; contact buffers not); peak RSS %.1f MB\n",
                  r.bytes_per_element, r.bytes_per_node, r.good_state_bytes_per_element,
                  ru.ru_maxrss / 1024.0);
    }
    {
      // The optional histories too, so the line lists what is there.
      std::string files = "d3plot.xdmf, glstat.csv, matsum.csv, erosion.csv";
      for (const char* f : {"nodout.csv", "elout.csv", "rcforc.csv", "rwforc.csv", "sleout.csv"})
        if (std::filesystem::exists(out + "/" + f)) files += std::string(", ") + f;
      std::printf("results in %s/ (%s)\n", out.c_str(), files.c_str());
    }
    bool state_failed = false;
    if (!save_state.empty()) {
      // Whatever the run ended with: a completed or interrupted run holds a state it can go on
      // from; a failed one holds its last good state, written for inspection (restore refuses
      // it: a restart would only run into the same failure).
      try {
        weft::write_run_state(solver.take_state(), save_state);
        if (r.status == weft::RunResult::Status::failed)
          // The solver's arrays hold the last good state (the message above names its cycle
          // and time); the state's own time and cycle fields are the failing cycle's.
          std::printf("run state in %s: the last good state of the failed run (nodes, elements); "
                      "--restart refuses it\n", save_state.c_str());
        else
          std::printf("run state in %s (cycle %lld, t = %.6e)\n", save_state.c_str(),
                      static_cast<long long>(solver.cycle()), solver.time());
      } catch (const weft::RunStateError& e) {
        std::fprintf(stderr, "error: --save-state: %s\n", e.what());
        state_failed = true;
      }
    }
    // *INTERFACE_SPRINGBACK_LSDYNA: LS-DYNA writes dynain at normal termination only.
    if (model.springback.given && r.status == weft::RunResult::Status::completed) {
      const weft::DynainText d = weft::dynain_text(solver.take_state(), model, model.springback.psid);
      const std::string path = out + "/dynain", tmp = path + ".part";
      {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        f << d.text;
        f.flush();
        if (!f) {
          std::fprintf(stderr, "error: %s: cannot write the dynain file\n", path.c_str());
          std::_Exit(2);
        }
      }
      std::filesystem::rename(tmp, path);
      std::printf("springback state in %s (%lld nodes, %lld shells)\n", path.c_str(),
                  static_cast<long long>(d.nodes), static_cast<long long>(d.shells));
      for (const auto& n : d.notes) std::printf("note: dynain: %s\n", n.c_str());
    } else if (model.springback.given) {
      std::printf("no dynain written: *INTERFACE_SPRINGBACK_LSDYNA writes it at normal termination\n");
    }
    const int rc = r.status == weft::RunResult::Status::interrupted ? 130
                   : r.status == weft::RunResult::Status::completed   ? 0
                                                                      : 2;
    const int rc_out = state_failed && rc == 0 ? 2 : rc;
    // Leave without running the libraries' exit handlers: after a write failed (a full disk)
    // HDF5 still holds the file it could not close, and its own exit handler crashes on it,
    // which would lose the buffered report above and turn exit 2 into a segmentation fault.
    // Every result file is closed or flushed by now. WEFT_CONTACT_STATS (a diagnostic): the
    // contact plugins print their statistics when they are destroyed, so after a run that
    // ended well the solver (and with it the plugins) is destroyed first.
    if (rc_out == 0 && std::getenv("WEFT_CONTACT_STATS")) {
      std::fflush(stdout);  // the report above first
      solver_owner.reset();
    }
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(rc_out);
  } catch (const weft::InputError& e) {
    for (const auto& msg : e.warnings()) std::cerr << "warning: " << msg << "\n";
    for (const auto& msg : e.messages()) std::cerr << "error: " << msg << "\n";
    std::cerr << e.messages().size() << " error(s) in " << deck << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
