// makeParticleSolver and cudaBackendAvailable: choose the backend library at run time; a
// binary built without CUDA answers Backend::cuda with a clear error.
#include <stdexcept>

#include "sph/BackendEntry.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

bool cudaBackendAvailable(std::string* whyNot)
{
#ifdef PCISPH_HAVE_CUDA
    return cudaDeviceAvailable(whyNot);
#else
    if (whyNot) *whyNot = "this pcisphFoam was built without the CUDA backend";
    return false;
#endif
}

void setCpuThreads(int threads)
{
    if (threads < 1) throw std::invalid_argument("the CPU backend needs at least one thread");
    setOmpThreads(threads);
}

std::unique_ptr<ParticleSolver> makeParticleSolver(Backend backend, const SphSettings& settings,
                                                   const ParticleSet& initial)
{
    if (backend == Backend::cpu) return makeOmpParticleSolver(settings, initial);
#ifdef PCISPH_HAVE_CUDA
    return makeCudaParticleSolver(settings, initial);
#else
    throw std::runtime_error("-backend cuda: this binary was built without the CUDA backend "
                             "(configure with CUDA available and -DPCISPH_ENABLE_CUDA=ON)");
#endif
}

} // namespace pcisph
