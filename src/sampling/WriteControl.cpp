// WriteControl: OpenFOAM's function-object time controls.
#include "sampling/WriteControl.hpp"

#include <cmath>

namespace pcisph {

namespace {
/// Times within this fraction of an interval of a multiple count as on it: the solver lands
/// on output times only up to round-off.
constexpr double onTimeTolerance = 1e-6;
} // namespace

std::string WriteControl::name(Kind k)
{
    switch (k) {
    case Kind::timeStep: return "timeStep";
    case Kind::writeTime: return "writeTime";
    case Kind::runTime: return "runTime";
    case Kind::adjustableRunTime: return "adjustableRunTime";
    }
    return "?";
}

WriteControl::WriteControl(const Dictionary& dict, double startTime) : startTime_(startTime)
{
    const std::string word = dict.getWordOrDefault(
        "writeControl", {"timeStep", "writeTime", "runTime", "adjustableRunTime"}, "timeStep");
    for (Kind k : {Kind::timeStep, Kind::writeTime, Kind::runTime, Kind::adjustableRunTime})
        if (word == name(k)) kind_ = k;

    if (kind_ == Kind::timeStep || kind_ == Kind::writeTime) {
        steps_ = dict.getInRangeOrDefault<long>("writeInterval", 1, 1000000000L, 1);
    } else {
        if (!dict.found("writeInterval"))
            dict.error("writeControl", "writeControl " + word + " needs writeInterval (the interval in seconds)");
        interval_ = dict.get<double>("writeInterval");
        if (!(interval_ > 0)) dict.error("writeInterval", "writeInterval must be a positive time in seconds");
    }
    timeStart_ = dict.getOrDefault<double>("timeStart", timeStart_);
    timeEnd_ = dict.getOrDefault<double>("timeEnd", timeEnd_);
    if (timeEnd_ < timeStart_) dict.error("timeEnd", "timeEnd lies before timeStart");
    lastRunTimeIndex_ = runTimeIndex(startTime);
}

long WriteControl::runTimeIndex(double time) const
{
    return long(std::floor((time - startTime_) / interval_ + onTimeTolerance));
}

bool WriteControl::due(long timeIndex, double time, bool writeTime) const
{
    if (time < timeStart_ || time > timeEnd_) return false;
    switch (kind_) {
    case Kind::timeStep: return timeIndex % steps_ == 0;
    case Kind::writeTime:
        if (!writeTime) return false;
        if (timeIndex != lastCountedIndex_) {
            lastCountedIndex_ = timeIndex;
            ++writeTimesSeen_;
        }
        return writeTimesSeen_ % steps_ == 0;
    case Kind::runTime:
    case Kind::adjustableRunTime: return runTimeIndex(time) > lastRunTimeIndex_;
    }
    return false;
}

void WriteControl::executed(long, double time)
{
    if (kind_ == Kind::runTime || kind_ == Kind::adjustableRunTime)
        lastRunTimeIndex_ = std::max(lastRunTimeIndex_, runTimeIndex(time));
}

double WriteControl::nextTime(double time) const
{
    if (kind_ != Kind::adjustableRunTime) return std::numeric_limits<double>::infinity();
    const double next = startTime_ + double(runTimeIndex(time) + 1) * interval_;
    return next < timeStart_ ? timeStart_ : next;
}

double WriteControl::rowTimeAtOrAfter(double time) const
{
    return startTime_ + std::ceil((time - startTime_) / interval_ - onTimeTolerance) * interval_;
}

bool WriteControl::rowWithin(double time, double lead) const
{
    if (time < timeStart_ - lead || time > timeEnd_) return false;
    if (kind_ == Kind::timeStep || kind_ == Kind::writeTime) return true;
    return time >= rowTimeAtOrAfter(time) - lead - onTimeTolerance * interval_;
}

double WriteControl::windowStart(double time, double lead) const
{
    if (kind_ == Kind::timeStep || kind_ == Kind::writeTime) return -std::numeric_limits<double>::infinity();
    return rowTimeAtOrAfter(time) - lead;
}

} // namespace pcisph
