# IGNORE 0 at t = 0: a penalty contact's initially penetrating slave nodes are moved onto the
# surface before the first cycle (with the reference geometry), listed; held nodes are not.
weft_add_test(NAME test_contact_initial_move LABEL verification
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_contact_initial_move.cpp)
