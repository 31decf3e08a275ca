// The deck corpus (tests/data/decks, README.md there): every deck either passes `weft check`
// or is refused with errors that name file, line and keyword (and the field, where the error
// is about a field), and the keywords refused are the ones tests/data/decks/MANIFEST records.
// Built twice: test_deck_corpus (default suite) checks; test_deck_corpus_run (label long,
// WEFT_CORPUS_RUN) runs the decks marked `run` to their end time and checks each one's energy
// error and, where the deck's source publishes an answer, that answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::string kDecks = std::string(WEFT_TEST_DATA_DIR) + "/decks";

struct Entry {
  std::string deck;
  bool pass = false, run = false;
  std::set<std::string> refused;
  int line = 0;
};

std::vector<Entry> manifest() {
  std::vector<Entry> out;
  std::ifstream in(kDecks + "/MANIFEST");
  EXPECT_TRUE(in.good()) << kDecks << "/MANIFEST";
  std::string l;
  for (int n = 1; std::getline(in, l); ++n) {
    if (l.empty() || l[0] == '#') continue;
    std::istringstream s(l);
    Entry e;
    e.line = n;
    std::string outcome;
    s >> e.deck >> outcome;
    EXPECT_TRUE(outcome == "pass" || outcome == "refused") << "MANIFEST:" << n << ": " << l;
    e.pass = outcome == "pass";
    for (std::string t; s >> t;) {
      if (e.pass) {
        EXPECT_EQ(t, "run") << "MANIFEST:" << n;
        e.run = t == "run";
      } else {
        e.refused.insert(t);
      }
    }
    EXPECT_TRUE(e.pass || !e.refused.empty()) << "MANIFEST:" << n << ": a refused deck lists its keywords";
    out.push_back(e);
  }
  return out;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string work(const std::string& name) {
  const fs::path d = fs::path(WEFT_BINARY_DIR) / "tests" / "deck_corpus" / name;
  fs::create_directories(d.parent_path());
  return d.string();
}

// Runs weft in the decks folder (messages then name the deck as `deck.k:LINE`).
int weft(const std::string& args, const std::string& log) {
  const std::string cmd = "cd '" + kDecks + "' && '" + std::string(WEFT_BINARY_DIR) + "/bin/weft' " + args +
                          " --plugins '" + WEFT_PLUGIN_BUILD_DIR + "' > '" + log + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

#ifndef WEFT_CORPUS_RUN

TEST(DeckCorpus, ManifestListsEveryDeck) {
  std::set<std::string> listed, present;
  for (const auto& e : manifest()) EXPECT_TRUE(listed.insert(e.deck).second) << "listed twice: " << e.deck;
  for (const auto& f : fs::directory_iterator(kDecks))
    if (f.path().extension() == ".k") present.insert(f.path().filename().string());
  EXPECT_EQ(listed, present) << "tests/data/decks/MANIFEST must have one line per deck";
  EXPECT_GE(present.size(), 10u);
}

TEST(DeckCorpus, EveryDeckPassesCheckOrIsRefusedNamingFileLineKeywordAndField) {
  // error: DECK:LINE: *KEYWORD[ entity]: text    (the shape of every refusal), or
  // error: DECK: no *KEYWORD: text                (a keyword the deck lacks: no line to name)
  const std::regex at_line(R"(^error: ([^:]+\.k):([0-9]+): (\*[A-Z0-9_\-]+)( [^:]*)?: (.+)$)");
  const std::regex missing(R"(^error: ([^:]+\.k): no (\*[A-Z0-9_\-]+): .+$)");
  // A message about a field names it as LS-DYNA spells it, with what was written (SSF = 2.0);
  // one about a whole keyword or option says so.
  const std::regex field(R"(\b[A-Z][A-Z0-9_]* = )");
  const std::regex whole(R"(not implemented|no material plugin reads)");
  int passed = 0, refused = 0;
  for (const auto& e : manifest()) {
    SCOPED_TRACE(e.deck + " (MANIFEST:" + std::to_string(e.line) + ")");
    const std::string log = work(e.deck + ".check.log");
    const int rc = weft("check '" + e.deck + "'", log);
    std::set<std::string> named;
    int errors = 0;
    std::istringstream in(slurp(log));
    for (std::string l; std::getline(in, l);) {
      if (l.rfind("error: ", 0) != 0) continue;
      ++errors;
      std::smatch m;
      if (std::regex_match(l, m, at_line)) {
        EXPECT_EQ(m[1].str(), e.deck) << l;
        EXPECT_GT(std::stoi(m[2].str()), 0) << l;
        named.insert(m[3].str());
        const std::string text = m[5].str();
        EXPECT_TRUE(std::regex_search(text, field) || std::regex_search(text, whole))
            << "neither a field nor a keyword/option refusal: " << l;
      } else if (std::regex_match(l, m, missing)) {
        EXPECT_EQ(m[1].str(), e.deck) << l;
        named.insert(m[2].str());
      } else {
        ADD_FAILURE() << "error without file:line: *KEYWORD: " << l;
      }
    }
    if (e.pass) {
      EXPECT_EQ(rc, 0) << slurp(log);
      EXPECT_EQ(errors, 0) << slurp(log);
      ++passed;
    } else {
      EXPECT_NE(rc, 0) << slurp(log);
      EXPECT_EQ(named, e.refused) << slurp(log);
      ++refused;
    }
  }
  std::printf("deck corpus: %d passed check, %d refused (as MANIFEST records)\n", passed, refused);
}

#else

struct Glstat {
  double t_end = 0.0, final_error = 0.0, max_error = 0.0;
  int rows = 0;
};
Glstat read_glstat(const std::string& path) {
  Glstat g;
  std::ifstream in(path);
  std::string l;
  std::getline(in, l);
  std::vector<std::string> cols;
  {
    std::istringstream h(l);
    for (std::string f; std::getline(h, f, ',');) cols.push_back(f);
  }
  const size_t ie = std::find(cols.begin(), cols.end(), "energy_error") - cols.begin();
  EXPECT_LT(ie, cols.size());
  while (std::getline(in, l)) {
    std::istringstream r(l);
    std::vector<double> v;
    for (std::string f; std::getline(r, f, ',');) v.push_back(std::stod(f));
    g.t_end = v[0];
    g.final_error = v[ie];
    g.max_error = std::max(g.max_error, std::abs(v[ie]));
    ++g.rows;
  }
  return g;
}

// The published answer of taylor_copper_183.k: Wilkins & Guinan (1973), copper at 183 m/s,
// L0 23.47 mm -> Lf 16.805 mm (Lf/L0 0.716), as compiled in ../shared/data. The deck's mesh is
// coarse (3 x 3 x 24, square section) and its copper bilinear, so it is held to 8 %.
void check_taylor(const std::string& out) {
  std::ifstream in(out + "/nodout.csv");
  std::string l, last;
  std::getline(in, l);
  while (std::getline(in, l)) last = l;
  std::istringstream r(last);
  std::vector<double> v;
  for (std::string f; std::getline(r, f, ',');) v.push_back(std::stod(f));
  ASSERT_GE(v.size(), 5u);
  constexpr double kL0 = 23.47e-3, kLfPublished = 16.805e-3, kGap = 1.0e-6;
  const double lf = kL0 + kGap + v[4];  // the top centre's z displacement (column z_displacement)
  std::printf("taylor_copper_183.k: Lf = %.3f mm, published %.3f mm (%+.1f %%)\n", lf * 1e3, kLfPublished * 1e3,
              100.0 * (lf / kLfPublished - 1.0));
  EXPECT_NEAR(lf, kLfPublished, 0.08 * kLfPublished);
}

TEST(DeckCorpusRun, DecksThatPassRunToTheirEndWithASmallEnergyError) {
  int ran = 0;
  for (const auto& e : manifest()) {
    if (!e.run) continue;
    SCOPED_TRACE(e.deck);
    const std::string out = work(e.deck + ".out");
    fs::remove_all(out);
    const int rc = weft("run '" + e.deck + "' --out '" + out + "'", out + ".log");
    const std::string log = slurp(out + ".log");
    ASSERT_EQ(rc, 0) << log;
    EXPECT_NE(log.find("normal termination"), std::string::npos) << log;
    const Glstat g = read_glstat(out + "/glstat.csv");
    ASSERT_GT(g.rows, 2);
    // The run stops itself above 0.1 (the trust issue's limit); a clean run ends far below.
    EXPECT_LT(std::abs(g.final_error), 0.01) << "final energy error";
    EXPECT_LT(g.max_error, 0.1) << "largest energy error";
    std::printf("%-30s end %.4g, energy error final %+.2e, largest %.2e\n", e.deck.c_str(), g.t_end,
                g.final_error, g.max_error);
    if (e.deck == "taylor_copper_183.k") check_taylor(out);
    ++ran;
  }
  EXPECT_GE(ran, 5);
}

#endif

}  // namespace
