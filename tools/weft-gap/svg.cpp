#include "svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace weft::gap {

using json = nlohmann::json;

namespace {

std::string f(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// Diverging colour for z: white inside |z| <= 1 fading to full blue (z <= -4) or red (z >= 4),
// so that the eye goes to what lies outside the uncertainty.
std::string z_colour(double z) {
  if (!std::isfinite(z)) return "#ddd";
  const double t = std::clamp((std::abs(z) - 1.0) / 3.0, 0.0, 1.0);
  const int hi = 255, lo = static_cast<int>(std::lround(255 * (1 - 0.85 * t)));
  const int mid = static_cast<int>(std::lround(255 * (1 - 0.55 * t)));
  char b[16];
  if (z > 0) std::snprintf(b, sizeof b, "#%02x%02x%02x", hi, lo, lo);
  else std::snprintf(b, sizeof b, "#%02x%02x%02x", lo, mid, hi);
  return b;
}

// A rough text width for the label margins (sans-serif at font-size px).
double text_w(const std::string& s, double px) { return 0.58 * px * static_cast<double>(s.size()); }

const char* split_colour(const std::string& s) {
  return s == "calibration" ? "#36c" : s == "heldout" ? "#c63" : "#888";
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '\'': o += "&#39;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

std::string svg_gap_map(const Campaign& c, const json& report) {
  // z per (case, observable), from the report's gap map.
  std::map<std::pair<std::string, std::string>, const json*> cell;
  for (const auto& e : report.at("gap_map"))
    cell[{e.at("case").get<std::string>(), e.at("observable").get<std::string>()}] = &e;
  double left = 0, bottom = 0;
  for (const auto& o : c.observables) left = std::max(left, text_w(o.name, 11));
  for (const auto& k : c.cases) bottom = std::max(bottom, text_w(k.name, 10));
  left += 12;
  const double nc = static_cast<double>(c.cases.size()), no = static_cast<double>(c.observables.size());
  const double cw = std::clamp(640.0 / std::max(nc, 1.0), 26.0, 60.0), ch = 24, top = 18;
  const double W = left + nc * cw + 150, H = top + no * ch + 0.75 * bottom + 40;
  std::ostringstream s;
  s << "<svg class='gapmap' xmlns='http://www.w3.org/2000/svg' width='" << f("%.0f", W) << "' height='"
    << f("%.0f", H) << "' font-family='sans-serif'>";
  for (size_t i = 0; i < c.cases.size(); ++i) {
    const double x = left + static_cast<double>(i) * cw;
    const std::string sp = to_string(c.cases[i].split);
    s << "<rect x='" << f("%.1f", x + 1) << "' y='4' width='" << f("%.1f", cw - 2) << "' height='8' fill='"
      << split_colour(sp) << "'><title>" << xml_escape(c.cases[i].name + ": " + sp) << "</title></rect>";
    const double ly = top + no * ch + 8;
    s << "<text font-size='10' transform='translate(" << f("%.1f", x + cw / 2 - 3) << "," << f("%.1f", ly)
      << ") rotate(45)'>" << xml_escape(c.cases[i].name) << "</text>";
  }
  for (size_t o = 0; o < c.observables.size(); ++o) {
    const double y = top + static_cast<double>(o) * ch;
    s << "<text font-size='11' x='" << f("%.1f", left - 6) << "' y='" << f("%.1f", y + ch / 2 + 4)
      << "' text-anchor='end'>" << xml_escape(c.observables[o].name) << "</text>";
    for (size_t i = 0; i < c.cases.size(); ++i) {
      const double x = left + static_cast<double>(i) * cw;
      auto it = cell.find({c.cases[i].name, c.observables[o].name});
      const bool has = it != cell.end();
      const double z = has ? it->second->at("z").get<double>() : NAN;
      std::string tip = c.cases[i].name + " / " + c.observables[o].name;
      if (has) {
        const auto& e = *it->second;
        tip += ": z " + f("%.2f", z) + " (sim " + f("%.5g", e.at("sim").get<double>()) + ", meas " +
               f("%.5g", e.at("meas").get<double>()) + ", u_val " + f("%.3g", e.at("u_val").get<double>()) +
               ", SI)";
      } else {
        tip += ": not measured";
      }
      s << "<rect class='cell" << (has ? "" : " nodata") << "' x='" << f("%.1f", x + 1) << "' y='"
        << f("%.1f", y + 1) << "' width='" << f("%.1f", cw - 2) << "' height='" << f("%.1f", ch - 2)
        << "' fill='" << z_colour(z) << "'><title>" << xml_escape(tip) << "</title></rect>";
      if (has && cw >= 26)
        s << "<text font-size='9' x='" << f("%.1f", x + cw / 2) << "' y='" << f("%.1f", y + ch / 2 + 3)
          << "' text-anchor='middle'>" << f(std::abs(z) < 9.95 ? "%.1f" : "%.0f", z) << "</text>";
    }
  }
  // Legend: the colour scale and the split colours.
  const double lx = left + nc * cw + 16;
  for (int k = 0; k < 9; ++k) {
    const double z = 4.0 - k;
    s << "<rect x='" << f("%.1f", lx) << "' y='" << f("%.1f", top + k * 11.0) << "' width='14' height='11' fill='"
      << z_colour(z) << "'/><text font-size='9' x='" << f("%.1f", lx + 18) << "' y='"
      << f("%.1f", top + k * 11.0 + 9) << "'>" << (z > 0 ? "+" : "") << f("%.0f", z)
      << (k == 0 ? " sim high" : k == 8 ? " sim low" : "") << "</text>";
  }
  const char* names[3] = {"calibration", "heldout", "probe"};
  for (int k = 0; k < 3; ++k)
    s << "<rect x='" << f("%.1f", lx) << "' y='" << f("%.1f", top + 108 + k * 13.0)
      << "' width='14' height='8' fill='" << split_colour(names[k]) << "'/><text font-size='9' x='"
      << f("%.1f", lx + 18) << "' y='" << f("%.1f", top + 116 + k * 13.0) << "'>" << names[k] << "</text>";
  s << "</svg>";
  return s.str();
}

std::string svg_effect_ranking(const json& report) {
  std::ostringstream s;
  if (!report.contains("screening")) return "";
  const auto& sc = report.at("screening");
  const auto& effects = sc.at("effects");
  const double thr = sc.at("credit_threshold").get<double>();
  // Notes beside the bars: the credit, how much of the signature re-tuning mimics, the rival.
  auto note_of = [](const json& e) {
    std::string note = e.at("ok").get<bool>()
                           ? "credit " + f("%.3g", e.at("credit_chi2").get<double>()) + ", mimicked " +
                                 f("%.0f %%", 100 * e.at("mimicked_by_baseline").get<double>())
                           : "signature runs failed";
    if (!e.at("parallel").empty()) note += ", parallel to " + e.at("parallel")[0].at("effect").get<std::string>();
    return note;
  };
  double left = 0, cmax = thr, right = 0;
  for (const auto& e : effects) {
    left = std::max(left, text_w(e.at("effect").get<std::string>(), 12));  // bold names are wider
    cmax = std::max(cmax, e.at("credit_chi2").get<double>());
    right = std::max(right, text_w(note_of(e), 9));
  }
  left += 12;
  const double bw = 420, rh = 20, top = 22;
  auto X = [&](double credit) { return left + bw * std::log10(1 + std::max(credit, 0.0)) / std::log10(1 + cmax); };
  const double H = top + rh * static_cast<double>(effects.size()) + 26;
  s << "<svg class='ranking' xmlns='http://www.w3.org/2000/svg' width='" << f("%.0f", left + bw + right + 16)
    << "' height='" << f("%.0f", H) << "' font-family='sans-serif'>";
  // Decade ticks of the log(1 + credit) axis.
  for (double t = 1; t <= cmax * 1.0001; t *= 10) {
    s << "<line x1='" << f("%.1f", X(t)) << "' x2='" << f("%.1f", X(t)) << "' y1='" << f("%.1f", top - 4)
      << "' y2='" << f("%.1f", H - 22) << "' stroke='#eee'/><text font-size='9' x='" << f("%.1f", X(t))
      << "' y='" << f("%.1f", H - 10) << "' text-anchor='middle'>" << f("%g", t) << "</text>";
  }
  size_t k = 0;
  for (const auto& e : effects) {
    const double y = top + rh * static_cast<double>(k++);
    const std::string name = e.at("effect").get<std::string>();
    const double cr = e.at("credit_chi2").get<double>();
    const bool sig = e.at("significant").get<bool>(), numerical = e.at("kind") == "numerical";
    const bool ok = e.at("ok").get<bool>();
    const char* fill = !ok ? "#fff" : numerical ? (sig ? "#777" : "#ccc") : (sig ? "#36c" : "#a9bde6");
    const std::string note = note_of(e);
    s << "<text font-size='11' x='" << f("%.1f", left - 6) << "' y='" << f("%.1f", y + 14)
      << "' text-anchor='end'" << (sig ? " font-weight='bold'" : "") << ">" << xml_escape(name) << "</text>";
    s << "<rect class='bar' x='" << f("%.1f", left) << "' y='" << f("%.1f", y + 3) << "' width='"
      << f("%.1f", std::max(X(cr) - left, 1.0)) << "' height='" << f("%.1f", rh - 6) << "' fill='" << fill
      << "' stroke='#36c' stroke-width='" << (numerical ? "0" : "0.5") << "'><title>"
      << xml_escape(name + " (" + (numerical ? "numerical" : "physical") + "): " + note) << "</title></rect>";
    s << "<text font-size='9' x='" << f("%.1f", std::max(X(cr), left) + 4) << "' y='" << f("%.1f", y + 13)
      << "'>" << xml_escape(note) << "</text>";
  }
  s << "<line x1='" << f("%.1f", X(thr)) << "' x2='" << f("%.1f", X(thr)) << "' y1='" << f("%.1f", top - 8)
    << "' y2='" << f("%.1f", H - 22) << "' stroke='#c00' stroke-dasharray='4'/><text font-size='9' fill='#c00' x='"
    << f("%.1f", X(thr) + 3) << "' y='" << f("%.1f", top - 10) << "'>threshold " << f("%.3g", thr) << "</text>";
  s << "</svg>";
  return s.str();
}

const json* after_fix(const json& report, std::string& label) {
  if (!report.contains("verdict")) return nullptr;
  const auto& v = report.at("verdict");
  const std::string kind = v.at("kind").get<std::string>();
  std::vector<std::string> eff;
  if (v.contains("effects"))
    for (const auto& e : v.at("effects")) eff.push_back(e.get<std::string>());
  if (kind == "no gap") return nullptr;
  if (v.value("combination", false) && report.contains("pair_attribution") && eff.size() >= 2) {
    for (const auto& p : report.at("pair_attribution"))
      if (p.at("effects")[0] == eff[0] && p.at("effects")[1] == eff[1]) {
        label = eff[0] + " + " + eff[1];
        return &p;
      }
  }
  std::string want = !eff.empty() ? eff[0] : v.value("best_partial", std::string());
  if (want.empty() || !report.contains("attribution")) return nullptr;
  for (const auto& a : report.at("attribution"))
    if (a.at("effect") == want) {
      label = want;
      if (kind == "unexplained") label += " (best partial: does not explain the gap)";
      if (kind == "tie") label += " (first of the tie)";
      return &a;
    }
  return nullptr;
}

std::string svg_heldout(const Campaign& c, const json& report) {
  std::string label;
  const json* fix = after_fix(report, label);
  const json* after = fix ? &fix->at("predictions") : nullptr;
  std::vector<const json*> rows;
  for (const auto& e : report.at("gap_map"))
    if (e.at("split") == "heldout") rows.push_back(&e);
  if (rows.empty()) return "";
  (void)c;
  auto z_after = [&](const json& e) -> double {
    if (!after) return NAN;
    const auto& p = (*after).at(e.at("case").get<std::string>()).at(e.at("observable").get<std::string>());
    if (p.is_null()) return NAN;
    return (p.get<double>() - e.at("meas").get<double>()) / e.at("u_val").get<double>();
  };
  double left = 0, zl = 3;
  for (const auto* e : rows) {
    left = std::max(left, text_w(e->at("case").get<std::string>() + " " + e->at("observable").get<std::string>(), 11));
    zl = std::max(zl, std::abs(e->at("z").get<double>()) * 1.08);
    const double za = z_after(*e);
    if (std::isfinite(za)) zl = std::max(zl, std::abs(za) * 1.08);
  }
  left += 12;
  const double pw = 440, rh = 18, top = 24;
  auto X = [&](double z) { return left + pw * (0.5 + 0.5 * std::clamp(z, -zl, zl) / zl); };
  const double H = top + rh * static_cast<double>(rows.size()) + 40;
  std::ostringstream s;
  s << "<svg class='heldout' xmlns='http://www.w3.org/2000/svg' width='" << f("%.0f", left + pw + 170)
    << "' height='" << f("%.0f", H) << "' font-family='sans-serif'>";
  const double yb = top + rh * static_cast<double>(rows.size());
  // The measurement within u_val (|z| <= 1) and the 2-sigma lines.
  s << "<rect x='" << f("%.1f", X(-1)) << "' y='" << f("%.1f", top - 4) << "' width='" << f("%.1f", X(1) - X(-1))
    << "' height='" << f("%.1f", yb - top + 8) << "' fill='#e8e8e8'><title>measurement +- u_val</title></rect>";
  for (double z : {-2.0, 2.0})
    s << "<line x1='" << f("%.1f", X(z)) << "' x2='" << f("%.1f", X(z)) << "' y1='" << f("%.1f", top - 4)
      << "' y2='" << f("%.1f", yb + 4) << "' stroke='#999' stroke-dasharray='3'/>";
  s << "<line x1='" << f("%.1f", X(0)) << "' x2='" << f("%.1f", X(0)) << "' y1='" << f("%.1f", top - 4)
    << "' y2='" << f("%.1f", yb + 4) << "' stroke='black'/>";
  for (double z : {-zl, -2.0, 0.0, 2.0, zl})
    s << "<text font-size='9' x='" << f("%.1f", X(z)) << "' y='" << f("%.1f", yb + 16) << "' text-anchor='middle'>"
      << f(std::abs(z) < 10 ? "%.1f" : "%.0f", z) << "</text>";
  s << "<text font-size='10' x='" << f("%.1f", X(0)) << "' y='" << f("%.1f", yb + 30)
    << "' text-anchor='middle'>z = (S - D) / u_val on held-out cases</text>";
  size_t k = 0;
  for (const auto* e : rows) {
    const double y = top + rh * static_cast<double>(k++) + rh / 2;
    const std::string name = e->at("case").get<std::string>() + " " + e->at("observable").get<std::string>();
    const double zb = e->at("z").get<double>(), za = z_after(*e);
    s << "<text font-size='11' x='" << f("%.1f", left - 6) << "' y='" << f("%.1f", y + 4) << "' text-anchor='end'>"
      << xml_escape(name) << "</text>";
    if (std::isfinite(za))
      s << "<line x1='" << f("%.1f", X(zb)) << "' x2='" << f("%.1f", X(za)) << "' y1='" << f("%.1f", y)
        << "' y2='" << f("%.1f", y) << "' stroke='#bbb'/>";
    s << "<circle class='before' cx='" << f("%.1f", X(zb)) << "' cy='" << f("%.1f", y)
      << "' r='4' fill='#c63'><title>" << xml_escape(name + ": baseline z " + f("%.2f", zb)) << "</title></circle>";
    if (std::isfinite(za)) {
      const double x = X(za);
      s << "<polygon class='after' points='" << f("%.1f", x) << "," << f("%.1f", y - 5) << " " << f("%.1f", x + 5)
        << "," << f("%.1f", y) << " " << f("%.1f", x) << "," << f("%.1f", y + 5) << " " << f("%.1f", x - 5) << ","
        << f("%.1f", y) << "' fill='#36c'><title>" << xml_escape(name + ": with " + label + " z " + f("%.2f", za))
        << "</title></polygon>";
    }
    s << "<text font-size='9' x='" << f("%.1f", left + pw + 8) << "' y='" << f("%.1f", y + 3) << "'>"
      << f("%.2f", zb) << (std::isfinite(za) ? " &#8594; " + f("%.2f", za) : std::string()) << "</text>";
  }
  s << "<circle cx='" << f("%.1f", left + 6) << "' cy='10' r='4' fill='#c63'/><text font-size='10' x='"
    << f("%.1f", left + 14) << "' y='14'>baseline</text>";
  if (after)
    s << "<polygon points='" << f("%.1f", left + 86) << ",5 " << f("%.1f", left + 91) << ",10 " << f("%.1f", left + 86)
      << ",15 " << f("%.1f", left + 81) << ",10' fill='#36c'/><text font-size='10' x='" << f("%.1f", left + 96)
      << "' y='14'>" << xml_escape("with " + label) << "</text>";
  s << "</svg>";
  return s.str();
}

}  // namespace weft::gap
