/// penalty_surface: node-to-segment penalty contact with Coulomb friction for
/// *CONTACT_AUTOMATIC_SURFACE_TO_SURFACE / _SINGLE_SURFACE / _NODES_TO_SURFACE and the ERODING
/// variants. LS-DYNA Theory Manual, "Contact-Impact Algorithm" (penalty method, friction,
/// bucket sort search). Units: the deck's consistent set.
///
/// Per slave node s and the candidate segment (bilinear quad, or triangle when node 3 == node 4)
/// whose contact envelope it lies deepest in (largest t_seg/2 - |x_s - x_c|: the nearest
/// segment where the thicknesses are equal; see force()):
///   projection x_c = sum_i N_i(xi, eta) x_i  (closest point, Newton on the natural coords,
///                                              clamped to the segment's edges),
///   contact thickness t_c = t_seg/2 + t_node/2  (shells; 0 for a solid face and a solid node;
///                                              t = SAST if given, else SFSAT x the shell's;
///                                              single surface under *CONTROL_CONTACT SSTHK 0,
///                                              LS-DYNA's default: at most 0.4 x the element's
///                                              shortest edge, ssthk_limits.h; SSTHK 1: actual),
///   penetration g = t_c - sigma (x_s - x_c).n  (interior point; sigma = side of a shell,
///                                              +1 for a solid face),
///                 g = t_c - |x_s - x_c|         (projection clamped to an edge: "edge contact",
///                                              normal along x_s - x_c, so strips slide past
///                                              each other's free edges without snagging),
///   normal force f = k g n on the slave, -N_i f on segment node i (momentum exact),
///   while g <= t_c + d_rel/2 (release depth; d_rel = sqrt(A_seg), for a solid face at most
///   the thickness V/A of its element).
/// Single surface: a slave node never pairs with the segments holding it, nor with the
///   segments of its own shell around it (find_own_neighbourhoods); interior nodes of solids
///   are no slave nodes (the core's surfaces hold segment nodes and free nodes only).
/// Stiffness (theory manual, penalty stiffness; SOFT=1 "soft constraint"):
///   SOFT=0: k = SLSFAC * SFS(slave side) * K_seg   (K_seg = ContactSurface::stiffness),
///   SOFT=1: k = max(SOFT0, SOFSCL * m_eff / dt^2),  m_eff = m_s m_c / (m_s + m_c),
///           m_c = 1 / sum_i N_i^2 / m_i (mass the contact point feels under the N_i split),
///           evaluated once per contact episode: in the cycle a slave node's contact starts
///           (its dt, m_eff and segment) and kept in the node's record until it releases. A
///           change of segment during the episode keeps it, or raises it to the new segment's
///           SOFT0 stiffness where that is larger (never lowers it). LS-DYNA words k1 as "from
///           the nodal masses and the solution time step", k1 ~ 1/dt^2 (halving dt quadruples
///           it; *CONTACT optional card DTSTIF fixes the dt it uses). Re-evaluating it every
///           cycle, as weft did, makes the penalty non-conservative whenever dt or m_eff drifts
///           while a pair is compressed: a rise of k by dk at penetration g puts dk g^2 / 2
///           into the pair that the interface work never booked (lead plate, SOFT 1, quarter
///           model: -0.060 J of the -0.048 J final sliding energy). Frozen, the episode's
///           spring is elastic: what it stores it returns. The contact step bound sqrt(m_eff/k)
///           keeps a frozen k stable if dt later grows.
/// Friction (theory manual, friction): mu = FSF [FD + (FS - FD) exp(-DC |v_rel,t|)];
///   elastic-plastic tangential spring of stiffness k: f_t* = f_t^{n-1} (onto the tangent
///   plane) - k v_rel,t dt; |f_t| <= mu f_n (slip) and <= VSF VC A_seg when VC > 0.
/// Damping: f_n += -(VDC/100) 2 sqrt(k m_eff) v_rel,n, never tensile.
/// Energy: the interface work -(F^{n-1} + F^n)/2 . (v_s - sum N_i v_i) dt (trapezoid), so an
/// elastic penalty stores and returns its energy and friction adds its dissipation.
/// One-sided (LS-DYNA's non-automatic *CONTACT_SURFACE_TO_SURFACE / _NODES_TO_SURFACE, SHLTHK 0):
///   t_c = 0 for shells too (no thickness offset: the contact surface is the mid-surface),
///   sigma = +1 always (the segment's normal from its node order: a node is pushed back to the
///   front side, never through to the back), no edge contact (g = -|x_s - x_c| < 0), and a
///   contact episode starts only if the node was on the front side one step ago (signed gap
///   sd - dt v_rel.n >= t_c, here 0): a node behind a segment that did not cross it from the front (it
///   came from the back, or started there) is not caught, so nodes pass through a surface
///   whose normals face away from them. Once caught, the node is held until it backs out or
///   goes deeper than the release depth d_rel/2.
/// One-sided single surface (LS-DYNA's non-automatic *CONTACT_SINGLE_SURFACE, type 4): the
///   oriented capture above (front side only, from the front, no edge contact), with the shell
///   thickness offset kept (t_c = t_seg/2 + t_node/2 as for the automatic type 13): LS-DYNA's
///   SHLTHK governs only its surface-to-surface and node-to-surface types, and *CONTROL_CONTACT
///   SSTHK names "single surface contact logic-types 4, 13, 15 and 26" as the ones that take
///   shell thickness (keyword manual, as ansys/pydyna quotes it). What makes type 4 differ from
///   type 13 is the orientation: the automatic types "are non-oriented, meaning they can detect
///   penetration coming from either side of a shell element" (LS-DYNA user's guide, "Contact
///   types", dynasupport.com), the others are oriented. The search (bucket sort, own
///   neighbourhood left out) is weft's one for both: LS-DYNA's type 4 finds its pairs by an
///   older nodal search, a difference in the cost of the search, not in the contact it finds
///   where both find the pair. The core orients part-given segments (*CONTROL_CONTACT ORIEN;
///   core/src/contact/segment_orientation.h) before the plugin sees them.
/// SOFT = 2 replaces the node passes by the segment-to-segment integration of
/// segment_penalty.h (the search trigger and capture margin stay the ones here).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <omp.h>

#include "geometry.h"
#include "point_grid.h"
#include "segment_frame.h"
#include "segment_penalty.h"
#include "ssthk_limits.h"
#include "weft/plugin.h"

namespace {

using namespace penalty_surface;

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

class PenaltySurface final : public weft::Contact {
 public:
  static std::string summary() {
    return "node-to-segment penalty contact (two-way surface to surface, single surface, nodes "
           "to surface, eroding), SOFT 0/1, Coulomb friction FS/FD/DC/VC, bucket sort";
  }
  static std::vector<std::string> keywords() {
    return {"*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE", "*CONTACT_AUTOMATIC_SINGLE_SURFACE",
            "*CONTACT_AUTOMATIC_NODES_TO_SURFACE", "*CONTACT_ERODING_SURFACE_TO_SURFACE",
            "*CONTACT_ERODING_SINGLE_SURFACE", "*CONTACT_ERODING_NODES_TO_SURFACE",
            // LS-DYNA's non-automatic types: one-sided (ContactConfig::one_sided); the single
            // surface one (type 4) with its shell thickness offset.
            "*CONTACT_SURFACE_TO_SURFACE", "*CONTACT_NODES_TO_SURFACE", "*CONTACT_SINGLE_SURFACE"};
  }
  static weft::ParamSpec params() {
    const double inf = INFINITY;
    weft::ParamSpec s;
    // Infinite bounds print open ("[0, inf)"), as resolve_params words them.
    auto add = [&s](const char* name, const char* meaning, const char* unit, double lo, double hi,
                    double fallback, bool lo_open = false) {
      s.add(name, meaning, unit, lo, hi, fallback, lo_open || std::isinf(lo), std::isinf(hi));
    };
    // Card 1 (surfaces: read by the core, declared so that decks validate and docs list them).
    add("SURFA", "surface A id (slave side)", "id", -inf, inf, 0.0);
    add("SURFB", "surface B id (master side; ignored for single surface)", "id", -inf, inf, 0.0);
    add("SURFATYP", "SURFA type: 0 segment set, 1 shell set, 2 part set, 3 part, 4 node set, 5 all",
          "flag", 0.0, 7.0, 0.0);
    add("SURFBTYP", "SURFB type (as SURFATYP)", "flag", 0.0, 7.0, 0.0);
    add("SABOXID", "box limiting surface A (read by the core)", "id", -inf, inf, 0.0);
    add("SBBOXID", "box limiting surface B (read by the core)", "id", -inf, inf, 0.0);
    add("SAPR", "surface A data in the interface force file (read by the core)", "flag", 0.0,
          2.0, 0.0);
    add("SBPR", "surface B data in the interface force file (read by the core)", "flag", 0.0,
          2.0, 0.0);
    // Card 2.
    add("FS", "static coefficient of friction", "ratio", 0.0, inf, 0.0);
    add("FD", "dynamic coefficient of friction (<= FS)", "ratio", 0.0, inf, 0.0);
    add("DC", "exponential decay coefficient: mu = FD + (FS - FD) exp(-DC |v_rel|)",
          "time/length", 0.0, inf, 0.0);
    add("VC", "viscous friction coefficient: friction shear capped at VC x segment area; 0 = "
                "no cap", "stress", 0.0, inf, 0.0);
    add("VDC", "normal viscous damping in percent of critical", "percent", 0.0, 100.0, 0.0);
    add("PENCHK", "penetration check option (refused by the reader unless 0: weft releases beyond its own depth limit)", "flag",
          0.0, 5.0, 0.0);
    add("BT", "birth time (applied by the core)", "time", -inf, inf, 0.0);
    add("DT", "death time (applied by the core)", "time", -inf, inf, 1e20);
    // Card 3.
    add("SFSA", "penalty scale of surface A (slave side)", "ratio", 0.0, inf, 1.0);
    add("SFSB", "penalty scale of surface B", "ratio", 0.0, inf, 1.0);
    add("SAST", "contact thickness of surface A shells, overrides the shell thickness; 0 = use "
                  "it", "length", 0.0, inf, 0.0);
    add("SBST", "contact thickness of surface B shells (as SAST)", "length", 0.0, inf, 0.0);
    add("SFSAT", "scale on the shell thickness of surface A", "ratio", 0.0, inf, 1.0);
    add("SFSBT", "scale on the shell thickness of surface B", "ratio", 0.0, inf, 1.0);
    add("FSF", "Coulomb friction scale factor", "ratio", 0.0, inf, 1.0);
    add("VSF", "viscous friction scale factor (on VC)", "ratio", 0.0, inf, 1.0);
    // Card A.
    add("SOFT", "stiffness: 0 segment based on the material, 1 soft constraint (nodal mass / "
                  "dt^2), 2 segment to segment (pressure integrated over segment overlaps, "
                  "frictionless)", "flag", 0.0, 2.0, 0.0);
    add("SOFSCL", "scale of the SOFT=1 stiffness SOFSCL m_eff / dt^2; weft evaluates it with the "
                    "dt and m_eff of the cycle a node's contact starts and keeps it until the node "
                    "releases (raised, never lowered, to a new segment's SOFT=0 stiffness), so "
                    "the penalty stays conservative while dt changes", "ratio", 0.0, inf, 0.1);
    add("LCIDAB", "load curve for SOFT=2 airbag contact (not implemented)", "id", 0.0, inf, 0.0);
    add("MAXPAR", "search box enlargement factor (boxes grow by (MAXPAR-1) x segment size)",
          "ratio", 1.0, inf, 1.025);
    add("SBOPT", "SOFT=2 segment options (refused by the reader unless at its default)", "flag", 0.0, 5.0, 2.0);
    add("DEPTH", "search depth: up to 4 x DEPTH candidate segments per slave node", "count",
          1.0, inf, 2.0);
    add("BSORT", "cycles between bucket sorts; 0 = automatic: when the nodes have moved half "
                   "the capture margin (MARGIN x the reference edge length) or a node's best "
                   "segment could have been cut from its DEPTH list; > 0: also every BSORT cycles",
        "count", 0.0, inf, 0.0);
    // weft's own search setting: no LS-DYNA card has it, so no deck sets it (the reader fills
    // the cards' fields only); tests and benchmarks do.
    add("MARGIN", "weft only, not a deck field: capture margin of the bucket sort / the "
                    "reference edge length (1st percentile of the master segments' edges in "
                    "the reference geometry); trades searches against list length (time), not "
                    "results: the segment choice does not depend on it",
        "ratio", 0.0, inf, kMarginFraction, true);
    // Off by default: on the bench's bullet-on-layers decks 40-70 % of the nodes move a
    // quarter margin between searches, and the incremental search was 0-4 % slower there
    // (bench/README.md, search15).
    add("INCR", "weft only, not a deck field: 1 = incremental bucket sort (a search remakes the "
                  "boxes and candidate lists of what moved a quarter margin since they were "
                  "made), 0 = every search remakes all of them; time, not results",
        "flag", 0.0, 1.0, 0.0);
    add("WARM", "weft only, not a deck field: 1 = force() projects each slave node's segment of "
                  "the last cycle first, so the bounds pass over more of its other candidates; "
                  "0 = in list order; time, not results", "flag", 0.0, 1.0, 1.0);
    add("CUT", "weft only, not a deck field: 1 = a full search cuts a candidate list of more "
                 "than 4 x DEPTH segments to those of least distance bound, unprojected; 0 = to "
                 "those of least distance (projected); time, not results", "flag", 0.0, 1.0, 1.0);
    add("FRCFRQ", "cycles between friction updates (refused by the reader unless 1: weft updates every cycle)", "count", 0.0,
          inf, 1.0);
    // *CONTROL_CONTACT.
    add("SLSFAC", "penalty scale for SOFT=0 (*CONTROL_CONTACT)", "ratio", 0.0, inf, 0.1, true);
    add("SSTHK", "single surface shell contact thickness (*CONTROL_CONTACT): 0 at most 0.4 x "
                 "the element's shortest edge (reference geometry) unless SAST gives one, 1 the "
                 "actual thickness", "flag", 0.0, 1.0, 0.0);
    add("PENOPT", "penalty option (*CONTROL_CONTACT): 1-3 segment stiffness per slave node as "
                  "LS-DYNA's default; 4, 5 spread over the slave node's area facing the other "
                  "surface (passes the contact patch test)", "flag", 1.0, 5.0, 1.0);
    return s;
  }

