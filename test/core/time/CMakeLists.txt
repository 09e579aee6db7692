# Time control: names, write-time landing, purgeWrite, startFrom, run-time modification, errors.
pcisph_add_test(NAME core_TimeControl SOURCES TimeControlTest.cpp LIBS pcisphCore LABELS unit)
