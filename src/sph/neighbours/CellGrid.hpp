// CellGrid: the uniform grid of the neighbour search (paper §5.1-5.2): cells of the support
// 2h (or of 2h / reach), the paper's per-axis hash h_z d_x d_y + h_y d_x + h_x over a grid
// sized to the domain, periodic axes with the minimum-image convention; host and device.
#pragma once

#include <cmath>

#include "sph/HostDevice.hpp"
#include "sph/Real4.hpp"

namespace pcisph {

/// Cell index of the particles outside the domain: they sort after every real cell and are
/// dropped when the particle arrays are reordered.
constexpr unsigned removedCell = 0xffffffffu;
/// Cell index of the fluid particles inside a wall (inWallShare): dropped with them, and
/// sorted just before them.
constexpr unsigned inWallCell = removedCell - 1;

struct CellGrid
{
    int dimension = 3;
    float origin[3] = {0, 0, 0};  ///< domain minimum, m
    float extent[3] = {0, 0, 0};  ///< domain size (the period along periodic axes), m
    float invCell[3] = {1, 1, 1}; ///< 1 / cell size, 1/m (cell size >= 2h / reach)
    int cells[3] = {1, 1, 1};     ///< cells covering the domain along each axis
    int hashSize[3] = {1, 1, 1};  ///< d_a: the cells along axis a
    /// Cells the support spans: a particle's neighbours lie within `reach` cells of its own
    /// along each axis (1: the paper's cells of 2h).
    int reach = 1;
    bool periodic[3] = {false, false, false};
    float invPeriod[3] = {0, 0, 0}; ///< 1 / extent on periodic axes, 0 on the others, 1/m

    /// Number of hash entries d_x d_y d_z.
    PCISPH_HD unsigned long long totalCells() const
    {
        return (unsigned long long)hashSize[0] * hashSize[1] * hashSize[2];
    }

    /// Cell coordinate along axis a of a position inside the domain (clamped; NaN gives 0).
    PCISPH_HD int coord(float x, int a) const
    {
        float f = (x - origin[a]) * invCell[a];
        f = fminf(fmaxf(f, 0.f), float(cells[a] - 1)); // fmaxf(NaN, 0) is 0
        return int(f);
    }

    /// The paper's hash h = h_z d_x d_y + h_y d_x + h_x of cell coordinates in [0, d_a):
    /// the cells of a row along x are consecutive hashes.
    PCISPH_HD unsigned hash(int cx, int cy, int cz) const
    {
        return (unsigned(cz) * unsigned(hashSize[1]) + unsigned(cy)) * unsigned(hashSize[0]) + unsigned(cx);
    }

    /// A neighbour cell coordinate c + offset along axis a: wrapped on periodic axes, -1
    /// when it lies outside a non-periodic domain.
    PCISPH_HD int neighbourCoord(int c, int offset, int a) const
    {
        int n = c + offset;
        if (periodic[a]) return n < 0 ? n + cells[a] : (n >= cells[a] ? n - cells[a] : n);
        return (n < 0 || n >= cells[a]) ? -1 : n;
    }

    /// Whether a (finite) position lies outside the domain along a non-periodic axis.
    PCISPH_HD bool outside(Real4 x) const
    {
        const float c[3] = {x.x, x.y, x.z};
        for (int a = 0; a < dimension; ++a)
            if (!periodic[a] && (c[a] < origin[a] || c[a] > origin[a] + extent[a])) return true;
        return false;
    }

    /// Whether any axis is periodic.
    PCISPH_HD bool anyPeriodic() const { return periodic[0] || periodic[1] || periodic[2]; }

    /// x_i - x_j with the minimum-image convention on periodic axes.
    PCISPH_HD Real4 separation(Real4 xi, Real4 xj) const { return anyPeriodic() ? separation<true>(xi, xj) : xi - xj; }

    /// separation() for a neighbour loop that knows whether anyPeriodic() (withLoopTraits):
    /// without periodic axes it is a difference. With them, on the GPU without branches (on
    /// a non-periodic axis invPeriod is 0, so nothing is subtracted), as a branch in the
    /// loop would keep the next neighbours' loads from being issued early; on the CPU rintf
    /// is a library call (x86-64 without SSE4.1), so only periodic axes pay for it.
    template <bool Periodic> PCISPH_HD Real4 separation(Real4 xi, Real4 xj) const
    {
        if constexpr (!Periodic) return xi - xj;
        Real4 d = xi - xj;
#if defined(__CUDA_ARCH__)
        d.x -= extent[0] * rintf(d.x * invPeriod[0]);
        d.y -= extent[1] * rintf(d.y * invPeriod[1]);
        d.z -= extent[2] * rintf(d.z * invPeriod[2]);
#else
        if (periodic[0]) d.x -= extent[0] * rintf(d.x * invPeriod[0]);
        if (periodic[1]) d.y -= extent[1] * rintf(d.y * invPeriod[1]);
        if (periodic[2]) d.z -= extent[2] * rintf(d.z * invPeriod[2]);
#endif
        return d;
    }

    /// A position wrapped into the domain along periodic axes.
    PCISPH_HD Real4 wrap(Real4 x) const
    {
        float c[3] = {x.x, x.y, x.z};
        for (int a = 0; a < 3; ++a)
            if (periodic[a]) {
                c[a] -= extent[a] * floorf((c[a] - origin[a]) / extent[a]);
                if (c[a] >= origin[a] + extent[a]) c[a] = origin[a]; // round-off at the top
            }
        return Real4{c[0], c[1], c[2], x.w};
    }
};

} // namespace pcisph
