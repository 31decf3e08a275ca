#include "io/keyword_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <functional>
#include <set>
#include <unordered_map>

#include "io/block_cursor.h"
#include "io/card_reader.h"
#include "io/control_contact_repeat.h"
#include "io/keywords_rigid.h"
#include "io/keywords_loads.h"
#include "io/keywords_energy_check.h"
#include "io/keywords_output.h"
#include "model/validate.h"

namespace weft {

namespace {

constexpr FieldKind I = FieldKind::integer;
constexpr FieldKind R = FieldKind::real;
constexpr FieldKind A = FieldKind::text;

// ---- card layouts (standard widths; long format makes every field 20, I10 widens I8) ----
// Each field says what weft does with it (FieldUse, card_reader.h): the reader enforces the
// refused and output-only ones from here, and `weft check --keywords` prints this table.

constexpr FieldUse RF = FieldUse::refused;
constexpr FieldUse OUT = FieldUse::output;
constexpr FieldUse NE = FieldUse::no_effect;
constexpr FieldUse AP = FieldUse::applied;
constexpr const char* kNoRot = "rotations: act on the nodes of bending shells (shell_bt), nothing else has rotational dofs";

// *NODE: NID[i8] X Y Z[f16] TC RC[i8]
constexpr FieldDef kNode[] = {{"NID", I, 8}, {"X", R, 16}, {"Y", R, 16},
                              {"Z", R, 16},  {"TC", I, 8}, {"RC", I, 8, AP, 0, kNoRot}};
// *ELEMENT_SHELL / legacy *ELEMENT_SOLID: EID PID N1..N8, all i8
constexpr FieldDef kElement8[] = {{"EID", I, 8}, {"PID", I, 8}, {"N1", I, 8}, {"N2", I, 8},
                                  {"N3", I, 8},  {"N4", I, 8},  {"N5", I, 8}, {"N6", I, 8},
                                  {"N7", I, 8},  {"N8", I, 8}};
// current *ELEMENT_SOLID: line 1 EID PID, line 2 N1..N10
constexpr FieldDef kSolidHead[] = {{"EID", I, 8}, {"PID", I, 8}};
constexpr FieldDef kSolidNodes[] = {{"N1", I, 8}, {"N2", I, 8}, {"N3", I, 8}, {"N4", I, 8},
                                    {"N5", I, 8}, {"N6", I, 8}, {"N7", I, 8}, {"N8", I, 8},
                                    {"N9", I, 8, AP, 0, "must be 0: 10-node tetrahedra are refused"},
                                    {"N10", I, 8, AP, 0, "must be 0"}};
// *ELEMENT_SHELL_THICKNESS line 2: THIC1..THIC4 BETA, f16
constexpr FieldDef kShellThickness[] = {{"THIC1", R, 16}, {"THIC2", R, 16}, {"THIC3", R, 16},
                                        {"THIC4", R, 16}, {"BETA", R, 16}};
// *PART card 2
constexpr FieldDef kPart[] = {{"PID", I, 10},  {"SECID", I, 10}, {"MID", I, 10},
                              {"EOSID", I, 10, AP, 0, "*EOS_GRUNEISEN / *EOS_LINEAR_POLYNOMIAL, for materials that take one"}, {"HGID", I, 10},
                              {"GRAV", I, 10, RF, 0, "no gravity initialisation"},
                              {"ADPOPT", I, 10, RF, 0, "no adaptivity"},
                              {"TMID", I, 10, RF, 0, "no thermal"}};
constexpr FieldDef kShell1[] = {{"SECID", I, 10}, {"ELFORM", I, 10, AP, 2}, {"SHRF", R, 10, AP, 1, "transverse shear factor of bending shells (shell_bt); the membrane has no transverse shear"},
                                {"NIP", I, 10, AP, 2},   {"PROPT", R, 10, OUT, 1, "printout option"},
                                {"QR", R, 10, RF, 0, "user integration rules"},
                                {"ICOMP", I, 10}, {"SETYP", I, 10, NE, 1, "2D solids only"}};
constexpr FieldDef kShell2[] = {{"T1", R, 10},   {"T2", R, 10},    {"T3", R, 10},
                                {"T4", R, 10},   {"NLOC", R, 10, RF, 0, "the reference surface is the mid-surface"},
                                {"MAREA", R, 10, RF, 0, "no non-structural mass"},
                                {"IDOF", R, 10, RF, 0, "no thickness field"},
                                {"EDGSET", I, 10, RF, 0, "no edge node sets"}};
// *SECTION_SOLID card 1: SECID ELFORM AET - - - COHOFF GASKETT
constexpr FieldDef kSolid1[] = {{"SECID", I, 10}, {"ELFORM", I, 10, AP, 1}, {"AET", I, 10, NE, 0, "ambient elements only"},
                                {"-", A, 10},     {"-", A, 10},      {"-", A, 10},
                                {"COHOFF", R, 10, NE, 0, "cohesive elements only"},
                                {"GASKETT", R, 10, NE, 0, "gasket elements only"}};
constexpr FieldDef kHourglass[] = {{"HGID", I, 10}, {"IHQ", I, 10}, {"QM", R, 10, AP, 0.1},
                                   {"IBQ", I, 10},  {"Q1", R, 10, AP, 1.5},  {"Q2", R, 10, AP, 0.06},
                                   {"QB", R, 10, AP, 0.1},  {"QW", R, 10, AP, 0.1}};
// *SET_NODE_LIST / *SET_SEGMENT card 1 (SET_PART has no ITS, harmless to read)
constexpr FieldDef kSetHead[] = {{"SID", I, 10}, {"DA1", R, 10, NE, 0, "set attributes: used by no keyword weft reads"},
                                 {"DA2", R, 10, NE, 0, "set attribute"}, {"DA3", R, 10, NE, 0, "set attribute"},
                                 {"DA4", R, 10, NE, 0, "set attribute"}, {"SOLVER", A, 10, AP, 0, "MECH only"},
                                 {"ITS", I, 10, NE, 0, "implicit tied sets only"}};
constexpr FieldDef kIds8[] = {{"ID1", I, 10}, {"ID2", I, 10}, {"ID3", I, 10}, {"ID4", I, 10},
                              {"ID5", I, 10}, {"ID6", I, 10}, {"ID7", I, 10}, {"ID8", I, 10}};
constexpr FieldDef kSegment[] = {{"N1", I, 10}, {"N2", I, 10}, {"N3", I, 10}, {"N4", I, 10},
                                 {"A1", R, 10, NE, 0, "segment attributes: used by no keyword weft reads"},
                                 {"A2", R, 10, NE, 0, "segment attribute"},
                                 {"A3", R, 10, NE, 0, "segment attribute"},
                                 {"A4", R, 10, NE, 0, "segment attribute"}};
// _ID option line of boundary conditions and rigid walls: ID[i10] HEADING[a70]
constexpr FieldDef kIdLine[] = {{"ID", I, 10}, {"HEADING", A, 70, NE, 0, "a title"}};
constexpr FieldDef kSpc[] = {{"NSID", I, 10}, {"CID", I, 10, RF, 0, "no local coordinate systems"},
                             {"DOFX", I, 10}, {"DOFY", I, 10}, {"DOFZ", I, 10},
                             {"DOFRX", I, 10, AP, 0, kNoRot}, {"DOFRY", I, 10, AP, 0, kNoRot},
                             {"DOFRZ", I, 10, AP, 0, kNoRot}};
constexpr FieldDef kMotion[] = {{"NSID", I, 10}, {"DOF", I, 10, AP, 0, "1, 2, 3 (x, y, z translation)"},
                                {"VAD", I, 10, AP, 0, "0 velocity, 2 displacement"},
                                {"LCID", I, 10}, {"SF", R, 10, AP, 1.0},
                                {"VID", I, 10, NE, 0, "used only by DOF 4, 8, 9, which are refused"},
                                {"DEATH", R, 10, AP, 1e28}, {"BIRTH", R, 10}};
constexpr FieldDef kCurve1[] = {{"LCID", I, 10}, {"SIDR", I, 10, AP, 0, "0 and 2 (1: dynamic relaxation only, refused)"},
                                {"SFA", R, 10, AP, 1.0}, {"SFO", R, 10, AP, 1.0}, {"OFFA", R, 10},
                                {"OFFO", R, 10}, {"DATTYP", I, 10, RF, 0, "only time curves"},
                                {"LCINT", I, 10, NE, 0, "weft interpolates the points themselves"}};
constexpr FieldDef kCurvePoint[] = {{"A1", R, 20}, {"O1", R, 20}};
constexpr FieldDef kTable1[] = {{"TBID", I, 10}, {"SFA", R, 10, AP, 1.0}, {"OFFA", R, 10}};
constexpr FieldDef kTableValue[] = {{"VALUE", R, 20}};
constexpr FieldDef kInitVel1[] = {{"NSID", I, 10}, {"NSIDEX", I, 10, RF, 0, "no excluded nodes"},
                                  {"BOXID", I, 10, RF, 0, "no *DEFINE_BOX"},
                                  {"IRIGID", I, 10, RF, 0, "no rigid bodies"},
                                  {"ICID", I, 10, RF, 0, "no local coordinate systems"}};
constexpr const char* kNoRotVel = "no rotational velocities";
constexpr FieldDef kInitVel2[] = {{"VX", R, 10},  {"VY", R, 10},  {"VZ", R, 10},
                                  {"VXR", R, 10, RF, 0, kNoRotVel}, {"VYR", R, 10, RF, 0, kNoRotVel},
                                  {"VZR", R, 10, RF, 0, kNoRotVel}};
constexpr FieldDef kVelGen1[] = {{"ID", I, 10}, {"STYP", I, 10, AP, 1}, {"OMEGA", R, 10},
                                 {"VX", R, 10}, {"VY", R, 10},   {"VZ", R, 10},
                                 {"IVATN", I, 10, RF, 0, "no slave-node velocities of rigid bodies"},
                                 {"ICID", I, 10, AP, 0, "VX VY VZ and NX NY NZ in that *DEFINE_COORDINATE_ system; XC YC ZC global"}};
constexpr FieldDef kVelGen2[] = {{"XC", R, 10}, {"YC", R, 10}, {"ZC", R, 10},
                                 {"NX", R, 10}, {"NY", R, 10}, {"NZ", R, 10},
                                 {"PHASE", I, 10, RF, 0, "no dynamic relaxation"},
                                 {"IRIGID", I, 10, RF, 0, "no rigid bodies"}};
constexpr FieldDef kStressShellHead[] = {{"EID", I, 10},    {"NPLANE", I, 10, AP, 1}, {"NTHICK", I, 10, AP, 1},
                                         {"NHISV", I, 10, AP, 0, "history cards are read; a non-zero HISV is refused"},
                                         {"NTENSR", I, 10, RF, 0, "no tensor history"},
                                         {"LARGE", I, 10, AP, 0, "0 or 1"},
                                         {"NTHINT", I, 10, RF, 0, "no thermal"},
                                         {"NTHHSV", I, 10, RF, 0, "no thermal"}};
constexpr FieldDef kStressPoint[] = {{"T", R, 10, AP, 0, "the points are averaged (one membrane point)"},
                                     {"SIGXX", R, 10}, {"SIGYY", R, 10},
                                     {"SIGZZ", R, 10}, {"SIGXY", R, 10}, {"SIGYZ", R, 10},
                                     {"SIGZX", R, 10}, {"EPS", R, 10}};
constexpr const char* kNoHist = "initial history variables are not applied";
constexpr FieldDef kHistory8[] = {{"HISV", R, 10, RF, 0, kNoHist}, {"HISV", R, 10, RF, 0, kNoHist},
                                  {"HISV", R, 10, RF, 0, kNoHist}, {"HISV", R, 10, RF, 0, kNoHist},
                                  {"HISV", R, 10, RF, 0, kNoHist}, {"HISV", R, 10, RF, 0, kNoHist},
                                  {"HISV", R, 10, RF, 0, kNoHist}, {"HISV", R, 10, RF, 0, kNoHist}};
// LARGE=1 lines of *INITIAL_STRESS_SHELL, 16 or 20 wide (found from the line length)
constexpr FieldDef kLargeA16[] = {{"T", R, 16}, {"SIGXX", R, 16}, {"SIGYY", R, 16},
                                  {"SIGZZ", R, 16}, {"SIGXY", R, 16}};
constexpr FieldDef kLargeB16[] = {{"SIGYZ", R, 16}, {"SIGZX", R, 16}, {"EPS", R, 16}};
constexpr FieldDef kLargeH16[] = {{"HISV", R, 16, RF, 0, kNoHist}, {"HISV", R, 16, RF, 0, kNoHist},
                                  {"HISV", R, 16, RF, 0, kNoHist}, {"HISV", R, 16, RF, 0, kNoHist},
                                  {"HISV", R, 16, RF, 0, kNoHist}};
constexpr FieldDef kLargeA20[] = {{"T", R, 20}, {"SIGXX", R, 20}, {"SIGYY", R, 20},
                                  {"SIGZZ", R, 20}, {"SIGXY", R, 20}};
constexpr FieldDef kLargeB20[] = {{"SIGYZ", R, 20}, {"SIGZX", R, 20}, {"EPS", R, 20}};
constexpr FieldDef kLargeH20[] = {{"HISV", R, 20, RF, 0, kNoHist}, {"HISV", R, 20, RF, 0, kNoHist},
                                  {"HISV", R, 20, RF, 0, kNoHist}, {"HISV", R, 20, RF, 0, kNoHist},
                                  {"HISV", R, 20, RF, 0, kNoHist}};
constexpr FieldDef kWall1[] = {{"NSID", I, 10},  {"NSIDEX", I, 10},
                               {"BOXID", I, 10, RF, 0, "no *DEFINE_BOX"},
                               {"OFFSET", R, 10, RF, 0, "no wall offset"},
                               {"BIRTH", R, 10, RF, 0, "the wall is there from t = 0"},
                               {"DEATH", R, 10, AP, 1e20, "only never (0 or >= 1e20); other values refused"},
                               {"RWKSF", R, 10, NE, 1, "penalty walls only; weft's wall is a stonewall"}};
constexpr FieldDef kWall2[] = {{"XT", R, 10}, {"YT", R, 10}, {"ZT", R, 10}, {"XH", R, 10},
                               {"YH", R, 10}, {"ZH", R, 10}, {"FRIC", R, 10, AP, 0, "0..1 (2, 3 weld: refused)"},
                               {"WVEL", R, 10, NE, 0, "welding walls only (FRIC 2, 3: refused)"}};
constexpr FieldDef kTimestep1[] = {{"DTINIT", R, 10}, {"TSSFAC", R, 10, AP, 0.9, "> 0"},
                                   {"ISDO", I, 10, RF, 0, "weft's shell step is its own characteristic length"},
                                   {"TSLIMT", R, 10, RF, 0, "no shell stiffness change to hold a step"},
                                   {"DT2MS", R, 10, AP, 0, "< 0 selective mass scaling; > 0 refused"},
                                   {"LCTM", I, 10},  {"ERODE", I, 10},
                                   {"MS1ST", I, 10, RF, 0, "mass scaling is not limited to the first step"}};
constexpr FieldDef kTimestep2[] = {{"DT2MSF", R, 10, RF}, {"DT2MSLC", I, 10, RF}, {"IMSCL", I, 10, RF},
                                   {"-", A, 10},      {"-", A, 10},       {"RMSCL", R, 10, RF},
                                   {"EMSCL", R, 10, RF},  {"IHDO", I, 10, RF}};
constexpr FieldDef kTimestep3[] = {{"RMAVG", R, 10, RF}, {"IGADO", I, 10, RF}, {"DTUSR", R, 10, RF},
                                   {"DTDYNV", R, 10, RF}};
constexpr FieldDef kTermination[] = {{"ENDTIM", R, 10}, {"ENDCYC", I, 10, AP, 0, ">= 0"}, {"DTMIN", R, 10},
                                     {"ENDENG", R, 10}, {"ENDMAS", R, 10, AP, 1e8},
                                     {"NOSOL", I, 10, RF, 0, "always solves"}};
constexpr FieldDef kControlHourglass[] = {{"IHQ", I, 10, AP, 1}, {"QH", R, 10, AP, 0.1}};
constexpr FieldDef kControlSolid[] = {{"ESORT", I, 10, RF, 0, "degenerate hexahedra are not sorted into tetrahedra"},
                                      {"FMATRX", I, 10, RF, 0, "weft's deformation gradient is its own"},
                                      {"NIPTETS", I, 10, NE, 0, "tetrahedra only"},
                                      {"SWLOCL", I, 10, NE, 0, "spot-weld output only"},
                                      {"PSFAIL", I, 10},
                                      {"T10JTOL", R, 10, NE, 0, "10-node tetrahedra only"},
                                      {"ICOH", I, 10, NE, 0, "cohesive elements only"},
                                      {"TET13K", I, 10, NE, 0, "tetrahedra only"}};
// *CONTROL_SHELL: INTGRD (Gauss / Lobatto through the thickness of shell_bt) is applied; what
// would change the shells weft runs is refused unless at LS-DYNA's default.
constexpr FieldDef kControlShell1[] = {
    {"WRPANG", R, 10, OUT, 20, "warped-element warning angle"},
    {"ESORT", I, 10, RF, 0, "degenerate quadrilaterals run the quadrilateral formulas"},
    {"IRNXX", I, 10, NE, -1, "Hughes-Liu / fully integrated fibre update: weft runs neither"},
    {"ISTUPD", I, 10, AP, 0, "0 thickness constant, 1 membrane strain changes it (shell_membrane; shell_bt refuses 1); 2, 3 as 0, 1 (no thick shells)"},
    {"THEORY", I, 10, RF, 2, "the default formulation is Belytschko-Tsay"},
    {"BWC", I, 10, RF, 2, "no Belytschko-Wong-Chiang warping stiffness"},
    {"MITER", I, 10, RF, 1, "the materials iterate on the thickness strain to sigma_zz = 0"},
    {"PROJ", I, 10, RF, 0, "no warping projection"}};
constexpr FieldDef kControlShell2[] = {
    {"ROTASCL", R, 10, RF, 1, "weft's rotary inertia m (t^2/12 + A/8)"},
    {"INTGRD", I, 10, AP, 0, "0 Gauss, 1 Lobatto (shell_bt, NIP 3-10)"},
    {"LAMSHT", I, 10, RF, 0, "no laminated shell theory"},
    {"CSTYP6", I, 10, NE, 1, "ELFORM 6 only"},
    {"THSHEL", I, 10, RF, 0, "no thermal shells"}};
constexpr FieldDef kD3plot[] = {{"DT", R, 10},    {"LCDT", I, 10, RF, 0, "no output-interval curve"},
                                {"BEAM", I, 10, OUT, 0, "discrete-element output"},
                                {"NPLTC", I, 10}, {"PSETID", I, 10, OUT, 0, "every part is written"}};
constexpr FieldDef kAsciiOut[] = {{"DT", R, 10},    {"BINARY", I, 10, NE, 0, "weft writes CSV"},
                                  {"LCUR", I, 10, RF, 0, "no output-interval curve"},
                                  {"IOOPT", I, 10, OUT, 0, "output-interval curve option"},
                                  {"OPTION1", R, 10, OUT, 0, "nodout high-frequency output"},
                                  {"OPTION2", R, 10, OUT, 0, "nodout high-frequency output"}};
// *DATABASE_ELOUT: OPTION1-4 ask LS-DYNA for extra history variables and integration points;
// weft writes the element's output stress, plastic strain and energy (elout.csv).
constexpr FieldDef kElout[] = {{"DT", R, 10},    {"BINARY", I, 10, NE, 0, "weft writes CSV"},
                               {"LCUR", I, 10, RF, 0, "no output-interval curve"},
                               {"IOOPT", I, 10, OUT, 0, "output-interval curve option"},
                               {"OPTION1", I, 10, OUT, 0, "extra solid history variables"},
                               {"OPTION2", I, 10, OUT, 0, "shell integration points"},
                               {"OPTION3", I, 10, OUT, 0, "thick-shell integration points"},
                               {"OPTION4", I, 10, OUT, 0, "beam integration points"}};
constexpr FieldDef kSleout[] = {{"DT", R, 10},    {"BINARY", I, 10, NE, 0, "weft writes CSV"},
                                {"LCUR", I, 10, RF, 0, "no output-interval curve"},
                                {"IOOPT", I, 10, OUT, 0, "output-interval curve option"}};
// *PART_CONTACT card 3. FS..VC act in LS-DYNA only for a contact with FS = -1 or -2, which
// the contact plugin refuses (FS >= 0), so they change nothing here; OPTT SFT SSF act in every
// contact the part is in, and the penalty plugin takes no per-part thickness or stiffness.
constexpr FieldDef kPartContact[] = {
    {"FS", R, 10, NE, 0, "only for contacts with FS = -1/-2, which weft refuses"},
    {"FD", R, 10, NE, 0, "only for contacts with FS = -1/-2, which weft refuses"},
    {"DC", R, 10, NE, 0, "only for contacts with FS = -1/-2, which weft refuses"},
    {"VC", R, 10, NE, 0, "only for contacts with FS = -1/-2, which weft refuses"},
    {"OPTT", R, 10, RF, 0, "no per-part contact thickness"},
    {"SFT", R, 10, RF, 1, "no per-part contact thickness scale"},
    {"SSF", R, 10, RF, 1, "no per-part penalty scale"},
    {"CPARM8", R, 10, RF, 0, "no per-part beam/shell-edge contact option"}};
// *PARAMETER: PRMR1 VAL1 ... PRMR4 VAL4, all 10 wide (type letter R/I/C + name in PRMRn)
constexpr FieldDef kParameter[] = {{"PRMR1", A, 10}, {"VAL1", A, 10}, {"PRMR2", A, 10},
                                   {"VAL2", A, 10},  {"PRMR3", A, 10}, {"VAL3", A, 10},
                                   {"PRMR4", A, 10}, {"VAL4", A, 10}};
constexpr FieldDef kParameterExpression[] = {{"PRMR1", A, 10}, {"EXPRESSION1", A, 70}};

// *CONTACT_ cards 1-3 and A (new field names; the older SSID MSID SSTYP MSTYP SBOXID MBOXID SPR
// MPR / SFS SFM SST MST SFST SFMT are the same columns, so a deck with either reads the same).
constexpr FieldDef kContact1[] = {{"SURFA", I, 10}, {"SURFB", I, 10},
                                  {"SURFATYP", I, 10, AP, 0, "0 segment set, 2 part set, 3 part, 4 node set (tied contacts only), 5 all"},
                                  {"SURFBTYP", I, 10, AP, 0, "as SURFATYP (4 refused)"},
                                  {"SABOXID", I, 10, RF, 0, "no *DEFINE_BOX"},
                                  {"SBBOXID", I, 10, RF, 0, "no *DEFINE_BOX"},
                                  {"SAPR", I, 10, OUT, 0, "interface force file"},
                                  {"SBPR", I, 10, OUT, 0, "interface force file"}};
constexpr FieldDef kContact2[] = {{"FS", R, 10},  {"FD", R, 10},     {"DC", R, 10}, {"VC", R, 10},
                                  {"VDC", R, 10},
                                  {"PENCHK", I, 10, RF, 0, "weft releases a node past its own depth limit"},
                                  {"BT", R, 10, AP, 0, "birth time: no contact force before it (>= 0)"},
                                  {"DT", R, 10, AP, 1e20, "death time: no contact force after it (> 0)"}};
constexpr FieldDef kContact3[] = {{"SFSA", R, 10, AP, 1},  {"SFSB", R, 10, AP, 1},  {"SAST", R, 10},
                                  {"SBST", R, 10},  {"SFSAT", R, 10, AP, 1}, {"SFSBT", R, 10, AP, 1},
                                  {"FSF", R, 10, AP, 1},   {"VSF", R, 10, AP, 1}};
// *CONTACT_ERODING_...: a mandatory card after card 3 (LS-DYNA keyword manual).
constexpr FieldDef kContactEroding[] = {{"ISYM", I, 10, RF, 0, "no symmetry-plane option"},
                                        {"EROSOP", I, 10, AP, 0, "weft always lets exposed faces of eroded solids join (as 1)"},
                                        {"IADJ", I, 10, AP, 0, "weft takes the boundary faces of each part, as IADJ 1 does"}};
constexpr FieldDef kContactA[] = {{"SOFT", I, 10},   {"SOFSCL", R, 10, AP, 0.1},
                                  {"LCIDAB", I, 10, RF, 0, "no airbag contact"},
                                  {"MAXPAR", R, 10, AP, 1.025}, {"SBOPT", R, 10, RF, 2, "SOFT 2 segment options"},
                                  {"DEPTH", I, 10, AP, 2},
                                  {"BSORT", I, 10}, {"FRCFRQ", I, 10, RF, 1, "weft updates friction every cycle"}};
// Optional cards B-F: features weft lacks; a value other than the default is an error.
constexpr FieldDef kContactB[] = {{"PENMAX", R, 10, RF}, {"THKOPT", I, 10, RF}, {"SHLTHK", I, 10, RF},
                                  {"SNLOG", I, 10, RF},  {"ISYM", I, 10, RF},   {"I2D3D", I, 10, RF},
                                  {"SLDTHK", R, 10, RF}, {"SLDSTF", R, 10, RF}};
constexpr FieldDef kContactC[] = {{"IGAP", I, 10, RF, 1}, {"IGNORE", I, 10, RF}, {"DPRFAC", R, 10, RF},
                                  {"DTSTIF", R, 10, RF}, {"EDGEK", R, 10, RF},  {"-", A, 10},
                                  {"FLANGL", R, 10, RF}, {"CID_RCF", I, 10, RF}};
constexpr FieldDef kContactD[] = {{"Q2TRI", I, 10, RF},  {"DTPCHK", R, 10, RF}, {"SFNBR", R, 10, RF},
                                  {"FNLSCL", R, 10, RF}, {"DNLSCL", R, 10, RF}, {"TCSO", I, 10, RF},
                                  {"TIEDID", I, 10, RF}, {"SHLEDG", I, 10, RF}};
constexpr FieldDef kContactE[] = {{"SHAREC", I, 10, RF}, {"CPARM8", I, 10, RF}, {"IPBACK", I, 10, RF},
                                  {"SRNDE", I, 10, RF},  {"FRICSF", R, 10, RF}, {"ICOR", I, 10, RF},
                                  {"FTORQ", I, 10, RF},  {"REGION", I, 10, RF}};
constexpr FieldDef kContactF[] = {{"PSTIFF", I, 10, RF}, {"IGNROFF", I, 10, RF}, {"FSTOL", R, 10, RF},
                                  {"2DBINR", I, 10, RF}, {"SSFTYP", I, 10, RF},  {"SWTPR", I, 10, RF},
                                  {"TETFAC", R, 10, RF}, {"SHLOFF", R, 10, RF}};
constexpr FieldDef kControlContact1[] = {
    {"SLSFAC", R, 10, AP, 0.1}, {"RWPNAL", R, 10, AP, 0, "penalty on rigid walls: no effect without a *RIGIDWALL (nothing to act on); with one, refused unless 0 (weft's rigid walls are stonewalls)"},
    {"ISLCHK", I, 10, OUT, 1, "LS-DYNA's initial-penetration report"},
    {"SHLTHK", I, 10, NE, 0, "weft's automatic, eroding and tied contacts always offset shells by t/2, as LS-DYNA's automatic types do; the non-automatic surface-to-surface and node-to-surface ones never do (SHLTHK 1/2 refused for them), the non-automatic single surface (type 4) always does"},
    {"PENOPT", I, 10, AP, 1},
    {"THKCHG", I, 10, NE, 0, "weft's shell contact surfaces always follow the current thickness (as 1)"},
    {"ORIEN", I, 10, AP, 1, "1, 2, 3 applied to the non-automatic (one-sided) contacts' shell segments (core/src/contact/segment_orientation.h); 4 refused; the automatic types are two-sided, it changes nothing there"},
    {"ENMASS", I, 10, RF, 0, "nodes left by eroded elements leave the contact"}};
constexpr FieldDef kControlContact2[] = {
    {"USRSTR", I, 10, NE, 0, "user contact only"}, {"USRFRC", I, 10, NE, 0, "user friction only"},
    {"NSBCS", I, 10, NE, 0, "weft sorts as each contact's BSORT says"},
    {"INTERM", I, 10, NE, 0, "old surface-to-surface types only"},
    {"XPENE", R, 10, RF, 4, "weft's penetration limit is its own"},
    {"SSTHK", I, 10, AP, 0, "0: single surface contacts limit a shell's contact thickness to 0.4 x its element's shortest edge (reference geometry) unless SST gives one; 1: the actual thickness; other values refused (plugins/contacts/penalty_surface)"},
    {"ECDT", I, 10, RF, 0, "the contact step always bounds the step"},
    {"TIEDPRJ", I, 10, RF, 0, "tied nodes are projected onto their segment (as 0)"}};
// Cards weft has no layout for (*CONTROL_CONTACT 3-7, contact cards G and later): anything
// non-zero is refused.
constexpr const char* kUnread = "a card weft does not read";
constexpr FieldDef kEightFields[] = {{"F1", R, 10, RF, 0, kUnread}, {"F2", R, 10, RF, 0, kUnread},
                                     {"F3", R, 10, RF, 0, kUnread}, {"F4", R, 10, RF, 0, kUnread},
                                     {"F5", R, 10, RF, 0, kUnread}, {"F6", R, 10, RF, 0, kUnread},
                                     {"F7", R, 10, RF, 0, kUnread}, {"F8", R, 10, RF, 0, kUnread}};
constexpr FieldDef kTieBreak[] = {{"NSID1", I, 10}, {"NSID2", I, 10}, {"EPPF", R, 10}};
constexpr FieldDef kDampingGlobal[] = {{"LCID", I, 10}, {"VALDMP", R, 10}, {"STX", R, 10, AP, 1},
                                      {"STY", R, 10, AP, 1},  {"STZ", R, 10, AP, 1},
                                      {"SRX", R, 10, AP, 1, "rotational dofs of bending shells"},
                                      {"SRY", R, 10, AP, 1, "rotational dofs of bending shells"},
                                      {"SRZ", R, 10, AP, 1, "rotational dofs of bending shells"}};
constexpr FieldDef kLoadBody[] = {{"LCID", I, 10}, {"SF", R, 10, AP, 1},
                                  {"LCIDDR", I, 10, RF, 0, "no dynamic relaxation"},
                                  {"XC", R, 10, NE, 0, "rotational body loads only"},
                                  {"YC", R, 10, NE, 0, "rotational body loads only"},
                                  {"ZC", R, 10, NE, 0, "rotational body loads only"},
                                  {"CID", I, 10, RF, 0, "no local coordinate systems"}};
constexpr FieldDef kControlCpu[] = {{"CPUTIM", R, 10, RF, 0, "no CPU-time limit"},
                                    {"IGLST", I, 10, OUT, 0, "CPU time in glstat"}};
// *INTERFACE_SPRINGBACK_LSDYNA card 1. weft writes the ASCII dynain of LS-DYNA's FTYPE 0 with
// the stresses and effective plastic strain of each shell (its reader refuses other history).
constexpr FieldDef kSpringback[] = {{"PSID", I, 10},
                                    {"NSHV", I, 10, OUT, 0, "no history variables beyond EPS are written"},
                                    {"FTYPE", I, 10, RF, 0, "ASCII dynain only"},
                                    {"-", I, 10, NE, 0, "unused"},
                                    {"FTENSR", I, 10, RF, 0, "no tensor history"},
                                    {"NTHHSV", I, 10, RF, 0, "no thermal history"},
                                    {"RFLAG", I, 10, RF, 0, "no reference geometry written"},
                                    {"INTSTRN", I, 10, RF, 0, "no *INITIAL_STRAIN_SHELL written"}};
// *EOS_GRUNEISEN (cards 1-2) and *EOS_LINEAR_POLYNOMIAL (cards 1-2).
constexpr FieldDef kEosGruneisen1[] = {{"EOSID", I, 10}, {"C", R, 10}, {"S1", R, 10}, {"S2", R, 10},
                                       {"S3", R, 10}, {"GAMAO", R, 10}, {"A", R, 10}, {"E0", R, 10}};
constexpr FieldDef kEosGruneisen2[] = {{"V0", R, 10, AP, 1.0}, {"-", A, 10},
                                       {"LCID", I, 10, RF, 0, "no energy-deposition curve"}};
constexpr FieldDef kEosPoly1[] = {{"EOSID", I, 10}, {"C0", R, 10}, {"C1", R, 10}, {"C2", R, 10},
                                  {"C3", R, 10}, {"C4", R, 10}, {"C5", R, 10}, {"C6", R, 10}};
constexpr FieldDef kEosPoly2[] = {{"E0", R, 10}, {"V0", R, 10, AP, 1.0}};
// *MAT_ADD_EROSION: criteria applied by the core to any material (material/add_erosion.cpp);
// values are checked there (EXCL decides which are used), so the layout marks them applied.
constexpr const char* kNotImplEq = "refused unless blank, 0 or EXCL";
constexpr FieldDef kAddErosion1[] = {{"MID", I, 10}, {"EXCL", R, 10}, {"MXPRES", R, 10}, {"MNEPS", R, 10},
                                     {"EFFEPS", R, 10}, {"VOLEPS", R, 10},
                                     {"NUMFIP", R, 10, AP, 1, "1 only: the first failed point deletes the element"},
                                     {"NCS", R, 10, AP, 1}};
constexpr FieldDef kAddErosion2[] = {{"MNPRES", R, 10}, {"SIGP1", R, 10}, {"SIGVM", R, 10},
                                     {"MXEPS", R, 10}, {"EPSSH", R, 10},
                                     {"SIGTH", R, 10, AP, 0, kNotImplEq}, {"IMPULSE", R, 10, AP, 0, kNotImplEq},
                                     {"FAILTM", R, 10, AP, 0, kNotImplEq}};
constexpr FieldDef kAddErosion3[] = {{"IDAM", R, 10, AP, 0, kNotImplEq}, {"DMGTYP", R, 10, AP, 0, kNotImplEq},
                                     {"LCSDG", R, 10, AP, 0, kNotImplEq}, {"ECRIT", R, 10, AP, 0, kNotImplEq},
                                     {"DMGEXP", R, 10, AP, 0, kNotImplEq}, {"DCRIT", R, 10, AP, 0, kNotImplEq},
                                     {"FADEXP", R, 10, AP, 0, kNotImplEq}, {"LCREGD", R, 10, AP, 0, kNotImplEq}};
constexpr FieldDef kAddErosion4[] = {{"SIZFLG", R, 10, AP, 0, kNotImplEq}, {"REFSZ", R, 10, AP, 0, kNotImplEq},
                                     {"NAHSV", R, 10, AP, 0, kNotImplEq}, {"LCSRS", R, 10, AP, 0, kNotImplEq},
                                     {"SHRF", R, 10, AP, 0, kNotImplEq}, {"BIAXF", R, 10, AP, 0, kNotImplEq}};
constexpr FieldDef kTitle[] = {{"TITLE", A, 80}};
constexpr FieldDef kIncludeName[] = {{"FILENAME", A, 80}};

// Room for a block's rows without re-allocating per block: many small blocks of a deck must
// not make reading quadratic.
template <class T>
void grow(std::vector<T>& v, size_t extra) {
  const size_t need = v.size() + extra;
  if (v.capacity() < need) v.reserve(std::max(need, 2 * v.capacity()));
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string entity_of(int64_t id, const std::string& title = {}) {
  if (id == 0 && title.empty()) return {};
  std::string s = std::to_string(id);
  if (!title.empty()) s += " '" + title + "'";
  return s;
}

class Reader;
using Options = std::vector<std::string>;
using Handler = std::function<void(Reader&, const KeywordBlock&, const Options&)>;

// What weft does with a keyword as a whole.
enum class KeywordUse {
  read,     // read by its handler; fields as their layouts say
  output,   // only asks LS-DYNA for output weft does not write: a warning
  cosmetic, // changes nothing (comments, the deck header): silent
  refused,  // known, changes the model, not implemented: an error naming it
};

struct CardDoc {
  const char* label;                // "card 1", "each line", ...
  std::span<const FieldDef> fields;
};

// One row of the reader's table. The same rows drive dispatch and `weft check --keywords`.
struct HandlerEntry {
  std::string base;                   // keyword without options
  std::vector<std::string> accepted;  // options this handler implements
  Handler fn;
  KeywordUse use = KeywordUse::read;
  const char* what = "";              // one line for --keywords (refused/output: the reason)
  std::vector<CardDoc> cards = {};    // layouts it reads, in card order
  bool any_option = false;            // a family (*DATABASE_...): every option is accepted
};

const std::vector<HandlerEntry>& handler_table();


// KeywordContext: what the handlers of other files (keywords_loads.cpp) use; the members of
// the same names below implement it.
class Reader : public KeywordContext {
 public:
  Reader(Model& m, const Registry& reg, const ReadOptions& opt, Diagnostics& d)
      : m_(m), reg_(reg), opt_(opt), d_(d) {}
  Model& model() override { return m_; }

  void run(const std::vector<KeywordBlock>& blocks, const std::vector<int>& scope_parents) {
    params_.set_scope_parents(scope_parents);
    // *PARAMETER first, so that a name may be used above its definition (decks put parameters
    // in an include read at the end as often as at the top).
    for (const auto& b : blocks)
      if (b.name == "*PARAMETER" || b.name.rfind("*PARAMETER_", 0) == 0) read_parameters(b);
    for (const auto& b : blocks) dispatch(b);
    finish();
  }

  // ---- helpers for handlers ----
  SourceLoc loc(const KeywordBlock& b, int line) const override { return SourceLoc{b.file, line, kw_}; }
  FieldCard card(const KeywordBlock& b, const DeckLine& l, std::span<const FieldDef> layout) const override {
    return FieldCard(l, layout, b.format, &params_, b.scope);
  }
  // Reports a card's conversion errors under its entity, and enforces what the layout says
  // of each field (refused: an error unless at its default; output only: a warning if set).
  void report(const KeywordBlock& b, FieldCard& c, const std::string& entity) override {
    if (!c.policy_done) {
      c.policy_done = true;
      for (size_t i = 0; i < c.size(); ++i) {
        const FieldDef& f = c.def(i);
        // A field without effect is still converted, so that an undefined &parameter or text
        // in a number field is an error there too (nothing else reads it).
        if (f.use == FieldUse::no_effect && f.kind != FieldKind::text && !c.blank(i) &&
            std::string_view(f.name) != "-") {
          const size_t n0 = c.errors().size();
          (void)c.real(i, f.deflt);
          if (c.errors().size() > n0 &&
              std::find(c.errors().begin(), c.errors().begin() + static_cast<long>(n0), c.errors().back()) !=
                  c.errors().begin() + static_cast<long>(n0))
            c.errors().pop_back();
          continue;
        }
        if ((f.use != FieldUse::refused && f.use != FieldUse::output) || c.blank(i) ||
            std::string_view(f.name) == "-")
          continue;
        bool set = false;
        if (f.kind == FieldKind::text) {
          set = true;
        } else {
          // A conversion error of this field is reported once, whoever read it first.
          const size_t n0 = c.errors().size();
          const double v = c.real(i, f.deflt);
          if (c.errors().size() > n0) {
            if (std::find(c.errors().begin(), c.errors().begin() + static_cast<long>(n0),
                          c.errors().back()) != c.errors().begin() + static_cast<long>(n0))
              c.errors().pop_back();
            continue;
          }
          set = !is_default(f, v);
        }
        if (!set) continue;
        const std::string what = std::string(f.name) + " = " + std::string(c.raw(i));
        const std::string why = f.note ? std::string(" (") + f.note + ")" : std::string();
        if (f.use == FieldUse::refused)
          unsupported(b, c.line(), entity, what + " not implemented" + why);
        else
          d_.warning(loc(b, c.line()), entity, what + " ignored: only LS-DYNA output" + why);
      }
    }
    for (const auto& e : c.errors()) d_.error(loc(b, c.line()), entity, e);
    c.errors().clear();
  }
  // Input weft does not implement and that changes the model: an error, or with
  // --allow-unsupported a warning that the run goes on without it.
  // A dynain with history on every element would give one message per element: the first
  // kUnsupportedCap of each keyword and field are said, the rest counted (finish()).
  void unsupported(const KeywordBlock& b, int line, const std::string& entity, const std::string& text) override {
    const std::string kind = kw_ + " " + text.substr(0, text.find(" = "));
    if (++unsupported_count_[kind] > kUnsupportedCap) return;
    if (opt_.allow_unsupported)
      d_.warning(loc(b, line), entity, text + "; ignored (--allow-unsupported)");
    else
      d_.error(loc(b, line), entity, text);
  }
  static constexpr int kUnsupportedCap = 20;
  std::map<std::string, int> unsupported_count_;
  void error(const KeywordBlock& b, int line, const std::string& entity, const std::string& text) override {
    d_.error(loc(b, line), entity, text);
  }
  void warning(const KeywordBlock& b, int line, const std::string& entity, const std::string& text) override {
    d_.warning(loc(b, line), entity, text);
  }
  // What was written in a field, for messages: "blank" only when it was blank.
  static std::string written(const FieldCard& c, const char* field) {
    return c.blank(field) ? std::string("blank") : std::string(c.raw(c.index(field)));
  }
  // Title line of the _TITLE option (A80).
  std::string title_line(Cursor& cur) {
    const DeckLine* l = cur.next();
    if (!l) return {};
    std::string t(trim(l->text.substr(0, std::min<size_t>(l->text.size(), 80))));
    return t;
  }
  // Where an id was first defined: compact, since every node and element has one.
  struct Where {
    uint32_t file;
    int32_t line;
  };
  using Seen = std::unordered_map<int64_t, Where>;
  uint32_t file_index(const std::string& f) {
    if (!files_.empty() && files_.back() == f) return static_cast<uint32_t>(files_.size() - 1);
    for (size_t i = 0; i < files_.size(); ++i)
      if (files_[i] == f) return static_cast<uint32_t>(i);
    files_.push_back(f);
    return static_cast<uint32_t>(files_.size() - 1);
  }
  // Records the first definition of an id; a second one is an error naming both places.
  bool claim(Seen& seen, int64_t id, const std::string& file, int line, const std::string& entity,
             const std::string& what) {
    auto [it, fresh] = seen.emplace(id, Where{file_index(file), line});
    if (!fresh)
      d_.error(SourceLoc{file, line, kw_}, entity,
               "duplicate " + what + " id " + std::to_string(id) + " (first defined at " +
                   files_[it->second.file] + ":" + std::to_string(it->second.line) + ")");
    return fresh;
  }
  bool claim(Seen& seen, int64_t id, const SourceLoc& at, const std::string& entity,
             const std::string& what) {
    return claim(seen, id, at.file, at.line, entity, what);
  }
  bool require_id(const KeywordBlock& b, FieldCard& c, const char* field, int64_t id) {
    if (id > 0) return true;
    if (c.errors().empty())
      error(b, c.line(), "", std::string(field) + " = " + written(c, field) + ": an id > 0 is required");
    report(b, c, "");
    return false;
  }

  Model& m_;
  const Registry& reg_;
  const ReadOptions& opt_;
  Diagnostics& d_;
  ParameterTable params_;
  bool table_open_ = false;  // the last *DEFINE_TABLE still waits for its curves
  std::string kw_;  // keyword of the block being read, without _TITLE/_ID (for messages)

  std::vector<std::string> files_;
  Seen node_at_, part_at_, section_at_, material_at_, hourglass_at_, shell_at_, solid_at_,
      node_set_at_, part_set_at_, segment_set_at_, curve_at_, contact_at_;
  int64_t d3plot_npltc_ = 0;

 private:
  void dispatch(const KeywordBlock& b);
  void read_parameters(const KeywordBlock& b);
  void read_parameter_expressions(const KeywordBlock& b, int scope);
  void finish();
};

// *PARAMETER_EXPRESSION cards: PRMR1[a10] EXPRESSION1[a70] (cut by hand: commas are arguments).

// Arithmetic of *PARAMETER_EXPRESSION: + - * / ** ^, parentheses, unary minus, names of earlier
// parameters (with or without '&'), pi and the usual functions. Recursive descent, one pass.
class ExpressionEvaluator {
 public:
  ExpressionEvaluator(std::string_view text, const ParameterTable& params, int scope)
      : s_(text), params_(params), scope_(scope) {}
  // Returns the value, or nullopt with error() saying why.
  std::optional<double> evaluate() {
    double v = sum();
    skip();
    if (error_.empty() && pos_ != s_.size()) fail("unexpected '" + std::string(s_.substr(pos_, 1)) + "'");
    if (!error_.empty()) return std::nullopt;
    return v;
  }
  const std::string& error() const { return error_; }

 private:
  void skip() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) return ++pos_, true;
    return false;
  }
  void fail(const std::string& why) {
    if (error_.empty()) error_ = why;
  }
  double sum() {
    double v = product();
    while (error_.empty()) {
      if (eat('+')) v += product();
      else if (eat('-')) v -= product();
      else break;
    }
    return v;
  }
  double product() {
    double v = power();
    while (error_.empty()) {
      skip();
      if (s_.substr(pos_, 2) == "**") break;  // handled by power()
      if (eat('*')) v *= power();
      else if (eat('/')) {
        const double d = power();
        if (d == 0.0) fail("division by zero");
        else v /= d;
      } else break;
    }
    return v;
  }
  double power() {
    const double base = unary();
    skip();
    if (s_.substr(pos_, 2) == "**") {
      pos_ += 2;
      return std::pow(base, power());  // right-associative
    }
    if (eat('^')) return std::pow(base, power());
    return base;
  }
  double unary() {
    if (eat('-')) return -unary();
    if (eat('+')) return unary();
    return primary();
  }
  double primary() {
    skip();
    if (eat('(')) {
      const double v = sum();
      if (!eat(')')) fail("missing ')'");
      return v;
    }
    if (pos_ >= s_.size()) {
      fail("expression ends early");
      return 0.0;
    }
    const char c = s_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      size_t e = pos_;
      while (e < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[e])) || s_[e] == '.')) ++e;
      if (e < s_.size() && std::strchr("eEdD", s_[e])) {
        size_t f = e + 1;
        if (f < s_.size() && (s_[f] == '+' || s_[f] == '-')) ++f;
        if (f < s_.size() && std::isdigit(static_cast<unsigned char>(s_[f]))) {
          while (f < s_.size() && std::isdigit(static_cast<unsigned char>(s_[f]))) ++f;
          e = f;
        }
      }
      auto v = parse_real(s_.substr(pos_, e - pos_));
      if (!v) fail("bad number '" + std::string(s_.substr(pos_, e - pos_)) + "'");
      pos_ = e;
      return v.value_or(0.0);
    }
    if (c == '&') ++pos_;
    size_t e = pos_;
    while (e < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[e])) || s_[e] == '_')) ++e;
    if (e == pos_) {
      fail("unexpected '" + std::string(1, c) + "'");
      return 0.0;
    }
    const std::string name = lower(s_.substr(pos_, e - pos_));
    pos_ = e;
    if (eat('(')) {
      std::vector<double> args;
      if (!eat(')')) {
        do args.push_back(sum());
        while (error_.empty() && eat(','));
        if (!eat(')')) fail("missing ')' after the arguments of " + name);
      }
      return call(name, args);
    }
    if (name == "pi") return 3.14159265358979323846;
    const ParameterValue* p = params_.find(name, scope_);
    if (!p) fail("undefined parameter &" + name);
    else if (p->type == 'C') fail("&" + name + " is a character parameter");
    return p ? p->number : 0.0;
  }
  double call(const std::string& f, const std::vector<double>& a) {
    auto need = [&](size_t n) {
      if (a.size() != n) fail(f + "() takes " + std::to_string(n) + " argument(s)");
      return a.size() == n;
    };
    static const std::map<std::string, double (*)(double)> one = {
        {"sin", [](double x) { return std::sin(x); }},   {"cos", [](double x) { return std::cos(x); }},
        {"tan", [](double x) { return std::tan(x); }},   {"asin", [](double x) { return std::asin(x); }},
        {"acos", [](double x) { return std::acos(x); }}, {"atan", [](double x) { return std::atan(x); }},
        {"sqrt", [](double x) { return std::sqrt(x); }}, {"exp", [](double x) { return std::exp(x); }},
        {"log", [](double x) { return std::log(x); }},   {"log10", [](double x) { return std::log10(x); }},
        {"abs", [](double x) { return std::fabs(x); }},  {"int", [](double x) { return std::trunc(x); }},
        {"nint", [](double x) { return std::round(x); }}, {"sinh", [](double x) { return std::sinh(x); }},
        {"cosh", [](double x) { return std::cosh(x); }}, {"tanh", [](double x) { return std::tanh(x); }}};
    if (auto it = one.find(f); it != one.end()) return need(1) ? it->second(a[0]) : 0.0;
    if (f == "atan2") return need(2) ? std::atan2(a[0], a[1]) : 0.0;
    if (f == "mod") return need(2) ? std::fmod(a[0], a[1]) : 0.0;
    if (f == "sign") return need(2) ? std::copysign(std::fabs(a[0]), a[1]) : 0.0;
    if (f == "min" || f == "max") {
      if (a.empty()) return fail(f + "() needs arguments"), 0.0;
      double v = a[0];
      for (double x : a) v = f == "min" ? std::min(v, x) : std::max(v, x);
      return v;
    }
    fail("unknown function " + f + "()");
    return 0.0;
  }

  std::string_view s_;
  const ParameterTable& params_;
  int scope_ = -1;
  size_t pos_ = 0;
  std::string error_;
};

