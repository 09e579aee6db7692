// blockParticles, the application: writes 0/particles.vtu and the series, prints the
// summary, -dryRun writes nothing, the same input gives the same bytes, bad input names
// region, file and line and leaves 0/ as it was; the tutorials' geometries.
#define BOOST_TEST_MODULE app_blockParticles
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "../../geometry/StlTestUtil.hpp"
#include "AppCase.hpp"
#include "io/ParticleFile.hpp"

using namespace pcisph;
using namespace pcisph::test;

namespace {

// A 2D tank [0,1] x [0,1] open at the top with water [0,1] x [0,0.5], dp 0.1.
const char* const tank2D = R"(dimension 2;
dp 0.1;
regions
{
    water { type box; role fluid; min (0 0); max (1 0.5); U (0.5 0 0); initialPressure hydrostatic; }
    tank  { type box; role boundary; min (0 0); max (1 1); faces (xmin xmax ymin); solid outside; }
}
)";

void requireMessage(const std::string& out, const std::string& what)
{
    BOOST_TEST(out.find(what) != std::string::npos, "expected '" << what << "' in:\n" << out);
}

} // namespace

BOOST_AUTO_TEST_CASE(writesParticlesSeriesAndSummary)
{
    AppCase c("blockParticles-write");
    c.dict(tank2D);
    BOOST_TEST_REQUIRE(c.run("blockParticles") == 0, c.out);
    const ParticleSet ps = readParticles(c.dir / "0" / "particles.vtu");
    BOOST_TEST(ps.count(ParticleType::fluid) == 45u);
    BOOST_TEST(ps.count(ParticleType::boundary) == 148u);
    BOOST_TEST(ps.dimension == 2);
    BOOST_TEST(ps.dp == 0.1, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(ps.h == 0.115, boost::test_tools::tolerance(1e-12));
    for (std::size_t i = 0; i < ps.size(); ++i) {
        BOOST_TEST(ps.id[i] == std::int64_t(i));
        BOOST_TEST(ps.isFluid(i) == (i < 45));
        if (ps.isFluid(i)) {
            BOOST_TEST(ps.p[i] == 1000 * 9.81 * (0.5 - ps.y[i]), boost::test_tools::tolerance(1e-4));
            BOOST_TEST(ps.ux[i] == 0.5f);
        } else {
            BOOST_TEST(ps.p[i] == 0.0f);
            BOOST_TEST(ps.rho[i] == 1000.0f);
            BOOST_TEST(ps.ux[i] == 0.0f);
        }
    }
    const ParticleSeries series = ParticleSeries::read(c.dir);
    BOOST_TEST_REQUIRE(series.entries().size() == 1u);
    BOOST_TEST(series.entries()[0].name == "0/particles.vtu");
    // The summary.
    requireMessage(c.out, " 45 particles");
    requireMessage(c.out, " 148 particles");
    requireMessage(c.out, "(within 2h, self included): 21");
    requireMessage(c.out, "particle mass: 10 kg/m");
    requireMessage(c.out, "rho0 N dp^2 = 450, rho0 volume = 500");
    requireMessage(c.out, "Warning: region 'water'"); // 10 % light: two walls at dp 0.1
    requireMessage(c.out, "Bounding box (-0.3 -0.3 0) (1.3 1 0)");
    requireMessage(c.out, "solver memory");
}

BOOST_AUTO_TEST_CASE(dryRunWritesNothing)
{
    AppCase c("blockParticles-dry");
    c.dict(tank2D);
    BOOST_TEST_REQUIRE(c.run("blockParticles", "-dryRun") == 0, c.out);
    BOOST_TEST(!fs::exists(c.dir / "0"));
    BOOST_TEST(!fs::exists(c.dir / "particles.vtu.series"));
    requireMessage(c.out, "fluid:     45");
    // -dict names another dictionary (relative to the case); rho0 comes from the case.
    writeText(c.dir / "system" / "otherDict", readText(c.dir / "system" / "blockParticlesDict"));
    fs::remove(c.dir / "system" / "blockParticlesDict");
    writeText(c.dir / "constant" / "transportProperties",
              "FoamFile { format ascii; class dictionary; object transportProperties; }\n"
              "rho0 [1 -3 0 0 0 0 0] 997.5;\nnu [0 2 -1 0 0 0 0] 1e-06;\n");
    BOOST_TEST_REQUIRE(c.run("blockParticles", "-dict system/otherDict -dryRun") == 0, c.out);
    requireMessage(c.out, "particle mass: 9.975 kg/m");
    BOOST_TEST(!fs::exists(c.dir / "0"));
}

BOOST_AUTO_TEST_CASE(sameInputSameBytes)
{
    AppCase c("blockParticles-bytes");
    c.dict(R"(dimension 3;
dp 0.05;
regions
{
    tank  { type box; role boundary; min (0 0 0); max (1 0.5 0.6); faces (xmin xmax ymin ymax zmin); solid outside; }
    ball  { type sphere; role boundary; centre (0.3 0.25 0.2); radius 0.12; }
    water { type box; role fluid; min (0 0 0); max (0.6 0.5 0.4); initialPressure hydrostatic; }
}
)");
    BOOST_TEST_REQUIRE(c.run("blockParticles") == 0, c.out);
    const std::string first = readText(c.dir / "0" / "particles.vtu");
    BOOST_TEST_REQUIRE(c.run("blockParticles") == 0, c.out);
    BOOST_TEST(readText(c.dir / "0" / "particles.vtu") == first);
    BOOST_TEST(first.size() > 1000u);
}

BOOST_AUTO_TEST_CASE(stlRegionFromTheCase)
{
    AppCase c("blockParticles-stl");
    writeStlBox((c.dir / "constant" / "triSurface" / "block.stl").string(), {0.2, 0.2, 0.2}, {0.8, 0.7, 0.6});
    c.dict(R"(dimension 3;
dp 0.1;
regions
{
    block { type stl; role fluid; file "constant/triSurface/block.stl"; }
}
)");
    BOOST_TEST_REQUIRE(c.run("blockParticles") == 0, c.out);
    BOOST_TEST(readParticles(c.dir / "0" / "particles.vtu").size() == 7u * 6u * 5u);
}

BOOST_AUTO_TEST_CASE(badInputNamesRegionFileLineAndWritesNothing)
{
    struct Bad
    {
        std::string dict, message;
        int line;
    };
    const std::vector<Bad> cases = {
        {"dimension 2;\ndp 0.1;\nregions\n{\n    w { type cube; role fluid; min (0 0); max (1 1); }\n}\n", "region 'w'",
         6},
        {"dimension 2;\ndp 0.1;\nregions\n{\n    w { type box; role liquid; min (0 0); max (1 1); }\n}\n", "region 'w'",
         6},
        {"dimension 2;\ndp -0.1;\nregions\n{\n    w { type box; role fluid; min (0 0); max (1 1); }\n}\n",
         "dp must be positive", 3},
        {"dimension 2;\ndp 0;\nregions\n{\n    w { type box; role fluid; min (0 0); max (1 1); }\n}\n",
         "dp must be positive", 3},
        {"dimension 2;\ndp 0.1;\ndomain { min (0 0); max (1 1); }\nregions\n{\n"
         "    w { type box; role fluid; min (0 0); max (1.5 1); }\n}\n",
         "region 'w': reaches outside the domain", 7},
        {"dimension 2;\ndp 0.1;\nregions\n{\n    w { type box; role fluid; min (0.01 0.01); max (0.09 0.09); }\n}\n",
         "region 'w': holds no fluid particle", 6},
        {"dimension 2;\ndp 0.1;\nregions\n{\n    w { type box; role fluid; min (0 0); max (1 1); }\n"
         "    t { type box; role boundary; min (0 0); max (1 1);\n        layers 0; }\n}\n",
         "region 't': layers must be at least 1", 8},
        {"dimension 3;\ndp 0.1;\nregions\n{\n    s { type stl; role boundary;\n        file \"open.stl\"; }\n}\n",
         "region 's'", 7},
        {"dimension 2;\ndp 0.1;\nregions\n{\n    w { type box; role fluid; min (1 1); max (0 0); }\n}\n", "region 'w'",
         6},
    };
    for (const Bad& b : cases) {
        AppCase c("blockParticles-bad");
        writeStlBox((c.dir / "open.stl").string(), {0, 0, 0}, {1, 1, 1}, 1);
        // A valid set first: a failing run must leave it as it was.
        c.dict(tank2D);
        BOOST_TEST_REQUIRE(c.run("blockParticles") == 0, c.out);
        const std::string before = readText(c.dir / "0" / "particles.vtu");
        const std::string seriesBefore = readText(c.dir / "particles.vtu.series");
        c.dict(b.dict);
        BOOST_TEST(c.run("blockParticles") == 1, c.out);
        requireMessage(c.out, b.message);
        requireMessage(c.out, "blockParticlesDict line " + std::to_string(b.line));
        BOOST_TEST(readText(c.dir / "0" / "particles.vtu") == before);
        BOOST_TEST(readText(c.dir / "particles.vtu.series") == seriesBefore);
        BOOST_TEST(std::distance(fs::directory_iterator(c.dir / "0"), fs::directory_iterator()) == 1);
    }
}

BOOST_AUTO_TEST_CASE(openStlMessageSaysNotClosed)
{
    AppCase c("blockParticles-open");
    writeStlBox((c.dir / "constant" / "open.stl").string(), {0, 0, 0}, {1, 1, 1}, 2);
    c.dict("dimension 3;\ndp 0.1;\nregions\n{\n    lid { type stl; role boundary; file \"constant/open.stl\"; }\n}\n");
    BOOST_TEST(c.run("blockParticles") == 1, c.out);
    requireMessage(c.out, "region 'lid'");
    requireMessage(c.out, "is not closed");
    BOOST_TEST(!fs::exists(c.dir / "0"));
}

BOOST_AUTO_TEST_CASE(tutorialGeometries)
{
    const fs::path tutorials = fs::path(PCISPH_SOURCE_DIR) / "tutorials";
    struct Expect
    {
        std::string name;
        std::size_t fluid;
    };
    for (const Expect& e :
         {Expect{"damBreak2D", 125 * 125}, Expect{"hydrostaticTank2D", 1250}, Expect{"damBreak3D", 30 * 24 * 13}}) {
        AppCase c("blockParticles-" + e.name);
        fs::copy(tutorials / e.name / "system" / "blockParticlesDict", c.dir / "system" / "blockParticlesDict");
        BOOST_TEST_REQUIRE(c.run("blockParticles") == 0, c.out);
        const ParticleSet ps = readParticles(c.dir / "0" / "particles.vtu");
        BOOST_TEST(ps.count(ParticleType::fluid) == e.fluid, e.name);
        std::vector<Vec3> fluid, boundary;
        for (std::size_t i = 0; i < ps.size(); ++i) (ps.isFluid(i) ? fluid : boundary).push_back(ps.position(i));
        if (e.name == "damBreak2D") {
            // Column 25 x 25 against the wall; obstacle surface on its 45-degree face.
            double maxX = 0, maxY = 0;
            for (const Vec3& p : fluid) maxX = std::max(maxX, p.x), maxY = std::max(maxY, p.y);
            BOOST_TEST(maxX == 25.0, boost::test_tools::tolerance(1e-6));
            BOOST_TEST(maxY == 25.0, boost::test_tools::tolerance(1e-6));
            std::size_t onSlope = 0, rightWall = 0;
            for (const Vec3& p : boundary) {
                onSlope += std::abs(p.x - p.y - 50) < 1e-4 && p.y > 0.1 && p.y <= 5;
                rightWall += std::abs(p.x - 150) < 1e-4 && p.y > 39.9;
            }
            BOOST_TEST(onSlope == 25u); // (50.2, 0.2) .. (55, 5) at dp 0.2
            BOOST_TEST(rightWall == 1u);
            requireMessage(c.out, "column               rho0 N dp^2 = 625000, rho0 volume = 625000");
        }
        if (e.name == "damBreak3D") {
            // No fluid in the obstacle; the obstacle's water-facing face carries particles.
            std::size_t front = 0;
            for (const Vec3& p : boundary)
                front += std::abs(p.x - 0.8245) < 1e-5 && p.y > 0.3 && p.y < 0.69 && p.z > 0.01;
            BOOST_TEST(front > 20u);
            for (const Vec3& p : fluid) BOOST_TEST(p.x > 1.99);
        }
    }
}
