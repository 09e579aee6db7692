# Hostile input: one-by-one tests of bad files (fuzz_HostileInput, built with the project), and
# libFuzzer targets for the dictionary parser and the particle-file and series readers, built
# with clang++ apart from the main build (Fuzzers.mk) and run for a bounded time by
# runFuzzers.sh (fuzz_Targets; PCISPH_FUZZ_SECONDS per target, default 60).

# ---- one-by-one hostile files -----------------------------------------------------------------
if(TARGET pcisphCore)
  set(hostileSources HostileInputTest.cpp HostileInput.cpp)
  set(hostileLibs pcisphCore)
  if(TARGET pcisphIO)
    list(APPEND hostileSources HostileParticleFileTest.cpp)
    list(APPEND hostileLibs pcisphIO)
  endif()
  pcisph_add_test(NAME fuzz_HostileInput SOURCES ${hostileSources} LIBS ${hostileLibs}
    LABELS unit TIMEOUT 900)
  target_include_directories(fuzz_HostileInput PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET pcisphIO)
    target_compile_definitions(fuzz_HostileInput PRIVATE PCISPH_FUZZ_HAVE_IO=1)
  endif()
endif()

# ---- libFuzzer targets (clang++, ASan + UBSan) ------------------------------------------------
find_program(PCISPH_FUZZ_CLANGXX NAMES clang++ clang++-19 clang++-18 clang++-17 clang++-16
  clang++-15 clang++-14 DOC "clang++ with libFuzzer for the fuzz targets")

# The system VTK as the reader uses it: include folders and shared libraries of the imported
# targets, handed to the script (evaluated at generate time).
set(fuzzVtkIncludes "")
set(fuzzVtkLibs "")
foreach(t VTK::IOXML VTK::IOXMLParser VTK::IOCore VTK::CommonExecutionModel
          VTK::CommonDataModel VTK::CommonMisc VTK::CommonSystem VTK::CommonMath
          VTK::CommonTransforms VTK::CommonCore VTK::vtksys)
  if(TARGET ${t})
    list(APPEND fuzzVtkIncludes "$<TARGET_PROPERTY:${t},INTERFACE_INCLUDE_DIRECTORIES>")
    list(APPEND fuzzVtkLibs "$<TARGET_LINKER_FILE:${t}>")
  endif()
endforeach()
set(fuzzDir ${PROJECT_BINARY_DIR}/fuzz)
file(GENERATE OUTPUT ${fuzzDir}/fuzzConfig.sh CONTENT
"# Written by test/fuzz/CMakeLists.txt for runFuzzers.sh
CLANGXX='${PCISPH_FUZZ_CLANGXX}'
SOURCE_DIR='${PROJECT_SOURCE_DIR}'
FUZZ_DIR='${fuzzDir}'
VTK_INCLUDES='$<JOIN:$<REMOVE_DUPLICATES:${fuzzVtkIncludes}>, >'
VTK_LIBS='$<JOIN:${fuzzVtkLibs}, >'
")

set(fuzzSeconds 60)
if(DEFINED ENV{PCISPH_FUZZ_SECONDS})
  set(fuzzSeconds $ENV{PCISPH_FUZZ_SECONDS})
endif()
math(EXPR fuzzTimeout "4 * ${fuzzSeconds} + 900")

# cmake --build <build> --target pcisphFuzzers: build them without running.
add_custom_target(pcisphFuzzers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runFuzzers.sh ${fuzzDir}/fuzzConfig.sh --build-only
  USES_TERMINAL)
# Skipped (77) where clang++ with libFuzzer or make is missing.
add_test(NAME fuzz_Targets
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runFuzzers.sh ${fuzzDir}/fuzzConfig.sh)
set_tests_properties(fuzz_Targets PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77
  TIMEOUT ${fuzzTimeout})
