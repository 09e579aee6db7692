# sampleGauges on written time directories against the run-time evaluation.
pcisph_add_test(NAME testSampleGauges SOURCES testSampleGauges.cpp
  LIBS pcisphSampling pcisphSph pcisphIO pcisphCore LABELS unit cpu)
add_dependencies(testSampleGauges sampleGauges)
# the end-to-end case runs the generator and the solver
foreach(app blockParticles pcisphFoam)
  if(TARGET ${app})
    add_dependencies(testSampleGauges ${app})
  endif()
endforeach()
