# Dictionary library: syntax, macros, directives, typed look-ups and every error message.
pcisph_add_test(NAME coreDictionary SOURCES DictionaryTest.cpp LIBS pcisphCore LABELS unit cpu)
# Source-preserving edits and the sphDictionary command (checked against OpenFOAM's
# foamDictionary when it is installed).
pcisph_add_test(NAME coreDictionaryEditor SOURCES DictionaryEditorTest.cpp LIBS pcisphCore LABELS unit cpu)
if(TARGET sphDictionary)
  add_dependencies(coreDictionaryEditor sphDictionary)
endif()
