// OrderedBackgroundQueue: jobs that run on host threads while the caller goes on, whose
// results are handed back in the order the jobs were submitted. Each job has a part that
// runs concurrently with the other jobs (encoding a file, sampling gauges) and an optional
// part that runs after it strictly in submission order, one job at a time (listing a file
// in the series). A failed job's error is rethrown at the caller's next call.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace pcisph {

class OrderedBackgroundQueue
{
public:
    struct Job
    {
        /// Runs on a host thread, concurrently with the work of the other jobs in flight.
        std::function<void()> work;
        /// Runs after `work` once every job submitted before is over, one job at a time;
        /// skipped when `work` threw. May be empty.
        std::function<void()> inOrder;
        /// Names of what the job changes until it is over (e.g. time directories).
        std::vector<std::string> holds;
        /// Names the job's `work` needs to itself: it starts once no earlier job in flight
        /// holds one of them.
        std::vector<std::string> needs;
    };

    /// Up to `maxInFlight` jobs at once (values below 1 count as 1: each job then waits for
    /// the one before).
    explicit OrderedBackgroundQueue(int maxInFlight = 1);
    /// Waits for the jobs in flight; their errors are dropped, never thrown.
    ~OrderedBackgroundQueue();
    OrderedBackgroundQueue(const OrderedBackgroundQueue&) = delete;
    OrderedBackgroundQueue& operator=(const OrderedBackgroundQueue&) = delete;

    /// Starts `job` on a host thread. Waits only while maxInFlight jobs are in flight, for
    /// the oldest. When an earlier job failed, waits for every job in flight and throws the
    /// oldest error not yet thrown, without starting this one. A job that fails after an
    /// earlier failure not yet thrown has its error written to std::cerr as a warning.
    void submit(Job job);
    /// Runs `job` on the caller's thread in its turn: after the jobs in flight that hold
    /// what it needs, its inOrder part after every job submitted before. Throws its own
    /// error; the errors of the background jobs stay for the next submit() or finish().
    void runHere(Job job);
    /// Waits for every job; throws the oldest error not yet thrown. After it returns or
    /// throws, no job is in flight.
    void finish();

    /// Whether every job submitted is over (finish() would not wait).
    bool idle();

    int maxInFlight() const { return maxInFlight_; }

private:
    struct Pending
    {
        std::uint64_t sequence;
        std::vector<std::string> holds;
    };
    /// Registers a job and returns its sequence number (under mutex_).
    std::uint64_t enter(std::vector<std::string> holds);
    /// The job of `sequence`: its work, its turn, its inOrder part. Returns its error; a
    /// background job's error is kept in firstError_ at its turn instead.
    std::exception_ptr perform(std::uint64_t sequence, Job& job, bool background);
    /// Waits until no job is in flight (under `lock`).
    void waitForAll(std::unique_lock<std::mutex>& lock);
    /// A worker thread: takes the queued jobs in order until stopped.
    void workerLoop();

    int maxInFlight_;
    std::mutex mutex_;                                 ///< guards what follows
    std::condition_variable changed_;                  ///< a job finished, took its turn or was queued
    std::uint64_t submitted_ = 0;                      ///< sequence number of the next job
    std::uint64_t done_ = 0;                           ///< jobs before this sequence number are over
    std::vector<Pending> pending_;                     ///< the jobs not over yet, in order
    std::exception_ptr firstError_;                    ///< of the oldest failed background job not yet thrown
    std::deque<std::pair<std::uint64_t, Job>> queued_; ///< submitted, not taken by a worker
    int idleWorkers_ = 0;
    bool stopping_ = false;
    std::vector<std::thread> workers_; ///< started as needed, up to maxInFlight_
};

} // namespace pcisph
