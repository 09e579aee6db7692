// OrderedBackgroundQueue: concurrent work, results in submission order.
#include "core/OrderedBackgroundQueue.hpp"

#include <algorithm>
#include <iostream>
#include <system_error>
#include <utility>

namespace pcisph {

OrderedBackgroundQueue::OrderedBackgroundQueue(int maxInFlight) : maxInFlight_(std::max(1, maxInFlight)) {}

OrderedBackgroundQueue::~OrderedBackgroundQueue()
{
    // A run that stops on an error elsewhere still finishes the jobs in flight (a file
    // being written is completed, a row being sampled is written whole).
    {
        std::unique_lock<std::mutex> lock(mutex_);
        waitForAll(lock);
        stopping_ = true;
    }
    changed_.notify_all();
    for (std::thread& t : workers_) t.join();
}

std::uint64_t OrderedBackgroundQueue::enter(std::vector<std::string> holds)
{
    pending_.push_back(Pending{submitted_, std::move(holds)});
    return submitted_++;
}

void OrderedBackgroundQueue::waitForAll(std::unique_lock<std::mutex>& lock)
{
    changed_.wait(lock, [&] { return done_ == submitted_; });
}

void OrderedBackgroundQueue::submit(Job job)
{
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return firstError_ || submitted_ - done_ < std::uint64_t(maxInFlight_); });
    if (firstError_) {
        // The caller stops: the jobs in flight finish first, so that what they change is
        // settled when the error reaches it.
        waitForAll(lock);
        std::exception_ptr error;
        std::swap(error, firstError_);
        std::rethrow_exception(error);
    }
    const std::uint64_t sequence = enter(job.holds);
    queued_.emplace_back(sequence, std::move(job));
    if (queued_.size() > std::size_t(idleWorkers_) && workers_.size() < std::size_t(maxInFlight_)) {
        try {
            workers_.emplace_back([this] { workerLoop(); });
        } catch (const std::system_error&) {
            if (workers_.empty()) {
                // No thread to be had: the job runs now, in its turn.
                Job here = std::move(queued_.back().second);
                queued_.pop_back();
                lock.unlock();
                perform(sequence, here, true);
                return;
            }
            // The workers there are take it in its turn.
        }
    }
    lock.unlock();
    changed_.notify_all();
}

void OrderedBackgroundQueue::runHere(Job job)
{
    std::uint64_t sequence;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        sequence = enter(job.holds);
    }
    if (std::exception_ptr error = perform(sequence, job, false)) std::rethrow_exception(error);
}

bool OrderedBackgroundQueue::idle()
{
    std::lock_guard<std::mutex> lock(mutex_);
    return done_ == submitted_;
}

void OrderedBackgroundQueue::finish()
{
    std::exception_ptr error;
    {
        std::unique_lock<std::mutex> lock(mutex_);
        waitForAll(lock);
        std::swap(error, firstError_);
    }
    if (error) std::rethrow_exception(error);
}

void OrderedBackgroundQueue::workerLoop()
{
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        ++idleWorkers_;
        changed_.wait(lock, [&] { return stopping_ || !queued_.empty(); });
        --idleWorkers_;
        if (queued_.empty()) return;
        std::pair<std::uint64_t, Job> next = std::move(queued_.front());
        queued_.pop_front();
        lock.unlock();
        perform(next.first, next.second, true);
        lock.lock();
    }
}

std::exception_ptr OrderedBackgroundQueue::perform(std::uint64_t sequence, Job& job, bool background)
{
    std::exception_ptr error;
    try {
        if (!job.needs.empty()) {
            // What an earlier job in flight changes is this one's only after that job.
            std::unique_lock<std::mutex> lock(mutex_);
            changed_.wait(lock, [&] {
                for (const Pending& p : pending_) {
                    if (p.sequence >= sequence) break;
                    for (const std::string& name : job.needs)
                        if (std::find(p.holds.begin(), p.holds.end(), name) != p.holds.end()) return false;
                }
                return true;
            });
        }
        if (job.work) job.work();
    } catch (...) {
        error = std::current_exception();
    }

    // The turns come in submission order; a failed job takes its turn too, so that the
    // jobs after it are not left waiting.
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return done_ == sequence; });
    lock.unlock(); // the turn is this job's alone; the caller may submit meanwhile
    if (!error && job.inOrder) {
        try {
            job.inOrder();
        } catch (...) {
            error = std::current_exception();
        }
    }
    job = Job{}; // what the job holds (a copy of the particles) goes before the next starts
    lock.lock();
    if (error && background) {
        if (!firstError_) {
            firstError_ = error;
        } else {
            try {
                std::rethrow_exception(error);
            } catch (const std::exception& e) {
                std::cerr << "--> warning: " << e.what() << '\n';
            } catch (...) {
            }
        }
        error = nullptr;
    }
    pending_.erase(pending_.begin()); // this job: every earlier one is over
    ++done_;
    lock.unlock();
    changed_.notify_all();
    return error;
}

} // namespace pcisph
