# pcisphFoam refuses bad cases before the first step, naming the file.
add_test(NAME app_pcisphFoamBadInput COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/PcisphFoamBadInputTest.sh)
set_tests_properties(app_pcisphFoamBadInput PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "PCISPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCISPH_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=2;OMP_WAIT_POLICY=passive")

# pcisphFoam -parallel on 1 to 4 ranks (mpiexec --oversubscribe), against serial runs.
if(PCISPH_HAVE_MPI AND EXISTS /usr/bin/python3)
  foreach(c hydrostatic conservation damBreak restart stop badInput pieces)
    add_test(NAME app_pcisphFoamParallel_${c} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ParallelTest.py ${c})
    set_tests_properties(app_pcisphFoamParallel_${c} PROPERTIES LABELS integration TIMEOUT 300
      ENVIRONMENT "PCISPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};PCISPH_BINARY_DIR=${PROJECT_BINARY_DIR};PCISPH_MPIEXEC=${MPIEXEC_EXECUTABLE}")
  endforeach()
endif()
