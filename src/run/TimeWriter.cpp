// TimeWriter: time directories that appear complete or not at all, and a series file that
// lists only them.
#include "run/TimeWriter.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "core/error/InputError.hpp"
#include "core/time/TimeControl.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

const std::string stagingPrefix = ".pcisphFoam-writing-";
const std::string purgingPrefix = ".pcisphFoam-purging-";

/// Flushes a file or a folder to the disk, so that a rename after it never exposes a file
/// whose data is still only in memory (a power cut after the rename keeps complete data).
/// Returns the errno of a failure, 0 on success; folders on file systems that cannot sync
/// them (EINVAL) count as success.
int syncToDisk(const fs::path& path, bool folder)
{
    const int fd = ::open(path.c_str(), O_RDONLY | (folder ? O_DIRECTORY : 0));
    if (fd < 0) return errno;
    int err = ::fsync(fd) == 0 ? 0 : errno;
    if (folder && (err == EINVAL || err == EROFS)) err = 0;
    ::close(fd);
    return err;
}

/// Whether a temporary name of src/io (".<file>.tmp<pid>") belongs to a process that is gone.
bool abandonedTemporary(const std::string& name, const std::string& file)
{
    const std::string prefix = "." + file + ".tmp";
    if (name.compare(0, prefix.size(), prefix) != 0 || name.size() == prefix.size()) return false;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return false;
    const pid_t pid = pid_t(std::atol(digits.c_str()));
    if (pid <= 0 || pid == ::getpid()) return false;
    return ::kill(pid, 0) != 0 && errno == ESRCH;
}

void replaceAll(std::string& s, const std::string& from, const std::string& to)
{
    if (from.empty()) return;
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
}

/// VTK reports a failed write by the system's errno as its error code ("VTK error code 28"):
/// the user reads "No space left on device" instead.
std::string withSystemReason(std::string what)
{
    const std::string key = "VTK error code ";
    const std::size_t at = what.find(key);
    if (at == std::string::npos) return what;
    std::size_t end = at + key.size();
    while (end < what.size() && std::isdigit(static_cast<unsigned char>(what[end]))) ++end;
    const int code = std::atoi(what.c_str() + at + key.size());
    if (code > 0 && code < 200) what.replace(at, end - at, std::string(std::strerror(code)));
    return what;
}

[[noreturn]] void writeFailed(const fs::path& file, const std::string& why)
{
    throw std::runtime_error("cannot write " + file.string() + ": " + why);
}

} // namespace

std::string TimeWriter::stagingName(const std::string& timeName) { return stagingPrefix + timeName; }

int TimeWriter::defaultConcurrentWrites()
{
    return std::clamp(int(std::thread::hardware_concurrency()) / 4, 1, 4);
}

TimeWriter::TimeWriter(const fs::path& caseDir, const std::string& startTimeName, double startTime,
                       int maxConcurrentWrites)
    : caseDir_(caseDir), maxConcurrentWrites_(std::max(1, maxConcurrentWrites))
{
    // Leftovers of a run that was killed while writing: never a complete time.
    std::error_code ec;
    auto removeLeftover = [&](const fs::path& p) {
        std::error_code rc;
        fs::remove_all(p, rc);
        if (rc) std::cerr << "--> warning: cannot remove " << p.string() << ": " << rc.message() << '\n';
        else tidied_.push_back("removed " + p.string() + ", left by an interrupted write");
    };
    for (const auto& entry : fs::directory_iterator(caseDir_, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.compare(0, stagingPrefix.size(), stagingPrefix) == 0 ||
            name.compare(0, purgingPrefix.size(), purgingPrefix) == 0 ||
            abandonedTemporary(name, "particles.vtu.series"))
            removeLeftover(entry.path());
    }
    for (const TimeDirectory& t : listTimeDirectories(caseDir_))
        for (const auto& entry : fs::directory_iterator(caseDir_ / t.name, ec))
            if (abandonedTemporary(entry.path().filename().string(), "particles.vtu"))
                removeLeftover(entry.path());

    // The series: a broken one (edited by hand) is rebuilt from the time directories.
    try {
        series_ = ParticleSeries::read(caseDir_);
    } catch (const InputError& e) {
        std::cerr << "--> warning: " << e.what() << "; rebuilding particles.vtu.series from the time "
                  << "directories\n";
        series_ = ParticleSeries();
        for (const TimeDirectory& t : listParticleTimes(caseDir_)) series_.add(t.name, t.value);
    }
    // Only entries whose file is there (a time removed by hand, or by listTimes -rm).
    ParticleSeries kept;
    for (const auto& e : series_.entries()) {
        const fs::path name(e.name);
        if (name.filename() == "particles.vtu" && fs::is_regular_file(caseDir_ / name, ec))
            kept.add(name.parent_path().string(), e.time);
        else
            tidied_.push_back("dropped " + e.name + " from particles.vtu.series: no such particle file");
    }
    series_ = kept;
    series_.dropAfter(startTime); // a restart forgets the times it will compute again
    series_.add(startTimeName, startTime);
    series_.write(caseDir_);
}

