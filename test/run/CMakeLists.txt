# The run library's host memory policy.
pcisph_add_test(NAME run_HostMemory SOURCES HostMemoryTest.cpp LIBS pcisphRun LABELS unit)
# Time directories and the series written by several background writes at once.
pcisph_add_test(NAME run_TimeWriter SOURCES TimeWriterTest.cpp LIBS pcisphRun LABELS unit)
# The time loop on a stand-in solver: steps, writes, function objects, summary, failures.
pcisph_add_test(NAME run_SolverRun SOURCES SolverRunTest.cpp LIBS pcisphRun LABELS unit)
