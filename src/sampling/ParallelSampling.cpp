// ParallelSampling: rounds of stages, each rank's values combined in the main loop.
#include "sampling/ParallelSampling.hpp"

#include <algorithm>
#include <utility>

#include "sampling/FunctionObject.hpp"
#include "sampling/ParticleSampler.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

struct ParallelSampling::Round
{
    std::vector<FunctionObjectList::Taken> due;
    double time = 0;
    std::unique_ptr<ParticleSet> particles; ///< this rank's, until the last stage has run
    std::unique_ptr<ParticleSampler> sampler;
    int stage = 0;  ///< the stage whose values wait to be combined
    int stages = 0; ///< the most stages of its objects
    /// Each object's values, a stage each: this rank's until combined.
    std::vector<std::vector<PartialValues>> values;
};

ParallelSampling::ParallelSampling(CombineRanks combine, bool master, const SampleContext& context)
    : combine_(std::move(combine)), master_(master), context_(context)
{
}

ParallelSampling::~ParallelSampling() = default;

void ParallelSampling::start(std::vector<FunctionObjectList::Taken> due, std::shared_ptr<ParticleTransfer> transfer,
                             double time, OrderedBackgroundQueue& queue)
{
    std::vector<std::shared_ptr<Round>> earlier = combinePending(queue);
    auto round = std::make_shared<Round>();
    round->due = std::move(due);
    round->time = time;
    for (const FunctionObjectList::Taken& t : round->due) {
        round->stages = std::max(round->stages, t.object->stages());
        round->values.emplace_back(std::size_t(t.object->stages()));
    }
    if (spare_.empty()) round->particles = std::make_unique<ParticleSet>();
    else {
        round->particles = std::move(spare_.back());
        spare_.pop_back();
    }
    // One job: the earlier rounds' next stages and rows first (rows in time order), then
    // this round's first stage.
    OrderedBackgroundQueue::Job job;
    job.work = [earlier = std::move(earlier), round, transfer = std::move(transfer), context = context_,
                master = master_] {
        goOn(earlier, master);
        if (transfer) transfer->complete(*round->particles);
        else *round->particles = ParticleSet{};
        round->sampler = std::make_unique<ParticleSampler>(*round->particles, context,
                                                           FunctionObjectList::regionOf(round->due));
        for (std::size_t o = 0; o < round->due.size(); ++o)
            round->due[o].object->sampleStage(0, *round->sampler, round->values[o], round->values[o][0]);
    };
    queue.submit(std::move(job));
    rounds_.push_back(std::move(round));
}

void ParallelSampling::poll(OrderedBackgroundQueue& queue)
{
    std::vector<std::shared_ptr<Round>> next = combinePending(queue);
    if (next.empty()) return;
    OrderedBackgroundQueue::Job job;
    job.work = [next = std::move(next), master = master_] { goOn(next, master); };
    queue.submit(std::move(job));
}

std::vector<std::shared_ptr<ParallelSampling::Round>> ParallelSampling::combinePending(OrderedBackgroundQueue& queue)
{
    if (rounds_.empty()) return {};
    queue.finish();

    // The values of each round's current stage, of every object that has that stage, in
    // one combination.
    PartialValues all;
    auto forEachWaiting = [this](auto&& f) {
        for (const std::shared_ptr<Round>& r : rounds_)
            for (std::size_t o = 0; o < r->due.size(); ++o)
                if (r->stage < r->due[o].object->stages()) f(r->values[o][std::size_t(r->stage)]);
    };
    forEachWaiting([&all](const PartialValues& v) {
        all.sums.insert(all.sums.end(), v.sums.begin(), v.sums.end());
        all.maxima.insert(all.maxima.end(), v.maxima.begin(), v.maxima.end());
    });
    combine_(all);
    std::size_t sumAt = 0, maxAt = 0;
    forEachWaiting([&](PartialValues& v) {
        std::copy_n(all.sums.begin() + std::ptrdiff_t(sumAt), v.sums.size(), v.sums.begin());
        std::copy_n(all.maxima.begin() + std::ptrdiff_t(maxAt), v.maxima.size(), v.maxima.begin());
        sumAt += v.sums.size();
        maxAt += v.maxima.size();
    });

    std::vector<std::shared_ptr<Round>> next(rounds_.begin(), rounds_.end());
    for (const std::shared_ptr<Round>& r : next) {
        ++r->stage;
        if (r->stage >= r->stages) { // the particles are read no more
            r->sampler.reset();
            spare_.push_back(std::move(r->particles));
        }
    }
    rounds_.erase(std::remove_if(rounds_.begin(), rounds_.end(),
                                 [](const std::shared_ptr<Round>& r) { return r->stage >= r->stages; }),
                  rounds_.end());
    return next;
}

void ParallelSampling::goOn(const std::vector<std::shared_ptr<Round>>& rounds, bool master)
{
    for (const std::shared_ptr<Round>& r : rounds)
        for (std::size_t o = 0; o < r->due.size(); ++o) {
            FunctionObject& object = *r->due[o].object;
            std::vector<PartialValues>& values = r->values[o];
            if (r->stage < object.stages())
                object.sampleStage(r->stage, *r->sampler, values, values[std::size_t(r->stage)]);
            else if (r->stage == object.stages() && master) object.complete(values, r->time, r->due[o].row);
        }
}

void ParallelSampling::finish(OrderedBackgroundQueue& queue)
{
    while (pending()) poll(queue);
    queue.finish();
}

} // namespace pcisph
