# Manual (disabled) count of penalty_surface's searches on the bench's bullet decks.
weft_add_test(NAME test_contact_margin_searches LABEL verification
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_contact_margin_searches.cpp)
target_include_directories(test_contact_margin_searches PRIVATE ${CMAKE_CURRENT_LIST_DIR}
  ${PROJECT_SOURCE_DIR}/bench)
