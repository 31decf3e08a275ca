# penalty_surface's warm candidate order (WARM 1: each node's last segment projected first)
# bitwise the same as the list order (WARM 0), on a randomly jittered bullet-on-layers deck.
weft_add_test(NAME test_contact_warm_order LABEL verification
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_contact_warm_order.cpp)
target_include_directories(test_contact_warm_order PRIVATE ${CMAKE_CURRENT_LIST_DIR}
  ${PROJECT_SOURCE_DIR}/bench)
