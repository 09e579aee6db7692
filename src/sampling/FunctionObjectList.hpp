// FunctionObjectList: the function objects of a controlDict `functions { ... }` (probes,
// interfaceHeight, surgeFront, forces), evaluated by pcisphFoam during the run and by sampleGauges
// on written time directories, writing postProcessing/<name>/<startTime>/ in OpenFOAM's
// layouts. The keys of each type are documented in etc/caseDicts/functions/. On the ranks of
// a parallel run (distribute) each rank samples its own particles and rank 0 writes the rows
// from the values of all of them (ParallelSampling).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/Box.hpp"
#include "core/OrderedBackgroundQueue.hpp"
#include "core/dictionary/Dictionary.hpp"
#include "core/particles/ParticleSet.hpp"
#include "sampling/PartialValues.hpp"
#include "sampling/SampleContext.hpp"

namespace pcisph {

class FunctionObject;   // one function object; defined in FunctionObject.hpp
struct ParticleRequest; // what a sampler asks the solver for (sph/ParticleSolver.hpp)
struct BoundaryForces;  // the force of the fluid on each boundary particle (sph/ParticleSolver.hpp)
class ParticleTransfer; // a copy from the solver that completes later (sph/ParticleSolver.hpp)
class ParallelSampling; // a parallel run's rounds of stages (sampling/ParallelSampling.hpp)

class FunctionObjectList
{
public:
    /// No function objects: due() is always false.
    FunctionObjectList();
    /// Reads and checks every function object of controlDict's `functions` (none when the
    /// keyword is absent). Output goes to caseDir/postProcessing/<name>/<startTimeName>/;
    /// files are opened (and truncated) at their first row and flushed after every row, so
    /// a restart from another time writes a new folder beside the old. Unknown types,
    /// unknown keywords and bad values are InputErrors naming the file and line, raised
    /// here, before anything is written.
    FunctionObjectList(const Dictionary& controlDict, const std::filesystem::path& caseDir,
                       const std::string& startTimeName, const SampleContext& context);
    ~FunctionObjectList();
    FunctionObjectList(FunctionObjectList&&) noexcept;
    FunctionObjectList& operator=(FunctionObjectList&&) noexcept;

    bool empty() const { return objects_.empty(); }
    std::size_t size() const { return objects_.size(); }
    /// Names in controlDict order.
    std::vector<std::string> names() const;
    /// Keeps only the named function objects (sampleGauges -func); a name that is not in
    /// the list is an InputError listing the names there are.
    void select(const std::vector<std::string>& names);

    /// Whether any function object writes a row at this step (timeIndex steps after the
    /// start, at `time` s; writeTime when the solver writes the particles this step), or
    /// reads it for a time average (a probe's timeAverage, within its window before a row).
    /// Costs a few comparisons: the solver copies particles from the device only when true.
    bool due(long timeIndex, double time, bool writeTime) const;
    /// The particles the function objects due at this step read (call when due() is
    /// true): the boxes around their gauges (points and lines plus the kernel support), or
    /// every particle when one of them needs all (surgeFront). A solver copies just those
    /// (ParticleSolver::download / downloadLater). A rank of a parallel run: those the
    /// objects sampled in stages read of its own particles (surgeFront's come from
    /// gathers()).
    ParticleRequest request(long timeIndex, double time, bool writeTime) const;
    /// Whether a function object reads the boundary forces (forces): the solver then keeps
    /// them (ParticleSolver::keepBoundaryForces).
    bool readsBoundaryForces() const;
    /// The boundary forces of the state the next execute, executeInBackground or executeAll
    /// evaluates (call when request() says boundaryForces); handed to the objects due then.
    void setBoundaryForces(std::shared_ptr<const BoundaryForces> forces);
    /// The ids of the boundary particles the objects that read boundary forces integrate
    /// (ParticleSolver::keepBoundaryForcesOf); empty when one of them reads all.
    std::vector<std::uint8_t> boundaryForceIds() const;
    /// Evaluates the function objects that are due on `particles` (the state at `time`),
    /// after the evaluation in the background, if any, has finished.
    void execute(const ParticleSet& particles, long timeIndex, double time, bool writeTime);
    /// execute() on a host thread of its own, so that the solver takes its next step while
    /// the rows are computed and written. Which objects are due is settled here, and the
    /// rows come in the order of the calls. `particles` is swapped with the set the call
    /// before handed over, so the caller's buffer is reused rather than reallocated. Waits
    /// for the evaluation before and throws its error (a row that could not be written).
    void executeInBackground(ParticleSet& particles, long timeIndex, double time, bool writeTime);
    /// The same with the particles of a copy from the solver that completes on that thread
    /// (ParticleSolver::downloadLater of request()), so that the loop does not wait for it.
    void executeInBackground(std::unique_ptr<ParticleTransfer> transfer, long timeIndex, double time, bool writeTime);
    /// Waits for the evaluation in the background, if any; throws its error. A rank of a
    /// parallel run: collective, it completes every round still pending first.
    void finish();

