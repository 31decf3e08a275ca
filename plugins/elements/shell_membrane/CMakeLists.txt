weft_add_plugin(shell_membrane shell_membrane.cpp)
# sqrt without errno (its arguments here are sums of squares): lets the lane packs
# (membrane_pack.h) use the SIMD square root, which rounds as the scalar one does; -Wno-psabi:
# the packs are 4-lane GCC vectors in inline functions only (no ABI crosses the plugin).
target_compile_options(shell_membrane PRIVATE -fno-math-errno -Wno-psabi)
