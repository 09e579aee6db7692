# pcisphSph: the host side of the SPH solver (settings, backend choice). The physics are
# header templates under this folder, instantiated by the backend libraries of
# src/backends (pcisphBackendOmp, pcisphBackendCuda), which pcisphSph links.
add_library(pcisphSph ParticleSolverFactory.cpp SphSettings.cpp)
target_include_directories(pcisphSph PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pcisphSph PUBLIC pcisphCore pcisphBackendOmp PRIVATE pcisph_warnings)
if(PCISPH_HAVE_CUDA)
  target_link_libraries(pcisphSph PUBLIC pcisphBackendCuda)
endif()
