// TimeControl: the case's clock as OpenFOAM's Time (startFrom, stopAt, writeControl,
// purgeWrite, timeFormat, runTimeModifiable), with times and names that never drift.
#include "core/time/TimeControl.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <deque>
#include <iostream>
#include <limits>
#include <sstream>
#include <system_error>

#include "core/error/InputError.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

/// A time so large that it never limits anything (OpenFOAM's VGREAT).
constexpr double vGreat = 1e300;

/// A whole directory name as a finite number, or false.
bool parseTimeName(const std::string& name, double& value)
{
    if (name.empty()) return false;
    char* end = nullptr;
    errno = 0;
    value = std::strtod(name.c_str(), &end);
    return end == name.c_str() + name.size() && errno != ERANGE && std::isfinite(value) &&
           !std::isspace(static_cast<unsigned char>(name[0]));
}

bool sameTime(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({std::abs(a), std::abs(b), 1e-300}); }

/// k * writeInterval is a rounding error off the decimal time it stands for (3 * 0.01 is
/// 0.030000000000000002): the double nearest that decimal, so that the time written into
/// the files and the series is 0.03 itself.
double decimalTime(double t)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", t);
    const double d = std::strtod(buf, nullptr);
    return std::abs(d - t) <= 1e-14 * std::abs(t) ? d : t;
}

std::string joinNames(const std::vector<TimeDirectory>& dirs)
{
    std::string s;
    for (const auto& d : dirs) s += (s.empty() ? "" : " ") + d.name;
    return s.empty() ? "none" : s;
}

/// The settings of a controlDict, read and checked; compared on a re-read.
struct Settings
{
    std::string application, startFrom, stopAt, writeControl, timeFormat;
    double startTime = 0, endTime = 0, deltaT = 0, writeInterval = 0, maxCo = 0.4, maxDeltaT = vGreat;
    int purgeWrite = 0, timePrecision = 6;
    bool runTimeModifiable = true, adjustTimeStep = false;

    bool operator==(const Settings& o) const
    {
        return application == o.application && startFrom == o.startFrom && stopAt == o.stopAt &&
               writeControl == o.writeControl && timeFormat == o.timeFormat && startTime == o.startTime &&
               endTime == o.endTime && deltaT == o.deltaT && writeInterval == o.writeInterval && maxCo == o.maxCo &&
               maxDeltaT == o.maxDeltaT && purgeWrite == o.purgeWrite && timePrecision == o.timePrecision &&
               runTimeModifiable == o.runTimeModifiable && adjustTimeStep == o.adjustTimeStep;
    }
    bool operator!=(const Settings& o) const { return !(*this == o); }
};

/// Every key of case-format.md, plus OpenFOAM's writeFormat/writePrecision/writeCompression,
/// which OpenFOAM controlDicts carry and which do not apply to our binary VTU files.
const std::vector<std::string> knownKeys{"application",    "startFrom",      "startTime",       "stopAt",
                                         "endTime",        "deltaT",         "writeControl",    "writeInterval",
                                         "purgeWrite",     "timeFormat",     "timePrecision",   "runTimeModifiable",
                                         "adjustTimeStep", "maxCo",          "maxDeltaT",       "functions",
                                         "writeFormat",    "writePrecision", "writeCompression"};

double positive(const Dictionary& d, const std::string& key, double v)
{
    if (!(v > 0) || !std::isfinite(v)) d.error(key, key + " must be a positive number, got " + d.valueText(key));
    return v;
}

