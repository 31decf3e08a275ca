#include "diagnose.h"

#include "convergence.h"

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace weft::gap {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The share of the gap's excess chi^2 a single effect must remove to be named as the dominant
// cause when nothing explains the whole gap (verdict step 6b).
constexpr double kDominantShare = 0.9;

double chi2_quantile(double p, double dof) {
  return boost::math::quantile(boost::math::chi_squared(dof), p);
}
double chi2_sf(double x, double dof) {
  if (dof <= 0) return 1.0;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(dof), std::max(x, 0.0)));
}

double to_phys(const ParamRange& p, double x) {
  x = std::clamp(x, 0.0, 1.0);
  return p.log ? std::exp(std::log(p.lo) + x * std::log(p.hi / p.lo)) : p.lo + x * (p.hi - p.lo);
}
double to_x(const ParamRange& p, double v) {
  return p.log ? std::log(v / p.lo) / std::log(p.hi / p.lo) : (v - p.lo) / (p.hi - p.lo);
}

// What a run sets on top of its case: calibrated values and a switched-on effect.
struct Config {
  std::map<std::string, double> params;
  std::map<std::string, std::string> includes;
};
Config merge(Config a, const Config& b) {
  for (const auto& [k, v] : b.params) a.params[k] = v;
  for (const auto& [k, v] : b.includes) a.includes[k] = v;
  return a;
}
Config switch_on(const Effect& e) {
  Config c;
  c.params = e.set;
  c.includes = e.includes;
  return c;
}

using Grid = std::vector<std::vector<double>>;  // [case][observable], NaN = none

struct Row {
  int c = 0, o = 0;
  double d = 0, um = 0, unum = 0, uval = 0;
  bool cal = false;
};

struct Fit {
  std::vector<ParamRange> vars;
  VectorXd x;
  std::map<std::string, double> values;
  Grid S;
  MatrixXd J;  // whitened Jacobian on calibration rows (rows x vars)
  MatrixXd cov;
  double chi2_cal = 0, chi2_held = 0;
  std::string error;
};

class Engine {
 public:
  Engine(const Campaign& c, GapModel& m) : c_(c), m_(m) {}

  const Campaign& c_;
  GapModel& m_;
  std::vector<Row> rows;

  // Every failed run and missing value of the diagnosis, once per (stage, case, message), with
  // what the run set: the report quotes weft's own error line for each (failure.h).
  struct Failure {
    std::string stage, case_name, what, message;
    int count = 0;
  };
  std::string stage = "numerical uncertainty";
  std::vector<Failure> failures;
  std::map<std::string, size_t> failure_of;
  // The last batch's failures: the first one (quoted when a calibration cannot go on) and each
  // (config, case)'s message.
  std::string last_failure;
  std::map<std::pair<size_t, int>, std::string> last_errors;

  static std::string describe(const Config& cfg) {
    std::string s;
    char b[64];
    for (const auto& [k, v] : cfg.params) {
      std::snprintf(b, sizeof b, "%.6g", v);
      s += (s.empty() ? "" : ", ") + k + "=" + b;
    }
    for (const auto& [k, v] : cfg.includes) s += (s.empty() ? "" : ", ") + k + " -> " + v;
    return s;
  }
  void record(size_t g, int ci, const Config& cfg, const std::string& msg) {
    const std::string what = describe(cfg);
    const std::string key = stage + "\n" + c_.cases[ci].name + "\n" + msg + "\n" + what;
    auto [it, fresh] = failure_of.try_emplace(key, failures.size());
    if (fresh) failures.push_back({stage, c_.cases[ci].name, what, msg, 0});
    ++failures[it->second].count;
    if (last_failure.empty()) last_failure = "case '" + c_.cases[ci].name + "' (" + what + "): " + msg;
    last_errors[{g, ci}] = msg;
  }
  json failures_json() const {
    json a = json::array();
    for (const auto& f : failures)
      a.push_back({{"stage", f.stage}, {"case", f.case_name}, {"settings", f.what},
                   {"message", f.message}, {"count", f.count}});
    return a;
  }
  // A calibration that cannot go on says which run stopped it, in weft's words.
  std::string because() const { return last_failure.empty() ? std::string() : ": " + last_failure; }

  // One batch: every config over the given cases (all cases if `cases` is empty).
  std::vector<Grid> eval(const std::vector<Config>& cfgs, std::vector<int> cases,
                         std::vector<std::string>* errors = nullptr) {
    last_failure.clear();
    last_errors.clear();
    if (cases.empty())
      for (size_t i = 0; i < c_.cases.size(); ++i) cases.push_back(static_cast<int>(i));
    std::vector<Setting> batch;
    for (const auto& cfg : cfgs)
      for (int ci : cases) {
        Setting s;
        s.case_index = ci;
        s.params = c_.cases[ci].parameters;
        s.includes = c_.cases[ci].includes;
        for (const auto& [k, v] : cfg.params) s.params[k] = v;
        for (const auto& [k, v] : cfg.includes) s.includes[k] = v;
        batch.push_back(std::move(s));
      }
    const long long made0 = m_.stats().made;
    const auto pred = m_.evaluate(batch);
    runs_by_stage[stage + count_tag] += m_.stats().made - made0;
    std::vector<Grid> out(cfgs.size(), Grid(c_.cases.size(), std::vector<double>(c_.observables.size(), kNaN)));
    size_t k = 0;
    for (size_t g = 0; g < cfgs.size(); ++g)
      for (int ci : cases) {
        const auto& p = pred[k++];
        if (!p.ok()) {
          if (errors) errors->push_back("case '" + c_.cases[ci].name + "': " + p.error);
          record(g, ci, cfgs[g], p.error);
          continue;
        }
        for (size_t o = 0; o < p.obs.size(); ++o)
          if (p.obs[o].ok()) {
            out[g][ci][o] = p.obs[o].value;
            if (g == 0) extract_u[{ci, static_cast<int>(o)}] = p.obs[o].u;
          } else {
            record(g, ci, cfgs[g], "no value of " + c_.observables[o].name + ": " + p.obs[o].error);
          }
      }
    return out;
  }
  std::map<std::pair<int, int>, double> extract_u;
  // New solver runs per stage (count_tag: " (fit)" while a calibration runs its answer for real).
  std::map<std::string, long long> runs_by_stage;
  std::string count_tag;

  // The design lattice ([diagnosis] design_step h = 1/N): each config's values of `vars` are
  // mapped to the scaled coordinates of their priors, and the model there is the multilinear
  // interpolation of runs at the 2^d lattice nodes around it (nodes x = k/N in every scaled
  // coordinate). The nodes depend only on the model, not on the data or on where an optimiser
  // went, so every diagnosis of the same model asks for the same runs and the run cache serves
  // them: the self-test's draws pay for their synthetic experiments and the real runs at their
  // answers, the rest is shared. h = 0 (or no vars): the runs are made at the configs
  // themselves, as without a lattice.
  std::vector<Grid> eval_design(const std::vector<Config>& cfgs, const std::vector<ParamRange>& vars,
                                const std::vector<int>& cases, std::vector<std::string>* errors = nullptr) {
    const double h = c_.settings.design_step;
    if (!(h > 0) || vars.empty()) return eval(cfgs, cases, errors);
    const int N = static_cast<int>(std::lround(1 / h));
    std::vector<Config> nodes;
    std::map<std::string, size_t> node_of;
    // per config: (node index, weight) of every corner with a weight above zero
    std::vector<std::vector<std::pair<size_t, double>>> corners(cfgs.size());
    for (size_t g = 0; g < cfgs.size(); ++g) {
      std::vector<std::pair<Config, double>> cs{{cfgs[g], 1.0}};
      for (const auto& v : vars) {
        auto it = cfgs[g].params.find(v.name);
        if (it == cfgs[g].params.end()) continue;
        const double t = std::clamp(to_x(v, it->second), 0.0, 1.0) * N;
        const int k0 = std::min(static_cast<int>(std::floor(t)), N - 1);
        const double w = t - k0;
        std::vector<std::pair<Config, double>> next;
        for (const auto& [cfg, wt] : cs)
          for (int side = 0; side < 2; ++side) {
            const double ws = side ? w : 1 - w;
            if (ws < 1e-12) continue;  // on a node: one run, not two
            Config n = cfg;
            n.params[v.name] = to_phys(v, static_cast<double>(k0 + side) / N);
            next.push_back({std::move(n), wt * ws});
          }
        cs = std::move(next);
      }
      for (auto& [cfg, wt] : cs) {
        const std::string key = describe(cfg);
        auto [it, fresh] = node_of.try_emplace(key, nodes.size());
        if (fresh) nodes.push_back(cfg);
        corners[g].push_back({it->second, wt});
      }
    }
    const auto gn = eval(nodes, cases, errors);
    const auto node_errors = last_errors;
    last_errors.clear();
    std::vector<Grid> out(cfgs.size(), Grid(c_.cases.size(), std::vector<double>(c_.observables.size(), 0.0)));
    for (size_t g = 0; g < cfgs.size(); ++g)
      for (const auto& [u, wt] : corners[g]) {
        for (size_t ci = 0; ci < c_.cases.size(); ++ci) {
          for (size_t o = 0; o < c_.observables.size(); ++o) out[g][ci][o] += wt * gn[u][ci][o];
          auto e = node_errors.find({u, static_cast<int>(ci)});
          if (e != node_errors.end()) last_errors[{g, static_cast<int>(ci)}] = e->second;
        }
      }
    return out;
  }

  std::vector<int> cal_cases() const {
    std::vector<int> v;
    for (size_t i = 0; i < c_.cases.size(); ++i)
      if (c_.cases[i].split == Split::calibration) v.push_back(static_cast<int>(i));
    return v;
  }

  VectorXd residual(const Grid& S, bool cal) const {
    std::vector<double> r;
    for (const auto& row : rows)
      if (row.cal == cal) r.push_back((S[row.c][row.o] - row.d) / row.uval);
    return Eigen::Map<VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
  }

  Config values_config(const std::vector<ParamRange>& vars, const VectorXd& x) const {
    Config c;
    for (size_t i = 0; i < vars.size(); ++i) c.params[vars[i].name] = to_phys(vars[i], x[i]);
    return c;
  }

  // Bounded Levenberg-Marquardt in the scaled coordinates [0, 1] of the priors, forward
  // differences; only calibration cases are run while iterating.
  // Runs of the calibrations (each solver run of a calibration case counts once per config).
  long long surrogate_configs = 0, direct_configs = 0;

  // real_fit: the answer is run for real at every case (its S is what the report and the
  // verdict judge); false: an intermediate fit (the first baseline fit before u_num is redone)
  // takes S from the design lattice too, since only its parameter values are used.
  Fit calibrate(const std::vector<ParamRange>& vars, const Config& fixed, bool real_fit = true) {
    if (c_.settings.surrogate && !vars.empty()) return calibrate_surrogate(vars, fixed, real_fit);
    Fit f;
    f.vars = vars;
    VectorXd x, r;
    MatrixXd J;
    if (!lm(vars, vars, fixed, x, r, J)) {
      f.error = "runs at the starting values failed or gave no value" + because();
      return f;
    }
    finish(f, vars, fixed, x, J, real_fit);
    return f;
  }