  static std::vector<std::string> check(const weft::ContactConfig& c) {
    const weft::Params& p = c.fields;
    std::vector<std::string> e;
    const double fs = p.get_or("FS", 0.0), fd = p.get_or("FD", 0.0);
    if (fd > fs)
      e.push_back(fmt("FD = %g must not exceed FS = %g (mu = FD + (FS - FD) exp(-DC v))", fd, fs));
    const double soft = p.get_or("SOFT", 0.0);
    if (soft != 0.0 && soft != 1.0 && soft != 2.0)
      e.push_back(fmt("SOFT = %g must be 0, 1 or 2", soft));
    if (soft == 2.0) {
      // What the segment-to-segment pass (segment_penalty.h) does not model is refused, not
      // ignored.
      if (std::max(fs, fd) > 0.0)
        e.push_back(fmt("SOFT = 2 with friction (FS = %g, FD = %g) not implemented: weft's "
                        "segment-to-segment contact is frictionless", fs, fd));
      if (p.get_or("VDC", 0.0) > 0.0)
        e.push_back(fmt("SOFT = 2 with VDC = %g not implemented", p.get_or("VDC", 0.0)));
      if (c.single_surface || c.nodes_to_surface)
        e.push_back("SOFT = 2 is implemented for surface-to-surface contacts only");
      if (c.eroding)
        e.push_back("SOFT = 2 with an eroding contact not implemented: the free nodes that "
                    "erosion leaves would not contact (use SOFT = 0 or 1)");
    }
    const double ssthk = p.get_or("SSTHK", 0.0);
    if (ssthk != 0.0 && ssthk != 1.0) e.push_back(fmt("SSTHK = %g must be 0 or 1", ssthk));
    if (p.get_or("LCIDAB", 0.0) != 0.0)
      e.push_back(fmt("LCIDAB = %g (airbag contact curve) not implemented", p.get_or("LCIDAB", 0)));
    const double depth = p.get_or("DEPTH", 2.0);
    if (depth != std::floor(depth)) e.push_back(fmt("DEPTH = %g must be an integer", depth));
    const double bsort = p.get_or("BSORT", 0.0);
    if (bsort != std::floor(bsort)) e.push_back(fmt("BSORT = %g must be an integer", bsort));
    if (c.single_surface && c.nodes_to_surface)
      e.push_back("a single-surface contact cannot also be nodes to surface");
    if (c.one_sided && !c.single_surface) {
      // The one-sided (non-automatic) surface-to-surface and node-to-surface types take no
      // shell thickness (SHLTHK 0): a thickness option would change nothing, so it is refused
      // rather than ignored. The single surface type 4 takes the thickness (see the top).
      for (const char* f : {"SAST", "SBST"})
        if (p.get_or(f, 0.0) != 0.0)
          e.push_back(fmt((std::string(f) + " = %g not implemented for the non-automatic (one-sided) "
                           "contact: it ignores shell thickness (SHLTHK 0)").c_str(), p.get_or(f, 0.0)));
      for (const char* f : {"SFSAT", "SFSBT"})
        if (p.get_or(f, 1.0) != 1.0)
          e.push_back(fmt((std::string(f) + " = %g not implemented for the non-automatic (one-sided) "
                           "contact: it ignores shell thickness (SHLTHK 0)").c_str(), p.get_or(f, 1.0)));
    }
    if (c.one_sided) {
      if (soft == 2.0)
        e.push_back("SOFT = 2 not implemented for the non-automatic (one-sided) contact");
      if (c.eroding) e.push_back("one-sided eroding contact not implemented");
    }
    return e;
  }

  explicit PenaltySurface(const weft::ContactConfig& c)
      : single_(c.single_surface), eroding_(c.eroding), one_way_(c.nodes_to_surface),
        one_sided_(c.one_sided) {
    const weft::Params& p = c.fields;
    const weft::ParamSpec spec = params();
    auto get = [&](const char* name) { return p.get_or(name, spec.find(name)->fallback); };
    fs_ = get("FS");
    fd_ = get("FD");
    dc_ = get("DC");
    vc_ = get("VC") * get("VSF");
    vdc_ = get("VDC");
    fsf_ = get("FSF");
    sfs_[0] = get("SFSA");
    sfs_[1] = get("SFSB");
    sst_[0] = get("SAST");
    sst_[1] = get("SBST");
    sfst_[0] = get("SFSAT");
    sfst_[1] = get("SFSBT");
    ssthk_ = static_cast<int>(get("SSTHK"));
    soft_ = static_cast<int>(get("SOFT"));
    sofscl_ = get("SOFSCL");
    maxpar_ = get("MAXPAR");
    max_candidates_ = std::clamp(4 * static_cast<int>(get("DEPTH")), 1, kMaxCandidates);
    const int bsort = static_cast<int>(get("BSORT"));
    bsort_ = bsort;
    margin_fraction_ = get("MARGIN");
    incremental_ = get("INCR") != 0.0;
    warm_order_ = get("WARM") != 0.0;
    cut_by_bound_ = get("CUT") != 0.0;
    slsfac_ = get("SLSFAC");
    area_weighted_ = get("PENOPT") >= 4.0;
    if (soft_ == 2) {
      SegmentPenalty::Settings st;
      st.slsfac = slsfac_;
      st.maxpar = maxpar_;
      st.release_fraction = kReleaseFraction;
      for (int k = 0; k < 2; ++k) {
        st.sfs[k] = sfs_[k];
        st.shell_thickness[k] = sst_[k];
        st.thickness_scale[k] = sfst_[k];
      }
      seg_ = std::make_unique<SegmentPenalty>(st);
    }
  }

  ~PenaltySurface() override {
    if (std::getenv("WEFT_CONTACT_STATS"))
      std::fprintf(stderr,
                   "penalty_surface: %lld full and %lld incremental searches, %lld boxes and %lld "
                   "lists remade incrementally, %lld list patches, %lld lists remade in force(), "
                   "%lld projections in force(), %lld filling cut lists; eroding fallback: %lld "
                   "nodes held, %lld of them late catches (held with an offset)\n",
                   static_cast<long long>(stats_.full), static_cast<long long>(stats_.incremental),
                   static_cast<long long>(stats_.reboxed), static_cast<long long>(stats_.relisted),
                   static_cast<long long>(stats_.patched),
                   static_cast<long long>(stats_.force_relisted.load()),
                   static_cast<long long>(stats_.projected),
                   static_cast<long long>(stats_.list_projected.load()),
                   static_cast<long long>(stats_.fallback_held),
                   static_cast<long long>(stats_.late_caught));
  }

  std::string describe() const override {
    char buf[800];
    std::snprintf(buf, sizeof buf,
                  "penalty_surface: %s%s%s%s, %s, bucket sort on motion (BSORT %d), SOFT=%d (SLSFAC %g SFSA %g SFSB %g%s), friction mu = %g [%g + (%g - "
                  "%g) exp(-%g v)]%s, VDC %g %%",
                  eroding_ ? "eroding " : "",
                  !one_sided_ ? "" : single_ ? "one-sided (oriented segments, shells offset by t/2) "
                                             : "one-sided (oriented segments, no shell offset) ",
                  single_ ? "single surface" : (one_way_ ? "nodes to surface" : "two-way surface "
                                                                                "to surface"),
                  !single_ ? ""
                  : sst_[0] > 0.0 ? " (shell contact thickness SAST)"
                  : ssthk_ == 0 ? " (shell contact thickness min(t, 0.4 x shortest edge): SSTHK 0)"
                                : " (actual shell thickness: SSTHK 1)",
                  soft_ == 2 ? "segment to segment (overlap-integrated pressure)" : "node to segment",
                  bsort_, soft_, slsfac_, sfs_[0], sfs_[1], soft_ == 1 ? ", max with SOFSCL m/dt^2 of the contact episode" : "",
                  fsf_, fd_, fs_, fd_, dc_, vc_ > 0 ? ", capped at VC A" : "", vdc_);
    return buf;
  }

  void bind(const weft::ContactSurface& a, const weft::ContactSurface& b) override {
    // Keep the per-node history (side, friction spring, last force) of nodes that stay in the
    // interface, so that re-binding after erosion does not let nodes pop through.
    const std::vector<Slave> old_slaves = std::move(slaves_);
    const std::vector<Pass> old_passes = passes_;
    surf_[0] = a;
    surf_[1] = b;
    // Which surfaces an erosion has changed (surf_eroded_, the fallback in force()): a re-bind
    // whose segments differ from the last bind's on that side.
    for (int side = 0; side < 2; ++side) {
      const uint64_t sig = segment_signature(surf_[side]);
      if (!old_slaves.empty() && eroding_ && sig != surf_sig_[side]) surf_eroded_[side] = true;
      surf_sig_[side] = sig;
    }
    // SSTHK 0: the single surface's shell contact thickness limited by its element's edges
    // (ssthk_limits.h), unless SAST gives it.
    for (int side = 0; side < 2; ++side) {
      seg_cap_[side].clear();
      node_cap_[side].clear();
    }
    if (limits_thickness()) ssthk_limits(surf_[0], seg_cap_[0], node_cap_[0]);
    // Without the core's edges (a caller that gives no min_edge): from the reference
    // coordinates at the first search (search()).
    caps_pending_ = limits_thickness() && !surf_[0].min_edge;
    for (int side = 0; side < 2; ++side) {
      const weft::ContactSurface& sf = surf_[side];
      has_solid_[side] = false;
      for (int32_t g = 0; g < sf.n_segments && !has_solid_[side]; ++g)
        has_solid_[side] = !(sf.thickness && sf.thickness[g] > 0.0);
      std::vector<int32_t>& start = node_segment_start_[side];
      std::vector<int32_t>& segs = node_segments_[side];
      start.assign(has_solid_[side] ? static_cast<size_t>(sf.n_nodes) + 1 : 0, 0);
      segs.clear();
      if (!has_solid_[side]) continue;
      int32_t top = -1;
      for (int32_t i = 0; i < sf.n_nodes; ++i) top = std::max(top, sf.nodes[i]);
      for (int32_t g = 0; g < 4 * sf.n_segments; ++g) top = std::max(top, sf.segments[g]);
      std::vector<int32_t> local_of(static_cast<size_t>(top) + 1, -1);
      for (int32_t i = 0; i < sf.n_nodes; ++i) local_of[sf.nodes[i]] = i;
      // Counting sort of (segment, corner) by node; segments stay in increasing order.
      for (int pass = 0; pass < 2; ++pass) {
        std::vector<int32_t> fill;
        if (pass == 1) {
          for (int32_t i = 0; i < sf.n_nodes; ++i) start[i + 1] += start[i];
          segs.assign(static_cast<size_t>(start[sf.n_nodes]), -1);
          fill.assign(start.begin(), start.end() - 1);
        }
        for (int32_t g = 0; g < sf.n_segments; ++g) {
          if (sf.thickness && sf.thickness[g] > 0.0) continue;
          const int32_t* q = sf.segments + 4 * g;
          for (int c = 0; c < 4; ++c) {
            if (c == 3 && q[3] == q[2]) break;
            const int32_t l = local_of[q[c]];
            if (l < 0) continue;
            if (pass == 0) ++start[l + 1];
            else segs[fill[l]++] = g;
          }
        }
      }
    }
    passes_.clear();
    slaves_.clear();
    auto add_pass = [&](int slave, int master) {
      const weft::ContactSurface& ss = surf_[slave];
      Pass p;
      p.slave = slave;
      p.master = master;
      p.first = static_cast<int32_t>(slaves_.size());
      p.scale = sfs_[slave];
      p.exclude_own = single_;
      for (int32_t i = 0; i < ss.n_nodes; ++i) {
        Slave s;
        s.node = ss.nodes[i];
        s.local = i;
        slaves_.push_back(s);
      }
      p.count = static_cast<int32_t>(slaves_.size()) - p.first;
      passes_.push_back(p);
    };
    if (single_) {
      add_pass(0, 0);
    } else {
      add_pass(0, 1);
      if (!one_way_) add_pass(1, 0);
    }
    // A re-bind (not the first bind) of an eroding contact: every node's next penetration is
    // checked for a jump made by the newly exposed faces (Slave::g_offset).
    if (!old_slaves.empty() && eroding_)
      for (Slave& s : slaves_) s.rebound = true;
    // Carry history over by (pass, node id).
    int32_t max_node = -1;
    for (const Slave& s : old_slaves) max_node = std::max(max_node, s.node);
    if (max_node >= 0 && old_passes.size() == passes_.size()) {
      std::vector<int32_t> where(static_cast<size_t>(max_node) + 1, -1);
      for (size_t pi = 0; pi < passes_.size(); ++pi) {
        const Pass& op = old_passes[pi];
        for (int32_t k = op.first; k < op.first + op.count; ++k) where[old_slaves[k].node] = k;
        const Pass& np = passes_[pi];
        for (int32_t k = np.first; k < np.first + np.count; ++k) {
          Slave& s = slaves_[k];
          if (s.node > max_node || where[s.node] < 0) continue;
          const Slave& o = old_slaves[where[s.node]];
          s.in_contact = o.in_contact;
          s.contact_normal = o.contact_normal;
          s.f_prev = o.f_prev;
          s.f_tangent = o.f_tangent;
          s.k_episode = o.k_episode;
          s.gap = o.gap;
          s.g_offset = o.g_offset;
          // The old segment index means nothing in the new surface: no energy booking with it.
          s.segment = -1;
        }
        for (int32_t k = op.first; k < op.first + op.count; ++k) where[old_slaves[k].node] = -1;
      }
    }
    slave_node_.resize(slaves_.size());
    slave_local_.resize(slaves_.size());
    for (size_t k = 0; k < slaves_.size(); ++k) {
      slave_node_[k] = slaves_[k].node;
      slave_local_[k] = slaves_[k].local;
    }
    candidates_.assign(slaves_.size() * static_cast<size_t>(max_candidates_), -1);
    left_out_.assign(slaves_.size() * static_cast<size_t>(kLeftOut), -1);
    left_out_count_.assign(slaves_.size(), -1);
    left_out_ref_.assign(slaves_.size(), 0.0);
    candidate_count_.assign(slaves_.size(), 0);
    last_best_.assign(slaves_.size(), -1);
    excluded_.assign(slaves_.size(), std::numeric_limits<double>::infinity());
    d_ref_.assign(slaves_.size(), 0.0);
    x_list_.assign(3 * slaves_.size(), 0.0);
    out_.assign(slaves_.size(), SlaveOut{});
    solid_diag_max_.assign(passes_.size(), 0.0);
    // Nodes whose motion uses up the capture margin: every node of both surfaces.
    tracked_.clear();
    for (int k = 0; k < 2; ++k)
      for (int32_t i = 0; i < surf_[k].n_nodes; ++i) tracked_.push_back(surf_[k].nodes[i]);
    for (int k = 0; k < 2; ++k)
      for (int32_t s = 0; s < surf_[k].n_segments; ++s)
        for (int c = 0; c < 4; ++c) tracked_.push_back(surf_[k].segments[4 * s + c]);
    std::sort(tracked_.begin(), tracked_.end());
    tracked_.erase(std::unique(tracked_.begin(), tracked_.end()), tracked_.end());
    x_at_search_.assign(3 * tracked_.size(), 0.0);
    const size_t top = tracked_.empty() ? 0 : static_cast<size_t>(tracked_.back()) + 1;
    x_box_.assign(3 * top, 0.0);
    moved_.assign(top, 0);
    disp_.assign(3 * top, 0.0);
    searched_ = false;
    ++search_epoch_;
    own_ready_ = false;
    grids_.resize(passes_.size());
    moved_grids_.assign(passes_.size(), SegmentGrid{});
    stale_.assign(passes_.size(), {});
    stale_list_.assign(passes_.size(), {});
    if (seg_) seg_->bind(a, b);
  }

