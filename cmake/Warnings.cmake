# rmpb_options: an interface target every rmpbench target links for warnings and sanitizers.
add_library(rmpb_options INTERFACE)
target_compile_options(rmpb_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wno-missing-field-initializers>)
if(RMPBENCH_WERROR)
  target_compile_options(rmpb_options INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()
if(RMPBENCH_NATIVE)
  target_compile_options(rmpb_options INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()
if(RMPBENCH_SANITIZE)
  target_compile_options(rmpb_options INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all>)
  target_link_options(rmpb_options INTERFACE -fsanitize=address,undefined)
endif()
