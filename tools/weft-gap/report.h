#pragma once
// Human-readable forms of a diagnosis: a terminal summary and a one-page HTML report (verdict,
// inline SVG figures from svg.h: gap map, effect ranking, held-out before/after; rivals; no
// scripts, no external files).
#include <string>

#include "campaign.h"
#include "diagnose.h"

namespace weft::gap {

std::string summary_text(const Campaign& c, const DiagnosisResult& r);
std::string report_html(const Campaign& c, const DiagnosisResult& r);

}  // namespace weft::gap
