// ParticleCheck: the checks of checkParticles on any particle set: counts, bounds, minimum
// distance and overlaps, neighbour-count histograms, NaNs, out-of-domain particles and the
// CFL time step estimate.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

#include "core/particles/ParticleSet.hpp"
#include "geometry/Shape.hpp"

namespace pcisph {

struct CheckOptions
{
    Vec3 g{0, 0, -9.81};          ///< gravity for the time step estimate, m/s2
    std::optional<Bounds> domain; ///< particles outside it are errors, when given
    std::size_t maxListed = 20;   ///< particles listed per kind of error
};

struct CheckReport
{
    std::size_t fluid = 0, boundary = 0, other = 0;
    Bounds bounds;          ///< of the finite positions, m
    double minDistance = 0; ///< smallest distance of two particles, m (< 0: none)
    std::pair<std::size_t, std::size_t> minPair{0, 0};
    double overlapDistance = 0;                                ///< pairs closer than this are overlaps, m
    std::size_t overlapCount = 0;                              ///< all overlapping pairs
    std::vector<std::pair<std::size_t, std::size_t>> overlaps; ///< the first maxListed (indices)
    std::size_t nonFiniteCount = 0, outOfDomainCount = 0;
    std::vector<std::size_t> nonFinite, outOfDomain; ///< the first maxListed (indices)
    /// Neighbours within 2h (self included) -> particles with that count.
    std::map<int, std::size_t> fluidNeighbours, boundaryNeighbours;
    double fluidHeight = 0; ///< fluid extent along g, m
    double dtEstimate = 0;  ///< 0.4 h / sqrt(2 |g| H), s (0: no fluid)
    bool dpValid = true;    ///< the file's dp and h are positive

    bool ok() const { return dpValid && overlapCount == 0 && nonFiniteCount == 0 && outOfDomainCount == 0; }
};

/// Checks a particle set; dp and h from its field data. Overlaps: pairs closer than
/// dp/2 (less 1e-3 dp for the float positions' round-off). O(N) through a cell grid.
CheckReport checkParticles(const ParticleSet& particles, const CheckOptions& options = {});

/// Prints the report as checkParticles does, listing the ids and positions of wrong
/// particles, and ends with "Particles OK." or "Failed N check(s)".
void printCheckReport(std::ostream& os, const ParticleSet& particles, const CheckReport& report);

} // namespace pcisph
