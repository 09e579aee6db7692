// checkParticles, the application: passes a generated case, fails (exit 1) naming the
// particles for a planted overlap, NaN or out-of-domain particle; time selection.
#define BOOST_TEST_MODULE app_checkParticles
#include <boost/test/unit_test.hpp>

#include <limits>

#include "../blockParticles/AppCase.hpp"
#include "io/ParticleFile.hpp"

using namespace pcisph;
using namespace pcisph::test;

namespace {

struct Generated : AppCase
{
    ParticleSet particles;
    Generated() : AppCase("checkParticles")
    {
        dict(R"(dimension 2;
dp 0.05;
domain { min (-0.5 -0.5); max (1.5 1.5); }
regions
{
    water { type box; role fluid; min (0 0); max (0.5 0.5); }
    tank  { type box; role boundary; min (0 0); max (1 1); faces (xmin xmax ymin); solid outside; }
}
)");
        BOOST_TEST_REQUIRE(run("blockParticles") == 0, out);
        particles = readParticles(dir / "0" / "particles.vtu");
    }
    void writeTime(const std::string& t, ParticleSet ps) const
    {
        ps.time = std::stod(t);
        writeParticles(dir / t / "particles.vtu", ps);
    }
};

void requireMessage(const std::string& out, const std::string& what)
{
    BOOST_TEST(out.find(what) != std::string::npos, "expected '" << what << "' in:\n" << out);
}

} // namespace

BOOST_AUTO_TEST_CASE(generatedCasePasses)
{
    Generated c;
    BOOST_TEST(c.run("checkParticles") == 0, c.out);
    requireMessage(c.out, "Particles OK.");
    requireMessage(c.out, "fluid 100");
    requireMessage(c.out, "Minimum particle distance 0.05 m");
    requireMessage(c.out, "CFL time step estimate");
}

BOOST_AUTO_TEST_CASE(plantedOverlapFailsAndIsNamed)
{
    Generated c;
    ParticleSet ps = c.particles;
    ps.x[12] = ps.x[13] + 0.01f; // 0.2 dp from particle 13
    ps.y[12] = ps.y[13];
    c.writeTime("0.1", ps);
    BOOST_TEST(c.run("checkParticles") == 1, c.out); // the latest time by default
    requireMessage(c.out, "Time = 0.1");
    requireMessage(c.out, "closer than dp/2");
    requireMessage(c.out, "id 12 (");
    requireMessage(c.out, "id 13 (");
    // -time 0 picks the clean set.
    BOOST_TEST(c.run("checkParticles", "-time 0") == 0, c.out);
    BOOST_TEST(c.run("checkParticles", "-latestTime") == 1, c.out);
}

BOOST_AUTO_TEST_CASE(plantedNaNFailsAndIsNamed)
{
    Generated c;
    ParticleSet ps = c.particles;
    ps.uy[42] = std::numeric_limits<float>::quiet_NaN();
    c.writeTime("0.2", ps);
    BOOST_TEST(c.run("checkParticles") == 1, c.out);
    requireMessage(c.out, "NaN or infinite");
    requireMessage(c.out, "id 42 (");
}

BOOST_AUTO_TEST_CASE(particleOutsideTheDomainFails)
{
    Generated c;
    ParticleSet ps = c.particles;
    ps.y[7] = 3.0f;
    c.writeTime("0.3", ps);
    BOOST_TEST(c.run("checkParticles") == 1, c.out);
    requireMessage(c.out, "outside the domain");
    requireMessage(c.out, "id 7 (");
}

BOOST_AUTO_TEST_CASE(noParticlesIsAnError)
{
    AppCase c("checkParticles-empty");
    BOOST_TEST(c.run("checkParticles") == 1, c.out);
    requireMessage(c.out, "run blockParticles first");
}
