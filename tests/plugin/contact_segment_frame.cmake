# penalty_surface's per-cycle frame-box distance bound (segment_frame.h), header only.
weft_add_test(NAME test_contact_segment_frame LABEL plugin
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_contact_segment_frame.cpp)
target_include_directories(test_contact_segment_frame PRIVATE
  ${PROJECT_SOURCE_DIR}/plugins/contacts/penalty_surface)
