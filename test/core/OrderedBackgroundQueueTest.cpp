// OrderedBackgroundQueue: jobs run at once, their in-order parts in submission order, a
// failed job's error at the next call, what a job holds kept from the jobs after it, idle()
// once every job is over.
#define BOOST_TEST_MODULE core_OrderedBackgroundQueue
#include <boost/test/unit_test.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/OrderedBackgroundQueue.hpp"

using namespace pcisph;
using Job = OrderedBackgroundQueue::Job;

namespace {

void sleepMs(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

/// Every job of a group waits until all of them are running (or a second has passed).
struct Rendezvous
{
    explicit Rendezvous(int n) : expected(n) {}
    bool arriveAndWait()
    {
        std::unique_lock<std::mutex> lock(mutex);
        ++arrived;
        all.notify_all();
        return all.wait_for(lock, std::chrono::seconds(5), [&] { return arrived >= expected; });
    }
    int expected, arrived = 0;
    std::mutex mutex;
    std::condition_variable all;
};

} // namespace

BOOST_AUTO_TEST_CASE(in_order_parts_come_in_submission_order)
{
    std::vector<int> order;
    std::mutex m;
    {
        OrderedBackgroundQueue queue(4);
        for (int k = 0; k < 12; ++k)
            queue.submit(Job{[k] { sleepMs(k % 4 == 0 ? 30 : 1); },
                             [&, k] {
                                 std::lock_guard<std::mutex> lock(m);
                                 order.push_back(k);
                             },
                             {},
                             {}});
        queue.finish();
    }
    BOOST_TEST(order.size() == 12u);
    for (int k = 0; k < int(order.size()); ++k) BOOST_TEST(order[std::size_t(k)] == k);
}

BOOST_AUTO_TEST_CASE(jobs_in_flight_run_at_the_same_time)
{
    OrderedBackgroundQueue queue(3);
    Rendezvous meet(3);
    std::atomic<int> met{0};
    for (int k = 0; k < 3; ++k) queue.submit(Job{[&] { met += meet.arriveAndWait(); }, {}, {}, {}});
    queue.finish();
    BOOST_TEST(met.load() == 3); // none timed out waiting for the others
}

BOOST_AUTO_TEST_CASE(no_more_than_max_in_flight)
{
    OrderedBackgroundQueue queue(2);
    std::atomic<int> running{0}, most{0};
    for (int k = 0; k < 8; ++k)
        queue.submit(Job{[&] {
                             const int now = ++running;
                             int seen = most.load();
                             while (now > seen && !most.compare_exchange_weak(seen, now)) {}
                             sleepMs(5);
                             --running;
                         },
                         {},
                         {},
                         {}});
    queue.finish();
    BOOST_TEST(most.load() <= 2);
    BOOST_TEST(queue.maxInFlight() == 2);
    BOOST_TEST(OrderedBackgroundQueue(0).maxInFlight() == 1);
}

BOOST_AUTO_TEST_CASE(a_failed_job_is_thrown_at_the_next_call_and_skips_its_in_order_part)
{
    OrderedBackgroundQueue queue(2);
    std::vector<int> published;
    queue.submit(Job{[] { throw std::runtime_error("job 0 failed"); }, [&] { published.push_back(0); }, {}, {}});
    queue.submit(Job{[] { sleepMs(10); }, [&] { published.push_back(1); }, {}, {}});
    bool ran = false;
    try {
        // Thrown here or at the call after, once job 0 has had its turn.
        for (int k = 0; k < 3; ++k) queue.submit(Job{[&] { ran = true; }, {}, {}, {}});
        queue.finish();
        BOOST_FAIL("the error of job 0 was not thrown");
    } catch (const std::runtime_error& e) {
        BOOST_TEST(std::string(e.what()) == "job 0 failed");
    }
    BOOST_TEST(published == std::vector<int>{1}); // the job after the failed one still publishes
    BOOST_CHECK_NO_THROW(queue.finish());         // thrown once
    (void)ran;
}

BOOST_AUTO_TEST_CASE(finish_throws_the_oldest_error)
{
    OrderedBackgroundQueue queue(3);
    queue.submit(Job{[] {
                         sleepMs(20);
                         throw std::runtime_error("first");
                     },
                     {},
                     {},
                     {}});
    queue.submit(Job{[] { throw std::runtime_error("second"); }, {}, {}, {}});
    try {
        queue.finish();
        BOOST_FAIL("no error thrown");
    } catch (const std::runtime_error& e) {
        BOOST_TEST(std::string(e.what()) == "first");
    }
}

BOOST_AUTO_TEST_CASE(run_here_takes_its_turn_and_throws_only_its_own_error)
{
    OrderedBackgroundQueue queue(2);
    std::vector<int> order;
    queue.submit(Job{[] {
                         sleepMs(20);
                         throw std::runtime_error("background");
                     },
                     [&] { order.push_back(0); },
                     {},
                     {}});
    queue.runHere(Job{{}, [&] { order.push_back(1); }, {}, {}});
    BOOST_TEST(order == std::vector<int>{1});
    BOOST_CHECK_THROW(queue.runHere(Job{[] { throw std::logic_error("here"); }, {}, {}, {}}), std::logic_error);
    BOOST_CHECK_THROW(queue.finish(), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(work_that_needs_what_an_earlier_job_holds_waits_for_it)
{
    OrderedBackgroundQueue queue(4);
    std::atomic<bool> firstOver{false}, overlapped{false};
    queue.submit(Job{[&] { sleepMs(30); }, [&] { firstOver = true; }, {"0.1"}, {"0.1"}});
    queue.submit(Job{[&] { overlapped = overlapped || !firstOver; }, {}, {"0.1"}, {"0.1"}});
    // A job needing something else does not wait.
    std::atomic<bool> otherRanEarly{false};
    queue.submit(Job{[&] { otherRanEarly = !firstOver; }, {}, {"0.2"}, {"0.2"}});
    queue.finish();
    BOOST_TEST(!overlapped.load());
    BOOST_TEST(otherRanEarly.load());
}

BOOST_AUTO_TEST_CASE(the_destructor_finishes_the_jobs_and_drops_their_errors)
{
    std::atomic<int> done{0};
    {
        OrderedBackgroundQueue queue(2);
        queue.submit(Job{[&] {
                             sleepMs(20);
                             ++done;
                         },
                         {},
                         {},
                         {}});
        queue.submit(Job{[&] {
                             ++done;
                             throw std::runtime_error("dropped");
                         },
                         {},
                         {},
                         {}});
    }
    BOOST_TEST(done.load() == 2);
}

BOOST_AUTO_TEST_CASE(idle_once_every_job_is_over_failed_ones_too)
{
    OrderedBackgroundQueue queue(1);
    BOOST_TEST(queue.idle());
    std::atomic<bool> release{false};
    queue.submit(Job{[&] {
                         while (!release) sleepMs(1);
                         throw std::runtime_error("failed");
                     },
                     {},
                     {},
                     {}});
    BOOST_TEST(!queue.idle());
    release = true;
    for (int i = 0; i < 5000 && !queue.idle(); ++i) sleepMs(1);
    BOOST_TEST(queue.idle());
    BOOST_CHECK_THROW(queue.finish(), std::runtime_error);
    BOOST_TEST(queue.idle());
}
