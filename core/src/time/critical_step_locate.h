#pragma once
// estimate_critical_step (time/critical_step.h) for callers that need the mode's location
// (element_id, element_part, element_share, node_id) only sometimes: it costs one more
// operator application (two element passes). locate_if(dt_critical, residual, dt_start) is
// asked once the step is known; where it says no, those four stay 0 and every other figure is
// the same. The run's global step check names the element only in the note it prints when it
// scales the element steps.
#include <functional>

#include "time/critical_step.h"

namespace weft {

using LocateIf = std::function<bool(double dt_critical, double residual, double dt_start)>;

// locate_if empty: always located (estimate_critical_step's behaviour).
CriticalStep estimate_critical_step(const LinearisedModel& lm, double dt_start,
                                    const CriticalStepOptions& o, const LocateIf& locate_if);

}  // namespace weft
