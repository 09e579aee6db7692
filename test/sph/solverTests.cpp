// Solver tests on small sets: lattice density = rho0 (mass calibration), PCISPH delta
// against a hand computation, momentum conservation, removal of particles that leave the
// domain, NaN reporting, save/restore, the stable time step.
#define BOOST_TEST_MODULE sphSolver
#include "SphTestSupport.hpp"

#include <map>
#include <random>

#include "sph/kernels/SmoothingKernel.hpp"

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

namespace {

/// Whether particle i lies at least `margin` from every face of the box [lo, hi].
bool interior(const ParticleSet& ps, std::size_t i, Vec3 lo, Vec3 hi, double margin, int dim)
{
    const Vec3 x = ps.position(i);
    for (int a = 0; a < dim; ++a)
        if (x[a] < lo[a] + margin || x[a] > hi[a] - margin) return false;
    return true;
}

/// The Liu quartic, typed in again from physics.md in double precision.
double liuW(double r, double h, int dim)
{
    const double R = r / h;
    if (R >= 2) return 0;
    const double a = dim == 2 ? 15 / (7 * M_PI * h * h) : 315 / (208 * M_PI * h * h * h);
    return a * (2.0 / 3 - 9.0 / 8 * R * R + 19.0 / 24 * R * R * R - 5.0 / 32 * R * R * R * R);
}
double liuDW(double r, double h, int dim)
{
    const double R = r / h;
    if (R >= 2) return 0;
    const double a = dim == 2 ? 15 / (7 * M_PI * h * h) : 315 / (208 * M_PI * h * h * h);
    return a / h * (-9.0 / 4 * R + 19.0 / 8 * R * R - 5.0 / 8 * R * R * R);
}

} // namespace

BOOST_AUTO_TEST_CASE(interiorLatticeDensityIsRho0)
{
    // Mass calibration "lattice": m = rho0 / sum_j W_ij over a full lattice neighbourhood,
    // self included, so an interior lattice particle has rho0 exactly (to float round-off).
    for (const KernelType kernel : {KernelType::LiuQuartic, KernelType::cubicSpline, KernelType::WendlandC2})
        for (int dim : {2, 3})
        {
            const double dp = 0.01;
            SphSettings s = testSettings(dim, dp, 1e-6, {0, 0, 0});
            s.kernel = kernel;
            ParticleSet ps;
            ps.dimension = dim;
            const int n = dim == 2 ? 16 : 9;
            addLattice(ps, dim, dp, n, n, n, {0, 0, 0}, ParticleType::fluid);
            auto solver = makeParticleSolver(backendUnderTest(), s, ps);
            ParticleSet out;
            solver->download(out);
            int checked = 0;
            const Vec3 hi{(n - 1) * dp, (n - 1) * dp, (n - 1) * dp};
            for (std::size_t i = 0; i < out.size(); ++i)
            {
                if (!interior(out, i, {0, 0, 0}, hi, 2.4 * s.h(), dim)) continue;
                BOOST_TEST_INFO(nameOf(kernel) << " " << dim << "D particle " << out.id[i]);
                BOOST_TEST(out.rho[i] == 1000.f, boost::test_tools::tolerance(2e-6f));
                ++checked;
            }
            BOOST_TEST(checked > 0);
            // a corner particle has a quarter (2D) or eighth (3D) of the neighbourhood (and
            // the large self term)
            for (std::size_t i = 0; i < out.size(); ++i)
                if (out.id[i] == 0) BOOST_TEST(out.rho[i] < 0.7f * 1000.f);
        }
}

