// pcisphFoam: predictive-corrective incompressible SPH (or weakly compressible SPH) for
// free-surface flow. Reads a case, advances the particles in time, writes time directories
// of particles.vtu and runs the function objects of system/controlDict.

#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <streambuf>
#include <string>
#include <thread>

#include "core/args/ArgList.hpp"
#include "core/error/InputError.hpp"
#include "core/signals/StopSignals.hpp"
#include "core/time/TimeControl.hpp"
#include "run/HostMemory.hpp"
#include "run/RestartSetup.hpp"
#include "run/RunLog.hpp"
#include "run/SolverRun.hpp"
#include "run/StartParticles.hpp"
#include "run/TimeWriter.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sph/ParticleSolver.hpp"
#ifdef PCISPH_HAVE_MPI
#include "ParallelCase.hpp"
#include "parallel/MpiCommunicator.hpp"
#endif

namespace fs = std::filesystem;
using namespace pcisph;

static const char* const usage = R"(Usage: pcisphFoam [-case DIR] [-backend cpu|cuda] [-noFunctionObjects] [-parallel]

Reads system/controlDict, system/sphSchemes, system/sphSolution, constant/transportProperties,
constant/g and the particles of the start time (<startTime>/particles.vtu, made by
blockParticles), then advances them to endTime, writing <time>/particles.vtu at the write
times and the case's particles.vtu.series for ParaView.

Examples:
  pcisphFoam                         # the case in the current folder, CUDA if present
  pcisphFoam -case tutorials/damBreak2D -backend cpu
  pcisphFoam -noFunctionObjects      # skip probes and gauges
  mpirun -np 2 pcisphFoam -parallel  # on the subdomains of system/decomposeParDict

Ctrl-C (SIGINT), SIGTERM or SIGHUP finishes the current step, writes it and stops (exit 0);
a second signal stops at once. Setting 'stopAt writeNow;' in controlDict during the run does
the same. 'startFrom latestTime;' (the default) then continues from the newest complete time.

Reliability:
  Time directories appear complete or not at all (written in a hidden folder, flushed and
  renamed), and particles.vtu.series lists only complete files, whenever the run is killed.
  A full disk or an unwritable case stops the run with an error naming the path (exit 1);
  the times written before stay intact.
  A step that gives NaN/Inf, a diverging density error (above 100%) or shoots more than
  5% of the fluid out of the domain is retried with a smaller step (adjustTimeStep yes) or,
  with a fixed deltaT, stops the run (exit 1) after writing the last good state; the log
  names the particles (id, position, velocity). Particles that leave the domain are
  removed and named; a neighbour list that overflows grows and is logged.
  Deterministic mode: with a fixed deltaT (adjustTimeStep no) on the cpu backend, a run
  stopped at a written time and restarted gives the same particles as one that was not
  interrupted, whatever the thread count. With adjustTimeStep yes a restart begins again
  at controlDict's deltaT, so it agrees within the accuracy of the time stepping only.
  writeControl timeStep counts steps from the restart (as the time index restarts at 0).
)";

#ifdef PCISPH_HAVE_MPI
namespace {

/// Where the ranks other than 0 of a parallel run send their log: nowhere.
class NullBuffer final : public std::streambuf
{
protected:
    int overflow(int c) override { return c == traits_type::eof() ? 0 : c; }
};

bool asksForParallel(int argc, char** argv)
{
    for (int i = 1; i < argc; ++i)
        if (std::strcmp(argv[i], "-parallel") == 0) return true;
    return false;
}

} // namespace
#endif

