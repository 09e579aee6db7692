// Particle sets on the lattice of BlockParticles.hpp for the sampling tests: resting
// layers on a floor, with SPH densities summed as the solver sums them.
#pragma once

#include <cstdint>
#include <functional>

#include "core/particles/ParticleSet.hpp"
#include "sampling/ParticleGrid.hpp"
#include "sampling/SampleContext.hpp"
#include "sph/kernels/SmoothingKernel.hpp"

namespace pcisph::test {

inline SampleContext context(int dimension, double dp)
{
    SampleContext c;
    c.dimension = dimension;
    c.dp = dp;
    c.h = 1.15 * dp;
    c.g = dimension == 2 ? Vec3{0, -9.81, 0} : Vec3{0, 0, -9.81};
    return c;
}

/// rho_i = sum_j m W_ij over every particle (fluid and boundary), as the solver's density.
inline void sumDensities(ParticleSet& ps, const SampleContext& c)
{
    const SmoothingKernel k = c.smoothingKernel();
    const double m = c.mass();
    const ParticleGrid fluid(ps, ParticleType::fluid, k.support());
    const ParticleGrid wall(ps, ParticleType::boundary, k.support());
    for (std::size_t i = 0; i < ps.size(); ++i) {
        double rho = 0;
        auto add = [&](std::size_t, double r) { rho += m * k.W(float(r)); };
        fluid.forEachWithin(ps.position(i), k.support(), add);
        wall.forEachWithin(ps.position(i), k.support(), add);
        ps.rho[i] = float(rho);
    }
}

/// A layer of water of depth `depth` on a floor at "height" 0 (y in 2D, z in 3D), fluid
/// nodes at heights dp..depth over [0, width] (and [0, width] across in 3D), four floor
/// layers at 0, -dp, -2dp, -3dp reaching 4 dp beyond the fluid on each side. Fluid
/// pressure hydrostatic from the surface at depth (+ dp/2 is the cell top; the field does
/// not matter for most tests), velocity zero, densities summed.
inline ParticleSet restingLayer(const SampleContext& c, double width, double depth)
{
    ParticleSet ps;
    ps.dimension = c.dimension;
    ps.dp = c.dp;
    ps.h = c.h;
    const double dp = c.dp;
    const long nw = std::lround(width / dp), nd = std::lround(depth / dp);
    const long nAcross = c.dimension == 3 ? nw : 0;
    std::int64_t id = 0;
    auto put = [&](long i, long k, long j, ParticleType t) {
        const Vec3 x = c.dimension == 2 ? Vec3{i * dp, j * dp, 0} : Vec3{i * dp, k * dp, j * dp};
        const double p = t == ParticleType::fluid ? c.rho0 * 9.81 * (depth - j * dp) : 0.0;
        ps.push_back(x, {0, 0, 0}, float(p), float(c.rho0), t, id++);
    };
    for (long k = 0; k <= nAcross; ++k)
        for (long j = 1; j <= nd; ++j)
            for (long i = 0; i <= nw; ++i) put(i, k, j, ParticleType::fluid);
    const long kLo = c.dimension == 3 ? -4 : 0, kHi = c.dimension == 3 ? nAcross + 4 : 0;
    for (long k = kLo; k <= kHi; ++k)
        for (long j = -3; j <= 0; ++j)
            for (long i = -4; i <= nw + 4; ++i) put(i, k, j, ParticleType::boundary);
    sumDensities(ps, c);
    return ps;
}

/// A full lattice block of fluid [0, n dp]^D with a field set by f(x) (p) and rho = rho0.
inline ParticleSet fluidBlock(const SampleContext& c, long n, const std::function<double(Vec3)>& f)
{
    ParticleSet ps;
    ps.dimension = c.dimension;
    ps.dp = c.dp;
    ps.h = c.h;
    std::int64_t id = 0;
    const long nz = c.dimension == 3 ? n : 0;
    for (long k = 0; k <= nz; ++k)
        for (long j = 0; j <= n; ++j)
            for (long i = 0; i <= n; ++i) {
                const Vec3 x{i * c.dp, j * c.dp, k * c.dp};
                const double v = f(x);
                ps.push_back(x, {v, 2 * v, c.dimension == 3 ? -v : 0.0}, float(v), float(c.rho0), ParticleType::fluid,
                             id++);
            }
    return ps;
}

} // namespace pcisph::test
