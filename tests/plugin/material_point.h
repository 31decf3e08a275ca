// Single-point harness shared by the material plugin tests: the registry loaded once through the
// real loader from the build's plugin folder (so the tests exercise the .so exactly as the solver
// does), parameter resolution as the reader does it, and one integration point advanced by
// batches of n = 1.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "params/resolve.h"
#include "plugin/loader.h"
#include "weft/material.h"
#include "weft/registry.h"

namespace weft_test {

inline const weft::Registry& registry() {
  static const std::shared_ptr<weft::Registry> reg = weft::load_registry({WEFT_PLUGIN_BUILD_DIR});
  return *reg;
}

inline const weft::MaterialFactory& factory(const std::string& name) {
  const weft::MaterialFactory* f = registry().find_material(name);
  if (!f) throw std::runtime_error(name + ".so not loaded from " WEFT_PLUGIN_BUILD_DIR);
  return *f;
}

inline weft::Params given(std::initializer_list<std::pair<const char*, double>> fields) {
  weft::Params p;
  for (const auto& [k, v] : fields) p.set(k, v);
  return p;
}

/// Messages of resolve_params (defaults, ranges, then the plugin's check()).
inline std::vector<std::string> errors_for(const std::string& name, const weft::Params& g) {
  const auto& f = factory(name);
  std::vector<std::string> errors;
  weft::resolve_params(f.spec, g, f.check, errors);
  return errors;
}

inline bool any_contains(const std::vector<std::string>& msgs, const std::string& text) {
  for (const auto& m : msgs)
    if (m.find(text) != std::string::npos) return true;
  return false;
}

inline std::string joined(const std::vector<std::string>& msgs) {
  std::string s;
  for (const auto& m : msgs) s += "[" + m + "] ";
  return s;
}

inline std::shared_ptr<weft::Material> create(const std::string& name, const weft::Params& g) {
  const auto& f = factory(name);
  std::vector<std::string> errors;
  const weft::Params p = weft::resolve_params(f.spec, g, f.check, errors);
  if (!errors.empty()) throw std::runtime_error(name + ": " + joined(errors));
  return f.create(p);
}

using Voigt = std::array<double, 6>;

/// One integration point with its stress, history and alive flag, advanced by batches of n = 1.
struct Point {
  std::shared_ptr<weft::Material> mat;
  weft::StressMode mode = weft::StressMode::solid;
  Voigt sig{};
  std::vector<double> state;
  uint8_t alive = 1;
  double sound_speed = 0.0;
  Voigt last_deps{};  ///< the increment as the material left it (plane stress: with d eps_zz)
  const double* angle = nullptr;

  Point(std::shared_ptr<weft::Material> m, weft::StressMode md) : mat(std::move(m)), mode(md) {
    state.assign(static_cast<size_t>(mat->info().state_size), 0.0);
    mat->init_state(1, state.data());
  }
  weft::Status step(Voigt deps, double dt = 1e-6) {
    Voigt out{};
    weft::MaterialBatch b;
    b.n = 1;
    b.mode = mode;
    b.dt = dt;
    b.deps = deps.data();
    b.sig_old = sig.data();
    b.sig_new = out.data();
    b.state = state.data();
    b.sound_speed = &sound_speed;
    b.alive = &alive;
    b.material_angle = angle;
    const weft::Status s = mat->update(b);
    sig = out;
    last_deps = deps;
    return s;
  }
};

}  // namespace weft_test
