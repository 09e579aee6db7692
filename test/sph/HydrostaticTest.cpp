// Hydrostatic tank (2D): after settling, pressure vs depth within 5% of rho0 g d away from
// the surface and floor layers, |U| below 1% of sqrt(g H), no fluid through a wall, mass
// conserved exactly; PCISPH and WCSPH give the same pressure profile within 5%.
#define BOOST_TEST_MODULE sphHydrostatic
#include "SphTestSupport.hpp"

#include <map>

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

namespace {

const double dp = 0.01;
const int nx = 16, ny = 20; // fluid columns and rows: H = 0.2 m
const double H = ny * dp;   // free surface at y ~ (ny + 0.5) dp above the floor y = 0
const double g = 9.81;

struct Settled
{
    std::map<int, double> pressureByRow; ///< mean p of the fluid particles of a lattice row
    double maxSpeed = 0;
    bool throughWall = false;
    std::size_t fluid = 0;
    double fluidMass = 0;
    int steps = 0;
    int convergedSteps = 0;
};

Settled settle(SolverMethod solverName, double endTime)
{
    SphSettings s = testSettings(2, dp, 1e-6, {0, -g, 0});
    s.solver = solverName;
    s.viscosity = ViscosityModel::artificial; // damps the start-up sloshing quickly
    s.artificialAlpha = 0.2;
    // A tighter tolerance than the default 1%: the PCISPH pressure of one step is only as
    // good as its density error (at 1% single steps scatter by about 15%).
    s.maxDensityError = 0.003;
    s.maxIterations = 30;
    ParticleSet ps = tank2D(dp, nx, ny, 3);
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    Settled out;
    const double mass0 = solver->particleMass() * double(solver->fluidCount());
    // The settled pressure: the time average over the last quarter, sampled every 4 steps.
    std::map<int, std::pair<double, int>> rows;
    ParticleSet state;
    double t = 0;
    while (t < endTime - 1e-12) {
        double dt = std::min(solver->stableDeltaT(0.4), solverName == SolverMethod::PCISPH ? 2e-3 : 1e-3);
        dt = std::min(dt, endTime - t);
        const StepReport r = solver->step(dt);
        BOOST_REQUIRE(r.finite);
        out.convergedSteps += r.converged;
        ++out.steps;
        t += dt;
        const bool last = t >= endTime - 1e-12;
        if (t < 0.75 * endTime || (out.steps % 4 && !last)) continue;
        solver->download(state);
        out.fluid = 0;
        for (std::size_t i = 0; i < state.size(); ++i) {
            if (!state.isFluid(i)) continue;
            ++out.fluid;
            const Vec3 x = state.position(i);
            if (last) out.maxSpeed = std::max(out.maxSpeed, norm(state.velocity(i)));
            if (x.x <= 0 || x.x >= (nx + 1) * dp || x.y <= 0) out.throughWall = true;
            const int row = int(std::lround(x.y / dp));
            rows[row].first += state.p[i];
            rows[row].second += 1;
        }
    }
    for (const auto& [row, v] : rows) out.pressureByRow[row] = v.first / v.second;
    out.fluidMass = solver->particleMass() * double(solver->fluidCount());
    BOOST_TEST(out.fluidMass == mass0); // exactly: no particle created or lost
    return out;
}

/// The PCISPH tank after 1 s, computed once for both test cases.
const Settled& pcisphSettled()
{
    static const Settled r = settle(SolverMethod::PCISPH, 1.0);
    return r;
}

/// rho0 g d at the mean height of a lattice row; the surface lies half a spacing above the
/// top row (the top particles carry the volume up to it).
double hydrostatic(int row) { return 1000 * g * ((ny + 0.5) * dp - row * dp); }

} // namespace

BOOST_AUTO_TEST_CASE(pcisphTankSettlesToHydrostaticPressure)
{
    const Settled& r = pcisphSettled();
    BOOST_TEST(r.fluid == std::size_t(nx * ny));
    BOOST_TEST(!r.throughWall);
    BOOST_TEST(r.maxSpeed < 0.01 * std::sqrt(g * H));
    int checked = 0;
    for (const auto& [row, p] : r.pressureByRow) {
        if (row < 4 || row > ny - 4) continue; // away from the floor and surface layers
        BOOST_TEST_INFO("row " << row << " p " << p << " rho g d " << hydrostatic(row));
        BOOST_TEST(std::abs(p - hydrostatic(row)) < 0.05 * hydrostatic(row));
        ++checked;
    }
    BOOST_TEST(checked > 8);
    BOOST_TEST(r.convergedSteps >= 0.95 * r.steps);
}

BOOST_AUTO_TEST_CASE(wcsphAndPcisphGiveTheSameProfile)
{
    const Settled& p = pcisphSettled();
    const Settled w = settle(SolverMethod::WCSPH, 1.0);
    BOOST_TEST(!w.throughWall);
    int checked = 0;
    for (const auto& [row, pp] : p.pressureByRow) {
        if (row < 4 || row > ny - 4) continue;
        const double pw = w.pressureByRow.at(row);
        BOOST_TEST_INFO("row " << row << " PCISPH " << pp << " WCSPH " << pw);
        BOOST_TEST(std::abs(pw - pp) < 0.05 * hydrostatic(row));
        ++checked;
    }
    BOOST_TEST(checked > 8);
}
