#pragma once
// Broken-yarn sequence of a fabric impact in the study's notation (section 4.3, Fig. 13-14:
// "Wp1, Wf1 -> Wf0 -> Wp0"), read from a run's erosion log (DIR/erosion.csv, written by every
// `weft run`) and the layer's yarn names (the weaver's / layer library's metadata: which
// elements make up Wp0, Wf0, Wp1, ...).
//
// Definitions (weft's reading; the study does not state them):
//   - a yarn breaks when it is cut through: at the time the last element of its first fully
//     eroded cross-section (station: the elements side by side across the yarn, one per shell
//     strip) erodes. A strip that fails alone (a contact spike under the bullet nose does
//     that within the first microsecond in the study's mesh) does not break the yarn; it is
//     counted as damage (first_erosion). Without stations (yarn_breaks' station_of empty) the
//     first eroded element breaks the yarn;
//   - breaks are grouped as simultaneous when they lie within `window` of the first break of
//     their group (groups are formed in time order; default 0.5 us, about 1.5 % of the study's
//     perforation times); inside a group yarns are listed by index, warp before weft
//     ("Wp1, Wf1"); groups are joined by " -> ";
//   - the count is the number of distinct yarns broken (a yarn broken again later counts once).
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

namespace weft::post {

struct ErosionEvent {
  double t = 0.0;
  int64_t cycle = 0, element = 0, part = 0;
  std::string criterion;
  double value = 0.0;  // NaN when the log leaves it empty
};

// Reads DIR/erosion.csv (header time,cycle,element_id,part_id,criterion,value). Throws
// std::runtime_error naming file:line for anything else.
std::vector<ErosionEvent> read_erosion_csv(const std::string& path);

// element id -> yarn name. From the layer metadata: "yarns": [{"name", "elements": [ids...]}]
// (the weaver's JSON) or [{"name", "ranges": [[first, last], ...]}] (`weft-layers show --json`).
// An element in two yarns, a yarn without elements or a yarn without a name is an error.
std::unordered_map<int64_t, std::string> yarn_map(const nlohmann::json& meta);

struct YarnBreak {
  std::string yarn;
  double t = 0.0;              // break time (see above)
  int64_t element = 0;         // the element whose erosion broke it
  int64_t eroded = 0;          // eroded elements of this yarn in the whole log
  double first_erosion = 0.0;  // time of its first eroded element
};

// element id -> station key: elements of one yarn with the same key form one cross-section.
using StationMap = std::unordered_map<int64_t, int64_t>;

// One entry per broken yarn, in order of break time (ties: by name order as in the sequence).
// Events of elements in no yarn (bullet, membrane) are skipped. station_of: see above (a yarn
// element missing from a non-empty station_of is an error).
std::vector<YarnBreak> yarn_breaks(const std::vector<ErosionEvent>& events,
                                   const std::unordered_map<int64_t, std::string>& yarn_of,
                                   const StationMap& station_of = {});

// Yarns with eroded elements that are not cut through (name -> eroded elements), for reports.
std::map<std::string, int64_t> damaged_yarns(const std::vector<ErosionEvent>& events,
                                             const std::unordered_map<int64_t, std::string>& yarn_of,
                                             const StationMap& station_of);

// Stations from the geometry: elements of a yarn named Wp<i> (warp, along x) or Wf<i> (weft,
// along y) grouped by the along-yarn coordinate of their centroid; a new station starts where
// the next centroid is more than half an element length beyond the last. centroid: element id
// -> (x, y) of its centroid in the initial geometry; length: element id -> its extent along
// the yarn. A yarn name of another form is an error (its direction is not known).
StationMap stations_from_geometry(const std::unordered_map<int64_t, std::string>& yarn_of,
                                  const std::unordered_map<int64_t, std::array<double, 3>>& centroid_and_length);

// The input of stations_from_geometry from d3plot.h5's mesh: for every yarn element its
// centroid (x, y) and its extent along the yarn (x for Wp, y for Wf) in the initial coordinates
// x0 (3 per node); conn: 4 nodes per shell, ids: the shells' element ids.
std::unordered_map<int64_t, std::array<double, 3>> yarn_element_geometry(
    const std::unordered_map<int64_t, std::string>& yarn_of, const std::vector<double>& x0,
    const std::vector<int32_t>& conn, const std::vector<int64_t>& ids);

// One output state of the fabric at time t (shell arrays of d3plot.h5: alive, part, ids, conn;
// node arrays x and u, 3 per node): deflection is the largest -u_z over the nodes of live yarn
// elements; z_intact the lowest z over the nodes of live yarn elements whose yarn has not
// broken by t (broke_at: yarn -> break time), so a bullet is through once its top is below it.
struct FabricState {
  double deflection = 0.0;
  double z_intact = std::numeric_limits<double>::infinity();
};
FabricState fabric_state(double t, const std::vector<uint8_t>& alive, const std::vector<double>& x,
                         const std::vector<double>& u, const std::vector<int32_t>& conn,
                         const std::vector<int64_t>& part, const std::vector<int64_t>& ids,
                         const std::set<int64_t>& yarn_parts,
                         const std::unordered_map<int64_t, std::string>& yarn_of,
                         const std::map<std::string, double>& broke_at);

// Groups of simultaneous breaks (see above), each group sorted for printing.
std::vector<std::vector<YarnBreak>> group_breaks(const std::vector<YarnBreak>& breaks, double window);

// "Wp1, Wf1 -> Wf0 -> Wp0"; "" when nothing broke.
std::string sequence_string(const std::vector<YarnBreak>& breaks, double window);

// Sort key of a yarn name: (index, 0 warp / 1 weft) for Wp<i>/Wf<i>, names that are not of that
// form after those, by text.
bool yarn_name_less(const std::string& a, const std::string& b);

}  // namespace weft::post
