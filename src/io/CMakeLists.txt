# pcisphIO: particle files. The writer goes through VTK's XML writer (ParticleWriter, with a
# zlib compressor deflating each block on several threads and VTK's messages captured), the
# reader is our own validating one (VtuReader, VtuXmlHeader, VtuData), and the series file
# is particles.vtu.series (ParticleSeries). Failed writes are WriteError (path, errno).
file(GLOB ioSources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pcisphIO ${ioSources})
target_link_libraries(pcisphIO
  PUBLIC pcisphCore
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc VTK::IOCore VTK::IOXML pcisph_warnings)
target_link_libraries(pcisphIO PRIVATE ZLIB::ZLIB Threads::Threads)
vtk_module_autoinit(TARGETS pcisphIO MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
