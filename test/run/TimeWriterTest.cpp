// TimeWriter with several background writes in flight: every time directory complete, the
// series in time order, purgeWrite after the writes it names, a failed write reported
// without stalling the others. A parallel run's writers, two ranks as two threads: each
// writes its own piece, the time appears once both are there, a piece that fails on rank 1
// is reported on rank 0 and leaves nothing.
#define BOOST_TEST_MODULE run_TimeWriter
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "core/error/RunErrors.hpp"
#include "io/ParticleFile.hpp"
#include "io/ParticlePieces.hpp"
#include "run/TimeWriter.hpp"

using namespace pcisph;
namespace fs = std::filesystem;

namespace {

/// A case folder of its own, with a start time "0", removed at the end.
struct TempCase
{
    fs::path dir;
    TempCase()
    {
        static std::atomic<int> counter{0};
        dir = fs::temp_directory_path() /
              ("pcisphTimeWriterTest-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(dir);
        fs::create_directories(dir);
        writeParticles(dir / "0" / "particles.vtu", particles(5, 0.0));
    }
    ~TempCase()
    {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }

    /// n particles at time t whose pressure is `value` (files that differ from time to time).
    static ParticleSet particles(std::size_t n, double t, float value = 0)
    {
        ParticleSet s;
        s.dimension = 3;
        s.dp = 0.01;
        s.h = 0.013;
        s.time = t;
        for (std::size_t i = 0; i < n; ++i)
            s.push_back({0.01 * double(i), 0.5, 0.25}, {0.0, -1.0, 0.0}, value, 1000.0f, ParticleType::fluid,
                        std::int64_t(i));
        return s;
    }
};

std::string name(int k) { return "0." + std::to_string(k); }

/// The times a series lists, by name ("0.1"), in its order.
std::vector<std::string> listed(const ParticleSeries& series)
{
    std::vector<std::string> out;
    for (const auto& e : series.entries()) out.push_back(fs::path(e.name).parent_path().string());
    return out;
}

/// The hidden entries of a case folder (staging, purging, temporary files).
std::vector<std::string> hidden(const fs::path& dir)
{
    std::vector<std::string> out;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string n = entry.path().filename().string();
        if (!n.empty() && n[0] == '.') out.push_back(n);
    }
    return out;
}

void checkTime(const fs::path& caseDir, int k, std::size_t count)
{
    BOOST_TEST_CONTEXT("time " << name(k))
    {
        const ParticleSet read = readParticles(caseDir / name(k) / "particles.vtu");
        BOOST_TEST(read.size() == count);
        BOOST_TEST(read.time == 0.1 * k);
        BOOST_TEST(read.p.at(0) == float(k));
    }
}

/// The ranks of a parallel run as threads of one process: each collective waits for every
/// rank's contribution and hands every rank all of them.
class ThreadRanks
{
public:
    explicit ThreadRanks(int n) : n_(n), slots_(std::size_t(n)) {}

    std::vector<std::string> allGather(int rank, const std::string& mine)
    {
        std::unique_lock<std::mutex> lock(mutex_);
        const long generation = generation_;
        slots_[std::size_t(rank)] = mine;
        if (++arrived_ == n_) {
            result_ = slots_;
            arrived_ = 0;
            ++generation_;
            changed_.notify_all();
        } else {
            changed_.wait(lock, [&] { return generation_ != generation; });
        }
        return result_;
    }

    WriteRanks of(int rank)
    {
        WriteRanks w;
        w.rank = rank;
        w.size = n_;
        w.any = [this, rank](bool mine) {
            const auto all = allGather(rank, mine ? "1" : "");
            return std::any_of(all.begin(), all.end(), [](const std::string& s) { return !s.empty(); });
        };
        w.gather = [this, rank](const std::string& mine) {
            auto all = allGather(rank, mine);
            return rank == 0 ? all : std::vector<std::string>();
        };
        return w;
    }

private:
    int n_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::vector<std::string> slots_, result_;
    int arrived_ = 0;
    long generation_ = 0;
};

/// Rank r's particles of a two-rank run: ids 10 r to 10 r + 9, pressure the time's k.
ParticleSet rankParticles(int rank, int k)
{
    ParticleSet s = TempCase::particles(10, 0.1 * k, float(k));
    for (std::int64_t& id : s.id) id += 10 * rank;
    return s;
}

} // namespace

