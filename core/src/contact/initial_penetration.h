#pragma once
// The warning of a penalty contact that is still penetrated at its first force of t = 0
// (weft::InitialPenetration, measured by the plugin): LS-DYNA with IGNORE 0 moves such nodes onto
// the surface at t = 0, and so does weft (weft::InitialMoves) except for nodes a constraint holds
// or contacts that do not move nodes; what is left the penalty pushes out, so the run differs
// from LS-DYNA's there and the user must be told, with where the deepest one is.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "contact/surfaces.h"
#include "model/model.h"
#include "weft/contact.h"

namespace weft {

// One line naming the contact, per side the count and the deepest (node id, the segment's
// nodes and shell element, depth, depth / contact thickness), and what weft does instead of
// LS-DYNA; "" where nothing penetrates (or the plugin did not measure). `b` is null for a
// single surface; element_id(group, element index) gives a shell segment's element id;
// moves_nodes: the contact did the IGNORE 0 moves (what is left was held by a constraint).
std::string initial_penetration_warning(const ContactDef& def, const InitialPenetration& ip,
                                        const SurfaceData& a, const SurfaceData* b,
                                        const std::vector<int64_t>& node_ids,
                                        const std::function<int64_t(int32_t, int64_t)>& element_id,
                                        bool moves_nodes);

}  // namespace weft
