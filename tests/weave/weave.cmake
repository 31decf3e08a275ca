# Weaving simulation (db/weave): small quarter weaves through the real reader, plugins and solver.
weft_add_test(NAME test_weave LABEL weave SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_weave.cpp LIBS weft-weave)
# A stalled weave relaxation (4 elements per pitch) stops early naming the recipe entry.
weft_add_test(NAME test_weave_stall LABEL weave SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_weave_stall.cpp LIBS weft-weave)
# The recipe's [contact] ssthk: the SSTHK a layer is woven under (issue 11), about 1 s.
weft_add_test(NAME test_weave_ssthk LABEL weave SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_weave_ssthk.cpp LIBS weft-weave)
# A layer woven under SSTHK 0 starts at rest under its own contact (no initial penetration left
# by caps made before the removal moved the nodes; issue 11), about 1 s.
weft_add_test(NAME test_weave_rest LABEL weave SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_weave_rest.cpp LIBS weft-weave)
target_include_directories(test_weave_rest PRIVATE ${PROJECT_SOURCE_DIR}/tests/verification)
# The relaxed centre-line smoothness measure on hand-made centre lines (no weave), instant.
weft_add_test(NAME test_weave_centre_line LABEL weave SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_weave_centre_line.cpp LIBS weft-weave)
# A real 6 x 6 weave that zig-zags (u 0.4 at damping 2.6e6) is refused by weft-layers with no
# library row, stored at 7.8e6, written only with the named recipe option; a 4 x 4 run still
# settling at max_time is told the max_time it needs: 5 weaves, 9.5 s in all.
weft_add_test(NAME test_weave_zigzag LABEL weave SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_weave_zigzag.cpp
              LIBS weft-weave SQLite::SQLite3)
add_dependencies(test_weave_zigzag weft-layers)
