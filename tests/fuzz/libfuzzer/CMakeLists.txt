# Clang sub-build of weft-fuzz-reader (configured by tests/fuzz/libfuzzer.cmake, since one CMake
# project has one C++ compiler and the main build uses g++). Only what reading and validating a
# deck needs is compiled here, instrumented for libFuzzer and AddressSanitizer + UBSan. The
# plugins are built again by clang too: the loader refuses plugins from another compiler (SDK tag).
cmake_minimum_required(VERSION 3.22)
project(weft_libfuzzer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
set(CORE ${WEFT_SOURCE_DIR}/core/src)
add_library(weft_sdk INTERFACE)
target_include_directories(weft_sdk INTERFACE ${WEFT_SOURCE_DIR}/core/include)
set(WEFT_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins)
set(WEFT_PLUGIN_INSTALL_DIR lib/weft/plugins)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(${WEFT_SOURCE_DIR}/core/weftPlugin.cmake)
file(GLOB _plugin_dirs LIST_DIRECTORIES true ${WEFT_SOURCE_DIR}/plugins/*/*)
add_custom_target(weft_all_plugins)
foreach(dir ${_plugin_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    get_filename_component(name ${dir} NAME)
    add_subdirectory(${dir} ${CMAKE_BINARY_DIR}/plugin_build/${name})
    add_dependencies(weft_all_plugins ${name})
  endif()
endforeach()

add_executable(weft-fuzz-reader
  ${CMAKE_CURRENT_SOURCE_DIR}/../reader_fuzzer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../evaluate.cpp
  ${CORE}/io/card_reader.cpp
  ${CORE}/io/keyword_reader.cpp
  ${CORE}/io/keywords_rigid.cpp
  ${CORE}/io/keywords_loads.cpp
  ${CORE}/io/keywords_output.cpp
  ${CORE}/io/keywords_energy_check.cpp
  ${CORE}/model/validate.cpp
  ${CORE}/contact/segment_orientation.cpp
  ${CORE}/model/wall_ids.cpp
  ${CORE}/model/curve.cpp
  ${CORE}/material/add_erosion.cpp
  ${CORE}/material/eos.cpp
  ${CORE}/material/material_setup.cpp
  ${CORE}/params/resolve.cpp
  ${CORE}/plugin/loader.cpp)
target_include_directories(weft-fuzz-reader PRIVATE ${CORE} ${WEFT_SOURCE_DIR}/core/include)
target_compile_definitions(weft-fuzz-reader PRIVATE WEFT_FUZZ_NO_SOLVER
  WEFT_PLUGIN_BUILD_DIR="${WEFT_PLUGIN_BUILD_DIR}")
target_compile_options(weft-fuzz-reader PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined)
target_link_options(weft-fuzz-reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(weft-fuzz-reader PRIVATE Eigen3::Eigen Boost::filesystem ${CMAKE_DL_LIBS})
add_dependencies(weft-fuzz-reader weft_all_plugins)
