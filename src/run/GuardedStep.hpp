// GuardedStep: one time step of pcisphFoam that never crashes or hangs the run. A step that
// produces NaN/Inf or a diverging density error is retried with a smaller dt (adjustTimeStep
// yes) or stops the run after the last good state is written (fixed deltaT, or the smallest
// dt); particles that leave the domain or are removed from inside a wall, and a neighbour
// list that grows, are logged by id and position; an exception inside the solver also stops
// with the last good state written.
#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <sstream>
#include <string>

#include "core/particles/ParticleSet.hpp"
#include "core/time/TimeControl.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/TimeStepControl.hpp"

namespace pcisph {

struct GuardedStepOptions
{
    /// A step whose max density error exceeds this fraction of rho0 has blown up
    /// (PCISPH keeps it near maxDensityError, 1% by default).
    double divergedDensityError = 1.0;
    /// A step that loses more than this fraction of the fluid out of the domain or into the
    /// walls has blown up too (particles shot through or into the walls by a step far too
    /// long): a run that lost its water is no result.
    double lostFluidFraction = 0.05;
    /// Particles named per problem in the log and in error messages.
    std::size_t named = 5;
    /// Steps whose escaped particles are named; later escapes are only counted in the step
    /// log.
    int namedEscapes = 20;
};

class GuardedStep
{
public:
    struct Result
    {
        double dt = 0;     ///< s, the step taken
        StepReport report; ///< of the step taken
        std::string notes; ///< log lines about the step: retries, escaped particles, list growth
    };

    /// `writeLastGood` writes the state at the current time of the run (before the failed
    /// step) when it stops the run.
    GuardedStep(ParticleSolver&, TimeStepControl&, const SphSettings&, std::ostream& log,
                std::function<void(ParticleSet&)> writeLastGood, GuardedStepOptions = GuardedStepOptions());

    /// Logs a neighbour list that had to grow for the start particles (a dense clump),
    /// naming the most crowded ones.
    void checkStart(const ParticleSet& initial);

    /// Takes one step from the current time of runTime (which it does not advance). Throws
    /// std::runtime_error, after writing the last good state, when the run cannot go on: the
    /// message names the time, dt, what went wrong and the particles (ids and positions).
    Result take(const TimeControl& runTime);

    /// Fluid particles at the start of the run and lost out of the domain since.
    std::size_t fluidAtStart() const { return fluidAtStart_; }
    /// Fluid particles removed since the start: out of the domain or from inside walls.
    std::size_t fluidLost() const { return fluidAtStart_ - solver_.fluidCount(); }
    /// Of those, the ones removed from inside walls.
    std::size_t fluidInWalls() const { return fluidInWalls_; }

private:
    [[noreturn]] void stop(const TimeControl& runTime, const std::string& what);
    /// The particles the step removed (they left the domain or got inside a wall), named in
    /// the step notes.
    void nameEscapes();
    /// A warning in the step notes when the fluid lost since the start passes 1, 2, 5, 10,
    /// 20 or 50%.
    void warnOfLosses();
    void nameCrowding(const StepReport& report);

    ParticleSolver& solver_;
    TimeStepControl& dtControl_;
    const SphSettings& settings_;
    std::ostream& log_;
    std::function<void(ParticleSet&)> writeLastGood_;
    GuardedStepOptions options_;
    int escapesNamed_ = 0;
    std::size_t fluidAtStart_ = 0;
    std::size_t fluidInWalls_ = 0;
    /// The share of the fluid lost since the start that was last warned about (a fraction).
    double lossWarned_ = 0;
    std::ostringstream notes_;
};

} // namespace pcisph