  // Candidate lists as Verlet lists with a skin. Each master segment's box was made from its
  // nodes' box positions x_box_ (the positions at the search that last remade a box of theirs),
  // each slave node's list at its list position x_list_ (the search or force() cycle that made
  // it) from those boxes. D_box = the largest displacement of a node from its box position,
  // D_list = the largest of a slave node from its list position: a segment's points are convex
  // combinations of its nodes, so a node-segment distance has changed since the pair was last
  // looked at by at most D_list + D_box.
  //  - A segment whose inflated box did not hold the node lay more than t_seg/2 + t_node/2 +
  //    margin from it: it stays beyond t_seg/2 + t_node/2, out of contact, while D_list + D_box
  //    + the growth of the half thicknesses (since the full search, whose thicknesses inflate
  //    every box) stays under the margin. needs_search() asks for a search then.
  //  - A list cut to K (DEPTH) left out segments of key >= excluded_[k]. force() checks every
  //    cycle that none of them can have become the node's segment (the least key), nor be in
  //    reach of a node it passes over: excluded_[k] - the drift of the keys since the list was
  //    made (d_ref_[k] up to the search, 2 x the largest displacement since it + the change of
  //    t_seg / 2 after) > the best key found (or the reach); where that fails it rebuilds that
  //    node's list at once from the search's grid and chooses again. Checking this in
  //    needs_search() for all nodes at once (with the best key of the search) asked for a
  //    search every 1-2 cycles on the bullet runs: stacked layers give many nodes near-equal
  //    candidates at the cut.
  // The margin is MARGIN (a quarter) x the reference edge (reference_edge()), fixed for the
  // bind, so distortion does not shrink it (once: the current smallest edge). BSORT > 0
  // also searches every BSORT cycles; BSORT = 0 searches only on motion (weft also searched
  // every 10 cycles; on the bullet runs motion asked first, every 3-7 cycles). What a search
  // remakes: search() (incremental: only what moved more than kRefreshFraction x the margin).
  bool needs_search(const weft::ContactStep& s) const override {
    if (!searched_) return true;
    if (bsort_ > 0 && s.cycle - last_search_cycle_ >= bsort_) return true;
    double grow_seg = 0.0, change_seg = 0.0, grow_node = 0.0;
    thickness_change(grow_seg, change_seg, grow_node);
    // force() of this cycle takes these three instead of a second pass (ThicknessChange).
    thickness_memo_ = {grow_seg, change_seg, grow_node, s.cycle, search_epoch_, true};
    // Most cycles the box of the displacements alone shows that no pair can have used up the
    // margin (motion_bound: an upper bound of frame_motion().total(), one pass over the nodes
    // instead of two); the exact motion is made only where it does not. The same answer
    // either way (IEEE addition is monotone: bound + grow < margin implies total + grow <
    // margin), so the searches fall on the same cycles (issue 9, cont24).
    double lo[3], hi[3];
    motion_box(s.nodes.x, lo, hi);
    if (motion_bound(lo, hi) + grow_seg + grow_node < margin_) return false;
    return motion_from_box(s.nodes.x, lo, hi).total() + grow_seg + grow_node >= margin_;
  }
  // The motion since the boxes and lists were made, in a common frame: a translation u of
  // every position changes no distance, so a pair's distance has changed by at most
  // |dl_k - u| + max_j |db_j - u| for any u, dl = x - x_list (the slave node), db = x - x_box
  // (the segment's nodes). u = the centre of the box of all displacements: where the slug
  // moves d and the layers stand, the bound is d instead of 2 d (searches half as often).
  struct Motion {
    V3 u;                     // the frame's translation
    double list = 0.0;        // largest |dl - u| of a live slave node (1 + 1e-9: round-off)
    double box = 0.0;         // largest |db - u| of a segment node
    double total() const { return list + box; }
  };
  // frame_motion's two passes: the box of all displacements (motion_box), then their largest
  // distances from its centre (motion_from_box).
  // (The slaves' node and local indices from their compact copies: a Slave record is three
  // cache lines, and these passes run every cycle over every slave node.)
  template <class F>
  void each_list(const double* x, F&& f) const {
    for (const Pass& p : passes_) {
      const weft::ContactSurface& ss = surf_[p.slave];
      for (int32_t k = p.first; k < p.first + p.count; ++k) {
        if (ss.node_alive && !ss.node_alive[slave_local_[k]]) continue;
        f(load(x, slave_node_[k]) - load(x_list_.data(), k));
      }
    }
  }
  template <class F>
  void each_box(const double* x, F&& f) const {
    for (const int32_t i : tracked_) f(load(x, i) - load(x_box_.data(), i));
  }
  void motion_box(const double* x, double (&lo)[3], double (&hi)[3]) const {
    for (int q = 0; q < 3; ++q) {
      lo[q] = INFINITY;
      hi[q] = -INFINITY;
    }
    auto extend = [&](V3 d) {
      const double c[3] = {d.x, d.y, d.z};
      for (int q = 0; q < 3; ++q) {
        lo[q] = std::min(lo[q], c[q]);
        hi[q] = std::max(hi[q], c[q]);
      }
    };
    each_list(x, extend);
    each_box(x, extend);
  }
  // An upper bound of motion_from_box(x, lo, hi).total() from the box alone: every
  // displacement d lies in [lo, hi] (the same computed bits), so each component of the
  // computed d - u is at most (1 + eps) max(hi - u, u - lo) in magnitude, and each of the two
  // terms of total() at most the length h of that vector (1 + 1e-9, as there); the factor
  // 1 + 1e-11 covers the few roundings of h and of the terms' sum (each 1e-16 relative), the
  // 1e-150 what underflow of a square could lose.
  double motion_bound(const double (&lo)[3], const double (&hi)[3]) const {
    if (!(lo[0] <= hi[0])) return 0.0;
    double h2 = 0.0;
    for (int q = 0; q < 3; ++q) {
      const double u = 0.5 * (lo[q] + hi[q]);
      const double h = std::max(hi[q] - u, u - lo[q]);
      h2 += h * h;
    }
    return 2.0 * std::sqrt(h2) * (1.0 + 1e-9) * (1.0 + 1e-11) + 1e-150;
  }
  Motion motion_from_box(const double* x, const double (&lo)[3], const double (&hi)[3]) const {
    Motion m;
    if (!(lo[0] <= hi[0])) return m;
    m.u = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    double l2 = 0.0, b2 = 0.0;
    each_list(x, [&](V3 d) { l2 = std::max(l2, dot(d - m.u, d - m.u)); });
    each_box(x, [&](V3 d) { b2 = std::max(b2, dot(d - m.u, d - m.u)); });
    m.list = std::sqrt(l2) * (1.0 + 1e-9);
    m.box = std::sqrt(b2) * (1.0 + 1e-9);
    return m;
  }
  Motion frame_motion(const double* x) const {
    double lo[3], hi[3];
    motion_box(x, lo, hi);
    return motion_from_box(x, lo, hi);
  }

  // Calls f(length) for every non-zero edge of the live master segments at the positions x.
  template <class F>
  void for_each_master_edge(const double* x, F&& f) const {
    for (const Pass& p : passes_) {
      const weft::ContactSurface& m = surf_[p.master];
      for (int32_t g = 0; g < m.n_segments; ++g) {
        if (m.alive && !m.alive[g]) continue;
        const int32_t* sg = m.segments + 4 * g;
        const int ne = sg[2] == sg[3] ? 3 : 4;
        for (int k = 0; k < ne; ++k) {
          const double l = norm(load(x, sg[(k + 1) % ne]) - load(x, sg[k]));
          if (l > 0.0) f(l);
        }
      }
    }
  }

  // Smallest edge of the live master segments at the positions x (infinity where none).
  double smallest_master_edge(const double* x) const {
    double min_edge = std::numeric_limits<double>::infinity();
    for_each_master_edge(x, [&](double l) { min_edge = std::min(min_edge, l); });
    return min_edge;
  }

  // The edge length the capture margin is MARGIN x of: the kMarginPercentile percentile of
  // the edges of the live master segments at the positions x (the reference ones; 0 where
  // there are none). Of the current geometry at every search, as weft took it before, one
  // distorted element of the 12-layer bench (its edge 0.45 x the reference one) halved the
  // margin of the whole contact and doubled the searches; a percentile also keeps one small
  // element of a graded mesh from setting it. The margin's size costs time, never safety:
  // needs_search() asks for a search before any pair's distance can have changed by it.
  static constexpr double kMarginPercentile = 0.01;
  double reference_edge(const double* x) const {
    std::vector<double> edges;
    for_each_master_edge(x, [&](double l) { edges.push_back(l); });
    if (edges.empty()) return 0.0;
    const auto at = edges.begin() +
                    static_cast<std::ptrdiff_t>(kMarginPercentile * static_cast<double>(edges.size() - 1));
    std::nth_element(edges.begin(), at, edges.end());
    return *at;
  }

  // Largest displacement of a node of either surface since the search (1 + 1e-9: round-off).
  double max_displacement(const double* x) const {
    double d2 = 0.0;
    for (size_t k = 0; k < tracked_.size(); ++k) {
      const V3 d = load(x, tracked_[k]) - load(x_at_search_.data(), static_cast<int32_t>(k));
      d2 = std::max(d2, dot(d, d));
    }
    return std::sqrt(d2) * (1.0 + 1e-9);
  }
  // Change of the half contact thicknesses since the search (the core refreshes them as
  // shells thin or thicken): largest growth and largest change of a segment's, largest growth
  // of a node's.
  void thickness_change(double& grow_seg, double& change_seg, double& grow_node) const {
    for (int side = 0; side < 2; ++side) {
      const weft::ContactSurface& sf = surf_[side];
      if (sf.thickness && thickness_at_search_[side].size() == static_cast<size_t>(sf.n_segments))
        for (int32_t g = 0; g < sf.n_segments; ++g) {
          const double d = 0.5 * (contact_thickness(side, sf.thickness[g], seg_cap(side, g)) -
                                  thickness_at_search_[side][g]);
          grow_seg = std::max(grow_seg, d);
          change_seg = std::max(change_seg, std::abs(d));
        }
      if (sf.node_thickness &&
          node_thickness_at_search_[side].size() == static_cast<size_t>(sf.n_nodes))
        for (int32_t i = 0; i < sf.n_nodes; ++i)
          grow_node = std::max(grow_node, 0.5 * (contact_thickness(side, sf.node_thickness[i], node_cap(side, i)) -
                                                 node_thickness_at_search_[side][i]));
    }
  }

  // thickness_change() as needs_search() computed it in this cycle, where it did and no search
  // came between (issue 9: one pass a cycle over the segments and nodes instead of two). The
  // three maxima are functions of the current thicknesses and of thickness_at_search_ only:
  // the core refreshes the thicknesses (refresh_thickness) before its contact loop, never
  // between a contact's needs_search() and its force(), and search() and bind() change
  // search_epoch_ whenever thickness_at_search_ may have changed. So the memo holds the same
  // bits a fresh call would give; anything else (another cycle, another epoch, no
  // needs_search() since the last force()) computes afresh.
  struct ThicknessChange {
    double grow_seg = 0.0, change_seg = 0.0, grow_node = 0.0;
    int64_t cycle = -1;
    uint64_t epoch = 0;
    bool valid = false;
  };
  mutable ThicknessChange thickness_memo_;
  uint64_t search_epoch_ = 0;
  void cycle_thickness_change(int64_t cycle, double& grow_seg, double& change_seg,
                              double& grow_node) {
    const ThicknessChange& m = thickness_memo_;
    if (m.valid && m.cycle == cycle && m.epoch == search_epoch_) {
      grow_seg = std::max(grow_seg, m.grow_seg);
      change_seg = std::max(change_seg, m.change_seg);
      grow_node = std::max(grow_node, m.grow_node);
    } else {
      thickness_change(grow_seg, change_seg, grow_node);
    }
    thickness_memo_.valid = false;  // one force() per needs_search()
  }

  weft::Status search(const weft::ContactStep& s) override {
    const double* x = s.nodes.x;
    ++search_epoch_;  // thickness_at_search_ may change: no memo of thickness_change holds
    // The length scale of the round-off tolerances (the segment choice's rank bins, the
    // bounds' slack): half the smallest edge of the live master segments in the reference
    // configuration, taken at the first search after a bind. Of the current one at every
    // search, as weft took it, it changed with the cycles the searches fell on, that is with
    // the margin, and so did the choice of near-equal candidates; of the reference one a
    // restart finds the same.
    // The capture margin, taken at the same search (reference_edge()): MARGIN x a low
    // percentile of the reference edges of the live master segments.
    if (!searched_) {
      const double* x0 = s.nodes.x0 ? s.nodes.x0 : x;
      const double edge = smallest_master_edge(x0);
      length_scale_ = std::isfinite(edge) ? 0.5 * edge : 0.0;
      rank_bin_ = kRankBin * length_scale_;
      if (!(rank_bin_ > 0.0)) rank_bin_ = std::numeric_limits<double>::min();
      margin_ = margin_fraction_ * reference_edge(x0);
    }
    if (caps_pending_) {
      weft::ContactSurface sf = surf_[0];
      const std::vector<double> edges = shortest_edges(sf, s.nodes.x0 ? s.nodes.x0 : x);
      sf.min_edge = edges.data();
      ssthk_limits(sf, seg_cap_[0], node_cap_[0]);
      caps_pending_ = false;
    }
    if (single_ && !own_ready_) find_own_neighbourhoods(x);
    // Incremental (INCR 1) unless this is the first search of the bind, SOFT 2 (its own
    // search), or the half thicknesses grew by more than a quarter of the margin since the
    // full search (the boxes keep the full search's inflation; their growth uses up margin).
    // The margin is fixed for the bind, so every box keeps the inflation it was made with.
    bool full = !searched_ || !incremental_ || seg_;
    if (!full) {
      double grow_seg = 0.0, change_seg = 0.0, grow_node = 0.0;
      thickness_change(grow_seg, change_seg, grow_node);
      full = grow_seg + grow_node > 0.25 * margin_;
    }
    if (!full) full = !incremental_search(x);
    if (full) {
      ++stats_.full;
      for (const int32_t i : tracked_)
        for (int c = 0; c < 3; ++c) x_box_[3 * i + c] = x[3 * i + c];
      for (size_t k = 0; k < slaves_.size(); ++k)
        for (int c = 0; c < 3; ++c) x_list_[3 * k + c] = x[3 * slaves_[k].node + c];
      // SOFT 2's capture margin: half the smallest edge now (what the node passes' margin was).
      if (seg_) {
        const double min_edge = smallest_master_edge(x);
        seg_->search(x, std::isfinite(min_edge) ? 0.5 * min_edge : 0.0);
      } else
        for (size_t pi = 0; pi < passes_.size(); ++pi) build_candidates(pi, x);
      for (int side = 0; side < 2; ++side) {
        const weft::ContactSurface& sf = surf_[side];
        thickness_at_search_[side].resize(sf.thickness ? static_cast<size_t>(sf.n_segments) : 0);
        for (size_t g = 0; g < thickness_at_search_[side].size(); ++g)
          thickness_at_search_[side][g] = contact_thickness(side, sf.thickness[g], seg_cap(side, g));
        node_thickness_at_search_[side].resize(sf.node_thickness ? static_cast<size_t>(sf.n_nodes) : 0);
        for (size_t i = 0; i < node_thickness_at_search_[side].size(); ++i)
          node_thickness_at_search_[side][i] = contact_thickness(side, sf.node_thickness[i], node_cap(side, i));
      }
    }
    d_max_ = 0.0;
    for (size_t k = 0; k < tracked_.size(); ++k)
      for (int c = 0; c < 3; ++c) x_at_search_[3 * k + c] = x[3 * tracked_[k] + c];
    last_search_cycle_ = s.cycle;
    searched_ = true;
    return weft::Status::ok;
  }

