// Backend choice: the CPU backend always works; Backend::cuda without the CUDA backend
// or without a device answers with a clear error instead of crashing.
#define BOOST_TEST_MODULE backendSelection
#include <boost/test/unit_test.hpp>

#include <stdexcept>

#include "sph/ParticleSolver.hpp"

using namespace pcisph;

namespace {

ParticleSet smallSet()
{
    ParticleSet ps;
    ps.dimension = 2;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) ps.push_back({i * 0.01, j * 0.01, 0}, {}, 0, 1000, ParticleType::fluid, i * 5 + j);
    return ps;
}

SphSettings settings()
{
    SphSettings s;
    s.dimension = 2;
    s.dp = 0.01;
    return s;
}

} // namespace

BOOST_AUTO_TEST_CASE(cpuBackendDescribesItself)
{
    auto solver = makeParticleSolver(Backend::cpu, settings(), smallSet());
    BOOST_TEST(solver->backendDescription().find("OpenMP") != std::string::npos);
    BOOST_TEST(solver->fluidCount() == 25u);
}

BOOST_AUTO_TEST_CASE(cudaWithoutDeviceOrBuildIsAClearError)
{
    std::string why;
    const bool available = cudaBackendAvailable(&why);
#ifndef PCISPH_HAVE_CUDA
    BOOST_TEST(!available);
    BOOST_TEST(why.find("without") != std::string::npos);
#endif
    if (available) return; // a GPU machine: nothing to check here
    BOOST_TEST(!why.empty());
    try {
        makeParticleSolver(Backend::cuda, settings(), smallSet());
        BOOST_ERROR("Backend::cuda should have been refused");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        BOOST_TEST_MESSAGE(what);
        BOOST_TEST(what.find("cuda") != std::string::npos);
    }
}
