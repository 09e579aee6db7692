// The function objects (probes, interfaceHeight, surgeFront) and the list that runs them.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <utility>

#include "sampling/ForcesFunctionObject.hpp"
#include "sampling/FunctionObject.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sampling/TimeAverage.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> withCommon(std::vector<std::string> keys)
{
    const auto& common = FunctionObject::commonKeys();
    keys.insert(keys.end(), common.begin(), common.end());
    return keys;
}

std::vector<Vec3> readPoints(const Dictionary& dict, const std::string& key)
{
    const auto points = dict.get<std::vector<Vec3>>(key);
    if (points.empty()) dict.error(key, "'" + key + "' lists no points; expected ((x y z) ...)");
    return points;
}

Vec3 readDirection(const Dictionary& dict, const std::string& key, Vec3 deflt)
{
    const Vec3 d = dict.getOrDefault<Vec3>(key, deflt);
    if (!(norm(d) > 0)) dict.error(key, "'" + key + "' must be a non-zero vector");
    return d / norm(d);
}

double readThreshold(const Dictionary& dict)
{
    return dict.getInRangeOrDefault<double>("dryThreshold", 1e-6, 1.0, 0.5);
}

std::string vectorText(Vec3 v)
{
    std::ostringstream os;
    os << std::setprecision(10) << Vec3{v.x + 0.0, v.y + 0.0, v.z + 0.0}; // no "-0"
    return os.str();
}

// ---- probes ------------------------------------------------------------------------------

/// Kernel-interpolated p, U, rho at points; one file per field (OpenFOAM's probes layout).
/// With `timeAverage T` each row is the time-weighted mean over the last T s of steps
/// (TimeAverage), so the steps within T before a row are read too.
class Probes : public FunctionObject
{
public:
    Probes(const std::string& name, const Dictionary& dict, const fs::path& caseDir, const std::string& startTimeName,
           const SampleContext& context)
        : FunctionObject(name, dict, caseDir, startTimeName),
          support_(2.001 * context.h), // the kernel support, with room for float rounding
          twoD_(context.dimension == 2), lastSampleTime_(std::strtod(startTimeName.c_str(), nullptr))
    {
        dict.checkKeywords(withCommon({"fields", "probeLocations", "dryThreshold", "timeAverage"}));
        fields_ = dict.get<std::vector<std::string>>("fields");
        if (fields_.empty()) dict.error("fields", "'fields' is empty; expected some of (p U rho)");
        for (const std::string& f : fields_)
            if (f != "p" && f != "U" && f != "rho")
                dict.error("fields", "probes cannot sample field '" + f + "'; expected p, U or rho");
        locations_ = readPoints(dict, "probeLocations");
        dryThreshold_ = readThreshold(dict);
        if (dict.found("timeAverage")) {
            const double window = dict.get<double>("timeAverage");
            if (!(window > 0) || !std::isfinite(window))
                dict.error("timeAverage", "timeAverage must be a positive time in seconds (the length of the mean)");
            average_ = std::make_unique<TimeAverage>(window);
        }
    }

    void write(const ParticleSampler& sampler, double time) override
    {
        std::vector<PointSample> samples = sampleAll(sampler);
        if (average_) {
            // The row's own step: its interval reaches back to the step before, clipped to
            // the window.
            add(samples, std::max(lastSampleTime_, time - average_->window()), time);
            const std::vector<double> mean = average_->mean(time);
            for (std::size_t i = 0; i < samples.size(); ++i) {
                const double* m = &mean[valuesPerProbe * i];
                // Wet in no step of the window: NaN, as a dry probe's raw row.
                samples[i].p = m[1] > 0 ? m[0] : std::numeric_limits<double>::quiet_NaN();
                samples[i].rho = m[2];
                samples[i].U = Vec3{m[3], m[4], m[5]};
            }
        }
        for (const std::string& f : fields_) {
            std::ofstream& os = file(f);
            writeTimeValue(os, time);
            for (const PointSample& s : samples) {
                if (f == "p") writeScalar(os, s.p);
                else if (f == "rho") writeScalar(os, s.rho);
                else writeVector(os, s.U);
            }
            endRow(os);
        }
    }

