// Bad decks: every message names file:line, keyword, entity and field, and all problems of a
// deck come out together.
#include <gtest/gtest.h>

#include <string>

#include "io/keyword_reader.h"
#include "model/validate.h"

namespace weft_test {
const weft::Registry& registry();
}

namespace {

using weft::Model;

std::vector<std::string> read_errors(const std::string& text, weft::ReadOptions o = {}) {
  try {
    weft::read_deck_text(text, "deck.k", weft_test::registry(), o);
  } catch (const weft::InputError& e) {
    return e.messages();
  }
  return {};
}

// Reads (must succeed) and validates; returns the validation errors.
std::vector<std::string> validation_errors(const std::string& text) {
  const Model m = weft::read_deck_text(text, "deck.k", weft_test::registry());
  weft::Diagnostics d;
  weft::validate_model(m, weft_test::registry(), d);
  return d.errors();
}

::testing::AssertionResult has_message(const std::vector<std::string>& msgs, const std::string& want) {
  for (const auto& m : msgs)
    if (m.find(want) != std::string::npos) return ::testing::AssertionSuccess();
  std::string all;
  for (const auto& m : msgs) all += "\n  " + m;
  return ::testing::AssertionFailure() << "no message containing '" << want << "' in:" << (all.empty() ? " (none)" : all);
}

// A small valid model the bad-input tests break one thing at a time.
const std::string kGood =
    "*KEYWORD\n"
    "*CONTROL_TERMINATION\n"
    "       1.0\n"
    "*PART\n"
    "lead core\n"
    "         1         1         7\n"
    "*SECTION_SHELL\n"
    "         1         2\n"
    "       0.5\n"
    "*MAT_PLASTIC_KINEMATIC_TITLE\n"
    "lead\n"
    "         7   1.13E-8   16000.0      0.42      10.0     100.0\n"
    "*NODE\n"
    "       1             0.0             0.0             0.0\n"
    "       2             1.0             0.0             0.0\n"
    "       3             1.0             1.0             0.0\n"
    "       4             0.0             1.0             0.0\n"
    "*ELEMENT_SHELL\n"
    "       1       1       1       2       3       4\n";

// kGood with one piece of text swapped (built by appending: GCC 12 warns falsely on
// std::string::replace here).
std::string with(std::string deck, const std::string& from, const std::string& to) {
  const size_t at = deck.find(from);
  if (at == std::string::npos) throw std::runtime_error("test bug: no '" + from + "'");
  std::string out(deck, 0, at);
  out.append(to);
  out.append(deck, at + from.size(), std::string::npos);
  return out;
}

TEST(KeywordErrors, GoodDeckHasNoErrors) {
  EXPECT_TRUE(validation_errors(kGood).empty());
}

TEST(KeywordErrors, TextInANumberFieldNamesFieldAndText) {
  const auto e = read_errors(
      "*NODE\n"
      "       1             0.0             0.0             0.0\n"
      "       3             abc             0.0             0.0\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:3: *NODE 3: X = 'abc' is not a number");
}

TEST(KeywordErrors, TextInAMaterialField) {
  const auto e = read_errors(
      "*MAT_ELASTIC\n"
      "         4     dense   1000.0\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:2: *MAT_ELASTIC 4: RO = 'dense' is not a number");
}

TEST(KeywordErrors, AccelerationMotionIsNotImplemented) {
  const auto e = read_errors(
      "*BOUNDARY_PRESCRIBED_MOTION_SET\n"
      "         5         1         1         2\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:2: *BOUNDARY_PRESCRIBED_MOTION_SET 5: VAD = 1 (acceleration) not "
                  "implemented (0 velocity, 2 displacement are)");
  EXPECT_TRUE(has_message(read_errors("*BOUNDARY_PRESCRIBED_MOTION_NODE\n"
                                      "         5         5         0         2\n"),
                          "deck.k:2: *BOUNDARY_PRESCRIBED_MOTION_NODE 5: DOF = 5 not implemented"));
}

TEST(KeywordErrors, UnimplementedOptionsAndValues) {
  const auto e = read_errors(
      "*RIGIDWALL_PLANAR_FINITE\n"
      "         1\n"
      "*SECTION_SHELL\n"
      "         1         2                                                 1\n"
      "       0.5\n"
      "       0.0      45.0\n"
      "*INITIAL_VELOCITY\n"
      "         1         2\n"
      "       1.0\n"
      "*MAT_XYZ\n"
      "         1\n"
      "*PART\n"
      "p\n"
      "         1         1         1         0         0         1\n");
  EXPECT_TRUE(has_message(e, "deck.k:1: *RIGIDWALL_PLANAR_FINITE: option _FINITE not implemented"));
  EXPECT_TRUE(has_message(e, "deck.k:4: *SECTION_SHELL 1: ICOMP = 1 (layered composite angles) not implemented"));
  EXPECT_TRUE(has_message(e, "deck.k:8: *INITIAL_VELOCITY 1: NSIDEX = 2 not implemented"));
  EXPECT_TRUE(has_message(e, "deck.k:10: *MAT_XYZ: no material plugin reads *MAT_XYZ"));
  // (EOSID is read now: an unknown EOS is a validation error, tested with the metal decks.)
  EXPECT_TRUE(has_message(e, "deck.k:14: *PART 1 'p': GRAV = 1 not implemented"));
  EXPECT_EQ(e.size(), 5u);
}

// Unknown keywords are errors (weft cannot know what they would change); output-only ones
// warn; --allow-unsupported turns the errors into warnings; --strict makes every warning an error.
TEST(KeywordErrors, UnknownKeywordIsAnErrorOutputOnlyWarns) {
  const std::string deck =
      "*KEYWORD\n*CONTROL_ENERGY\n         2\n*CASE_BEGIN_1\n         1       1.0\n"
      "*CONTROL_BULK_VISCOSITY\n       1.5\n*NODE\n       1\n*END\n";
  auto e = read_errors(deck);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0], "deck.k:4: *CASE_BEGIN_1: not implemented: load cases (*CASE_BEGIN_n ... *CASE_END_n): weft runs "
                  "one case; the contents would apply to every case");
  EXPECT_EQ(e[1], "deck.k:6: *CONTROL_BULK_VISCOSITY: keyword not implemented by weft (weft check "
                  "--keywords lists what it reads)");
  weft::ReadOptions allow;
  allow.allow_unsupported = true;
  const Model m = weft::read_deck_text(deck, "deck.k", weft_test::registry(), allow);
  ASSERT_EQ(m.warnings.size(), 3u);
  EXPECT_EQ(m.warnings[0], "deck.k:2: *CONTROL_ENERGY: ignored: which energies LS-DYNA computes for "
                           "output; weft computes all of them");
  EXPECT_EQ(m.warnings[1], "deck.k:4: *CASE_BEGIN_1: not implemented: load cases (*CASE_BEGIN_n ... "
                           "*CASE_END_n): weft runs one case; the contents would apply to every case; ignored "
                           "(--allow-unsupported)");
  EXPECT_EQ(m.nodes.size(), 1u);
  weft::ReadOptions strict;
  strict.strict = true;
  strict.allow_unsupported = true;
  e = read_errors(deck, strict);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0], "deck.k:2: *CONTROL_ENERGY: ignored: which energies LS-DYNA computes for output; "
                  "weft computes all of them (--strict)");
}

