# Backend selection, and the CPU-vs-CUDA comparison (label cuda; skipped without a device).
pcisph_add_test(NAME backendSelectionTests SOURCES backendSelectionTests.cpp LIBS pcisphSph
  LABELS unit cpu)
if(PCISPH_HAVE_CUDA)
  pcisph_add_test(NAME cpuCudaComparisonTests SOURCES cpuCudaComparisonTests.cpp LIBS pcisphSph
    LABELS cuda)
  set_tests_properties(cpuCudaComparisonTests PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The largest value of a pass (the PCISPH convergence test's reduction), on each backend.
pcisph_add_test(NAME passMaximumTests_cpu SOURCES passMaximumTestsCpu.cpp LIBS pcisphBackendOmp
  LABELS unit cpu)
if(PCISPH_HAVE_CUDA)
  pcisph_add_test(NAME passMaximumTests_cuda SOURCES passMaximumTestsCuda.cu LIBS CUDA::cudart_static
    LABELS unit cuda)
  target_include_directories(passMaximumTests_cuda PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(passMaximumTests_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr>)
  set_tests_properties(passMaximumTests_cuda PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Out of device memory (label cuda; skipped without a device). The test takes the free
# memory itself with the CUDA runtime.
if(PCISPH_HAVE_CUDA)
  pcisph_add_test(NAME cudaMemoryTests SOURCES cudaMemoryTests.cpp LIBS pcisphSph CUDA::cudart_static
    LABELS cuda)
  set_tests_properties(cudaMemoryTests PROPERTIES SKIP_RETURN_CODE 77)
endif()

# A planted kernel fault named by its phase (label cuda; skipped without a device).
if(PCISPH_HAVE_CUDA)
  # Only the backend's header: not pcisphSph, whose Thrust settings are the OpenMP system's.
  pcisph_add_test(NAME cudaKernelFaultTests SOURCES cudaKernelFaultTests.cu LIBS CUDA::cudart_static
    LABELS cuda)
  target_include_directories(cudaKernelFaultTests PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(cudaKernelFaultTests PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr>)
  set_tests_properties(cudaKernelFaultTests PROPERTIES SKIP_RETURN_CODE 77)
endif()