// ---------------------------------------------------------------------------------------------
// *PARAMETER

// *PARAMETER_LOCAL (and _EXPRESSION_LOCAL) names belong to the inclusion of the file they are
// in (KeywordBlock::scope): seen there and in the files it includes, not in siblings.
void Reader::read_parameters(const KeywordBlock& b) {
  kw_ = "*PARAMETER";
  std::string opts = b.name.size() > 10 ? b.name.substr(11) : "";
  if (opts == "EXPRESSION" || opts == "EXPRESSION_LOCAL" || opts == "EXPRESSION_GLOBAL") {
    read_parameter_expressions(b, opts == "EXPRESSION_LOCAL" ? b.scope : -1);
    return;
  }
  if (!opts.empty() && opts != "LOCAL" && opts != "GLOBAL") {
    if (opts == "DUPLICATION") {
      warning(b, b.line, "", "*PARAMETER_DUPLICATION ignored: weft keeps the first definition and warns");
      return;
    }
    unsupported(b, b.line, "", "option _" + opts + " not implemented");
    return;
  }
  const int scope = opts == "LOCAL" ? b.scope : -1;
  for (const auto& l : b.lines) {
    if (l.blank()) continue;
    FieldCard c = card(b, l, kParameter);
    for (size_t k = 0; k < 4; ++k) {
      std::string head(trim(c.raw(2 * k)));
      if (head.empty()) continue;
      const char type = static_cast<char>(std::toupper(static_cast<unsigned char>(head[0])));
      const std::string name(trim(std::string_view(head).substr(1)));
      if ((type != 'R' && type != 'I' && type != 'C') || name.empty()) {
        error(b, l.number, "", std::string(c.name(2 * k)) + " = '" + head +
                                   "': expected R, I or C followed by the name");
        continue;
      }
      ParameterValue v;
      v.type = type;
      v.file = b.file;
      v.line = l.number;
      const std::string_view val = c.raw(2 * k + 1);
      if (type == 'C') {
        v.text = std::string(val);
      } else if (!val.empty()) {
        std::optional<double> x;
        if (val[0] == '&' || (val.size() > 1 && val[0] == '-' && val[1] == '&')) {
          const bool neg = val[0] == '-';
          const ParameterValue* p = params_.find(trim(val.substr(neg ? 2 : 1)), b.scope);
          if (p && p->type != 'C') x = neg ? -p->number : p->number;
        } else if (type == 'I') {
          if (auto iv = parse_int(val)) x = static_cast<double>(*iv);
        } else {
          x = parse_real(val);
        }
        if (!x) {
          error(b, l.number, name, std::string(c.name(2 * k + 1)) + " = '" + std::string(val) +
                                       (type == 'I' ? "' is not an integer" : "' is not a number"));
          continue;
        }
        v.number = type == 'I' ? std::trunc(*x) : *x;
      }
      if (const ParameterValue* old = params_.find_here(name, scope)) {
        warning(b, l.number, name, "parameter defined again (first at " + old->file + ":" +
                                       std::to_string(old->line) + "); the first value is kept");
        continue;
      }
      params_.define(name, std::move(v), scope);
    }
    report(b, c, "");
  }
}

