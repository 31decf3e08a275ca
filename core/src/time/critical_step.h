#pragma once
// Critical step of the central-difference scheme for the model linearised about its current
// state: the measurement behind `weft check --critical-step`.
//
// Which operator. The kernels evaluate the force of cycle n from x^n and the lagged velocity
// v^{n-1/2}, so the linearised scheme is M (u+ - 2u + u-)/dt^2 + C (u - u-)/dt + K u = 0, with
// K the stiffness (stress and hourglass stiffness) and C the viscous terms (bulk viscosity,
// viscous hourglass control). A mode u^n = z^n phi leaves the unit circle first through
// z = -1 (the period-two mode), where the equation reads (K + 2 C/dt) phi = (4/dt^2) M phi.
// The critical step is therefore the fixed point dt = 2 / sqrt(lambda_max(M^-1 (K + 2C/dt))):
// damping lowers it (for one mode of damping ratio xi: dt = 2/omega (sqrt(1 + xi^2) - xi)),
// so both K and C are included. The product K u + 2/dt C u is what an element kernel returns
// for a displacement eps u reached over a step tau = dt/2 (strain increment eps grad u,
// velocity eps u / tau); it is taken as a central difference (+eps u, -eps u), which cancels
// the even terms and, for the bulk viscosity that acts in compression only, averages the
// compressed and the stretched branch: for one-sided damping this half-strength damping gives
// exactly the stability limit of the one-sided scheme (checked on the scalar recurrence).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace weft {

// The run's global step check keeps the TSSFAC 1 step this far below the estimated critical
// step (covers the drift of the mesh between checks and the estimator's tolerance).
constexpr double kStepMargin = 0.98;

struct CriticalStepOptions {
  int lanczos_steps = 60;    // Krylov dimension of one Lanczos run (full reorthogonalisation)
  int restarts = 12;         // restarts from the last Ritz vector until the residual is small
  double tolerance = 1e-5;   // relative residual of the top Ritz pair
  double perturbation = 1e-7;  // displacement amplitude / smallest element length
  uint64_t seed = 12345;     // start vector (deterministic)
  // The run's global step check needs only the damped limit, roughly: it skips the
  // stiffness-only pass (dt_stiffness_only, omega_max stay 0) and stops the fixed point of
  // dt = 2/sqrt(lambda(dt)) at this relative change, after at most fixed_point_steps runs.
  bool damped_only = false;
  double fixed_point_tolerance = 1e-6;
  int fixed_point_steps = 12;
  // > 0: stop the fixed point after its first run (at dt_start) when that run already proves
  // dt_start safe, dt_start sqrt(1 + residual) / (2 / sqrt(theta)) <= accept_ratio (g grows
  // with dt, so g(dt_start) >= dt_start / accept_ratio bounds the fixed point from below);
  // otherwise go on from that run. One call then does what the run's check did with two
  // (a one-step call, then a fixed-point call whose first run repeated the first call's,
  // bit for bit, from the same seed): the same figures at half the operator applications.
  double accept_ratio = 0.0;
};

struct CriticalStep {
  double dt_critical = 0.0;        // with stiffness and damping (the stability limit)
  double dt_stiffness_only = 0.0;  // K alone (C left out): 2 / omega_max
  double dt_element = 0.0;         // min element step (no TSSFAC) the kernels report at rest
  double dt_taken = 0.0;           // TSSFAC x dt_element, the first step of a run
  double tssfac = 0.0;
  double omega_max = 0.0;          // sqrt(lambda_max(M^-1 K))
  int64_t element_id = 0;          // element holding the largest share of the mode's energy
  int64_t element_part = 0;
  double element_share = 0.0;      // its share of the mode's strain energy (0..1)
  int64_t element_controlling = 0; // element that sets dt_element
  int64_t node_id = 0;             // node with the largest kinetic share of the mode
  int64_t free_dofs = 0;
  int iterations = 0;              // operator applications
  bool converged = false;
  double residual = 0.0;
  std::vector<std::string> notes;  // what the linearisation leaves out (contact, ties, walls)
};

// The linearised model as the estimator sees it: free dofs with their lumped masses and the
// product y = K u + (1/tau) C u (tau > 0) on all dofs (fixed ones are zero in u and ignored in
// y). share, when not null, receives each element's u_e . y_e (its part of u.K u).
struct LinearisedModel {
  int64_t ndof = 0;
  std::vector<double> mass;     // [ndof]
  std::vector<uint8_t> free;    // [ndof]
  int64_t n_elements = 0;
  std::vector<int64_t> element_ids, element_parts;  // [n_elements]
  std::vector<int64_t> node_ids;                    // [ndof / 3]
  std::function<void(const std::vector<double>& u, double tau, std::vector<double>& y,
                     std::vector<double>* share)>
      apply;
};

// Fixed point of dt = 2/sqrt(lambda_max(M^-1 (K + 2C/dt))) by Lanczos runs, from dt_start.
CriticalStep estimate_critical_step(const LinearisedModel& lm, double dt_start,
                                    const CriticalStepOptions& o);

}  // namespace weft
