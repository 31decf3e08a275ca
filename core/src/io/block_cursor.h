#pragma once
// Per-block line cursor shared by the keyword handlers (keyword_reader.cpp and the handler files
// beside it). Row keywords (nodes, elements, set members) skip blank lines; inside a group of
// cards a blank line is an all-default card, as in LS-DYNA. A new group starts only while a
// non-blank line is left, so trailing blank lines never open an empty entity.
#include <cstddef>

#include "io/card_reader.h"

namespace weft {

struct Cursor {
  const KeywordBlock& b;
  size_t i = 0;
  explicit Cursor(const KeywordBlock& blk) : b(blk) {}
  bool done() const { return i >= b.lines.size(); }
  bool rest_blank() const {
    for (size_t k = i; k < b.lines.size(); ++k)
      if (!b.lines[k].blank()) return false;
    return true;
  }
  const DeckLine* next() { return i < b.lines.size() ? &b.lines[i++] : nullptr; }
  const DeckLine* next_nonblank() {
    while (i < b.lines.size() && b.lines[i].blank()) ++i;
    return next();
  }
};

}  // namespace weft
