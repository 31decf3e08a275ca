#include "time/run_state.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <map>
#include <type_traits>

namespace weft {

namespace {

std::string plugin_text(const RunStatePlugin& p) { return p.kind + " plugin '" + p.name + "' " + p.version; }

std::string names_text(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& n : v) s += (s.empty() ? "" : ",") + n;
  return "[" + s + "]";
}

// The first ids where two id lists part (a renumbered model says where).
std::string first_difference(const std::vector<int64_t>& a, const std::vector<int64_t>& b) {
  if (a.size() != b.size()) return std::to_string(a.size()) + " in the state, " + std::to_string(b.size()) + " in this run";
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i])
      return "entry " + std::to_string(i + 1) + " is " + std::to_string(a[i]) + " in the state, " +
             std::to_string(b[i]) + " in this run";
  return {};
}

}  // namespace

std::vector<std::string> run_state_mismatch(const RunState& s, const RunState& l) {
  std::vector<std::string> p;
  if (s.format != l.format)
    p.push_back("state format " + std::to_string(s.format) + ", this weft reads format " + std::to_string(l.format));
  if (s.solver_version != l.solver_version)
    p.push_back("written by weft " + s.solver_version + ", this is weft " + l.solver_version);
  std::map<std::pair<std::string, std::string>, std::string> have, want;
  for (const auto& x : s.plugins) have[{x.kind, x.name}] = x.version;
  for (const auto& x : l.plugins) want[{x.kind, x.name}] = x.version;
  for (const auto& [k, ver] : have) {
    auto it = want.find(k);
    if (it == want.end()) p.push_back(plugin_text({k.first, k.second, ver}) + " wrote the state; this run does not use it");
    else if (it->second != ver)
      p.push_back(k.first + " plugin '" + k.second + "': version " + ver + " wrote the state, this run has " + it->second);
  }
  for (const auto& [k, ver] : want)
    if (!have.count(k)) p.push_back(plugin_text({k.first, k.second, ver}) + " is used by this run but not in the state");
  if (auto d = first_difference(s.node_ids, l.node_ids); !d.empty()) p.push_back("node ids differ: " + d);
  if (s.groups.size() != l.groups.size()) {
    p.push_back("element groups (parts with elements): " + std::to_string(s.groups.size()) + " in the state, " +
                std::to_string(l.groups.size()) + " in this run");
  } else {
    for (size_t g = 0; g < s.groups.size(); ++g) {
      const auto &a = s.groups[g], &b = l.groups[g];
      const std::string at = "part " + std::to_string(b.part_id);
      if (a.part_id != b.part_id) {
        p.push_back("group " + std::to_string(g + 1) + ": part " + std::to_string(a.part_id) + " in the state, part " +
                    std::to_string(b.part_id) + " in this run");
        continue;
      }
      if (a.element != b.element) p.push_back(at + ": element plugin '" + a.element + "' in the state, '" + b.element + "' in this run");
      if (a.material != b.material) p.push_back(at + ": material plugin '" + a.material + "' in the state, '" + b.material + "' in this run");
      if (a.nodes_per_element != b.nodes_per_element)
        p.push_back(at + ": " + std::to_string(a.nodes_per_element) + " nodes per element in the state, " +
                    std::to_string(b.nodes_per_element) + " in this run");
      if (auto d = first_difference(a.element_ids, b.element_ids); !d.empty()) p.push_back(at + ": element ids differ: " + d);
      if (a.material_state_names != b.material_state_names)
        p.push_back(at + ": material history " + names_text(a.material_state_names) + " in the state, " +
                    names_text(b.material_state_names) + " in this run");
      if (a.element_state_names != b.element_state_names)
        p.push_back(at + ": element state " + names_text(a.element_state_names) + " in the state, " +
                    names_text(b.element_state_names) + " in this run");
      // Sizes of the arrays against the names (a state assembled or read wrongly).
      const size_t n = a.element_ids.size();
      if (a.stress.size() != 6 * n || a.material_state.size() != n * a.material_state_names.size() ||
          a.element_state.size() != n * a.element_state_names.size() || a.alive.size() != n ||
          a.internal_energy.size() != n || a.hourglass_energy.size() != n || a.mass_scale.size() != n)
        p.push_back(at + ": the state's arrays do not match its element count " + std::to_string(n));
    }
  }
  const size_t nn = l.node_ids.size();
  if (s.node_ids.size() == nn && (s.x.size() != 3 * nn || s.v.size() != 3 * nn || s.x0.size() != 3 * nn || s.mass.size() != nn))
    p.push_back("the state's nodal arrays do not match its " + std::to_string(nn) + " nodes");
  if (s.node_ids.size() == nn && (s.w.size() != l.w.size() || s.rot_inertia.size() != l.rot_inertia.size())) {
    if (l.w.empty())
      p.push_back("the state has nodal rotational dofs (bending shells); this run has none");
    else if (s.w.empty())
      p.push_back("this run has nodal rotational dofs (bending shells); the state has none");
    else
      p.push_back("the state's rotational arrays do not match its " + std::to_string(nn) + " nodes");
  }
  if (s.ties.size() != l.ties.size()) {
    p.push_back("tied nodes: " + std::to_string(s.ties.size()) + " in the state, " + std::to_string(l.ties.size()) + " in this run");
  } else {
    for (size_t k = 0; k < s.ties.size(); ++k) {
      const auto &a = s.ties[k], &b = l.ties[k];
      if (a.slave != b.slave || a.master != b.master || a.n_masters != b.n_masters) {
        p.push_back("tie " + std::to_string(k + 1) + ": slave node " + std::to_string(a.slave) +
                    " in the state, " + std::to_string(b.slave) + " (other masters) in this run");
        break;
      }
    }
  }
  if (s.contact_ids != l.contact_ids)
    p.push_back("contact interfaces differ: " + first_difference(s.contact_ids, l.contact_ids));
  else if (s.contact_state.size() != s.contact_ids.size() || s.contact_state_saved.size() != s.contact_ids.size())
    p.push_back("the state's contact histories do not match its " + std::to_string(s.contact_ids.size()) + " interfaces");
  // Rigid bodies: the same bodies in the same order (part id or nodal rigid body id, and kind).
  auto body_text = [](const RigidBodyState& b) {
    return std::string(b.nodal ? "nodal rigid body " : "rigid part ") + std::to_string(b.id);
  };
  if (s.rigid_bodies.size() != l.rigid_bodies.size()) {
    p.push_back("rigid bodies: " + std::to_string(s.rigid_bodies.size()) + " in the state, " +
                std::to_string(l.rigid_bodies.size()) + " in this run");
  } else {
    for (size_t k = 0; k < s.rigid_bodies.size(); ++k)
      if (s.rigid_bodies[k].id != l.rigid_bodies[k].id || s.rigid_bodies[k].nodal != l.rigid_bodies[k].nodal)
        p.push_back("rigid body " + std::to_string(k + 1) + ": " + body_text(s.rigid_bodies[k]) + " in the state, " +
                    body_text(l.rigid_bodies[k]) + " in this run");
  }
  return p;
}

