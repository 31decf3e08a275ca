#include "time/solver.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

#include "contact/initial_penetration.h"
#include "contact/segment_orientation.h"
#include "contact/side_energy.h"
#include "contact/surfaces.h"
#include "contact/ties.h"
#include "io/history_out.h"
#include "io/output.h"
#include "io/output_lock.h"
#include "io/state_fields.h"
#include "model/input_error.h"
#include "material/material_setup.h"
#include "model/validate.h"
#include "params/resolve.h"
#include "plugin/loader.h"
#include "time/applied_loads.h"
#include "time/boundary_checks.h"
#include "time/critical_step_locate.h"
#include "time/energy_check.h"
#include "time/force_gather.h"
#include "time/run_state.h"
#include "time/step_min.h"
#include "time/wall_forces.h"
#include "model/wall_ids.h"
#include "weft/plugin.h"

namespace weft {
namespace {

// Without DTMIN a run stops when its step falls below this fraction of the initial step.
constexpr double kStepCollapse = 1e-4;

std::atomic<int> g_signal{0};
extern "C" void weft_on_signal(int sig) { g_signal.store(sig); }

// One element group: one element plugin + one material + one section (one part).
struct Group {
  int64_t part_id = 0;
  std::string part_title, element_name, material_name;
  std::shared_ptr<Element> element;
  std::shared_ptr<Material> material;
  ElementTraits traits;
  MaterialInfo minfo;
  int32_t npe = 0;
  int64_t n = 0;
  std::vector<int64_t> ids;
  std::vector<int32_t> conn;
  // No per-element scratch: a kernel's scratch lives for one call (element.h), so each thread
  // lends one block's worth (Impl::compute_forces); per element it was as large as the
  // persistent state (hex8: 50 doubles).
  std::vector<double> stress, mat_state, elem_state, stable_dt, ie, hge, mass_scale, nodal_mass,
      nodal_inertia;
  std::vector<uint8_t> alive, was_alive;
  std::vector<uint8_t> inverted;  // [n] PSFAIL deleted it this cycle (erosion log reason)
  std::vector<double> scratch_thickness;  // current shell thickness for contact surfaces
  size_t force_offset = 0;  // into Impl::elem_force (doubles)
  double eroded_ie = 0, eroded_hge = 0;
  int erode_on_dt = 0;  // 1: elements whose step collapses are eroded (ERODE)
  bool erode_inverted = false;  // *CONTROL_SOLID PSFAIL: an inverted solid is eroded
};

struct Motion {
  std::vector<int32_t> nodes;
  int dof = 0, vad = 0;
  const Curve* curve = nullptr;
  double sf = 1.0, birth = 0.0, death = 1e28;
};

struct Wall {
  std::vector<int32_t> nodes;
  double p[3], n[3];
  double fric = 0.0;
};

// The first multiple of `interval` after t (output times are k x interval, as LS-DYNA's).
// An interval of 0 means "no more output until the end".
double next_output(double t, double interval) {
  if (!(interval > 0.0)) return std::numeric_limits<double>::infinity();
  double k = std::floor(t / interval * (1 + 1e-12)) + 1.0;
  return k * interval;
}

std::string fmt_g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

struct Solver::Impl {
  const Model& model;
  std::shared_ptr<const Registry> registry;
  RunOptions opt;

  // Nodal arrays (interleaved xyz), index = position in model.nodes.
  int64_t nn = 0;
  std::vector<int64_t> node_ids;
  std::unordered_map<int64_t, int32_t> node_of;
  std::vector<double> x0, x, v, v_prev, v_body, v_damp, a, f_ext, f_int, m;
  std::vector<uint8_t> fixed;         // [3n] 1 = velocity component held at zero
  std::vector<int32_t> node_alive_elems;  // alive elements touching the node
  // Rotational dofs (bending shells, ElementTraits::rotational_dofs): angular velocity
  // omega^{n-1/2} [3n], assembled internal moment [3n], lumped rotary inertia [n] (the same
  // about every axis), rotations held by SPC/RC [3n]. Rotations themselves are not integrated:
  // the elements that use them are rate forms. Empty-handed (all zero) without such elements.
  bool has_rot = false;
  std::vector<double> w, w_prev, w_damp, m_int, rot_inertia;
  std::vector<uint8_t> fixed_rot;
  std::vector<double> elem_moment;  // same layout as elem_force

  std::vector<Group> groups;
  std::vector<double> elem_force;
  // Force gather: for node i, elem_force indices (triplets start) in incidence[inc_ptr[i]..]
  // (incidence is emptied once the gather holds its copy; inc_ptr gives the counts).
  std::vector<int64_t> inc_ptr, incidence;
  ForceGather gather;  // the same sums, nodes grouped by incidence count (time/force_gather.h)

  struct Kick {
    int64_t dof;
    double impulse;
    bool wall;
    double work2 = 0.0;  // the second half, 1/2 I.v^{n+1/2} (the constrained velocity), due at n+1
  };
  std::vector<Kick> kicks, kicks_prev;  // constraint impulses of this and the last cycle
  // Contact interfaces (plugins) with the surfaces the core built for them.
  struct ContactRun {
    const ContactDef* def = nullptr;
    std::shared_ptr<Contact> contact;
    SurfaceRequest req_a, req_b;
    SurfaceData surf_a, surf_b;
    bool has_b = false;
    bool active = false;  // inside [BT, DT] last cycle: a contact (re)born searches afresh
    double resultant[3] = {0, 0, 0};
    double sliding = 0.0;  // this interface's share of the sliding energy
    SideEnergy side;       // *DATABASE_SLEOUT: the work on each surface (sleout.csv)
    // Its force of t^0, (dof, force) where non-zero: a fresh run's cycle 0 only, for
    // book_first_half_step.
    std::vector<std::pair<int64_t, double>> f0;
    SurfaceOrientation orient_a, orient_b;  // oriented types: ORIEN's reorientation of shells
    bool initial_checked = false;  // its penetrations at t = 0 were measured (once per run)
    // The plugin's factory and settings: after the IGNORE 0 moves the contact is made afresh
    // (move_initial_penetrations), so that its first bind to the moved surfaces is a first one.
    const ContactFactory* factory = nullptr;
    ContactConfig cfg;
    bool moves_nodes = false;  // its plugin did the IGNORE 0 moves (initial_moves)
  };
  std::vector<ContactRun> contacts;
  std::vector<std::string> run_warnings;  // warnings of the run itself (RunResult::warnings)
  std::vector<double> f_con;           // contact forces of this cycle [3n]
  double contact_dt = std::numeric_limits<double>::infinity();
  int64_t contact_dt_id = 0;
  bool surfaces_dirty = false;         // an element eroded: rebuild contact surfaces
  // The elements (group, index) eroded since the contact surfaces were last rebuilt: their
  // faces are still in the bound surfaces. A run state carries them (RunState::surface_pending)
  // so that a restart rebuilds the surfaces the contacts were bound to, not the current ones.
  std::vector<std::pair<int32_t, int64_t>> eroded_since_rebuild;
  // Erosion log (DIR/erosion.csv): one event per element deleted, in the order of deletion.
  // Only events are kept (no per-cycle cost); written at history outputs, so a failed run's
  // log is cut back with its other histories.
  struct ErosionEvent {
    double t = 0.0;
    int64_t cycle = 0, element = 0, part = 0;
    int32_t group = 0;
    int8_t why = 0;  // 0 material failure, 1 ERODE (step collapse), 2 PSFAIL (inverted)
    int32_t cause = 0;  // ErosionCause the material recorded in its state (0: none recorded)
    double value = 0.0;
  };
  std::vector<ErosionEvent> erosion_log;
  size_t erosion_written = 0;  // events already in erosion.csv
  bool contact_shells = false;         // some contact surface has shell segments
  // The state at the last history output (x^n, v, element stress and state, alive flags): a
  // run that fails writes this one as its final state, not the one it failed on. A failure is
  // often the end of an instability that grew over tens of cycles (a collapsing element
  // pumping energy in), so the state of the failing cycle is not a good one to leave.
  struct GoodState {
    bool valid = false;
    double t = 0.0;
    int64_t cycle = 0;
    std::vector<double> x, v, w;
    std::vector<std::vector<double>> stress, mat_state, elem_state;
    std::vector<std::vector<uint8_t>> alive;
  } good;
  void keep_good_state();
  void restore_good_state();
  static constexpr int64_t kThicknessRefresh = 10;  // cycles between shell thickness refreshes
  struct BodyLoadRun {
    int dir = 3;
    const Curve* curve = nullptr;
    double sf = 1.0;
  };
  std::vector<BodyLoadRun> body_loads;
  // *LOAD_NODE, *LOAD_SEGMENT, *LOAD_SHELL, *ELEMENT_MASS, *RIGIDWALL_GEOMETRIC (applied_loads.h).
  AppliedLoads loads;
  std::vector<AppliedLoads::WallKick> wall_kicks;
  // Tied nodes (tied contacts and tie-breaks): slave force and mass go to the masters.
  std::vector<TiedNode> tied;
  std::vector<double> tie_mass;              // [n] slave mass carried by each master node
  std::vector<double> f_tie;                 // [3n] force moved from slaves to masters
  std::vector<std::vector<std::pair<int32_t, int64_t>>> tie_elems;  // per tie: (group, element) for EPPF
  void setup_ties(Diagnostics& d, const std::vector<const ContactDef*>& defs);
  void update_tie_mass();
  void check_tie_breaks();
  std::vector<Motion> motions;
  std::vector<Wall> walls;
  WallForces wall_forces;  // per wall (planar, then geometric): rwforc.csv
  // Rigid bodies (model/rigid_body.h): *MAT_RIGID parts (MaterialInfo::rigid: no element
  // kernels, no stable step), nodal rigid bodies. Their nodes' kinetic energy and momentum are
  // the bodies', counted once (the KE sums skip nodes of the mask).
  RigidBodies rigid;
  void setup_rigid(Diagnostics& d);
  void check_rigid_use(Diagnostics& d);
  bool bc_found_ = false;  // check_boundary_conditions reported a card
  bool rigid_node(int64_t i) const { return rigid.is_rigid(i); }
  std::map<int64_t, const Curve*> curves;
  std::vector<int32_t> history_nodes;
  // *DATABASE_HISTORY_SOLID/_SHELL elements (group, element) for elout.csv, in request order.
  std::vector<std::pair<int32_t, int64_t>> history_elements;
  void setup_history_elements(Diagnostics& d);
  bool sleout = false;  // *DATABASE_SLEOUT with contacts: SideEnergy kept per interface

  double t = 0.0, dt_prev = 0.0, dt_next = 0.0, dt_initial = 0.0;
  int64_t cycle = 0;
  int64_t controlling_id = 0;
  double tssfac = 0.9, dt_ms_target = 0.0, dtmin_factor = 0.0;
  // Global step check (RunOptions::step_check): the element steps times this factor stay below
  // the critical step of the assembled model (1 unless the check found them above it).
  double step_scale = 1.0;
  double endtim = 0.0;
  double endeng = 0.0;  // *CONTROL_TERMINATION ENDENG: percent change of the energy ratio that stops the run
  double endmas = 1e8;  // ENDMAS: percent of mass added by mass scaling that stops the run
  int64_t endcyc = 0;
  double added_mass = 0.0, initial_mass = 0.0;

  Energies en;  // running accumulators (external work, rigid wall, eroded)
  Energies en_t0;  // `en` at t^0, before the first cycle books any work (write_histories)
  EnergyCheck echeck{0.0, 0.0};
  // restore_state: the next history row is the restart's own; the check takes it only if the
  // run that wrote the state would have had an output there (its next one was due,
  // RunState::next_history), else it only measures it (EnergyCheck::peek).
  bool restored_row = false;
  double restored_next_hist = 0.0;
  double next_hist = 0.0;  // time of the next history output of run() (the run state's)
  // This run's limits: the deck's *WEFT_ENERGY_CHECK, then RunOptions (the command line).
  EnergyLimits energy_limits() const;
  // Internal + hourglass + kinetic energy of each group at the last history output: a run
  // stopped by the energy check names the part whose energy grew most since then.
  std::vector<double> part_energy_prev;
  double ke_cycle = 0.0;  // kinetic energy at t^n from the last velocity update
  // Set when run() returns (time/run_state.h): the step its last velocity update was for, and
  // why a failed run's state cannot be continued.
  double pending_dt = 0.0;
  std::string not_resumable;
  // Phase wall times of run() (RunResult::timing); compute_forces adds elements and assembly.
  RunResult::Timing timing;
  void memory_use(double& per_node, double& per_element, double& good_per_element) const;
  // Solver::critical_step, with the mode located only where locate_if says so.
  CriticalStep critical_step(const CriticalStepOptions& o, const LocateIf& locate_if);

  Impl(const Model& mdl, std::shared_ptr<const Registry> reg, RunOptions o)
      : model(mdl), registry(std::move(reg)), opt(std::move(o)) {}

