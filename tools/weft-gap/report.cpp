#include "report.h"

#include "svg.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace weft::gap {

namespace {
std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string esc(const std::string& s) { return xml_escape(s); }

// The failed runs of a diagnosis, each with weft's own error line (diagnose.cpp failures_json);
// a long list is cut, the JSON keeps all of it.
constexpr size_t kFailuresShown = 20;
std::string failure_line(const nlohmann::json& f) {
  std::string s = f["stage"].get<std::string>() + ", case '" + f["case"].get<std::string>() + "'";
  if (!f["settings"].get<std::string>().empty()) s += " (" + f["settings"].get<std::string>() + ")";
  if (f["count"].get<int>() > 1) s += " x" + std::to_string(f["count"].get<int>());
  return s + ": " + f["message"].get<std::string>();
}
}  // namespace

std::string summary_text(const Campaign& c, const DiagnosisResult& r) {
  const auto& j = r.report;
  std::ostringstream s;
  s << "campaign " << c.name << "\n";
  const auto& g = j["gap_test"];
  s << "gap test: chi2 " << fmt("%.1f", g["chi2"].get<double>()) << " on " << g["dof"].get<double>()
    << " dof (p " << fmt("%.2g", g["p_value"].get<double>()) << "), max |z| "
    << fmt("%.2f", g["max_abs_z"].get<double>()) << " (bound " << fmt("%.2f", g["z_bound"].get<double>())
    << ")\n";
  for (const auto& [k, v] : j["baseline"]["parameters"].items())
    s << "baseline " << k << " = " << fmt("%.4g", v["value"].get<double>()) << "\n";
  if (j.contains("screening")) {
    s << "screening (credit = chi2 explained beyond re-tuning the baseline; threshold "
      << fmt("%.2f", j["screening"]["credit_threshold"].get<double>()) << "):\n";
    for (const auto& e : j["screening"]["effects"])
      s << "  " << e["effect"].get<std::string>() << "  credit "
        << fmt("%.2f", e["credit_chi2"].get<double>()) << "  mimicked "
        << fmt("%.0f %%", 100 * e["mimicked_by_baseline"].get<double>())
        << (e["parallel"].empty() ? "" : "  parallel to " + e["parallel"][0]["effect"].get<std::string>()) << "\n";
    for (const auto& e : j["screening"]["unavailable"])
      s << "  " << e["effect"].get<std::string>() << "  not run: " << e["why"].get<std::string>() << "\n";
  }
  if (j.contains("attribution"))
    for (const auto& a : j["attribution"]) {
      s << "attribution " << a["effect"].get<std::string>() << ": chi2 cal "
        << fmt("%.1f", a["chi2_calibration"].get<double>()) << ", held-out rms z "
        << fmt("%.2f", a["rms_z_heldout_before"].get<double>()) << " -> "
        << fmt("%.2f", a["rms_z_heldout_after"].get<double>());
      for (const auto& [k, v] : a["parameters"].items())
        s << ", " << k << " " << fmt("%.4g", v["value"].get<double>()) << " ["
          << fmt("%.3g", v["interval95"][0].get<double>()) << ", " << fmt("%.3g", v["interval95"][1].get<double>()) << "]";
      s << (a["explains_gap"].get<bool>() ? ", explains the gap" : ", gap remains") << "\n";
    }
  if (j.contains("pair_attribution"))
    for (const auto& a : j["pair_attribution"]) {
      // A stepwise combination (diagnose.cpp 5a) may hold more than two effects.
      s << (a.value("stepwise", false) ? "stepwise " : "pair ");
      for (size_t k = 0; k < a["effects"].size(); ++k) s << (k ? " + " : "") << a["effects"][k].get<std::string>();
      s << ": chi2 cal " << fmt("%.1f", a["chi2_calibration"].get<double>()) << ", held-out rms z "
        << fmt("%.2f", a["rms_z_heldout_before"].get<double>()) << " -> "
        << fmt("%.2f", a["rms_z_heldout_after"].get<double>());
      for (const auto& [k, v] : a["parameters"].items())
        s << ", " << k << " " << fmt("%.4g", v["value"].get<double>()) << " ["
          << fmt("%.3g", v["interval95"][0].get<double>()) << ", " << fmt("%.3g", v["interval95"][1].get<double>()) << "]";
      s << (a["explains_gap"].get<bool>() ? ", explains the gap" : ", gap remains")
        << (a["both_needed"].get<bool>() ? "" : ", one of the two is not needed") << "\n";
    }
  const auto& v = j["verdict"];
  s << "verdict: " << v["kind"].get<std::string>();
  if (v.contains("effects"))
    for (const auto& e : v["effects"]) s << " " << e.get<std::string>();
  // may_separate false: even that case, measured, cannot break the tie (diagnose.cpp, separate).
  if (v.contains("separating"))
    s << " (separated best by " << v["separating"]["observable"].get<std::string>() << " of case "
      << v["separating"]["case"].get<std::string>()
      << (v["separating"].value("may_separate", true) ? "" : "; no single case separates them") << ")";
  if (v.contains("best_partial")) s << " (best partial: " << v["best_partial"].get<std::string>() << ")";
  s << "\n";
  if (v.contains("why")) s << "  " << v["why"].get<std::string>() << "\n";
  s << "runs: " << j["runs"]["made"] << " made, " << j["runs"]["cached"] << " cached";
  if (j.contains("wall_s")) s << ", wall " << fmt("%.1f s", j["wall_s"].get<double>());
  s << "\n";
  if (j.contains("failed_runs") && !j["failed_runs"].empty()) {
    const auto& fr = j["failed_runs"];
    s << "failed runs and missing values (" << fr.size() << "), in weft's words:\n";
    for (size_t k = 0; k < fr.size() && k < kFailuresShown; ++k) s << "  " << failure_line(fr[k]) << "\n";
    if (fr.size() > kFailuresShown) s << "  ... " << fr.size() - kFailuresShown << " more in the JSON report (failed_runs)\n";
  }
  return s.str();
}

