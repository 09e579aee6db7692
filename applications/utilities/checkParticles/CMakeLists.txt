# checkParticles: the utility's executable.
add_executable(checkParticles checkParticles.cpp)
target_link_libraries(checkParticles PRIVATE pcisphGeometry pcisphIO pcisphCore pcisph_warnings)
