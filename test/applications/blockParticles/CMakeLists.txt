# blockParticles on temporary cases and on the tutorials: files, summary, determinism, bad
# input; meshio opens the outputs.
pcisph_add_test(NAME appBlockParticles SOURCES testBlockParticles.cpp
  LIBS pcisphGeometry pcisphIO pcisphCore LABELS unit cpu)
add_dependencies(appBlockParticles blockParticles)

if(EXISTS /usr/bin/python3)
  add_test(NAME appBlockParticlesMeshio
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/meshioTutorials.sh $<TARGET_FILE:blockParticles>
            ${PROJECT_SOURCE_DIR}/tutorials ${CMAKE_CURRENT_BINARY_DIR}/meshioCases)
  set_tests_properties(appBlockParticlesMeshio PROPERTIES LABELS "unit;meshio" TIMEOUT 120)
endif()
