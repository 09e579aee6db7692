// RestartSetup: what a restarted run must take from the run's first time rather than from
// its start time, so that it goes on as the uninterrupted run would: the domain (default:
// the bounding box of the first particles grown by domainMargin support radii) and the
// WCSPH speed of sound (default: 10 sqrt(2 g H) of the first water column).
#pragma once

#include <filesystem>
#include <string>

#include "sph/ParticleSolver.hpp"

namespace pcisph {

/// When `startTimeName` is not the case's first time directory holding particles, and the
/// settings leave the domain or the speed of sound to the particles, fixes them in
/// `settings` from <first time>/particles.vtu. Returns a line for the log ("" when nothing
/// was taken). A first time of another spacing or dimension is not used (returns why).
std::string keepFirstTimeSetup(SphSettings& settings, const std::filesystem::path& caseDir,
                               const std::string& startTimeName);

} // namespace pcisph
