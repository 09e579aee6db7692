# Our own code builds without warnings at -Wall -Wextra.
add_library(pcisph_warnings INTERFACE)
target_compile_options(pcisph_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>
  $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra>)
option(PCISPH_WERROR "Treat warnings in our own code as errors" OFF)
if(PCISPH_WERROR)
  target_compile_options(pcisph_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()
