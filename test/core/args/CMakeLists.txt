# Command lines: single-dash options, errors, time selection, banner, runApplication.
pcisph_add_test(NAME coreArgList SOURCES ArgListTest.cpp LIBS pcisphCore LABELS unit cpu)