BOOST_AUTO_TEST_CASE(volumeCalibrationHasTheDocumentedBias)
{
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp, 1e-6, {0, 0, 0});
    s.massCalibration = MassCalibration::volume;
    ParticleSet ps;
    ps.dimension = 2;
    addLattice(ps, 2, dp, 16, 16, 1, {0, 0, 0}, ParticleType::fluid);
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    BOOST_TEST(solver->particleMass() == 1000 * dp * dp, boost::test_tools::tolerance(1e-12));
    // rho = m sum W = rho0 dp^2 sum W: the quadrature error of the lattice sum
    const double h = s.h();
    const double sumW = liuW(0, h, 2) + 4 * liuW(dp, h, 2) + 4 * liuW(std::sqrt(2.0) * dp, h, 2) +
                        4 * liuW(2 * dp, h, 2) + 8 * liuW(std::sqrt(5.0) * dp, h, 2);
    ParticleSet out;
    solver->download(out);
    for (std::size_t i = 0; i < out.size(); ++i)
        if (interior(out, i, {0, 0, 0}, {0.15, 0.15, 0}, 2.4 * h, 2))
            BOOST_TEST(out.rho[i] == float(1000 * dp * dp * sumW), boost::test_tools::tolerance(2e-6f));
}

BOOST_AUTO_TEST_CASE(wallsCompleteTheNeighbourhood)
{
    // Fluid next to a wall of boundary particles on the same lattice, and boundary
    // particles inside a thick wall, have rho0: the base density covers the boundary part.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp, 1e-6, {0, 0, 0});
    ParticleSet ps = tank2D(dp, 14, 10, 4);
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    ParticleSet out;
    solver->download(out);
    int fluidChecked = 0, boundaryChecked = 0;
    for (std::size_t i = 0; i < out.size(); ++i)
    {
        const Vec3 x = out.position(i);
        if (out.isFluid(i) && x.y < 1.5 * dp && x.x > 4 * dp && x.x < 11 * dp)
        {
            BOOST_TEST(out.rho[i] == 1000.f, boost::test_tools::tolerance(2e-6f));
            ++fluidChecked;
        }
        if (!out.isFluid(i) && std::abs(x.y) < 0.5 * dp && x.x > 4 * dp && x.x < 11 * dp)
        {
            BOOST_TEST(out.rho[i] == 1000.f, boost::test_tools::tolerance(2e-6f));
            ++boundaryChecked;
        }
    }
    BOOST_TEST(fluidChecked > 0);
    BOOST_TEST(boundaryChecked > 0);
}

BOOST_AUTO_TEST_CASE(boundaryParticlesWithoutFluidNeighboursCarryNoPressure)
{
    // The PCISPH correction updates only the boundary particles with fluid neighbours: in a
    // wall of 6 layers under a resting column, those farther than 2h from every fluid
    // particle show p = 0 and their base density; those next to the fluid carry the weight.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    ParticleSet ps = tank2D(dp, 14, 10, 6);
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    for (int k = 0; k < 5; ++k) solver->step(5e-4);
    ParticleSet out;
    solver->download(out);
    const double support = 2 * s.h();
    int far = 0, nearLoaded = 0;
    for (std::size_t i = 0; i < out.size(); ++i)
    {
        if (out.isFluid(i)) continue;
        double closest = 1e30;
        for (std::size_t j = 0; j < out.size(); ++j)
            if (out.isFluid(j)) closest = std::min(closest, norm(out.position(i) - out.position(j)));
        if (closest >= support)
        {
            BOOST_TEST(out.p[i] == 0.f);
            BOOST_TEST(out.rho[i] > 0.f);
            ++far;
        }
        else if (closest < dp * 1.01 && out.p[i] > 0.f)
            ++nearLoaded;
    }
    BOOST_TEST(far > 100);
    BOOST_TEST(nearLoaded > 10);
}