  void setup();
  void setup_groups(Diagnostics& d);
  void setup_boundary(Diagnostics& d);
  void setup_contacts(Diagnostics& d);
  bool surface_request(int64_t id, int typ, SurfaceRequest& r) const;
  double kinetic_energy() const;
  std::vector<ElementSource> element_sources();
  void rebuild_surfaces();
  // IGNORE 0 (weft::InitialMoves) before the first cycle of a fresh run: false with `why` where
  // a move inverted an element.
  bool initial_moves_done = false;
  bool move_initial_penetrations(RunResult& res, std::string& why);
  bool reinit_group_geometry(Group& g, std::string& why);
  struct ShellInputs {
    std::vector<double> thick, beta, sig0;
    bool any_stress = false;
  };
  ShellInputs shell_inputs(Group& g, const std::unordered_map<int64_t, const ShellElement*>& shell_by_id,
                           const std::unordered_map<int64_t, const InitialStressShell*>& init_stress);
  ElementInitBlock init_block(Group& g, ShellInputs& in, double* nodal_mass, double* nodal_inertia);
  Status contact_forces(std::string& why);
  void body_forces();
  void init_elements(Diagnostics& d);
  Status compute_forces(std::string& why);
  double pick_dt(std::string& why);
  void erode(Group& g, int64_t e, int why, double value);
  // dt_prev/2 elem_force.v (+ moments.w) of element e: the half step of its force that the
  // kernel's trapezoid books over the step just taken (ERODE bookkeeping).
  double half_step_work(const Group& g, int64_t e) const;
  std::string erosion_cause(const Group& g, int64_t e, const char* otherwise) const;
  void update_velocities(double dt_avg, bool want_ke);
  void finish_kinetic_energy();
  void apply_constraints(double dt_avg, double dt_new, double t_new);
  void book_first_half_step(const std::vector<double>& v0, const std::vector<double>& w0,
                            double dt_avg);
  Energies current_energies() const;
  std::string energy_error_report(int64_t group) const;
  // The energy check's warning (the run goes on), said once when the limit is first exceeded;
  // a restart of a run that had warned says it from the restored check.
  std::string energy_warning_report(int64_t group, bool with_source = true) const;
  std::string energy_warning_text;
  std::string energy_source(int64_t group) const;
  // scratch: [count * traits.scratch_size] for internal_forces (nullptr for the read-only calls).
  ElementBlock block_view(Group& g, int64_t start, int64_t count, double* scratch = nullptr);
};

// Bookkeeping of an element that has just died (material failure or ERODE): its energies move
// to the eroded account, its nodes lose one live element, its force slice is cleared.
void Solver::Impl::erode(Group& g, int64_t e, int why, double value) {
  surfaces_dirty = true;
  eroded_since_rebuild.emplace_back(static_cast<int32_t>(&g - groups.data()), e);
  ErosionEvent ev;
  ev.t = t;
  ev.cycle = cycle;
  ev.element = g.ids[e];
  ev.part = g.part_id;
  ev.group = static_cast<int32_t>(&g - groups.data());
  ev.why = static_cast<int8_t>(why);
  ev.value = value;
  {
    const int32_t idx = g.minfo.erosion_cause_index, ss = g.minfo.state_size;
    if (idx >= 0 && ss > 0 && static_cast<int64_t>(g.mat_state.size()) == g.n * ss)
      ev.cause = static_cast<int32_t>(g.mat_state[e * ss + idx]);
  }
  erosion_log.push_back(ev);
  g.eroded_ie += g.ie[e];
  g.eroded_hge += g.hge[e];
  g.ie[e] = g.hge[e] = 0.0;
  for (int k = 0; k < g.npe; ++k) {
    const int32_t node = g.conn[e * g.npe + k];
    if (k == 0 || node != g.conn[e * g.npe + k - 1]) node_alive_elems[node]--;
  }
  for (int k = 0; k < g.npe * 3; ++k) elem_force[g.force_offset + e * g.npe * 3 + k] = 0.0;
  if (g.traits.rotational_dofs)
    for (int k = 0; k < g.npe * 3; ++k) elem_moment[g.force_offset + e * g.npe * 3 + k] = 0.0;
}

double Solver::Impl::half_step_work(const Group& g, int64_t e) const {
  const size_t off = g.force_offset + static_cast<size_t>(e) * g.npe * 3;
  double d = 0.0;
  for (int k = 0; k < g.npe * 3; ++k) {
    const int64_t j = 3 * static_cast<int64_t>(g.conn[e * g.npe + k / 3]) + k % 3;
    d += elem_force[off + k] * v[j];
    if (g.traits.rotational_dofs && has_rot) d += elem_moment[off + k] * w[j];
  }
  return 0.5 * dt_prev * d;
}

// Why element e of g eroded, for whoever reports it: the criterion its material recorded
// (MaterialInfo::erosion_cause_index: MAT_024 FAIL, MAT_015 damage, *MAT_ADD_EROSION ...), else
// `otherwise` (the caller knows: "time step (ERODE)", "inverted (PSFAIL)", ...). The material
// state of 1-point elements is one point per element; an element with several points (the
// state lives in the element) gives `otherwise`.
std::string Solver::Impl::erosion_cause(const Group& g, int64_t e, const char* otherwise) const {
  const int32_t idx = g.minfo.erosion_cause_index, ss = g.minfo.state_size;
  if (idx >= 0 && ss > 0 && static_cast<int64_t>(g.mat_state.size()) == g.n * ss) {
    const int32_t code = static_cast<int32_t>(g.mat_state[e * ss + idx]);
    if (code > 0) return to_string(static_cast<ErosionCause>(code));
  }
  return otherwise;
}

ElementBlock Solver::Impl::block_view(Group& g, int64_t s, int64_t c, double* scratch) {
  ElementBlock b;
  b.n = static_cast<int32_t>(c);
  b.conn = g.conn.data() + s * g.npe;
  b.nodes = NodalView{static_cast<int32_t>(nn), x.data(), v.data(), x0.data(),
                      has_rot ? w.data() : nullptr};
  b.dt = dt_prev;
  b.force = elem_force.data() + g.force_offset + s * g.npe * 3;
  if (g.traits.rotational_dofs) b.moment = elem_moment.data() + g.force_offset + s * g.npe * 3;
  b.stress = g.stress.data() + s * 6;
  b.mat_state = g.mat_state.data() + s * g.minfo.state_size;
  b.elem_state = g.elem_state.data() + s * g.traits.state_size;
  b.alive = g.alive.data() + s;
  b.stable_dt = g.stable_dt.data() + s;
  b.internal_energy = g.ie.data() + s;
  b.hourglass_energy = g.hge.data() + s;
  b.scratch = scratch;
  b.mass_scale = g.mass_scale.data() + s;
  b.material = g.material.get();
  // pick_dt reads single element steps for DT2MS (mass where the step is below the target)
  // and ERODE (deletion where it collapses); without those it takes only minima, and a
  // kernel may skip the exact step of elements that cannot be the minimum (element.h).
  b.step_min_only = !(dt_ms_target > 0.0) && !(g.erode_on_dt && dtmin_factor > 0.0);
  return b;
}

void Solver::Impl::setup() {
  Diagnostics d;
  validate_model(model, *registry, d);
  d.throw_if_errors();

  nn = static_cast<int64_t>(model.nodes.size());
  node_ids.resize(nn);
  x0.resize(3 * nn);
  fixed.assign(3 * nn, 0);
  fixed_rot.assign(3 * nn, 0);
  w.assign(3 * nn, 0.0);
  m_int.assign(3 * nn, 0.0);
  rot_inertia.assign(nn, 0.0);
  for (int64_t i = 0; i < nn; ++i) {
    const Node& nd = model.nodes[i];
    node_ids[i] = nd.id;
    node_of[nd.id] = static_cast<int32_t>(i);
    for (int k = 0; k < 3; ++k) x0[3 * i + k] = nd.x[k];
    // *NODE TC: 1 x, 2 y, 3 z, 4 x+y, 5 y+z, 6 z+x, 7 all.
    static const uint8_t tc_mask[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                          {1, 1, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 1}};
    const int tc = std::clamp(nd.tc, 0, 7);
    for (int k = 0; k < 3; ++k) fixed[3 * i + k] |= tc_mask[tc][k];
    // *NODE RC: the same codes for the rotations (acts where elements have rotational dofs).
    const int rc = std::clamp(nd.rc, 0, 7);
    for (int k = 0; k < 3; ++k) fixed_rot[3 * i + k] |= tc_mask[rc][k];
  }
  x = x0;
  v.assign(3 * nn, 0.0);
  a.assign(3 * nn, 0.0);
  f_ext.assign(3 * nn, 0.0);
  f_int.assign(3 * nn, 0.0);
  f_con.assign(3 * nn, 0.0);
  m.assign(nn, 0.0);
  for (const auto& c : model.curves) curves[c.id] = &c;

  tssfac = model.timestep.tssfac > 0 ? model.timestep.tssfac : 0.9;
  endtim = model.termination.endtim;
  endeng = model.termination.endeng;
  endmas = model.termination.endmas;
  endcyc = model.termination.endcyc;
  dtmin_factor = model.termination.dtmin;
  if (model.timestep.dt2ms < 0) dt_ms_target = tssfac * std::fabs(model.timestep.dt2ms);

  // The stages skip what failed and go on, so that every setup error (an element inverted in
  // the initial geometry, an untieable node, a contact plugin's refusal) comes in one report.
  loads.setup(model, node_of, curves, x0, d);
  setup_groups(d);
  for (size_t gi = 0; gi < groups.size(); ++gi)  // a pressure face loses its load with its elements
    loads.bind_face_owners(static_cast<int32_t>(gi), groups[gi].traits.is_shell, groups[gi].npe,
                           groups[gi].conn.data(), groups[gi].n, groups[gi].ids.data());
  init_elements(d);
  setup_rigid(d);
  setup_boundary(d);
  setup_contacts(d);
  // SPC / motion conflicts, displacements not 0 at birth, BCs on rigid nodes (boundary_checks.h).
  const size_t bc_errors = d.errors().size();
  check_boundary_conditions({model, node_of, curves, [this](int32_t i) { return rigid.body_of(i); },
                             [this](int32_t b) { return rigid.body_name(b); }}, d);
  bc_found_ = d.errors().size() > bc_errors;
  check_rigid_use(d);
  d.throw_if_errors();
  // Energy at t = 0: the kinetic energy of the initial velocities (internal energy is counted
  // from the initial state, as LS-DYNA does).
  en.initial_total = kinetic_energy();
  // The model's own energy floor for the energy check (see time/energy_check.h).
  double floor = 0.0;
  for (const auto& g : groups) {
    if (!(g.minfo.density > 0.0)) continue;
    double mass = 0.0;
    for (double mm : g.nodal_mass) mass += mm;
    floor += 0.5e-12 * mass * g.minfo.youngs / g.minfo.density;
  }
  echeck = EnergyCheck(floor, energy_limits());
}

EnergyLimits Solver::Impl::energy_limits() const {
  EnergyLimits l;
  if (model.energy_check.given) l = {model.energy_check.stop, model.energy_check.warn, model.energy_check.growth};
  if (opt.energy_error_limit) l.stop = *opt.energy_error_limit;
  if (opt.energy_warning_limit) l.warn = *opt.energy_warning_limit;
  if (opt.energy_growth_limit) l.growth = *opt.energy_growth_limit;
  return l;
}

void Solver::Impl::setup_groups(Diagnostics& d) {
  std::map<int64_t, const Part*> parts;
  for (const auto& p : model.parts) parts[p.id] = &p;
  std::map<int64_t, const Section*> sections;
  for (const auto& s : model.sections) sections[s.id] = &s;
  std::map<int64_t, const MaterialCard*> mats;
  for (const auto& mc : model.materials) mats[mc.id] = &mc;
  std::map<int64_t, const Hourglass*> hgs;
  for (const auto& h : model.hourglasses) hgs[h.id] = &h;

  // Elements of each part, in deck order.
  std::map<int64_t, std::vector<const ShellElement*>> shells_of;
  std::map<int64_t, std::vector<const SolidElement*>> solids_of;
  for (const auto& e : model.shells) shells_of[e.pid].push_back(&e);
  for (const auto& e : model.solids) solids_of[e.pid].push_back(&e);

  // One law instance per (MID, EOSID): two parts may give one *MAT card different EOS.
  std::map<std::pair<int64_t, int64_t>, std::shared_ptr<Material>> material_instances;
  const int erode = model.timestep.erode;

  for (const auto& p : model.parts) {
    const bool has_shell = shells_of.count(p.id) != 0, has_solid = solids_of.count(p.id) != 0;
    if (!has_shell && !has_solid) continue;
    const Section* sec = sections.at(p.secid);
    const MaterialCard* mc = mats.at(p.mid);
    const ElementFactory* ef = registry->element_for(
        sec->keyword, static_cast<int32_t>(sec->fields.get_or("ELFORM", 1)), &sec->fields);
    const MaterialFactory* mf = registry->find_material(mc->plugin);
    const std::string ent = std::to_string(p.id) + (p.title.empty() ? "" : " '" + p.title + "'");
    if (!ef || !mf) {
      d.error(p.loc, ent, !ef ? "no element plugin for its section" : "no material plugin");
      continue;
    }
    if ((has_shell && sec->kind != SectionKind::shell) ||
        (has_solid && sec->kind != SectionKind::solid)) {
      d.error(p.loc, ent, "elements do not match section " + std::to_string(sec->id) + " (" +
                              sec->keyword + ")");
      continue;
    }
    std::vector<std::string> errs;
    Params mp = resolve_params(mf->spec, mc->fields, mf->check, errs);
    if (!errs.empty()) continue;  // validate_model already reported them with file:line
    auto& mat = material_instances[{mc->id, p.eosid}];
    if (!mat) {
      try {
        mat = build_material(model, *mf, *mc, mp, p.eosid);  // curves, EOS, *MAT_ADD_EROSION
      } catch (const std::exception& e) {
        d.error(mc->loc, std::to_string(mc->id), e.what());
        continue;
      }
    }

    ElementConfig cfg;
    for (const auto& [k, val] : sec->fields.all()) cfg.section.set(k, val);
    for (const auto& def : ef->spec.defs())
      if (!cfg.section.has(def.name)) cfg.section.set(def.name, def.fallback);
    // *CONTROL_SHELL INTGRD reaches the shell plugins as a section value.
    if (sec->kind == SectionKind::shell) {
      cfg.section.set("INTGRD", model.control_shell_intgrd);
      cfg.section.set("ISTUPD", model.control_shell_istupd);
    }
    // Hourglass: *HOURGLASS of the part, else *CONTROL_HOURGLASS defaults (LS-DYNA defaults).
    cfg.hourglass.set("IHQ", model.control_hourglass_ihq);
    cfg.hourglass.set("QM", model.control_hourglass_qh);
    cfg.hourglass.set("IBQ", 0);
    cfg.hourglass.set("Q1", 1.5);
    cfg.hourglass.set("Q2", 0.06);
    cfg.hourglass.set("QB", model.control_hourglass_qh);
    cfg.hourglass.set("QW", model.control_hourglass_qh);
    if (p.hgid != 0 && hgs.count(p.hgid)) {
      for (const auto& [k, val] : hgs.at(p.hgid)->fields.all()) cfg.hourglass.set(k, val);
      if (cfg.hourglass.get("IHQ") == 0) cfg.hourglass.set("IHQ", model.control_hourglass_ihq);
    }
    cfg.material = mat->info();
    auto eerrs = ef->check ? ef->check(cfg) : std::vector<std::string>{};
    if (!eerrs.empty()) {
      for (const auto& e : eerrs) d.error(sec->loc, std::to_string(sec->id), e);
      continue;
    }
    const bool shell_mode = sec->kind == SectionKind::shell;
    if (!mat->supports(shell_mode ? StressMode::plane_stress : StressMode::solid)) {
      d.error(mc->loc, std::to_string(mc->id),
              "material " + mf->name + " cannot be used with " + sec->keyword);
      continue;
    }

    Group g;
    g.part_id = p.id;
    g.part_title = p.title;
    g.element_name = ef->name;
    g.material_name = mf->name;
    g.element = ef->create(cfg);
    g.material = mat;
    g.traits = g.element->traits();
    g.minfo = cfg.material;
    g.npe = g.traits.nodes_per_element;
    g.erode_on_dt = shell_mode ? (erode == 10 || erode == 11) : (erode == 1 || erode == 11);
    if (!shell_mode && model.control_solid.psfail != 0)
      for (const auto& ps : model.part_sets)
        if (ps.id == model.control_solid.psfail &&
            std::find(ps.parts.begin(), ps.parts.end(), p.id) != ps.parts.end())
          g.erode_inverted = true;
    auto add_conn = [&](const int64_t* ids, int count, int64_t eid, const std::string& file,
                        int line) {
      for (int k = 0; k < g.npe; ++k) {
        const int64_t nid = ids[std::min(k, count - 1)];
        auto it = node_of.find(nid);
        if (it == node_of.end()) {
          d.error(file + ":" + std::to_string(line) + ": element " + std::to_string(eid) +
                  ": node " + std::to_string(nid) + " does not exist");
          g.conn.push_back(0);
        } else {
          g.conn.push_back(it->second);
        }
      }
    };
    if (has_shell)
      for (const auto* e : shells_of[p.id]) {
        g.ids.push_back(e->id);
        add_conn(e->n.data(), 4, e->id, e->file, e->line);
      }
    if (has_solid)
      for (const auto* e : solids_of[p.id]) {
        g.ids.push_back(e->id);
        add_conn(e->n.data(), 8, e->id, e->file, e->line);
      }
    g.n = static_cast<int64_t>(g.ids.size());
    groups.push_back(std::move(g));
  }
}

// A group's shell inputs to its element init: thickness per node and beta from the shell cards,
// the initial stress of *INITIAL_STRESS_SHELL (its eps_p into the material state). Made for the
// setup's init and again for the IGNORE 0 re-init on moved geometry, where writing eps_p again
// changes nothing: no cycle has run between the two.
Solver::Impl::ShellInputs Solver::Impl::shell_inputs(
    Group& g, const std::unordered_map<int64_t, const ShellElement*>& shell_by_id,
    const std::unordered_map<int64_t, const InitialStressShell*>& init_stress) {
  const int64_t n = g.n;
  ShellInputs in;
  in.thick.assign(n * 4, 0.0);
  in.beta.assign(n, 0.0);
  if (!g.traits.is_shell) return in;
  in.sig0.assign(n * 6, 0.0);
  for (int64_t e = 0; e < n; ++e) {
    const ShellElement* se = shell_by_id.at(g.ids[e]);
    for (int k = 0; k < 4; ++k) in.thick[4 * e + k] = se->thickness[k];
    in.beta[e] = se->beta;
    auto it = init_stress.find(g.ids[e]);
    if (it != init_stress.end()) {
      in.any_stress = true;
      for (int k = 0; k < 6; ++k) in.sig0[6 * e + k] = it->second->sigma[k];
      if (g.minfo.eps_p_index >= 0) g.mat_state[e * g.minfo.state_size + g.minfo.eps_p_index] = it->second->eps_p;
    }
  }
  return in;
}

// The init block of a group on the reference geometry x0; the nodal masses (and inertias of
// rotational elements) go where the caller says.
ElementInitBlock Solver::Impl::init_block(Group& g, ShellInputs& in, double* nodal_mass, double* nodal_inertia) {
  ElementInitBlock b;
  b.n = static_cast<int32_t>(g.n);
  b.conn = g.conn.data();
  b.x0 = x0.data();
  b.thickness = in.thick.data();
  b.beta = in.beta.data();
  b.initial_stress = in.any_stress ? in.sig0.data() : nullptr;
  b.stress = g.stress.data();
  b.elem_state = g.elem_state.data();
  b.nodal_mass = nodal_mass;
  b.nodal_inertia = g.traits.rotational_dofs ? nodal_inertia : nullptr;
  b.stable_dt = g.stable_dt.data();
  b.material = g.material.get();
  return b;
}

void Solver::Impl::init_elements(Diagnostics& d) {
  std::unordered_map<int64_t, const ShellElement*> shell_by_id;
  for (const auto& e : model.shells) shell_by_id[e.id] = &e;
  std::unordered_map<int64_t, const InitialStressShell*> init_stress;
  for (const auto& s : model.initial_stress_shell) init_stress[s.eid] = &s;

  size_t force_size = 0;
  node_alive_elems.assign(nn, 0);
  for (auto& g : groups) {
    const int64_t n = g.n;
    g.stress.assign(n * 6, 0.0);
    g.mat_state.assign(n * g.minfo.state_size, 0.0);
    g.elem_state.assign(n * g.traits.state_size, 0.0);
    g.stable_dt.assign(n, 0.0);
    g.ie.assign(n, 0.0);
    g.hge.assign(n, 0.0);
    g.mass_scale.assign(n, 1.0);
    g.nodal_mass.assign(n * g.npe, 0.0);
    if (g.traits.rotational_dofs) {
      g.nodal_inertia.assign(n * g.npe, 0.0);
      has_rot = true;
    }
    g.alive.assign(n, 1);
    g.inverted.assign(n, 0);
    g.force_offset = force_size;
    force_size += static_cast<size_t>(n) * g.npe * 3;
    g.material->init_state(static_cast<int32_t>(n), g.mat_state.data());

    ShellInputs in = shell_inputs(g, shell_by_id, init_stress);
    ElementInitBlock b = init_block(g, in, g.nodal_mass.data(), g.nodal_inertia.data());
    const Status st = g.element->init(b);
    if (st != Status::ok) {
      const int64_t eid = b.bad_index >= 0 ? g.ids[b.bad_index] : 0;
      const std::string what = std::to_string(eid) + " (part " + std::to_string(g.part_id) + ")";
      std::string why = std::string(to_string(st)) + " in the initial geometry";
      if (g.traits.is_shell && st == Status::failed)  // the shells fail init for this alone
        why = "no thickness: the section's T1 is 0 and *ELEMENT_SHELL_THICKNESS gives none on every node";
      // Name the element's card, as every other input error does.
      SourceLoc at;
      if (g.traits.is_shell) {
        if (auto it = shell_by_id.find(eid); it != shell_by_id.end())
          at = SourceLoc{it->second->file, it->second->line, "*ELEMENT_SHELL"};
      } else {
        for (const auto& se : model.solids)
          if (se.id == eid) { at = SourceLoc{se.file, se.line, "*ELEMENT_SOLID"}; break; }
      }
      if (at.line > 0) d.error(at, what, why);
      else d.error("element " + what + ": " + why);
      continue;
    }
    for (int64_t e = 0; e < n; ++e)
      for (int k = 0; k < g.npe; ++k) {
        const int32_t node = g.conn[e * g.npe + k];
        m[node] += g.nodal_mass[e * g.npe + k];
        if (g.traits.rotational_dofs) rot_inertia[node] += g.nodal_inertia[e * g.npe + k];
        if (k == 0 || node != g.conn[e * g.npe + k - 1]) node_alive_elems[node]++;
      }
  }
  elem_force.assign(force_size, 0.0);
  if (has_rot) elem_moment.assign(force_size, 0.0);
  // Nodes of no rotational element (solids, membranes) have no rotary inertia: their rotations
  // are not dofs.
  for (int64_t i = 0; i < nn; ++i)
    if (!(rot_inertia[i] > 0.0)) fixed_rot[3 * i] = fixed_rot[3 * i + 1] = fixed_rot[3 * i + 2] = 1;

  // Incidence lists in a fixed order (group, element, local node): the gather sums in this
  // order whatever the thread count, so results are bitwise reproducible.
  std::vector<int64_t> count(nn + 1, 0);
  for (const auto& g : groups)
    for (int64_t i = 0; i < g.n * g.npe; ++i) count[g.conn[i] + 1]++;
  inc_ptr.assign(nn + 1, 0);
  for (int64_t i = 0; i < nn; ++i) inc_ptr[i + 1] = inc_ptr[i] + count[i + 1];
  incidence.assign(inc_ptr[nn], 0);
  std::vector<int64_t> fill(inc_ptr.begin(), inc_ptr.end() - 1);
  for (const auto& g : groups)
    for (int64_t i = 0; i < g.n * g.npe; ++i)
      incidence[fill[g.conn[i]]++] = static_cast<int64_t>(g.force_offset) + 3 * i;
  gather.build(inc_ptr, incidence, nn, force_size);
  // The gather holds the lists in its own order; nothing else reads them.
  std::vector<int64_t>().swap(incidence);

  loads.add_mass(m);  // *ELEMENT_MASS, before massless nodes are held
  // Nodes with no element (free masses) need a mass to move; LS-DYNA refuses massless nodes
  // that are used, weft gives unused ones no mass and holds them.
  for (int64_t i = 0; i < nn; ++i)
    if (m[i] <= 0.0) fixed[3 * i] = fixed[3 * i + 1] = fixed[3 * i + 2] = 1;
  initial_mass = 0.0;
  for (double mi : m) initial_mass += mi;
}

void Solver::Impl::setup_boundary(Diagnostics& d) {
  std::map<int64_t, const NodeSet*> nsets;
  for (const auto& s : model.node_sets) nsets[s.id] = &s;
  std::map<int64_t, const PartSet*> psets;
  for (const auto& s : model.part_sets) psets[s.id] = &s;
  auto nodes_of_set = [&](int64_t sid, const SourceLoc& loc) {
    std::vector<int32_t> out;
    auto it = nsets.find(sid);
    if (it == nsets.end()) {
      d.error(loc, "", "node set " + std::to_string(sid) + " does not exist");
      return out;
    }
    for (int64_t nid : it->second->nodes) {
      auto jt = node_of.find(nid);
      if (jt != node_of.end()) out.push_back(jt->second);
    }
    return out;
  };
  auto nodes_of_parts = [&](const std::vector<int64_t>& pids) {
    std::vector<uint8_t> mark(nn, 0);
    for (const auto& g : groups)
      if (std::find(pids.begin(), pids.end(), g.part_id) != pids.end())
        for (int32_t c : g.conn) mark[c] = 1;
    std::vector<int32_t> out;
    for (int64_t i = 0; i < nn; ++i)
      if (mark[i]) out.push_back(static_cast<int32_t>(i));
    return out;
  };
  auto one_node = [&](int64_t nid, const SourceLoc& loc) {
    std::vector<int32_t> out;
    auto it = node_of.find(nid);
    if (it == node_of.end())
      d.error(loc, "", "node " + std::to_string(nid) + " does not exist");
    else
      out.push_back(it->second);
    return out;
  };

  for (const auto& s : model.spcs) {
    if (s.cid != 0) d.error(s.loc, "", "CID = " + std::to_string(s.cid) + " not implemented");
    auto ns = s.is_set ? nodes_of_set(s.target, s.loc) : one_node(s.target, s.loc);
    for (int32_t i : ns)
      for (int k = 0; k < 3; ++k) {
        if (s.dof[k]) fixed[3 * i + k] = 1;
        if (s.dof[3 + k]) fixed_rot[3 * i + k] = 1;  // DOFRX..DOFRZ
      }
  }
  for (const auto& pm : model.motions) {
    Motion mo;
    mo.nodes = pm.is_set ? nodes_of_set(pm.target, pm.loc) : one_node(pm.target, pm.loc);
    mo.dof = pm.dof;
    mo.vad = pm.vad;
    mo.sf = pm.sf;
    mo.birth = pm.birth;
    mo.death = pm.death > 0 ? pm.death : 1e28;
    auto it = curves.find(pm.lcid);
    if (it == curves.end()) {
      d.error(pm.loc, "", "LCID = " + std::to_string(pm.lcid) + ": curve does not exist");
      continue;
    }
    mo.curve = it->second;
    motions.push_back(std::move(mo));
  }
  for (const auto& rw : model.rigid_walls) {
    Wall w;
    if (rw.nsid == 0) {
      for (int64_t i = 0; i < nn; ++i) w.nodes.push_back(static_cast<int32_t>(i));
    } else {
      w.nodes = nodes_of_set(rw.nsid, rw.loc);
    }
    if (rw.nsidex != 0) {
      auto ex = nodes_of_set(rw.nsidex, rw.loc);
      std::sort(ex.begin(), ex.end());
      std::erase_if(w.nodes, [&](int32_t i) { return std::binary_search(ex.begin(), ex.end(), i); });
    }
    double len = 0.0;
    for (int k = 0; k < 3; ++k) {
      w.p[k] = rw.tail[k];
      w.n[k] = rw.head[k] - rw.tail[k];
      len += w.n[k] * w.n[k];
    }
    len = std::sqrt(len);
    if (len <= 0.0) {
      d.error(rw.loc, "", "XH YH ZH equals XT YT ZT: the wall normal is undefined");
      continue;
    }
    for (double& c : w.n) c /= len;
    w.fric = rw.fric;
    walls.push_back(std::move(w));
  }
  // Initial velocities: *INITIAL_VELOCITY first, then *INITIAL_VELOCITY_GENERATION (LS-DYNA
  // applies generation last, so it overrides).
  for (const auto& iv : model.initial_velocities) {
    std::vector<int32_t> ns;
    using T = InitialVelocity::Target;
    switch (iv.target) {
      case T::all_nodes:
        for (int64_t i = 0; i < nn; ++i) ns.push_back(static_cast<int32_t>(i));
        break;
      case T::node_set: ns = nodes_of_set(iv.id, iv.loc); break;
      case T::node: ns = one_node(iv.id, iv.loc); break;
      case T::part: ns = nodes_of_parts({iv.id}); break;
      case T::part_set: {
        auto it = psets.find(iv.id);
        if (it == psets.end())
          d.error(iv.loc, "", "part set " + std::to_string(iv.id) + " does not exist");
        else
          ns = nodes_of_parts(it->second->parts);
        break;
      }
    }
    double ax[3] = {iv.axis[0], iv.axis[1], iv.axis[2]};
    const double al = std::sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
    for (int32_t i : ns) {
      double vi[3] = {iv.v[0], iv.v[1], iv.v[2]};
      if (iv.omega != 0.0 && al > 0.0) {
        double r[3], w[3];
        for (int k = 0; k < 3; ++k) {
          r[k] = x0[3 * i + k] - iv.center[k];
          w[k] = iv.omega * ax[k] / al;
        }
        vi[0] += w[1] * r[2] - w[2] * r[1];
        vi[1] += w[2] * r[0] - w[0] * r[2];
        vi[2] += w[0] * r[1] - w[1] * r[0];
      }
      for (int k = 0; k < 3; ++k) v[3 * i + k] = vi[k];
      // A rigid spin turns the shell normals too: nodes with rotational dofs get the angular
      // velocity (without it the fibres would lag and bend at the first cycle).
      if (iv.omega != 0.0 && al > 0.0 && rot_inertia[i] > 0.0)
        for (int k = 0; k < 3; ++k) w[3 * i + k] = iv.omega * ax[k] / al;
      // *INITIAL_VELOCITY_NODE VXR..VZR: only nodes with rotational dofs can take them.
      if (iv.w[0] != 0.0 || iv.w[1] != 0.0 || iv.w[2] != 0.0) {
        if (rot_inertia[i] > 0.0)
          for (int k = 0; k < 3; ++k) w[3 * i + k] = iv.w[k];
        else
          d.error(iv.loc, std::to_string(iv.id),
                  "VXR VYR VZR: node " + std::to_string(iv.id) +
                      " has no rotational dofs (only nodes of bending shells, shell_bt, have)");
      }
    }
  }
  for (int64_t i = 0; i < 3 * nn; ++i) {
    if (fixed[i]) v[i] = 0.0;
    if (fixed_rot[i]) w[i] = 0.0;
  }
  {
    // *DATABASE_HISTORY_NODE nodes, then the members of each *DATABASE_HISTORY_NODE_SET set,
    // each node once (nodout.csv has one column group per node).
    std::unordered_set<int64_t> seen;
    auto add = [&](int64_t nid, const char* kw) {
      if (!seen.insert(nid).second) return;
      auto it = node_of.find(nid);
      if (it == node_of.end())
        d.error(std::string(kw) + ": node " + std::to_string(nid) + " does not exist");
      else
        history_nodes.push_back(it->second);
    };
    for (int64_t nid : model.output.history_nodes) add(nid, "*DATABASE_HISTORY_NODE");
    for (int64_t sid : model.output.history_node_sets) {
      const NodeSet* set = nullptr;
      for (const auto& ns : model.node_sets)
        if (ns.id == sid) set = &ns;
      if (!set) {
        d.error("*DATABASE_HISTORY_NODE_SET: node set " + std::to_string(sid) + " does not exist");
        continue;
      }
      for (int64_t nid : set->nodes) add(nid, "*DATABASE_HISTORY_NODE_SET");
    }
  }
  if (endtim <= 0.0 && endcyc <= 0) {
    // Name the card, or the deck that lacks it (a fuzzed include read as a main deck said
    // nothing about where).
    const std::string where = model.termination.loc.line > 0 ? model.termination.loc.str()
                              : !model.deck.empty()           ? model.deck
                                                              : std::string("the deck");
    d.error(where + ": *CONTROL_TERMINATION: ENDTIM or ENDCYC must be given (the run would never end)");
  }
}

// Rigid bodies from the groups of rigid materials and the rigid-body keywords. Before
// setup_boundary: massless extra nodes must not be held as unused nodes are.
void Solver::Impl::setup_rigid(Diagnostics& d) {
  std::map<int64_t, const Part*> parts;
  for (const auto& p : model.parts) parts[p.id] = &p;
  std::map<int64_t, const MaterialCard*> mats;
  for (const auto& mc : model.materials) mats[mc.id] = &mc;
  std::vector<RigidPartSource> src;
  for (const auto& g : groups) {
    if (!g.minfo.rigid) continue;
    RigidPartSource r;
    r.part_id = g.part_id;
    r.title = g.part_title;
    r.nodes.assign(g.conn.begin(), g.conn.end());
    const Part* p = parts.at(g.part_id);
    const MaterialCard* mc = mats.at(p->mid);
    r.loc = p->loc;
    r.mat_loc = mc->loc;
    r.constraint = rigid_constraint_of(model, *mc, d);  // model/rigid_constraints.cpp
    if (mc->fields.get_or("CMO", 0.0) == 0.0 &&
        (mc->fields.get_or("CON1", 0.0) != 0.0 || mc->fields.get_or("CON2", 0.0) != 0.0))
      std::fprintf(stderr, "weft: warning: %s: *MAT_RIGID %lld: CON1/CON2 are ignored with CMO = 0 "
                   "(as LS-DYNA); set CMO = 1 to apply them\n", mc->loc.str().c_str(),
                   static_cast<long long>(mc->id));
    src.push_back(std::move(r));
  }
  if (src.empty() && model.rigid.inertia.empty() && model.rigid.nodal.empty() &&
      model.rigid.merges.empty() && model.rigid.motions.empty() &&
      model.rigid.extra.empty())
    return;
  rigid.setup(model, src, node_of, x0, m, d);
  rigid.setup_motions(model, curves, d);  // *BOUNDARY_PRESCRIBED_MOTION_RIGID
  for (int64_t i = 0; i < nn; ++i)
    if (rigid_node(i) && !(m[i] > 0.0)) fixed[3 * i] = fixed[3 * i + 1] = fixed[3 * i + 2] = 0;
}

// What does not act on rigid nodes is refused (it would break the body or be ignored), then the
// bodies take their initial velocity from the nodes' (setup_boundary has set them).
void Solver::Impl::check_rigid_use(Diagnostics& d) {
  if (rigid.empty()) return;
  auto body = [&](int64_t i) {
    return "node " + std::to_string(node_ids[i]) + " of rigid body " +
           std::to_string(rigid.body_id(rigid.body_of(i)));
  };
  for (int64_t i = 0; i < nn && !bc_found_; ++i)  // named by check_boundary_conditions if it was a card
    if (rigid_node(i) && (fixed[3 * i] || fixed[3 * i + 1] || fixed[3 * i + 2])) {
      d.error(body(i) + ": held by *BOUNDARY_SPC or *NODE TC; a rigid body is constrained by "
              "*MAT_RIGID CMO = 1 with CON1/CON2 (constraints on its nodes are not implemented)");
      break;
    }
  // Prescribed motions of rigid nodes: check_boundary_conditions.
  for (size_t k = 0; k < walls.size(); ++k)
    for (int32_t i : walls[k].nodes)
      if (rigid_node(i)) {
        d.error(model.rigid_walls[k].loc, rigid_wall_name(model, k), body(i) + ": a stonewall acting on rigid-body "
                "nodes is not implemented (give the wall NSID/NSIDEX without them)");
        break;
      }
  if (const int32_t i = loads.find_wall_node([&](int32_t j) { return rigid_node(j); }); i >= 0)
    d.error("*RIGIDWALL_GEOMETRIC: " + body(i) + ": a stonewall acting on rigid-body nodes is not "
            "implemented (give the wall NSID/NSIDEX without them)");
  for (const auto& t : tied) {
    bool hit = rigid_node(t.slave);
    for (int c = 0; c < t.n_masters; ++c) hit = hit || rigid_node(t.master[c]);
    if (hit) {
      d.error("tied contact or *CONSTRAINED_TIE-BREAK: slave node " + std::to_string(node_ids[t.slave]) +
              " or its masters belong to a rigid body: ties with rigid bodies are not implemented");
      break;
    }
  }
  if (model.damping.given)
    d.error(model.damping.loc, "", "*DAMPING_GLOBAL with rigid bodies is not implemented");
  if (!body_loads.empty() && !model.rigid.inertia.empty())
    d.error(model.body_loads.front().loc, "",
            "*LOAD_BODY acts through the nodal masses; with *PART_INERTIA (TM, XC..ZC replace "
            "them) that would not be the body's weight: not implemented");
  rigid.init_velocity(x0, v, has_rot ? w.data() : nullptr, rot_inertia, node_ids, d);
}

Status Solver::Impl::compute_forces(std::string& why) {
  // Element kernels, block-parallel. Each block writes only its own slice.
  const auto t_kernels = std::chrono::steady_clock::now();
  Status worst = Status::ok;
  int64_t bad_group = -1, bad_elem = -1;
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    Group& g = groups[gi];
    g.was_alive = g.alive;
    if (g.minfo.rigid) continue;  // moved by its rigid body: no element forces
    const int64_t bs = opt.block_size;
    const int64_t nblocks = (g.n + bs - 1) / bs;
#pragma omp parallel for schedule(static)
    for (int64_t blk = 0; blk < nblocks; ++blk) {
      const int64_t s = blk * bs, c = std::min(bs, g.n - s);
      // This thread's block scratch, grown once (kernels write it before they read it).
      thread_local std::vector<double> scratch;
      const size_t need = static_cast<size_t>(c) * g.traits.scratch_size;
      if (scratch.size() < need) scratch.assign(need, 0.0);
      ElementBlock b = block_view(g, s, c, scratch.data());
      Status st = g.element->internal_forces(b);
      // PSFAIL: delete the inverted element and run the block again. Element kernels report an
      // inversion before they change any persistent array of the block (SDK contract, element.h),
      // so the second pass sees the block as the first did, less that element.
      while (st == Status::inverted && g.erode_inverted && b.bad_index >= 0 &&
             g.alive[s + b.bad_index]) {
        g.alive[s + b.bad_index] = 0;
        g.inverted[s + b.bad_index] = 1;
        b = block_view(g, s, c, scratch.data());
        st = g.element->internal_forces(b);
      }
      if (st != Status::ok) {
#pragma omp critical(weft_force_status)
        {
          // Keep the lowest element index so the message does not depend on thread timing.
          const int64_t e = s + std::max(0, b.bad_index);
          if (worst == Status::ok || (static_cast<int64_t>(gi) == bad_group && e < bad_elem) ||
              static_cast<int64_t>(gi) < bad_group) {
            worst = st;
            bad_group = static_cast<int64_t>(gi);
            bad_elem = e;
          }
        }
      }
    }
  }
  if (worst != Status::ok) {
    const Group& g = groups[bad_group];
    why = "element " + std::to_string(g.ids[bad_elem]) + " (part " + std::to_string(g.part_id) +
          ", " + g.element_name + "): " + to_string(worst);
    return worst;
  }
  const auto t_assembly = std::chrono::steady_clock::now();
  timing.elements += std::chrono::duration<double>(t_assembly - t_kernels).count();
  // Erosion bookkeeping (material failure): energy moves to the eroded account. A group whose
  // alive flags this cycle left as they were (one memcmp, the common case) is skipped whole.
  for (auto& g : groups)
    for (int64_t e = g.n == 0 || std::memcmp(g.was_alive.data(), g.alive.data(), g.n) == 0 ? g.n : 0;
         e < g.n; ++e)
      if (g.was_alive[e] && !g.alive[e]) {
        if (g.inverted[e]) {
          g.inverted[e] = 0;  // a restored state may bring the element back
          erode(g, e, 2, 0.0);
        } else {
          // The value of the variable the law's criterion is on, as the law left it.
          const int32_t k = g.minfo.failure_state_index;
          const double val = k >= 0 && k < g.minfo.state_size
                                 ? g.mat_state[e * g.minfo.state_size + k]
                                 : std::numeric_limits<double>::quiet_NaN();
          erode(g, e, 0, val);
        }
      }
  // Gather per node in a fixed order (race-free, thread-count independent).
  gather.sum(elem_force.data(), f_int.data());
  if (has_rot) gather.sum(elem_moment.data(), m_int.data());
  timing.assembly +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_assembly).count();
  return Status::ok;
}

