// A small 2D dam break with an adaptive step: PCISPH meets maxDensityError in at least 90%
// of the steps and no step ends above twice it, nothing blows up, the fluid stays above
// the floor. Most steps it does not meet end at 1.00-1.1% against 1%, the worst at 1.3%
// (CPU) and 1.6% (CUDA): which side of the limit they land on changes with the order of
// the sums (round-off), so their count moves by a few steps from build to build and
// between the backends, while a bound on every step does not.
#define BOOST_TEST_MODULE sphDamBreak
#include "SphTestSupport.hpp"

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

BOOST_AUTO_TEST_CASE(pcisphConvergesInMostSteps)
{
    const double dp = 0.01;
    // a 20 x 40 column at the left of a tank 60 dp wide with walls 150 dp high
    ParticleSet ps;
    ps.dimension = 2;
    ps.dp = dp;
    addLattice(ps, 2, dp, 20, 40, 1, {dp, dp, 0}, ParticleType::fluid);
    addLattice(ps, 2, dp, 66, 3, 1, {-2 * dp, -2 * dp, 0}, ParticleType::boundary);
    addLattice(ps, 2, dp, 3, 150, 1, {-2 * dp, dp, 0}, ParticleType::boundary);
    addLattice(ps, 2, dp, 3, 150, 1, {61 * dp, dp, 0}, ParticleType::boundary);
    SphSettings s = testSettings(2, dp);
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    int steps = 0, converged = 0, iterations = 0;
    double t = 0, maxSpeed = 0;
    while (t < 0.5) {
        const double dt = std::min(solver->stableDeltaT(0.4), 2e-3);
        const StepReport r = solver->step(dt);
        BOOST_REQUIRE(r.finite);
        BOOST_TEST(r.iterations >= s.minIterations);
        BOOST_TEST(r.iterations <= s.maxIterations);
        BOOST_TEST(r.converged == (r.maxDensityError <= s.maxDensityError));
        BOOST_TEST(r.maxDensityError < 2 * s.maxDensityError);
        ++steps;
        converged += r.converged;
        iterations += r.iterations;
        maxSpeed = std::max(maxSpeed, r.maxSpeed);
        t += dt;
    }
    BOOST_TEST_MESSAGE(steps << " steps, " << converged << " converged, mean iterations " << double(iterations) / steps
                             << ", max speed " << maxSpeed);
    BOOST_TEST(converged >= 0.9 * steps);
    // the front has run along the floor: the speed of a dam break, about sqrt(2 g H)
    BOOST_TEST(maxSpeed > 0.5 * std::sqrt(2 * 9.81 * 0.4));
    ParticleSet out;
    solver->download(out);
    double front = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (!out.isFluid(i)) continue;
        BOOST_TEST(out.y[i] > 0.f);
        front = std::max(front, double(out.x[i]));
    }
    BOOST_TEST(front > 0.4); // the surge reached the far half of the tank
}
