// TimeWriter: the time directories and the particles.vtu.series of a run, written so that a
// kill at any moment (SIGKILL, a power cut after the data reached the disk) leaves only
// complete time directories and a series that lists only complete files.
#pragma once

#include <cstddef>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/OrderedBackgroundQueue.hpp"
#include "core/particles/ParticleSet.hpp"
#include "io/ParticleFile.hpp"

namespace pcisph {

/// What the writes of one rank of a parallel run need of the other ranks. Each call is
/// collective: every rank makes it, in the same order, and only from the thread that calls
/// TimeWriter's write(), writeInBackground(), finishWrites() and poll() (the main thread:
/// the background writes never call them).
struct WriteRanks
{
    int rank = 0;
    int size = 1;
    /// True on every rank when `mine` is true on any rank.
    std::function<bool(bool mine)> any;
    /// Every rank's `mine` in rank order, on rank 0; the other ranks get an empty list.
    std::function<std::vector<std::string>(const std::string& mine)> gather;
};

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

    /// The writer of one rank of a parallel run: each rank writes the piece of its own
    /// particles, <time>/particles_<rank>.vtu, and rank 0 completes the time with
    /// <time>/particles.pvtu (io/ParticlePieces.hpp) and lists the .pvtu in the series.
    /// Rank 0 tidies the case and rewrites the series as the constructor above does; the
    /// other ranks return once it has (collective). write(), writeInBackground(),
    /// finishWrites() and poll() are then collective too, and their particles are this
    /// rank's own. A time directory is complete with every piece and the .pvtu, or absent:
    /// each rank writes and syncs its piece in the time's staging folder; once every rank's
    /// piece is there, rank 0 writes the .pvtu, syncs the folder and renames it into place
    /// (a time written before is renamed away first, and removed after), then lists it.
    /// A write that fails on any rank throws on every rank: on rank 0 the WriteError of
    /// the lowest rank that failed (naming the file as in the time directory), on the others
    /// ErrorOnAnotherRank; the staging folder is removed and the time is not listed.
    TimeWriter(const std::filesystem::path& caseDir, const std::string& startTimeName, double startTime,
               WriteRanks ranks);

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
    ///
    /// A parallel run's writeInBackground writes this rank's piece on the host thread while
    /// the solver goes on; the steps that need every rank (whether all the pieces are
    /// there, rank 0's rename and listing, agreeing on an error) wait for the main thread:
    /// poll() after a step, the next write, or finishWrites(). One time is in flight at a
    /// time: a write first completes the one before on every rank.
    void writeInBackground(std::string timeName, double time, ParticleSet particles,
                           std::vector<std::filesystem::path> purge = {});
    /// Waits for all the background writes; throws the error of the oldest one that failed
    /// (the others' errors go to std::cerr). After it returns or throws, no write is in
    /// flight and series() is what is on disk. In a parallel run it completes the time in
    /// flight on every rank (collective).
    void finishWrites();
    /// A parallel run's time in flight, at a point where every rank is in its main loop
    /// (collective; a serial run's writer does nothing): when every rank has written its
    /// piece, rank 0 renames the time into place and lists it; else nothing happens. One
    /// reduction over the ranks while a time is in flight, none otherwise. Throws as
    /// finishWrites() does.
    void poll();
    /// Waits for the background writes in flight (a run that stops on an error elsewhere
    /// still finishes the files it is writing); their errors are dropped, never thrown. A
    /// parallel run's time in flight stays in its staging folder (tidied at the next start):
    /// completing it needs every rank.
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

    /// The file a write lists: particles.vtu, or particles.pvtu in a parallel run.
    std::string fileName() const { return pieces_ ? "particles.pvtu" : "particles.vtu"; }

private:
    /// A parallel run's time whose pieces are being written.
    struct Staged
    {
        std::string timeName;
        double time = 0;
        std::vector<std::filesystem::path> purge;
        std::exception_ptr error; ///< of this rank's piece, when written on the main thread
    };

    /// What the constructors share: the leftovers of an interrupted write removed, the
    /// series rewritten for a start at `startTime`.
    void tidy(const std::string& startTimeName, double startTime);
    /// The job of one write: its file (concurrent with other writes), then in its turn the
    /// series and the purge. `particles` lives until the job is over.
    OrderedBackgroundQueue::Job writeJob(const std::string& timeName, double time,
                                         std::shared_ptr<const ParticleSet> particles,
                                         const std::vector<std::filesystem::path>& purge);
    /// The file of a write: <timeName>/particles.vtu complete on disk (concurrent).
    void writeFile(const std::string& timeName, const ParticleSet& particles);
    /// Makes <timeName> the staging folder once `fill` has written (and synced) its files
    /// into it: the folder is synced and renamed into place; a time directory there before
    /// is renamed away first and removed after (a kill between the two renames leaves the
    /// time absent, never half of it; the hidden folders are tidied at the next start). On
    /// failure the staging folder is removed and the WriteError names `file` (the user knows
    /// the time directory, not the staging folder).
    void renameStagedIntoPlace(const std::string& timeName, const std::filesystem::path& file,
                               const std::function<void(const std::filesystem::path& stage)>& fill);
    /// This rank's piece of a parallel run's time, written and synced in its staging folder.
    void writePiece(const std::string& timeName, const ParticleSet& particles);
    /// The parallel run's time in flight completed on every rank (collective), or its error
    /// thrown on every rank.
    void completeStaged();
    /// The series and the purge of a write (one at a time, in order).
    void publish(const std::string& timeName, double time, const std::vector<std::filesystem::path>& purge,
                 const std::string& fileName);

    std::filesystem::path caseDir_;
    ParticleSeries series_; ///< touched only by the write whose turn it is
    std::vector<std::string> tidied_;
    bool pieces_ = false;          ///< a parallel run's writer: one piece a rank
    WriteRanks ranks_;             ///< with pieces_
    std::optional<Staged> staged_; ///< with pieces_: the time in flight
    OrderedBackgroundQueue queue_; ///< last: its jobs use the members above
};

} // namespace pcisph
