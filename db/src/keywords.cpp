// Keyword text of a stored layer. Every keyword is written in long format ("*NODE +": a field
// may hold 20 characters) with comma-separated fields, so that values keep their digits (the
// shortest text that reads back to the same double when it fits in 20 characters, else 14-15
// significant digits) without padding every field to 20 columns (a 10k-shell layer is about
// 3x smaller than padded).
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <string>

#include "weft/db/layer_store.h"

namespace weft::db {

namespace {

class Writer {
 public:
  std::string out;
  void line(const std::string& s) { out += s; out += '\n'; }
  void kw(const std::string& k) { line(k + " +"); }
  void i(int64_t v) {
    char b[32];
    std::snprintf(b, sizeof b, "%lld,", static_cast<long long>(v));
    out += b;
  }
  void r(double v) {
    char b[40];
    auto res = std::to_chars(b, b + sizeof b, v);
    size_t n = static_cast<size_t>(res.ptr - b);
    if (n > 20) {
      for (int p = 14; p > 4; --p) {
        n = static_cast<size_t>(std::snprintf(b, sizeof b, "%.*e", p, v));
        if (n <= 20) break;
      }
    }
    out.append(b, n);
    out += ',';
  }
  void blank() { out += ','; }
  // A field of a Params map: blank when absent (the reader's default applies).
  void p(const Params& f, const char* name) {
    if (f.has(name)) r(f.get(name)); else blank();
  }
  void end() {
    while (!out.empty() && (out.back() == ' ' || out.back() == ',')) out.pop_back();
    out += '\n';
  }
};

template <class T>
std::vector<const T*> by_id(const std::vector<T>& v) {
  std::vector<const T*> p;
  for (const auto& x : v) p.push_back(&x);
  std::stable_sort(p.begin(), p.end(), [](const T* a, const T* b) { return a->id < b->id; });
  return p;
}

void write_nodes(Writer& w, const Model& m) {
  w.kw("*NODE");
  for (const auto* n : by_id(m.nodes)) {
    w.i(n->id); w.r(n->x[0]); w.r(n->x[1]); w.r(n->x[2]); w.i(n->tc); w.i(n->rc);
    w.end();
  }
}

void write_shells(Writer& w, const Model& m) {
  w.kw("*ELEMENT_SHELL_THICKNESS");
  for (const auto* e : by_id(m.shells)) {
    w.i(e->id); w.i(e->pid);
    for (auto n : e->n) w.i(n);
    w.end();
    for (auto t : e->thickness) w.r(t);
    w.r(e->beta);
    w.end();
  }
}

void write_stress(Writer& w, const Model& m) {
  if (m.initial_stress_shell.empty()) return;
  std::vector<const InitialStressShell*> s;
  for (const auto& x : m.initial_stress_shell) s.push_back(&x);
  std::stable_sort(s.begin(), s.end(), [](auto* a, auto* b) { return a->eid < b->eid; });
  w.kw("*INITIAL_STRESS_SHELL");
  for (const auto* x : s) {
    // EID NPLANE NTHICK NHISV NTENSR LARGE NTHINT NTHHSV: one point (what weft stores).
    w.i(x->eid); w.i(1); w.i(1); w.i(static_cast<int64_t>(x->history.size()));
    w.i(0); w.i(0); w.i(0); w.i(0);
    w.end();
    w.r(0.0);
    for (auto v : x->sigma) w.r(v);
    w.r(x->eps_p);
    w.end();
    for (size_t k = 0; k < x->history.size(); ++k) {
      w.r(x->history[k]);
      if (k % 8 == 7 || k + 1 == x->history.size()) w.end();
    }
  }
}

void write_ids(Writer& w, const std::vector<int64_t>& ids) {
  for (size_t k = 0; k < ids.size(); ++k) {
    w.i(ids[k]);
    if (k % 8 == 7 || k + 1 == ids.size()) w.end();
  }
}

const char* kContactCards[4][8] = {
    {"SURFA", "SURFB", "SURFATYP", "SURFBTYP", "SABOXID", "SBBOXID", "SAPR", "SBPR"},
    {"FS", "FD", "DC", "VC", "VDC", "PENCHK", "BT", "DT"},
    {"SFSA", "SFSB", "SAST", "SBST", "SFSAT", "SFSBT", "FSF", "VSF"},
    {"SOFT", "SOFSCL", "LCIDAB", "MAXPAR", "SBOPT", "DEPTH", "BSORT", "FRCFRQ"}};

void write_contact(Writer& w, const ContactDef& c) {
  // Always with _ID so that ids survive stacking (LS-DYNA numbers contacts without _ID by
  // position, which a package would collide).
  std::string kw = c.keyword;
  // A single surface contact's shell thickness follows *CONTROL_CONTACT SSTHK: say so where the
  // contact is, since the two settings give different contacts wherever a shell is thicker than
  // 0.4 x its shortest edge (a woven layer's export states its own, layer_keywords).
  if (c.single_surface && !(c.fields.get_or("SAST", 0.0) > 0.0))
    w.line("$ shell contact thickness from *CONTROL_CONTACT SSTHK (0, LS-DYNA's default: at most "
           "0.4 x the element's shortest edge; 1: actual)");
  w.kw(kw + "_ID");
  // CID then the heading after the comma (free text, commas allowed).
  w.out += std::to_string(c.id) + "," + c.title.substr(0, 70);
  w.end();
  for (int card = 0; card < 4; ++card) {
    if (card == 3) {
      bool any = false;
      for (auto* n : kContactCards[3]) any = any || c.fields.has(n);
      if (!any) break;
    }
    for (int k = 0; k < 8; ++k) {
      const char* n = kContactCards[card][k];
      if (card == 0 && k == 0) w.i(c.surfa);
      else if (card == 0 && k == 1) w.i(c.single_surface ? 0 : c.surfb);
      else if (card == 0 && k == 2) w.i(c.surfatyp);
      else if (card == 0 && k == 3) w.i(c.surfbtyp);
      else w.p(c.fields, n);
    }
    w.end();
    if (card == 2 && c.eroding) {
      // ISYM EROSOP IADJ: weft lets exposed faces join (EROSOP 1) and takes part boundaries.
      w.i(0); w.i(1);
      w.end();
    }
  }
}

}  // namespace

std::string layer_keywords(const Layer& l, const Registry& reg, const std::string& comment) {
  Writer w;
  const Model& m = l.model;
  w.line("$ weft layer '" + l.name + "' (content " + l.content_hash.substr(0, 16) + ")" +
         (comment.empty() ? "" : ": " + comment));
  for (const auto* p : by_id(m.parts)) {
    if (p->secid == 0 && p->mid == 0) {
      w.line("$ part " + std::to_string(p->id) + ": defined by the master deck (no section or material stored)");
      continue;
    }
    w.kw("*PART");
    w.line(p->title.empty() ? std::string("part ") + std::to_string(p->id) : p->title.substr(0, 70));
    w.i(p->id); w.i(p->secid); w.i(p->mid); w.i(0); w.i(p->hgid);
    w.end();
  }
  for (const auto* s : by_id(m.sections)) {
    w.kw("*SECTION_SHELL");
    const Params& f = s->fields;
    w.i(s->id);
    for (auto* n : {"ELFORM", "SHRF", "NIP", "PROPT", "QR", "ICOMP", "SETYP"}) w.p(f, n);
    w.end();
    for (auto* n : {"T1", "T2", "T3", "T4", "NLOC", "MAREA", "IDOF", "EDGSET"}) w.p(f, n);
    w.end();
  }
  for (const auto* c : by_id(m.materials)) {
    const MaterialFactory* f = reg.material_for_keyword(c->keyword);
    if (!f)
      throw DbError("layer '" + l.name + "': material " + std::to_string(c->id) + " is " + c->keyword +
                    " (plugin " + c->plugin + "), which no loaded plugin reads: cannot write its cards");
    w.kw(c->keyword + (c->title.empty() ? "" : "_TITLE"));
    if (!c->title.empty()) w.line(c->title);
    // Cards up to the last one holding a field (at least the required ones).
    size_t ncards = static_cast<size_t>(std::max(1, f->keyword.required_cards));
    for (size_t k = 0; k < f->keyword.cards.size(); ++k)
      for (const auto& n : f->keyword.cards[k])
        if (n != "-" && n != "MID" && c->fields.has(n)) ncards = std::max(ncards, k + 1);
    for (size_t k = 0; k < ncards && k < f->keyword.cards.size(); ++k) {
      for (const auto& n : f->keyword.cards[k]) {
        if (n == "MID") w.i(c->id);
        else if (n == "-") w.blank();
        else w.p(c->fields, n.c_str());
      }
      w.end();
    }
  }
  for (const auto* h : by_id(m.hourglasses)) {
    w.kw("*HOURGLASS");
    w.i(h->id);
    for (auto* n : {"IHQ", "QM", "IBQ", "Q1", "Q2", "QB", "QW"}) w.p(h->fields, n);
    w.end();
  }
  write_nodes(w, m);
  write_shells(w, m);
  write_stress(w, m);
  for (const auto* s : by_id(m.node_sets)) {
    w.kw("*SET_NODE_LIST");
    w.i(s->id);
    w.end();
    write_ids(w, s->nodes);
  }
  for (const auto* s : by_id(m.part_sets)) {
    w.kw("*SET_PART_LIST");
    w.i(s->id);
    w.end();
    write_ids(w, s->parts);
  }
  for (const auto* s : by_id(m.segment_sets)) {
    w.kw("*SET_SEGMENT");
    w.i(s->id);
    w.end();
    for (const auto& seg : s->segments) {
      for (auto n : seg) w.i(n);
      w.end();
    }
  }
  // A woven layer (one with a recipe, or whose report records ssthk: an export imported again)
  // was woven under one *CONTROL_CONTACT SSTHK and its contact
  // is made for it (weaver.h; the report's "ssthk", absent = 1 for layers woven before the
  // recipe key existed). The export states that card, as the weave deck did: a master deck
  // without one then runs the layer as it was made (LS-DYNA reads an include's control card
  // too), and weft's reader refuses a master deck whose *CONTROL_CONTACT differs, naming both
  // places (io/control_contact_repeat.h), rather than run the layer thinner or thicker than it
  // was woven (the single-layer example's outcome flips with it). Copies of one layer in a
  // package repeat the same card, which the reader accepts; layers of different SSTHK in one
  // deck are refused, as no one setting can serve both.
  bool single = false;
  for (const auto& c : m.contacts) single = single || c.single_surface;
  const bool has_key = l.report.is_object() && l.report.contains("ssthk");
  if (single && (!l.recipe.empty() || has_key)) {
    int ssthk = 1;
    if (has_key) {
      const auto& v = l.report.at("ssthk");
      if (!v.is_number_integer() || (v.get<int>() != 0 && v.get<int>() != 1))
        throw DbError("layer '" + l.name + "': report ssthk = " + v.dump() + " must be 0 or 1");
      ssthk = v.get<int>();
    }
    w.line(std::string("$ woven under *CONTROL_CONTACT SSTHK ") + (ssthk ? "1 (the actual yarn thickness)" :
           "0 (LS-DYNA's default: at most 0.4 x the shortest edge)") +
           ", card 1 at LS-DYNA's defaults: a master deck must state the same or none");
    w.line("*CONTROL_CONTACT");
    w.line("0.1,0,1,0,1,0,1,0");
    w.line(std::string("0,0,0,0,0,") + (ssthk ? "1" : "0") + ",0,0");
  }
  for (const auto* c : by_id(m.contacts)) write_contact(w, *c);
  return w.out;
}

std::string dynain_keywords(const Layer& l) {
  Writer w;
  w.line("*KEYWORD");
  w.line("$ dynain of weft layer '" + l.name + "' (content " + l.content_hash.substr(0, 16) +
         "): geometry, thickness and stress, as *INTERFACE_SPRINGBACK_LSDYNA writes them");
  write_nodes(w, l.model);
  write_shells(w, l.model);
  write_stress(w, l.model);
  w.line("*END");
  return w.out;
}

}  // namespace weft::db
