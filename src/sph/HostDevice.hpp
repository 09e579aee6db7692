// PCISPH_HD: marks functions compiled for both the host and the CUDA device (empty for g++).
#pragma once

#if defined(__CUDACC__)
#define PCISPH_HD __host__ __device__
#else
#define PCISPH_HD
#endif

// Unrolls a neighbour loop so that the loads of several neighbours are in flight together
// (the passes wait on memory latency, not bandwidth).
#if defined(__CUDA_ARCH__)
#define PCISPH_UNROLL_NEIGHBOURS _Pragma("unroll 4")
#elif defined(__CUDACC__) // the host side of a CUDA translation unit: not a hot path
#define PCISPH_UNROLL_NEIGHBOURS
#elif defined(__GNUC__) && !defined(__clang__)
#define PCISPH_UNROLL_NEIGHBOURS _Pragma("GCC unroll 4")
#else
#define PCISPH_UNROLL_NEIGHBOURS
#endif
