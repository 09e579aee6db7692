# pcisphRun: what a solver run needs around the physics: the time loop (SolverRun) with its
# log and summary, time directories written so that a kill at any moment leaves only
# complete ones, the guarded time step (retry, diagnose, stop with the last good state),
# particle diagnostics naming ids and positions, the start particles, the set-up a restart
# must keep from the run's first time, host memory kept for reuse. Host only.
add_library(pcisphRun SolverRun.cpp RunLog.cpp RunSummary.cpp StartParticles.cpp TimeWriter.cpp
  ParticleDiagnostics.cpp GuardedStep.cpp RestartSetup.cpp HostMemory.cpp)
target_include_directories(pcisphRun PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pcisphRun PUBLIC pcisphSph pcisphSampling pcisphIO pcisphCore Threads::Threads
  PRIVATE pcisph_warnings)
