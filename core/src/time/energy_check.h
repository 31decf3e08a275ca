#pragma once
// The energy error of a run, measured so that it cannot be fooled. LS-DYNA's energy ratio,
// total / (initial total + external work), says nothing when the run starts with no energy (a
// body at rest that contact or an instability sets in motion prints 1.0 throughout) and very
// little when energy is made in one account and booked as a negative entry of another (contact
// that pushes a body apart books the work it did as negative sliding energy, so the total
// stays put while the body fills with internal and hourglass energy).
//
// The error here is
//   error = (total - (initial total + external work) + created) / scale
// where `created` is the energy the accounts that can only store or dissipate energy (contact
// per interface, hourglass, damping, rigid walls, mass scaling) show as negative: a negative
// entry there is energy that went into the model from nothing. `scale` is the largest energy
// the run has seen (kinetic + internal + hourglass, |external work|, the initial total), never
// below a floor of the model's own: the elastic energy of all its mass at a strain of 1e-6
// (1/2 m E/rho 1e-12), so a body at rest whose energies are round-off does not divide by zero.
//
// Three criteria, each judged at the history outputs (EnergyLimits, *WEFT_ENERGY_CHECK):
//  - stop: |error| has stayed above `stop` for kPersistCycles cycles (at two or more history
//    outputs). Central differences book kinetic energy at half steps, so a cycle in which most
//    of the energy changes hands (a model started from rest by a load, a crush whose first
//    contact cycle stops the body) shows a transient error of order one that is gone a few
//    cycles later; energy made from nothing stays, and so does a blow-up.
//  - warning: |error| has stayed above `warn` the same way. The run goes on; the solver says
//    so once when it happens and again in the run's result (RunResult::energy_warning), so a
//    run that makes a few per cent of its energy from nothing does not pass unremarked.
//  - growth: |error| is above `warn`, has risen (with one sign) at each of the last
//    kGrowthOutputs history outputs, and by at least `growth` over them: energy made steadily
//    and fast (a contact that pumps, a slow instability) stops the run well before `stop`. A
//    slow creep (a few per cent over the whole run) only warns.
// The defaults (stop 0.1, warn 0.01, growth 0.05) are judged against the lasting errors of the
// suite's runs (WEFT_ENERGY_LOG, docs/energy-check.md): clean runs stay far below them.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace weft {

struct Energies;

// The limits of the energy check (fractions of the run's energy scale; <= 0: that criterion
// is off). Set by *WEFT_ENERGY_CHECK, overridden by weft run's --energy-error-limit,
// --energy-warning-limit and --energy-growth-limit.
struct EnergyLimits {
  double stop = 0.1;
  double warn = 0.01;
  // 5 %: the eroding perforation of the suite (test_contact_cases) makes +3.3 % within 10
  // outputs at its first erosions and then holds; 1 % stopped it.
  double growth = 0.05;
};

class EnergyCheck {
 public:
  // floor: the energy below which nothing counts as a scale [energy]. limit: |error| above it
  // (for kPersistCycles) stops the run (<= 0: never); warning and growth off.
  EnergyCheck(double floor, double limit) : EnergyCheck(floor, EnergyLimits{limit, 0.0, 0.0}) {}
  EnergyCheck(double floor, const EnergyLimits& limits) : floor_(floor), scale_(floor) {
    set_limits(limits);
  }
  // The limits of this run (a restored check keeps what it measured and takes the limits of
  // the run it goes on in: the restart's deck or command line may have changed them).
  void set_limits(const EnergyLimits& l) {
    // A restart with other limits than the saved run's judges its stretches afresh: a stretch
    // above the old limit says nothing about the new one.
    if (l.stop != limit_) over_since_ = -1;
    if (l.warn != warn_limit_) warn_since_ = -1;
    limit_ = l.stop;
    warn_limit_ = l.warn;
    growth_limit_ = l.growth;
  }
  EnergyLimits limits() const { return {limit_, warn_limit_, growth_limit_}; }

  // Takes the energies of one history output and the sliding energy of each contact
  // interface; returns the error of this output (signed: > 0 energy made, < 0 energy lost).
  double observe(const Energies& e, const std::vector<double>& contact_sliding, int64_t cycle);
  // The error of these energies without taking them as an output: the first row of a restarted
  // run, which the uninterrupted run did not have (or had, and observed, before the state was
  // taken), so that the restored check goes on exactly as the uninterrupted one.
  double peek(const Energies& e, const std::vector<double>& contact_sliding) const {
    EnergyCheck c = *this;
    return c.observe(e, contact_sliding, cycle_);
  }

  double error() const { return error_; }
  double max_abs_error() const { return max_abs_; }
  // The largest |error| that held at two history outputs in a row (the smaller of the two):
  // what a run reached past its one-output transients.
  double lasting_max() const { return lasting_max_; }
  // The largest rise of |error| over kGrowthOutputs outputs of a rising stretch (0: none).
  double growth_max() const { return growth_max_; }
  double scale() const { return scale_; }
  double created() const { return created_; }  // energy shown as negative stores [energy]
  double limit() const { return limit_; }
  double warn_limit() const { return warn_limit_; }
  double growth_limit() const { return growth_limit_; }
  // The stop limit was exceeded for kPersistCycles.
  bool exceeded() const {
    return limit_ > 0.0 && over_since_ >= 0 && cycle_ - over_since_ >= kPersistCycles;
  }
  // The growth criterion holds at the last output.
  bool growing() const { return growing_ != 0; }
  bool stop() const { return exceeded() || growing(); }
  // The warning limit was exceeded for kPersistCycles at some output of the run (it stays set:
  // a run that warned once says so in its result); the cycle and error when it first was.
  bool warned() const { return warned_cycle_ >= 0; }
  int64_t warned_cycle() const { return warned_cycle_; }
  double warned_error() const { return warned_error_; }
  static constexpr int64_t kPersistCycles = 20;
  static constexpr int32_t kGrowthOutputs = 10;
  // Index of the contact interface with the most negative sliding energy, -1 if none is.
  int worst_contact() const { return worst_contact_; }

 private:
  // Every member is 8 or 4 bytes in pairs: the run state file writes this object as its bytes,
  // so it must have no padding (run_state.cpp asserts the size).
  double floor_, scale_;
  double limit_ = 0.0, warn_limit_ = 0.0, growth_limit_ = 0.0;
  double error_ = 0.0, max_abs_ = 0.0, created_ = 0.0;
  double lasting_max_ = 0.0, growth_max_ = 0.0, warned_error_ = 0.0;
  // |error| of the last kGrowthOutputs + 1 outputs (ring, newest at recent_at_).
  std::array<double, kGrowthOutputs + 1> recent_{};
  int32_t worst_contact_ = -1;
  int32_t recent_at_ = 0;
  int32_t rising_ = 0;   // outputs in a row whose |error| rose, with the sign of the one before
  int32_t growing_ = 0;  // the growth criterion held at the last output
  int64_t outputs_ = 0;  // history outputs observed
  int64_t cycle_ = 0, over_since_ = -1;  // first cycle of the current stretch above the limit
  int64_t warn_since_ = -1;              // ... above the warning limit
  int64_t warned_cycle_ = -1;
};

}  // namespace weft
