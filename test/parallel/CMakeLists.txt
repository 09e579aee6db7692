# Domain decomposition: system/decomposeParDict (serial), and the subdomains, migration,
# halos and balance on 1 to 4 ranks under mpiexec (--oversubscribe: CI has 2 cores).
pcisph_add_test(NAME parallel_DecomposeSettings SOURCES DecomposeSettingsTest.cpp LIBS pcisphParallel
  LABELS unit)

# A Boost.Test module NAME from SOURCE, run under mpiexec on each of RANKS as NAME_np<ranks>
# (label unit, so that the sanitizer stage runs it too).
function(pcisph_add_mpi_test NAME SOURCE)
  add_executable(${NAME} ${SOURCE})
  target_link_libraries(${NAME} PRIVATE pcisphParallel Boost::unit_test_framework pcisph_warnings)
  target_compile_definitions(${NAME} PRIVATE BOOST_TEST_DYN_LINK)
  set_target_properties(${NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test)
  foreach(ranks ${ARGN})
    add_test(NAME ${NAME}_np${ranks}
      COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:${NAME}>)
    # mpiexec refuses root without the two variables (containers run as root).
    set_tests_properties(${NAME}_np${ranks} PROPERTIES LABELS unit TIMEOUT 120
      ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
endfunction()

if(PCISPH_HAVE_MPI)
  pcisph_add_mpi_test(parallel_ParticleExchange ParticleExchangeTest.cpp 1 2 3 4)
  # A rank's solver across migrations, retries and rebalances, against the serial run (about
  # a second).
  pcisph_add_mpi_test(parallel_ParallelSolver ParallelSolverTest.cpp 2 3)
  # The function objects' downloads on each rank, and their rows against the serial run's.
  pcisph_add_mpi_test(parallel_ParallelDownloads ParallelDownloadsTest.cpp 2 3)
  target_link_libraries(parallel_ParallelDownloads PRIVATE pcisphSampling)
endif()