// ---- file -------------------------------------------------------------------------------------
// Layout: magic "WEFTSTATE\n", then the fields in the order below. Strings and arrays carry a
// uint64 length. Native little-endian (x86-64, aarch64): the header records that and a reader
// on another byte order refuses the file.

namespace {

constexpr char kMagic[] = "WEFTSTATE\n";

class Out {
 public:
  explicit Out(std::ostream& f) : f_(f) {}
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    f_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void count(uint64_t n, size_t) { pod(n); }
  void str(const std::string& s) {
    pod<uint64_t>(s.size());
    f_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<uint64_t>(v.size());
    if constexpr (std::is_same_v<T, std::string>) {
      for (const auto& s : v) str(s);
    } else {
      f_.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
    }
  }

 private:
  std::ostream& f_;
};

class In {
 public:
  In(std::istream& f, const std::string& path) : f_(f), path_(path) {}
  template <class T>
  void pod(T& v) {
    f_.read(reinterpret_cast<char*>(&v), sizeof v);
    if (!f_) fail();
  }
  // A count of records of at least `elem` bytes each, checked against what is left in the file.
  void count(uint64_t& n, size_t elem) {
    pod(n);
    check(n, elem);
  }
  void str(std::string& s) {
    uint64_t n = 0;
    pod(n);
    check(n, 1);
    s.resize(n);
    f_.read(s.data(), static_cast<std::streamsize>(n));
    if (!f_) fail();
  }
  template <class T>
  void vec(std::vector<T>& v) {
    uint64_t n = 0;
    pod(n);
    if constexpr (std::is_same_v<T, std::string>) {
      check(n, 1);
      v.resize(n);
      for (auto& s : v) str(s);
    } else {
      check(n, sizeof(T));
      v.resize(n);
      f_.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
      if (!f_) fail();
    }
  }

