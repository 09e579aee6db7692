# Dictionary library: syntax, macros, directives, typed look-ups and every error message.
pcisph_add_test(NAME core_Dictionary SOURCES DictionaryTest.cpp LIBS pcisphCore LABELS unit)
# Source-preserving edits and the sphDictionary command (checked against OpenFOAM's
# foamDictionary when it is installed).
pcisph_add_test(NAME core_DictionaryEditor SOURCES DictionaryEditorTest.cpp LIBS pcisphCore LABELS unit)
if(TARGET sphDictionary)
  add_dependencies(core_DictionaryEditor sphDictionary)
endif()
# Peer test against OpenFOAM: every tutorial dictionary of OpenFOAM parses and sampled values
# agree with its foamDictionary. Skipped (exit 77) without the openfoam and openfoam-examples
# packages.
pcisph_add_test(NAME core_OpenfoamPeer SOURCES OpenfoamPeerTest.cpp LIBS pcisphCore
  LABELS integration TIMEOUT 300)
set_tests_properties(core_OpenfoamPeer PROPERTIES SKIP_RETURN_CODE 77)
