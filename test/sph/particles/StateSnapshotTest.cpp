// StateSnapshot through saveState / restoreState: restored steps, a restored step that
// removed particles, and a restore that gives back exactly the saved state.
#define BOOST_TEST_MODULE sphStateSnapshot
#include "SphTestSupport.hpp"

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

BOOST_AUTO_TEST_CASE(restoreStateUndoesSteps)
{
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    auto solver = makeParticleSolver(backendUnderTest(), s, tank2D(dp, 8, 8));
    solver->step(1e-3);
    solver->saveState();
    ParticleSet before, after;
    solver->download(before);
    for (int i = 0; i < 5; ++i) solver->step(1e-3);
    solver->restoreState();
    solver->download(after);
    BOOST_TEST(before.x == after.x);
    BOOST_TEST(before.uy == after.uy);
    BOOST_TEST(before.id == after.id);
    BOOST_TEST(before.p == after.p);
}

BOOST_AUTO_TEST_CASE(restoreStateUndoesOneStepAlsoOneThatRemovedParticles)
{
    // The state before a step is kept partly where the step's own reorder leaves it; a
    // restore after one step, also one that removed a particle (which reorders all
    // particles again), gives back that state exactly, boundary included, and a second
    // restore gives it again.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    s.domainGiven = true;
    s.domainMin = {-0.1, -0.1, 0};
    s.domainMax = {0.2, 0.2, 0};
    for (const bool removal : {false, true}) {
        ParticleSet ps = tank2D(dp, 8, 8);
        if (removal)
            ps.push_back({0.19, 0.15, 0}, {6, 0, 0}, 0, 1000, ParticleType::fluid, 5000); // out in the 2nd step
        auto solver = makeParticleSolver(backendUnderTest(), s, ps);
        solver->step(1e-3);
        ParticleSet before;
        solver->download(before);
        for (int attempt = 0; attempt < 2; ++attempt) {
            solver->saveState();
            const StepReport r = solver->step(1e-3);
            BOOST_TEST(r.removedParticles == (removal ? 1 : 0));
            solver->restoreState();
            ParticleSet after;
            solver->download(after);
            BOOST_TEST(after.size() == before.size());
            BOOST_TEST(before.id == after.id);
            BOOST_TEST(before.x == after.x);
            BOOST_TEST(before.uy == after.uy);
            BOOST_TEST(before.p == after.p);
            BOOST_TEST(before.rho == after.rho);
            BOOST_TEST(before.type == after.type);
        }
        // A retry after a restore takes the same step as the first try.
        solver->saveState();
        const StepReport again = solver->step(1e-3);
        BOOST_TEST(again.removedParticles == (removal ? 1 : 0));
        solver->restoreState();
        solver->restoreState();
        ParticleSet twice;
        solver->download(twice);
        BOOST_TEST(before.x == twice.x);
        BOOST_TEST(before.id == twice.id);
    }
}

BOOST_AUTO_TEST_CASE(aRetriedStepEqualsItsFirstTry)
{
    // What the snapshot gives back is the whole state the step starts from: the retry of a
    // step after a restore makes the same particles, bit for bit, and the same report.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    auto solver = makeParticleSolver(backendUnderTest(), s, tank2D(dp, 10, 8));
    for (int i = 0; i < 3; ++i) solver->step(1e-3);
    solver->saveState();
    const StepReport first = solver->step(1e-3);
    ParticleSet firstState;
    solver->download(firstState);
    solver->restoreState();
    const StepReport retry = solver->step(1e-3);
    ParticleSet retryState;
    solver->download(retryState);
    BOOST_TEST(first.iterations == retry.iterations);
    BOOST_TEST(first.maxDensityError == retry.maxDensityError);
    BOOST_TEST(first.startDensityError == retry.startDensityError);
    BOOST_TEST(firstState.id == retryState.id);
    BOOST_TEST(firstState.x == retryState.x);
    BOOST_TEST(firstState.y == retryState.y);
    BOOST_TEST(firstState.ux == retryState.ux);
    BOOST_TEST(firstState.uy == retryState.uy);
    BOOST_TEST(firstState.p == retryState.p);
    BOOST_TEST(firstState.rho == retryState.rho);
    BOOST_TEST(solver->stableDeltaT(0.4) > 0.0);
}

BOOST_AUTO_TEST_CASE(aRestoreWithoutASaveChangesNothing)
{
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    auto solver = makeParticleSolver(backendUnderTest(), s, tank2D(dp, 6, 6));
    solver->step(1e-3);
    ParticleSet before, after;
    solver->download(before);
    const double dtBefore = solver->stableDeltaT(0.4);
    solver->restoreState();
    solver->download(after);
    BOOST_TEST(before.x == after.x);
    BOOST_TEST(before.id == after.id);
    BOOST_TEST(before.p == after.p);
    BOOST_TEST(solver->stableDeltaT(0.4) == dtBefore);
}