// Next step: TSSFAC x min element step, with selective mass scaling and step-collapse erosion.
double Solver::Impl::pick_dt(std::string& why) {
  double dmin = std::numeric_limits<double>::infinity();
  int64_t who = 0;
  for (auto& g : groups) {
    if (g.minfo.rigid) continue;  // rigid elements set no step (as LS-DYNA)
    if (!(dt_ms_target > 0.0) && !(g.erode_on_dt && dtmin_factor > 0.0 && dt_initial > 0.0)) {
      // Nothing below can change an element: the same pair by one read-only pass.
      const StepMin gm = group_step_min(g.stable_dt.data(), g.mass_scale.data(), g.alive.data(),
                                        g.ids.data(), step_scale, g.n);
      if (gm.dt < dmin) {
        dmin = gm.dt;
        who = gm.id;
      } else if (gm.dt == dmin && gm.id < who) {
        who = gm.id;
      }
      continue;
    }
    for (int64_t e = 0; e < g.n; ++e) {
      if (!g.alive[e]) continue;
      // step_scale < 1 where the global check found the element steps above the critical step.
      // sqrt(1) = 1 exactly: the root only where mass was added (the same bits, no call).
      const double ms = g.mass_scale[e];
      double de = g.stable_dt[e] * (ms == 1.0 ? 1.0 : std::sqrt(ms)) * step_scale;
      if (dt_ms_target > 0.0 && tssfac * de < dt_ms_target && g.stable_dt[e] > 0.0) {
        // DT2MS < 0: add mass to this element so that TSSFAC*dt_e reaches the target
        // (dt scales with sqrt(mass)); the mass goes to its nodes in the lumped proportions.
        const double need = std::pow(dt_ms_target / (tssfac * step_scale * g.stable_dt[e]), 2);
        const double extra = need - g.mass_scale[e];
        for (int k = 0; k < g.npe; ++k) {
          const double dm = g.nodal_mass[e * g.npe + k] * extra;
          const int32_t node = g.conn[e * g.npe + k];
          if (cycle > 0 && dm > 0.0) {
            // Added during the run: the node keeps its momentum (so total momentum is
            // conserved); the kinetic energy it gives up is booked as mass-scaling energy.
            const double keep = m[node] / (m[node] + dm);
            for (int c = 0; c < 3; ++c) {
              double& vc = v[3 * node + c];
              en.mass_scaling += 0.5 * m[node] * vc * vc * (1.0 - keep);
              vc *= keep;
            }
          }
          m[node] += dm;
          added_mass += dm;
          if (g.traits.rotational_dofs) {
            // The rotary inertia scales with the mass (the element's rotational step scales
            // with it the same way); angular momentum kept as above.
            const double di = g.nodal_inertia[e * g.npe + k] * extra;
            if (cycle > 0 && di > 0.0) {
              const double keep = rot_inertia[node] / (rot_inertia[node] + di);
              for (int c = 0; c < 3; ++c) {
                double& wc = w[3 * node + c];
                en.mass_scaling += 0.5 * rot_inertia[node] * wc * wc * (1.0 - keep);
                wc *= keep;
              }
            }
            rot_inertia[node] += di;
          }
        }
        g.mass_scale[e] = need;
        de = g.stable_dt[e] * std::sqrt(need) * step_scale;
      }
      if (g.erode_on_dt && dtmin_factor > 0.0 && dt_initial > 0.0 &&
          tssfac * de < dtmin_factor * dt_initial) {
        // ERODE: delete elements whose step collapses instead of stopping the run. Its force
        // is already in the assembled sums: take it out again.
        g.alive[e] = 0;
        // Its kernel booked this cycle's force f^n over (x^n - x^{n-1})/2 (the trapezoid's
        // new half), but f^n never acts: take that half, dt/2 f^n.v^{n-1/2}, out of its
        // internal energy again (hourglass and bulk viscosity included: the core does not see
        // the split; the eroded account gets the sum). Left in, it was energy from nothing:
        // +0.072 J (+5.6e-3 of the run's energy) at the erosion cycle of a crushed lead cell.
        g.ie[e] -= half_step_work(g, e);
        for (int k = 0; k < g.npe * 3; ++k)
          f_int[3 * g.conn[e * g.npe + k / 3] + k % 3] -= elem_force[g.force_offset + e * g.npe * 3 + k];
        if (g.traits.rotational_dofs)
          for (int k = 0; k < g.npe * 3; ++k)
            m_int[3 * g.conn[e * g.npe + k / 3] + k % 3] -= elem_moment[g.force_offset + e * g.npe * 3 + k];
        erode(g, e, 1, tssfac * de / dt_initial);
        continue;
      }
      if (de < dmin || (de == dmin && g.ids[e] < who)) {
        dmin = de;
        who = g.ids[e];
      }
    }
  }
  controlling_id = who;
  // The penalty stiffness of active contact pairs bounds the step too; nzc then names the
  // interface as -id.
  if (contact_dt < dmin) {
    dmin = contact_dt;
    controlling_id = -contact_dt_id;
  }
  double dt = tssfac * dmin;
  if (!std::isfinite(dt)) {
    // No element left (all eroded) or a model of free masses or rigid bodies only: keep the
    // last step (the first one is DTINIT).
    dt = dt_prev > 0 ? dt_prev : std::max(model.timestep.dtinit, 0.0);
  }
  if (model.timestep.lctm != 0) {
    auto it = curves.find(model.timestep.lctm);
    if (it != curves.end()) dt = std::min(dt, it->second->eval(t));
  }
  if (cycle == 0 && model.timestep.dtinit > 0.0) dt = std::min(dt, model.timestep.dtinit);
  if (!(dt > 0.0)) {
    why = "no positive time step (element " + std::to_string(who) + ")" +
          (who == 0 ? std::string("; a model without deformable elements (rigid bodies, free "
                                  "masses) needs *CONTROL_TIMESTEP DTINIT")
                    : std::string());
    return 0.0;
  }
  // Without DTMIN, a step that collapses (an element crushed towards zero volume takes ever
  // smaller steps and never turns over) would let the run crawl on for ever: stop it and say
  // what to do.
  if (dt_initial > 0.0 && !(dtmin_factor > 0.0) && dt < kStepCollapse * dt_initial) {
    why = "time step collapsed to " + fmt_g(dt) + ", below " + fmt_g(kStepCollapse) +
          " x the initial step " + fmt_g(dt_initial) + " (element " + std::to_string(who) +
          " sets it): an element is being crushed to zero volume; *CONTROL_TERMINATION DTMIN "
          "with *CONTROL_TIMESTEP ERODE deletes such solids";
    return 0.0;
  }
  if (dt_initial > 0.0 && dtmin_factor > 0.0 && dt < dtmin_factor * dt_initial) {
    why = "time step " + fmt_g(dt) + " fell below DTMIN x initial step = " +
          fmt_g(dtmin_factor * dt_initial) + " (element " + std::to_string(who) + ")";
    return 0.0;
  }
  return dt;
}

void Solver::Impl::update_velocities(double dt_avg, bool want_ke) {
  // The kinetic energy at t^n is the mean of the two half-step values; keep v^{n-1/2} on the
  // cycles that report energies (finish_kinetic_energy() completes it after the constraints).
  if (want_ke) v_prev = v;
  if (want_ke && has_rot) w_prev = w;
  const bool ties = !tied.empty();
  if (ties) {
    // Move each tied node's force to its masters (serial: a master may carry several slaves,
    // and a fixed order keeps results thread-count independent).
    std::fill(f_tie.begin(), f_tie.end(), 0.0);
    for (const auto& t : tied) {
      if (t.released) continue;
      for (int k = 0; k < 3; ++k) {
        const int64_t j = 3 * t.slave + k;
        const double fs = f_ext[j] + f_con[j] - f_int[j];
        for (int c = 0; c < t.n_masters; ++c) f_tie[3 * t.master[c] + k] += t.n[c] * fs;
        f_tie[j] -= fs;
      }
    }
  }
  // *DAMPING_GLOBAL: f = -D m v, integrated implicitly in v (v_new = ((1 - D dt/2) v_old +
  // dt a) / (1 + D dt/2)), which is stable for any D; its work D m v_mid^2 dt is booked below.
  double damp[3] = {0.0, 0.0, 0.0}, dval = 0.0;
  if (model.damping.given) {
    dval = model.damping.valdmp;
    if (model.damping.lcid != 0)
      if (auto it = curves.find(model.damping.lcid); it != curves.end()) dval = it->second->eval(t);
    for (int k = 0; k < 3; ++k) damp[k] = dval * model.damping.st[k];
  }
  const bool damped = damp[0] > 0.0 || damp[1] > 0.0 || damp[2] > 0.0;
  if (damped && v_damp.size() != v.size()) v_damp.assign(v.size(), 0.0);
  if (damped) v_damp = v;
  if (!ties && !damped) {
    // The common case without the per-dof tests of the general loop below: the same
    // expressions (the "+ 0.0" of the absent tie force included, so a -0 sum turns +0 as
    // there), a held dof set by a select.
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < nn; ++i) {
      const double mi = m[i];
      const double inv_m = mi > 0.0 ? 1.0 / mi : 0.0;
      for (int k = 0; k < 3; ++k) {
        const int64_t j = 3 * i + k;
        const double aj = (f_ext[j] + f_con[j] - f_int[j] + 0.0) * inv_m;
        const double vj = v[j] + dt_avg * aj;
        a[j] = aj;
        v[j] = fixed[j] ? 0.0 : vj;
      }
    }
  } else {
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < nn; ++i) {
      const double mi = ties ? m[i] + tie_mass[i] : m[i];
      const double inv_m = mi > 0.0 ? 1.0 / mi : 0.0;
      for (int k = 0; k < 3; ++k) {
        const int64_t j = 3 * i + k;
        a[j] = (f_ext[j] + f_con[j] - f_int[j] + (ties ? f_tie[j] : 0.0)) * inv_m;
        if (fixed[j]) {
          v[j] = 0.0;
        } else if (damped) {
          const double h = 0.5 * damp[k] * dt_avg;
          v[j] = ((1.0 - h) * v[j] + dt_avg * a[j]) / (1.0 + h);
        } else {
          v[j] = v[j] + dt_avg * a[j];
        }
      }
    }
  }
  if (damped) {
    double w = 0.0;  // serial: fixed summation order
    for (int64_t j = 0; j < 3 * nn; ++j) {
      const double vm = 0.5 * (v_damp[j] + v[j]);
      w += damp[j % 3] * m[j / 3] * vm * vm * dt_avg;
    }
    en.damping += w;
  }
  if (has_rot) {
    // Angular velocities: I domega/dt = -m_int (scalar lumped rotary inertia, no gyroscopic
    // term, as LS-DYNA's shells), damped by *DAMPING_GLOBAL with SRX..SRZ.
    double rdamp[3] = {0.0, 0.0, 0.0};
    if (model.damping.given)
      for (int k = 0; k < 3; ++k) rdamp[k] = dval * model.damping.sr[k];
    const bool rdamped = rdamp[0] > 0.0 || rdamp[1] > 0.0 || rdamp[2] > 0.0;
    if (rdamped) w_damp = w;
    for (int64_t j = 0; j < 3 * nn; ++j) {
      if (fixed_rot[j]) {
        w[j] = 0.0;
        continue;
      }
      const double alpha = -m_int[j] / rot_inertia[j / 3];
      if (rdamped) {
        const double h = 0.5 * rdamp[j % 3] * dt_avg;
        w[j] = ((1.0 - h) * w[j] + dt_avg * alpha) / (1.0 + h);
      } else {
        w[j] += dt_avg * alpha;
      }
    }
    if (rdamped) {
      double wd = 0.0;
      for (int64_t j = 0; j < 3 * nn; ++j) {
        const double wm = 0.5 * (w_damp[j] + w[j]);
        wd += rdamp[j % 3] * rot_inertia[j / 3] * wm * wm * dt_avg;
      }
      en.damping += wd;
    }
  }
  if (ties)
    // Tied nodes move with their segment: v_s = sum N_k v_k (exact interpolation).
    for (const auto& t : tied) {
      if (t.released) continue;
      for (int k = 0; k < 3; ++k) {
        double vs = 0.0, as = 0.0;
        for (int c = 0; c < t.n_masters; ++c) {
          vs += t.n[c] * v[3 * t.master[c] + k];
          as += t.n[c] * a[3 * t.master[c] + k];
        }
        v[3 * t.slave + k] = vs;
        a[3 * t.slave + k] = as;
      }
    }
}

void Solver::Impl::finish_kinetic_energy() {
  // KE^n = 1/2 v^{n-1/2}.M.v^{n+1/2}: with the stored energy at x^n this is the quantity the
  // central-difference scheme conserves exactly for a linear system. The mean of the two
  // half-step kinetic energies overstates KE by m (dt a)^2 / 4, which near the stability limit
  // (TSSFAC 0.9) is several percent of the energy in high-frequency content.
  // Serial on purpose: a fixed summation order keeps reported energies thread-count independent.
  double ke = 0.0;
  for (int64_t j = 0; j < 3 * nn; ++j)
    if (!rigid_node(j / 3)) ke += 0.5 * m[j / 3] * v_prev[j] * v[j];
  if (has_rot)
    for (int64_t j = 0; j < 3 * nn; ++j)
      if (!rigid_node(j / 3)) ke += 0.5 * rot_inertia[j / 3] * w_prev[j] * w[j];
  if (!rigid.empty()) ke += rigid.kinetic_energy_mid();
  ke_cycle = ke;
}