BOOST_AUTO_TEST_CASE(parallel_ranks_write_their_own_pieces_and_the_time_appears_when_all_are_there)
{
    TempCase c;
    ThreadRanks ranks(2);
    bool absentBeforeCompleted[2] = {false, false};
    std::exception_ptr errors[2];
    std::vector<std::string> series;
    auto rank = [&](int r) {
        try {
            TimeWriter writer(c.dir, "0", 0.0, ranks.of(r));
            for (int k = 1; k <= 3; ++k) {
                writer.writeInBackground(name(k), 0.1 * k, rankParticles(r, k));
                // No rank has completed the time yet: it is not in place.
                ranks.allGather(r, "");
                if (k == 1) absentBeforeCompleted[r] = !fs::exists(c.dir / name(k));
                ranks.allGather(r, "");
                writer.poll();
            }
            writer.finishWrites();
            if (r == 0) series = listed(writer.series());
        } catch (...) {
            errors[r] = std::current_exception();
        }
    };
    std::thread other(rank, 1);
    rank(0);
    other.join();
    for (const std::exception_ptr& e : errors) BOOST_TEST(!e);
    BOOST_TEST(absentBeforeCompleted[0]);
    BOOST_TEST(absentBeforeCompleted[1]);
    const std::vector<std::string> expected{"0", "0.1", "0.2", "0.3"};
    BOOST_TEST(series == expected, boost::test_tools::per_element());
    BOOST_TEST(listed(ParticleSeries::read(c.dir)) == expected, boost::test_tools::per_element());
    for (int k = 1; k <= 3; ++k) BOOST_TEST_CONTEXT("time " << name(k))
        {
            for (int r = 0; r < 2; ++r) {
                const ParticleSet piece = readParticles(c.dir / name(k) / pieceFileName(std::size_t(r)));
                BOOST_TEST(piece.id == rankParticles(r, k).id, boost::test_tools::per_element());
                BOOST_TEST(piece.p.at(0) == float(k));
            }
            BOOST_TEST(readParticleFile(c.dir / name(k) / "particles.pvtu").size() == 20u);
        }
    BOOST_TEST(hidden(c.dir).empty());
}

BOOST_AUTO_TEST_CASE(a_piece_that_fails_on_rank_1_is_reported_on_rank_0_and_leaves_nothing)
{
    TempCase c;
    ThreadRanks ranks(2);
    std::string reported[2];
    bool quiet = false;
    auto rank = [&](int r) {
        try {
            TimeWriter writer(c.dir, "0", 0.0, ranks.of(r));
            writer.writeInBackground(name(1), 0.1, rankParticles(r, 1));
            ParticleSet piece = rankParticles(r, 2);
            if (r == 1) piece.id.pop_back(); // arrays of unequal length: writeParticles refuses them
            writer.writeInBackground(name(2), 0.2, piece);
            writer.finishWrites();
        } catch (const ErrorOnAnotherRank&) {
            quiet = r == 1;
        } catch (const std::exception& e) {
            reported[r] = e.what();
        }
    };
    std::thread other(rank, 1);
    rank(0);
    other.join();
    BOOST_TEST_MESSAGE(reported[0]);
    BOOST_TEST(reported[0].find((c.dir / "0.2" / "particles_1.vtu").string()) != std::string::npos);
    BOOST_TEST(reported[1].empty());
    BOOST_TEST(quiet, "rank 1 throws ErrorOnAnotherRank");
    BOOST_TEST(fs::is_regular_file(c.dir / "0.1" / "particles.pvtu"));
    BOOST_TEST(!fs::exists(c.dir / "0.2"));
    const std::vector<std::string> expected{"0", "0.1"};
    BOOST_TEST(listed(ParticleSeries::read(c.dir)) == expected, boost::test_tools::per_element());
    BOOST_TEST(hidden(c.dir).empty());
}

