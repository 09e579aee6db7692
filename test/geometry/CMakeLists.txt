# Geometry: shapes, the blockParticles lattice generator and the particle checks.
pcisph_add_test(NAME geometry_Shape SOURCES ShapeTest.cpp LIBS pcisphGeometry LABELS unit)
pcisph_add_test(NAME geometry_BlockParticles SOURCES BlockParticlesTest.cpp LIBS pcisphGeometry
  LABELS unit)
pcisph_add_test(NAME geometry_ParticleCheck SOURCES ParticleCheckTest.cpp LIBS pcisphGeometry
  LABELS unit)
