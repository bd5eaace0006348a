add_executable(test_policy test_policy_math.cpp test_ray_policy.cpp test_presets.cpp
                           test_simd_math.cpp test_ray_avx512.cpp)
# test_simd_math checks internal kernels of rmpb_policy
target_include_directories(test_policy PRIVATE ${PROJECT_SOURCE_DIR}/lib/policy/src)
target_link_libraries(test_policy PRIVATE rmpb_policy rmpb_worlds rmpb_map rmpb_test_main)
gtest_discover_tests(test_policy)