BOOST_AUTO_TEST_CASE(deltaMatchesAHandComputation)
{
    // delta = rho0^2 / (2 dt^2 m^2 sum_j |gradW_ij|^2) (sum gradW = 0 on a lattice), with the
    // neighbours of an interior lattice particle at hByDp = 1.15 listed by hand:
    // 2D: 4 at dp, 4 at sqrt2 dp, 4 at 2 dp, 8 at sqrt5 dp; 3D: 6, 12 at sqrt2, 8 at sqrt3,
    // 6 at 2, 24 at sqrt5.
    for (int dim : {2, 3})
    {
        const double dp = 0.01, dt = 5e-4, rho0 = 1000;
        SphSettings s = testSettings(dim, dp, 1e-6, {0, 0, 0});
        const double h = s.h();
        struct Shell { int count; double r; };
        const std::vector<Shell> shells = dim == 2
            ? std::vector<Shell>{{4, 1}, {4, std::sqrt(2.0)}, {4, 2}, {8, std::sqrt(5.0)}}
            : std::vector<Shell>{{6, 1}, {12, std::sqrt(2.0)}, {8, std::sqrt(3.0)}, {6, 2}, {24, std::sqrt(5.0)}};
        double sumW = liuW(0, h, dim), sumGrad2 = 0;
        for (const Shell& sh : shells)
        {
            sumW += sh.count * liuW(sh.r * dp, h, dim);
            sumGrad2 += sh.count * std::pow(liuDW(sh.r * dp, h, dim), 2);
        }
        const double m = rho0 / sumW;
        const double delta = rho0 * rho0 / (2 * dt * dt * m * m * sumGrad2);

        ParticleSet ps;
        ps.dimension = dim;
        addLattice(ps, dim, dp, 6, 6, 6, {0, 0, 0}, ParticleType::fluid);
        auto solver = makeParticleSolver(backendUnderTest(), s, ps);
        BOOST_TEST(solver->particleMass() == m, boost::test_tools::tolerance(1e-5));
        solver->step(dt);
        BOOST_TEST(solver->pcisphDelta() == delta, boost::test_tools::tolerance(1e-5));
        solver->step(2 * dt); // recomputed when dt changes
        BOOST_TEST(solver->pcisphDelta() == delta / 4, boost::test_tools::tolerance(1e-5));
    }
}

BOOST_AUTO_TEST_CASE(momentumIsConservedWithoutGravityAndWalls)
{
    for (const SolverMethod solverName : {SolverMethod::PCISPH, SolverMethod::WCSPH})
        for (const ViscosityModel viscosity : {ViscosityModel::laminar, ViscosityModel::artificial})
            for (int dim : {2, 3})
            {
                const double dp = 0.01;
                SphSettings s = testSettings(dim, dp, 1e-3, {0, 0, 0});
                s.solver = solverName;
                s.viscosity = viscosity;
                s.artificialAlpha = 0.1;
                s.soundSpeed = 10;
                ParticleSet ps;
                ps.dimension = dim;
                const int n = dim == 2 ? 14 : 7;
                addLattice(ps, dim, dp, n, n, n, {0, 0, 0}, ParticleType::fluid);
                std::mt19937 rng(3);
                std::normal_distribution<float> u(0, 0.2f);
                for (std::size_t i = 0; i < ps.size(); ++i)
                {
                    ps.ux[i] = u(rng);
                    ps.uy[i] = u(rng);
                    if (dim == 3) ps.uz[i] = u(rng);
                }
                auto solver = makeParticleSolver(backendUnderTest(), s, ps);
                const double m = solver->particleMass();
                ParticleSet out;
                solver->download(out);
                const Vec3 P0 = momentum(out, m);
                double scale = 0;
                for (std::size_t i = 0; i < out.size(); ++i) scale += m * norm(out.velocity(i));
                double maxIterations = 0;
                for (int step = 0; step < 40; ++step)
                {
                    const StepReport r = solver->step(2e-4);
                    BOOST_REQUIRE(r.finite);
                    maxIterations = std::max(maxIterations, double(r.iterations));
                }
                solver->download(out);
                const Vec3 P = momentum(out, m);
                // the state changed a lot (pressure acted), yet momentum did not
                BOOST_TEST_INFO(nameOf(solverName) << " " << nameOf(viscosity) << " " << dim << "D: P0 " << P0 << " P " << P);
                BOOST_TEST(norm(P - P0) < 2e-6 * scale);
                double change = 0;
                for (std::size_t i = 0; i < out.size(); ++i)
                    change += m * norm(out.velocity(i) - ps.velocity(std::size_t(out.id[i])));
                BOOST_TEST(change > 0.05 * scale);
            }
}

