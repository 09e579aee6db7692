// TimeWriter: time directories that appear complete or not at all, and a series file that
// lists only them.
#include "run/TimeWriter.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <system_error>
#include <thread>
#include <utility>

#include "core/AtomicFile.hpp"
#include "core/error/InputError.hpp"
#include "core/error/RunErrors.hpp"
#include "core/time/TimeControl.hpp"
#include "io/ParticlePieces.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

const std::string stagingPrefix = ".pcisphFoam-writing-";
const std::string purgingPrefix = ".pcisphFoam-purging-";

} // namespace

std::string TimeWriter::stagingName(const std::string& timeName) { return stagingPrefix + timeName; }

int TimeWriter::defaultConcurrentWrites() { return std::clamp(int(std::thread::hardware_concurrency()) / 4, 1, 4); }

TimeWriter::TimeWriter(const fs::path& caseDir, const std::string& startTimeName, double startTime,
                       int maxConcurrentWrites)
    : caseDir_(caseDir), queue_(maxConcurrentWrites)
{
    tidy(startTimeName, startTime);
}

TimeWriter::TimeWriter(const fs::path& caseDir, const std::string& startTimeName, double startTime, WriteRanks ranks)
    : caseDir_(caseDir), pieces_(true), ranks_(std::move(ranks)), queue_(1)
{
    if (ranks_.rank == 0) tidy(startTimeName, startTime);
    // The other ranks write into the case once rank 0 has tidied it.
    ranks_.any(false);
}

void TimeWriter::tidy(const std::string& startTimeName, double startTime)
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
            AtomicFile::abandonedTemporary(name, "particles.vtu.series"))
            removeLeftover(entry.path());
    }
    for (const TimeDirectory& t : listTimeDirectories(caseDir_))
        for (const auto& entry : fs::directory_iterator(caseDir_ / t.name, ec))
            if (AtomicFile::abandonedTemporary(entry.path().filename().string(), "particles.vtu"))
                removeLeftover(entry.path());

    // The series: a broken one (edited by hand) is rebuilt from the time directories.
    try {
        series_ = ParticleSeries::read(caseDir_);
    } catch (const InputError& e) {
        std::cerr << "--> warning: " << e.what() << "; rebuilding particles.vtu.series from the time "
                  << "directories\n";
        series_ = ParticleSeries();
        for (const TimeDirectory& t : listParticleTimes(caseDir_))
            series_.add(t.name, t.value, particleFileIn(caseDir_ / t.name).filename().string());
    }
    // Only entries whose file is there (a time removed by hand, or by listTimes -rm).
    ParticleSeries kept;
    for (const auto& e : series_.entries()) {
        const fs::path name(e.name);
        if ((name.filename() == serialParticleFile || name.filename() == parallelParticleFile) &&
            fs::is_regular_file(caseDir_ / name, ec))
            kept.add(name.parent_path().string(), e.time, name.filename().string());
        else tidied_.push_back("dropped " + e.name + " from particles.vtu.series: no such particle file");
    }
    series_ = kept;
    series_.dropAfter(startTime); // a restart forgets the times it will compute again
    series_.add(startTimeName, startTime, particleFileIn(caseDir_ / startTimeName).filename().string());
    series_.write(caseDir_);
}

OrderedBackgroundQueue::Job TimeWriter::writeJob(const std::string& timeName, double time,
                                                 std::shared_ptr<const ParticleSet> particles,
                                                 const std::vector<fs::path>& purge)
{
    OrderedBackgroundQueue::Job job;
    // A time directory that an earlier write still writes or purges is this one's only
    // after that write: the two would share the staging folder, or the purge would rename
    // the folder away under this write's file.
    job.needs = {timeName};
    job.holds = {timeName};
    for (const fs::path& old : purge) {
        const std::string name = old.filename().string();
        if (name != timeName && old.parent_path() == caseDir_) job.holds.push_back(name);
    }
    job.work = [this, timeName, particles = std::move(particles)] { writeFile(timeName, *particles); };
    // Published in the order of the calls: the series lists complete files in time order,
    // and a purge comes after every earlier write is over.
    job.inOrder = [this, timeName, time, purge] { publish(timeName, time, purge, serialParticleFile); };
    return job;
}

