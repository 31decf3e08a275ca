#pragma once
// The whole state of a run, taken from a Solver and given back to one (restart, springback,
// the layer library): nodes (x, v, x0, lumped mass with what mass scaling added), every
// element's stress and history under the names its plugins declare, erosion flags, energies,
// the tie pairs, the rigid bodies' pose, velocity and angular momentum, the nodal angular
// velocities and rotary inertias of bending shells, and the plugin names and versions that
// wrote it. A state restored into a
// solver of the same model continues the run bitwise as if it had never stopped (the element
// and material kernels are deterministic and the core's force gather is order-fixed).
//
// Contact plugins give their own history (per-node records: SOFT = 1 episode stiffness, side,
// friction spring) through Contact::save_state; their search lists are not in it (a restored
// contact searches afresh on its first cycle; SOFT = 2 gives last cycle's force per node). A
// plugin that cannot give its history loses it (friction springs start from zero); with SOFT = 1
// that would make energy, so such a state is not resumable, and a state without the history of
// a plugin that keeps one is refused. Output bookkeeping is not in it.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "time/energy_check.h"
#include "time/solver.h"

namespace weft {

// A state that does not fit the run it is given to (plugins, versions, nodes, elements, state
// layout), or a file that is not a state; the message lists every difference, one per line.
class RunStateError : public std::runtime_error {
 public:
  explicit RunStateError(const std::string& what) : std::runtime_error(what) {}
};

struct RunStatePlugin {
  std::string kind;     // element | material | contact
  std::string name;     // registered name (the plugin folder / .so name)
  std::string version;  // the plugin's own version ("built-in" for factories of the core)
  bool operator==(const RunStatePlugin&) const = default;
};

// One element group (one part): the arrays exactly as the core keeps them.
struct RunStateGroup {
  int64_t part_id = 0;
  std::string element, material;  // plugin names
  bool shell = false;
  int32_t nodes_per_element = 0;
  // stress: one symmetric tensor per element in the frame the element keeps it (shells: their
  // corotational frame, solids: global), LS-DYNA's order xx yy zz xy yz zx. Elements with more
  // integration points (hex8 ELFORM 2) keep each point's stress and history in element_state
  // under the element's declared names (hex8: "gp1_sig_xx", ...).
  std::vector<std::string> stress_names;
  std::vector<std::string> material_state_names, element_state_names;
  std::vector<int64_t> element_ids;
  std::vector<double> stress;           // [6 n]
  std::vector<double> material_state;   // [n x material_state_names]
  std::vector<double> element_state;    // [n x element_state_names]
  std::vector<double> internal_energy, hourglass_energy, mass_scale;  // [n]
  std::vector<uint8_t> alive;           // [n] 0 = eroded
  double eroded_internal = 0.0, eroded_hourglass = 0.0;
  // Derived, for readers (dynain, the library): not used by restore_state.
  std::vector<double> stress_global;    // [6 n] global frame
  std::vector<double> thickness;        // [n] current shell thickness (solids 0)
  std::vector<double> eps_p;            // [n] effective plastic strain (0 without one)
};

struct RunStateTie {
  int64_t slave = 0;                 // node ids
  std::array<int64_t, 4> master{};
  std::array<double, 4> weight{};
  int32_t n_masters = 0;
  double eppf = 0.0;
  bool released = false;
};

struct RunStateKick {
  int64_t dof = 0;  // 3 x node index + component
  double impulse = 0.0;
  bool wall = false;
  double work2 = 0.0;  // the energy of its second half, booked at the next cycle
};

struct RunState {
  // 2: step_scale added. 3: rigid bodies. 4: contact plugins' history. 5: nodal rotational
  // dofs (angular velocity, rotary inertia). 6: the pending half of the work of a rigid body's
  // prescribed motion. 7: the energy check's warning and growth state (time/energy_check.h),
  // and the elements eroded since the last contact surface rebuild (surface_pending).
  // A file of another format is refused by read_run_state, saying whether it is older or newer
  // than this weft.
  static constexpr int kFormat = 7;
  int format = kFormat;
  std::string solver_version;
  std::vector<RunStatePlugin> plugins;  // sorted by kind, name

