# weft-fabric: the study's single-layer fabric checks (issue 11): wave speeds and CWPE (waves),
# the bullet impact on a woven layer and the membrane calibration (impact, calibrate), the
# strip tension (tension), the calibrated membrane stored with the layer (store).
add_library(weft-fabric STATIC waves.cpp impact.cpp calibrate.cpp tension.cpp store.cpp)
target_include_directories(weft-fabric PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(weft-fabric PUBLIC weft-core weft-weave weft-meshgen weft-db nlohmann_json::nlohmann_json)