void Reader::read_parameter_expressions(const KeywordBlock& b, int scope) {
  kw_ = "*PARAMETER_EXPRESSION";
  for (const auto& l : b.lines) {
    if (l.blank()) continue;
    // The expression may contain commas (min(a,b)): never free format here.
    std::string_view t = l.text;
    const std::string head(trim(t.substr(0, std::min<size_t>(10, t.size()))));
    const std::string_view expr = t.size() > 10 ? trim(t.substr(10)) : std::string_view{};
    if (head.empty()) continue;
    const char type = static_cast<char>(std::toupper(static_cast<unsigned char>(head[0])));
    const std::string name(trim(std::string_view(head).substr(1)));
    if ((type != 'R' && type != 'I') || name.empty()) {
      error(b, l.number, "", "PRMR1 = '" + head + "': expected R or I followed by the name");
      continue;
    }
    ExpressionEvaluator ev(expr, params_, b.scope);
    const auto v = ev.evaluate();
    if (!v) {
      error(b, l.number, name, "EXPRESSION1 = '" + std::string(expr) + "': " + ev.error());
      continue;
    }
    if (!std::isfinite(*v)) {  // 10^400, 1e300*1e300: would reach the model as inf or NaN
      error(b, l.number, name, "EXPRESSION1 = '" + std::string(expr) + "': the value is not a finite number");
      continue;
    }
    if (const ParameterValue* old = params_.find_here(name, scope)) {
      warning(b, l.number, name, "parameter defined again (first at " + old->file + ":" +
                                     std::to_string(old->line) + "); the first value is kept");
      continue;
    }
    ParameterValue pv;
    pv.type = type;
    pv.number = type == 'I' ? std::trunc(*v) : *v;
    pv.file = b.file;
    pv.line = l.number;
    params_.define(name, std::move(pv), scope);
  }
}

// ---------------------------------------------------------------------------------------------
// dispatch

void Reader::dispatch(const KeywordBlock& b) {
  if (b.name == "*PARAMETER" || b.name.rfind("*PARAMETER_", 0) == 0) return;  // read already
  kw_ = b.name;
  // Materials: any *MAT_ keyword is read through the plugin that declares its layout
  // (*MAT_ADD_EROSION is the core's own: it adds criteria to another material).
  if (b.name.rfind("*MAT_", 0) == 0 && b.name.rfind("*MAT_ADD_EROSION", 0) != 0) {
    handler_table().front().fn(*this, b, {});
    return;
  }
  const HandlerEntry* best = nullptr;
  for (const auto& h : handler_table()) {
    if (h.base.empty()) continue;
    if (b.name == h.base ||
        (b.name.size() > h.base.size() && b.name.compare(0, h.base.size(), h.base) == 0 &&
         b.name[h.base.size()] == '_')) {
      if (!best || h.base.size() > best->base.size()) best = &h;
    }
  }
  if (!best) {
    kw_ = b.name;
    unsupported(b, b.line, "", "keyword not implemented by weft (weft check --keywords lists what it reads)");
    return;
  }
  if (best->use == KeywordUse::output) {
    kw_ = b.name;
    d_.warning(loc(b, b.line), "", std::string("ignored: ") + best->what);
    return;
  }
  if (best->use == KeywordUse::refused) {
    kw_ = b.name;
    unsupported(b, b.line, "", std::string("not implemented: ") + best->what);
    return;
  }
  if (best->use == KeywordUse::cosmetic && best->any_option) return;
  Options opts, rejected;
  if (b.name.size() > best->base.size()) {
    std::string rest = b.name.substr(best->base.size() + 1);
    size_t p = 0;
    while (p <= rest.size()) {
      size_t q = rest.find('_', p);
      if (q == std::string::npos) q = rest.size();
      if (q > p) opts.push_back(rest.substr(p, q - p));
      p = q + 1;
    }
  }
  kw_ = best->base;
  for (const auto& o : opts) {
    if (std::find(best->accepted.begin(), best->accepted.end(), o) == best->accepted.end())
      rejected.push_back(o);
    else if (o != "TITLE" && o != "ID")
      kw_ += "_" + o;
  }
  if (!rejected.empty()) {
    std::string s;
    for (const auto& o : rejected) s += "_" + o;
    kw_ = b.name;
    unsupported(b, b.line, "", "option " + s + " not implemented");
    return;
  }
  best->fn(*this, b, opts);
}

bool has(const Options& o, const char* name) {
  return std::find(o.begin(), o.end(), name) != o.end();
}

void Reader::finish() {
  if (table_open_ && !m_.tables.empty()) {
    const Table& t = m_.tables.back();
    d_.error(t.loc, std::to_string(t.id),
             "has " + std::to_string(t.values.size()) + " values but only " + std::to_string(t.curves.size()) +
                 " *DEFINE_CURVE cards follow it (one per value, directly after the table)");
  }
  for (const auto& [kind, n] : unsupported_count_) {
    if (n <= kUnsupportedCap) continue;
    const std::string msg = m_.deck + ": ... and " + std::to_string(n - kUnsupportedCap) + " more " + kind +
                            " not implemented";
    if (opt_.allow_unsupported) d_.warning(msg);
    else d_.error(msg);
  }
  if (d3plot_npltc_ > 0) {
    if (m_.termination.endtim > 0.0)
      m_.output.d3plot_dt = m_.termination.endtim / static_cast<double>(d3plot_npltc_);
  }
  finish_loads(m_, d_);  // coordinate systems, ICID velocities, generated sets
}

// ---------------------------------------------------------------------------------------------
// handlers

void read_material(Reader& r, const KeywordBlock& b, const Options&) {
  std::string name = b.name;
  const bool titled = name.size() > 6 && name.compare(name.size() - 6, 6, "_TITLE") == 0;
  const MaterialFactory* f = r.reg_.material_for_keyword(name);
  if (!f && titled) {
    name = name.substr(0, name.size() - 6);
    f = r.reg_.material_for_keyword(name);
  }
  r.kw_ = name;
  if (!f) {
    r.error(b, b.line, "", "no material plugin reads " + name);
    return;
  }
  const bool has_title = f->keyword.keyword != b.name &&
                         std::find(f->keyword.aliases.begin(), f->keyword.aliases.end(), b.name) ==
                             f->keyword.aliases.end();
  Cursor cur(b);
  MaterialCard mc;
  mc.keyword = name;
  mc.plugin = f->name;
  if (has_title) mc.title = r.title_line(cur);
  std::vector<std::string> pending;
  int first_line = b.line;
  const auto& cards = f->keyword.cards;
  for (size_t k = 0; k < cards.size(); ++k) {
    const DeckLine* l = cur.next();
    if (!l) {
      if (static_cast<int32_t>(k) < f->keyword.required_cards) {
        std::string fields;
        for (const auto& n : cards[k]) if (n != "-") fields += (fields.empty() ? "" : " ") + n;
        pending.push_back("card " + std::to_string(k + 1) + " (" + fields + ") missing");
      }
      break;
    }
    if (k == 0) first_line = l->number;
    std::vector<FieldDef> layout;
    for (const auto& n : cards[k])
      layout.push_back(FieldDef{n.c_str(), n == "MID" ? I : (n == "-" ? A : R), 10});
    FieldCard c = r.card(b, *l, layout);
    for (size_t i = 0; i < layout.size(); ++i) {
      const std::string& n = cards[k][i];
      if (n == "-" || c.blank(i)) continue;
      if (n == "MID") {
        mc.id = c.integer(i, 0);
        continue;
      }
      const double v = c.real(i, 0.0);
      mc.fields.set(n, v);
      mc.field_line[n] = l->number;
    }
    for (auto& e : c.errors()) pending.push_back(e);
    c.errors().clear();
  }
  if (!cur.rest_blank()) {
    const DeckLine* extra = cur.next_nonblank();
    // A card the plugin's layout does not have may hold material data: not read, so refused.
    r.unsupported(b, extra->number, entity_of(mc.id, mc.title),
                  "lines after the last card of " + name + " (plugin " + f->name + ") not implemented");
  }
  mc.loc = SourceLoc{b.file, first_line, name};
  const std::string ent = entity_of(mc.id, mc.title);
  for (const auto& e : pending) r.d_.error(mc.loc, ent, e);
  if (mc.id <= 0) {
    r.d_.error(mc.loc, ent, "MID: an id > 0 is required");
    return;
  }
  if (!r.claim(r.material_at_, mc.id, mc.loc, ent, "material")) return;
  r.m_.materials.push_back(std::move(mc));
}

