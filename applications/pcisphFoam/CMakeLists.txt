# pcisphFoam: the solver application; the run's machinery (atomic time directories, the
# guarded step, diagnostics, restarts) lives in pcisphRun (src/run), domain decomposition
# (-parallel, when MPI is found) in pcisphParallel (src/parallel).
set(pcisphFoamSources pcisphFoam.cpp)
if(PCISPH_HAVE_MPI)
  list(APPEND pcisphFoamSources ParallelCase.cpp)
endif()
add_executable(pcisphFoam ${pcisphFoamSources})
target_link_libraries(pcisphFoam PRIVATE pcisphRun pcisphSph pcisphIO pcisphSampling pcisphCore pcisph_warnings)
if(PCISPH_HAVE_MPI)
  target_link_libraries(pcisphFoam PRIVATE pcisphParallel)
endif()