  double time = 0.0;        // t^n of x
  int64_t cycle = 0;
  double dt_prev = 0.0;     // the step v spans
  double dt_initial = 0.0;  // the first step (DTMIN and ERODE refer to it)
  // The factor the global step check put on the element steps (RunOptions::step_check). It is
  // measured at cycle 0 only (unless step_check_interval), so a restored run must carry it:
  // without it a restart past a scaled check would take the unscaled, unstable step.
  double step_scale = 1.0;
  // A run that has ended holds x^n and stresses at t^n but velocities v^{n+1/2} already: the
  // step it would have taken next. Restoring completes that position update first, so the
  // continued run goes on exactly where the loop stopped. 0: at a cycle boundary.
  double pending_dt = 0.0;
  bool resumable = true;
  std::string not_resumable;  // why a run cannot continue from it (a failed run's last good state)

  std::vector<int64_t> node_ids;
  std::vector<double> x, v, x0, mass;  // [3n], [3n], [3n], [n]
  // Rotational dofs (models with bending shells, shell_bt; empty without): the angular
  // velocity omega^{n-1/2} [3n] and the lumped rotary inertia [n] with what mass scaling added.
  // The rotations themselves are not nodal state: shell_bt is a rate form whose element frame
  // and stresses are in its element state. Without omega a restarted plate loses its bending
  // motion (RunState.restart_of_a_bending_plate_is_bitwise_the_uninterrupted_run).
  std::vector<double> w, rot_inertia;
  std::vector<RunStateGroup> groups;
  std::vector<RunStateTie> ties;
  std::vector<int64_t> contact_ids;
  std::vector<double> contact_sliding;  // per contact interface
  // Per contact interface: the plugin's own history (Contact::save_state) and whether the
  // plugin could give it (1) or keeps history a restart loses (0).
  std::vector<std::vector<double>> contact_state;
  std::vector<uint8_t> contact_state_saved;
  // Eroding runs (format 7): the elements eroded since the contact surfaces were last rebuilt,
  // as (group index, element index) pairs. Their faces are still in the surfaces the contacts
  // are bound to (an erosion in the step selection, ERODE/DTMIN, comes after the contact of its
  // cycle: the rebuild is due at the next one). A restart binds fresh contacts to the surfaces
  // of the eroded state with these elements alive, then rebuilds when the run would have.
  std::vector<int64_t> surface_pending;

  Energies energies;  // running accounts (external work, walls, damping, mass scaling, ...)
  double added_mass = 0.0;
  std::vector<RunStateKick> kicks;  // constraint impulses whose second energy half is still due
  EnergyCheck energy_check{0.0, 0.0};
  // The time of the next history output the run would have written (format 7): the check
  // takes the restarted run's first row only if it falls there, so that it judges at the
  // outputs of the uninterrupted run (a state taken at a cycle boundary goes on bitwise).
  double next_history = 0.0;
  // Rigid bodies (model/rigid_body.h), in the solver's body order, and whether their half-step
  // kinetic-energy values are held.
  std::vector<RigidBodyState> rigid_bodies;
  bool rigid_ke_mid = false;
};

// Every difference between what `state` was taken from and the run `layout` describes (a state
// of the solver it is to be restored into): solver format, plugins and their versions, node
// ids, parts, element plugins and ids, state names, ties, contacts. Empty: it fits.
std::vector<std::string> run_state_mismatch(const RunState& state, const RunState& layout);

// A binary file of a state (little-endian doubles and integers, a header naming the format);
// read_run_state throws RunStateError for a file that is not one, is truncated or is of
// another format version.
void write_run_state(const RunState& s, const std::string& path);
RunState read_run_state(const std::string& path);
// The same bytes as the file, in memory (the layer library keeps states as blobs); `what` names
// the source in the messages of run_state_from_bytes.
std::string run_state_bytes(const RunState& s);
RunState run_state_from_bytes(const std::string& bytes, const std::string& what);
// The format number in the header of a state's bytes (their first kRunStateHeadBytes are
// enough), or 0 when they are not a weft run state of this byte order. A listing uses it to say
// which stored states this weft can restart without reading them whole.
constexpr size_t kRunStateHeadBytes = 18;
int run_state_format(std::string_view head);

}  // namespace weft
