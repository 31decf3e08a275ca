#pragma once
// The warning of a penalty contact that starts penetrated (weft::InitialPenetration, measured
// by the plugin at t = 0): LS-DYNA with IGNORE 0 moves such nodes onto the surface at t = 0,
// weft pushes them out with the penalty force, so a deck that starts penetrated runs
// differently and the user must be told, with where the deepest one is.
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
// single surface; element_id(group, element index) gives a shell segment's element id.
std::string initial_penetration_warning(const ContactDef& def, const InitialPenetration& ip,
                                        const SurfaceData& a, const SurfaceData* b,
                                        const std::vector<int64_t>& node_ids,
                                        const std::function<int64_t(int32_t, int64_t)>& element_id);

}  // namespace weft
