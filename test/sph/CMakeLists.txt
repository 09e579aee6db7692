# Tests of the SPH solver and its parts. Bodies that use a solver are written once and built
# per backend: sph_<Subject>_cpu always, sph_<Subject>_cuda (label cuda) when the CUDA
# backend is built; the CUDA variant exits 77 (skipped) on a machine without a device.
# Sources mirror src/sph (neighbours/, particles/, pressure/, kernels/); SphTestSupport.hpp
# is shared.

# OpenMP threads wait passively: on a loaded CI machine (more runnable threads than cores)
# spinning barriers make small steps many times slower.
# sph_backend_test(<Subject> <source> <label of the CPU variant> [libraries besides pcisphSph])
function(sph_backend_test subject source label)
  set(name sph_${subject})
  pcisph_add_test(NAME ${name}_cpu SOURCES ${source} LIBS pcisphSph ${ARGN} LABELS ${label})
  target_include_directories(${name}_cpu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_property(TEST ${name}_cpu APPEND PROPERTY ENVIRONMENT OMP_WAIT_POLICY=passive)
  if(PCISPH_HAVE_CUDA)
    pcisph_add_test(NAME ${name}_cuda SOURCES ${source} LIBS pcisphSph ${ARGN} LABELS cuda)
    target_include_directories(${name}_cuda PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name}_cuda PRIVATE PCISPH_TEST_CUDA=1)
    set_tests_properties(${name}_cuda PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endfunction()

sph_backend_test(SphSolver SphSolverTest.cpp unit)
sph_backend_test(NeighbourSearch neighbours/NeighbourSearchTest.cpp unit)
sph_backend_test(PcisphPressure pressure/PcisphPressureTest.cpp unit)
sph_backend_test(StateSnapshot particles/StateSnapshotTest.cpp unit)
sph_backend_test(ParticleStaging particles/ParticleStagingTest.cpp unit)
# Many steps of a tank, a channel, a dam break: integration.
sph_backend_test(Hydrostatic HydrostaticTest.cpp integration)
sph_backend_test(Poiseuille PoiseuilleTest.cpp integration)
sph_backend_test(DamBreak DamBreakTest.cpp integration)
sph_backend_test(WallSlip WallSlipTest.cpp integration)
sph_backend_test(BoundaryForce BoundaryForceTest.cpp integration)
sph_backend_test(StillColumn StillColumnTest.cpp integration)
sph_backend_test(GeneratedLattice GeneratedLatticeTest.cpp unit pcisphGeometry)

pcisph_add_test(NAME sph_SmoothingKernel SOURCES kernels/SmoothingKernelTest.cpp LIBS pcisphCore LABELS unit)
target_include_directories(sph_SmoothingKernel PRIVATE ${PROJECT_SOURCE_DIR}/src)
pcisph_add_test(NAME sph_LatticeStability SOURCES LatticeStabilityTest.cpp LIBS pcisphCore LABELS unit)
target_include_directories(sph_LatticeStability PRIVATE ${PROJECT_SOURCE_DIR}/src)
pcisph_add_test(NAME sph_SphSettings SOURCES SphSettingsTest.cpp LIBS pcisphSph LABELS unit)
# The adaptive time step of pcisphFoam (host only).
pcisph_add_test(NAME sph_TimeStepControl SOURCES TimeStepControlTest.cpp LIBS pcisphCore LABELS unit)
