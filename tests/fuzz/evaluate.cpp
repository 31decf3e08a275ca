#include "evaluate.h"

#include <cxxabi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <regex>
#include <typeinfo>

#include "io/keyword_reader.h"
#include "model/input_error.h"
#include "model/validate.h"
#ifndef WEFT_FUZZ_NO_SOLVER
#include "time/solver.h"
#endif

namespace weft::fuzz {

namespace {

std::string escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '\n') r += "\\n";
    else if (c == '\\') r += "\\\\";
    else r += c;
  }
  return r;
}
std::string unescape(const std::string& s) {
  std::string r;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      r += s[i + 1] == 'n' ? '\n' : s[i + 1];
      ++i;
    } else {
      r += s[i];
    }
  }
  return r;
}

std::string type_name(const std::type_info& t) {
  int status = 0;
  char* d = abi::__cxa_demangle(t.name(), nullptr, nullptr, &status);
  std::string r = status == 0 && d ? d : t.name();
  std::free(d);
  return r;
}

// FNV-1a over what the model holds: two reads that give the same fingerprint built the same
// model as far as any run can tell (titles and source locations left out).
struct Hash {
  uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, size_t n) {
    auto* c = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  }
  void num(double v) { bytes(&v, sizeof v); }
  void num(int64_t v) { bytes(&v, sizeof v); }
  void str(const std::string& s) { bytes(s.data(), s.size()); num(static_cast<int64_t>(s.size())); }
  void params(const Params& p) {
    for (const auto& [k, v] : p.all()) str(k), num(v);
  }
};

std::string fingerprint(const Model& m) {
  Hash h;
  for (const auto& n : m.nodes) h.num(n.id), h.num(n.x[0]), h.num(n.x[1]), h.num(n.x[2]),
                                h.num(int64_t{n.tc}), h.num(int64_t{n.rc});
  for (const auto& p : m.parts) h.num(p.id), h.num(p.secid), h.num(p.mid), h.num(p.hgid);
  for (const auto& s : m.sections) h.num(s.id), h.str(s.keyword), h.params(s.fields);
  for (const auto& c : m.materials) h.num(c.id), h.str(c.plugin), h.params(c.fields);
  for (const auto& g : m.hourglasses) h.num(g.id), h.params(g.fields);
  for (const auto& e : m.shells) {
    h.num(e.id), h.num(e.pid);
    for (int k = 0; k < 4; ++k) h.num(e.n[k]), h.num(e.thickness[k]);
    h.num(e.beta);
  }
  for (const auto& e : m.solids) {
    h.num(e.id), h.num(e.pid);
    for (auto n : e.n) h.num(n);
  }
  for (const auto& s : m.node_sets) { h.num(s.id); for (auto n : s.nodes) h.num(n); }
  for (const auto& s : m.part_sets) { h.num(s.id); for (auto n : s.parts) h.num(n); }
  for (const auto& s : m.segment_sets) {
    h.num(s.id);
    for (const auto& g : s.segments) for (auto n : g) h.num(n);
  }
  for (const auto& c : m.curves) {
    h.num(c.id), h.num(c.sfa), h.num(c.sfo), h.num(c.offa), h.num(c.offo);
    for (const auto& [a, o] : c.points) h.num(a), h.num(o);
  }
  for (const auto& s : m.spcs) {
    h.num(s.target), h.num(int64_t{s.is_set});
    for (int d : s.dof) h.num(int64_t{d});
  }
  for (const auto& p : m.motions) h.num(p.target), h.num(int64_t{p.dof}), h.num(int64_t{p.vad}),
                                  h.num(p.lcid), h.num(p.sf), h.num(p.death), h.num(p.birth);
  for (const auto& v : m.initial_velocities) {
    h.num(v.id), h.num(static_cast<int64_t>(v.target)), h.num(v.omega);
    for (int k = 0; k < 3; ++k) h.num(v.v[k]), h.num(v.center[k]), h.num(v.axis[k]);
  }
  for (const auto& s : m.initial_stress_shell) { h.num(s.eid); for (double x : s.sigma) h.num(x); }
  for (const auto& w : m.rigid_walls) {
    h.num(w.nsid), h.num(w.fric);
    for (int k = 0; k < 3; ++k) h.num(w.tail[k]), h.num(w.head[k]);
  }
  for (const auto& c : m.contacts) h.str(c.keyword), h.num(c.surfa), h.num(c.surfb), h.params(c.fields);
  for (const auto& t : m.tie_breaks) h.num(t.nsid1), h.num(t.nsid2), h.num(t.eppf);
  for (const auto& b : m.body_loads) h.num(int64_t{b.dir}), h.num(b.lcid), h.num(b.sf);
  h.num(m.timestep.dtinit), h.num(m.timestep.tssfac), h.num(m.timestep.dt2ms);
  h.num(m.termination.endtim), h.num(m.termination.endcyc), h.num(m.termination.dtmin);
  h.num(m.termination.endeng), h.num(m.termination.endmas);
  h.num(int64_t{m.control_hourglass_ihq}), h.num(m.control_hourglass_qh);
  h.num(m.damping.valdmp), h.num(m.control_contact.slsfac);
  for (auto n : m.output.history_nodes) h.num(n);
  char buf[160];
  std::snprintf(buf, sizeof buf, "nodes %zu shells %zu solids %zu parts %zu mats %zu hash %016llx",
                m.nodes.size(), m.shells.size(), m.solids.size(), m.parts.size(),
                m.materials.size(), static_cast<unsigned long long>(h.h));
  return buf;
}