// Reads consecutive cards of fixed layouts into fields by name (blank fields left out), the
// first field of the first card being the id. Returns the id (0: missing).
int64_t read_named_cards(Reader& r, const KeywordBlock& b, Cursor& cur,
                         std::initializer_list<std::span<const FieldDef>> cards, size_t required,
                         const std::string& title, Params& fields, std::map<std::string, int>& lines,
                         int& first_line) {
  int64_t id = 0;
  size_t k = 0;
  for (auto layout : cards) {
    const DeckLine* l = cur.next();
    if (!l) {
      if (k < required) {
        std::string names;
        for (const auto& f : layout) if (std::string_view(f.name) != "-") names += (names.empty() ? "" : " ") + std::string(f.name);
        r.error(b, b.line, entity_of(id, title), "card " + std::to_string(k + 1) + " (" + names + ") missing");
      }
      break;
    }
    FieldCard c = r.card(b, *l, layout);
    if (k == 0) {
      first_line = l->number;
      id = c.integer(size_t{0}, 0);
    }
    for (size_t i = k == 0 ? 1 : 0; i < c.size(); ++i) {
      if (std::string_view(c.name(i)) == "-" || c.blank(i)) continue;
      fields.set(c.name(i), c.real(i, 0.0));
      lines[c.name(i)] = l->number;
    }
    r.report(b, c, entity_of(id, title));
    ++k;
  }
  return id;
}

void read_eos(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  EosCard ec;
  ec.keyword = r.kw_;
  if (has(o, "TITLE")) ec.title = r.title_line(cur);
  int first = b.line;
  if (ec.keyword == "*EOS_GRUNEISEN")
    ec.id = read_named_cards(r, b, cur, {kEosGruneisen1, kEosGruneisen2}, 1, ec.title, ec.fields, ec.field_line, first);
  else
    ec.id = read_named_cards(r, b, cur, {kEosPoly1, kEosPoly2}, 1, ec.title, ec.fields, ec.field_line, first);
  ec.loc = r.loc(b, first);
  const std::string ent = entity_of(ec.id, ec.title);
  if (!cur.rest_blank())
    r.unsupported(b, cur.next_nonblank()->number, ent, "lines after the last card not implemented");
  if (ec.id <= 0) {
    r.error(b, first, ent, "EOSID: an id > 0 is required");
    return;
  }
  for (const auto& e : r.m_.eos)
    if (e.id == ec.id) {
      r.error(b, first, ent, "EOSID " + std::to_string(ec.id) + " already defined at " + e.loc.str());
      return;
    }
  r.m_.eos.push_back(std::move(ec));
}

void read_add_erosion(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  AddErosion ae;
  const std::string title = has(o, "TITLE") ? r.title_line(cur) : std::string();
  int first = b.line;
  ae.mid = read_named_cards(r, b, cur, {kAddErosion1, kAddErosion2, kAddErosion3, kAddErosion4}, 1,
                            title, ae.fields, ae.field_line, first);
  ae.loc = r.loc(b, first);
  const std::string ent = entity_of(ae.mid, title);
  if (!cur.rest_blank())
    r.unsupported(b, cur.next_nonblank()->number, ent,
                  "cards after card 4 (damage/regularisation options) not implemented");
  if (ae.mid <= 0) {
    r.error(b, first, ent, "MID: an id > 0 is required");
    return;
  }
  for (const auto& e : r.m_.add_erosions)
    if (e.mid == ae.mid) {
      r.error(b, first, ent, "a *MAT_ADD_EROSION for MID " + std::to_string(ae.mid) + " is already at " + e.loc.str());
      return;
    }
  r.m_.add_erosions.push_back(std::move(ae));
}

void read_keyword(Reader&, const KeywordBlock&, const Options&) {}  // the lexer took LONG/I10

void read_title(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  r.m_.title = r.title_line(cur);
}

void read_node(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  grow(r.m_.nodes, b.lines.size());
  while (const DeckLine* l = cur.next_nonblank()) {
    FieldCard c = r.card(b, *l, kNode);
    Node n;
    n.id = c.integer(size_t{0}, 0);
    if (!r.require_id(b, c, "NID", n.id)) continue;
    n.x = {c.real(1, 0.0), c.real(2, 0.0), c.real(3, 0.0)};
    n.tc = static_cast<int>(c.integer(4, 0));
    n.rc = static_cast<int>(c.integer(5, 0));
    const std::string ent = std::to_string(n.id);
    r.report(b, c, ent);
    if (n.tc < 0 || n.tc > 7) r.error(b, l->number, ent, "TC = " + std::to_string(n.tc) + " not in 0..7");
    if (n.rc < 0 || n.rc > 7) r.error(b, l->number, ent, "RC = " + std::to_string(n.rc) + " not in 0..7");
    if (!r.claim(r.node_at_, n.id, b.file, l->number, ent, "node")) continue;
    r.m_.nodes.push_back(n);
  }
}

void read_element_shell(Reader& r, const KeywordBlock& b, const Options& o) {
  const bool thick = has(o, "THICKNESS");
  Cursor cur(b);
  grow(r.m_.shells, thick ? b.lines.size() / 2 : b.lines.size());
  while (const DeckLine* l = cur.next_nonblank()) {
    FieldCard c = r.card(b, *l, kElement8);
    ShellElement e;
    e.id = c.integer(size_t{0}, 0);
    e.pid = c.integer(1, 0);
    e.file = b.file;
    e.line = l->number;
    const bool ok = r.require_id(b, c, "EID", e.id);
    std::array<int64_t, 8> n{};
    for (size_t k = 0; k < 8; ++k) n[k] = c.integer(2 + k, 0);
    const std::string ent = std::to_string(e.id);
    r.report(b, c, ent);
    const bool eight = n[4] || n[5] || n[6] || n[7];
    if (eight) r.error(b, l->number, ent, "N5..N8 given: 8-node shells not implemented");
    for (size_t k = 0; k < 4; ++k) e.n[k] = n[k];
    if (e.n[3] == 0) e.n[3] = e.n[2];  // triangle: LS-DYNA repeats node 3
    if (thick) {
      const DeckLine* t = cur.next();
      if (!t) {
        r.error(b, l->number, ent, "thickness card (THIC1..THIC4 BETA) missing");
      } else {
        FieldCard tc = r.card(b, *t, kShellThickness);
        for (size_t k = 0; k < 4; ++k) e.thickness[k] = tc.real(k, 0.0);
        e.beta = tc.real(4, 0.0);
        r.report(b, tc, ent);
        if (eight) cur.next();  // THIC5..THIC8
      }
    }
    if (!ok || eight) continue;
    if (!r.claim(r.shell_at_, e.id, b.file, l->number, ent, "shell element")) continue;
    r.m_.shells.push_back(e);
  }
}

void read_element_solid(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  // Two layouts; pydyna's rule: a first data line longer than EID+PID is the legacy one-line
  // form. Widths follow the format so that I10 and long decks decide the same way.
  bool legacy = true;
  {
    Cursor probe(b);
    if (const DeckLine* l = probe.next_nonblank()) {
      std::string_view t = l->text;
      if (t.find(',') != std::string_view::npos) {
        legacy = std::count(t.begin(), t.end(), ',') >= 2;
      } else {
        while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
        legacy = static_cast<int>(t.size()) > 2 * field_width(kSolidHead[0], b.format);
      }
    }
  }
  while (const DeckLine* l = cur.next_nonblank()) {
    SolidElement e;
    e.file = b.file;
    e.line = l->number;
    std::array<int64_t, 10> n{};
    std::string ent;
    bool ok = true;
    if (legacy) {
      FieldCard c = r.card(b, *l, kElement8);
      e.id = c.integer(size_t{0}, 0);
      e.pid = c.integer(1, 0);
      ok = r.require_id(b, c, "EID", e.id);
      for (size_t k = 0; k < 8; ++k) n[k] = c.integer(2 + k, 0);
      ent = std::to_string(e.id);
      r.report(b, c, ent);
    } else {
      FieldCard c = r.card(b, *l, kSolidHead);
      e.id = c.integer(size_t{0}, 0);
      e.pid = c.integer(1, 0);
      ok = r.require_id(b, c, "EID", e.id);
      ent = std::to_string(e.id);
      r.report(b, c, ent);
      const DeckLine* l2 = cur.next();
      if (!l2) {
        r.error(b, l->number, ent, "node card (N1..N10) missing");
        continue;
      }
      FieldCard c2 = r.card(b, *l2, kSolidNodes);
      for (size_t k = 0; k < 10; ++k) n[k] = c2.integer(k, 0);
      r.report(b, c2, ent);
    }
    if (n[8] || n[9]) {
      r.error(b, l->number, ent, "N9/N10 given: 10-node tetrahedra not implemented");
      continue;
    }
    for (size_t k = 0; k < 8; ++k) e.n[k] = n[k];
    if (!ok) continue;
    if (!r.claim(r.solid_at_, e.id, b.file, l->number, ent, "solid element")) continue;
    r.m_.solids.push_back(e);
  }
}

// One part: the heading and card 2. Returns false at the end of the block; pid = 0 when the
// part was not taken (an error was reported).
bool read_one_part(Reader& r, const KeywordBlock& b, Cursor& cur, int64_t& pid, int& line,
                   bool contact_card = false) {
  pid = 0;
  const DeckLine* h = cur.next();  // HEADING (A70); may be blank
  Part p;
  p.title = std::string(trim(h->text.substr(0, std::min<size_t>(h->text.size(), 70))));
  const DeckLine* l = cur.next();
  if (!l) {
    r.error(b, h->number, p.title.empty() ? "" : "'" + p.title + "'",
            "card 2 (PID SECID MID EOSID HGID GRAV ADPOPT TMID) missing after the heading");
    return false;
  }
  line = l->number;
  FieldCard c = r.card(b, *l, kPart);
  p.id = c.integer("PID", 0);
  if (!r.require_id(b, c, "PID", p.id)) return true;
  p.secid = c.integer("SECID", 0);
  p.mid = c.integer("MID", 0);
  p.eosid = c.integer("EOSID", 0);
  p.hgid = c.integer("HGID", 0);
  p.loc = r.loc(b, l->number);
  const std::string ent = entity_of(p.id, p.title);
  r.report(b, c, ent);  // EOSID GRAV ADPOPT TMID: refused by the layout
  if (contact_card) {  // *PART_CONTACT: card 3 (FS FD DC VC OPTT SFT SSF CPARM8)
    if (const DeckLine* lc = cur.next()) {
      FieldCard cc = r.card(b, *lc, kPartContact);
      r.report(b, cc, ent);
    }
  }
  if (!r.claim(r.part_at_, p.id, p.loc, ent, "part")) return true;
  pid = p.id;
  r.m_.parts.push_back(std::move(p));
  return true;
}
void read_part(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  int64_t pid = 0;
  int line = 0;
  const bool contact = has(o, "CONTACT");
  while (!cur.rest_blank())
    if (!read_one_part(r, b, cur, pid, line, contact)) break;
}
void skip_id_line(Reader& r, const KeywordBlock& b, Cursor& cur);
int64_t read_id_line(Reader& r, const KeywordBlock& b, Cursor& cur, std::string* heading);
// The rigid-body keywords live in keywords_rigid.cpp; this is the part of the reader they use.
RigidKeywordSink rigid_sink(Reader& r, const KeywordBlock& b, Cursor& cur) {
  return RigidKeywordSink{
      r.m_,
      [&cur]() { return cur.next(); },
      [&cur]() { return cur.rest_blank(); },
      [&r, &b](const DeckLine& l, std::span<const FieldDef> layout) { return r.card(b, l, layout); },
      [&r, &b](FieldCard& c, const std::string& ent) { r.report(b, c, ent); },
      [&r, &b](int line, const std::string& ent, const std::string& t) { r.error(b, line, ent, t); },
      [&r, &b](int line, const std::string& ent, const std::string& t) { r.unsupported(b, line, ent, t); },
      [&r, &b](int line) { const SourceLoc at = r.loc(b, line); return RigidLoc{at.file, at.keyword, at.line}; },
      [&r, &b, &cur]() { skip_id_line(r, b, cur); }};
}
// *PART_INERTIA: each part is the heading and card 2 of *PART, then cards 3-5.
void read_part_inertia(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  RigidKeywordSink s = rigid_sink(r, b, cur);
  while (!cur.rest_blank()) {
    int64_t pid = 0;
    int line = b.line;
    if (!read_one_part(r, b, cur, pid, line)) break;
    read_part_inertia_cards(s, pid, line);
  }
}
void read_nodal_rigid_body(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  RigidKeywordSink s = rigid_sink(r, b, cur);
  read_constrained_nodal_rigid_body(s);
}
void read_extra_nodes_node(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  RigidKeywordSink s = rigid_sink(r, b, cur);
  read_constrained_extra_nodes(s, false);
}
void read_extra_nodes_set(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  RigidKeywordSink s = rigid_sink(r, b, cur);
  read_constrained_extra_nodes(s, true);
}
void read_prescribed_motion_rigid(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  RigidKeywordSink s = rigid_sink(r, b, cur);
  read_prescribed_motion_rigid(s, has(o, "ID"));
}
void read_rigid_bodies(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  RigidKeywordSink s = rigid_sink(r, b, cur);
  read_constrained_rigid_bodies(s);
}

void read_section_shell(Reader& r, const KeywordBlock& b, const Options& o) {
  const bool titled = has(o, "TITLE");
  Cursor cur(b);
  while (!cur.rest_blank()) {
    const std::string title = titled ? r.title_line(cur) : std::string();
    const DeckLine* l = cur.next();
    if (!l) break;
    Section s;
    s.kind = SectionKind::shell;
    s.keyword = "*SECTION_SHELL";
    FieldCard c = r.card(b, *l, kShell1);
    s.id = c.integer("SECID", 0);
    const bool ok = r.require_id(b, c, "SECID", s.id);
    s.loc = r.loc(b, l->number);
    const std::string ent = entity_of(s.id, title);
    int64_t elform = c.integer("ELFORM", 2);
    double shrf = c.real("SHRF", 1.0);
    int64_t nip = c.integer("NIP", 2);
    double propt = c.real("PROPT", 1.0);
    const double qr = c.real("QR", 0.0);
    const int64_t icomp = c.integer("ICOMP", 0);
    const int64_t setyp = c.integer("SETYP", 1);
    r.report(b, c, ent);
    // A zero is how old decks (and LS-PrePost's blank-as-0) write "default" for these.
    if (elform == 0) {
      r.warning(b, l->number, ent, "ELFORM 0 read as 2 (old decks)");
      elform = 2;
    }
    if (shrf == 0.0) shrf = 1.0;
    if (nip == 0) nip = 2;
    if (propt == 0.0) propt = 1.0;
    s.fields.set("ELFORM", static_cast<double>(elform));
    s.fields.set("SHRF", shrf);
    s.fields.set("NIP", static_cast<double>(nip));
    s.fields.set("PROPT", propt);
    s.fields.set("QR", qr);
    s.fields.set("ICOMP", static_cast<double>(icomp));
    s.fields.set("SETYP", static_cast<double>(setyp));
    const DeckLine* l2 = cur.next();
    if (!l2) {
      r.error(b, l->number, ent, "card 2 (T1 T2 T3 T4 NLOC MAREA IDOF EDGSET) missing");
      break;
    }
    FieldCard c2 = r.card(b, *l2, kShell2);
    const double t1 = c2.real("T1", 0.0);
    // T2..T4 left at zero mean a uniform thickness T1, as in LS-DYNA.
    auto tn = [&](const char* n) {
      const double t = c2.real(n, 0.0);
      return t == 0.0 ? t1 : t;
    };
    s.fields.set("T1", t1);
    s.fields.set("T2", tn("T2"));
    s.fields.set("T3", tn("T3"));
    s.fields.set("T4", tn("T4"));
    s.fields.set("NLOC", c2.real("NLOC", 0.0));
    s.fields.set("MAREA", c2.real("MAREA", 0.0));
    s.fields.set("IDOF", c2.real("IDOF", 0.0));
    s.fields.set("EDGSET", static_cast<double>(c2.integer("EDGSET", 0)));
    r.report(b, c2, ent);
    if (icomp == 1) {
      r.error(b, l->number, ent, "ICOMP = 1 (layered composite angles) not implemented");
      for (int64_t k = 0; k < (nip + 7) / 8; ++k) cur.next();  // skip the angle cards B1..B8
    } else if (icomp != 0) {
      r.error(b, l->number, ent, "ICOMP = " + std::to_string(icomp) + " not in {0, 1}");
    }
    if (elform >= 101 && elform <= 105) {
      r.error(b, l->number, ent, "ELFORM = " + std::to_string(elform) + " (user element) not implemented");
      cur.next();  // the user element card
    }
    if (!ok) continue;
    if (!r.claim(r.section_at_, s.id, s.loc, ent, "section")) continue;
    r.m_.sections.push_back(std::move(s));
  }
}

void read_section_solid(Reader& r, const KeywordBlock& b, const Options& o) {
  const bool titled = has(o, "TITLE");
  Cursor cur(b);
  while (!cur.rest_blank()) {
    const std::string title = titled ? r.title_line(cur) : std::string();
    const DeckLine* l = cur.next();
    if (!l) break;
    Section s;
    s.kind = SectionKind::solid;
    s.keyword = "*SECTION_SOLID";
    FieldCard c = r.card(b, *l, kSolid1);
    s.id = c.integer("SECID", 0);
    const bool ok = r.require_id(b, c, "SECID", s.id);
    s.loc = r.loc(b, l->number);
    const std::string ent = entity_of(s.id, title);
    int64_t elform = c.integer("ELFORM", 1);
    const int64_t aet = c.integer("AET", 0);
    r.report(b, c, ent);
    if (elform == 0) {
      // The 1997 LSTC projectile example writes 0 and means the constant-stress hexahedron.
      r.warning(b, l->number, ent, "ELFORM 0 read as 1 (old decks)");
      elform = 1;
    }
    s.fields.set("ELFORM", static_cast<double>(elform));
    s.fields.set("AET", static_cast<double>(aet));
    if (elform >= 101 && elform <= 105) {
      r.error(b, l->number, ent, "ELFORM = " + std::to_string(elform) + " (user element) not implemented");
      cur.next();  // NIP NXDOF IHGF ... card
    }
    if (!ok) continue;
    if (!r.claim(r.section_at_, s.id, s.loc, ent, "section")) continue;
    r.m_.sections.push_back(std::move(s));
  }
}

void read_hourglass(Reader& r, const KeywordBlock& b, const Options& o) {
  const bool titled = has(o, "TITLE");
  Cursor cur(b);
  while (!cur.rest_blank()) {
    const std::string title = titled ? r.title_line(cur) : std::string();
    const DeckLine* l = cur.next();
    if (!l) break;
    FieldCard c = r.card(b, *l, kHourglass);
    Hourglass h;
    h.id = c.integer("HGID", 0);
    if (!r.require_id(b, c, "HGID", h.id)) continue;
    h.loc = r.loc(b, l->number);
    for (size_t i = 1; i < c.size(); ++i)
      if (!c.blank(i)) h.fields.set(c.name(i), c.real(i, 0.0));
    const std::string ent = entity_of(h.id, title);
    r.report(b, c, ent);
    if (!r.claim(r.hourglass_at_, h.id, h.loc, ent, "hourglass")) continue;
    r.m_.hourglasses.push_back(std::move(h));
  }
}

// Reads card 1 of a set (after the optional title); returns the id, 0 on error.
int64_t read_set_head(Reader& r, const KeywordBlock& b, Cursor& cur, const Options& o,
                      std::string& ent, SourceLoc& at) {
  const std::string title = has(o, "TITLE") ? r.title_line(cur) : std::string();
  const DeckLine* l = cur.next();
  if (!l) {
    r.error(b, b.line, "", "card 1 (SID DA1 DA2 DA3 DA4 SOLVER) missing");
    return 0;
  }
  FieldCard c = r.card(b, *l, kSetHead);
  const int64_t sid = c.integer("SID", 0);
  if (!r.require_id(b, c, "SID", sid)) return 0;
  ent = entity_of(sid, title);
  at = r.loc(b, l->number);
  const std::string solver = upper(c.text("SOLVER"));
  r.report(b, c, ent);
  if (!solver.empty() && solver != "MECH")
    r.error(b, l->number, ent, "SOLVER = " + solver + " not implemented (MECH is)");
  return sid;
}

