# pcisphCore: dictionaries, case time control, command lines, errors, host particle arrays,
# files replaced atomically, the ordered background queue.
# Host only: no Thrust, no CUDA.
file(GLOB_RECURSE coreSources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pcisphCore ${coreSources})
target_include_directories(pcisphCore PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pcisphCore PUBLIC Boost::program_options Threads::Threads PRIVATE pcisph_warnings)
target_compile_definitions(pcisphCore PUBLIC PCISPH_VERSION="${PROJECT_VERSION}"
  PRIVATE PCISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PCISPH_BUILD_TYPE="$<CONFIG>")
if(PCISPH_HAVE_CUDA)
  target_compile_definitions(pcisphCore PUBLIC PCISPH_HAVE_CUDA=1)
endif()
