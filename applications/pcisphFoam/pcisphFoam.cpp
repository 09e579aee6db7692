// pcisphFoam: predictive-corrective incompressible SPH (or weakly compressible SPH) for
// free-surface flow. Reads a case, advances the particles in time, writes time directories
// of particles.vtu and runs the function objects of system/controlDict.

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

Ctrl-C (SIGINT) or SIGTERM finishes the current step, writes it and stops; a second signal
stops at once. Setting 'stopAt writeNow;' in controlDict during the run does the same.
)";

namespace {

/// The backend named by -backend, or CUDA when this binary has it and a device is present.
Backend selectBackend(const ArgList& args)
{
    std::string whyNot;
    const bool cudaHere = cudaBackendAvailable(&whyNot);
    if (!args.found("backend")) return cudaHere ? Backend::cuda : Backend::cpu;
    const std::string name = args.get("backend");
    if (name == "cpu") return Backend::cpu;
    if (name == "cuda") {
        if (!cudaHere) throw InputError("-backend cuda: " + whyNot + "; use -backend cpu");
        return Backend::cuda;
    }
    throw InputError("-backend '" + name + "': expected cpu or cuda");
}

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
    s.iterationFeedback = (sph.solver == "PCISPH");
    s.minIterations = sph.minIterations;
    s.maxIterations = sph.maxIterations;
    return s;
}

std::string percent(double fraction)
{
    std::ostringstream os;
    os << std::setprecision(3) << 100 * fraction << '%';
    return os.str();
}

/// The log of one step, as OpenFOAM's solvers print it.
void logStep(const TimeControl& runTime, const SphSettings& settings, const ParticleSolver& solver,
             const StepReport& r)
{
    std::cout << "Time = " << runTime.timeName() << "  deltaT = " << runTime.deltaT() << "  ";
    if (settings.solver == "PCISPH")
        std::cout << "PCISPH: iterations " << r.iterations << ", max density error "
                  << percent(r.maxDensityError) << (r.converged ? "" : " (not converged)");
    else
        std::cout << "WCSPH: max density error " << percent(r.maxDensityError);
    std::cout << "\n    particles " << solver.fluidCount() << " fluid, " << solver.boundaryCount()
              << " boundary";
    if (r.removedParticles > 0) std::cout << ", " << r.removedParticles << " left the domain";
    std::cout << "; neighbours mean " << std::setprecision(3) << r.meanNeighbours << " max "
              << r.maxNeighbours << ", list width " << r.neighbourListWidth
              << (r.neighbourListGrew ? " (grown)" : "") << "; max |U| " << r.maxSpeed
              << " m/s" << std::setprecision(6) << '\n';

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
    return runApplication("pcisphFoam", [&]() -> int {
        ArgList args("pcisphFoam", "PCISPH free-surface particle solver", usage);
        args.addOption("backend", "cpu|cuda", "the backend (default: cuda when present, else cpu)");
        args.addBoolOption("noFunctionObjects", "do not run the function objects of controlDict");
        if (!args.parse(argc, argv)) return 0;
        const fs::path& caseDir = args.caseDir();

        // ---- set up: the case's clock, particles and physics, all checked before any step
        TimeControl runTime(caseDir);
        const Backend backend = selectBackend(args);
        ParticleSet particles = readStartParticles(runTime);
        const SphSettings settings = readSphSettings(caseDir, particles.dimension, particles.dp);
        args.printBanner(std::cout);

        std::unique_ptr<ParticleSolver> solver = makeParticleSolver(backend, settings, particles);
        std::cout << "Backend  : " << solver->backendDescription() << '\n'
                  << "Solver   : " << settings.solver << ", kernel " << settings.kernel
                  << ", h = " << settings.h() << " m, particle mass " << solver->particleMass()
                  << " kg\n"
                  << "Particles: " << solver->fluidCount() << " fluid, " << solver->boundaryCount()
                  << " boundary, from " << runTime.startTimeName() << "/particles.vtu\n\n";

        FunctionObjectList functions = args.found("noFunctionObjects")
            ? FunctionObjectList()
            : FunctionObjectList(runTime.controlDict(), caseDir, runTime.startTimeName(),
                                 SampleContext::from(settings, solver->particleMass()));

        ParticleSeries series = ParticleSeries::read(caseDir);
        series.dropAfter(runTime.startTime()); // a restart forgets the times it will redo
        series.add(runTime.startTimeName(), runTime.startTime());
        series.write(caseDir);

        TimeStepControl dtControl(timeStepSettings(runTime, settings));
        StopSignals::install();

        auto writeState = [&](ParticleSet& state) {
            const std::string name = runTime.timeName();
            state.time = runTime.value();
            writeParticles(caseDir / name / "particles.vtu", state);
            series.add(name, runTime.value());
            for (const fs::path& old : runTime.purgeList()) {
                series.remove(old.filename().string());
                fs::remove_all(old);
            }
            series.write(caseDir);
            std::cout << "Writing " << name << "/particles.vtu\n" << std::flush;
        };

        // ---- the time loop
        std::cout << "Starting time loop\n\n";
        while (runTime.running()) {
            if (runTime.readIfModified()) std::cout << "Re-read system/controlDict\n";

            // One step, retried with a smaller dt while the density error does not converge.
            StepReport report;
            double dt = 0;
            solver->saveState();
            for (;;) {
                dt = runTime.limitDeltaT(dtControl.next(solver->stableDeltaT(runTime.maxCo())));
                report = solver->step(dt);
                const bool blewUp = !report.finite || report.maxDensityError > 1.0;
                if (!blewUp && dtControl.accept(dt, report.iterations, report.converged)) break;
                if (blewUp && (!dtControl.settings().adjustTimeStep || dtControl.atMinimum(dt))) {
                    const auto bad = solver->badParticles(5);
                    solver->restoreState();
                    solver->download(particles);
                    if (runTime.timeIndex() > 0) writeState(particles);
                    std::ostringstream msg;
                    msg << "the step from t = " << runTime.timeName() << " with deltaT = " << dt
                        << (report.finite ? " diverged (max density error " +
                                                percent(report.maxDensityError) + ")"
                                          : " produced NaN or Inf")
                        << "; the last good state is " << runTime.timeName()
                        << "/particles.vtu. Particles:";
                    for (const auto& b : bad)
                        msg << "\n    id " << b.id << " at " << b.position << ": " << b.what;
                    throw std::runtime_error(msg.str());
                }
                if (blewUp) dtControl.reject(dt);
                std::cout << "    deltaT = " << dt << (blewUp ? ": the step blew up" : ": not converged")
                          << ", retrying with a smaller step\n";
                solver->restoreState();
            }
            runTime.advance(dt);
            logStep(runTime, settings, *solver, report);

            // ---- function objects and writing, with one copy from the device when due
            const bool sample = functions.due(runTime.timeIndex(), runTime.value(), runTime.writeTime());
            const bool stopNow = StopSignals::requested();
            if (sample || runTime.writeTime() || stopNow) solver->download(particles);
            if (sample) functions.execute(particles, runTime.timeIndex(), runTime.value(), runTime.writeTime());
            if (runTime.writeTime() || stopNow) writeState(particles);
            if (stopNow) {
                std::cout << "Signal " << StopSignals::signalNumber() << ": wrote " << runTime.timeName()
                          << " and stopped\n";
                break;
            }
        }

        std::cout << "End\n" << std::flush;
        return 0;
    });
}
