# Tutorials as integration tests: each is copied, shortened or coarsened with sphDictionary
# where needed, run through its own Allrun, and its results checked.
set(run ${CMAKE_CURRENT_SOURCE_DIR}/runTutorial)
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(env "PCISPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCISPH_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive")

# Water at rest: pressure settles to rho g d at the probes.
add_test(NAME tutorial_hydrostaticTank2D COMMAND bash -c
  "${run} hydrostaticTank2D ${work}/hydrostaticTank2D && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/checkHydrostatic.py ${work}/hydrostaticTank2D")

# The paper's 2D column collapse as shipped (dp 0.2 m, 15,625 fluid particles, about a
# minute on two threads): Allrun's report keeps HT and SR within 0.1 of the experiment at
# the four times of the paper's Table 1, allowing the experiment's 0.1 t_rel timing
# uncertainty. The front at t_abs = 5.111 s is the tip of the jet off the obstacle, and
# counts only while the jet holds together: at dp 0.25 and 0.15 it has broken up by then
# and the front is 0.17 and 0.29 short (doc/validation/damBreak2D-*).
add_test(NAME tutorial_damBreak2D COMMAND
  env PCISPH_VALIDATION_TOLERANCE=0.1 ${run} damBreak2D ${work}/damBreak2D)

# SPHERIC Test 2, the first 0.1 s at the coarse default: gauges and sensors are written.
add_test(NAME tutorial_damBreak3D COMMAND bash -c
  "${run} damBreak3D ${work}/damBreak3D system/controlDict:endTime=0.1 system/controlDict:writeInterval=0.05 && test -s ${work}/damBreak3D/postProcessing/waterHeights/0/height.dat && test -s ${work}/damBreak3D/postProcessing/pressureSensors/0/p")

set_tests_properties(tutorial_hydrostaticTank2D tutorial_damBreak2D tutorial_damBreak3D PROPERTIES
  LABELS "case;cpu" ENVIRONMENT "${env}" TIMEOUT 1200)
