# Particle files: the writer (round trip, atomic writes, failures), the validating reader
# (bad files, every layout), the series; meshio reads our files.
set(vtkTestLibs pcisphIO VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
pcisph_add_test(NAME io_ParticleWriter SOURCES ParticleWriterTest.cpp LIBS ${vtkTestLibs} LABELS unit)
pcisph_add_test(NAME io_VtuReader SOURCES VtuReaderTest.cpp LIBS ${vtkTestLibs} LABELS unit)
pcisph_add_test(NAME io_ParticleSeries SOURCES ParticleSeriesTest.cpp LIBS ${vtkTestLibs} LABELS unit)

add_executable(writeSampleParticles writeSampleParticles.cpp)
target_link_libraries(writeSampleParticles PRIVATE pcisphIO pcisph_warnings)
set_target_properties(writeSampleParticles PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test)

if(EXISTS /usr/bin/python3)
  add_test(NAME io_MeshioRead
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/MeshioReadTest.py $<TARGET_FILE:writeSampleParticles>)
  set_tests_properties(io_MeshioRead PROPERTIES LABELS integration TIMEOUT 120)
endif()
