#include "time/energy_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "time/solver.h"

namespace weft {

double EnergyCheck::observe(const Energies& e, const std::vector<double>& contact_sliding,
                            int64_t cycle) {
  const double prev = error_;  // the last output's error (0 before the first)
  cycle_ = cycle;
  created_ = 0.0;
  worst_contact_ = -1;
  double worst = 0.0;
  for (size_t c = 0; c < contact_sliding.size(); ++c) {
    const double s = contact_sliding[c];
    if (s < 0.0) created_ -= s;
    if (s < worst) {
      worst = s;
      worst_contact_ = static_cast<int>(c);
    }
  }
  for (double stored : {e.hourglass, e.damping, e.rigidwall, e.mass_scaling})
    if (stored < 0.0) created_ -= stored;
  scale_ = std::max({scale_, std::abs(e.kinetic) + std::abs(e.internal + e.hourglass),
                     std::abs(e.external_work), std::abs(e.initial_total)});
  const double imbalance = e.total() - (e.initial_total + e.external_work);
  error_ = (imbalance + created_) / scale_;
  if (!std::isfinite(error_)) error_ = std::numeric_limits<double>::infinity();
  const double a = std::abs(error_);
  max_abs_ = std::max(max_abs_, a);
  // Persistence of the stop and the warning: the first cycle of the stretch above each limit.
  // (A NaN-free error; an infinite one is above every limit.)
  // With the stop off (limit 0) no stretch is kept: a state saved so (the weaver's runs) and
  // restarted with a limit must not carry a stretch "above 0" that began at its first output.
  if (limit_ > 0.0 && !(a <= limit_)) {
    if (over_since_ < 0) over_since_ = cycle;
  } else {
    over_since_ = -1;
  }
  if (warn_limit_ > 0.0 && !(a <= warn_limit_)) {
    if (warn_since_ < 0) warn_since_ = cycle;
    if (warned_cycle_ < 0 && cycle - warn_since_ >= kPersistCycles) {
      warned_cycle_ = cycle;
      warned_error_ = error_;
    }
  } else {
    warn_since_ = -1;
  }
  // Growth: |error| rose at each of the last kGrowthOutputs outputs, keeping its sign.
  const double last_abs = recent_[recent_at_];
  if (outputs_ > 0 && a > last_abs && (error_ > 0.0) == (prev > 0.0) && prev != 0.0)
    rising_ = std::min(rising_ + 1, kGrowthOutputs);
  else
    rising_ = 0;
  recent_at_ = (recent_at_ + 1) % (kGrowthOutputs + 1);
  recent_[recent_at_] = a;
  ++outputs_;
  if (outputs_ > 1) lasting_max_ = std::max(lasting_max_, std::min(a, last_abs));
  growing_ = 0;
  if (rising_ == kGrowthOutputs) {
    // The oldest entry of the ring is the output kGrowthOutputs before this one.
    const double rise = a - recent_[(recent_at_ + 1) % (kGrowthOutputs + 1)];
    if (std::isfinite(rise)) growth_max_ = std::max(growth_max_, rise);
    // A stop limit of 0 means the check never stops the run (tests and users that let a run
    // blow up on purpose): the growth criterion is a stop too.
    growing_ = limit_ > 0.0 && growth_limit_ > 0.0 && a > std::max(warn_limit_, 0.0) &&
                       !(rise < growth_limit_) ? 1 : 0;
  }
  return error_;
}

}  // namespace weft