    double sampleLead() const override { return average_ ? average_->window() : 0.0; }

    void accumulate(const ParticleSampler& sampler, double time) override
    {
        if (!average_) return;
        // A step after a gap in the sampling (the first of a window) holds from the window's
        // start: the step before it lies before that start.
        add(sampleAll(sampler), std::max(lastSampleTime_, control().windowStart(time, average_->window())), time);
    }

    bool addRegion(std::vector<Box>& boxes) const override
    {
        constexpr double inf = std::numeric_limits<double>::infinity();
        const Vec3 r{support_, support_, support_};
        for (const Vec3& x : locations_) {
            Box b{x - r, x + r};
            if (twoD_) b.lo.z = -inf, b.hi.z = inf; // sampled at z = 0
            boxes.push_back(b);
        }
        return true;
    }

protected:
    void writeHeader(const std::string&, std::ostream& os) const override
    {
        if (average_)
            os << "# Time average: the mean over the last " << average_->window()
               << " s of steps, each weighted by its time step; p of a dry step 0\n";
        for (std::size_t i = 0; i < locations_.size(); ++i)
            os << "# Probe " << i << ' ' << vectorText(locations_[i]) << '\n';
        os << '#' << std::setw(13) << "Probe";
        for (std::size_t i = 0; i < locations_.size(); ++i) os << ' ' << std::setw(14) << i;
        os << '\n' << '#' << std::setw(13) << "Time" << '\n';
    }

private:
    /// Each probe's values in TimeAverage: p with a dry step's as 0 Pa (the air's gauge
    /// pressure, as a pressure sensor reads it), whether wet (1 or 0), then rho and the three
    /// components of U, NaN when dry (left out of their means).
    static constexpr std::size_t valuesPerProbe = 6;

    std::vector<PointSample> sampleAll(const ParticleSampler& sampler) const
    {
        std::vector<PointSample> samples;
        samples.reserve(locations_.size());
        for (const Vec3& x : locations_) samples.push_back(sampler.sample(x, dryThreshold_));
        return samples;
    }

    void add(const std::vector<PointSample>& samples, double t0, double time)
    {
        std::vector<double> values;
        values.reserve(valuesPerProbe * samples.size());
        for (const PointSample& s : samples)
            values.insert(values.end(), {s.wet ? s.p : 0.0, s.wet ? 1.0 : 0.0, s.rho, s.U.x, s.U.y, s.U.z});
        average_->add(t0, time, std::move(values));
        lastSampleTime_ = std::max(lastSampleTime_, time);
    }

    std::vector<std::string> fields_;
    std::vector<Vec3> locations_;
    double dryThreshold_ = 0.5;
    double support_;
    bool twoD_;
    std::unique_ptr<TimeAverage> average_; ///< null without timeAverage
    double lastSampleTime_;                ///< s, the latest step read (the start time before any)
};

// ---- interfaceHeight ---------------------------------------------------------------------

/// Free-surface height along lines through points (OpenFOAM's interfaceHeight): height.dat
/// with hB and hL per location, position.dat with the interface points.
class InterfaceHeightObject : public FunctionObject
{
public:
    InterfaceHeightObject(const std::string& name, const Dictionary& dict, const fs::path& caseDir,
                          const std::string& startTimeName, const SampleContext& context)
        : FunctionObject(name, dict, caseDir, startTimeName),
          support_(2.001 * context.h), // the kernel support, with room for float rounding
          twoD_(context.dimension == 2)
    {
        dict.checkKeywords(withCommon({"locations", "direction"}));
        locations_ = readPoints(dict, "locations");
        const double g = norm(context.g);
        if (!dict.found("direction") && !(g > 0))
            dict.error("type", "gravity is zero: interfaceHeight needs 'direction (x y z)'");
        direction_ = readDirection(dict, "direction", g > 0 ? -context.g / g : Vec3{0, 0, 1});
    }