// *CASE_BEGIN blocks were "ignored" while their contents applied: refused now.
TEST(KeywordErrors, CaseBlocksAreRefused) {
  const auto e = read_errors("*CASE_BEGIN_1\n*NODE\n       1\n*CASE_END_1\n");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0], "deck.k:1: *CASE_BEGIN_1: not implemented: load cases (*CASE_BEGIN_n ... "
                  "*CASE_END_n): weft runs one case; the contents would apply to every case");
}

TEST(KeywordErrors, DuplicateIds) {
  const auto e = read_errors(
      "*PART\n"
      "a\n"
      "         1         1         1\n"
      "*PART\n"
      "b\n"
      "         1         1         1\n"
      "*NODE\n"
      "       5\n"
      "       6\n"
      "       5             1.0\n");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0], "deck.k:6: *PART 1 'b': duplicate part id 1 (first defined at deck.k:3)");
  EXPECT_EQ(e[1], "deck.k:10: *NODE 5: duplicate node id 5 (first defined at deck.k:8)");
}

TEST(KeywordErrors, MissingMaterialForAPart) {
  std::string deck = kGood;
  deck = with(deck, "         1         1         7", "         1         1         8");
  const auto e = validation_errors(deck);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:6: *PART 1 'lead core': MID = 8: no *MAT_ card with MID 8");
}

