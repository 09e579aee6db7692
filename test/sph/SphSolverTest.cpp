// SphSolver on small sets: lattice density = rho0 (mass calibration), walls completing the
// neighbourhood, momentum conservation, NaN reporting, the stable time step, phase timing,
// bad settings, a 3D tank with z up, the compression a step inherits.
#define BOOST_TEST_MODULE sphSolver
#include "SphTestSupport.hpp"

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

/// The Liu quartic, typed in again from doc/physics.md (eqs. 1-3) in double precision.
double liuW(double r, double h, int dim)
{
    const double R = r / h;
    if (R >= 2) return 0;
    const double a = dim == 2 ? 15 / (7 * M_PI * h * h) : 315 / (208 * M_PI * h * h * h);
    return a * (2.0 / 3 - 9.0 / 8 * R * R + 19.0 / 24 * R * R * R - 5.0 / 32 * R * R * R * R);
}

} // namespace

BOOST_AUTO_TEST_CASE(interiorLatticeDensityIsRho0)
{
    // Mass calibration "lattice": m = rho0 / sum_j W_ij over a full lattice neighbourhood,
    // self included, so an interior lattice particle has rho0 exactly (to float round-off).
    for (const KernelType kernel : {KernelType::LiuQuartic, KernelType::cubicSpline, KernelType::WendlandC2})
        for (int dim : {2, 3}) {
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
            for (std::size_t i = 0; i < out.size(); ++i) {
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
    for (std::size_t i = 0; i < out.size(); ++i) {
        const Vec3 x = out.position(i);
        if (out.isFluid(i) && x.y < 1.5 * dp && x.x > 4 * dp && x.x < 11 * dp) {
            BOOST_TEST(out.rho[i] == 1000.f, boost::test_tools::tolerance(2e-6f));
            ++fluidChecked;
        }
        if (!out.isFluid(i) && std::abs(x.y) < 0.5 * dp && x.x > 4 * dp && x.x < 11 * dp) {
            BOOST_TEST(out.rho[i] == 1000.f, boost::test_tools::tolerance(2e-6f));
            ++boundaryChecked;
        }
    }
    BOOST_TEST(fluidChecked > 0);
    BOOST_TEST(boundaryChecked > 0);
}

BOOST_AUTO_TEST_CASE(momentumIsConservedWithoutGravityAndWalls)
{
    for (const SolverMethod solverName : {SolverMethod::PCISPH, SolverMethod::WCSPH})
        for (const ViscosityModel viscosity : {ViscosityModel::laminar, ViscosityModel::artificial})
            for (int dim : {2, 3}) {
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
                for (std::size_t i = 0; i < ps.size(); ++i) {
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
                for (int step = 0; step < 40; ++step) {
                    const StepReport r = solver->step(2e-4);
                    BOOST_REQUIRE(r.finite);
                    maxIterations = std::max(maxIterations, double(r.iterations));
                }
                solver->download(out);
                const Vec3 P = momentum(out, m);
                // the state changed a lot (pressure acted), yet momentum did not
                BOOST_TEST_INFO(nameOf(solverName)
                                << " " << nameOf(viscosity) << " " << dim << "D: P0 " << P0 << " P " << P);
                BOOST_TEST(norm(P - P0) < 2e-6 * scale);
                double change = 0;
                for (std::size_t i = 0; i < out.size(); ++i)
                    change += m * norm(out.velocity(i) - ps.velocity(std::size_t(out.id[i])));
                BOOST_TEST(change > 0.05 * scale);
            }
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

BOOST_AUTO_TEST_CASE(aDomainThatCutsAWallIsRejected)
{
    // tank2D's walls have 3 layers, the outermost at x, y = -2 dp: a domain from -1.5 dp
    // would strip it off the floor and both side walls.
    const double dp = 0.01;
    const ParticleSet ps = tank2D(dp, 6, 4);
    SphSettings s = testSettings(2, dp);
    s.domainGiven = true;
    s.domainLine = 21;
    s.domainMin = {-1.5 * dp, -1.5 * dp, 0};
    s.domainMax = {1, 1, 0};
    std::string what;
    try {
        makeParticleSolver(backendUnderTest(), s, ps);
    } catch (const InputError& e) {
        what = e.what();
    }
    BOOST_TEST_MESSAGE(what);
    BOOST_TEST(what.find("system/sphSolution") != std::string::npos);
    BOOST_TEST(what.find("line 21") != std::string::npos);
    BOOST_TEST(what.find("boundary particles lie outside the domain") != std::string::npos);
    // One that holds the outer layers is fine.
    s.domainMin = {-2 * dp, -2 * dp, 0};
    BOOST_CHECK_NO_THROW(makeParticleSolver(backendUnderTest(), s, ps));
}

BOOST_AUTO_TEST_CASE(threeDimensionalTankWithZUp)
{
    // Gravity along -z (doc/physics.md, Notation: in 3D z is up): the water stays in the tank, compresses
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
    for (int i = 0; i < steps; ++i) {
        const StepReport r = solver->step(std::min(2e-3, solver->stableDeltaT(0.4)));
        BOOST_REQUIRE(r.finite);
        converged += r.converged;
    }
    BOOST_TEST(converged >= 0.95 * steps);
    ParticleSet out;
    solver->download(out);
    double bottom = 0;
    int nBottom = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (!out.isFluid(i)) continue;
        BOOST_TEST(out.z[i] > 0.f);
        BOOST_TEST(out.x[i] > 0.f);
        BOOST_TEST(out.x[i] < float((n + 1) * dp));
        if (out.z[i] < 2.5 * dp && out.x[i] > 2.5 * dp && out.x[i] < (n - 1.5) * dp && out.y[i] > 2.5 * dp &&
            out.y[i] < (n - 1.5) * dp) {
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
