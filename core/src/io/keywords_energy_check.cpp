#include "io/keywords_energy_check.h"

#include <cmath>
#include <string>

#include "io/block_cursor.h"

namespace weft {

using energy_check_layout::kEnergyCheck;

void read_weft_energy_check(KeywordContext& r, const KeywordBlock& b, const KeywordOptions&) {
  Cursor cur(b);
  const DeckLine* l = cur.next();
  EnergyCheckControl& e = r.model().energy_check;
  if (e.given)
    r.error(b, b.line, "", "a second *WEFT_ENERGY_CHECK (the first is at " + e.loc.file + ":" +
                               std::to_string(e.loc.line) + "): give the limits once");
  e.given = true;
  e.loc = r.loc(b, l ? l->number : b.line);
  if (!l) return;  // a bare keyword: the defaults
  FieldCard c = r.card(b, *l, kEnergyCheck);
  // Blank: the default; an explicit 0 turns the criterion off (zero_own in the layout).
  e.stop = c.real("STOP", kEnergyCheck[0].deflt);
  e.warn = c.real("WARN", kEnergyCheck[1].deflt);
  e.growth = c.real("GROWTH", kEnergyCheck[2].deflt);
  r.report(b, c, "");
  auto raw = [&](const char* f) { return std::string(c.raw(c.index(f))); };
  for (const auto& [name, v] : {std::pair<const char*, double>{"STOP", e.stop}, {"WARN", e.warn}, {"GROWTH", e.growth}})
    if (!(v >= 0.0) || !std::isfinite(v))
      r.error(b, l->number, "", std::string(name) + " = " + raw(name) + " must be >= 0 (0: off)");
  if (e.stop > 0.0 && e.warn > 0.0 && e.warn > e.stop)
    r.error(b, l->number, "", "WARN = " + raw("WARN") + " is above STOP = " + raw("STOP") +
                                  ": the warning would never come before the stop");
  if (!cur.rest_blank()) {
    const DeckLine* extra = cur.next_nonblank();
    r.error(b, extra->number, "", "one card expected (STOP WARN GROWTH), found more");
  }
}

}  // namespace weft
