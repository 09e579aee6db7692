// Out of device memory on the CUDA backend: a case that cannot fit says how many particles
// would, and an allocation that fails during the run (here the neighbour list growing)
// names the phase and the particle count, as an error, not a crash. The test takes the
// device's free memory itself (cudaMalloc) to make the shortage. Skipped (exit 77) without
// a CUDA device.
#define BOOST_TEST_MODULE cudaMemory
#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <cuda_runtime.h>

#include "RequireCuda.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/SolverInspection.hpp"

using namespace pcisph;

namespace {

/// Takes device memory until about `leaveBytes` are free; frees it again when destroyed.
class MemoryHog
{
public:
    explicit MemoryHog(std::size_t leaveBytes)
    {
        for (std::size_t chunk :
             {std::size_t(1) << 30, std::size_t(64) << 20, std::size_t(4) << 20, std::size_t(1) << 20})
            for (;;) {
                std::size_t freeBytes = 0, total = 0;
                cudaMemGetInfo(&freeBytes, &total);
                if (freeBytes < leaveBytes + chunk) break;
                void* p = nullptr;
                if (cudaMalloc(&p, chunk) != cudaSuccess) {
                    cudaGetLastError();
                    break;
                }
                blocks_.push_back(p);
            }
    }
    ~MemoryHog()
    {
        for (void* p : blocks_) cudaFree(p);
    }
    MemoryHog(const MemoryHog&) = delete;
    MemoryHog& operator=(const MemoryHog&) = delete;

private:
    std::vector<void*> blocks_;
};

/// A 2D block of water resting on a 3-layer floor, nx x ny fluid particles at dp.
ParticleSet pool(int nx, int ny, double dp)
{
    ParticleSet ps;
    ps.dimension = 2;
    std::int64_t id = 0;
    for (int i = 0; i < nx; ++i) {
        for (int j = 1; j <= ny; ++j) ps.push_back({i * dp, j * dp, 0}, {}, 0, 1000, ParticleType::fluid, id++);
        for (int j = -2; j <= 0; ++j) ps.push_back({i * dp, j * dp, 0}, {}, 0, 1000, ParticleType::boundary, id++);
    }
    return ps;
}

SphSettings settings2D(double dp)
{
    SphSettings s;
    s.dimension = 2;
    s.dp = dp;
    s.periodic = {true, false, false};
    return s;
}

std::string messageOf(const std::function<void()>& f)
{
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

} // namespace

BOOST_TEST_GLOBAL_FIXTURE(RequireCuda);

BOOST_AUTO_TEST_CASE(aCaseLargerThanTheFreeMemorySaysHowManyParticlesFit)
{
    const double dp = 0.01;
    const ParticleSet ps = pool(1000, 1000, dp); // 1,003,000 particles
    MemoryHog hog(std::size_t(150) << 20);
    const std::string what = messageOf([&] { makeParticleSolver(Backend::cuda, settings2D(dp), ps); });
    BOOST_TEST_MESSAGE(what);
    BOOST_TEST(what.find("particles fit") != std::string::npos);
    BOOST_TEST(what.find("MiB free") != std::string::npos);
    BOOST_TEST(what.find(std::to_string(ps.size())) != std::string::npos);
}

BOOST_AUTO_TEST_CASE(runningOutOfMemoryDuringAStepNamesThePhase)
{
    const double dp = 0.01;
    const ParticleSet ps = pool(500, 300, dp); // 151,500 particles
    auto solver = makeParticleSolver(Backend::cuda, settings2D(dp), ps);
    auto* inspect = dynamic_cast<SolverInspection*>(solver.get());
    BOOST_REQUIRE(inspect);
    // A list far too narrow must regrow in the first step, with (almost) no memory left.
    inspect->setNeighbourListWidth(2);
    std::string what;
    {
        MemoryHog hog(std::size_t(2) << 20);
        what = messageOf([&] { solver->step(1e-4); });
    }
    BOOST_TEST_MESSAGE(what);
    BOOST_TEST(what.find("in the 'neighbour list and density' phase: out of memory") != std::string::npos);
    BOOST_TEST(what.find(std::to_string(ps.size()) + " particles") != std::string::npos);
}
