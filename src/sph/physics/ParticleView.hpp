// ParticleView / NeighbourView / SphConstants: raw pointers into the backend's particle
// arrays and the constants of a step, captured by value by the per-particle functors.
#pragma once

#include <cstdint>

#include "sph/Real4.hpp"
#include "sph/kernels/SmoothingKernel.hpp"
#include "sph/neighbours/CellGrid.hpp"

namespace pcisph {

/// Particle type codes on the device (ParticleType of the host set).
constexpr int fluidType = 0;
constexpr int boundaryType = 1;

/// The viscosity models of system/sphSchemes.
enum class ViscosityModel : int
{
    none = 0,
    laminar = 1,   ///< Morris et al. (1997)
    artificial = 2 ///< Monaghan (1992)
};

/// Structure-of-arrays particle state (float32), all of length n.
struct ParticleView
{
    int n = 0;
    Real4* x = nullptr;        ///< position, m
    Real4* v = nullptr;        ///< velocity, m/s
    Real4* xPred = nullptr;    ///< predicted position x*, m
    Real4* aOther = nullptr;   ///< non-pressure acceleration (viscosity, gravity, body force), m/s2
    Real4* aPressure = nullptr;///< pressure acceleration F^p / m, m/s2
    float* rho = nullptr;      ///< density at the start of the step, kg/m3
    float* rhoPred = nullptr;  ///< predicted density rho* (PCISPH), kg/m3
    float* p = nullptr;        ///< pressure, Pa
    float* rhoBase = nullptr;  ///< boundary particles: density of the boundary-only neighbourhood
    float* err = nullptr;      ///< per-particle density error measure, fraction of rho0
    int* type = nullptr;       ///< fluidType | boundaryType
};

/// The neighbour list in the paper's layout: entry k (1-based) of particle i at k*n + i,
/// the count at slot 0 (i). width = max_n, counting slot 0.
struct NeighbourView
{
    int n = 0;
    int width = 0;
    int* list = nullptr;
};

/// Constants of the physics, single precision.
struct SphConstants
{
    SmoothingKernel kernel;
    float m = 0;          ///< particle mass, kg
    float rho0 = 1000;    ///< kg/m3
    float nu = 0;         ///< m2/s
    float support2 = 0;   ///< (2h)^2, m2
    float eta2 = 0;       ///< 0.01 h^2, m2: keeps 1/r^2 finite in the viscous terms
    float W0 = 0;         ///< W(0), 1/m^D
    Real4 bodyAcc{0, 0, 0, 0}; ///< g + body force, m/s2
    ViscosityModel viscosity = ViscosityModel::laminar;
    float alpha = 0;      ///< Monaghan alpha
    float c0 = 0;         ///< numerical speed of sound, m/s
};

} // namespace pcisph
