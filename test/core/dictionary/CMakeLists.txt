# Dictionary library: syntax, macros, directives, typed look-ups and every error message.
pcisph_add_test(NAME coreDictionary SOURCES DictionaryTest.cpp LIBS pcisphCore LABELS unit cpu)
