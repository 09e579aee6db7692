// The CPU backend: SphSolver instantiated for Thrust's OpenMP system (g++ -fopenmp).
#include "backends/BackendContract.hpp"
#include "backends/omp/OmpBackend.hpp"
#include "sph/BackendEntry.hpp"
#include "sph/SphSolver.hpp"

namespace pcisph {

static_assert(checkBackend<OmpBackend>(), "OmpBackend must supply the backend contract");

template class SphSolver<OmpBackend>;

std::unique_ptr<ParticleSolver> makeOmpParticleSolver(const SphSettings& settings, const ParticleSet& initial)
{
    return std::make_unique<SphSolver<OmpBackend>>(settings, initial);
}

void setOmpThreads(int threads) { omp_set_num_threads(threads); }

} // namespace pcisph
