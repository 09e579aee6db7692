// checkParticles' checks: a clean lattice passes with the lattice's neighbour counts; a
// planted overlap, NaN or out-of-domain particle is found and named; the time step estimate.
#define BOOST_TEST_MODULE geometry_ParticleCheck
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <sstream>

#include "geometry/BlockParticles.hpp"
#include "geometry/ParticleCheck.hpp"

using namespace pcisph;

namespace {
/// A 2D water block [0,2] x [0,1] at dp 0.05 in a tank open at the top.
ParticleSet tankParticles()
{
    BlockSpec s;
    s.dimension = 2;
    s.dp = 0.05;
    Region w;
    w.name = "water";
    w.role = RegionRole::fluid;
    w.shape = std::make_shared<BoxShape>(Vec3{0, 0, 0}, Vec3{2, 1, 0}, 2);
    Region t;
    t.name = "tank";
    t.role = RegionRole::boundary;
    t.solid = SolidSide::outside;
    t.faces = {true, true, true, false, false, false};
    t.shape = std::make_shared<BoxShape>(Vec3{0, 0, 0}, Vec3{2, 1.5, 0}, 2);
    s.regions = {w, t};
    return generateParticles(s).particles;
}

CheckOptions options2D()
{
    CheckOptions o;
    o.g = {0, -9.81, 0};
    return o;
}
} // namespace

BOOST_AUTO_TEST_CASE(cleanLatticePasses)
{
    const ParticleSet ps = tankParticles();
    const CheckReport r = checkParticles(ps, options2D());
    BOOST_TEST(r.ok());
    BOOST_TEST(r.fluid == 39u * 20u);
    BOOST_TEST(r.minDistance == 0.05, boost::test_tools::tolerance(1e-5));
    // Interior fluid particles see the full lattice neighbourhood: 21 with self.
    BOOST_TEST(r.fluidNeighbours.rbegin()->first == 21);
    BOOST_TEST(r.fluidNeighbours.at(21) > 500u);
    BOOST_TEST(r.fluidHeight == 0.95, boost::test_tools::tolerance(1e-5));
    BOOST_TEST(r.dtEstimate == 0.4 * 1.15 * 0.05 / std::sqrt(2 * 9.81 * 0.95), boost::test_tools::tolerance(1e-5));
    std::ostringstream os;
    printCheckReport(os, ps, r);
    BOOST_TEST(os.str().find("Particles OK.") != std::string::npos, os.str());
}

BOOST_AUTO_TEST_CASE(plantedOverlapIsFound)
{
    ParticleSet ps = tankParticles();
    // Move particle 100 to 0.3 dp from particle 101.
    ps.x[100] = ps.x[101] - 0.015f;
    ps.y[100] = ps.y[101];
    const CheckReport r = checkParticles(ps, options2D());
    BOOST_TEST(!r.ok());
    BOOST_TEST(r.overlapCount == 1u);
    BOOST_TEST(r.minDistance == 0.015, boost::test_tools::tolerance(1e-4));
    std::ostringstream os;
    printCheckReport(os, ps, r);
    BOOST_TEST(os.str().find("id 100") != std::string::npos, os.str());
    BOOST_TEST(os.str().find("id 101") != std::string::npos, os.str());
    BOOST_TEST(os.str().find("Failed") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(plantedNaNAndStrayParticleAreFound)
{
    ParticleSet ps = tankParticles();
    ps.y[7] = std::numeric_limits<float>::quiet_NaN();
    ps.p[8] = std::numeric_limits<float>::infinity();
    ps.x[9] = 50;
    CheckOptions o = options2D();
    o.domain = Bounds{{-1, -1, 0}, {3, 2, 0}};
    const CheckReport r = checkParticles(ps, o);
    BOOST_TEST(!r.ok());
    BOOST_TEST(r.nonFiniteCount == 2u);
    BOOST_TEST(r.nonFinite == (std::vector<std::size_t>{7, 8}));
    BOOST_TEST(r.outOfDomainCount == 1u);
    BOOST_TEST(r.outOfDomain == std::vector<std::size_t>{9});
    BOOST_TEST(r.overlapCount == 0u);
    std::ostringstream os;
    printCheckReport(os, ps, r);
    BOOST_TEST(os.str().find("id 7") != std::string::npos, os.str());
    BOOST_TEST(os.str().find("id 9 (50") != std::string::npos, os.str());
}

BOOST_AUTO_TEST_CASE(gridMatchesBruteForce)
{
    ParticleSet ps = tankParticles();
    const CheckReport r = checkParticles(ps, options2D());
    // Brute-force neighbour counts within 2h for the fluid.
    std::map<int, std::size_t> hist;
    double minD = 1e300;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        int n = 0;
        for (std::size_t j = 0; j < ps.size(); ++j) {
            const double d = norm(ps.position(i) - ps.position(j));
            n += d < 2 * ps.h;
            if (j != i) minD = std::min(minD, d);
        }
        if (ps.isFluid(i)) ++hist[n];
    }
    BOOST_TEST(hist == r.fluidNeighbours);
    BOOST_TEST(minD == r.minDistance, boost::test_tools::tolerance(1e-12));
}
