// The phases of a step, in step order, with the names that phase timing, benchmark reports
// and device errors use. Host-only.
#pragma once

#include <array>
#include <cstddef>

namespace pcisph {

enum class Phase {
    hashAndSort,             ///< cell keys, sort, reorder of the particle arrays
    neighbourListAndDensity, ///< the neighbour list and rho_i in one pass
    compression,             ///< the largest compression at the start of the step
    nonPressureForces,       ///< viscosity, gravity, body force (and PCISPH's first x*, v*)
    pressureIterations,      ///< the pressure solve (PCISPH's prediction-correction loop)
    integration              ///< v and x, the step's largest speed and acceleration
};

constexpr std::size_t phaseCount = 6;

inline const char* phaseName(Phase phase)
{
    static constexpr std::array<const char*, phaseCount> names{"hash+sort",           "neighbour list and density",
                                                               "compression",         "non-pressure forces",
                                                               "pressure iterations", "integration"};
    return names[std::size_t(phase)];
}

} // namespace pcisph
