#pragma once
// The explicit central-difference solver: owns all nodal and element memory, calls element
// kernels per group in blocks (OpenMP over blocks), assembles forces without races, applies
// boundary conditions, controls the step (TSSFAC, mass scaling, erosion) and writes results.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/model.h"
#include "model/rigid_body.h"
#include "time/critical_step.h"
#include "weft/element.h"
#include "weft/material.h"
#include "weft/registry.h"

namespace weft {

struct RunOptions {
  std::string out_dir = "out";
  int threads = 0;              // 0: OpenMP's default
  int progress = -1;            // -1 auto (terminal: live line; log: every 10 %), 0 off, 1 on
  bool write_files = true;      // false: no XDMF/CSV (tests that only look at memory)
  int64_t block_size = 128;     // elements per kernel call
  // The energy check's limits (time/energy_check.h: |energy error| is energy made or lost
  // relative to the largest energy the run has seen): stop, warning, growth; <= 0: never.
  // Unset: the deck's *WEFT_ENERGY_CHECK, else EnergyLimits' defaults (0.1, 0.01, 0.05).
  std::optional<double> energy_error_limit, energy_warning_limit, energy_growth_limit;
  // Global step check (Solver::run): estimate the critical step of the assembled model at the
  // first cycle and lower the element steps where they lie above it; every step_check_interval
  // cycles again (0: only at the start). Off: the element steps alone, as LS-DYNA.
  bool step_check = true;
  int64_t step_check_interval = 0;
  // Called after every completed cycle (tests sample histories through it).
  std::function<void(const class Solver&)> on_cycle;
  // Asked after on_cycle; true ends the run normally (status completed) after the next force
  // evaluation, as ENDTIM would: a relaxation run stops when its kinetic energy has decayed.
  std::function<bool(const class Solver&)> stop_when;
};

struct Energies {
  double kinetic = 0, internal = 0, hourglass = 0, sliding = 0, external_work = 0;
  double rigidwall = 0;  // energy absorbed by rigid walls (positive = taken out of the body)
  // Kinetic energy given up when mass scaling adds mass to a moving node during the run (the
  // node keeps its momentum, so it slows down). Mass added before the first cycle keeps the
  // initial velocities and is part of the initial energy instead.
  double mass_scaling = 0;
  double damping = 0;  // work of *DAMPING_GLOBAL (system damping energy)
  double eroded_kinetic = 0, eroded_internal = 0, eroded_hourglass = 0;
  double initial_total = 0;
  double total() const {
    return kinetic + internal + hourglass + sliding + rigidwall + mass_scaling + damping + eroded_kinetic +
           eroded_internal + eroded_hourglass;
  }
  // LS-DYNA's energy ratio: total / (initial total + external work).
  double ratio() const {
    const double ref = initial_total + external_work;
    return ref != 0.0 ? total() / ref : 1.0;
  }
};

struct RunResult {
  enum class Status { completed, failed, interrupted } status = Status::completed;
  std::string message;
  // Warnings of the run (also printed to stderr as "weft: warning: ..."): a contact that
  // starts penetrated (contact/initial_penetration.h).
  std::vector<std::string> warnings;
  // IGNORE 0 at t = 0 (weft::InitialMoves): per contact, every slave node it found inside its
  // partner surface before the first cycle, moved onto the surface (distance, the move), or
  // held by a constraint and left to the penalty (held, why). Empty for a restart.
  struct InitialMove {
    int64_t contact = 0;  // contact id
    int64_t node = 0;     // node id
    double depth = 0.0;   // the deepest penetration found (held nodes), the first (moved ones)
    double distance = 0.0, d[3] = {0.0, 0.0, 0.0};  // the move (sum over the rounds); 0: held
    bool held = false;
    std::string why;      // held: "SPC or *NODE TC", "prescribed motion", "tie", "rigid body"
  };
  std::vector<InitialMove> initial_moves;
  int64_t cycles = 0;
  double time = 0.0;
  Energies energies;
  double energy_error = 0.0;      // at the last history output (signed, see energy_check.h)
  double energy_error_max = 0.0;  // largest |energy error| of the run
  // Largest |energy error| held at two history outputs in a row (past one-output transients),
  // and the largest rise of it over 10 rising outputs (EnergyCheck::lasting_max, growth_max).
  double energy_error_lasting = 0.0, energy_error_growth = 0.0;
  // The energy check's warning limit was exceeded (for 20 cycles) at some time of the run,
  // before a restart included: what, when, and where energy was made (also in `warnings`).
  bool energy_warning = false;
  std::string energy_warning_text;
  int step_checks = 0;            // global step checks done
  double step_ratio_max = 0.0;    // largest min element step / critical step they found
  double step_scale = 1.0;        // factor on the element steps after the last check
  // Wall time of run() by phase [s] (steady_clock around each phase of every cycle; a few
  // clock reads per cycle, under 0.1 us). elements: the element kernels alone; contact: the
  // contact plugins (search + force) and the surface refreshes; the rest is split into
  // assembly (per-node force gather, erosion bookkeeping), step (pick_dt, mass scaling),
  // nodal (velocity update, constraints, walls, positions), output (histories, states,
  // good-state copies) and step_check (the global step check's Lanczos runs).
  struct Timing {
    double total = 0, elements = 0, contact = 0, assembly = 0, step = 0, nodal = 0, output = 0,
           step_check = 0;
    // CPU time of the process over the loop (all threads; std::clock at its start and end):
    // on a shared machine the wall time of a 1-thread run also measures the other users.
    double cpu = 0;
    double rest() const { return total - elements - contact; }
  } timing;
  // Memory the solver holds in its own arrays when run() returns [bytes]: per node (nodal
  // arrays, force gather index, contact force buffer) and per element (element arrays, their
  // force slices, the good-state copy). Contact plugins' internal buffers are not included.
  double bytes_per_node = 0.0, bytes_per_element = 0.0;
  double good_state_bytes_per_element = 0.0;  // the part of bytes_per_element in the good state
};

struct PartSummary {
  int64_t id = 0;
  std::string title, element, material;
  int64_t elements = 0;
  double mass = 0.0;
  double min_dt = 0.0;
};
struct ModelSummary {
  int64_t nodes = 0, elements = 0;
  std::vector<PartSummary> parts;
  double initial_dt = 0.0;       // TSSFAC * min element step
  int64_t controlling_element = 0;
  double estimated_cycles = 0.0;
  std::vector<std::string> element_notes;  // what each element plugin runs (describe())
};

struct RunState;  // time/run_state.h

// Values of every element at once, in the solver's group (part) order: what output and tools
// read (element_state() looks one element up by id).
struct ElementValues {
  std::vector<int64_t> ids, parts;
  std::vector<uint8_t> alive;
  std::vector<double> stress;     // [6 n] global frame, xx yy zz xy yz zx
  std::vector<double> eps_p;      // [n] effective plastic strain (0 without one)
  std::vector<double> thickness;  // [n] current shell thickness (solids 0)
};

class Solver {
 public:
  // Resolves the model against the registry (throws InputError listing every problem).
  Solver(const Model& model, std::shared_ptr<const Registry> registry, RunOptions options = {});
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  RunResult run();
  ModelSummary summary() const;

