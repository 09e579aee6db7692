// Decomposition: cuts at quantiles of the fluid's coordinates, found by all ranks together.
#include "parallel/Decomposition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace pcisph {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

/// The cuts of one level: `parts` - 1 quantiles along `axis` within each of `cells` groups
/// of points (cellOf[i] the group of point i), as ascending cuts for each cell.
std::vector<double> quantileCuts(const std::vector<Vec3>& points, const std::vector<int>& cellOf, int cells, int axis,
                                 int parts, Communicator& comm)
{
    const std::size_t cutsPerCell = std::size_t(parts - 1);
    const std::size_t nCuts = std::size_t(cells) * cutsPerCell;
    // The rank's coordinates by cell, sorted: a count below a value is a binary search.
    std::vector<std::vector<double>> sorted(static_cast<std::size_t>(cells));
    for (std::size_t i = 0; i < points.size(); ++i) sorted[std::size_t(cellOf[i])].push_back(points[i][axis]);
    for (auto& s : sorted) std::sort(s.begin(), s.end());

    std::vector<std::int64_t> total(static_cast<std::size_t>(cells));
    for (int c = 0; c < cells; ++c) total[std::size_t(c)] = std::int64_t(sorted[std::size_t(c)].size());
    comm.sum(total);
    std::vector<double> range{infinity, -infinity}; // min as -(-min), max
    for (const Vec3& x : points) {
        range[0] = std::min(range[0], x[axis]);
        range[1] = std::max(range[1], x[axis]);
    }
    range[0] = -range[0];
    comm.max(range);
    const double lo = -range[0], hi = range[1];

    std::vector<double> cuts(nCuts);
    if (!(lo <= hi)) { // no point anywhere: equal parts of nothing
        std::fill(cuts.begin(), cuts.end(), 0.0);
        return cuts;
    }
    // Bisection for every cut at once: count(x < b) reaches the target, count(x < a) does not.
    std::vector<double> a(nCuts, lo), b(nCuts, hi + (hi - lo) * 1e-6 + 1e-12);
    std::vector<double> target(nCuts);
    for (int c = 0; c < cells; ++c)
        for (std::size_t k = 0; k < cutsPerCell; ++k)
            target[std::size_t(c) * cutsPerCell + k] = double(total[std::size_t(c)]) * double(k + 1) / parts;
    std::vector<std::int64_t> below(nCuts);
    for (int iteration = 0; iteration < 60; ++iteration) {
        for (std::size_t j = 0; j < nCuts; ++j) {
            const auto& s = sorted[j / cutsPerCell];
            const double mid = 0.5 * (a[j] + b[j]);
            below[j] = std::lower_bound(s.begin(), s.end(), mid) - s.begin();
        }
        comm.sum(below);
        for (std::size_t j = 0; j < nCuts; ++j) {
            const double mid = 0.5 * (a[j] + b[j]);
            (double(below[j]) >= target[j] ? b[j] : a[j]) = mid;
        }
    }
    // The cut in the middle of the gap: the largest coordinate below b and the smallest at
    // or above it, over all ranks.
    std::vector<double> gap(2 * nCuts, -infinity); // -(smallest above), largest below
    for (std::size_t j = 0; j < nCuts; ++j) {
        const auto& s = sorted[j / cutsPerCell];
        const auto at = std::lower_bound(s.begin(), s.end(), b[j]);
        if (at != s.end()) gap[2 * j] = -*at;
        if (at != s.begin()) gap[2 * j + 1] = *(at - 1);
    }
    comm.max(gap);
    for (int c = 0; c < cells; ++c) {
        for (std::size_t k = 0; k < cutsPerCell; ++k) {
            const std::size_t j = std::size_t(c) * cutsPerCell + k;
            const double above = -gap[2 * j], under = gap[2 * j + 1];
            if (total[std::size_t(c)] == 0) cuts[j] = lo + (hi - lo) * double(k + 1) / parts;
            else if (std::isfinite(above) && std::isfinite(under)) cuts[j] = 0.5 * (above + under);
            else cuts[j] = b[j];
        }
        // Ascending within a cell even where quantiles coincide.
        auto first = cuts.begin() + std::ptrdiff_t(std::size_t(c) * cutsPerCell);
        std::sort(first, first + std::ptrdiff_t(cutsPerCell));
    }
    return cuts;
}

int cutPartOf(const std::vector<double>& cuts, std::size_t cell, int parts, double x)
{
    const auto first = cuts.begin() + std::ptrdiff_t(cell * std::size_t(parts - 1));
    return int(std::upper_bound(first, first + (parts - 1), x) - first);
}

} // namespace

