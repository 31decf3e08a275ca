# penalty_surface's geometry (closest point on a segment), header only: tested directly.
weft_add_test(NAME test_contact_geometry LABEL plugin
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_contact_geometry.cpp)
target_include_directories(test_contact_geometry PRIVATE
  ${PROJECT_SOURCE_DIR}/plugins/contacts/penalty_surface)
