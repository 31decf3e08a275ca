#pragma once
// *WEFT_ENERGY_CHECK: weft's own keyword (LS-DYNA has none like it, and would refuse it) for the
// limits of the energy check (time/energy_check.h; docs/energy-check.md). Its row is in the
// reader's table (keyword_reader.cpp, handler_table()); the layout below is the table of record.
//
//   *WEFT_ENERGY_CHECK
//   $    STOP      WARN    GROWTH
//         0.1      0.01      0.05
//
// STOP: |energy error| that stops the run when it lasts kPersistCycles cycles; WARN: the same
// for a warning; GROWTH: the rise of |error| over kGrowthOutputs rising history outputs, above
// WARN, that stops the run. Blank: the default; 0: that criterion off (STOP 0: the check never
// stops the run, by growth neither). weft run's
// --energy-error-limit, --energy-warning-limit and --energy-growth-limit override them.
#include "io/keywords_loads.h"

namespace weft {

void read_weft_energy_check(KeywordContext& r, const KeywordBlock& b, const KeywordOptions& o);

namespace energy_check_layout {
inline constexpr FieldDef kEnergyCheck[] = {
    {"STOP", FieldKind::real, 10, FieldUse::applied, 0.1,
     "|energy error| that stops the run when it lasts 20 cycles (0: never)", true},
    {"WARN", FieldKind::real, 10, FieldUse::applied, 0.01,
     "|energy error| that warns when it lasts 20 cycles (0: never)", true},
    {"GROWTH", FieldKind::real, 10, FieldUse::applied, 0.05,
     "rise of |energy error| over 10 rising history outputs, above WARN, that stops the run (0: never)", true}};
}  // namespace energy_check_layout

}  // namespace weft