    /// Makes the list a rank's of a parallel run: every rank evaluates the due objects that
    /// are sampled in stages on its own particles, `combine` (collective) combines the
    /// ranks' values, and rank 0 (`master`) alone writes. Call before the first step.
    void distribute(CombineRanks combine, bool master);
    bool distributed() const { return parallel_ != nullptr; }
    /// Whether an object due at this step reads every rank's fluid at once (surgeFront: its
    /// bodies of fluid run across the subdomains' faces): the ranks gather their fluid on
    /// rank 0 for it (collective, before executeOnRanks).
    bool gathers(long timeIndex, double time, bool writeTime) const;
    /// A rank of a parallel run (every rank calls it at the same steps; collective): the
    /// values of the rounds pending combined (as poll), then the objects due, on the
    /// sampling thread; those sampled in stages on this rank's own particles of request(),
    /// which `own` gives (null when they read none), their values combined at the next
    /// executeOnRanks or poll; on rank 0 those that gather on `gathered` (every rank's fluid;
    /// the set is swapped with the one the call before handed over).
    void executeOnRanks(std::unique_ptr<ParticleTransfer> own, ParticleSet& gathered, long timeIndex, double time,
                        bool writeTime);
    /// A rank of a parallel run, at a step where no object is due (collective while a round
    /// is pending, which it is on every rank alike): combines the ranks' values of the
    /// rounds pending and goes on with them on the sampling thread (their next stage, rank
    /// 0's rows). Nothing in a serial run.
    void poll();

    /// Evaluates every function object whatever its writeControl (sampleGauges on written
    /// times, as OpenFOAM's postProcess does).
    void executeAll(const ParticleSet& particles, double time);
    /// The earliest time after `time` that an adjustableRunTime function object wants a
    /// step to land on (s); +inf when none. The solver may shorten its step to meet it.
    double nextSampleTime(double time) const;

    /// A function object that reads a step: to write its row, or only to accumulate.
    struct Taken
    {
        FunctionObject* object;
        bool row;
    };
    /// The boxes the objects read: empty when one of them needs every particle.
    static std::vector<Box> regionOf(const std::vector<Taken>& objects);

private:
    /// The objects that read a step, the time control of those that write a row told so.
    std::vector<Taken> takeDue(long timeIndex, double time, bool writeTime);
    /// Starts the evaluation of the objects taken on the sampling thread, the set first
    /// filled there by `transfer` when there is one.
    void submit(std::vector<Taken> due, std::shared_ptr<ParticleTransfer> transfer, double time);

    /// Gives the objects that read them the forces of setBoundaryForces.
    void handOverBoundaryForces(const std::vector<Taken>& due);

    std::vector<std::unique_ptr<FunctionObject>> objects_;
    std::shared_ptr<const BoundaryForces> boundaryForces_;
    SampleContext context_;
    /// The set the sampling thread reads, on the heap so that the list may be moved.
    std::unique_ptr<ParticleSet> sampled_;
    /// The sampling thread (one job at a time: rows in time order), started at the first
    /// executeInBackground.
    std::unique_ptr<OrderedBackgroundQueue> queue_;
    /// A parallel run's rounds (distribute); null in a serial run.
    std::unique_ptr<ParallelSampling> parallel_;
    bool master_ = true;
};

} // namespace pcisph
