# Tests of the backends: the contract (compile-time), backend selection, the largest value
# of a pass on each backend; on a CUDA build the CPU-vs-CUDA comparison, out of device
# memory and a planted kernel fault (label cuda; skipped, exit 77, without a device).
pcisph_add_test(NAME backends_BackendContract SOURCES BackendContractTest.cpp LIBS pcisphBackendOmp LABELS unit)
pcisph_add_test(NAME backends_BackendSelection SOURCES BackendSelectionTest.cpp LIBS pcisphSph LABELS unit)

# The largest value of a pass and of an array (the PCISPH convergence test's reductions).
pcisph_add_test(NAME backends_PassMaximum_cpu SOURCES PassMaximumTest.cpp LIBS pcisphBackendOmp LABELS unit)

if(PCISPH_HAVE_CUDA)
  pcisph_add_test(NAME backends_CpuCudaComparison SOURCES CpuCudaComparisonTest.cpp LIBS pcisphSph LABELS cuda)
  set_tests_properties(backends_CpuCudaComparison PROPERTIES SKIP_RETURN_CODE 77)

  pcisph_add_test(NAME backends_PassMaximum_cuda SOURCES PassMaximumTest.cu LIBS CUDA::cudart_static LABELS cuda)
  target_include_directories(backends_PassMaximum_cuda PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(backends_PassMaximum_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr>)
  set_tests_properties(backends_PassMaximum_cuda PROPERTIES SKIP_RETURN_CODE 77)

  # The test takes the free memory itself with the CUDA runtime.
  pcisph_add_test(NAME backends_CudaMemory SOURCES CudaMemoryTest.cpp LIBS pcisphSph CUDA::cudart_static LABELS cuda)
  set_tests_properties(backends_CudaMemory PROPERTIES SKIP_RETURN_CODE 77)

  # Only the backend's header: not pcisphSph, whose Thrust settings are the OpenMP system's.
  pcisph_add_test(NAME backends_CudaKernelFault SOURCES CudaKernelFaultTest.cu LIBS CUDA::cudart_static LABELS cuda)
  target_include_directories(backends_CudaKernelFault PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(backends_CudaKernelFault PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr>)
  set_tests_properties(backends_CudaKernelFault PROPERTIES SKIP_RETURN_CODE 77)
endif()
