# Layer library (db/): store, migrations, transforms, packages, dynain, integrity; weft-layers.
weft_add_test(NAME test_layer_store LABEL db SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_layer_store.cpp
              LIBS weft-db SQLite::SQLite3)
weft_add_test(NAME test_weft_layers_cli LABEL db SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_weft_layers_cli.cpp
              LIBS weft-db SQLite::SQLite3)
add_dependencies(test_weft_layers_cli weft-layers weft)
# A woven layer's export states the SSTHK it was woven under; a master deck stating another is refused.
weft_add_test(NAME test_layer_ssthk LABEL db SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_layer_ssthk.cpp
              LIBS weft-db SQLite::SQLite3)
