# A penalty contact that starts penetrated warns once at t = 0 (LS-DYNA's IGNORE 0 moves the
# nodes; weft pushes them out), with count and deepest node; the run is unchanged by the check.
weft_add_test(NAME test_contact_initial_penetration LABEL verification
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_contact_initial_penetration.cpp)