void Solver::Impl::apply_constraints(double dt_avg, double dt_new, double t_new) {
  // Energy of constraint impulses. With KE^n = 1/2 v^{n-1/2}.M.v^{n+1/2}, an impulse
  // I = m (v_c - v_free) applied at cycle n changes the discrete energy by 1/2 I.v^{n-1/2} now
  // and by 1/2 I.v^{n+3/2} at the next cycle, so each kick is booked in these two halves: a
  // node resting on a wall does no work, a node stopped from speed V gives up 1/2 m V^2.
  auto v_before = [&](int64_t j) { return fixed[j] ? 0.0 : v[j] - dt_avg * a[j]; };
  kicks.clear();
  // Prescribed motion: the velocity (VAD 0) or the displacement at t^{n+1} (VAD 2) of the dof.
  for (const auto& mo : motions) {
    if (t_new < mo.birth || t_new > mo.death) continue;
    const int k = mo.dof - 1;
    for (int32_t i : mo.nodes) {
      const int64_t j = 3 * i + k;
      double target;
      if (mo.vad == 0) {
        target = mo.sf * mo.curve->eval(t_new - 0.5 * dt_new);
      } else {
        const double u_new = mo.sf * mo.curve->eval(t_new);
        target = (u_new - (x[j] - x0[j])) / dt_new;
      }
      const double impulse = m[i] * (target - v[j]);
      en.external_work += 0.5 * impulse * v_before(j);
      kicks.push_back({j, impulse, false});
      v[j] = target;
      a[j] = 0.0;
    }
  }
  // Planar rigid walls (stonewall): a node that would cross the plane during the next step is
  // stopped on it; Coulomb friction limits the tangential change by FRIC x normal change.
  wall_forces.begin_cycle();
  for (const auto& w : walls) {
    for (int32_t i : w.nodes) {
      double* vi = &v[3 * i];
      const double* xi = &x[3 * i];
      double gap = 0.0, vn = 0.0;
      for (int k = 0; k < 3; ++k) {
        gap += (xi[k] - w.p[k]) * w.n[k];
        vn += vi[k] * w.n[k];
      }
      if (gap + dt_new * vn >= 0.0) continue;
      double v_free[3];
      for (int k = 0; k < 3; ++k) v_free[k] = vi[k];
      const double vn_new = -std::max(gap, 0.0) / dt_new;
      const double dvn = vn_new - vn;  // > 0
      for (int k = 0; k < 3; ++k) vi[k] += dvn * w.n[k];
      if (w.fric > 0.0) {
        double vt[3], vtn = 0.0;
        for (int k = 0; k < 3; ++k) {
          vt[k] = vi[k] - vn_new * w.n[k];
          vtn += vt[k] * vt[k];
        }
        vtn = std::sqrt(vtn);
        if (vtn > 0.0) {
          const double cut = w.fric >= 1.0 ? vtn : std::min(vtn, w.fric * dvn);
          for (int k = 0; k < 3; ++k) vi[k] -= cut * vt[k] / vtn;
        }
      }
      for (int k = 0; k < 3; ++k) {
        const int64_t j = 3 * i + k;
        if (fixed[j]) vi[k] = 0.0;
        const double impulse = m[i] * (vi[k] - v_free[k]);
        if (impulse == 0.0) continue;
        wall_forces.add(static_cast<size_t>(&w - walls.data()), k, impulse, w.n[k]);
        const double v_old = fixed[j] ? 0.0 : v_free[k] - dt_avg * a[j];
        en.rigidwall -= 0.5 * impulse * v_old;
        kicks.push_back({j, impulse, true});
      }
    }
  }
  // Geometric rigid walls: the same stop on their shapes, booked as the planar walls' kicks.
  if (loads.has_walls()) {
    wall_kicks.clear();
    loads.stop_at_walls(x.data(), v.data(), m.data(), fixed.data(), dt_new, wall_kicks);
    for (const auto& k : wall_kicks) {
      wall_forces.add(walls.size() + static_cast<size_t>(k.wall), static_cast<int>(k.dof % 3), k.impulse, k.normal);
      const double v_old = fixed[k.dof] ? 0.0 : k.v_free - dt_avg * a[k.dof];
      en.rigidwall -= 0.5 * k.impulse * v_old;
      kicks.push_back({k.dof, k.impulse, true});
    }
  }
  wall_forces.finish(dt_avg);
  // Second halves of last cycle's kicks. KE^{n+1} - KE^n = 1/2 v^{n+1/2}.M (v^{n+3/2} - v^{n-1/2})
  // holds the kick of cycle n through v^{n+1/2}: its second half is 1/2 I.v^{n+1/2} with the
  // velocity the constraints left at cycle n (not this cycle's v^{n+3/2}: that booked the wrong
  // energy wherever a kicked dof moved on, e.g. a node sliding on a wall with friction).
  for (const auto& kk : kicks_prev) {
    if (kk.wall) en.rigidwall -= kk.work2; else en.external_work += kk.work2;
  }
  for (auto& k : kicks) k.work2 = 0.5 * k.impulse * v[k.dof];
  std::swap(kicks, kicks_prev);
}

// The first cycle is a half step (v^{1/2} = v^0 + dt/2 a^0), so the discrete work of the
// elements' forces of t^0 over it is dt/4 f^0.(v^0 + v^{1/2}), what KE^1 - KE(t^0) holds. The
// elements book that force at cycle 1 in their trapezoid against the rate of v^{1/2}, i.e. as
// dt/2 f^0.v^{1/2}: off by dt/4 f^0.(v^{1/2} - v^0). That is large where the elements already
// push at t^0 (bulk viscosity and viscous hourglass of an initial velocity field, an initial
// stress) and their nodes are free to change speed. Each element's internal energy gets that
// difference (hourglass and bulk viscosity parts included: the core does not see the split).
// v0, w0: the velocities at t^0; called once, after the constraints and outputs of cycle 0.
void Solver::Impl::book_first_half_step(const std::vector<double>& v0,
                                        const std::vector<double>& w0, double dt_avg) {
  for (auto& g : groups) {
    if (g.minfo.rigid) continue;
    for (int64_t e = 0; e < g.n; ++e) {
      if (!g.alive[e]) continue;
      const size_t off = g.force_offset + static_cast<size_t>(e) * g.npe * 3;
      double d = 0.0;
      for (int k = 0; k < g.npe * 3; ++k) {
        const int64_t j = 3 * static_cast<int64_t>(g.conn[e * g.npe + k / 3]) + k % 3;
        d += elem_force[off + k] * (v[j] - v0[j]);
        if (g.traits.rotational_dofs && !w0.empty()) d += elem_moment[off + k] * (w[j] - w0[j]);
      }
      g.ie[e] -= 0.5 * dt_avg * d;  // dt/4 with dt_avg = dt/2 on the first cycle
    }
  }
  // Contact forces of t^0 (bodies that start in contact under load, or penetrating) are booked
  // by the interface at cycle 1 as -dt/2 F^0.v^{1/2} in its trapezoid; their work over the
  // half step is dt/4 F^0.(v^0 + v^{1/2}), so the sliding energy gets dt/4 F^0.(v^{1/2} - v^0)
  // (two blocks started 1e-5 m into each other: the balance after the first cycle was off by
  // 38 % of the energy the contact had put in, -1.9e-3 J, and stayed so; -1.7e-5 J with this).
  for (auto& c : contacts) {
    if (c.f0.empty()) continue;
    double d = 0.0;
    for (const auto& [j, f] : c.f0) d += f * (v[j] - v0[j]);
    en.sliding += 0.5 * dt_avg * d;
    c.sliding += 0.5 * dt_avg * d;
    if (sleout) c.side.first_half_step(v.data(), v0.data(), dt_avg);
    std::vector<std::pair<int64_t, double>>().swap(c.f0);
  }
}

// 1/2 m v^2 of all nodes at the current velocities (serial: fixed summation order).
double Solver::Impl::kinetic_energy() const {
  double ke = 0.0;
  for (int64_t j = 0; j < 3 * nn; ++j)
    if (!rigid_node(j / 3)) ke += 0.5 * m[j / 3] * v[j] * v[j];
  if (has_rot)
    for (int64_t j = 0; j < 3 * nn; ++j)
      if (!rigid_node(j / 3)) ke += 0.5 * rot_inertia[j / 3] * w[j] * w[j];
  if (!rigid.empty()) ke += rigid.kinetic_energy();
  return ke;
}

std::vector<ElementSource> Solver::Impl::element_sources() {
  std::vector<ElementSource> out;
  for (auto& g : groups) {
    ElementSource es;
    es.part_id = g.part_id;
    es.shell = g.traits.is_shell;
    es.npe = g.npe;
    es.n = g.n;
    es.conn = g.conn.data();
    es.alive = g.alive.data();
    es.bulk = g.minfo.bulk > 0 ? g.minfo.bulk
                               : g.minfo.youngs / (3.0 * (1.0 - 2.0 * std::min(g.minfo.poisson, 0.49)));
    if (es.shell) {
      // Current thickness, so the contact surface follows shell thinning.
      g.scratch_thickness.resize(g.n);
      if (g.n > 0) {
        ElementBlock b = block_view(g, 0, g.n);
        g.element->thickness(b, g.scratch_thickness.data());
      }
      es.thickness = g.scratch_thickness.data();
    }
    out.push_back(es);
  }
  return out;
}

void Solver::Impl::keep_good_state() {
  good.valid = true;
  good.t = t;
  good.cycle = cycle;
  good.x = x;
  good.v = v;
  good.w = w;
  good.stress.resize(groups.size());
  good.mat_state.resize(groups.size());
  good.elem_state.resize(groups.size());
  good.alive.resize(groups.size());
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    good.stress[gi] = groups[gi].stress;
    good.mat_state[gi] = groups[gi].mat_state;
    good.elem_state[gi] = groups[gi].elem_state;
    good.alive[gi] = groups[gi].alive;
  }
}

void Solver::Impl::restore_good_state() {
  // Events after the good state did not happen in the state left behind.
  while (!erosion_log.empty() && erosion_log.back().cycle > good.cycle) erosion_log.pop_back();
  erosion_written = std::min(erosion_written, erosion_log.size());
  t = good.t;
  cycle = good.cycle;
  x = good.x;
  v = good.v;
  w = good.w;
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    groups[gi].stress = good.stress[gi];
    groups[gi].mat_state = good.mat_state[gi];
    groups[gi].elem_state = good.elem_state[gi];
    groups[gi].alive = good.alive[gi];
  }
}

void Solver::Impl::rebuild_surfaces() {
  const auto sources = element_sources();
  // Segment stiffness from the reference geometry, as LS-DYNA computes it at initialisation:
  // with the current one, a crushed element's K A^2 / V would grow without bound after an
  // erosion rebuild and the contact would drive the step below DTMIN.
  for (auto& c : contacts) {
    c.surf_a = build_surface(c.req_a, sources, x0.data(), nn);
    if (c.has_b) c.surf_b = build_surface(c.req_b, sources, x0.data(), nn);
    orient_surface(c.surf_a, c.orient_a, sources, x0.data());
    if (c.has_b) orient_surface(c.surf_b, c.orient_b, sources, x0.data());
    c.contact->bind(c.surf_a.view(), c.has_b ? c.surf_b.view() : ContactSurface{});
    if (sleout) c.side.bind(c.surf_a.nodes, c.has_b ? c.surf_b.nodes : std::vector<int32_t>{});
  }
  contact_shells = false;
  for (const auto& c : contacts)
    for (const SurfaceData* d : {&c.surf_a, &c.surf_b})
      for (int32_t gi : d->src_group) contact_shells = contact_shells || gi >= 0;
  surfaces_dirty = false;
  eroded_since_rebuild.clear();
}

// The element init again on the reference geometry the IGNORE 0 moves made (element state
// such as a hexahedron's reference volume, shell frames, the stable steps): the elements start
// unstrained there. The masses stay those of the deck's geometry: nodal masses exist before the
// contact initialisation (LS-DYNA's SOFT 1 stiffness and weft's rigid bodies and ties are made
// from them), so the init's masses go to scratch. The same block as init_elements' (its
// thickness, beta and initial stress from the model).
bool Solver::Impl::reinit_group_geometry(Group& g, std::string& why) {
  std::unordered_map<int64_t, const ShellElement*> shell_by_id;
  std::unordered_map<int64_t, const InitialStressShell*> init_stress;
  if (g.traits.is_shell) {
    for (const auto& e : model.shells) shell_by_id[e.id] = &e;
    for (const auto& st : model.initial_stress_shell) init_stress[st.eid] = &st;
  }
  ShellInputs in = shell_inputs(g, shell_by_id, init_stress);
  std::vector<double> mass_scratch(g.nodal_mass.size(), 0.0), inertia_scratch(g.nodal_inertia.size(), 0.0);
  ElementInitBlock b = init_block(g, in, mass_scratch.data(), inertia_scratch.data());
  const Status st = g.element->init(b);
  if (st == Status::ok) return true;
  const int64_t eid = b.bad_index >= 0 ? g.ids[b.bad_index] : 0;
  why = "the IGNORE 0 moves of initially penetrating contact nodes left element " +
        std::to_string(eid) + " (part " + std::to_string(g.part_id) + ") " + to_string(st);
  return false;
}

// LS-DYNA's IGNORE 0 (weft::InitialMoves): each penalty contact in force at t = 0 finds the slave
// nodes inside its partner surface with its own gap and thickness, the core moves them (x and
// x0: the run starts there, unstrained) unless a constraint holds them, then makes the contacts
// afresh on the moved surfaces. Up to kRounds rounds over all contacts (one contact's moves
// change another's surfaces); what is left is measured and warned at the first force
// (InitialPenetration) and pushed by the penalty, as before.
bool Solver::Impl::move_initial_penetrations(RunResult& res, std::string& why) {
  initial_moves_done = true;
  if (contacts.empty()) return true;
  // Why a node is held: 1 SPC / *NODE TC, 2 prescribed motion, 3 tie, 4 rigid body.
  std::vector<uint8_t> held(nn, 0);
  for (int64_t i = 0; i < nn; ++i)
    if (inc_ptr[i + 1] > inc_ptr[i] && (fixed[3 * i] || fixed[3 * i + 1] || fixed[3 * i + 2])) held[i] = 1;
  for (const auto& mo : motions)
    for (int32_t i : mo.nodes) held[i] = 2;
  for (const auto& tn : tied) {
    held[tn.slave] = 3;
    for (int c = 0; c < tn.n_masters; ++c) held[tn.master[c]] = 3;
  }
  for (int64_t i = 0; i < nn; ++i)
    if (rigid_node(i)) held[i] = 4;
  static const char* const kHeldWhy[5] = {"", "SPC or *NODE TC", "prescribed motion", "tie", "rigid body"};

  // Per contact: node -> its record (in the order first found).
  std::vector<std::vector<RunResult::InitialMove>> found(contacts.size());
  std::vector<std::unordered_map<int32_t, size_t>> where(contacts.size());
  std::vector<double> scratch(3 * nn, 0.0);
  constexpr int kRounds = 3;
  for (int round = 0; round < kRounds; ++round) {
    std::vector<uint8_t> moved_node(nn, 0);
    bool moved = false;
    for (size_t ci = 0; ci < contacts.size(); ++ci) {
      ContactRun& c = contacts[ci];
      if (!(0.0 >= c.def->birth && 0.0 <= c.def->death)) continue;  // not in force at t = 0
      ContactStep st;
      st.nodes = NodalView{static_cast<int32_t>(nn), x.data(), v.data(), x0.data()};
      st.mass = m.data();
      st.dt = 0.0;
      st.cycle = 0;
      std::fill(scratch.begin(), scratch.end(), 0.0);
      st.force = scratch.data();
      InitialMoves im;
      im.held = held.data();
      if (!c.contact->initial_moves(st, im)) continue;
      c.moves_nodes = true;
      for (const auto& mv : im.moves) {
        auto [it, fresh] = where[ci].emplace(mv.node, found[ci].size());
        if (fresh) {
          RunResult::InitialMove r;
          r.contact = c.def->id;
          r.node = node_ids[mv.node];
          r.held = mv.held;
          r.depth = mv.depth;
          if (mv.held) r.why = kHeldWhy[held[mv.node]];
          found[ci].push_back(r);
        }
        RunResult::InitialMove& r = found[ci][it->second];
        if (mv.held) {
          r.depth = std::max(r.depth, mv.depth);
          continue;
        }
        for (int k = 0; k < 3; ++k) {
          r.d[k] += mv.d[k];
          x[3 * mv.node + k] += mv.d[k];
          x0[3 * mv.node + k] += mv.d[k];
        }
        moved_node[mv.node] = 1;
        moved = true;
      }
    }
    if (!moved) break;
    // The elements at the moved nodes start from the moved geometry.
    for (auto& g : groups) {
      if (g.minfo.rigid) continue;
      bool touched = false;
      for (size_t q = 0; q < g.conn.size() && !touched; ++q) touched = moved_node[g.conn[q]] != 0;
      if (touched && !reinit_group_geometry(g, why)) return false;
    }
    // Every contact afresh (its first bind on the moved surfaces: no records carried over).
    for (auto& c : contacts) c.contact = c.factory->create(c.cfg);
    rebuild_surfaces();
  }

  // The list, as LS-DYNA's messag file gives it: node, distance, contact.
  constexpr size_t kListed = 50;  // per contact on stderr; RunResult::initial_moves has all
  for (size_t ci = 0; ci < contacts.size(); ++ci) {
    if (found[ci].empty()) continue;
    const ContactDef& def = *contacts[ci].def;
    size_t n_moved = 0, n_held = 0;
    double largest = 0.0;
    int64_t largest_node = 0;
    for (auto& r : found[ci]) {
      r.distance = std::sqrt(r.d[0] * r.d[0] + r.d[1] * r.d[1] + r.d[2] * r.d[2]);
      if (r.held) {
        ++n_held;
      } else {
        ++n_moved;
        if (r.distance > largest) {
          largest = r.distance;
          largest_node = r.node;
        }
      }
    }
    std::string w = def.loc.str() + ": contact " + std::to_string(def.id);
    if (!def.title.empty()) w += " '" + def.title + "'";
    w += " (" + def.keyword + "), IGNORE 0: " + std::to_string(n_moved) + " initially penetrating slave node" +
         (n_moved == 1 ? "" : "s") + " moved onto the contact surface at t = 0 (with the reference geometry: "
         "no strain, no energy)";
    if (n_moved > 0) w += ", the largest move " + fmt_g(largest) + " (node " + std::to_string(largest_node) + ")";
    if (n_held > 0)
      w += "; " + std::to_string(n_held) + " held by a constraint and not moved (the penalty pushes them)";
    w += ":";
    size_t listed = 0;
    for (const auto& r : found[ci]) {
      if (listed++ == kListed) {
        w += "\n  ... " + std::to_string(found[ci].size() - kListed) + " more";
        break;
      }
      char line[200];
      if (r.held)
        std::snprintf(line, sizeof line, "\n  node %lld penetrating %.6g not moved: held (%s)",
                      static_cast<long long>(r.node), r.depth, r.why.c_str());
      else
        std::snprintf(line, sizeof line, "\n  node %lld moved %.6g (%.6g, %.6g, %.6g)",
                      static_cast<long long>(r.node), r.distance, r.d[0], r.d[1], r.d[2]);
      w += line;
    }
    std::fprintf(stderr, "weft: warning: %s\n", w.c_str());
    run_warnings.push_back(w);
    for (auto& r : found[ci]) res.initial_moves.push_back(std::move(r));
  }
  return true;
}

// The elements a contact or tie surface is made of, from the deck's SURFA/SURFATYP pair:
// 0 segment set, 2 part set, 3 part, 5 all parts. Missing sets were reported by validate_model
// (they give an empty surface here); other types return false.
bool Solver::Impl::surface_request(int64_t id, int typ, SurfaceRequest& r) const {
  switch (typ) {
    case 0:
      r.use_segments = true;
      for (const auto& ss : model.segment_sets) {
        if (ss.id != id) continue;
        for (const auto& sg : ss.segments) {
          std::array<int32_t, 4> q{};
          for (int k = 0; k < 4; ++k) {
            auto jt = node_of.find(sg[k] != 0 ? sg[k] : sg[2]);
            q[k] = jt == node_of.end() ? 0 : jt->second;
          }
          r.segments.push_back(q);
        }
      }
      return true;
    case 2:
      for (const auto& ps : model.part_sets)
        if (ps.id == id) r.parts = ps.parts;
      return true;
    case 3: r.parts = {id}; return true;
    case 5: r.all_parts = true; return true;
    default: return false;
  }
}

void Solver::Impl::setup_contacts(Diagnostics& d) {
  std::vector<const ContactDef*> tied_defs;
  for (const auto& cd : model.contacts) {
    if (cd.tied) {
      tied_defs.push_back(&cd);
      continue;
    }
    const ContactFactory* cf = registry->contact_for_keyword(cd.keyword);
    if (!cf) continue;  // validate_model reported it
    ContactConfig cfg;
    Params given = cd.fields;
    for (const char* k : {"SURFA", "SURFB", "SURFATYP", "SURFBTYP"}) {
      if (given.has(k) && !cf->spec.find(k)) {
        Params p2;
        for (const auto& [kk, vv] : given.all())
          if (kk != k) p2.set(kk, vv);
        given = p2;
      }
    }
    if (cf->spec.find("SLSFAC") && !given.has("SLSFAC")) given.set("SLSFAC", model.control_contact.slsfac);
    if (cf->spec.find("PENOPT") && !given.has("PENOPT")) given.set("PENOPT", model.control_contact.penopt);
    if (cf->spec.find("SSTHK") && !given.has("SSTHK")) given.set("SSTHK", model.control_contact.ssthk);
    cfg.single_surface = cd.single_surface;
    cfg.eroding = cd.eroding;
    cfg.nodes_to_surface = cd.nodes_to_surface;
    cfg.one_sided = cd.one_sided;
    std::vector<std::string> errs;
    cfg.fields = resolve_params(cf->spec, given, nullptr, errs);
    if (cf->check && errs.empty())
      for (auto& e : cf->check(cfg)) errs.push_back(std::move(e));
    for (const auto& e : errs) d.error(cd.loc, std::to_string(cd.id), e);
    if (!errs.empty()) continue;
    ContactRun run;
    run.def = &cd;
    run.contact = cf->create(cfg);
    run.factory = cf;
    run.cfg = cfg;
    bool ok = surface_request(cd.surfa, cd.surfatyp, run.req_a);
    run.has_b = !cd.single_surface;
    if (run.has_b) ok = surface_request(cd.surfb, cd.surfbtyp, run.req_b) && ok;
    if (!ok) {
      d.error(cd.loc, std::to_string(cd.id), "surface type not implemented for this contact");
      continue;
    }
    // Oriented (non-automatic) types: shell segments reoriented as *CONTROL_CONTACT ORIEN says
    // (contact/segment_orientation.h), decided at the first build on the reference geometry.
    if (cd.one_sided) {
      const int orien = model.control_contact.orien;
      run.orient_a.on = !cd.nodes_to_surface && reorients(orien, cd.surfatyp);
      run.orient_b.on = run.has_b && reorients(orien, cd.surfbtyp);
      if (run.has_b && (run.orient_a.on || run.orient_b.on)) {
        const auto src = element_sources();
        if (run.orient_a.on) run.orient_a.toward = element_node_centroid(run.req_b, src, x0.data(), nn);
        if (run.orient_b.on) run.orient_b.toward = element_node_centroid(run.req_a, src, x0.data(), nn);
      }
    }
    contacts.push_back(std::move(run));
  }
  sleout = model.output.sleout && !contacts.empty();
  if (!contacts.empty()) rebuild_surfaces();
  for (const auto& c : contacts)
    for (const SurfaceOrientation* o : {&c.orient_a, &c.orient_b})
      if (!o->error.empty()) d.error(c.def->loc, std::to_string(c.def->id), o->error);
  setup_ties(d, tied_defs);
  setup_history_elements(d);
  for (const auto& bl : model.body_loads) {
    auto it = curves.find(bl.lcid);
    if (it == curves.end()) continue;  // validate_model reported it
    body_loads.push_back({bl.dir, it->second, bl.sf});
  }
}