int main(int argc, char** argv)
{
    const auto started = std::chrono::steady_clock::now();
#ifdef PCISPH_HAVE_MPI
    // MPI starts before anything else, and only for -parallel: a serial run needs no mpirun.
    std::unique_ptr<MpiSession> mpi;
    NullBuffer nowhere;
    std::streambuf* const console = std::cout.rdbuf();
    if (asksForParallel(argc, argv)) {
        mpi = std::make_unique<MpiSession>(&argc, &argv);
        if (!mpi->world().master()) std::cout.rdbuf(&nowhere);
    }
#endif
    const int code = runApplication("pcisphFoam", [&]() -> int {
        ArgList args("pcisphFoam", "PCISPH free-surface particle solver", usage);
        args.addOption("backend", "cpu|cuda", "the backend (default: cuda when present, else cpu)");
        args.addBoolOption("noFunctionObjects", "do not run the function objects of controlDict");
        args.addBoolOption("parallel", "run on the ranks of mpirun, on the subdomains of system/decomposeParDict");
        if (!args.parse(argc, argv)) return 0;
        if (args.found("parallel")) {
#ifdef PCISPH_HAVE_MPI
            Communicator& comm = mpi->world();
            try {
                return runParallelCase(args, comm, started);
            } catch (const ErrorOnAnotherRank&) {
                return 1;
            } catch (const InputError&) {
                if (comm.master()) throw; // every rank read the same input: rank 0 reports it
                return 1;
            } catch (const ErrorOnEveryRank&) {
                if (comm.master()) throw; // a failed write: every rank stops here, rank 0 reports it
                return 1;
            } catch (const std::exception& e) {
                // An error the other ranks, waiting on this one, may not know of: every rank
                // ends. Where all ranks stop alike (a step that cannot go on), rank 0's
                // message is the one: the others wait for rank 0's end to end them first.
                if (!comm.master()) std::this_thread::sleep_for(std::chrono::seconds(2));
                std::cout << std::flush;
                std::cerr << "\n--> pcisphFoam" << (comm.master() ? "" : " (rank " + std::to_string(comm.rank()) + ")")
                          << ": " << e.what() << "\n"
                          << std::endl;
                if (comm.size() > 1) MpiSession::abortAll(1);
                return 1;
            }
#else
            throw InputError("-parallel: this pcisphFoam was built without MPI (install libopenmpi-dev and build again)");
#endif
        }
        const fs::path& caseDir = args.caseDir();
        // A file size limit or a closed log pipe must fail a write, not kill the run.
        StopSignals::ignoreWriteFailureSignals();
        keepFreedHostMemory(); // the loop's host buffers come and go every few steps

        // The case's clock, particles and physics, all checked before any step.
        TimeControl runTime(caseDir);
        std::string noCuda;
        const Backend backend = selectBackend(args.getOrDefault("backend", ""), &noCuda);
        ParticleSet particles = readStartParticles(runTime);
        SphSettings settings = readSphSettings(caseDir, particles.dimension, particles.dp);
        const std::string restart = keepFirstTimeSetup(settings, caseDir, runTime.startTimeName());
        args.printBanner(std::cout);

        std::unique_ptr<ParticleSolver> solver = makeParticleSolver(backend, settings, particles);
#ifndef PCISPH_HAVE_CUDA
        noCuda.clear(); // a CPU-only build always runs on the CPU: nothing to explain
#endif
        logSetup(std::cout, *solver, settings, runTime, particles.size(), args.found("backend") ? "" : noCuda, restart);

        SampleContext context = SampleContext::from(settings, solver->particleMass());
        context.regions = std::make_shared<const ParticleRegions>(ParticleRegions::of(particles));
        FunctionObjectList functions = args.found("noFunctionObjects")
                                           ? FunctionObjectList()
                                           : FunctionObjectList(runTime.controlDict(), caseDir, runTime.startTimeName(),
                                                                context);
        TimeWriter writer(caseDir, runTime.startTimeName(), runTime.startTime());
        for (const std::string& line : writer.tidied()) std::cout << "Tidied   : " << line << '\n';
        std::cout << '\n';

        SolverRun run(runTime, settings, *solver, functions, writer, particles, started, std::cout);
        while (run.loop()) {}
        run.finish();
        return 0;
    });
#ifdef PCISPH_HAVE_MPI
    std::cout.rdbuf(console);
#endif
    return code;
}