// The first NaN/inf a model holds (a deck that passes must not carry one into a run).
std::string nonfinite(const Model& m) {
  auto bad = [](double v) { return !std::isfinite(v); };
  auto params = [&](const Params& p, const std::string& what) -> std::string {
    for (const auto& [k, v] : p.all())
      if (bad(v)) return what + " " + k;
    return "";
  };
  for (const auto& n : m.nodes)
    for (double x : n.x)
      if (bad(x)) return "*NODE " + std::to_string(n.id) + " coordinate";
  for (const auto& s : m.sections)
    if (auto r = params(s.fields, s.keyword + " " + std::to_string(s.id)); !r.empty()) return r;
  for (const auto& c : m.materials)
    if (auto r = params(c.fields, c.keyword + " " + std::to_string(c.id)); !r.empty()) return r;
  for (const auto& g : m.hourglasses)
    if (auto r = params(g.fields, "*HOURGLASS " + std::to_string(g.id)); !r.empty()) return r;
  for (const auto& c : m.contacts)
    if (auto r = params(c.fields, c.keyword); !r.empty()) return r;
  for (const auto& e : m.shells)
    for (double t : e.thickness)
      if (bad(t) || bad(e.beta)) return "*ELEMENT_SHELL " + std::to_string(e.id) + " thickness";
  for (const auto& c : m.curves) {
    if (bad(c.sfa) || bad(c.sfo) || bad(c.offa) || bad(c.offo))
      return "*DEFINE_CURVE " + std::to_string(c.id) + " scale/offset";
    for (const auto& [a, o] : c.points)
      if (bad(a) || bad(o)) return "*DEFINE_CURVE " + std::to_string(c.id) + " point";
  }
  for (const auto& v : m.initial_velocities) {
    if (bad(v.omega)) return "initial velocity OMEGA";
    for (int k = 0; k < 3; ++k)
      if (bad(v.v[k]) || bad(v.center[k]) || bad(v.axis[k])) return "initial velocity";
  }
  for (const auto& p : m.motions)
    if (bad(p.sf) || bad(p.death) || bad(p.birth)) return "*BOUNDARY_PRESCRIBED_MOTION SF/DEATH/BIRTH";
  for (const auto& s : m.initial_stress_shell) {
    for (double x : s.sigma)
      if (bad(x)) return "*INITIAL_STRESS_SHELL " + std::to_string(s.eid);
    if (bad(s.eps_p)) return "*INITIAL_STRESS_SHELL EPS";
  }
  for (const auto& w : m.rigid_walls) {
    if (bad(w.fric) || bad(w.wvel)) return "*RIGIDWALL_PLANAR FRIC/WVEL";
    for (int k = 0; k < 3; ++k)
      if (bad(w.tail[k]) || bad(w.head[k])) return "*RIGIDWALL_PLANAR point";
  }
  for (const auto& t : m.tie_breaks)
    if (bad(t.eppf)) return "*CONSTRAINED_TIE-BREAK EPPF";
  for (const auto& b : m.body_loads)
    if (bad(b.sf)) return "*LOAD_BODY SF";
  const auto& ts = m.timestep;
  if (bad(ts.dtinit) || bad(ts.tssfac) || bad(ts.dt2ms) || bad(ts.tslimt)) return "*CONTROL_TIMESTEP";
  const auto& te = m.termination;
  if (bad(te.endtim) || bad(te.dtmin) || bad(te.endeng) || bad(te.endmas)) return "*CONTROL_TERMINATION";
  if (bad(m.control_hourglass_qh)) return "*CONTROL_HOURGLASS QH";
  if (bad(m.damping.valdmp)) return "*DAMPING_GLOBAL VALDMP";
  for (double s : m.damping.st)
    if (bad(s)) return "*DAMPING_GLOBAL ST";
  const auto& cc = m.control_contact;
  if (bad(cc.slsfac) || bad(cc.xpene)) return "*CONTROL_CONTACT";
  const auto& o = m.output;
  if (bad(o.d3plot_dt) || bad(o.glstat_dt) || bad(o.matsum_dt) || bad(o.nodout_dt) || bad(o.rcforc_dt))
    return "*DATABASE_ output interval";
  return "";
}

