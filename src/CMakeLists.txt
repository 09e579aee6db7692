# Libraries by topic. Dependencies point one way: core <- sph <- backends; io, geometry and
# sampling use core and the host particle arrays; parallel (domain decomposition) uses core.
foreach(dir core io geometry sph backends sampling parallel run)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
