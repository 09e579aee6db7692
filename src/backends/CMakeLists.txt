# The backends: each instantiates the SphSolver templates of src/sph for one Thrust system;
# BackendContract.hpp lists what a backend supplies.
# pcisphBackendOmp: g++ -fopenmp with Thrust's OMP system (always built).
add_library(pcisphBackendOmp omp/instantiate.cpp)
target_include_directories(pcisphBackendOmp PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pcisphBackendOmp PUBLIC pcisphCore pcisph_thrust_omp PRIVATE pcisph_warnings)

# pcisphBackendCuda: nvcc for CMAKE_CUDA_ARCHITECTURES, CUDA runtime linked statically.
if(PCISPH_HAVE_CUDA)
  add_library(pcisphBackendCuda cuda/instantiate.cu)
  target_include_directories(pcisphBackendCuda PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(pcisphBackendCuda PUBLIC pcisphCore CUDA::cudart_static
    PRIVATE pcisph_warnings)
  # -prec-div=false: divisions in the neighbour loops to within 2 ulp (a reciprocal and a
  # multiplication) instead of IEEE-rounded.
  # -prec-sqrt=false: |x_ij| = sqrt(r^2) to within a few ulp (the hardware's approximate
  # square root) instead of IEEE-rounded, which is a sequence of a dozen instructions with
  # a branch in every neighbour of every pass. Both are in the innermost loops of every
  # pass; the physics tests and the CPU-vs-CUDA comparison hold either way.
  target_compile_options(pcisphBackendCuda PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -prec-div=false -prec-sqrt=false>)
  if(NOT PCISPH_CUDA_LOG_LANES MATCHES "^[0-5]$")
    message(FATAL_ERROR "PCISPH_CUDA_LOG_LANES must be 0 to 5 (1 to 32 threads a particle), not '${PCISPH_CUDA_LOG_LANES}'")
  endif()
  target_compile_definitions(pcisphBackendCuda PRIVATE PCISPH_CUDA_LOG_LANES=${PCISPH_CUDA_LOG_LANES})
endif()
