# sampleGauges on written time directories against the run-time evaluation.
pcisph_add_test(NAME testSampleGauges SOURCES testSampleGauges.cpp
  LIBS pcisphSampling pcisphSph pcisphIO pcisphCore LABELS unit cpu)
add_dependencies(testSampleGauges sampleGauges)

# The same after a real run: needs the generator and the solver built.
pcisph_add_test(NAME testSampleGaugesAfterRun SOURCES testSampleGaugesAfterRun.cpp
  LIBS pcisphSampling pcisphCore LABELS unit cpu)
add_dependencies(testSampleGaugesAfterRun sampleGauges)
foreach(app blockParticles pcisphFoam)
  if(TARGET ${app})
    add_dependencies(testSampleGaugesAfterRun ${app})
  endif()
endforeach()
