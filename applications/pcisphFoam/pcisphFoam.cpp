// pcisphFoam: predictive-corrective incompressible SPH (or weakly compressible SPH) for
// free-surface flow. Reads a case, advances the particles in time, writes time directories
// of particles.vtu and runs the function objects of system/controlDict.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "core/args/ArgList.hpp"
#include "core/error/InputError.hpp"
#include "core/signals/StopSignals.hpp"
#include "core/time/TimeControl.hpp"
#include "io/ParticleFile.hpp"
#include "run/GuardedStep.hpp"
#include "run/HostMemory.hpp"
#include "run/ParticleDiagnostics.hpp"
#include "run/RestartSetup.hpp"
#include "run/TimeWriter.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/TimeStepControl.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

static const char* const usage = R"(Usage: pcisphFoam [-case DIR] [-backend cpu|cuda] [-noFunctionObjects]

Reads system/controlDict, system/sphSchemes, system/sphSolution, constant/transportProperties,
constant/g and the particles of the start time (<startTime>/particles.vtu, made by
blockParticles), then advances them to endTime, writing <time>/particles.vtu at the write
times and the case's particles.vtu.series for ParaView.

Examples:
  pcisphFoam                         # the case in the current folder, CUDA if present
  pcisphFoam -case tutorials/damBreak2D -backend cpu
  pcisphFoam -noFunctionObjects      # skip probes and gauges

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

namespace {

/// The start time's particles, checked against the case before the first step.
ParticleSet readStartParticles(const TimeControl& runTime)
{
    const fs::path file = runTime.caseDir() / runTime.startTimeName() / "particles.vtu";
    ParticleSet particles = readParticles(file);
    const std::string name = (fs::path(runTime.startTimeName()) / "particles.vtu").string();
    if (particles.dimension != 2 && particles.dimension != 3)
        throw InputError(name, 0, "field data 'dimension' is " + std::to_string(particles.dimension),
                         "expected 2 or 3");
    if (!(particles.dp > 0))
        throw InputError(name, 0, "field data 'dp' is not a positive spacing");
    if (particles.count(ParticleType::fluid) == 0)
        throw InputError(name, 0, "no fluid particles", "nothing to simulate");
    const auto bad = nonFiniteParticles(particles, particles.size());
    if (!bad.empty())
        throw InputError(name, 0, "NaN or Inf in " + std::to_string(bad.size()) + " particle" +
                                      (bad.size() == 1 ? "" : "s"), "the first:" + describe(bad, 5));

    // The generator's dictionary, when the case has one, must describe the same lattice.
    const fs::path genFile = runTime.caseDir() / "system" / "blockParticlesDict";
    if (fs::exists(genFile)) {
        const Dictionary gen = Dictionary::read(genFile);
        if (gen.found("dimension") && gen.get<int>("dimension") != particles.dimension)
            gen.error("dimension", "dimension " + std::to_string(gen.get<int>("dimension")) +
                                       " disagrees with " + name + " (dimension " +
                                       std::to_string(particles.dimension) +
                                       "); run blockParticles again");
        if (gen.found("dp") && std::abs(gen.get<double>("dp") - particles.dp) > 1e-6 * particles.dp)
            gen.error("dp", "dp disagrees with " + name + " (dp " + std::to_string(particles.dp) +
                                "); run blockParticles again");
    }
    return particles;
}

TimeStepControl::Settings timeStepSettings(const TimeControl& runTime, const SphSettings& sph)
{
    TimeStepControl::Settings s;
    s.adjustTimeStep = runTime.adjustTimeStep();
    s.deltaT = runTime.requestedDeltaT();
    s.maxCo = runTime.maxCo();
    s.maxDeltaT = runTime.maxDeltaT();
    s.iterationFeedback = (sph.solver == SolverMethod::PCISPH);
    s.minIterations = sph.minIterations;
    s.maxIterations = sph.maxIterations;
    s.maxDensityError = sph.maxDensityError;
    return s;
}

/// The log of one step, as OpenFOAM's solvers print it.
void logStep(const TimeControl& runTime, const SphSettings& settings, const ParticleSolver& solver,
             const StepReport& r, const std::string& notes)
{
    std::cout << "Time = " << runTime.timeName() << "  deltaT = " << runTime.deltaT() << "  ";
    if (settings.solver == SolverMethod::PCISPH) {
        std::cout << "PCISPH: iterations " << r.iterations << ", max density error " << percent(r.maxDensityError);
        if (!r.converged)
            std::cout << " (not converged; compression at the start " << percent(r.startDensityError)
                      << "; largest error: id " << r.worstId << " at " << r.worstPosition << ")";
    } else
        std::cout << "WCSPH: max density error " << percent(r.maxDensityError);
    std::cout << "\n    particles " << solver.fluidCount() << " fluid, " << solver.boundaryCount()
              << " boundary";
    if (r.removedParticles > r.removedInWalls)
        std::cout << ", " << r.removedParticles - r.removedInWalls << " left the domain";
    if (r.removedInWalls > 0) std::cout << ", " << r.removedInWalls << " removed from inside walls";
    std::cout << "; neighbours mean " << std::setprecision(3) << r.meanNeighbours << " max "
              << r.maxNeighbours << ", list width " << r.neighbourListWidth
              << (r.neighbourListGrew ? " (grown)" : "") << "; max |U| " << r.maxSpeed
              << " m/s" << std::setprecision(6) << '\n' << notes;

    const double clock = runTime.elapsedClockTime();
    const double done = runTime.value() - runTime.startTime();
    const double left = runTime.endTime() - runTime.value();
    std::cout << "    ExecutionTime = " << runTime.elapsedCpuTime() << " s  ClockTime = "
              << std::lround(clock) << " s";
    if (done > 0 && left > 0) std::cout << "  (about " << std::lround(clock * left / done) << " s left)";
    std::cout << "\n\n";
}

} // namespace

