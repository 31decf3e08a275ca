weft_add_plugin(plastic_kinematic plastic_kinematic.cpp)
# sqrt without errno (correctly rounded either way, so the same bits): lets the compiler pack
# the square roots of solid_pack()'s lane loops.
target_compile_options(plastic_kinematic PRIVATE -fno-math-errno)
