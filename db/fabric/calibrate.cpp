#include "calibrate.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace weft::fabric {

Comparison compare(const ImpactRun& model, const ImpactRun& ref, const CompareOptions& o) {
  Comparison c;
  const LineSpec::Dir dirs[4] = {LineSpec::Dir::x, LineSpec::Dir::x, LineSpec::Dir::xy, LineSpec::Dir::xy};
  const int comps[4] = {0, 2, 0, 2};
  double* out[4] = {&c.cwpe.x_x, &c.cwpe.x_z, &c.cwpe.xy_x, &c.cwpe.xy_z};
  for (int k = 0; k < 4; ++k) {
    const double level = comps[k] == 0 ? o.level_x : o.level_z;
    c.p[k] = run_profile(model, dirs[k], comps[k], level, o.speed);
    c.ref[k] = run_profile(ref, dirs[k], comps[k], level, o.speed);
    *out[k] = cwpe(c.p[k], c.ref[k]);
  }
  c.t_fail = model.t_fail;
  c.t_fail_ref = ref.t_fail;
  if (c.t_fail >= 0 && c.t_fail_ref > 0)
    c.dt_rel = std::fabs(c.t_fail - c.t_fail_ref) / c.t_fail_ref;
  else if (c.t_fail < 0 && c.t_fail_ref < 0)
    c.dt_rel = 0.0;  // neither fails by the end time: nothing to compare
  else
    c.dt_rel = 1.0;  // one fails, the other does not
  c.objective = c.cwpe.sum() + o.weight * c.dt_rel;
  return c;
}

namespace {

// The searched coordinates: log of each ratio, in the order density, modulus, shear, crimp, low.
constexpr int kAll = 5;
std::array<double, kAll> as_array(const MembraneRatios& r) { return {r.density, r.modulus, r.shear, r.crimp, r.low}; }
MembraneRatios from_array(const std::array<double, kAll>& a) { return {a[0], a[1], a[2], a[3], a[4]}; }

}  // namespace

std::vector<Evaluation> search_membrane(const SearchOptions& o,
                                        const std::function<Evaluation(const MembraneRatios&)>& eval) {
  // Free coordinates: the three linear ratios unless fix_linear, the two de-crimping ones if
  // nonlinear; the others stay at the start values.
  std::vector<int> free;
  if (!o.fix_linear) free = {0, 1, 2};
  if (o.nonlinear) free.push_back(3), free.push_back(4);
  if (free.empty()) throw WaveError("search_membrane: nothing to search (fix_linear without nonlinear)");
  if (o.nonlinear && !(o.start.crimp > 0))
    throw WaveError("search_membrane: the de-crimping search needs a start crimp strain > 0");
  const int n = static_cast<int>(free.size());
  const auto lo_all = as_array(o.lo), hi_all = as_array(o.hi), x_all = as_array(o.start);
  using P = std::vector<double>;
  P lo(n), hi(n), x0(n);
  for (int k = 0; k < n; ++k) {
    lo[k] = std::log(lo_all[free[k]]);
    hi[k] = std::log(hi_all[free[k]]);
    x0[k] = std::log(x_all[free[k]]);
  }
  auto clamp = [&](P p) {
    for (int k = 0; k < n; ++k) p[k] = std::clamp(p[k], lo[k], hi[k]);
    return p;
  };
  auto ratios = [&](const P& p) {
    auto a = x_all;
    for (int k = 0; k < n; ++k) a[free[k]] = std::exp(p[k]);
    return from_array(a);
  };
  std::vector<Evaluation> log;
  auto f = [&](const P& p) -> double {
    if (static_cast<int>(log.size()) >= o.max_evals) return HUGE_VAL;
    log.push_back(eval(ratios(p)));
    return log.back().c.objective;
  };
  x0 = clamp(x0);
  std::vector<P> s(n + 1, x0);
  std::vector<double> fs(n + 1);
  for (int k = 0; k < n; ++k) {
    // Step inwards when the start sits on the upper bound.
    s[k + 1][k] += (x0[k] + o.initial_step <= hi[k]) ? o.initial_step : -o.initial_step;
    s[k + 1] = clamp(s[k + 1]);
  }
  for (int k = 0; k <= n; ++k) fs[k] = f(s[k]);
  while (static_cast<int>(log.size()) < o.max_evals) {
    std::vector<int> idx(n + 1);
    for (int k = 0; k <= n; ++k) idx[k] = k;
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return fs[a] < fs[b]; });
    const int best = idx[0], worst = idx[n], second = idx[n - 1];
    P cen(n, 0.0);
    for (int k = 0; k <= n; ++k)
      if (k != worst)
        for (int j = 0; j < n; ++j) cen[j] += s[k][j] / n;
    auto along = [&](double t) {
      P p(n);
      for (int j = 0; j < n; ++j) p[j] = cen[j] + t * (s[worst][j] - cen[j]);
      return clamp(p);
    };
    const P xr = along(-1.0);
    const double fr = f(xr);
    if (fr < fs[best]) {
      const P xe = along(-2.0);
      const double fe = f(xe);
      if (fe < fr) s[worst] = xe, fs[worst] = fe;
      else s[worst] = xr, fs[worst] = fr;
    } else if (fr < fs[second]) {
      s[worst] = xr, fs[worst] = fr;
    } else {
      const P xc = fr < fs[worst] ? along(-0.5) : along(0.5);
      const double fc = f(xc);
      if (fc < std::min(fr, fs[worst])) {
        s[worst] = xc, fs[worst] = fc;
      } else {
        // Shrink towards the best vertex.
        for (int k = 0; k <= n; ++k) {
          if (k == best) continue;
          for (int j = 0; j < n; ++j) s[k][j] = s[best][j] + 0.5 * (s[k][j] - s[best][j]);
          fs[k] = f(s[k]);
        }
      }
    }
  }
  return log;
}

}  // namespace weft::fabric
