# sampleGauges on written time directories against the run-time evaluation.
pcisph_add_test(NAME app_sampleGauges SOURCES sampleGaugesTest.cpp
  LIBS pcisphSampling pcisphSph pcisphIO pcisphCore LABELS integration)
add_dependencies(app_sampleGauges sampleGauges)

# The same after a real run: needs the generator and the solver built.
pcisph_add_test(NAME app_sampleGaugesAfterRun SOURCES sampleGaugesAfterRunTest.cpp
  LIBS pcisphSampling pcisphIO pcisphCore LABELS integration)
add_dependencies(app_sampleGaugesAfterRun sampleGauges)
foreach(app blockParticles pcisphFoam)
  if(TARGET ${app})
    add_dependencies(app_sampleGaugesAfterRun ${app})
  endif()
endforeach()
