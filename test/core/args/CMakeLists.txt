# Command lines: single-dash options, errors, time selection, banner, runApplication.
pcisph_add_test(NAME core_ArgList SOURCES ArgListTest.cpp LIBS pcisphCore LABELS unit)
