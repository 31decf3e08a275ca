// Two elastic blocks in penalty contact, both hexahedra: the upper one (2 x 2 x 1, 4 x 4 x 2 mm)
// with its bottom `depth` below the top of the lower one (3 x 3 x 1, 6 x 6 x 2 mm, base held;
// depth < 0: above it), one *CONTACT_AUTOMATIC_SURFACE_TO_SURFACE between the parts, 4 us.
// Shared by the first-cycle energy test (an initial penetration's force booked over the half
// step) and the initial-penetration warning test.
#pragma once

#include <string>
#include <vector>

#include "deck_builder.h"

namespace weft::testing {

// vz != 0: the upper block starts at that z velocity. id_title: "ID,TITLE" of the _ID option
// (nullptr: the contact without it).
inline std::string two_blocks_deck(double depth, double vz = 0.0, const char* id_title = nullptr) {
  DeckBuilder d;
  d.line("*KEYWORD").line("*CONTROL_TERMINATION").line("4e-6,0");
  d.line("*DATABASE_GLSTAT").line("1e-12").line("*DATABASE_SLEOUT").line("1e-12");
  d.line("*PART").line("upper").line("1,1,1,0,1").line("*PART").line("lower").line("2,1,1,0,1");
  d.line("*SECTION_SOLID").line("1,1");
  d.line("*HOURGLASS").line("1,4,0.05");
  d.line("*MAT_ELASTIC").line("1,7800,200e9,0.3");
  d.brick(2, 2, 1, 4e-3, 4e-3, 2e-3, 1, 1, 1, -2e-3, -2e-3, -depth);
  d.brick(3, 3, 1, 6e-3, 6e-3, 2e-3, 2, 101, 101, -3e-3, -3e-3, -2e-3);
  std::vector<int> base;
  for (int k = 0; k < 16; ++k) base.push_back(101 + k);  // z = -2 mm: the lower block's base
  d.node_set(1, base).line("*BOUNDARY_SPC_SET").line("1,0,1,1,1");
  if (vz != 0.0) d.fmt("*INITIAL_VELOCITY_GENERATION\n1,2,0,0,0,%g\n0,0,0,0,0,0", vz);
  if (id_title)
    d.line("*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE_ID").line(id_title);
  else
    d.line("*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE");
  d.line("1,2,3,3").line("0.0,0.0").line("1.0,1.0");
  d.line("*END");
  return d.text();
}

// `deck` with DOFX and DOFY of `nodes` held (*SET_NODE_LIST `sid` + *BOUNDARY_SPC_SET): a
// penetrating node held by an SPC is not moved by IGNORE 0 at t = 0 (Solver: the penalty
// pushes it out, along z where z is free), so a test of that push keeps its penetration.
inline std::string hold_xy(const std::string& deck, const std::vector<int>& nodes, int sid = 2) {
  DeckBuilder d;
  d.node_set(sid, nodes).line("*BOUNDARY_SPC_SET").fmt("%d,0,1,1,0", sid);
  std::string out = deck;
  out.replace(out.rfind("*END"), 4, d.text() + "*END");
  return out;
}

// The nodes of the two-blocks deck that start inside the other block (depth > 0): the upper
// block's bottom nodes 1-9 and the lower block's top nodes under it, 122 123 126 127.
inline const std::vector<int>& two_blocks_penetrating_nodes() {
  static const std::vector<int> n = {1, 2, 3, 4, 5, 6, 7, 8, 9, 122, 123, 126, 127};
  return n;
}

}  // namespace weft::testing
