# checkParticles on generated cases with planted faults.
pcisph_add_test(NAME appCheckParticles SOURCES testCheckParticles.cpp
  LIBS pcisphGeometry pcisphIO pcisphCore LABELS unit cpu)
add_dependencies(appCheckParticles checkParticles blockParticles)