Decomposition::Decomposition() { makeBoxes(); }

Decomposition Decomposition::build(const DecomposeSettings& settings, const std::vector<Vec3>& points,
                                   Communicator& comm)
{
    Decomposition d;
    const std::array<int, 3> order = settings.method == DecompositionMethod::hierarchical ? settings.order
                                                                                          : std::array<int, 3>{0, 1, 2};
    std::vector<int> cellOf(points.size(), 0);
    int cells = 1;
    for (int axis : order) {
        const int parts = settings.n[std::size_t(axis)];
        if (parts == 1) continue;
        Level level;
        level.axis = axis;
        level.parts = parts;
        if (settings.method == DecompositionMethod::hierarchical) {
            level.cuts = quantileCuts(points, cellOf, cells, axis, parts, comm);
        } else {
            // simple: one set of cuts over all the points, the same for every cell.
            const std::vector<double> shared = quantileCuts(points, std::vector<int>(points.size(), 0), 1, axis, parts,
                                                            comm);
            for (int c = 0; c < cells; ++c) level.cuts.insert(level.cuts.end(), shared.begin(), shared.end());
        }
        for (std::size_t i = 0; i < points.size(); ++i)
            cellOf[i] = cellOf[i] * parts + cutPartOf(level.cuts, std::size_t(cellOf[i]), parts, points[i][axis]);
        cells *= parts;
        d.levels_.push_back(std::move(level));
    }
    d.makeBoxes();
    return d;
}

int Decomposition::partOf(const Level& l, std::size_t cell, Vec3 x) const
{
    if (!snapped_) return cutPartOf(l.cuts, cell, l.parts, x[l.axis]);
    const int c = grid_.coord(float(x[l.axis]), l.axis);
    const auto first = l.cutCells.begin() + std::ptrdiff_t(cell * std::size_t(l.parts - 1));
    return int(std::upper_bound(first, first + (l.parts - 1), c) - first);
}

int Decomposition::rankOf(Vec3 x) const
{
    std::size_t cell = 0;
    for (const Level& l : levels_) cell = cell * std::size_t(l.parts) + std::size_t(partOf(l, cell, x));
    return int(cell);
}

void Decomposition::snapToCells(const CellGrid& grid)
{
    grid_ = grid;
    snapped_ = true;
    for (Level& l : levels_) {
        const int a = l.axis;
        const double origin = grid.origin[a], cellSize = 1.0 / double(grid.invCell[a]);
        l.cutCells.resize(l.cuts.size());
        for (std::size_t k = 0; k < l.cuts.size(); ++k) {
            const long face = std::lround((l.cuts[k] - origin) / cellSize);
            l.cutCells[k] = int(std::clamp(face, 0L, long(grid.cells[a])));
        }
        for (std::size_t first = 0; first < l.cuts.size(); first += std::size_t(l.parts - 1))
            std::sort(l.cutCells.begin() + std::ptrdiff_t(first),
                      l.cutCells.begin() + std::ptrdiff_t(first + std::size_t(l.parts - 1)));
        for (std::size_t k = 0; k < l.cuts.size(); ++k) l.cuts[k] = origin + l.cutCells[k] * cellSize;
    }
    makeBoxes();
}

void Decomposition::ranksNear(Vec3 x, double radius, int self, std::vector<int>& out) const
{
    out.clear();
    const double r2 = radius * radius;
    for (int r = 0; r < size(); ++r) {
        if (r == self) continue;
        const Box& b = boxes_[std::size_t(r)];
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
            const double d = std::max({b.lo[a] - x[a], 0.0, x[a] - b.hi[a]});
            d2 += d * d;
        }
        if (d2 < r2) out.push_back(r);
    }
}

void Decomposition::makeBoxes()
{
    std::vector<Box> boxes{Box{Vec3{-infinity, -infinity, -infinity}, Vec3{infinity, infinity, infinity}}};
    for (const Level& l : levels_) {
        std::vector<Box> next;
        next.reserve(boxes.size() * std::size_t(l.parts));
        for (std::size_t cell = 0; cell < boxes.size(); ++cell) {
            for (int k = 0; k < l.parts; ++k) {
                Box b = boxes[cell];
                const std::size_t first = cell * std::size_t(l.parts - 1);
                if (k > 0) b.lo[l.axis] = l.cuts[first + std::size_t(k - 1)];
                if (k < l.parts - 1) b.hi[l.axis] = l.cuts[first + std::size_t(k)];
                next.push_back(b);
            }
        }
        boxes = std::move(next);
    }
    boxes_ = std::move(boxes);
}

} // namespace pcisph
