#pragma once
/// The material contract: a material law updates a whole batch of integration points at once.
/// Strain increment + old stress + state in, new stress + sound speed + erosion flag out.
/// No allocation, no I/O, no exceptions inside update().
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "weft/eos.h"
#include "weft/params.h"
#include "weft/status.h"

namespace weft {

/// How the element integrates stress, which decides what the material must enforce.
enum class StressMode : int32_t {
  solid = 0,         ///< full 3-D stress; all six strain components are given
  plane_stress = 1,  ///< membrane/shell: sigma_zz = 0; the material writes the thickness strain
                     ///< increment it needs into deps[2] of each point (in/out)
};

/// Batch of n integration points of one element group. All arrays are owned by the core and
/// live for the duration of the call. Voigt order is LS-DYNA's: xx yy zz xy yz zx.
struct MaterialBatch {
  int32_t n = 0;             ///< number of points
  StressMode mode = StressMode::solid;
  double dt = 0.0;           ///< time step of this increment [time]
  /// Strain increment, Voigt, engineering shear (gamma = 2 eps), in the element's corotational
  /// frame, [n*6]. In plane_stress mode deps[6i+2] is output (thickness strain increment).
  double* deps = nullptr;
  const double* sig_old = nullptr;  ///< stress at the start of the step [n*6], corotational frame
  double* sig_new = nullptr;        ///< stress at the end of the step [n*6] (out)
  double* state = nullptr;          ///< material history [n*state_size] (in/out, updated in place)
  double* sound_speed = nullptr;    ///< wave speed for the stable step [n] (out) [length/time]
  uint8_t* alive = nullptr;         ///< 1 alive, set to 0 to erode the point's element (in/out)
  /// Angle [rad] from the element's local x axis to the material a-axis, one per point, or
  /// nullptr (isotropic use / solids). Shells keep it fixed in their corotational frame.
  const double* material_angle = nullptr;
  int32_t bad_index = -1;           ///< out: first point that made update() return != ok
};

/// Why a point was eroded. A material that erodes writes the code (as a double) into the history
/// variable MaterialInfo::erosion_cause_index when it sets alive = 0, so that whoever reports an
/// erosion (the solver's event log) can name the criterion. Codes are stable: append only.
enum class ErosionCause : int32_t {
  none = 0,
  unspecified = 1,         ///< the material eroded the point without saying why
  plastic_strain = 2,      ///< effective plastic strain reached FS / FAIL
  damage = 3,              ///< damage (e.g. Johnson-Cook D) reached 1
  max_pressure = 4,        ///< *MAT_ADD_EROSION MXPRES
  min_pressure = 5,        ///< *MAT_ADD_EROSION MNPRES
  max_principal_strain = 6,///< *MAT_ADD_EROSION MXEPS
  min_principal_strain = 7,///< *MAT_ADD_EROSION MNEPS
  effective_strain = 8,    ///< *MAT_ADD_EROSION EFFEPS
  volumetric_strain = 9,   ///< *MAT_ADD_EROSION VOLEPS
  max_principal_stress = 10,///< *MAT_ADD_EROSION SIGP1
  von_mises_stress = 11,   ///< *MAT_ADD_EROSION SIGVM
  shear_strain = 12,       ///< *MAT_ADD_EROSION EPSSH
  relative_volume = 13,    ///< *MAT_NULL TEROD / CEROD
  spall = 14,              ///< pressure cutoff / spall criterion of the material
  several = 15,            ///< *MAT_ADD_EROSION NCS > 1: several criteria at once
};

inline const char* to_string(ErosionCause c) {
  switch (c) {
    case ErosionCause::none: return "none";
    case ErosionCause::unspecified: return "material failure";
    case ErosionCause::plastic_strain: return "effective plastic strain";
    case ErosionCause::damage: return "damage";
    case ErosionCause::max_pressure: return "MXPRES (maximum pressure)";
    case ErosionCause::min_pressure: return "MNPRES (minimum pressure)";
    case ErosionCause::max_principal_strain: return "MXEPS (maximum principal strain)";
    case ErosionCause::min_principal_strain: return "MNEPS (minimum principal strain)";
    case ErosionCause::effective_strain: return "EFFEPS (effective strain)";
    case ErosionCause::volumetric_strain: return "VOLEPS (volumetric strain)";
    case ErosionCause::max_principal_stress: return "SIGP1 (maximum principal stress)";
    case ErosionCause::von_mises_stress: return "SIGVM (von Mises stress)";
    case ErosionCause::shear_strain: return "EPSSH (shear strain)";
    case ErosionCause::relative_volume: return "relative volume (TEROD/CEROD)";
    case ErosionCause::spall: return "spall";
    case ErosionCause::several: return "several criteria (NCS)";
  }
  return "unknown";
}

/// A *DEFINE_CURVE as a material sees it: the points with SFA/SFO/OFFA/OFFO already applied,
/// abscissae strictly increasing. What happens outside the points is the material's choice
/// (and its describe/summary says which).
struct CurveData {
  int64_t id = 0;
  std::vector<std::pair<double, double>> points;
};

/// A *DEFINE_TABLE as a material sees it: one curve per value (VALUE with SFA/OFFA applied),
/// values strictly increasing. For MAT_024's LCSS the values are strain rates (or their natural
/// logarithms when the first value is negative, as LS-DYNA reads them).
struct TableData {
  int64_t id = 0;
  std::vector<double> values;
  std::vector<CurveData> curves;
};

/// What a material may need beyond its own card, handed to it at creation by the core.
struct MaterialContext {
  /// The part's equation of state (*PART EOSID), or nullptr. Owned by the core; outlives the
  /// material. Only given to materials whose MaterialKeyword::eos is not `none`.
  const Eos* eos = nullptr;
  /// Curve by id, or nullptr when the deck has none with that id. The core checks the fields of
  /// MaterialKeyword::curve_fields before creating the material, so a material may treat a
  /// nullptr for such a field as a programming error.
  std::function<const CurveData*(int64_t)> curve;
  /// Table by id (a curve field may name a *DEFINE_TABLE instead of a curve), or nullptr.
  std::function<const TableData*(int64_t)> table;
};

/// What the core and elements may ask a material about itself (for mass, hourglass control,
/// contact stiffness and the first time step).
struct MaterialInfo {
  double density = 0.0;       ///< mass density RO [mass/length^3]
  double youngs = 0.0;        ///< representative (largest) Young's modulus [stress]
  double poisson = 0.0;       ///< representative Poisson's ratio
  double bulk = 0.0;          ///< bulk modulus [stress]
  double shear = 0.0;         ///< shear modulus [stress]
  int32_t state_size = 0;     ///< doubles of history per point
  int32_t eps_p_index = -1;   ///< index of effective plastic strain in the state, -1 if none
  std::vector<std::string> state_names;  ///< one name per history variable, for output and docs
  /// Index of the history variable holding the ErosionCause of an eroded point, -1 if none.
  int32_t erosion_cause_index = -1;
  /// Material axes (orthotropic laws): aopt -1 = isotropic (no axes); 0 = a-axis along the
  /// element's edge 1-2 rotated by the element's BETA; 2 = global vector a_vector projected
  /// onto the shell plane. The shell element turns this into material_angle at init.
  int32_t aopt = -1;
  double a_vector[3] = {1.0, 0.0, 0.0};
  /// Why this law erodes a point (set alive = 0), as the erosion log (erosion.csv) reports it,
  /// e.g. "axial_strain >= EPSF 0.04". Empty: the law does not erode (an erosion by a law
  /// that left it empty is logged as "criterion not declared by the plugin").
  std::string failure_criterion;
  /// Index in the state of the variable the criterion is on (logged with its value at the
  /// erosion), -1 if none.
  int32_t failure_state_index = -1;
  /// A rigid material (*MAT_RIGID): the core moves the elements of its parts as one rigid body
  /// (core/src/model/rigid_body.h) and never calls update() or the element kernels for them
  /// (no stress, no stable step). density gives the body its mass; youngs/poisson/bulk only
  /// the penalty stiffness of contacts with the body.
  bool rigid = false;
};

/// A material law instance (one per *MAT card). Created by the factory from validated params.
class Material {
 public:
  virtual ~Material() = default;
  virtual MaterialInfo info() const = 0;
  /// Initialise the history of n points (called once before the first cycle).
  virtual void init_state(int32_t n, double* state) const {
    const int32_t s = info().state_size;
    for (int32_t i = 0; i < n * s; ++i) state[i] = 0.0;
  }
  /// Update the whole batch. Returns ok, or failed with b.bad_index set.
  virtual Status update(MaterialBatch& b) const = 0;
  /// Which stress modes this law supports (orthotropic membrane laws refuse solids).
  virtual bool supports(StressMode m) const { (void)m; return true; }
};

}  // namespace weft
