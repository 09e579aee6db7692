// RequireCudaDevice: a Boost.Test global fixture for tests compiled with nvcc against the
// CUDA backend's header alone (not pcisphSph): without a device the executable exits 77,
// which CTest reports as skipped.
#pragma once

#include <cstdlib>
#include <iostream>

#include <cuda_runtime.h>

struct RequireCudaDevice
{
    RequireCudaDevice()
    {
        int count = 0;
        if (cudaGetDeviceCount(&count) != cudaSuccess || count == 0) {
            std::cout << "no CUDA device: skipped\n";
            std::exit(77);
        }
    }
};
