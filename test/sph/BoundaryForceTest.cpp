// The force of the fluid on the boundary particles (keepBoundaryForces, the forces function
// object): in a still 2D tank the side wall carries rho g H^2 / 2 per unit width and the
// floor the water's weight; in a moving flow the force on the walls is minus the walls' terms
// on the fluid (action and reaction), with noSlip and freeSlip walls, PCISPH and WCSPH; a
// download narrowed to some ids (keepBoundaryForcesOf) holds those, with the same forces.
#define BOOST_TEST_MODULE sphBoundaryForce
#include "SphTestSupport.hpp"

#include <cstdint>
#include <map>

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

namespace {

const double g = 9.81;

Vec3 sum(const std::vector<Vec3>& v)
{
    Vec3 s;
    for (const Vec3& a : v) s = s + a;
    return s;
}

/// The tank of HydrostaticTest at dp = H / 40: its side wall (x beyond the fluid) and floor
/// (y below it), the mean force on each over the settled last 0.2 s (N per m of depth).
struct SettledTank
{
    static constexpr int nx = 40, ny = 40;
    static constexpr double H = 0.2, dp = H / ny;
    SphSettings settings;
    Vec3 sideWall, floor;
    double weight = 0;            ///< N m g, N per m
    Vec3 lastSideWall, lastFloor; ///< of the last step
    ParticleSet finalState;       ///< after the last step

    Vec3 sideWallOf(const BoundaryForces& f) const
    {
        Vec3 s;
        for (std::size_t b = 0; b < f.size(); ++b)
            if (f.position[b].x > (nx + 0.5) * dp) s = s + f.pressure[b] + f.viscous[b];
        return s;
    }
    Vec3 floorOf(const BoundaryForces& f) const
    {
        Vec3 s;
        for (std::size_t b = 0; b < f.size(); ++b)
            if (f.position[b].y < 0.5 * dp) s = s + f.pressure[b] + f.viscous[b];
        return s;
    }

    SettledTank()
    {
        settings = testSettings(2, dp, 1e-6, {0, -g, 0});
        settings.viscosity = ViscosityModel::artificial; // damps the start-up sloshing quickly
        settings.artificialAlpha = 0.2;
        settings.maxDensityError = 0.003;
        settings.maxIterations = 30;
        const ParticleSet ps = tank2D(dp, nx, ny, 3);
        auto solver = makeParticleSolver(backendUnderTest(), settings, ps);
        solver->keepBoundaryForces(true);
        weight = solver->particleMass() * double(solver->fluidCount()) * g;
        const double endTime = 1.0;
        int samples = 0;
        BoundaryForces f;
        for (double t = 0; t < endTime - 1e-12;) {
            const double dt = std::min({solver->stableDeltaT(0.4), 2e-3, endTime - t});
            BOOST_REQUIRE(solver->step(dt).finite);
            t += dt;
            if (t < endTime - 0.2) continue;
            solver->downloadBoundaryForces(f);
            BOOST_REQUIRE(f.size() > 0u && f.size() < solver->boundaryCount()); // the wetted ones
            lastSideWall = sideWallOf(f);
            lastFloor = floorOf(f);
            sideWall = sideWall + lastSideWall;
            floor = floor + lastFloor;
            ++samples;
        }
        sideWall = sideWall / samples;
        floor = floor / samples;
        solver->download(finalState);
    }
};

/// Settled once for the test cases that read it.
const SettledTank& settledTank()
{
    static const SettledTank tank;
    return tank;
}

} // namespace

