# Reliability of pcisphFoam on the CPU backend (restarts, interruptions, full disks,
# blow-ups): each script builds small cases from the hydrostatic tank, runs the solver,
# interrupts or breaks it, and asserts what is left in the case. meshio (through
# /usr/bin/python3) opens every particle file a check meets.
if(NOT EXISTS /usr/bin/python3)
  return()
endif()
set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(env "PCISPH_BINARY_DIR=${PROJECT_BINARY_DIR};PCISPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}")
set(tests "")

# 1. Restart: latestTime, same particles as an uninterrupted run, probes in <restartTime>/.
add_test(NAME reliability_Restart COMMAND /usr/bin/python3 ${here}/RestartTest.py)
# 2. SIGINT, SIGTERM, a second SIGINT, stopAt writeNow edited during the run.
add_test(NAME reliability_Signals COMMAND /usr/bin/python3 ${here}/SignalsTest.py)
# 3. Ten SIGKILLs at random moments, each followed by a restart; then the run completes.
add_test(NAME reliability_Kills COMMAND /usr/bin/python3 ${here}/KillsTest.py 10)
# 4. A file in the way of a time directory, a file size limit, a full tmpfs.
add_test(NAME reliability_DiskFull COMMAND /usr/bin/python3 ${here}/DiskFullTest.py)
# 5. NaN, NaN input, fluid shot out, retries, an escaped particle, a loss warned about, list
#    overflow, a clump, an overlapping start with adjustTimeStep, a fluid particle inside a wall.
foreach(c nan nanInput lost retry escape leak overflow clump overlapAdaptive inWall)
  add_test(NAME reliability_Numerical_${c} COMMAND /usr/bin/python3 ${here}/NumericalTest.py ${c})
  list(APPEND tests reliability_Numerical_${c})
endforeach()
# 7. -backend cuda without a device.
add_test(NAME reliability_CudaBackend COMMAND /usr/bin/python3 ${here}/CudaBackendTest.py)

list(APPEND tests reliability_Restart reliability_Signals reliability_Kills reliability_DiskFull
  reliability_CudaBackend)
set_tests_properties(${tests} PROPERTIES LABELS integration ENVIRONMENT "${env}" TIMEOUT 300)
# They run the solver and blockParticles of this build.
set_tests_properties(${tests} PROPERTIES REQUIRED_FILES
  "${PROJECT_BINARY_DIR}/bin/pcisphFoam;${PROJECT_BINARY_DIR}/bin/blockParticles")
