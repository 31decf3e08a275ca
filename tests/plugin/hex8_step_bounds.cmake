# hex8's cheap bounds of the stable step (ElementBlock::step_min_only): lower <= exact <= upper
# on random, distorted and nearly flat elements, and the block minimum bitwise that of all-exact
# steps; the real .so through the real loader.
weft_add_test(NAME test_hex8_step_bounds LABEL plugin
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_hex8_step_bounds.cpp)
