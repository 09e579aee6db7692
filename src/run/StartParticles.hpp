// The particles a run starts from: <startTime>/particles.vtu, checked against the case.
#pragma once

#include "core/particles/ParticleSet.hpp"
#include "core/time/TimeControl.hpp"

namespace pcisph {

/// Reads the start time's particles and checks them before the first step: dimension 2 or
/// 3, a positive spacing dp, some fluid, finite values, and the same lattice as the case's
/// system/blockParticlesDict when there is one. InputError naming the file otherwise.
ParticleSet readStartParticles(const TimeControl& runTime);

} // namespace pcisph
