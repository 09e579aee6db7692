# checkParticles on generated cases with planted faults.
pcisph_add_test(NAME app_checkParticles SOURCES checkParticlesTest.cpp
  LIBS pcisphGeometry pcisphIO pcisphCore LABELS integration)
add_dependencies(app_checkParticles checkParticles blockParticles)
