# The run library's host memory policy.
pcisph_add_test(NAME runHostMemory SOURCES HostMemoryTest.cpp LIBS pcisphRun LABELS unit cpu)
