# pcisphSampling: function objects (probes, interfaceHeight, surgeFront) evaluated on host
# particle sets, during a run (pcisphFoam) and afterwards (sampleGauges).
file(GLOB samplingSources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pcisphSampling ${samplingSources})
target_include_directories(pcisphSampling PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pcisphSampling PUBLIC pcisphCore PRIVATE pcisph_warnings)
