// sampleGauges after a real pcisphFoam run (generator, solver, then sampleGauges on the
// written times) writes the rows the solver wrote at those times; the forces on the walls of
// a still tank agree with the run's.
#define BOOST_TEST_MODULE sampleGaugesAfterRun
#include <boost/test/unit_test.hpp>

#include <algorithm>

#include "SampleGaugesCase.hpp"
#include "io/ParticleFile.hpp"

using namespace pcisph;
using namespace pcisph::test;

BOOST_AUTO_TEST_CASE(after_a_pcisphFoam_run_the_rows_equal_the_run_time_rows)
{
    // The tutorial's column collapse at dp = 0.5 m for 0.3 s: pcisphFoam evaluates the
    // function objects every step; sampleGauges afterwards on the written 0.1, 0.2, 0.3.
    SyntheticCase k("run");
    const fs::path tutorial = fs::path(PCISPH_SOURCE_DIR) / "tutorials" / "damBreak2D";
    for (const char* f : {"system/blockParticlesDict", "system/sphSchemes", "system/sphSolution"})
        fs::copy_file(tutorial / f, k.dir / f, fs::copy_options::overwrite_existing);
    fs::copy(tutorial / "constant", k.dir / "constant",
             fs::copy_options::overwrite_existing | fs::copy_options::recursive);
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
    const int solved = std::system((bin + "pcisphFoam -backend cpu" + quiet).c_str());
    BOOST_REQUIRE_MESSAGE(solved == 0, "pcisphFoam: " << solved << "\n" << k.log("log"));
    fs::rename(k.dir / "postProcessing", k.dir / "runTime");
    const int sampled = k.run("-time 0.1:");
    BOOST_REQUIRE_MESSAGE(sampled == 0, k.log());
    BOOST_TEST_MESSAGE(k.log());
    for (const auto& [object, file] : std::vector<std::pair<std::string, std::string>>{
             {"gauges", "p"}, {"gauges", "U"}, {"gauges", "rho"}, {"heights", "height.dat"}, {"front", "front.dat"}}) {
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

BOOST_AUTO_TEST_CASE(forces_of_the_written_times_agree_with_the_run)
{
    // The tutorial's still tank for 0.3 s: the run writes the force on its walls every step;
    // sampleGauges computes it from the written 0.1, 0.2, 0.3, whose files keep the regions.
    SyntheticCase k("forces");
    const fs::path tutorial = fs::path(PCISPH_SOURCE_DIR) / "tutorials" / "hydrostaticTank2D";
    for (const char* f : {"system/blockParticlesDict", "system/sphSchemes", "system/sphSolution"})
        fs::copy_file(tutorial / f, k.dir / f, fs::copy_options::overwrite_existing);
    fs::copy(tutorial / "constant", k.dir / "constant",
             fs::copy_options::overwrite_existing | fs::copy_options::recursive);
    writeText(k.dir / "system" / "controlDict", R"(
application pcisphFoam;
startFrom startTime; startTime 0; stopAt endTime; endTime 0.3;
deltaT 0.001; adjustTimeStep yes; maxCo 0.4; maxDeltaT 0.002;
writeControl adjustableRunTime; writeInterval 0.1;
functions
{
    walls { type forces; patches (tank); CofR (0 0 0); }
}
)");
    const std::string bin = std::string(PCISPH_BINARY_DIR) + "/bin/";
    const std::string quiet = " -case " + k.dir.string() + " > " + (k.dir / "log").string() + " 2>&1";
    BOOST_REQUIRE_MESSAGE(std::system((bin + "blockParticles" + quiet).c_str()) == 0, k.log("log"));
    BOOST_REQUIRE_MESSAGE(std::system((bin + "pcisphFoam -backend cpu" + quiet).c_str()) == 0, k.log("log"));
    const ParticleSet written = readParticles(k.dir / "0.2" / "particles.vtu");
    BOOST_TEST(written.hasRegions());
    BOOST_TEST(written.regionNames == (std::vector<std::string>{"tank", "water"}), boost::test_tools::per_element());
    fs::rename(k.dir / "postProcessing", k.dir / "runTime");
    BOOST_REQUIRE_MESSAGE(k.run("-time 0.1:") == 0, k.log());
    for (const char* file : {"force.dat", "moment.dat"}) {
        const auto runTime = PostProcessingFile::read(k.dir / "runTime" / "walls" / "0" / file);
        const auto after = PostProcessingFile::read(k.dir / "postProcessing" / "walls" / "0.1" / file);
        BOOST_TEST(runTime.times.size() > 100u); // every step
        BOOST_REQUIRE(after.times.size() == 3u);
        for (std::size_t r = 0; r < after.times.size(); ++r) {
            const auto at = std::find(runTime.times.begin(), runTime.times.end(), after.times[r]);
            BOOST_REQUIRE_MESSAGE(at != runTime.times.end(), "no run-time row at t = " << after.times[r]);
            const auto& inRun = runTime.rows[std::size_t(at - runTime.times.begin())];
            // The step's force against the force of the state it ended at: still water
            // hardly moves in a step. Total y (force.dat) and total z (moment.dat) hold the load.
            const std::size_t c = std::string(file) == "force.dat" ? 1 : 2;
            BOOST_TEST_MESSAGE(file << " t = " << after.times[r] << ": run " << inRun[c] << ", written state "
                                    << after.rows[r][c]);
            BOOST_TEST(std::abs(after.rows[r][c] - inRun[c]) < 0.01 * std::abs(inRun[c]));
        }
    }
    // Over the run the walls' impulse is the water's weight times the time (its momentum
    // is zero at the start and small at the end): rho0 g times its 0.5 m2, downwards.
    const auto run = PostProcessingFile::read(k.dir / "runTime" / "walls" / "0" / "force.dat");
    double impulse = 0, previous = 0;
    for (std::size_t r = 0; r < run.times.size(); ++r) {
        impulse += run.rows[r][1] * (run.times[r] - previous);
        previous = run.times[r];
    }
    const double weight = 1000 * 9.81 * 0.5;
    BOOST_TEST_MESSAGE("mean force on the walls " << impulse / previous << " N/m, weight " << weight);
    BOOST_TEST(std::abs(impulse / previous + weight) < 0.02 * weight);
}