void read_set_ids(Reader& r, const KeywordBlock& b, Cursor& cur, const std::string& ent,
                  std::vector<int64_t>& out) {
  while (const DeckLine* l = cur.next_nonblank()) {
    FieldCard c = r.card(b, *l, kIds8);
    for (size_t k = 0; k < 8; ++k) {
      const int64_t id = c.integer(k, 0);
      if (id > 0) out.push_back(id);
      else if (id < 0) r.error(b, l->number, ent, std::string("ID") + std::to_string(k + 1) + " = " +
                                                     std::to_string(id) + ": ids are > 0");
    }
    r.report(b, c, ent);
  }
}

void read_set_node(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  NodeSet s;
  std::string ent;
  s.id = read_set_head(r, b, cur, o, ent, s.loc);
  if (!s.id) return;
  read_set_ids(r, b, cur, ent, s.nodes);
  if (!r.claim(r.node_set_at_, s.id, s.loc, ent, "node set")) return;
  r.m_.node_sets.push_back(std::move(s));
}

void read_set_part(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  PartSet s;
  std::string ent;
  s.id = read_set_head(r, b, cur, o, ent, s.loc);
  if (!s.id) return;
  read_set_ids(r, b, cur, ent, s.parts);
  if (!r.claim(r.part_set_at_, s.id, s.loc, ent, "part set")) return;
  r.m_.part_sets.push_back(std::move(s));
}

void read_set_segment(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  SegmentSet s;
  std::string ent;
  s.id = read_set_head(r, b, cur, o, ent, s.loc);
  if (!s.id) return;
  while (const DeckLine* l = cur.next_nonblank()) {
    FieldCard c = r.card(b, *l, kSegment);
    std::array<int64_t, 4> seg{};
    for (size_t k = 0; k < 4; ++k) seg[k] = c.integer(k, 0);
    if (seg[3] == 0) seg[3] = seg[2];  // triangular segment
    r.report(b, c, ent);
    s.segments.push_back(seg);
  }
  if (!r.claim(r.segment_set_at_, s.id, s.loc, ent, "segment set")) return;
  r.m_.segment_sets.push_back(std::move(s));
}


// The _ID option of boundary conditions and walls: ID[i10] HEADING[a70] before each card.
// The heading is free text (commas included), so only the id is cut as a field.
// read_id_line gives the id (0 when blank) and the heading (trimmed; what follows the first
// comma, or columns 11-80 of a fixed-format line).
int64_t read_id_line(Reader& r, const KeywordBlock& b, Cursor& cur, std::string* heading) {
  const DeckLine* l = cur.next();
  if (!l) return 0;
  const size_t comma = l->text.find(',');
  const size_t w = static_cast<size_t>(field_width(kIdLine[0], b.format));
  const DeckLine id{comma == std::string_view::npos
                        ? l->text.substr(0, std::min<size_t>(l->text.size(), w))
                        : l->text.substr(0, comma),
                    l->number};
  FieldCard c = r.card(b, id, std::span<const FieldDef>(kIdLine, 1));
  const int64_t v = c.integer(size_t{0}, 0);
  r.report(b, c, "");
  if (heading) {
    const size_t from = comma == std::string_view::npos ? std::min(l->text.size(), w) : comma + 1;
    std::string h(l->text.substr(from));
    const size_t a = h.find_first_not_of(" \t\r"), e = h.find_last_not_of(" \t\r");
    *heading = a == std::string::npos ? std::string() : h.substr(a, e - a + 1);
  }
  return v;
}

void skip_id_line(Reader& r, const KeywordBlock& b, Cursor& cur) { (void)read_id_line(r, b, cur, nullptr); }

void read_boundary_spc(Reader& r, const KeywordBlock& b, const Options& o) {
  const bool set = has(o, "SET"), node = has(o, "NODE");
  if (set == node) {
    r.error(b, b.line, "", "needs exactly one of _SET and _NODE");
    return;
  }
  Cursor cur(b);
  while (!cur.rest_blank()) {
    if (has(o, "ID")) skip_id_line(r, b, cur);
    const DeckLine* l = cur.next();
    if (!l) break;
    FieldCard c = r.card(b, *l, kSpc);
    Spc s;
    s.is_set = set;
    s.target = c.integer(size_t{0}, 0);
    s.cid = c.integer("CID", 0);
    s.loc = r.loc(b, l->number);
    const std::string ent = std::to_string(s.target);
    for (size_t k = 0; k < 6; ++k) s.dof[k] = static_cast<int>(c.integer(2 + k, 0));
    r.report(b, c, ent);
    if (s.target <= 0)
      r.error(b, l->number, ent, std::string(set ? "NSID" : "NID") + " = " + Reader::written(c, set ? "NSID" : "NSID") +
                                     ": an id > 0 is required");
    for (size_t k = 0; k < 6; ++k)
      if (s.dof[k] != 0 && s.dof[k] != 1)
        r.error(b, l->number, ent, std::string(c.name(2 + k)) + " = " + std::to_string(s.dof[k]) + " not in {0, 1}");
    r.m_.spcs.push_back(s);
  }
}

void read_prescribed_motion(Reader& r, const KeywordBlock& b, const Options& o) {
  const bool set = has(o, "SET"), node = has(o, "NODE");
  if (set == node) {
    r.error(b, b.line, "", "needs exactly one of _SET and _NODE (a rigid body: *BOUNDARY_PRESCRIBED_MOTION_RIGID)");
    return;
  }
  Cursor cur(b);
  while (!cur.rest_blank()) {
    if (has(o, "ID")) skip_id_line(r, b, cur);
    const DeckLine* l = cur.next();
    if (!l) break;
    FieldCard c = r.card(b, *l, kMotion);
    PrescribedMotion pm;
    pm.is_set = set;
    pm.target = c.integer(size_t{0}, 0);
    pm.dof = static_cast<int>(c.integer("DOF", 0));
    pm.vad = static_cast<int>(c.integer("VAD", 0));
    pm.lcid = c.integer("LCID", 0);
    pm.sf = c.real("SF", 1.0);
    pm.vid = c.integer("VID", 0);
    pm.death = c.real("DEATH", 1e28);
    pm.birth = c.real("BIRTH", 0.0);
    if (pm.death == 0.0) pm.death = 1e28;  // manual: 0 means "never removed"
    pm.loc = r.loc(b, l->number);
    const std::string ent = std::to_string(pm.target);
    r.report(b, c, ent);
    if (pm.target <= 0)
      r.error(b, l->number, ent, std::string(set ? "NSID" : "NID") + " = " + ent + ": an id > 0 is required");
    if (pm.dof < 1 || pm.dof > 3)
      r.error(b, l->number, ent, "DOF = " + std::to_string(pm.dof) +
                                     " not implemented (1 x, 2 y, 3 z translations are)");
    if (pm.vad == 1)
      r.error(b, l->number, ent, "VAD = 1 (acceleration) not implemented (0 velocity, 2 displacement are)");
    else if (pm.vad != 0 && pm.vad != 2)
      r.error(b, l->number, ent, "VAD = " + std::to_string(pm.vad) +
                                     " not implemented (0 velocity, 2 displacement are)");
    if (pm.lcid <= 0)
      r.error(b, l->number, ent, "LCID = " + std::string(c.blank("LCID") ? "blank" : std::string(c.raw(c.index("LCID")))) +
                                     ": a *DEFINE_CURVE id is required");
    r.m_.motions.push_back(pm);
  }
}

void read_define_curve(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  const std::string title = has(o, "TITLE") ? r.title_line(cur) : std::string();
  const DeckLine* l = cur.next();
  if (!l) {
    r.error(b, b.line, "", "card 1 (LCID SIDR SFA SFO OFFA OFFO DATTYP) missing");
    return;
  }
  FieldCard c = r.card(b, *l, kCurve1);
  Curve cv;
  cv.id = c.integer("LCID", 0);
  if (!r.require_id(b, c, "LCID", cv.id)) return;
  cv.loc = r.loc(b, l->number);
  const std::string ent = entity_of(cv.id, title);
  const int64_t sidr = c.integer("SIDR", 0);
  cv.sfa = c.real("SFA", 1.0);
  cv.sfo = c.real("SFO", 1.0);
  cv.offa = c.real("OFFA", 0.0);
  cv.offo = c.real("OFFO", 0.0);
  if (cv.sfa == 0.0) cv.sfa = 1.0;  // manual: 0 means the default 1
  if (cv.sfo == 0.0) cv.sfo = 1.0;
  r.report(b, c, ent);
  if (sidr == 1) r.error(b, l->number, ent, "SIDR = 1 (dynamic relaxation only) not implemented");
  else if (sidr != 0 && sidr != 2) r.error(b, l->number, ent, "SIDR = " + std::to_string(sidr) + " not in {0, 1, 2}");
  while (const DeckLine* p = cur.next_nonblank()) {
    FieldCard pc = r.card(b, *p, kCurvePoint);
    const double a = pc.real(size_t{0}, 0.0), y = pc.real(1, 0.0);
    const bool bad = !pc.errors().empty();
    r.report(b, pc, ent);
    if (bad) continue;
    if (!cv.points.empty() && a <= cv.points.back().first)
      r.error(b, p->number, ent, "A1 = " + num(a) + " does not increase (previous point " +
                                     num(cv.points.back().first) + ")");
    cv.points.emplace_back(a, y);
  }
  if (cv.points.empty()) r.error(b, l->number, ent, "no points");
  if (!r.claim(r.curve_at_, cv.id, cv.loc, ent, "curve")) return;
  // The curves of a *DEFINE_TABLE follow it directly, one per value, in order.
  if (r.table_open_ && !r.m_.tables.empty()) {
    Table& t = r.m_.tables.back();
    t.curves.push_back(cv.id);
    if (t.curves.size() == t.values.size()) r.table_open_ = false;
  }
  r.m_.curves.push_back(std::move(cv));
}

void read_define_table(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  const std::string title = has(o, "TITLE") ? r.title_line(cur) : std::string();
  const DeckLine* l = cur.next();
  if (!l) {
    r.error(b, b.line, "", "card 1 (TBID SFA OFFA) missing");
    return;
  }
  FieldCard c = r.card(b, *l, kTable1);
  Table t;
  t.id = c.integer("TBID", 0);
  if (!r.require_id(b, c, "TBID", t.id)) return;
  t.sfa = c.real("SFA", 1.0);
  if (t.sfa == 0.0) t.sfa = 1.0;
  t.offa = c.real("OFFA", 0.0);
  t.loc = r.loc(b, l->number);
  const std::string ent = entity_of(t.id, title);
  r.report(b, c, ent);
  while (const DeckLine* p = cur.next_nonblank()) {
    FieldCard vc = r.card(b, *p, kTableValue);
    const double v = vc.real(size_t{0}, 0.0);
    const bool bad = !vc.errors().empty();
    r.report(b, vc, ent);
    if (bad) continue;
    if (!t.values.empty() && v <= t.values.back())
      r.error(b, p->number, ent, "VALUE = " + num(v) + " does not increase (previous " + num(t.values.back()) + ")");
    t.values.push_back(v);
  }
  if (t.values.empty()) {
    r.error(b, l->number, ent, "no values");
    return;
  }
  if (r.table_open_) {
    const Table& prev = r.m_.tables.back();
    r.error(b, l->number, ent, "*DEFINE_TABLE " + std::to_string(prev.id) + " (" + prev.loc.str() + ") still expects " +
                                   std::to_string(prev.values.size() - prev.curves.size()) +
                                   " *DEFINE_CURVE cards: the curves of a table follow it directly");
  }
  for (const auto& other : r.m_.tables)
    if (other.id == t.id) {
      r.error(b, l->number, ent, "TBID " + std::to_string(t.id) + " already defined at " + other.loc.str());
      return;
    }
  for (const auto& cv : r.m_.curves)
    if (cv.id == t.id) {
      r.error(b, l->number, ent, "TBID " + std::to_string(t.id) + " is also *DEFINE_CURVE at " + cv.loc.str());
      return;
    }
  r.table_open_ = true;
  r.m_.tables.push_back(std::move(t));
}

void read_initial_velocity(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  while (!cur.rest_blank()) {
    const DeckLine* l = cur.next();
    FieldCard c = r.card(b, *l, kInitVel1);
    InitialVelocity iv;
    iv.id = c.integer("NSID", 0);
    iv.target = iv.id == 0 ? InitialVelocity::Target::all_nodes : InitialVelocity::Target::node_set;
    const int64_t nsidex = c.integer("NSIDEX", 0);
    iv.loc = r.loc(b, l->number);
    const std::string ent = std::to_string(iv.id);
    r.report(b, c, ent);  // NSIDEX BOXID IRIGID ICID: refused by the layout
    const DeckLine* l2 = cur.next();
    if (!l2) {
      r.error(b, l->number, ent, "card 2 (VX VY VZ VXR VYR VZR) missing");
      break;
    }
    FieldCard c2 = r.card(b, *l2, kInitVel2);
    iv.v = {c2.real("VX", 0.0), c2.real("VY", 0.0), c2.real("VZ", 0.0)};
    r.report(b, c2, ent);  // VXR VYR VZR: refused by the layout
    if (nsidex != 0) cur.next();  // card 3: velocities of the excluded nodes
    r.m_.initial_velocities.push_back(iv);
  }
}

void read_velocity_generation(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  while (!cur.rest_blank()) {
    const DeckLine* l = cur.next();
    FieldCard c = r.card(b, *l, kVelGen1);
    InitialVelocity iv;
    iv.id = c.integer("ID", 0);
    const int64_t styp = c.integer("STYP", 1);
    iv.omega = c.real("OMEGA", 0.0);
    iv.v = {c.real("VX", 0.0), c.real("VY", 0.0), c.real("VZ", 0.0)};
    const int64_t icid = c.integer("ICID", 0);
    iv.loc = r.loc(b, l->number);
    const std::string ent = std::to_string(iv.id);
    r.report(b, c, ent);
    if (icid > 0) r.m_.loads.velocity_cid.emplace_back(r.m_.initial_velocities.size(), icid);
    // ID 0: STYP is ignored and every node gets the velocity (manual).
    if (iv.id == 0) iv.target = InitialVelocity::Target::all_nodes;
    else if (styp == 1) iv.target = InitialVelocity::Target::part_set;
    else if (styp == 2) iv.target = InitialVelocity::Target::part;
    else if (styp == 3) iv.target = InitialVelocity::Target::node_set;
    else r.error(b, l->number, ent, "STYP = " + std::to_string(styp) + " not in {1, 2, 3}");
    const DeckLine* l2 = cur.next();
    if (!l2) {
      r.error(b, l->number, ent, "card 2 (XC YC ZC NX NY NZ PHASE IRIGID) missing");
      break;
    }
    FieldCard c2 = r.card(b, *l2, kVelGen2);
    iv.center = {c2.real("XC", 0.0), c2.real("YC", 0.0), c2.real("ZC", 0.0)};
    iv.axis = {c2.real("NX", 0.0), c2.real("NY", 0.0), c2.real("NZ", 0.0)};
    r.report(b, c2, ent);  // PHASE IRIGID: refused by the layout
    r.m_.initial_velocities.push_back(iv);
  }
}

void read_initial_stress_shell(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  while (const DeckLine* l = cur.next_nonblank()) {
    FieldCard c = r.card(b, *l, kStressShellHead);
    InitialStressShell s;
    s.eid = c.integer("EID", 0);
    const int64_t nplane = std::max<int64_t>(1, c.integer("NPLANE", 1));
    const int64_t nthick = std::max<int64_t>(1, c.integer("NTHICK", 1));
    const int64_t nhisv = c.integer("NHISV", 0), ntensr = c.integer("NTENSR", 0),
                  large = c.integer("LARGE", 0), nthint = c.integer("NTHINT", 0),
                  nthhsv = c.integer("NTHHSV", 0);
    s.loc = r.loc(b, l->number);
    const std::string ent = std::to_string(s.eid);
    r.report(b, c, ent);
    const bool ok = s.eid > 0 && nhisv >= 0 && ntensr == 0 && nthint == 0 && nthhsv == 0 &&
                    (large == 0 || large == 1);
    if (s.eid <= 0) r.error(b, l->number, ent, "EID: an id > 0 is required");
    if (large != 0 && large != 1) r.error(b, l->number, ent, "LARGE = " + std::to_string(large) + " not in {0, 1}");
    if (nhisv < 0) r.error(b, l->number, ent, "NHISV = " + std::to_string(nhisv) + " < 0");
    if (!ok) {
      // Without a trusted header the point cards cannot be counted: skip to the next keyword.
      break;
    }
    const int64_t npoints = nplane * nthick;
    bool complete = true;
    std::array<double, 6> sum{};
    double eps_sum = 0.0;
    for (int64_t p = 0; p < npoints && complete; ++p) {
      std::vector<double> hist;
      double vals[8] = {};  // T SIGXX..SIGZX EPS
      auto need = [&](const char* what) -> const DeckLine* {
        const DeckLine* x = cur.next();
        if (!x) {
          r.error(b, l->number, ent, std::string(what) + " card of point " + std::to_string(p + 1) +
                                         " of " + std::to_string(npoints) + " missing");
          complete = false;
        }
        return x;
      };
      // LARGE=1 widths: 16 or 20 columns, found from the line length (sources disagree).
      auto wide = [](const DeckLine& x, int nvals) {
        std::string_view t = x.text;
        while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
        return static_cast<int>(t.size()) > 16 * nvals;
      };
      if (large == 0) {
        const DeckLine* x = need("stress");
        if (!x) break;
        FieldCard pc = r.card(b, *x, kStressPoint);
        for (size_t k = 0; k < 8; ++k) vals[k] = pc.real(k, 0.0);
        r.report(b, pc, ent);
        while (static_cast<int64_t>(hist.size()) < nhisv) {
          const DeckLine* h = need("history");
          if (!h) break;
          FieldCard hc = r.card(b, *h, kHistory8);
          for (size_t k = 0; k < 8 && static_cast<int64_t>(hist.size()) < nhisv; ++k)
            hist.push_back(hc.real(k, 0.0));
          r.report(b, hc, ent);
        }
      } else {
        const DeckLine* xa = need("stress");
        if (!xa) break;
        FieldCard ca = r.card(b, *xa, wide(*xa, 5) ? std::span<const FieldDef>(kLargeA20)
                                                   : std::span<const FieldDef>(kLargeA16));
        for (size_t k = 0; k < 5; ++k) vals[k] = ca.real(k, 0.0);
        r.report(b, ca, ent);
        const DeckLine* xb = need("stress");
        if (!xb) break;
        FieldCard cb = r.card(b, *xb, wide(*xb, 3) ? std::span<const FieldDef>(kLargeB20)
                                                   : std::span<const FieldDef>(kLargeB16));
        for (size_t k = 0; k < 3; ++k) vals[5 + k] = cb.real(k, 0.0);
        r.report(b, cb, ent);
        while (static_cast<int64_t>(hist.size()) < nhisv) {
          const DeckLine* h = need("history");
          if (!h) break;
          const int left = static_cast<int>(std::min<int64_t>(5, nhisv - static_cast<int64_t>(hist.size())));
          FieldCard hc = r.card(b, *h, wide(*h, left) ? std::span<const FieldDef>(kLargeH20)
                                                      : std::span<const FieldDef>(kLargeH16));
          for (int k = 0; k < left; ++k) hist.push_back(hc.real(static_cast<size_t>(k), 0.0));
          r.report(b, hc, ent);
        }
      }
      for (size_t k = 0; k < 6; ++k) sum[k] += vals[1 + k];
      eps_sum += vals[7];
      if (p == 0) s.history = std::move(hist);
    }
    if (!complete) break;
    for (size_t k = 0; k < 6; ++k) s.sigma[k] = sum[k] / static_cast<double>(npoints);
    s.eps_p = eps_sum / static_cast<double>(npoints);
    r.m_.initial_stress_shell.push_back(std::move(s));
  }
}