int main(int argc, char** argv)
{
    const auto started = std::chrono::steady_clock::now();
    return runApplication("pcisphFoam", [&]() -> int {
        ArgList args("pcisphFoam", "PCISPH free-surface particle solver", usage);
        args.addOption("backend", "cpu|cuda", "the backend (default: cuda when present, else cpu)");
        args.addBoolOption("noFunctionObjects", "do not run the function objects of controlDict");
        if (!args.parse(argc, argv)) return 0;
        const fs::path& caseDir = args.caseDir();
        // A file size limit or a closed log pipe must fail a write, not kill the run.
        StopSignals::ignoreWriteFailureSignals();
        keepFreedHostMemory(); // the loop's host buffers come and go every few steps

        // ---- set up: the case's clock, particles and physics, all checked before any step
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
        std::cout << "Backend  : " << solver->backendDescription()
                  << (args.found("backend") || noCuda.empty() ? "" : " (" + noCuda + ")") << '\n'
                  << "Solver   : " << nameOf(settings.solver) << ", kernel " << kernelTypeName(settings.kernel)
                  << ", h = " << settings.h() << " m, particle mass " << solver->particleMass()
                  << " kg\n"
                  << "Particles: " << solver->fluidCount() << " fluid, " << solver->boundaryCount()
                  << " boundary, from " << runTime.startTimeName() << "/particles.vtu\n";
        const std::size_t outside = particles.size() - solver->fluidCount() - solver->boundaryCount();
        if (outside > 0) std::cout << "           (" << outside << " outside the domain, removed)\n";
        if (!restart.empty()) std::cout << "Restart  : " << restart << '\n';

        FunctionObjectList functions = args.found("noFunctionObjects")
            ? FunctionObjectList()
            : FunctionObjectList(runTime.controlDict(), caseDir, runTime.startTimeName(),
                                 SampleContext::from(settings, solver->particleMass()));

        TimeWriter writer(caseDir, runTime.startTimeName(), runTime.startTime());
        for (const std::string& line : writer.tidied()) std::cout << "Tidied   : " << line << '\n';
        std::cout << '\n';

        TimeStepControl dtControl(timeStepSettings(runTime, settings));
        StopSignals::install();

        long writtenIndex = 0; // the start time is on disk already
        auto stoppedAfterFailedWrite = [&](const std::string& name) {
            const auto& listed = writer.series().entries();
            return "The run stopped at t = " + name + "; the times written before are complete (the newest: " +
                   (listed.empty() ? runTime.startTimeName() : listed.back().name) +
                   "). Make room, then run again: startFrom latestTime goes on from there.";
        };
        // Writes the state as the time directory of now: on a host thread of its own while the
        // solver goes on (inBackground), else before returning. A failed write, also one in
        // the background found at the next write, stops the run with what it wrote intact.
        auto writeState = [&](ParticleSet& state, bool inBackground) {
            const std::string name = runTime.timeName();
            state.time = runTime.value();
            try {
                if (inBackground) {
                    writer.writeInBackground(name, runTime.value(), std::move(state), runTime.purgeList());
                } else {
                    writer.finishWrites();
                    writer.write(name, runTime.value(), state, runTime.purgeList());
                }
            } catch (const std::runtime_error& e) {
                throw std::runtime_error(std::string(e.what()) + "\n    " + stoppedAfterFailedWrite(name));
            }
            writtenIndex = runTime.timeIndex();
            std::cout << "Writing " << name << "/particles.vtu\n" << std::flush;
        };
        GuardedStep guardedStep(*solver, dtControl, settings, std::cout, [&](ParticleSet& lastGood) {
            if (runTime.timeIndex() > writtenIndex) writeState(lastGood, false);
        });

        guardedStep.checkStart(particles);

        // Host copies for the function objects, reused from step to step: the particles
        // around the gauges, or all of them, handed to the sampling thread.
        ParticleRequest gauges;
        ParticleSet sampled;

        // Where the wall time goes, for the summary at the end (s).
        double stepSeconds = 0, sampleSeconds = 0, writeSeconds = 0;
        long steps = 0;
        // Steps PCISPH left above maxDensityError, for the summary at the end.
        long notConverged = 0;
        double worstError = 0;
        std::string worstTime;
        auto seconds = [](auto since) {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
        };

        // ---- the time loop
        const double startSeconds = seconds(started);
        std::cout << "Starting time loop\n\n";
        while (runTime.running()) {
            if (runTime.readIfModified())
                std::cout << "Re-read system/controlDict (stopAt " << runTime.stopAt() << ", endTime "
                          << runTime.endTime() << ")\n";

            // One step: retried with a smaller dt, or the run stopped with its last good state.
            auto t0 = std::chrono::steady_clock::now();
            const GuardedStep::Result step = guardedStep.take(runTime);
            stepSeconds += seconds(t0);
            ++steps;
            runTime.advance(step.dt);
            logStep(runTime, settings, *solver, step.report, step.notes);
            if (settings.solver == SolverMethod::PCISPH && !step.report.converged) {
                ++notConverged;
                if (step.report.maxDensityError > worstError) {
                    worstError = step.report.maxDensityError;
                    worstTime = runTime.timeName();
                }
            }

            // ---- function objects and writing, with one copy from the device when due:
            // all particles to write; else those around the gauges that are due (all of
            // them for surgeFront), sampled on a host thread while the next step runs (the
            // gauges' copy completes there too).
            const long index = runTime.timeIndex();
            const bool write = runTime.writeTime();
            const bool sample = functions.due(index, runTime.value(), write);
            const bool stopNow = StopSignals::requested();
            t0 = std::chrono::steady_clock::now();
            if (write || stopNow) solver->download(particles);
            writeSeconds += seconds(t0);
            t0 = std::chrono::steady_clock::now();
            if (sample) {
                if (write || stopNow) {
                    functions.execute(particles, index, runTime.value(), write);
                } else {
                    if (functions.dueRegion(index, runTime.value(), write, gauges.regions)) {
                        // The copy completes on the sampling thread: no wait here.
                        std::shared_ptr<ParticleTransfer> transfer = solver->downloadLater(gauges);
                        functions.executeInBackground([transfer](ParticleSet& out) { transfer->complete(out); },
                                                      index, runTime.value(), write);
                    } else {
                        solver->download(sampled); // surgeFront needs every particle
                        functions.executeInBackground(sampled, index, runTime.value(), write);
                    }
                }
            }
            sampleSeconds += seconds(t0);
            t0 = std::chrono::steady_clock::now();
            if (write || stopNow) writeState(particles, !stopNow);
            writeSeconds += seconds(t0);
            if (stopNow) {
                std::cout << StopSignals::signalName() << ": wrote " << runTime.timeName()
                          << "/particles.vtu and stopped; startFrom latestTime goes on from there\n";
                break;
            }
        }
        if (!StopSignals::requested() && runTime.value() < runTime.endTime() && runTime.stopAt() != "endTime")
            std::cout << "stopAt " << runTime.stopAt() << ": stopped at " << runTime.timeName()
                      << (writtenIndex == runTime.timeIndex() ? " (written)" : " (not written)") << '\n';

        {
            const auto t0 = std::chrono::steady_clock::now();
            functions.finish();
            sampleSeconds += seconds(t0);
        }
        {
            const auto t0 = std::chrono::steady_clock::now();
            try {
                writer.finishWrites();
            } catch (const std::runtime_error& e) {
                throw std::runtime_error(std::string(e.what()) + "\n    " + stoppedAfterFailedWrite(runTime.timeName()));
            }
            writeSeconds += seconds(t0);
        }
        if (steps > 0) {
            std::ostringstream summary;
            summary << std::setprecision(4) << "Wall time: " << seconds(started) << " s in all: start "
                    << startSeconds << " s, steps " << stepSeconds << " s (" << steps
                    << " steps, " << 1e3 * stepSeconds / double(steps) << " ms each), function objects "
                    << sampleSeconds << " s, writing " << writeSeconds << " s\n";
            const std::size_t lost = guardedStep.fluidLost(), inWalls = guardedStep.fluidInWalls();
            if (lost > 0 && inWalls == 0)
                summary << "Fluid: " << lost << " of " << guardedStep.fluidAtStart() << " particles left the domain\n";
            else if (lost > 0)
                summary << "Fluid: " << lost << " of " << guardedStep.fluidAtStart() << " particles removed: "
                        << lost - inWalls << " left the domain, " << inWalls << " got inside walls\n";
            if (settings.solver == SolverMethod::PCISPH)
                summary << "PCISPH: " << notConverged << " of " << steps << " steps did not converge"
                        << (notConverged > 0 ? " (the largest density error left " + percent(worstError) +
                                                   ", at t = " + worstTime + ")"
                                             : "")
                        << '\n';
            std::cout << summary.str();
        }
        std::cout << "End\n" << std::flush;
        return 0;
    });
}
