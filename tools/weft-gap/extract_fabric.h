#pragma once
// Fabric observables of a bullet fired along -z into a woven layer (examples/single_layer, the
// study's section 4.3), read from weft's own run outputs (erosion.csv, matsum.csv, glstat.csv,
// d3plot.h5) with weft-post's definitions (tools/post/single_layer.cpp, broken_yarns.h; the
// same library functions, so weft-gap and weft-post cannot drift apart):
//   fabric_broken_yarns          distinct yarns cut through (a cross-section of the yarn lost all
//                                its strips; broken_yarns.h), the quarter model's count
//   fabric_first_break_time      ti: the first yarn break [s]
//   fabric_perforation_time      tp: the last yarn break, the end of the fabric failure [s]
//   perforated                   1 when in some state the whole bullet lies below the lowest node
//                                of the yarns not broken by then, else 0
//   projectile_residual_velocity -p_z / m of the bullet part in matsum's last row [m/s],
//                                m = p0^2 / (2 KE0) from its first row
//   fabric_deflection_at         largest -u_z of a node of a live yarn element (roles yarn,
//                                yarn_nofail) at `time` [s], linear between the states [m];
//                                or `at` = "first_break" / "last_break": at ti / tp (the
//                                study's zi / zp; an error when no yarn broke)
//   fabric_yarn_break_time       the break time of the yarn named by `yarn` ("Wp1") [s]; an
//                                error when it did not break
//   fabric_yarn_break_group      its place in the broken-yarn sequence (1 = the first group;
//                                breaks within `window` s, default 0.5 us, share a group, as
//                                weft-post prints "Wp1, Wf1 -> Wf0"); 0 when it did not break
//   fabric_layers_perforated     a pack: how many of its layers (`layers_json`, one layer file
//                                per layer, ';' between them, relative to the campaign file)
//                                the whole bullet has passed, each by perforated's test against
//                                that layer's own intact yarns
// Options: layer (text; the layer's metadata, `weft-layers show --json`: parts with roles, yarns
// with element ranges; relative to the run folder; default "../layer.json", run.sh's layout) or
// layer_json (the same file relative to the campaign file: one layer for every run folder),
// bullet_part (default 10, the example's), time or at (fabric_deflection_at only, one of them).
#include <string>
#include <vector>

#include "extract.h"

namespace weft::gap {

bool is_fabric_extractor(const std::string& extractor);
const std::vector<std::string>& fabric_extractor_names();
void check_fabric_observable(const ObservableDef& o, std::vector<std::string>& errors);
// u: break times, one solver step at the break (glstat time_step: the erosion check runs once a
// cycle); residual velocity, half its range over the last 10 % of the bullet's matsum rows (at
// least the last two); deflection, half its change over the state interval around `time` (the
// linear reading's bound for a monotone history); counts and perforated, 0.
Value extract_fabric(const ObservableDef& o, const std::string& out_dir);

}  // namespace weft::gap
