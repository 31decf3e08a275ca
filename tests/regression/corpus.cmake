# The deck corpus (tests/data/decks, MANIFEST): `weft check` of every deck against its recorded
# outcome (default suite, a few seconds), and the runnable decks to their end time (long).
weft_add_test(NAME test_deck_corpus LABEL regression SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_deck_corpus.cpp)
add_dependencies(test_deck_corpus weft)
weft_add_test(NAME test_deck_corpus_run LABEL long SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_deck_corpus.cpp)
target_compile_definitions(test_deck_corpus_run PRIVATE WEFT_CORPUS_RUN=1)
add_dependencies(test_deck_corpus_run weft)
