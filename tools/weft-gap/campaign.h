#pragma once
// A weft-gap campaign: cases (deck template + the *PARAMETER values and include files it sets),
// observables (named extractors), measurements (CSV), the baseline parameters that are
// calibrated, the effect catalogue and the diagnosis settings. The calibration / held-out split
// is part of each case and is fixed here, before anything is fitted.
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace weft::gap {

// Every problem of a campaign at once, each naming file, line and entry.
class CampaignError : public std::runtime_error {
 public:
  explicit CampaignError(std::vector<std::string> msgs);
  const std::vector<std::string>& messages() const { return msgs_; }

 private:
  std::vector<std::string> msgs_;
};

enum class Split { calibration, heldout, probe };  // probe: no data, used to separate rivals
const char* to_string(Split s);

struct Case {
  std::string name, series, deck;             // deck: template path, resolved
  Split split = Split::calibration;
  std::map<std::string, double> parameters;   // *PARAMETER name -> value
  std::map<std::string, std::string> includes;  // include name in the template -> file
  std::map<std::string, double> regime;       // axes of the gap map (velocity, ...)
};

struct ObservableDef {
  std::string name, extractor, unit = "1";     // unit: how it is displayed
  std::map<std::string, double> number;       // extractor options
  std::map<std::string, std::string> text;
};

struct Measurement {
  std::string case_name, observable;
  double value = 0, u = 0;                    // SI, standard uncertainty
  std::string where;                          // file:line
};

// A calibrated parameter: bounds of its prior, linear or log scale.
struct ParamRange {
  std::string name;
  double lo = 0, hi = 1, start = 0;           // start: first guess / screening nominal
  bool log = false;
};

struct Effect {
  std::string name, description;
  bool numerical = false;                     // a discretisation pseudo-effect
  bool available = true;                      // false: listed, never run (no model feature)
  std::string unavailable_reason;
  std::vector<ParamRange> params;             // calibrated when the effect is on (physical)
  std::map<std::string, double> off;          // values that switch it off (defaults of the deck)
  std::map<std::string, double> set;          // fixed values while on
  std::map<std::string, std::string> includes;  // include files while on (mesh levels)
  double cost = 1.0;                          // relative cost of one run with it on
  // Numerical effects: a third, finer level (its own set / includes on top of the second
  // level's), the refinement ratio of each step (one number: both steps) and the formal order
  // of the discretisation (0: unknown). Three levels give an observed order and a Richardson /
  // GCI estimate (convergence.h); two levels give one when ratio and order are both known.
  std::map<std::string, double> finer_set;
  std::map<std::string, std::string> finer_includes;
  std::vector<double> ratio;
  double order = 0;
  bool has_finer() const { return !finer_set.empty() || !finer_includes.empty(); }
};

struct Settings {
  std::string model = "solver";               // "solver" or "analytic:taylor"
  int workers = 1, threads = 1;
  double timeout_s = 600;
  std::string cache = "gap_cache.sqlite", run_dir = "gap_runs";
  std::string weft;                           // solver executable; empty: next to weft-gap
  double alpha = 0.01;                        // significance of every test
  double parallel_cos = 0.9;                  // signatures this parallel are rivals
  int top_k = 3;                              // effects carried into attribution
  double fd_step = 0.02;                      // finite-difference step (scaled coordinates)
  bool surrogate = false;                     // calibrate through a quadratic response surface
  // > 0: the calibrations, u_num at the calibrated values and the screening evaluate the model
  // by multilinear interpolation between runs on a fixed lattice of this step in the scaled
  // coordinates of the calibrated parameters (1 / step an integer), so that runs are shared by
  // every diagnosis of the same model (self-test draws, other data); 0: runs at the points the
  // optimiser picks. See diagnose.cpp (Engine::eval_design) and README.md.
  double design_step = 0;
};

// [selftest]: how `weft-gap selftest` makes its synthetic experiments (see selftest.h).
struct SelftestSettings {
  std::vector<std::string> effects;           // effects withheld one at a time (empty: every
                                              // available physical effect)
  std::vector<std::string> truth_numerical;   // numerical effects switched on in the truth: the
                                              // experiments come from a finer discretisation
  int draws = 5;
  unsigned seed = 1;
  std::map<std::string, double> noise;        // observable -> relative u (default: the relative
                                              // u of the campaign's own measurements)
  std::vector<std::string> pair;              // the two-effect control (default: first two effects)
  std::map<std::string, double> out_of_catalogue;  // parameters no catalogue effect switches
  std::string out_of_catalogue_effect;        // or: a catalogue effect withheld from the diagnoser
  double design_step = -1;                    // >= 0: [diagnosis] design_step of the self-test's
                                              // diagnoses (< 0: the campaign's own)
  // Probe cases (no measured data) that the self-test's synthetic experiments also measure, as
  // calibration cases of its diagnoses: every observable that has data elsewhere, with that
  // observable's median relative uncertainty (or noise.OBS). A case the real campaign lacks but
  // that would separate the effects (a faster shot of the velocity series).
  std::vector<std::string> extra_cases;
};

struct Campaign {
  std::string name, file, dir;
  Settings settings;
  SelftestSettings selftest;
  std::vector<Case> cases;
  std::vector<ObservableDef> observables;
  std::vector<Measurement> measurements;
  std::vector<ParamRange> baseline;
  std::vector<Effect> effects;
  std::map<std::string, double> base_params;  // parameters every case sets (before its own)

  int case_index(const std::string& n) const;
  int observable_index(const std::string& n) const;
};

// Reads and checks a campaign; relative paths are relative to the campaign file.
// measured: replaces [campaign] measured (same data, other assumed uncertainty...).
Campaign load_campaign(const std::string& path, const std::string& measured = {});

// The include names of a deck template (the first data line after each *INCLUDE, as
// instantiate() reads them): an include swap (case or effect) is keyed by one of these.
std::set<std::string> template_include_names(const std::string& deck_path);
Campaign parse_campaign(const std::string& toml_text, const std::string& file_name,
                        const std::string& dir, const std::string& measured = {});
// Measured-data CSV (documented in README.md, weft-gap section):
//   case,observable,value,u,unit[,note]   one measured value per line, '#' comments.
// Appends to c.measurements; problems are added to errors.
void read_measurements(Campaign& c, const std::string& path, std::vector<std::string>& errors);
// Factor to SI for a unit name (m, mm, um, s, ms, us, m/s, J, N, Pa, MPa, GPa, kg, g, 1); 0 if
// unknown.
double unit_factor(const std::string& unit);

}  // namespace weft::gap
