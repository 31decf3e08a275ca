# A penalty contact still penetrated at its first force (nodes held by a constraint, which IGNORE 0
# does not move; the penalty pushes them out) warns once at t = 0, with count and deepest node;
# the run is unchanged by the check.
weft_add_test(NAME test_contact_initial_penetration LABEL verification
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_contact_initial_penetration.cpp)