// *DATABASE_HISTORY_SOLID/_SHELL (and their _SET forms): each element once, in request order.
// Solids and shells are numbered apart in LS-DYNA, so each keyword looks in its own family.
void Solver::Impl::setup_history_elements(Diagnostics& d) {
  const auto& o = model.output;
  for (int shell = 0; shell < 2; ++shell) {
    const auto& ids = shell ? o.history_shells : o.history_solids;
    const auto& sets = shell ? o.history_shell_sets : o.history_solid_sets;
    if (ids.empty() && sets.empty()) continue;
    const std::string kw = shell ? "*DATABASE_HISTORY_SHELL" : "*DATABASE_HISTORY_SOLID";
    std::unordered_map<int64_t, std::pair<int32_t, int64_t>> where;
    for (size_t gi = 0; gi < groups.size(); ++gi)
      if (groups[gi].traits.is_shell == (shell == 1))
        for (int64_t e = 0; e < groups[gi].n; ++e) where.emplace(groups[gi].ids[e], std::pair{static_cast<int32_t>(gi), e});
    std::unordered_set<int64_t> seen;
    auto add = [&](int64_t id, const std::string& via) {
      if (!seen.insert(id).second) return;
      auto it = where.find(id);
      if (it == where.end())
        d.error(o.history_element_loc, "", (via == kw ? std::string() : via + ": ") + (shell ? "shell" : "solid") +
                                               " element " + std::to_string(id) + " does not exist");
      else
        history_elements.push_back(it->second);
    };
    for (int64_t id : ids) add(id, kw);
    for (int64_t sid : sets) {
      const ElementSet* set = nullptr;
      for (const auto& es : shell ? model.loads.shell_sets : model.loads.solid_sets)
        if (es.id == sid) set = &es;
      if (!set) {
        d.error(o.history_element_loc, "", kw + "_SET " + std::to_string(sid) + ": " +
                                               (shell ? "*SET_SHELL " : "*SET_SOLID ") + std::to_string(sid) + " does not exist");
        continue;
      }
      for (int64_t id : set->elements) add(id, kw + "_SET " + std::to_string(sid));
    }
  }
}

void Solver::Impl::setup_ties(Diagnostics& d, const std::vector<const ContactDef*>& defs) {
  std::map<int64_t, const NodeSet*> nsets;
  for (const auto& ns : model.node_sets) nsets[ns.id] = &ns;
  const auto sources = element_sources();
  auto set_nodes = [&](int64_t sid) {
    std::vector<int32_t> out;
    auto it = nsets.find(sid);
    if (it != nsets.end())
      for (int64_t nid : it->second->nodes)
        if (auto jt = node_of.find(nid); jt != node_of.end()) out.push_back(jt->second);
    return out;
  };
  for (const ContactDef* cd : defs) {
    // Slave nodes: a node set (SURFATYP 4) or the nodes of parts / segments.
    std::vector<int32_t> slaves;
    if (cd->surfatyp == 4) {
      slaves = set_nodes(cd->surfa);
    } else {
      SurfaceRequest r;
      surface_request(cd->surfa, cd->surfatyp, r);
      slaves = build_surface(r, sources, x.data(), nn).nodes;
    }
    SurfaceRequest rm;
    surface_request(cd->surfb, cd->surfbtyp, rm);
    SurfaceData master = build_surface(rm, sources, x.data(), nn);
    // A master node is never a slave of the same interface.
    std::vector<uint8_t> is_master(nn, 0);
    for (int32_t v : master.segments) is_master[v] = 1;
    std::erase_if(slaves, [&](int32_t i) { return is_master[i] != 0; });
    // Tolerance: the segment's shell thickness (nodes of a stacked layer sit half of both
    // thicknesses away) plus 5 % of its size for meshes that do not quite meet.
    std::vector<double> tol(master.thickness.size());
    for (size_t sgi = 0; sgi < tol.size(); ++sgi) {
      const int32_t* q = &master.segments[4 * sgi];
      double diag = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double dd = x[3 * q[2] + k] - x[3 * q[0] + k];
        diag += dd * dd;
      }
      tol[sgi] = master.thickness[sgi] + 0.05 * std::sqrt(diag);
    }
    std::vector<int32_t> unbound;
    auto bound = bind_tied_nodes(slaves, master.segments, tol, x.data(), !cd->tied_offset, unbound);
    if (!unbound.empty()) {
      std::string ids;
      for (size_t k = 0; k < unbound.size() && k < 20; ++k)
        ids += (k ? ", " : "") + std::to_string(node_ids[unbound[k]]);
      if (unbound.size() > 20) ids += ", ... (" + std::to_string(unbound.size()) + " in all)";
      d.error(cd->loc, std::to_string(cd->id),
              "untieable node(s) " + ids + ": no master segment within the tie tolerance "
              "(segment thickness + 5 % of its diagonal)");
      continue;
    }
    for (auto& t : bound) tied.push_back(t);
  }
  // *CONSTRAINED_TIE-BREAK: each node of NSID1 tied to its coincident node of NSID2
  // (validate_model has checked that every node has one).
  for (const auto& tb : model.tie_breaks) {
    const auto a = set_nodes(tb.nsid1), b = set_nodes(tb.nsid2);
    double span = 0.0;
    for (int64_t i = 0; i < 3 * nn; ++i) span = std::max(span, std::fabs(x0[i]));
    const double tol = 1e-6 * std::max(span, 1e-30);
    std::map<std::array<int64_t, 3>, std::vector<int32_t>> cells;
    for (int32_t j : b) {
      std::array<int64_t, 3> c;
      for (int k = 0; k < 3; ++k) c[k] = static_cast<int64_t>(std::floor(x0[3 * j + k] / tol));
      cells[c].push_back(j);
    }
    for (int32_t i : a) {
      int32_t partner = -1;
      std::array<int64_t, 3> c0;
      for (int k = 0; k < 3; ++k) c0[k] = static_cast<int64_t>(std::floor(x0[3 * i + k] / tol));
      for (int dx = -1; dx <= 1 && partner < 0; ++dx)
        for (int dy = -1; dy <= 1 && partner < 0; ++dy)
          for (int dz = -1; dz <= 1 && partner < 0; ++dz) {
            auto it = cells.find({c0[0] + dx, c0[1] + dy, c0[2] + dz});
            if (it == cells.end()) continue;
            for (int32_t j : it->second) {
              double dist = 0.0;
              for (int k = 0; k < 3; ++k) dist += std::pow(x0[3 * i + k] - x0[3 * j + k], 2);
              if (j != i && std::sqrt(dist) <= tol) { partner = j; break; }
            }
          }
      if (partner < 0) continue;
      TiedNode t;
      t.slave = i;
      t.master = {partner, partner, partner, partner};
      t.n = {1.0, 0.0, 0.0, 0.0};
      t.n_masters = 1;
      t.eppf = tb.eppf;
      tied.push_back(t);
    }
  }
  if (tied.empty()) return;
  // Snapped slaves (non-_OFFSET ties) moved onto their segments: that is the reference now,
  // and a tied node starts with its segment's velocity.
  x0 = x;
  for (const auto& t : tied)
    for (int k = 0; k < 3; ++k) {
      double vs = 0.0;
      for (int c = 0; c < t.n_masters; ++c) vs += t.n[c] * v[3 * t.master[c] + k];
      v[3 * t.slave + k] = vs;
    }
  f_tie.assign(3 * nn, 0.0);
  update_tie_mass();
  // Elements touching each tie-break pair, for the EPPF release check.
  tie_elems.assign(tied.size(), {});
  bool any_eppf = false;
  for (const auto& t : tied) any_eppf = any_eppf || t.eppf > 0.0;
  if (any_eppf) {
    std::unordered_map<int32_t, std::vector<size_t>> of_node;
    for (size_t k = 0; k < tied.size(); ++k)
      if (tied[k].eppf > 0.0) {
        of_node[tied[k].slave].push_back(k);
        of_node[tied[k].master[0]].push_back(k);
      }
    for (size_t gi = 0; gi < groups.size(); ++gi)
      for (int64_t e = 0; e < groups[gi].n; ++e)
        for (int k = 0; k < groups[gi].npe; ++k)
          if (auto it = of_node.find(groups[gi].conn[e * groups[gi].npe + k]); it != of_node.end())
            for (size_t tk : it->second) tie_elems[tk].push_back({static_cast<int32_t>(gi), e});
  }
}

void Solver::Impl::update_tie_mass() {
  tie_mass.assign(nn, 0.0);
  for (const auto& t : tied) {
    if (t.released) continue;
    for (int a = 0; a < t.n_masters; ++a) tie_mass[t.master[a]] += t.n[a] * m[t.slave];
  }
}

// TIE-BREAK release: once the effective plastic strain of an element at either node reaches
// EPPF the pair is released and both nodes move on their own (EPPF <= 0: never).
void Solver::Impl::check_tie_breaks() {
  bool changed = false;
  for (size_t k = 0; k < tied.size(); ++k) {
    TiedNode& t = tied[k];
    if (t.released || t.eppf <= 0.0) continue;
    for (const auto& [gi, e] : tie_elems[k]) {
      const Group& g = groups[gi];
      if (g.minfo.eps_p_index < 0) continue;
      if (g.mat_state[e * g.minfo.state_size + g.minfo.eps_p_index] >= t.eppf) {
        t.released = true;
        changed = true;
        break;
      }
    }
  }
  if (changed) update_tie_mass();
}

Status Solver::Impl::contact_forces(std::string& why) {
  if (contacts.empty()) return Status::ok;
  if (surfaces_dirty) rebuild_surfaces();
  // Shell segments follow the current thickness (+-t/2 surfaces), refreshed as often as the
  // automatic bucket sort runs: thickness changes slowly next to the motion.
  if (contact_shells && cycle % kThicknessRefresh == 0) {
    const auto sources = element_sources();
    for (auto& c : contacts) {
      refresh_thickness(c.surf_a, sources);
      if (c.has_b) refresh_thickness(c.surf_b, sources);
    }
  }
  std::fill(f_con.begin(), f_con.end(), 0.0);
  contact_dt = std::numeric_limits<double>::infinity();
  for (auto& c : contacts) {
    // *CONTACT_ BT/DT: no force (and no step bound) outside the birth-death window.
    const bool was_active = c.active;
    c.active = t >= c.def->birth && t <= c.def->death;
    if (!c.active) {
      for (double& r : c.resultant) r = 0.0;
      if (sleout && was_active) c.side.idle();
      continue;
    }
    ContactStep st;
    st.nodes = NodalView{static_cast<int32_t>(nn), x.data(), v.data(), x0.data()};
    st.mass = m.data();
    st.dt = dt_prev;
    st.cycle = cycle;
    st.force = f_con.data();
    Status s = Status::ok;
    if (!was_active || c.contact->needs_search(st)) s = c.contact->search(st);
    if (sleout) c.side.before(f_con.data());
    // A fresh run's first cycle: keep this interface's force of t^0 for book_first_half_step.
    const bool first_half = cycle == 0 && dt_prev == 0.0;
    std::vector<double> f_before;
    if (first_half) f_before = f_con;
    // Initial penetrations, measured by the force itself at t = 0 (reading only), once.
    InitialPenetration initial;
    const bool measure = first_half && !c.initial_checked;
    if (measure) st.initial = &initial;
    if (s == Status::ok) s = c.contact->force(st);
    if (measure && s == Status::ok) {
      c.initial_checked = true;
      const std::string w = initial_penetration_warning(
          *c.def, initial, c.surf_a, c.has_b ? &c.surf_b : nullptr, node_ids,
          [this](int32_t gi, int64_t e) { return groups[gi].ids[e]; }, c.moves_nodes);
      if (!w.empty()) {
        std::fprintf(stderr, "weft: warning: %s\n", w.c_str());
        run_warnings.push_back(w);
      }
    }
    if (first_half) {
      c.f0.clear();
      for (int64_t j = 0; j < 3 * nn; ++j)
        if (f_con[j] != f_before[j]) c.f0.emplace_back(j, f_con[j] - f_before[j]);
    }
    if (s != Status::ok) {
      why = "contact " + std::to_string(c.def->id) + ": " + to_string(s);
      return s;
    }
    if (sleout) c.side.after(f_con.data(), v.data(), dt_prev);
    en.sliding += st.sliding_energy;
    c.sliding += st.sliding_energy;
    for (int k = 0; k < 3; ++k) c.resultant[k] = st.resultant[k];
    if (st.stable_dt < contact_dt) {
      contact_dt = st.stable_dt;
      contact_dt_id = c.def->id;
    }
  }
  return Status::ok;
}

// *LOAD_BODY_X/Y/Z: LS-DYNA's base-acceleration convention, f = -m a(t) along the axis, so
// SF = 9.81 on *LOAD_BODY_Z is gravity pulling towards -z.
void Solver::Impl::body_forces() {
  if (body_loads.empty() && !loads.has_forces()) return;
  std::fill(f_ext.begin(), f_ext.end(), 0.0);
  for (const auto& bl : body_loads) {
    const double acc = bl.sf * bl.curve->eval(t);
    for (int64_t i = 0; i < nn; ++i) f_ext[3 * i + bl.dir - 1] -= m[i] * acc;
  }
  // Nodal forces and pressures at t^n on x^n (pressures follow the current segments).
  loads.add_forces(t, x.data(), f_ext.data(),
                   [this](int32_t gi, int64_t e) { return groups[gi].alive[e] != 0; });
}

Energies Solver::Impl::current_energies() const {
  Energies e = en;
  e.internal = e.hourglass = 0.0;
  e.eroded_internal = e.eroded_hourglass = 0.0;
  for (const auto& g : groups) {
    for (int64_t i = 0; i < g.n; ++i) {
      e.internal += g.ie[i];
      e.hourglass += g.hge[i];
    }
    e.eroded_internal += g.eroded_ie;
    e.eroded_hourglass += g.eroded_hge;
  }
  double ke = rigid.empty() ? 0.0 : rigid.kinetic_energy(), ke_orphan = 0.0;
  for (int64_t i = 0; i < nn; ++i) {
    if (rigid_node(i)) continue;  // the body's energy, counted above
    double s = 0.5 * m[i] *
               (v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
    if (has_rot)
      s += 0.5 * rot_inertia[i] *
           (w[3 * i] * w[3 * i] + w[3 * i + 1] * w[3 * i + 1] + w[3 * i + 2] * w[3 * i + 2]);
    // Nodes whose elements have all eroded are free masses: LS-DYNA books their kinetic energy
    // as eroded kinetic energy.
    if (node_alive_elems[i] == 0 && inc_ptr[i + 1] > inc_ptr[i]) ke_orphan += s; else ke += s;
  }
  e.kinetic = ke;
  e.eroded_kinetic = ke_orphan;
  // The external work booked at cycle n is f^n over (x^{n+1} - x^{n-1})/2; the kinetic energy
  // reported is KE^n = 1/2 v^{n-1/2}.M.v^{n+1/2}, which f^n has moved only to x^n: the half
  // step f^n.(x^{n+1} - x^n)/2 still ahead is not work done yet (left in, the balance of a body
  // accelerated from rest is off by about 1/cycles).
  if (!body_loads.empty() || loads.has_forces()) {
    double ahead = 0.0;
    for (int64_t j = 0; j < 3 * nn; ++j) ahead += 0.5 * f_ext[j] * v[j] * dt_next;
    e.external_work -= ahead;
  }
  return e;
}

// Bytes held in the solver's own arrays (capacities), per node and per element (RunResult).
void Solver::Impl::memory_use(double& per_node, double& per_element,
                              double& good_per_element) const {
  auto b = [](const auto& vec) {
    return static_cast<double>(vec.capacity() * sizeof(typename std::decay_t<decltype(vec)>::value_type));
  };
  double nodal = 0.0;
  for (const auto* vec : {&x0, &x, &v, &v_prev, &v_body, &v_damp, &a, &f_ext, &f_int, &m, &f_con,
                          &tie_mass, &f_tie, &good.x, &good.v})
    nodal += b(*vec);
  nodal += b(node_ids) + b(fixed) + b(node_alive_elems) + b(inc_ptr) + b(incidence) +
           static_cast<double>(gather.bytes());
  nodal += static_cast<double>(node_of.size()) * (sizeof(int64_t) + sizeof(int32_t) + 2 * sizeof(void*));
  double elem = b(elem_force);
  int64_t ne = 0;
  for (const auto& g : groups) {
    ne += g.n;
    elem += b(g.ids) + b(g.conn) + b(g.stress) + b(g.mat_state) + b(g.elem_state) + b(g.stable_dt) +
            b(g.ie) + b(g.hge) + b(g.mass_scale) + b(g.nodal_mass) + b(g.alive) +
            b(g.was_alive) + b(g.scratch_thickness);
  }
  double good_elem = 0.0;
  for (size_t gi = 0; gi < good.stress.size(); ++gi)
    good_elem += b(good.stress[gi]) + b(good.mat_state[gi]) + b(good.elem_state[gi]) + b(good.alive[gi]);
  elem += good_elem;
  per_node = nn > 0 ? nodal / static_cast<double>(nn) : 0.0;
  per_element = ne > 0 ? elem / static_cast<double>(ne) : 0.0;
  good_per_element = ne > 0 ? good_elem / static_cast<double>(ne) : 0.0;
}

// ---------------------------------------------------------------------------------------------

Solver::Solver(const Model& model, std::shared_ptr<const Registry> registry, RunOptions options)
    : impl_(std::make_unique<Impl>(model, std::move(registry), std::move(options))) {
  impl_->setup();
}
Solver::~Solver() = default;

double Solver::time() const { return impl_->t; }
std::vector<RigidBodyView> Solver::rigid_bodies() const { return impl_->rigid.views(); }
int64_t Solver::cycle() const { return impl_->cycle; }
double Solver::dt() const { return impl_->dt_prev; }
int64_t Solver::n_nodes() const { return impl_->nn; }
const std::vector<double>& Solver::x() const { return impl_->x; }
const std::vector<double>& Solver::v() const { return impl_->v; }
const std::vector<double>& Solver::mass() const { return impl_->m; }
double Solver::added_mass() const { return impl_->added_mass; }
int64_t Solver::node_index(int64_t id) const {
  auto it = impl_->node_of.find(id);
  return it == impl_->node_of.end() ? -1 : it->second;
}
Energies Solver::energies() const { return impl_->current_energies(); }

bool Solver::element_state(int64_t eid, bool& alive, double stress[6], double& eps_p) const {
  for (auto& g : impl_->groups) {
    for (int64_t e = 0; e < g.n; ++e) {
      if (g.ids[e] != eid) continue;
      alive = g.alive[e] != 0;
      ElementBlock b = impl_->block_view(g, e, 1);
      g.element->global_stress(b, stress);
      eps_p = g.minfo.eps_p_index >= 0
                  ? g.mat_state[e * g.minfo.state_size + g.minfo.eps_p_index]
                  : 0.0;
      return true;
    }
  }
  return false;
}

std::string Solver::erosion_cause(int64_t eid) const {
  for (const auto& g : impl_->groups)
    for (int64_t e = 0; e < g.n; ++e)
      if (g.ids[e] == eid) return g.alive[e] ? std::string() : impl_->erosion_cause(g, e, "not recorded");
  return {};
}

ModelSummary Solver::summary() const {
  ModelSummary s;
  s.nodes = impl_->nn;
  double dmin = std::numeric_limits<double>::infinity();
  for (const auto& g : impl_->groups) {
    PartSummary p;
    p.id = g.part_id;
    p.title = g.part_title;
    p.element = g.element_name;
    p.material = g.material_name;
    p.elements = g.n;
    p.min_dt = std::numeric_limits<double>::infinity();
    for (double mm : g.nodal_mass) p.mass += mm;
    if (g.minfo.rigid) {
      // Rigid: the body's mass (with *PART_INERTIA, TM), no step.
      const int32_t rb = impl_->rigid.body_of_part(g.part_id);
      if (rb >= 0) p.mass = impl_->rigid.mass(rb);
      const int64_t lead = impl_->rigid.merged_into(g.part_id);
      if (lead != 0) p.mass = 0.0;  // in the lead's body (*CONSTRAINED_RIGID_BODIES)
      p.min_dt = 0.0;
      s.elements += g.n;
      s.parts.push_back(p);
      s.element_notes.push_back("part " + std::to_string(g.part_id) + ": rigid body (*MAT_RIGID)" +
                                (lead != 0 ? ", merged into part " + std::to_string(lead) + "'s" : ""));
      continue;
    }
    for (int64_t e = 0; e < g.n; ++e) {
      p.min_dt = std::min(p.min_dt, g.stable_dt[e]);
      if (g.stable_dt[e] < dmin) {
        dmin = g.stable_dt[e];
        s.controlling_element = g.ids[e];
      }
    }
    s.elements += g.n;
    s.parts.push_back(p);
    s.element_notes.push_back("part " + std::to_string(g.part_id) + ": " +
                              g.element->describe());
  }
  if (impl_->loads.lumped_mass() > 0.0)
    s.element_notes.push_back("*ELEMENT_MASS: " + fmt_g(impl_->loads.lumped_mass()) +
                              " lumped on nodes (in the model's mass, not in the part masses)");
  for (const auto& c : impl_->contacts)
    for (const SurfaceOrientation* o : {&c.orient_a, &c.orient_b})
      if (o->on && o->decided && o->components > 0)
        s.element_notes.push_back("contact " + std::to_string(c.def->id) + " (" + c.def->keyword + ") " +
                                  (o == &c.orient_a ? "SURFA" : "SURFB") + ": " + describe(*o));
  s.initial_dt = impl_->tssfac * dmin;
  if (impl_->model.timestep.dtinit > 0) s.initial_dt = std::min(s.initial_dt, impl_->model.timestep.dtinit);
  if (s.initial_dt > 0 && impl_->endtim > 0) s.estimated_cycles = impl_->endtim / s.initial_dt;
  if (impl_->endcyc > 0)
    s.estimated_cycles = s.estimated_cycles > 0 ? std::min<double>(s.estimated_cycles, impl_->endcyc)
                                                : impl_->endcyc;
  return s;
}

// Where the energy check found energy made: a contact whose sliding energy went negative, or
// the part whose energy grew most since the last history output.
std::string Solver::Impl::energy_source(int64_t group) const {
  std::string msg;
  if (echeck.worst_contact() >= 0 && echeck.created() > 0.01 * std::abs(echeck.error()) * echeck.scale()) {
    const ContactRun& c = contacts[echeck.worst_contact()];
    msg += "; contact " + std::to_string(c.def->id) + " (" + c.def->keyword +
           ") made energy: its sliding energy is " + fmt_g(c.sliding);
  }
  if (group >= 0 && group < static_cast<int64_t>(groups.size())) {
    const Group& g = groups[group];
    msg += "; the energy of part " + std::to_string(g.part_id) +
           (g.part_title.empty() ? "" : " '" + g.part_title + "'") +
           " grew most since the last history output";
  }
  return msg;
}

namespace {
// WEFT_ENERGY_LOG=FILE (a diagnostic): every run appends one line of what the energy check
// measured, so that the limits can be judged against a whole suite's runs
// (docs/energy-check.md): status, cycles, final and largest |error|, the largest lasting one,
// the largest growth over kGrowthOutputs rising outputs, whether it warned.
void energy_log(const RunResult& r, const std::string& out_dir, const std::string& title) {
  const char* path = std::getenv("WEFT_ENERGY_LOG");
  if (!path || !*path) return;
  if (FILE* f = std::fopen(path, "a")) {
    const char* st = r.status == RunResult::Status::completed ? "completed"
                     : r.status == RunResult::Status::failed  ? "failed"
                                                              : "interrupted";
    // The command line names the run (a test's --gtest_filter, a weft run's deck).
    std::string cmd;
    if (std::ifstream c("/proc/self/cmdline", std::ios::binary); c)
      for (char ch; c.get(ch);) cmd += ch == '\0' ? ' ' : ch;
    std::fprintf(f, "%s\t%lld\t%+.3e\t%.3e\t%.3e\t%.3e\t%d\t%s\t%s\t%s\n", st,
                 static_cast<long long>(r.cycles), r.energy_error, r.energy_error_max,
                 r.energy_error_lasting, r.energy_error_growth, r.energy_warning ? 1 : 0,
                 out_dir.c_str(), title.c_str(), cmd.c_str());
    std::fclose(f);
  }
}

constexpr const char* kLimitsHint =
    " (*WEFT_ENERGY_CHECK STOP WARN GROWTH, or weft run --energy-error-limit, "
    "--energy-warning-limit, --energy-growth-limit set the limits)";
}  // namespace

// Why the energy check stopped a run: the error, its scale, the criterion (the stop limit held
// for kPersistCycles, or the growth), where energy was made.
std::string Solver::Impl::energy_error_report(int64_t group) const {
  char buf[400];
  if (echeck.exceeded())
    std::snprintf(buf, sizeof buf,
                  "energy error %+.4g of the largest energy so far (%.6g), beyond the limit %g: "
                  "the energy balance is lost",
                  echeck.error(), echeck.scale(), echeck.limit());
  else
    std::snprintf(buf, sizeof buf,
                  "energy error %+.4g of the largest energy so far (%.6g) rose at each of the last "
                  "%d history outputs, by more than the growth limit %g, beyond the warning limit "
                  "%g: energy is being made or lost steadily",
                  echeck.error(), echeck.scale(), EnergyCheck::kGrowthOutputs, echeck.growth_limit(),
                  echeck.warn_limit());
  return buf + energy_source(group) + kLimitsHint;
}

std::string Solver::Impl::energy_warning_report(int64_t group, bool with_source) const {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "energy error %+.4g of the largest energy so far (%.6g) at cycle %lld, beyond the "
                "warning limit %g for %lld cycles: %s; the run goes on",
                echeck.warned_error(), echeck.scale(), static_cast<long long>(echeck.warned_cycle()),
                echeck.warn_limit(), static_cast<long long>(EnergyCheck::kPersistCycles),
                echeck.warned_error() > 0 ? "energy is made from nothing"
                                          : "energy is lost without being booked in any account");
  return buf + (with_source ? energy_source(group) : std::string()) + kLimitsHint;
}