Settings readSettings(const Dictionary& d)
{
    d.checkKeywords(knownKeys);
    Settings s;
    s.application = d.getOrDefault<std::string>("application", "");
    s.startFrom = d.getWordOrDefault("startFrom", {"firstTime", "startTime", "latestTime"}, "latestTime");
    s.startTime = s.startFrom == "startTime" ? d.get<double>("startTime") : d.getOrDefault<double>("startTime", 0.0);
    s.stopAt = d.getWordOrDefault("stopAt", {"endTime", "writeNow", "noWriteNow", "nextWrite"}, "endTime");
    s.endTime = d.get<double>("endTime");
    if (!std::isfinite(s.endTime)) d.error("endTime", "endTime must be a finite number");
    s.deltaT = positive(d, "deltaT", d.get<double>("deltaT"));
    s.writeControl = d.getWordOrDefault(
        "writeControl", {"timeStep", "runTime", "adjustableRunTime", "clockTime", "cpuTime"}, "timeStep");
    s.writeInterval = positive(d, "writeInterval", d.get<double>("writeInterval"));
    if (s.writeControl == "timeStep" &&
        (s.writeInterval < 1 || s.writeInterval != std::floor(s.writeInterval) || s.writeInterval > 1e15))
        d.error("writeInterval", "writeInterval must be a whole number of steps (1, 2, ...) with "
                                 "writeControl timeStep, got " +
                                     d.valueText("writeInterval"));
    s.purgeWrite = d.getOrDefault<int>("purgeWrite", 0);
    if (s.purgeWrite < 0)
        d.error("purgeWrite", "purgeWrite must be 0 (keep every time) or the number of times to keep, got " +
                                  d.valueText("purgeWrite"));
    s.timeFormat = d.getWordOrDefault("timeFormat", {"general", "fixed", "scientific"}, "general");
    s.timePrecision = d.getInRangeOrDefault<int>("timePrecision", 1, 17, 6);
    s.runTimeModifiable = d.getOrDefault<bool>("runTimeModifiable", true);
    s.adjustTimeStep = d.getOrDefault<bool>("adjustTimeStep", false);
    s.maxCo = positive(d, "maxCo", d.getOrDefault<double>("maxCo", 0.4));
    s.maxDeltaT = positive(d, "maxDeltaT", d.getOrDefault<double>("maxDeltaT", vGreat));
    // OpenFOAM's keys for field files: checked, so a typo in their values is still caught.
    d.getWordOrDefault("writeFormat", {"ascii", "binary"}, "binary");
    if (d.found("writePrecision")) d.getInRange<int>("writePrecision", 1, 17);
    d.getWordOrDefault("writeCompression", {"on", "off", "yes", "no", "true", "false", "compressed", "uncompressed"},
                       "off");
    if (d.found("functions") && !d.isDict("functions"))
        d.error("functions", "functions must be a dictionary: functions { name { type ...; } }");
    return s;
}

fs::path controlDictPath(const fs::path& caseDir) { return caseDir / "system" / "controlDict"; }

Dictionary readControlDict(const fs::path& caseDir)
{
    const fs::path file = controlDictPath(caseDir);
    std::error_code ec;
    if (!fs::exists(file, ec))
        throw InputError(file.string(), 0, "missing controlDict",
                         "every case needs system/controlDict (startFrom, endTime, deltaT, writeControl, ...)");
    if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "controlDict is not a regular file");
    DictionaryReadOptions options;
    options.caseDir = caseDir;
    return Dictionary::read(file, options);
}

double cpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

} // namespace

// ---- time directories ------------------------------------------------------------------------

std::vector<TimeDirectory> listTimeDirectories(const fs::path& caseDir)
{
    std::error_code ec;
    if (!fs::is_directory(caseDir, ec)) throw InputError("case directory '" + caseDir.string() + "' does not exist");
    std::vector<TimeDirectory> dirs;
    for (const auto& entry : fs::directory_iterator(caseDir, ec)) {
        const std::string name = entry.path().filename().string();
        double v = 0;
        if (parseTimeName(name, v) && entry.is_directory(ec)) dirs.push_back({v, name});
    }
    std::sort(dirs.begin(), dirs.end(), [](const TimeDirectory& a, const TimeDirectory& b) {
        return a.value < b.value || (a.value == b.value && a.name < b.name);
    });
    return dirs;
}

bool holdsParticles(const fs::path& caseDir, const TimeDirectory& time)
{
    std::error_code ec;
    // particles.pvtu: a parallel run's time (src/io/ParticlePieces.hpp).
    return fs::is_regular_file(caseDir / time.name / "particles.vtu", ec) ||
           fs::is_regular_file(caseDir / time.name / "particles.pvtu", ec);
}

std::vector<TimeDirectory> listParticleTimes(const fs::path& caseDir)
{
    std::vector<TimeDirectory> out;
    for (const auto& d : listTimeDirectories(caseDir))
        if (holdsParticles(caseDir, d)) out.push_back(d);
    return out;
}

