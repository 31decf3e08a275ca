# docs/keyword-coverage.md is generated from `weft check --keywords` (the reader's table): this
# test fails when the committed table differs from what the reader says, so it cannot go stale.
add_test(NAME keyword_coverage_table
  COMMAND ${WEFT_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tools/docs/keyword_coverage.py
          --weft $<TARGET_FILE:weft> --plugins ${WEFT_PLUGIN_BUILD_DIR}
          --check ${PROJECT_SOURCE_DIR}/docs/keyword-coverage.md)
set_tests_properties(keyword_coverage_table PROPERTIES LABELS tools TIMEOUT 60)
