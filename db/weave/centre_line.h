#pragma once
// The smoothness check of a woven yarn's relaxed centre line (crimp23: at the automatic damping
// a stress-free undulation of 0.3 or more leaves a node-to-node zig-zag in the yarns that the
// KE/IE settle check does not see, the written layer keeps as its stress-free shape, and that
// adds about 0.5 % of false crimp).
//
// Geometry: a yarn passes over one crossing and under the next, so its centre line is a wave of
// half-wavelength one pitch p. Its smooth shape, the cosine z = H cos(pi s / p) through the
// yarn's own extreme heights (H = half the range of its centre-line z), has at node spacing ds
// the second difference z[a-1] - 2 z[a] + z[a+1] = -2 (1 - cos(pi ds / p)) z[a], at most
// c H with c = 2 (1 - cos(pi ds / p)) (0.152 at 8 elements per pitch). A node-to-node zig-zag
// of amplitude e (+e, -e, +e, ...) adds 4 e to every node's second difference, with alternating
// sign. The check allows kCentreLineFactor x c H: a relaxed yarn that wraps over its crossings
// more sharply than a cosine stays under it, a zig-zag of e > (factor - 1) c H / 4 does not.
#include <string>
#include <vector>

namespace weft::weave {

// Allowed |second difference| = factor x that of the yarn's own cosine. 3, from the layers woven
// by this weaver (ratios below at this factor; the commit has the commands): the clean ones stay
// at or under 0.64 (1.93 cosines: the quarter 10 x 10 recipes at u 0, whose crossings pressed by
// the contact bend the yarn more sharply than a cosine; u 0.4 at damping 7.8e6: 0.44), the
// zig-zags are at 2.0 or more (u 0.3 / 0.4 at the automatic damping of the 10 x 10 patch, 2.6e6:
// 2.02 / 2.27, 6.1 / 6.8 cosines). 3 sits between the two, a margin of 1.6 to the clean side
// (0.64: candidates/sfs1.toml) and 2 to the zig-zag side; as a zig-zag amplitude it refuses
// e > c H / 2 (4 um at H = 52 um, where crimp23's measured one is about 9 um).
inline constexpr double kCentreLineFactor = 3.0;

struct CentreLineMeasure {
  int node = -1;            // along-index of the worst node (-1: too few nodes to judge)
  double second_difference = 0.0;  // |z[a-1] - 2 z[a] + z[a+1]| there [m]
  double allowed = 0.0;     // factor x 2 (1 - cos(pi ds / p)) x H [m]
  double amplitude = 0.0;   // H: half the range of the centre line's z [m]
  double ratio = 0.0;       // second_difference / allowed (0 for a flat yarn)
};

// z: centre-line heights at equal spacing ds along one yarn; mirrored_first: the first node lies
// on a symmetry plane (its mirror neighbour z[-1] = z[1] is counted, so the node on the plane is
// judged too). A yarn flatter than `flat` (H below it, e.g. round-off of straight yarns) passes.
CentreLineMeasure measure_centre_line(const std::vector<double>& z, double ds, double pitch,
                                      bool mirrored_first, double factor = kCentreLineFactor,
                                      double flat = 1e-9);

}  // namespace weft::weave
