# Particle files: VTU round trip, atomic writes, bad files, series; meshio reads our files.
pcisph_add_test(NAME ioParticleFile SOURCES ParticleFileTest.cpp
  LIBS pcisphIO VTK::CommonCore VTK::CommonDataModel VTK::IOXML LABELS unit cpu)

add_executable(writeSampleParticles writeSampleParticles.cpp)
target_link_libraries(writeSampleParticles PRIVATE pcisphIO pcisph_warnings)
set_target_properties(writeSampleParticles PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test)

if(EXISTS /usr/bin/python3)
  add_test(NAME ioMeshioRead
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/meshio_read.py $<TARGET_FILE:writeSampleParticles>)
  set_tests_properties(ioMeshioRead PROPERTIES LABELS "unit;meshio" TIMEOUT 120)
endif()