    void write(const ParticleSampler& sampler, double time) override
    {
        std::vector<InterfaceHeight> heights;
        for (const Vec3& x : locations_) heights.push_back(sampler.interfaceHeight(x, direction_));
        std::ofstream& h = file("height.dat");
        writeTimeValue(h, time);
        for (const InterfaceHeight& ih : heights) {
            writeScalar(h, ih.hB);
            writeScalar(h, ih.hL);
        }
        endRow(h);
        std::ofstream& p = file("position.dat");
        writeTimeValue(p, time);
        for (const InterfaceHeight& ih : heights) writeVector(p, ih.position);
        endRow(p);
    }

    bool addRegion(std::vector<Box>& boxes) const override
    {
        for (Vec3 x : locations_) {
            if (twoD_) x.z = 0; // sampled in the plane z = 0
            boxes.push_back(ParticleSampler::columnBox(x, direction_, support_));
        }
        return true;
    }

protected:
    void writeHeader(const std::string& fileName, std::ostream& os) const override
    {
        if (fileName == "height.dat")
            os << "# Interface height above the boundary (hB) and above the location (hL), m\n";
        else os << "# Interface position on the line through each location, m\n";
        os << "# Direction " << vectorText(direction_) << '\n';
        for (std::size_t i = 0; i < locations_.size(); ++i)
            os << "# Location " << i << ' ' << vectorText(locations_[i]) << '\n';
        os << "# Time";
        for (std::size_t i = 0; i < locations_.size(); ++i) {
            if (fileName == "height.dat") os << " hB" << i << " hL" << i;
            else os << " p" << i;
        }
        os << '\n';
    }

private:
    std::vector<Vec3> locations_;
    Vec3 direction_;
    double support_;
    bool twoD_;
};

// ---- surgeFront --------------------------------------------------------------------------

/// Front position and column height of a 2D dam break: front.dat rows "t front columnHeight".
class SurgeFrontObject : public FunctionObject
{
public:
    SurgeFrontObject(const std::string& name, const Dictionary& dict, const fs::path& caseDir,
                     const std::string& startTimeName, const SampleContext& context)
        : FunctionObject(name, dict, caseDir, startTimeName)
    {
        dict.checkKeywords(withCommon({"direction", "origin", "linkDistance", "stripWidth"}));
        settings_.direction = readDirection(dict, "direction", {1, 0, 0});
        settings_.origin = dict.getOrDefault<Vec3>("origin", {0, 0, 0});
        settings_.linkDistance = dict.getOrDefault<double>("linkDistance", 2.0 * context.h);
        if (!(settings_.linkDistance > 0))
            dict.error("linkDistance", "linkDistance must be a positive length in metres");
        settings_.stripWidth = dict.getOrDefault<double>("stripWidth", 2.0 * context.h);
        if (!(settings_.stripWidth > 0)) dict.error("stripWidth", "stripWidth must be a positive length in metres");
    }

    void write(const ParticleSampler& sampler, double time) override
    {
        const SurgeFront s = sampler.surgeFront(settings_);
        std::ofstream& os = file("front.dat");
        writeTimeValue(os, time);
        writeScalar(os, s.front);
        writeScalar(os, s.columnHeight);
        endRow(os);
    }

    bool addRegion(std::vector<Box>&) const override { return false; } // the whole fluid

protected:
    void writeHeader(const std::string&, std::ostream& os) const override
    {
        os << "# Surge front of the main fluid body and column height at the wall, m\n"
           << "# direction " << vectorText(settings_.direction) << " origin " << vectorText(settings_.origin)
           << " linkDistance " << settings_.linkDistance << " stripWidth " << settings_.stripWidth << '\n'
           << "# Splashes farther than linkDistance from the main body are ignored\n"
           << "# Time front columnHeight\n";
    }

private:
    SurgeFrontSettings settings_;
};

} // namespace

std::unique_ptr<FunctionObject> FunctionObject::make(const std::string& name, const Dictionary& dict,
                                                     const fs::path& caseDir, const std::string& startTimeName,
                                                     const SampleContext& context)
{
    const std::string type = dict.get<std::string>("type");
    if (type == "probes") return std::make_unique<Probes>(name, dict, caseDir, startTimeName, context);
    if (type == "interfaceHeight")
        return std::make_unique<InterfaceHeightObject>(name, dict, caseDir, startTimeName, context);
    if (type == "surgeFront") return std::make_unique<SurgeFrontObject>(name, dict, caseDir, startTimeName, context);
    if (type == "forces") return std::make_unique<ForcesFunctionObject>(name, dict, caseDir, startTimeName, context);
    dict.error("type",
               "unknown function object type '" + type + "'; expected probes, interfaceHeight, surgeFront or forces");
}

