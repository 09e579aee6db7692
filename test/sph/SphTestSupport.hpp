// Shared helpers of the SPH tests: the backend under test (cpu, or cuda when compiled with
// PCISPH_TEST_CUDA; skipped with exit code 77 without a device) and particle-set builders.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include <boost/test/unit_test.hpp>

#include "core/particles/ParticleSet.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph::test {

/// Exit code that CTest reads as "skipped" (SKIP_RETURN_CODE).
constexpr int skipReturnCode = 77;

#ifdef PCISPH_TEST_CUDA
inline Backend backendUnderTest() { return Backend::cuda; }
#else
inline Backend backendUnderTest() { return Backend::cpu; }
#endif

/// Skips the whole test program when the CUDA backend is under test and no device exists.
struct RequireBackend
{
    RequireBackend()
    {
        std::string why;
        if (backendUnderTest() == Backend::cuda && !cudaBackendAvailable(&why)) {
            std::cout << "CUDA backend not available (" << why << "): skipped\n";
            std::exit(skipReturnCode);
        }
    }
};

/// Appends an nx x ny (x nz) lattice of spacing dp with its first particle at origin.
inline void addLattice(ParticleSet& ps, int dimension, double dp, int nx, int ny, int nz, Vec3 origin,
                       ParticleType type, Vec3 velocity = {})
{
    if (dimension == 2) nz = 1;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const Vec3 x = origin + Vec3{i * dp, j * dp, dimension == 3 ? k * dp : 0.0};
                ps.push_back(x, type == ParticleType::fluid ? velocity : Vec3{}, 0.f, 1000.f, type,
                             std::int64_t(ps.size()));
            }
}

/// A 2D tank: fluid of nx x ny particles with its lower-left particle at (dp, dp); walls of
/// `layers` boundary layers whose first layer lies on the wall surfaces x = 0,
/// x = (nx + 1) dp and y = 0; side walls reach `wallRows` above the floor.
inline ParticleSet tank2D(double dp, int nx, int ny, int layers = 3, int wallRows = -1)
{
    if (wallRows < 0) wallRows = ny + 4;
    ParticleSet ps;
    ps.dimension = 2;
    ps.dp = dp;
    addLattice(ps, 2, dp, nx, ny, 1, {dp, dp, 0}, ParticleType::fluid);
    // floor, full width including below the side walls
    addLattice(ps, 2, dp, nx + 2 * layers, layers, 1, {-(layers - 1) * dp, -(layers - 1) * dp, 0},
               ParticleType::boundary);
    // side walls above the floor
    addLattice(ps, 2, dp, layers, wallRows, 1, {-(layers - 1) * dp, dp, 0}, ParticleType::boundary);
    addLattice(ps, 2, dp, layers, wallRows, 1, {(nx + 1) * dp, dp, 0}, ParticleType::boundary);
    return ps;
}

/// A 3D tank with z up: fluid n x n x nz particles from (dp, dp, dp); walls of `layers`
/// layers with the first on x, y = 0 and (n + 1) dp and the floor z = 0, up to z = wallTop dp.
inline ParticleSet tank3D(double dp, int n, int nz, int layers, int wallTop)
{
    ParticleSet ps;
    ps.dimension = 3;
    ps.dp = dp;
    addLattice(ps, 3, dp, n, n, nz, {dp, dp, dp}, ParticleType::fluid);
    const int lo = -(layers - 1), hi = n + layers; // lattice indices of the wall region
    for (int k = lo; k <= wallTop; ++k)
        for (int j = lo; j <= hi; ++j)
            for (int i = lo; i <= hi; ++i) {
                const bool inside = i >= 1 && i <= n && j >= 1 && j <= n && k >= 1;
                if (inside) continue;
                ps.push_back({i * dp, j * dp, k * dp}, {}, 0.f, 1000.f, ParticleType::boundary,
                             std::int64_t(ps.size()));
            }
    return ps;
}

/// A 2D channel, periodic in x over `columns` dp: fluid of `rows` rows from y = dp, walls of
/// `layers` layers whose first lies at y = 0 and y = (rows + 1) dp; no gravity, a body force
/// F (m/s2) along x, laminar viscosity nu.
struct Channel2D
{
    SphSettings settings;
    ParticleSet particles;
    Channel2D(double dp, int columns, int rows, int layers, double nu, double F)
    {
        const double L = (rows + 1) * dp;
        settings.dimension = 2;
        settings.dp = dp;
        settings.nu = nu;
        settings.g = {0, 0, 0};
        settings.bodyForce = {F, 0, 0};
        settings.periodic = {true, false, false};
        settings.domainGiven = true;
        settings.domainMin = {0, -10 * dp, 0};
        settings.domainMax = {columns * dp, L + 10 * dp, 0};
        particles.dimension = 2;
        addLattice(particles, 2, dp, columns, rows, 1, {0.5 * dp, dp, 0}, ParticleType::fluid);
        addLattice(particles, 2, dp, columns, layers, 1, {0.5 * dp, -(layers - 1) * dp, 0}, ParticleType::boundary);
        addLattice(particles, 2, dp, columns, layers, 1, {0.5 * dp, L, 0}, ParticleType::boundary);
    }
};

/// Settings for tests: dimension, dp, laminar viscosity nu, gravity g.
inline SphSettings testSettings(int dimension, double dp, double nu = 1e-6, Vec3 g = {0, -9.81, 0})
{
    SphSettings s;
    s.dimension = dimension;
    s.dp = dp;
    s.nu = nu;
    s.g = g;
    return s;
}

/// sum of m v over fluid particles
inline Vec3 momentum(const ParticleSet& ps, double m)
{
    Vec3 P;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i)) P = P + m * ps.velocity(i);
    return P;
}

} // namespace pcisph::test
