weft_add_test(NAME test_step_min LABEL unit SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_step_min.cpp)
