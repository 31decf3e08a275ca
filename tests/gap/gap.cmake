# weft-gap: campaign reading, extractors, run cache and resumption, diagnosis on the analytic
# stand-in (all fast; the solver runs use tiny decks).
foreach(t campaign extract extract_fabric crater cache failure convergence diagnose screening stepwise selftest selftest_draw report design profile ties)
  weft_add_test(NAME test_gap_${t} LABEL gap SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_gap_${t}.cpp
                LIBS weft-gap-lib)
endforeach()
add_dependencies(test_gap_cache weft weft-gap)
add_dependencies(test_gap_failure weft)
# The 1/10 Taylor bar against the full one (four coarse weft runs, a few seconds).
weft_add_test(NAME test_gap_scaled LABEL gap SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_gap_scaled.cpp
              LIBS weft-gap-lib)
add_dependencies(test_gap_scaled weft)
# The solver self-test on the coarse Taylor bar: long (a diagnosis per draw).
weft_add_test(NAME test_gap_selftest_long LABEL long
              SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_gap_selftest_long.cpp LIBS weft-gap-lib)
add_dependencies(test_gap_selftest_long weft)
# mpirun -n 2 against the serial run: only where weft-gap is built with MPI.
get_property(_gap_mpi GLOBAL PROPERTY WEFT_GAP_MPI)
get_property(_gap_mpiexec GLOBAL PROPERTY WEFT_GAP_MPIEXEC)
if(_gap_mpi AND _gap_mpiexec)
  weft_add_test(NAME test_gap_mpi LABEL gap SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_gap_mpi.cpp
                LIBS weft-gap-lib)
  target_compile_definitions(test_gap_mpi PRIVATE WEFT_GAP_MPIEXEC="${_gap_mpiexec}")
  add_dependencies(test_gap_mpi weft weft-gap)
endif()
# examples/lead_plate_gap (the study's Table 1 against the coarse lead plate): the campaign file,
# its measured CSV and extractor options check (fast, default suite); the diagnosis itself (about
# 40 coarse weft runs, 10-15 minutes on 2 shared cores; it fills out/lead_plate_gap/ of the
# source tree, the campaign's own cache) is long.
add_test(NAME gap_lead_plate_campaign_check
         COMMAND weft-gap check ${PROJECT_SOURCE_DIR}/examples/lead_plate_gap/campaign.toml)
set_tests_properties(gap_lead_plate_campaign_check PROPERTIES LABELS gap)
add_test(NAME gap_lead_plate_campaign
         COMMAND weft-gap diagnose ${PROJECT_SOURCE_DIR}/examples/lead_plate_gap/campaign.toml
                 --json ${CMAKE_CURRENT_BINARY_DIR}/lead_plate_gap.json)
set_tests_properties(gap_lead_plate_campaign PROPERTIES LABELS long TIMEOUT 3600)
# examples/single_layer_gap (the study's Fig. 14 against the small single-layer stand-in): its
# layer is prepared once by the example's prepare.sh (weave into out/layers.db of the source tree,
# a few seconds for the small layer; export, parametrise), the fixture of the tests below. The
# campaign check is fast (default suite); the diagnosis and the fabric self-test are long (each a
# few hundred runs of 5-40 s on the shared machine; they fill out/single_layer_gap/, the
# campaign's own cache, so a rerun redoes nothing). The self-test is a gtest (discovered, so no
# fixture): it refuses to start, naming prepare.sh, when the layer is not there.
add_test(NAME gap_single_layer_prepare
         COMMAND bash ${PROJECT_SOURCE_DIR}/examples/single_layer_gap/prepare.sh)
set_tests_properties(gap_single_layer_prepare PROPERTIES LABELS gap FIXTURES_SETUP single_layer_gap
                     ENVIRONMENT "WEFT_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME gap_single_layer_campaign_check
         COMMAND weft-gap check ${PROJECT_SOURCE_DIR}/examples/single_layer_gap/campaign.toml)
set_tests_properties(gap_single_layer_campaign_check PROPERTIES LABELS gap FIXTURES_REQUIRED single_layer_gap)
add_test(NAME gap_single_layer_campaign
         COMMAND weft-gap diagnose ${PROJECT_SOURCE_DIR}/examples/single_layer_gap/campaign.toml
                 --json ${CMAKE_CURRENT_BINARY_DIR}/single_layer_gap.json)
set_tests_properties(gap_single_layer_campaign PROPERTIES LABELS long TIMEOUT 14400
                     FIXTURES_REQUIRED single_layer_gap)
weft_add_test(NAME test_gap_selftest_fabric_long LABEL long
              SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_gap_selftest_fabric_long.cpp LIBS weft-gap-lib)
add_dependencies(test_gap_selftest_fabric_long weft)
