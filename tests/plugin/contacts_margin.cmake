# The capture margin from the reference geometry: a distorted element does not shrink it, and
# the lazy search misses no contact.
weft_add_test(NAME test_contacts_margin LABEL plugin SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_penalty_surface_margin.cpp)
