# rmpb_cuda: the CUDA backend (maps, ray policy, batched evaluation, whole trials on the device).
# Public headers include no CUDA headers; kernels live in src/*.cu, host glue in src/*.cpp.
add_library(rmpb_cuda
  src/gpu.cpp
  src/gpu_map.cpp
  src/gpu_ray_policy.cpp
  src/gpu_trials.cpp
  src/map_kernels.cu
  src/policy_kernels.cu
  src/trial_kernels.cu
  src/gpu_lidar.cpp
  src/lidar_kernels.cu
  src/gpu_chomp.cpp
  src/chomp_kernels.cu)
target_include_directories(rmpb_cuda PUBLIC include PRIVATE src)
# The CHOMP core shared with the CPU optimizer (rmpbench/planners/chomp_core.h, header only).
target_include_directories(rmpb_cuda PUBLIC ${CMAKE_SOURCE_DIR}/planners/include)
target_link_libraries(rmpb_cuda PUBLIC rmpb_map rmpb_worlds rmpb_core PRIVATE CUDA::cudart_static
                      rmpb_options)
foreach(lib rmpb_policy rmpb_lidar rmpb_sim)
  if(TARGET ${lib})
    target_link_libraries(rmpb_cuda PUBLIC ${lib})
  endif()
endforeach()
set_target_properties(rmpb_cuda PROPERTIES CUDA_SEPARABLE_COMPILATION OFF POSITION_INDEPENDENT_CODE ON)
# No fused multiply-add on either side: the shared RMPB_HD headers (closed_loop.h, the policy
# math, the flattened world) must round on the device as on the host.
target_compile_options(rmpb_cuda PRIVATE
  $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -lineinfo -Xptxas=-warn-spills -fmad=false>
  $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