std::string report_html(const Campaign& c, const DiagnosisResult& r) {
  const auto& j = r.report;
  const auto& v = j["verdict"];
  std::ostringstream h;
  // XHTML-clean (every element closed, attributes quoted and escaped) so that it parses as XML.
  h << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'/><title>weft-gap: " << esc(c.name)
    << "</title><style>body{font-family:sans-serif;max-width:72em;margin:1em}td,th{padding:2px 8px;"
       "text-align:right}th{background:#eee}h2{margin-bottom:0.2em}.why{color:#444}svg{display:block}"
       "</style></head><body>";
  h << "<h1>" << esc(c.name) << "</h1>";
  std::string head = v["kind"].get<std::string>();
  if (v.contains("effects"))
    for (const auto& e : v["effects"]) head += " " + e.get<std::string>();
  h << "<h2 class='verdict'>Verdict: " << esc(head) << "</h2>";
  if (v.contains("why")) h << "<p class='why'>" << esc(v["why"].get<std::string>()) << "</p>";
  // How far, in one line: the fix the held-out figure shows, its calibrated values and intervals.
  std::string fix;
  if (const auto* a = after_fix(j, fix)) {
    h << "<p class='fix'>With " << esc(fix) << ", recalibrated on the calibration split: held-out rms z "
      << fmt("%.2f", (*a)["rms_z_heldout_before"].get<double>()) << " &#8594; "
      << fmt("%.2f", (*a)["rms_z_heldout_after"].get<double>()) << ";";
    const char* sep = " ";
    for (const auto& [k, pv] : (*a)["parameters"].items())
      h << std::exchange(sep, ", ") << esc(k) << " " << fmt("%.4g", pv["value"].get<double>()) << " ["
        << fmt("%.3g", pv["interval95"][0].get<double>()) << ", " << fmt("%.3g", pv["interval95"][1].get<double>())
        << "]";
    h << " (95 %).</p>";
  }
  const auto& g = j["gap_test"];
  h << "<p>Gap test: chi<sup>2</sup> " << fmt("%.1f", g["chi2"].get<double>()) << " on "
    << fmt("%.0f", g["dof"].get<double>()) << " dof (p " << fmt("%.2g", g["p_value"].get<double>())
    << "), max |z| " << fmt("%.2f", g["max_abs_z"].get<double>()) << " (bound "
    << fmt("%.2f", g["z_bound"].get<double>()) << "). Runs: " << j["runs"]["made"].get<long long>()
    << " made, " << j["runs"]["cached"].get<long long>() << " from the cache.</p>";

  h << "<h3>1. Where: z = (S - D) / u_val at the calibrated baseline</h3>" << svg_gap_map(c, j);
  if (j.contains("screening")) {
    h << "<h3>2. Which: screening credit (chi<sup>2</sup> explained beyond re-tuning the baseline)</h3>"
      << svg_effect_ranking(j);
    if (!j["screening"]["unavailable"].empty()) {
      h << "<p>Not screened (no model feature yet):";
      for (const auto& e : j["screening"]["unavailable"])
        h << " " << esc(e["effect"].get<std::string>()) << " (" << esc(e["why"].get<std::string>()) << ");";
      h << "</p>";
    }
  }
  const std::string held = svg_heldout(c, j);
  if (!held.empty())
    h << "<h3>3. How far: held-out cases before and after (recalibrated on the calibration split)</h3>" << held;
  // Rivals: pairs of effects whose signatures (beyond the baseline) are near-parallel, and the
  // measurement that would separate a tie.
  h << "<h3>4. Rivals</h3><ul class='rivals'>";
  int nr = 0;
  if (j.contains("screening")) {
    const auto& ef = j["screening"]["effects"];
    for (size_t a = 0; a < ef.size(); ++a)
      for (const auto& p : ef[a]["parallel"]) {
        // Each pair once: listed from the effect that ranks first.
        size_t b = 0;
        while (b < ef.size() && ef[b]["effect"] != p["effect"]) ++b;
        if (b < a) continue;
        h << "<li class='rival'>" << esc(ef[a]["effect"].get<std::string>()) << " ~ "
          << esc(p["effect"].get<std::string>()) << " (cos " << fmt("%.3f", p["cos"].get<double>()) << ")</li>";
        ++nr;
      }
  }
  if (v.contains("separating"))
    h << "<li>tie separated best by " << esc(v["separating"]["observable"].get<std::string>()) << " of case "
      << esc(v["separating"]["case"].get<std::string>()) << " ("
      << fmt("%.1f", v["separating"]["difference_sigma"].get<double>()) << " sigma apart"
      << (v["separating"].value("may_separate", true) ? "" : "; measured, it still could not break the tie") << ")</li>";
  else if (nr == 0)
    h << "<li>none: no two screened signatures are parallel beyond cos " << fmt("%.2f", c.settings.parallel_cos)
      << "</li>";
  h << "</ul>";
  if (j.contains("failed_runs") && !j["failed_runs"].empty()) {
    const auto& fr = j["failed_runs"];
    h << "<h3>5. Failed runs and missing values (" << fr.size() << ")</h3><ul class='failed'>";
    for (size_t k = 0; k < fr.size() && k < kFailuresShown; ++k)
      h << "<li class='failed_run'>" << esc(failure_line(fr[k])) << "</li>";
    if (fr.size() > kFailuresShown)
      h << "<li>" << fr.size() - kFailuresShown << " more in the JSON report (failed_runs)</li>";
    h << "</ul>";
  }
  h << "<details><summary>Details: text summary and the gap map's numbers</summary><pre>"
    << esc(summary_text(c, r)) << "</pre>";
  h << "<table><tr><th>case</th><th>split</th><th>observable</th><th>sim</th><th>meas</th>"
       "<th>u_val</th><th>z</th></tr>";
  for (const auto& e : j["gap_map"])
    h << "<tr><td>" << esc(e["case"].get<std::string>()) << "</td><td>" << esc(e["split"].get<std::string>())
      << "</td><td>" << esc(e["observable"].get<std::string>()) << "</td><td>" << fmt("%.5g", e["sim"].get<double>())
      << "</td><td>" << fmt("%.5g", e["meas"].get<double>()) << "</td><td>" << fmt("%.3g", e["u_val"].get<double>())
      << "</td><td>" << fmt("%.2f", e["z"].get<double>()) << "</td></tr>";
  h << "</table></details></body></html>\n";
  return h.str();
}

}  // namespace weft::gap