void read_rigidwall_planar(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  while (!cur.rest_blank()) {
    RigidWallPlanar w;
    int id_line = 0;
    if (has(o, "ID")) {
      id_line = cur.done() ? b.line : b.lines[cur.i].number;
      w.id = read_id_line(r, b, cur, &w.heading);
      if (w.id <= 0) r.error(b, id_line, "", "ID = " + std::to_string(w.id) + ": a wall id > 0 is required with _ID");
    }
    const DeckLine* l = cur.next();
    if (!l) {
      // Only an _ID line left: a wall that was named and not given is an error, not nothing.
      if (has(o, "ID"))
        r.error(b, id_line, std::to_string(w.id),
                "the ID line of wall " + std::to_string(w.id) + " is not followed by its cards 1 and 2 (NSID ..., XT ...)");
      break;
    }
    FieldCard c = r.card(b, *l, kWall1);
    w.nsid = c.integer("NSID", 0);
    w.nsidex = c.integer("NSIDEX", 0);
    w.boxid = static_cast<int>(c.integer("BOXID", 0));
    const double death = c.real("DEATH", 0.0);
    w.loc = r.loc(b, l->number);
    const std::string ent = std::to_string(w.id > 0 ? w.id : w.nsid);
    r.report(b, c, ent);  // BOXID OFFSET BIRTH: refused by the layout
    if (death != 0.0 && death < 1e20)
      r.unsupported(b, l->number, ent, "DEATH = " + Reader::written(c, "DEATH") + " not implemented (the wall stays)");
    const DeckLine* l2 = cur.next();
    if (!l2) {
      r.error(b, l->number, ent, "card 2 (XT YT ZT XH YH ZH FRIC WVEL) missing");
      break;
    }
    FieldCard c2 = r.card(b, *l2, kWall2);
    w.tail = {c2.real("XT", 0.0), c2.real("YT", 0.0), c2.real("ZT", 0.0)};
    w.head = {c2.real("XH", 0.0), c2.real("YH", 0.0), c2.real("ZH", 0.0)};
    w.fric = c2.real("FRIC", 0.0);
    w.wvel = c2.real("WVEL", 0.0);
    r.report(b, c2, ent);
    if (w.fric < 0.0 || w.fric > 1.0)
      r.error(b, l2->number, ent, "FRIC = " + num(w.fric) + " not implemented (0..1 is; 2, 3 weld)");
    if (w.tail == w.head)
      r.error(b, l2->number, ent, "XH YH ZH equal XT YT ZT: the wall normal is undefined");
    r.m_.rigid_walls.push_back(w);
  }
}

// A card all of whose fields are refused: the layout's policy says it (Reader::report).
void reject_nonzero(Reader& r, const KeywordBlock& b, const DeckLine& l,
                    std::span<const FieldDef> layout) {
  FieldCard c = r.card(b, l, layout);
  r.report(b, c, "");
}

void read_control_timestep(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kTimestep1);
    auto& t = r.m_.timestep;
    t.dtinit = c.real("DTINIT", 0.0);
    t.tssfac = c.real("TSSFAC", 0.9);
    if (t.tssfac == 0.0) t.tssfac = 0.9;  // manual: 0 means the default
    t.isdo = static_cast<int>(c.integer("ISDO", 0));
    t.tslimt = c.real("TSLIMT", 0.0);
    t.dt2ms = c.real("DT2MS", 0.0);
    t.lctm = c.integer("LCTM", 0);
    t.erode = static_cast<int>(c.integer("ERODE", 0));
    t.ms1st = static_cast<int>(c.integer("MS1ST", 0));
    t.loc = r.loc(b, l->number);
    r.report(b, c, "");  // ISDO TSLIMT MS1ST: refused by the layout
    // A negative factor used to run at its absolute value.
    if (t.tssfac < 0.0 || !std::isfinite(t.tssfac))
      r.error(b, l->number, "", "TSSFAC = " + Reader::written(c, "TSSFAC") + " must be > 0 (the step is TSSFAC x the element step)");
    else if (t.tssfac > 1.0)
      r.warning(b, l->number, "", "TSSFAC = " + Reader::written(c, "TSSFAC") +
                                      " > 1: the step is above the elements' stable step estimate");
    if (t.dtinit < 0.0)
      r.error(b, l->number, "", "DTINIT = " + Reader::written(c, "DTINIT") + " must be >= 0");
  }
  if (const DeckLine* l = cur.next()) reject_nonzero(r, b, *l, kTimestep2);
  if (const DeckLine* l = cur.next()) reject_nonzero(r, b, *l, kTimestep3);
}

void read_control_termination(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kTermination);
    auto& t = r.m_.termination;
    t.endtim = c.real("ENDTIM", 0.0);
    t.endcyc = c.integer("ENDCYC", 0);
    t.dtmin = c.real("DTMIN", 0.0);
    t.endeng = c.real("ENDENG", 0.0);
    t.endmas = c.real("ENDMAS", 1e8);
    t.loc = r.loc(b, l->number);
    r.report(b, c, "");  // NOSOL: refused by the layout
    // ENDCYC -5 used to be ignored silently.
    if (t.endcyc < 0)
      r.error(b, l->number, "", "ENDCYC = " + Reader::written(c, "ENDCYC") + " must be >= 0 (0: no cycle limit)");
    if (t.endtim < 0.0 || !std::isfinite(t.endtim))
      r.error(b, l->number, "", "ENDTIM = " + Reader::written(c, "ENDTIM") + " must be >= 0");
    if (t.dtmin < 0.0)
      r.error(b, l->number, "", "DTMIN = " + Reader::written(c, "DTMIN") + " must be >= 0");
    if (t.endmas == 0.0) t.endmas = 1e8;  // blank reads as 0 in LS-DYNA: the default
  }
}

// PSFAIL is what weft uses; the tetrahedron and cohesive fields have nothing to act on here
// (weft has neither element) and ESORT (sorting degenerate hexahedra into tetrahedra) is refused.
void read_control_solid(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kControlSolid);
    r.m_.control_solid.psfail = c.integer("PSFAIL", 0);
    r.m_.control_solid.loc = r.loc(b, l->number);
    r.report(b, c, "");  // ESORT FMATRX: refused by the layout
  }
}

void read_control_shell(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  const DeckLine* l = cur.next();
  if (!l) return;
  FieldCard c1 = r.card(b, *l, kControlShell1);
  const int64_t istupd = c1.integer("ISTUPD", 0);
  r.report(b, c1, "");
  // 2 and 3 add LS-DYNA's 8-node thick shells to 0 and 1; weft has none. 4 (elastic strains
  // left out of the update) is not implemented.
  if (istupd < 0 || istupd > 3)
    r.error(b, l->number, "", "ISTUPD = " + std::to_string(istupd) + " not implemented (0, 2: thickness constant; 1, 3: changed by the membrane strain)");
  r.m_.control_shell_istupd = static_cast<int>(istupd);
  const DeckLine* l2 = cur.next();
  if (!l2) return;
  FieldCard c2 = r.card(b, *l2, kControlShell2);
  const int64_t intgrd = c2.integer("INTGRD", 0);
  r.report(b, c2, "");
  if (intgrd != 0 && intgrd != 1)
    r.error(b, l2->number, "", "INTGRD = " + std::to_string(intgrd) + " not in {0, 1}");
  r.m_.control_shell_intgrd = static_cast<int>(intgrd);
  // Cards 3-5 (failure, drilling, ...): not read; anything non-zero is refused.
  for (int k = 3; const DeckLine* lk = cur.next(); ++k) {
    FieldCard c = r.card(b, *lk, kEightFields);
    c.policy_done = true;
    for (size_t i = 0; i < c.size(); ++i)
      if (!c.blank(i) && c.real(i, 0.0) != 0.0) {
        r.unsupported(b, lk->number, "", "field " + std::to_string(i + 1) + " = " + std::string(c.raw(i)) +
                                             " of card " + std::to_string(k) + " not implemented");
        break;
      }
  }
}

void read_control_hourglass(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kControlHourglass);
    int64_t ihq = c.integer("IHQ", 1);
    double qh = c.real("QH", 0.1);
    r.report(b, c, "");
    r.m_.control_hourglass_ihq = static_cast<int>(ihq == 0 ? 1 : ihq);  // 0 = default (1)
    r.m_.control_hourglass_qh = qh == 0.0 ? 0.1 : qh;
  }
}

void read_d3plot(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kD3plot);
    r.m_.output.d3plot_dt = c.real("DT", 0.0);
    r.d3plot_npltc_ = c.integer("NPLTC", 0);
    r.report(b, c, "");  // LCDT refused, PSETID BEAM output only: the layout
  }
  // card 2 (IOOPT RATE CUTOFF WINDOW TYPE PSET) only concerns LS-DYNA's binary file
}

void read_ascii_output(Reader& r, const KeywordBlock& b, double& dt) {
  Cursor cur(b);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kAsciiOut);
    dt = c.real("DT", 0.0);
    r.report(b, c, "");  // LCUR refused; BINARY IOOPT OPTION1/2: the layout

  }
}

// *DATABASE_HISTORY_..._ID: one ID HEADING line per entry (the heading names the entry in
// LS-DYNA's own files; weft's CSVs are keyed by id, so it is read and not used).
void read_history_id_lines(Reader& r, const KeywordBlock& b, Cursor& cur, std::vector<int64_t>& out) {
  while (const DeckLine* l = cur.next_nonblank()) {
    // The heading is free text (commas allowed): only the id is cut as a field, up to the
    // first comma where that comma ends the id's columns.
    const size_t w = static_cast<size_t>(field_width(kIdLine[0], b.format));
    size_t comma = l->text.find(',');
    if (comma != std::string_view::npos && comma > w) comma = std::string_view::npos;
    const DeckLine id_line{comma == std::string_view::npos ? l->text.substr(0, std::min(l->text.size(), w))
                                                           : l->text.substr(0, comma),
                           l->number};
    FieldCard c = r.card(b, id_line, std::span<const FieldDef>(kIdLine, 1));
    const int64_t id = c.integer("ID", 0);
    if (id > 0) out.push_back(id);
    else r.error(b, l->number, "", "ID = " + Reader::written(c, "ID") + ": an id > 0 is required");
    r.report(b, c, "");
  }
}

void read_history_node(Reader& r, const KeywordBlock& b, const Options& o) {
  Cursor cur(b);
  if (r.m_.output.history_loc.line == 0) r.m_.output.history_loc = r.loc(b, b.line);
  auto& out = has(o, "SET") ? r.m_.output.history_node_sets : r.m_.output.history_nodes;
  if (has(o, "ID")) read_history_id_lines(r, b, cur, out);
  else read_set_ids(r, b, cur, "", out);
}

// *DATABASE_HISTORY_SOLID / _SHELL (_SET, _ID): the elements of elout.csv.
void read_history_element(Reader& r, const KeywordBlock& b, const Options& o, bool shell) {
  Cursor cur(b);
  auto& h = r.m_.output;
  if (h.history_element_loc.line == 0) h.history_element_loc = r.loc(b, b.line);
  auto& out = has(o, "SET") ? (shell ? h.history_shell_sets : h.history_solid_sets)
                            : (shell ? h.history_shells : h.history_solids);
  if (has(o, "ID")) read_history_id_lines(r, b, cur, out);
  else read_set_ids(r, b, cur, "", out);
}
void read_history_solid(Reader& r, const KeywordBlock& b, const Options& o) { read_history_element(r, b, o, false); }
void read_history_shell(Reader& r, const KeywordBlock& b, const Options& o) { read_history_element(r, b, o, true); }

// ---------------------------------------------------------------------------------------------
// contact, tie-break, body load

// Stores the non-blank fields of a contact card by name; integer columns go through integer()
// so that "1.5" in SURFATYP is reported rather than truncated.
void take_contact_fields(ContactDef& cd, FieldCard& c, std::span<const FieldDef> layout) {
  for (size_t i = 0; i < c.size() && i < layout.size(); ++i) {
    if (std::string_view(layout[i].name) == "-" || c.blank(i)) continue;
    const double v = layout[i].kind == I ? static_cast<double>(c.integer(i, 0)) : c.real(i, 0.0);
    // LS-DYNA reads a blank as 0, so 0 is its default wherever the default is not 0.
    if (v == 0.0 && layout[i].deflt != 0.0 && !layout[i].zero_own) continue;
    cd.fields.set(layout[i].name, v);
    cd.field_line[layout[i].name] = c.line();
  }
}

// Optional contact cards B-F: weft implements none of their features, so any value other than
// LS-DYNA's default is an error rather than a silently different model. IGAP's default is 1.
void reject_contact_card(Reader& r, const KeywordBlock& b, const DeckLine& l,
                         std::span<const FieldDef> layout, const std::string& ent,
                         const std::string& card) {
  FieldCard c = r.card(b, l, layout);
  c.policy_done = true;  // said here with the card's name
  for (size_t i = 0; i < c.size(); ++i) {
    if (std::string_view(c.name(i)) == "-" || c.blank(i)) continue;
    const double v = c.real(i, c.def(i).deflt);
    if (c.errors().empty() && !is_default(c.def(i), v))
      r.unsupported(b, l.number, ent, std::string(c.name(i)) + " = " + std::string(c.raw(i)) +
                                          " not implemented (card " + card + ")");
  }
  r.report(b, c, ent);
}

// One *CONTACT_ keyword per block (optional cards make a repeated group ambiguous, and LS-DYNA
// reads one interface per keyword too). Card order: MPP cards, the _ID/_TITLE card, 1, 2, 3,
// then A..F while lines are left.
void read_contact(Reader& r, const KeywordBlock& b, const Options& o) {
  // Canonical keyword: dispatch appended the non-ID/TITLE options in deck order; drop _MPP and
  // put _OFFSET last, where LS-DYNA spells it.
  std::string kw = r.kw_;
  for (const char* tok : {"_MPP", "_OFFSET"})
    for (size_t p; (p = kw.find(tok)) != std::string::npos;) kw.erase(p, std::strlen(tok));
  const bool offset = has(o, "OFFSET");
  if (offset) kw += "_OFFSET";
  r.kw_ = kw;
  ContactDef cd;
  cd.keyword = kw;
  cd.eroding = kw.rfind("*CONTACT_ERODING_", 0) == 0;
  // LS-DYNA's non-automatic types are oriented (penalty_surface's one-sided mode); the single
  // surface one (type 4) keeps its shell thickness offset (penalty_surface.cpp, top).
  cd.one_sided = kw == "*CONTACT_SURFACE_TO_SURFACE" || kw == "*CONTACT_NODES_TO_SURFACE" ||
                 kw == "*CONTACT_SINGLE_SURFACE";
  cd.tied = kw.rfind("*CONTACT_TIED_", 0) == 0;
  cd.tied_offset = cd.tied && offset;
  cd.single_surface = kw.find("_SINGLE_SURFACE") != std::string::npos;
  // Shell-edge ties are one-way as well: the nodes of SURFA are tied onto the segments of SURFB.
  cd.nodes_to_surface = kw.find("_NODES_TO_SURFACE") != std::string::npos ||
                        kw.find("_SHELL_EDGE_TO_SURFACE") != std::string::npos;
  // Without _ID, LS-DYNA numbers interfaces in input order; weft does the same.
  cd.id = static_cast<int64_t>(r.m_.contacts.size()) + 1;

  Cursor cur(b);
  if (has(o, "MPP")) {
    r.warning(b, b.line, "", "_MPP ignored: its cards only tune LS-DYNA's parallel search");
    cur.next();
    // MPP card 2 is present when the next line starts with '&' (LS-DYNA's continuation mark).
    if (!cur.done() && !b.lines[cur.i].text.empty() && b.lines[cur.i].text[0] == '&') cur.next();
  }
  bool explicit_id = false;
  if (has(o, "ID") || has(o, "TITLE")) {
    // _TITLE is LS-DYNA's synonym of _ID for contacts: the same CID HEADING card. The heading
    // is free text (commas allowed), so only CID is cut as a field.
    if (const DeckLine* l = cur.next()) {
      // Free format only when the comma ends the CID field: a fixed-format heading (columns
      // 11-80) may contain commas of its own ("       101glued, offset").
      const size_t w = static_cast<size_t>(field_width(kIdLine[0], b.format));
      size_t comma = l->text.find(',');
      if (comma != std::string_view::npos && comma > w) comma = std::string_view::npos;
      const std::string_view id_text =
          comma == std::string_view::npos ? l->text.substr(0, std::min(l->text.size(), w))
                                          : l->text.substr(0, comma);
      const std::string_view rest =
          comma == std::string_view::npos ? (l->text.size() > w ? l->text.substr(w) : std::string_view{})
                                          : l->text.substr(comma + 1);
      const DeckLine id_line{id_text, l->number};
      FieldCard c = r.card(b, id_line, std::span<const FieldDef>(kIdLine, 1));
      const int64_t cid = c.integer(size_t{0}, 0);
      r.report(b, c, "");
      cd.title = std::string(trim(rest.substr(0, std::min<size_t>(rest.size(), 70))));
      if (cid < 0) r.error(b, l->number, "", "CID = " + std::to_string(cid) + ": ids are > 0");
      if (cid > 0) {
        cd.id = cid;
        explicit_id = true;
      }
    }
  }
  const std::string ent = entity_of(cd.id, cd.title);

  const DeckLine* l1 = cur.next();
  if (!l1) {
    r.error(b, b.line, ent, "card 1 (SURFA SURFB SURFATYP SURFBTYP SABOXID SBBOXID SAPR SBPR) missing");
    return;
  }
  cd.loc = r.loc(b, l1->number);
  {
    FieldCard c = r.card(b, *l1, kContact1);
    take_contact_fields(cd, c, kContact1);
    cd.surfa = c.integer("SURFA", 0);
    cd.surfb = c.integer("SURFB", 0);
    cd.surfatyp = static_cast<int>(c.integer("SURFATYP", 0));
    cd.surfbtyp = static_cast<int>(c.integer("SURFBTYP", 0));
    r.report(b, c, ent);  // SABOXID SBBOXID refused, SAPR SBPR output only: the layout
    // Node sets are a surface only on the slave side of a tied contact: the penalty contacts
    // (nodes-to-surface included) take their slave nodes from parts or segments, and the
    // solver has no node-set surface for them.
    auto check_side = [&](const char* field, const char* idfield, int typ, int64_t id, bool side_a) {
      const bool nodes_ok = side_a && cd.tied;
      if (typ != 0 && typ != 2 && typ != 3 && typ != 5 && !(typ == 4 && nodes_ok)) {
        r.error(b, l1->number, ent,
                std::string(field) + " = " + std::to_string(typ) +
                    (typ == 4 && side_a && cd.nodes_to_surface ? " not implemented for a contact that is not tied" : " not implemented") +
                    " (0 segment set, 2 part set, 3 part" + (nodes_ok ? ", 4 node set" : "") + ", 5 all parts are)");
        return;
      }
      // Quote what was written: an explicit 0 is not "blank".
      if (typ != 5 && id <= 0)
        r.error(b, l1->number, ent,
                std::string(idfield) + " = " + Reader::written(c, idfield) +
                    ": an id > 0 is required (" + field + " = 5 means all parts)");
    };
    check_side("SURFATYP", "SURFA", cd.surfatyp, cd.surfa, true);
    if (cd.single_surface) {
      if (cd.surfb != 0)
        r.warning(b, l1->number, ent, "SURFB = " + std::to_string(cd.surfb) +
                                          " ignored: a single surface contact has no side b");
    } else {
      check_side("SURFBTYP", "SURFB", cd.surfbtyp, cd.surfb, false);
    }
  }
  const DeckLine* l2 = cur.next();
  if (!l2) {
    r.error(b, l1->number, ent, "card 2 (FS FD DC VC VDC PENCHK BT DT) missing");
    return;
  }
  {
    FieldCard c = r.card(b, *l2, kContact2);
    take_contact_fields(cd, c, kContact2);
    cd.birth = c.real("BT", 0.0);
    cd.death = c.real("DT", 1e20);
    if (cd.death == 0.0) cd.death = 1e20;  // blank reads as 0: never
    r.report(b, c, ent);  // PENCHK refused: the layout
    // Negative BT/DT are LS-DYNA's dynamic-relaxation and curve variants: not implemented.
    if (cd.birth < 0.0)
      r.unsupported(b, l2->number, ent, "BT = " + Reader::written(c, "BT") +
                                            " not implemented (a negative birth time has LS-DYNA's dynamic-relaxation meaning)");
    if (cd.death < 0.0)
      r.unsupported(b, l2->number, ent, "DT = " + Reader::written(c, "DT") +
                                            " not implemented (a negative death time has LS-DYNA's dynamic-relaxation meaning)");
    // Ties are built once at setup and hold for the whole run (Solver setup_ties).
    if (cd.tied && (cd.birth != 0.0 || cd.death != 1e20))
      r.unsupported(b, l2->number, ent, "BT = " + Reader::written(c, "BT") + ", DT = " + Reader::written(c, "DT") +
                                            " not implemented for a tied contact (ties hold for the whole run)");
    if (cd.birth >= 0.0 && cd.death > 0.0 && cd.death <= cd.birth)
      r.error(b, l2->number, ent, "DT = " + Reader::written(c, "DT") + " is not after BT = " +
                                      Reader::written(c, "BT") + ": the contact would never act");
  }
  const DeckLine* l3 = cur.next();
  if (!l3) {
    r.error(b, l2->number, ent, "card 3 (SFSA SFSB SAST SBST SFSAT SFSBT FSF VSF) missing");
    return;
  }
  {
    FieldCard c = r.card(b, *l3, kContact3);
    take_contact_fields(cd, c, kContact3);
    r.report(b, c, ent);
  }
  if (cd.eroding) {
    const DeckLine* le = cur.next();
    if (!le) {
      r.error(b, l3->number, ent, "card 4 of an eroding contact (ISYM EROSOP IADJ) missing");
      return;
    }
    FieldCard c = r.card(b, *le, kContactEroding);
    // weft always lets newly exposed faces of eroded solids join the surface (EROSOP = 1); an
    // explicit 0 (only the exterior surface) is said, since weft does otherwise. ISYM IADJ are
    // refused by the layout.
    if (!c.blank(size_t{1}) && c.integer(size_t{1}, int64_t{1}) == 0)
      r.warning(b, le->number, ent, "EROSOP = 0 read as 1: exposed faces of eroded solids join");
    r.report(b, c, ent);
  }
  // Card A is present whenever a line is left before the next keyword (the lexer dropped the
  // comments already).
  if (const DeckLine* la = cur.next()) {
    FieldCard c = r.card(b, *la, kContactA);
    take_contact_fields(cd, c, kContactA);
    r.report(b, c, ent);
  }
  static constexpr std::span<const FieldDef> kOptional[] = {kContactB, kContactC, kContactD,
                                                            kContactE, kContactF};
  static constexpr const char* kOptionalName[] = {"B", "C", "D", "E", "F"};
  for (size_t k = 0; const DeckLine* l = cur.next(); ++k) {
    if (k < std::size(kOptional)) {
      reject_contact_card(r, b, *l, kOptional[k], ent, kOptionalName[k]);
      continue;
    }
    // Cards G and later: not even their layout is known here; anything non-zero is refused.
    FieldCard c = r.card(b, *l, kEightFields);
    c.policy_done = true;
    for (size_t i = 0; i < c.size(); ++i)
      if (!c.blank(i) && c.real(i, 0.0) != 0.0) {
        r.unsupported(b, l->number, ent, "field " + std::to_string(i + 1) + " = " + std::string(c.raw(i)) +
                                             " of card " + std::string(1, static_cast<char>('G' + (k - 5))) +
                                             " not implemented");
        break;
      }
    r.report(b, c, ent);
  }
  if (explicit_id && !r.claim(r.contact_at_, cd.id, cd.loc, ent, "contact")) return;
  r.m_.contacts.push_back(std::move(cd));
}