  // Read access for tests, tools and output.
  double time() const;
  int64_t cycle() const;
  double dt() const;
  int64_t n_nodes() const;
  const std::vector<double>& x() const;   // current coordinates [3n]
  const std::vector<double>& v() const;   // velocities v^{n+1/2} after a cycle [3n]
  const std::vector<double>& mass() const;
  int64_t node_index(int64_t node_id) const;  // -1 if unknown
  Energies energies() const;                  // computed now from the current arrays
  double added_mass() const;
  // Per-element values of one element id: alive flag, stress (global), eps_p; false if unknown.
  bool element_state(int64_t element_id, bool& alive, double stress[6], double& eps_p) const;
  // Why an eroded element eroded (the criterion its material recorded, e.g. "EFFEPS (effective
  // strain)"); "" while it is alive or unknown, "not recorded" when its material gives none.
  std::string erosion_cause(int64_t element_id) const;
  ElementValues element_values() const;
  // The rigid bodies (model/rigid_body.h): mass, centre, velocity, angular momentum, rotation.
  std::vector<RigidBodyView> rigid_bodies() const;
  // The whole state of the run (time/run_state.h), at any point: before run(), from on_cycle
  // or stop_when, or after run() returned.
  RunState take_state() const;
  // Puts a state taken from a solver of the same model back (the run continues from it with
  // run()). Throws RunStateError listing every difference when the state's plugins, versions
  // or layout differ from this run's, or when it cannot be continued; returns notes on what
  // the state does not carry (contact search and friction history).
  std::vector<std::string> restore_state(const RunState& s);
  // Critical step of the model linearised about its current state, from the element kernels
  // run on copies of the element state (the model is left as it was); time/critical_step.h.
  CriticalStep critical_step(const CriticalStepOptions& o = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace weft
