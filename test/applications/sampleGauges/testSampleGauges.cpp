// sampleGauges: after a (synthetic) run, its output equals the run-time function objects'
// rows at the written times; -func, -time and -latestTime select; bad input writes nothing.
#define BOOST_TEST_MODULE sampleGauges
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>

#include "../../sampling/LatticeCases.hpp"
#include "../../sampling/PostProcessingFile.hpp"
#include "core/time/TimeControl.hpp"
#include "io/ParticleFile.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/SolverSetup.hpp"

using namespace pcisph;
using namespace pcisph::test;
namespace fs = std::filesystem;

namespace {

const char* const header = "FoamFile { format ascii; class dictionary; object x; }\n";

void writeText(const fs::path& file, const std::string& text)
{
    fs::create_directories(file.parent_path());
    std::ofstream(file) << header << text;
}

/// A 2D case folder with the dictionaries the solver reads and three function objects.
struct SyntheticCase
{
    fs::path dir;
    explicit SyntheticCase(const std::string& tag)
    {
        std::random_device rd;
        dir = fs::temp_directory_path() / ("pcisph-sampleGauges-" + tag + std::to_string(rd()));
        writeText(dir / "system" / "controlDict", R"(
application pcisphFoam;
startFrom startTime; startTime 0; stopAt endTime; endTime 0.3; deltaT 0.05;
writeControl adjustableRunTime; writeInterval 0.1;
functions
{
    gauges { type probes; fields (p U); probeLocations ((0.37 0.1 0) (0.5 0 0) (0.9 0.8 0)); }
    heights { type interfaceHeight; locations ((0.37 0.1 0) (0.8 0 0)); }
    front { type surgeFront; }
}
)");
        writeText(dir / "system" / "sphSchemes", "kernel LiuQuartic; hByDp 1.15;\n");
        writeText(dir / "system" / "sphSolution", "solver PCISPH;\n");
        writeText(dir / "constant" / "transportProperties",
                  "rho0 [1 -3 0 0 0 0 0] 1000; nu [0 2 -1 0 0 0 0] 1e-6;\n");
        writeText(dir / "constant" / "g", "dimensions [0 1 -2 0 0 0 0]; value (0 -9.81 0);\n");
    }
    ~SyntheticCase() { fs::remove_all(dir); }

    int run(const std::string& options) const
    {
        const std::string cmd = std::string(PCISPH_BINARY_DIR) + "/bin/sampleGauges -case " +
                                dir.string() + " " + options + " > " + (dir / "log.sampleGauges").string() +
                                " 2>&1";
        const int rc = std::system(cmd.c_str());
        return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    }
    std::string log(const std::string& name = "log.sampleGauges") const
    {
        std::ifstream in(dir / name);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
};

/// The state of a fake collapse at time t: the layer sheared forward, a splash leaving it.
ParticleSet stateAt(const ParticleSet& layer, double t)
{
    ParticleSet s = layer;
    s.time = t;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (!s.isFluid(i)) continue;
        const float shear = float(0.4 * t * s.y[i]);
        s.x[i] += shear;
        s.ux[i] = float(0.4 * s.y[i]);
        s.p[i] *= float(1 + t);
    }
    return s;
}

std::map<double, std::string> rowsByTime(const fs::path& file)
{
    const auto f = PostProcessingFile::read(file);
    std::map<double, std::string> rows;
    for (std::size_t i = 0; i < f.times.size(); ++i) rows[f.times[i]] = f.rowText[i];
    return rows;
}

} // namespace

