// A tank from the lattice generator (generateParticles, as blockParticles makes it) whose
// floor and right wall lie off the lattice, a fraction of dp from the nearest nodes: the
// first step inherits no compression worth an iteration. A fluid node kept dp/2 to dp from
// a wall's surface layer would start a whole layer next to that wall compressed, and the
// first steps would need up to maxIterations each.
#define BOOST_TEST_MODULE sphGeneratedLattice
#include <memory>

#include "SphTestSupport.hpp"
#include "geometry/BlockParticles.hpp"
#include "geometry/Shape.hpp"

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

namespace {

/// A 2D tank [0, width] x [floor, 1] (walls xmin, xmax, ymin) with water up to 0.3 m, on
/// the lattice of spacing dp through the origin.
ParticleSet generatedTank(double dp, double floor, double width)
{
    BlockSpec s;
    s.dimension = 2;
    s.dp = dp;
    s.g = {0, -9.81, 0};
    s.haveG = true;
    s.file = "system/blockParticlesDict";
    Region water;
    water.name = "water";
    water.shape = std::make_shared<BoxShape>(Vec3{0, floor, 0}, Vec3{0.4, 0.3, 0}, 2);
    water.role = RegionRole::fluid;
    s.regions.push_back(water);
    Region tank;
    tank.name = "tank";
    tank.shape = std::make_shared<BoxShape>(Vec3{0, floor, 0}, Vec3{width, 1, 0}, 2);
    tank.role = RegionRole::boundary;
    tank.solid = SolidSide::outside;
    tank.faces = {true, true, true, false, false, false};
    s.regions.push_back(tank);
    return generateParticles(s).particles;
}

/// The first step of a tank at rest: its compression at the start and its iterations.
StepReport firstStep(const ParticleSet& ps, double dp)
{
    auto solver = makeParticleSolver(backendUnderTest(), testSettings(2, dp), ps);
    return solver->step(1e-3);
}

} // namespace

BOOST_AUTO_TEST_CASE(wallsOffTheLatticeLeaveNoCompressedLayer)
{
    const double dp = 0.02;
    // On the lattice: the floor at 0, the fluid's right column at 0.4, the wall at 1.
    const StepReport onLattice = firstStep(generatedTank(dp, 0, 1), dp);
    // Off it: the floor 0.556 dp below the node row y = 0 and the right wall 0.667 dp
    // beyond the column x = 0.4 (the water touches it).
    const StepReport offLattice = firstStep(generatedTank(dp, -0.556 * dp, 0.4 + 0.667 * dp), dp);
    BOOST_TEST_MESSAGE("compression at the start: on the lattice " << onLattice.startDensityError << ", off it "
                                                                   << offLattice.startDensityError);
    const SphSettings s = testSettings(2, dp);
    BOOST_TEST(onLattice.startDensityError < s.maxDensityError);
    BOOST_TEST(offLattice.startDensityError < s.maxDensityError);
    BOOST_TEST(offLattice.converged);
    BOOST_TEST(offLattice.iterations <= s.minIterations + 1);
}
