// WriteControl: when a function object writes a row (OpenFOAM's writeControl/writeInterval,
// timeStart/timeEnd).
#pragma once

#include <limits>
#include <string>

#include "core/dictionary/Dictionary.hpp"

namespace pcisph {

class WriteControl
{
public:
    enum class Kind {
        timeStep,         ///< every writeInterval-th time step (default: every step)
        writeTime,        ///< every writeInterval-th write time of the run
        runTime,          ///< the first step at or after each multiple of writeInterval (s)
        adjustableRunTime ///< as runTime; nextTime() tells the solver where to land
    };

    /// Every step.
    WriteControl() = default;
    /// Reads writeControl, writeInterval, timeStart, timeEnd of a function object's
    /// dictionary; intervals count from startTime (s). Bad values: InputError naming the
    /// file and line.
    WriteControl(const Dictionary& dict, double startTime);

    /// Whether the step (timeIndex steps after the start, at time s, writeTime if the solver
    /// writes this step) gets a row. Cheap; for writeTime it counts write times once per
    /// timeIndex, so it may be called any number of times per step.
    bool due(long timeIndex, double time, bool writeTime) const;
    /// Records that a row was written at this step.
    void executed(long timeIndex, double time);
    /// The next time (s) after `time` that an adjustableRunTime control wants to land on;
    /// +inf for the other kinds.
    double nextTime(double time) const;
    /// Whether a row may come within `lead` s of `time` (a time-averaged probe samples the
    /// steps before its rows): for runTime and adjustableRunTime when the next multiple of
    /// writeInterval at or after `time` is at most `lead` away; for timeStep and writeTime,
    /// whose rows are not known ahead, always; never outside [timeStart - lead, timeEnd].
    bool rowWithin(double time, double lead) const;
    /// The earliest time a window of `lead` s before the next row may start, seen from a
    /// step at `time` that writes no row: that row's multiple of writeInterval less `lead`
    /// for runTime and adjustableRunTime; -inf for timeStep and writeTime.
    double windowStart(double time, double lead) const;

    Kind kind() const { return kind_; }
    /// The keyword as written in the dictionary.
    static std::string name(Kind);

private:
    long runTimeIndex(double time) const;
    /// The first multiple of writeInterval (from startTime) at or after `time`, s.
    double rowTimeAtOrAfter(double time) const;

    Kind kind_ = Kind::timeStep;
    long steps_ = 1;       ///< writeInterval for timeStep / writeTime
    double interval_ = 0;  ///< writeInterval for runTime / adjustableRunTime, s
    double startTime_ = 0; ///< s
    double timeStart_ = -std::numeric_limits<double>::infinity();
    double timeEnd_ = std::numeric_limits<double>::infinity();
    long lastRunTimeIndex_ = 0;
    mutable long writeTimesSeen_ = 0;    ///< write times counted so far
    mutable long lastCountedIndex_ = -1; ///< the timeIndex last counted
};

} // namespace pcisph