std::string formatTimeName(double t, const std::string& timeFormat, int timePrecision)
{
    const int p = std::clamp(timePrecision, 0, 17);
    char buf[64];
    if (timeFormat == "general") std::snprintf(buf, sizeof buf, "%.*g", std::max(p, 1), t);
    else if (timeFormat == "fixed") std::snprintf(buf, sizeof buf, "%.*f", p, t);
    else if (timeFormat == "scientific") std::snprintf(buf, sizeof buf, "%.*e", p, t);
    else throw InputError("unknown timeFormat '" + timeFormat + "' (expected general, fixed or scientific)");
    std::string s = buf;
    // A time a rounding error below zero is still the time 0.
    if (s[0] == '-' && std::strtod(buf, nullptr) == 0) s.erase(0, 1);
    return s;
}

// ---- the clock ---------------------------------------------------------------------------------

struct TimeControl::State
{
    Settings s;
    double startTime = 0;
    std::string startTimeName;

    double value = 0;
    long index = 0;
    double lastDt = 0;

    // Drift-free time: value = base + stepsSinceBase * baseDt while the step stays the same.
    double base = 0;
    long stepsSinceBase = 0;
    double baseDt = 0;

    long lastWriteIndex = 0; // runTime, adjustableRunTime, clockTime, cpuTime: k of k*writeInterval
    bool writeTime = false;
    bool stopped = false;
    enum class Pending { none, writeNow, noWriteNow } pending = Pending::none;

    std::string lastWrittenName;
    double lastWrittenValue = 0;
    std::deque<fs::path> written; // by this run, oldest first, for purgeWrite

    fs::file_time_type mtime{};
    std::uintmax_t size = 0; // with the mtime: an edit within the file system's time resolution
    double cpu0 = 0;
    std::chrono::steady_clock::time_point wall0;

    double elapsedCpu() const { return cpuSeconds() - cpu0; }
    double elapsedWall() const
    {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    }

    /// The write index of a time (or of elapsed seconds) for the time-based writeControls.
    long writeIndexAt(double t, double dt) const
    {
        const double wi = s.writeInterval;
        if (s.writeControl == "runTime") // as OpenFOAM: the step nearest to the write time
            return long(std::floor((t + 0.5 * dt) / wi + 1e-9));
        if (s.writeControl == "adjustableRunTime") return long(std::floor(t / wi + 1e-6));
        return long(std::floor(t / wi)); // clockTime, cpuTime
    }

    /// Restarts the write index from now: after a start or a change of writeControl or
    /// writeInterval, the next write is the next multiple still ahead.
    void resetWriteIndex()
    {
        if (s.writeControl == "clockTime") lastWriteIndex = writeIndexAt(elapsedWall(), 0);
        else if (s.writeControl == "cpuTime") lastWriteIndex = writeIndexAt(elapsedCpu(), 0);
        else if (s.writeControl != "timeStep") lastWriteIndex = long(std::floor(value / s.writeInterval + 1e-6));
    }

    void applyStopAt()
    {
        if (s.stopAt == "writeNow") pending = Pending::writeNow;
        else if (s.stopAt == "noWriteNow") pending = Pending::noWriteNow;
    }

    /// Tolerance of "the same time" around the current step.
    double landingTolerance() const { return 1e-6 * (lastDt > 0 ? lastDt : s.deltaT); }
};

TimeControl::TimeControl(const fs::path& caseDir) : caseDir_(caseDir), state_(std::make_shared<State>())
{
    State& st = *state_;
    st.cpu0 = cpuSeconds();
    st.wall0 = std::chrono::steady_clock::now();
    controlDict_ = readControlDict(caseDir_);
    st.s = readSettings(controlDict_);
    std::error_code ec;
    st.mtime = fs::last_write_time(controlDictPath(caseDir_), ec);
    st.size = fs::file_size(controlDictPath(caseDir_), ec);

    // startFrom against the time directories present.
    const auto dirs = listTimeDirectories(caseDir_);
    const std::string where = "case " + caseDir_.string();
    if (st.s.startFrom == "startTime") {
        auto it = std::find_if(dirs.begin(), dirs.end(),
                               [&](const TimeDirectory& d) { return sameTime(d.value, st.s.startTime); });
        if (it == dirs.end())
            controlDict_.error("startTime", "no time directory for startTime " + controlDict_.valueText("startTime") +
                                                " in " + where + " (time directories: " + joinNames(dirs) + ")");
        st.startTime = it->value;
        st.startTimeName = it->name;
    } else {
        if (dirs.empty())
            controlDict_.error("startFrom", "startFrom " + st.s.startFrom + ": no time directory in " + where +
                                                " (blockParticles writes 0/particles.vtu)");
        TimeDirectory start = dirs.front();
        if (st.s.startFrom == "latestTime") {
            // The latest time that holds particles: an empty folder left by an interrupted
            // write is no state to restart from.
            const auto withParticles = listParticleTimes(caseDir_);
            start = withParticles.empty() ? dirs.back() : withParticles.back();
        }
        st.startTime = start.value;
        st.startTimeName = start.name;
    }

    st.value = st.base = st.startTime;
    st.lastWrittenName = st.startTimeName;
    st.lastWrittenValue = st.startTime;
    st.resetWriteIndex();
    st.applyStopAt();
}

