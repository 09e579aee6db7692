// SolverRun on a stand-in solver: the steps, the writes at their times, the function objects
// on the particles they ask for, the summary, and a failed write that says which times are
// complete.
#define BOOST_TEST_MODULE run_SolverRun
#include <boost/test/unit_test.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "io/ParticleFile.hpp"
#include "run/SolverRun.hpp"
#include "run/TimeWriter.hpp"
#include "sampling/FunctionObjectList.hpp"

using namespace pcisph;
namespace fs = std::filesystem;

namespace {

/// A solver whose particles stand still: every step converges in three iterations.
class StillSolver final : public ParticleSolver
{
public:
    explicit StillSolver(ParticleSet particles) : particles_(std::move(particles)) {}

    StepReport step(double) override
    {
        ++steps;
        StepReport r;
        r.iterations = 3;
        r.maxDensityError = 0.001;
        r.neighbourListWidth = 32;
        return r;
    }
    void download(ParticleSet& out) const override
    {
        out = particles_;
        ++downloads;
    }
    void download(const ParticleRequest& request, ParticleSet& out) const override
    {
        out = particles_;
        if (!request.everyParticle()) ++regionDownloads;
    }
    std::unique_ptr<ParticleTransfer> downloadLater(const ParticleRequest& request) override
    {
        ++laterDownloads;
        return ParticleSolver::downloadLater(request);
    }
    void removedInLastStep(ParticleSet& leftDomain, ParticleSet& enteredWalls) const override
    {
        leftDomain = ParticleSet();
        enteredWalls = ParticleSet();
    }
    double particleMass() const override { return 0.1; }
    std::size_t fluidCount() const override { return particles_.count(ParticleType::fluid); }
    std::size_t boundaryCount() const override { return particles_.count(ParticleType::boundary); }
    std::string backendDescription() const override { return "still"; }
    double stableDeltaT(double) const override { return 1.0; }
    void saveState() override {}
    void restoreState() override {}
    std::vector<BadParticle> badParticles(std::size_t) const override { return {}; }
    void setPhaseTiming(bool) override {}
    std::vector<std::pair<std::string, double>> phaseTimes() const override { return {}; }
    void resetPhaseTimes() override {}
    double pcisphDelta() const override { return 0; }
    // Still water exerts no force on the walls in this stand-in.
    void keepBoundaryForces(bool on) override { keepsForces = on; }
    void downloadBoundaryForces(BoundaryForces& out) const override { out = BoundaryForces(); }
    void evaluateBoundaryForces() override {}

    bool keepsForces = false;
    int steps = 0;
    mutable std::atomic<int> downloads{0}, regionDownloads{0};
    int laterDownloads = 0;

private:
    ParticleSet particles_;
};

const std::string probeAndFront = "    gauge { type probes; fields (p); probeLocations ((0.05 0.05 0)); }\n"
                                  "    front { type surgeFront; writeControl timeStep; writeInterval 2; }\n";

/// A 2D case: a block of water at rest, a controlDict with (by default) probes and surgeFront.
struct TempCase
{
    fs::path dir;
    SphSettings settings;
    ParticleSet particles;

