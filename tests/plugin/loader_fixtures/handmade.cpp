// Hand-written entry points with a wrong ABI version, a foreign SDK tag or a missing symbol,
// selected by FIXTURE_KIND at compile time. The foreign-tag one carries the current ABI version
// (WEFT_ABI_VERSION), so that the tag is what the loader refuses.
#include <cstddef>
#include <cstdint>

#include "weft/plugin.h"  // WEFT_ABI_VERSION only: the foreign-tag fixture must follow each bump

extern "C" {
// The entry's layout written out by hand (weft_plugin_v1's), under its own name.
struct handmade_v1 {
  uint32_t abi_version, struct_size;
  const char *sdk_tag, *name, *version;
  int (*register_all)(void*, char*, size_t);
};
[[maybe_unused]] static int noop(void*, char*, size_t) { return 0; }
#if FIXTURE_KIND == 1
__attribute__((visibility("default"))) const handmade_v1* weft_plugin_entry() {
  static const handmade_v1 d{99u, sizeof(handmade_v1), "whatever", "abi99", "1", &noop};
  return &d;
}
#elif FIXTURE_KIND == 2
__attribute__((visibility("default"))) const handmade_v1* weft_plugin_entry() {
  static const handmade_v1 d{WEFT_ABI_VERSION, sizeof(handmade_v1), "weft-0.0.0/othercc/otherlib/c++17",
                                "badtag", "1", &noop};
  return &d;
}
#else
__attribute__((visibility("default"))) int not_a_weft_plugin() { return 42; }
#endif
}
