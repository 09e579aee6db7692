# sampleGauges on written time directories against the run-time evaluation.
pcisph_add_test(NAME testSampleGauges SOURCES testSampleGauges.cpp
  LIBS pcisphSampling pcisphSph pcisphIO pcisphCore LABELS unit cpu)
add_dependencies(testSampleGauges sampleGauges)
