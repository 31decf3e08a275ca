// The HTML report of a known diagnosis (examples/gap_analytic: rate hardening made the data):
// it is well-formed (every element closed in order, attributes quoted, entities valid), and its
// SVG figures hold the marks the diagnosis implies: one gap-map cell per observable x case, one
// ranking bar per screened effect, a before and an after mark per held-out measurement, one
// rival line per parallel pair.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <set>
#include <vector>

#include "campaign.h"
#include "diagnose.h"
#include "model.h"
#include "synthetic.h"
#include "report.h"

using namespace weft::gap;

namespace {

struct Tag {
  std::string name, attrs;
};

// A strict little tag reader: returns the problems (empty = well-formed) and every opening tag.
std::vector<std::string> check_xml(const std::string& h, std::vector<Tag>& tags) {
  std::vector<std::string> err, stack;
  size_t i = 0;
  while ((i = h.find('<', i)) != std::string::npos) {
    if (h.compare(i, 9, "<!DOCTYPE") == 0 || h.compare(i, 4, "<!--") == 0) {
      i = h.find('>', i);
      continue;
    }
    const size_t e = h.find('>', i);
    if (e == std::string::npos) {
      err.push_back("unterminated tag at " + std::to_string(i));
      break;
    }
    std::string t = h.substr(i + 1, e - i - 1);
    i = e + 1;
    if (t.empty()) {
      err.push_back("empty tag");
      continue;
    }
    if (t[0] == '/') {
      const std::string n = t.substr(1);
      if (stack.empty() || stack.back() != n) err.push_back("</" + n + "> closes <" + (stack.empty() ? "" : stack.back()) + ">");
      else stack.pop_back();
      continue;
    }
    const bool self = t.back() == '/';
    if (self) t.pop_back();
    const size_t sp = t.find_first_of(" \t\n");
    Tag tag{t.substr(0, sp), sp == std::string::npos ? "" : t.substr(sp)};
    // Attributes: name='value' or name="value", nothing else.
    static const std::regex attr(R"(^(\s+[a-zA-Z_:][-a-zA-Z0-9_:.]*=('[^'<]*'|"[^"<]*"))*\s*$)");
    if (!std::regex_match(tag.attrs, attr)) err.push_back("bad attributes in <" + tag.name + tag.attrs + ">");
    tags.push_back(tag);
    if (!self) stack.push_back(tag.name);
  }
  for (const auto& s : stack) err.push_back("<" + s + "> never closed");
  static const std::regex amp(R"(&(?!(#[0-9]+|#x[0-9a-fA-F]+|[a-zA-Z]+);))");
  if (std::regex_search(h, amp)) err.push_back("a bare '&'");
  return err;
}

size_t count_class(const std::vector<Tag>& tags, const std::string& name, const std::string& cls) {
  size_t n = 0;
  const std::regex re("class='([^']*)'");
  for (const auto& t : tags) {
    std::smatch m;
    if (t.name != name || !std::regex_search(t.attrs, m, re)) continue;
    std::istringstream ws(m[1].str());
    for (std::string w; ws >> w;) n += w == cls;
  }
  return n;
}

using synth::stand_in;
using synth::synthesize;

std::vector<Tag> parsed(const std::string& h) {
  std::vector<Tag> tags;
  for (const auto& e : check_xml(h, tags)) ADD_FAILURE() << e;
  return tags;
}

size_t heldout_values(const Campaign& c) {
  size_t n = 0;
  for (const auto& m : c.measurements) n += c.cases[c.case_index(m.case_name)].split == Split::heldout;
  return n;
}

}  // namespace

TEST(GapReport, HtmlIsWellFormedWithTheFiguresOfTheDiagnosis) {
  const Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
  AnalyticTaylor m(c);
  const DiagnosisResult r = diagnose(c, m);
  ASSERT_EQ(r.verdict.kind, "named");
  ASSERT_EQ(r.verdict.effects.at(0), "rate_hardening");
  const std::string h = report_html(c, r);
  std::vector<Tag> tags;
  const auto errors = check_xml(h, tags);
  for (const auto& e : errors) ADD_FAILURE() << e;

  size_t svgs = 0;
  for (const auto& t : tags) svgs += t.name == "svg";
  // Gap map, ranking, held-out figure, and the effects' legend marks are inside them.
  EXPECT_EQ(count_class(tags, "svg", "gapmap"), 1u);
  EXPECT_EQ(count_class(tags, "svg", "ranking"), 1u);
  EXPECT_EQ(count_class(tags, "svg", "heldout"), 1u);
  EXPECT_EQ(svgs, 3u);

  // What the campaign implies, counted from the campaign, not from the report.
  EXPECT_EQ(count_class(tags, "rect", "cell"), c.cases.size() * c.observables.size());
  size_t measured_cells = 0, held = 0, available = 0;
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& ms : c.measurements) {
    if (seen.insert({ms.case_name, ms.observable}).second) ++measured_cells;
    held += c.cases[c.case_index(ms.case_name)].split == Split::heldout;
  }
  EXPECT_EQ(count_class(tags, "rect", "nodata"), c.cases.size() * c.observables.size() - measured_cells);
  for (const auto& e : c.effects) available += e.available;
  EXPECT_EQ(count_class(tags, "rect", "bar"), available);
  ASSERT_GT(held, 0u);
  EXPECT_EQ(count_class(tags, "circle", "before"), held);
  EXPECT_EQ(count_class(tags, "polygon", "after"), held);

  // Rivals: every unordered pair the screening calls parallel, once.
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& e : r.report["screening"]["effects"])
    for (const auto& p : e["parallel"]) {
      std::string a = e["effect"], b = p["effect"];
      pairs.insert(std::minmax(a, b));
    }
  EXPECT_EQ(count_class(tags, "li", "rival"), pairs.size());
  EXPECT_NE(h.find("<h2 class='verdict'>Verdict: named rate_hardening</h2>"), std::string::npos);
}

