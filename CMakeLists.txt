# pcisphFoam: a PCISPH free-surface particle solver on CUDA and the CPU.
cmake_minimum_required(VERSION 3.24)
project(pcisphFoam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(PCISPH_ENABLE_CUDA "Build the CUDA backend when nvcc is found" ON)
set(PCISPH_CUDA_ARCHITECTURES 90 CACHE STRING "CUDA architectures of the CUDA backend")
set(PCISPH_CUDA_LOG_LANES 1 CACHE STRING
    "The CUDA backend's threads per particle in the neighbour passes: 2^this (0 to 5)")
option(PCISPH_ENABLE_MPI "Build domain decomposition over MPI when MPI is found" ON)
option(BUILD_TESTING "Build the tests" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PcisphDependencies)
include(PcisphWarnings)
include(PcisphSanitize)

if(BUILD_TESTING)
  enable_testing()
  include(PcisphTesting)
endif()

add_subdirectory(src)
add_subdirectory(applications)
if(BUILD_TESTING)
  add_subdirectory(test)
endif()

message(STATUS "pcisphFoam ${PROJECT_VERSION}: CPU backend (OpenMP) on; "
               "CUDA backend ${PCISPH_HAVE_CUDA} (architectures ${PCISPH_CUDA_ARCHITECTURES}, "
               "2^${PCISPH_CUDA_LOG_LANES} threads a particle); MPI ${PCISPH_HAVE_MPI}")
