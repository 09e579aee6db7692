// TimeWriter: the time directories and the particles.vtu.series of a run, written so that a
// kill at any moment (SIGKILL, a power cut after the data reached the disk) leaves only
// complete time directories and a series that lists only complete files.
#pragma once

#include <exception>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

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
    /// start is listed. Throws std::runtime_error naming the path when the series cannot be
    /// written.
    TimeWriter(const std::filesystem::path& caseDir, const std::string& startTimeName, double startTime);

    /// Writes <timeName>/particles.vtu and lists it in the series, then deletes the time
    /// directories of `purge` (purgeWrite), never `timeName` itself. A new time directory is
    /// written complete in a hidden staging folder, flushed to the disk and renamed into
    /// place; an existing one gets its file replaced by a rename. A purged time leaves the
    /// series before its folder goes. On failure (disk full, unwritable case) throws
    /// std::runtime_error naming the path that could not be written; the earlier times and
    /// the series stay as they were.
    void write(const std::string& timeName, double time, const ParticleSet& particles,
               const std::vector<std::filesystem::path>& purge = {});

    /// write() on a host thread of its own, so that the solver goes on meanwhile (encoding
    /// and flushing a million-particle file takes about a second). Waits first for the
    /// write before, and throws its error if it failed: a failed write stops the run at
    /// the next write or at finishWrites(), with what it wrote before intact.
    void writeInBackground(std::string timeName, double time, ParticleSet particles,
                           std::vector<std::filesystem::path> purge = {});
    /// Waits for the background write, if any; throws its error.
    void finishWrites();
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

private:
    std::filesystem::path caseDir_;
    ParticleSeries series_;
    std::vector<std::string> tidied_;
    std::thread background_;
    std::exception_ptr backgroundError_;
};

} // namespace pcisph