BOOST_AUTO_TEST_CASE(particleLeavingTheDomainIsRemovedAndCounted)
{
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp, 1e-6, {0, 0, 0});
    s.domainGiven = true;
    s.domainMin = {-0.1, -0.1, 0};
    s.domainMax = {0.3, 0.3, 0};
    ParticleSet ps;
    ps.dimension = 2;
    addLattice(ps, 2, dp, 8, 8, 1, {0, 0, 0}, ParticleType::fluid);
    ps.push_back({0.25, 0.05, 0}, {20, 0, 0}, 0, 1000, ParticleType::fluid, 1000); // flies out
    ps.push_back({0.5, 0.05, 0}, {0, 0, 0}, 0, 1000, ParticleType::fluid, 1001);   // starts outside
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    BOOST_TEST(solver->fluidCount() == 65u); // the one outside is dropped at the start
    std::int64_t removed = 0;
    for (int i = 0; i < 10; ++i)
    {
        const StepReport r = solver->step(1e-3);
        BOOST_TEST(r.finite);
        removed += r.removedParticles;
    }
    BOOST_TEST(removed == 1);
    BOOST_TEST(solver->fluidCount() == 64u);
    ParticleSet out;
    solver->download(out);
    BOOST_TEST(out.size() == 64u);
    for (auto id : out.id) BOOST_TEST(id < 64);
}

