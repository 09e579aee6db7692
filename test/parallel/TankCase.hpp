// TankCase: the parallel tests' case: a 2D water column thrown at 2 m/s against the far
// wall of a tank, so that its particles cross the cuts every few steps, on the CPU backend.
#pragma once

#include <cstdint>

#include "core/particles/ParticleSet.hpp"
#include "parallel/DecomposeSettings.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph::test {

inline constexpr double dp = 0.02; // m
inline constexpr double dt = 1e-3; // s
inline constexpr int steps = 24;

/// A 2D column of 30 x 20 fluid particles moving at 2 m/s towards the right wall of a tank
/// 2 m long (3 layers of walls: floor, left and right).
inline ParticleSet tank()
{
    ParticleSet ps;
    ps.dimension = 2;
    ps.dp = dp;
    ps.h = 1.15 * dp;
    std::int64_t id = 0;
    for (int i = 0; i < 30; ++i)
        for (int j = 0; j < 20; ++j)
            ps.push_back(Vec3{(i + 0.5) * dp, (j + 0.5) * dp, 0}, Vec3{2, 0, 0}, 0, 1000, ParticleType::fluid, id++);
    const int length = 100, height = 30;
    for (int layer = 1; layer <= 3; ++layer) {
        for (int i = -3; i < length + 3; ++i)
            ps.push_back(Vec3{(i + 0.5) * dp, (0.5 - layer) * dp, 0}, Vec3{}, 0, 1000, ParticleType::boundary, id++);
        for (int j = 0; j < height; ++j) {
            ps.push_back(Vec3{(0.5 - layer) * dp, (j + 0.5) * dp, 0}, Vec3{}, 0, 1000, ParticleType::boundary, id++);
            ps.push_back(Vec3{(length - 0.5 + layer) * dp, (j + 0.5) * dp, 0}, Vec3{}, 0, 1000, ParticleType::boundary,
                         id++);
        }
    }
    return ps;
}

inline SphSettings settings()
{
    SphSettings s;
    s.dimension = 2;
    s.dp = dp;
    s.domainGiven = true;
    s.domainMin = Vec3{-0.2, -0.2, -1};
    s.domainMax = Vec3{2.2, 1.0, 1};
    return s;
}

inline DecomposeSettings cuts(int ranks, bool balance)
{
    DecomposeSettings d;
    d.numberOfSubdomains = ranks;
    d.n = {ranks, 1, 1};
    d.balance = balance;
    d.maxImbalance = 0.01;
    d.balanceInterval = 4;
    return d;
}

} // namespace pcisph::test
