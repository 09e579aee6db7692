# pcisphIO: particle files (VTK XML .vtu written through VTK, read by our own validating reader
# with VTK's zlib compressor) and the particles.vtu.series index. The writer deflates each
# block on several threads (zlib itself).
file(GLOB ioSources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pcisphIO ${ioSources})
target_link_libraries(pcisphIO
  PUBLIC pcisphCore
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOCore VTK::IOXML pcisph_warnings)
target_link_libraries(pcisphIO PRIVATE ZLIB::ZLIB Threads::Threads)
vtk_module_autoinit(TARGETS pcisphIO MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
