#pragma once
// Wave speeds measured the study's way (section 2.3, Figs. 5-6) and the cumulative wave-
// propagation-speed error CWPE between two models. A wave's arrival at a node is the first
// instant its displacement component reaches a preset level; the speed between two successive
// nodes of a line is their distance over the difference of arrival times, and the speed at a
// node is the mean of its two neighbouring segments' (the study's way of removing the jumps).
#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace weft::fabric {

// Problems with input files or measurements, with the file/line or node named.
class WaveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Displacement history of one node (weft's nodout.csv: displacement from the initial position).
struct NodeHistory {
  int64_t id = 0;
  std::array<double, 3> x0{};  // initial coordinates (from the deck; nodout does not carry them)
  std::vector<double> t;
  std::array<std::vector<double>, 3> u;  // x, y, z displacement
};

// Reads weft's nodout.csv (header time,node_id,x_displacement,y_displacement,z_displacement,...).
// `only` empty: every node. Errors name file and line (a short row, a non-number, time going
// back for a node).
std::map<int64_t, NodeHistory> read_nodout_csv(const std::string& path, const std::set<int64_t>& only = {});

// First time |u_comp| >= level, linearly interpolated between samples; < 0 if never reached.
double arrival_time(const NodeHistory& h, int comp, double level);

// A measurement line through the origin of the impact (x = y = 0): along x (direction (1,0))
// or along the diagonal y = x (direction (1,1)/sqrt 2). Stations every `spacing` from `from`
// to `to` (path coordinate s, metres from the origin); the node taken for a station is the one
// nearest to the station's point, within `tolerance` of it in the plane.
struct LineSpec {
  enum class Dir { x, xy } dir = Dir::x;
  double from = 0.0, to = 0.0, spacing = 1e-3, tolerance = 0.3e-3;
};
LineSpec::Dir parse_dir(const std::string& s);  // "x" or "xy"
const char* to_string(LineSpec::Dir d);

struct Candidate {
  int64_t id;
  std::array<double, 3> x0;
};
// Node ids of the stations of a line, in order (a station without a node within tolerance is
// skipped; fewer than 3 stations is an error naming the line).
std::vector<int64_t> line_nodes(const std::vector<Candidate>& nodes, const LineSpec& line);

// How the speed at a station is estimated from the arrival times t(s) of the reached stations.
//  successive: the study's (section 2.3): ds/dt of each pair of successive stations, averaged at
//    a station over its two segments (a segment whose times do not increase has no speed).
//  least_squares: 1 / the least-squares slope dt/ds of the stations k - w .. k + w (clipped at
//    the ends of the line).
//  theil_sen: 1 / the median of the pairwise slopes (t_j - t_i) / (s_j - s_i), i < j, of the
//    stations k - w .. k + w (the Theil-Sen slope). With w = 1 the successive estimator's two
//    segments are among its three pairs; a larger window averages ds/dt over more pairs, and
//    the median ignores a station whose arrival is out of line with its neighbours (one such
//    station in a window of 5 leaves the slope of the others exact).
// A fitted station whose slope is not > 0 has no speed and is left out of the profile.
enum class SpeedFit { successive, least_squares, theil_sen };
SpeedFit parse_speed_fit(const std::string& s);  // "successive", "least-squares" or "theil-sen"
const char* to_string(SpeedFit f);
struct SpeedOptions {
  SpeedFit fit = SpeedFit::successive;
  int half_window = 2;  // w of the fitted estimators (>= 1)
};

struct SpeedProfile {
  std::vector<int64_t> ids;
  std::vector<double> s;        // path coordinate of each node [m]
  std::vector<double> arrival;  // [s]
  std::vector<double> v;        // speed at the node [m/s] (mean of the adjacent segments)
  std::vector<double> segment_v;  // [n-1] between node k and k+1 (NaN: no usable time difference)
  int unreached = 0;  // stations past the last one the level reached (left out of the profile)
  double mean() const;  // path average: integral of v ds / length
};

// Speed profile along the nodes (ordered along the line) for displacement component comp
// (0 x, 1 y, 2 z) at level. Stops at the first node the level never reaches. A segment whose
// arrival times do not increase (the wave's numerical precursor reached both at once) has no
// speed; a node without any usable segment is left out. Fewer than 2 nodes reached: error.
SpeedProfile speed_profile(const std::vector<const NodeHistory*>& nodes, LineSpec::Dir dir, int comp, double level,
                           const SpeedOptions& o = {});

// The same from the arrival times already measured (s increasing, one per reached station;
// ids may be empty): what speed_profile does after the arrivals, so that a stored profile
// can be re-estimated without the run.
SpeedProfile speed_from_arrivals(const std::vector<int64_t>& ids, const std::vector<double>& s,
                                 const std::vector<double>& t, const SpeedOptions& o = {}, int unreached = 0);

// CWPE = integral |v - v_ref| ds / integral |v| ds over the part of the path both profiles
// cover (the study's definition, section 2.3: the denominator is the model's own speed v, not
// the reference's). Both profiles are piecewise linear in s; v_ref is interpolated at v's
// nodes and v at v_ref's, and |.| is integrated exactly (split where the difference changes
// sign). Throws when the common range is empty or the denominator is 0.
double cwpe(const std::vector<double>& s, const std::vector<double>& v, const std::vector<double>& s_ref,
            const std::vector<double>& v_ref);
inline double cwpe(const SpeedProfile& p, const SpeedProfile& ref) { return cwpe(p.s, p.v, ref.s, ref.v); }

}  // namespace weft::fabric