BOOST_AUTO_TEST_CASE(nonFiniteStateIsReportedWithTheParticle)
{
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    ParticleSet ps = tank2D(dp, 6, 6);
    ps.ux[10] = std::numeric_limits<float>::quiet_NaN();
    const std::int64_t badId = ps.id[10];
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    const StepReport r = solver->step(1e-4);
    BOOST_TEST(!r.finite);
    // The NaN velocity spreads to the neighbours through viscosity: all are reported.
    const auto bad = solver->badParticles(3);
    BOOST_TEST(bad.size() == 3u);
    for (const auto& b : bad) BOOST_TEST(b.what.find("not finite") != std::string::npos);
    bool found = false;
    for (const auto& b : solver->badParticles(10000)) found |= b.id == badId;
    BOOST_TEST(found);

    ParticleSet good = tank2D(dp, 6, 6);
    auto ok = makeParticleSolver(backendUnderTest(), s, good);
    BOOST_TEST(ok->step(1e-4).finite);
    BOOST_TEST(ok->badParticles(3).empty());
}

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
    for (const bool removal : {false, true})
    {
        ParticleSet ps = tank2D(dp, 8, 8);
        if (removal) ps.push_back({0.19, 0.15, 0}, {6, 0, 0}, 0, 1000, ParticleType::fluid, 5000); // out in the 2nd step
        auto solver = makeParticleSolver(backendUnderTest(), s, ps);
        solver->step(1e-3);
        ParticleSet before;
        solver->download(before);
        for (int attempt = 0; attempt < 2; ++attempt)
        {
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

BOOST_AUTO_TEST_CASE(stepsThatSortTheFluidAloneEqualStepsThatSortEverything)
{
    // A step sorts and moves only the fluid: the boundary keeps its place from the last full
    // sort. A restore makes the next step sort all particles again. Both orders are the
    // same (a stable sort by cell key of the same arrays), so the runs agree exactly.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    ParticleSet ps = tank2D(dp, 16, 8);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i)) ps.ux[i] = 0.8f; // slosh: particles change cells
    auto fluidOnly = makeParticleSolver(backendUnderTest(), s, ps);
    auto fullSorts = makeParticleSolver(backendUnderTest(), s, ps);
    for (int i = 0; i < 60; ++i)
    {
        fluidOnly->step(1e-3);
        fullSorts->saveState();
        fullSorts->restoreState();
        fullSorts->step(1e-3);
    }
    ParticleSet a, b;
    fluidOnly->download(a);
    fullSorts->download(b);
    BOOST_TEST(a.id == b.id);
    BOOST_TEST(a.x == b.x);
    BOOST_TEST(a.uy == b.uy);
    BOOST_TEST(a.p == b.p);
    // The fluid moved across cells (2h = 2.6 dp), so the order changed along the way.
    double moved = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        moved = std::max(moved, double(std::abs(a.x[i] - ps.x[std::size_t(a.id[i])])));
    BOOST_TEST(moved > 3 * dp);
}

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
            if (ps.x[i] >= float(lo.x) && ps.x[i] <= float(hi.x) && ps.y[i] >= float(lo.y) &&
                ps.y[i] <= float(hi.y))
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

BOOST_AUTO_TEST_CASE(stableDeltaTFollowsTheCriteria)
{
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp, 0, {0, -10, 0});
    ParticleSet ps;
    ps.dimension = 2;
    addLattice(ps, 2, dp, 5, 5, 1, {0, 0, 0}, ParticleType::fluid, {2, 0, 0});
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    const double h = s.h();
    // CFL: 0.4 h / 2 = 2.3e-3; force: 0.25 sqrt(h / 10) = 8.5e-3
    BOOST_TEST(solver->stableDeltaT(0.4) == 0.4 * h / 2, boost::test_tools::tolerance(1e-6));
    s.solver = SolverMethod::WCSPH;
    s.soundSpeed = 20;
    auto w = makeParticleSolver(backendUnderTest(), s, ps);
    BOOST_TEST(w->stableDeltaT(0.4) == 0.4 * h / 22, boost::test_tools::tolerance(1e-6));
}

BOOST_AUTO_TEST_CASE(pcisphStableDeltaTIgnoresThePressureItSolvesFor)
{
    // A block compressed to 0.95 dp at rest, no gravity: the first step's pressure
    // acceleration is large. For PCISPH it is the outcome of that step's dt (it would grow
    // as 1/dt^2 if dt shrank for it), so only the CFL on the speeds it made limits the next
    // step; WCSPH integrates it explicitly, so its force criterion applies.
    const double dp = 0.01;
    ParticleSet ps;
    ps.dimension = 2;
    addLattice(ps, 2, 0.95 * dp, 12, 12, 1, {0, 0, 0}, ParticleType::fluid);
    for (const SolverMethod solverName : {SolverMethod::PCISPH, SolverMethod::WCSPH})
    {
        SphSettings s = testSettings(2, dp, 0, {0, 0, 0});
        s.solver = solverName;
        s.soundSpeed = 20;
        auto solver = makeParticleSolver(backendUnderTest(), s, ps);
        const StepReport r = solver->step(1e-4);
        const double h = s.h();
        const double force = 0.25 * std::sqrt(h / r.maxAcceleration);
        const double cfl = 0.4 * h / r.maxSpeed;
        BOOST_TEST_MESSAGE(nameOf(solverName) << ": a " << r.maxAcceleration << " m/s2, |U| " << r.maxSpeed
                                      << " m/s, force criterion " << force << " s, CFL " << cfl << " s");
        BOOST_TEST(r.maxAcceleration > 100.0);
        if (solverName == SolverMethod::PCISPH)
            BOOST_TEST(solver->stableDeltaT(0.4) == cfl, boost::test_tools::tolerance(1e-6));
        else
            BOOST_TEST(solver->stableDeltaT(0.4) <= force * (1 + 1e-6));
    }
}

BOOST_AUTO_TEST_CASE(phaseTimesAccumulateOnlyWhenEnabled)
{
    const double dp = 0.01;
    auto solver = makeParticleSolver(backendUnderTest(), testSettings(2, dp), tank2D(dp, 10, 10));
    solver->step(1e-3);
    for (const auto& [name, ms] : solver->phaseTimes()) BOOST_TEST(ms == 0.0);
    solver->setPhaseTiming(true);
    for (int i = 0; i < 3; ++i) solver->step(1e-3);
    const auto t = solver->phaseTimes();
    BOOST_TEST(t.size() == 6u);
    double total = 0;
    for (const auto& [name, ms] : t) total += ms;
    BOOST_TEST(total > 0.0);
    solver->resetPhaseTimes();
    for (const auto& [name, ms] : solver->phaseTimes()) BOOST_TEST(ms == 0.0);
}

BOOST_AUTO_TEST_CASE(badSettingsAreRejected)
{
    const double dp = 0.01;
    ParticleSet ps = tank2D(dp, 4, 4);
    SphSettings s = testSettings(2, dp);
    BOOST_CHECK_THROW(kernelTypeFromName("gaussian"), InputError); // a kernel the settings cannot hold
    ParticleSet empty;
    empty.dimension = 2;
    BOOST_CHECK_THROW(makeParticleSolver(backendUnderTest(), s, empty), InputError);
    ParticleSet noFluid;
    noFluid.dimension = 2;
    addLattice(noFluid, 2, dp, 4, 4, 1, {0, 0, 0}, ParticleType::boundary);
    BOOST_CHECK_THROW(makeParticleSolver(backendUnderTest(), s, noFluid), InputError);
    s.periodic = {true, false, false};
    s.domainGiven = true;
    s.domainMin = {0, 0, 0};
    s.domainMax = {0.04, 0.1, 0}; // fewer than 3 cells of 2h along x
    BOOST_CHECK_THROW(makeParticleSolver(backendUnderTest(), s, ps), InputError);
    s = testSettings(2, dp, 1e-6, {0, 0, 0});
    s.solver = SolverMethod::WCSPH; // no gravity and no soundSpeed: c0 undefined
    BOOST_CHECK_THROW(makeParticleSolver(backendUnderTest(), s, ps), InputError);
}

BOOST_AUTO_TEST_CASE(threeDimensionalTankWithZUp)
{
    // Gravity along -z (physics.md: in 3D z is up): the water stays in the tank, compresses
    // by no more than the tolerance, and the bottom carries about rho0 g H.
    const double dp = 0.02;
    SphSettings s = testSettings(3, dp, 1e-6, {0, 0, -9.81});
    s.viscosity = ViscosityModel::artificial;
    s.artificialAlpha = 0.1;
    const int n = 6, nz = 8;
    auto solver = makeParticleSolver(backendUnderTest(), s, tank3D(dp, n, nz, 3, nz + 3));
    BOOST_TEST(solver->fluidCount() == std::size_t(n * n * nz));
    int converged = 0;
    const int steps = 150;
    for (int i = 0; i < steps; ++i)
    {
        const StepReport r = solver->step(std::min(2e-3, solver->stableDeltaT(0.4)));
        BOOST_REQUIRE(r.finite);
        converged += r.converged;
    }
    BOOST_TEST(converged >= 0.95 * steps);
    ParticleSet out;
    solver->download(out);
    double bottom = 0;
    int nBottom = 0;
    for (std::size_t i = 0; i < out.size(); ++i)
    {
        if (!out.isFluid(i)) continue;
        BOOST_TEST(out.z[i] > 0.f);
        BOOST_TEST(out.x[i] > 0.f);
        BOOST_TEST(out.x[i] < float((n + 1) * dp));
        if (out.z[i] < 2.5 * dp && out.x[i] > 2.5 * dp && out.x[i] < (n - 1.5) * dp &&
            out.y[i] > 2.5 * dp && out.y[i] < (n - 1.5) * dp)
        {
            bottom += out.p[i];
            ++nBottom;
        }
    }
    BOOST_REQUIRE(nBottom > 0);
    const double expected = 1000 * 9.81 * (nz + 0.5 - 1.5) * dp; // mean depth of rows 1-2
    BOOST_TEST_MESSAGE("bottom pressure " << bottom / nBottom << " Pa, rho g d " << expected);
    BOOST_TEST(std::abs(bottom / nBottom - expected) < 0.25 * expected); // a rough check after 0.3 s
}

BOOST_AUTO_TEST_CASE(startDensityErrorReportsTheInheritedCompression)
{
    // A lattice squeezed by 1% along x at rest: the step starts with that compression.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp, 1e-6, {0, 0, 0});
    ParticleSet ps;
    ps.dimension = 2;
    addLattice(ps, 2, dp, 16, 16, 1, {0, 0, 0}, ParticleType::fluid);
    // (Near the edges the Liu quartic's missing negative lobe leaves +0.17%.)
    auto relaxed = makeParticleSolver(backendUnderTest(), s, ps);
    const double e0 = relaxed->step(1e-4).startDensityError;
    BOOST_TEST(e0 < 0.0025);
    for (auto& x : ps.x) x *= 0.99f;
    auto squeezed = makeParticleSolver(backendUnderTest(), s, ps);
    const StepReport r = squeezed->step(1e-4);
    BOOST_TEST(r.startDensityError > e0 + 0.008);
    BOOST_TEST(r.startDensityError < e0 + 0.012);
}

BOOST_AUTO_TEST_CASE(aStepThatDoesNotConvergeLeavesTheCompressionItReports)
{
    // Sloshing water with a tolerance the few iterations allowed cannot reach: each step
    // that does not converge goes on with the pressure whose prediction it checked, so the
    // next step starts with the compression the report gave (within the support's edge:
    // the next list has the pairs that came within 2h during the step).
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    s.maxDensityError = 0.001;
    s.maxIterations = 3;
    ParticleSet ps = tank2D(dp, 16, 16);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i)) ps.ux[i] = 0.8f;
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    StepReport last = solver->step(2e-3);
    int failed = 0;
    double above = 0, below = 0; // the start compression against the report
    for (int i = 0; i < 80; ++i)
    {
        const StepReport r = solver->step(2e-3);
        BOOST_REQUIRE(r.finite);
        if (!last.converged)
        {
            ++failed;
            above = std::max(above, r.startDensityError - last.maxDensityError);
            below = std::max(below, last.maxDensityError - r.startDensityError);
        }
        last = r;
    }
    BOOST_TEST_MESSAGE(failed << " steps did not converge; the next start compression was up to " << above
                              << " above and " << below << " below the report");
    BOOST_TEST(failed > 40);
    BOOST_TEST(above < 1e-5);
    BOOST_TEST(below < 1e-3);
}

