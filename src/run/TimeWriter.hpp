// TimeWriter: the time directories and the particles.vtu.series of a run, written so that a
// kill at any moment (SIGKILL, a power cut after the data reached the disk) leaves only
// complete time directories and a series that lists only complete files.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/OrderedBackgroundQueue.hpp"
#include "core/particles/ParticleSet.hpp"
#include "io/ParticleFile.hpp"

namespace pcisph {

class TimeWriter
{
public:
    /// For a run that starts from the time directory `startTimeName` (at `startTime` s):
    /// removes what an interrupted write left in the case (staging folders, temporary files
    /// of processes that are gone), and rewrites the series: the times after the start are
    /// dropped (the run computes them again), so are entries whose file is missing; the
    /// start is listed. Throws WriteError naming the path when the series cannot be
    /// written. `maxConcurrentWrites` bounds writeInBackground's writes in flight (values
    /// below 1 count as 1: each write then waits for the one before).
    TimeWriter(const std::filesystem::path& caseDir, const std::string& startTimeName, double startTime,
               int maxConcurrentWrites = defaultConcurrentWrites());

    /// A quarter of the host's hardware threads, 1 to 4: each write takes a core to encode
    /// (zlib) and the solver keeps the others; more than 4 only adds memory (a copy of the
    /// particles each) once the disk is the limit.
    static int defaultConcurrentWrites();

    /// Writes <timeName>/particles.vtu and lists it in the series, then deletes the time
    /// directories of `purge` (purgeWrite), never `timeName` itself. A new time directory is
    /// written complete in a hidden staging folder, flushed to the disk and renamed into
    /// place; an existing one gets its file replaced by a rename. A purged time leaves the
    /// series before its folder goes. On failure (disk full, unwritable case) throws
    /// WriteError naming the path that could not be written; the earlier times and
    /// the series stay as they were. Called while background writes are in flight, it runs
    /// after them in the order of the calls, as writeInBackground's writes do (and does not
    /// throw their errors: finishWrites() does).
    void write(const std::string& timeName, double time, const ParticleSet& particles,
               const std::vector<std::filesystem::path>& purge = {});

    /// write() on a host thread of its own, so that the solver goes on meanwhile (encoding
    /// and flushing a large file can take longer than the solver takes between two
    /// writes). Up to maxConcurrentWrites writes are in flight at once;
    /// each holds its own copy of the particles (about 50 bytes a particle). Waits only when
    /// that many are in flight, for the oldest. Throws the error of a write that failed
    /// (the oldest such), after waiting for the writes still in flight and without starting
    /// this one: a failed write stops the run at the next write or at finishWrites(), with
    /// what it wrote before intact.
    ///
    /// Writes in flight encode and flush their files at the same time, but each lists its
    /// time in the series and purges its `purge` strictly in the order of the calls, one at
    /// a time: the series only ever lists complete files and grows in time order, and a
    /// purge never removes a folder that an earlier write has not finished. Two writes of
    /// one time directory never overlap: the later one starts its file when the earlier one
    /// has published (it then replaces that file in place), and so does a write of a time
    /// that an earlier write in flight purges (it writes the time anew after the purge).
    /// A failed write lists nothing and purges nothing; the writes after it still publish
    /// (their files are complete), and its error is the one thrown.
    void writeInBackground(std::string timeName, double time, ParticleSet particles,
                           std::vector<std::filesystem::path> purge = {});
    /// Waits for all the background writes; throws the error of the oldest one that failed
    /// (the others' errors go to std::cerr). After it returns or throws, no write is in
    /// flight and series() is what is on disk.
    void finishWrites();
    /// Waits for the background writes in flight (a run that stops on an error elsewhere
    /// still finishes the files it is writing); their errors are dropped, never thrown.
    ~TimeWriter();
    TimeWriter(const TimeWriter&) = delete;
    TimeWriter& operator=(const TimeWriter&) = delete;

    /// What the constructor removed, one line each, for the log.
    const std::vector<std::string>& tidied() const { return tidied_; }
    /// The series as written so far (call finishWrites() first while writing in the
    /// background).
    const ParticleSeries& series() const { return series_; }

    /// The hidden folder a new time directory is written in before its rename.
    static std::string stagingName(const std::string& timeName);

    /// A parallel run's writes: `pieceCounts`, asked at each write() or writeInBackground()
    /// call, splits the particles into consecutive pieces, one a rank, written as
    /// <time>/particles_<rank>.vtu and <time>/particles.pvtu (io/ParticlePieces.hpp); the
    /// series lists the .pvtu. A time directory is complete with all of them or absent: it
    /// is written whole in the staging folder and renamed into place (an existing one is
    /// renamed away first, and removed after).
    void writePieces(std::function<std::vector<std::size_t>()> pieceCounts) { pieceCounts_ = std::move(pieceCounts); }
    /// The file a write lists: particles.vtu, or particles.pvtu with pieces.
    std::string fileName() const { return pieceCounts_ ? "particles.pvtu" : "particles.vtu"; }

private:
    /// The job of one write: its file (concurrent with other writes), then in its turn the
    /// series and the purge. `particles` lives until the job is over.
    OrderedBackgroundQueue::Job writeJob(const std::string& timeName, double time,
                                         std::shared_ptr<const ParticleSet> particles,
                                         const std::vector<std::filesystem::path>& purge);
    /// The file of a write: <timeName>/particles.vtu complete on disk (concurrent).
    void writeFile(const std::string& timeName, const ParticleSet& particles);
    /// The same for a parallel run's pieces.
    void writePieceFiles(const std::string& timeName, const ParticleSet& particles,
                         const std::vector<std::size_t>& pieceCounts);
    /// The series and the purge of a write (one at a time, in order).
    void publish(const std::string& timeName, double time, const std::vector<std::filesystem::path>& purge,
                 const std::string& fileName);

    std::filesystem::path caseDir_;
    ParticleSeries series_; ///< touched only by the write whose turn it is
    std::vector<std::string> tidied_;
    std::function<std::vector<std::size_t>()> pieceCounts_; ///< empty: one particles.vtu
    OrderedBackgroundQueue queue_;                          ///< last: its jobs use the members above
};

} // namespace pcisph