// What each field does is in its layout (kControlContact1/2): ENMASS XPENE ECDT TIEDPRJ
// are refused unless at their default (ORIEN 4 below), RWPNAL where the model has a rigid wall (validate.cpp); SHLTHK THKCHG have nothing to change in
// weft's contact types, which always offset shells by t/2 and follow the current thickness.
// SSTHK goes to the contact plugin. A repeated *CONTROL_CONTACT must agree with the first
// (control_contact_repeat.h).
void read_control_contact(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  auto& cc = r.m_.control_contact;
  const ControlContact first = cc;
  if (first.given) cc = ControlContact{};
  cc.given = true;
  cc.loc = r.loc(b, b.line);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kControlContact1);
    cc.loc = r.loc(b, l->number);
    const double slsfac = c.real("SLSFAC", 0.1);
    cc.slsfac = slsfac == 0.0 ? 0.1 : slsfac;  // manual: 0 means the default
    cc.shlthk = static_cast<int>(c.integer("SHLTHK", 0));
    const int64_t penopt = c.integer("PENOPT", 1), orien = c.integer("ORIEN", 1);
    cc.penopt = static_cast<int>(penopt == 0 ? 1 : penopt);
    cc.thkchg = static_cast<int>(c.integer("THKCHG", 0));
    cc.orien = static_cast<int>(orien == 0 ? 1 : orien);
    // ORIEN 4, "inactive for forming contact", leaves open whether the non-forming contacts
    // then reorient part input only (as 1) or segment sets too (as 2): refused, not guessed.
    if (orien == 4)
      r.unsupported(b, l->number, "", "ORIEN = 4 not implemented (\"inactive for forming contact\": whether the other "
                                      "contacts then reorient part input only or segment sets too is not said; use 1, 2 or 3)");
    else if (orien < 0 || orien > 4)
      r.error(b, l->number, "", "ORIEN = " + Reader::written(c, "ORIEN") + " must be 0-4");
    cc.enmass = static_cast<int>(c.integer("ENMASS", 0));
    cc.rwpnal = c.real("RWPNAL", 0.0);
    r.report(b, c, "");
    if (cc.slsfac < 0.0) r.error(b, l->number, "", "SLSFAC = " + Reader::written(c, "SLSFAC") + " must be > 0");
  }
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kControlContact2);
    const double xpene = c.real("XPENE", 4.0);
    cc.xpene = xpene == 0.0 ? 4.0 : xpene;
    const int64_t ssthk = c.integer("SSTHK", 0);
    if (ssthk == 0 || ssthk == 1)
      cc.ssthk = static_cast<int>(ssthk);
    else
      r.error(b, l->number, "", "SSTHK = " + Reader::written(c, "SSTHK") +
                                    " must be 0 (single surface shell contact thickness limited to 0.4 x the "
                                    "shortest edge) or 1 (actual thickness)");
    r.report(b, c, "");
  }
  // Cards 3-7 hold defaults other contacts inherit (friction, ignore-penetration...): refused
  // unless all zero.
  for (int k = 3; const DeckLine* l = cur.next(); ++k) {
    FieldCard c = r.card(b, *l, kEightFields);
    c.policy_done = true;
    for (size_t i = 0; i < c.size(); ++i)
      if (!c.blank(i) && c.real(i, 0.0) != 0.0) {
        r.unsupported(b, l->number, "", "field " + std::to_string(i + 1) + " = " + std::string(c.raw(i)) +
                                            " of card " + std::to_string(k) + " not implemented (weft does not read the card)");
        break;
      }
    r.report(b, c, "");
  }
  if (first.given) {
    const std::string diff = control_contact_difference(first, cc);
    if (!diff.empty())
      r.error(b, b.line, "", "conflicts with the *CONTROL_CONTACT at " + first.loc.str() + " (" + diff +
                                 "): weft takes neither; keep one, or repeat it with the same values");
    cc = first;  // identical: the first stays the one named in messages
  }
}

void read_tie_break(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  while (const DeckLine* l = cur.next_nonblank()) {
    FieldCard c = r.card(b, *l, kTieBreak);
    TieBreak t;
    t.nsid1 = c.integer("NSID1", 0);
    t.nsid2 = c.integer("NSID2", 0);
    t.eppf = c.real("EPPF", 0.0);
    t.loc = r.loc(b, l->number);
    const bool conv_ok = c.errors().empty();
    r.report(b, c, "");
    if (!conv_ok) continue;
    bool ok = true;
    for (const auto& [field, id] : {std::pair<const char*, int64_t>{"NSID1", t.nsid1}, {"NSID2", t.nsid2}})
      if (id <= 0) {
        r.error(b, l->number, "", std::string(field) + " = " + (id == 0 ? std::string("blank") : std::to_string(id)) +
                                      ": a *SET_NODE id is required");
        ok = false;
      }
    if (t.eppf < 0.0) {
      r.error(b, l->number, "", "EPPF = " + num(t.eppf) + " must be >= 0");
      ok = false;
    }
    if (ok) r.m_.tie_breaks.push_back(t);
  }
}

void read_load_body(Reader& r, const KeywordBlock& b, int dir) {
  Cursor cur(b);
  const DeckLine* l = cur.next();
  if (!l) {
    r.error(b, b.line, "", "card 1 (LCID SF LCIDDR XC YC ZC CID) missing");
    return;
  }
  FieldCard c = r.card(b, *l, kLoadBody);
  BodyLoad bl;
  bl.dir = dir;
  bl.lcid = c.integer("LCID", 0);
  bl.sf = c.real("SF", 1.0);
  bl.loc = r.loc(b, l->number);
  r.report(b, c, "");  // LCIDDR CID: refused by the layout
  // XC YC ZC are the centre of a rotational body load (_RX..); a translation ignores them.
  if (bl.lcid <= 0)
    r.error(b, l->number, "", "LCID = " + (c.blank("LCID") ? std::string("blank") : std::string(c.raw(c.index("LCID")))) +
                                  ": a *DEFINE_CURVE id is required");
  if (!cur.rest_blank())
    r.unsupported(b, cur.next_nonblank()->number, "", "lines after card 1 not implemented (one load per keyword)");
  r.m_.body_loads.push_back(bl);
}

// *DAMPING_GLOBAL: LCID VALDMP STX STY STZ SRX SRY SRZ. The rotational scales act on the
// rotational dofs of bending shells (shell_bt); 0 means 1, as for STX..STZ.
void read_damping_global(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  const DeckLine* l = cur.next();
  DampingGlobal& d = r.m_.damping;
  d.given = true;
  d.loc = r.loc(b, l ? l->number : b.line);
  if (!l) return;  // all defaults: no damping
  FieldCard c = r.card(b, *l, kDampingGlobal);
  d.lcid = c.integer("LCID", 0);
  d.valdmp = c.real("VALDMP", 0.0);
  const char* st[3] = {"STX", "STY", "STZ"};
  for (int k = 0; k < 3; ++k) {
    const double v = c.real(st[k], 0.0);
    d.st[k] = v == 0.0 ? 1.0 : v;
  }
  const char* sr[3] = {"SRX", "SRY", "SRZ"};
  for (int k = 0; k < 3; ++k) {
    const double v = c.real(sr[k], 0.0);
    d.sr[k] = v == 0.0 ? 1.0 : v;
  }
  r.report(b, c, "");
  if (d.valdmp < 0.0) r.error(b, l->number, "", "VALDMP = " + std::string(c.raw(c.index("VALDMP"))) + " must be >= 0");
}

void read_ignored(Reader&, const KeywordBlock&, const Options&) {}

// *CONTROL_CPU: CPUTIM (a run-time limit) is refused unless 0, IGLST only changes glstat.
void read_control_cpu(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, kControlCpu);
    r.report(b, c, "");
  }
}

void read_springback(Reader& r, const KeywordBlock& b, const Options&) {
  Cursor cur(b);
  const DeckLine* l = cur.next();
  if (!l) {
    r.error(b, b.line, "", "card 1 (PSID NSHV FTYPE - FTENSR NTHHSV RFLAG INTSTRN) missing");
    return;
  }
  FieldCard c = r.card(b, *l, kSpringback);
  r.m_.springback.given = true;
  r.m_.springback.psid = c.integer("PSID", 0);
  r.m_.springback.loc = r.loc(b, l->number);
  r.report(b, c, "");
  if (!cur.rest_blank()) {
    const DeckLine* extra = cur.next_nonblank();
    // Card 2 (OPTCARD) and the NID TC RC cards change what is written: not implemented.
    r.unsupported(b, extra->number, "", "optional cards and nodal constraint cards (NID TC RC) not implemented");
  }
}

void read_glstat(Reader& r, const KeywordBlock& b, const Options&) { read_ascii_output(r, b, r.m_.output.glstat_dt); }
void read_matsum(Reader& r, const KeywordBlock& b, const Options&) { read_ascii_output(r, b, r.m_.output.matsum_dt); }
void read_rcforc(Reader& r, const KeywordBlock& b, const Options&) { read_ascii_output(r, b, r.m_.output.rcforc_dt); }
void read_nodout(Reader& r, const KeywordBlock& b, const Options&) { read_ascii_output(r, b, r.m_.output.nodout_dt); }
void read_dt_card(Reader& r, const KeywordBlock& b, std::span<const FieldDef> layout, double& dt) {
  Cursor cur(b);
  if (const DeckLine* l = cur.next()) {
    FieldCard c = r.card(b, *l, layout);
    dt = c.real("DT", 0.0);
    r.report(b, c, "");
  }
}
void read_elout(Reader& r, const KeywordBlock& b, const Options&) { read_dt_card(r, b, kElout, r.m_.output.elout_dt); }
void read_sleout(Reader& r, const KeywordBlock& b, const Options&) {
  r.m_.output.sleout = true;
  read_dt_card(r, b, kSleout, r.m_.output.sleout_dt);
}
void read_load_body_x(Reader& r, const KeywordBlock& b, const Options&) { read_load_body(r, b, 1); }
void read_load_body_y(Reader& r, const KeywordBlock& b, const Options&) { read_load_body(r, b, 2); }
void read_load_body_z(Reader& r, const KeywordBlock& b, const Options&) { read_load_body(r, b, 3); }

constexpr KeywordUse kRead = KeywordUse::read, kOutput = KeywordUse::output,
                     kCosmetic = KeywordUse::cosmetic, kRefused = KeywordUse::refused;

