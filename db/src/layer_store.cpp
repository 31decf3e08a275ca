#include "weft/db/layer_store.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "io/control_contact_repeat.h"
#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "schema.h"
#include "sha256.h"
#include "sqlite.h"
#include "time/run_state.h"
#include "weft/plugin.h"

namespace weft::db {

struct LayerStore::Impl {
  sql::Db db;
  int version = 0;
  explicit Impl(const std::string& path, bool must_exist) : db(path, must_exist) {}
};

namespace {

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

std::string sq(const std::string& s) { return "'" + s + "'"; }

void need_states(int version, const std::string& path) {
  if (version < 3)
    throw DbError(path + ": this library is at schema version " + std::to_string(version) +
                  ", run states need version 3");
}

// ---- content hash: a canonical byte string of everything stored, sorted by id ----
class Canon {
 public:
  std::string s;
  void i(int64_t v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); }
  // -0.0 hashes as 0.0: SQLite stores an integral REAL as an integer, so a stored -0.0 (a
  // quarter turn makes them) reads back as 0.0.
  void d(double v) {
    if (v == 0.0) v = 0.0;
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void t(const std::string& v) { i(static_cast<int64_t>(v.size())); s += v; }
  void params(const Params& p) {
    i(static_cast<int64_t>(p.all().size()));
    for (const auto& [k, v] : p.all()) { t(k); d(v); }
  }
};

template <class T, class K>
std::vector<const T*> sorted(const std::vector<T>& v, K key) {
  std::vector<const T*> p;
  p.reserve(v.size());
  for (const auto& x : v) p.push_back(&x);
  std::stable_sort(p.begin(), p.end(), [&](const T* a, const T* b) { return key(*a) < key(*b); });
  return p;
}
auto by_id = [](const auto& x) { return x.id; };

// The part of the model a layer holds; anything else in an include is refused by name.
std::vector<std::string> not_storable(const Model& m) {
  std::vector<std::string> bad;
  auto first = [&](const char* what, size_t n, const SourceLoc& loc) {
    if (n) bad.push_back(loc.str() + ": " + what + " is not part of a layer (" + std::to_string(n) +
                         " read): it belongs in the master deck");
  };
  auto loc_of = [](const auto& v) { return v.empty() ? SourceLoc{} : v.front().loc; };
  if (!m.solids.empty())
    bad.push_back(m.solids.front().file + ":" + std::to_string(m.solids.front().line) +
                  ": *ELEMENT_SOLID is not part of a layer (layers are shells)");
  first("*BOUNDARY_SPC", m.spcs.size(), loc_of(m.spcs));
  first("*BOUNDARY_PRESCRIBED_MOTION", m.motions.size(), loc_of(m.motions));
  first("*INITIAL_VELOCITY", m.initial_velocities.size(), loc_of(m.initial_velocities));
  first("*RIGIDWALL_PLANAR", m.rigid_walls.size(), loc_of(m.rigid_walls));
  first("*CONSTRAINED_TIE-BREAK", m.tie_breaks.size(), loc_of(m.tie_breaks));
  first("*DEFINE_CURVE", m.curves.size(), loc_of(m.curves));
  first("*LOAD_BODY", m.body_loads.size(), loc_of(m.body_loads));
  if (m.damping.given) first("*DAMPING_GLOBAL", 1, m.damping.loc);
  if (m.control_contact.given) first("*CONTROL_CONTACT", 1, m.control_contact.loc);
  if (m.timestep.loc.line) first("*CONTROL_TIMESTEP", 1, m.timestep.loc);
  if (m.termination.loc.line) first("*CONTROL_TERMINATION", 1, m.termination.loc);
  if (m.control_solid.loc.line) first("*CONTROL_SOLID", 1, m.control_solid.loc);
  for (const auto& s : m.sections)
    if (s.kind != SectionKind::shell) first("*SECTION_SOLID", 1, s.loc);
  if (m.output.d3plot_dt > 0 || m.output.glstat_dt > 0 || m.output.matsum_dt > 0 ||
      m.output.nodout_dt > 0 || m.output.rcforc_dt > 0 || !m.output.history_nodes.empty() ||
      !m.output.history_node_sets.empty())
    bad.push_back(m.deck + ": *DATABASE_ output requests are not part of a layer: they belong in the master deck");
  return bad;
}

// References a layer must resolve within itself (a bare part, from a dynain without a base,
// has no section or material: the master deck defines it).
std::vector<std::string> reference_problems(const Layer& l) {
  const Model& m = l.model;
  std::vector<std::string> p;
  auto cap = [&](std::string s) { if (p.size() < 50) p.push_back(std::move(s)); };
  std::unordered_set<int64_t> nodes, shells, parts, secs, mats, hgs, nsets, psets, ssets;
  for (const auto& n : m.nodes) nodes.insert(n.id);
  for (const auto& e : m.shells) shells.insert(e.id);
  for (const auto& x : m.parts) parts.insert(x.id);
  for (const auto& x : m.sections) secs.insert(x.id);
  for (const auto& x : m.materials) mats.insert(x.id);
  for (const auto& x : m.hourglasses) hgs.insert(x.id);
  for (const auto& x : m.node_sets) nsets.insert(x.id);
  for (const auto& x : m.part_sets) psets.insert(x.id);
  for (const auto& x : m.segment_sets) ssets.insert(x.id);
  for (const auto& x : m.parts) {
    const std::string ent = "part " + std::to_string(x.id);
    if (x.secid && !secs.count(x.secid)) cap(ent + ": section " + std::to_string(x.secid) + " is not in the layer");
    if (x.mid && !mats.count(x.mid)) cap(ent + ": material " + std::to_string(x.mid) + " is not in the layer");
    if (x.hgid && !hgs.count(x.hgid)) cap(ent + ": hourglass " + std::to_string(x.hgid) + " is not in the layer");
  }
  for (const auto& e : m.shells) {
    if (!parts.count(e.pid))
      cap("element " + std::to_string(e.id) + ": part " + std::to_string(e.pid) + " is not in the layer");
    for (auto n : e.n)
      if (!nodes.count(n)) { cap("element " + std::to_string(e.id) + ": node " + std::to_string(n) + " is not in the layer"); break; }
  }
  std::unordered_set<int64_t> stressed;
  for (const auto& s : m.initial_stress_shell) {
    if (!shells.count(s.eid)) cap("*INITIAL_STRESS_SHELL element " + std::to_string(s.eid) + " is not in the layer");
    if (!stressed.insert(s.eid).second) cap("*INITIAL_STRESS_SHELL element " + std::to_string(s.eid) + " is given twice");
  }
  for (const auto& s : m.node_sets)
    for (auto n : s.nodes)
      if (!nodes.count(n)) { cap("node set " + std::to_string(s.id) + ": node " + std::to_string(n) + " is not in the layer"); break; }
  for (const auto& s : m.part_sets)
    for (auto x : s.parts)
      if (!parts.count(x)) { cap("part set " + std::to_string(s.id) + ": part " + std::to_string(x) + " is not in the layer"); break; }
  for (const auto& s : m.segment_sets)
    for (const auto& seg : s.segments)
      for (auto n : seg)
        if (!nodes.count(n)) { cap("segment set " + std::to_string(s.id) + ": node " + std::to_string(n) + " is not in the layer"); goto next_set; }
  next_set:;
  std::unordered_set<int64_t> cids;
  for (const auto& c : m.contacts) {
    const std::string ent = "contact " + std::to_string(c.id) + " (" + c.keyword + ")";
    if (!cids.insert(c.id).second) cap(ent + ": id used twice (give every contact of a layer an _ID)");
    auto side = [&](const char* f, int typ, int64_t id) {
      const bool ok = typ == 5 || (typ == 0 && ssets.count(id)) || (typ == 2 && psets.count(id)) ||
                      (typ == 3 && parts.count(id)) || (typ == 4 && nsets.count(id));
      if (!ok) cap(ent + ": " + f + " = " + std::to_string(id) + " (type " + std::to_string(typ) + ") is not in the layer");
    };
    side("SURFA", c.surfatyp, c.surfa);
    if (!c.single_surface) side("SURFB", c.surfbtyp, c.surfb);
  }
  std::unordered_map<int64_t, int64_t> part_of;
  for (const auto& e : m.shells) part_of[e.id] = e.pid;
  for (const auto& [pid, role] : l.roles) {
    if (!parts.count(pid)) cap("role of part " + std::to_string(pid) + ": the part is not in the layer");
    if (role != "yarn" && role != "yarn_nofail" && role != "membrane")
      cap("part " + std::to_string(pid) + ": role '" + role + "' is not yarn, yarn_nofail or membrane");
  }
  std::set<std::string> names;
  for (const auto& y : l.yarns) {
    const std::string ent = "yarn '" + y.name + "'";
    if (y.name.empty()) cap("a yarn without a name");
    if (!names.insert(y.name).second) cap(ent + ": name used twice");
    if (!parts.count(y.part)) cap(ent + ": part " + std::to_string(y.part) + " is not in the layer");
    if (y.ranges.empty()) cap(ent + ": no elements");
    for (const auto& [a, b] : y.ranges) {
      if (a > b) { cap(ent + ": element range [" + std::to_string(a) + ", " + std::to_string(b) + "] is reversed"); continue; }
      for (int64_t e : {a, b}) {
        auto it = part_of.find(e);
        if (it == part_of.end()) cap(ent + ": element " + std::to_string(e) + " is not in the layer");
        // A woven yarn runs on into the ring that never fails next to the membrane (study
        // section 2.3): its elements there are in a yarn_nofail part.
        else if (it->second != y.part && !(l.roles.count(it->second) && l.roles.at(it->second) == "yarn_nofail"))
          cap(ent + ": element " + std::to_string(e) + " is in part " + std::to_string(it->second) +
              ", not the yarn's part " + std::to_string(y.part));
      }
    }
  }
  return p;
}

std::vector<std::pair<int64_t, int64_t>> to_ranges(std::vector<int64_t> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<std::pair<int64_t, int64_t>> r;
  for (auto id : ids) {
    if (!r.empty() && r.back().second + 1 == id) r.back().second = id;
    else r.emplace_back(id, id);
  }
  return r;
}

// The metadata object of the weaving contract; unknown keys are errors naming them.
void apply_meta(Layer& l, const nlohmann::json& meta, const std::string& where) {
  if (meta.is_null()) return;
  auto err = [&](const std::string& s) { throw DbError(where + ": metadata: " + s); };
  if (!meta.is_object()) err("expected a JSON object {\"parts\": [...], \"yarns\": [...], \"report\": {...}}");
  for (const auto& [k, v] : meta.items())
    if (k != "parts" && k != "yarns" && k != "report") err("unknown key '" + k + "' (parts, yarns, report are read)");
  if (meta.contains("parts")) {
    if (!meta["parts"].is_array()) err("'parts' must be an array");
    for (size_t i = 0; i < meta["parts"].size(); ++i) {
      const auto& p = meta["parts"][i];
      const std::string at = "parts[" + std::to_string(i) + "]";
      if (!p.is_object() || !p.contains("id") || !p["id"].is_number_integer() || !p.contains("role") ||
          !p["role"].is_string())
        err(at + ": expected {\"id\": <part id>, \"role\": \"yarn\"|\"yarn_nofail\"|\"membrane\"}");
      for (const auto& [k, v] : p.items())
        if (k != "id" && k != "role") err(at + ": unknown key '" + k + "'");
      const int64_t id = p["id"].get<int64_t>();
      if (l.roles.count(id)) err(at + ": part " + std::to_string(id) + " given twice");
      l.roles[id] = p["role"].get<std::string>();
    }
  }
  if (meta.contains("yarns")) {
    if (!meta["yarns"].is_array()) err("'yarns' must be an array");
    for (size_t i = 0; i < meta["yarns"].size(); ++i) {
      const auto& y = meta["yarns"][i];
      const std::string at = "yarns[" + std::to_string(i) + "]";
      if (!y.is_object() || !y.contains("name") || !y["name"].is_string() || !y.contains("part") ||
          !y["part"].is_number_integer() || !y.contains("elements") || !y["elements"].is_array())
        err(at + ": expected {\"name\": \"Wp0\", \"part\": <id>, \"elements\": [first, last] or [ids...]}");
      for (const auto& [k, v] : y.items())
        if (k != "name" && k != "part" && k != "elements") err(at + ": unknown key '" + k + "'");
      Yarn yarn;
      yarn.name = y["name"].get<std::string>();
      yarn.part = y["part"].get<int64_t>();
      std::vector<int64_t> ids;
      for (const auto& e : y["elements"]) {
        if (!e.is_number_integer()) err(at + " '" + yarn.name + "': elements must be integers");
        ids.push_back(e.get<int64_t>());
      }
      // Two numbers are the [first, last] range of the contract; other counts list the ids.
      if (ids.size() == 2) yarn.ranges = {{ids[0], ids[1]}};
      else yarn.ranges = to_ranges(ids);
      l.yarns.push_back(std::move(yarn));
    }
  }
  if (meta.contains("report")) {
    if (!meta["report"].is_object()) err("'report' must be an object");
    l.report = meta["report"];
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string LayerStore::content_hash(const Layer& l) {
  const Model& m = l.model;
  Canon c;
  c.t("weft-layer-1");
  c.t(m.title);
  c.t(l.recipe);
  c.t(l.report.dump());
  c.t(l.source);
  for (const auto* n : sorted(m.nodes, by_id)) {
    c.i(n->id); c.d(n->x[0]); c.d(n->x[1]); c.d(n->x[2]); c.i(n->tc); c.i(n->rc);
  }
  c.t("sections");
  for (const auto* s : sorted(m.sections, by_id)) { c.i(s->id); c.params(s->fields); }
  c.t("materials");
  for (const auto* x : sorted(m.materials, by_id)) { c.i(x->id); c.t(x->keyword); c.t(x->plugin); c.t(x->title); c.params(x->fields); }
  c.t("hourglasses");
  for (const auto* h : sorted(m.hourglasses, by_id)) { c.i(h->id); c.params(h->fields); }
  c.t("parts");
  for (const auto* p : sorted(m.parts, by_id)) {
    c.i(p->id); c.t(p->title); c.i(p->secid); c.i(p->mid); c.i(p->hgid);
    auto r = l.roles.find(p->id);
    c.t(r == l.roles.end() ? "" : r->second);
  }
  c.t("shells");
  for (const auto* e : sorted(m.shells, by_id)) {
    c.i(e->id); c.i(e->pid);
    for (auto n : e->n) c.i(n);
    for (auto t : e->thickness) c.d(t);
    c.d(e->beta);
  }
  c.t("stress");
  for (const auto* s : sorted(m.initial_stress_shell, [](const auto& x) { return x.eid; })) {
    c.i(s->eid);
    for (auto v : s->sigma) c.d(v);
    c.d(s->eps_p);
    c.i(static_cast<int64_t>(s->history.size()));
    for (auto v : s->history) c.d(v);
  }
  c.t("node sets");
  for (const auto* s : sorted(m.node_sets, by_id)) { c.i(s->id); c.i(static_cast<int64_t>(s->nodes.size())); for (auto n : s->nodes) c.i(n); }
  c.t("part sets");
  for (const auto* s : sorted(m.part_sets, by_id)) { c.i(s->id); c.i(static_cast<int64_t>(s->parts.size())); for (auto n : s->parts) c.i(n); }
  c.t("segment sets");
  for (const auto* s : sorted(m.segment_sets, by_id)) {
    c.i(s->id); c.i(static_cast<int64_t>(s->segments.size()));
    for (const auto& seg : s->segments) for (auto n : seg) c.i(n);
  }
  c.t("contacts");
  for (const auto* x : sorted(m.contacts, by_id)) {
    c.i(x->id); c.t(x->keyword); c.t(x->title); c.i(x->surfa); c.i(x->surfb); c.i(x->surfatyp); c.i(x->surfbtyp);
    c.params(x->fields);
  }
  c.t("yarns");
  for (const auto& y : l.yarns) {
    c.t(y.name); c.i(y.part); c.i(static_cast<int64_t>(y.ranges.size()));
    for (auto [a, b] : y.ranges) { c.i(a); c.i(b); }
  }
  return sha256_hex(c.s);
}

LayerStore::LayerStore(const std::string& path, Plugins plugins, bool create, int schema_version)
    : path_(path), plugins_(std::move(plugins)) {
  if (schema_version < 1 || schema_version > kSchemaVersion)
    throw DbError("schema version " + std::to_string(schema_version) + " not in 1.." + std::to_string(kSchemaVersion));
  impl_ = std::make_unique<Impl>(path, !create);
  auto& db = impl_->db;
  // Foreign keys are off by default in SQLite and per connection: on before anything is read.
  db.exec("PRAGMA foreign_keys = ON");
  {
    sql::Stmt wal(db, "PRAGMA journal_mode = WAL");
    if (!wal.step() || wal.text(0) != "wal")
      throw DbError(path + ": cannot switch the layer library to write-ahead logging");
  }
  {
    // A file that is not an SQLite database fails here, with SQLite's word for it.
    sql::Stmt probe(db, "SELECT count(*) FROM sqlite_master");
    probe.step();
  }
  if (db.user_version() == 0) {
    sql::Stmt any(db, "SELECT count(*) FROM sqlite_master");
    if (any.step() && any.i64(0) > 0)
      throw DbError(path + ": an SQLite file with tables but no layer library schema (user_version 0)");
  }
  migrate(db, schema_version);
  impl_->version = static_cast<int>(db.user_version());
}

LayerStore::~LayerStore() = default;

int LayerStore::schema_version() const { return impl_->version; }

int64_t LayerStore::layer_id(const std::string& name) const {
  sql::Stmt s(impl_->db, "SELECT id FROM layers WHERE name = ?");
  s.bind(1, name);
  if (s.step()) return s.i64(0);
  std::string known;
  sql::Stmt all(impl_->db, "SELECT name FROM layers ORDER BY name");
  int n = 0;
  while (all.step()) {
    if (n++ < 20) known += (known.empty() ? "" : ", ") + sq(all.text(0));
  }
  throw DbError(path_ + ": no layer " + sq(name) + " (" +
                (known.empty() ? std::string("the library is empty") : "layers: " + known + (n > 20 ? ", ..." : "")) + ")");
}

bool LayerStore::has(const std::string& name) const {
  sql::Stmt s(impl_->db, "SELECT 1 FROM layers WHERE name = ?");
  s.bind(1, name);
  return s.step();
}

std::vector<std::string> LayerStore::put(const std::string& name, const std::string& recipe_toml,
                                         const std::string& include_text, const nlohmann::json& meta,
                                         const PutOptions& opt) {
  const std::string src = opt.source_name.empty() ? name + ".k" : opt.source_name;
  if (name.empty()) throw DbError(src + ": a layer needs a name");
  // An include has no *END of its own; the reader would warn that the "deck" may be truncated.
  std::string text = include_text;
  if (!text.empty() && text.back() != '\n') text += '\n';
  text += "*END\n";
  Model m = read_deck_text(text, src, *plugins_.registry);
  // A woven layer's export states the *CONTROL_CONTACT it was woven under (keywords.cpp: card 1
  // at LS-DYNA's defaults, SSTHK 0 or 1). Importing that export again keeps its SSTHK in the
  // report; any other *CONTROL_CONTACT is the master deck's business and refused below.
  int card_ssthk = -1;
  if (m.control_contact.given) {
    ControlContact woven;
    woven.ssthk = m.control_contact.ssthk;
    if (control_contact_difference(woven, m.control_contact).empty()) {
      card_ssthk = m.control_contact.ssthk;
      m.control_contact = ControlContact{};
    }
  }
  auto bad = not_storable(m);
  if (!bad.empty()) throw InputError(bad);
  Layer l;
  l.name = name;
  l.source = opt.source;
  l.recipe = recipe_toml;
  l.model = std::move(m);
  apply_meta(l, meta, src);
  if (card_ssthk >= 0) {
    if (!l.report.is_object()) l.report = nlohmann::json::object();
    if (l.report.contains("ssthk") && l.report["ssthk"] != card_ssthk)
      throw DbError(src + ": *CONTROL_CONTACT SSTHK " + std::to_string(card_ssthk) +
                    " but the layer's report says ssthk " + l.report["ssthk"].dump());
    // A woven layer's report without the key already means SSTHK 1 (keywords.cpp): left as it
    // is, so that a layer exported and imported again keeps its content hash.
    if (!(card_ssthk == 1 && !l.recipe.empty() && !l.report.contains("ssthk"))) l.report["ssthk"] = card_ssthk;
  }
  auto warnings = l.model.warnings;
  put_layer(std::move(l), opt.replace, opt.states);
  return warnings;
}

void LayerStore::put_layer(Layer l, bool replace, const std::vector<StoredState>& states) {
  if (!states.empty()) need_states(impl_->version, path_);
  auto problems = reference_problems(l);
  if (!problems.empty()) {
    std::string msg = "layer " + sq(l.name) + ": " + std::to_string(problems.size()) + " unresolved reference(s)";
    for (const auto& p : problems) msg += "\n  " + p;
    throw DbError(msg);
  }
  l.solver_version = WEFT_VERSION_STRING;
  l.plugins = plugins_.versions;
  l.created = now_utc();
  l.recipe_hash = sha256_hex(l.recipe);
  l.thickness = layer_thickness(l.model);
  l.content_hash = content_hash(l);
  sql::Transaction tx(impl_->db);
  int64_t old = 0;
  {
    sql::Stmt s(impl_->db, "SELECT id FROM layers WHERE name = ?");
    s.bind(1, l.name);
    if (s.step()) old = s.i64(0);
  }
  if (old && !replace)
    throw DbError(path_ + ": a layer " + sq(l.name) + " exists already (delete it first, or replace it)");
  write_layer(l, old);
  if (!states.empty()) {
    const int64_t id = layer_id(l.name);
    for (const auto& st : states) insert_state(id, l.name, l.content_hash, st);
  }
  tx.commit();
}

// Writes l inside the caller's transaction; replace_id > 0: the layer row keeps its id (and
// packages their reference) and its arrays are written anew.
void LayerStore::write_layer(const Layer& l, int64_t replace_id) {
  auto& db = impl_->db;
  const Model& m = l.model;
  nlohmann::json plugins = l.plugins;
  int64_t id = replace_id;
  if (replace_id) {
    if (impl_->version >= 3) {
      sql::Stmt d(db, "DELETE FROM layer_states WHERE layer = ?");
      d.bind(1, id).run();
    }
    for (const char* t : {"shell_stress", "yarn_ranges", "yarns", "node_set_members", "node_sets",
                          "part_set_members", "part_sets", "segments", "segment_sets",
                          "contact_fields", "contacts", "shells", "parts", "section_fields",
                          "sections", "material_fields", "materials", "hourglass_fields",
                          "hourglasses", "nodes"}) {
      sql::Stmt d(db, (std::string("DELETE FROM ") + t + " WHERE layer = ?").c_str());
      d.bind(1, id).run();
    }
    sql::Stmt u(db, "UPDATE layers SET source=?, title=?, recipe=?, recipe_hash=?, solver_version=?, plugins=?, "
                    "report=?, created=?, content_hash=? WHERE id=?");
    u.bind(1, l.source).bind(2, m.title).bind(3, l.recipe).bind(4, l.recipe_hash).bind(5, l.solver_version)
        .bind(6, plugins.dump()).bind(7, l.report.dump()).bind(8, l.created).bind(9, l.content_hash).bind(10, id);
    u.run();
  } else {
    sql::Stmt s(db, "INSERT INTO layers(name, source, title, recipe, recipe_hash, solver_version, plugins, report, "
                    "created, content_hash) VALUES(?,?,?,?,?,?,?,?,?,?)");
    s.bind(1, l.name).bind(2, l.source).bind(3, m.title).bind(4, l.recipe).bind(5, l.recipe_hash)
        .bind(6, l.solver_version).bind(7, plugins.dump()).bind(8, l.report.dump()).bind(9, l.created)
        .bind(10, l.content_hash);
    s.run();
    id = sqlite3_last_insert_rowid(db.get());
  }
  if (impl_->version >= 2) {
    sql::Stmt t(db, "UPDATE layers SET thickness = ? WHERE id = ?");
    t.bind(1, l.thickness).bind(2, id).run();
  }
  int64_t rows = 0;
  auto tick = [&]() {
    if (++rows % 2048 == 0 && progress_) progress_(rows);
  };
  auto fields = [&](const char* table, const char* key, int64_t eid, const Params& p) {
    sql::Stmt f(db, (std::string("INSERT INTO ") + table + "(layer, " + key + ", name, value) VALUES(?,?,?,?)").c_str());
    for (const auto& [k, v] : p.all()) f.bind(1, id).bind(2, eid).bind(3, k).bind(4, v).run();
  };
  {
    sql::Stmt s(db, "INSERT INTO nodes VALUES(?,?,?,?,?,?,?)");
    for (const auto& n : m.nodes) {
      s.bind(1, id).bind(2, n.id).bind(3, n.x[0]).bind(4, n.x[1]).bind(5, n.x[2]).bind(6, n.tc).bind(7, n.rc).run();
      tick();
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO sections VALUES(?,?,?)");
    for (const auto& x : m.sections) {
      s.bind(1, id).bind(2, x.id).bind(3, x.keyword).run();
      fields("section_fields", "secid", x.id, x.fields);
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO materials VALUES(?,?,?,?,?)");
    for (const auto& x : m.materials) {
      s.bind(1, id).bind(2, x.id).bind(3, x.keyword).bind(4, x.plugin).bind(5, x.title).run();
      fields("material_fields", "mid", x.id, x.fields);
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO hourglasses VALUES(?,?)");
    for (const auto& x : m.hourglasses) {
      s.bind(1, id).bind(2, x.id).run();
      fields("hourglass_fields", "hgid", x.id, x.fields);
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO parts VALUES(?,?,?,?,?,?,?)");
    for (const auto& p : m.parts) {
      s.bind(1, id).bind(2, p.id).bind(3, p.title).bind_id_or_null(4, p.secid).bind_id_or_null(5, p.mid)
          .bind_id_or_null(6, p.hgid);
      auto r = l.roles.find(p.id);
      if (r == l.roles.end()) s.bind_null(7); else s.bind(7, r->second);
      s.run();
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO shells VALUES(?,?,?,?,?,?,?,?,?,?,?,?)");
    for (const auto& e : m.shells) {
      s.bind(1, id).bind(2, e.id).bind(3, e.pid);
      for (int k = 0; k < 4; ++k) s.bind(4 + k, e.n[k]);
      for (int k = 0; k < 4; ++k) s.bind(8 + k, e.thickness[k]);
      s.bind(12, e.beta).run();
      tick();
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO shell_stress VALUES(?,?,?,?,?,?,?,?,?,?,?)");
    for (const auto& x : m.initial_stress_shell) {
      s.bind(1, id).bind(2, x.eid).bind(3, 1);
      for (int k = 0; k < 6; ++k) s.bind(4 + k, x.sigma[k]);
      s.bind(10, x.eps_p).bind_blob(11, x.history.data(), x.history.size() * sizeof(double)).run();
      tick();
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO node_sets VALUES(?,?)");
    sql::Stmt mem(db, "INSERT INTO node_set_members VALUES(?,?,?,?)");
    for (const auto& x : m.node_sets) {
      s.bind(1, id).bind(2, x.id).run();
      for (size_t k = 0; k < x.nodes.size(); ++k) { mem.bind(1, id).bind(2, x.id).bind(3, static_cast<int64_t>(k)).bind(4, x.nodes[k]).run(); tick(); }
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO part_sets VALUES(?,?)");
    sql::Stmt mem(db, "INSERT INTO part_set_members VALUES(?,?,?,?)");
    for (const auto& x : m.part_sets) {
      s.bind(1, id).bind(2, x.id).run();
      for (size_t k = 0; k < x.parts.size(); ++k) mem.bind(1, id).bind(2, x.id).bind(3, static_cast<int64_t>(k)).bind(4, x.parts[k]).run();
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO segment_sets VALUES(?,?)");
    sql::Stmt mem(db, "INSERT INTO segments VALUES(?,?,?,?,?,?,?)");
    for (const auto& x : m.segment_sets) {
      s.bind(1, id).bind(2, x.id).run();
      for (size_t k = 0; k < x.segments.size(); ++k) {
        mem.bind(1, id).bind(2, x.id).bind(3, static_cast<int64_t>(k));
        for (int j = 0; j < 4; ++j) mem.bind(4 + j, x.segments[k][j]);
        mem.run();
        tick();
      }
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO contacts VALUES(?,?,?,?,?,?,?,?)");
    for (const auto& c : m.contacts) {
      s.bind(1, id).bind(2, c.id).bind(3, c.keyword).bind(4, c.title).bind(5, c.surfa).bind(6, c.surfb)
          .bind(7, c.surfatyp).bind(8, c.surfbtyp).run();
      fields("contact_fields", "cid", c.id, c.fields);
    }
  }
  {
    sql::Stmt s(db, "INSERT INTO yarns VALUES(?,?,?,?)");
    sql::Stmt r(db, "INSERT INTO yarn_ranges VALUES(?,?,?,?)");
    for (size_t k = 0; k < l.yarns.size(); ++k) {
      const auto& y = l.yarns[k];
      s.bind(1, id).bind(2, static_cast<int64_t>(k)).bind(3, y.name).bind(4, y.part).run();
      for (auto [a, b] : y.ranges) r.bind(1, id).bind(2, static_cast<int64_t>(k)).bind(3, a).bind(4, b).run();
    }
  }
  if (progress_) progress_(rows);
}

Layer LayerStore::read_layer(int64_t id) const {
  auto& db = impl_->db;
  Layer l;
  {
    sql::Stmt s(db, impl_->version >= 2
                        ? "SELECT name, source, title, recipe, recipe_hash, solver_version, plugins, report, created, content_hash, thickness FROM layers WHERE id = ?"
                        : "SELECT name, source, title, recipe, recipe_hash, solver_version, plugins, report, created, content_hash, 0 FROM layers WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) throw DbError(path_ + ": layer id " + std::to_string(id) + " vanished");
    l.name = s.text(0);
    l.source = s.text(1);
    l.model.title = s.text(2);
    l.recipe = s.text(3);
    l.recipe_hash = s.text(4);
    l.solver_version = s.text(5);
    try {
      l.plugins = nlohmann::json::parse(s.text(6)).get<std::map<std::string, std::string>>();
      l.report = nlohmann::json::parse(s.text(7));
    } catch (const nlohmann::json::exception& e) {
      throw DbError(path_ + ": layer " + sq(l.name) + ": stored plugins/report JSON unreadable: " + e.what());
    }
    l.created = s.text(8);
    l.content_hash = s.text(9);
    l.thickness = s.f64(10);
  }
  Model& m = l.model;
  m.deck = "library:" + l.name;
  const SourceLoc loc{m.deck, 0, ""};
  auto fields = [&](const char* table, const char* key, int64_t eid) {
    Params p;
    sql::Stmt f(db, (std::string("SELECT name, value FROM ") + table + " WHERE layer = ? AND " + key + " = ?").c_str());
    f.bind(1, id).bind(2, eid);
    while (f.step()) p.set(f.text(0), f.f64(1));
    return p;
  };
  {
    sql::Stmt s(db, "SELECT nid, x, y, z, tc, rc FROM nodes WHERE layer = ? ORDER BY nid");
    s.bind(1, id);
    while (s.step()) {
      Node n;
      n.id = s.i64(0);
      n.x = {s.f64(1), s.f64(2), s.f64(3)};
      n.tc = static_cast<int>(s.i64(4));
      n.rc = static_cast<int>(s.i64(5));
      m.nodes.push_back(n);
    }
  }
  {
    sql::Stmt s(db, "SELECT secid, keyword FROM sections WHERE layer = ? ORDER BY secid");
    s.bind(1, id);
    while (s.step()) {
      Section x;
      x.id = s.i64(0);
      x.keyword = s.text(1);
      x.kind = SectionKind::shell;
      x.loc = loc;
      x.fields = fields("section_fields", "secid", x.id);
      m.sections.push_back(std::move(x));
    }
  }
  {
    sql::Stmt s(db, "SELECT mid, keyword, plugin, title FROM materials WHERE layer = ? ORDER BY mid");
    s.bind(1, id);
    while (s.step()) {
      MaterialCard x;
      x.id = s.i64(0);
      x.keyword = s.text(1);
      x.plugin = s.text(2);
      x.title = s.text(3);
      x.loc = loc;
      x.fields = fields("material_fields", "mid", x.id);
      m.materials.push_back(std::move(x));
    }
  }
  {
    sql::Stmt s(db, "SELECT hgid FROM hourglasses WHERE layer = ? ORDER BY hgid");
    s.bind(1, id);
    while (s.step()) {
      Hourglass h;
      h.id = s.i64(0);
      h.loc = loc;
      h.fields = fields("hourglass_fields", "hgid", h.id);
      m.hourglasses.push_back(std::move(h));
    }
  }
  {
    sql::Stmt s(db, "SELECT pid, title, secid, mid, hgid, role FROM parts WHERE layer = ? ORDER BY pid");
    s.bind(1, id);
    while (s.step()) {
      Part p;
      p.id = s.i64(0);
      p.title = s.text(1);
      p.secid = s.is_null(2) ? 0 : s.i64(2);
      p.mid = s.is_null(3) ? 0 : s.i64(3);
      p.hgid = s.is_null(4) ? 0 : s.i64(4);
      p.loc = loc;
      if (!s.is_null(5)) l.roles[p.id] = s.text(5);
      m.parts.push_back(std::move(p));
    }
  }
  {
    sql::Stmt s(db, "SELECT eid, pid, n1, n2, n3, n4, t1, t2, t3, t4, beta FROM shells WHERE layer = ? ORDER BY eid");
    s.bind(1, id);
    while (s.step()) {
      ShellElement e;
      e.id = s.i64(0);
      e.pid = s.i64(1);
      for (int k = 0; k < 4; ++k) e.n[k] = s.i64(2 + k);
      for (int k = 0; k < 4; ++k) e.thickness[k] = s.f64(6 + k);
      e.beta = s.f64(10);
      e.file = m.deck;
      m.shells.push_back(e);
    }
  }
  {
    sql::Stmt s(db, "SELECT eid, ip, sxx, syy, szz, sxy, syz, szx, eps_p, history FROM shell_stress WHERE layer = ? ORDER BY eid, ip");
    s.bind(1, id);
    while (s.step()) {
      InitialStressShell x;
      x.eid = s.i64(0);
      for (int k = 0; k < 6; ++k) x.sigma[k] = s.f64(2 + k);
      x.eps_p = s.f64(8);
      x.history = s.doubles(9);
      x.loc = loc;
      m.initial_stress_shell.push_back(std::move(x));
    }
  }
  {
    sql::Stmt s(db, "SELECT sid FROM node_sets WHERE layer = ? ORDER BY sid");
    sql::Stmt mem(db, "SELECT nid FROM node_set_members WHERE layer = ? AND sid = ? ORDER BY ord");
    s.bind(1, id);
    while (s.step()) {
      NodeSet x;
      x.id = s.i64(0);
      x.loc = loc;
      mem.bind(1, id).bind(2, x.id);
      while (mem.step()) x.nodes.push_back(mem.i64(0));
      mem.reset();
      m.node_sets.push_back(std::move(x));
    }
  }
  {
    sql::Stmt s(db, "SELECT sid FROM part_sets WHERE layer = ? ORDER BY sid");
    sql::Stmt mem(db, "SELECT pid FROM part_set_members WHERE layer = ? AND sid = ? ORDER BY ord");
    s.bind(1, id);
    while (s.step()) {
      PartSet x;
      x.id = s.i64(0);
      x.loc = loc;
      mem.bind(1, id).bind(2, x.id);
      while (mem.step()) x.parts.push_back(mem.i64(0));
      mem.reset();
      m.part_sets.push_back(std::move(x));
    }
  }
  {
    sql::Stmt s(db, "SELECT sid FROM segment_sets WHERE layer = ? ORDER BY sid");
    sql::Stmt mem(db, "SELECT n1, n2, n3, n4 FROM segments WHERE layer = ? AND sid = ? ORDER BY ord");
    s.bind(1, id);
    while (s.step()) {
      SegmentSet x;
      x.id = s.i64(0);
      x.loc = loc;
      mem.bind(1, id).bind(2, x.id);
      while (mem.step()) x.segments.push_back({mem.i64(0), mem.i64(1), mem.i64(2), mem.i64(3)});
      mem.reset();
      m.segment_sets.push_back(std::move(x));
    }
  }
  {
    sql::Stmt s(db, "SELECT cid, keyword, title, surfa, surfb, surfatyp, surfbtyp FROM contacts WHERE layer = ? ORDER BY cid");
    s.bind(1, id);
    while (s.step()) {
      ContactDef c;
      c.id = s.i64(0);
      c.keyword = s.text(1);
      c.title = s.text(2);
      c.surfa = s.i64(3);
      c.surfb = s.i64(4);
      c.surfatyp = static_cast<int>(s.i64(5));
      c.surfbtyp = static_cast<int>(s.i64(6));
      const std::string& kw = c.keyword;
      // The reader's derived flags, from the keyword as it canonicalises it.
      c.eroding = kw.rfind("*CONTACT_ERODING_", 0) == 0;
      c.tied = kw.rfind("*CONTACT_TIED_", 0) == 0;
      c.tied_offset = c.tied && kw.size() > 7 && kw.compare(kw.size() - 7, 7, "_OFFSET") == 0;
      c.single_surface = kw.find("_SINGLE_SURFACE") != std::string::npos;
      c.nodes_to_surface = kw.find("_NODES_TO_SURFACE") != std::string::npos ||
                           kw.find("_SHELL_EDGE_TO_SURFACE") != std::string::npos;
      c.fields = fields("contact_fields", "cid", c.id);
      c.birth = c.fields.get_or("BT", 0.0);
      c.death = c.fields.get_or("DT", 1e20);
      if (c.death == 0.0) c.death = 1e20;
      c.loc = loc;
      m.contacts.push_back(std::move(c));
    }
  }
  {
    sql::Stmt s(db, "SELECT yarn, name, pid FROM yarns WHERE layer = ? ORDER BY yarn");
    sql::Stmt r(db, "SELECT first, last FROM yarn_ranges WHERE layer = ? AND yarn = ? ORDER BY first");
    s.bind(1, id);
    while (s.step()) {
      Yarn y;
      y.name = s.text(1);
      y.part = s.i64(2);
      r.bind(1, id).bind(2, s.i64(0));
      while (r.step()) y.ranges.emplace_back(r.i64(0), r.i64(1));
      r.reset();
      l.yarns.push_back(std::move(y));
    }
  }
  return l;
}

Layer LayerStore::get(const std::string& name) const { return read_layer(layer_id(name)); }

std::vector<LayerInfo> LayerStore::list() const {
  std::vector<LayerInfo> out;
  sql::Stmt s(impl_->db, impl_->version >= 2
      ? "SELECT name, source, created, content_hash, thickness, "
        "(SELECT count(*) FROM nodes WHERE layer = l.id), (SELECT count(*) FROM shells WHERE layer = l.id), "
        "(SELECT count(*) FROM parts WHERE layer = l.id), (SELECT count(*) FROM shell_stress WHERE layer = l.id) "
        "FROM layers l ORDER BY name"
      : "SELECT name, source, created, content_hash, 0, "
        "(SELECT count(*) FROM nodes WHERE layer = l.id), (SELECT count(*) FROM shells WHERE layer = l.id), "
        "(SELECT count(*) FROM parts WHERE layer = l.id), (SELECT count(*) FROM shell_stress WHERE layer = l.id) "
        "FROM layers l ORDER BY name");
  while (s.step()) {
    LayerInfo i;
    i.name = s.text(0);
    i.source = s.text(1);
    i.created = s.text(2);
    i.content_hash = s.text(3);
    i.thickness = s.f64(4);
    i.nodes = s.i64(5);
    i.shells = s.i64(6);
    i.parts = s.i64(7);
    i.stresses = s.i64(8);
    out.push_back(std::move(i));
  }
  return out;
}

void LayerStore::remove(const std::string& name) {
  sql::Transaction tx(impl_->db);
  const int64_t id = layer_id(name);
  if (impl_->version >= 2) {
    sql::Stmt p(impl_->db, "SELECT DISTINCT p.name FROM packages p JOIN package_layers pl ON pl.package = p.id "
                           "WHERE pl.layer = ? ORDER BY p.name");
    p.bind(1, id);
    std::string pk;
    while (p.step()) pk += (pk.empty() ? "" : ", ") + sq(p.text(0));
    if (!pk.empty())
      throw DbError(path_ + ": layer " + sq(name) + " is in package(s) " + pk + ": delete them first");
  }
  sql::Stmt d(impl_->db, "DELETE FROM layers WHERE id = ?");
  d.bind(1, id).run();
  tx.commit();
}

void LayerStore::renumber(const std::string& name, const Offsets& off) {
  sql::Transaction tx(impl_->db);
  const int64_t id = layer_id(name);
  Layer l = read_layer(id);
  renumber_layer(l, off);
  l.created = now_utc();
  l.content_hash = content_hash(l);
  l.thickness = layer_thickness(l.model);
  write_layer(l, id);
  tx.commit();
}

void LayerStore::move(const std::string& name, const Motion& mo) {
  sql::Transaction tx(impl_->db);
  const int64_t id = layer_id(name);
  Layer l = read_layer(id);
  move_layer(l, mo);
  l.created = now_utc();
  l.content_hash = content_hash(l);
  l.thickness = layer_thickness(l.model);
  write_layer(l, id);
  tx.commit();
}

std::string LayerStore::export_include(const std::string& name) const {
  return layer_keywords(get(name), *plugins_.registry);
}

std::string LayerStore::export_dynain(const std::string& name) const { return dynain_keywords(get(name)); }

std::vector<std::string> LayerStore::import_dynain(const std::string& name, const std::string& text,
                                                   const std::string& source_name, const std::string& base,
                                                   bool replace) {
  std::string t = text;
  if (!t.empty() && t.back() != '\n') t += '\n';
  t += "*END\n";
  Model d = read_deck_text(t, source_name, *plugins_.registry);
  std::vector<std::string> bad;
  if (!d.parts.empty() || !d.materials.empty() || !d.sections.empty() || !d.contacts.empty() ||
      !d.node_sets.empty() || !d.part_sets.empty() || !d.segment_sets.empty())
    bad.push_back(source_name + ": a dynain file holds *NODE, *ELEMENT_SHELL(_THICKNESS) and *INITIAL_STRESS_SHELL only "
                  "(parts, materials, sets or contacts found: import it as a keyword include instead)");
  for (auto& b : not_storable(d)) bad.push_back(std::move(b));
  if (d.nodes.empty() || d.shells.empty()) bad.push_back(source_name + ": no *NODE or no shell elements: not a dynain file of a layer");
  if (!bad.empty()) throw InputError(bad);
  Layer l;
  if (!base.empty()) {
    l = get(base);
    l.model.nodes = std::move(d.nodes);
    l.model.shells = std::move(d.shells);
    l.model.initial_stress_shell = std::move(d.initial_stress_shell);
  } else {
    std::set<int64_t> pids;
    for (const auto& e : d.shells) pids.insert(e.pid);
    for (auto pid : pids) {
      Part p;
      p.id = pid;
      d.parts.push_back(p);
    }
    l.model = std::move(d);
  }
  l.name = name;
  l.source = "dynain";
  auto warnings = l.model.warnings;
  put_layer(std::move(l), replace);
  return warnings;
}

// ---- packages ----

namespace {
int64_t step_above(int64_t max_id) {
  int64_t s = 10;
  while (s <= max_id) s *= 10;
  return s;
}
}  // namespace

Package LayerStore::stack(const std::string& layer, int n, const StackOptions& opt) {
  if (impl_->version < 2) throw DbError(path_ + ": packages need schema version 2");
  if (n < 1) throw DbError("stack " + sq(layer) + ": --layers must be >= 1 (got " + std::to_string(n) + ")");
  if (!(opt.gap_fraction >= 0.0) || !std::isfinite(opt.gap_fraction))
    throw DbError("stack " + sq(layer) + ": the gap fraction must be >= 0 (got " + std::to_string(opt.gap_fraction) + ")");
  if (!opt.angles.empty() && opt.angles.size() != 1 && opt.angles.size() != static_cast<size_t>(n))
    throw DbError("stack " + sq(layer) + ": " + std::to_string(opt.angles.size()) + " angles for " +
                  std::to_string(n) + " layers (give none, one, or one per layer)");
  Package pk;
  pk.name = opt.package.empty() ? layer + "_x" + std::to_string(n) : opt.package;
  pk.gap_fraction = opt.gap_fraction;
  pk.created = now_utc();
  sql::Transaction tx(impl_->db);
  const int64_t lid = layer_id(layer);
  const Layer l = read_layer(lid);
  if (!(l.thickness > 0.0))
    throw DbError("stack " + sq(layer) + ": the layer's thickness is 0 (no shell thickness stored): cannot space the copies");
  const Model& m = l.model;
  auto mx = [](const auto& v, auto key) {
    int64_t r = 0;
    for (const auto& x : v) r = std::max<int64_t>(r, key(x));
    return r;
  };
  Offsets step;
  step.nodes = step_above(mx(m.nodes, by_id));
  step.elements = step_above(mx(m.shells, by_id));
  step.parts = step_above(mx(m.parts, by_id));
  step.materials = step_above(std::max({mx(m.sections, by_id), mx(m.materials, by_id), mx(m.hourglasses, by_id)}));
  step.sets = step_above(std::max({mx(m.node_sets, by_id), mx(m.part_sets, by_id), mx(m.segment_sets, by_id)}));
  step.contacts = step_above(mx(m.contacts, by_id));
  const double pitch = l.thickness * (1.0 + opt.gap_fraction);
  {
    sql::Stmt s(impl_->db, "INSERT INTO packages(name, gap_fraction, created) VALUES(?,?,?)");
    s.bind(1, pk.name).bind(2, pk.gap_fraction).bind(3, pk.created);
    try {
      s.run();
    } catch (const DbError&) {
      throw DbError(path_ + ": a package " + sq(pk.name) + " exists already (delete it first or name another)");
    }
  }
  const int64_t pid = sqlite3_last_insert_rowid(impl_->db.get());
  sql::Stmt e(impl_->db, "INSERT INTO package_layers VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  for (int k = 0; k < n; ++k) {
    PackageEntry pe;
    pe.position = k;
    pe.layer = layer;
    pe.layer_hash = l.content_hash;
    const Offsets& b = opt.base;
    pe.offsets = {b.nodes + k * step.nodes, b.elements + k * step.elements, b.parts + k * step.parts,
                  b.materials + k * step.materials, b.sets + k * step.sets, b.contacts + k * step.contacts};
    pe.motion.dz = k == 0 ? 0.0 : (opt.upward ? 1.0 : -1.0) * k * pitch;
    pe.motion.angle_deg = opt.angles.empty() ? 0.0 : opt.angles.size() == 1 ? opt.angles[0] : opt.angles[k];
    e.bind(1, pid).bind(2, k).bind(3, lid).bind(4, pe.layer_hash).bind(5, pe.offsets.nodes)
        .bind(6, pe.offsets.elements).bind(7, pe.offsets.parts).bind(8, pe.offsets.materials)
        .bind(9, pe.offsets.sets).bind(10, pe.offsets.contacts).bind(11, pe.motion.dx).bind(12, pe.motion.dy)
        .bind(13, pe.motion.dz).bind(14, pe.motion.angle_deg).run();
    pk.entries.push_back(std::move(pe));
  }
  tx.commit();
  return pk;
}

Package LayerStore::get_package(const std::string& name) const {
  if (impl_->version < 2) throw DbError(path_ + ": no packages before schema version 2");
  Package pk;
  sql::Stmt s(impl_->db, "SELECT id, name, gap_fraction, created FROM packages WHERE name = ?");
  s.bind(1, name);
  if (!s.step()) {
    std::string known;
    for (const auto& p : list_packages()) known += (known.empty() ? "" : ", ") + sq(p);
    throw DbError(path_ + ": no package " + sq(name) + " (" + (known.empty() ? std::string("none stored") : "packages: " + known) + ")");
  }
  const int64_t id = s.i64(0);
  pk.name = s.text(1);
  pk.gap_fraction = s.f64(2);
  pk.created = s.text(3);
  sql::Stmt e(impl_->db, "SELECT pl.position, l.name, pl.layer_hash, node_offset, element_offset, part_offset, "
                         "material_offset, set_offset, contact_offset, dx, dy, dz, angle FROM package_layers pl "
                         "JOIN layers l ON l.id = pl.layer WHERE pl.package = ? ORDER BY pl.position");
  e.bind(1, id);
  while (e.step()) {
    PackageEntry pe;
    pe.position = static_cast<int>(e.i64(0));
    pe.layer = e.text(1);
    pe.layer_hash = e.text(2);
    pe.offsets = {e.i64(3), e.i64(4), e.i64(5), e.i64(6), e.i64(7), e.i64(8)};
    pe.motion = {e.f64(9), e.f64(10), e.f64(11), e.f64(12)};
    pk.entries.push_back(std::move(pe));
  }
  return pk;
}

std::vector<std::string> LayerStore::list_packages() const {
  std::vector<std::string> out;
  if (impl_->version < 2) return out;
  sql::Stmt s(impl_->db, "SELECT name FROM packages ORDER BY name");
  while (s.step()) out.push_back(s.text(0));
  return out;
}

void LayerStore::remove_package(const std::string& name) {
  get_package(name);  // names the packages when there is no such one
  sql::Transaction tx(impl_->db);
  sql::Stmt d(impl_->db, "DELETE FROM packages WHERE name = ?");
  d.bind(1, name).run();
  tx.commit();
}

std::string LayerStore::export_package(const std::string& name) const {
  const Package pk = get_package(name);
  std::map<std::string, Layer> cache;
  std::string out = "$ weft package '" + pk.name + "': " + std::to_string(pk.entries.size()) +
                    " layers, gap " + std::to_string(pk.gap_fraction) + " of the layer thickness\n";
  for (const auto& e : pk.entries) {
    auto it = cache.find(e.layer);
    if (it == cache.end()) it = cache.emplace(e.layer, get(e.layer)).first;
    if (it->second.content_hash != e.layer_hash)
      throw DbError(path_ + ": package " + sq(pk.name) + ": layer " + sq(e.layer) +
                    " changed since it was stacked (content " + e.layer_hash.substr(0, 16) + " then, " +
                    it->second.content_hash.substr(0, 16) + " now): stack it again");
    Layer c = it->second;
    renumber_layer(c, e.offsets);
    move_layer(c, e.motion);
    char info[200];
    std::snprintf(info, sizeof info, "copy %d: node/element/part offsets %lld/%lld/%lld, dz %.6g, angle %g deg",
                  e.position + 1, static_cast<long long>(e.offsets.nodes), static_cast<long long>(e.offsets.elements),
                  static_cast<long long>(e.offsets.parts), e.motion.dz, e.motion.angle_deg);
    out += layer_keywords(c, *plugins_.registry, info);
  }
  return out;
}

// ---- check ----

// ---- run states ---------------------------------------------------------------------------


void LayerStore::insert_state(int64_t id, const std::string& layer, const std::string& layer_hash,
                              const StoredState& in) {
  if (in.label.empty()) throw DbError("a run state of layer " + sq(layer) + " needs a label");
  const std::string what = "run state " + sq(in.label) + " of layer " + sq(layer);
  RunState st;
  try {
    st = run_state_from_bytes(in.bytes, what);
  } catch (const RunStateError& e) {
    throw DbError(e.what());
  }
  sql::Stmt s(impl_->db, "INSERT INTO layer_states(layer, label, created, layer_hash, solver_version, time, cycle, "
                         "nodes, resumable, deck, state, sha256) VALUES(?,?,?,?,?,?,?,?,?,?,?,?)");
  s.bind(1, id).bind(2, in.label).bind(3, now_utc()).bind(4, layer_hash).bind(5, st.solver_version).bind(6, st.time)
      .bind(7, st.cycle).bind(8, static_cast<int64_t>(st.node_ids.size())).bind(9, st.resumable ? 1 : 0)
      .bind(10, in.deck).bind_blob(11, in.bytes.data(), in.bytes.size()).bind(12, sha256_hex(in.bytes));
  s.run();
}

void LayerStore::put_state(const std::string& layer, const std::string& label, const std::string& bytes,
                           const std::string& deck, bool replace) {
  need_states(impl_->version, path_);
  auto& db = impl_->db;
  sql::Transaction tx(db);
  const int64_t id = layer_id(layer);
  std::string layer_hash;
  {
    sql::Stmt h(db, "SELECT content_hash FROM layers WHERE id = ?");
    h.bind(1, id);
    if (h.step()) layer_hash = h.text(0);
  }
  {
    sql::Stmt e(db, "SELECT count(*) FROM layer_states WHERE layer = ? AND label = ?");
    e.bind(1, id).bind(2, label);
    if (e.step() && e.i64(0) > 0) {
      if (!replace) throw DbError(path_ + ": layer " + sq(layer) + " already has a run state " + sq(label) + " (replace it)");
      sql::Stmt d(db, "DELETE FROM layer_states WHERE layer = ? AND label = ?");
      d.bind(1, id).bind(2, label).run();
    }
  }
  StoredState st;
  st.label = label;
  st.bytes = bytes;
  st.deck = deck;
  insert_state(id, layer, layer_hash, st);
  tx.commit();
}

namespace {
StoredState state_row(const sql::Stmt& s, bool with_bytes) {
  StoredState r;
  r.label = s.text(0);
  r.created = s.text(1);
  r.layer_hash = s.text(2);
  r.solver_version = s.text(3);
  r.time = s.f64(4);
  r.cycle = s.i64(5);
  r.nodes = s.i64(6);
  r.resumable = s.i64(7) != 0;
  r.sha256 = s.text(8);
  r.deck = s.text(9);
  if (with_bytes) r.bytes = s.blob(10);
  // Column 10 holds the whole state (get_state) or its header (list_states).
  r.format = run_state_format(s.blob(10));
  if (r.format != RunState::kFormat) {
    r.not_resumable = r.format == 0 ? std::string("its bytes are not a weft run state")
                                    : "run state format " + std::to_string(r.format) + ", this weft reads format " +
                                          std::to_string(RunState::kFormat) + " (" +
                                          (r.format < RunState::kFormat ? "older" : "newer") + ")";
    r.resumable = false;
  } else if (!r.resumable) {
    r.not_resumable = "the solver marked it not resumable when it was written (the last good state of a failed run?)";
  }
  return r;
}
constexpr const char* kStateCols =
    "label, created, layer_hash, solver_version, time, cycle, nodes, resumable, sha256, deck, state";
}  // namespace

StoredState LayerStore::get_state(const std::string& layer, const std::string& label) const {
  need_states(impl_->version, path_);
  const int64_t id = layer_id(layer);
  sql::Stmt s(impl_->db, (std::string("SELECT ") + kStateCols + " FROM layer_states WHERE layer = ? AND label = ?").c_str());
  s.bind(1, id).bind(2, label);
  if (!s.step()) {
    std::string have;
    for (const auto& x : list_states(layer)) have += (have.empty() ? "" : ", ") + sq(x.label);
    throw DbError(path_ + ": layer " + sq(layer) + " has no run state " + sq(label) +
                  (have.empty() ? std::string(" (it has none)") : " (it has " + have + ")"));
  }
  StoredState r = state_row(s, true);
  if (sha256_hex(r.bytes) != r.sha256)
    throw DbError(path_ + ": run state " + sq(label) + " of layer " + sq(layer) + " does not match its recorded hash");
  return r;
}

std::vector<StoredState> LayerStore::list_states(const std::string& layer) const {
  need_states(impl_->version, path_);
  const int64_t id = layer_id(layer);
  const std::string q = "SELECT label, created, layer_hash, solver_version, time, cycle, nodes, resumable, sha256, "
                        "deck, substr(state, 1, " + std::to_string(kRunStateHeadBytes) +
                        ") FROM layer_states WHERE layer = ? ORDER BY label";
  sql::Stmt s(impl_->db, q.c_str());
  s.bind(1, id);
  std::vector<StoredState> out;
  while (s.step()) out.push_back(state_row(s, false));
  return out;
}

void LayerStore::remove_state(const std::string& layer, const std::string& label) {
  need_states(impl_->version, path_);
  sql::Transaction tx(impl_->db);
  const int64_t id = layer_id(layer);
  sql::Stmt d(impl_->db, "DELETE FROM layer_states WHERE layer = ? AND label = ?");
  d.bind(1, id).bind(2, label).run();
  if (sqlite3_changes(impl_->db.get()) == 0)
    throw DbError(path_ + ": layer " + sq(layer) + " has no run state " + sq(label));
  tx.commit();
}

CheckReport LayerStore::check() const {
  CheckReport r;
  auto& db = impl_->db;
  try {
    {
      sql::Stmt s(db, "PRAGMA integrity_check");
      while (s.step()) {
        const std::string t = s.text(0);
        if (t != "ok") r.problems.push_back("integrity_check: " + t);
      }
    }
    {
      sql::Stmt s(db, "PRAGMA foreign_key_check");
      while (s.step())
        r.problems.push_back("foreign key: a row of " + s.text(0) + " (rowid " + s.text(1) + ") refers to a missing row of " + s.text(2));
    }
    std::vector<std::pair<int64_t, std::string>> ids;
    {
      sql::Stmt s(db, "SELECT id, name FROM layers ORDER BY name");
      while (s.step()) ids.emplace_back(s.i64(0), s.text(1));
    }
    r.layers = static_cast<int64_t>(ids.size());
    std::map<std::string, std::string> hashes;
    for (const auto& [id, name] : ids) {
      const std::string ent = "layer " + sq(name);
      try {
        Layer l = read_layer(id);
        hashes[name] = l.content_hash;
        const std::string h = content_hash(l);
        if (h != l.content_hash)
          r.problems.push_back(ent + ": content hash " + h.substr(0, 16) + " of the stored rows differs from the recorded " +
                               l.content_hash.substr(0, 16) + " (changed behind the library's back)");
        if (sha256_hex(l.recipe) != l.recipe_hash) r.problems.push_back(ent + ": recipe hash does not match the stored recipe");
        for (const auto& p : reference_problems(l)) r.problems.push_back(ent + ": " + p);
        if (impl_->version >= 2 && layer_thickness(l.model) != l.thickness)
          r.problems.push_back(ent + ": stored thickness " + std::to_string(l.thickness) + " differs from the rows' " +
                               std::to_string(layer_thickness(l.model)));
      } catch (const DbError& e) {
        r.problems.push_back(ent + ": " + e.what());
      }
    }
    if (impl_->version >= 3) {
      sql::Stmt s(db, "SELECT l.name, st.label, st.layer_hash, l.content_hash, st.sha256, st.state FROM layer_states st "
                      "JOIN layers l ON l.id = st.layer ORDER BY l.name, st.label");
      while (s.step()) {
        const std::string ent = "layer " + sq(s.text(0)) + " run state " + sq(s.text(1));
        const std::string bytes = s.blob(5);
        if (sha256_hex(bytes) != s.text(4)) {
          r.problems.push_back(ent + ": the stored bytes do not match the recorded hash");
          continue;
        }
        try {
          (void)run_state_from_bytes(bytes, ent);
        } catch (const RunStateError& e) {
          r.problems.push_back(e.what());
        }
        if (s.text(2) != s.text(3)) r.problems.push_back(ent + ": taken from another content of the layer");
      }
    }
    for (const auto& pn : list_packages()) {
      ++r.packages;
      const Package pk = get_package(pn);
      for (const auto& e : pk.entries) {
        auto it = hashes.find(e.layer);
        if (it != hashes.end() && it->second != e.layer_hash)
          r.problems.push_back("package " + sq(pn) + " position " + std::to_string(e.position + 1) + ": layer " +
                               sq(e.layer) + " changed since it was stacked (stack it again)");
      }
    }
  } catch (const DbError& e) {
    r.problems.push_back(e.what());
  }
  return r;
}

}  // namespace weft::db
