#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "failure.h"
#include "jobs.h"
#include "model.h"
#include "mpi_runner.h"
#include "plugin/loader.h"
#include "weft/plugin.h"

namespace fs = std::filesystem;

namespace weft::gap {

namespace {

std::string slurp(const std::string& p, bool& ok) {
  std::ifstream in(p, std::ios::binary);
  ok = static_cast<bool>(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string upper(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Hash of an included file and, recursively, of what it includes.
void hash_includes(const std::string& path, std::string& acc, std::vector<std::string>& errors,
                   int depth) {
  bool ok = false;
  const std::string text = slurp(path, ok);
  if (!ok) {
    errors.push_back("include file '" + path + "' cannot be read");
    return;
  }
  acc += path.substr(path.find_last_of('/') + 1) + ":" + sha256_hex(text) + "\n";
  if (depth > 8) return;
  std::istringstream is(text);
  std::string line;
  bool in_include = false;
  while (std::getline(is, line)) {
    if (!line.empty() && line[0] == '*') {
      in_include = upper(trim(line)) == "*INCLUDE";
      continue;
    }
    if (in_include && !line.empty() && line[0] != '$' && !trim(line).empty()) {
      hash_includes((fs::path(path).parent_path() / trim(line)).string(), acc, errors, depth + 1);
      in_include = false;
    }
  }
}

}  // namespace

DeckInstance instantiate(const std::string& tpl, const std::map<std::string, double>& params,
                         const std::map<std::string, std::string>& includes) {
  DeckInstance d;
  bool ok = false;
  const std::string text = slurp(tpl, ok);
  if (!ok) {
    d.errors.push_back("deck template '" + tpl + "' cannot be read");
    return d;
  }
  const fs::path dir = fs::absolute(fs::path(tpl)).parent_path();
  std::map<std::string, std::string> want;  // upper-case name -> name as given
  for (const auto& [k, v] : params) want[upper(k)] = k;
  std::set<std::string> done, inc_done;
  std::string acc = sha256_hex(text) + "\n";
  std::ostringstream out;
  std::istringstream is(text);
  std::string line, kw;
  bool include_next = false;
  while (std::getline(is, line)) {
    if (!line.empty() && line[0] == '*') {
      kw = upper(trim(line));
      include_next = kw == "*INCLUDE";
      out << line << "\n";
      continue;
    }
    if (line.empty() || line[0] == '$' || trim(line).empty()) {
      out << line << "\n";
      continue;
    }
    if (include_next) {
      include_next = false;
      std::string name = trim(line);
      auto it = includes.find(name);
      std::string file = it != includes.end() ? it->second : (dir / name).string();
      if (it != includes.end()) inc_done.insert(name);
      file = fs::absolute(fs::path(file)).lexically_normal().string();
      hash_includes(file, acc, d.errors, 0);
      out << file << "\n";
      continue;
    }
    if (kw == "*PARAMETER" || kw == "*PARAMETER_LOCAL" || kw == "*PARAMETER_GLOBAL") {
      // Pairs of (type+name, value), 10 wide, or comma-separated.
      std::vector<std::string> f;
      if (line.find(',') != std::string::npos) {
        std::stringstream ls(line);
        for (std::string x; std::getline(ls, x, ',');) f.push_back(trim(x));
      } else {
        for (size_t p = 0; p < line.size(); p += 10) f.push_back(trim(line.substr(p, 10)));
      }
      bool changed = false;
      for (size_t k = 0; k < f.size(); k += 2) {
        if (f[k].size() < 2) continue;
        const std::string name = upper(trim(f[k].substr(1)));
        auto it = want.find(name);
        if (it == want.end()) continue;
        if (f.size() <= k + 1) f.resize(k + 2);
        const char type = static_cast<char>(std::toupper(static_cast<unsigned char>(f[k][0])));
        const double v = params.at(it->second);
        if (type == 'I' && v != std::trunc(v))
          d.errors.push_back(tpl + ": parameter '" + it->second + "' is an integer (I) and " + num(v) +
                             " is not");
        f[k + 1] = type == 'I' ? std::to_string(static_cast<long long>(v)) : num(v);
        done.insert(name);
        changed = true;
      }
      if (changed) {
        std::string l;
        for (size_t k = 0; k < f.size(); ++k) l += (k ? "," : "") + f[k];
        out << l << "\n";
        continue;
      }
    }
    out << line << "\n";
  }
  for (const auto& [u, name] : want)
    if (!done.count(u))
      d.errors.push_back(tpl + ": parameter '" + name +
                         "' is not defined by a *PARAMETER card of the template");
  for (const auto& [name, file] : includes)
    if (!inc_done.count(name))
      d.errors.push_back(tpl + ": include '" + name + "' is not an *INCLUDE of the template");
  d.text = out.str();
  d.deck_hash = sha256_hex(acc);
  for (const auto& [k, v] : params) d.params += upper(k) + "=" + num(v) + ";";
  return d;
}

void make_parent(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  if (!p.empty()) fs::create_directories(p);
}

std::string solver_identity(const std::string& weft_exe) {
  std::string id = std::string("weft ") + WEFT_VERSION_STRING + "\nexe " + file_sha256(weft_exe) + "\n";
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&weft::load_registry), &info) && info.dli_fname)
    id += "core " + file_sha256(info.dli_fname) + "\n";
  try {
    Registry reg;
    PluginLoader loader(reg);
    loader.load_dirs(PluginLoader::search_path());
    std::vector<std::string> lines;
    for (const auto& p : loader.loaded())
      lines.push_back("plugin " + p.name + " " + p.version + " " + file_sha256(p.file));
    std::sort(lines.begin(), lines.end());
    for (const auto& l : lines) id += l + "\n";
  } catch (const std::exception& e) {
    id += std::string("plugins unreadable: ") + e.what() + "\n";
  }
  return id;
}

SolverModel::SolverModel(const Campaign& c, std::string weft_exe)
    : c_(c), weft_(std::move(weft_exe)), solver_id_(solver_identity(weft_)), cache_((make_parent(c.settings.cache), c.settings.cache)) {
  if (access(weft_.c_str(), X_OK) != 0)
    throw std::runtime_error("solver '" + weft_ + "' is not an executable ([run] weft or --weft)");
}

std::vector<Prediction> SolverModel::evaluate(const std::vector<Setting>& batch) {
  std::vector<Prediction> out(batch.size());
  std::map<std::string, size_t> job_of;  // key -> job (a batch may ask for the same run twice)
  std::vector<RunJob> jobs;
  std::vector<std::vector<size_t>> slots;  // per job: the batch positions it serves
  std::vector<std::string> keys(batch.size());
  std::map<std::string, std::set<std::string>> names_of;  // deck template -> its include names
  std::set<std::string> any_names;                        // of any case's template
  for (size_t i = 0; i < batch.size(); ++i) {
    const Case& k = c_.cases[batch[i].case_index];
    // An effect's include swap reaches only the cases whose template has that include (a
    // campaign may mix decks, e.g. the full and the 1/10 Taylor bar, each with its own mesh
    // files): a name another case's template has is left out here; a name no template of the
    // campaign has still goes to instantiate(), which refuses it (load_campaign reports both
    // kinds of mistake before any run).
    if (names_of.empty())
      for (const auto& kc : c_.cases)
        if (!names_of.count(kc.deck))
          for (const auto& n : names_of.emplace(kc.deck, template_include_names(kc.deck)).first->second)
            any_names.insert(n);
    const auto& own = names_of.at(k.deck);
    std::map<std::string, std::string> inc;
    for (const auto& [n, f] : batch[i].includes)
      if (own.count(n) || !any_names.count(n)) inc[n] = f;
    const DeckInstance d = instantiate(k.deck, batch[i].params, inc);
    if (!d.errors.empty()) {
      std::string e;
      for (const auto& m : d.errors) e += (e.empty() ? "" : "; ") + m;
      throw std::runtime_error("case '" + k.name + "': " + e);
    }
    const std::string key = sha256_hex(d.deck_hash + "\n" + d.params + "\n" + solver_id_);
    keys[i] = key;
    auto rec = cache_.find(key);
    if (rec) {
      // A finished run counts when its folder is still there to extract from, or when every
      // observable was already extracted (under MPI the folder may be on another rank's disk).
      bool have = rec->status != "ok" || fs::exists(rec->out_dir + "/d3plot.h5") ||
                  fs::exists(rec->out_dir + "/glstat.csv");
      if (!have) {
        have = true;
        Value v;
        for (const auto& o : c_.observables)
          have = have && cache_.value(key, extractor_key(o), v.value, v.u, v.error);
      }
      if (have) {
        ++stats_.cached;
        continue;
      }
    }
    auto [it, fresh] = job_of.try_emplace(key, jobs.size());
    if (fresh) {
      jobs.push_back(RunJob{key, k.name, d.deck_hash, d.params, sha256_hex(solver_id_),
                            c_.settings.run_dir + "/" + key.substr(0, 20), d.text});
      slots.emplace_back();
    }
    slots[it->second].push_back(i);
  }
  // Run what is missing; each finished run is cached at once (with the observables extracted
  // where it ran), so a killed campaign loses only the runs in flight.
  LocalPool pool(weft_, c_.settings.threads, c_.settings.timeout_s, c_.observables);
  auto before_start = [&] {
    if (max_new_runs >= 0 && stats_.made >= max_new_runs)
      throw std::runtime_error("stopped after " + std::to_string(max_new_runs) + " new runs");
  };
  auto done = [&](size_t ji, RunOutcome& o) {
    const RunJob& j = jobs[ji];
    ++stats_.made;
    stats_.wall_s += o.wall_s;
    if (o.status.empty()) {
      for (size_t s : slots[ji]) out[s].error = o.message;
      ++stats_.failed;
      return;
    }
    if (o.status == "failed") ++stats_.failed;  // an error termination: cached, but failed all the same
    cache_.put(RunRecord{j.key, j.case_name, j.deck_hash, j.params, j.solver_hash, o.status, o.message,
                         j.out_dir, o.wall_s});
    for (const auto& [spec, v] : o.values) cache_.put_value(j.key, spec, v.value, v.u, v.error);
  };
  if (mpi && mpi->size() > 1) {
    mpi->run(jobs, pool, c_.settings.workers, before_start, done);
  } else {
    size_t next = 0, finished = 0;
    while (finished < jobs.size()) {
      while (next < jobs.size() && static_cast<int>(pool.running()) < c_.settings.workers) {
        before_start();
        pool.start(jobs[next], static_cast<long>(next));
        ++next;
      }
      auto fin = pool.poll();
      for (auto& [ji, o] : fin) {
        ++finished;
        done(static_cast<size_t>(ji), o);
      }
      if (fin.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // Observables: from the cache, else extracted from the run folder (then cached).
  for (size_t i = 0; i < batch.size(); ++i) {
    if (!out[i].error.empty()) continue;
    auto rec = cache_.find(keys[i]);
    if (!rec) {
      out[i].error = "run missing from the cache";
      continue;
    }
    if (rec->status != "ok") {
      // A row cached before weft-gap quoted weft's own error line held "exit N: <the log's
      // tail>": while the run's log is still there, its reason is read again and kept.
      if (rec->message.rfind("exit ", 0) == 0 && fs::exists(rec->out_dir + "/run.log")) {
        const int rc = std::atoi(rec->message.c_str() + 5);
        bool read = false;
        const std::string log = slurp(rec->out_dir + "/run.log", read);
        if (read && rc > 0) {
          rec->message = describe_failure(rc, false, c_.settings.timeout_s, log);
          cache_.put(*rec);
        }
      }
      out[i].error = rec->message;
      continue;
    }
    for (const auto& o : c_.observables) {
      Value v;
      const std::string spec = extractor_key(o);
      if (!cache_.value(keys[i], spec, v.value, v.u, v.error)) {
        v = extract(o, rec->out_dir);
        cache_.put_value(keys[i], spec, v.value, v.u, v.error);
      }
      out[i].obs.push_back(v);
    }
  }
  return out;
}

std::vector<Prediction> AnalyticTaylor::evaluate(const std::vector<Setting>& batch) {
  std::vector<Prediction> out;
  for (const auto& s : batch) out.push_back(predict(s));
  stats_.made += static_cast<long long>(batch.size());
  return out;
}

std::unique_ptr<GapModel> make_model(const Campaign& c, const std::string& weft_exe) {
  if (c.settings.model == "analytic:taylor") return std::make_unique<AnalyticTaylor>(c);
  return std::make_unique<SolverModel>(c, weft_exe);
}

}  // namespace weft::gap
