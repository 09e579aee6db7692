// RunSummary: where a run's wall time went and how its pressure solution fared, printed at
// the end of the run.
#pragma once

#include <chrono>
#include <iosfwd>
#include <string>

#include "run/GuardedStep.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

class RunSummary
{
public:
    using Clock = std::chrono::steady_clock;

    /// For an application that started at `started`.
    explicit RunSummary(Clock::time_point started) : started_(started) {}

    /// The set-up is over: the time loop starts now.
    void loopStarts() { startSeconds_ = secondsSince(started_); }
    /// A step of `seconds` that ended at `timeName` with `report`; `pcisph` when its
    /// convergence counts.
    void step(double seconds, const StepReport& report, const std::string& timeName, bool pcisph);
    void sampling(double seconds) { sampleSeconds_ += seconds; }
    void writing(double seconds) { writeSeconds_ += seconds; }

    /// Wall time, fluid lost and (with `pcisph`) convergence, one line each; nothing when no
    /// step was taken.
    void print(std::ostream& os, const GuardedStep& guardedStep, bool pcisph) const;

    static double secondsSince(Clock::time_point since)
    {
        return std::chrono::duration<double>(Clock::now() - since).count();
    }

private:
    Clock::time_point started_;
    double startSeconds_ = 0;
    double stepSeconds_ = 0, sampleSeconds_ = 0, writeSeconds_ = 0; // s
    long steps_ = 0;
    long notConverged_ = 0; ///< steps PCISPH left above maxDensityError
    double worstError_ = 0; ///< the largest density error such a step left
    std::string worstTime_;
};

} // namespace pcisph
