// RunLog: what pcisphFoam prints as it sets up and after every step, in OpenFOAM's manner.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

#include "core/time/TimeControl.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

/// The set-up lines: backend (with `backendNote`, why CUDA is not used, when not empty),
/// solver, particles (`particlesRead` of the start file; those the solver dropped are
/// outside the domain) and the restart line when `restart` is not empty.
void logSetup(std::ostream& os, const ParticleSolver& solver, const SphSettings& settings, const TimeControl& runTime,
              std::size_t particlesRead, const std::string& backendNote, const std::string& restart);

/// The log of one step, as OpenFOAM's solvers print it: time and deltaT, the pressure
/// solution, particles and neighbours, the step's notes, execution and clock time.
void logStep(std::ostream& os, const TimeControl& runTime, const SphSettings& settings, const ParticleSolver& solver,
             const StepReport& report, const std::string& notes);

} // namespace pcisph