TEST(KeywordErrors, DanglingNodeInAnElement) {
  const auto e = validation_errors(kGood + "       2       1       1       2      99       4\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:20: *ELEMENT_SHELL 2: N3 = 99: dangling node (no *NODE 99)");
}

TEST(KeywordErrors, MaterialParameterOutOfRangeNamesItsLine) {
  std::string deck = kGood;
  deck = with(deck, "      0.42", "       0.6");
  const auto e = validation_errors(deck);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:12: *MAT_PLASTIC_KINEMATIC 7 'lead': PR = 0.6 not in [0, 0.5)");
}

TEST(KeywordErrors, MaterialRuleAndRequiredField) {
  const auto e = validation_errors(
      "*MAT_003\n"
      "         1   7.8E-09     200.0       0.3     250.0     300.0\n"
      "*MAT_003\n"
      "         2   7.8E-09     200.0       0.3\n"
      "      40.0       5.0       1.0\n"
      "*CONTROL_TERMINATION\n"
      "       1.0\n");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0], "deck.k:2: *MAT_003 1: ETAN must be < E");
  EXPECT_EQ(e[1], "deck.k:4: *MAT_003 2: SIGY is required");
}

TEST(KeywordErrors, SectionWithoutElementPluginNamesElform) {
  std::string deck = kGood;
  deck = with(deck, "         1         2\n", "         1        16\n");
  const auto e = validation_errors(deck);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:8: *SECTION_SHELL 1: ELFORM = 16: no element plugin serves *SECTION_SHELL "
                  "ELFORM 16 (available: 1, 2)");
}

TEST(KeywordErrors, ElementPluginCheckAndSpecRanges) {
  std::string deck = kGood;
  deck = with(deck, "       0.5\n", "\n");  // T1 blank
  deck = with(deck, "         1         2\n", "         1         2       1.0        12\n");
  const auto e = validation_errors(deck);
  EXPECT_TRUE(has_message(e, "deck.k:8: *SECTION_SHELL 1: NIP = 12 not in [1, 10]"));
  EXPECT_TRUE(has_message(e, "deck.k:6: *PART 1 'lead core': T1 = 0: the shell needs a thickness "
                             "(*SECTION_SHELL 1 ELFORM 2, element plugin 'fake_shell')"));
}

TEST(KeywordErrors, CrossReferencesOfConditionsAndSets) {
  const auto e = validation_errors(
      kGood +
      "*SET_NODE_LIST\n"
      "         3\n"
      "         1         2        42\n"
      "*BOUNDARY_SPC_SET\n"
      "         9         0         1\n"
      "*BOUNDARY_PRESCRIBED_MOTION_NODE\n"
      "         2         1         0        77\n"
      "*INITIAL_VELOCITY_GENERATION\n"
      "         4         1     100.0\n"
      "\n"
      "*DATABASE_HISTORY_NODE\n"
      "         1      1234\n");
  EXPECT_TRUE(has_message(e, "deck.k:21: *SET_NODE_LIST 3: node 42: no *NODE 42"));
  EXPECT_TRUE(has_message(e, "deck.k:24: *BOUNDARY_SPC_SET 9: NSID = 9: no *SET_NODE 9"));
  EXPECT_TRUE(has_message(e, "deck.k:26: *BOUNDARY_PRESCRIBED_MOTION_NODE 2: LCID = 77: no *DEFINE_CURVE 77"));
  EXPECT_TRUE(has_message(e, "deck.k:28: *INITIAL_VELOCITY_GENERATION 4: ID = 4: no *SET_PART 4"));
  EXPECT_TRUE(has_message(e, "*INITIAL_VELOCITY_GENERATION 4: OMEGA = 100 needs a rotation axis"));
  EXPECT_TRUE(has_message(e, "deck.k:30: *DATABASE_HISTORY_NODE: ID = 1234: no *NODE 1234"));
  EXPECT_EQ(e.size(), 6u);
}

