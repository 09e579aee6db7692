// bin/plotGauges on real function-object output: PNGs for probes, heights and fronts,
// reference overlays, restarts joined, and clear failures for bad input.
#define BOOST_TEST_MODULE plotGauges
#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <fstream>
#include <random>

#include "LatticeCases.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sph/ParticleSolver.hpp"

using namespace pcisph;
using namespace pcisph::test;
namespace fs = std::filesystem;

namespace {

struct Case
{
    fs::path dir;
    Case()
    {
        std::random_device rd;
        dir = fs::temp_directory_path() / ("pcisph-plotGauges-" + std::to_string(rd()));
        fs::create_directories(dir);
    }
    ~Case() { fs::remove_all(dir); }

    /// Runs the function objects on a resting layer at `times`, from start time `start`.
    void sample(const std::string& start, const std::vector<double>& times) const
    {
        const Dictionary d = Dictionary::parse(R"(functions {
            gauges { type probes; fields (p U); probeLocations ((0.37 0.1 0) (0.37 0.9 0)); }
            heights { type interfaceHeight; locations ((0.37 0 0)); }
            front { type surgeFront; } })",
                                               "system/controlDict");
        const SampleContext c = context(2, 0.05);
        const ParticleSet layer = restingLayer(c, 1.0, 0.3);
        FunctionObjectList list(d, dir, start, c);
        long step = 0;
        for (double t : times) list.execute(layer, ++step, t, false);
    }
    int plot(const std::string& options) const
    {
        const std::string cmd = std::string(PCISPH_SOURCE_DIR) + "/bin/plotGauges -case " + dir.string() + " " +
                                options + " > " + (dir / "log").string() + " 2>&1";
        const int rc = std::system(cmd.c_str());
        return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    }
    std::string log() const
    {
        std::ifstream in(dir / "log");
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
};

bool isPng(const fs::path& f)
{
    std::ifstream in(f, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    return in && std::string(magic + 1, 3) == "PNG" && fs::file_size(f) > 5000;
}

} // namespace

BOOST_AUTO_TEST_CASE(every_function_object_becomes_a_png)
{
    Case c;
    c.sample("0", {0.1, 0.2, 0.3});
    // renderParticles' pictures and animation beside the function objects are not plotted.
    fs::create_directories(c.dir / "postProcessing" / "images");
    std::ofstream(c.dir / "postProcessing" / "images" / "animation.mp4", std::ios::binary) << "\x00\xe8\xff";
    BOOST_TEST(c.plot("") == 0, c.log());
    BOOST_TEST(!fs::exists(c.dir / "postProcessing" / "images" / "animation.mp4.png"));
    for (const char* f : {"gauges/0/p", "gauges/0/U", "heights/0/height.dat", "front/0/front.dat"})
        BOOST_TEST(isPng(c.dir / "postProcessing" / (std::string(f) + ".png")), f << "\n" << c.log());
    BOOST_TEST(c.log().find("probes, 3 times, t = 0.1..0.3 s") != std::string::npos, c.log());
    // the gnuplot fallback draws the same files
    BOOST_TEST(c.plot("-backend gnuplot -o " + (c.dir / "gp").string() + " postProcessing/front/0/front.dat") == 0,
               c.log());
    BOOST_TEST(isPng(c.dir / "gp" / "front_0_front.dat.png"), c.log());
}

BOOST_AUTO_TEST_CASE(forces_become_a_png_of_three_components)
{
    Case c;
    SampleContext k = context(2, 0.05);
    ParticleSet named;
    named.push_back({}, {}, 0.f, 1000.f, ParticleType::boundary, 0);
    named.region = {0};
    named.regionNames = {"obstacle"};
    k.regions = std::make_shared<const ParticleRegions>(ParticleRegions::of(named));
    FunctionObjectList list(
        Dictionary::parse("functions { loads { type forces; patches (obstacle); } }", "system/controlDict"), c.dir, "0",
        k);
    for (long step = 1; step <= 3; ++step) {
        auto f = std::make_shared<BoundaryForces>();
        f->id = {0};
        f->position = {{0, 0, 0}};
        f->pressure = {{-100.0 * double(step), 10, 0}};
        f->viscous = {{1, 0, 0}};
        list.setBoundaryForces(f);
        list.execute(ParticleSet(), step, 0.1 * double(step), false);
    }
    BOOST_TEST(c.plot("postProcessing/loads") == 0, c.log());
    for (const char* f : {"force.dat.png", "moment.dat.png"})
        BOOST_TEST(isPng(c.dir / "postProcessing" / "loads" / "0" / f), f << "\n" << c.log());
    BOOST_TEST(c.log().find("forces, 3 times, t = 0.1..0.3 s") != std::string::npos, c.log());
}

BOOST_AUTO_TEST_CASE(a_reference_file_is_overlaid)
{
    Case c;
    c.sample("0", {0.5, 1.0, 2.0});
    const std::string ref = std::string(PCISPH_SOURCE_DIR) +
                            "/tutorials/damBreak2D/validation/martin-moyce-1952-front-n2-2.csv";
    BOOST_TEST(c.plot("postProcessing/front -ref " + ref + " -refColumns T,Z -refScale 1.1288,25 -refOn front") == 0,
               c.log());
    BOOST_TEST(isPng(c.dir / "postProcessing" / "front" / "0" / "front.dat.png"));
    BOOST_TEST(c.plot("postProcessing/front -ref " + ref + " -refColumns T,X") == 1);
    BOOST_TEST(c.log().find("no column 'X'") != std::string::npos, c.log());
    BOOST_TEST(c.log().find("T, Z") != std::string::npos, c.log());
    BOOST_TEST(c.plot("postProcessing/front -ref " + ref + " -refOn nothing") == 1);
    BOOST_TEST(c.log().find("columnHeight") != std::string::npos, c.log());
}

BOOST_AUTO_TEST_CASE(restart_folders_are_joined)
{
    Case c;
    c.sample("0", {0.1, 0.2, 0.3, 0.4});
    c.sample("0.2", {0.25, 0.35, 0.45, 0.55, 0.65});
    BOOST_TEST(c.plot("postProcessing/front") == 0, c.log());
    // 0.1, 0.2 from the first run, then the restart's five rows
    BOOST_TEST(c.log().find("surgeFront, 7 times, t = 0.1..0.65 s") != std::string::npos, c.log());
}

BOOST_AUTO_TEST_CASE(bad_input_is_reported)
{
    Case c;
    c.sample("0", {0.1});
    std::ofstream(c.dir / "notes.txt") << "hello world\n";
    BOOST_TEST(c.plot("notes.txt") == 1);
    BOOST_TEST(c.log().find("notes.txt") != std::string::npos, c.log());
    BOOST_TEST(c.plot("-wrong 1") == 1);
    BOOST_TEST(c.log().find("unknown option '-wrong'") != std::string::npos, c.log());
    BOOST_TEST(c.plot("postProcessing/nothing") == 1);
    BOOST_TEST(c.plot("-help") == 0);
    BOOST_TEST(c.log().find("Usage: plotGauges") != std::string::npos);
}