 private:
  // A length beyond what is left in the file is a truncated or foreign file, not an allocation.
  void check(uint64_t n, size_t elem) {
    const auto here = f_.tellg();
    f_.seekg(0, std::ios::end);
    const auto end = f_.tellg();
    f_.seekg(here);
    if (n > static_cast<uint64_t>(end - here) / elem) fail();
  }
  [[noreturn]] void fail() { throw RunStateError(path_ + ": truncated or not a weft run state"); }
  std::istream& f_;
  std::string path_;
};

template <class IO, class S>
void fields(IO& io, S& s) {
  io.pod(s.format);
  io.str(s.solver_version);
  uint64_t np = s.plugins.size();
  io.pod(np);
  s.plugins.resize(np);
  for (auto& p : s.plugins) {
    io.str(p.kind);
    io.str(p.name);
    io.str(p.version);
  }
  io.pod(s.time);
  io.pod(s.cycle);
  io.pod(s.dt_prev);
  io.pod(s.dt_initial);
  io.pod(s.step_scale);
  io.pod(s.pending_dt);
  io.pod(s.resumable);
  io.str(s.not_resumable);
  io.vec(s.node_ids);
  io.vec(s.x);
  io.vec(s.v);
  io.vec(s.x0);
  io.vec(s.mass);
  io.vec(s.w);            // format 5
  io.vec(s.rot_inertia);
  uint64_t ng = s.groups.size();
  io.pod(ng);
  s.groups.resize(ng);
  for (auto& g : s.groups) {
    io.pod(g.part_id);
    io.str(g.element);
    io.str(g.material);
    io.pod(g.shell);
    io.pod(g.nodes_per_element);
    io.vec(g.stress_names);
    io.vec(g.material_state_names);
    io.vec(g.element_state_names);
    io.vec(g.element_ids);
    io.vec(g.stress);
    io.vec(g.material_state);
    io.vec(g.element_state);
    io.vec(g.internal_energy);
    io.vec(g.hourglass_energy);
    io.vec(g.mass_scale);
    io.vec(g.alive);
    io.pod(g.eroded_internal);
    io.pod(g.eroded_hourglass);
    io.vec(g.stress_global);
    io.vec(g.thickness);
    io.vec(g.eps_p);
  }
  // Ties and kicks field by field: their structs have padding bytes, which a whole-struct
  // write would copy from uninitialised memory (two equal states, two different files).
  uint64_t nt = s.ties.size();
  io.count(nt, sizeof(RunStateTie::slave));
  s.ties.resize(nt);
  for (auto& t : s.ties) {
    io.pod(t.slave);
    io.pod(t.master);
    io.pod(t.weight);
    io.pod(t.n_masters);
    io.pod(t.eppf);
    io.pod(t.released);
  }
  io.vec(s.contact_ids);
  io.vec(s.contact_sliding);
  io.pod(s.energies);
  io.pod(s.added_mass);
  uint64_t nk = s.kicks.size();
  io.count(nk, sizeof(RunStateKick::dof));
  s.kicks.resize(nk);
  for (auto& k : s.kicks) {
    io.pod(k.dof);
    io.pod(k.impulse);
    io.pod(k.wall);
    io.pod(k.work2);
  }
  // Written as its bytes: it must have no padding (energy_check.h keeps it so).
  static_assert(sizeof(EnergyCheck) == (11 + EnergyCheck::kGrowthOutputs + 1) * sizeof(double) +
                                         4 * sizeof(int32_t) + 5 * sizeof(int64_t));
  io.pod(s.energy_check);
  io.pod(s.next_history);  // format 7
  // Rigid bodies field by field (the struct has padding after `nodal`).
  uint64_t nb = s.rigid_bodies.size();
  io.count(nb, sizeof(RigidBodyState::id));
  s.rigid_bodies.resize(nb);
  for (auto& b : s.rigid_bodies) {
    io.pod(b.id);
    io.pod(b.nodal);
    io.pod(b.centre);
    io.pod(b.velocity);
    io.pod(b.angular_momentum);
    io.pod(b.rotation);
    io.pod(b.centre_next);
    io.pod(b.rotation_next);
    io.pod(b.velocity_prev);
    io.pod(b.angular_momentum_prev);
    io.pod(b.rotation_prev);
    io.pod(b.prescribed_work2);  // format 6
  }
  io.pod(s.rigid_ke_mid);
  // Contact plugins' own history (format 4), one record per interface.
  uint64_t nc = s.contact_state.size();
  io.count(nc, sizeof(uint64_t) + sizeof(uint8_t));
  s.contact_state.resize(nc);
  s.contact_state_saved.resize(nc);
  for (size_t c = 0; c < nc; ++c) {
    io.pod(s.contact_state_saved[c]);
    io.vec(s.contact_state[c]);
  }
  io.vec(s.surface_pending);  // format 7
}

}  // namespace

