#pragma once
// A woven-layer recipe (TOML): what weave() needs to weave one fabric layer the study's way
// (PHYSICS.md section 1, study section 2.2-2.3) and to assemble it with its membrane far field.
// Units are SI (kg, m, s, N, Pa), as in every example deck of weft. Every entry has a default
// from the study; unknown or inconsistent entries are errors naming the entry and its line.
#include <stdexcept>
#include <string>
#include <vector>

namespace weft::weave {

// All problems of a recipe at once, one per line: "name:line: [table] key: what is wrong".
class RecipeError : public std::runtime_error {
 public:
  explicit RecipeError(const std::vector<std::string>& problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

enum class Symmetry { quarter, half, full };
enum class StripThickness { area, centre };
enum class FailureLaw { yarn_elastic_brittle, plastic_kinematic };

struct Recipe {
  std::string name;  // [layer] name; "" = the recipe name given to weave()

  // [weave]
  Symmetry symmetry = Symmetry::quarter;  // quarter: x >= 0, y >= 0; half: x >= 0; full: none
  int yarns = 10;            // yarns each way in the modelled region (quarter: yarn 0 is cut in half)
  double pitch = 1.0e-3;     // yarn spacing, both directions [m]
  int elements_per_pitch = 8;  // along a yarn (even: a node at every crossing centre and midway)
  int strips = 4;              // shell strips across a yarn (even: the half yarn on a plane has strips/2)
  StripThickness strip_thickness = StripThickness::area;

  // [yarn] Twaron CT709 (study Table 3, section 2.2)
  double width = 0.952e-3, height = 0.15e-3;  // lens chord b and height h [m]
  double density = 1440.0;                    // [kg/m^3] (Table 3 says 1400: set it here)
  double youngs_modulus = 90e9, poisson = 0.3;
  FailureLaw failure_law = FailureLaw::yarn_elastic_brittle;
  double failure_strain = 0.04;         // EPSF of the brittle law; SIGY = E x this for MAT_003
  double compressive_failure_strain = 0.0;  // EPSC of the brittle law (0: none)
  double plastic_fs = 0.04;             // MAT_003 FS (effective plastic strain at erosion)

  // [contact] yarn-yarn single surface
  double sfs = 0.1;        // penalty scale SFSA = SFSB (study: 0.01-1)
  double friction = 0.2;   // static = dynamic yarn-yarn coefficient (study section 4.3: FSs 0.2)
  double vdc = 0.0;        // viscous contact damping [% critical] written into the layer
  // *CONTROL_CONTACT SSTHK the layer is woven under and made for (ssthk = 0 | 1): 0, LS-DYNA's
  // default, limits a single surface contact's shell thickness to 0.4 x the element's shortest
  // edge (the 0.15 mm strips on 0.125 mm edges contact at 0.05 mm); 1 takes the actual
  // thickness. The default is what an LS-DYNA analyst expects (the study wove in LS-DYNA);
  // layers stored before the key existed were woven under 1 and read as 1 (weaver.h,
  // woven_ssthk).
  int ssthk = 0;

  // [membrane] orthotropic far field tied to the patch edge (study section 2.3)
  double extent = 0.1;          // half-size of the whole layer [m] (quarter: 0..extent)
  double first_size = 0.0;      // membrane element size at the patch edge [m]; 0: one pitch
  double grading = 1.1;         // growth ratio of the membrane element size outwards (>= 1)
  double density_ratio = 0.8;   // areal density membrane / woven patch
  double modulus_ratio = 0.3;   // E membrane / E yarn
  double shear_ratio = 0.0042;  // G / E of the membrane
  double membrane_poisson = 0.0;  // PRBA
  double membrane_thickness = 0.0;  // [m]; 0: the relaxed layer thickness

  // [layer]
  double nofail_ring = 1.0;       // pitches from the patch edge where yarn never fails (role yarn_nofail)
  double residual_fraction = 0.0;  // share of the relaxed stress kept in the layer (0..1)
  double nominal_areal_density = 0.2;  // [kg/m^2] the fabric's (Twaron CT709 about 200 g/m^2)

  // [relax] the weaving run
  double tolerance = 1e-4;     // stop when kinetic < tolerance x internal energy
  double damping = 0.0;        // *DAMPING_GLOBAL VALDMP [1/s]; 0: automatic (see weaver.cpp)
  double lift_time = 0.0;      // duration of the lift (prescribed z) phase [s]; 0: automatic
  double max_time = 0.0;       // give up relaxing after this [s]; 0: automatic
  double clearance = 1.15;     // lift amplitude over the one that just clears every node
  double initial_undulation = 0.0;  // stress-free undulation / lift amplitude (0: straight yarns)
  double tssfac = 0.9;
  double contact_damping = 20.0;  // VDC [% critical] during the weave
  // Write the layer even when its relaxed yarn centre lines zig-zag node to node (centre_line.h:
  // the weave refuses such a layer otherwise). Off by default; a layer woven with it says so in
  // its stored recipe (this key) and in its report ("centre_line": "accepted").
  bool accept_centre_line_zigzag = false;

  std::string text;  // the recipe as given
};

// Parses and checks a recipe; `name` is used in messages (a file name).
Recipe parse_recipe(const std::string& toml_text, const std::string& name);

// The lens (two circular segments of chord b and total height h): thickness at lateral
// offset u from the centre line (0 beyond |u| = b/2).
double lens_thickness(double b, double h, double u);
// Mean thickness of the lens over [u0, u1] (the strip of equal area).
double lens_mean_thickness(double b, double h, double u0, double u1);
// Area of the lens cross-section.
double lens_area(double b, double h);

}  // namespace weft::weave
