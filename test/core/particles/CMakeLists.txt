# The host particle set: appending one set to another, a range copied out.
pcisph_add_test(NAME core_ParticleSet SOURCES ParticleSetTest.cpp LIBS pcisphCore LABELS unit)
