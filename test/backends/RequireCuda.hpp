// RequireCuda: a Boost.Test global fixture for the tests of the CUDA backend; without the
// backend or a device the executable exits 77, which CTest reports as skipped.
#pragma once

#include <cstdlib>
#include <iostream>
#include <string>

#include "sph/ParticleSolver.hpp"

struct RequireCuda
{
    RequireCuda()
    {
        std::string why;
        if (!pcisph::cudaBackendAvailable(&why)) {
            std::cout << "CUDA backend not available (" << why << "): skipped\n";
            std::exit(77);
        }
    }
};