// ---- the list ----------------------------------------------------------------------------

FunctionObjectList::FunctionObjectList() = default;
FunctionObjectList::~FunctionObjectList() = default;
FunctionObjectList::FunctionObjectList(FunctionObjectList&&) noexcept = default;
FunctionObjectList& FunctionObjectList::operator=(FunctionObjectList&&) noexcept = default;

FunctionObjectList::FunctionObjectList(const Dictionary& controlDict, const fs::path& caseDir,
                                       const std::string& startTimeName, const SampleContext& context)
    : context_(context)
{
    if (!controlDict.found("functions")) return;
    if (!controlDict.isDict("functions"))
        controlDict.error("functions", "'functions' must be a dictionary of function objects");
    (void)context.smoothingKernel(); // an unknown kernel name fails here, not at the first row
    const Dictionary& functions = controlDict.subDict("functions");
    for (const std::string& name : functions.keywords()) {
        if (!functions.isDict(name))
            functions.error(name, "'" + name +
                                      "' is not a function object; expected 'name { type probes|"
                                      "interfaceHeight|surgeFront|forces; ... }'");
        auto object = FunctionObject::make(name, functions.subDict(name), caseDir, startTimeName, context);
        if (object->enabled()) objects_.push_back(std::move(object));
    }
}

std::vector<std::string> FunctionObjectList::names() const
{
    std::vector<std::string> n;
    for (const auto& o : objects_) n.push_back(o->name());
    return n;
}

void FunctionObjectList::select(const std::vector<std::string>& names)
{
    for (const std::string& wanted : names) {
        const bool there = std::any_of(objects_.begin(), objects_.end(),
                                       [&](const auto& o) { return o->name() == wanted; });
        if (!there) {
            std::string list;
            for (const auto& o : objects_) list += (list.empty() ? "" : ", ") + o->name();
            throw InputError("no function object '" + wanted + "' in the functions of the case" +
                             (list.empty() ? std::string(" (there are none)") : "; there are: " + list));
        }
    }
    objects_.erase(
        std::remove_if(objects_.begin(), objects_.end(),
                       [&](const auto& o) { return std::find(names.begin(), names.end(), o->name()) == names.end(); }),
        objects_.end());
}

bool FunctionObjectList::due(long timeIndex, double time, bool writeTime) const
{
    bool any = false;
    // Every control sees the step (writeTime counting), so no early exit.
    for (const auto& o : objects_) any = o->control().due(timeIndex, time, writeTime) || o->accumulating(time) || any;
    return any;
}

namespace {
using Taken = FunctionObjectList::Taken;

/// The objects that read a step, whether or not the row is due.
std::vector<Taken> taken(const std::vector<std::unique_ptr<FunctionObject>>& objects, long timeIndex, double time,
                         bool writeTime)
{
    std::vector<Taken> out;
    for (const auto& o : objects) {
        const bool row = o->control().due(timeIndex, time, writeTime);
        if (row || o->accumulating(time)) out.push_back(Taken{o.get(), row});
    }
    return out;
}

/// The particles the function objects read: empty when one of them needs all.
std::vector<Box> regionOf(const std::vector<Taken>& objects)
{
    std::vector<Box> boxes;
    for (const Taken& t : objects)
        if (!t.object->addRegion(boxes)) return {};
    return boxes;
}

void evaluate(const std::vector<Taken>& objects, const ParticleSampler& sampler, double time)
{
    for (const Taken& t : objects) {
        if (t.row) t.object->write(sampler, time);
        else t.object->accumulate(sampler, time);
    }
}
} // namespace

ParticleRequest FunctionObjectList::request(long timeIndex, double time, bool writeTime) const
{
    const std::vector<Taken> due = taken(objects_, timeIndex, time, writeTime);
    ParticleRequest r{regionOf(due)};
    r.particles = std::any_of(due.begin(), due.end(), [](const Taken& t) { return t.object->readsParticles(); });
    r.boundaryForces = std::any_of(due.begin(), due.end(),
                                   [](const Taken& t) { return t.object->readsBoundaryForces(); });
    return r;
}

