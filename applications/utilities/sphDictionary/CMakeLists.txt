# sphDictionary: queries and edits dictionaries like OpenFOAM's foamDictionary.
add_executable(sphDictionary sphDictionary.cpp)
target_link_libraries(sphDictionary PRIVATE pcisphCore pcisph_warnings)