// Keyword -> handler: the reader's table of record. The longest base that prefixes a keyword
// (at an '_') wins; the rest of the name are options, each of which must be in `accepted`.
// A keyword with no row is an error (weft does not know what it would change); rows marked
// output are keywords that only ask LS-DYNA for output weft does not write, and are a warning.
// The first row is the *MAT_ family (dispatched by prefix, layouts from the plugins).
//
// Which keywords only warn, and why (every other keyword weft has no row for is an error):
//   *DATABASE_... (every file weft does not write: d3thdt, extent, bndout,
//     cross sections, ...), *CONTROL_OUTPUT, *CONTROL_ENERGY (which energies LS-DYNA computes
//     for its output; weft computes all of them), *CONTROL_MPP_... and *CONTROL_PARALLEL (how
//     LS-DYNA decomposes the run). Keywords known to change the model and refused with a reason
//     have kRefused rows (*CASE, ...).
const std::vector<HandlerEntry>& handler_table() {
  static const std::vector<HandlerEntry> table = {
      {"", {}, read_material, kRead, "materials: the card layouts of the material plugins"},
      {"*KEYWORD", {}, read_keyword, kCosmetic, "deck header; LONG=Y/S, I10=Y set the field widths"},
      {"*TITLE", {}, read_title, kRead, "the model title (summary, output)", {{"card 1", kTitle}}},
      {"*COMMENT", {}, read_ignored, kCosmetic, "a comment"},
      {"*NODE", {}, read_node, kRead, "nodes", {{"each line", kNode}}},
      {"*PART", {"CONTACT"}, read_part, kRead, "parts (HEADING line, then card 2; _CONTACT: card 3)",
       {{"card 2", kPart}, {"CONTACT card 3", kPartContact}}},
      {"*SECTION_SHELL", {"TITLE"}, read_section_shell, kRead, "shell sections (fields given to the element plugin)",
       {{"card 1", kShell1}, {"card 2", kShell2}}},
      {"*SECTION_SOLID", {"TITLE"}, read_section_solid, kRead, "solid sections", {{"card 1", kSolid1}}},
      {"*HOURGLASS", {"TITLE"}, read_hourglass, kRead, "hourglass control (given to the element plugin)",
       {{"card 1", kHourglass}}},
      {"*ELEMENT_SHELL", {"THICKNESS"}, read_element_shell, kRead, "4-node shells (3-node: N4 = N3)",
       {{"each element", kElement8}, {"THICKNESS line 2", kShellThickness}}},
      {"*ELEMENT_SOLID", {}, read_element_solid, kRead, "8-node solids, legacy one-line or two-line form",
       {{"legacy line", kElement8}, {"line 1", kSolidHead}, {"line 2", kSolidNodes}}},
      {"*SET_NODE", {"LIST", "TITLE"}, read_set_node, kRead, "node sets", {{"card 1", kSetHead}, {"members", kIds8}}},
      {"*SET_PART", {"LIST", "TITLE"}, read_set_part, kRead, "part sets", {{"card 1", kSetHead}, {"members", kIds8}}},
      {"*SET_SEGMENT", {"TITLE"}, read_set_segment, kRead, "segment sets", {{"card 1", kSetHead}, {"segments", kSegment}}},
      {"*BOUNDARY_SPC", {"SET", "NODE", "ID"}, read_boundary_spc, kRead, "fixed translations",
       {{"ID line", kIdLine}, {"card 1", kSpc}}},
      {"*BOUNDARY_PRESCRIBED_MOTION", {"SET", "NODE", "ID"}, read_prescribed_motion, kRead,
       "prescribed velocity or displacement", {{"ID line", kIdLine}, {"card 1", kMotion}}},
      {"*EOS_GRUNEISEN", {"TITLE"}, read_eos, kRead,
       "Mie-Gruneisen EOS for materials that take one (*PART EOSID); rho0 is the material's RO",
       {{"card 1", kEosGruneisen1}, {"card 2", kEosGruneisen2}}},
      {"*EOS_LINEAR_POLYNOMIAL", {"TITLE"}, read_eos, kRead,
       "linear polynomial EOS (C2, C6 terms dropped in expansion, as LS-DYNA)",
       {{"card 1", kEosPoly1}, {"card 2", kEosPoly2}}},
      {"*MAT_ADD_EROSION", {"TITLE"}, read_add_erosion, kRead,
       "erosion criteria added to material MID (any law; the core tests them after the law's update "
       "and names the criterion of each erosion)",
       {{"card 1", kAddErosion1}, {"card 2", kAddErosion2}, {"card 3", kAddErosion3}, {"card 4", kAddErosion4}}},
      {"*DEFINE_TABLE", {"TITLE"}, read_define_table, kRead,
       "curves by a value (MAT_024 LCSS: yield curves by strain rate); one *DEFINE_CURVE per VALUE follows directly, in order",
       {{"card 1", kTable1}, {"each value", kTableValue}}},
      {"*DEFINE_CURVE", {"TITLE"}, read_define_curve, kRead, "curves of time, or material curves (LCSS ...)",
       {{"card 1", kCurve1}, {"points", kCurvePoint}}},
      {"*INITIAL_VELOCITY", {}, read_initial_velocity, kRead, "initial translational velocity of a node set",
       {{"card 1", kInitVel1}, {"card 2", kInitVel2}}},
      {"*INITIAL_VELOCITY_GENERATION", {}, read_velocity_generation, kRead,
       "initial velocity of parts / sets, with rotation", {{"card 1", kVelGen1}, {"card 2", kVelGen2}}},
      {"*INITIAL_STRESS_SHELL", {}, read_initial_stress_shell, kRead,
       "initial shell stress (mean over the points) and plastic strain",
       {{"card 1", kStressShellHead}, {"each point", kStressPoint}, {"history", kHistory8},
        {"LARGE=1 stress a", kLargeA16}, {"LARGE=1 stress b", kLargeB16}, {"LARGE=1 history", kLargeH16}}},
      {"*RIGIDWALL_PLANAR", {"ID"}, read_rigidwall_planar, kRead, "stonewall (_ID: its ID and HEADING name it in rwforc.csv and messages)",
       {{"ID line", kIdLine}, {"card 1", kWall1}, {"card 2", kWall2}}},
      // Rigid bodies (io/keywords_rigid.cpp, model/rigid_body.h); *MAT_RIGID is a material plugin.
      {"*PART_INERTIA", {}, read_part_inertia, kRead,
       "rigid part (*MAT_RIGID) with its mass, centre, inertia and initial velocity given",
       {{"card 2", kPart}, {"card 3", kPartInertia3}, {"card 4", kPartInertia4}, {"card 5", kPartInertia5}}},
      {"*CONSTRAINED_NODAL_RIGID_BODY", {}, read_nodal_rigid_body, kRead,
       "a node set moving as one rigid body (mass and inertia from the nodal masses)",
       {{"each line", kNodalRigidBody}}},
      {"*CONSTRAINED_EXTRA_NODES_NODE", {}, read_extra_nodes_node, kRead,
       "nodes added to the rigid body of a *MAT_RIGID part", {{"each line", kExtraNodesNode}}},
      {"*CONSTRAINED_EXTRA_NODES_SET", {}, read_extra_nodes_set, kRead,
       "node sets added to the rigid body of a *MAT_RIGID part", {{"each line", kExtraNodesSet}}},
      {"*BOUNDARY_PRESCRIBED_MOTION_RIGID", {"ID"}, read_prescribed_motion_rigid, kRead,
       "prescribed velocity, acceleration or displacement of a rigid body's centre along x, y, z or a *DEFINE_VECTOR (DOF 4), or its angular velocity, acceleration or angle about the global x, y, z axis or a *DEFINE_VECTOR through the centre (DOF 5-7, 8); its work is external work",
       {{"ID line", kIdLine}, {"card 1", kRigidMotion}}},
      {"*CONSTRAINED_RIGID_BODIES", {}, read_rigid_bodies, kRead,
       "rigid part PIDC merged into the body of rigid part PIDL (mass, centre, inertia combined; IFLAG 1 keeps PIDL's *PART_INERTIA)",
       {{"each line", kRigidBodies}}},
      {"*CONTROL_TIMESTEP", {}, read_control_timestep, kRead, "time step control",
       {{"card 1", kTimestep1}, {"card 2", kTimestep2}, {"card 3", kTimestep3}}},
      {"*CONTROL_TERMINATION", {}, read_control_termination, kRead, "end of the run", {{"card 1", kTermination}}},
      {"*CONTROL_SOLID", {}, read_control_solid, kRead, "solid element controls", {{"card 1", kControlSolid}}},
      {"*CONTROL_SHELL", {}, read_control_shell, kRead, "shell element controls (INTGRD, ISTUPD)",
       {{"card 1", kControlShell1}, {"card 2", kControlShell2}, {"cards 3-5", kEightFields}}},
      {"*CONTROL_HOURGLASS", {}, read_control_hourglass, kRead, "default hourglass control",
       {{"card 1", kControlHourglass}}},
      {"*INTERFACE_SPRINGBACK_LSDYNA", {}, read_springback, kRead,
       "write the end state of a normal termination as DIR/dynain (*NODE, *ELEMENT_SHELL_THICKNESS, "
       "*INITIAL_STRESS_SHELL of the shells of PSID, 0: all)", {{"card 1", kSpringback}}},
      {"*CONTROL_CPU", {}, read_control_cpu, kRead, "CPU-time limit", {{"card 1", kControlCpu}}},
      {"*WEFT_ENERGY_CHECK", {}, read_weft_energy_check, kRead,
       "weft's own keyword (not LS-DYNA's): limits of the energy check, stop, warning and growth "
       "(docs/energy-check.md)", {{"card 1", energy_check_layout::kEnergyCheck}}},
      {"*CONTROL_OUTPUT", {}, read_ignored, kOutput, "LS-DYNA's printout controls"},
      {"*CONTROL_ENERGY", {}, read_ignored, kOutput,
       "which energies LS-DYNA computes for output; weft computes all of them"},
      {"*CONTROL_MPP", {}, read_ignored, kOutput, "LS-DYNA's parallel decomposition", {}, true},
      {"*CONTROL_PARALLEL", {}, read_ignored, kOutput, "LS-DYNA's shared-memory parallel settings"},
      {"*DATABASE", {}, read_ignored, kOutput, "an LS-DYNA output file weft does not write", {}, true},
      {"*DATABASE_BINARY_D3PLOT", {}, read_d3plot, kRead, "state output interval (d3plot.xdmf/h5)",
       {{"card 1", kD3plot}}},
      {"*DATABASE_GLSTAT", {}, read_glstat, kRead, "glstat.csv interval", {{"card 1", kAsciiOut}}},
      {"*DATABASE_MATSUM", {}, read_matsum, kRead, "matsum.csv interval", {{"card 1", kAsciiOut}}},
      {"*DATABASE_RCFORC", {}, read_rcforc, kRead, "rcforc.csv interval", {{"card 1", kAsciiOut}}},
      {"*DATABASE_RWFORC", {}, read_database_rwforc, kRead, "rwforc.csv interval: rigid-wall forces (time/wall_forces.h)",
       {{"card 1", output_layout::kRwforc}}},
      {"*DATABASE_NODOUT", {}, read_nodout, kRead, "nodout.csv interval", {{"card 1", kAsciiOut}}},
      {"*DATABASE_HISTORY_NODE", {"SET", "ID"}, read_history_node, kRead,
       "nodes written to nodout.csv (_ID: ID HEADING lines, heading not used)",
       {{"members", kIds8}, {"ID lines", kIdLine}}},
      {"*DATABASE_HISTORY_SOLID", {"SET", "ID"}, read_history_solid, kRead,
       "solid elements written to elout.csv (_SET: *SET_SOLID ids; _ID: ID HEADING lines)",
       {{"members", kIds8}, {"ID lines", kIdLine}}},
      {"*DATABASE_HISTORY_SHELL", {"SET", "ID"}, read_history_shell, kRead,
       "shell elements written to elout.csv (_SET: *SET_SHELL ids; _ID: ID HEADING lines)",
       {{"members", kIds8}, {"ID lines", kIdLine}}},
      {"*DATABASE_ELOUT", {}, read_elout, kRead,
       "elout.csv interval: time, element, part, alive, global stress xx yy zz xy yz zx, effective "
       "plastic strain, shell thickness, internal energy of each *DATABASE_HISTORY_SOLID/_SHELL element",
       {{"card 1", kElout}}},
      {"*DATABASE_SLEOUT", {}, read_sleout, kRead,
       "sleout.csv: per contact interface and output time, the work taken from surface A's and "
       "surface B's nodes and the interface's sliding energy (glstat's share)",
       {{"card 1", kSleout}}},
      {"*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead,
       "penalty contact (contact plugin)",
       {{"card 1", kContact1}, {"card 2", kContact2}, {"card 3", kContact3}, {"card A", kContactA},
        {"card B", kContactB}, {"card C", kContactC}, {"card D", kContactD}, {"card E", kContactE},
        {"card F", kContactF}, {"cards G...", kEightFields}}},
      {"*CONTACT_AUTOMATIC_SINGLE_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead, "as above, one surface"},
      {"*CONTACT_AUTOMATIC_NODES_TO_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead, "as above, one way"},
      {"*CONTACT_ERODING_SURFACE_TO_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead,
       "as above; card 4 after card 3", {{"card 4", kContactEroding}}},
      {"*CONTACT_ERODING_SINGLE_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead,
       "as above; card 4 after card 3", {{"card 4", kContactEroding}}},
      {"*CONTACT_ERODING_NODES_TO_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead,
       "as above, one way (nodes of SURFA on segments of SURFB); card 4 after card 3",
       {{"card 4", kContactEroding}}},
      // LS-DYNA's non-automatic types search one side of each segment (its orientation) and
      // ignore shell thickness unless SHLTHK says otherwise: the contact plugin's one-sided mode
      // (SHLTHK 1/2 refused). The single surface type 4 is oriented too, with shells offset by
      // t/2 as LS-DYNA's single surface types always are. Segments given by parts are
      // reoriented first (*CONTROL_CONTACT ORIEN, core/src/contact/segment_orientation.h).
      {"*CONTACT_SURFACE_TO_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead,
       "penalty contact, one-sided: nodes contact a segment only on the side its normal points to, shells without thickness offset (SHLTHK 1/2 refused), shell segments given by parts reoriented (ORIEN); cards as *CONTACT_AUTOMATIC_SURFACE_TO_SURFACE"},
      {"*CONTACT_NODES_TO_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead,
       "as *CONTACT_SURFACE_TO_SURFACE (one-sided), one way (nodes of SURFA on segments of SURFB)"},
      {"*CONTACT_SINGLE_SURFACE", {"ID", "TITLE", "MPP"}, read_contact, kRead,
       "one-sided single surface (type 4): oriented as *CONTACT_SURFACE_TO_SURFACE, shells offset by t/2 as *CONTACT_AUTOMATIC_SINGLE_SURFACE; part-given shell segments reoriented (ORIEN)"},
      {"*CONTACT_TIED_SHELL_EDGE_TO_SURFACE", {"OFFSET", "ID", "TITLE", "MPP"}, read_contact, kRead,
       "tied nodes (core), cards as *CONTACT_AUTOMATIC_SURFACE_TO_SURFACE"},
      {"*CONTACT_TIED_NODES_TO_SURFACE", {"OFFSET", "ID", "TITLE", "MPP"}, read_contact, kRead,
       "tied nodes (core), cards as *CONTACT_AUTOMATIC_SURFACE_TO_SURFACE"},
      {"*CONTROL_CONTACT", {}, read_control_contact, kRead, "contact defaults",
       {{"card 1", kControlContact1}, {"card 2", kControlContact2}, {"cards 3-7", kEightFields}}},
      {"*CONSTRAINED_TIE-BREAK", {}, read_tie_break, kRead, "coincident node pairs tied until EPPF",
       {{"each line", kTieBreak}}},
      {"*DAMPING_GLOBAL", {}, read_damping_global, kRead, "mass-proportional damping", {{"card 1", kDampingGlobal}}},
      {"*LOAD_BODY_X", {}, read_load_body_x, kRead, "base acceleration along x", {{"card 1", kLoadBody}}},
      {"*LOAD_BODY_Y", {}, read_load_body_y, kRead, "base acceleration along y", {{"card 1", kLoadBody}}},
      {"*LOAD_BODY_Z", {}, read_load_body_z, kRead, "base acceleration along z", {{"card 1", kLoadBody}}},
      // Loads, lumped masses, geometric walls, coordinate systems, boxes and generated sets:
      // handlers and layouts in keywords_loads.cpp / .h.
      {"*LOAD_NODE", {"POINT", "SET"}, read_load_node, kRead, "nodal forces SF x curve(t) along x, y, z (of CID)",
       {{"each line", loads_layout::kLoadNode}}},
      {"*LOAD_SEGMENT", {}, read_load_segment, kRead, "pressure on a segment, following its current area and normal",
       {{"each line", loads_layout::kLoadSegment}}},
      {"*LOAD_SEGMENT_SET", {}, read_load_segment_set, kRead, "pressure on the segments of a set",
       {{"each line", loads_layout::kLoadSegmentSet}}},
      {"*LOAD_SHELL", {"ELEMENT", "SET"}, read_load_shell, kRead, "pressure on shells (against their normal)",
       {{"each line", loads_layout::kLoadShell}}},
      {"*ELEMENT_MASS", {"NODE", "SET"}, read_element_mass, kRead,
       "lumped mass on a node; _NODE_SET: MASS shared equally by the nodes of the set", {{"each line", loads_layout::kElementMass}}},
      {"*INITIAL_VELOCITY_NODE", {}, read_initial_velocity_node, kRead, "initial velocity of one node",
       {{"each line", loads_layout::kInitVelNode}}},
      {"*RIGIDWALL_GEOMETRIC", {"FLAT", "PRISM", "CYLINDER", "SPHERE", "ID"}, read_rigidwall_geometric, kRead,
       "stationary stonewalls of these shapes (convex side; _ID: its ID and HEADING name it in rwforc.csv and messages); _MOTION, _INTERIOR, _DISPLAY refused",
       {{"card 1", loads_layout::kGeomWall1}, {"card 2", loads_layout::kGeomWall2}, {"card 3 FLAT", loads_layout::kWallFlat},
        {"card 3 PRISM", loads_layout::kWallPrism}, {"card 3 CYLINDER", loads_layout::kWallCylinder},
        {"card 3 SPHERE", loads_layout::kWallSphere}}},
      {"*DEFINE_BOX", {"TITLE"}, read_define_box, kRead, "boxes (for sets and walls)", {{"each box", loads_layout::kBox}}},
      {"*DEFINE_VECTOR", {"TITLE"}, read_define_vector, kRead, "a direction (tail to head; CID: in that local system)",
       {{"each vector", loads_layout::kVector}}},
      {"*DEFINE_COORDINATE_NODES", {"TITLE"}, read_define_coordinate_nodes, kRead, "local system from three nodes",
       {{"card 1", loads_layout::kCoordNodes}}},
      {"*DEFINE_COORDINATE_VECTOR", {"TITLE"}, read_define_coordinate_vector, kRead, "local system from two vectors",
       {{"card 1", loads_layout::kCoordVector}}},
      {"*DEFINE_COORDINATE_SYSTEM", {"TITLE"}, read_define_coordinate_system, kRead, "local system from three points",
       {{"card 1", loads_layout::kCoordSystem1}, {"card 2", loads_layout::kCoordSystem2}}},
      {"*SET_NODE_LIST_GENERATE", {"TITLE"}, read_set_node_generate, kRead, "node sets from id ranges (ids that exist)",
       {{"card 1", loads_layout::kSetHead}, {"ranges", loads_layout::kRanges}}},
      {"*SET_PART_LIST_GENERATE", {"TITLE"}, read_set_part_generate, kRead, "part sets from id ranges",
       {{"card 1", loads_layout::kSetHead}, {"ranges", loads_layout::kRanges}}},
      {"*SET_SHELL_LIST_GENERATE", {"TITLE"}, read_set_shell_generate, kRead, "shell sets from id ranges",
       {{"card 1", loads_layout::kSetHead}, {"ranges", loads_layout::kRanges}}},
      {"*SET_SOLID_LIST_GENERATE", {"TITLE"}, read_set_solid_generate, kRead, "solid sets from id ranges",
       {{"card 1", loads_layout::kSetSolidHead}, {"ranges", loads_layout::kRanges}}},
      {"*SET_NODE_GENERAL", {"TITLE"}, read_set_node_general, kRead, "node sets by rules, in card order",
       {{"card 1", loads_layout::kSetHead}, {"rules", loads_layout::kGeneral}}},
      {"*SET_PART_GENERAL", {"TITLE"}, read_set_part_general, kRead, "part sets by rules",
       {{"card 1", loads_layout::kSetHead}, {"rules", loads_layout::kGeneral}}},
      {"*SET_SHELL_GENERAL", {"TITLE"}, read_set_shell_general, kRead, "shell sets by rules (BOX: centroid in the box)",
       {{"card 1", loads_layout::kSetHead}, {"rules", loads_layout::kGeneral}}},
      {"*SET_SOLID_GENERAL", {"TITLE"}, read_set_solid_general, kRead, "solid sets by rules (BOX: centroid in the box)",
       {{"card 1", loads_layout::kSetSolidHead}, {"rules", loads_layout::kGeneral}}},
      {"*SET_NODE_ADD", {"TITLE"}, read_set_node_add, kRead, "union of node sets", {{"card 1", loads_layout::kSetHead}, {"sets", loads_layout::kAdd}}},
      {"*SET_PART_ADD", {"TITLE"}, read_set_part_add, kRead, "union of part sets", {{"card 1", loads_layout::kSetHead}, {"sets", loads_layout::kAdd}}},
      {"*SET_SHELL_ADD", {"TITLE"}, read_set_shell_add, kRead, "union of shell sets", {{"card 1", loads_layout::kSetHead}, {"sets", loads_layout::kAdd}}},
      {"*SET_SOLID_ADD", {"TITLE"}, read_set_solid_add, kRead, "union of solid sets", {{"card 1", loads_layout::kSetSolidHead}, {"sets", loads_layout::kAdd}}},
      {"*SET_SHELL", {"LIST", "TITLE"}, read_set_shell, kRead, "shell sets", {{"card 1", loads_layout::kSetHead}, {"members", loads_layout::kElemIds}}},
      {"*SET_SOLID", {"LIST", "TITLE"}, read_set_solid, kRead, "solid sets", {{"card 1", loads_layout::kSetSolidHead}, {"members", loads_layout::kElemIds}}},
      // Read in a first pass (Reader::run); rows here for the table and --keywords.
      {"*PARAMETER", {"LOCAL", "GLOBAL", "EXPRESSION", "DUPLICATION"}, read_ignored, kRead,
       "&name values; _LOCAL: seen in its file and the files it includes (_DUPLICATION: warning)",
       {{"each line", kParameter}, {"EXPRESSION line", kParameterExpression}}},
      // The lexer acts on *INCLUDE / _PATH / _PATH_RELATIVE; other variants arrive here.
      {"*INCLUDE", {}, read_ignored, kRead, "file names (lexer); _PATH, _PATH_RELATIVE: search directories",
       {{"each line", kIncludeName}}},
      // Known and deliberately refused with a reason (a row, so the message says more than
      // "not implemented"). *CASE blocks were "ignored" while their contents applied.
      {"*CASE", {}, read_ignored, kRefused,
       "load cases (*CASE_BEGIN_n ... *CASE_END_n): weft runs one case; the contents would apply to every case",
       {}, true},
  };
  return table;
}

std::string use_text(const FieldDef& f) {
  char dflt[40];
  std::snprintf(dflt, sizeof dflt, "%g", f.deflt);
  std::string s;
  switch (f.use) {
    case FieldUse::applied: s = "implemented"; break;
    case FieldUse::refused: s = std::string("refused unless blank or ") + dflt; break;
    case FieldUse::output: s = "ignored: LS-DYNA output only (a warning when set)"; break;
    case FieldUse::no_effect: s = "no effect in weft"; break;
  }
  if (f.use == FieldUse::applied && f.deflt != 0.0) s += std::string(", default ") + dflt + " (0 reads as it)";
  if (f.note) s += std::string(": ") + f.note;
  return s;
}

Model read_blocks(const std::vector<KeywordBlock>& blocks, const std::vector<int>& scopes,
                  const std::string& deck, const Registry& reg, const ReadOptions& opt,
                  Diagnostics& d) {
  Model m;
  m.deck = deck;
  m.allow_unsupported = opt.allow_unsupported;
  Reader r(m, reg, opt, d);
  r.run(blocks, scopes);
  if (opt.validate) validate_model(m, reg, d);
  // What the solver would refuse before the first cycle, said with the rest.
  if (opt.runnable && m.termination.endtim <= 0.0 && m.termination.endcyc <= 0) {
    if (m.termination.loc.line > 0)
      d.error(m.termination.loc, "", "ENDTIM or ENDCYC must be > 0 (the run would never end)");
    else
      d.error(deck + ": no *CONTROL_TERMINATION: ENDTIM or ENDCYC must be given (the run would never end)");
  }
  m.warnings = d.warnings();
  d.throw_if_errors();
  return m;
}

}  // namespace

std::string keyword_table(const Registry& reg) {
  std::string out =
      "weft keyword table (the reader's own; file core/src/io/keyword_reader.cpp)\n"
      "Keywords without a row are errors (--allow-unsupported: warnings). Options not listed are\n"
      "errors. Field uses: implemented; refused unless blank or the default (an error naming\n"
      "file, line, keyword and field; --allow-unsupported: a warning); ignored as LS-DYNA output\n"
      "(a warning when set); no effect (nothing in weft it could change).\n";
  for (const auto& h : handler_table()) {
    if (h.base.empty()) continue;
    out += "\n" + h.base + (h.any_option ? "_..." : "");
    for (const auto& o : h.accepted) out += " [_" + o + "]";
    switch (h.use) {
      case KeywordUse::read: out += "  read: "; break;
      case KeywordUse::output: out += "  ignored, a warning: "; break;
      case KeywordUse::cosmetic: out += "  read: "; break;
      case KeywordUse::refused: out += "  refused: "; break;
    }
    out += std::string(h.what) + "\n";
    for (const auto& c : h.cards) {
      out += std::string("  ") + c.label + ":\n";
      for (const auto& f : c.fields) {
        if (std::string_view(f.name) == "-") continue;
        char line[64];
        std::snprintf(line, sizeof line, "    %-10s ", f.name);
        out += line + use_text(f) + "\n";
      }
    }
  }
  out += "\n*MAT_... (layouts declared by the loaded material plugins)\n";
  for (const auto& [name, f] : reg.materials()) {
    out += f.keyword.keyword;
    for (const auto& a : f.keyword.aliases) out += " = " + a;
    out += " [_TITLE]  plugin " + name + "\n";
    for (size_t k = 0; k < f.keyword.cards.size(); ++k) {
      out += "  card " + std::to_string(k + 1) + ":";
      for (const auto& n : f.keyword.cards[k]) out += " " + n;
      out += "\n";
    }
    out += "    (weft plugins --describe " + name + " gives each field's meaning and range)\n";
  }
  return out;
}

Model read_deck(const std::string& path, const Registry& reg, const ReadOptions& opt) {
  Diagnostics d;
  d.warnings_are_errors = opt.strict;
  DeckLexer lexer(d);
  const auto blocks = lexer.lex_file(path);
  return read_blocks(blocks, lexer.scope_parents(), path, reg, opt, d);
}

Model read_deck_text(const std::string& text, const std::string& name, const Registry& reg,
                     const ReadOptions& opt) {
  Diagnostics d;
  d.warnings_are_errors = opt.strict;
  DeckLexer lexer(d);
  const auto blocks = lexer.lex_text(text, name);
  return read_blocks(blocks, lexer.scope_parents(), name, reg, opt, d);
}

}  // namespace weft
