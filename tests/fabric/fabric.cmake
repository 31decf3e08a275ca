# The study's single-layer fabric checks (db/fabric): wave speeds and CWPE, strip tension.
weft_add_test(NAME test_fabric_waves LABEL fabric SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_fabric_waves.cpp
              ${CMAKE_CURRENT_LIST_DIR}/test_fabric_tension.cpp
              ${CMAKE_CURRENT_LIST_DIR}/test_fabric_speed_fit.cpp
              LIBS weft-fabric)
target_include_directories(test_fabric_waves PRIVATE ${PROJECT_SOURCE_DIR}/tests/verification)
# weft's de-crimping membrane (orthotropic_elastic card 5): closed form, work, wave speeds.
weft_add_test(NAME test_membrane_decrimp LABEL fabric SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_membrane_decrimp.cpp
              LIBS weft-fabric)
target_include_directories(test_membrane_decrimp PRIVATE ${PROJECT_SOURCE_DIR}/tests/verification
                           ${PROJECT_SOURCE_DIR}/tests/plugin)
# The calibrated membrane constants stored with the layer and read back (weaves with weft-layers).
weft_add_test(NAME test_fabric_store LABEL fabric SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_fabric_store.cpp
              LIBS weft-fabric)
add_dependencies(test_fabric_store weft-layers)