void TimeWriter::write(const std::string& timeName, double time, const ParticleSet& particles,
                       const std::vector<fs::path>& purge)
{
    if (pieces_) {
        completeStaged();
        staged_ = Staged{timeName, time, purge, nullptr};
        try {
            writePiece(timeName, particles);
        } catch (...) {
            staged_->error = std::current_exception();
        }
        completeStaged();
        return;
    }
    // The caller's set outlives the call, which returns when the write is over.
    std::shared_ptr<const ParticleSet> borrowed(&particles, [](const ParticleSet*) {});
    queue_.runHere(writeJob(timeName, time, std::move(borrowed), purge));
}

void TimeWriter::writeInBackground(std::string timeName, double time, ParticleSet particles,
                                   std::vector<fs::path> purge)
{
    if (pieces_) {
        // The background thread writes the piece and nothing else: the steps that need the
        // other ranks are the main thread's (completeStaged).
        completeStaged();
        staged_ = Staged{timeName, time, std::move(purge), nullptr};
        OrderedBackgroundQueue::Job job;
        job.work = [this, timeName, own = std::make_shared<const ParticleSet>(std::move(particles))] {
            writePiece(timeName, *own);
        };
        queue_.submit(std::move(job));
        return;
    }
    queue_.submit(writeJob(timeName, time, std::make_shared<const ParticleSet>(std::move(particles)), purge));
}

void TimeWriter::finishWrites()
{
    if (pieces_) completeStaged();
    else queue_.finish();
}

void TimeWriter::poll()
{
    if (!pieces_ || !staged_) return;
    if (ranks_.any(!queue_.idle())) return; // a rank still writes its piece
    completeStaged();
}

TimeWriter::~TimeWriter() = default;

void TimeWriter::writeFile(const std::string& timeName, const ParticleSet& particles)
{
    const fs::path dir = caseDir_ / timeName;
    const fs::path file = dir / "particles.vtu";
    std::error_code ec;
    const fs::file_status status = fs::status(dir, ec);

    if (fs::is_directory(status)) {
        // A time written before (a restart that computes it again): the file is replaced
        // by a rename inside the folder, so the folder always holds a complete file.
        writeParticles(file, particles);
        if (const int err = syncToDisk(file, false)) throw WriteError(file, err);
        // A parallel run's file of this time would hide the new one from the readers.
        if (fs::exists(dir / parallelParticleFile, ec)) {
            fs::remove(dir / parallelParticleFile, ec);
            for (std::size_t r = 0; fs::remove(dir / pieceFileName(r), ec); ++r) {}
        }
    } else if (fs::exists(status)) {
        throw WriteError(file, 0, dir.string() + " exists and is not a folder");
    } else {
        // A new time: written whole in a hidden folder, then renamed into place.
        fs::remove_all(caseDir_ / stagingName(timeName), ec);
        renameStagedIntoPlace(timeName, file, [&](const fs::path& stage) {
            writeParticles(stage / serialParticleFile, particles, 0, file);
            if (const int err = syncToDisk(stage / serialParticleFile, false)) throw WriteError(file, err);
        });
        return;
    }
    syncToDisk(caseDir_, true);
}

void TimeWriter::renameStagedIntoPlace(const std::string& timeName, const fs::path& file,
                                       const std::function<void(const fs::path& stage)>& fill)
{
    const fs::path dir = caseDir_ / timeName;
    const fs::path stage = caseDir_ / stagingName(timeName);
    const fs::path old = caseDir_ / (purgingPrefix + timeName);
    std::error_code ec;
    try {
        const fs::file_status status = fs::status(dir, ec);
        if (fs::exists(status) && !fs::is_directory(status))
            throw WriteError(file, 0, dir.string() + " exists and is not a folder");
        fs::create_directories(stage, ec);
        if (ec) throw WriteError(file, ec.value(), "cannot create " + stage.string());
        fill(stage);
        if (const int err = syncToDisk(stage, true)) throw WriteError(file, err);
        if (fs::is_directory(status)) {
            fs::remove_all(old, ec);
            fs::rename(dir, old, ec);
            if (ec) throw WriteError(file, ec.value(), "cannot rename " + dir.string() + " to " + old.string());
        }
        fs::rename(stage, dir, ec);
        if (ec) throw WriteError(file, ec.value(), "cannot rename " + stage.string() + " to " + dir.string());
    } catch (...) {
        std::error_code rc;
        fs::remove_all(stage, rc);
        throw;
    }
    syncToDisk(caseDir_, true);
    fs::remove_all(old, ec);
}