BOOST_AUTO_TEST_CASE(aFluidParticleInsideAWallIsRemovedAndNamed)
{
    // A tank at rest, with one fluid particle planted between the floor's surface layer
    // (y = 0) and the next (y = -dp): the static layers around it would keep it 18%
    // compressed for good, and every step from then on would miss maxDensityError.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    const int nx = 10, ny = 8;
    const ParticleSet clean = tank2D(dp, nx, ny);
    ParticleSet planted = clean;
    const std::int64_t trappedId = 9999;
    planted.push_back({4.5 * dp, -0.5 * dp, 0}, {}, 0.f, 1000.f, ParticleType::fluid, trappedId);

    auto reference = makeParticleSolver(backendUnderTest(), s, clean);
    auto solver = makeParticleSolver(backendUnderTest(), s, planted);
    BOOST_TEST(solver->fluidCount() == std::size_t(nx * ny + 1));

    const StepReport first = solver->step(1e-4);
    BOOST_TEST(first.removedParticles == 1);
    BOOST_TEST(first.removedInWalls == 1);
    BOOST_TEST(solver->fluidCount() == std::size_t(nx * ny));
    ParticleSet leftDomain, inWalls;
    solver->removedInLastStep(leftDomain, inWalls);
    BOOST_TEST(leftDomain.size() == 0u);
    BOOST_REQUIRE(inWalls.size() == 1u);
    BOOST_TEST(inWalls.id[0] == trappedId);
    BOOST_TEST(inWalls.y[0] < 0.f); // where it was: inside the floor

    // Its compression decides nothing: the steps converge as the clean tank's do.
    BOOST_TEST(first.converged);
    BOOST_TEST(first.maxDensityError < s.maxDensityError);
    for (int k = 0; k < 20; ++k)
    {
        const StepReport r = solver->step(1e-4);
        const StepReport c = reference->step(1e-4);
        BOOST_TEST(r.removedParticles == 0);
        BOOST_TEST(c.removedParticles == 0);
        BOOST_TEST(r.converged == c.converged);
    }
}