TEST(KeywordErrors, AllErrorsOfADeckAtOnce) {
  // Two unrelated reading errors and two validation errors in one deck: all four reported.
  weft::ReadOptions opt;
  opt.validate = true;
  std::string deck = kGood;
  deck = with(deck, "      0.42", "       0.6");
  deck += "       2       1       1       2      99       4\n"
          "*CONTROL_TERMINATION\n"
          "     1.0ms\n"
          "*BOUNDARY_PRESCRIBED_MOTION_SET\n"
          "         5         1         1         2\n";
  const auto e = read_errors(deck, opt);
  EXPECT_TRUE(has_message(e, "deck.k:22: *CONTROL_TERMINATION: ENDTIM = '1.0ms' is not a number"));
  EXPECT_TRUE(has_message(e, "deck.k:24: *BOUNDARY_PRESCRIBED_MOTION_SET 5: VAD = 1"));
  EXPECT_TRUE(has_message(e, "deck.k:12: *MAT_PLASTIC_KINEMATIC 7 'lead': PR = 0.6 not in [0, 0.5)"));
  EXPECT_TRUE(has_message(e, "deck.k:20: *ELEMENT_SHELL 2: N3 = 99: dangling node"));
  EXPECT_EQ(e.size(), 6u);  // + the motion's NSID 5 and LCID 2 do not exist
}

TEST(KeywordErrors, WrongElementForThePartSection) {
  const auto e = validation_errors(kGood +
                                   "*ELEMENT_SOLID\n"
                                   "       5       1       1       2       3       4       5       6       7       8\n"
                                   "*NODE\n"
                                   "       5             0.0             0.0             1.0\n"
                                   "       6             1.0             0.0             1.0\n"
                                   "       7             1.0             1.0             1.0\n"
                                   "       8             0.0             1.0             1.0\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:21: *ELEMENT_SOLID 5: PID = 1: the part's section is *SECTION_SHELL, not the "
                  "*SECTION_SOLID this element needs");
}

TEST(KeywordErrors, CurveMustIncrease) {
  const auto e = read_errors(
      "*DEFINE_CURVE\n"
      "         1\n"
      "                 0.0                 0.0\n"
      "                 1.0                 1.0\n"
      "                 0.5                 1.0\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:5: *DEFINE_CURVE 1: A1 = 0.5 does not increase (previous point 1)");
}

TEST(KeywordErrors, MissingCardIsReported) {
  const auto e = read_errors("*SECTION_SHELL\n         1         2\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "deck.k:2: *SECTION_SHELL 1: card 2 (T1 T2 T3 T4 NLOC MAREA IDOF EDGSET) missing");
}

}  // namespace

// RWPNAL (*CONTROL_CONTACT) turns LS-DYNA's rigid walls into penalty walls: without a wall it has
// nothing to act on and is accepted (public ball-on-plate decks set it), with one it is refused.
TEST(KeywordErrors, RwpnalIsRefusedOnlyWhereThereIsARigidWall) {
  const std::string cc = "*CONTROL_CONTACT\n       0.1       1.0\n";
  EXPECT_TRUE(validation_errors(kGood + cc).empty());
  const std::string wall = "*RIGIDWALL_PLANAR\n         0\n       0.0       0.0      -1.0       0.0       0.0       1.0\n";
  const auto e = validation_errors(kGood + cc + wall);
  EXPECT_TRUE(has_message(e, "*CONTROL_CONTACT: RWPNAL = 1 not implemented with a *RIGIDWALL"));
}
