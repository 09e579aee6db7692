# blockParticles on temporary cases and on the tutorials: files, summary, determinism, bad
# input; meshio opens the outputs.
pcisph_add_test(NAME app_blockParticles SOURCES blockParticlesTest.cpp
  LIBS pcisphGeometry pcisphIO pcisphCore LABELS integration)
add_dependencies(app_blockParticles blockParticles)

if(EXISTS /usr/bin/python3)
  add_test(NAME app_blockParticlesMeshio
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/BlockParticlesMeshioTest.sh $<TARGET_FILE:blockParticles>
            ${PROJECT_SOURCE_DIR}/tutorials ${CMAKE_CURRENT_BINARY_DIR}/meshioCases)
  set_tests_properties(app_blockParticlesMeshio PROPERTIES LABELS integration TIMEOUT 120)
endif()