void TimeWriter::write(const std::string& timeName, double time, const ParticleSet& particles,
                       const std::vector<fs::path>& purge)
{
    const std::uint64_t sequence = enter(timeName, purge);
    if (std::exception_ptr error = perform(sequence, timeName, time, particles, purge, false))
        std::rethrow_exception(error);
}

std::uint64_t TimeWriter::enter(const std::string& timeName, const std::vector<fs::path>& purge)
{
    Pending entry{0, timeName, {}};
    for (const fs::path& old : purge) {
        const std::string name = old.filename().string();
        if (name != timeName && old.parent_path() == caseDir_) entry.purged.push_back(name);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    entry.sequence = submitted_;
    pending_.push_back(std::move(entry));
    return submitted_++;
}

std::exception_ptr TimeWriter::perform(std::uint64_t sequence, const std::string& timeName, double time,
                                       const ParticleSet& particles, const std::vector<fs::path>& purge,
                                       bool background)
{
    std::exception_ptr error;
    try {
        {
            // A time directory that an earlier write still writes or purges is this one's
            // only after that write: the two would share the staging folder, or the purge
            // would rename the folder away under this write's file.
            std::unique_lock<std::mutex> lock(mutex_);
            changed_.wait(lock, [&] {
                for (const Pending& p : pending_) {
                    if (p.sequence >= sequence) break;
                    if (p.timeName == timeName ||
                        std::find(p.purged.begin(), p.purged.end(), timeName) != p.purged.end())
                        return false;
                }
                return true;
            });
        }
        writeFile(timeName, particles);
    } catch (...) {
        error = std::current_exception();
    }

    // Published in the order of the calls: the series lists complete files in time order,
    // and a purge comes after every earlier write is over. A failed write takes its turn
    // too, so that the writes after it are not left waiting.
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return done_ == sequence; });
    if (!error) {
        lock.unlock(); // the turn is this write's alone; the caller may submit meanwhile
        try {
            publish(timeName, time, purge);
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
    }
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
    pending_.erase(pending_.begin()); // this write: every earlier one is over
    ++done_;
    lock.unlock();
    changed_.notify_all();
    return error;
}