    explicit TempCase(const std::string& controlEntries, const std::string& functions = probeAndFront)
    {
        static std::atomic<int> counter{0};
        dir = fs::temp_directory_path() /
              ("pcisphSolverRunTest-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(dir);
        fs::create_directories(dir / "system");
        std::ofstream(dir / "system" / "controlDict")
            << "FoamFile\n{\n    format ascii;\n    class dictionary;\n    object controlDict;\n}\n"
            << "application pcisphFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\n"
            << "endTime 0.05;\ndeltaT 0.01;\nadjustTimeStep no;\nwriteControl timeStep;\nwriteInterval 2;\n"
            << controlEntries << "\nfunctions\n{\n"
            << functions << "}\n";
        settings.dimension = 2;
        settings.dp = 0.01;
        particles.dimension = 2;
        particles.dp = 0.01;
        particles.h = settings.h();
        for (int j = 0; j < 10; ++j)
            for (int i = 0; i < 10; ++i)
                particles.push_back({0.005 + 0.01 * i, 0.005 + 0.01 * j, 0}, {0, 0, 0}, 1.0f, 1000.0f,
                                    ParticleType::fluid, 10 * j + i);
        writeParticles(dir / "0" / "particles.vtu", particles);
    }
    ~TempCase()
    {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }

    /// Runs the case to its end; returns the log.
    std::string run(StillSolver& solver)
    {
        std::ostringstream log;
        TimeControl runTime(dir);
        FunctionObjectList functions(runTime.controlDict(), dir, runTime.startTimeName(),
                                     SampleContext::from(settings, solver.particleMass()));
        TimeWriter writer(dir, runTime.startTimeName(), runTime.startTime());
        ParticleSet state = particles;
        SolverRun run(runTime, settings, solver, functions, writer, state, std::chrono::steady_clock::now(), log);
        try {
            while (run.loop()) {}
            run.finish();
        } catch (...) {
            lastLog = log.str();
            throw;
        }
        return log.str();
    }
    std::string lastLog;
};

std::size_t rows(const fs::path& file)
{
    std::ifstream in(file);
    std::size_t n = 0;
    for (std::string line; std::getline(in, line);) n += !line.empty() && line[0] != '#';
    return n;
}

} // namespace

BOOST_AUTO_TEST_CASE(steps_writes_and_function_objects_come_in_their_order)
{
    TempCase c("");
    StillSolver solver(c.particles);
    const std::string log = c.run(solver);
    BOOST_TEST_MESSAGE(log);

    BOOST_TEST(solver.steps == 5);
    BOOST_TEST(log.find("Starting time loop") != std::string::npos);
    BOOST_TEST(log.find("Time = 0.01  deltaT = 0.01  PCISPH: iterations 3") != std::string::npos);
    const std::size_t w2 = log.find("Writing 0.02/particles.vtu"), w4 = log.find("Writing 0.04/particles.vtu");
    BOOST_TEST(w2 != std::string::npos);
    BOOST_TEST(w4 != std::string::npos);
    BOOST_TEST(w2 < log.find("Time = 0.03"));
    BOOST_TEST(log.find("PCISPH: 0 of 5 steps did not converge") != std::string::npos);
    BOOST_TEST(log.find("Wall time: ") != std::string::npos);
    BOOST_TEST(log.substr(log.size() - 4) == "End\n");

    // The time directories and the series.
    for (const char* t : {"0.02", "0.04"}) BOOST_TEST(fs::is_regular_file(c.dir / t / "particles.vtu"));
    BOOST_TEST(!fs::exists(c.dir / "0.01"));
    // A row per step for the probe, one every second step for the front; the probe's
    // particles on the steps without a write came through a transfer of their region.
    BOOST_TEST(rows(c.dir / "postProcessing" / "gauge" / "0" / "p") == 5u);
    BOOST_TEST(rows(c.dir / "postProcessing" / "front" / "0" / "front.dat") == 2u);
    BOOST_TEST(solver.laterDownloads >= 2);
    BOOST_TEST(solver.regionDownloads.load() == solver.laterDownloads);
}

BOOST_AUTO_TEST_CASE(a_time_averaged_probe_copies_only_the_steps_of_its_window)
{
    // Steps every 10 ms, particles written at 20 and 40 ms; one row at 40 ms, the mean over
    // the 15 ms before it: steps 30 and 40 ms are read, 30 ms (no write) through a copy of the
    // probe's region, 40 ms from the written set; the steps at 10, 20 and 50 ms copy nothing
    // for it.
    TempCase c("", "    filtered { type probes; fields (p); probeLocations ((0.05 0.05 0)); writeControl runTime; "
                   "writeInterval 0.04; timeAverage 0.015; }\n");
    StillSolver solver(c.particles);
    c.run(solver);
    BOOST_TEST(solver.laterDownloads == 1);
    BOOST_TEST(solver.regionDownloads.load() == 1);
    const fs::path p = c.dir / "postProcessing" / "filtered" / "0" / "p";
    BOOST_TEST(rows(p) == 1u);
    std::ifstream in(p);
    std::string line;
    while (std::getline(in, line) && line[0] == '#') {}
    std::istringstream row(line);
    double t = 0, value = 0;
    row >> t >> value;
    BOOST_TEST(t == 0.04, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(value == 1.0, boost::test_tools::tolerance(1e-6)); // every particle's p
}

BOOST_AUTO_TEST_CASE(a_failed_write_stops_the_run_saying_what_is_complete)
{
    TempCase c("");
    std::ofstream(c.dir / "0.04") << "in the way\n";
    StillSolver solver(c.particles);
    try {
        c.run(solver);
        BOOST_FAIL("the run did not stop");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        BOOST_TEST_MESSAGE(what);
        BOOST_TEST(what.find("cannot write " + (c.dir / "0.04" / "particles.vtu").string()) == 0u);
        BOOST_TEST(what.find("exists and is not a folder") != std::string::npos);
        BOOST_TEST(what.find("The run stopped at t = ") != std::string::npos);
        BOOST_TEST(what.find("the times written before are complete (the newest: 0.02/particles.vtu)") !=
                   std::string::npos);
    }
    BOOST_TEST(fs::is_regular_file(c.dir / "0.02" / "particles.vtu"));
}

BOOST_AUTO_TEST_CASE(stop_at_says_where_it_stopped)
{
    TempCase c("stopAt nextWrite;");
    StillSolver solver(c.particles);
    const std::string log = c.run(solver);
    BOOST_TEST_MESSAGE(log);
    BOOST_TEST(solver.steps < 5);
    BOOST_TEST(log.find("stopAt nextWrite: stopped at ") != std::string::npos);
}
