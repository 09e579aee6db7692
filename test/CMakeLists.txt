# Tests mirror src/ and applications/; test/cases runs the tutorials briefly.
# Every folder below test/ with a CMakeLists.txt is added (they do not add each other).
file(GLOB_RECURSE testLists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT testLists)
foreach(f ${testLists})
  get_filename_component(dir ${f} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
