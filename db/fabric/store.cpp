#include "store.h"

#include <cstdio>
#include <regex>

namespace weft::fabric {

void store_membrane_constants(weft::db::LayerStore& store, const std::string& name, const MembraneRatios& r,
                              const nlohmann::json& how) {
  if (r.crimp > 0)
    throw WaveError("layer " + name + ": the recipe cannot hold the de-crimping membrane (crimp > 0); not stored");
  weft::db::Layer l = store.get(name);
  const LayerInput in{name, "", l.report, l.recipe};
  const MembraneConstants m = membrane_constants(in, r);
  int n = 0;
  for (auto& mat : l.model.materials)
    if (mat.keyword == "*MAT_ORTHOTROPIC_ELASTIC" || mat.keyword == "*MAT_002") {
      mat.fields.set("RO", m.rho);
      mat.fields.set("EA", m.E);
      mat.fields.set("EB", m.E);
      mat.fields.set("GAB", m.G);
      ++n;
    }
  if (n != 1) throw WaveError("layer " + name + ": expected one membrane material, found " + std::to_string(n));
  auto set_key = [&](const std::string& key, double v) {
    const std::regex re("(^|\\n)(" + key + "\\s*=\\s*)[^\\n#]*");
    char b[64];
    // Full precision: a layer rebuilt from its stored recipe must get the stored card back
    // (at 6 digits the calibrated best failed 0.7 us later).
    std::snprintf(b, sizeof b, "%.17g", v);
    std::smatch mm;
    if (!std::regex_search(l.recipe, mm, re))
      throw WaveError("layer " + name + ": the recipe has no '" + key + "' line to update (add it to [membrane])");
    l.recipe = mm.prefix().str() + mm[1].str() + mm[2].str() + b + mm.suffix().str();
  };
  set_key("density_ratio", r.density);
  set_key("modulus_ratio", r.modulus);
  set_key("shear_ratio", r.shear);
  l.report["membrane"]["density"] = m.rho;
  l.report["membrane"]["E"] = m.E;
  l.report["membrane"]["G"] = m.G;
  l.report["membrane_calibration"] = how;
  store.put_layer(l, true);
}

}  // namespace weft::fabric
