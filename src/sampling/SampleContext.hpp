// SampleContext: what the function objects need to know of a run's physics (dimension,
// lattice spacing, kernel, rest density, particle mass, gravity), and the lattice mass.
#pragma once

#include <memory>
#include <string>

#include "core/Vec3.hpp"
#include "core/particles/ParticleRegions.hpp"

namespace pcisph {

struct SmoothingKernel; // the solver's kernel (sph/kernels/SmoothingKernel.hpp)

/// The particle mass (kg) for which an interior particle of a full square (2D) or cubic
/// (3D) lattice of spacing dp has density rho0: m = rho0 / sum_k W(|x_k|) over the lattice
/// nodes x_k within the support 2h, self included (doc/physics.md, section 2). The sum is
/// taken in double over the kernel's float W.
double latticeParticleMass(const SmoothingKernel& kernel, double dp, double rho0);

struct SampleContext
{
    int dimension = 3;                 ///< 2 or 3; in 2D sample points are taken at z = 0
    double dp = 0;                     ///< lattice spacing, m
    double h = 0;                      ///< smoothing length, m
    std::string kernel = "LiuQuartic"; ///< LiuQuartic | cubicSpline | WendlandC2
    double rho0 = 1000;                ///< rest density, kg/m3
    double particleMass = 0;           ///< kg; 0 means latticeParticleMass(kernel, dp, rho0)
    Vec3 g{0, -9.81, 0};               ///< gravity, m/s2 (its opposite is "up")
    /// The particles' blockParticlesDict regions (the forces function object's patches);
    /// none when the start time's file has no region array.
    std::shared_ptr<const ParticleRegions> regions;

    /// From the solver's settings (any type with dimension, dp, h(), kernel, rho0, g, e.g.
    /// SphSettings) and the mass the solver uses.
    template <class Settings> static SampleContext from(const Settings& s, double mass)
    {
        SampleContext c;
        c.dimension = s.dimension;
        c.dp = s.dp;
        c.h = s.h();
        c.kernel = kernelTypeName(s.kernel);
        c.rho0 = s.rho0;
        c.particleMass = mass;
        c.g = s.g;
        return c;
    }

    /// The kernel named by `kernel` (InputError for an unknown name).
    SmoothingKernel smoothingKernel() const;
    /// particleMass, or the lattice mass when it is 0, kg.
    double mass() const;
};

} // namespace pcisph
