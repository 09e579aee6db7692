# Geometry: shapes, the blockParticles lattice generator and the particle checks.
pcisph_add_test(NAME geometryShapes SOURCES ShapeTest.cpp LIBS pcisphGeometry LABELS unit cpu)
pcisph_add_test(NAME geometryBlockParticles SOURCES BlockParticlesTest.cpp LIBS pcisphGeometry
  LABELS unit cpu)
pcisph_add_test(NAME geometryParticleCheck SOURCES ParticleCheckTest.cpp LIBS pcisphGeometry
  LABELS unit cpu)
