// The CUDA backend: SphSolver instantiated for Thrust's CUDA system (nvcc), and the
// device check used by cudaBackendAvailable.
#include <sstream>

#include "backends/BackendContract.hpp"
#include "backends/cuda/CudaBackend.cuh"
#include "sph/BackendEntry.hpp"
#include "sph/SphSolver.hpp"

namespace pcisph {

static_assert(checkBackend<CudaBackend>(), "CudaBackend must supply the backend contract");
static_assert(isLanes<WarpLanes<2>> && isLanes<WarpLanes<32>>,
              "WarpLanes must have size, rank(), sum(float) and sum(Real4)");

template class SphSolver<CudaBackend>;

bool cudaDeviceAvailable(std::string* whyNot)
{
    int count = 0;
    const cudaError_t e = cudaGetDeviceCount(&count);
    if (e != cudaSuccess || count == 0) {
        if (whyNot)
            *whyNot = e != cudaSuccess ? std::string("no CUDA device: ") + cudaGetErrorString(e)
                                       : std::string("no CUDA device");
        cudaGetLastError(); // clear the sticky error of the failed query
        return false;
    }
    return true;
}

int useCudaDevice(int index)
{
    int count = 0;
    cudaCheck(cudaGetDeviceCount(&count), "cudaGetDeviceCount");
    const int device = count > 0 ? index % count : 0;
    cudaCheck(cudaSetDevice(device), "cudaSetDevice");
    return device;
}

std::unique_ptr<ParticleSolver> makeCudaParticleSolver(const SphSettings& settings, const ParticleSet& initial)
{
    std::string why;
    if (!cudaDeviceAvailable(&why)) throw std::runtime_error("-backend cuda: " + why);
    // Check the memory first so that a case too large says how many particles would fit.
    std::size_t freeBytes = 0, totalBytes = 0;
    cudaCheck(cudaMemGetInfo(&freeBytes, &totalBytes), "cudaMemGetInfo");
    const double width = 1.5 * (settings.dimension == 3 ? 57 : 21) + 1;
    const double perParticle = 6 * 16 + 6 * 4 + 3 * 4 + 2 * 8 + 4 + 8 * 4 + 4 * width;
    const double needed = perParticle * double(initial.size());
    if (needed > 0.9 * double(freeBytes)) {
        std::ostringstream msg;
        msg << "the GPU has " << freeBytes / (1 << 20) << " MiB free: about "
            << std::size_t(0.9 * double(freeBytes) / perParticle) << " particles fit, the case has " << initial.size();
        throw std::runtime_error(msg.str());
    }
    try {
        return std::make_unique<SphSolver<CudaBackend>>(settings, initial);
    } catch (const thrust::system_error& e) {
        std::ostringstream msg;
        msg << "CUDA backend: " << e.what() << " (" << initial.size() << " particles; about "
            << std::size_t(0.9 * double(freeBytes) / perParticle) << " fit)";
        throw std::runtime_error(msg.str());
    }
}

} // namespace pcisph
