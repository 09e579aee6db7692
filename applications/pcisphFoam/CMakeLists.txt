# pcisphFoam: the solver application; the run's machinery (atomic time directories, the
# guarded step, diagnostics, restarts) lives in pcisphRun (src/run).
if(NOT TARGET pcisphRun)
  # src/CMakeLists.txt does not add src/run yet: add it from here.
  add_subdirectory(${PROJECT_SOURCE_DIR}/src/run ${PROJECT_BINARY_DIR}/src/run)
endif()
add_executable(pcisphFoam pcisphFoam.cpp)
target_link_libraries(pcisphFoam PRIVATE pcisphRun pcisphSph pcisphIO pcisphSampling pcisphCore pcisph_warnings)
