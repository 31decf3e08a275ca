#pragma once
// Weaving one fabric layer the study's way (PHYSICS.md section 1, study section 2.2-2.3), through
// weft's own reader, solver and plugins: straight yarns (warps along x, wefts along y) are lifted
// in z by a prescribed displacement, alternately up and down, so that every crossing is clear;
// then the lift ends, single-surface contact is born and the stretched yarns pull themselves
// onto each other under global damping until the kinetic energy is below a tolerance of the
// internal energy. The relaxed patch is assembled with an orthotropic membrane far field tied to
// its edge, the relaxed stresses scaled to the recipe's residual fraction.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "recipe.h"
#include "weft/registry.h"

namespace weft::weave {

struct WeaveOptions {
  std::shared_ptr<const Registry> registry;  // the plugins (elastic, yarn law, shell, contact)
  int threads = 0;                           // 0: OpenMP's default
  std::function<void(const std::string&)> progress;  // one line now and then; empty: silent
};

struct WovenLayer {
  // LS-DYNA keyword text, an include (no *KEYWORD / *END): nodes at the relaxed coordinates,
  // parts, sections, materials, elements with thickness, initial stresses, node and part sets,
  // the yarn-yarn single-surface contact and the patch-edge tie to the membrane.
  std::string include_k;
  // {"parts": [{"id","role","title"}], "yarns": [{"name","part","elements"}], "sets": {...},
  //  "report": {...}} (weaver.cpp, to_json).
  nlohmann::json meta;
  std::string recipe_toml;
  // The weaving run itself, whole: its deck (the patch alone, lifted, with the yarn contact and
  // damping) and its run state when it was judged relaxed (core/src/time/run_state.h bytes).
  // `weft run weave.k --restart state` continues the relaxation; the library keeps both.
  std::string weave_deck, weave_state;
};

// The version of what the weaver makes from a recipe, stored in each woven layer's report
// ("weaver_version"). Bumped whenever the same recipe gives another layer, so a library layer
// woven by an older weaver is known as such (`weft-layers version`, examples/single_layer/run.sh
// weaves again): the solver's version string does not move with the weaver.
//   1: until stop 17 (layers without the field are taken as 1).
//   2: weft shells and the membrane beyond the weft ends numbered with edge 1-2 along the fibres.
//   3: the recipe's [contact] ssthk (default 0, LS-DYNA's) is the weave's *CONTROL_CONTACT SSTHK
//      and the layer's; until 2 every layer was woven under SSTHK 1, whatever its recipe says.
//   4: under SSTHK 0 the initial penetrations are removed against the contact thickness of the
//      geometry as written (the 0.4 x edge caps made again after each removal, weaver.cpp), so
//      the layer starts with no penetration under its own contact; SSTHK 1 layers unchanged.
inline constexpr int kWeaverVersion = 4;

// The *CONTROL_CONTACT SSTHK a stored layer was woven under and is made for, from its report
// ("ssthk", written since weaver version 3). A report without it is of a layer woven before the
// recipe key existed, under SSTHK 1: it reads as 1, so that the library's layers keep their
// meaning (its stored recipe, parsed today, would say the new default 0).
inline int woven_ssthk(const nlohmann::json& report) {
  if (!report.is_object() || !report.contains("ssthk")) return 1;
  const auto& v = report.at("ssthk");
  if (!v.is_number_integer() || (v.get<int>() != 0 && v.get<int>() != 1))
    throw std::runtime_error("layer report: ssthk = " + v.dump() + " must be 0 or 1");
  return v.get<int>();
}

// The *CONTROL_CONTACT a run of a layer woven under `ssthk` states: card 1 at LS-DYNA's
// defaults, card 2 with that SSTHK. The weave, the layer's export and weft-layers' tension and
// impact decks write the same text, so that weft's reader accepts them together (a repeated
// *CONTROL_CONTACT must agree in every field) and refuses a master deck that states another.
inline std::string control_contact_card(int ssthk) {
  std::string card = "*CONTROL_CONTACT\n0.1,0,1,0,1,0,1,0\n0,0,0,0,0,";
  card += ssthk ? '1' : '0';
  card += ",0,0\n";
  return card;
}

// Throws RecipeError for a bad recipe (every problem, naming the entry and line) and
// std::runtime_error when the weave does not relax (saying how far it got).
WovenLayer weave(const std::string& recipe_toml, const std::string& recipe_name_for_errors,
                 const WeaveOptions& options);

// Largest interpenetration of shells of different yarns in a deformed patch, measured as weft's
// penalty contact measures it: for each node, the contact gap (half the sum of the node's
// largest shell thickness and the segment's) minus its distance to the closest point of each
// segment of another yarn, interior, edge or vertex (a shell's contact surface is rounded by
// t/2 around its edges). 0 when nothing penetrates. Exposed for the tests.
struct PatchGeometry {
  std::vector<double> x;            // [3 n] node coordinates
  std::vector<int> node_yarn;       // [n] yarn index of each node
  std::vector<double> node_thick;   // [n] largest thickness of the strips at the node
  std::vector<int> quads;           // [4 m] node indices (0-based)
  std::vector<double> quad_thick;   // [m]
  std::vector<int> quad_yarn;       // [m]
  std::vector<char> locked;         // [3 n] degrees of freedom a correction must not move (may be empty)
};
double max_penetration(const PatchGeometry& g);
// The same geometry with the thickness a single surface contact takes under *CONTROL_CONTACT
// SSTHK `ssthk`: 1 the actual one, 0 at most 0.4 x the shortest edge of each quad in g.x (a
// node: of the largest limit of its quads), as weft's penalty contact does.
PatchGeometry contact_geometry(const PatchGeometry& g, int ssthk);
// Moves penetrating nodes out along the direction of the quad they are deepest in (its normal,
// or from its closest edge or vertex), without stress, as LS-DYNA removes initial penetrations
// of automatic contacts; returns the largest total move of a node and the number of nodes moved.
double remove_penetrations(PatchGeometry& g, int& moved);

}  // namespace weft::weave
