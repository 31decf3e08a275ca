#include "time/critical_step.h"

#include "time/critical_step_locate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

namespace weft {
namespace {

// The operator in mass-normalised free coordinates s = M^{1/2} u: S = M^-1/2 A M^-1/2, which is
// symmetric when A is, so Lanczos applies and its top Ritz value converges from below.
struct Normalised {
  const LinearisedModel& lm;
  std::vector<int64_t> dof;     // free dof of each coordinate
  std::vector<double> isqrt_m;  // 1/sqrt(m)
  mutable std::vector<double> u, y;
  mutable int applications = 0;
  explicit Normalised(const LinearisedModel& l) : lm(l) {
    for (int64_t j = 0; j < lm.ndof; ++j)
      if (lm.free[j] && lm.mass[j] > 0.0) {
        dof.push_back(j);
        isqrt_m.push_back(1.0 / std::sqrt(lm.mass[j]));
      }
    u.assign(lm.ndof, 0.0);
    y.assign(lm.ndof, 0.0);
  }
  int64_t n() const { return static_cast<int64_t>(dof.size()); }
  void to_u(const Eigen::VectorXd& s) const {
    std::fill(u.begin(), u.end(), 0.0);
    for (int64_t k = 0; k < n(); ++k) u[dof[k]] = s[k] * isqrt_m[k];
  }
  Eigen::VectorXd apply(const Eigen::VectorXd& s, double tau,
                        std::vector<double>* share = nullptr) const {
    to_u(s);
    lm.apply(u, tau, y, share);
    ++applications;
    Eigen::VectorXd r(n());
    for (int64_t k = 0; k < n(); ++k) r[k] = y[dof[k]] * isqrt_m[k];
    return r;
  }
};

struct TopPair {
  double theta = 0.0;
  Eigen::VectorXd z;
  double residual = 0.0;
  bool converged = false;
};

// Largest eigenpair of S(tau) by restarted Lanczos with full reorthogonalisation, from z0.
TopPair lanczos_top(const Normalised& op, double tau, Eigen::VectorXd z0,
                    const CriticalStepOptions& o) {
  TopPair best;
  const int64_t n = op.n();
  const int m = static_cast<int>(std::min<int64_t>(std::max(2, o.lanczos_steps), n));
  // One basis for all restarts: each run sets a column before it reads it.
  Eigen::MatrixXd q(n, m + 1);
  for (int restart = 0; restart <= o.restarts; ++restart) {
    Eigen::VectorXd alpha(m), beta(m);
    q.col(0) = z0.normalized();
    int k = 0;
    for (; k < m; ++k) {
      Eigen::VectorXd w = op.apply(q.col(k), tau);
      alpha[k] = q.col(k).dot(w);
      // Two passes of classical Gram-Schmidt against every basis vector keep the basis
      // orthogonal to round-off (cheap next to an operator application).
      for (int pass = 0; pass < 2; ++pass)
        w -= q.leftCols(k + 1) * (q.leftCols(k + 1).transpose() * w);
      beta[k] = w.norm();
      if (k + 1 < m && beta[k] <= 1e-12 * std::fabs(alpha[k])) {
        ++k;
        break;
      }
      q.col(k + 1) = w / beta[k];
    }
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(k, k);
    for (int i = 0; i < k; ++i) {
      t(i, i) = alpha[i];
      if (i + 1 < k) t(i, i + 1) = t(i + 1, i) = beta[i];
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(t);
    const double theta = es.eigenvalues()[k - 1];
    const Eigen::VectorXd yv = es.eigenvectors().col(k - 1);
    best.theta = theta;
    best.z = q.leftCols(k) * yv;
    best.residual = std::fabs(beta[k - 1] * yv[k - 1]) / std::max(std::fabs(theta), 1e-300);
    if (k == n || best.residual < o.tolerance) {
      best.converged = true;
      return best;
    }
    z0 = best.z;
  }
  return best;
}

}  // namespace

CriticalStep estimate_critical_step(const LinearisedModel& lm, double dt_start,
                                    const CriticalStepOptions& o) {
  return estimate_critical_step(lm, dt_start, o, LocateIf{});
}

CriticalStep estimate_critical_step(const LinearisedModel& lm, double dt_start,
                                    const CriticalStepOptions& o, const LocateIf& locate_if) {
  CriticalStep r;
  Normalised op(lm);
  r.free_dofs = op.n();
  if (op.n() == 0 || !(dt_start > 0.0)) return r;

  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::VectorXd z0(op.n());
  for (int64_t k = 0; k < op.n(); ++k) z0[k] = uni(rng);

  // Stiffness alone: tau so long that C/tau vanishes next to K.
  TopPair kp;
  kp.z = z0;
  kp.converged = true;
  if (!o.damped_only) {
    kp = lanczos_top(op, 1e9 * dt_start, z0, o);
    r.omega_max = std::sqrt(std::max(kp.theta, 0.0));
    r.dt_stiffness_only = r.omega_max > 0.0 ? 2.0 / r.omega_max : 0.0;
  }

  // Stiffness and damping: fixed point dt = 2/sqrt(lambda(dt)); lambda grows as dt shrinks,
  // so the iteration approaches the fixed point monotonically from the undamped step.
  double dt = r.dt_stiffness_only > 0.0 ? r.dt_stiffness_only : dt_start;
  TopPair cp = kp;
  for (int it = 0; it < o.fixed_point_steps; ++it) {
    cp = lanczos_top(op, 0.5 * dt, cp.z, o);
    if (!(cp.theta > 0.0)) break;
    const double dt_new = 2.0 / std::sqrt(cp.theta);
    const bool done = std::fabs(dt_new - dt) <= o.fixed_point_tolerance * dt;
    // Only a run at dt_start itself proves dt_start (damped_only: the first run is there).
    const bool proven = it == 0 && dt == dt_start && o.accept_ratio > 0.0 &&
                        dt_start * std::sqrt(1.0 + std::max(kp.residual, cp.residual)) / dt_new <=
                            o.accept_ratio;
    dt = dt_new;
    if (done || proven) break;
  }
  r.dt_critical = dt;
  r.converged = kp.converged && cp.converged;
  r.residual = std::max(kp.residual, cp.residual);

  if (locate_if && !locate_if(r.dt_critical, r.residual, dt_start)) {
    r.iterations = op.applications;
    return r;
  }
  // Where the mode lives: the element with the largest part of u.K u, the node with the
  // largest part of the kinetic energy (z = M^1/2 u, so z_k^2 is that share).
  std::vector<double> share(lm.n_elements, 0.0);
  op.apply(cp.z, 0.5 * dt, &share);
  double total = 0.0, top = -1.0;
  for (int64_t e = 0; e < lm.n_elements; ++e) {
    total += share[e];
    if (share[e] > top) {
      top = share[e];
      r.element_id = lm.element_ids[e];
      r.element_part = lm.element_parts[e];
    }
  }
  r.element_share = total > 0.0 ? top / total : 0.0;
  std::vector<double> node_ke(lm.ndof / 3, 0.0);
  for (int64_t k = 0; k < op.n(); ++k) node_ke[op.dof[k] / 3] += cp.z[k] * cp.z[k];
  const auto it = std::max_element(node_ke.begin(), node_ke.end());
  if (it != node_ke.end()) r.node_id = lm.node_ids[it - node_ke.begin()];
  r.iterations = op.applications;
  return r;
}

}  // namespace weft
