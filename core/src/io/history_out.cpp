#include "io/history_out.h"

#include <vector>

namespace weft {

EloutWriter::EloutWriter(const std::string& path)
    : csv_(path, {"time", "element_id", "part_id", "shell", "alive", "sig_xx", "sig_yy", "sig_zz",
                  "sig_xy", "sig_yz", "sig_zx", "eff_plastic_strain", "thickness",
                  "internal_energy"}) {}

void EloutWriter::write(double t, const EloutRow& r) {
  csv_.row({t, static_cast<double>(r.element), static_cast<double>(r.part), r.shell ? 1.0 : 0.0,
            r.alive ? 1.0 : 0.0, r.stress[0], r.stress[1], r.stress[2], r.stress[3], r.stress[4],
            r.stress[5], r.eps_p, r.thickness, r.internal_energy});
}

SleoutWriter::SleoutWriter(const std::string& path)
    : csv_(path, {"time", "contact_id", "surfa_energy", "surfb_energy", "total_energy"}) {}

void SleoutWriter::write(double t, int64_t contact_id, double surfa, double surfb, double total) {
  csv_.row({t, static_cast<double>(contact_id), surfa, surfb, total});
}

}  // namespace weft
