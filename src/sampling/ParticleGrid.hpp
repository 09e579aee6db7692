// ParticleGrid: a host cell grid over the particles of one type, for finding the particles
// near sample points in O(N) build time and O(neighbours) per query.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/Vec3.hpp"
#include "core/particles/ParticleSet.hpp"

namespace pcisph {

class ParticleGrid
{
public:
    /// Bins the particles of `set` whose type is `type` into cubic cells of edge `cellSize`
    /// (m) over their bounding box (counting sort, O(N)). A few particles far away (a
    /// runaway splash) make the cells larger rather than the grid huge.
    ParticleGrid(const ParticleSet& set, ParticleType type, double cellSize);

    /// Indices (into the ParticleSet) of the binned particles.
    const std::vector<std::size_t>& members() const { return sorted_; }
    std::size_t size() const { return sorted_.size(); }
    double cellSize() const { return cell_; }

    /// Calls f(index, distance) for every binned particle within `radius` (m) of x.
    template <class F> void forEachWithin(Vec3 x, double radius, F&& f) const
    {
        if (sorted_.empty()) return;
        std::array<long, 3> lo, hi;
        for (int a = 0; a < 3; ++a) {
            lo[a] = long(std::floor((x[a] - radius - origin_[a]) / cell_));
            hi[a] = long(std::floor((x[a] + radius - origin_[a]) / cell_));
            if (lo[a] < 0) lo[a] = 0;
            if (hi[a] > dims_[a] - 1) hi[a] = dims_[a] - 1;
            if (lo[a] > hi[a]) return;
        }
        const double r2 = radius * radius;
        for (long k = lo[2]; k <= hi[2]; ++k)
            for (long j = lo[1]; j <= hi[1]; ++j)
                for (long i = lo[0]; i <= hi[0]; ++i) {
                    const std::size_t c = std::size_t((k * dims_[1] + j) * dims_[0] + i);
                    for (std::size_t s = cellStart_[c]; s < cellStart_[c + 1]; ++s) {
                        const std::size_t p = sorted_[s];
                        const Vec3 d{x.x - set_->x[p], x.y - set_->y[p], x.z - set_->z[p]};
                        const double dd = dot(d, d);
                        if (dd <= r2) f(p, std::sqrt(dd));
                    }
                }
    }

private:
    const ParticleSet* set_;
    double cell_;
    Vec3 origin_;
    std::array<long, 3> dims_{1, 1, 1};
    std::vector<std::size_t> cellStart_; ///< first sorted_ slot of each cell, plus the end
    std::vector<std::size_t> sorted_;    ///< particle indices ordered by cell
};

} // namespace pcisph
