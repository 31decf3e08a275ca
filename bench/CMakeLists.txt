# Benchmarks print figures; they are not tests and assert no timings.
add_executable(bench_elements bench_elements.cpp)
target_link_libraries(bench_elements PRIVATE weft-core)
target_include_directories(bench_elements PRIVATE ${PROJECT_SOURCE_DIR}/tests/verification)
target_compile_definitions(bench_elements PRIVATE WEFT_PLUGIN_BUILD_DIR="${WEFT_PLUGIN_BUILD_DIR}")
add_dependencies(bench_elements weft_all_plugins)

add_executable(bench_contact bench_contact.cpp)
target_link_libraries(bench_contact PRIVATE weft-core)
target_include_directories(bench_contact PRIVATE ${PROJECT_SOURCE_DIR}/tests/verification)
target_compile_definitions(bench_contact PRIVATE WEFT_PLUGIN_BUILD_DIR="${WEFT_PLUGIN_BUILD_DIR}")
add_dependencies(bench_contact weft_all_plugins)

# Decks of bench/run_all (written once, run by the current and the baseline build).
add_executable(bench_decks bench_decks.cpp)
target_link_libraries(bench_decks PRIVATE weft-core)  # deck_builder.h includes core headers
target_include_directories(bench_decks PRIVATE ${PROJECT_SOURCE_DIR}/tests/verification)
target_compile_definitions(bench_decks PRIVATE WEFT_PLUGIN_BUILD_DIR="${WEFT_PLUGIN_BUILD_DIR}")

# Search counts of the contact on the bullet decks (bench/README.md, cont20).
add_executable(bench_searches bench_searches.cpp)
target_link_libraries(bench_searches PRIVATE weft-core)
target_include_directories(bench_searches PRIVATE ${PROJECT_SOURCE_DIR}/tests/verification
  ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_searches PRIVATE WEFT_PLUGIN_BUILD_DIR="${WEFT_PLUGIN_BUILD_DIR}")
add_dependencies(bench_searches weft_all_plugins)

# Membrane kernel: scalar against lane packs in one process (bench/README.md, mem21).
add_executable(bench_membrane bench_membrane.cpp)
target_link_libraries(bench_membrane PRIVATE weft-core)
target_include_directories(bench_membrane PRIVATE ${PROJECT_SOURCE_DIR}/tests/verification
  ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_membrane PRIVATE WEFT_PLUGIN_BUILD_DIR="${WEFT_PLUGIN_BUILD_DIR}")
add_dependencies(bench_membrane weft_all_plugins)
