# Tests of the SPH physics. Bodies that use a solver are written once and built per backend:
# <name>_cpu always, <name>_cuda (label cuda) when the CUDA backend is built; the CUDA
# variant exits 77 (skipped) on a machine without a device.
pcisph_add_test(NAME sphKernelTests SOURCES kernelTests.cpp LIBS pcisphCore LABELS unit cpu)
target_include_directories(sphKernelTests PRIVATE ${PROJECT_SOURCE_DIR}/src)

# OpenMP threads wait passively: on a loaded CI machine (more runnable threads than cores)
# spinning barriers make small steps 20x slower.
# Libraries besides pcisphSph follow the source.
function(sph_backend_test name source)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    return()
  endif()
  pcisph_add_test(NAME ${name}_cpu SOURCES ${source} LIBS pcisphSph ${ARGN} LABELS unit cpu)
  set_property(TEST ${name}_cpu APPEND PROPERTY ENVIRONMENT OMP_WAIT_POLICY=passive)
  if(PCISPH_HAVE_CUDA)
    pcisph_add_test(NAME ${name}_cuda SOURCES ${source} LIBS pcisphSph ${ARGN} LABELS unit cuda)
    target_compile_definitions(${name}_cuda PRIVATE PCISPH_TEST_CUDA=1)
    set_tests_properties(${name}_cuda PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endfunction()

sph_backend_test(sphNeighbourTests neighbourTests.cpp)
sph_backend_test(sphSolverTests solverTests.cpp)
sph_backend_test(sphHydrostaticTests hydrostaticTests.cpp)
sph_backend_test(sphPoiseuilleTests poiseuilleTests.cpp)
sph_backend_test(sphDamBreakTests damBreakTests.cpp)
sph_backend_test(sphGeneratedLatticeTests generatedLatticeTests.cpp pcisphGeometry)

pcisph_add_test(NAME sphSettingsTests SOURCES settingsTests.cpp LIBS pcisphSph LABELS unit cpu)

# The adaptive time step of pcisphFoam (host only).
pcisph_add_test(NAME sphTimeStepControlTests SOURCES timeStepControlTests.cpp LIBS pcisphCore LABELS unit cpu)
