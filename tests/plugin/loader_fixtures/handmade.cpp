// Hand-written entry points with a wrong ABI version, a foreign SDK tag or a missing symbol,
// selected by FIXTURE_KIND at compile time. The foreign-tag one carries the current ABI version
// (WEFT_ABI_VERSION), so that the tag is what the loader refuses.
#include <cstddef>
#include <cstdint>

extern "C" {
struct weft_plugin_v1 {
  uint32_t abi_version, struct_size;
  const char *sdk_tag, *name, *version;
  int (*register_all)(void*, char*, size_t);
};
static int noop(void*, char*, size_t) { return 0; }
#if FIXTURE_KIND == 1
__attribute__((visibility("default"))) const weft_plugin_v1* weft_plugin_entry() {
  static const weft_plugin_v1 d{99u, sizeof(weft_plugin_v1), "whatever", "abi99", "1", &noop};
  return &d;
}
#elif FIXTURE_KIND == 2
__attribute__((visibility("default"))) const weft_plugin_v1* weft_plugin_entry() {
  static const weft_plugin_v1 d{3u, sizeof(weft_plugin_v1), "weft-0.0.0/othercc/otherlib/c++17",
                                "badtag", "1", &noop};
  return &d;
}
#else
__attribute__((visibility("default"))) int not_a_weft_plugin() { return 42; }
#endif
}
