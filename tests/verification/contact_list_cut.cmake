# penalty_surface's full-search list cut by distance bound (CUT 1) bitwise the same as the cut
# by projected distance (CUT 0), on the bullet-on-layers deck, co-located and jittered.
weft_add_test(NAME test_contact_list_cut LABEL verification
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_contact_list_cut.cpp)
target_include_directories(test_contact_list_cut PRIVATE ${CMAKE_CURRENT_LIST_DIR}
  ${PROJECT_SOURCE_DIR}/bench)