RunResult Solver::run() {
  Impl& I = *impl_;
  // Without an explicit thread count, the team follows the load of the machine (libgomp's
  // dynamic adjustment: cores less the load average), so a busy machine does not make a run
  // wait for threads it cannot schedule. Results do not depend on the team size (forces are
  // gathered per node in a fixed order), so the team may change from one loop to the next.
  I.pending_dt = 0.0;
  I.not_resumable.clear();
  const int dynamic_before = omp_get_dynamic();
  if (I.opt.threads > 0) omp_set_num_threads(I.opt.threads); else omp_set_dynamic(1);
  RunResult res;
  const bool files = I.opt.write_files;
  std::unique_ptr<XdmfWriter> xdmf;
  std::unique_ptr<CsvWriter> glstat, matsum, nodout, rcforc, erosion, rwforc;
  I.wall_forces.resize(I.walls.size() + I.loads.wall_count());
  const std::vector<int64_t> wall_ids = rigid_wall_ids(I.model);  // rwforc.csv's wall column
  std::unique_ptr<EloutWriter> elout;
  std::unique_ptr<SleoutWriter> sleout;

  // IGNORE 0: nodes that start inside a penalty contact's partner surface are moved onto it
  // before anything reads the geometry (the output mesh's reference coordinates included).
  if (I.cycle == 0 && I.dt_prev == 0.0 && !I.initial_moves_done) {
    std::string why;
    if (!I.move_initial_penetrations(res, why)) {
      res.status = RunResult::Status::failed;
      res.message = "t = 0: " + why;
      res.warnings = I.run_warnings;
      I.not_resumable = "the run failed before its first cycle (" + res.message + ")";
      omp_set_dynamic(dynamic_before);
      return res;
    }
  }

  // Output mesh views (static).
  std::vector<std::vector<int64_t>> fam_ids(2), fam_parts(2);
  std::vector<std::vector<int32_t>> fam_conn(2);
  std::vector<std::vector<std::pair<size_t, int64_t>>> fam_members(2);  // (group, element)
  for (size_t gi = 0; gi < I.groups.size(); ++gi) {
    const Group& g = I.groups[gi];
    const int f = g.traits.is_shell ? 0 : 1;
    for (int64_t e = 0; e < g.n; ++e) {
      fam_ids[f].push_back(g.ids[e]);
      fam_parts[f].push_back(g.part_id);
      fam_members[f].push_back({gi, e});
      for (int k = 0; k < g.npe; ++k) fam_conn[f].push_back(g.conn[e * g.npe + k]);
    }
  }
  std::unique_ptr<OutputLock> lock;
  if (files) {
    std::filesystem::create_directories(I.opt.out_dir);
    lock = std::make_unique<OutputLock>(I.opt.out_dir);
    if (!lock->taken_over().empty())
      std::fprintf(stderr, "weft: %s: %s\n", I.opt.out_dir.c_str(), lock->taken_over().c_str());
    MeshView mv;
    mv.n_nodes = I.nn;
    mv.node_ids = I.node_ids.data();
    mv.x0 = I.x0.data();
    const char* names[2] = {"shell", "solid"};
    const int npes[2] = {4, 8};
    for (int f = 0; f < 2; ++f) {
      MeshFamilyView fv;
      fv.name = names[f];
      fv.nodes_per_element = npes[f];
      fv.n = static_cast<int64_t>(fam_ids[f].size());
      fv.conn = fam_conn[f].data();
      fv.element_ids = fam_ids[f].data();
      fv.part_ids = fam_parts[f].data();
      mv.families.push_back(fv);
    }
    xdmf = std::make_unique<XdmfWriter>(I.opt.out_dir, "d3plot", mv);
    glstat = std::make_unique<CsvWriter>(
        I.opt.out_dir + "/glstat.csv",
        std::vector<std::string>{"time", "cycle", "time_step", "kinetic_energy", "internal_energy",
                                 "hourglass_energy", "sliding_interface_energy", "external_work",
                                 "rigidwall_energy", "mass_scaling_energy", "system_damping_energy",
                                 "eroded_kinetic_energy",
                                 "eroded_internal_energy", "eroded_hourglass_energy",
                                 "total_energy", "energy_ratio", "energy_ratio_wo_eroded",
                                 "global_x_velocity", "global_y_velocity", "global_z_velocity",
                                 "nzc", "added_mass", "percent_increase", "energy_error"});
    matsum = std::make_unique<CsvWriter>(
        I.opt.out_dir + "/matsum.csv",
        std::vector<std::string>{"time", "part_id", "internal_energy", "kinetic_energy",
                                 "hourglass_energy", "x_momentum", "y_momentum", "z_momentum",
                                 "eroded_internal_energy", "eroded_hourglass_energy"});
    if (!I.contacts.empty())
      rcforc = std::make_unique<CsvWriter>(
          I.opt.out_dir + "/rcforc.csv",
          std::vector<std::string>{"time", "contact_id", "x_force", "y_force", "z_force"});
    if (I.wall_forces.size() > 0)  // time/wall_forces.h: numbering, sign, normal
      rwforc = std::make_unique<CsvWriter>(
          I.opt.out_dir + "/rwforc.csv",
          std::vector<std::string>{"time", "wall", "normal_force", "x_force", "y_force", "z_force"});
    // Written by every run (a header only when nothing erodes), so a script can rely on it.
    erosion = std::make_unique<CsvWriter>(
        I.opt.out_dir + "/erosion.csv",
        std::vector<std::string>{"time", "cycle", "element_id", "part_id", "criterion", "value"});
    if (!I.history_nodes.empty())
      nodout = std::make_unique<CsvWriter>(
          I.opt.out_dir + "/nodout.csv",
          std::vector<std::string>{"time", "node_id", "x_displacement", "y_displacement",
                                   "z_displacement", "x_velocity", "y_velocity", "z_velocity",
                                   "x_acceleration", "y_acceleration", "z_acceleration"});
    if (!I.history_elements.empty()) elout = std::make_unique<EloutWriter>(I.opt.out_dir + "/elout.csv");
    if (I.sleout) sleout = std::make_unique<SleoutWriter>(I.opt.out_dir + "/sleout.csv");
  }

  auto write_state = [&]() {
    if (!xdmf) return;
    StateView sv;
    sv.time = I.t;
    sv.cycle = I.cycle;
    sv.x = I.x.data();
    sv.v = I.v.data();
    std::vector<std::vector<uint8_t>> alive(2);
    std::vector<std::vector<double>> sig(2), epsp(2), thick(2);
    std::vector<std::vector<std::vector<double>>> extra(2);  // io/state_fields.h
    for (int f = 0; f < 2; ++f) {
      const size_t ne = fam_ids[f].size();
      alive[f].resize(ne);
      sig[f].resize(6 * ne);
      epsp[f].resize(ne);
      thick[f].resize(ne);
      for (size_t k = 0; k < ne; ++k) {
        auto [gi, e] = fam_members[f][k];
        Group& g = I.groups[gi];
        alive[f][k] = g.alive[e];
        ElementBlock b = I.block_view(g, e, 1);
        g.element->global_stress(b, &sig[f][6 * k]);
        g.element->thickness(b, &thick[f][k]);
        epsp[f][k] = g.minfo.eps_p_index >= 0
                         ? g.mat_state[e * g.minfo.state_size + g.minfo.eps_p_index]
                         : 0.0;
      }
      sv.families.push_back({alive[f].data(), sig[f].data(), epsp[f].data(), thick[f].data(), {}});
      for (const char* name : kStateCellFields) {
        std::vector<double> vals(ne, std::numeric_limits<double>::quiet_NaN());
        bool any = false;
        for (size_t k = 0; k < ne; ++k) {
          auto [gi, e] = fam_members[f][k];
          const Group& g = I.groups[gi];
          const int32_t ss = g.minfo.state_size, idx = state_index(g.minfo.state_names, name);
          if (idx < 0 || idx >= ss || static_cast<int64_t>(g.mat_state.size()) != g.n * ss) continue;
          vals[k] = g.mat_state[e * ss + idx];
          any = true;
        }
        if (!any) continue;
        extra[f].push_back(std::move(vals));
        sv.families.back().cell_fields.push_back({name, extra[f].back().data()});
      }
    }
    xdmf->write_state(sv);
  };
  int64_t grew_most = -1;  // group whose energy grew most since the previous history output
  // The erosion events since the last history output. criterion: the material law's own
  // (MaterialInfo::failure_criterion) or the core's (ERODE, PSFAIL); value: the law's criterion
  // variable as it left it (empty if it declares none: never 'nan'), the step over the
  // initial step for ERODE, empty for PSFAIL.
  auto write_erosion = [&]() {
    if (!erosion) {
      I.erosion_written = I.erosion_log.size();
      return;
    }
    char b[40];
    for (; I.erosion_written < I.erosion_log.size(); ++I.erosion_written) {
      const auto& ev = I.erosion_log[I.erosion_written];
      const Group& g = I.groups[ev.group];
      std::string why, val;
      if (ev.why == 1) {
        why = "ERODE: element step below DTMIN x initial step";
      } else if (ev.why == 2) {
        why = "PSFAIL: inverted solid";
      } else {
        // The point's own cause (MaterialInfo::erosion_cause_index: MAT_024 FAIL, MAT_015
        // damage, *MAT_ADD_EROSION's criterion) first, then the law's declared criterion.
        why = "material " + g.material_name + ": ";
        if (ev.cause > 0) {
          why += to_string(static_cast<ErosionCause>(ev.cause));
          if (!g.minfo.failure_criterion.empty()) why += " (" + g.minfo.failure_criterion + ")";
        } else {
          why += g.minfo.failure_criterion.empty() ? std::string("criterion not declared by the plugin")
                                                   : g.minfo.failure_criterion;
        }
      }
      if (ev.why != 2 && std::isfinite(ev.value)) {
        std::snprintf(b, sizeof b, "%.9g", ev.value);
        val = b;
      }
      std::snprintf(b, sizeof b, "%.17g", ev.t);
      erosion->text_row({b, std::to_string(ev.cycle), std::to_string(ev.element),
                         std::to_string(ev.part), why, val});
    }
  };
  auto write_histories = [&](double ke) {
    write_erosion();
    Energies e = I.current_energies();
    // Kinetic energy at t^n is the mean of the half-step values (computed in the update). NaN:
    // none computed; a negative KE^n = 1/2 v^{n-1/2}.M.v^{n+1/2} is real (a prescribed
    // velocity that reverses in one step) and the balance needs it.
    if (!std::isnan(ke)) e.kinetic = ke - e.eroded_kinetic;
    if (I.cycle == 0 && I.dt_prev == 0.0) {
      // The row at t^0 of a fresh run: no work has been done yet. The first step is a half
      // step from v^0 (v^{1/2} = v^0 + dt/2 a^0), so KE at t^0 is 1/2 v^0.M.v^0, the initial
      // kinetic energy; 1/2 v^0.M.v^{1/2} (KE^n's form, right from cycle 1 on) holds part of
      // the first step's force work, which no account has booked at t^0 (+0.31 energy error
      // on a moving block loaded at t = 0), and the constraint kicks of cycle 0 have booked
      // their first halves. Both are in the balance from the next row on.
      e.kinetic = I.en.initial_total - e.eroded_kinetic;
      e.external_work = I.en_t0.external_work;
      e.rigidwall = I.en_t0.rigidwall;
      e.damping = I.en_t0.damping;
      e.mass_scaling = I.en_t0.mass_scaling;
    }

    e.initial_total = I.en.initial_total;
    res.energies = e;
    std::vector<double> sliding(I.contacts.size());
    for (size_t c = 0; c < I.contacts.size(); ++c) sliding[c] = I.contacts[c].sliding;
    // The first row of a restored run is not an output of the uninterrupted run: measured, not
    // taken by the check (EnergyCheck::peek).
    // Only the regular outputs (at the history interval) feed the check: a row forced by the
    // end of a run, or the first row of a restarted one, is measured but not taken, so that a
    // run stopped, saved and restarted judges at the same outputs as the uninterrupted one.
    const double due_at = I.restored_row ? I.restored_next_hist : I.next_hist;
    const bool own_row = I.t < due_at * (1 - 1e-12);
    res.energy_error = own_row ? I.echeck.peek(e, sliding) : I.echeck.observe(e, sliding, I.cycle);
    I.restored_row = false;
    res.energy_error_max = I.echeck.max_abs_error();
    res.energy_error_lasting = I.echeck.lasting_max();
    res.energy_error_growth = I.echeck.growth_max();
    // Per part: matsum's row, and the growth of its energy since the last output.
    std::vector<double> part_energy(I.groups.size());
    grew_most = -1;
    double growth_max = -std::numeric_limits<double>::infinity();
    for (size_t gi = 0; gi < I.groups.size(); ++gi) {
      const Group& g = I.groups[gi];
      double ie = 0, hg = 0, kep = 0, mom[3] = {0, 0, 0};
      for (int64_t el = 0; el < g.n; ++el) {
        ie += g.ie[el];
        hg += g.hge[el];
        for (int k = 0; k < g.npe; ++k) {
          const int32_t nd = g.conn[el * g.npe + k];
          const double mm = g.nodal_mass[el * g.npe + k] * g.mass_scale[el];
          const double* vv = &I.v[3 * nd];
          kep += 0.5 * mm * (vv[0] * vv[0] + vv[1] * vv[1] + vv[2] * vv[2]);
          for (int c = 0; c < 3; ++c) mom[c] += mm * vv[c];
          if (g.traits.rotational_dofs) {
            const double ii = g.nodal_inertia[el * g.npe + k] * g.mass_scale[el];
            const double* ww = &I.w[3 * nd];
            kep += 0.5 * ii * (ww[0] * ww[0] + ww[1] * ww[1] + ww[2] * ww[2]);
          }
        }
      }
      if (g.minfo.rigid) {
        // The rigid body's energy and momentum, once (with its extra nodes), not its nodes'.
        const int32_t rb = I.rigid.body_of_part(g.part_id);
        kep = rb >= 0 ? I.rigid.kinetic_energy(rb) : 0.0;
        const auto p = rb >= 0 ? I.rigid.momentum(rb) : std::array<double, 3>{};
        for (int c = 0; c < 3; ++c) mom[c] = p[c];
      }
      part_energy[gi] = ie + hg + kep;
      const double growth =
          part_energy[gi] - (gi < I.part_energy_prev.size() ? I.part_energy_prev[gi] : 0.0);
      if (growth > growth_max) {
        growth_max = growth;
        grew_most = static_cast<int64_t>(gi);
      }
      if (matsum)
        matsum->row({I.t, static_cast<double>(g.part_id), ie, kep, hg, mom[0], mom[1], mom[2],
                     g.eroded_ie, g.eroded_hge});
    }
    I.part_energy_prev = std::move(part_energy);
    if (!glstat) return;
    double p[3] = {0, 0, 0}, mtot = 0;
    for (int64_t i = 0; i < I.nn; ++i) {
      if (I.rigid_node(i)) continue;  // rigid bodies: their own mass and momentum, below
      for (int k = 0; k < 3; ++k) p[k] += I.m[i] * I.v[3 * i + k];
      mtot += I.m[i];
    }
    if (!I.rigid.empty()) {
      const auto pr = I.rigid.momentum();
      for (int k = 0; k < 3; ++k) p[k] += pr[k];
      mtot += I.rigid.mass();
    }
    const double eroded = e.eroded_internal + e.eroded_hourglass + e.eroded_kinetic;
    const double ref = e.initial_total + e.external_work;
    glstat->row({I.t, static_cast<double>(I.cycle), I.dt_next, e.kinetic, e.internal, e.hourglass,
                 e.sliding, e.external_work, e.rigidwall, e.mass_scaling, e.damping,
                 e.eroded_kinetic,
                 e.eroded_internal,
                 e.eroded_hourglass, e.total(), e.ratio(),
                 ref != 0 ? (e.total() - eroded) / ref : 1.0, mtot > 0 ? p[0] / mtot : 0,
                 mtot > 0 ? p[1] / mtot : 0, mtot > 0 ? p[2] / mtot : 0,
                 static_cast<double>(I.controlling_id), I.added_mass,
                 I.initial_mass > 0 ? 100.0 * I.added_mass / I.initial_mass : 0.0,
                 res.energy_error});
    if (rcforc)
      for (const auto& c : I.contacts)
        rcforc->row({I.t, static_cast<double>(c.def->id), c.resultant[0], c.resultant[1],
                     c.resultant[2]});
    if (rwforc)
      for (size_t w = 0; w < I.wall_forces.size(); ++w) {
        const auto& f = I.wall_forces.force(w);
        rwforc->row({I.t, static_cast<double>(w < wall_ids.size() ? wall_ids[w] : int64_t(w + 1)), f[0],
                     f[1], f[2], f[3]});
      }
    if (nodout)
      for (int32_t i : I.history_nodes)
        nodout->row({I.t, static_cast<double>(I.node_ids[i]), I.x[3 * i] - I.x0[3 * i],
                     I.x[3 * i + 1] - I.x0[3 * i + 1], I.x[3 * i + 2] - I.x0[3 * i + 2],
                     I.v[3 * i], I.v[3 * i + 1], I.v[3 * i + 2], I.a[3 * i], I.a[3 * i + 1],
                     I.a[3 * i + 2]});
    if (elout)
      for (const auto& [gi, el] : I.history_elements) {
        Group& g = I.groups[gi];
        EloutRow r;
        r.element = g.ids[el];
        r.part = g.part_id;
        r.shell = g.traits.is_shell;
        r.alive = g.alive[el] != 0;
        ElementBlock b = I.block_view(g, el, 1);
        g.element->global_stress(b, r.stress);
        g.element->thickness(b, &r.thickness);
        if (g.minfo.eps_p_index >= 0) r.eps_p = g.mat_state[el * g.minfo.state_size + g.minfo.eps_p_index];
        r.internal_energy = g.ie[el];
        elout->write(I.t, r);
      }
    if (sleout)
      for (const auto& c : I.contacts) sleout->write(I.t, c.def->id, c.side.energy_a, c.side.energy_b, c.sliding);
  };

  // Output intervals: LS-DYNA writes nothing that was not requested; weft defaults to 100
  // history rows and 20 states so a plain deck still leaves something to look at.
  const double span = I.endtim > 0 ? I.endtim : 0.0;
  const double d3_dt = I.model.output.d3plot_dt > 0 ? I.model.output.d3plot_dt : span / 20;
  double hist_dt = I.model.output.glstat_dt;
  if (I.model.output.matsum_dt > 0) hist_dt = hist_dt > 0 ? std::min(hist_dt, I.model.output.matsum_dt) : I.model.output.matsum_dt;
  if (I.model.output.rcforc_dt > 0) hist_dt = hist_dt > 0 ? std::min(hist_dt, I.model.output.rcforc_dt) : I.model.output.rcforc_dt;
  if (I.model.output.nodout_dt > 0) hist_dt = hist_dt > 0 ? std::min(hist_dt, I.model.output.nodout_dt) : I.model.output.nodout_dt;
  for (double dt_o : {I.model.output.elout_dt, I.model.output.sleout_dt, I.model.output.rwforc_dt})
    if (dt_o > 0) hist_dt = hist_dt > 0 ? std::min(hist_dt, dt_o) : dt_o;
  if (hist_dt <= 0) hist_dt = span / 100;
  double next_d3 = 0.0, next_hist = 0.0;
  I.next_hist = 0.0;

  // Signals: finish the cycle, write the state and histories, then leave.
  g_signal.store(0);
  auto old_int = std::signal(SIGINT, weft_on_signal);
  auto old_term = std::signal(SIGTERM, weft_on_signal);

  const bool tty = isatty(STDERR_FILENO);
  const int progress = I.opt.progress < 0 ? (tty ? 2 : 1) : I.opt.progress;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_print = wall0;
  double next_log_frac = 0.1;

  // How far each output file had got at the last good state: a failed run cuts them back
  // there, so its histories and states end where its final state is.
  struct OutputMarks {
    uint64_t glstat = 0, matsum = 0, nodout = 0, rcforc = 0, erosion = 0, elout = 0, sleout = 0, rwforc = 0;
    int64_t states = 0;
  } good_marks;
  auto output_marks = [&]() {
    OutputMarks mk;
    if (glstat) mk.glstat = glstat->size();
    if (matsum) mk.matsum = matsum->size();
    if (nodout) mk.nodout = nodout->size();
    if (rcforc) mk.rcforc = rcforc->size();
    if (rwforc) mk.rwforc = rwforc->size();
    if (erosion) mk.erosion = erosion->size();
    if (elout) mk.elout = elout->size();
    if (sleout) mk.sleout = sleout->size();
    if (xdmf) mk.states = xdmf->states_written();
    return mk;
  };

  std::string why;
  bool stop_asked = false;  // RunOptions::stop_when said so
  auto loop0 = std::chrono::steady_clock::now();  // start of the cycle loop (RunResult::timing)
  std::clock_t cpu0 = std::clock();
  try {
  // Global step check: the element steps are local estimates; on distorted cells, free
  // corners and edges of small blocks and with hourglass stiffness they can lie above the
  // critical step of the assembled model (measured up to 1.2x on random distorted meshes, see
  // tests/verification/test_critical_step.cpp), where a mode grows from round-off. At the first
  // cycle (and every step_check_interval cycles) the largest frequency of the linearised model is
  // estimated (time/critical_step.h, the measurement of `weft check --critical-step`) and the
  // element steps are scaled so that TSSFAC 1 stays kStepMargin below the critical step. On
  // regular meshes the scale stays within a few percent of 1 (the check only ever lowers it).
  const bool can_check = I.opt.step_check && !I.groups.empty();
  auto check_due = [&](int64_t cycle) {
    if (!can_check) return false;
    if (cycle == 0) return true;
    return I.opt.step_check_interval > 0 && cycle % I.opt.step_check_interval == 0;
  };
  bool step_note_printed = false;
  auto global_step_check = [&]() -> bool {
    // First one Lanczos run at dt = the element step: the fixed-point map g(dt) =
    // 2/sqrt(lambda(dt)) grows with dt, so g(dt_element) >= dt_element / kStepMargin already
    // proves dt_element below the critical step with the margin (the common case, 20-60
    // operator applications); only otherwise is the fixed point solved, going on from that
    // run (accept_ratio: one call, the figures of the former two, half the applications).
    CriticalStepOptions co;
    co.lanczos_steps = 20;
    co.restarts = 2;
    co.tolerance = 1e-3;
    co.damped_only = true;
    co.fixed_point_tolerance = 1e-3;
    co.fixed_point_steps = 6;
    co.accept_ratio = kStepMargin;
    // The top Ritz value converges from below: lambda_max <= theta (1 + relative residual).
    const auto scale_of = [](double dt_critical, double residual, double dt_element) {
      const double dt_safe = dt_critical / std::sqrt(1.0 + residual);
      const double ratio = dt_element / dt_safe;
      return std::pair{ratio, std::min(1.0, kStepMargin / ratio)};
    };
    // The mode's element is named only by the note below (one operator application saved
    // where it is not printed). dt_start is the element step dt_element.
    const LocateIf locate_if = [&](double dt_critical, double residual, double dt_start) {
      return !step_note_printed && I.opt.progress != 0 && dt_critical > 0.0 && dt_start > 0.0 &&
             std::isfinite(dt_start) && scale_of(dt_critical, residual, dt_start).second < 1.0;
    };
    CriticalStep c = I.critical_step(co, locate_if);
    ++res.step_checks;
    if (!(c.dt_critical > 0.0) || !(c.dt_element > 0.0) || !std::isfinite(c.dt_element)) return false;
    const auto [ratio, scale] = scale_of(c.dt_critical, c.residual, c.dt_element);
    res.step_ratio_max = std::max(res.step_ratio_max, ratio);
    const bool changed = scale != I.step_scale;
    I.step_scale = scale;
    res.step_scale = scale;
    if (scale < 1.0 && !step_note_printed && I.opt.progress != 0) {
      step_note_printed = true;
      std::fprintf(stderr,
                   "weft: cycle %lld: the element step is %.3f x the critical step of the mesh "
                   "(mode at element %lld, part %lld); element steps scaled by %.4f\n",
                   static_cast<long long>(I.cycle), ratio, static_cast<long long>(c.element_id),
                   static_cast<long long>(c.element_part), scale);
    }
    return changed;
  };

  // Phase clock (RunResult::timing): lap() books the time since the last lap.
  I.timing = RunResult::Timing{};
  loop0 = std::chrono::steady_clock::now();
  cpu0 = std::clock();
  auto mark = loop0;
  auto lap = [&mark]() {
    const auto now = std::chrono::steady_clock::now();
    const double d = std::chrono::duration<double>(now - mark).count();
    mark = now;
    return d;
  };
  for (;;) {
    // 1. internal forces at x^n from v^{n-1/2}
    Status st = I.compute_forces(why);
    lap();  // compute_forces books its kernels (elements) and gather (assembly) itself
    if (!I.tied.empty()) I.check_tie_breaks();
    I.body_forces();
    I.timing.nodal += lap();
    if (st == Status::ok) st = I.contact_forces(why);
    I.timing.contact += lap();
    if (st != Status::ok) {
      res.status = RunResult::Status::failed;
      res.message = "cycle " + std::to_string(I.cycle) + ", time " + fmt_g(I.t) + ": " + why;
      break;
    }
    // 2. the next step
    double dt_new = I.pick_dt(why);
    I.timing.step += lap();
    if (dt_new > 0.0 && check_due(I.cycle) && global_step_check()) dt_new = I.pick_dt(why);
    I.timing.step_check += lap();
    if (dt_new <= 0.0) {
      res.status = RunResult::Status::failed;
      res.message = "cycle " + std::to_string(I.cycle) + ", time " + fmt_g(I.t) + ": " + why;
      break;
    }
    if (I.cycle == 0) {
      I.dt_initial = dt_new;
      // Mass added before the first cycle belongs to the initial model.
      I.en.initial_total = I.kinetic_energy();
      I.en_t0 = I.en;
    }
    I.dt_next = dt_new;
    const bool finish = (I.endtim > 0 && I.t >= I.endtim * (1 - 1e-12)) ||
                        (I.endcyc > 0 && I.cycle >= I.endcyc) || g_signal.load() != 0 ||
                        stop_asked;
    const bool hist_due = finish || I.t >= next_hist * (1 - 1e-12);
    const bool state_due = finish || I.t >= next_d3 * (1 - 1e-12);
    // 3. velocities v^{n+1/2}, constraints
    const double dt_avg = 0.5 * (I.dt_prev + dt_new);
    const bool body = !I.body_loads.empty() || I.loads.has_forces();
    if (body) I.v_body = I.v;
    const bool first_half = I.cycle == 0 && I.dt_prev == 0.0;  // a fresh run's half step
    std::vector<double> v_t0, w_t0;
    if (first_half) {
      v_t0 = I.v;
      if (I.has_rot) w_t0 = I.w;
    }
    I.update_velocities(dt_avg, hist_due);
    if (!I.rigid.empty())
      I.rigid.step(dt_avg, dt_new, I.x, I.f_ext.data(), I.f_con.data(), I.f_int.data(),
                   I.has_rot ? I.m_int.data() : nullptr, I.v, I.a, I.has_rot ? I.w.data() : nullptr,
                   hist_due, I.t + dt_new);
    if (I.rigid.has_motions()) I.en.external_work += I.rigid.take_prescribed_work();
    I.apply_constraints(dt_avg, dt_new, I.t + dt_new);
    if (body) {
      // Work of f_ext^n over (x^{n+1} - x^{n-1})/2, the term of the discrete energy balance.
      // The first cycle (dt_prev 0) is a half step, v^{1/2} = v^0 + dt_avg a^0 (dt_avg =
      // dt/2): f^0 does 1/2 dt_avg f^0.(v^0 + v^{1/2}), which is what KE^1 - KE(t^0) holds.
      // Booked as f^0.v^{1/2} dt/2 it was off by 1/4 dt f^0.(v^{1/2} - v^0), which a load
      // that starts at full value makes large: -3.5 % for the rest of the run on a moving
      // block loaded at t = 0, 1e-4 with this.
      const double before = I.dt_prev > 0.0 ? I.dt_prev : dt_avg, after = I.dt_prev > 0.0 ? dt_new : dt_avg;
      double w = 0.0;
      for (int64_t j = 0; j < 3 * I.nn; ++j)
        w += 0.5 * I.f_ext[j] * (I.v_body[j] * before + I.v[j] * after);
      I.en.external_work += w;
    }
    if (hist_due) I.finish_kinetic_energy();
    // Non-finite accelerations mean the model blew up: stop before writing garbage.
    double check = 0.0;
    for (int64_t i = 0; i < 3 * I.nn; i += 1 + 3 * I.nn / 4096) check += I.v[i];
    if (!std::isfinite(check)) {
      res.status = RunResult::Status::failed;
      res.message = "cycle " + std::to_string(I.cycle) + ", time " + fmt_g(I.t) +
                    ": non-finite nodal velocity (controlling element " +
                    std::to_string(I.controlling_id) + ")";
      break;
    }
    I.timing.nodal += lap();
    // 4. outputs at t^n
    if (hist_due) {
      const bool warned_before = I.echeck.warned();
      write_histories(I.ke_cycle);
      if (!warned_before && I.echeck.warned()) {
        // Once, when the warning limit has first held for kPersistCycles; the run goes on.
        I.energy_warning_text = "cycle " + std::to_string(I.cycle) + ", time " + fmt_g(I.t) + ": " +
                                I.energy_warning_report(grew_most);
        std::fprintf(stderr, "weft: warning: %s\n", I.energy_warning_text.c_str());
        I.run_warnings.push_back(I.energy_warning_text);
      }
      res.energy_warning = I.echeck.warned();
      res.energy_warning_text = I.energy_warning_text;
      next_hist = next_output(I.t, hist_dt);
      I.next_hist = next_hist;
      // ENDMAS, ENDENG, and the energy check (time/energy_check.h), which replaces the energy
      // ratio as the guard: the ratio says nothing when the initial energy is zero and nothing
      // when contact makes energy and books it as negative sliding energy. The row just
      // written shows what stopped the run.
      if (I.endmas > 0.0 && I.initial_mass > 0.0 &&
          100.0 * I.added_mass / I.initial_mass > I.endmas) {
        res.status = RunResult::Status::failed;
        res.message = "cycle " + std::to_string(I.cycle) + ", time " + fmt_g(I.t) +
                      ": mass scaling added " + fmt_g(100.0 * I.added_mass / I.initial_mass) +
                      " % of the mass, more than ENDMAS = " + fmt_g(I.endmas) + " %";
        break;
      }
      const double ratio = res.energies.ratio();
      if (I.endeng > 0.0 && (!std::isfinite(ratio) || std::abs(ratio - 1.0) > 0.01 * I.endeng)) {
        res.status = RunResult::Status::failed;
        res.message = "cycle " + std::to_string(I.cycle) + ", time " + fmt_g(I.t) +
                      ": energy ratio " + fmt_g(ratio) + " changed by more than ENDENG percent (" +
                      fmt_g(I.endeng) + ")";
        break;
      }
      if (I.echeck.stop()) {
        res.status = RunResult::Status::failed;
        res.message = "cycle " + std::to_string(I.cycle) + ", time " + fmt_g(I.t) + ": " +
                      I.energy_error_report(grew_most);
        break;
      }
      // At most every 16 cycles: the copy costs about one element-state pass.
      if (!I.good.valid || I.cycle - I.good.cycle >= 16) {
        I.keep_good_state();
        good_marks = output_marks();
      }
    }
    if (state_due) {
      write_state();
      next_d3 = next_output(I.t, d3_dt);
    }
    if (finish) {
      if (g_signal.load() != 0) {
        res.status = RunResult::Status::interrupted;
        res.message = "interrupted by signal " + std::to_string(g_signal.load()) + " at cycle " +
                      std::to_string(I.cycle) + ", time " + fmt_g(I.t);
      }
      break;
    }
    // After the row at t^0 (the state before any work) is written.
    if (first_half) I.book_first_half_step(v_t0, w_t0, dt_avg);
    I.timing.output += lap();
    // 5. positions x^{n+1}
#pragma omp parallel for schedule(static)
    for (int64_t j = 0; j < 3 * I.nn; ++j) I.x[j] += dt_new * I.v[j];
    if (!I.rigid.empty()) I.rigid.advance();  // the bodies' pose at t^{n+1}, with the nodes'
    I.t += dt_new;
    I.dt_prev = dt_new;
    ++I.cycle;
    I.timing.nodal += lap();
    if (I.opt.on_cycle) I.opt.on_cycle(*this);
    if (I.opt.stop_when && I.opt.stop_when(*this)) stop_asked = true;

    if (progress && (I.cycle & 63) == 0) {
      const auto now = std::chrono::steady_clock::now();
      const double wall = std::chrono::duration<double>(now - wall0).count();
      const double frac = I.endtim > 0 ? I.t / I.endtim
                                       : static_cast<double>(I.cycle) / std::max<int64_t>(1, I.endcyc);
      const bool print_tty = progress == 2 && std::chrono::duration<double>(now - last_print).count() > 0.5;
      const bool print_log = progress == 1 && frac >= next_log_frac;
      if (print_tty || print_log) {
        const double eta = frac > 0 ? wall * (1 - frac) / frac : 0.0;
        // Ratio and error of the last history output (the error needs the half-step
        // kinetic energy, which only a history cycle computes).
        std::fprintf(stderr,
                     "%scycle %lld  t %.4e  dt %.3e  energy ratio %.4f  error %+.1e  %3.0f%%  "
                     "ETA %02d:%02d%s",
                     print_tty ? "\r" : "", static_cast<long long>(I.cycle), I.t, dt_new,
                     res.energies.ratio(), res.energy_error, 100 * frac,
                     static_cast<int>(eta) / 60, static_cast<int>(eta) % 60,
                     print_tty ? "  " : "\n");
        std::fflush(stderr);
        last_print = now;
        while (next_log_frac <= frac) next_log_frac += 0.1;
      }
    }
    I.timing.output += lap();  // on_cycle / stop_when callbacks and the progress line
  }
  } catch (const std::exception& ex) {
    // A result file that cannot be written (a full disk, a removed directory) or any other
    // failure inside the loop ends the run like a blow-up: where it happened, and what is left.
    res.status = RunResult::Status::failed;
    res.message = "cycle " + std::to_string(I.cycle) + ", time " + fmt_g(I.t) + ": " + ex.what();
  }
  if (res.status == RunResult::Status::failed) {
    // Leave the last good state and the histories up to it behind: the rows and states
    // written after it are cut, so nothing of the blow-up stays in the files. The solver's
    // arrays hold that state afterwards; res.cycles/res.time still say where the run failed.
    const double t_fail = I.t;
    const int64_t cycle_fail = I.cycle;
    try {
      if (I.good.valid) {
        I.restore_good_state();
        if (glstat) glstat->truncate(good_marks.glstat);
        if (matsum) matsum->truncate(good_marks.matsum);
        if (nodout) nodout->truncate(good_marks.nodout);
        if (rcforc) rcforc->truncate(good_marks.rcforc);
        if (rwforc) rwforc->truncate(good_marks.rwforc);
        if (erosion) erosion->truncate(good_marks.erosion);
        if (elout) elout->truncate(good_marks.elout);
        if (sleout) sleout->truncate(good_marks.sleout);
        if (xdmf) xdmf->discard_states_from(good_marks.states);
        char tg[32];  // enough digits to find the state in the files
        std::snprintf(tg, sizeof tg, "%.10g", I.t);
        res.message += "; last good state written: cycle " + std::to_string(I.cycle) +
                       ", time " + tg;
      } else {
        write_histories(std::nan(""));
      }
      write_state();
    } catch (const std::exception& ex) {
      res.message += std::string("; the last good state could not be written: ") + ex.what();
    }
    I.t = t_fail;
    I.cycle = cycle_fail;
  }
  if (progress == 2) std::fprintf(stderr, "\n");
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  try {
    if (glstat) glstat->flush();
    if (matsum) matsum->flush();
    if (nodout) nodout->flush();
    if (rcforc) rcforc->flush();
    if (rwforc) rwforc->flush();
    if (erosion) erosion->flush();
    if (elout) elout->flush();
    if (sleout) sleout->flush();
    if (xdmf) xdmf->close();
  } catch (const std::exception& ex) {
    if (res.status == RunResult::Status::completed) res.status = RunResult::Status::failed;
    res.message += std::string(res.message.empty() ? "" : "; ") + "cycle " +
                   std::to_string(I.cycle) + ", time " + fmt_g(I.t) +
                   ": closing the result files failed: " + ex.what();
  }
  if (res.status == RunResult::Status::failed)
    I.not_resumable = "it is the last good state of a failed run (" + res.message + ")";
  else
    I.pending_dt = I.dt_next;  // the loop ends after the velocity update of its last cycle
  omp_set_dynamic(dynamic_before);
  res.cycles = I.cycle;
  res.time = I.t;
  I.timing.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop0).count();
  I.timing.cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  res.timing = I.timing;
  I.memory_use(res.bytes_per_node, res.bytes_per_element, res.good_state_bytes_per_element);
  res.warnings = I.run_warnings;
  res.energy_warning = I.echeck.warned();
  res.energy_warning_text = I.energy_warning_text;
  res.energy_error_lasting = I.echeck.lasting_max();
  res.energy_error_growth = I.echeck.growth_max();
  energy_log(res, I.opt.out_dir, I.model.title);
  return res;
}

