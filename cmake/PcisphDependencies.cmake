# Third-party dependencies: OpenMP, Thrust/CUB (CCCL), VTK 9, Boost; CUDA when nvcc is found;
# MPI (Debian's OpenMPI) when found.

# CUDA: used from /usr/local/cuda when present.
set(PCISPH_HAVE_CUDA OFF)
if(PCISPH_ENABLE_CUDA)
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(CMAKE_CUDA_ARCHITECTURES ${PCISPH_CUDA_ARCHITECTURES})
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    find_package(CUDAToolkit REQUIRED)
    set(PCISPH_HAVE_CUDA ON)
  else()
    message(STATUS "nvcc not found: building the CPU backend only")
  endif()
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)

# Thrust for the OpenMP backend: the CCCL headers of the CUDA toolkit, else Debian's libthrust-dev.
find_path(PCISPH_THRUST_INCLUDE_DIR thrust/version.h
  HINTS /usr/local/cuda/include/cccl /usr/local/cuda/include
  PATHS /usr/include
  DOC "directory holding thrust/ (CCCL)")
if(NOT PCISPH_THRUST_INCLUDE_DIR)
  message(FATAL_ERROR "Thrust headers not found: install the CUDA toolkit or Debian's libthrust-dev")
endif()
find_path(PCISPH_CUB_INCLUDE_DIR cub/version.cuh HINTS ${PCISPH_THRUST_INCLUDE_DIR} /usr/include)
find_path(PCISPH_LIBCUDACXX_INCLUDE_DIR cuda/std/version HINTS ${PCISPH_THRUST_INCLUDE_DIR} /usr/include)
add_library(pcisph_thrust_omp INTERFACE)
target_include_directories(pcisph_thrust_omp SYSTEM INTERFACE
  ${PCISPH_THRUST_INCLUDE_DIR} ${PCISPH_CUB_INCLUDE_DIR} ${PCISPH_LIBCUDACXX_INCLUDE_DIR})
target_compile_definitions(pcisph_thrust_omp INTERFACE
  THRUST_DEVICE_SYSTEM=THRUST_DEVICE_SYSTEM_OMP THRUST_HOST_SYSTEM=THRUST_HOST_SYSTEM_CPP)
target_link_libraries(pcisph_thrust_omp INTERFACE OpenMP::OpenMP_CXX)

# VTK: Debian's libvtk9-dev, else the VTK inside ParaView (Debian's paraview-dev): beside
# ParaView's python3-paraview, python3-vtk9 and so libvtk9-dev cannot be installed
# (doc/installation.md). VTK_DIR picks another.
file(GLOB pcisphParaViewVtkDirs /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-*/vtk)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOGeometry
  FiltersCore FiltersGeneral FiltersModeling PATHS ${pcisphParaViewVtkDirs})
message(STATUS "VTK ${VTK_VERSION} from ${VTK_DIR}")
find_package(Boost 1.74 REQUIRED COMPONENTS program_options unit_test_framework)
find_package(ZLIB REQUIRED) # the particle writer deflates its blocks on several threads
find_package(Threads REQUIRED)

# MPI for domain decomposition (src/parallel): built when found, a serial build without it.
set(PCISPH_HAVE_MPI OFF)
if(PCISPH_ENABLE_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(PCISPH_HAVE_MPI ON)
  else()
    message(STATUS "MPI not found: building without domain decomposition (install libopenmpi-dev)")
  endif()
endif()