  // The incremental search (INCR 1). Nodes that moved at least kRefreshFraction x the margin
  // from their box position take their position now as it, and the boxes of the segments they
  // hold are remade from the box positions (the grid of the pass is rebuilt from all boxes,
  // old and new: a few percent of a full search). Slave nodes that moved as far from their
  // list position get a new list (node_candidates, at their position now). The lists of the
  // others are patched for the remade boxes: a segment whose new box holds the node's list
  // position joins it, one whose box no longer does leaves it; where that needs a list cut to
  // K (DEPTH) to take a segment, the node gets a new list instead. So every list holds (at
  // least) the segments whose box holds the node's list position, as after a full search, and
  // needs_search()'s bound D_list + D_box holds for every pair. The remaining nodes keep their
  // list and its keys; those of a cut list drift by at most 2 x the largest displacement
  // since the last search, added to d_ref_. The segment choice is a strict order of the
  // candidates and does not depend on which far segments a list holds: the results are
  // bitwise the same as with a full search (test_contact_incremental). Returns false, having
  // changed nothing, where more than kFullFraction of the nodes moved: a full search is then
  // as cheap. A pass whose remade boxes since the full search are more than kFullFraction of
  // its segments gets one grid of all boxes again.
  static constexpr double kRefreshFraction = 0.25;
  static constexpr double kFullFraction = 0.8;
  bool incremental_search(const double* x) {
    const double r = kRefreshFraction * margin_;
    const double r2 = r * r;
    size_t moved_box = 0, moved_list = 0;
    for (const int32_t i : tracked_) {
      const V3 d = load(x, i) - load(x_box_.data(), i);
      moved_[i] = dot(d, d) >= r2;
      moved_box += moved_[i];
    }
    relist_.assign(slaves_.size(), 0);
    for (const Pass& p : passes_) {
      const weft::ContactSurface& ss = surf_[p.slave];
      for (int32_t k = p.first; k < p.first + p.count; ++k) {
        if (ss.node_alive && !ss.node_alive[slaves_[k].local]) continue;
        const V3 d = load(x, slaves_[k].node) - load(x_list_.data(), k);
        relist_[k] = dot(d, d) >= r2;
        moved_list += relist_[k];
      }
    }
    if (static_cast<double>(moved_box) > kFullFraction * static_cast<double>(tracked_.size()) ||
        static_cast<double>(moved_list) > kFullFraction * static_cast<double>(slaves_.size()))
      return false;

    ++stats_.incremental;
    // (own_drift holds for lists of a full search only: INCR 1 keeps the global bound.)
    std::fill(left_out_count_.begin(), left_out_count_.end(), -1);
    const double interval_drift = 2.0 * std::max(d_max_, max_displacement(x));
    double grow_seg = 0.0, change_seg = 0.0, grow_node = 0.0;
    thickness_change(grow_seg, change_seg, grow_node);
    for (const int32_t i : tracked_)
      if (moved_[i])
        for (int c = 0; c < 3; ++c) x_box_[3 * i + c] = x[3 * i + c];
    const double round_off = distance_round_off(x);
    reserve_scratch();
    for (size_t pi = 0; pi < passes_.size(); ++pi) {
      Pass& p = passes_[pi];
      const weft::ContactSurface& m = surf_[p.master];
      const weft::ContactSurface& ss = surf_[p.slave];
      std::vector<double>& boxes = boxes_[pi];
      // Boxes to remake: a live segment with a node that moved; the old box kept for the
      // patches (a list holding the segment has its node in it).
      reboxed_.clear();
      double extent = 0.0;
      for (int32_t g = 0; g < m.n_segments; ++g) {
        if (m.alive && !m.alive[g]) continue;
        const int32_t* sg = m.segments + 4 * g;
        if (!(moved_[sg[0]] || moved_[sg[1]] || moved_[sg[2]] || moved_[sg[3]])) continue;
        Rebox rb;
        rb.segment = g;
        for (int d = 0; d < 6; ++d) rb.old_box[d] = boxes[6 * g + d];
        const double half_seg =
            m.thickness && thickness_at_search_[p.master].size() == static_cast<size_t>(m.n_segments)
                ? 0.5 * thickness_at_search_[p.master][g]
                : 0.0;
        const double diag = make_box(p, g, x_box_.data(), half_seg, &boxes[6 * g]);
        if (!(m.thickness && m.thickness[g] > 0.0))
          solid_diag_max_[pi] = std::max(solid_diag_max_[pi], diag);
        for (int d = 0; d < 3; ++d)
          extent = std::max({extent, boxes[6 * g + 3 + d] - boxes[6 * g + d],
                             rb.old_box[3 + d] - rb.old_box[d]});
        reboxed_.push_back(rb);
      }
      stats_.reboxed += reboxed_.size();
      if (!reboxed_.empty()) {
        std::vector<int32_t>& sl = stale_list_[pi];
        for (const Rebox& rb : reboxed_)
          if (!stale_[pi][rb.segment]) {
            stale_[pi][rb.segment] = 1;
            sl.push_back(rb.segment);
          }
        if (static_cast<double>(sl.size()) > kFullFraction * static_cast<double>(m.n_segments)) {
          // Most boxes remade since the full search: one grid of all of them again.
          grids_[pi].build(boxes, m.n_segments, m.alive, kGridSplit);
          for (const int32_t g : sl) stale_[pi][g] = 0;
          sl.clear();
        } else {
          std::sort(sl.begin(), sl.end());
        }
        moved_grids_[pi].build_subset(boxes, sl, kGridSplit);
        // The live slave nodes that keep their list, gridded at their list positions.
        keep_.clear();
        for (int32_t k = p.first; k < p.first + p.count; ++k)
          if (!relist_[k] && !(ss.node_alive && !ss.node_alive[slaves_[k].local]))
            keep_.push_back(k);
        points_.build(x_list_.data(), keep_, 0.5 * extent);
        for (const Rebox& rb : reboxed_) {
          const double* nb = &boxes[6 * rb.segment];
          double q[6];
          for (int d = 0; d < 3; ++d) {
            q[d] = std::min(rb.old_box[d], nb[d]);
            q[3 + d] = std::max(rb.old_box[3 + d], nb[3 + d]);
          }
          points_.in_box(q, [&](int32_t k) { patch_list(pi, k, rb.segment, nb); });
        }
      }
      // New lists of the nodes that moved (or whose cut list had to take a segment); the other
      // cut lists' keys drifted by at most interval_drift since the last search.
#pragma omp parallel if (p.count >= kParallelNodes)
      {
        std::vector<NearBox>& near = near_[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 64)
        for (int32_t k = p.first; k < p.first + p.count; ++k) {
          if (relist_[k]) {
            for (int c = 0; c < 3; ++c) x_list_[3 * k + c] = x[3 * slaves_[k].node + c];
            node_candidates(pi, k, x, round_off, near);
            left_out_count_[k] = -1;  // own_drift: full searches only
            d_ref_[k] = change_seg;
          } else if (excluded_[k] < std::numeric_limits<double>::infinity()) {
            d_ref_[k] += interval_drift;
          }
        }
      }
      for (int32_t k = p.first; k < p.first + p.count; ++k) stats_.relisted += relist_[k];
    }
    return true;
  }
  // Slave k keeps its list: segment g's box changed to nb. A segment whose box holds the
  // node's list position must be in the list (the own neighbourhood of a single surface left
  // out, as node_candidates does); one whose box no longer does may leave it.
  void patch_list(size_t pi, int32_t k, int32_t g, const double* nb) {
    if (relist_[k]) return;
    const auto& p = passes_[pi];
    const Slave& sl = slaves_[k];
    const double* xs = &x_list_[3 * static_cast<size_t>(k)];
    const bool in_box = xs[0] >= nb[0] && xs[0] <= nb[3] && xs[1] >= nb[1] && xs[1] <= nb[4] &&
                        xs[2] >= nb[2] && xs[2] <= nb[5];
    int32_t* cand = candidates_.data() + static_cast<size_t>(k) * max_candidates_;
    const int32_t n = candidate_count_[k];
    int32_t at = 0;
    while (at < n && cand[at] != g) ++at;
    const bool listed = at < n;
    if (in_box == listed) return;
    const bool cut = excluded_[k] < std::numeric_limits<double>::infinity();
    if (in_box) {
      const int32_t* sg = surf_[p.master].segments + 4 * g;
      if (p.exclude_own &&
          (sg[0] == sl.node || sg[1] == sl.node || sg[2] == sl.node || sg[3] == sl.node ||
           std::binary_search(own_[k].begin(), own_[k].end(), g)))
        return;
      // A full or cut list: where the segment ranks among the K is known only from the keys.
      if (cut || n == max_candidates_) {
        relist_[k] = 1;
        return;
      }
      cand[n] = g;
      candidate_count_[k] = n + 1;
      ++stats_.patched;
    } else if (!cut) {
      // (A cut list may keep it: its excluded_ bounds what it left out, and that set shrank.)
      for (int32_t q = at; q + 1 < n; ++q) cand[q] = cand[q + 1];
      candidate_count_[k] = n - 1;
      ++stats_.patched;
    }
  }

  // Run state: every slave record, keyed by (pass, node) so that it finds its node again
  // whatever order the surfaces are rebuilt in. The segment index is kept only where the
  // surfaces are the ones it was taken on (a restart of a run without erosion); after a re-bind
  // it means nothing and is dropped, as bind() does. SOFT = 2 gives segment_penalty's own
  // (last force per node; it is frictionless, so it has no tangential springs).
  // Version 2 (ero24) adds surf_eroded_ after the segment count (1: side 0, 2: side 1): the
  // fallback of force() acts only against a surface an erosion has changed, and a restart binds
  // afresh, so a continued run needs the flags to go on as the uninterrupted one. Version 1
  // states (no flags) are read with none set, the behaviour they were written under.
  static constexpr double kStateVersion = 2.0;
  static constexpr size_t kHeader = 4;
  static constexpr size_t kRecord = 22;
  bool save_state(std::vector<double>& out) const override {
    out.clear();
    if (seg_) {
      seg_->save_state(out);
      return true;
    }
    out.reserve(kHeader + kRecord * slaves_.size());
    out.push_back(kStateVersion);
    out.push_back(static_cast<double>(slaves_.size()));
    out.push_back(static_cast<double>(surf_[0].n_segments + surf_[1].n_segments));
    out.push_back((surf_eroded_[0] ? 1.0 : 0.0) + (surf_eroded_[1] ? 2.0 : 0.0));
    for (size_t pi = 0; pi < passes_.size(); ++pi)
      for (int32_t k = passes_[pi].first; k < passes_[pi].first + passes_[pi].count; ++k) {
        const Slave& sl = slaves_[k];
        const double rec[kRecord] = {static_cast<double>(pi), static_cast<double>(sl.node),
                                     sl.in_contact ? 1.0 : 0.0,
                                     sl.contact_normal.x, sl.contact_normal.y, sl.contact_normal.z,
                                     sl.f_prev.x, sl.f_prev.y, sl.f_prev.z,
                                     sl.f_tangent.x, sl.f_tangent.y, sl.f_tangent.z,
                                     static_cast<double>(sl.segment),
                                     sl.shape[0], sl.shape[1], sl.shape[2], sl.shape[3],
                                     sl.k_episode, sl.gap, sl.inside ? 1.0 : 0.0,
                                     sl.rebound ? 1.0 : 0.0, sl.g_offset};
        out.insert(out.end(), rec, rec + kRecord);
      }
    return true;
  }
  bool restore_state(const std::vector<double>& in, std::string& why) override {
    if (seg_) return seg_->restore_state(in, why);
    if (in.size() < 3 || (in[0] != 1.0 && in[0] != kStateVersion)) {
      why = "not a penalty_surface state of version 1 or 2";
      return false;
    }
    const size_t header = in[0] == 1.0 ? 3 : kHeader;
    const size_t n = static_cast<size_t>(in[1]);
    if (in.size() < header || in.size() != header + kRecord * n) {
      why = "penalty_surface state of the wrong size";
      return false;
    }
    const bool same_surfaces =
        static_cast<double>(surf_[0].n_segments + surf_[1].n_segments) == in[2];
    // (pass, node) -> slave index.
    int32_t max_node = -1;
    for (const Slave& sl : slaves_) max_node = std::max(max_node, sl.node);
    std::vector<int32_t> where(passes_.size() * (static_cast<size_t>(max_node) + 1), -1);
    for (size_t pi = 0; pi < passes_.size(); ++pi)
      for (int32_t k = passes_[pi].first; k < passes_[pi].first + passes_[pi].count; ++k)
        where[pi * (max_node + 1) + slaves_[k].node] = k;
    const int eroded_bits = header > 3 ? static_cast<int>(in[3]) : 0;
    surf_eroded_[0] = (eroded_bits & 1) != 0;
    surf_eroded_[1] = (eroded_bits & 2) != 0;
    for (size_t r = 0; r < n; ++r) {
      const double* q = in.data() + header + kRecord * r;
      const size_t pi = static_cast<size_t>(q[0]);
      const int32_t node = static_cast<int32_t>(q[1]);
      if (pi >= passes_.size() || node < 0 || node > max_node || where[pi * (max_node + 1) + node] < 0) {
        why = "the state has a contact node (" + std::to_string(node) + ") this interface does not";
        return false;
      }
      Slave& sl = slaves_[where[pi * (max_node + 1) + node]];
      sl.in_contact = q[2] != 0.0;
      sl.contact_normal = {q[3], q[4], q[5]};
      sl.f_prev = {q[6], q[7], q[8]};
      sl.f_tangent = {q[9], q[10], q[11]};
      sl.segment = same_surfaces ? static_cast<int32_t>(q[12]) : -1;
      for (int c = 0; c < 4; ++c) sl.shape[c] = q[13 + c];
      sl.k_episode = q[17];
      sl.gap = q[18];
      sl.inside = q[19] != 0.0;
      sl.rebound = q[20] != 0.0;
      sl.g_offset = q[21];
    }
    return true;
  }

  // IGNORE 0 (weft::InitialMoves): force() itself finds what it would push, pass by pass on a
  // copy of the positions, each pass from fresh records (as at t = 0) and on the geometry the
  // passes before it moved: a node found at depth g > the floor (measure_initial's) moves by
  // g n, n the direction force() pushes it in (the stored contact normal: the segment's normal
  // on the node's side, or from the nearest edge point), which puts it at the contact
  // thickness. Rounds repeat while a round moved a node (a move of surface a's nodes changes
  // the segments surface b's nodes see). Then the contact is put back as bind() left it, with
  // its counters: nothing of this call reaches the run.
  bool initial_moves(const weft::ContactStep& s0, weft::InitialMoves& im) override {
    im.moves.clear();
    // SOFT = 2 (segment to segment) neither measures nor moves: its pressure pushes.
    if (seg_) return false;
    const int64_t full = stats_.full, incremental = stats_.incremental, reboxed = stats_.reboxed,
                  relisted = stats_.relisted, patched = stats_.patched, projected = stats_.projected;
    const int64_t force_relisted = stats_.force_relisted.load();
    const int64_t list_projected = stats_.list_projected.load();
    const size_t n = static_cast<size_t>(s0.nodes.n_nodes);
    std::vector<double> xw(s0.nodes.x, s0.nodes.x + 3 * n), scratch(3 * n, 0.0);
    weft::ContactStep s = s0;
    s.nodes.x = xw.data();
    s.force = scratch.data();
    s.dt = 0.0;
    s.initial = nullptr;
    for (int32_t round = 0; round < std::max(im.max_rounds, 1); ++round) {
      bool moved = false;
      for (size_t pi = 0; pi < passes_.size(); ++pi) {
        const Pass& p = passes_[pi];
        for (int32_t k = p.first; k < p.first + p.count; ++k) {
          Slave fresh;
          fresh.node = slaves_[k].node;
          fresh.local = slaves_[k].local;
          slaves_[k] = fresh;
        }
        if (needs_search(s)) search(s);
        only_pass_ = static_cast<int>(pi);
        const weft::Status st = force(s);
        only_pass_ = -1;
        if (st != weft::Status::ok) break;
        for (int32_t k = p.first; k < p.first + p.count; ++k) {
          if (!out_[k].contact) continue;
          const Slave& sl = slaves_[k];
          const InitialDepth idp = initial_depth(p, sl, xw.data());
          const double depth = idp.depth;
          if (!(depth > kInitialFloor * idp.scale)) continue;
          weft::InitialMoves::Move mv;
          mv.node = sl.node;
          mv.side = p.slave;
          mv.segment = sl.segment;
          mv.round = round;
          mv.depth = depth;
          mv.d[0] = depth * sl.contact_normal.x;
          mv.d[1] = depth * sl.contact_normal.y;
          mv.d[2] = depth * sl.contact_normal.z;
          mv.held = im.held && im.held[sl.node];
          if (!mv.held) {
            for (int c = 0; c < 3; ++c) xw[3 * static_cast<size_t>(sl.node) + c] += mv.d[c];
            moved = true;
          }
          im.moves.push_back(mv);
        }
      }
      if (!moved) break;
    }
    // As bind() left it: no records, no lists, no search made.
    slaves_.clear();
    passes_.clear();
    bind(surf_[0], surf_[1]);
    stats_.full = full;
    stats_.incremental = incremental;
    stats_.reboxed = reboxed;
    stats_.relisted = relisted;
    stats_.patched = patched;
    stats_.projected = projected;
    stats_.force_relisted.store(force_relisted);
    stats_.list_projected.store(list_projected);
    return true;
  }