  // The calibration split's chi^2 at the best `vars` with `fixed` held (a point of a profile):
  // no answer is run, the value is the one the iterations reached, on the same footing (the
  // design lattice of `lattice_vars`, or real runs without one) as every other profile point.
  // NaN when the runs failed.
  double profile_chi2(const std::vector<ParamRange>& vars, const std::vector<ParamRange>& lattice_vars,
                      const Config& fixed, std::map<std::string, double>& values) {
    VectorXd x, r;
    MatrixXd J;
    if (!lm(vars, lattice_vars, fixed, x, r, J)) return kNaN;
    for (size_t i = 0; i < vars.size(); ++i) values[vars[i].name] = to_phys(vars[i], x[static_cast<Eigen::Index>(i)]);
    return r.squaredNorm();
  }

  // Bounded Levenberg-Marquardt over `vars` from their start values; the model is evaluated on
  // the design lattice of `lattice_vars` (vars, or vars plus parameters held fixed on lattice
  // nodes). false: the runs at the start failed.
  bool lm(const std::vector<ParamRange>& vars, const std::vector<ParamRange>& lattice_vars, const Config& fixed,
          VectorXd& x, VectorXd& r, MatrixXd& J) {
    const auto p = static_cast<Eigen::Index>(vars.size());
    x.resize(p);
    for (Eigen::Index i = 0; i < p; ++i) x[i] = to_x(vars[i], vars[i].start);
    const double h = c_.settings.fd_step;
    auto jac_at = [&](const VectorXd& x0, VectorXd& r0, MatrixXd& J) -> bool {
      std::vector<Config> cfgs{merge(fixed, values_config(vars, x0))};
      std::vector<double> step(p);
      for (Eigen::Index i = 0; i < p; ++i) {
        VectorXd xi = x0;
        step[i] = x0[i] + h <= 1.0 ? h : -h;
        xi[i] += step[i];
        cfgs.push_back(merge(fixed, values_config(vars, xi)));
      }
      const auto g = eval_design(cfgs, lattice_vars, cal_cases());
      direct_configs += static_cast<long long>(cfgs.size());
      r0 = residual(g[0], true);
      J.resize(r0.size(), p);
      for (Eigen::Index i = 0; i < p; ++i) J.col(i) = (residual(g[i + 1], true) - r0) / step[i];
      return r0.allFinite() && J.allFinite();
    };
    if (!jac_at(x, r, J)) return false;
    double lambda = 1e-2, cost = r.squaredNorm();
    for (int it = 0; it < 30; ++it) {
      const MatrixXd H = J.transpose() * J;
      const VectorXd g = J.transpose() * r;
      MatrixXd A = H;
      for (Eigen::Index i = 0; i < p; ++i) A(i, i) += lambda * (H(i, i) + 1e-12);
      VectorXd xn = x - A.ldlt().solve(g);
      for (Eigen::Index i = 0; i < p; ++i) xn[i] = std::clamp(xn[i], 0.0, 1.0);
      if ((xn - x).norm() < 1e-6) break;
      VectorXd rn;
      MatrixXd Jn;
      const bool ok = jac_at(xn, rn, Jn);
      const double cn = ok ? rn.squaredNorm() : std::numeric_limits<double>::infinity();
      if (cn < cost) {
        const bool small = cost - cn < 1e-6 * (1 + cost);
        x = xn, r = rn, J = Jn, cost = cn, lambda = std::max(lambda / 4, 1e-8);
        if (small) break;
      } else {
        lambda *= 8;
        if (lambda > 1e8) break;
      }
    }
    return true;
  }

  void finish(Fit& f, const std::vector<ParamRange>& vars, const Config& fixed, const VectorXd& x,
              const MatrixXd& J, bool real_fit) {
    const auto p = static_cast<Eigen::Index>(vars.size());
    f.vars = vars;
    f.x = x;
    f.J = J;
    // Parameters pinned at a bound carry no information in J: a pseudo-inverse keeps the rest.
    f.cov = (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse();
    for (Eigen::Index i = 0; i < p; ++i) f.values[vars[i].name] = to_phys(vars[i], x[i]);
    if (real_fit) count_tag = " (fit)";
    f.S = real_fit ? eval({merge(fixed, values_config(vars, x))}, {})[0]
                   : eval_design({merge(fixed, values_config(vars, x))}, vars, {})[0];
    count_tag.clear();
    f.chi2_cal = residual(f.S, true).squaredNorm();
    const VectorXd rh = residual(f.S, false);
    f.chi2_held = rh.allFinite() ? rh.squaredNorm() : std::numeric_limits<double>::infinity();
    if (!residual(f.S, true).allFinite()) f.error = "a calibration case gave no value at the fit" + because();
  }

  // Calibration through a response surface: every calibration residual is fitted by a quadratic
  // in the scaled parameters over the real runs near the current centre (Eigen least squares),
  // Levenberg-Marquardt runs on that surface inside a trust region, and each proposed step is
  // confirmed by a real run before it is accepted (the region shrinks when the surface lied).
  // The answer is the best real point; its Jacobian comes from real forward differences, so the
  // intervals and the screening's projection never rest on the surface.
  Fit calibrate_surrogate(const std::vector<ParamRange>& vars, const Config& fixed, bool real_fit) {
    Fit f;
    f.vars = vars;
    const auto p = static_cast<Eigen::Index>(vars.size());
    const Eigen::Index nb = (p + 1) * (p + 2) / 2;  // quadratic basis size
    struct Pt {
      VectorXd x, r;
    };
    std::vector<Pt> pts;
    auto real = [&](const std::vector<VectorXd>& xs) {
      std::vector<Config> cfgs;
      for (const auto& x : xs) cfgs.push_back(merge(fixed, values_config(vars, x)));
      const auto g = eval_design(cfgs, vars, cal_cases());
      surrogate_configs += static_cast<long long>(cfgs.size());
      std::vector<VectorXd> out;
      for (size_t k = 0; k < xs.size(); ++k) {
        out.push_back(residual(g[k], true));
        if (out.back().allFinite()) pts.push_back({xs[k], out.back()});
      }
      return out;
    };
    VectorXd ctr(p);
    for (Eigen::Index i = 0; i < p; ++i) ctr[i] = to_x(vars[i], vars[i].start);
    double rad = 0.15;
    auto clipped = [&](VectorXd x, Eigen::Index i, double d) {
      x[i] += x[i] + d <= 1.0 && x[i] + d >= 0.0 ? d : -d;
      return x;
    };
    // Star and cross points around the start: enough for a full quadratic.
    std::vector<VectorXd> design{ctr};
    for (Eigen::Index i = 0; i < p; ++i) {
      design.push_back(clipped(ctr, i, rad));
      design.push_back(clipped(ctr, i, -rad));
      for (Eigen::Index j = i + 1; j < p; ++j) design.push_back(clipped(clipped(ctr, i, rad), j, rad));
    }
    const auto r0 = real(design);
    if (!r0[0].allFinite()) {
      f.error = "runs at the starting values failed or gave no value" + because();
      return f;
    }
    VectorXd rc = r0[0];
    double cost = rc.squaredNorm();
    auto basis = [&](const VectorXd& x, MatrixXd* d) {
      const VectorXd u = (x - ctr) / rad;
      VectorXd b(nb);
      if (d) *d = MatrixXd::Zero(nb, p);
      Eigen::Index k = 0;
      b[k++] = 1;
      for (Eigen::Index i = 0; i < p; ++i) {
        if (d) (*d)(k, i) = 1 / rad;
        b[k++] = u[i];
      }
      for (Eigen::Index i = 0; i < p; ++i)
        for (Eigen::Index j = i; j < p; ++j) {
          if (d) (*d)(k, i) += u[j] / rad, (*d)(k, j) += u[i] / rad;
          b[k++] = u[i] * u[j];
        }
      return b;
    };
    for (int it = 0; it < 25; ++it) {
      // The surface from the real points nearest the centre (at least the basis size).
      std::vector<const Pt*> near;
      for (const auto& q : pts) near.push_back(&q);
      std::sort(near.begin(), near.end(), [&](const Pt* a, const Pt* b) {
        return (a->x - ctr).squaredNorm() < (b->x - ctr).squaredNorm();
      });
      size_t m = static_cast<size_t>(nb);
      while (m < near.size() && (near[m]->x - ctr).lpNorm<Eigen::Infinity>() <= 2 * rad) ++m;
      if (near.size() < m) m = near.size();
      MatrixXd Phi(static_cast<Eigen::Index>(m), nb), R(static_cast<Eigen::Index>(m), rc.size());
      for (size_t k = 0; k < m; ++k) {
        Phi.row(static_cast<Eigen::Index>(k)) = basis(near[k]->x, nullptr).transpose();
        R.row(static_cast<Eigen::Index>(k)) = near[k]->r.transpose();
      }
      const MatrixXd C = Phi.completeOrthogonalDecomposition().solve(R);  // nb x rows
      auto sur = [&](const VectorXd& x, MatrixXd* Js) {
        MatrixXd d;
        const VectorXd b = basis(x, Js ? &d : nullptr);
        if (Js) *Js = C.transpose() * d;
        return VectorXd(C.transpose() * b);
      };
      // LM on the surface, inside the box and the trust region.
      VectorXd x = ctr;
      double lambda = 1e-3;
      MatrixXd Js;
      VectorXd rs = sur(x, &Js);
      for (int k = 0; k < 100; ++k) {
        const MatrixXd H = Js.transpose() * Js;
        MatrixXd A = H;
        for (Eigen::Index i = 0; i < p; ++i) A(i, i) += lambda * (H(i, i) + 1e-12);
        VectorXd xn = x - A.ldlt().solve(Js.transpose() * rs);
        for (Eigen::Index i = 0; i < p; ++i)
          xn[i] = std::clamp(xn[i], std::max(0.0, ctr[i] - rad), std::min(1.0, ctr[i] + rad));
        MatrixXd Jn;
        const VectorXd rn = sur(xn, &Jn);
        if (rn.squaredNorm() < rs.squaredNorm()) {
          const bool small = (xn - x).norm() < 1e-7;
          x = xn, rs = rn, Js = Jn, lambda = std::max(lambda / 4, 1e-10);
          if (small) break;
        } else if ((lambda *= 8) > 1e10) {
          break;
        }
      }
      if ((x - ctr).lpNorm<Eigen::Infinity>() < 1e-4 * std::max(rad, 1e-3)) break;
      const double predicted = cost - rs.squaredNorm();
      const VectorXd rn = real({x})[0];
      const double cn = rn.allFinite() ? rn.squaredNorm() : std::numeric_limits<double>::infinity();
      if (cn < cost) {
        const double rho = predicted > 0 ? (cost - cn) / predicted : 0;
        const bool small = cost - cn < 1e-6 * (1 + cost);
        const bool to_edge = (x - ctr).lpNorm<Eigen::Infinity>() > 0.9 * rad;
        ctr = x, rc = rn, cost = cn;
        if (rho > 0.75 && to_edge) rad = std::min(2 * rad, 0.5);
        if (small) break;
      } else {
        rad *= 0.5;
        if (rad < 1e-3) break;
      }
    }
    // Real forward differences at the answer (the intervals' and the screening's Jacobian).
    const double h = c_.settings.fd_step;
    std::vector<VectorXd> xs;
    std::vector<double> step(p);
    for (Eigen::Index i = 0; i < p; ++i) {
      step[i] = ctr[i] + h <= 1.0 ? h : -h;
      VectorXd xi = ctr;
      xi[i] += step[i];
      xs.push_back(xi);
    }
    const auto rj = real(xs);
    MatrixXd J(rc.size(), p);
    for (Eigen::Index i = 0; i < p; ++i) J.col(i) = (rj[i] - rc) / step[i];
    if (!J.allFinite()) {
      f.error = "a finite-difference run at the fit failed" + because();
      return f;
    }
    finish(f, vars, fixed, ctr, J, real_fit);
    return f;
  }
};

double rms(const VectorXd& v) { return v.size() ? std::sqrt(v.squaredNorm() / v.size()) : 0.0; }

json grid_json(const Campaign& c, const Grid& S) {
  json j = json::object();
  for (size_t i = 0; i < c.cases.size(); ++i) {
    json k = json::object();
    for (size_t o = 0; o < c.observables.size(); ++o)
      k[c.observables[o].name] = std::isfinite(S[i][o]) ? json(S[i][o]) : json(nullptr);
    j[c.cases[i].name] = k;
  }
  return j;
}

}  // namespace

