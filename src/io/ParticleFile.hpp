// Particle files: <time>/particles.vtu (VTK XML UnstructuredGrid, one vertex per particle,
// appended binary, zlib) and the case's particles.vtu.series. The writer is
// ParticleWriter.cpp (through VTK), the reader VtuReader.cpp (our own, validating), the
// series ParticleSeries.cpp.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/particles/ParticleSet.hpp"

namespace pcisph {

/// Writes `particles` to `file` through a temporary name in the same folder and a rename
/// (AtomicFile), so that a reader never sees half a file. Creates the folder. Throws
/// WriteError (the path, the system's errno, VTK's words) when the disk is full or the
/// folder unwritable (nothing else touched; an earlier file of that name stays as it
/// was); the error names `shownAs` instead of `file` when given (the place a file written
/// in a staging folder is renamed to); std::logic_error when the arrays of
/// `particles` differ in length. TimeValue is particles.time: the caller sets it.
/// The data is deflated by zlib at level 1 in 4 MB blocks, spread over
/// `compressionThreads` threads (each block deflated in chunks of at least 256 kB; 0: half
/// the host's, 1 to 8).
void writeParticles(const std::filesystem::path& file, const ParticleSet& particles, int compressionThreads = 0,
                    const std::filesystem::path& shownAs = {});

/// Reads a particles.vtu; arrays U, p, rho, type, id and field data TimeValue, dp, h,
/// dimension. Our own reader, not VTK's: the whole file is validated before a value is kept,
/// and a missing, truncated, corrupted or malformed file, a missing array or one of the wrong
/// type, components or length, is an InputError naming the file, the array and what was
/// expected (never a crash, nor memory far beyond what the file's data can inflate to).
/// Accepts what VTK, ParaView and meshio write in this layout: ascii, inline base64 or
/// appended (raw or base64) arrays, UInt32/UInt64 block headers, no compression or zlib,
/// little-endian. Safe to call from several threads.
ParticleSet readParticles(const std::filesystem::path& file);

/// The case's particles.vtu.series: every written time, oldest first.
class ParticleSeries
{
public:
    struct Entry
    {
        std::string name; ///< relative to the case, e.g. "0.05/particles.vtu"
        double time;
    };

    /// Reads <caseDir>/particles.vtu.series; an absent file gives an empty series.
    static ParticleSeries read(const std::filesystem::path& caseDir);

    /// Adds or replaces the entry of a time (kept sorted by time); its file is
    /// <timeName>/<fileName> (particles.vtu, or a parallel run's particles.pvtu).
    void add(const std::string& timeName, double time, const std::string& fileName = "particles.vtu");
    /// Drops the entries after `time` (a restart from an earlier time).
    void dropAfter(double time);
    /// Drops the entry of a time directory that was removed (purgeWrite).
    void remove(const std::string& timeName);
    const std::vector<Entry>& entries() const { return entries_; }

    /// Writes <caseDir>/particles.vtu.series atomically (AtomicFile); WriteError naming the
    /// file when it cannot.
    void write(const std::filesystem::path& caseDir) const;

private:
    std::vector<Entry> entries_;
};

} // namespace pcisph
