add_library(rmpb_policy src/presets.cpp src/ray_policy.cpp src/pair_policy.cpp src/ray_simd_sse2.cpp
            src/ray_simd_avx2.cpp src/ray_simd_avx512.cpp)
target_include_directories(rmpb_policy PUBLIC include)
target_link_libraries(rmpb_policy PUBLIC rmpb_map rmpb_core)
# The SIMD kernels must round exactly like the scalar code (no fused multiply-add), also under
# RMPBENCH_NATIVE (-march=native enables FMA; GCC contracts by default).
target_compile_options(rmpb_policy PRIVATE -ffp-contract=off)