// ---------------------------------------------------------------------------------------------
// Critical step (time/critical_step.h). The kernels run on copies of every persistent element
// array, so stresses, histories, stored hourglass forces and energies stay as they were.
CriticalStep Solver::critical_step(const CriticalStepOptions& o) const {
  return impl_->critical_step(o, LocateIf{});
}

CriticalStep Solver::Impl::critical_step(const CriticalStepOptions& o, const LocateIf& locate_if) {
  Impl& I = *this;
  LinearisedModel lm;
  // With rotational dofs (bending shells) the rotations follow the translations: dofs
  // [3n, 6n) are the nodal rotations with the rotary inertia as mass, node_ids repeated.
  const int64_t nt = 3 * I.nn;
  lm.ndof = I.has_rot ? 2 * nt : nt;
  lm.mass.assign(lm.ndof, 0.0);
  lm.free.assign(lm.ndof, 0);
  lm.node_ids = I.node_ids;
  if (I.has_rot) lm.node_ids.insert(lm.node_ids.end(), I.node_ids.begin(), I.node_ids.end());
  for (int64_t j = 0; j < nt; ++j) {
    lm.mass[j] = I.m[j / 3] + (I.tied.empty() ? 0.0 : I.tie_mass[j / 3]);
    lm.free[j] = I.fixed[j] ? 0 : 1;
  }
  if (I.has_rot)
    for (int64_t j = 0; j < nt; ++j) {
      lm.mass[nt + j] = I.rot_inertia[j / 3];
      lm.free[nt + j] = I.fixed_rot[j] ? 0 : 1;
    }
  // A tied node follows its masters (u_s = sum n_c u_c) and passes them its force and mass, as
  // in the cycle: its dofs leave the free set and apply() below maps them.
  for (const auto& t : I.tied)
    if (!t.released)
      for (int k = 0; k < 3; ++k) lm.free[3 * t.slave + k] = 0;
  // A prescribed dof does not take part in a free vibration.
  for (const auto& mo : I.motions)
    if (mo.dof >= 1 && mo.dof <= 3)
      for (int32_t i : mo.nodes) lm.free[3 * i + mo.dof - 1] = 0;
  double lmin = std::numeric_limits<double>::infinity();
  for (const auto& g : I.groups) {
    for (int64_t e = 0; e < g.n; ++e) {
      lm.element_ids.push_back(g.ids[e]);
      lm.element_parts.push_back(g.part_id);
      for (int k = 0; k < g.npe; ++k) {
        const int32_t a = g.conn[e * g.npe + k], b = g.conn[e * g.npe + (k + 1) % g.npe];
        double d2 = 0.0;
        for (int c = 0; c < 3; ++c) d2 += std::pow(I.x[3 * a + c] - I.x[3 * b + c], 2);
        if (d2 > 0.0) lmin = std::min(lmin, std::sqrt(d2));
      }
    }
  }
  lm.n_elements = static_cast<int64_t>(lm.element_ids.size());
  const double amp = o.perturbation * (std::isfinite(lmin) ? lmin : 1.0);

  struct Work {
    std::vector<double> x, v, w, force, moment, fnode[2], mnode[2], u, d;
    // stress, mat_state, elem_state: one block's copy of the reference state (the kernel's
    // in-place update lands there), made just before that block's kernel call, so the copy
    // and the kernel's reads of it stay in cache instead of a whole-array copy per pass.
    std::vector<double> stress, mat_state, elem_state;
    std::vector<std::vector<double>> sdt, ie, hge, scratch;
    std::vector<std::vector<uint8_t>> alive;
    bool alive_changed = true;  // a perturbed state eroded an element: restore alive
  };
  auto w = std::make_shared<Work>();
  w->force.assign(I.elem_force.size(), 0.0);
  w->moment.assign(I.elem_moment.size(), 0.0);
  const size_t ng = I.groups.size();
  for (auto* vv : {&w->sdt, &w->ie, &w->hge, &w->scratch}) vv->resize(ng);
  w->alive.resize(ng);
  auto share_ok = std::make_shared<bool>(true);

  // Element forces at x = x_ref + d, v = d / tau from the reference element state.
  auto forces = [&I, w, share_ok](const std::vector<double>& d, double tau) {
    w->x.resize(3 * I.nn);
    w->v.resize(3 * I.nn);
    for (int64_t j = 0; j < 3 * I.nn; ++j) {
      w->x[j] = I.x[j] + d[j];
      w->v[j] = d[j] / tau;
    }
    // Rotations: rate-form elements see only the angular velocity (rotation / tau).
    if (I.has_rot) {
      w->w.assign(3 * I.nn, 0.0);
      for (int64_t j = 0; j < 3 * I.nn; ++j) w->w[j] = d[3 * I.nn + j] / tau;
    }
    const bool restore_alive = w->alive_changed;
    w->alive_changed = false;
    for (size_t gi = 0; gi < I.groups.size(); ++gi) {
      Group& g = I.groups[gi];
      // Back to the reference state before each evaluation: the kernels read the stress, the
      // material history and their element state. Not the energies: kernels only add to them
      // (no force depends on them), so the copies start from the reference once and then hold
      // sums nobody reads. alive only changes where a perturbation erodes an element (the
      // figures are then flagged below): restored after such a change only. No zeroed
      // scratch either: kernels write it before they read it (element.h), as in the cycle.
      if (w->ie[gi].size() != g.ie.size()) w->ie[gi] = g.ie;
      if (w->hge[gi].size() != g.hge.size()) w->hge[gi] = g.hge;
      if (restore_alive || w->alive[gi].size() != g.alive.size()) w->alive[gi] = g.alive;
      if (w->sdt[gi].size() != static_cast<size_t>(g.n)) w->sdt[gi].assign(g.n, 0.0);
      if (g.minfo.rigid) continue;  // rigid elements have no modes of their own
      const int64_t bs = I.opt.block_size;
      const int64_t nblocks = (g.n + bs - 1) / bs;
      // Serial: a diagnostic, and spinning OpenMP threads cost more than they save on the
      // small models it is run on in tests.
      for (int64_t blk = 0; blk < nblocks; ++blk) {
        const int64_t s = blk * bs, c = std::min(bs, g.n - s);
        const size_t need = static_cast<size_t>(c) * g.traits.scratch_size;
        if (w->scratch[gi].size() < need) w->scratch[gi].assign(need, 0.0);
        ElementBlock b;
        b.n = static_cast<int32_t>(c);
        b.conn = g.conn.data() + s * g.npe;
        b.nodes = NodalView{static_cast<int32_t>(I.nn), w->x.data(), w->v.data(), I.x0.data(),
                            I.has_rot ? w->w.data() : nullptr};
        b.dt = tau;
        b.force = w->force.data() + g.force_offset + s * g.npe * 3;
        if (g.traits.rotational_dofs) b.moment = w->moment.data() + g.force_offset + s * g.npe * 3;
        // The block's reference state (see Work).
        const auto slice = [](const std::vector<double>& from, int64_t at, int64_t len,
                              std::vector<double>& to) {
          to.resize(static_cast<size_t>(std::max<int64_t>(len, 1)));
          std::copy(from.begin() + at, from.begin() + at + len, to.begin());
          return to.data();
        };
        b.stress = slice(g.stress, s * 6, c * 6, w->stress);
        b.mat_state = slice(g.mat_state, s * g.minfo.state_size, c * g.minfo.state_size, w->mat_state);
        b.elem_state =
            slice(g.elem_state, s * g.traits.state_size, c * g.traits.state_size, w->elem_state);
        b.alive = w->alive[gi].data() + s;
        b.stable_dt = w->sdt[gi].data() + s;
        b.internal_energy = w->ie[gi].data() + s;
        b.hourglass_energy = w->hge[gi].data() + s;
        b.scratch = w->scratch[gi].data();
        b.mass_scale = g.mass_scale.data() + s;
        b.material = g.material.get();
        if (g.element->internal_forces(b) != Status::ok) *share_ok = false;
      }
      // Elements that a perturbation killed (erosion) would make the difference meaningless.
      for (int64_t e = 0; e < g.n; ++e)
        if (g.alive[e] && !w->alive[gi][e]) {
          *share_ok = false;
          w->alive_changed = true;
        }
    }
  };

  lm.apply = [&I, w, forces, amp](const std::vector<double>& u_free, double tau,
                                  std::vector<double>& y, std::vector<double>* share) {
    std::vector<double>& u = w->u;  // kept between applications: no allocation per call
    u = u_free;
    for (const auto& t : I.tied) {
      if (t.released) continue;
      for (int k = 0; k < 3; ++k) {
        double us = 0.0;
        for (int c = 0; c < t.n_masters; ++c) us += t.n[c] * u[3 * t.master[c] + k];
        u[3 * t.slave + k] = us;
      }
    }
    double umax = 0.0;
    for (double c : u) umax = std::max(umax, std::fabs(c));
    y.assign(u.size(), 0.0);
    if (share) share->assign(share->size(), 0.0);
    if (!(umax > 0.0)) return;
    const double s = amp / umax;
    std::vector<double>& d = w->d;
    d.resize(u.size());
    std::vector<double> fe_plus, me_plus;
    for (int pass = 0; pass < 2; ++pass) {
      const double sg = pass == 0 ? 1.0 : -1.0;
      for (size_t j = 0; j < u.size(); ++j) d[j] = sg * s * u[j];
      forces(d, tau);
      auto& fn = w->fnode[pass];
      // Each node's sum from +0 in incidence order, as the cycle's gather (every entry set).
      fn.resize(3 * I.nn);
      I.gather.sum(w->force.data(), fn.data());
      if (I.has_rot) {
        auto& mn = w->mnode[pass];
        mn.resize(3 * I.nn);
        I.gather.sum(w->moment.data(), mn.data());
      }
      if (pass == 0 && share) {
        fe_plus = w->force;
        if (I.has_rot) me_plus = w->moment;
      }
    }
    for (int64_t j = 0; j < 3 * I.nn; ++j) y[j] = (w->fnode[0][j] - w->fnode[1][j]) / (2.0 * s);
    if (I.has_rot)
      for (int64_t j = 0; j < 3 * I.nn; ++j)
        y[3 * I.nn + j] = (w->mnode[0][j] - w->mnode[1][j]) / (2.0 * s);
    if (share) {
      int64_t idx = 0;
      for (const auto& g : I.groups)
        for (int64_t e = 0; e < g.n; ++e, ++idx) {
          double acc = 0.0;
          for (int k = 0; k < g.npe; ++k) {
            const int32_t nd = g.conn[e * g.npe + k];
            const size_t off = g.force_offset + (e * g.npe + k) * 3;
            for (int c = 0; c < 3; ++c)
              acc += u[3 * nd + c] * (fe_plus[off + c] - w->force[off + c]) / (2.0 * s);
            if (g.traits.rotational_dofs)
              for (int c = 0; c < 3; ++c)
                acc += u[3 * I.nn + 3 * nd + c] * (me_plus[off + c] - w->moment[off + c]) / (2.0 * s);
          }
          (*share)[idx] = acc;
        }
    }
    // The transpose of the tie map: a tied node's force goes to its masters.
    for (const auto& t : I.tied) {
      if (t.released) continue;
      for (int k = 0; k < 3; ++k) {
        const double fs = y[3 * t.slave + k];
        for (int c = 0; c < t.n_masters; ++c) y[3 * t.master[c] + k] += t.n[c] * fs;
        y[3 * t.slave + k] = 0.0;
      }
    }
  };

  // The step the kernels report at rest (what pick_dt takes at cycle 0 from a stress-free,
  // rigidly moving body), and the element that sets it.
  const double tau0 = I.dt_prev > 0.0 ? I.dt_prev : 1.0;
  forces(std::vector<double>(lm.ndof, 0.0), tau0);
  double dt_el = std::numeric_limits<double>::infinity();
  int64_t who = 0;
  for (size_t gi = 0; gi < I.groups.size(); ++gi) {
    const Group& g = I.groups[gi];
    for (int64_t e = 0; e < g.n; ++e) {
      if (!g.alive[e]) continue;
      const double de = w->sdt[gi][e] * std::sqrt(g.mass_scale[e]);
      if (de < dt_el) {
        dt_el = de;
        who = g.ids[e];
      }
    }
  }
  CriticalStep r = estimate_critical_step(lm, dt_el, o, locate_if);
  r.dt_element = dt_el;
  r.tssfac = I.tssfac;
  r.dt_taken = I.tssfac * dt_el;
  r.element_controlling = who;
  if (!*share_ok)
    r.notes.push_back("an element kernel failed or eroded an element on a perturbed state: "
                      "the figures are not reliable");
  if (!I.contacts.empty())
    r.notes.push_back("contact penalty stiffness not included (it bounds the step on its own)");
  if (!I.walls.empty()) r.notes.push_back("rigid walls not included (one-sided constraints)");
  return r;
}