bool FunctionObjectList::readsBoundaryForces() const
{
    return std::any_of(objects_.begin(), objects_.end(), [](const auto& o) { return o->readsBoundaryForces(); });
}

std::vector<std::uint8_t> FunctionObjectList::boundaryForceIds() const
{
    std::vector<std::uint8_t> wanted;
    for (const auto& o : objects_)
        if (o->readsBoundaryForces() && !o->markBoundaryForceIds(wanted)) return {};
    return wanted;
}

void FunctionObjectList::setBoundaryForces(std::shared_ptr<const BoundaryForces> forces)
{
    boundaryForces_ = std::move(forces);
}

void FunctionObjectList::handOverBoundaryForces(const std::vector<Taken>& due)
{
    for (const Taken& t : due)
        if (t.object->readsBoundaryForces()) t.object->setBoundaryForces(boundaryForces_);
    boundaryForces_.reset();
}

std::vector<Taken> FunctionObjectList::takeDue(long timeIndex, double time, bool writeTime)
{
    std::vector<Taken> due = taken(objects_, timeIndex, time, writeTime);
    for (const Taken& t : due)
        if (t.row) t.object->control().executed(timeIndex, time);
    handOverBoundaryForces(due);
    return due;
}

void FunctionObjectList::execute(const ParticleSet& particles, long timeIndex, double time, bool writeTime)
{
    finish();
    const std::vector<Taken> due = takeDue(timeIndex, time, writeTime);
    if (due.empty()) return;
    // Binning only the particles near the gauges keeps sampling every step cheap on large sets.
    const ParticleSampler sampler(particles, context_, regionOf(due));
    evaluate(due, sampler, time);
}

void FunctionObjectList::executeInBackground(ParticleSet& particles, long timeIndex, double time, bool writeTime)
{
    finish();
    std::vector<Taken> due = takeDue(timeIndex, time, writeTime);
    if (due.empty()) return;
    // The caller's set is swapped with the one the job before read, which is then free.
    if (!sampled_) sampled_ = std::make_unique<ParticleSet>();
    std::swap(particles, *sampled_);
    submit(std::move(due), nullptr, time);
}

void FunctionObjectList::executeInBackground(std::unique_ptr<ParticleTransfer> transfer, long timeIndex, double time,
                                             bool writeTime)
{
    finish();
    std::vector<Taken> due = takeDue(timeIndex, time, writeTime);
    if (due.empty()) return;
    if (!sampled_) sampled_ = std::make_unique<ParticleSet>();
    submit(std::move(due), std::move(transfer), time);
}

void FunctionObjectList::submit(std::vector<Taken> due, std::shared_ptr<ParticleTransfer> transfer, double time)
{
    if (!queue_) queue_ = std::make_unique<OrderedBackgroundQueue>(1);
    // The job holds what it reads by value or by stable pointer (the objects and the set
    // live on the heap), so the list may be moved meanwhile.
    OrderedBackgroundQueue::Job job;
    job.work = [transfer = std::move(transfer), set = sampled_.get(), context = context_, due = std::move(due), time] {
        if (transfer) transfer->complete(*set);
        const ParticleSampler sampler(*set, context, regionOf(due));
        evaluate(due, sampler, time);
    };
    queue_->submit(std::move(job));
}

void FunctionObjectList::finish()
{
    if (queue_) queue_->finish();
}

void FunctionObjectList::executeAll(const ParticleSet& particles, double time)
{
    if (objects_.empty()) return;
    std::vector<Taken> all;
    for (const auto& o : objects_) all.push_back(Taken{o.get(), true});
    handOverBoundaryForces(all);
    const ParticleSampler sampler(particles, context_, regionOf(all));
    evaluate(all, sampler, time);
}

double FunctionObjectList::nextSampleTime(double time) const
{
    double next = std::numeric_limits<double>::infinity();
    for (const auto& o : objects_) next = std::min(next, o->control().nextTime(time));
    return next;
}

} // namespace pcisph