  weft::Status force(weft::ContactStep& s) override {
    if (seg_) return seg_->force(s);
    reserve_scratch();
    const double* x = s.nodes.x;
    const double* v = s.nodes.v;
    const double dt = s.dt;
    double energy = 0.0;
    double stable = std::numeric_limits<double>::infinity();
    double res[3] = {0, 0, 0};
    int32_t active = 0;
    const bool friction = fsf_ * std::max(fs_, fd_) > 0.0;
    // Largest relative motion of a node and a segment in one step (reach test below).
    // One pass over the tracked nodes for the largest speed, |x| (distance_round_off) and
    // displacement since the search (max_displacement): the same maxima as the three loops of
    // those functions, so the same bits.
    double vmax2 = 0.0, x_max = 0.0, disp2 = 0.0;
    for (size_t t = 0; t < tracked_.size(); ++t) {
      const int32_t i = tracked_[t];
      if (v) vmax2 = std::max(vmax2, dot(load(v, i), load(v, i)));
      for (int c = 0; c < 3; ++c) x_max = std::max(x_max, std::abs(x[3 * i + c]));
      const V3 d = load(x, i) - load(x_at_search_.data(), static_cast<int32_t>(t));
      disp_[3 * static_cast<size_t>(i)] = d.x;
      disp_[3 * static_cast<size_t>(i) + 1] = d.y;
      disp_[3 * static_cast<size_t>(i) + 2] = d.z;
      disp2 = std::max(disp2, dot(d, d));
    }
    const double step_motion = 2.0 * std::sqrt(vmax2) * dt;
    const double round_off = 64.0 * std::numeric_limits<double>::epsilon() * x_max;
    // Drift of the keys since the search (the lists' check below).
    d_max_ = std::max(d_max_, std::sqrt(disp2) * (1.0 + 1e-9));
    double grow_seg = 0.0, change_seg = 0.0, grow_node = 0.0;
    cycle_thickness_change(s.cycle, grow_seg, change_seg, grow_node);
    const double drift = 2.0 * d_max_ + change_seg;
    // The largest displacement of a segment node from its box position (the growth of a solid
    // face's box below); with full searches only, d_max_ bounds it.
    const double d_box = incremental_ ? std::max(d_max_, frame_motion(x).box) : d_max_;
    make_frames(x, round_off);
    for (size_t pi = 0; pi < passes_.size(); ++pi) {
      if (only_pass_ >= 0 && static_cast<int>(pi) != only_pass_) continue;  // initial_moves()
      const Pass& p = passes_[pi];
      const weft::ContactSurface& ss = surf_[p.slave];
      const weft::ContactSurface& m = surf_[p.master];
      // Node normals of a solid slave surface, computed for the nodes that need them (a solid
      // master candidate, PENOPT 4/5 against a solid face), not for the whole surface.
      const bool slave_solid = has_solid_[p.slave];
      // rcforc: the force on surface b; for single surface the force on the slave nodes.
      const double sign_slave = single_ ? 1.0 : (p.slave == 1 ? 1.0 : 0.0);
      const double sign_master = single_ ? 0.0 : (p.master == 1 ? 1.0 : 0.0);
      // The slave nodes are shared among the threads: each node's choice, force and record
      // depend on the positions and its own record only; what it gives the model (force on
      // the node and the segment nodes, work) goes to its entry of out_ and is summed below in
      // node order by one thread, so the results are bitwise the same on any number of
      // threads (and the same as the serial loop).
      double stable_pass = std::numeric_limits<double>::infinity();
      int64_t projected = 0, fallback_held = 0, late_caught = 0;  // WEFT_CONTACT_STATS
#pragma omp parallel reduction(min : stable_pass) reduction(+ : projected, fallback_held, late_caught) \
    if (p.count >= kParallelNodes)
      {
      std::vector<NearBox>& near = near_[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 32)
      for (int32_t k = p.first; k < p.first + p.count; ++k) {
        Slave& sl = slaves_[k];
        SlaveOut& out = out_[k];
        out.contact = false;
        out.worked = false;
        const bool node_alive = !ss.node_alive || ss.node_alive[sl.local];
        const V3 xs = load(x, sl.node);
        const V3 vs = v ? load(v, sl.node) : V3{};
        NodeGeometry geom;
        bool have_geom = false;
        auto slave_geometry = [&]() -> const NodeGeometry& {
          if (!have_geom) {
            geom = node_geometry(p.slave, sl.local, x);
            have_geom = true;
          }
          return geom;
        };
        // ---- closest candidate segment
        int32_t best = -1;
        Projection pr, trial;
        const double half_t_node =
            0.5 * contact_thickness(p.slave, ss.node_thickness ? ss.node_thickness[sl.local] : 0.0,
                                    node_cap(p.slave, sl.local));
        const int32_t* cand = candidates_.data() + static_cast<size_t>(k) * max_candidates_;
        // Reach test: a node that was not in contact can touch a candidate only within its
        // reach: t_c + the step's relative motion for a shell (inside: |sd| < t_c, or the node
        // crossed the mid-surface within the step; edge: distance < t_c), t_c + the release
        // depth for a solid face (0.5 x the box diagonal bounds 0.5 sqrt(area)). When every
        // candidate's box lies beyond it the node has no contact whatever the nearest segment
        // is, and the projections are skipped: the result is the same. Most nodes of stacked
        // layers away from the impact are passed over this way.
        bool reachable = false;
        double best_score = -std::numeric_limits<double>::infinity();
        double best_rank = -std::numeric_limits<double>::infinity();
        SegmentFrame tmp_frame;
        auto choose = [&]() {
        best = -1;
        best_score = -std::numeric_limits<double>::infinity();
        best_rank = -std::numeric_limits<double>::infinity();
        reachable = sl.in_contact;
        for (int32_t c = 0; c < candidate_count_[k] && !reachable && node_alive; ++c) {
          const int32_t g = cand[c];
          if (m.alive && !m.alive[g]) continue;
          const double t_seg = m.thickness ? m.thickness[g] : 0.0;
          const double half_tc =
              0.5 * contact_thickness(p.master, t_seg, seg_cap(p.master, g)) + half_t_node;
          auto reach_of = [&](double motion) {
            return (half_tc + motion) * (1.0 + 1e-9) + 1e-12 * length_scale_;
          };
          // Two lower bounds of the distance, both must be within reach: the box of the
          // segment's nodes and its frame box (segment_frame.h: its plane's slab and its
          // in-plane extent). 89 % of the nodes the node box let through had no contact on the
          // 3-layer bench (the layers sag under the slug, a tilted segment's box reaches the
          // layer above and below). A shell's reach needs no box diagonal, so its frame box
          // (one record of this cycle) is tested first and the nodes' box only where it passes;
          // a solid face's reach takes half the box diagonal.
          const SegmentFrame& fr = frame(p.master, g, x, round_off, tmp_frame);
          if (t_seg > 0.0) {
            const double reach = reach_of(step_motion);
            reachable = frame_distance(xs, fr) - round_off < reach &&
                        box_distance2(xs, x, m.segments + 4 * g) < reach * reach;
          } else {
            double diag2;
            const double d2 = box_distance2(xs, x, m.segments + 4 * g, diag2);
            const double reach = reach_of(0.5 * std::sqrt(diag2));
            reachable = d2 < reach * reach && frame_distance(xs, fr) - round_off < reach;
          }
        }
        // The segment is the one whose contact envelope the node lies deepest in: the largest
        // t_seg/2 - distance (the node's own t/2 is common to all). The contact surface of
        // shells is the union of their mid-surfaces offset by t/2 and rounded by t/2 around
        // their edges, so the penetration of a node is the largest of its penetrations into
        // the candidates, not the one into the nearest mid-surface: the two differ where
        // shells of different thickness meet (the 0.156 mm inner and 0.071 mm outer strips of
        // a yarn). Taking the nearest, a node over the crease of an inner and an outer strip
        // switched between them by distance and its penetration jumped by the difference of
        // their half thicknesses (by 4e-5 m, to 1.8e-5 m deep, in one cycle): each jump in
        // creates k g^2/2 from nothing (woven 4 x 4 layer under a transverse impact: +2.3 %
        // energy). The largest penetration is continuous in the positions, so the penalty has
        // a potential again. For equal thicknesses (solid faces: 0) it is the nearest segment.
        if (node_alive && reachable) {
          // Last cycle's segment first (warm start of the order, not of the projection): it is
          // this cycle's too for most nodes, and found first it lets the bounds below pass over
          // more of the rest. The order changes no choice (a strict order of the candidates,
          // see below) and no projection (each from the positions only): bitwise the same.
          const int32_t n_cand = candidate_count_[k];
          int32_t first = -1;
          if (warm_order_ && last_best_[k] >= 0)
            for (int32_t c = 0; c < n_cand; ++c)
              if (cand[c] == last_best_[k]) {
                first = c;
                break;
              }
          for (int32_t step = -1; step < n_cand; ++step) {
            const int32_t c = step < 0 ? first : step;
            if (c < 0 || (step >= 0 && c == first)) continue;
            const int32_t g = cand[c];
            if (m.alive && !m.alive[g]) continue;
            const int32_t* sg = m.segments + 4 * g;
            const double half_seg =
                0.5 * contact_thickness(p.master, m.thickness ? m.thickness[g] : 0.0, seg_cap(p.master, g));
            // Bounding test before the projection: the distance to the segment is at least the
            // distance to its nodes' box and to its plane's slab (less their round-off), so the
            // score is at most half_seg - that bound, and its rank at most the rank of that
            // bound with the inside bonus. A candidate that cannot outrank the best found
            // (rank, then the lower id) is passed over unprojected: the choice is the same as
            // projecting every candidate. Stacked layers with co-located nodes have 4 to 8
            // segments at one distance from a node: in one rank, the lowest id wins, and the
            // lists hold equal bounds in increasing id, so the rest are passed over here.
            if (best >= 0) {
              auto outranked = [&](double lo) {
                const double r = rank(half_seg - lo, true);
                return r < best_rank || (r == best_rank && g > best);
              };
              // The segment's frame box (segment_frame.h, made this cycle) holds its plane's
              // slab and sees a node's in-plane offset from a tilted segment, which the box of
              // the nodes misses (bench/README.md, cont23).
              const SegmentFrame& f = frame(p.master, g, x, round_off, tmp_frame);
              if (outranked(std::max(frame_distance(xs, f) - round_off, 0.0))) continue;
            }
            project_segment(xs, x, sg, trial);
            ++projected;
            // Solid against solid: a face that looks the same way as the slave node's own
            // surface cannot be the one it touches. Without this a node on the boundary edge of
            // one block's face picks the other block's side face, at distance ~0, over the
            // face it has penetrated (stacked blocks of the same footprint).
            if (slave_solid && !(m.thickness && m.thickness[g] > 0.0) &&
                dot(slave_geometry().normal, trial.normal) > 0.0)
              continue;
            // The choice: the highest rank (score in bins of rank_bin_, a projection inside its
            // segment two bins up: ties over a shared edge go to the segment that contains the
            // projection), then the lowest segment id. A strict order of the candidates, so the
            // choice depends on the set of candidates only, not on the order they come in,
            // and a list holding more of them (a wider capture margin, a list remade at
            // another cycle) chooses the same. weft took the first of near-equal candidates in
            // list order (by their distance bound at the search), and the cycles the searches
            // fell on, i.e. the margin, decided among them (single_layer_small: 5 or 3 broken
            // yarns with a margin of a half or a quarter edge).
            const double score = half_seg - trial.distance;
            const double r = rank(score, trial.inside);
            if (best < 0 || r > best_rank || (r == best_rank && g < best)) {
              best = g;
              pr = trial;
              best_score = score;
              best_rank = r;
            }
          }
        }
        };
        choose();
        // A list cut to K: can a segment it left out have come nearer than the best found, or
        // into reach of a node passed over? Then the list is remade here (needs_search()).
        if (node_alive && excluded_[k] < std::numeric_limits<double>::infinity()) {
          double limit;
          if (reachable) {
            limit = best >= 0 ? -best_score : std::numeric_limits<double>::infinity();
          } else {
            // The largest reach of the segments left out: a shell's t_node/2 + the step's
            // motion, a solid face's t_node/2 + half its box diagonal (grown by at most 2 D
            // an axis since the search).
            limit = half_t_node +
                    std::max(step_motion, solid_diag_max_[pi] > 0.0
                                              ? 0.5 * (solid_diag_max_[pi] + 4.0 * d_box)
                                              : 0.0);
          }
          // (kInsideBins + 1 bins: a left-out segment must rank below the best, not only
          // score below it.)
          const double bar = limit + 1e-9 * (std::abs(limit) + length_scale_) + 2.0 * round_off +
                             (kInsideBins + 1.0) * rank_bin_;
          if (!(excluded_[k] - drift - d_ref_[k] > bar) && !(excluded_[k] - own_drift(k, m, round_off) - change_seg > bar)) {
            // Its list position (needs_search); only this node's entry is written.
            for (int c = 0; c < 3; ++c) x_list_[3 * k + c] = x[3 * sl.node + c];
            node_candidates(pi, k, x, round_off, near);
            // Made now: own_drift adds the left-out segments' motion from the search to now.
            // (change_seg: the keys were made with this cycle's half thicknesses.)
            left_out_ref_[k] = 0.0;
            left_out_ref_[k] = own_drift(k, m, round_off) + change_seg;
            stats_.force_relisted.fetch_add(1, std::memory_order_relaxed);
            d_ref_[k] = drift;
            choose();
          }
        }
        // Eroding contact, solid master faces: erosion leaves faces of live elements that meet
        // only along an edge (a checkerboard of eroded and live elements around it: the corner
        // of a perforation). A node just behind the face of one live element lies nearer to
        // that shared edge, seen from outside a face of the other live element, than to the
        // face it has penetrated, so the nearest-segment choice above takes the edge contact
        // from outside (no contact) and the node goes on into the live element unresisted
        // (ContactCases.eroding_plate_perforation_* at TSSFAC 0.8991: the cube's corner nodes
        // a third of an element deep in the corner element of the hole by cycle 22). Where the
        // choice gives no penetration, the nearest face the node is behind (projection inside,
        // within the release depth) holds it instead. Only where the first choice has no
        // contact, so a node the first choice holds is treated as before; and only against a
        // master surface an erosion has changed (surf_eroded_), so that until then an ERODING
        // contact is bitwise the AUTOMATIC one (tests/data/decks/fragment_plate_eroding.k,
        // which erodes nothing, differed from cycle 2 on without a gate), and so is the pass
        // against a body that does not erode (the bullet of examples/single_layer, whose
        // yarns do: ero23's gate on any erosion of the contact changed its yarn nodes' choice).
        // A node the fallback finds behind a face it was not held by last cycle is a late catch:
        // it got there unresisted, while the first choice gave no contact. Pushed back out from
        // its whole depth, it would be given k g^2 / 2 that no spring stored (ero23's fallback
        // without this: lead_plate.k's sliding energy +0.023 -> -0.172 J, energy error 1.6e-4
        // -> 8.4e-3), so its depth beyond what it had and what this step moved it in is booked
        // as an offset (Slave::g_offset), as a re-bind's jump is: held from where it is caught.
        bool late_catch = false;
        if (surf_eroded_[p.master] && node_alive && reachable && best >= 0 &&
            !(m.thickness && m.thickness[best] > 0.0)) {
          const double tc0 = 0.5 * contact_thickness(p.master, 0.0, seg_cap(p.master, best)) + half_t_node;
          const double sd0 = dot(xs - pr.point, pr.normal);
          const double g0 = pr.inside ? tc0 - sd0 : (sd0 > 0.0 ? tc0 - pr.distance : -1.0);
          if (!(g0 > 0.0)) {
            int32_t behind = -1;
            double behind_g = 0.0;
            for (int32_t c = 0; c < candidate_count_[k]; ++c) {
              const int32_t g = cand[c];
              if (g == best || (m.alive && !m.alive[g])) continue;
              if (m.thickness && m.thickness[g] > 0.0) continue;
              project_segment(xs, x, m.segments + 4 * g, trial);
              ++projected;
              if (!trial.inside) continue;
              if (slave_solid && dot(slave_geometry().normal, trial.normal) > 0.0) continue;
              const double tc = 0.5 * contact_thickness(p.master, 0.0, seg_cap(p.master, g)) + half_t_node;
              const double gg = tc - dot(xs - trial.point, trial.normal);
              double release = std::sqrt(segment_area(x, m.segments + 4 * g));
              if (m.depth && m.depth[g] > 0.0) release = std::min(release, m.depth[g]);
              if (!(gg > 0.0) || gg > tc + kReleaseFraction * release) continue;
              if (behind < 0 || gg < behind_g || (gg == behind_g && g < behind)) {
                behind = g;
                behind_g = gg;
                pr = trial;
              }
            }
            if (behind >= 0) {
              late_catch = !sl.in_contact || sl.segment != behind;
              best = behind;
              ++fallback_held;
              late_caught += late_catch ? 1 : 0;
            }
          }
        }
        last_best_[k] = best;
        V3 f_new{};
        double g_contact = 0.0;  // the penetration, where in contact
        double nshape[4] = {0, 0, 0, 0};
        const int32_t* seg = nullptr;
        bool contact = false;
        if (best >= 0) {
          seg = m.segments + 4 * best;
          const double t_seg = m.thickness ? m.thickness[best] : 0.0;
          const bool shell = t_seg > 0.0;
          // Current thicknesses (the core refreshes them as shells thin).
          const double tc = 0.5 * contact_thickness(p.master, t_seg, seg_cap(p.master, best)) + half_t_node;
          V3 vc{};
          for (int c = 0; c < 4; ++c)
            if (v && (c < 3 || seg[3] != seg[2])) vc = vc + pr.shape[c] * load(v, seg[c]);
          const V3 vrel = vs - vc;
          const V3 d = xs - pr.point;
          // Release depth: beyond it the node is taken to be on the far side of a thin solid
          // (or lost), not pushed back through it. The segment's area and size, computed once
          // and only where a penetration needs them.
          double seg_a = -1.0, size = 0.0;
          auto segment_size = [&]() {
            if (seg_a < 0.0) {
              seg_a = segment_area(x, seg);
              size = std::sqrt(seg_a);
            }
            return size;
          };
          V3 n;
          double g = -1.0;
          if (pr.inside) {
            const double sd = dot(d, pr.normal);
            double side = 1.0;
            if (one_sided_) {
              // Oriented segment: the front side only, and only a node that came from it: one
              // that was outside the contact surface (sd >= t_c; the mid-surface where t_c = 0)
              // one step ago. With the offset of the single surface type 4, a node that went
              // through the shell from the back and lies within t_c in front of it, moving
              // away, is not caught (it would be pushed on, in the direction it moves).
              const double sd_prev = sd - dt * dot(vrel, pr.normal);
              if (!sl.in_contact && sd_prev < tc) side = 0.0;
            } else if (shell) {
              // Kept side: the stored contact normal survives a change of segment and of the
              // mesh's normal orientation, while the node slides over one shell surface: the
              // same segment or one sharing a node with it (or unknown, after a re-bind). A
              // node that changes to an unrelated segment (the other of two shells it lies
              // between: stacked fabric layers) takes that segment's side afresh; keeping the
              // old side would push it through the new shell from the wrong side, with a
              // penetration of t_c plus the gap, and the energy that force puts in was never
              // stored.
              const bool same_surface =
                  sl.in_contact &&
                  (sl.segment < 0 || shares_node(m.segments + 4 * sl.segment, seg));
              // The node's signed distance one step ago (it may have crossed the mid surface
              // within the step).
              const double sd_prev = sd - dt * dot(vrel, pr.normal);
              const double sd_from = sd_prev != 0.0 ? sd_prev : sd;
              if (same_surface && best == sl.segment && sl.inside) {
                // Same segment, inside both cycles: its normal turned little in one step.
                side = dot(pr.normal, sl.contact_normal) >= 0.0 ? 1.0 : -1.0;
              } else if (same_surface) {
                // A neighbouring segment of the same shell (or the same one, reached from an
                // edge contact): the side whose penetration continues last cycle's, g_prev.
                // On the node's own side of the mid surface (g_prev < t_c) that is the side
                // the node is on; beyond it (pushed past the mid surface, g_prev > t_c) the
                // other one. The sign of n_new . n_old, which this replaces, decides nothing
                // where the shell is folded: under the slug's edges the stacked layers fold by
                // 90 degrees, a node barely touching the inside of the fold took the far side
                // of the next segment (n_new . n_old = +0.01) and was pushed through the layer
                // with a penetration of t_c + |sd| (0.5 mm, k g^2/2 = 0.33 J from nothing; dozens of
                // such jumps: the 12-layer bench stopped by its energy check at cycle 378).
                side = (sd_from >= 0.0) == (sl.gap <= tc) ? 1.0 : -1.0;
              } else {
                // First found: the side the node came from.
                side = sd_from >= 0.0 ? 1.0 : -1.0;
              }
            }
            n = side * pr.normal;
            if (side != 0.0) g = tc - side * sd;
          } else if (!one_sided_ && pr.distance > 1e-14 * segment_size()) {
            // Edge contact: the normal along the shortest vector; for a solid face only from
            // outside (inside the solid another face of it holds the node).
            n = (1.0 / pr.distance) * d;
            if (shell || dot(d, pr.normal) > 0.0) g = tc - pr.distance;
          }
          // A solid face's release depth is also bounded by the thickness of its element: a
          // node deeper than half of it is nearer the element's other side than this face. On
          // a thin solid (one element through a plate whose faces are far wider than it is
          // thick) the opposite face of the body otherwise lies within half a face size of
          // the node: under single-surface contact each node of one side "penetrated" the
          // other side at rest (20 x 20 x 0.4 mm plate of 2 x 2 x 1 hexahedra: kinetic energy
          // 1.3e19 N mm in 100 us).
          double release = segment_size();
          if (!shell && m.depth && m.depth[best] > 0.0) release = std::min(release, m.depth[best]);
          const bool rebound = sl.rebound;
          sl.rebound = false;
          if (g > 0.0 && g <= tc + kReleaseFraction * release) {
            contact = true;
            // Penetration made by a re-bind (Slave::g_offset): the part of g beyond what the
            // node had before the re-bind (its last penetration if it was in contact, else 0)
            // and beyond what its own motion into the face made in this step, -v_rel.n dt (a
            // node pressed on by the bullet must not be let in by a step at every re-bind:
            // yarn strips erode every few cycles). The same for a late catch (above).
            if (rebound || late_catch) {
              const double before = sl.in_contact ? std::max(sl.gap - sl.g_offset, 0.0) : 0.0;
              const double moved_in = std::max(-dot(vrel, n), 0.0) * dt;
              sl.g_offset = std::max(g - before - moved_in, 0.0);
            } else if (!sl.in_contact) {
              sl.g_offset = 0.0;
            }
            // Backing out shrinks the offset: it never holds the node in.
            sl.g_offset = std::min(sl.g_offset, g);
            for (int c = 0; c < 4; ++c) nshape[c] = pr.shape[c];
            const double ms = s.mass ? s.mass[sl.node] : 0.0;
            double inv_mc = 0.0;
            if (s.mass)
              for (int c = 0; c < 4; ++c) {
                if (c == 3 && seg[3] == seg[2]) break;
                const double mi = s.mass[seg[c]];
                if (mi > 0.0) inv_mc += nshape[c] * nshape[c] / mi;
              }
            const double inv_m = (ms > 0.0 ? 1.0 / ms : 0.0) + inv_mc;
            const double m_eff = inv_m > 0.0 ? 1.0 / inv_m : 0.0;
            double k = slsfac_ * p.scale * (m.stiffness ? m.stiffness[best] : 0.0);
            // PENOPT 4/5, area weighting: the segment's stiffness spread over the slave node's
            // share of its own surface (LS-DYNA's default gives every slave node the whole
            // segment stiffness), so the contact pressure does not depend on how the meshes
            // match. For a solid slave surface the share counts only as far as it faces the
            // master face (a block's edge node also owns part of the side faces).
            if (const double* na = surf_[p.slave].node_area; area_weighted_ && na && k > 0.0) {
              double area = na[sl.local];
              if (slave_solid && !shell)
                area = std::max(0.0, -dot(slave_geometry().area_vector, pr.normal));
              if (seg_a > 0.0 && area > 0.0) k *= area / seg_a;
            }
            // SOFT=1: the stiffness of the episode (file header): set in its first cycle with
            // a step, kept while the node stays in contact, raised (never lowered) to a new
            // segment's SOFT=0 stiffness.
            if (soft_ == 1 && dt > 0.0 && m_eff > 0.0) {
              if (!sl.in_contact || !(sl.k_episode > 0.0))
                sl.k_episode = std::max(k, sofscl_ * m_eff / (dt * dt));
              else if (best != sl.segment)
                sl.k_episode = std::max(sl.k_episode, k);
              k = sl.k_episode;
            }
            const double vn = dot(vrel, n);
            double fn = k * (g - sl.g_offset);
            if (vdc_ > 0.0 && m_eff > 0.0) fn -= 0.01 * vdc_ * 2.0 * std::sqrt(k * m_eff) * vn;
            fn = std::max(fn, 0.0);
            f_new = fn * n;
            if (friction && fn > 0.0) {
              const V3 vt = vrel - vn * n;
              // FS = FD: mu = FSF FD exactly (the decay term is 0 x exp(..)).
              const double mu = fs_ == fd_ ? fsf_ * fd_
                                           : fsf_ * (fd_ + (fs_ - fd_) * std::exp(-dc_ * norm(vt)));
              V3 ft = sl.f_tangent - dot(sl.f_tangent, n) * n;
              ft = ft - (k * dt) * vt;
              double cap = mu * fn;
              if (vc_ > 0.0) cap = std::min(cap, vc_ * seg_a);
              const double ftn = norm(ft);
              if (ftn > cap) ft = (cap / ftn) * ft;
              sl.f_tangent = ft;
              f_new = f_new + ft;
            } else {
              sl.f_tangent = V3{};
            }
            if (k > 0.0 && m_eff > 0.0) stable_pass = std::min(stable_pass, std::sqrt(m_eff / k));
            g_contact = g;
            sl.contact_normal = n;
          }
        }
        // ---- energy of the interface over the last step (trapezoid), also on release
        const bool was_loaded = dot(sl.f_prev, sl.f_prev) > 0.0;
        if ((contact || was_loaded) && v && dt > 0.0) {
          // Each force does work at the point it was applied: last cycle's force at last
          // cycle's contact point (sl.segment, sl.shape, still the stored one here), this
          // cycle's at this cycle's. Booking both at the new point, as weft did, is wrong by
          // f_prev . (sum N_old v_old - sum N_new v_new) dt / 2 whenever the node changes
          // segment, and a node squeezed between two stacked layers changes to a segment of
          // the other layer, which moves differently.
          auto relative_velocity = [&](const int32_t* eseg, const double* esh) {
            V3 vr = vs;
            for (int c = 0; c < 4; ++c)
              if (c < 3 || eseg[3] != eseg[2]) vr = vr - esh[c] * load(v, eseg[c]);
            return vr;
          };
          const V3 vrel_new = contact ? relative_velocity(seg, nshape) : vs;
          // After a re-bind the old segment is unknown (sl.segment < 0): the new point stands in.
          const V3 vrel_old =
              sl.segment >= 0 ? relative_velocity(m.segments + 4 * sl.segment, sl.shape) : vrel_new;
          out.work = 0.5 * dt * (dot(sl.f_prev, vrel_old) + dot(f_new, vrel_new));
          out.worked = true;
        }
        if (contact) {
          out.contact = true;
          out.f = f_new;
          for (int c = 0; c < 4; ++c) out.shape[c] = nshape[c];
          sl.segment = best;
          sl.gap = g_contact;
          sl.inside = pr.inside;
          for (int c = 0; c < 4; ++c) sl.shape[c] = nshape[c];
        } else {
          sl.f_tangent = V3{};
          sl.k_episode = 0.0;
          sl.g_offset = 0.0;
        }
        sl.in_contact = contact;
        sl.f_prev = f_new;
      }
      }  // omp parallel
      stable = std::min(stable, stable_pass);
      stats_.projected += projected;
      stats_.fallback_held += fallback_held;
      stats_.late_caught += late_caught;
      // What the nodes give the model, in node order (the serial loop's order of sums).
      double* f = s.force;
      for (int32_t k = p.first; k < p.first + p.count; ++k) {
        const SlaveOut& out = out_[k];
        const Slave& sl = slaves_[k];
        if (out.worked) energy -= out.work;
        if (!out.contact) continue;
        ++active;
        const int32_t* seg = m.segments + 4 * sl.segment;
        const V3 f_new = out.f;
        for (int c = 0; c < 3; ++c) {
          const double fc = c == 0 ? f_new.x : (c == 1 ? f_new.y : f_new.z);
          f[3 * sl.node + c] += fc;
          res[c] += sign_slave * fc;
          for (int q = 0; q < 4; ++q) {
            if (q == 3 && seg[3] == seg[2]) break;
            f[3 * seg[q] + c] -= out.shape[q] * fc;
            res[c] -= sign_master * out.shape[q] * fc;
          }
        }
      }
    }
    s.sliding_energy = energy;
    s.stable_dt = stable;
    for (int c = 0; c < 3; ++c) s.resultant[c] = res[c];
    s.active_pairs = active;
    if (s.initial) measure_initial(x, *s.initial);
    if (!std::isfinite(energy)) return weft::Status::failed;
    return weft::Status::ok;
  }

