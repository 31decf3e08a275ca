#include "mpi_runner.h"

#include <chrono>
#include <cstdlib>
#include <deque>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#if WEFT_GAP_MPI
// The C API only: the deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace weft::gap {

namespace {

// The environment variables by which launchers tell a process its rank count: Open MPI, PMIx,
// MPICH / Hydra and Slurm.
int env_int(const char* n) {
  const char* v = std::getenv(n);
  return v ? std::atoi(v) : 0;
}

[[maybe_unused]] bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK") ||
         std::getenv("PMI_SIZE");
}

}  // namespace

int MpiRanks::launcher_size() {
  for (const char* n : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS"}) {
    const int s = env_int(n);
    if (s > 0) return s;
  }
  return 1;
}

#if WEFT_GAP_MPI

namespace {

using json = nlohmann::json;
constexpr int kTagJob = 1, kTagDone = 2, kTagStop = 3;

void send(const json& j, int to, int tag) {
  const std::string s = j.dump();
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// A message waiting for us, if any: its sender, tag and text.
bool receive(int& from, int& tag, std::string& text) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  text.assign(static_cast<size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  from = st.MPI_SOURCE;
  tag = st.MPI_TAG;
  return true;
}

json outcome_json(long i, const RunOutcome& o) {
  json vals = json::array();
  for (const auto& [spec, v] : o.values) vals.push_back({spec, v.value, v.u, v.error});
  return {{"i", i}, {"status", o.status}, {"message", o.message}, {"wall_s", o.wall_s}, {"values", vals}};
}

RunOutcome outcome_from(const json& j) {
  RunOutcome o;
  o.status = j.at("status").get<std::string>();
  o.message = j.at("message").get<std::string>();
  o.wall_s = j.at("wall_s").get<double>();
  for (const auto& v : j.at("values")) {
    Value x;
    x.value = v[1].get<double>();
    x.u = v[2].get<double>();
    x.error = v[3].get<std::string>();
    o.values.emplace_back(v[0].get<std::string>(), x);
  }
  return o;
}

void idle() { std::this_thread::sleep_for(std::chrono::milliseconds(5)); }

}  // namespace

bool MpiRanks::built() { return true; }

MpiRanks::MpiRanks(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  MPI_Init(&argc, &argv);
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiRanks::~MpiRanks() {
  if (!initialized_) return;
  stop_workers();
  MPI_Finalize();
}

void MpiRanks::stop_workers() {
  if (!initialized_ || rank_ != 0 || stopped_) return;
  stopped_ = true;
  for (int r = 1; r < size_; ++r) send(json::object(), r, kTagStop);
}

void MpiRanks::run(const std::vector<RunJob>& jobs, LocalPool& local, int slots,
                   const std::function<void()>& before_start,
                   const std::function<void(size_t, RunOutcome&)>& done) {
  if (rank_ != 0) throw std::logic_error("MpiRanks::run on a rank other than 0");
  std::vector<int> busy(static_cast<size_t>(size_), 0);
  size_t next = 0, finished = 0;
  int turn = 0;  // the rank offered the next job first: the cases go round the ranks
  while (finished < jobs.size()) {
    bool progress = false;
    while (next < jobs.size()) {
      int r = -1;
      for (int k = 0; k < size_ && r < 0; ++k)
        if (busy[static_cast<size_t>((turn + k) % size_)] < slots) r = (turn + k) % size_;
      if (r < 0) break;
      before_start();
      const RunJob& j = jobs[next];
      if (r == 0) {
        local.start(j, static_cast<long>(next));
      } else {
        send({{"i", next}, {"key", j.key}, {"case", j.case_name}, {"out_dir", j.out_dir}, {"deck", j.deck}}, r,
             kTagJob);
      }
      ++busy[static_cast<size_t>(r)];
      ++next;
      turn = (r + 1) % size_;
      progress = true;
    }
    for (auto& [i, o] : local.poll()) {
      --busy[0];
      ++finished;
      done(static_cast<size_t>(i), o);
      progress = true;
    }
    int from = 0, tag = 0;
    std::string text;
    while (receive(from, tag, text)) {
      if (tag != kTagDone) continue;
      const json j = json::parse(text);
      RunOutcome o = outcome_from(j);
      --busy[static_cast<size_t>(from)];
      ++finished;
      done(j.at("i").get<size_t>(), o);
      progress = true;
    }
    if (!progress) idle();
  }
}

void MpiRanks::serve(LocalPool& pool, int slots) {
  (void)slots;  // rank 0 never sends more than `slots` at a time
  for (;;) {
    bool progress = false;
    int from = 0, tag = 0;
    std::string text;
    while (receive(from, tag, text)) {
      progress = true;
      if (tag == kTagStop) {
        // The campaign ended (or rank 0 stopped it): what still runs here is abandoned, as a
        // killed serial campaign abandons its runs in flight.
        pool.stop_all();
        return;
      }
      if (tag != kTagJob) continue;
      const json j = json::parse(text);
      RunJob job;
      job.key = j.at("key").get<std::string>();
      job.case_name = j.at("case").get<std::string>();
      job.out_dir = j.at("out_dir").get<std::string>();
      job.deck = j.at("deck").get<std::string>();
      try {
        pool.start(job, j.at("i").get<long>());
      } catch (const std::exception& e) {
        RunOutcome o;
        o.message = std::string("rank could not start the run: ") + e.what();
        send(outcome_json(j.at("i").get<long>(), o), 0, kTagDone);
      }
    }
    for (auto& [i, o] : pool.poll()) {
      send(outcome_json(i, o), 0, kTagDone);
      progress = true;
    }
    if (!progress) idle();
  }
}

#else  // built without MPI: one rank, always

bool MpiRanks::built() { return false; }
MpiRanks::MpiRanks(int&, char**&) {}
MpiRanks::~MpiRanks() = default;
void MpiRanks::stop_workers() {}
void MpiRanks::run(const std::vector<RunJob>&, LocalPool&, int, const std::function<void()>&,
                   const std::function<void(size_t, RunOutcome&)>&) {
  throw std::logic_error("weft-gap was built without MPI");
}
void MpiRanks::serve(LocalPool&, int) { throw std::logic_error("weft-gap was built without MPI"); }

#endif

}  // namespace weft::gap
