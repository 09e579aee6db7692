# pcisphRun: what a solver run needs around the physics: time directories written so that a
# kill at any moment leaves only complete ones, the guarded time step (retry, diagnose, stop
# with the last good state), particle diagnostics naming ids and positions, and the set-up a
# restart must keep from the run's first time, host memory kept for reuse. Host only.
add_library(pcisphRun TimeWriter.cpp ParticleDiagnostics.cpp GuardedStep.cpp RestartSetup.cpp HostMemory.cpp)
target_include_directories(pcisphRun PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pcisphRun PUBLIC pcisphSph pcisphIO pcisphCore Threads::Threads PRIVATE pcisph_warnings)
