# pcisphGeometry: shapes, the particle lattice generator of blockParticles and the particle
# set checks of checkParticles. Host only.
file(GLOB geometrySources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pcisphGeometry ${geometrySources})
target_link_libraries(pcisphGeometry PUBLIC pcisphCore
  PRIVATE VTK::IOGeometry VTK::FiltersModeling VTK::FiltersGeneral VTK::FiltersCore
          VTK::CommonDataModel VTK::CommonCore pcisph_warnings)