void TimeWriter::writeFile(const std::string& timeName, const ParticleSet& particles)
{
    const fs::path dir = caseDir_ / timeName;
    const fs::path file = dir / "particles.vtu";
    std::error_code ec;
    const fs::file_status status = fs::status(dir, ec);

    if (fs::is_directory(status)) {
        // A time written before (a restart that computes it again): the file is replaced
        // by a rename inside the folder, so the folder always holds a complete file.
        try {
            writeParticles(file, particles);
        } catch (const std::runtime_error& e) {
            throw std::runtime_error(withSystemReason(e.what()));
        }
        if (const int err = syncToDisk(file, false)) writeFailed(file, std::strerror(err));
    } else if (fs::exists(status)) {
        writeFailed(file, dir.string() + " exists and is not a folder");
    } else {
        // A new time: written whole in a hidden folder, then renamed into place.
        const fs::path stage = caseDir_ / stagingName(timeName);
        fs::remove_all(stage, ec);
        try {
            writeParticles(stage / "particles.vtu", particles);
            int err = syncToDisk(stage / "particles.vtu", false);
            if (!err) err = syncToDisk(stage, true);
            if (err) writeFailed(file, std::strerror(err));
            fs::rename(stage, dir, ec);
            if (ec) writeFailed(file, "cannot rename " + stage.string() + " to " + dir.string() + ": " +
                                          ec.message());
        } catch (const std::runtime_error& e) {
            std::error_code rc;
            fs::remove_all(stage, rc);
            // The user knows the time directory, not the staging folder.
            std::string what = withSystemReason(e.what());
            replaceAll(what, stage.string(), dir.string());
            throw std::runtime_error(what);
        }
    }
    syncToDisk(caseDir_, true);
}

void TimeWriter::publish(const std::string& timeName, double time, const std::vector<fs::path>& purge)
{
    std::error_code ec;
    // The series lists the new time, and no longer the purged ones, before they go.
    series_.add(timeName, time);
    std::vector<fs::path> doomed;
    for (const fs::path& old : purge) {
        const std::string name = old.filename().string();
        if (name == timeName || old.parent_path() != caseDir_) continue;
        series_.remove(name);
        doomed.push_back(old);
    }
    series_.write(caseDir_);

    // A purged time leaves by a rename first: a kill during the removal leaves a hidden
    // folder (tidied at the next start), never a time directory without its particles.
    for (const fs::path& old : doomed) {
        const fs::path gone = caseDir_ / (purgingPrefix + old.filename().string());
        std::error_code rc;
        fs::remove_all(gone, rc);
        fs::rename(old, gone, rc);
        if (!rc) fs::remove_all(gone, rc);
        if (rc && fs::exists(old, ec))
            std::cerr << "--> warning: purgeWrite cannot remove " << old.string() << ": " << rc.message() << '\n';
    }
}

namespace {

/// What a background write owns: the caller's particles stay with it until it is over.
struct BackgroundJob
{
    std::string timeName;
    double time;
    ParticleSet particles;
    std::vector<fs::path> purge;
};

} // namespace

void TimeWriter::writeInBackground(std::string timeName, double time, ParticleSet particles,
                                   std::vector<fs::path> purge)
{
    joinThreads(false);
    bool failed;
    {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] {
            return firstError_ || submitted_ - done_ < std::uint64_t(maxConcurrentWrites_);
        });
        failed = bool(firstError_);
    }
    // The run stops: the writes in flight finish first, so that series() is what is on disk.
    if (failed) finishWrites();

    auto job = std::make_shared<BackgroundJob>(
        BackgroundJob{std::move(timeName), time, std::move(particles), std::move(purge)});
    const std::uint64_t sequence = enter(job->timeName, job->purge);
    auto run = [this, sequence, job] {
        perform(sequence, job->timeName, job->time, job->particles, job->purge, true);
    };
    std::thread thread;
    try {
        thread = std::thread(run);
    } catch (const std::system_error&) {
        run(); // no thread to be had: written now, in its turn
        return;
    }
    try {
        threads_.emplace_back(sequence, std::move(thread));
    } catch (...) {
        thread.join();
        throw;
    }
}

void TimeWriter::joinThreads(bool all)
{
    std::uint64_t done;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        done = done_;
    }
    while (!threads_.empty() && (all || threads_.front().first < done)) {
        threads_.front().second.join();
        threads_.pop_front();
    }
}

void TimeWriter::finishWrites()
{
    joinThreads(true);
    std::exception_ptr error;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        std::swap(error, firstError_);
    }
    if (error) std::rethrow_exception(error);
}

TimeWriter::~TimeWriter()
{
    // A run that stops on an error elsewhere still finishes the files it is writing.
    try {
        joinThreads(true);
    } catch (...) {
    }
}

} // namespace pcisph
