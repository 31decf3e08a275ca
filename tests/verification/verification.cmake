weft_add_test(NAME test_verification LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_waves.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_solver.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_contact.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_tie.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_contact_cases.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_energy_balance.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_contact_birth_death.cpp)
weft_add_test(NAME test_critical_step LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_critical_step.cpp)
weft_add_test(NAME test_free_flight LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_free_flight.cpp LIBS weft-meshgen)
# Run state (time/run_state.h): take, restore, continue bitwise; refusals.
weft_add_test(NAME test_run_state LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_run_state.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_run_state_rotations.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_run_state_segment_contact.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_run_state_eroding.cpp)
# The energy check's warning and growth on whole runs, *WEFT_ENERGY_CHECK, restart of the check.
weft_add_test(NAME test_energy_warning LABEL verification SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_energy_warning.cpp)
# shell_bt (Belytschko-Tsay bending shell) against Kirchhoff/Mindlin/Timoshenko closed forms.
weft_add_test(NAME test_shell_bt LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_shell_bt.cpp)
# Rigid bodies (*MAT_RIGID, *PART_INERTIA, nodal rigid bodies, extra nodes) against closed forms.
weft_add_test(NAME test_rigid_body LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_rigid_body.cpp)
# *BOUNDARY_PRESCRIBED_MOTION_RIGID rotations (DOF 5-7) against closed forms.
weft_add_test(NAME test_rigid_rotation LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_rigid_rotation.cpp)
# *BOUNDARY_PRESCRIBED_MOTION_RIGID along / about a *DEFINE_VECTOR (DOF 4, 8) against closed forms.
weft_add_test(NAME test_rigid_vector_motion LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_rigid_vector_motion.cpp)
# Boundary conditions that cannot act as written (time/boundary_checks.h): refused naming the cards.
weft_add_test(NAME test_boundary_checks LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_boundary_checks.cpp)
# Loads, lumped masses, geometric rigid walls, generated sets, ICID (core/src/io/keywords_loads,
# core/src/time/applied_loads) against closed forms.
weft_add_test(NAME test_loads LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_loads.cpp)
# Shell thickness: *CONTROL_SHELL ISTUPD, section T1 = 0 with *ELEMENT_SHELL_THICKNESS.
weft_add_test(NAME test_shell_thickness LABEL verification SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/test_shell_thickness.cpp)
