# weft-gap: campaign, extractors, run cache, diagnosis (library, tested) and its command line.
find_package(nlohmann_json REQUIRED)
add_library(weft-gap-lib STATIC campaign.cpp extract.cpp extract_crater.cpp extract_fabric.cpp cache.cpp convergence.cpp failure.cpp jobs.cpp runner.cpp mpi_runner.cpp
            model_analytic.cpp diagnose.cpp report.cpp svg.cpp selftest.cpp)
target_include_directories(weft-gap-lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS})
# weft-post-lib: the fabric extractors read broken yarns with weft-post's own functions.
target_link_libraries(weft-gap-lib PUBLIC weft-core weft-post-lib nlohmann_json::nlohmann_json SQLite::SQLite3
                      ${HDF5_C_LIBRARIES} ${CMAKE_DL_LIBS})
# MPI is optional: with it, `mpirun -n N weft-gap run` spreads a campaign's runs over N ranks;
# without it weft-gap still builds and refuses to run as one of several ranks.
option(WEFT_GAP_WITH_MPI "Build weft-gap with MPI ranks when MPI is found" ON)
set(WEFT_GAP_MPI OFF)
if(WEFT_GAP_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(WEFT_GAP_MPI ON)
  endif()
endif()
# The tests (tests/gap/gap.cmake) register the mpirun test only when MPI is built in.
set_property(GLOBAL PROPERTY WEFT_GAP_MPI ${WEFT_GAP_MPI})
set_property(GLOBAL PROPERTY WEFT_GAP_MPIEXEC "${MPIEXEC_EXECUTABLE}")
if(WEFT_GAP_MPI)
  target_link_libraries(weft-gap-lib PUBLIC MPI::MPI_C)
  target_compile_definitions(weft-gap-lib PUBLIC WEFT_GAP_MPI=1)
  message(STATUS "weft-gap: MPI ranks enabled (${MPIEXEC_EXECUTABLE})")
else()
  target_compile_definitions(weft-gap-lib PUBLIC WEFT_GAP_MPI=0)
  message(STATUS "weft-gap: built without MPI (one rank only)")
endif()
add_executable(weft-gap main.cpp)
target_link_libraries(weft-gap PRIVATE weft-gap-lib CLI11::CLI11)
add_dependencies(weft-gap weft weft_all_plugins)
install(TARGETS weft-gap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