BOOST_AUTO_TEST_CASE(aFluidParticleCrowdedAgainstAWallStays)
{
    // Half a dp above the floor's surface layer, between it and the first fluid row: inside
    // the fluid's space, too close, but not in the wall. The pressure moves it; nothing is
    // removed.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    ParticleSet ps = tank2D(dp, 10, 8);
    const std::int64_t crowdedId = 9998;
    ps.push_back({6.5 * dp, 0.5 * dp, 0}, {}, 0.f, 1000.f, ParticleType::fluid, crowdedId);
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    for (int k = 0; k < 20; ++k) BOOST_TEST(solver->step(1e-4).removedParticles == 0);
    ParticleSet out;
    solver->download(out);
    bool kept = false;
    for (auto id : out.id) kept |= id == crowdedId;
    BOOST_TEST(kept);
}

// Two fluid particles pushed 0.05 dp apart inside a resting tank: the gradient of a bell-
// shaped kernel vanishes at r = 0, so with the kernel's own gradient the pair barely repels
// and keeps the +20% density of a doubled particle (the self term m W(0) twice); with
// pressureGradient ThomasCouchman the gradient is held at its peak inside r = 0.63 h and
// pushes the pair apart within a few steps. The first step does not converge and names a
// particle of the pair as the one with the largest error.
BOOST_AUTO_TEST_CASE(aCloselyPairedParticleSeparatesWithThomasCouchman)
{
    const double dp = 0.01;
    double separation[2] = {0, 0};
    for (int variant = 0; variant < 2; ++variant)
    {
        SphSettings s = testSettings(2, dp);
        s.pressureGradient = variant == 0 ? PressureGradient::kernel : PressureGradient::ThomasCouchman;
        ParticleSet ps = tank2D(dp, 20, 20);
        // particle (10, 10) of the fluid lattice next to (11, 10)
        std::size_t a = 0, b = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
        {
            if (!ps.isFluid(i)) continue;
            if (std::abs(ps.x[i] - 10 * dp) < 1e-6 && std::abs(ps.y[i] - 10 * dp) < 1e-6) a = i;
            if (std::abs(ps.x[i] - 11 * dp) < 1e-6 && std::abs(ps.y[i] - 10 * dp) < 1e-6) b = i;
        }
        BOOST_REQUIRE(a != b);
        ps.x[a] = float(ps.x[b] - 0.05 * dp);
        auto solver = makeParticleSolver(backendUnderTest(), s, ps);
        // The doubled particle's +20% is more than the first step removes: it does not
        // converge and names one of the pair, where it stands.
        const StepReport first = solver->step(5e-4);
        BOOST_TEST(!first.converged);
        BOOST_TEST((first.worstId == ps.id[a] || first.worstId == ps.id[b]));
        BOOST_TEST(norm(first.worstPosition - ps.position(b)) < 0.1 * dp);
        for (int step = 1; step < 30; ++step) BOOST_REQUIRE(solver->step(5e-4).finite);
        ParticleSet out;
        solver->download(out);
        Vec3 xa, xb;
        for (std::size_t i = 0; i < out.size(); ++i)
        {
            if (out.id[i] == ps.id[a]) xa = out.position(i);
            if (out.id[i] == ps.id[b]) xb = out.position(i);
        }
        separation[variant] = norm(xa - xb) / dp;
        BOOST_TEST_MESSAGE(nameOf(s.pressureGradient) << ": the pair is " << separation[variant] << " dp apart after 30 steps");
    }
    BOOST_TEST(separation[1] > 0.5);
    BOOST_TEST(separation[1] > 2 * separation[0]);
}
