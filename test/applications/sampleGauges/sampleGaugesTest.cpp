// sampleGauges: after a (synthetic) run, its output equals the run-time function objects'
// rows at the written times; -func, -time and -latestTime select; bad input writes nothing.
#define BOOST_TEST_MODULE sampleGauges
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>

#include "SampleGaugesCase.hpp"
#include "core/time/TimeControl.hpp"
#include "io/ParticleFile.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/SolverSetup.hpp"

using namespace pcisph;
using namespace pcisph::test;
namespace fs = std::filesystem;

BOOST_AUTO_TEST_CASE(sample_gauges_equals_the_run_time_output)
{
    SyntheticCase written("written");
    SyntheticCase running("running");

    // The run: every step of 0.05 s goes through the function objects (as pcisphFoam calls
    // them), every 0.1 s the particles are written.
    const SphSettings settings = readSphSettings(running.dir, 2, 0.02);
    const SmoothingKernel kernel(settings.kernel, 2, float(settings.h()));
    const double mass = calibratedMass(settings, latticePrototype(kernel, 2, settings.dp));
    const SampleContext c = SampleContext::from(settings, mass);
    const ParticleSet layer = restingLayer(c, 1.0, 0.3);
    FunctionObjectList functions(Dictionary::read(running.dir / "system" / "controlDict"), running.dir, "0", c);
    writeParticles(written.dir / "0" / "particles.vtu", stateAt(layer, 0));
    for (long step = 1; step <= 6; ++step) {
        const double t = 0.05 * double(step);
        const ParticleSet state = stateAt(layer, t);
        if (functions.due(step, t, step % 2 == 0)) functions.execute(state, step, t, step % 2 == 0);
        if (step % 2 == 0) writeParticles(written.dir / formatTimeName(t) / "particles.vtu", state);
    }

    BOOST_REQUIRE(written.run("") == 0);
    BOOST_TEST_MESSAGE(written.log());
    for (const auto& [object, file] : std::vector<std::pair<std::string, std::string>>{{"gauges", "p"},
                                                                                       {"gauges", "U"},
                                                                                       {"heights", "height.dat"},
                                                                                       {"heights", "position.dat"},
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
