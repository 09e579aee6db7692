# -DPCISPH_SANITIZE=ON: AddressSanitizer and UndefinedBehaviorSanitizer on every host target
# (a Debug build without CUDA: nvcc's device code cannot be instrumented). CI builds it in
# build-asan/ and runs the unit label with halt_on_error=1 (.ci/run):
#   ASAN_OPTIONS=halt_on_error=1 UBSAN_OPTIONS=halt_on_error=1:suppressions=cmake/ubsan.supp
#   LSAN_OPTIONS=suppressions=test/fuzz/lsan.supp ctest -L unit
option(PCISPH_SANITIZE "Build with -fsanitize=address,undefined (host code, CUDA off)" OFF)
if(PCISPH_SANITIZE)
  if(PCISPH_ENABLE_CUDA)
    message(FATAL_ERROR "PCISPH_SANITIZE=ON needs -DPCISPH_ENABLE_CUDA=OFF")
  endif()
  # UBSan's checks stay recoverable so that cmake/ubsan.supp can suppress the library's; run
  # with UBSAN_OPTIONS=halt_on_error=1 to stop at the first report that is not suppressed.
  set(pcisphSanitizeFlags -fsanitize=address,undefined -fno-omit-frame-pointer)
  add_compile_options(${pcisphSanitizeFlags})
  add_link_options(-fsanitize=address,undefined)
endif()
