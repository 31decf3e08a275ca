# weft-weave: woven layers made by a weaving simulation through weft's own solver (issue 10).
find_package(nlohmann_json REQUIRED)
add_library(weft-weave STATIC recipe.cpp weaver.cpp centre_line.cpp)
target_include_directories(weft-weave PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(weft-weave PUBLIC weft-core nlohmann_json::nlohmann_json)
# The weaver removes the penetrations the yarn contact (penalty_surface) would find, with that
# contact's own header-only closest-point rule.
target_include_directories(weft-weave PRIVATE ${PROJECT_SOURCE_DIR}/plugins/contacts/penalty_surface)