 private:
  static constexpr int kMaxCandidates = 64;         // bound of the per-node candidate list
  // Capture margin / reference edge (MARGIN's default). The margin trades searches
  // against list length: every node's list is made at each search, of the boxes (inflated by
  // the margin) that hold it, so a wider margin searches less often but each search and each
  // list costs more, and the DEPTH cut leaves more candidates out, whose check in force() then
  // remakes lists. On the bullet-on-layers bench (stacked layers 0.075 mm apart, 0.5 mm
  // segments) a quarter of the edge against the half weft used: 1.8 x the searches, 0.7 x the
  // boxes per search, 1 % of the lists remade in force() (0.43 M -> 4 k on 12 layers). It
  // changes no result: the segment choice is a strict order of the candidates (rank()).
  static constexpr double kMarginFraction = 0.25;
  // The segment choice's rank: the score (t_seg/2 - distance) in bins of kRankBin x the length
  // scale (half the smallest edge), plus kInsideBins where the projection lies inside its
  // segment. A bin is about ten times the round-off of a distance (1e-16 of the coordinates)
  // and far below anything physical (1e-16 m on 0.25 mm yarn elements): candidates in one bin
  // are ties, decided by the lowest segment id. Two bins of bonus: an inside projection wins
  // over an edge one less than a bin deeper wherever the bin boundaries fall, the tolerance
  // weft's ties had (1e-12 x (distance + length scale)). Bins of 1e-11 and 1e-10 (more
  // near-ties decided by the id) left 2 slug nodes inside the plate in the eroding
  // perforation case (ContactCases.eroding_plate_perforation_keeps_contact_with_remaining_
  // elements); 1e-12, 1e-13 and 1e-16 did not.
  static constexpr double kRankBin = 1e-12;
  static constexpr double kInsideBins = 2.0;
  double rank(double score, bool inside) const {
    return std::floor(score / rank_bin_) + (inside ? kInsideBins : 0.0);
  }
  // Passes of fewer slave nodes run on one thread: a team's start and barrier cost more than
  // the work (the results are the same either way).
  static constexpr int32_t kParallelNodes = 1024;
  static constexpr double kReleaseFraction = 0.5;   // release depth beyond t_c / segment size