std::string TimeControl::application() const { return state_->s.application; }
double TimeControl::startTime() const { return state_->startTime; }
std::string TimeControl::startTimeName() const { return state_->startTimeName; }
double TimeControl::endTime() const { return state_->s.endTime; }
double TimeControl::value() const { return state_->value; }
long TimeControl::timeIndex() const { return state_->index; }
double TimeControl::deltaT() const { return state_->lastDt > 0 ? state_->lastDt : state_->s.deltaT; }
double TimeControl::requestedDeltaT() const { return state_->s.deltaT; }
bool TimeControl::adjustTimeStep() const { return state_->s.adjustTimeStep; }
double TimeControl::maxCo() const { return state_->s.maxCo; }
double TimeControl::maxDeltaT() const { return state_->s.maxDeltaT; }
const std::string& TimeControl::writeControl() const { return state_->s.writeControl; }
double TimeControl::writeInterval() const { return state_->s.writeInterval; }
const std::string& TimeControl::stopAt() const { return state_->s.stopAt; }
int TimeControl::purgeWrite() const { return state_->s.purgeWrite; }
const std::string& TimeControl::timeFormat() const { return state_->s.timeFormat; }
int TimeControl::timePrecision() const { return state_->s.timePrecision; }
bool TimeControl::runTimeModifiable() const { return state_->s.runTimeModifiable; }

std::string TimeControl::timeName() const
{
    const State& st = *state_;
    return st.index == 0 ? st.startTimeName : timeName(st.value);
}

std::string TimeControl::timeName(double t) const
{
    return formatTimeName(t, state_->s.timeFormat, state_->s.timePrecision);
}

double TimeControl::nextWriteTime() const
{
    const State& st = *state_;
    if (st.s.writeControl != "runTime" && st.s.writeControl != "adjustableRunTime")
        return std::numeric_limits<double>::infinity();
    return decimalTime(double(st.lastWriteIndex + 1) * st.s.writeInterval);
}

double TimeControl::limitDeltaT(double wanted) const
{
    const State& st = *state_;
    double dt = wanted;
    if (st.s.adjustTimeStep) dt = std::min(dt, st.s.maxDeltaT);
    if (!(dt > 0) || !std::isfinite(dt)) return dt;

    double target = st.s.endTime;
    if (st.s.writeControl == "adjustableRunTime") target = std::min(target, nextWriteTime());
    const double rest = target - st.value;
    if (rest <= st.landingTolerance()) return dt;

    // Equal steps over the rest of the way; a rest within 1% of whole steps is taken by
    // stretching them slightly, never by a sliver step at the end.
    const double steps = std::max(1.0, std::ceil(rest / dt - 0.01));
    const double landing = rest / steps;
    return std::abs(landing - dt) <= 1e-9 * dt ? dt : landing;
}