TEST(GapReport, AfterMarksFollowTheVerdictsFix) {
  // The held-out "after" is the named effect's recalibrated prediction: its z values are the
  // attribution's, and they are smaller than before for this campaign.
  const Campaign c = load_campaign(std::string(WEFT_SOURCE_DIR) + "/examples/gap_analytic/campaign.toml");
  AnalyticTaylor m(c);
  const DiagnosisResult r = diagnose(c, m);
  const std::string h = report_html(c, r);
  double before = 0, after = 0;
  const std::regex re(R"(<text font-size='9' x='[0-9.]+' y='[0-9.]+'>(-?[0-9.]+) &#8594; (-?[0-9.]+)</text>)");
  size_t n = 0;
  for (auto it = std::sregex_iterator(h.begin(), h.end(), re); it != std::sregex_iterator(); ++it, ++n) {
    before += std::pow(std::stod((*it)[1]), 2);
    after += std::pow(std::stod((*it)[2]), 2);
  }
  ASSERT_GT(n, 0u);
  for (const auto& a : r.report["attribution"])
    if (a["effect"] == "rate_hardening") {
      EXPECT_NEAR(std::sqrt(before / n), a["rms_z_heldout_before"].get<double>(), 0.01);
      EXPECT_NEAR(std::sqrt(after / n), a["rms_z_heldout_after"].get<double>(), 0.01);
    }
  EXPECT_LT(after, before);
}

TEST(GapReport, NoGapTieAndUnexplainedReportsAreWellFormed) {
  {  // no gap: no screening, so no ranking; held-out values before only
    Campaign c = stand_in();
    synthesize(c, {{"SIGY", 3.5e8}}, 1);
    AnalyticTaylor m(c);
    const DiagnosisResult r = diagnose(c, m);
    ASSERT_EQ(r.verdict.kind, "no gap");
    const auto tags = parsed(report_html(c, r));
    EXPECT_EQ(count_class(tags, "svg", "ranking"), 0u);
    EXPECT_EQ(count_class(tags, "rect", "cell"), c.cases.size() * c.observables.size());
    EXPECT_EQ(count_class(tags, "circle", "before"), heldout_values(c));
    EXPECT_EQ(count_class(tags, "polygon", "after"), 0u);
  }
  {  // tie: a rival shaped like rate hardening; the separating measurement is listed
    Campaign c = stand_in();
    Effect visc;
    visc.name = "viscous_overstress";
    visc.params.push_back({"VISC", 0.05, 1.5, 0.5, false});
    visc.off["VISC"] = 0;
    c.effects.push_back(visc);
    synthesize(c, {{"SRC", 3e4}, {"SRP", 2}}, 1);
    AnalyticTaylor m(c);
    const DiagnosisResult r = diagnose(c, m);
    ASSERT_EQ(r.verdict.kind, "tie");
    const std::string h = report_html(c, r);
    const auto tags = parsed(h);
    EXPECT_GE(count_class(tags, "li", "rival"), 1u);
    EXPECT_NE(h.find("<li>tie separated best by "), std::string::npos);
    EXPECT_EQ(count_class(tags, "polygon", "after"), heldout_values(c));
  }
  {  // unexplained: the best partial fix is drawn, and said to be partial
    Campaign c = stand_in();
    synthesize(c, {{"TSOFT", 0.1}}, 1);
    AnalyticTaylor m(c);
    const DiagnosisResult r = diagnose(c, m);
    ASSERT_EQ(r.verdict.kind, "unexplained");
    const std::string h = report_html(c, r);
    const auto tags = parsed(h);
    if (r.report["verdict"].contains("best_partial")) {
      EXPECT_EQ(count_class(tags, "polygon", "after"), heldout_values(c));
      EXPECT_NE(h.find("best partial: does not explain the gap"), std::string::npos);
    } else {
      EXPECT_EQ(count_class(tags, "polygon", "after"), 0u);
    }
  }
}

TEST(GapReport, TheTagReaderCatchesBrokenMarkup) {
  std::vector<Tag> t;
  EXPECT_FALSE(check_xml("<a><b></a>", t).empty());                  // misnested
  EXPECT_FALSE(check_xml("<svg><rect x=1/></svg>", t).empty());      // unquoted attribute
  EXPECT_FALSE(check_xml("<p>a & b</p>", t).empty());                // bare ampersand
  EXPECT_FALSE(check_xml("<p><text>", t).empty());                   // never closed
  EXPECT_TRUE(check_xml("<p class='x'>a &amp; b<br/></p>", t).empty());
}
