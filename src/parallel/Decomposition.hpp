// Decomposition: the subdomains of a parallel run, one box a rank, found from where the
// fluid is. Levels of cuts along one axis each (DecomposeSettings' methods): a point's rank
// is found by walking the levels, its box is half-open ([lo, hi), the outer bounds
// infinite) so that every point has exactly one rank.
//
// The cuts are quantiles of the fluid's coordinates: found by bisection on counts reduced
// over the ranks, each cut then moved to the middle of the gap between the particles on
// either side (lattice columns share coordinates; a cut in the gap keeps them together).
// Building costs about 60 reductions of (cells x cuts) counts a level and a binary search
// of the rank's own sorted coordinates for each; no particle is gathered anywhere.
#pragma once

#include <vector>

#include "core/Box.hpp"
#include "core/Vec3.hpp"
#include "parallel/Communicator.hpp"
#include "parallel/DecomposeSettings.hpp"
#include "sph/neighbours/CellGrid.hpp"

namespace pcisph {

class Decomposition
{
public:
    /// One subdomain holding everything.
    Decomposition();

    /// The subdomains of `settings` from `points` (this rank's share of the fluid's
    /// positions, m), found by all ranks of `comm` together.
    static Decomposition build(const DecomposeSettings& settings, const std::vector<Vec3>& points, Communicator& comm);

    /// Moves every cut to the nearest face of the cells of `grid` and finds a point's rank
    /// from the grid's cell coordinates from then on (CellGrid::coord, in floats as the
    /// solver's): each cell lies in one subdomain, so the particles of a cell are all on
    /// one rank and keep the order a serial run gives them.
    void snapToCells(const CellGrid& grid);

    int size() const { return int(boxes_.size()); }
    /// The rank whose subdomain holds x.
    int rankOf(Vec3 x) const;
    /// The subdomain of a rank (infinite on its outer sides), m.
    const Box& box(int rank) const { return boxes_[std::size_t(rank)]; }
    /// The ranks other than `self` whose subdomain is closer to x than radius (m).
    void ranksNear(Vec3 x, double radius, int self, std::vector<int>& out) const;

private:
    struct Level
    {
        int axis = 0;
        int parts = 1;
        /// parts - 1 ascending cuts for each cell of the level before, m.
        std::vector<double> cuts;
        /// The same as cell faces along axis (snapToCells): a cut at face k sends cells >= k up.
        std::vector<int> cutCells;
    };

    int partOf(const Level& level, std::size_t cell, Vec3 x) const;

    void makeBoxes();

    std::vector<Level> levels_;
    std::vector<Box> boxes_; ///< by rank
    bool snapped_ = false;
    CellGrid grid_;
};

} // namespace pcisph