BOOST_AUTO_TEST_CASE(sample_gauges_equals_the_run_time_output)
{
    SyntheticCase written("written");
    SyntheticCase running("running");

    // The run: every step of 0.05 s goes through the function objects (as pcisphFoam calls
    // them), every 0.1 s the particles are written.
    const SphSettings settings = readSphSettings(running.dir, 2, 0.02);
    const SmoothingKernel kernel(kernelTypeFromName(settings.kernel), 2, float(settings.h()));
    const double mass = calibratedMass(settings, latticePrototype(kernel, 2, settings.dp));
    const SampleContext c = SampleContext::from(settings, mass);
    const ParticleSet layer = restingLayer(c, 1.0, 0.3);
    FunctionObjectList functions(Dictionary::read(running.dir / "system" / "controlDict"), running.dir,
                                 "0", c);
    writeParticles(written.dir / "0" / "particles.vtu", stateAt(layer, 0));
    for (long step = 1; step <= 6; ++step) {
        const double t = 0.05 * double(step);
        const ParticleSet state = stateAt(layer, t);
        if (functions.due(step, t, step % 2 == 0)) functions.execute(state, step, t, step % 2 == 0);
        if (step % 2 == 0) writeParticles(written.dir / formatTimeName(t) / "particles.vtu", state);
    }

    BOOST_REQUIRE(written.run("") == 0);
    BOOST_TEST_MESSAGE(written.log());
    for (const auto& [object, file] : std::vector<std::pair<std::string, std::string>>{
             {"gauges", "p"}, {"gauges", "U"}, {"heights", "height.dat"}, {"heights", "position.dat"},
             {"front", "front.dat"}}) {
        BOOST_TEST_CONTEXT(object << "/" << file)
        {
            const auto runTime = rowsByTime(running.dir / "postProcessing" / object / "0" / file);
            const auto after = rowsByTime(written.dir / "postProcessing" / object / "0" / file);
            BOOST_TEST(runTime.size() == 6u);
            BOOST_TEST(after.size() == 4u); // 0, 0.1, 0.2, 0.3
            std::size_t common = 0;
            for (const auto& [t, row] : after) {
                const auto it = runTime.find(t);
                if (it == runTime.end()) continue;
                ++common;
                BOOST_TEST(row == it->second, "at t = " << t);
            }
            BOOST_TEST(common == 3u);
            // the headers agree too
            const auto a = PostProcessingFile::read(running.dir / "postProcessing" / object / "0" / file);
            const auto b = PostProcessingFile::read(written.dir / "postProcessing" / object / "0" / file);
            BOOST_TEST(a.comments == b.comments, boost::test_tools::per_element());
        }
    }
    // The dry probe in the air is nan in both.
    BOOST_TEST(rowsByTime(written.dir / "postProcessing" / "gauges" / "0" / "p").at(0.1).find("nan") !=
               std::string::npos);
}

BOOST_AUTO_TEST_CASE(time_and_function_selection)
{
    SyntheticCase k("select");
    const SampleContext c = context(2, 0.02);
    const ParticleSet layer = restingLayer(c, 1.0, 0.3);
    for (const char* name : {"0", "0.1", "0.2", "0.3"})
        writeParticles(k.dir / name / "particles.vtu", stateAt(layer, std::atof(name)));

    BOOST_REQUIRE(k.run("-func front -time 0.1:0.2") == 0);
    const auto f = PostProcessingFile::read(k.dir / "postProcessing" / "front" / "0.1" / "front.dat");
    BOOST_TEST(f.times.size() == 2u);
    BOOST_TEST(f.times.front() == 0.1);
    BOOST_TEST(f.rows[1][0] > f.rows[0][0]); // the front advances
    BOOST_TEST(!fs::exists(k.dir / "postProcessing" / "gauges"));

    BOOST_REQUIRE(k.run("-latestTime -func gauges,heights") == 0);
    BOOST_TEST(PostProcessingFile::read(k.dir / "postProcessing" / "gauges" / "0.3" / "U").times.size() == 1u);
    BOOST_TEST(fs::exists(k.dir / "postProcessing" / "heights" / "0.3" / "height.dat"));
    BOOST_TEST(!fs::exists(k.dir / "postProcessing" / "front" / "0.3"));
}

