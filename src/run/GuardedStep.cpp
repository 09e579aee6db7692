// GuardedStep: retry, diagnose, or stop with the last good state written.
#include "run/GuardedStep.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "run/ParticleDiagnostics.hpp"
#include "sph/SolverInspection.hpp"
#include "sph/SolverSetup.hpp"

namespace pcisph {

namespace {

std::string number(double v)
{
    std::ostringstream os;
    os << std::setprecision(6) << v;
    return os.str();
}

std::string plural(std::size_t n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

/// Enough tries to halve dt from deltaT to the smallest step (1/1000) several times over:
/// a bound, so that no combination of limits can loop for ever.
constexpr int maxTries = 64;

} // namespace

GuardedStep::GuardedStep(ParticleSolver& solver, TimeStepControl& dtControl, const SphSettings& settings,
                         std::ostream& log, std::function<void(ParticleSet&)> writeLastGood, GuardedStepOptions options)
    : solver_(solver), dtControl_(dtControl), settings_(settings), log_(log), writeLastGood_(std::move(writeLastGood)),
      options_(options), fluidAtStart_(solver.fluidCount())
{
}

void GuardedStep::checkStart(const ParticleSet& initial)
{
    const auto* inspect = dynamic_cast<const SolverInspection*>(&solver_);
    if (!inspect) return;
    // The width a lattice needs (as the solver starts with); more means the start set
    // overflowed it.
    const SmoothingKernel kernel(settings_.kernel, settings_.dimension, float(settings_.h()));
    const int latticeWidth = initialListWidth(latticePrototype(kernel, settings_.dimension, settings_.dp));
    if (inspect->neighbourListWidth() <= latticeWidth) return;
    log_ << "Neighbours: the list grew at the start from room for " << latticeWidth - 1 << " to "
         << inspect->neighbourListWidth() - 1
         << " neighbours a particle; the most crowded:" << describe(mostCrowded(initial, 2 * settings_.h(), 3), 3)
         << "\n";
}

GuardedStep::Result GuardedStep::take(const TimeControl& runTime)
{
    notes_.str("");
    const bool adaptive = dtControl_.settings().adjustTimeStep;
    double previousDt = std::numeric_limits<double>::infinity();
    solver_.saveState();
    const std::size_t fluidBefore = solver_.fluidCount();
    for (int tries = 1;; ++tries) {
        const double dt = runTime.limitDeltaT(dtControl_.next(solver_.stableDeltaT(runTime.maxCo())));
        // The smallest step, or one that no longer shrinks (a landing on a write time can
        // stretch it): retrying cannot help.
        const bool lastTry = !adaptive || dtControl_.atMinimum(dt) || dt >= previousDt || tries >= maxTries;
        previousDt = dt;

        StepReport r;
        try {
            r = solver_.step(dt);
        } catch (const std::exception& e) {
            stop(runTime, "failed in the solver with deltaT = " + number(dt) + ": " + e.what());
        }
        const bool lostFluid = double(r.removedParticles) > options_.lostFluidFraction * double(fluidBefore);

        if (r.finite && !(r.maxDensityError > options_.divergedDensityError) && !lostFluid) {
            if (dtControl_.accept(dt, r.iterations, r.converged, r.maxDensityError, r.startDensityError) || lastTry) {
                if (r.removedParticles > 0) {
                    fluidInWalls_ += std::size_t(r.removedInWalls);
                    nameEscapes();
                    warnOfLosses();
                }
                if (r.neighbourListGrew) nameCrowding(r);
                return {dt, r, notes_.str()};
            }
            notes_ << "    deltaT = " << dt << ": not converged (max density error " << percent(r.maxDensityError)
                   << "), retrying with a smaller step\n";
            solver_.restoreState();
            continue;
        }

        // Blown up: which particles, then retry or stop.
        ParticleSet failed;
        solver_.download(failed);
        std::vector<ParticleNote> bad;
        std::ostringstream what;
        what << "with deltaT = " << dt;
        if (!r.finite) {
            bad = nonFiniteParticles(failed, failed.size());
            what << " produced NaN or Inf in " << plural(bad.size(), "particle") << " (the first listed)";
        } else if (r.maxDensityError > options_.divergedDensityError) {
            what << " diverged: max density error " << percent(r.maxDensityError) << ", above "
                 << percent(options_.divergedDensityError) << " (the largest errors listed)";
            bad = largestDensityErrors(failed, settings_.rho0, options_.named);
        } else {
            ParticleSet before;
            solver_.restoreState();
            solver_.download(before);
            bad = missingParticles(before, failed);
            what << " shot " << plural(bad.size(), "fluid particle") << " of " << fluidBefore
                 << (r.removedInWalls == 0                    ? " out of the domain"
                     : r.removedInWalls == r.removedParticles ? " into the walls"
                                                              : " out of the domain or into the walls")
                 << ", more than " << percent(options_.lostFluidFraction) << " (their state before the step listed)";
        }
        if (!lastTry) {
            dtControl_.reject(dt);
            notes_ << "    the step " << what.str() << ", retrying with a smaller step" << describe(bad, 3) << '\n';
            solver_.restoreState();
            continue;
        }
        what << describe(bad, options_.named);
        what << (adaptive ? "\n    (the smallest step, 1/1000 of controlDict's deltaT, did not help either)"
                          : "\n    (a smaller deltaT, or adjustTimeStep yes to retry with smaller steps, "
                            "may get through)");
        stop(runTime, what.str());
    }
}

void GuardedStep::stop(const TimeControl& runTime, const std::string& what)
{
    log_ << notes_.str() << std::flush;
    std::string saved;
    try {
        solver_.restoreState();
        ParticleSet good;
        solver_.download(good);
        writeLastGood_(good);
        saved = "the last good state is " + runTime.timeName() + "/particles.vtu";
    } catch (const std::exception& e) {
        saved = "the last good state could not be written (" + std::string(e.what()) +
                "); the newest complete time directory holds the latest one";
    }
    throw std::runtime_error("the step from t = " + runTime.timeName() + " " + what + "\n    Stopped: " + saved);
}

void GuardedStep::nameEscapes()
{
    if (escapesNamed_ >= options_.namedEscapes) return;
    ++escapesNamed_;
    // The solver keeps the particles it removed, as they left: only those are copied.
    ParticleSet leftDomain, inWalls;
    solver_.removedInLastStep(leftDomain, inWalls);
    auto notes = [](const ParticleSet& removed) {
        std::vector<ParticleNote> gone;
        for (std::size_t i = 0; i < removed.size(); ++i)
            gone.push_back(ParticleNote{removed.id[i], removed.position(i), removed.velocity(i), ""});
        return gone;
    };
    if (leftDomain.size() > 0)
        notes_ << "    " << plural(leftDomain.size(), "particle") << " left the domain and "
               << (leftDomain.size() == 1 ? "was" : "were")
               << " removed (as they left):" << describe(notes(leftDomain), options_.named) << '\n';
    if (inWalls.size() > 0)
        notes_ << "    " << plural(inWalls.size(), "fluid particle") << " got inside a wall and "
               << (inWalls.size() == 1 ? "was" : "were")
               << " removed: past the wall's surface layer, where no pressure pushes fluid out "
                  "and it stays compressed (density from boundary particles alone at least "
               << percent(double(inWallShare)) << " of rho0):" << describe(notes(inWalls), options_.named) << '\n';
    if (escapesNamed_ == options_.namedEscapes) notes_ << "    (later removals are counted in the step log only)\n";
}

void GuardedStep::warnOfLosses()
{
    // Each step loses little; a run that keeps losing is losing its water. Warned once at
    // each of these shares of the fluid.
    static const double shares[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5};
    if (fluidAtStart_ == 0) return;
    const double lost = double(fluidLost()) / double(fluidAtStart_);
    double reached = 0;
    for (double share : shares)
        if (lost >= share) reached = share;
    if (reached <= lossWarned_) return;
    lossWarned_ = reached;
    const std::size_t inWalls = fluidInWalls_, leftDomain = fluidLost() - inWalls;
    notes_ << "    Warning: " << percent(reached) << " of the fluid has "
           << (inWalls == 0 ? "left the domain" : "been removed") << " since the start (" << fluidLost() << " of "
           << fluidAtStart_ << " particles";
    if (inWalls > 0) notes_ << ": " << leftDomain << " left the domain, " << inWalls << " got inside walls";
    notes_ << "). A splash over an open top loses a few; many mean particles shot out or into the "
              "walls by violent steps, and the result has lost that much water\n";
}

void GuardedStep::nameCrowding(const StepReport& r)
{
    ParticleSet now;
    solver_.download(now);
    notes_ << "    the neighbour list grew to room for " << r.neighbourListWidth - 1
           << " neighbours a particle; the most crowded (neighbours within 2h after the step):"
           << describe(mostCrowded(now, 2 * settings_.h(), 3), 3) << '\n';
}

} // namespace pcisph
