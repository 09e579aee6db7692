# blockParticles: the utility's executable.
add_executable(blockParticles blockParticles.cpp)
target_link_libraries(blockParticles PRIVATE pcisphGeometry pcisphIO pcisphCore pcisph_warnings)
