// TimeWriter: time directories that appear complete or not at all, and a series file that
// lists only them.
#include "run/TimeWriter.hpp"

#include <algorithm>
#include <cerrno>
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
    std::vector<std::size_t> pieces;
    if (pieceCounts_) pieces = pieceCounts_();
    const std::string fileName = pieceCounts_ ? parallelParticleFile : serialParticleFile;
    job.work = [this, timeName, particles = std::move(particles), pieces = std::move(pieces)] {
        if (pieceCounts_) writePieceFiles(timeName, *particles, pieces);
        else writeFile(timeName, *particles);
    };
    // Published in the order of the calls: the series lists complete files in time order,
    // and a purge comes after every earlier write is over.
    job.inOrder = [this, timeName, time, purge, fileName] { publish(timeName, time, purge, fileName); };
    return job;
}

void TimeWriter::write(const std::string& timeName, double time, const ParticleSet& particles,
                       const std::vector<fs::path>& purge)
{
    // The caller's set outlives the call, which returns when the write is over.
    std::shared_ptr<const ParticleSet> borrowed(&particles, [](const ParticleSet*) {});
    queue_.runHere(writeJob(timeName, time, std::move(borrowed), purge));
}

void TimeWriter::writeInBackground(std::string timeName, double time, ParticleSet particles,
                                   std::vector<fs::path> purge)
{
    queue_.submit(writeJob(timeName, time, std::make_shared<const ParticleSet>(std::move(particles)), purge));
}

void TimeWriter::finishWrites() { queue_.finish(); }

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
        // A new time: written whole in a hidden folder, then renamed into place. The user
        // knows the time directory, not the staging folder: errors name the former.
        const fs::path stage = caseDir_ / stagingName(timeName);
        fs::remove_all(stage, ec);
        try {
            writeParticles(stage / "particles.vtu", particles, 0, file);
            int err = syncToDisk(stage / "particles.vtu", false);
            if (!err) err = syncToDisk(stage, true);
            if (err) throw WriteError(file, err);
            fs::rename(stage, dir, ec);
            if (ec) throw WriteError(file, ec.value(), "cannot rename " + stage.string() + " to " + dir.string());
        } catch (...) {
            std::error_code rc;
            fs::remove_all(stage, rc);
            throw;
        }
    }
    syncToDisk(caseDir_, true);
}

void TimeWriter::writePieceFiles(const std::string& timeName, const ParticleSet& particles,
                                 const std::vector<std::size_t>& pieceCounts)
{
    const fs::path dir = caseDir_ / timeName;
    const fs::path file = dir / parallelParticleFile;
    std::error_code ec;
    const fs::file_status status = fs::status(dir, ec);
    if (fs::exists(status) && !fs::is_directory(status))
        throw WriteError(file, 0, dir.string() + " exists and is not a folder");
    // Written whole in a hidden folder, then renamed into place; a time written before is
    // renamed away first (a kill between the two renames leaves the time absent, never
    // half of it; the hidden folder is tidied at the next start).
    const fs::path stage = caseDir_ / stagingName(timeName);
    const fs::path old = caseDir_ / (purgingPrefix + timeName);
    fs::remove_all(stage, ec);
    try {
        fs::create_directories(stage, ec);
        if (ec) throw WriteError(file, ec.value(), "cannot create " + stage.string());
        writeParticlePieces(stage, particles, pieceCounts, dir);
        int err = 0;
        for (std::size_t r = 0; r < pieceCounts.size() && !err; ++r) err = syncToDisk(stage / pieceFileName(r), false);
        if (!err) err = syncToDisk(stage / parallelParticleFile, false);
        if (!err) err = syncToDisk(stage, true);
        if (err) throw WriteError(file, err);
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
