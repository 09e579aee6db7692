// makeParticleSolver and cudaBackendAvailable: choose the backend library at run time; a
// binary built without CUDA answers Backend::cuda with a clear error.
#include <stdexcept>

#include "core/error/InputError.hpp"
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

Backend selectBackend(const std::string& name, std::string* whyNot)
{
    std::string why;
    const bool cudaHere = cudaBackendAvailable(&why);
    if (whyNot) *whyNot = cudaHere ? std::string() : why;
    if (name.empty()) return cudaHere ? Backend::cuda : Backend::cpu;
    if (name == "cpu") return Backend::cpu;
    if (name == "cuda") {
        if (!cudaHere) throw InputError("-backend cuda: " + why + "; use -backend cpu");
        return Backend::cuda;
    }
    throw InputError("-backend '" + name + "': expected cpu or cuda");
}

int useGpuOfLocalRank(int localRank)
{
#ifdef PCISPH_HAVE_CUDA
    return useCudaDevice(localRank);
#else
    (void)localRank;
    throw std::runtime_error("-backend cuda: this binary was built without the CUDA backend");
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
