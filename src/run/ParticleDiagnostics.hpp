// ParticleDiagnostics: which particles are behind a numerical failure (non-finite values,
// the largest density errors, the most crowded neighbourhoods, those that left the domain),
// by id and position, for the solver's log and error messages. Host only; O(N) per call,
// called only when something went wrong.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Vec3.hpp"
#include "core/particles/ParticleSet.hpp"

namespace pcisph {

/// One particle named in a diagnosis.
struct ParticleNote
{
    std::int64_t id = -1;
    Vec3 position;    ///< m
    Vec3 velocity;    ///< m/s
    std::string what; ///< e.g. "velocity is not finite", "density error 340%", "61 neighbours"
};

/// The first maxCount particles with a non-finite position, velocity, density or pressure.
std::vector<ParticleNote> nonFiniteParticles(const ParticleSet&, std::size_t maxCount);

/// The maxCount fluid particles with the largest density error, largest first: |rho - rho0|
/// / rho0 where p > 0, the compression alone where p is clamped at zero (as the solver).
std::vector<ParticleNote> largestDensityErrors(const ParticleSet&, double rho0, std::size_t maxCount);

/// The maxCount particles with the most neighbours closer than `radius` (m), most first
/// (a cell list on the host; non-finite positions are skipped).
std::vector<ParticleNote> mostCrowded(const ParticleSet&, double radius, std::size_t maxCount);

/// The particles of `before` whose id is missing from `after`, with their state in `before`.
std::vector<ParticleNote> missingParticles(const ParticleSet& before, const ParticleSet& after);

/// A fraction as a percentage with 3 significant digits: 0.0123 -> "1.23%".
std::string percent(double fraction);

/// "id 12 at (x y z), U (u v w) m/s: what" lines, each indented, at most maxLines of them
/// (then "... and N more").
std::string describe(const std::vector<ParticleNote>&, std::size_t maxLines = 10);

} // namespace pcisph