BOOST_AUTO_TEST_CASE(bad_input_exits_non_zero_and_writes_nothing)
{
    SyntheticCase k("bad");
    const SampleContext c = context(2, 0.02);
    writeParticles(k.dir / "0" / "particles.vtu", restingLayer(c, 1.0, 0.3));

    BOOST_TEST(k.run("-func nosuch") != 0);
    BOOST_TEST(k.log().find("nosuch") != std::string::npos, k.log());
    BOOST_TEST(k.log().find("gauges") != std::string::npos, k.log()); // lists what there is
    BOOST_TEST(!fs::exists(k.dir / "postProcessing"));

    BOOST_TEST(k.run("-time 5:6") != 0);
    BOOST_TEST(!fs::exists(k.dir / "postProcessing"));

    writeText(k.dir / "system" / "badDict", "functions\n{\n    a { type probes; fields (p); }\n}\n");
    BOOST_TEST(k.run("-dict system/badDict") != 0);
    BOOST_TEST(k.log().find("badDict line 4") != std::string::npos, k.log());
    BOOST_TEST(!fs::exists(k.dir / "postProcessing"));

    BOOST_TEST(k.run("-help") == 0);
    BOOST_TEST(k.log().find("Usage: sampleGauges") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(after_a_pcisphFoam_run_the_rows_equal_the_run_time_rows)
{
    // The tutorial's column collapse at dp = 0.5 m for 0.3 s: pcisphFoam evaluates the
    // function objects every step; sampleGauges afterwards on the written 0.1, 0.2, 0.3.
    SyntheticCase k("run");
    const fs::path tutorial = fs::path(PCISPH_SOURCE_DIR) / "tutorials" / "damBreak2D";
    for (const char* f : {"system/blockParticlesDict", "system/sphSchemes", "system/sphSolution"})
        fs::copy_file(tutorial / f, k.dir / f, fs::copy_options::overwrite_existing);
    fs::copy(tutorial / "constant", k.dir / "constant", fs::copy_options::overwrite_existing | fs::copy_options::recursive);
    {
        std::ifstream in(k.dir / "system" / "blockParticlesDict");
        std::string text(std::istreambuf_iterator<char>(in), {});
        const auto at = text.find("\ndp ");
        BOOST_REQUIRE(at != std::string::npos);
        text.replace(at, text.find(';', at) - at, "\ndp 0.5");
        std::ofstream(k.dir / "system" / "blockParticlesDict") << text;
    }
    writeText(k.dir / "system" / "controlDict", R"(
application pcisphFoam;
startFrom startTime; startTime 0; stopAt endTime; endTime 0.3;
deltaT 0.01; adjustTimeStep yes; maxCo 0.4; maxDeltaT 0.02;
writeControl adjustableRunTime; writeInterval 0.1;
functions
{
    gauges { type probes; fields (p U rho); probeLocations ((3 3 0) (0 10 0) (20 30 0) (12 1 0)); }
    heights { type interfaceHeight; locations ((5 0 0) (24 0 0) (40 0 0)); }
    front { type surgeFront; }
}
)");
    const std::string bin = std::string(PCISPH_BINARY_DIR) + "/bin/";
    const std::string quiet = " -case " + k.dir.string() + " > " + (k.dir / "log").string() + " 2>&1";
    const int generated = std::system((bin + "blockParticles" + quiet).c_str());
    BOOST_REQUIRE_MESSAGE(generated == 0, "blockParticles: " << generated << "\n" << k.log("log"));
    BOOST_REQUIRE_MESSAGE(std::system((bin + "pcisphFoam -backend cpu" + quiet).c_str()) == 0, k.log("log"));
    fs::rename(k.dir / "postProcessing", k.dir / "runTime");
    BOOST_REQUIRE(k.run("-time 0.1:") == 0);
    BOOST_TEST_MESSAGE(k.log());
    for (const auto& [object, file] : std::vector<std::pair<std::string, std::string>>{
             {"gauges", "p"}, {"gauges", "U"}, {"gauges", "rho"}, {"heights", "height.dat"},
             {"front", "front.dat"}}) {
        BOOST_TEST_CONTEXT(object << "/" << file)
        {
            const auto runTime = rowsByTime(k.dir / "runTime" / object / "0" / file);
            const auto after = rowsByTime(k.dir / "postProcessing" / object / "0.1" / file);
            BOOST_TEST(runTime.size() > 10u); // every step
            BOOST_REQUIRE(after.size() == 3u);
            for (const auto& [t, row] : after) {
                const auto it = runTime.find(t);
                BOOST_REQUIRE_MESSAGE(it != runTime.end(), "no run-time row at t = " << t);
                BOOST_TEST(row == it->second, "at t = " << t);
            }
        }
    }
    // The column has started to move: the front is past the column's 25 m.
    const auto front = PostProcessingFile::read(k.dir / "postProcessing" / "front" / "0.1" / "front.dat");
    BOOST_TEST(front.rows.back()[0] > 25.0);
    BOOST_TEST(front.rows.back()[1] < 25.0);
}
