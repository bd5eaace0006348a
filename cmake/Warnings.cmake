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
  # Eigen switches to its own aligned allocator under ASan (__SANITIZE_ADDRESS__); objects shared
  # with the prebuilt libompl (which uses plain malloc, glibc being 16-byte aligned) would then be
  # freed by the other allocator. Keep the plain-malloc path, as the distribution's libraries do.
  target_compile_definitions(rmpb_options INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  target_compile_options(rmpb_options INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all>)
  target_link_options(rmpb_options INTERFACE -fsanitize=address,undefined)
endif()