void TimeControl::advance(double dt)
{
    State& st = *state_;
    if (!(dt > 0) || !std::isfinite(dt))
        throw std::logic_error("TimeControl::advance: the time step must be positive and finite, got " +
                               std::to_string(dt));
    if (dt != st.baseDt) {
        st.base = st.value;
        st.stepsSinceBase = 0;
        st.baseDt = dt;
    }
    ++st.stepsSinceBase;
    ++st.index;
    st.value = st.base + double(st.stepsSinceBase) * dt; // from the count: no drift
    st.lastDt = dt;

    // Land exactly on endTime and on adjustableRunTime write times.
    auto snap = [&](double t) {
        if (std::abs(st.value - t) <= st.landingTolerance() && st.value != t) {
            st.value = st.base = t;
            st.stepsSinceBase = 0;
        }
    };
    if (st.s.writeControl == "adjustableRunTime") snap(nextWriteTime());
    snap(st.s.endTime);

    // Is this a write time?
    const std::string& wc = st.s.writeControl;
    st.writeTime = false;
    if (wc == "timeStep") {
        st.writeTime = st.index % long(st.s.writeInterval) == 0;
    } else {
        const long k = wc == "clockTime" ? st.writeIndexAt(st.elapsedWall(), 0)
                       : wc == "cpuTime" ? st.writeIndexAt(st.elapsedCpu(), 0)
                                         : st.writeIndexAt(st.value, dt);
        if (k > st.lastWriteIndex) {
            st.writeTime = true;
            st.lastWriteIndex = k;
        }
    }
    // The end of the run is always written (unless the stop says otherwise).
    if (st.value >= st.s.endTime - st.landingTolerance()) st.writeTime = true;

    switch (st.pending) {
    case State::Pending::writeNow:
        st.writeTime = true;
        st.stopped = true;
        break;
    case State::Pending::noWriteNow:
        st.writeTime = false;
        st.stopped = true;
        break;
    case State::Pending::none:
        if (st.s.stopAt == "nextWrite" && st.writeTime) st.stopped = true;
        break;
    }

    if (st.writeTime) {
        // Two write times that would share a name: more digits, as OpenFOAM does.
        std::string name = timeName(st.value);
        if (name == st.lastWrittenName && st.value != st.lastWrittenValue && st.s.timePrecision < 17) {
            const int old = st.s.timePrecision;
            while (st.s.timePrecision < 17 && timeName(st.value) == timeName(st.lastWrittenValue)) ++st.s.timePrecision;
            name = timeName(st.value);
            std::cout << "Increased the timePrecision from " << old << " to " << st.s.timePrecision
                      << " to distinguish between the time names at " << name << '\n';
        }
        st.lastWrittenName = name;
        st.lastWrittenValue = st.value;
    }
}

bool TimeControl::running() const
{
    const State& st = *state_;
    if (st.stopped || st.pending == State::Pending::noWriteNow) return false;
    return st.value < st.s.endTime - st.landingTolerance();
}

bool TimeControl::writeTime() const { return state_->writeTime; }

bool TimeControl::readIfModified(bool force)
{
    State& st = *state_;
    if (!st.s.runTimeModifiable) return false;
    const fs::path file = controlDictPath(caseDir_);
    std::error_code ec;
    const auto mtime = fs::last_write_time(file, ec);
    if (ec) return false; // being replaced by an editor right now: next step
    const auto size = fs::file_size(file, ec);
    if (ec || (!force && mtime == st.mtime && size == st.size)) return false;
    st.mtime = mtime; // a broken edit is reported once, not at every step
    st.size = size;

    Dictionary dict;
    Settings s;
    try {
        dict = readControlDict(caseDir_);
        s = readSettings(dict);
    } catch (const std::exception& e) {
        std::cerr << "--> warning: the edited controlDict cannot be used: " << e.what()
                  << "; keeping the previous settings\n";
        return false;
    }
    const bool changed = s != st.s || dict.toString() != controlDict_.toString();
    if (!changed) return false;

    const Settings old = st.s;
    // The start is fixed once the run has begun; the precision only ever grows.
    s.startFrom = old.startFrom;
    s.startTime = old.startTime;
    if (s.timeFormat == old.timeFormat) s.timePrecision = std::max(s.timePrecision, old.timePrecision);
    st.s = s;
    controlDict_ = std::move(dict);
    if (s.writeControl != old.writeControl || s.writeInterval != old.writeInterval) st.resetWriteIndex();
    if (s.stopAt != old.stopAt) {
        st.pending = State::Pending::none;
        st.applyStopAt();
    }
    return true;
}

void TimeControl::requestWriteNow()
{
    if (state_->pending != State::Pending::noWriteNow) state_->pending = State::Pending::writeNow;
}

void TimeControl::requestStopNow() { state_->pending = State::Pending::noWriteNow; }

std::vector<fs::path> TimeControl::purgeList()
{
    State& st = *state_;
    const fs::path current = caseDir_ / timeName();
    if (st.written.empty() || st.written.back() != current) st.written.push_back(current);
    std::vector<fs::path> out;
    if (st.s.purgeWrite <= 0) return out;
    while (st.written.size() > std::size_t(st.s.purgeWrite)) {
        if (st.written.front() != caseDir_ / st.startTimeName) out.push_back(st.written.front());
        st.written.pop_front();
    }
    return out;
}

double TimeControl::elapsedCpuTime() const { return state_->elapsedCpu(); }
double TimeControl::elapsedClockTime() const { return state_->elapsedWall(); }

} // namespace pcisph
