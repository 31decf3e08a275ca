#pragma once
// One solver run as a job, and the local pool of `weft run` processes that executes jobs. The
// serial runner (runner.cpp) and every MPI rank (mpi_runner.cpp) run their jobs through the same
// pool, so a run, its classification and its extracted observables are the same wherever it ran.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "campaign.h"
#include "extract.h"

namespace weft::gap {

// What a rank needs to make one run: the cache key, the instantiated deck and where to run it.
struct RunJob {
  std::string key, case_name, deck_hash, params, solver_hash, out_dir, deck;
};

// How a run ended. status "ok" or "failed" (error termination: a legitimate model outcome) is
// cached; an empty status (input error, missing solver, crash, timeout: about this machine, not
// the model) is not.
struct RunOutcome {
  std::string status, message;
  double wall_s = 0;
  // Observables extracted where the run was made (extractor key -> value), so that rank 0 never
  // has to read a run folder that lives on another machine.
  std::vector<std::pair<std::string, Value>> values;
};

class LocalPool {
 public:
  // observables: extracted from each ok run before it is reported (may be empty).
  LocalPool(std::string exe, int threads, double timeout_s, std::vector<ObservableDef> observables);
  ~LocalPool();
  LocalPool(const LocalPool&) = delete;
  LocalPool& operator=(const LocalPool&) = delete;

  // Clears what a killed run left in the job's folder, writes the deck and starts weft.
  void start(const RunJob& j, long tag);
  size_t running() const { return running_.size(); }
  // Reaps the runs that finished (does not block) and enforces the timeout: SIGTERM at
  // timeout_s, SIGKILL 10 s later.
  std::vector<std::pair<long, RunOutcome>> poll();
  // SIGTERM to every run still going (the campaign is being stopped), then reaps them.
  void stop_all();

 private:
  struct Running {
    long tag;
    std::string out_dir;
    std::chrono::steady_clock::time_point start;
    bool term_sent = false;
  };
  std::string exe_;
  int threads_;
  double timeout_s_;
  std::vector<ObservableDef> obs_;
  std::map<pid_t, Running> running_;
};

}  // namespace weft::gap
