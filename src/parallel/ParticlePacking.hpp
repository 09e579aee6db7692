// ParticlePacking: particles of a ParticleSet as bytes for a message to another rank and
// back: position, velocity, p, rho (floats), type (int32), id (int64), each particle's
// record after the other.
#pragma once

#include <cstddef>
#include <vector>

#include "core/particles/ParticleSet.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

/// Bytes of one particle's record.
constexpr std::size_t packedParticleBytes = 8 * sizeof(float) + sizeof(std::int32_t) + sizeof(std::int64_t);

/// The records of the particles `indices` of `ps`, in that order; with `key` (a value for
/// each particle of ps), each record carries its key too.
std::vector<char> packParticles(const ParticleSet& ps, const std::vector<std::size_t>& indices,
                                const std::vector<std::int64_t>* key = nullptr);

/// Appends the particles of `bytes` (records of packParticles) to `ps`, and their keys to
/// `key` when given (as when packed); a length that is not a whole number of records
/// throws std::runtime_error.
void unpackParticles(const std::vector<char>& bytes, ParticleSet& ps, std::vector<std::int64_t>* key = nullptr);

/// Bytes of one particle's position record: x, y, z (floats) and id.
constexpr std::size_t packedPositionBytes = 3 * sizeof(float) + sizeof(std::int64_t);

/// The positions and ids of the particles `indices` of `ps`, in that order.
std::vector<char> packPositions(const ParticleSet& ps, const std::vector<std::size_t>& indices);

/// Appends the particles of `bytes` (records of packPositions) to `ps`, of type `type`, at
/// rest, with p and rho 0; a length that is not a whole number of records throws
/// std::runtime_error.
void unpackPositions(const std::vector<char>& bytes, ParticleType type, ParticleSet& ps);

/// An empty set with the time, dp, h and dimension of `ps`.
ParticleSet emptyLike(const ParticleSet& ps);

/// The particles of `ps` whose id is not a halo copy's (haloIdOf).
ParticleSet ownedOf(const ParticleSet& ps);

/// The forces on the boundary particles with owned ids (>= 0; a halo copy sees only part of
/// its fluid) as bytes: id, position, pressure and viscous force (doubles) a particle.
std::vector<char> packBoundaryForces(const BoundaryForces& forces);

/// The forces on the boundary particles of `forces` with owned ids.
BoundaryForces ownedOf(const BoundaryForces& forces);

/// Appends the forces of `bytes` (packBoundaryForces) to `out`.
void unpackBoundaryForces(const std::vector<char>& bytes, BoundaryForces& out);

} // namespace pcisph