namespace {

void write_stream(const RunState& s, std::ostream& f) {
  f.write(kMagic, sizeof kMagic - 1);
  const uint32_t endian = 0x01020304;
  f.write(reinterpret_cast<const char*>(&endian), sizeof endian);
  Out o(f);
  fields(o, const_cast<RunState&>(s));  // Out only reads
}

}  // namespace

int run_state_format(std::string_view head) {
  constexpr size_t m = sizeof kMagic - 1;
  static_assert(kRunStateHeadBytes == m + sizeof(uint32_t) + sizeof(RunState::format));
  if (head.size() < kRunStateHeadBytes || head.compare(0, m, kMagic) != 0) return 0;
  uint32_t endian = 0;
  std::memcpy(&endian, head.data() + m, sizeof endian);
  if (endian != 0x01020304) return 0;
  int format = 0;
  std::memcpy(&format, head.data() + m + sizeof endian, sizeof format);
  return format;
}

namespace {

// `what` names the source in messages (a file path, or a library entry).
RunState read_stream(std::istream& f, const std::string& what) {
  char magic[sizeof kMagic - 1];
  f.read(magic, sizeof magic);
  if (!f || std::memcmp(magic, kMagic, sizeof magic) != 0) throw RunStateError(what + ": not a weft run state");
  uint32_t endian = 0;
  f.read(reinterpret_cast<char*>(&endian), sizeof endian);
  if (endian != 0x01020304) throw RunStateError(what + ": a run state of another byte order");
  In in(f, what);
  RunState s;
  in.pod(s.format);
  // Each format adds fields in the middle of the layout: a file of another one cannot be read
  // field by field, and guessing the missing ones would restart silently wrong.
  if (s.format < RunState::kFormat)
    throw RunStateError(what + ": run state format " + std::to_string(s.format) + " is older than this weft's (format " +
                        std::to_string(RunState::kFormat) + ", which adds the nodal rotational dofs of bending " +
                        "shells (5), the pending work of rigid bodies' prescribed motion (6) and the energy " +
                        "check's warning and growth state and the contact surfaces of an eroded state (7)); write the state again with this weft (rerun to the restart time, or reweave the layer)");
  if (s.format > RunState::kFormat)
    throw RunStateError(what + ": run state format " + std::to_string(s.format) + " is newer than this weft's (format " +
                        std::to_string(RunState::kFormat) + "); read it with the weft that wrote it");
  f.seekg(static_cast<std::streamoff>(sizeof kMagic - 1 + sizeof endian));
  fields(in, s);
  return s;
}

}  // namespace

void write_run_state(const RunState& s, const std::string& path) {
  const std::string tmp = path + ".part";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw RunStateError(path + ": cannot write the run state");
    write_stream(s, f);
    f.flush();
    if (!f) throw RunStateError(path + ": cannot write the run state");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw RunStateError(path + ": cannot write the run state");
}

RunState read_run_state(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw RunStateError(path + ": cannot open the run state");
  return read_stream(f, path);
}

std::string run_state_bytes(const RunState& s) {
  std::ostringstream f(std::ios::binary);
  write_stream(s, f);
  return std::move(f).str();
}

RunState run_state_from_bytes(const std::string& bytes, const std::string& what) {
  std::istringstream f(bytes, std::ios::binary);
  return read_stream(f, what);
}

}  // namespace weft
