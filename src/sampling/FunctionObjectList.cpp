// FunctionObjectList: the function objects of a controlDict, their schedule, and where
// they run: on the caller's thread, the sampling thread, or a parallel run's ranks.
#include "sampling/FunctionObjectList.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/error/InputError.hpp"
#include "sampling/FunctionObject.hpp"
#include "sampling/ParallelSampling.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

namespace fs = std::filesystem;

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

/// Those of `due` sampled in stages (staged) or not.
std::vector<Taken> staged(const std::vector<Taken>& due, bool inStages)
{
    std::vector<Taken> out;
    for (const Taken& t : due)
        if ((t.object->stages() > 0) == inStages) out.push_back(t);
    return out;
}

void evaluate(const std::vector<Taken>& objects, const ParticleSampler& sampler, double time)
{
    for (const Taken& t : objects) {
        if (t.row) t.object->write(sampler, time);
        else t.object->accumulate(sampler, time);
    }
}
} // namespace

std::vector<Box> FunctionObjectList::regionOf(const std::vector<Taken>& objects)
{
    std::vector<Box> boxes;
    for (const Taken& t : objects)
        if (!t.object->addRegion(boxes)) return {};
    return boxes;
}

ParticleRequest FunctionObjectList::request(long timeIndex, double time, bool writeTime) const
{
    std::vector<Taken> due = taken(objects_, timeIndex, time, writeTime);
    if (parallel_) due = staged(due, true);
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
    if (parallel_ && queue_) parallel_->finish(*queue_);
    if (queue_) queue_->finish();
}

void FunctionObjectList::distribute(CombineRanks combine, bool master)
{
    parallel_ = std::make_unique<ParallelSampling>(std::move(combine), master, context_);
    master_ = master;
}

bool FunctionObjectList::gathers(long timeIndex, double time, bool writeTime) const
{
    return !staged(taken(objects_, timeIndex, time, writeTime), false).empty();
}

void FunctionObjectList::executeOnRanks(std::unique_ptr<ParticleTransfer> own, ParticleSet& gathered, long timeIndex,
                                        double time, bool writeTime)
{
    if (!parallel_) throw std::logic_error("FunctionObjectList::executeOnRanks: the list is not distributed");
    // The sampling thread done, so that the objects may be told of this step; the rounds
    // pending go on in the job of this step's round.
    if (!queue_) queue_ = std::make_unique<OrderedBackgroundQueue>(1);
    queue_->finish();
    const std::vector<Taken> due = takeDue(timeIndex, time, writeTime);
    if (due.empty()) {
        parallel_->poll(*queue_);
        return;
    }
    std::vector<Taken> inStages = staged(due, true), onMaster = staged(due, false);
    if (!inStages.empty()) parallel_->start(std::move(inStages), std::move(own), time, *queue_);
    else parallel_->poll(*queue_);
    if (!onMaster.empty() && master_) {
        if (!sampled_) sampled_ = std::make_unique<ParticleSet>();
        std::swap(gathered, *sampled_);
        submit(std::move(onMaster), nullptr, time);
    }
}

void FunctionObjectList::poll()
{
    if (parallel_ && queue_) parallel_->poll(*queue_);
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
