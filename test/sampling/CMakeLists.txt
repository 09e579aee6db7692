# Sampling: kernel interpolation, interface heights, surge front, function objects; the
# scripts that read their output (the damBreak2D validation report, bin/plotGauges).
pcisph_add_test(NAME sampling_ParticleSampler SOURCES ParticleSamplerTest.cpp
  LIBS pcisphSampling LABELS unit)
pcisph_add_test(NAME sampling_FunctionObjects SOURCES FunctionObjectsTest.cpp
  LIBS pcisphSampling LABELS unit)
pcisph_add_test(NAME sampling_ValidationReport SOURCES ValidationReportTest.cpp LABELS integration)
pcisph_add_test(NAME sampling_PlotGauges SOURCES PlotGaugesTest.cpp LIBS pcisphSampling LABELS integration)
pcisph_add_test(NAME sampling_TimeAverage SOURCES TimeAverageTest.cpp LIBS pcisphSampling LABELS unit)
