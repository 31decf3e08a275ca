#pragma once
/// The contact contract: a contact plugin has a search (candidate pairs, rebuilt every few
/// cycles by bucket sort, O(n)) and a force (penalty + friction, every cycle). The core builds
/// the surfaces (segments from shell faces and exterior solid faces, eroded faces removed),
/// owns the nodal arrays and adds the returned forces to the external force.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "weft/element.h"
#include "weft/params.h"
#include "weft/status.h"

namespace weft {

/// One contact surface. Arrays are owned by the core and stay valid until the next bind().
struct ContactSurface {
  int32_t n_segments = 0;
  /// [4*n_segments] node indices; a triangle repeats its third node. Solid faces are ordered
  /// so that their normal points out of the solid; shell segments follow the shell's nodes.
  const int32_t* segments = nullptr;
  /// [n_segments] shell thickness (the contact surface lies at +-t/2, two-sided), 0 for a
  /// solid face (one-sided, outward normal) [length]
  const double* thickness = nullptr;
  /// [n_segments] SOFT=0 penalty base before SLSFAC x SFS: K A^2 / V for a solid face, K A /
  /// (longest diagonal) for a shell (LS-DYNA theory manual, contact stiffness) [force/length]
  const double* stiffness = nullptr;
  const uint8_t* alive = nullptr;        ///< [n_segments] 0 once the segment's element eroded
  int32_t n_nodes = 0;
  const int32_t* nodes = nullptr;        ///< [n_nodes] distinct node indices of the surface
  const double* node_thickness = nullptr;  ///< [n_nodes] largest shell thickness at the node, 0 for solids
  const uint8_t* node_alive = nullptr;   ///< [n_nodes] 1 if the node may still contact
  /// [n_nodes] tributary area of the node on its own surface (a quarter of each quadrilateral
  /// segment it belongs to, a third of each triangle), or nullptr. A SOFT=0 penalty scaled by
  /// node area / master segment area makes the contact pressure independent of how the two
  /// meshes match (the contact patch test) [length^2]
  const double* node_area = nullptr;
  /// [n_segments] thickness of the solid element behind a solid face (its volume / the face's
  /// area, reference geometry), 0 for a shell segment; or nullptr. A node deeper than this
  /// behind the face is past the element, not in contact with its face [length]
  const double* depth = nullptr;
  /// [n_segments] shortest edge of the shell element under the segment, reference geometry
  /// (a triangle's three edges), 0 for a solid face; or nullptr. Single surface contacts limit
  /// the shell contact thickness to 0.4 x this under *CONTROL_CONTACT SSTHK 0 [length]
  const double* min_edge = nullptr;
};

/// Settings of one interface. Field names are LS-DYNA's (new naming): FS FD DC VC VDC SFSA
/// SFSB SAST SBST SFSAT SFSBT FSF VSF SOFT SOFSCL BSORT DEPTH MAXPAR, plus SLSFAC from
/// *CONTROL_CONTACT; blank fields carry LS-DYNA's defaults (filled by the core from params()).
struct ContactConfig {
  Params fields;
  bool single_surface = false;  ///< surface a against itself (b is empty)
  bool eroding = false;         ///< *CONTACT_ERODING_...: surfaces are re-bound after erosion
  bool nodes_to_surface = false;  ///< one-way: nodes of a on segments of b only
  /// LS-DYNA's non-automatic types (*CONTACT_SURFACE_TO_SURFACE, _NODES_TO_SURFACE): a node
  /// contacts a segment only behind its oriented normal, shells without thickness offset.
  bool one_sided = false;
};

/// What a penalty contact finds penetrating at the first force evaluation of a fresh run
/// (t = 0), measured with the gap and contact thickness its force uses: after the moves of
/// InitialMoves, the nodes that could not be moved (held) or that a contact does not move.
/// Those the penalty pushes out, so the core warns where any exist.
struct InitialPenetration {
  /// Nodes of one side found inside the other side's contact surface: side 0 the nodes of
  /// surface a (all nodes for a single surface), side 1 those of surface b.
  struct Side {
    int32_t count = 0;      ///< slave nodes penetrating by more than the floor
    double depth = 0.0;     ///< the deepest penetration [length]
    double thickness = 0.0; ///< contact thickness at the deepest (t_seg/2 + t_node/2; 0: solids) [length]
    int32_t node = -1;      ///< its slave node (core node index)
    int32_t segment = -1;   ///< the segment it penetrates (index into the master surface)
  };
  bool measured = false;  ///< set by a plugin that measured (false: it does not measure)
  /// Depths up to floor_fraction x (contact thickness, or the segment's size where that is 0)
  /// are not counted (round-off of touching surfaces).
  double floor_fraction = 0.0;
  Side side[2];
};

/// LS-DYNA's IGNORE 0 at t = 0: the slave nodes a penalty contact finds inside its partner
/// surface are moved onto it (at the contact thickness) before the first cycle, so that the
/// run starts touching, not penetrated. The core asks each contact once, before the first
/// element pass of a fresh run (never on a restart), applies the moves to the current and the
/// reference coordinates (no strain, no energy) and rebuilds the surfaces.
struct InitialMoves {
  /// in: [n_nodes] non-zero for a node the core will not move (an SPC or *NODE TC, a prescribed
  /// motion, a tie, a rigid body): such a node is reported (Move::held) and left where it is.
  const uint8_t* held = nullptr;
  /// in: rounds of the passes at most (a move may push a node of the other side in; each round
  /// measures again on the moved geometry).
  int32_t max_rounds = 4;
  struct Move {
    int32_t node = -1;      ///< slave node (core node index)
    int32_t side = 0;       ///< 0: a node of surface a (all nodes of a single surface), 1: of b
    int32_t segment = -1;   ///< the master segment it penetrates (index into the other surface)
    int32_t round = 0;      ///< the round that found it (0 first)
    double depth = 0.0;     ///< its penetration, as force() measures it [length]
    double d[3] = {0, 0, 0};  ///< the move that puts it at the contact thickness [length]
    bool held = false;      ///< held[node]: not moved
  };
  std::vector<Move> moves;  ///< out, in the order found (a held node once per round)
};

/// Data of one cycle. Forces are ADDED to `force` (global frame); energies and bounds are out.
struct ContactStep {
  NodalView nodes;                 ///< x^n and v^{n-1/2}
  const double* mass = nullptr;    ///< [n_nodes] nodal mass (SOFT=1 stiffness, dt bound)
  double dt = 0.0;                 ///< last step dt^{n-1/2} [time]
  int64_t cycle = 0;
  double* force = nullptr;         ///< [3*n_nodes] in/out [force]
  /// out: energy of this interface this cycle (penalty work + friction dissipation) [energy]
  double sliding_energy = 0.0;
  /// out: step bound from the penalty stiffness, sqrt(m/k) per active pair (no TSSFAC) [time]
  double stable_dt = std::numeric_limits<double>::infinity();
  double resultant[3] = {0.0, 0.0, 0.0};  ///< out: total force on surface b (rcforc) [force]
  int32_t active_pairs = 0;               ///< out: penetrating pairs this cycle
  /// in: non-null only at the first force evaluation of a fresh run (cycle 0, t = 0): force()
  /// fills it (reading only: the forces are the same with or without it). Ignored elsewhere.
  InitialPenetration* initial = nullptr;
};

class Contact {
 public:
  virtual ~Contact() = default;
  /// One line saying what runs (search, stiffness option, friction law).
  virtual std::string describe() const = 0;
  /// Binds the surfaces (setup, and again after erosion changes them). May allocate.
  virtual void bind(const ContactSurface& a, const ContactSurface& b) = 0;
  /// True when candidates must be rebuilt: BSORT cycles have passed, or the largest nodal
  /// displacement since the last search has used up the capture margin.
  virtual bool needs_search(const ContactStep& s) const = 0;
  /// Candidate pairs by bucket sort, O(n); may grow its own lists (allocation allowed here).
  virtual Status search(const ContactStep& s) = 0;
  /// Penalty and friction forces of this cycle; no allocation.
  virtual Status force(ContactStep& s) = 0;
  /// The interface's own history that later cycles depend on (per-node records: the episode
  /// stiffness of SOFT = 1, the side, the friction spring, the last force), as doubles for the
  /// run state (restart). Search lists are not history: a restored contact searches afresh.
  /// false: the plugin keeps history it cannot give (the core then treats a restart as losing
  /// it, and refuses one where that would make energy).
  virtual bool save_state(std::vector<double>& out) const {
    out.clear();
    return false;
  }
  /// Takes back what save_state wrote, after bind() to the same surfaces; false (with `why`):
  /// it does not fit this interface.
  virtual bool restore_state(const std::vector<double>& in, std::string& why) {
    why = "this contact plugin keeps no restorable state";
    return in.empty();
  }
  /// The moves of IGNORE 0 (InitialMoves), computed at the positions s.nodes.x with the gap
  /// and contact thickness of force(); s.force is scratch, s.dt is 0. Called at most once,
  /// after bind() and before any search() or force(): the contact must be left as bind() left
  /// it (its next force() the same as without this call). false: it does not move nodes (the
  /// penalty then pushes what penetrates, as InitialPenetration reports).
  virtual bool initial_moves(const ContactStep& s, InitialMoves& out) {
    (void)s;
    out.moves.clear();
    return false;
  }
};

}  // namespace weft
