// RunSummary: the lines a run ends with.
#include "run/RunSummary.hpp"

#include <iomanip>
#include <ostream>
#include <sstream>

#include "run/ParticleDiagnostics.hpp"

namespace pcisph {

void RunSummary::step(double seconds, const StepReport& report, const std::string& timeName, bool pcisph)
{
    stepSeconds_ += seconds;
    ++steps_;
    if (pcisph && !report.converged) {
        ++notConverged_;
        if (report.maxDensityError > worstError_) {
            worstError_ = report.maxDensityError;
            worstTime_ = timeName;
        }
    }
}

void RunSummary::print(std::ostream& os, const GuardedStep& guardedStep, bool pcisph) const
{
    if (steps_ == 0) return;
    std::ostringstream summary;
    summary << std::setprecision(4) << "Wall time: " << secondsSince(started_) << " s in all: start " << startSeconds_
            << " s, steps " << stepSeconds_ << " s (" << steps_ << " steps, " << 1e3 * stepSeconds_ / double(steps_)
            << " ms each), function objects " << sampleSeconds_ << " s, writing " << writeSeconds_ << " s\n";
    const std::size_t lost = guardedStep.fluidLost(), inWalls = guardedStep.fluidInWalls();
    if (lost > 0 && inWalls == 0)
        summary << "Fluid: " << lost << " of " << guardedStep.fluidAtStart() << " particles left the domain\n";
    else if (lost > 0)
        summary << "Fluid: " << lost << " of " << guardedStep.fluidAtStart() << " particles removed: " << lost - inWalls
                << " left the domain, " << inWalls << " got inside walls\n";
    if (pcisph)
        summary << "PCISPH: " << notConverged_ << " of " << steps_ << " steps did not converge"
                << (notConverged_ > 0
                        ? " (the largest density error left " + percent(worstError_) + ", at t = " + worstTime_ + ")"
                        : "")
                << '\n';
    os << summary.str();
}

} // namespace pcisph
