// TimeControl: the case's clock, as OpenFOAM's Time: start, stop, write times, time
// directory names, purgeWrite and run-time modification of system/controlDict.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/dictionary/Dictionary.hpp"

namespace pcisph {

/// Time directories of a case: names that parse as numbers, oldest first.
struct TimeDirectory
{
    double value;
    std::string name;
};
/// Every numeric directory of the case (a missing case folder is an InputError).
std::vector<TimeDirectory> listTimeDirectories(const std::filesystem::path& caseDir);
/// Whether <caseDir>/<time>/particles.vtu (or a parallel run's particles.pvtu) exists.
bool holdsParticles(const std::filesystem::path& caseDir, const TimeDirectory& time);
/// The time directories that hold a particles.vtu, oldest first.
std::vector<TimeDirectory> listParticleTimes(const std::filesystem::path& caseDir);

/// Formats a time as OpenFOAM does with timeFormat (general|fixed|scientific) and
/// timePrecision: 0.1, never 0.100000000001.
std::string formatTimeName(double t, const std::string& timeFormat = "general", int timePrecision = 6);

class TimeControl
{
public:
    /// Reads <caseDir>/system/controlDict (every key of case-format.md, checked: a wrong
    /// value or an unknown keyword is an InputError naming file and line) and resolves
    /// startFrom against the time directories present: firstTime the oldest, startTime the
    /// directory of that value (missing: InputError), latestTime the newest one holding a
    /// particles.vtu (else the newest). Required: endTime, deltaT, writeInterval (and
    /// startTime with startFrom startTime). Defaults as OpenFOAM: startFrom latestTime,
    /// stopAt endTime, writeControl timeStep, purgeWrite 0, timeFormat general,
    /// timePrecision 6, runTimeModifiable yes, adjustTimeStep no. writeFormat,
    /// writePrecision and writeCompression are accepted (and checked) for OpenFOAM
    /// controlDicts; particle files are always compressed binary.
    explicit TimeControl(const std::filesystem::path& caseDir);

    const std::filesystem::path& caseDir() const { return caseDir_; }
    /// The dictionary as last read (after a re-read, the new one); other code reads
    /// controlDict().subDict("functions") and the like from it.
    const Dictionary& controlDict() const { return controlDict_; }
    /// The controlDict's `application` ("" when absent).
    std::string application() const;

    // ---- the clock ---------------------------------------------------------------------
    double startTime() const;          ///< resolved from startFrom
    std::string startTimeName() const; ///< the directory the run starts from
    double endTime() const;
    double value() const;         ///< current time, s
    std::string timeName() const; ///< directory name of the current time
    long timeIndex() const;       ///< steps taken since the start
    double deltaT() const;        ///< the last step's dt

    /// The controlDict's deltaT (the fixed step, or the first step when adjustable).
    double requestedDeltaT() const;
    bool adjustTimeStep() const;
    double maxCo() const;     ///< default 0.4
    double maxDeltaT() const; ///< s; default: no limit (a very large number)

    /// writeControl: timeStep|runTime|adjustableRunTime|clockTime|cpuTime.
    const std::string& writeControl() const;
    /// writeInterval: steps (timeStep) or seconds (the others).
    double writeInterval() const;
    /// stopAt: endTime|writeNow|noWriteNow|nextWrite.
    const std::string& stopAt() const;
    int purgeWrite() const;
    const std::string& timeFormat() const;
    int timePrecision() const; ///< raised automatically when two write times would share a name
    bool runTimeModifiable() const;
    /// The next write time (adjustableRunTime and runTime), s; +infinity otherwise.
    double nextWriteTime() const;

    /// Given the dt the solver wants, the dt to take: the rest of the way to the next write
    /// time (writeControl adjustableRunTime) and to endTime is cut into equal steps no
    /// longer than `wanted`, so the run lands on them exactly and never takes a sliver step;
    /// where the rest is within 1% of a whole number of steps the step is stretched by that
    /// little instead (as OpenFOAM). `wanted` itself is returned whenever it already lands.
    double limitDeltaT(double wanted) const;

    /// Takes a step of dt (s): advances the time and the index, and decides writeTime().
    /// The time is start + n dt from the count while dt stays the same, and snaps exactly
    /// onto endTime and adjustableRunTime write times (k writeInterval) it lands within
    /// 1e-6 dt of. endTime is always a write time (but for stopAt noWriteNow).
    void advance(double dt);
    /// True while the run should go on (time < endTime, no stop requested).
    bool running() const;
    /// Whether the state after the last advance() must be written.
    bool writeTime() const;

    // ---- stopping and changing the run ---------------------------------------------------
    /// Re-reads controlDict when runTimeModifiable is on and the file changed (endTime,
    /// writeInterval, stopAt...). A broken edit is reported and the old settings kept.
    /// Returns true if something changed.
    /// force: read it whatever its time stamp (the other ranks of a parallel run, when rank 0
    /// found it modified).
    bool readIfModified(bool force = false);
    /// As stopAt writeNow: the current step is written and the run stops.
    void requestWriteNow();
    /// As stopAt noWriteNow.
    void requestStopNow();

    // ---- writing -----------------------------------------------------------------------
    /// Time directories to delete after the current time was written (purgeWrite N keeps the
    /// newest N written by this run; never the one just written).
    std::vector<std::filesystem::path> purgeList();
    /// Seconds since construction: CPU time of the process (ExecutionTime) and wall clock
    /// (ClockTime).
    double elapsedCpuTime() const;
    double elapsedClockTime() const;

    /// Time names follow timeFormat / timePrecision.
    std::string timeName(double t) const;

private:
    std::filesystem::path caseDir_;
    Dictionary controlDict_;
    struct State;
    std::shared_ptr<State> state_;
};

} // namespace pcisph