DiagnosisResult diagnose(const Campaign& c, GapModel& model, const DiagnoseOptions& opt) {
  Engine en(c, model);
  DiagnosisResult res;
  json& rep = res.report;
  rep["campaign"] = c.name;
  rep["model"] = c.settings.model;
  const double alpha = c.settings.alpha;

  // ---- 1. numerical uncertainty: extraction spread and each numerical pseudo-effect's change;
  // where an effect has a third level (or a ratio and a formal order), the Richardson / GCI
  // estimate of the used level's error (convergence.h) instead of the plain difference. Done at
  // the start values to weight the first calibration, then again at the calibrated values.
  std::vector<const Effect*> numerical;
  for (const auto& e : c.effects)
    if (e.numerical && e.available) numerical.push_back(&e);
  std::vector<std::string> errors;
  // on_design: the levels at `at` come from the design lattice of the baseline (the calibrated
  // values move with the data; the lattice's nodes do not).
  auto numerical_uncertainty = [&](const Config& at, Grid& unum, bool on_design) {
    std::vector<Config> cfgs{at};
    std::vector<int> lvl2, lvl3;
    for (const Effect* e : numerical) {
      lvl2.push_back(static_cast<int>(cfgs.size()));
      cfgs.push_back(merge(at, switch_on(*e)));
      lvl3.push_back(-1);
      if (e->has_finer()) {
        lvl3.back() = static_cast<int>(cfgs.size());
        cfgs.push_back(merge(cfgs.back(), Config{e->finer_set, e->finer_includes}));
      }
    }
    const auto g = on_design ? en.eval_design(cfgs, c.baseline, {}, &errors) : en.eval(cfgs, {}, &errors);
    const auto errs = en.last_errors;
    auto why = [&](int lv, size_t ci) {
      auto it = errs.find({static_cast<size_t>(lv), static_cast<int>(ci)});
      return it != errs.end() ? "run failed: " + it->second : std::string("no value");
    };
    unum.assign(c.cases.size(), std::vector<double>(c.observables.size(), 0.0));
    json jn = json::array();
    for (size_t ci = 0; ci < c.cases.size(); ++ci)
      for (size_t o = 0; o < c.observables.size(); ++o) {
        double u2 = std::pow(en.extract_u.count({(int)ci, (int)o}) ? en.extract_u[{(int)ci, (int)o}] : 0.0, 2);
        json parts = {{"extraction", std::sqrt(u2)}};
        json conv = json::object();
        for (size_t k = 0; k < numerical.size(); ++k) {
          const Effect& e = *numerical[k];
          const double f0 = g[0][ci][o], f1 = g[lvl2[k]][ci][o];
          if (!std::isfinite(f1 - f0)) {
            parts[e.name] = why(std::isfinite(f0) ? lvl2[k] : 0, ci);
            continue;
          }
          double uk = std::abs(f1 - f0);
          parts[e.name] = uk;
          std::vector<double> lv{f0, f1};
          json jc = json::object();
          if (lvl3[k] >= 0) {
            const double f2 = g[lvl3[k]][ci][o];
            if (std::isfinite(f2)) lv.push_back(f2);
            else jc["finer_level"] = why(lvl3[k], ci);
          }
          if (!e.ratio.empty() && (lv.size() == 3 || e.order > 0)) {
            const Convergence cv =
                richardson(lv, lv.size() == 3 ? e.ratio : std::vector<double>{e.ratio.front()}, e.order);
            auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
            jc.update({{"levels", lv}, {"behaviour", cv.behaviour}, {"p_observed", num(cv.p_observed)},
                       {"p_used", num(cv.p_used)}, {"extrapolated", cv.extrapolated},
                       {"error_of_used_level", cv.error_used}, {"plain_difference", std::abs(f1 - f0)},
                       {"fs", cv.fs}, {"gci_used_level", cv.gci_used}, {"gci_fine_relative", num(cv.gci_fine_rel)},
                       {"u", cv.u}});
            if (!cv.note.empty()) jc["note"] = cv.note;
            uk = cv.u;
          }
          if (!jc.empty()) conv[e.name] = jc;
          u2 += uk * uk;
        }
        unum[ci][o] = std::sqrt(u2);
        json rec = {{"case", c.cases[ci].name}, {"observable", c.observables[o].name},
                    {"u_num", unum[ci][o]}, {"parts", parts}};
        if (!conv.empty()) rec["convergence"] = conv;
        jn.push_back(rec);
      }
    return jn;
  };
  Config start;
  for (const auto& b : c.baseline) start.params[b.name] = b.start;
  Grid unum;
  // The start values are fixed by the campaign: their runs are shared without a lattice.
  const json jn_start = numerical_uncertainty(start, unum, false);
  rep["numerical_uncertainty"] = jn_start;
  for (const auto& m : c.measurements) {
    Row r;
    r.c = c.case_index(m.case_name);
    r.o = c.observable_index(m.observable);
    r.d = m.value;
    r.um = m.u;
    r.unum = unum[r.c][r.o];
    r.uval = std::hypot(r.um, r.unum);
    r.cal = c.cases[r.c].split == Split::calibration;
    en.rows.push_back(r);
  }

  // ---- 3. baseline calibration on the calibration split
  en.stage = "baseline calibration";
  // With numerical effects this fit is refitted below: only its values are used.
  Fit base = en.calibrate(c.baseline, {}, numerical.empty());
  if (!base.error.empty()) throw std::runtime_error("baseline calibration: " + base.error);
  if (!numerical.empty()) {
    // u_num belongs to the model being judged, the calibrated one: the pseudo-effects are run
    // again at the calibrated values and the baseline is refitted once with those weights
    // (from the calibrated values, so in a few steps). The start values' u_num stays in the
    // report for comparison.
    en.stage = "numerical uncertainty at the calibrated baseline";
    Config at_cal;
    for (const auto& [k, v] : base.values) at_cal.params[k] = v;
    rep["numerical_uncertainty"] = numerical_uncertainty(at_cal, unum, true);
    rep["numerical_uncertainty_at"] = at_cal.params;
    rep["numerical_uncertainty_start"] = jn_start;
    for (auto& r : en.rows) {
      r.unum = unum[r.c][r.o];
      r.uval = std::hypot(r.um, r.unum);
    }
    std::vector<ParamRange> vars = c.baseline;
    for (auto& v : vars) v.start = base.values.at(v.name);
    en.stage = "baseline calibration";
    base = en.calibrate(vars, {});
    if (!base.error.empty())
      throw std::runtime_error("baseline calibration (refit with u_num at the calibrated values): " + base.error);
  }
  if (!errors.empty()) rep["numerical_uncertainty_errors"] = errors;
  json jb = json::object();
  for (Eigen::Index i = 0; i < base.x.size(); ++i) {
    const auto& p = base.vars[i];
    const double s = std::sqrt(std::max(base.cov(i, i), 0.0));
    jb[p.name] = {{"value", base.values.at(p.name)},
                  {"interval95", {to_phys(p, base.x[i] - 1.96 * s), to_phys(p, base.x[i] + 1.96 * s)}},
                  {"at_bound", base.x[i] <= 1e-9 || base.x[i] >= 1 - 1e-9}};
  }
  rep["baseline"] = {{"parameters", jb}, {"chi2_calibration", base.chi2_cal},
                     {"chi2_heldout", base.chi2_held}};

  // ---- 2. where: z over observable x case (with regime), at the calibrated baseline
  json gap = json::array();
  double chi2 = 0, zmax = 0;
  for (const auto& r : en.rows) {
    const double z = (base.S[r.c][r.o] - r.d) / r.uval;
    chi2 += z * z;
    zmax = std::max(zmax, std::abs(z));
    gap.push_back({{"case", c.cases[r.c].name}, {"series", c.cases[r.c].series},
                   {"split", to_string(c.cases[r.c].split)}, {"regime", c.cases[r.c].regime},
                   {"observable", c.observables[r.o].name}, {"sim", base.S[r.c][r.o]},
                   {"meas", r.d}, {"u_meas", r.um}, {"u_num", r.unum}, {"u_val", r.uval}, {"z", z}});
  }
  const double n = static_cast<double>(en.rows.size());
  const double dof = n - static_cast<double>(c.baseline.size());
  const double p_chi2 = chi2_sf(chi2, dof);
  // A local gap may hide in a good global chi^2: the largest |z| against a Bonferroni bound.
  const double zcrit = boost::math::quantile(boost::math::normal(), 1 - alpha / (2 * n));
  const bool gap_found = p_chi2 < alpha || zmax > zcrit;
  rep["gap_map"] = gap;
  rep["gap_test"] = {{"chi2", chi2}, {"dof", dof}, {"p_value", p_chi2}, {"max_abs_z", zmax},
                     {"z_bound", zcrit}, {"gap", gap_found}};
  if (opt.gap_only) {
    rep["failed_runs"] = en.failures_json();
    rep["runs"] = {{"made", model.stats().made}, {"cached", model.stats().cached},
                   {"wall_s", model.stats().wall_s}, {"by_stage", en.runs_by_stage},
                   {"design_step", c.settings.design_step}};
    return res;
  }
  if (!gap_found) {
    res.verdict.kind = "no gap";
    // "No gap" from a model whose own discretisation uncertainty dwarfs the measurement's is
    // no evidence of agreement: say so.
    int limited = 0;
    for (const auto& r : en.rows) limited += r.unum > r.um;
    const bool numerically_limited = 2 * limited > static_cast<int>(en.rows.size());
    std::string why = "calibrated baseline consistent with the data within u_val";
    if (numerically_limited)
      why += "; but u_num exceeds u_meas on " + std::to_string(limited) + " of " +
             std::to_string(en.rows.size()) +
             " values: the model's discretisation uncertainty, not agreement, closes the gap (refine the baseline)";
    rep["verdict"] = {{"kind", "no gap"}, {"effects", json::array()}, {"why", why},
                      {"numerically_limited", numerically_limited}};
    rep["ranking"] = json::array();
    rep["failed_runs"] = en.failures_json();
    rep["runs"] = {{"made", model.stats().made}, {"cached", model.stats().cached},
                   {"wall_s", model.stats().wall_s},
                   {"calibration_configs", en.direct_configs + en.surrogate_configs},
                   {"surrogate", c.settings.surrogate}, {"by_stage", en.runs_by_stage},
                 {"design_step", c.settings.design_step}};
    return res;
  }

  // ---- 4. screening: signature beyond the span of the baseline sensitivities
  const VectorXd r_cal = en.residual(base.S, true);
  // The span that re-tuning can mimic is the span of the baseline parameters that are free to
  // move: a parameter pinned at a bound of its prior by the data (the fit wants to go beyond it)
  // can mimic nothing in that direction, so its column leaves the projector. Without this, a
  // gap that is a strength the baseline cannot reach (the Taylor self-test's strong rate
  // hardening, SIGY at 600 MPa, the top of its prior) was projected away as "re-tuning" and
  // no effect could be credited for it. A pinned parameter may still move inwards: the re-tunes
  // below are clamped to the prior, and what they cannot reproduce stays in the remainder.
  MatrixXd J = base.J;
  json pinned = json::array();
  {
    const VectorXd grad = J.transpose() * r_cal;  // d(chi^2 / 2) / dx: descent is -grad
    for (Eigen::Index j = 0; j < base.x.size(); ++j) {
      const bool out_hi = base.x[j] >= 1 - 1e-9 && grad[j] < 0;
      const bool out_lo = base.x[j] <= 1e-9 && grad[j] > 0;
      if (out_hi || out_lo) {
        J.col(j).setZero();
        pinned.push_back(base.vars[j].name);
      }
    }
  }
  const MatrixXd P = J * (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse() * J.transpose();
  const MatrixXd I = MatrixXd::Identity(r_cal.size(), r_cal.size());
  const VectorXd r_perp = (I - P) * r_cal;
  // Each physical effect is switched on at its nominal value and at both ends of its prior; its
  // credit is the best it can do anywhere between off and one of those points (no extrapolation
  // beyond the prior). Numerical effects are taken whole (a refinement has no amplitude).
  std::vector<Config> sig_cfgs;
  std::vector<const Effect*> screened;
  Config at_base;
  for (const auto& [k, v] : base.values) at_base.params[k] = v;
  json unavailable = json::array();
  for (const auto& e : c.effects) {
    if (!e.available) {
      unavailable.push_back({{"effect", e.name}, {"why", e.unavailable_reason}});
      continue;
    }
    screened.push_back(&e);
    Config on = merge(at_base, switch_on(e));
    if (e.numerical) {
      sig_cfgs.push_back(on);
      continue;
    }
    const auto& p = e.params.front();
    for (double val : {p.start, p.lo, p.hi}) {
      on.params[p.name] = val;
      sig_cfgs.push_back(on);
    }
  }
  std::vector<std::string> sig_errors;
  en.stage = "screening";
  const auto sig = en.eval_design(sig_cfgs, c.baseline, en.cal_cases(), &sig_errors);
  // A signature is the change the effect makes: with a design lattice both sides come from the
  // same lattice nodes (the effect-off side interpolated like the effect-on side), so the
  // interpolation's own error cancels in the difference instead of entering the signature.
  const VectorXd r_ref = c.settings.design_step > 0
                             ? VectorXd(en.residual(en.eval_design({at_base}, c.baseline, en.cal_cases())[0], true))
                             : r_cal;
  struct Screen {
    const Effect* e;
    VectorXd s, sp;  // signature at nominal, and its part beyond the baseline's span
    double credit = 0, amplitude = 0, mimicked = 0;
    std::string at;  // where the credit was found: nominal, lo, hi
    bool ok = true;
  };
  std::vector<Screen> sc;
  const double credit_min = chi2_quantile(1 - alpha / std::max<size_t>(1, screened.size()), 1);
  const double r2 = r_perp.squaredNorm();
  // The nominal signature's linear projection leaves the baseline's own curvature behind (a
  // 10 % strength scale is a 10 % SIGY change, not a linear one). So the baseline is re-tuned
  // for real by the Gauss-Newton step that mimics the signature, with the effect on, and what
  // remains of that is the part no re-tuning reproduces. A physical effect is re-tuned at each of
  // its three points (nominal and both prior ends): the part beyond the baseline does not grow
  // in proportion to the whole signature (a strong Cowper-Symonds term is mostly a strength
  // rise, which SIGY mimics, plus a velocity trend that grows faster than the rise), so the
  // reach of the nominal's remainder cannot be read off the whole signatures' norms (the defect
  // that lost the Taylor self-test's rate_hardening draw 1: credit 0 at a strong SRC).
  const MatrixXd Jpinv = (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse() * J.transpose();
  std::vector<Config> retune_cfgs;
  for (size_t q = 0; q < sig_cfgs.size(); ++q) {
    Config cfg = sig_cfgs[q];
    const VectorXd s0 = en.residual(sig[q], true) - r_ref;
    if (s0.allFinite()) {
      const VectorXd dx = -Jpinv * s0;
      for (Eigen::Index j = 0; j < base.x.size(); ++j)
        cfg.params[base.vars[j].name] = to_phys(base.vars[j], base.x[j] + dx[j]);
    }
    retune_cfgs.push_back(cfg);
  }
  const auto retuned = en.eval_design(retune_cfgs, c.baseline, en.cal_cases(), &sig_errors);
  size_t k = 0;
  for (const Effect* e : screened) {
    Screen s{e, {}, {}, 0, 0, 0, "nominal", true};
    const int npts = e->numerical ? 1 : 3;
    std::vector<VectorXd> sq(npts), spq(npts);
    for (int q = 0; q < npts; ++q, ++k) {
      sq[q] = en.residual(sig[k], true) - r_ref;
      if (!sq[q].allFinite()) s.ok = false;
      const VectorXd sr = en.residual(retuned[k], true) - r_ref;
      spq[q] = (I - P) * (sr.allFinite() ? sr : sq[q]);
    }
    if (!s.ok) {
      sc.push_back(s);
      continue;
    }
    s.s = sq[0];
    s.sp = spq[0];
    const double ss = s.s.squaredNorm(), sps = s.sp.squaredNorm();
    s.mimicked = ss > 0 ? 1 - sps / ss : 1.0;
    if (e->numerical) {
      s.amplitude = 1;
      s.credit = r2 - (r_perp + s.sp).squaredNorm();
      s.at = "whole";
    } else {
      // Each point's remainder is a direction beyond the baseline; the effect is credited the
      // best it does anywhere on the segments from off to one of its three points (no
      // extrapolation beyond the prior). The nominal's segment may run past the nominal as far as
      // the prior ends' remainders reach along it (their projections on it, signed by side).
      const auto& p = e->params.front();
      const double off = e->off.at(p.name);
      const double vals[3] = {p.start, p.lo, p.hi};
      const char* names[3] = {"nominal", "lo", "hi"};
      double amin = 0, amax = 1;
      if (sps > 0)
        for (int q = 1; q < 3; ++q) {
          const double side = (vals[q] - off) * (p.start - off) > 0 ? 1.0 : -1.0;
          const double reach = side * std::abs(spq[q].dot(s.sp)) / sps;
          amin = std::min(amin, reach), amax = std::max(amax, reach);
        }
      auto best_on = [&](const VectorXd& d, double lo, double hi, double& a) {
        const double dd = d.squaredNorm();
        if (!(dd > 0)) return a = 0, 0.0;
        a = std::clamp(-r_perp.dot(d) / dd, lo, hi);
        return r2 - (r_perp + a * d).squaredNorm();
      };
      double a = 0;
      s.credit = best_on(s.sp, amin, amax, a);
      s.amplitude = a;
      s.at = "nominal, amplitude range [" + std::to_string(amin).substr(0, 6) + ", " + std::to_string(amax).substr(0, 6) + "]";
      for (int q = 1; q < 3; ++q) {
        const double cq = best_on(spq[q], 0.0, 1.0, a);
        if (cq > s.credit) {
          s.credit = cq;
          s.sp = spq[q];  // the rivals' test compares the direction that earned the credit
          s.amplitude = a;
          s.at = std::string("towards ") + names[q] + " (" + std::to_string(vals[q]).substr(0, 10) + "), fraction " +
                 std::to_string(a).substr(0, 5);
        }
      }
    }
    sc.push_back(s);
  }
  std::sort(sc.begin(), sc.end(), [](const Screen& a, const Screen& b) { return a.credit > b.credit; });
  json js = json::array();
  for (const auto& s : sc) {
    json rivals = json::array();
    for (const auto& t : sc)
      if (&t != &s && s.ok && t.ok && s.sp.norm() > 0 && t.sp.norm() > 0) {
        const double cs = s.sp.dot(t.sp) / (s.sp.norm() * t.sp.norm());
        if (std::abs(cs) > c.settings.parallel_cos) rivals.push_back({{"effect", t.e->name}, {"cos", cs}});
      }
    js.push_back({{"effect", s.e->name}, {"kind", s.e->numerical ? "numerical" : "physical"},
                  {"ok", s.ok}, {"credit_chi2", s.credit}, {"significant", s.credit > credit_min},
                  {"amplitude", s.amplitude}, {"credit_at", s.at}, {"mimicked_by_baseline", s.mimicked},
                  {"signature_norm", s.ok ? s.s.norm() : 0.0}, {"parallel", rivals}, {"cost", s.e->cost}});
  }
  rep["screening"] = {{"credit_threshold", credit_min}, {"effects", js}, {"unavailable", unavailable},
                      {"baseline_pinned_at_bound", pinned}};
  if (!sig_errors.empty()) rep["screening_errors"] = sig_errors;

  // ---- 5. attribution: each promising effect calibrated with the baseline, judged held out
  struct Attr {
    const Effect* e;
    Fit f;
    double lr_cal = 0, gain_held = 0, p_all = 0;
    bool explains = false, away_from_off = false, helps_heldout = false;
    bool partial = false;  // below the credit threshold: reported as the best partial, never named
  };
  std::vector<Attr> at;
  const double lr_min = chi2_quantile(1 - alpha, 1);
  // The 95 % interval of an attributed physical effect's parameter is its profile-likelihood
  // interval (issue 12), not the linearised one: the calibration split's chi^2 with the effect's
  // parameter held at each node k / N of its prior (scaled coordinate; N = 1 / design_step, else
  // 8) and at the fitted value, the baseline re-calibrated at each point; inside where chi^2 -
  // its minimum <= chi2_{1, 0.95} = 3.84 (Wilks), edges interpolated linearly between points.
  // Why: where the effect trades against a baseline parameter (Cowper-Symonds SRC against SIGY
  // on a narrow speed series) the Jacobian at the fit is nearly singular and a response that
  // flattens along a log prior makes the linearised interval the whole prior whatever the data;
  // the profile asks the question the interval answers ("which values can the data not rule
  // out, the baseline re-tuned?") directly, and says when an end of the prior stays allowed
  // (open_low / open_high). It is only as fine as its points; a hull over a disjoint set is
  // flagged (disjoint).
  auto profile_interval = [&](const Effect& e, const Fit& f) -> json {
    const ParamRange& p = e.params.front();
    Eigen::Index ip = -1;
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(f.vars.size()); ++i)
      if (f.vars[i].name == p.name) ip = i;
    if (ip < 0) return json();
    const int N = c.settings.design_step > 0 ? static_cast<int>(std::lround(1 / c.settings.design_step)) : 8;
    const double q = chi2_quantile(0.95, 1);
    std::vector<ParamRange> lat = c.baseline;
    lat.push_back(p);
    struct Pt {
      double x, chi2;
      std::map<std::string, double> base;
      std::string error;  // weft's reason when the point's runs failed
    };
    std::vector<Pt> pts;
    // From the fit outwards, each point's baseline starting at its neighbour's answer, so that
    // the re-tune follows the valley instead of restarting from the far end of the prior.
    auto point = [&](double x, const std::map<std::string, double>& start) {
      std::vector<ParamRange> vars = c.baseline;
      for (auto& v : vars) v.start = start.at(v.name);
      Config fixed = switch_on(e);
      fixed.params[p.name] = to_phys(p, x);
      std::map<std::string, double> vals;
      const double chi = en.profile_chi2(vars, lat, fixed, vals);
      pts.push_back({x, chi, vals, std::isfinite(chi) ? std::string() : "runs failed" + en.because()});
      return std::isfinite(chi) ? vals : start;
    };
    std::map<std::string, double> from0;
    for (const auto& b : c.baseline) from0[b.name] = f.values.at(b.name);
    const double xf = f.x[ip];
    point(xf, from0);
    const int k0 = static_cast<int>(std::floor(xf * N));
    auto from = from0;
    for (int k = std::min(k0 + 1, N); k <= N; ++k)
      if (std::abs(static_cast<double>(k) / N - xf) > 1e-12) from = point(static_cast<double>(k) / N, from);
    from = from0;
    for (int k = std::min(k0, N); k >= 0; --k)
      if (std::abs(static_cast<double>(k) / N - xf) > 1e-12) from = point(static_cast<double>(k) / N, from);
    double cmin = std::numeric_limits<double>::infinity();
    std::vector<std::pair<double, double>> ok;  // (x, delta chi^2) of the points whose runs worked
    // Where the points cross the threshold: sqrt(delta chi^2) interpolated linearly between the
    // last point inside and the first outside (exact for a quadratic profile; the chord of delta
    // chi^2 itself lies above a convex profile and would put the edge too close to the minimum).
    auto edges = [&](double& lo, double& hi, size_t& i0, size_t& i1) {
      std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) { return a.x < b.x; });
      ok.clear();
      cmin = std::numeric_limits<double>::infinity();
      for (const auto& t : pts)
        if (std::isfinite(t.chi2)) cmin = std::min(cmin, t.chi2);
      for (const auto& t : pts)
        if (std::isfinite(t.chi2)) ok.push_back({t.x, t.chi2 - cmin});
      if (ok.empty()) return false;
      i0 = 0, i1 = ok.size() - 1;
      while (ok[i0].second > q) ++i0;  // the minimum (delta 0) is inside: both loops stop
      while (ok[i1].second > q) --i1;
      auto cross = [&](size_t in, size_t outp) {
        const double si = std::sqrt(ok[in].second), so = std::sqrt(ok[outp].second), sq = std::sqrt(q);
        return ok[in].first + (sq - si) / (so - si) * (ok[outp].first - ok[in].first);
      };
      lo = i0 == 0 ? ok[0].first : cross(i0, i0 - 1);
      hi = i1 + 1 == ok.size() ? ok.back().first : cross(i1, i1 + 1);
      return true;
    };
    double lo = 0, hi = 1;
    size_t i0 = 0, i1 = 0;
    if (edges(lo, hi, i0, i1)) {
      // One more point at each closed edge (its baseline started from the nearest point's
      // answer), then the edges again: the nodes alone fix an edge only to within a cell.
      std::vector<std::pair<double, std::map<std::string, double>>> more;
      auto base_at = [&](double x) {
        const Pt* best = nullptr;
        for (const auto& t : pts)
          if (std::isfinite(t.chi2) && (!best || std::abs(t.x - x) < std::abs(best->x - x))) best = &t;
        return best ? best->base : from0;
      };
      if (i0 > 0) more.push_back({lo, base_at(lo)});
      if (i1 + 1 < ok.size()) more.push_back({hi, base_at(hi)});
      for (const auto& [x, b] : more) point(x, b);
      if (!more.empty()) edges(lo, hi, i0, i1);
    }
    json jp = json::array();
    for (const auto& t : pts) {
      json jt = {{"value", to_phys(p, t.x)}, {"x", t.x}, {"baseline", t.base}};
      if (std::isfinite(t.chi2)) {
        jt["chi2_calibration"] = t.chi2;
        jt["delta_chi2"] = t.chi2 - cmin;
      } else {
        jt["error"] = t.error;
      }
      jp.push_back(jt);
    }
    json out = {{"param", p.name}, {"threshold", q}, {"points", jp}, {"nodes", N}};
    if (ok.empty()) return out;
    bool disjoint = false;
    for (size_t i = i0; i <= i1; ++i) disjoint = disjoint || ok[i].second > q;
    out["interval95"] = {to_phys(p, lo), to_phys(p, hi)};
    out["open_low"] = i0 == 0 && ok[0].first <= 1e-12;
    out["open_high"] = i1 + 1 == ok.size() && ok.back().first >= 1 - 1e-12;
    out["disjoint"] = disjoint;
    out["width_prior_fraction"] = hi - lo;
    return out;
  };
  int taken = 0;
  en.stage = "attribution";
  auto attribute = [&](const Screen& s, bool partial) {
    Attr a{s.e, {}, 0, 0, 0, false, false, false, partial};
    std::vector<ParamRange> vars = c.baseline;
    for (auto p : s.e->params) {
      if (!s.e->numerical) p.start = p.start;  // screening's nominal is the first guess
      vars.push_back(p);
    }
    for (auto& v : vars)
      if (base.values.count(v.name)) v.start = base.values.at(v.name);
    a.f = en.calibrate(vars, switch_on(*s.e));
    if (!a.f.error.empty()) return;
    a.lr_cal = base.chi2_cal - a.f.chi2_cal;
    a.gain_held = base.chi2_held - a.f.chi2_held;
    const double nall = n - static_cast<double>(vars.size());
    a.p_all = chi2_sf(a.f.chi2_cal + a.f.chi2_held, nall);
    double zm = 0;
    for (const auto& r : en.rows) zm = std::max(zm, std::abs((a.f.S[r.c][r.o] - r.d) / r.uval));
    a.away_from_off = a.lr_cal > lr_min;
    const bool has_held = std::isfinite(base.chi2_held) && en.residual(base.S, false).size() > 0;
    a.helps_heldout = !has_held || a.gain_held > lr_min;
    a.explains = a.p_all > alpha && zm <= zcrit;
    at.push_back(std::move(a));
  };
  for (const auto& s : sc) {
    if (!s.ok || s.credit <= credit_min || taken >= c.settings.top_k) continue;
    ++taken;
    attribute(s, false);
  }
  // Nothing passes the credit threshold: the best-credited physical effect is still calibrated
  // with the baseline, so that the verdict "unexplained" can say how far its best partial
  // effect gets on the held-out split (one calibration; it can never be named, and the pair
  // search stays reserved for effects that passed the screening).
  const bool any_passed = taken > 0;
  if (!any_passed)
    for (const auto& s : sc)
      if (s.ok && !s.e->numerical && s.credit > 0) {
        attribute(s, true);
        break;
      }
  json ja = json::array();
  en.stage = "profile interval";
  for (const auto& a : at) {
    json pv = json::object();
    for (Eigen::Index i = 0; i < a.f.x.size(); ++i) {
      const auto& p = a.f.vars[i];
      const double s = std::sqrt(std::max(a.f.cov(i, i), 0.0));
      const json lin = {to_phys(p, a.f.x[i] - 1.96 * s), to_phys(p, a.f.x[i] + 1.96 * s)};
      pv[p.name] = {{"value", a.f.values.at(p.name)}, {"interval95", lin}, {"interval95_linearised", lin},
                    {"interval_method", "linearised"}};
    }
    // The effect's parameter: the profile interval where it could be computed.
    if (!a.e->numerical && !a.e->params.empty()) {
      const json pr = profile_interval(*a.e, a.f);
      const std::string& n = a.e->params.front().name;
      if (pr.contains("interval95")) {
        pv[n]["interval95"] = pr["interval95"];
        pv[n]["interval_method"] = "profile";
      }
      if (!pr.is_null()) pv[n]["profile"] = pr;
    }
    ja.push_back({{"effect", a.e->name}, {"kind", a.e->numerical ? "numerical" : "physical"},
                  {"parameters", pv}, {"chi2_calibration", a.f.chi2_cal},
                  {"chi2_heldout", a.f.chi2_held}, {"lr_calibration", a.lr_cal},
                  {"heldout_gain_chi2", a.gain_held},
                  {"rms_z_heldout_before", rms(en.residual(base.S, false))},
                  {"rms_z_heldout_after", rms(en.residual(a.f.S, false))},
                  {"p_value_all", a.p_all}, {"away_from_off", a.away_from_off},
                  {"helps_heldout", a.helps_heldout}, {"explains_gap", a.explains},
                  {"below_credit_threshold", a.partial}, {"predictions", grid_json(c, a.f.S)}});
  }
  rep["attribution"] = ja;
  rep["baseline_predictions"] = grid_json(c, base.S);

  // ---- 6. verdict
  std::vector<const Attr*> good;
  for (const auto& a : at)
    if (a.explains && a.away_from_off && a.helps_heldout && !a.partial) good.push_back(&a);
  std::sort(good.begin(), good.end(), [](const Attr* a, const Attr* b) {
    return a->f.chi2_cal + a->f.chi2_held < b->f.chi2_cal + b->f.chi2_held;
  });
  // ---- 5a. forward (stepwise) attribution (issue 12): the screening's top_k cut decides only
  // which effects are calibrated alone first; after that, the lead (the best single effect that
  // passed the screening, is away from off and helps the held-out split, and each rival within
  // the 1-dof threshold of it; every such single where none explains the gap) is taken into the model, the rest of the catalogue is screened
  // again against what the lead's fit leaves (its span: the baseline plus the lead's parameter,
  // re-tuned for real as in step 4), and every effect credited beyond the screening's threshold
  // there is calibrated together with the lead. The best of them joins when the evidence asks
  // for each member: the calibration chi^2 falls by more than the 1-dof threshold when it is
  // added, every member already in is still needed (dropping it costs more than the threshold),
  // and the held-out split gets no worse. Then the same again from the larger model, until
  // nothing in the residual is credited beyond the threshold or nothing earns its place. Why:
  // a fixed top_k cut of the first screening never tried a second true effect that the first
  // one's signature hid (the 1/10-bar pair control: friction fourth behind rate hardening and two
  // effects that mimic it); and the gap test alone cannot be the gate, since an omnibus chi^2
  // over every value is blind to one direction that a named signature resolves. A decoy cannot
  // get in without passing the rescreen's threshold (Bonferroni over the catalogue) and the
  // calibration likelihood-ratio test, and a residual whose chi^2 beyond the span is already
  // below the threshold is not rescreened at all (no credit can exceed it: no runs).
  struct Combo {
    std::vector<const Effect*> effects;  // in the order they joined
    Fit f;
    double p_all = 0, gain_held = 0;
    bool explains = false, helps_heldout = false, each_needed = true;
    std::vector<std::string> rivals;  // effects that fit a step as well as the one taken
    std::vector<Grid> rival_S;  // each rival's predictions in place of the one taken (empty: its fit failed)
    std::vector<double> rival_dchi2;  // its chi^2 on both splits minus the one taken's
  };
  std::vector<Combo> combos;
  std::vector<const Effect*> stepwise_leads;  // tried stepwise: the pair search below skips them
  const bool has_held_split = std::isfinite(base.chi2_held) && en.residual(base.S, false).size() > 0;
  const Eigen::Index n_cal_rows = en.residual(base.S, true).size();
  {
    auto key_of = [](std::vector<const Effect*> es) {
      std::vector<std::string> ns;
      for (const Effect* e : es) ns.push_back(e->name);
      std::sort(ns.begin(), ns.end());
      std::string k;
      for (const auto& s : ns) k += (k.empty() ? "" : "+") + s;
      return k;
    };
    std::map<std::string, Fit> fit_of;  // std::map: references stay valid as it grows
    for (const auto& a : at)
      if (!a.partial) fit_of[a.e->name] = a.f;
    auto fixed_of = [](const std::vector<const Effect*>& es) {
      Config f;
      for (const Effect* e : es) f = merge(f, switch_on(*e));
      return f;
    };
    // The baseline with every effect of `es`, started from `from`'s values where it has them.
    auto fit_set = [&](const std::vector<const Effect*>& es, const Fit* from) -> const Fit& {
      const std::string key = key_of(es);
      if (auto it = fit_of.find(key); it != fit_of.end()) return it->second;
      std::vector<ParamRange> vars = c.baseline;
      for (auto& q : vars) q.start = base.values.at(q.name);
      for (const Effect* e : es)
        for (const auto& q : e->params) vars.push_back(q);
      if (from && from->error.empty())
        for (auto& q : vars)
          if (from->values.count(q.name)) q.start = from->values.at(q.name);
      en.stage = "stepwise attribution";
      return fit_of[key] = en.calibrate(vars, fixed_of(es));
    };
    auto judge = [&](const Fit& f, double& p_all) {
      p_all = chi2_sf(f.chi2_cal + f.chi2_held, n - static_cast<double>(f.vars.size()));
      double zm = 0;
      for (const auto& r : en.rows) zm = std::max(zm, std::abs((f.S[r.c][r.o] - r.d) / r.uval));
      return p_all > alpha && zm <= zcrit;
    };
    // The rescreen: each effect not in `in`, switched on at its nominal value and both prior ends
    // on top of fit F, re-tuned by the Gauss-Newton step of F's parameters (baseline and the
    // effects already in), credited with the chi^2 it explains beyond their span on the best
    // segment from off to one of its points. Returns the effects above the threshold, best first.
    auto rescreen = [&](const std::vector<const Effect*>& in, const Fit& F, json& jr) {
      std::vector<std::pair<const Effect*, double>> out;
      const VectorXd r = en.residual(F.S, true);
      MatrixXd Jm = F.J;
      const VectorXd grad = Jm.transpose() * r;
      json pinned_m = json::array();
      for (Eigen::Index j = 0; j < F.x.size(); ++j)
        if ((F.x[j] >= 1 - 1e-9 && grad[j] < 0) || (F.x[j] <= 1e-9 && grad[j] > 0)) {
          Jm.col(j).setZero();
          pinned_m.push_back(F.vars[j].name);
        }
      const MatrixXd Jp = (Jm.transpose() * Jm).completeOrthogonalDecomposition().pseudoInverse() * Jm.transpose();
      const MatrixXd Q = MatrixXd::Identity(r.size(), r.size()) - Jm * Jp;
      const VectorXd rp = Q * r;
      const double rr = rp.squaredNorm();
      jr = {{"residual_chi2_calibration", r.squaredNorm()}, {"beyond_span_chi2", rr},
            {"credit_threshold", credit_min}, {"pinned_at_bound", pinned_m}};
      if (!(rr > credit_min)) {
        jr["skipped"] = "the residual's chi^2 beyond the span is below the credit threshold: no effect can be credited";
        return out;
      }
      const Config fixed = fixed_of(in);
      Config atm = fixed;
      for (const auto& [k, v] : F.values) atm.params[k] = v;
      std::vector<Config> cfgs;
      std::vector<const Effect*> who;
      std::vector<int> npts;
      for (const auto& e : c.effects) {
        if (!e.available || std::find(in.begin(), in.end(), &e) != in.end()) continue;
        who.push_back(&e);
        Config on = merge(atm, switch_on(e));
        if (e.numerical) {
          cfgs.push_back(on);
          npts.push_back(1);
          continue;
        }
        const auto& p = e.params.front();
        for (double val : {p.start, p.lo, p.hi}) {
          on.params[p.name] = val;
          cfgs.push_back(on);
        }
        npts.push_back(3);
      }
      en.stage = "stepwise screening";
      const auto sg = en.eval_design(cfgs, F.vars, en.cal_cases());
      const VectorXd rref = c.settings.design_step > 0
                                ? VectorXd(en.residual(en.eval_design({atm}, F.vars, en.cal_cases())[0], true))
                                : r;
      std::vector<Config> rt = cfgs;
      for (size_t q = 0; q < cfgs.size(); ++q) {
        const VectorXd s0 = en.residual(sg[q], true) - rref;
        if (!s0.allFinite()) continue;
        const VectorXd dx = -Jp * s0;
        for (Eigen::Index j = 0; j < F.x.size(); ++j) rt[q].params[F.vars[j].name] = to_phys(F.vars[j], F.x[j] + dx[j]);
      }
      const auto rtd = en.eval_design(rt, F.vars, en.cal_cases());
      json je = json::array();
      size_t q = 0;
      for (size_t w = 0; w < who.size(); ++w) {
        double credit = 0;
        bool ok = true;
        for (int k = 0; k < npts[w]; ++k, ++q) {
          const VectorXd s0 = en.residual(sg[q], true) - rref;
          const VectorXd sr = en.residual(rtd[q], true) - rref;
          if (!s0.allFinite()) {
            ok = false;
            continue;
          }
          const VectorXd d = Q * (sr.allFinite() ? sr : s0);
          const double dd = d.squaredNorm();
          if (!(dd > 0)) continue;
          const double a = who[w]->numerical ? 1.0 : std::clamp(-rp.dot(d) / dd, 0.0, 1.0);
          credit = std::max(credit, rr - (rp + a * d).squaredNorm());
        }
        je.push_back({{"effect", who[w]->name}, {"ok", ok}, {"credit_chi2", credit},
                      {"significant", ok && credit > credit_min}});
        if (ok) out.push_back({who[w], credit});
      }
      std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
      jr["effects"] = je;
      return out;
    };
    std::vector<const Attr*> leads;
    for (const auto& a : at)
      if (!a.partial && a.away_from_off && a.helps_heldout && a.f.error.empty()) leads.push_back(&a);
    std::sort(leads.begin(), leads.end(), [](const Attr* a, const Attr* b) {
      return a->f.chi2_cal + a->f.chi2_held < b->f.chi2_cal + b->f.chi2_held;
    });
    // Where a single effect explains the gap, the leads are it and its rivals (within the 1-dof
    // threshold). Where none does, every eligible single is a lead: the gap needs two effects,
    // and the single fits' order says nothing about which effects the best pair holds (a decoy
    // that mimics parts of both true effects fits best alone; the stand-in's SRC 5e4 + FRIC 0.2:
    // plastic anisotropy alone 115, rate hardening alone 144, the true pair never tried, the
    // verdict a decoy pair). The combinations are judged against each other by their own fit.
    if (!good.empty())
      for (size_t i = 1; i < leads.size(); ++i)
        if (leads[i]->f.chi2_cal + leads[i]->f.chi2_held - (leads[0]->f.chi2_cal + leads[0]->f.chi2_held) >= lr_min) {
          leads.resize(i);
          break;
        }
    json jsw = json::array();
    if (opt.pairs)
      for (const Attr* lead : leads) {
        stepwise_leads.push_back(lead->e);
        std::vector<const Effect*> in{lead->e};
        const Fit* F = &fit_of.at(lead->e->name);
        json jl = {{"lead", lead->e->name}, {"steps", json::array()}};
        std::vector<std::string> step_rivals;
        std::vector<Grid> cur_rival_S;
        std::vector<double> cur_rival_dchi2;
        for (;;) {
          double p_all = 0;
          const bool expl = judge(*F, p_all);
          json st = {{"model", key_of(in)}, {"chi2_calibration", F->chi2_cal}, {"chi2_heldout", F->chi2_held},
                     {"p_value_all", p_all}, {"explains_gap", expl}};
          // One more parameter must leave the calibration split some degrees of freedom.
          if (static_cast<Eigen::Index>(F->vars.size()) + 2 > n_cal_rows) {
            st["stop"] = "no calibration degrees of freedom left for another effect";
            jl["steps"].push_back(st);
            break;
          }
          json jr;
          const auto credited = rescreen(in, *F, jr);  // every effect rescreened, best first
          std::vector<std::pair<const Effect*, double>> cand;
          for (const auto& ec : credited)
            if (ec.second > credit_min) cand.push_back(ec);
          st["rescreen"] = jr;
          const Fit* best = nullptr;
          const Effect* best_e = nullptr;
          std::vector<std::pair<const Effect*, double>> earned;  // (effect, chi^2 on both splits)
          json tried = json::array();
          for (const auto& [e, credit] : cand) {
            std::vector<const Effect*> es = in;
            es.push_back(e);
            const Fit& fj = fit_set(es, F);
            json jt = {{"effect", e->name}, {"credit_chi2", credit}};
            if (!fj.error.empty()) {
              jt["error"] = fj.error;
              tried.push_back(jt);
              continue;
            }
            const double lr_step = F->chi2_cal - fj.chi2_cal;
            const double gain_step = has_held_split ? F->chi2_held - fj.chi2_held : 0.0;
            // Each member already in must still be needed beside the new one.
            double lr_drop_min = std::numeric_limits<double>::infinity();
            std::string weakest;
            for (const Effect* m : in) {
              std::vector<const Effect*> rest;
              for (const Effect* x : es)
                if (x != m) rest.push_back(x);
              const Fit& fr = fit_set(rest, &fj);
              const double d = fr.error.empty() ? fr.chi2_cal - fj.chi2_cal : std::numeric_limits<double>::infinity();
              if (d < lr_drop_min) lr_drop_min = d, weakest = m->name;
            }
            const bool earns = lr_step > lr_min && lr_drop_min > lr_min && gain_step >= 0;
            jt.update({{"chi2_calibration", fj.chi2_cal}, {"chi2_heldout", fj.chi2_held}, {"lr_step_calibration", lr_step},
                       {"lr_drop_min_calibration", lr_drop_min}, {"weakest_member", weakest},
                       {"heldout_gain_chi2", gain_step}, {"earns_place", earns}});
            tried.push_back(jt);
            if (!earns) continue;
            earned.push_back({e, fj.chi2_cal + fj.chi2_held});
            // The best by its chi^2 on both splits, as the verdict ranks single effects.
            if (!best || fj.chi2_cal + fj.chi2_held < best->chi2_cal + best->chi2_held) best = &fj, best_e = e;
          }
          st["tried"] = tried;
          if (!best) {
            st["stop"] = cand.empty() ? (expl ? "the model explains the gap and nothing beyond it passes the threshold"
                                              : "nothing in the residual passes the threshold")
                                      : "no effect detectable in the residual earns its place";
            jl["steps"].push_back(st);
            break;
          }
          st["added"] = best_e->name;
          // Another candidate that earned its place within the 1-dof threshold of the one taken
          // is a rival: the verdict becomes a tie (no rival may come close to a named effect).
          json jriv = json::array();
          const double best_tot = best->chi2_cal + best->chi2_held;
          auto add_rival = [&](const Effect* e, const Fit* fe, const char* why) {
            json jr = {{"effect", e->name}, {"why", why}};
            if (fe && fe->error.empty()) jr["chi2_both_splits_minus_taken"] = fe->chi2_cal + fe->chi2_held - best_tot;
            jriv.push_back(jr);
            step_rivals.push_back(e->name);
            cur_rival_S.push_back(fe && fe->error.empty() ? fe->S : Grid());
            cur_rival_dchi2.push_back(fe && fe->error.empty() ? fe->chi2_cal + fe->chi2_held - best_tot : 0.0);
          };
          for (const auto& [e, tot] : earned)
            if (e != best_e && tot - best_tot < lr_min) {
              std::vector<const Effect*> es = in;
              es.push_back(e);
              add_rival(e, &fit_set(es, F), "earned the step within the 1-dof threshold of the one taken");
            }
          // An effect the rescreen credited within the 1-dof threshold of the one taken, above the
          // threshold or not, is calibrated in its place (on the stand-in, friction at credit 9.9
          // beside plastic anisotropy's 11.4, threshold 10.6): the credit is the linearised gain,
          // the fit is the statistic, so it is a rival when that fit's chi^2 on both splits is
          // within the 1-dof threshold of the one taken (the rule of rule 1 above and of the
          // single effects' tie), or better. The credit alone made rivals that the fit rejects
          // (SRC 5e4 + FRIC 0.2: rate hardening credited 53 beside hardening modulus's 58, its
          // fit 9.8 worse on both splits).
          double best_credit = 0;
          for (const auto& [e, cr] : credited)
            if (e == best_e) best_credit = cr;
          for (const auto& [e, cr] : credited)
            if (e != best_e && cr > best_credit - lr_min &&
                std::find(step_rivals.begin(), step_rivals.end(), e->name) == step_rivals.end()) {
              std::vector<const Effect*> es = in;
              es.push_back(e);
              const Fit& fe = fit_set(es, F);
              if (!fe.error.empty() || fe.chi2_cal + fe.chi2_held - best_tot < lr_min)
                add_rival(e, &fe, "credited within the 1-dof threshold of the one taken, its fit as well");
            }
          if (!jriv.empty()) st["rivals"] = jriv;
          jl["steps"].push_back(st);
          in.push_back(best_e);
          F = best;
        }
        if (in.size() >= 2) {
          Combo cb;
          cb.effects = in;
          cb.f = *F;
          cb.explains = judge(cb.f, cb.p_all);
          cb.gain_held = base.chi2_held - cb.f.chi2_held;
          cb.helps_heldout = !has_held_split || cb.gain_held > lr_min;
          cb.rivals = step_rivals;
          cb.rival_S = cur_rival_S;
          cb.rival_dchi2 = cur_rival_dchi2;
          combos.push_back(cb);
          jl["combination"] = key_of(in);
          jl["explains_gap"] = cb.explains;
          jl["helps_heldout"] = cb.helps_heldout;
        }
        jsw.push_back(jl);
      }
    rep["stepwise"] = jsw;
  }
  std::vector<const Combo*> good_combos;
  for (const auto& cb : combos)
    if (cb.explains && cb.helps_heldout && cb.each_needed) good_combos.push_back(&cb);
  std::stable_sort(good_combos.begin(), good_combos.end(), [](const Combo* a, const Combo* b) {
    return a->f.chi2_cal + a->f.chi2_held < b->f.chi2_cal + b->f.chi2_held;
  });
  {
    // The same combination reached from two leads (A then B, B then A) is one explanation: its
    // best fit stays.
    std::set<std::set<std::string>> seen;
    std::vector<const Combo*> once;
    for (const Combo* cb : good_combos) {
      std::set<std::string> k;
      for (const Effect* e : cb->effects) k.insert(e->name);
      if (seen.insert(k).second) once.push_back(cb);
    }
    good_combos = once;
  }
  Verdict& v = res.verdict;
  json jv;
  // Where two tied explanations differ most, in units of what a measurement there would resolve
  // (the median measurement uncertainty of that observable, with u_num): the case and observable
  // to measure next. set: the verdict's separating_case / separating_observable take it.
  // case_difference_chi2: the squared differences summed over that case's observables, what
  // measuring the whole case adds to the two explanations' chi^2 difference in expectation when
  // the first is true, before either is refitted (the refit takes some of it back: an upper
  // estimate). may_separate: the largest such sum over the campaign's cases (best_case, it may
  // differ from the case of the largest single difference) plus their chi^2 difference now (both
  // splits, the alternative's minus the one taken) exceeds the 1-dof threshold that made them a
  // tie. false: no single case of the campaign, measured, can break the tie.
  auto separate = [&](const Grid& A, const Grid& B, bool set, double dnow) {
    double best_d = -1;
    std::string cs, ob;
    std::vector<double> case_d2(c.cases.size(), 0.0);
    for (size_t ci = 0; ci < c.cases.size(); ++ci)
      for (size_t o = 0; o < c.observables.size(); ++o) {
        std::vector<double> um;
        for (const auto& r : en.rows)
          if (r.o == static_cast<int>(o)) um.push_back(r.um);
        if (um.empty()) continue;
        std::nth_element(um.begin(), um.begin() + um.size() / 2, um.end());
        const double u = std::hypot(um[um.size() / 2], unum[ci][o]);
        const double d = std::abs(A[ci][o] - B[ci][o]) / u;
        if (!std::isfinite(d)) continue;
        case_d2[ci] += d * d;
        if (d > best_d) best_d = d, cs = c.cases[ci].name, ob = c.observables[o].name;
      }
    if (set) v.separating_case = cs, v.separating_observable = ob;
    const int ci = cs.empty() ? -1 : c.case_index(cs);
    const double cd2 = ci >= 0 ? case_d2[ci] : 0.0;
    const size_t bc = std::max_element(case_d2.begin(), case_d2.end()) - case_d2.begin();
    const double bd2 = case_d2.empty() ? 0.0 : case_d2[bc];
    return json{{"case", cs}, {"observable", ob}, {"difference_sigma", best_d}, {"case_difference_chi2", cd2},
                {"best_case", case_d2.empty() ? std::string() : c.cases[bc].name}, {"best_case_difference_chi2", bd2},
                {"chi2_difference_now", dnow}, {"may_separate", dnow + bd2 > lr_min}};
  };
  // ---- 5b. two effects: when no single effect explains the gap, the best single one is paired
  // with each other leading effect of the screening, and if no such pair explains it, every
  // pair among those leaders is tried (a strong second effect can push the right first one out
  // of the single ranking). Each pair is calibrated with the baseline and judged like a single
  // effect, and both must earn their place: the pair's calibration chi^2 beats each of its
  // effects alone by the 1-dof threshold. Since the stepwise step (5a) this is the fallback for
  // a wrong lead: pairs that hold a stepwise lead are not tried again here.
  struct PairAttr {
    const Effect* a;
    const Effect* b;
    Fit f;
    double lr_both = 0, gain_held = 0, p_all = 0;
    bool explains = false, both_needed = false, helps_heldout = false;
  };
  std::vector<PairAttr> pairs;
  const Attr* best_single = nullptr;
  for (const auto& a : at)
    if (!best_single || a.f.chi2_cal + a.f.chi2_held < best_single->f.chi2_cal + best_single->f.chi2_held)
      best_single = &a;
  if (opt.pairs && any_passed && good.empty() && good_combos.empty() && best_single) {
    en.stage = "pair attribution";
    std::map<const Effect*, Fit> single;  // std::map: references stay valid as it grows
    for (const auto& a : at) single[a.e] = a.f;
    auto single_fit = [&](const Effect* e) -> const Fit& {
      auto it = single.find(e);
      if (it != single.end()) return it->second;
      std::vector<ParamRange> vars = c.baseline;
      for (auto& q : vars) q.start = base.values.at(q.name);
      for (const auto& q : e->params) vars.push_back(q);
      return single[e] = en.calibrate(vars, switch_on(*e));
    };
    // Leaders by their own nonlinear fit on the calibration split, not by the screening's
    // linear credit: a strong second effect bends the first one's signature out of the linear
    // ranking (seen in the self-test's two-effect control). Costs one calibration per effect,
    // only when no single effect explains the gap.
    std::vector<const Effect*> leaders;
    for (const auto& s : sc)
      if (s.ok && single_fit(s.e).error.empty()) leaders.push_back(s.e);
    std::stable_sort(leaders.begin(), leaders.end(), [&](const Effect* a, const Effect* b) {
      return single.at(a).chi2_cal < single.at(b).chi2_cal;
    });
    if (static_cast<int>(leaders.size()) > c.settings.top_k + 1) leaders.resize(c.settings.top_k + 1);
    auto try_pair = [&](const Effect* ea, const Effect* eb) {
      // A stepwise lead has had its partners tried (5a) under the rescreen's threshold: pairing
      // it again here without that gate would let in what the residual did not credit (on the
      // stand-in's out-of-catalogue softening step, thermal softening + friction at a friction
      // credit of 7 against a threshold of 10.6).
      for (const Effect* l : stepwise_leads)
        if (l == ea || l == eb) return;
      const Fit& fa = single_fit(ea);
      const Fit& fb = single_fit(eb);
      PairAttr pa{ea, eb, {}, 0, 0, 0, false, false, false};
      std::vector<ParamRange> vars = c.baseline;
      for (const auto& q : ea->params) vars.push_back(q);
      for (const auto& q : eb->params) vars.push_back(q);
      for (auto& q : vars) {
        if (fa.error.empty() && fa.values.count(q.name)) q.start = fa.values.at(q.name);
        else if (fb.error.empty() && fb.values.count(q.name)) q.start = fb.values.at(q.name);
      }
      pa.f = en.calibrate(vars, merge(switch_on(*ea), switch_on(*eb)));
      if (!pa.f.error.empty()) return;
      const double ca = fa.error.empty() ? fa.chi2_cal : base.chi2_cal;
      const double cb = fb.error.empty() ? fb.chi2_cal : base.chi2_cal;
      pa.lr_both = std::min(ca, cb) - pa.f.chi2_cal;
      pa.gain_held = base.chi2_held - pa.f.chi2_held;
      pa.p_all = chi2_sf(pa.f.chi2_cal + pa.f.chi2_held, n - static_cast<double>(vars.size()));
      double zm = 0;
      for (const auto& r : en.rows) zm = std::max(zm, std::abs((pa.f.S[r.c][r.o] - r.d) / r.uval));
      const bool has_held = std::isfinite(base.chi2_held) && en.residual(base.S, false).size() > 0;
      pa.helps_heldout = !has_held || pa.gain_held > lr_min;
      pa.both_needed = pa.lr_both > lr_min;
      pa.explains = pa.p_all > alpha && zm <= zcrit;
      pairs.push_back(std::move(pa));
    };
    auto any_good = [&] {
      for (const auto& pa : pairs)
        if (pa.explains && pa.both_needed && pa.helps_heldout) return true;
      return false;
    };
    for (size_t j = 1; j < leaders.size(); ++j) try_pair(leaders[0], leaders[j]);
    if (!any_good())
      for (size_t i = 1; i < leaders.size(); ++i)
        for (size_t j = i + 1; j < leaders.size(); ++j) try_pair(leaders[i], leaders[j]);
  }
  json jp = json::array();
  for (const auto& pa : pairs) {
    json pv = json::object();
    for (Eigen::Index i = 0; i < pa.f.x.size(); ++i) {
      const auto& p = pa.f.vars[i];
      const double sd = std::sqrt(std::max(pa.f.cov(i, i), 0.0));
      pv[p.name] = {{"value", pa.f.values.at(p.name)},
                    {"interval95", {to_phys(p, pa.f.x[i] - 1.96 * sd), to_phys(p, pa.f.x[i] + 1.96 * sd)}}};
    }
    jp.push_back({{"effects", {pa.a->name, pa.b->name}}, {"parameters", pv},
                  {"chi2_calibration", pa.f.chi2_cal}, {"chi2_heldout", pa.f.chi2_held},
                  {"lr_both_calibration", pa.lr_both}, {"heldout_gain_chi2", pa.gain_held},
                  {"rms_z_heldout_before", rms(en.residual(base.S, false))},
                  {"rms_z_heldout_after", rms(en.residual(pa.f.S, false))},
                  {"p_value_all", pa.p_all}, {"both_needed", pa.both_needed},
                  {"helps_heldout", pa.helps_heldout}, {"explains_gap", pa.explains},
                  {"predictions", grid_json(c, pa.f.S)}});
  }
  // The stepwise combinations (5a) in the same form, in the order their effects joined.
  for (const auto& cb : combos) {
    json pv = json::object();
    for (Eigen::Index i = 0; i < cb.f.x.size(); ++i) {
      const auto& p = cb.f.vars[i];
      const double sd = std::sqrt(std::max(cb.f.cov(i, i), 0.0));
      pv[p.name] = {{"value", cb.f.values.at(p.name)},
                    {"interval95", {to_phys(p, cb.f.x[i] - 1.96 * sd), to_phys(p, cb.f.x[i] + 1.96 * sd)}}};
    }
    json names = json::array();
    for (const Effect* e : cb.effects) names.push_back(e->name);
    jp.push_back({{"effects", names}, {"stepwise", true}, {"parameters", pv},
                  {"chi2_calibration", cb.f.chi2_cal}, {"chi2_heldout", cb.f.chi2_held},
                  {"heldout_gain_chi2", cb.gain_held},
                  {"rms_z_heldout_before", rms(en.residual(base.S, false))},
                  {"rms_z_heldout_after", rms(en.residual(cb.f.S, false))},
                  {"p_value_all", cb.p_all}, {"both_needed", cb.each_needed},
                  {"helps_heldout", cb.helps_heldout}, {"explains_gap", cb.explains},
                  {"predictions", grid_json(c, cb.f.S)}});
  }
  if (!jp.empty()) rep["pair_attribution"] = jp;
  std::vector<const PairAttr*> good_pairs;
  for (const auto& pa : pairs)
    if (pa.explains && pa.both_needed && pa.helps_heldout) good_pairs.push_back(&pa);
  std::sort(good_pairs.begin(), good_pairs.end(), [](const PairAttr* a, const PairAttr* b) {
    return a->f.chi2_cal + a->f.chi2_held < b->f.chi2_cal + b->f.chi2_held;
  });
  if (!good_combos.empty()) {
    // A stepwise combination (5a) whose every member earned its place and which explains the
    // gap on both splits: it outranks a single effect that passes the gap test alone (the
    // members beyond the lead are evidence the omnibus test did not see). Another combination
    // (from a lead tied with the first) within the 1-dof threshold makes a tie.
    const Combo* bc = good_combos.front();
    const double best_tot = bc->f.chi2_cal + bc->f.chi2_held;
    for (const Effect* e : bc->effects) v.effects.push_back(e->name);
    json alts = json::array();
    // Each alternative with the measurement that would separate it from the combination taken
    // (the first one's is the verdict's separating case), as for a tie of single effects.
    json seps = json::array();
    for (size_t k = 1; k < good_combos.size(); ++k) {
      if (good_combos[k]->f.chi2_cal + good_combos[k]->f.chi2_held - best_tot >= lr_min) continue;
      std::string a;
      for (const Effect* e : good_combos[k]->effects) {
        a += (a.empty() ? "" : " + ") + e->name;
        if (std::find(v.effects.begin(), v.effects.end(), e->name) == v.effects.end()) v.effects.push_back(e->name);
      }
      alts.push_back(a);
      json sp = separate(bc->f.S, good_combos[k]->f.S, seps.empty(),
                         good_combos[k]->f.chi2_cal + good_combos[k]->f.chi2_held - best_tot);
      sp["alternative"] = a;
      seps.push_back(sp);
    }
    for (size_t k = 0; k < bc->rivals.size(); ++k) {
      const auto& r = bc->rivals[k];
      alts.push_back("rival step: " + r);
      if (std::find(v.effects.begin(), v.effects.end(), r) == v.effects.end()) v.effects.push_back(r);
      if (!bc->rival_S[k].empty()) {
        json sp = separate(bc->f.S, bc->rival_S[k], seps.empty(), bc->rival_dchi2[k]);
        sp["alternative"] = "rival step: " + r;
        seps.push_back(sp);
      }
    }
    if (!seps.empty()) {
      jv["separating"] = seps.front();
      jv["separating_each"] = seps;
    }
    v.kind = alts.empty() ? "named" : "tie";
    std::string what;
    bool num = false;
    for (const Effect* e : bc->effects) what += (what.empty() ? "" : " + ") + e->name, num = num || e->numerical;
    jv["combination"] = true;
    jv["stepwise"] = true;
    if (!alts.empty()) jv["tied_combinations"] = alts;
    jv["why"] = what + " explains the gap on both splits, each member needed on the calibration split beyond the others "
                       "(stepwise: each joined when the rescreened residual still credited it beyond the threshold)";
    jv["numerical"] = num;
  } else if (good.empty() && !good_pairs.empty()) {
    const PairAttr* bp = good_pairs.front();
    std::vector<const PairAttr*> tied{bp};
    for (size_t k = 1; k < good_pairs.size(); ++k)
      if (good_pairs[k]->f.chi2_cal + good_pairs[k]->f.chi2_held - (bp->f.chi2_cal + bp->f.chi2_held) < lr_min)
        tied.push_back(good_pairs[k]);
    v.effects = {bp->a->name, bp->b->name};
    v.kind = tied.size() == 1 ? "named" : "tie";
    json alts = json::array();
    for (size_t k = 1; k < tied.size(); ++k) {
      alts.push_back(tied[k]->a->name + " + " + tied[k]->b->name);
      for (const Effect* e : {tied[k]->a, tied[k]->b})
        if (std::find(v.effects.begin(), v.effects.end(), e->name) == v.effects.end()) v.effects.push_back(e->name);
    }
    jv["combination"] = true;
    if (!alts.empty()) jv["tied_pairs"] = alts;
    jv["why"] = "no single effect explains the gap; " + bp->a->name + " + " + bp->b->name +
                " does, and each is needed on the calibration split";
    jv["numerical"] = bp->a->numerical || bp->b->numerical;
  } else if (good.empty() && [&] {
               // ---- 6b. a dominant effect: no effect or pair brings the gap within u_val, but one
               // effect that passed the screening, clearly away from off and helping the held-out
               // split, removes most of the gap: at least kDominantShare (0.9) of the chi^2 the
               // calibrated baseline has beyond its expectation (n - baseline dof), on both
               // splits together. Not half: on the stand-in, thermal softening mimics a softening
               // step outside the catalogue to 70 % of its excess, and the out-of-catalogue
               // control must stay "unexplained".
               // It is named as the dominant cause and the rest is said to be unexplained (a
               // second effect too weak to earn its place in a pair, or one outside the
               // catalogue). A rival within the 1-dof threshold of its chi^2 makes a tie.
               const double btot = base.chi2_cal + base.chi2_held;
               const double excess = btot - (n - static_cast<double>(c.baseline.size()));
               std::vector<const Attr*> dom;
               for (const auto& a : at) {
                 if (a.partial || !a.away_from_off || !a.helps_heldout || !(excess > 0)) continue;
                 const double frac = (btot - a.f.chi2_cal - a.f.chi2_held) / excess;
                 if (frac >= kDominantShare) dom.push_back(&a);
               }
               if (dom.empty()) return false;
               std::sort(dom.begin(), dom.end(), [](const Attr* a, const Attr* b) {
                 return a->f.chi2_cal + a->f.chi2_held < b->f.chi2_cal + b->f.chi2_held;
               });
               const double best_tot = dom[0]->f.chi2_cal + dom[0]->f.chi2_held;
               for (const Attr* a : dom)
                 if (a->f.chi2_cal + a->f.chi2_held - best_tot < lr_min) v.effects.push_back(a->e->name);
               v.kind = v.effects.size() == 1 ? "named" : "tie";
               if (v.effects.size() > 1) jv["separating"] = separate(dom[0]->f.S, dom[1]->f.S, true,
                                                                         dom[1]->f.chi2_cal + dom[1]->f.chi2_held - best_tot);
               char why[400];
               std::snprintf(why, sizeof why,
                             "no effect or pair brings the gap within u_val; %s removes %.0f %% of the gap's excess "
                             "chi^2 (%.1f -> %.1f on both splits, %g values), the rest is unexplained",
                             dom[0]->e->name.c_str(), 100 * (btot - best_tot) / excess, btot, best_tot, n);
               jv["why"] = why;
               jv["dominant"] = true;
               jv["excess_chi2_removed"] = (btot - best_tot) / excess;
               jv["numerical"] = dom[0]->e->numerical;
               return true;
             }()) {
    // (the dominant effect's verdict is set above)
  } else if (good.empty()) {
    v.kind = "unexplained";
    jv["why"] = !any_passed ? "no effect of the catalogue explains a significant part of the gap beyond re-tuning the baseline"
                           : pairs.empty() ? "no attributed effect brings the gap within u_val on both splits"
                                           : "no attributed effect, alone or paired, brings the gap within u_val on both splits";
    if (!at.empty()) jv["best_partial"] = best_single->e->name;
  } else {
    const Attr* best = good.front();
    std::vector<const Attr*> tied{best};
    // A rival fits (nearly) as well: its chi^2 is within the 1-dof threshold of the best's.
    for (size_t k = 1; k < good.size(); ++k)
      if (good[k]->f.chi2_cal + good[k]->f.chi2_held - (best->f.chi2_cal + best->f.chi2_held) < lr_min)
        tied.push_back(good[k]);
    for (const auto* t : tied) v.effects.push_back(t->e->name);
    v.kind = tied.size() == 1 ? "named" : "tie";
    if (tied.size() > 1) jv["separating"] = separate(tied[0]->f.S, tied[1]->f.S, true,
                                                     tied[1]->f.chi2_cal + tied[1]->f.chi2_held -
                                                         tied[0]->f.chi2_cal - tied[0]->f.chi2_held);
    jv["numerical"] = best->e->numerical;
  }
  jv["kind"] = v.kind;
  jv["effects"] = v.effects;
  rep["verdict"] = jv;
  // The diagnoser's ranking: what it names, then attributed effects by their fit, then the
  // screening order.
  std::vector<std::string> ranking = v.effects;
  auto add_rank = [&](const std::string& name) {
    if (std::find(ranking.begin(), ranking.end(), name) == ranking.end()) ranking.push_back(name);
  };
  std::vector<const Attr*> by_fit;
  for (const auto& a : at) by_fit.push_back(&a);
  std::sort(by_fit.begin(), by_fit.end(), [](const Attr* a, const Attr* b) {
    return a->f.chi2_cal + a->f.chi2_held < b->f.chi2_cal + b->f.chi2_held;
  });
  for (const auto* a : by_fit) add_rank(a->e->name);
  for (const auto& s : sc)
    if (s.ok) add_rank(s.e->name);
  rep["ranking"] = ranking;
  rep["failed_runs"] = en.failures_json();
  rep["runs"] = {{"made", model.stats().made}, {"cached", model.stats().cached},
                 {"failed", model.stats().failed}, {"wall_s", model.stats().wall_s},
                 {"calibration_configs", en.direct_configs + en.surrogate_configs},
                 {"surrogate", c.settings.surrogate}, {"by_stage", en.runs_by_stage},
                 {"design_step", c.settings.design_step}};
  return res;
}

}  // namespace weft::gap