BOOST_AUTO_TEST_CASE(stillTankWallsCarryTheHydrostaticLoad)
{
    const SettledTank& tank = settledTank();
    // The depth over which the water's pressure acts: from the fluid's lower edge (half a
    // spacing above the floor's surface layer) up to its top row, whose pressure is zero (a
    // particle at a free surface is under-dense, its pressure clamped at 0). The water's
    // volume reaches half a spacing higher, ny dp: against that depth the wall carries
    // (1 - 1/(2 ny))^2 as much, 2.5% less at ny = 40.
    const double dp = SettledTank::dp;
    const double H = (SettledTank::ny - 0.5) * dp;
    const double side = 1000 * g * H * H / 2;
    const double volumeDepth = SettledTank::ny * dp;
    BOOST_TEST_MESSAGE("side wall " << tank.sideWall.x << " N/m (rho g H^2/2 = " << side << " for H = " << H << " m, "
                                    << 1000 * g * volumeDepth * volumeDepth / 2 << " for H = " << volumeDepth
                                    << " m), floor " << tank.floor.y << " N/m (weight " << tank.weight << ")");
    BOOST_TEST(std::abs(tank.sideWall.x - side) < 0.02 * side);
    BOOST_TEST(std::abs(-tank.floor.y - tank.weight) < 0.01 * tank.weight);
    // The walls push the water up: the force on them is down.
    BOOST_TEST(tank.floor.y < 0);
}

namespace {

/// A column of water released in a tank: after `steps` steps, the force on the boundary of
/// the next step and the walls' terms on the fluid in that step, m (v_new - v_old) / dt - m g
/// summed over the fluid (the fluid's own pair terms cancel pairwise).
void checkActionAndReaction(SphSettings s, int steps)
{
    const double dp = 0.01;
    const ParticleSet ps = tank2D(dp, 30, 15, 3);
    // The column: only the left half of the water, so that it moves.
    ParticleSet column;
    column.dimension = 2;
    column.dp = dp;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (!ps.isFluid(i) || ps.x[i] < 12 * dp)
            column.push_back(ps.position(i), ps.velocity(i), ps.p[i], ps.rho[i], ParticleType(ps.type[i]), ps.id[i]);
    auto solver = makeParticleSolver(backendUnderTest(), s, column);
    solver->keepBoundaryForces(true);
    for (int k = 0; k < steps; ++k) BOOST_REQUIRE(solver->step(std::min(solver->stableDeltaT(0.4), 1e-3)).finite);
    ParticleSet before, after;
    solver->download(before);
    const double dt = std::min(solver->stableDeltaT(0.4), 1e-3);
    BOOST_REQUIRE(solver->step(dt).finite);
    solver->download(after);
    BOOST_REQUIRE(solver->fluidCount() == before.count(ParticleType::fluid)); // none left
    const double m = solver->particleMass();
    std::map<std::int64_t, Vec3> v0;
    for (std::size_t i = 0; i < before.size(); ++i)
        if (before.isFluid(i)) v0[before.id[i]] = before.velocity(i);
    Vec3 wallOnFluid;
    double scale = 0;
    for (std::size_t i = 0; i < after.size(); ++i) {
        if (!after.isFluid(i)) continue;
        const Vec3 dv = after.velocity(i) - v0.at(after.id[i]);
        wallOnFluid = wallOnFluid + (m / dt) * dv - m * s.g;
        scale += m * norm(dv) / dt;
    }
    BoundaryForces f;
    solver->downloadBoundaryForces(f);
    const Vec3 pressure = sum(f.pressure), viscous = sum(f.viscous);
    const Vec3 onWalls = pressure + viscous;
    BOOST_TEST_MESSAGE("force on the walls " << onWalls << " (pressure " << pressure << ", viscous " << viscous
                                             << "), the walls' terms on the fluid " << wallOnFluid);
    // Round-off: the float velocities and the sums of a few thousand pair terms.
    for (int a = 0; a < 2; ++a) BOOST_TEST(std::abs(onWalls[a] + wallOnFluid[a]) < 1e-4 * scale);
    BOOST_TEST(norm(onWalls) > 0.1 * m * double(solver->fluidCount()) * g); // the flow presses on them
    if (s.wallSlip == WallSlip::freeSlip) BOOST_TEST(norm(viscous) == 0.0);
    else BOOST_TEST(norm(viscous) > 0.0);
}

} // namespace

