// Backend::forEachParticleWithMax on the CUDA backend (PassMaximumTestBody.hpp); skipped
// (exit 77) without a CUDA device.
#define BOOST_TEST_MODULE passMaximumCuda
#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <iostream>

#include "backends/cuda/CudaBackend.cuh"

namespace {
struct RequireDevice
{
    RequireDevice()
    {
        int count = 0;
        if (cudaGetDeviceCount(&count) != cudaSuccess || count == 0)
        {
            std::cout << "no CUDA device: skipped\n";
            std::exit(77);
        }
    }
};
} // namespace
BOOST_TEST_GLOBAL_FIXTURE(RequireDevice);

using TestBackend = pcisph::CudaBackend;
#include "PassMaximumTestBody.hpp"
