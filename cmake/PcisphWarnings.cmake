# Our own code builds without warnings at -Wall -Wextra, host and CUDA alike.
add_library(pcisph_warnings INTERFACE)
target_compile_options(pcisph_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>
  $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra>)

# CI turns every warning into an error: g++'s in host code and in the host side of .cu files
# (-Xcompiler), and nvcc's own front-end diagnostics (-Werror=all-warnings).
option(PCISPH_WERROR "Treat warnings in our own code as errors" OFF)
if(PCISPH_WERROR)
  target_compile_options(pcisph_warnings INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-Werror>
    $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Werror -Werror=all-warnings>)
endif()
