# Backend selection, and the CPU-vs-CUDA comparison (label cuda; skipped without a device).
pcisph_add_test(NAME backendSelectionTests SOURCES backendSelectionTests.cpp LIBS pcisphSph
  LABELS unit cpu)
if(PCISPH_HAVE_CUDA)
  pcisph_add_test(NAME cpuCudaComparisonTests SOURCES cpuCudaComparisonTests.cpp LIBS pcisphSph
    LABELS cuda)
  set_tests_properties(cpuCudaComparisonTests PROPERTIES SKIP_RETURN_CODE 77)
endif()
