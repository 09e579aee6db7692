# Libraries by topic. Dependencies point one way: core <- sph <- backends; io, geometry and
# sampling use core and the host particle arrays.
foreach(dir core io geometry sph backends sampling run)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
