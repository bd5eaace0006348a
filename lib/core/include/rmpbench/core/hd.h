#pragma once
/// RMPB_HD marks functions shared by host and device code: compiled by nvcc as
/// __host__ __device__, and as plain inline C++ by the host compiler.
#if defined(__CUDACC__)
#define RMPB_HD __host__ __device__ __forceinline__
#else
#define RMPB_HD inline
#endif
