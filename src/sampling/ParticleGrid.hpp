// ParticleGrid: a host cell grid over the particles of one type, for finding the particles
// near sample points in O(N) build time and O(neighbours) per query. A dense counting sort
// over the bounding box, built once per sample; geometry/PointGrid (hashed cells, points
// added between queries) serves the generators, whose point sets grow as they query.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/Box.hpp"
#include "core/Vec3.hpp"
#include "core/particles/ParticleSet.hpp"

namespace pcisph {

class ParticleGrid
{
public:
    /// Bins the particles of `set` whose type is `type` into cubic cells of edge `cellSize`
    /// (m) over their bounding box (counting sort, O(N)). A few particles far away (a
    /// runaway splash) make the cells larger rather than the grid huge. With a `region`,
    /// only the particles in cells that touch one of its boxes are binned (a superset of
    /// the particles inside the boxes): sampling a few gauges of a large set then costs a
    /// pass over the positions, not a sort of them all.
    ParticleGrid(const ParticleSet& set, ParticleType type, double cellSize, const std::vector<Box>& region = {});

    /// Indices (into the ParticleSet) of the binned particles.
    const std::vector<std::size_t>& members() const { return sorted_; }
    std::size_t size() const { return sorted_.size(); }
    double cellSize() const { return cell_; }

    /// Calls f(index) for every binned particle in the cells that touch the box (a
    /// superset of those inside it; the caller tests positions).
    template <class F> void forEachInCellsOf(const Box& box, F&& f) const
    {
        if (sorted_.empty()) return;
        std::array<long, 3> lo, hi;
        if (!cellRange(box, lo, hi)) return;
        for (long k = lo[2]; k <= hi[2]; ++k)
            for (long j = lo[1]; j <= hi[1]; ++j)
                for (long i = lo[0]; i <= hi[0]; ++i) {
                    const std::size_t c = std::size_t((k * dims_[1] + j) * dims_[0] + i);
                    for (std::size_t s = cellStart_[c]; s < cellStart_[c + 1]; ++s) f(sorted_[s]);
                }
    }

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

    /// The connected bodies of the binned particles: two are linked when at most `link` (m)
    /// apart, and a body is everything linked to each other through a chain of links.
    /// Returns per member (members() order) a body label, the same for the whole body: the
    /// index into the set of one of its particles;
    /// empty when the cells are too large for this (edge above link / sqrt(3)): the caller
    /// then links particle by particle. Any two particles of such a cell are linked, so
    /// bodies grow cell by cell, and a pair of neighbouring cells is tested only until its
    /// first link: far fewer distances than testing every pair.
    std::vector<std::size_t> bodies(double link) const;

private:
    /// The cells touched by a box, clamped to the grid; false when none.
    bool cellRange(const Box& box, std::array<long, 3>& lo, std::array<long, 3>& hi) const;

    const ParticleSet* set_;
    double cell_;
    Vec3 origin_;
    std::array<long, 3> dims_{1, 1, 1};
    std::vector<std::size_t> cellStart_; ///< first sorted_ slot of each cell, plus the end
    std::vector<std::size_t> sorted_;    ///< particle indices ordered by cell
};

} // namespace pcisph
