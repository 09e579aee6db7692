// Backend::forEachParticleWithMax and AsyncMax on the CUDA backend (PassMaximumTestBody.hpp); skipped
// (exit 77) without a CUDA device.
#define BOOST_TEST_MODULE passMaximumCuda
#include <boost/test/unit_test.hpp>

#include "RequireCudaDevice.cuh"
#include "backends/cuda/CudaBackend.cuh"

BOOST_TEST_GLOBAL_FIXTURE(RequireCudaDevice);

using TestBackend = pcisph::CudaBackend;
#include "PassMaximumTestBody.hpp"
