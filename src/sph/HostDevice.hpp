// PCISPH_HD: marks functions compiled for both the host and the CUDA device (empty for g++).
#pragma once

#if defined(__CUDACC__)
#define PCISPH_HD __host__ __device__
#else
#define PCISPH_HD
#endif
