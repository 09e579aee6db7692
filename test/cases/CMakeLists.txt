# Tutorials as integration tests: each is copied, shortened or coarsened with sphDictionary
# where needed, run through its own Allrun, and its results checked (the pictures and the
# animation of renderParticles too: checkPictures.py).
set(run ${CMAKE_CURRENT_SOURCE_DIR}/runTutorial)
set(work ${CMAKE_CURRENT_BINARY_DIR})
set(env "PCISPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCISPH_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive")

# Water at rest: pressure settles to rho g d at the probes.
add_test(NAME tutorial_hydrostaticTank2D COMMAND bash -c
  "${run} hydrostaticTank2D ${work}/hydrostaticTank2D && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/checkHydrostatic.py ${work}/hydrostaticTank2D")

# The paper's 2D column collapse as shipped (dp 0.2 m, 15,625 fluid particles): Allrun's
# report keeps HT and SR within 0.1 of the experiment at the four times of the paper's
# Table 1, allowing the experiment's 0.1 t_rel timing uncertainty. The front at
# t_abs = 5.111 s is the tip of the jet off the obstacle, and counts only while the jet holds
# together, which it does at this dp (doc/validation/damBreak2D-*).
add_test(NAME tutorial_damBreak2D COMMAND bash -c
  "env PCISPH_VALIDATION_TOLERANCE=0.1 ${run} damBreak2D ${work}/damBreak2D && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/checkPictures.py ${work}/damBreak2D")

# SPHERIC Test 2 at the coarse default dp, the first 0.4 s after the gate's release: the
# water's mass is conserved and the reservoir gauge H4 falls (checkDamBreak3D.py says why
# 0.4 s).
add_test(NAME tutorial_damBreak3D COMMAND bash -c
  "${run} damBreak3D ${work}/damBreak3D system/controlDict:endTime=0.4 system/controlDict:writeInterval=0.1 && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/checkDamBreak3D.py ${work}/damBreak3D 0.4 && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/checkPictures.py ${work}/damBreak3D")

# Martin & Moyce's n^2 = 2 column at the coarse a/dp = 20 (800 fluid particles, seconds on
# one core): Allrun's report keeps the front's unshifted mean relative error to their
# Z(T) within 10% (the tutorial's a/dp = 40 is in doc/validation/damBreakColumn2D.md).
add_test(NAME tutorial_damBreakColumn2D COMMAND
  env PCISPH_VALIDATION_TOLERANCE=0.1 OMP_NUM_THREADS=1 ${run} damBreakColumn2D ${work}/damBreakColumn2D
  system/blockParticlesDict:dp=0.0028575)

set_tests_properties(tutorial_hydrostaticTank2D tutorial_damBreak2D tutorial_damBreak3D tutorial_damBreakColumn2D PROPERTIES
  LABELS integration ENVIRONMENT "${env}" TIMEOUT 1200)
