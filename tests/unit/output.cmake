weft_add_test(NAME test_output LABEL unit SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_output.cpp)
weft_add_test(NAME test_output_lock LABEL unit SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_output_lock.cpp)
# elout/sleout/nodout (_ID) through `weft run`, read back against closed forms.
weft_add_test(NAME test_output_histories LABEL unit SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_output_histories.cpp)
add_dependencies(test_output_histories weft)