BOOST_AUTO_TEST_CASE(concurrent_writes_are_complete_and_listed_in_order)
{
    TempCase c;
    TimeWriter writer(c.dir, "0", 0.0, 3);
    for (int k = 1; k <= 8; ++k)
        writer.writeInBackground(name(k), 0.1 * k, TempCase::particles(1000 + 100 * k, 0.1 * k, float(k)));
    writer.finishWrites();

    for (int k = 1; k <= 8; ++k) checkTime(c.dir, k, 1000 + 100 * k);
    const std::vector<std::string> expected{"0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8"};
    BOOST_TEST(listed(writer.series()) == expected, boost::test_tools::per_element());
    BOOST_TEST(listed(ParticleSeries::read(c.dir)) == expected, boost::test_tools::per_element());
    for (std::size_t i = 1; i < writer.series().entries().size(); ++i)
        BOOST_TEST(writer.series().entries()[i - 1].time < writer.series().entries()[i].time);
    BOOST_TEST(hidden(c.dir).empty());

    // The synchronous write after finishWrites (pcisphFoam's path after a failed step).
    writer.write(name(9), 0.9, TempCase::particles(50, 0.9, 9.0f));
    checkTime(c.dir, 9, 50);
    BOOST_TEST(listed(ParticleSeries::read(c.dir)).back() == "0.9");
}

BOOST_AUTO_TEST_CASE(purge_keeps_the_last_two_times)
{
    TempCase c;
    TimeWriter writer(c.dir, "0", 0.0, 3);
    for (int k = 1; k <= 8; ++k) {
        // As TimeControl::purgeList with purgeWrite 2: never the start time.
        std::vector<fs::path> purge;
        if (k >= 3) purge.push_back(c.dir / name(k - 2));
        writer.writeInBackground(name(k), 0.1 * k, TempCase::particles(200 + k, 0.1 * k, float(k)), purge);
    }
    writer.finishWrites();

    for (int k = 1; k <= 6; ++k) BOOST_TEST(!fs::exists(c.dir / name(k)), name(k) << " is purged");
    checkTime(c.dir, 7, 207);
    checkTime(c.dir, 8, 208);
    BOOST_TEST(fs::exists(c.dir / "0" / "particles.vtu"));
    const std::vector<std::string> expected{"0", "0.7", "0.8"};
    BOOST_TEST(listed(writer.series()) == expected, boost::test_tools::per_element());
    BOOST_TEST(listed(ParticleSeries::read(c.dir)) == expected, boost::test_tools::per_element());
    BOOST_TEST(hidden(c.dir).empty());
}

BOOST_AUTO_TEST_CASE(a_failed_write_is_reported_and_the_others_complete)
{
    TempCase c;
    {
        std::ofstream(c.dir / "0.4") << "in the way\n";
    } // write() says: exists and is not a folder
    TimeWriter writer(c.dir, "0", 0.0, 2);
    std::vector<int> submitted;
    std::string error;
    for (int k = 1; k <= 7 && error.empty(); ++k) {
        try {
            writer.writeInBackground(name(k), 0.1 * k, TempCase::particles(300 + k, 0.1 * k, float(k)));
            submitted.push_back(k);
        } catch (const std::runtime_error& e) {
            error = e.what();
        }
    }
    try {
        writer.finishWrites();
    } catch (const std::runtime_error& e) {
        BOOST_TEST(error.empty(), "one error, thrown once");
        error = e.what();
    }
    BOOST_TEST_MESSAGE(error);
    BOOST_TEST(error.find((c.dir / "0.4").string()) != std::string::npos);
    BOOST_TEST(error.find("not a folder") != std::string::npos);
    writer.finishWrites(); // nothing left to report

    std::vector<std::string> expected{"0"};
    for (int k : submitted) {
        if (k == 4) continue;
        checkTime(c.dir, k, 300 + k);
        expected.push_back(name(k));
    }
    BOOST_TEST(submitted.size() >= 4u);
    BOOST_TEST(fs::is_regular_file(c.dir / "0.4"));
    BOOST_TEST(listed(writer.series()) == expected, boost::test_tools::per_element());
    BOOST_TEST(listed(ParticleSeries::read(c.dir)) == expected, boost::test_tools::per_element());
    BOOST_TEST(hidden(c.dir).empty());

    // The synchronous write reports its own failure directly.
    BOOST_CHECK_THROW(writer.write("0.4", 0.4, TempCase::particles(3, 0.4)), std::runtime_error);
}

