# Sampling: kernel interpolation, interface heights, surge front, function objects.
pcisph_add_test(NAME testParticleSampler SOURCES testParticleSampler.cpp
  LIBS pcisphSampling LABELS unit cpu)
pcisph_add_test(NAME testFunctionObjects SOURCES testFunctionObjects.cpp
  LIBS pcisphSampling LABELS unit cpu)
pcisph_add_test(NAME testValidationReport SOURCES testValidationReport.cpp LABELS unit cpu)
pcisph_add_test(NAME testPlotGauges SOURCES testPlotGauges.cpp LIBS pcisphSampling LABELS unit cpu)
