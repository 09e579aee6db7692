# Peer test against OpenFOAM: every tutorial dictionary parses and sampled values agree with
# OpenFOAM's foamDictionary. Skipped (exit 77) without the openfoam and openfoam-examples packages.
pcisph_add_test(NAME peerOpenfoamDictionaries SOURCES OpenfoamDictionariesTest.cpp LIBS pcisphCore
  LABELS peer TIMEOUT 300)
set_tests_properties(peerOpenfoamDictionaries PROPERTIES SKIP_RETURN_CODE 77)