  struct Pass {
    int slave = 0, master = 1;
    int32_t first = 0, count = 0;  // range in slaves_
    double scale = 1.0;            // SFS of the slave side
    bool exclude_own = false;      // single surface: skip segments holding the node
    double max_half_thickness = 0.0;  // largest t_node / 2 of the slave side at the last search
  };
  struct Slave {
    int32_t node = 0;              // global node index
    int32_t local = 0;             // index within its surface (node_alive)
    bool in_contact = false;
    V3 contact_normal;             // direction of the force on the node, last contact
    V3 f_prev;                     // total contact force on the node last cycle
    V3 f_tangent;                  // friction spring force (slip history)
    int32_t segment = -1;          // contact point of the last contact: segment and N_i
    double shape[4] = {0, 0, 0, 0};
    double k_episode = 0.0;        // SOFT=1: penalty stiffness of the current contact episode
    double gap = 0.0;              // penetration of the last contact (side choice)
    bool inside = false;           // the last contact's projection was inside its segment
    // Eroding contact: a re-bind exposes faces that were inside the body, and a node already
    // there finds itself up to half an element deep behind a face that did not exist a cycle
    // ago. Pushing it out with k g would put k g^2 / 2 into the model from nothing (the lead
    // plate example: +600 J in one cycle at 51.8 us, the energy check stopped the run). The
    // jump in penetration made by the re-bind is therefore taken as an offset (LS-DYNA's
    // IGNORE = 1 treatment of initial penetrations, applied to those created by erosion): the
    // force resists only further penetration, the offset shrinks as the node backs out and
    // ends with the contact episode, so the spring starts unloaded and stays elastic.
    bool rebound = false;          // first force evaluation after a re-bind still to come
    double g_offset = 0.0;         // penetration made by the re-bind, not resisted
  };
  static bool shares_node(const int32_t* a, const int32_t* b) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        if (a[i] == b[j]) return true;
    return false;
  }
  // `cap`: the SSTHK 0 limit of this segment or node (seg_cap, node_cap; infinite where it
  // does not apply), taken after the SFSAT scale and not with SAST (see the top).
  double contact_thickness(int side, double t, double cap) const {
    if (t <= 0.0) return 0.0;  // solids: the face itself
    // Non-automatic surface-to-surface and node-to-surface, SHLTHK 0: the mid-surface itself.
    // The single surface type 4 keeps the offset (see the top).
    if (one_sided_ && !single_) return 0.0;
    return sst_[side] > 0.0 ? sst_[side] : std::min(sfst_[side] * t, cap);
  }
  bool limits_thickness() const { return single_ && ssthk_ == 0 && !(sst_[0] > 0.0); }
  double seg_cap(int side, int32_t g) const {
    return seg_cap_[side].empty() ? std::numeric_limits<double>::infinity() : seg_cap_[side][g];
  }
  double node_cap(int side, int32_t i) const {
    return node_cap_[side].empty() ? std::numeric_limits<double>::infinity() : node_cap_[side][i];
  }

  // Bound of the round-off of a distance (to a segment's box, plane or closest point)
  // computed from coordinates of magnitude up to |x|_max (the nodes of both surfaces):
  // 64 eps |x|_max.
  double distance_round_off(const double* x) const {
    double x_max = 0.0;
    for (const int32_t i : tracked_)
      for (int c = 0; c < 3; ++c) x_max = std::max(x_max, std::abs(x[3 * i + c]));
    return 64.0 * std::numeric_limits<double>::epsilon() * x_max;
  }

  // build_candidates: the boxes holding one slave node, with their key bounds (scratch, kept
  // to reuse its memory).
  struct NearBox {
    double bound;     // box distance - half contact thickness: a lower bound of the key
    double box_d2;    // squared box distance
    double half_seg;  // half contact thickness of the segment
    int32_t segment;
  };
  // The inflated box of master segment g of pass p from the positions xp, into out[6]: by the
  // largest contact thickness a pair with this segment can have (half_seg = its half contact
  // thickness), the capture margin and the MAXPAR enlargement. Returns the diagonal of its
  // nodes' box.
  double make_box(const Pass& p, int32_t g, const double* xp, double half_seg, double* out) const {
    double b[6];
    const double extent = segment_box(xp, surf_[p.master].segments + 4 * g, b);
    double diag2 = 0.0;
    for (int d = 0; d < 3; ++d) diag2 += (b[3 + d] - b[d]) * (b[3 + d] - b[d]);
    const double infl = half_seg + p.max_half_thickness + margin_ + (maxpar_ - 1.0) * extent;
    for (int d = 0; d < 3; ++d) {
      out[d] = b[d] - infl;
      out[3 + d] = b[3 + d] + infl;
    }
    return std::sqrt(diag2);
  }
  void build_candidates(size_t pi, const double* x) {
    Pass& p = passes_[pi];
    const weft::ContactSurface& m = surf_[p.master];
    const weft::ContactSurface& ss = surf_[p.slave];
    // The slave side's largest contact thickness now (shells thin during the run).
    p.max_half_thickness = 0.0;
    if (ss.node_thickness)
      for (int32_t i = 0; i < ss.n_nodes; ++i)
        p.max_half_thickness =
            std::max(p.max_half_thickness, 0.5 * contact_thickness(p.slave, ss.node_thickness[i], node_cap(p.slave, i)));
    const int32_t ns = m.n_segments;
    solid_diag_max_[pi] = 0.0;
    std::vector<double>& boxes = boxes_[pi];
    boxes.assign(6 * static_cast<size_t>(std::max(ns, 0)), 0.0);
    for (int32_t g = 0; g < ns; ++g) {
      if (m.alive && !m.alive[g]) continue;
      const double diag = make_box(
          p, g, x, 0.5 * contact_thickness(p.master, m.thickness ? m.thickness[g] : 0.0, seg_cap(p.master, g)),
          &boxes[6 * g]);
      if (!(m.thickness && m.thickness[g] > 0.0))
        solid_diag_max_[pi] = std::max(solid_diag_max_[pi], diag);
    }
    SegmentGrid& gr = grids_[pi];
    gr.build(boxes, ns, m.alive, kGridSplit);
    stale_[pi].assign(static_cast<size_t>(std::max(ns, 0)), 0);
    stale_list_[pi].clear();
    moved_grids_[pi].build_subset(boxes, stale_list_[pi], kGridSplit);
    const double round_off = distance_round_off(x);
    // Each slave node: the segments whose inflated box holds it. Up to K of them: all, in
    // order of their lower bound of the key (distance - half contact thickness of the segment;
    // the bound from the box and the plane distance), ties to the lower segment id: force()
    // projects them in this order, and the nearest first lets it pass over the rest by their
    // bounds. More than K (DEPTH): the K of least key by (key, segment id), nearest first,
    // which takes projections; the boxes are visited in order of their bound, so once the list
    // is full most of the rest fail the bound test unprojected, and the list is the same as
    // projecting every box (the K least by (key, id) do not depend on the order, a skipped
    // box's key exceeds the K-th). weft projected every box in id order, also for short lists
    // (the projections were 14-18 % of the bullet-on-layers runs).
    // Each node's list depends on the grid and the positions only: the nodes are shared
    // among the threads, each with its own scratch, and the lists are the same on any number.
    reserve_scratch();
#pragma omp parallel if (p.count >= kParallelNodes)
    {
      std::vector<NearBox>& near = near_[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 64)
      for (int32_t k = p.first; k < p.first + p.count; ++k) {
        node_candidates(pi, k, x, round_off, near, !cut_by_bound());
        d_ref_[k] = 0.0;
        left_out_ref_[k] = 0.0;
      }
    }
  }

  // The candidate list of slave k (pass pi) from the grid of the last search, at the positions
  // x; excluded_[k] = the least key (or key bound) of the in-box segments the cut to K left
  // out (infinity where none was).
  // A full search's lists cut to K by the key bound instead of the key (issue 9, csrch26):
  // where more than K boxes hold a node, the K of least bound (box and plane distance less
  // half_seg, ties to the lower id) are taken unprojected, and excluded_ is the least bound
  // left out, a lower bound of every left-out key (the fill below already takes the bound for
  // the boxes it skips). force() checks every cut list against excluded_ before it trusts its
  // choice, the same check as for a list cut by key, and remakes the list by key
  // (node_candidates, exact) where the check fails: a list passing it holds the node's choice
  // over all its in-box segments, as a list cut by key does, so the choice is the same (a
  // strict order, see force()). The search's fill projected a third of all projections
  // (cont24). Not for an eroding contact: its fallback (force()) looks at the listed
  // segments themselves, not only at the choice.
  bool cut_by_bound() const { return cut_by_bound_ && !eroding_; }
  bool cut_by_bound_ = true;  // CUT
  void node_candidates(size_t pi, int32_t k, const double* x, double round_off,
                       std::vector<NearBox>& near, bool exact = true) {
    const Pass& p = passes_[pi];
    const weft::ContactSurface& m = surf_[p.master];
    const weft::ContactSurface& ss = surf_[p.slave];
    const SegmentGrid& gr = grids_[pi];
    Projection pr;
    {
      candidate_count_[k] = 0;
      excluded_[k] = std::numeric_limits<double>::infinity();
      left_out_count_[k] = -1;
      const Slave& sl = slaves_[k];
      if (ss.node_alive && !ss.node_alive[sl.local]) return;
      const V3 xs = load(x, sl.node);
      int32_t* cand = candidates_.data() + static_cast<size_t>(k) * max_candidates_;
      double dist[kMaxCandidates];
      int32_t count = 0;
      near.clear();
      auto take = [&](int32_t g) {
        const int32_t* sg = m.segments + 4 * g;
        if (p.exclude_own &&
            (sg[0] == sl.node || sg[1] == sl.node || sg[2] == sl.node || sg[3] == sl.node ||
             std::binary_search(own_[k].begin(), own_[k].end(), g)))
          return;
        near.push_back({0.0, 0.0, 0.0, g});
      };
      // The full search's grid for the boxes it made, the incremental searches' one for the
      // boxes they remade since (each segment from one of them).
      // The boxes are taken at the list position x_list_ (set by the caller: the node's
      // position in the frame of the boxes, see frame_motion), the bounds and keys now.
      const V3 q = load(x_list_.data(), k);
      const std::vector<uint8_t>& stale = stale_[pi];
      gr.near_point(q, [&](int32_t g) {
        if (!stale[g]) take(g);
      });
      moved_grids_[pi].near_point(q, take);
      // Two cells of one box may share a bucket: the copies come next to each other (the
      // bucket holds the ids in increasing order).
      near.erase(std::unique(near.begin(), near.end(),
                              [](const NearBox& a, const NearBox& b) { return a.segment == b.segment; }),
                  near.end());
      for (NearBox& nb : near) {
        const int32_t* sg = m.segments + 4 * nb.segment;
        nb.half_seg = 0.5 * contact_thickness(p.master, m.thickness ? m.thickness[nb.segment] : 0.0,
                                              seg_cap(p.master, nb.segment));
        // The box distance and the plane bound less its round-off (both below the distance).
        const double sd = std::max(slab_distance(xs, x, sg) - round_off, 0.0);
        nb.box_d2 = std::max(box_distance2(xs, x, sg), sd * sd);
        nb.bound = std::sqrt(nb.box_d2) - nb.half_seg;
      }
      std::sort(near.begin(), near.end(), [](const NearBox& a, const NearBox& b) {
        return a.bound < b.bound || (a.bound == b.bound && a.segment < b.segment);
      });
      if (near.size() <= static_cast<size_t>(max_candidates_)) {
        for (const NearBox& nb : near) cand[count++] = nb.segment;
        candidate_count_[k] = count;
        return;
      }
      // The least key (or key bound) of the segments left out, for the search trigger.
      double excluded = std::numeric_limits<double>::infinity();
      int64_t listed_projections = 0;  // WEFT_CONTACT_STATS
      if (!exact) {
        for (const NearBox& nb : near) {
          if (count == max_candidates_) {
            excluded = nb.bound;  // near is sorted by bound: the least of those left out
            break;
          }
          cand[count++] = nb.segment;
        }
      }
      for (const NearBox& nb : near) {
        if (!exact) break;
        const int32_t g = nb.segment;
        // A full list takes a segment only ahead of its last entry: one whose bound is
        // already no nearer is left unprojected.
        if (count == max_candidates_) {
          const double lim = (dist[count - 1] + nb.half_seg) * (1.0 + 1e-9) + 1e-12 * length_scale_;
          if (lim < 0.0 || nb.box_d2 > lim * lim) {
            excluded = std::min(excluded, nb.bound);
            continue;
          }
        }
        project_segment(xs, x, m.segments + 4 * g, pr);
        ++listed_projections;
        const double key = pr.distance - nb.half_seg;
        // Insertion into the list sorted by (key, segment id).
        int32_t pos = count;
        while (pos > 0 && (dist[pos - 1] > key || (dist[pos - 1] == key && cand[pos - 1] > g)))
          --pos;
        if (pos >= max_candidates_) {
          excluded = std::min(excluded, key);
          continue;
        }
        if (count == max_candidates_) excluded = std::min(excluded, dist[count - 1]);
        const int32_t last = std::min(count, max_candidates_ - 1);
        for (int32_t q = last; q > pos; --q) {
          cand[q] = cand[q - 1];
          dist[q] = dist[q - 1];
        }
        cand[pos] = g;
        dist[pos] = key;
        count = std::min(count + 1, max_candidates_);
      }
      candidate_count_[k] = count;
      if (listed_projections) stats_.list_projected.fetch_add(listed_projections, std::memory_order_relaxed);
      // Less the round-off of the keys compared.
      excluded_[k] = excluded - 2.0 * round_off;
      // The segments left out (own_drift): every in-box segment not in the list.
      int32_t* lo = left_out_.data() + static_cast<size_t>(k) * kLeftOut;
      int32_t n_out = 0;
      for (const NearBox& nb : near) {
        if (std::find(cand, cand + count, nb.segment) != cand + count) continue;
        if (n_out == kLeftOut) {
          n_out = -1;
          break;
        }
        lo[n_out++] = nb.segment;
      }
      left_out_count_[k] = n_out;
    }
  }

