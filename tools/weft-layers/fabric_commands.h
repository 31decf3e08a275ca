#pragma once
// weft-layers commands of the study's single-layer checks (issue 11): waves, calibrate-membrane,
// tension. They live here so that main.cpp stays the library's own commands.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "weft/db/layer_store.h"

struct FabricCommands {
  CLI::App* waves = nullptr;
  CLI::App* calibrate = nullptr;
  CLI::App* tension = nullptr;
  // waves
  std::string deck, nodout, ref_deck, ref_nodout, line = "x", component = "x";
  double level = 1e-6, from = 0.0, to = 25e-3, spacing = 1e-3;
  // speed estimator of waves and calibrate-membrane (waves.h SpeedFit): theil-sen over 2 w + 1
  // stations by default; "successive" is the study's ds/dt of successive stations
  std::string speed = "theil-sen";
  int half_window = 2;
  // cwpe-profiles: calibration.json files whose stored arrivals are re-estimated
  CLI::App* reestimate = nullptr;
  std::vector<std::string> calibration_json;
  // calibrate-membrane
  std::string patch, reference, out = "calibration", reference_run;
  int max_evals = 0, threads = 0;
  double velocity = 300.0, end_time = 40e-6, friction = 0.1, level_x = 1e-6, level_z = 1e-4, weight = 1.0;
  std::vector<double> start{0.8, 0.3, 0.0042};
  bool store = false;
  // de-crimping membrane (orthotropic_elastic card 5): start crimp strain and low/full ratio;
  // --nonlinear searches them, --fix-linear holds the three ratios of --start
  std::vector<double> start_nonlinear{0.005, 0.5};
  bool nonlinear = false, fix_linear = false;
  // tension
  std::string recipe, tension_out = "tension";
  std::vector<double> sfs{0.01, 0.1, 1.0};
  double rate = 0.0, max_elongation = 0.08;
};

const FabricCommands& add_fabric_commands(CLI::App& app);
// Runs the parsed command; false when none of them was parsed. Needs the library for
// calibrate-membrane (the layers come from it), only the plugins for the others.
bool run_fabric_command(const FabricCommands& c, const std::string& db_path, const weft::db::Plugins& plugins,
                        bool as_json);
