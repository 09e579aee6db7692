// extrapolateWallPressure: the boundary particles' pressure of `boundary { pressure
// extrapolated; }` (Adami et al. 2012; doc/physics.md, eq. 26), for both pressure solvers,
// after the fluid's pressure of the iteration is known.
#pragma once

#include "sph/neighbours/CellGrid.hpp"
#include "sph/neighbours/NeighbourSearch.hpp"
#include "sph/particles/ParticleArrays.hpp"
#include "sph/physics/SphFunctors.hpp"

namespace pcisph {

/// p of every boundary particle with fluid neighbours, from the fluid's p and rho at the
/// current positions (ExtrapolateWallPressure).
template <class Backend>
void extrapolateWallPressure(ParticleArrays<Backend>& particles, NeighbourSearch<Backend>& neighbours,
                             const CellGrid& grid, const SphConstants& constants)
{
    Backend::forEachParticle(
        0, neighbours.activeBoundaryCount(),
        ExtrapolateWallPressure{particles.view(), neighbours.view(), grid, constants, neighbours.activeBoundary()});
}

} // namespace pcisph