BOOST_AUTO_TEST_CASE(one_writer_waits_for_the_write_before)
{
    TempCase c;
    {
        std::ofstream(c.dir / "0.3") << "in the way\n";
    }
    TimeWriter writer(c.dir, "0", 0.0, 1);
    writer.writeInBackground(name(1), 0.1, TempCase::particles(20000, 0.1, 1.0f));
    writer.writeInBackground(name(2), 0.2, TempCase::particles(400, 0.2, 2.0f));
    // The second call returned: the first write is over, file and series.
    checkTime(c.dir, 1, 20000);
    const std::vector<std::string> onDisk = listed(ParticleSeries::read(c.dir));
    BOOST_TEST(std::count(onDisk.begin(), onDisk.end(), "0.1") == 1);

    writer.writeInBackground(name(3), 0.3, TempCase::particles(400, 0.3, 3.0f)); // fails in the background
    // ...and the call after it throws, without starting its own write.
    BOOST_CHECK_THROW(writer.writeInBackground(name(4), 0.4, TempCase::particles(400, 0.4, 4.0f)), std::runtime_error);
    BOOST_TEST(!fs::exists(c.dir / name(4)));
    writer.finishWrites();
    checkTime(c.dir, 2, 400);
    const std::vector<std::string> expected{"0", "0.1", "0.2"};
    BOOST_TEST(listed(writer.series()) == expected, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(writes_of_one_time_in_flight_do_not_overlap)
{
    TempCase c;
    TimeWriter writer(c.dir, "0", 0.0, 4);
    // The same time twice: the later one replaces the earlier file once that is published.
    writer.writeInBackground(name(5), 0.5, TempCase::particles(30000, 0.5, 1.0f));
    writer.writeInBackground(name(5), 0.5, TempCase::particles(700, 0.5, 5.0f));
    // A time that a write in flight purges, written again after it: written anew.
    writer.writeInBackground(name(1), 0.1, TempCase::particles(30000, 0.1, 7.0f));
    writer.writeInBackground(name(2), 0.2, TempCase::particles(10, 0.2, 2.0f), {c.dir / name(1)});
    writer.writeInBackground(name(1), 0.1, TempCase::particles(900, 0.1, 1.0f));
    writer.finishWrites();

    checkTime(c.dir, 5, 700);
    checkTime(c.dir, 1, 900);
    checkTime(c.dir, 2, 10);
    const std::vector<std::string> expected{"0", "0.1", "0.2", "0.5"};
    BOOST_TEST(listed(writer.series()) == expected, boost::test_tools::per_element());
    BOOST_TEST(listed(ParticleSeries::read(c.dir)) == expected, boost::test_tools::per_element());
    BOOST_TEST(hidden(c.dir).empty());
}

BOOST_AUTO_TEST_CASE(the_default_keeps_one_to_four_writers)
{
    const int k = TimeWriter::defaultConcurrentWrites();
    BOOST_TEST(k >= 1);
    BOOST_TEST(k <= 4);
    TempCase c;
    TimeWriter writer(c.dir, "0", 0.0); // the constructor pcisphFoam calls
    writer.writeInBackground(name(1), 0.1, TempCase::particles(10, 0.1, 1.0f));
    writer.finishWrites();
    checkTime(c.dir, 1, 10);
}
