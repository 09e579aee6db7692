// Functors of the neighbour search (paper §5.1-5.2): cell hash of each particle, cell
// ranges over the sorted keys, and the neighbour list in the paper's layout.
#pragma once

#include "sph/physics/ParticleView.hpp"

namespace pcisph {

/// key_i = cell hash of x_i (removedCell for a particle outside the domain), index_i = i.
struct ComputeCellKey
{
    CellGrid grid;
    const Real4* x;
    unsigned* key;
    int* index;

    PCISPH_HD void operator()(int i) const
    {
        const Real4 xi = x[i];
        index[i] = i;
        if (isFinite(xi) && grid.outside(xi))
        {
            key[i] = removedCell;
            return;
        }
        key[i] = grid.hash(grid.coord(xi.x, 0), grid.coord(xi.y, 1), grid.coord(xi.z, 2));
    }
};

/// cellStart[c] / cellEnd[c] of each occupied cell from the sorted keys (cellStart must be
/// -1 beforehand).
struct FindCellRanges
{
    const unsigned* key;
    int* cellStart;
    int* cellEnd;
    int n;

    PCISPH_HD void operator()(int i) const
    {
        const unsigned k = key[i];
        if (k == removedCell) return;
        if (i == 0 || key[i - 1] != k) cellStart[k] = i;
        if (i == n - 1 || key[i + 1] != k) cellEnd[k] = i + 1;
    }
};

/// The neighbours j != i with |x_ij| < 2h, in the 3^D cells around particle i. Boundary
/// particles skip boundary neighbours (their base density covers them) unless
/// allBoundaryNeighbours is set (for the base density itself). A list that would overflow
/// keeps counting: slot 0 then holds the true count, larger than width - 1, and the caller
/// regrows the list.
struct BuildNeighbourList
{
    CellGrid grid;
    const Real4* x;
    const int* type;
    const int* cellStart;
    const int* cellEnd;
    NeighbourView nb;
    float support2;
    bool allBoundaryNeighbours;

    PCISPH_HD void operator()(int i) const
    {
        const Real4* __restrict__ xs = x;
        const int* __restrict__ ts = type;
        int* __restrict__ list = nb.list;
        const Real4 xi = xs[i];
        const bool skipBoundary = ts[i] != fluidType && !allBoundaryNeighbours;
        const int c[3] = {grid.coord(xi.x, 0), grid.coord(xi.y, 1), grid.coord(xi.z, 2)};
        const int zRange = grid.dimension == 3 ? 1 : 0;
        const int capacity = nb.width - 1;
        int count = 0;
        for (int oz = -zRange; oz <= zRange; ++oz)
        {
            const int cz = grid.dimension == 3 ? grid.neighbourCoord(c[2], oz, 2) : 0;
            if (cz < 0) continue;
            for (int oy = -1; oy <= 1; ++oy)
            {
                const int cy = grid.neighbourCoord(c[1], oy, 1);
                if (cy < 0) continue;
                for (int ox = -1; ox <= 1; ++ox)
                {
                    const int cx = grid.neighbourCoord(c[0], ox, 0);
                    if (cx < 0) continue;
                    const unsigned cell = grid.hash(cx, cy, cz);
                    const int start = cellStart[cell];
                    if (start < 0) continue;
                    const int end = cellEnd[cell];
                    for (int j = start; j < end; ++j)
                    {
                        if (j == i || (skipBoundary && ts[j] != fluidType)) continue;
                        const Real4 d = grid.separation(xi, xs[j]);
                        if (dot(d, d) < support2)
                        {
                            ++count;
                            if (count <= capacity) list[count * nb.n + i] = j;
                        }
                    }
                }
            }
        }
        list[i] = count;
    }
};

/// Neighbour statistics: sum and maximum of the fluid counts (self included), and the
/// largest count of any particle (for the overflow check).
struct NeighbourStats
{
    long long sumFluid = 0;
    int maxFluid = 0;
    int maxAll = 0;
};

struct NeighbourStatsOf
{
    const int* list;
    const int* type;

    PCISPH_HD NeighbourStats operator()(int i) const
    {
        const int c = list[i];
        NeighbourStats s;
        s.maxAll = c;
        if (type[i] == fluidType)
        {
            s.sumFluid = c + 1;
            s.maxFluid = c + 1;
        }
        return s;
    }
};

struct CombineNeighbourStats
{
    PCISPH_HD NeighbourStats operator()(const NeighbourStats& a, const NeighbourStats& b) const
    {
        NeighbourStats s;
        s.sumFluid = a.sumFluid + b.sumFluid;
        s.maxFluid = a.maxFluid > b.maxFluid ? a.maxFluid : b.maxFluid;
        s.maxAll = a.maxAll > b.maxAll ? a.maxAll : b.maxAll;
        return s;
    }
};

} // namespace pcisph
