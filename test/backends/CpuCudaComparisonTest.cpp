// CPU vs CUDA: the same small 2D dam break for 200 steps on both backends, with the
// paper's walls and with free-slip walls of extrapolated pressure; positions must agree
// within 1% of dp RMS (float round-off differs between the backends, the physics must
// not). Skipped (exit 77) without a CUDA device.
#define BOOST_TEST_MODULE cpuCudaComparison
#include <boost/test/unit_test.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>

#include "RequireCuda.hpp"
#include "sph/ParticleSolver.hpp"

using namespace pcisph;

namespace {

/// A 2D dam break: a 20 x 40 column in a 60 x 50 tank, dp = 0.01, walls of 3 layers.
ParticleSet damBreak(double dp)
{
    ParticleSet ps;
    ps.dimension = 2;
    std::int64_t id = 0;
    auto add = [&](double x, double y, ParticleType t) { ps.push_back({x, y, 0}, {}, 0, 1000, t, id++); };
    for (int i = 1; i <= 20; ++i)
        for (int j = 1; j <= 40; ++j) add(i * dp, j * dp, ParticleType::fluid);
    for (int i = -2; i <= 63; ++i)
        for (int j = -2; j <= 0; ++j) add(i * dp, j * dp, ParticleType::boundary);
    for (int j = 1; j <= 50; ++j)
        for (int k = 0; k < 3; ++k) {
            add(-k * dp, j * dp, ParticleType::boundary);
            add((61 + k) * dp, j * dp, ParticleType::boundary);
        }
    return ps;
}

/// The two backends' fluid positions after 200 steps of the dam break with settings s.
void compareBackends(SphSettings s)
{
    const double dp = 0.01, dt = 5e-4;
    s.dimension = 2;
    s.dp = dp;
    s.g = {0, -9.81, 0};
    const ParticleSet initial = damBreak(dp);
    auto cpu = makeParticleSolver(Backend::cpu, s, initial);
    auto gpu = makeParticleSolver(Backend::cuda, s, initial);
    BOOST_TEST(cpu->particleMass() == gpu->particleMass());
    std::cout << "backends: " << cpu->backendDescription() << " / " << gpu->backendDescription() << '\n';
    double cpuMs = 0, gpuMs = 0;
    int cpuIterations = 0, gpuIterations = 0;
    for (int step = 0; step < 200; ++step) {
        auto t0 = std::chrono::steady_clock::now();
        const StepReport a = cpu->step(dt);
        auto t1 = std::chrono::steady_clock::now();
        const StepReport b = gpu->step(dt);
        auto t2 = std::chrono::steady_clock::now();
        cpuMs += std::chrono::duration<double, std::milli>(t1 - t0).count();
        gpuMs += std::chrono::duration<double, std::milli>(t2 - t1).count();
        BOOST_REQUIRE(a.finite);
        BOOST_REQUIRE(b.finite);
        cpuIterations += a.iterations;
        gpuIterations += b.iterations;
    }
    ParticleSet pa, pb;
    cpu->download(pa);
    gpu->download(pb);
    BOOST_REQUIRE(pa.size() == pb.size());
    std::map<std::int64_t, std::size_t> index;
    for (std::size_t i = 0; i < pb.size(); ++i) index[pb.id[i]] = i;
    double sum2 = 0, maxMove = 0;
    std::size_t fluid = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) {
        if (!pa.isFluid(i)) continue;
        const std::size_t j = index.at(pa.id[i]);
        const Vec3 d = pa.position(i) - pb.position(j);
        sum2 += dot(d, d);
        const std::int64_t id = pa.id[i];
        maxMove = std::max(maxMove, norm(pa.position(i) - initial.position(std::size_t(id))));
        ++fluid;
    }
    const double rms = std::sqrt(sum2 / double(fluid));
    std::cout << "200 steps: RMS position difference " << rms / dp << " dp, fluid moved up to " << maxMove / dp
              << " dp; iterations cpu " << cpuIterations << " cuda " << gpuIterations << "; ms/step cpu " << cpuMs / 200
              << " cuda " << gpuMs / 200 << '\n';
    BOOST_TEST(maxMove > 2 * dp); // the column did collapse
    BOOST_TEST(rms < 0.01 * dp);
}

} // namespace

BOOST_TEST_GLOBAL_FIXTURE(RequireCuda);

BOOST_AUTO_TEST_CASE(damBreak200StepsAgree) { compareBackends(SphSettings{}); }

BOOST_AUTO_TEST_CASE(damBreak200StepsAgreeWithFreeSlipExtrapolatedWalls)
{
    SphSettings s;
    s.wallSlip = WallSlip::freeSlip;
    s.wallPressure = WallPressure::extrapolated;
    compareBackends(s);
}
