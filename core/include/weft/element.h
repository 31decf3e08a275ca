#pragma once
/// The element contract: an element plugin is a kernel over blocks of elements of one group
/// (one element type + one material + one section). It gathers nodal x/v, computes the strain
/// increment, calls the material batch, scatters B^T.sigma into per-element nodal forces and
/// writes each element's stable step. The core assembles the per-element forces (race-free).
#include <cstdint>
#include <string>
#include <vector>

#include "weft/material.h"
#include "weft/params.h"
#include "weft/status.h"

namespace weft {

/// Settings an element group is created with. Section and hourglass values carry LS-DYNA field
/// names: section "ELFORM" "SHRF" "NIP" "T1".."T4" (shells), hourglass "IHQ" "QM" "Q1" "Q2"
/// "IBQ" "QB" "QW" (defaults already applied by the core).
struct ElementConfig {
  Params section;
  Params hourglass;
  MaterialInfo material;
};

/// What an element type is, for the core (layout of its arrays) and for users (docs).
struct ElementTraits {
  std::string section_keyword;     ///< "*SECTION_SHELL" or "*SECTION_SOLID"
  std::vector<int32_t> elforms;    ///< ELFORM values this plugin accepts
  int32_t nodes_per_element = 0;   ///< 4 (quad/degenerate tri shell) or 8 (hexahedron)
  int32_t state_size = 0;          ///< doubles of element-owned state per element
  int32_t scratch_size = 0;        ///< doubles of scratch per element the kernel may use
  bool is_shell = false;           ///< true: stress is stored in the element's local frame
  std::vector<std::string> state_names;
  /// true: the element uses nodal rotations (bending shells). The core then gives its nodes
  /// three rotational dofs: angular velocities in NodalView::w, the element's nodal moments in
  /// ElementBlock::moment and its lumped rotary inertia in ElementInitBlock::nodal_inertia.
  bool rotational_dofs = false;
};

/// Plain views of the nodal arrays (interleaved xyz, 0-based node indices).
struct NodalView {
  int32_t n_nodes = 0;
  const double* x = nullptr;   ///< current coordinates x^n [3*n_nodes] [length]
  const double* v = nullptr;   ///< velocities v^{n-1/2} [3*n_nodes] [length/time]
  const double* x0 = nullptr;  ///< reference coordinates [3*n_nodes]
  /// angular velocities omega^{n-1/2}, global frame [3*n_nodes] [1/time]; nullptr when no
  /// element of the model has rotational dofs (ElementTraits::rotational_dofs).
  const double* w = nullptr;
};

/// One block of n elements of a group. Arrays are slices owned by the core, valid for the call.
struct ElementBlock {
  int32_t n = 0;
  const int32_t* conn = nullptr;     ///< [n*nodes_per_element] node indices
  NodalView nodes;
  double dt = 0.0;                   ///< step that v^{n-1/2} spans (dt^{n-1/2}) [time]
  /// out: internal force f_int of each element node, global frame [n*npe*3] [force]; the core
  /// subtracts the assembled sum from the external force.
  double* force = nullptr;
  double* stress = nullptr;          ///< [n*6] shell: local frame; solid: global frame [stress]
  double* mat_state = nullptr;       ///< [n*material state_size]
  double* elem_state = nullptr;      ///< [n*traits.state_size]
  uint8_t* alive = nullptr;          ///< [n] 0 = eroded: the kernel writes zero force for it
  double* stable_dt = nullptr;       ///< out [n]: element stable step (no TSSFAC) [time]
  double* internal_energy = nullptr; ///< in/out [n]: accumulated internal energy [energy]
  double* hourglass_energy = nullptr;///< in/out [n]: accumulated hourglass energy [energy]
  double* scratch = nullptr;         ///< [n*traits.scratch_size]
  /// [n] mass scale factors >= 1 applied by mass scaling (density multiplier), read-only.
  const double* mass_scale = nullptr;
  const Material* material = nullptr;
  /// out (rotational_dofs elements only): internal moment of each element node, global frame
  /// [n*npe*3] [force*length], assembled and subtracted like force; nullptr for others.
  double* moment = nullptr;
  /// out: block-local index of the element behind a !ok status. A kernel that returns
  /// Status::inverted must do so before it changes any persistent array of the block (stress,
  /// mat_state, elem_state, energies): the core may then delete that element (*CONTROL_SOLID
  /// PSFAIL) and call the kernel again on the same block.
  int32_t bad_index = -1;
  /// in: true when the core reads this call's stable_dt only through minima (the cycle's step,
  /// its controlling element, per-part minima): no DT2MS mass scaling and no ERODE on the
  /// step. A kernel may then write, for an element that provably cannot set the block's
  /// minimum, a lower bound of its step instead of the step, as long as that bound, times
  /// sqrt(mass_scale), is strictly above the block's smallest such scaled step (so the
  /// minimum, the element that attains it and every tie are exactly those of all-exact
  /// steps). false (the default, and wherever single steps matter): every live element's
  /// exact step.
  bool step_min_only = false;
};

/// Data for the one-time initialisation of a block.
struct ElementInitBlock {
  int32_t n = 0;
  const int32_t* conn = nullptr;
  const double* x0 = nullptr;          ///< reference coordinates [3*n_nodes]
  /// [n*4] nodal thicknesses from *ELEMENT_SHELL_THICKNESS, 0 where the section's T1..T4 apply.
  const double* thickness = nullptr;
  /// [n] material angle BETA [deg] from *ELEMENT_SHELL_THICKNESS (added to the AOPT axis), or
  /// nullptr (0 for all).
  const double* beta = nullptr;
  /// [n*6] initial stress in the global frame (from *INITIAL_STRESS_SHELL/_SOLID) or nullptr;
  /// the element converts it into its own stress frame.
  const double* initial_stress = nullptr;
  double* stress = nullptr;            ///< out [n*6]
  double* elem_state = nullptr;        ///< out [n*state_size]
  double* nodal_mass = nullptr;        ///< out [n*npe]: lumped mass given to each element node
  /// out [n*npe] (rotational_dofs elements only): lumped rotary inertia of each element node,
  /// the same about all three axes [mass*length^2]; nullptr for others.
  double* nodal_inertia = nullptr;
  double* stable_dt = nullptr;         ///< out [n]: initial stable step
  const Material* material = nullptr;
  int32_t bad_index = -1;
};

/// An element type instance for one group.
class Element {
 public:
  virtual ~Element() = default;
  virtual ElementTraits traits() const = 0;
  /// One line saying what runs, e.g. "ELFORM 1 read: 1-point corotational membrane, NIP=1".
  virtual std::string describe() const = 0;
  virtual Status init(ElementInitBlock& b) const = 0;
  /// Internal forces, stress update, stable step and energies of one block at x^n.
  virtual Status internal_forces(ElementBlock& b) const = 0;
  /// Stress in the global frame [n*6] for output (shells rotate from their local frame).
  virtual void global_stress(const ElementBlock& b, double* out) const = 0;
  /// Current thickness [n] for output; solids write 0.
  virtual void thickness(const ElementBlock& b, double* out) const = 0;
};

}  // namespace weft
