#pragma once
// The model as read from a deck: ids are the deck's (external) ids; the solver resolves them to
// 0-based indices at setup. Every entity keeps where it was defined, for error messages.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/rigid_input.h"
#include "weft/params.h"

namespace weft {

struct SourceLoc {
  std::string file;  // as given (relative to the working directory or the including deck)
  int line = 0;
  std::string keyword;  // upper case, without options, e.g. "*MAT_PLASTIC_KINEMATIC"
  std::string str() const { return file + ":" + std::to_string(line); }
};
}  // namespace weft

// Loads, lumped masses, geometric walls, generated sets: they need SourceLoc.
#include "model/loads.h"

namespace weft {

struct Node {
  int64_t id = 0;
  std::array<double, 3> x{};
  int tc = 0;  // translational constraint code 0..7 (*NODE TC)
  int rc = 0;
};

struct Part {
  int64_t id = 0;
  std::string title;
  int64_t secid = 0, mid = 0, eosid = 0, hgid = 0;
  SourceLoc loc;
};

enum class SectionKind { shell, solid };

struct Section {
  int64_t id = 0;
  SectionKind kind = SectionKind::shell;
  std::string keyword;  // "*SECTION_SHELL" / "*SECTION_SOLID"
  Params fields;        // LS-DYNA names: ELFORM SHRF NIP PROPT QR ICOMP SETYP T1..T4 NLOC ...
  SourceLoc loc;
};

// A *MAT_ card as read: the keyword (canonical or alias, upper case) and its fields by name,
// decoded through the material plugin's card layout. Blank fields are absent.
struct MaterialCard {
  int64_t id = 0;
  std::string keyword;  // as in the deck, upper case, options stripped, e.g. "*MAT_003"
  std::string title;
  std::string plugin;   // registered name of the material factory that reads this keyword
  Params fields;        // only fields that were given (not blank)
  std::map<std::string, int> field_line;  // field name -> deck line it came from
  SourceLoc loc;
};

// An *EOS_ card as read (*EOS_GRUNEISEN, *EOS_LINEAR_POLYNOMIAL): fields by LS-DYNA name,
// blank fields absent (the EOS builder applies LS-DYNA's defaults).
struct EosCard {
  int64_t id = 0;
  std::string keyword;  // canonical, upper case, _TITLE stripped
  std::string title;
  Params fields;
  std::map<std::string, int> field_line;
  SourceLoc loc;
};

// *MAT_ADD_EROSION for material MID: the criteria of cards 1-3, given fields only.
struct AddErosion {
  int64_t mid = 0;
  Params fields;
  std::map<std::string, int> field_line;
  SourceLoc loc;
};

struct Hourglass {
  int64_t id = 0;
  Params fields;  // IHQ QM IBQ Q1 Q2 QB QW (given fields only)
  SourceLoc loc;
};

struct ShellElement {
  int64_t id = 0, pid = 0;
  std::array<int64_t, 4> n{};            // n[3] == n[2] for a triangle
  std::array<double, 4> thickness{};     // 0 = from section (*ELEMENT_SHELL_THICKNESS sets them)
  double beta = 0.0;                     // material angle [deg] from *ELEMENT_SHELL_THICKNESS
  int line = 0;
  std::string file;
};

struct SolidElement {
  int64_t id = 0, pid = 0;
  std::array<int64_t, 8> n{};
  int line = 0;
  std::string file;
};

struct NodeSet {
  int64_t id = 0;
  std::vector<int64_t> nodes;
  SourceLoc loc;
};
struct PartSet {
  int64_t id = 0;
  std::vector<int64_t> parts;
  SourceLoc loc;
};
struct SegmentSet {
  int64_t id = 0;
  std::vector<std::array<int64_t, 4>> segments;
  SourceLoc loc;
};

struct Curve {
  int64_t id = 0;
  double sfa = 1.0, sfo = 1.0, offa = 0.0, offo = 0.0;
  std::vector<std::pair<double, double>> points;  // (abscissa, ordinate) as read, unscaled
  SourceLoc loc;
  // Value at t with scaling/offsets applied: SFO * f((t - OFFA)/SFA) + OFFO, held constant
  // outside the points (LS-DYNA extrapolates; weft holds the end values and says so in docs).
  double eval(double t) const;
};

// *DEFINE_TABLE: curves (by id) for each VALUE, in the order of the values; LS-DYNA's rule
// that the *DEFINE_CURVE cards follow the table directly, one per value, is how the reader
// fills `curves`.
struct Table {
  int64_t id = 0;
  double sfa = 1.0, offa = 0.0;  // VALUE * SFA + OFFA
  std::vector<double> values;    // as read, unscaled, increasing
  std::vector<int64_t> curves;   // one per value once read
  SourceLoc loc;
};

struct Spc {
  bool is_set = true;  // *BOUNDARY_SPC_SET (true) or _NODE (false)
  int64_t target = 0;  // node set id or node id
  int64_t cid = 0;
  std::array<int, 6> dof{};  // DOFX DOFY DOFZ DOFRX DOFRY DOFRZ (1 = fixed)
  SourceLoc loc;
};

struct PrescribedMotion {
  bool is_set = true;  // _SET or _NODE
  int64_t target = 0;
  int dof = 1;         // 1 x, 2 y, 3 z (others are an input error for now)
  int vad = 0;         // 0 velocity, 2 displacement
  int64_t lcid = 0;
  double sf = 1.0;
  int64_t vid = 0;
  double death = 1e28, birth = 0.0;
  SourceLoc loc;
};

struct InitialVelocity {
  // *INITIAL_VELOCITY: node set (0 = all nodes); *INITIAL_VELOCITY_GENERATION: part/part set/node set;
  // *INITIAL_VELOCITY_NODE: one node (node), with angular velocity w (VXR VYR VZR).
  enum class Target { node_set, all_nodes, part, part_set, node } target = Target::node_set;
  int64_t id = 0;
  std::array<double, 3> v{};
  std::array<double, 3> w{};
  double omega = 0.0;                   // angular velocity about the axis (GENERATION)
  std::array<double, 3> center{}, axis{};
  SourceLoc loc;
};

struct InitialStressShell {
  int64_t eid = 0;
  // Mean over the integration points read (weft's membrane has one point): global frame.
  std::array<double, 6> sigma{};
  double eps_p = 0.0;
  std::vector<double> history;  // history variables of the first point, as read
  SourceLoc loc;
};

struct RigidWallPlanar {
  int64_t id = 0;       // _ID option (0: none; model/wall_ids.h numbers the wall then)
  std::string heading;  // _ID option's HEADING
  int64_t nsid = 0;     // node set of slave nodes (0 = all nodes)
  int64_t nsidex = 0;   // excluded nodes
  int boxid = 0;
  std::array<double, 3> tail{}, head{};  // XT YT ZT, XH YH ZH: normal points from tail to head
  double fric = 0.0;    // 0 frictionless, < 1 Coulomb coefficient, 1 no sliding (LS-DYNA)
  double wvel = 0.0;
  SourceLoc loc;
};

struct ControlTimestep {
  double dtinit = 0.0, tssfac = 0.9, dt2ms = 0.0;
  int isdo = 0, erode = 0, ms1st = 0;
  double tslimt = 0.0;
  int64_t lctm = 0;
  SourceLoc loc;  // the *CONTROL_TIMESTEP card, for messages about LCTM
};
struct ControlTermination {
  double endtim = 0.0;
  int64_t endcyc = 0;
  double dtmin = 0.0, endeng = 0.0, endmas = 1e8;
  SourceLoc loc;  // the card, for messages (line 0: no *CONTROL_TERMINATION)
};
// *CONTROL_SOLID: PSFAIL = a part set whose solid elements are deleted (eroded) when they turn
// inside out, instead of stopping the run.
struct ControlSolid {
  int64_t psfail = 0;
  SourceLoc loc;
};
struct OutputRequests {
  double d3plot_dt = 0.0, glstat_dt = 0.0, matsum_dt = 0.0, nodout_dt = 0.0, rcforc_dt = 0.0;
  std::vector<int64_t> history_nodes;
  std::vector<int64_t> history_node_sets;  // *DATABASE_HISTORY_NODE_SET: node set ids
  SourceLoc history_loc;  // the first *DATABASE_HISTORY_NODE card, for messages
  // *DATABASE_HISTORY_SOLID/_SHELL (_SET: *SET_SOLID/_SHELL ids): elements written to
  // elout.csv; *DATABASE_ELOUT / _SLEOUT intervals (elout.csv, sleout.csv).
  std::vector<int64_t> history_solids, history_shells, history_solid_sets, history_shell_sets;
  SourceLoc history_element_loc;  // the first *DATABASE_HISTORY_SOLID/_SHELL card
  double elout_dt = 0.0, sleout_dt = 0.0;
  double rwforc_dt = 0.0;  // *DATABASE_RWFORC DT (rwforc.csv is written whenever walls exist)
  bool sleout = false;  // *DATABASE_SLEOUT given: sleout.csv per contact interface
};
// *INTERFACE_SPRINGBACK_LSDYNA: write the end state of the run as an ASCII dynain file.
struct Springback {
  bool given = false;
  int64_t psid = 0;  // part set of the parts written (0: every part)
  SourceLoc loc;
};

// *WEFT_ENERGY_CHECK (weft's own keyword, io/keywords_energy_check.h): the limits of the energy
// check (time/energy_check.h), fractions of the run's energy scale; 0: that criterion off.
struct EnergyCheckControl {
  bool given = false;
  double stop = 0.1, warn = 0.01, growth = 0.05;
  SourceLoc loc;
};

// A *CONTACT_ keyword as read. Surfaces are the deck's ids; the core builds the segments.
struct ContactDef {
  int64_t id = 0;       // CID of the _ID/_TITLE card; else the 1-based position among contacts
  std::string keyword;  // canonical, upper case, _ID/_TITLE/_MPP stripped; _OFFSET kept since
                        // LS-DYNA names *CONTACT_TIED_..._OFFSET as a keyword of its own
  std::string title;    // HEADING of the _ID/_TITLE card
  bool eroding = false, single_surface = false, nodes_to_surface = false, tied = false,
       tied_offset = false;
  bool one_sided = false;  // non-automatic type: segment orientation decides, no shell offset
  int64_t surfa = 0, surfb = 0;
  int surfatyp = 0, surfbtyp = 0;  // 0 segment set, 2 part set, 3 part, 4 node set, 5 all
  // Every given (non-blank) field of cards 1-3 and A, by the new names (SURFA.. SFSA.. SOFT..).
  // An explicit 0 where LS-DYNA's default is not 0 (MAXPAR, DEPTH, SFSA...) is left out, so
  // that the default applies as in LS-DYNA, which reads a blank field as 0.
  Params fields;
  // Birth and death time: no contact force before BT or after DT (DT 0 in the deck: never).
  double birth = 0.0, death = 1e20;
  std::map<std::string, int> field_line;  // field name -> deck line, for messages
  SourceLoc loc;                          // card 1
};

// *CONSTRAINED_TIE-BREAK: nodes of NSID1 tied to the coincident nodes of NSID2 until EPPF.
struct TieBreak {
  int64_t nsid1 = 0, nsid2 = 0;
  double eppf = 0.0;  // plastic strain at failure
  SourceLoc loc;
};

struct ControlContact {
  double slsfac = 0.1;  // penalty scale (0 in the deck means the default 0.1)
  int shlthk = 0;       // 0 shell thickness ignored, 1 considered (not rigid bodies), 2 all
  int penopt = 1;       // stiffness choice (0 in the deck means 1)
  int thkchg = 0;       // 1: contact thickness follows shell thinning
  int orien = 1;        // automatic reorientation of segments (0 in the deck means 1)
  int enmass = 0;       // mass of eroded nodes: 0 removed, 1 kept (solids), 2 kept (all)
  double xpene = 4.0;   // max penetration as a multiple of the thickness (0 means 4)
  double rwpnal = 0.0;  // rigid-wall penalty scale: acts only where rigid walls exist
  int ssthk = 0;        // 0: single surface shell contact thickness <= 0.4 x shortest edge, 1: actual
  bool given = false;   // a *CONTROL_CONTACT was read
  SourceLoc loc;
};

// *DAMPING_GLOBAL: mass-proportional damping f = -D m v, D = VALDMP (or the curve LCID of time),
// per-direction scale factors ST* and SR* (0 in the deck means 1).
struct DampingGlobal {
  bool given = false;
  int64_t lcid = 0;
  double valdmp = 0.0;
  std::array<double, 3> st{1.0, 1.0, 1.0};
  std::array<double, 3> sr{1.0, 1.0, 1.0};  // SRX..SRZ on rotational dofs (0 in the deck means 1)
  SourceLoc loc;
};

// *LOAD_BODY_X/_Y/_Z: acceleration sf*curve(t) along a global axis.
struct BodyLoad {
  int dir = 3;  // 1 x, 2 y, 3 z
  int64_t lcid = 0;
  double sf = 1.0;
  SourceLoc loc;
};

struct Model {
  std::string title;
  std::string deck;  // path of the main deck
  std::vector<Node> nodes;
  std::vector<Part> parts;
  std::vector<Section> sections;
  std::vector<MaterialCard> materials;
  std::vector<EosCard> eos;
  std::vector<AddErosion> add_erosions;
  std::vector<Hourglass> hourglasses;
  std::vector<ShellElement> shells;
  std::vector<SolidElement> solids;
  std::vector<NodeSet> node_sets;
  std::vector<PartSet> part_sets;
  std::vector<SegmentSet> segment_sets;
  std::vector<Curve> curves;
  std::vector<Table> tables;
  std::vector<Spc> spcs;
  std::vector<PrescribedMotion> motions;
  std::vector<InitialVelocity> initial_velocities;
  std::vector<InitialStressShell> initial_stress_shell;
  std::vector<RigidWallPlanar> rigid_walls;
  std::vector<ContactDef> contacts;
  std::vector<TieBreak> tie_breaks;
  ControlContact control_contact;
  std::vector<BodyLoad> body_loads;
  RigidInput rigid;  // *PART_INERTIA, *CONSTRAINED_NODAL_RIGID_BODY, *CONSTRAINED_EXTRA_NODES
  LoadsModel loads;  // nodal and pressure loads, lumped masses, geometric walls, generated sets
  DampingGlobal damping;
  ControlTimestep timestep;
  ControlTermination termination;
  ControlSolid control_solid;
  int control_shell_intgrd = 0;    // *CONTROL_SHELL INTGRD: 0 Gauss, 1 Lobatto
  int control_shell_istupd = 0;    // *CONTROL_SHELL ISTUPD: 0 thickness constant, 1 updated
  int control_hourglass_ihq = 1;   // *CONTROL_HOURGLASS IHQ (default 1)
  double control_hourglass_qh = 0.1;
  OutputRequests output;
  Springback springback;
  EnergyCheckControl energy_check;
  std::vector<std::string> plugin_paths;  // from the run file / command line
  std::vector<std::string> warnings;      // file:line: text
  // --allow-unsupported: what weft does not implement is a warning, not an error (validate).
  bool allow_unsupported = false;
};

}  // namespace weft
