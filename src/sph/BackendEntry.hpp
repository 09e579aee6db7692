// The entry points each backend library defines (src/backends/*/instantiate.*), called by
// makeParticleSolver. Host-only declarations.
#pragma once

#include <memory>
#include <string>

#include "sph/ParticleSolver.hpp"

namespace pcisph {

/// The OpenMP (Thrust OMP system) solver; src/backends/omp/instantiate.cpp.
std::unique_ptr<ParticleSolver> makeOmpParticleSolver(const SphSettings&, const ParticleSet&);

/// Sets the OpenMP threads of the CPU backend; src/backends/omp/instantiate.cpp.
void setOmpThreads(int threads);

/// The CUDA solver; src/backends/cuda/instantiate.cu (only when built with CUDA).
std::unique_ptr<ParticleSolver> makeCudaParticleSolver(const SphSettings&, const ParticleSet&);

/// cudaGetDeviceCount > 0; whyNot gets the reason otherwise. Defined in the CUDA
/// translation unit.
bool cudaDeviceAvailable(std::string* whyNot);

/// Makes device `index` modulo the device count this process's CUDA device; returns the
/// device taken. Defined in the CUDA translation unit.
int useCudaDevice(int index);

} // namespace pcisph
