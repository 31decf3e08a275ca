#pragma once
// weft-gap over MPI ranks (`mpirun -n N weft-gap run|diagnose|synth|selftest CAMPAIGN`).
// Every rank reads the same campaign; rank 0 alone drives the diagnosis and alone opens and
// writes the SQLite run cache. Whenever a batch needs solver runs, rank 0 hands them out to the
// ranks (itself included), each rank runs them through its own LocalPool (`[run] workers` at a
// time), extracts the observables where the run was made and sends the outcome back; rank 0
// caches each outcome as it arrives, so a killed campaign loses only the runs in flight.
// Ranks other than 0 serve runs until rank 0 stops them.
//
// MPI is optional at build time (CMake finds it or not). MPI_Init is called only when the
// process was started by an MPI launcher, so a plain `weft-gap run` never touches MPI.
#include <functional>
#include <string>
#include <vector>

#include "jobs.h"

namespace weft::gap {

class MpiRanks {
 public:
  MpiRanks(int& argc, char**& argv);
  ~MpiRanks();  // rank 0 stops the other ranks; MPI_Finalize
  MpiRanks(const MpiRanks&) = delete;
  MpiRanks& operator=(const MpiRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Whether this weft-gap was built with MPI.
  static bool built();
  // Ranks the launcher started (its environment), whether or not MPI is built in: a build
  // without MPI refuses to run as one of several ranks rather than run the campaign N times.
  static int launcher_size();

  // Rank 0: runs `jobs` over every rank, at most `slots` at a time on each. before_start() is
  // called before each job is handed out (it may throw to stop the campaign); done(i, outcome)
  // is called on rank 0 as job i finishes, wherever it ran.
  void run(const std::vector<RunJob>& jobs, LocalPool& local, int slots,
           const std::function<void()>& before_start,
           const std::function<void(size_t, RunOutcome&)>& done);
  // Ranks > 0: run what rank 0 sends until it says stop.
  void serve(LocalPool& pool, int slots);
  // Rank 0: tells every other rank to stop (once; also done by the destructor).
  void stop_workers();

 private:
  int rank_ = 0, size_ = 1;
  bool initialized_ = false, stopped_ = false;
};

}  // namespace weft::gap
