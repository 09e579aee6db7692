// PointGrid: a uniform cell grid over a point cloud for fixed-radius queries in O(N)
// (hash of integer cell coordinates, so far-away or scattered points cost no memory).
// Points may be added between queries, as blockParticles and checkParticles do. The
// function objects bin a fixed set once per sample instead: sampling/ParticleGrid, a dense
// counting sort over the set's bounding box, is faster for that and grows its cells for a
// far outlier, which would make the queries here quadratic.
#pragma once

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/Vec3.hpp"

namespace pcisph {

class PointGrid
{
public:
    /// cellSize (m) must be at least the largest query radius.
    explicit PointGrid(double cellSize) : cell_(cellSize) {}

    /// Adds a point with the caller's index (non-finite points are ignored).
    void add(const Vec3& p, std::size_t index)
    {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
        cells_[key(cellOf(p.x), cellOf(p.y), cellOf(p.z))].push_back({p, index});
    }

    /// Calls f(index, distance) for every stored point within `radius` (m, <= cellSize) of
    /// p, the point itself included if stored.
    template <class F> void forEachWithin(const Vec3& p, double radius, F&& f) const
    {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
        const std::int64_t cx = cellOf(p.x), cy = cellOf(p.y), cz = cellOf(p.z);
        const double r2 = radius * radius;
        for (std::int64_t k = cz - 1; k <= cz + 1; ++k)
            for (std::int64_t j = cy - 1; j <= cy + 1; ++j)
                for (std::int64_t i = cx - 1; i <= cx + 1; ++i) {
                    const auto it = cells_.find(key(i, j, k));
                    if (it == cells_.end()) continue;
                    for (const auto& e : it->second) {
                        const Vec3 d = e.p - p;
                        const double d2 = dot(d, d);
                        if (d2 <= r2) f(e.index, std::sqrt(d2));
                    }
                }
    }

    /// Whether any stored point lies closer than `radius` (strictly) to p.
    bool anyCloserThan(const Vec3& p, double radius) const
    {
        bool found = false;
        forEachWithin(p, radius, [&](std::size_t, double d) { found = found || d < radius; });
        return found;
    }

private:
    struct Entry
    {
        Vec3 p;
        std::size_t index;
    };
    std::int64_t cellOf(double x) const
    {
        const double c = std::floor(x / cell_);
        // Clamp so that absurd coordinates still hash (they land in one far cell).
        return std::int64_t(std::fmax(-1e6, std::fmin(1e6, c)));
    }
    static std::int64_t key(std::int64_t i, std::int64_t j, std::int64_t k)
    {
        constexpr std::int64_t n = 2000003; // > 2 * 1e6 + 3: distinct keys for clamped cells
        return ((k + n / 2) * n + (j + n / 2)) * n + (i + n / 2);
    }
    double cell_;
    std::unordered_map<std::int64_t, std::vector<Entry>> cells_;
};

} // namespace pcisph
