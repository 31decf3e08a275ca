#pragma once
/// The plugin ABI: one exported C symbol, `weft_plugin_entry`, returning a description of the
/// plugin and its register function. The loader refuses a plugin whose ABI version, struct
/// size or SDK tag differs from the core's (C++ objects cross the boundary, so the compiler,
/// standard library and language level must match exactly).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>

#include "weft/registry.h"

#define WEFT_ABI_VERSION 4u  // 2: Contact::save_state/restore_state (vtable); 3: ContactStep::initial;
                              // 4: Contact::initial_moves (vtable), weft::InitialMoves
#define WEFT_VERSION_STRING "0.1.0"
#define WEFT_STR2_(x) #x
#define WEFT_STR_(x) WEFT_STR2_(x)
#if defined(__GLIBCXX__)
#define WEFT_STDLIB_TAG "libstdc++" WEFT_STR_(__GLIBCXX__)
#elif defined(_LIBCPP_VERSION)
#define WEFT_STDLIB_TAG "libc++" WEFT_STR_(_LIBCPP_VERSION)
#else
#define WEFT_STDLIB_TAG "unknown-stdlib"
#endif
/// Core version + compiler + standard library + language level, compared byte for byte.
#define WEFT_SDK_TAG \
  "weft-" WEFT_VERSION_STRING "/" __VERSION__ "/" WEFT_STDLIB_TAG "/c++" WEFT_STR_(__cplusplus)

extern "C" {
/// Version 1 of the plugin description. Never change it; add weft_plugin_v2 instead.
struct weft_plugin_v1 {
  uint32_t abi_version;  ///< WEFT_ABI_VERSION the plugin was built with
  uint32_t struct_size;  ///< sizeof(weft_plugin_v1) in the plugin
  const char* sdk_tag;   ///< WEFT_SDK_TAG the plugin was built with
  const char* name;      ///< plugin name (== folder == .so name)
  const char* version;   ///< plugin's own version
  /// Adds the plugin's factories to `registry` (a weft::Registry*). Returns 0 on success;
  /// otherwise writes a reason into err (at most len bytes, NUL-terminated). Never throws.
  int (*register_all)(void* registry, char* err, size_t len);
};
typedef const weft_plugin_v1* (*weft_plugin_entry_fn)();
}

#define WEFT_EXPORT extern "C" __attribute__((visibility("default")))

/// Defines the entry point of a plugin; the block that follows receives `weft::Registry& REG`:
///   WEFT_PLUGIN("elastic", "1.0.0", reg) { reg.material<Elastic>("elastic"); }
#define WEFT_PLUGIN(NAME, VERSION, REG)                                                  \
  static void weft_register_body_(::weft::Registry& REG);                                \
  static int weft_register_c_(void* r, char* err, size_t len) {                          \
    try {                                                                                \
      weft_register_body_(*static_cast<::weft::Registry*>(r));                           \
      return 0;                                                                          \
    } catch (const std::exception& e) {                                                  \
      std::snprintf(err, len, "%s", e.what());                                           \
    } catch (...) {                                                                      \
      std::snprintf(err, len, "unknown exception during registration");                 \
    }                                                                                    \
    return 1;                                                                            \
  }                                                                                      \
  WEFT_EXPORT const weft_plugin_v1* weft_plugin_entry() {                                \
    static const weft_plugin_v1 desc{WEFT_ABI_VERSION, sizeof(weft_plugin_v1),           \
                                     WEFT_SDK_TAG, NAME, VERSION, &weft_register_c_};    \
    return &desc;                                                                        \
  }                                                                                      \
  static void weft_register_body_(::weft::Registry& REG)