// ---------------------------------------------------------------------------------------------
// Element values in bulk and the run state (time/run_state.h).

ElementValues Solver::element_values() const {
  Impl& I = *impl_;
  ElementValues out;
  for (auto& g : I.groups) {
    const size_t at = out.ids.size();
    out.ids.insert(out.ids.end(), g.ids.begin(), g.ids.end());
    out.parts.insert(out.parts.end(), static_cast<size_t>(g.n), g.part_id);
    out.alive.insert(out.alive.end(), g.alive.begin(), g.alive.end());
    out.stress.resize(6 * out.ids.size());
    out.eps_p.resize(out.ids.size());
    out.thickness.resize(out.ids.size());
    if (g.n == 0) continue;
    ElementBlock b = I.block_view(g, 0, g.n);
    g.element->global_stress(b, &out.stress[6 * at]);
    g.element->thickness(b, &out.thickness[at]);
    for (int64_t e = 0; e < g.n; ++e)
      out.eps_p[at + e] = g.minfo.eps_p_index >= 0 ? g.mat_state[e * g.minfo.state_size + g.minfo.eps_p_index] : 0.0;
  }
  return out;
}

namespace {
// State names of a layout of `size` doubles: the declared ones, "state<k>" where a plugin
// declares fewer names than it keeps.
std::vector<std::string> state_names(const std::vector<std::string>& declared, int32_t size) {
  std::vector<std::string> v(declared.begin(), declared.begin() + std::min<size_t>(declared.size(), size));
  for (int32_t k = static_cast<int32_t>(v.size()); k < size; ++k) v.push_back("state" + std::to_string(k));
  return v;
}
}  // namespace

RunState Solver::take_state() const {
  Impl& I = *impl_;
  RunState s;
  s.solver_version = WEFT_VERSION_STRING;
  std::map<std::pair<std::string, std::string>, std::string> plugins;
  for (const auto& g : I.groups) {
    const ElementFactory* ef = I.registry->find_element(g.element_name);
    const MaterialFactory* mf = I.registry->find_material(g.material_name);
    plugins[{"element", g.element_name}] = ef ? plugin_version(ef->library) : "unknown";
    plugins[{"material", g.material_name}] = mf ? plugin_version(mf->library) : "unknown";
  }
  for (const auto& c : I.contacts)
    if (const ContactFactory* cf = I.registry->contact_for_keyword(c.def->keyword))
      plugins[{"contact", cf->name}] = plugin_version(cf->library);
  for (const auto& [k, ver] : plugins) s.plugins.push_back({k.first, k.second, ver});
  s.time = I.t;
  s.cycle = I.cycle;
  s.dt_prev = I.dt_prev;
  s.dt_initial = I.dt_initial;
  s.step_scale = I.step_scale;
  s.pending_dt = I.pending_dt;
  s.resumable = I.not_resumable.empty();
  s.not_resumable = I.not_resumable;
  s.rigid_bodies = I.rigid.state();  // pose, V, L (and the next pose of an ended run)
  s.rigid_ke_mid = I.rigid.has_ke_mid();
  // Contact plugins' own history. SOFT = 1 keeps each contact episode's penalty stiffness
  // (m/dt^2 at its start) there: a plugin that cannot give it would, restarted, give a node
  // already in contact the stiffness of the current, smaller step and push it out with energy
  // from nothing (the lead plate restarted at 51 us without it: +48 J in two cycles).
  for (const auto& c : I.contacts) {
    std::vector<double> h;
    const bool saved = c.contact->save_state(h);
    s.contact_state.push_back(std::move(h));
    s.contact_state_saved.push_back(saved ? 1 : 0);
    if (!saved && s.resumable && c.def->fields.get_or("SOFT", 0.0) == 1.0) {
      s.resumable = false;
      s.not_resumable = "contact " + std::to_string(c.def->id) +
                        " uses SOFT = 1 and its plugin cannot give its per-episode penalty stiffness";
    }
  }
  s.node_ids = I.node_ids;
  s.x = I.x;
  s.v = I.v;
  s.x0 = I.x0;
  s.mass = I.m;
  if (I.has_rot) {
    s.w = I.w;
    s.rot_inertia = I.rot_inertia;
  }
  const ElementValues ev = element_values();
  size_t at = 0;
  for (const auto& g : I.groups) {
    RunStateGroup o;
    o.part_id = g.part_id;
    o.element = g.element_name;
    o.material = g.material_name;
    o.shell = g.traits.is_shell;
    o.nodes_per_element = g.npe;
    o.stress_names = {"sig_xx", "sig_yy", "sig_zz", "sig_xy", "sig_yz", "sig_zx"};
    o.material_state_names = state_names(g.minfo.state_names, g.minfo.state_size);
    o.element_state_names = state_names(g.traits.state_names, g.traits.state_size);
    o.element_ids = g.ids;
    o.stress = g.stress;
    o.material_state = g.mat_state;
    o.element_state = g.elem_state;
    o.internal_energy = g.ie;
    o.hourglass_energy = g.hge;
    o.mass_scale = g.mass_scale;
    o.alive = g.alive;
    o.eroded_internal = g.eroded_ie;
    o.eroded_hourglass = g.eroded_hge;
    o.stress_global.assign(ev.stress.begin() + 6 * at, ev.stress.begin() + 6 * (at + g.n));
    o.thickness.assign(ev.thickness.begin() + at, ev.thickness.begin() + at + g.n);
    o.eps_p.assign(ev.eps_p.begin() + at, ev.eps_p.begin() + at + g.n);
    at += g.n;
    s.groups.push_back(std::move(o));
  }
  for (const auto& t : I.tied) {
    RunStateTie o;
    o.slave = I.node_ids[t.slave];
    for (int k = 0; k < 4; ++k) {
      o.master[k] = I.node_ids[t.master[k]];
      o.weight[k] = t.n[k];
    }
    o.n_masters = t.n_masters;
    o.eppf = t.eppf;
    o.released = t.released;
    s.ties.push_back(o);
  }
  for (const auto& c : I.contacts) {
    s.contact_ids.push_back(c.def->id);
    s.contact_sliding.push_back(c.sliding);
  }
  s.energies = I.en;
  s.added_mass = I.added_mass;
  for (const auto& k : I.kicks_prev) s.kicks.push_back({k.dof, k.impulse, k.wall, k.work2});
  s.energy_check = I.echeck;
  s.next_history = I.next_hist;
  if (!I.contacts.empty())
    for (const auto& [g, e] : I.eroded_since_rebuild) {
      s.surface_pending.push_back(g);
      s.surface_pending.push_back(e);
    }
  return s;
}

std::vector<std::string> Solver::restore_state(const RunState& s) {
  Impl& I = *impl_;
  RunState layout = take_state();
  auto problems = run_state_mismatch(s, layout);
  if (!s.resumable) problems.insert(problems.begin(), "the run cannot continue from this state: " + s.not_resumable);
  if (problems.empty())
    for (size_t c = 0; c < I.contacts.size(); ++c) {
      if (s.contact_state_saved[c]) continue;
      if (I.contacts[c].def->fields.get_or("SOFT", 0.0) == 1.0)
        problems.push_back("contact " + std::to_string(I.contacts[c].def->id) +
                           " uses SOFT = 1 and the state has no history of it (episode stiffness)");
      else if (layout.contact_state_saved[c])  // the plugin keeps history: without it, not bitwise
        problems.push_back("contact " + std::to_string(I.contacts[c].def->id) +
                           ": the state has no history of it, which this run's contact plugin keeps");
    }
  if (!problems.empty()) {
    std::string msg = "run state refused (" + std::to_string(problems.size()) + " difference" +
                      (problems.size() == 1 ? "" : "s") + " from this run):";
    for (const auto& p : problems) msg += "\n  " + p;
    throw RunStateError(msg);
  }
  I.t = s.time;
  I.cycle = s.cycle;
  I.dt_prev = s.dt_prev;
  I.dt_initial = s.dt_initial;
  I.step_scale = s.step_scale;
  I.x = s.x;
  I.v = s.v;
  // A run whose IGNORE 0 moves (move_initial_penetrations) changed the reference geometry: its
  // contact surfaces (stiffness, SSTHK 0 caps, depths) were made from the moved one, so these are
  // made again from it, on contacts made afresh, before their history goes back below.
  const bool reference_moved = I.x0 != s.x0;
  I.x0 = s.x0;
  if (reference_moved && !I.contacts.empty()) {
    for (auto& c : I.contacts) c.contact = c.factory->create(c.cfg);
    I.rebuild_surfaces();
  }
  I.m = s.mass;
  if (I.has_rot) {  // run_state_mismatch checked the sizes
    I.w = s.w;
    I.rot_inertia = s.rot_inertia;
  }
  bool any_dead = false;
  std::fill(I.node_alive_elems.begin(), I.node_alive_elems.end(), 0);
  for (size_t gi = 0; gi < I.groups.size(); ++gi) {
    Group& g = I.groups[gi];
    const RunStateGroup& o = s.groups[gi];
    g.stress = o.stress;
    g.mat_state = o.material_state;
    g.elem_state = o.element_state;
    g.ie = o.internal_energy;
    g.hge = o.hourglass_energy;
    g.mass_scale = o.mass_scale;
    g.alive = o.alive;
    g.eroded_ie = o.eroded_internal;
    g.eroded_hge = o.eroded_hourglass;
    for (int64_t e = 0; e < g.n; ++e) {
      if (!g.alive[e]) {
        any_dead = true;
        for (int k = 0; k < g.npe * 3; ++k) I.elem_force[g.force_offset + e * g.npe * 3 + k] = 0.0;
        continue;
      }
      for (int k = 0; k < g.npe; ++k) {
        const int32_t node = g.conn[e * g.npe + k];
        if (k == 0 || node != g.conn[e * g.npe + k - 1]) I.node_alive_elems[node]++;
      }
    }
  }
  for (size_t k = 0; k < I.tied.size(); ++k) I.tied[k].released = s.ties[k].released;
  if (!I.tied.empty()) I.update_tie_mass();
  // After erosion the contacts were bound to surfaces rebuilt without the eroded elements (and
  // with the elements eroded since that rebuild still in them: the rebuild is due at the next
  // contact evaluation). The contacts are made afresh and bound to those surfaces before their
  // history goes back, so that their records (segment, re-bind offset) refer to the same
  // segments and the continued run re-binds exactly when the uninterrupted one does.
  // (Format 6 states had no pending list; the surfaces were re-bound on the first cycle and the
  // continued run went elsewhere.)
  I.eroded_since_rebuild.clear();
  if (any_dead && !I.contacts.empty()) {
    for (size_t k = 0; k + 1 < s.surface_pending.size(); k += 2) {
      const int64_t gi = s.surface_pending[k], e = s.surface_pending[k + 1];
      if (gi < 0 || gi >= static_cast<int64_t>(I.groups.size()) || e < 0 || e >= I.groups[gi].n ||
          I.groups[gi].alive[e])
        throw RunStateError("run state refused: its list of elements eroded since the last contact surface "
                            "rebuild names element index " + std::to_string(e) + " of group " +
                            std::to_string(gi + 1) + ", which is not an eroded element of this run");
      I.eroded_since_rebuild.emplace_back(static_cast<int32_t>(gi), e);
    }
    for (const auto& [gi, e] : I.eroded_since_rebuild) I.groups[gi].alive[e] = 1;
    for (auto& c : I.contacts) c.contact = c.factory->create(c.cfg);
    const auto pending = I.eroded_since_rebuild;
    I.rebuild_surfaces();  // clears eroded_since_rebuild
    I.eroded_since_rebuild = pending;
    for (const auto& [gi, e] : I.eroded_since_rebuild) I.groups[gi].alive[e] = 0;
    I.surfaces_dirty = !I.eroded_since_rebuild.empty();
  } else if (!s.surface_pending.empty()) {
    throw RunStateError("run state refused: it lists elements eroded since the last contact surface rebuild, "
                        "but has no eroded element or this run no contact");
  }
  std::vector<std::string> notes;
  for (size_t c = 0; c < I.contacts.size(); ++c) {
    I.contacts[c].sliding = s.contact_sliding[c];
    // The plugin's own history goes back (it is bound to this run's surfaces already); its
    // candidate lists are not in the state: it searches afresh on the first cycle.
    I.contacts[c].active = false;
    const std::string cid = "contact " + std::to_string(I.contacts[c].def->id);
    if (s.contact_state_saved[c]) {
      std::string why;
      if (!I.contacts[c].contact->restore_state(s.contact_state[c], why))
        throw RunStateError("run state refused: " + cid + ": " + why);
      notes.push_back(cid + ": searched afresh; its contact history is restored");
    } else {
      notes.push_back(cid + ": searched afresh; its friction history (tangential springs) starts from zero");
    }
    if (I.sleout)  // the run state holds each interface's total only
      notes.push_back("contact " + std::to_string(I.contacts[c].def->id) +
                      ": sleout.csv surfa_energy/surfb_energy count from the restart (total_energy goes on)");
  }
  I.en = s.energies;
  I.added_mass = s.added_mass;
  I.kicks_prev.clear();
  for (const auto& k : s.kicks) I.kicks_prev.push_back({k.dof, k.impulse, k.wall, k.work2});
  // The check goes on from what it measured (scale, persistence, the growth window, a warning
  // given); the limits are this run's (the restart's deck and command line).
  I.echeck = s.energy_check;
  I.echeck.set_limits(I.energy_limits());
  I.restored_row = true;
  I.restored_next_hist = s.next_history;
  I.energy_warning_text.clear();
  if (I.echeck.warned())
    I.energy_warning_text = "before the restart: " + I.energy_warning_report(-1, false);
  I.rigid.set_state(s.rigid_bodies, s.rigid_ke_mid);
  I.good = Impl::GoodState{};
  I.part_energy_prev.clear();
  I.not_resumable.clear();
  I.pending_dt = 0.0;
  if (s.pending_dt > 0.0) {
    // The position update the ended run's loop had left (solver loop, step 5).
    for (int64_t j = 0; j < 3 * I.nn; ++j) I.x[j] += s.pending_dt * I.v[j];
    if (!I.rigid.empty()) I.rigid.advance();  // and the bodies' pose, as the loop does
    I.t += s.pending_dt;
    I.dt_prev = s.pending_dt;
    ++I.cycle;
  }
  return notes;
}

}  // namespace weft