void TimeWriter::writePiece(const std::string& timeName, const ParticleSet& particles)
{
    const fs::path dir = caseDir_ / timeName;
    const fs::path stage = caseDir_ / stagingName(timeName);
    const std::string name = pieceFileName(std::size_t(ranks_.rank));
    // Every rank makes the folder: the first one creates it, the others find it there.
    std::error_code ec;
    fs::create_directories(stage, ec);
    if (ec) throw WriteError(dir / name, ec.value(), "cannot create " + stage.string());
    writeParticlePiece(stage, std::size_t(ranks_.rank), particles, dir);
    if (const int err = syncToDisk(stage / name, false)) throw WriteError(dir / name, err);
}

namespace {

/// A failed piece as text for rank 0 (errno, path, what()); empty for none.
std::string relayable(const std::exception_ptr& error, const fs::path& piece)
{
    if (!error) return {};
    try {
        std::rethrow_exception(error);
    } catch (const WriteError& e) {
        return std::to_string(e.errorNumber()) + '\n' + e.path().string() + '\0' + e.what();
    } catch (const std::exception& e) {
        return "0\n" + piece.string() + '\0' + "cannot write " + piece.string() + ": " + e.what();
    } catch (...) {
        return "0\n" + piece.string() + '\0' + "cannot write " + piece.string();
    }
}

WriteError relayed(const std::string& text)
{
    const std::size_t line = text.find('\n');
    const std::size_t end = text.find('\0', line);
    return WriteError::relayed(text.substr(line + 1, end - line - 1), std::atoi(text.c_str()), text.substr(end + 1));
}

} // namespace

void TimeWriter::completeStaged()
{
    if (!staged_) return;
    const Staged staged = std::move(*staged_);
    staged_.reset();
    const fs::path dir = caseDir_ / staged.timeName;
    std::exception_ptr error = staged.error;
    try {
        queue_.finish();
    } catch (...) {
        error = std::current_exception();
    }
    // A piece that failed on any rank: rank 0 names the lowest such rank's file.
    if (ranks_.any(error != nullptr)) {
        const std::vector<std::string> reports = ranks_.gather(
            relayable(error, dir / pieceFileName(std::size_t(ranks_.rank))));
        if (ranks_.rank != 0) throw ErrorOnAnotherRank();
        std::error_code rc;
        fs::remove_all(caseDir_ / stagingName(staged.timeName), rc); // every rank is done with it
        for (const std::string& report : reports)
            if (!report.empty()) throw relayed(report);
        throw WriteError(dir / parallelParticleFile, 0, "a rank failed to write its piece");
    }
    // Every piece is complete: rank 0 adds the .pvtu and renames the folder into place.
    std::exception_ptr published;
    if (ranks_.rank == 0) {
        try {
            const fs::path pvtu = dir / parallelParticleFile;
            renameStagedIntoPlace(staged.timeName, pvtu, [&](const fs::path& stage) {
                writePieceIndex(stage, std::size_t(ranks_.size), dir);
                if (const int err = syncToDisk(stage / parallelParticleFile, false)) throw WriteError(pvtu, err);
            });
            publish(staged.timeName, staged.time, staged.purge, parallelParticleFile);
        } catch (...) {
            published = std::current_exception();
        }
    }
    if (ranks_.any(published != nullptr)) {
        if (published) std::rethrow_exception(published);
        throw ErrorOnAnotherRank();
    }
}

void TimeWriter::publish(const std::string& timeName, double time, const std::vector<fs::path>& purge,
                         const std::string& fileName)
{
    std::error_code ec;
    // The series lists the new time, and no longer the purged ones, before they go.
    series_.add(timeName, time, fileName);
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

} // namespace pcisph
