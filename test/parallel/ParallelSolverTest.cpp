// ParallelSolver on the ranks mpiexec starts (2 or 3), on the CPU backend: a water column
// thrown against the far wall of a tank, so that its particles cross the cuts every few
// steps. The parallel run gives the serial run's particles bit for bit; its step's solver is
// set up once for the whole run (no rebalance) and between steps only the fluid near the
// cuts comes to the host; a step retried after restoreState (GuardedStep's retry, on every
// rank together) across a migration, and across a rebalance that sets a solver up afresh,
// gives the same particles as the run without retries.
#define BOOST_TEST_MODULE parallel_ParallelSolver
#include <boost/test/unit_test.hpp>

#include "MpiTestSession.hpp"
#include "TankCase.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <numeric>
#include <vector>

#include "parallel/DecomposeSettings.hpp"
#include "parallel/MpiCommunicator.hpp"
#include "parallel/ParallelSolver.hpp"
#include "sph/ParticleSolver.hpp"

using namespace pcisph;

namespace {

using test::MpiFixture;
using test::world;

using test::cuts;
using test::dt;
using test::settings;
using test::steps;
using test::tank;

/// The particles by id.
ParticleSet byId(const ParticleSet& ps)
{
    std::vector<std::size_t> order(ps.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&ps](std::size_t a, std::size_t b) { return ps.id[a] < ps.id[b]; });
    ParticleSet out;
    for (std::size_t i : order)
        out.push_back(ps.position(i), Vec3{ps.ux[i], ps.uy[i], ps.uz[i]}, ps.p[i], ps.rho[i], ParticleType(ps.type[i]),
                      ps.id[i]);
    return out;
}

void expectSame(const ParticleSet& a, const ParticleSet& b)
{
    BOOST_REQUIRE_EQUAL(a.size(), b.size());
    BOOST_TEST(a.id == b.id, boost::test_tools::per_element());
    BOOST_TEST(a.x == b.x, boost::test_tools::per_element());
    BOOST_TEST(a.y == b.y, boost::test_tools::per_element());
    BOOST_TEST(a.ux == b.ux, boost::test_tools::per_element());
    BOOST_TEST(a.uy == b.uy, boost::test_tools::per_element());
    BOOST_TEST(a.p == b.p, boost::test_tools::per_element());
}

/// The serial run's particles after `steps` steps, by id (run once).
const ParticleSet& serialRun()
{
    static const ParticleSet particles = [] {
        std::unique_ptr<ParticleSolver> solver = makeParticleSolver(Backend::cpu, settings(), tank());
        for (int n = 0; n < steps; ++n) solver->step(dt);
        ParticleSet out;
        solver->download(out);
        return byId(out);
    }();
    return particles;
}

/// The parallel run's particles on rank 0 (by id), retrying every `retryEvery`-th step
/// (0: none) after a step of 3 dt, as GuardedStep does after a step that failed.
ParticleSet parallelRun(bool balance, int retryEvery, ParallelSolver::Traffic* traffic = nullptr)
{
    Communicator& comm = world();
    ParallelSolver solver(Backend::cpu, settings(), cuts(comm.size(), balance), comm,
                          comm.master() ? tank() : ParticleSet(), nullptr);
    for (int n = 0; n < steps; ++n) {
        solver.saveState();
        if (retryEvery > 0 && n % retryEvery == 1) {
            solver.step(3 * dt);
            solver.restoreState();
            solver.restoreState(); // GuardedStep may restore twice (to name the lost particles)
        }
        solver.step(dt);
    }
    if (traffic) *traffic = solver.traffic();
    ParticleSet out;
    solver.download(out);
    return byId(out);
}

} // namespace

BOOST_TEST_GLOBAL_FIXTURE(MpiFixture);

BOOST_AUTO_TEST_CASE(the_serial_run_s_particles_with_the_solver_set_up_once)
{
    ParallelSolver::Traffic traffic;
    const ParticleSet parallel = parallelRun(false, 0, &traffic);
    if (world().master()) expectSame(serialRun(), parallel);
    const double particles = double(tank().size());
    BOOST_TEST_MESSAGE("set-ups " << traffic.setUps << ", steps " << traffic.steps << ", changed rank "
                                  << traffic.migrated << ", to the host between steps " << traffic.exported / steps
                                  << " a step of " << particles);
    BOOST_TEST(traffic.setUps == 1);
    BOOST_TEST(traffic.steps == steps);
    // The column crosses the cuts: particles change rank in many steps, yet between steps
    // only the fluid of a band around the cuts comes to the host (the column is 30 particles
    // wide, the band on either side of a cut 4.6), never a boundary particle.
    const double fluid = double(tank().count(ParticleType::fluid));
    BOOST_TEST(traffic.migrated >= 20);
    BOOST_TEST(traffic.exported / steps < 0.75 * fluid);
    BOOST_TEST(traffic.exported > 0);
}

BOOST_AUTO_TEST_CASE(a_retried_step_across_a_migration_gives_the_same_particles)
{
    ParallelSolver::Traffic traffic;
    const ParticleSet retried = parallelRun(false, 3, &traffic);
    if (world().master()) expectSame(serialRun(), retried);
    BOOST_TEST(traffic.setUps == 1);
}

BOOST_AUTO_TEST_CASE(a_retried_step_across_a_rebalance_gives_the_same_particles)
{
    ParallelSolver::Traffic straight, retried;
    const ParticleSet a = parallelRun(true, 0, &straight);
    const ParticleSet b = parallelRun(true, 2, &retried);
    if (world().master()) {
        expectSame(serialRun(), a);
        expectSame(a, b);
    }
    // The balance moved the bounds, and each move set a solver up afresh.
    BOOST_TEST(straight.setUps > 1);
    BOOST_TEST(straight.setUps < steps / 4 + 2);
}
