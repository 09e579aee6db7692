# pcisphFoam: the solver application; the run's machinery (atomic time directories, the
# guarded step, diagnostics, restarts) lives in pcisphRun (src/run).
add_executable(pcisphFoam pcisphFoam.cpp)
target_link_libraries(pcisphFoam PRIVATE pcisphRun pcisphSph pcisphIO pcisphSampling pcisphCore pcisph_warnings)