  // Single surface: the segments of each slave node's own shell around it, that is those
  // joined to the node through a chain of segments that all lie within kOwnReach contact
  // thicknesses of it (found once per bind, at the first search). A shell of thickness t is a
  // solid layer: where the node lies within t_c of a neighbouring segment (a shell thicker than
  // about half its elements, a sharp corner of a coarse skin) that segment is the node's own
  // material, not a surface it touches; taken as a contact partner it pushes the node at rest.
  // The shell has to fold back for a point of it to meet its own surface, which takes a path
  // along the surface of at least pi t_c / 2 (a fold of the mid-surface of radius t_c / 2), so
  // a reach of 1.5 t_c leaves out no real partner and covers small in-plane compression. The
  // incident segments (t_c = 0 for solids) are always left out.
  static constexpr double kOwnReach = 1.5;
  void find_own_neighbourhoods(const double* x) {
    const weft::ContactSurface& sf = surf_[0];
    own_.assign(slaves_.size(), {});
    own_ready_ = true;
    if (!sf.thickness) return;
    bool any_shell = false;
    for (int32_t g = 0; g < sf.n_segments && !any_shell; ++g) any_shell = sf.thickness[g] > 0.0;
    if (!any_shell) return;
    // Segments at each node (global node index -> CSR).
    int32_t top = -1;
    for (int32_t g = 0; g < 4 * sf.n_segments; ++g) top = std::max(top, sf.segments[g]);
    std::vector<int32_t> start(static_cast<size_t>(top) + 2, 0), at;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<int32_t> fill;
      if (pass == 1) {
        for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
        at.assign(static_cast<size_t>(start.back()), -1);
        fill.assign(start.begin(), start.end() - 1);
      }
      for (int32_t g = 0; g < sf.n_segments; ++g) {
        const int32_t* q = sf.segments + 4 * g;
        for (int c = 0; c < 4; ++c) {
          if (c == 3 && q[3] == q[2]) break;
          if (pass == 0) ++start[q[c] + 1];
          else at[fill[q[c]]++] = g;
        }
      }
    }
    std::vector<uint8_t> seen(static_cast<size_t>(sf.n_segments), 0);
    std::vector<int32_t> queue, touched;
    Projection pr;
    const Pass& p = passes_[0];
    for (int32_t k = p.first; k < p.first + p.count; ++k) {
      const Slave& sl = slaves_[k];
      if (sl.node > top) continue;
      const double half_node =
          0.5 * contact_thickness(0, sf.node_thickness ? sf.node_thickness[sl.local] : 0.0, node_cap(0, sl.local));
      const V3 xs = load(x, sl.node);
      queue.clear();
      touched.clear();
      std::vector<int32_t>& own = own_[k];
      for (int32_t it = start[sl.node]; it < start[sl.node + 1]; ++it) {
        seen[at[it]] = 1;
        touched.push_back(at[it]);
        queue.push_back(at[it]);
      }
      for (size_t qi = 0; qi < queue.size(); ++qi) {
        const int32_t* q = sf.segments + 4 * queue[qi];
        for (int c = 0; c < 4; ++c)
          for (int32_t it = start[q[c]]; it < start[q[c] + 1]; ++it) {
            const int32_t g = at[it];
            if (seen[g]) continue;
            seen[g] = 1;
            touched.push_back(g);
            const double tc = half_node + 0.5 * contact_thickness(0, sf.thickness[g], seg_cap(0, g));
            if (!(tc > 0.0)) continue;
            project_segment(xs, x, sf.segments + 4 * g, pr);
            if (pr.distance >= kOwnReach * tc) continue;
            own.push_back(g);
            queue.push_back(g);
          }
      }
      for (const int32_t g : touched) seen[g] = 0;
      std::sort(own.begin(), own.end());
    }
  }
  std::vector<std::vector<NearBox>> near_;  // [threads] scratch of node_candidates
  // force()'s distance bounds: each master surface's segment frames (segment_frame.h) at this
  // cycle's positions, made at the start of force() (one writer per segment: the same on any
  // number of threads).
  // Only the segments in some candidate list get one (most lists are empty away from the
  // impact); a list remade in force() makes the frames of its segments that have none on the
  // fly (frame(): the same function of the same positions, so the same bits).
  std::vector<SegmentFrame> frames_[2];
  std::vector<uint8_t> has_frame_[2];
  std::vector<int32_t> framed_[2];
  void make_frames(const double* x, double round_off) {
    for (int side = 0; side < 2; ++side) {
      has_frame_[side].assign(static_cast<size_t>(std::max(surf_[side].n_segments, 0)), 0);
      framed_[side].clear();
    }
    for (const Pass& p : passes_) {
      std::vector<uint8_t>& has = has_frame_[p.master];
      std::vector<int32_t>& list = framed_[p.master];
      for (int32_t k = p.first; k < p.first + p.count; ++k) {
        const int32_t* cand = candidates_.data() + static_cast<size_t>(k) * max_candidates_;
        for (int32_t c = 0; c < candidate_count_[k]; ++c)
          if (!has[cand[c]]) {
            has[cand[c]] = 1;
            list.push_back(cand[c]);
          }
      }
    }
    for (int side = 0; side < 2; ++side) {
      const weft::ContactSurface& m = surf_[side];
      std::vector<SegmentFrame>& fr = frames_[side];
      fr.resize(static_cast<size_t>(std::max(m.n_segments, 0)));
      const std::vector<int32_t>& list = framed_[side];
      const int32_t n = static_cast<int32_t>(list.size());
#pragma omp parallel for schedule(static) if (n >= kParallelNodes)
      for (int32_t q = 0; q < n; ++q)
        make_frame(x, m.segments + 4 * list[q], round_off, fr[list[q]]);
    }
  }
  // Segment g's frame of this cycle (side: its surface), made into tmp where it has none.
  const SegmentFrame& frame(int side, int32_t g, const double* x, double round_off,
                            SegmentFrame& tmp) const {
    if (has_frame_[side][g]) return frames_[side][g];
    make_frame(x, surf_[side].segments + 4 * g, round_off, tmp);
    return tmp;
  }
  // The drift of the keys a cut list left out, from the motion of that node and of those
  // segments' nodes only (issue 9, cont24). The key of a pair (node k, segment g) is its
  // distance less half_seg; a common translation changes no distance, and the distance from a
  // point to a segment (the convex combinations of its nodes) changes by at most the point's
  // displacement plus the largest of the nodes' (the same convex combination, moved), so in
  // the frame of node k: since the search the key changed by at most max over the left-out
  // segments' nodes j of |D_j - D_k| (D = x - x_at_search, disp_) + the change of half_seg
  // (change_seg, added by the caller). The global bound (2 x the largest displacement of any
  // node since the search) is this with the fastest node of the model for both: on the
  // bench's decks the slug's, so every cut list was remade as if the slug were next to it.
  // A list remade in force() at cycle R (list position x_k(R)): the change since R is at
  // most max_j |(D_j - D_j(R)) - (D_k - D_k(R))| <= max_j |D_j - D_k| + max_j |D_j(R) -
  // D_k(R)|, the second term kept at R (left_out_ref_, with the change of half_seg up to R).
  // Plus round_off for the displacements'
  // own round-off (each below eps |x|). Infinite (the global bound decides) for lists of an
  // incremental search and those with more than kLeftOut left out. Where it keeps a list the
  // global bound would remake, no left-out segment can have come within the bar, so the
  // remade list would give the same choice (a strict order over the candidates, bench/README.md
  // speed14): the results are the same, only fewer lists are remade.
  static constexpr int32_t kLeftOut = 32;  // left-out segments kept per cut list (more: -1)
  double own_drift(int32_t k, const weft::ContactSurface& m, double round_off) const {
    const int32_t n = left_out_count_[k];
    if (n < 0) return std::numeric_limits<double>::infinity();
    const V3 dk = load(disp_.data(), slave_node_[k]);
    double d2 = 0.0;
    const int32_t* lo = left_out_.data() + static_cast<size_t>(k) * kLeftOut;
    for (int32_t q = 0; q < n; ++q) {
      const int32_t* sg = m.segments + 4 * lo[q];
      for (int c = 0; c < 4; ++c) {
        const V3 r = load(disp_.data(), sg[c]) - dk;
        d2 = std::max(d2, dot(r, r));
      }
    }
    return std::sqrt(d2) * (1.0 + 1e-9) + round_off + left_out_ref_[k];
  }
  std::vector<int32_t> left_out_;        // [slaves x kLeftOut] the segments a cut list left out
  std::vector<int32_t> left_out_count_;  // [slaves] how many; -1: not held (see own_drift)
  std::vector<double> left_out_ref_;     // [slaves] their nodes' displacement at a remake in force()
  std::vector<double> disp_;             // [3 x node] x - x_at_search of the tracked nodes (force())
  // Each slave node's segment of the last cycle (-1: none): force() projects it first. An
  // order only, no result depends on it (not saved with the run state).
  std::vector<int32_t> last_best_;
  // One scratch a thread of the largest team a parallel region can have (the solver sets the
  // thread count after bind).
  void reserve_scratch() {
    const size_t n = static_cast<size_t>(std::max(omp_get_max_threads(), 1));
    if (near_.size() < n) near_.resize(n);
  }
  static constexpr int kGridSplit = 2;  // grid cells per largest box extent (SegmentGrid)
  std::vector<std::vector<int32_t>> own_;  // [slaves] sorted segment ids (single surface)
  bool own_ready_ = false;

  bool single_, eroding_, one_way_;
  // An eroding contact's surface that an erosion re-bound with other segments (the fallback in
  // force() acts against it only); surf_sig_: its segments' signature at the last bind.
  bool surf_eroded_[2] = {false, false};
  uint64_t surf_sig_[2] = {0, 0};
  // FNV-1a over the segments' node indices: tells a surface that erosion changed (faces of
  // eroded elements left, newly exposed faces joined) from one it left as it was.
  static uint64_t segment_signature(const weft::ContactSurface& sf) {
    uint64_t h = 1469598103934665603ull;
    for (int64_t i = 0; i < 4 * static_cast<int64_t>(sf.n_segments); ++i) {
      h ^= static_cast<uint32_t>(sf.segments[i]);
      h *= 1099511628211ull;
    }
    return h ^ static_cast<uint64_t>(sf.n_segments);
  }
  bool one_sided_;  // non-automatic type: oriented segments; no thickness offset unless single (see the top)
  double fs_ = 0, fd_ = 0, dc_ = 0, vc_ = 0, vdc_ = 0, fsf_ = 1;
  double sfs_[2] = {1, 1}, sst_[2] = {0, 0}, sfst_[2] = {1, 1};
  int ssthk_ = 1;  // *CONTROL_CONTACT SSTHK (the core passes the deck's; params() says 0)
  // SSTHK 0 limits (ssthk_limits.h) [segments] / [nodes] per side; empty: none.
  std::vector<double> seg_cap_[2], node_cap_[2];
  bool caps_pending_ = false;  // SSTHK 0 without ContactSurface::min_edge: caps at the next search
  int soft_ = 0;
  double sofscl_ = 0.1, maxpar_ = 1.025, slsfac_ = 0.1;
  bool area_weighted_ = false;  // PENOPT 4/5
  std::unique_ptr<SegmentPenalty> seg_;  // SOFT = 2: segment-to-segment instead of node passes
  int max_candidates_ = 8;
  int bsort_ = 0;  // BSORT: 0 = search on motion only (needs_search)
  double margin_fraction_ = kMarginFraction;  // MARGIN

  // Outward normal and tributary vector area of a node of a surface with solid faces: the
  // area-weighted mean of the normals of its live solid segments, summed in segment order (the
  // order of node_segments_), computed when a node needs it.
  struct NodeGeometry {
    V3 normal;       // unit outward normal (0 if the node has no live solid face)
    V3 area_vector;  // a quarter (a third for a triangle) of each face's vector area
  };
  NodeGeometry node_geometry(int side, int32_t local, const double* x) const {
    const weft::ContactSurface& sf = surf_[side];
    NodeGeometry r;
    const std::vector<int32_t>& start = node_segment_start_[side];
    const std::vector<int32_t>& segs = node_segments_[side];
    for (int32_t it = start[local]; it < start[local + 1]; ++it) {
      const int32_t g = segs[it];
      if (sf.alive && !sf.alive[g]) continue;
      const int32_t* q = sf.segments + 4 * g;
      const V3 a = cross(load(x, q[2]) - load(x, q[0]), load(x, q[3]) - load(x, q[1]));
      // |a| = 2 A: a quarter (a third for a triangle) of the face's vector area per node.
      const double share = q[3] == q[2] ? 1.0 / 6.0 : 1.0 / 8.0;
      r.normal = r.normal + a;
      r.area_vector = r.area_vector + share * a;
    }
    const double len = norm(r.normal);
    if (len > 0.0) r.normal = (1.0 / len) * r.normal;
    return r;
  }

  weft::ContactSurface surf_[2];
  // Surfaces with solid faces: CSR of the solid segments at each node (one entry per corner
  // the node takes, segments in increasing order), for node_geometry().
  std::vector<int32_t> node_segment_start_[2];  // [n_nodes + 1]
  std::vector<int32_t> node_segments_[2];
  bool has_solid_[2] = {false, false};
  std::vector<Pass> passes_;
  std::vector<Slave> slaves_;
  std::vector<int32_t> candidates_;       // [K * slaves] segment ids, nearest first
  std::vector<int32_t> candidate_count_;  // [slaves]
  std::vector<SegmentGrid> grids_;        // one per pass
  std::vector<double> boxes_[2];          // per pass: [6 * master segments] inflated boxes
  std::vector<int32_t> tracked_;          // nodes of both surfaces (search-trigger motion)
  std::vector<double> x_at_search_;       // [3 * tracked] positions at the last search
  double margin_ = 0.0;
  double length_scale_ = 0.0;  // tolerances: half the smallest edge at the bind's first search
  double rank_bin_ = 1.0;      // kRankBin x length_scale_ (rank)
  // Verlet lists (needs_search): per slave the least key left out by the cut to K and the
  // drift of the keys between the search and the list's making; the running maximum of the
  // displacement since the search; whether a list was remade in force().
  std::vector<double> excluded_, d_ref_;
  std::vector<double> solid_diag_max_;  // per pass: largest box diagonal of a solid master face
  double d_max_ = 0.0;
  // The incremental search (search(), INCR): box positions of the segment nodes [3 x the
  // largest tracked node index + 1], list positions of the slave nodes [3 slaves]; scratch.
  bool incremental_ = false;
  bool warm_order_ = true;  // WARM
  std::vector<double> x_box_, x_list_;
  std::vector<uint8_t> moved_;   // [nodes] moved from its box position, this search
  std::vector<uint8_t> relist_;  // [slaves] gets a new list, this search
  struct Rebox {
    int32_t segment;
    double old_box[6];
  };
  std::vector<Rebox> reboxed_;
  std::vector<int32_t> keep_;
  // Per pass: the boxes remade since the full search (stale in grids_, whose buckets hold
  // their old place) and their own grid.
  std::vector<std::vector<uint8_t>> stale_;
  std::vector<std::vector<int32_t>> stale_list_;
  std::vector<SegmentGrid> moved_grids_;
  PointGrid points_;
  // Counts for WEFT_CONTACT_STATS (stderr at the end): searches, boxes and lists remade.
  struct Stats {
    int64_t full = 0, incremental = 0, reboxed = 0, relisted = 0, patched = 0;
    int64_t projected = 0;  // projections of force()'s segment choice
    // Eroding contacts' fallback (force()): nodes it held, and of those the late catches (held
    // from where they were caught, the depth booked as an offset).
    int64_t fallback_held = 0, late_caught = 0;
    // Lists remade in force() (a list cut to K that failed its check): the threads count, a
    // relaxed atomic (rare: no cost worth a per-thread count, and no result depends on it).
    std::atomic<int64_t> force_relisted{0};
    // Projections made to fill lists cut to K (node_candidates: searches and remakes).
    std::atomic<int64_t> list_projected{0};
  } stats_;
  // force(): what each slave node gives the model this cycle, summed in node order.
  // Depths up to this fraction of the contact thickness (of the segment's size where the
  // thickness is 0: solid faces) are round-off of touching surfaces, not initial penetrations.
  static constexpr double kInitialFloor = 1e-9;
  // ContactStep::initial (the core asks at t = 0 only): the penetrations this force() call
  // pushes, read from the records it has just written (in contact: Slave::gap and segment),
  // in node order; the deepest is the first of the largest. Reads only.
  void measure_initial(const double* x, weft::InitialPenetration& ip) const {
    ip = weft::InitialPenetration{};
    ip.measured = true;
    ip.floor_fraction = kInitialFloor;
    for (const Pass& p : passes_) {
      weft::InitialPenetration::Side& side = ip.side[p.slave];
      for (int32_t k = p.first; k < p.first + p.count; ++k) {
        if (!out_[k].contact) continue;
        const Slave& sl = slaves_[k];
        const InitialDepth idp = initial_depth(p, sl, x);
        const double depth = idp.depth;
        if (!(depth > kInitialFloor * idp.scale)) continue;
        ++side.count;
        if (depth > side.depth) {
          side.depth = depth;
          side.thickness = idp.tc;
          side.node = sl.node;
          side.segment = sl.segment;
        }
      }
    }
  }

  // A slave's depth at t = 0 as force() measured it (its gap beyond any re-bind offset), the
  // contact thickness there (SSTHK 0 caps included) and the scale its floor is a fraction of:
  // that thickness, or the segment's size where it is 0 (solid faces). One measure for the
  // IGNORE 0 moves and the t = 0 warning, so the two never disagree on what is penetrated.
  struct InitialDepth {
    double depth, tc, scale;
  };
  InitialDepth initial_depth(const Pass& p, const Slave& sl, const double* x) const {
    const weft::ContactSurface& ss = surf_[p.slave];
    const weft::ContactSurface& m = surf_[p.master];
    const double t_seg = m.thickness ? m.thickness[sl.segment] : 0.0;
    const double tc = 0.5 * contact_thickness(p.master, t_seg, seg_cap(p.master, sl.segment)) +
                      0.5 * contact_thickness(p.slave, ss.node_thickness ? ss.node_thickness[sl.local] : 0.0,
                                              node_cap(p.slave, sl.local));
    const double scale = tc > 0.0 ? tc : std::sqrt(segment_area(x, m.segments + 4 * sl.segment));
    return {sl.gap - sl.g_offset, tc, scale};
  }

  struct SlaveOut {
    V3 f;                 // force on the node (contact)
    double shape[4];      // N_i of its contact point on segment Slave::segment (contact)
    double work = 0.0;    // work of the interface over the step (worked)
    bool contact = false, worked = false;
  };
  std::vector<SlaveOut> out_;  // [slaves]
  std::vector<int32_t> slave_node_, slave_local_;  // [slaves] Slave::node, Slave::local
  int only_pass_ = -1;  // >= 0: force() runs this pass only (initial_moves)
  std::vector<double> thickness_at_search_[2];       // [segments] contact thickness per side
  std::vector<double> node_thickness_at_search_[2];  // [nodes]
  int64_t last_search_cycle_ = 0;
  bool searched_ = false;
};

}  // namespace

WEFT_PLUGIN("penalty_surface", "1.0.0", reg) { reg.contact<PenaltySurface>("penalty_surface"); }
