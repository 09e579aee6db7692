// ParallelSampling: the function objects of one rank of a parallel run, sampled in rounds.
// A round is the due objects of one step that are sampled in stages (FunctionObject::stages):
// each rank computes a stage's values from its own particles on the sampling thread; the
// main loop combines every rank's values at its next step (when that step's sampling
// starts, or in poll at a step without: MPI is called from the main thread only); the next
// stage then runs on the sampling thread with the combined values, and after the last one
// rank 0 writes the row from them. Rows stay in time order:
// the rounds go through their stages in the order of the steps, on one thread.
#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "core/OrderedBackgroundQueue.hpp"
#include "core/particles/ParticleSet.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sampling/PartialValues.hpp"
#include "sampling/SampleContext.hpp"

namespace pcisph {

class ParallelSampling
{
public:
    /// `combine`: the ranks' collective combination; `master`: rank 0, the one that writes.
    ParallelSampling(CombineRanks combine, bool master, const SampleContext& context);
    ~ParallelSampling();

    /// A round of `due` (objects with stages) on this rank's particles, which `transfer`
    /// (null: none) gives on the sampling thread, where the first stage runs. The rounds
    /// pending are combined first (collective then, as poll), and their next stages and
    /// rows run in the same job, before this round's first stage.
    void start(std::vector<FunctionObjectList::Taken> due, std::shared_ptr<ParticleTransfer> transfer, double time,
               OrderedBackgroundQueue& queue);
    /// Whether a round waits for its values to be combined.
    bool pending() const { return !rounds_.empty(); }
    /// At a step that starts no round. Collective when a round is pending (every rank has
    /// the same rounds): waits for the sampling thread, combines the values of every pending
    /// round in one call, and starts their next stages, or rank 0's rows of those done.
    /// Throws the sampling thread's error.
    void poll(OrderedBackgroundQueue& queue);
    /// Polls until no round is pending, then waits for the rows (collective).
    void finish(OrderedBackgroundQueue& queue);

private:
    struct Round;

    /// Waits for the sampling thread and combines the values of the rounds pending
    /// (collective when there are any); returns them, each at its next stage (those past
    /// their last no longer pending, their particles back among the spare ones).
    std::vector<std::shared_ptr<Round>> combinePending(OrderedBackgroundQueue& queue);
    /// On the sampling thread: each round's next stage on its particles, and the rows (rank
    /// 0, `master`) of its objects whose last stage was combined.
    static void goOn(const std::vector<std::shared_ptr<Round>>& rounds, bool master);

    CombineRanks combine_;
    bool master_;
    SampleContext context_;
    std::deque<std::shared_ptr<Round>> rounds_;
    /// The sets of rounds that are over, reused by the next rounds.
    std::vector<std::unique_ptr<ParticleSet>> spare_;
};

} // namespace pcisph
