#include "contact/initial_penetration.h"

#include <cstdio>

namespace weft {

namespace {

std::string g10(double v) {
  // Ten digits: the depth is checked against the geometry by the tests from this text.
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string side_text(const InitialPenetration::Side& s, const char* nodes_of, const char* into,
                      const SurfaceData& master, const std::vector<int64_t>& node_ids,
                      const std::function<int64_t(int32_t, int64_t)>& element_id) {
  std::string t = std::to_string(s.count) + " slave node" + (s.count == 1 ? "" : "s") + " of " +
                  nodes_of + " inside " + into + ", the deepest node " +
                  std::to_string(node_ids[s.node]) + " by " + g10(s.depth);
  if (s.thickness > 0.0)
    t += " (" + g10(s.depth / s.thickness) + " x its contact thickness " + g10(s.thickness) + ")";
  else
    t += " (contact thickness 0: solid faces)";
  const size_t g = static_cast<size_t>(s.segment);
  t += " into the segment of nodes";
  const int32_t* q = master.segments.data() + 4 * g;
  for (int c = 0; c < 4; ++c)
    if (c < 3 || q[3] != q[2]) {
      // Appended in two parts: GCC 12 warns falsely (-Wrestrict) on " " + std::string here.
      t += ' ';
      t += std::to_string(node_ids[q[c]]);
    }
  if (g < master.src_group.size() && master.src_group[g] >= 0)
    t += " (shell element " + std::to_string(element_id(master.src_group[g], master.src_elem[g])) + ")";
  else
    t += " (a solid face)";
  return t;
}

}  // namespace

std::string initial_penetration_warning(const ContactDef& def, const InitialPenetration& ip,
                                        const SurfaceData& a, const SurfaceData* b,
                                        const std::vector<int64_t>& node_ids,
                                        const std::function<int64_t(int32_t, int64_t)>& element_id,
                                        bool moves_nodes) {
  if (!ip.measured || (ip.side[0].count == 0 && ip.side[1].count == 0)) return "";
  std::string w = def.loc.str() + ": contact " + std::to_string(def.id);
  if (!def.title.empty()) w += " '" + def.title + "'";
  w += " (" + def.keyword + ") starts penetrated at t = 0: ";
  std::string sides;
  if (ip.side[0].count > 0)
    sides = side_text(ip.side[0], b ? "surface A" : "the surface", b ? "surface B" : "it",
                      b ? *b : a, node_ids, element_id);
  if (b && ip.side[1].count > 0)
    sides += (sides.empty() ? "" : "; ") +
             side_text(ip.side[1], "surface B", "surface A", a, node_ids, element_id);
  w += sides + (moves_nodes
                    ? ". LS-DYNA with IGNORE 0 would move these nodes to the surface at t = 0, and "
                      "weft moved the others (see its IGNORE 0 list); these it did not move (held "
                      "by a constraint, or left by its bounded rounds), so weft pushes "
                    : ". LS-DYNA with IGNORE 0 would move these nodes to the surface at t = 0; "
                      "this contact does not move nodes, so weft pushes ") +
       "them out with the penalty force and books that work as negative sliding energy (depths "
       "up to " + g10(ip.floor_fraction) + " x the contact thickness, or x the segment's size for "
       "solid faces, are not counted)";
  return w;
}

}  // namespace weft
