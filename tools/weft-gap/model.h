#pragma once
// What the diagnosis calls: a model that predicts every observable of a case for given
// parameter values. SolverModel runs weft (cached, parallel worker processes); AnalyticTaylor is
// the fast stand-in the unit tests diagnose (a Taylor-impact formula with the same parameters).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cache.h"
#include "campaign.h"
#include "extract.h"

namespace weft::gap {

class MpiRanks;

struct Setting {
  int case_index = 0;
  std::map<std::string, double> params;         // every *PARAMETER value the run sets
  std::map<std::string, std::string> includes;  // include substitutions
};

struct Prediction {
  std::vector<Value> obs;  // per campaign observable
  std::string error;       // the run failed (error termination, timeout): no observables
  bool ok() const { return error.empty(); }
};

struct RunStats {
  long long made = 0, cached = 0, failed = 0;
  double wall_s = 0;       // summed wall time of the runs made
};

class GapModel {
 public:
  virtual ~GapModel() = default;
  // Evaluates a batch (solver runs of a batch go to the parallel workers together).
  virtual std::vector<Prediction> evaluate(const std::vector<Setting>& batch) = 0;
  const RunStats& stats() const { return stats_; }

 protected:
  RunStats stats_;
};

// Deck template with values and includes applied. Errors name the template, the parameter or
// include and the case.
struct DeckInstance {
  std::string text;
  std::string deck_hash;   // template text + every included file's content (not parameters)
  std::string params;      // canonical "NAME=value;..." text
  std::vector<std::string> errors;
};
DeckInstance instantiate(const std::string& template_path, const std::map<std::string, double>& params,
                         const std::map<std::string, std::string>& includes);

// weft version, the weft executable's hash, libweft-core's hash, and each plugin's name,
// version and hash: a run made by a different build is a different run.
std::string solver_identity(const std::string& weft_exe);
void make_parent(const std::string& path);  // creates the folder a file will be written in

class SolverModel : public GapModel {
 public:
  // weft_exe: the solver command (called as `weft_exe run deck --out dir --threads N`).
  SolverModel(const Campaign& c, std::string weft_exe);
  std::vector<Prediction> evaluate(const std::vector<Setting>& batch) override;
  const std::string& solver_id() const { return solver_id_; }
  // Stops after this many new runs (tests of resumption); -1: no limit.
  long long max_new_runs = -1;
  // Rank 0 of several MPI ranks: missing runs are spread over the ranks (mpi_runner.h); null or
  // one rank: they run here, `[run] workers` at a time.
  MpiRanks* mpi = nullptr;

 private:
  const Campaign& c_;
  std::string weft_;
  std::string solver_id_;
  RunCache cache_;
};

// Analytic stand-in (see model_analytic.cpp for its formulas and parameters).
class AnalyticTaylor : public GapModel {
 public:
  explicit AnalyticTaylor(const Campaign& c) : c_(c) {}
  std::vector<Prediction> evaluate(const std::vector<Setting>& batch) override;
  Prediction predict(const Setting& s) const;

 private:
  const Campaign& c_;
};

std::unique_ptr<GapModel> make_model(const Campaign& c, const std::string& weft_exe);

}  // namespace weft::gap
