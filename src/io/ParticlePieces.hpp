// ParticlePieces: a time written by a parallel run, <time>/particles.pvtu (VTK's parallel
// XML unstructured grid, as ParaView opens it) naming one piece a rank,
// <time>/particles_<rank>.vtu, each a particles.vtu of its own (writeParticles). The readers
// take either layout: particleFileIn() finds a time's file, readParticleFile() reads a
// .vtu or all the pieces of a .pvtu as one set.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/particles/ParticleSet.hpp"

namespace pcisph {

/// The file names of a time directory: the serial file and the parallel one.
inline const char* const serialParticleFile = "particles.vtu";
inline const char* const parallelParticleFile = "particles.pvtu";

/// The name of piece `rank`'s file.
std::string pieceFileName(std::size_t rank);

/// Writes the piece of rank `rank` (particles_<rank>.vtu) into `dir`, through
/// writeParticles (complete or absent); errors name the file as in shownAsDir when given.
void writeParticlePiece(const std::filesystem::path& dir, std::size_t rank, const ParticleSet& particles,
                        const std::filesystem::path& shownAsDir = {});

/// Writes dir/particles.pvtu naming the pieces of ranks 0 to pieces - 1 (complete or
/// absent); errors name the file as in shownAsDir when given.
void writePieceIndex(const std::filesystem::path& dir, std::size_t pieces,
                     const std::filesystem::path& shownAsDir = {});

/// The particle file of a time directory: particles.pvtu where there is one, else
/// particles.vtu (which need not exist).
std::filesystem::path particleFileIn(const std::filesystem::path& timeDir);

/// Whether a time directory holds a particle file of either layout.
bool holdsParticleFile(const std::filesystem::path& timeDir);

/// Reads a particles.vtu (readParticles) or a particles.pvtu and every piece it names, in
/// its order, as one set. A .pvtu that names no piece, or a piece that is missing or
/// broken, is an InputError naming the file.
ParticleSet readParticleFile(const std::filesystem::path& file);

} // namespace pcisph