void run_solver(Model& model, const std::shared_ptr<const Registry>& reg, const EvalOptions& opt,
                Outcome& out) {
  const int64_t n_elem = static_cast<int64_t>(model.shells.size() + model.solids.size());
  if (!opt.run_solver) {
    out.run = "not run";
    return;
  }
  // A big model is set up (the solver's own checks are part of what a user sees) but not run.
  const bool small = static_cast<int64_t>(model.nodes.size()) <= opt.small_entities &&
                     n_elem <= opt.small_entities;
#ifdef WEFT_FUZZ_NO_SOLVER
  out.run = "not run";
  return;
#else
  // Cap the cycles, but keep a deck that never ends (no ENDTIM, no ENDCYC) as it is: the solver
  // must refuse that one itself.
  auto& t = model.termination;
  if (t.endtim > 0 || t.endcyc > 0)
    t.endcyc = t.endcyc > 0 ? std::min(t.endcyc, opt.max_cycles) : opt.max_cycles;
  RunOptions ro;
  ro.write_files = false;
  ro.progress = 0;
  ro.threads = 1;
  Solver solver(model, reg, ro);  // an InputError here is caught by the caller
  if (!small) {
    out.run = "set up, not run";
    return;
  }
  const RunResult r = solver.run();
  const Energies& e = r.energies;
  const bool finite = std::isfinite(e.kinetic) && std::isfinite(e.internal) &&
                      std::isfinite(e.hourglass) && std::isfinite(e.total());
  if (r.status == RunResult::Status::completed) {
    out.run = "completed " + std::to_string(r.cycles) + " cycles";
    out.bad_energy = !finite;
  } else {
    out.run = "stopped after " + std::to_string(r.cycles) + " cycles: " + r.message.substr(0, 200);
  }
#endif
}

template <class Read>
Outcome evaluate_with(Read read, const std::shared_ptr<const Registry>& reg, const EvalOptions& opt) {
  Outcome out;
  try {
    Model model = read();
    out.warnings = model.warnings;
    out.fingerprint = fingerprint(model);
    Diagnostics d;
    validate_model(model, *reg, d);
    d.throw_if_errors();
    out.nonfinite = nonfinite(model);
    run_solver(model, reg, opt, out);
    out.kind = Outcome::Kind::pass;
  } catch (const InputError& e) {
    out.kind = Outcome::Kind::error;
    out.errors = e.messages();
    // The reader's warnings travel with its errors (a misspelt *DATABASE_ keyword warns even
    // in a deck refused for something else).
    if (out.warnings.empty()) out.warnings = e.warnings();
    out.error_count = out.errors.size();
    if (out.fingerprint.empty()) out.fingerprint = "error:" + std::to_string(e.messages().size());
  } catch (const std::exception& e) {
    out.kind = Outcome::Kind::exception;
    out.exception = type_name(typeid(e)) + ": " + e.what();
  } catch (...) {
    out.kind = Outcome::Kind::exception;
    out.exception = "unknown exception type";
  }
  return out;
}

}  // namespace

bool names_file_and_line(const std::string& message) {
  static const std::regex located(R"(^[^:\n]+:[0-9]+: )");
  return std::regex_search(message, located);
}

Outcome evaluate(const std::string& deck_path, const std::shared_ptr<const Registry>& reg,
                 const EvalOptions& opt) {
  return evaluate_with([&] { return read_deck(deck_path, *reg, ReadOptions{}); }, reg, opt);
}

Outcome evaluate_text(const std::string& text, const std::shared_ptr<const Registry>& reg,
                      const EvalOptions& opt) {
  return evaluate_with([&] { return read_deck_text(text, "fuzz.k", *reg, ReadOptions{}); }, reg, opt);
}

std::string Outcome::serialize() const {
  std::string s = "K " + std::to_string(static_cast<int>(kind)) + "\n";
  s += "C " + std::to_string(error_count) + "\n";
  for (size_t i = 0; i < errors.size() && i < 100; ++i) s += "E " + escape(errors[i].substr(0, 2000)) + "\n";
  for (size_t i = 0; i < warnings.size() && i < 100; ++i) s += "W " + escape(warnings[i].substr(0, 2000)) + "\n";
  s += "X " + escape(exception) + "\n";
  s += "F " + escape(fingerprint) + "\n";
  s += "N " + escape(nonfinite) + "\n";
  s += "R " + escape(run) + "\n";
  s += "B " + std::string(bad_energy ? "1" : "0") + "\n";
  return s;
}

Outcome Outcome::parse(const std::string& s) {
  Outcome o;
  size_t pos = 0;
  while (pos < s.size()) {
    size_t e = s.find('\n', pos);
    if (e == std::string::npos) e = s.size();
    const std::string line = s.substr(pos, e - pos);
    pos = e + 1;
    if (line.size() < 2) continue;
    const std::string v = unescape(line.substr(2));
    switch (line[0]) {
      case 'K': o.kind = static_cast<Kind>(std::atoi(v.c_str())); break;
      case 'C': o.error_count = std::strtoull(v.c_str(), nullptr, 10); break;
      case 'E': o.errors.push_back(v); break;
      case 'W': o.warnings.push_back(v); break;
      case 'X': o.exception = v; break;
      case 'F': o.fingerprint = v; break;
      case 'N': o.nonfinite = v; break;
      case 'R': o.run = v; break;
      case 'B': o.bad_energy = v == "1"; break;
      default: break;
    }
  }
  return o;
}

}  // namespace weft::fuzz