BOOST_AUTO_TEST_CASE(forceOnTheWallsIsMinusTheWallTermsOnTheFluid)
{
    SphSettings s = testSettings(2, 0.01, 1e-3, {0, -g, 0}); // a viscous fluid: a viscous force to see
    checkActionAndReaction(s, 60);
    s.wallSlip = WallSlip::freeSlip;
    checkActionAndReaction(s, 60);
    s.wallSlip = WallSlip::noSlip;
    s.wallPressure = WallPressure::extrapolated;
    checkActionAndReaction(s, 60);
    s.wallPressure = WallPressure::density;
    s.viscosity = ViscosityModel::artificial;
    s.solver = SolverMethod::WCSPH;
    checkActionAndReaction(s, 120);
    s.wallPressure = WallPressure::extrapolated;
    checkActionAndReaction(s, 120);
}

BOOST_AUTO_TEST_CASE(forcesOfAWrittenStateAgreeWithTheRun)
{
    // evaluateBoundaryForces on the state after the last step, as a written time holds it
    // (what sampleGauges does), against the forces the run kept in that step: still water
    // hardly moves in a step, so they agree closely.
    const SettledTank& tank = settledTank();
    SphSettings s = tank.settings;
    auto solver = makeParticleSolver(Backend::cpu, s, tank.finalState);
    solver->evaluateBoundaryForces();
    BoundaryForces f;
    solver->downloadBoundaryForces(f);
    const Vec3 side = tank.sideWallOf(f), floor = tank.floorOf(f);
    BOOST_TEST_MESSAGE("written state: side wall " << side.x << ", floor " << floor.y << "; in the run "
                                                   << tank.lastSideWall.x << ", " << tank.lastFloor.y);
    BOOST_TEST(std::abs(side.x - tank.lastSideWall.x) < 0.01 * std::abs(tank.lastSideWall.x));
    BOOST_TEST(std::abs(floor.y - tank.lastFloor.y) < 0.01 * std::abs(tank.lastFloor.y));
}

BOOST_AUTO_TEST_CASE(narrowedDownloadHoldsTheWantedParticlesWithTheirForces)
{
    // The column of checkActionAndReaction after a few steps; the wanted ids are those of
    // the boundary particles left of the tank's middle (floor and left wall), every second.
    const double dp = 0.01;
    const ParticleSet ps = tank2D(dp, 30, 15, 3);
    auto solver = makeParticleSolver(backendUnderTest(), testSettings(2, dp, 1e-6, {0, -g, 0}), ps);
    solver->keepBoundaryForces(true);
    for (int k = 0; k < 5; ++k) BOOST_REQUIRE(solver->step(1e-3).finite);
    BoundaryForces all, some;
    solver->downloadBoundaryForces(all);
    std::vector<std::uint8_t> wanted;
    std::size_t expected = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.isFluid(i) || ps.x[i] > 15 * dp || ps.id[i] % 2 != 0) continue;
        const auto id = std::size_t(ps.id[i]);
        if (wanted.size() <= id) wanted.resize(id + 1, 0);
        wanted[id] = 1;
    }
    std::map<std::int64_t, std::size_t> allAt;
    for (std::size_t b = 0; b < all.size(); ++b) {
        allAt[all.id[b]] = b;
        const auto id = std::size_t(all.id[b]);
        if (id < wanted.size() && wanted[id]) ++expected;
    }
    solver->keepBoundaryForcesOf(wanted);
    solver->downloadBoundaryForces(some);
    BOOST_TEST_MESSAGE(some.size() << " of " << all.size() << " wetted boundary particles wanted");
    BOOST_REQUIRE(expected > 0u);
    BOOST_TEST(expected < all.size());
    BOOST_TEST(some.size() == expected);
    for (std::size_t b = 0; b < some.size(); ++b) {
        const auto id = std::size_t(some.id[b]);
        BOOST_REQUIRE(id < wanted.size());
        BOOST_TEST(wanted[id] == 1);
        const std::size_t a = allAt.at(some.id[b]);
        for (int c = 0; c < 3; ++c) {
            BOOST_TEST(some.pressure[b][c] == all.pressure[a][c]);
            BOOST_TEST(some.viscous[b][c] == all.viscous[a][c]);
            BOOST_TEST(some.position[b][c] == all.position[a][c]);
        }
    }
    // An empty list wants them all again.
    solver->keepBoundaryForcesOf({});
    solver->downloadBoundaryForces(some);
    BOOST_TEST(some.size() == all.size());
}
