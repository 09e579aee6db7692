add_executable(sphBenchmark sphBenchmark.cpp)
target_link_libraries(sphBenchmark PRIVATE pcisphSph pcisphGeometry pcisphIO pcisphCore pcisph_warnings)
target_compile_definitions(sphBenchmark PRIVATE PCISPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
