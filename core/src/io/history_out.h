#pragma once
// Element and contact time histories as CSV, long format (one row per entity per output time),
// in the style of matsum.csv / nodout.csv:
//   elout.csv  (*DATABASE_HISTORY_SOLID/_SHELL elements, *DATABASE_ELOUT interval)
//     time, element_id, part_id, shell (0 solid, 1 shell), alive (0 eroded),
//     sig_xx, sig_yy, sig_zz, sig_xy, sig_yz, sig_zx   global frame, LS-DYNA order; a solid's
//       one-point (ELFORM 2: volume-mean) stress, a shell's output stress (the d3plot one:
//       membrane: its single point; shell_bt: the point at +t/2)
//     eff_plastic_strain (0 where the law has none), thickness (shells; 0 for solids),
//     internal_energy (the element's accumulated internal work)
//   sleout.csv (*DATABASE_SLEOUT, one row per contact interface)
//     time, contact_id, surfa_energy, surfb_energy, total_energy
//     surfa/surfb: the work the interface's forces took from the nodes of surface A / B
//       (-sum f.v dt, trapezoid in time; a node on both surfaces counts for A, so a single
//       surface contact has all of it in surfa); total_energy: the interface's sliding energy
//       as the contact plugin books it (its share of glstat sliding_interface_energy). The two
//       sides sum to the total up to the difference of the two trapezoid rules (exact for
//       node-to-segment forces whose weights do not change in the step).
//     LS-DYNA's sleout also splits friction out; weft's plugin books one energy per interface.
#include <cstdint>
#include <string>

#include "io/output.h"

namespace weft {

struct EloutRow {
  int64_t element = 0, part = 0;
  bool shell = false, alive = true;
  double stress[6] = {0, 0, 0, 0, 0, 0};
  double eps_p = 0.0, thickness = 0.0, internal_energy = 0.0;
};

class EloutWriter {
 public:
  explicit EloutWriter(const std::string& path);
  void write(double t, const EloutRow& r);
  uint64_t size() const { return csv_.size(); }
  void truncate(uint64_t bytes) { csv_.truncate(bytes); }
  void flush() { csv_.flush(); }

 private:
  CsvWriter csv_;
};

class SleoutWriter {
 public:
  explicit SleoutWriter(const std::string& path);
  void write(double t, int64_t contact_id, double surfa, double surfb, double total);
  uint64_t size() const { return csv_.size(); }
  void truncate(uint64_t bytes) { csv_.truncate(bytes); }
  void flush() { csv_.flush(); }

 private:
  CsvWriter csv_;
};

}  // namespace weft
