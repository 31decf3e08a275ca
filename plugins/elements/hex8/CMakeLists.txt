weft_add_plugin(hex8 hex8.cpp)
# sqrt without errno (correctly rounded either way, so the same bits): the scalar square roots
# of the per-element rest inline as one instruction instead of a test and a library call.
target_compile_options(hex8 PRIVATE -fno-math-errno)
