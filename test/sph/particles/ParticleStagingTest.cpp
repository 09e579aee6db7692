// ParticleStaging through download(request) and downloadLater: exactly the particles of the
// regions, and copies completed later (also on another thread) that hold the state of
// their own step.
#define BOOST_TEST_MODULE sphParticleStaging
#include "SphTestSupport.hpp"

#include <map>
#include <thread>

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

BOOST_AUTO_TEST_CASE(aRequestCopiesExactlyTheParticlesInItsRegions)
{
    // What function objects sample every step: the particles in the gauges' boxes, with the
    // same state as a full download.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    auto solver = makeParticleSolver(backendUnderTest(), s, tank2D(dp, 12, 10));
    for (int i = 0; i < 3; ++i) solver->step(1e-3);
    ParticleSet all, near;
    solver->download(all);
    const ParticleRequest request{{{{0.02, 0.0, -1}, {0.045, 0.2, 1}}, {{0.09, 0.03, -1}, {0.2, 0.055, 1}}}};
    const std::vector<Box>& boxes = request.regions;
    solver->download(request, near);
    auto inside = [&](const ParticleSet& ps, std::size_t i) {
        for (const auto& [lo, hi] : boxes)
            if (ps.x[i] >= float(lo.x) && ps.x[i] <= float(hi.x) && ps.y[i] >= float(lo.y) && ps.y[i] <= float(hi.y))
                return true;
        return false;
    };
    std::map<std::int64_t, std::size_t> expected;
    for (std::size_t i = 0; i < all.size(); ++i)
        if (inside(all, i)) expected[all.id[i]] = i;
    BOOST_TEST(!expected.empty());
    BOOST_TEST(near.size() == expected.size());
    BOOST_TEST(near.dimension == 2);
    BOOST_TEST(near.dp == dp);
    for (std::size_t k = 0; k < near.size(); ++k) {
        const auto it = expected.find(near.id[k]);
        BOOST_REQUIRE(it != expected.end());
        const std::size_t i = it->second;
        BOOST_TEST(near.x[k] == all.x[i]);
        BOOST_TEST(near.y[k] == all.y[i]);
        BOOST_TEST(near.uy[k] == all.uy[i]);
        BOOST_TEST(near.p[k] == all.p[i]);
        BOOST_TEST(near.rho[k] == all.rho[i]);
        BOOST_TEST(near.type[k] == all.type[i]);
    }
    // No regions: everything, as download().
    ParticleSet everything;
    solver->download(ParticleRequest{}, everything);
    BOOST_TEST(everything.size() == all.size());
}

BOOST_AUTO_TEST_CASE(aCopyCompletedLaterHoldsTheStateWhenItWasStarted)
{
    // downloadLater: the gauges' copy that pcisphFoam completes on its sampling thread
    // while the solver steps on. Two are staged: each holds the particles of its own step.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    auto solver = makeParticleSolver(backendUnderTest(), s, tank2D(dp, 12, 10));
    const ParticleRequest request{{{{0.0, 0.0, -1}, {0.06, 0.2, 1}}}};
    std::vector<ParticleSet> now(2);
    std::vector<std::unique_ptr<ParticleTransfer>> later;
    for (int k = 0; k < 2; ++k) {
        for (int i = 0; i < 3; ++i) solver->step(1e-3);
        solver->download(request, now[std::size_t(k)]);
        later.push_back(solver->downloadLater(request));
    }
    for (int i = 0; i < 3; ++i) solver->step(1e-3); // the particles move on meanwhile
    for (int k = 0; k < 2; ++k) {
        ParticleSet completed;
        later[std::size_t(k)]->complete(completed);
        const ParticleSet& expected = now[std::size_t(k)];
        BOOST_TEST_REQUIRE(completed.size() == expected.size());
        BOOST_TEST(!completed.empty());
        BOOST_TEST(completed.dimension == 2);
        for (std::size_t i = 0; i < completed.size(); ++i) {
            BOOST_TEST(completed.id[i] == expected.id[i]); // the same particles, in the same order
            BOOST_TEST(completed.y[i] == expected.y[i]);
            BOOST_TEST(completed.uy[i] == expected.uy[i]);
            BOOST_TEST(completed.p[i] == expected.p[i]);
        }
    }
    ParticleSet moved;
    solver->download(request, moved);
    bool differs = moved.size() != now[1].size();
    for (std::size_t i = 0; !differs && i < moved.size(); ++i) differs = moved.y[i] != now[1].y[i];
    BOOST_TEST(differs); // so the copies above are not simply the current state
}

BOOST_AUTO_TEST_CASE(aTransferCompletesOnAnotherThreadWhileTheSolverSteps)
{
    // The transfer needs nothing of the solver to complete: the sampling thread completes
    // it while the solver takes its next steps, and gets the case's format with it.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    auto solver = makeParticleSolver(backendUnderTest(), s, tank2D(dp, 12, 10));
    solver->step(1e-3);
    const ParticleRequest request{{{{0.0, 0.0, -1}, {0.08, 0.05, 1}}}};
    ParticleSet expected;
    solver->download(request, expected);
    std::unique_ptr<ParticleTransfer> later = solver->downloadLater(request);
    ParticleSet completed;
    std::thread sampler([&] { later->complete(completed); });
    for (int i = 0; i < 3; ++i) solver->step(1e-3);
    sampler.join();
    BOOST_TEST_REQUIRE(completed.size() == expected.size());
    BOOST_TEST(!completed.empty());
    BOOST_TEST(completed.dimension == 2);
    BOOST_TEST(completed.dp == dp);
    BOOST_TEST(completed.h == s.h());
    BOOST_TEST(completed.id == expected.id);
    BOOST_TEST(completed.x == expected.x);
    BOOST_TEST(completed.p == expected.p);
    BOOST_TEST(completed.rho == expected.rho);
}
