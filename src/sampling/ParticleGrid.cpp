// ParticleGrid: counting sort of one particle type into cells.
#include "sampling/ParticleGrid.hpp"
#include "sampling/UnionFind.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pcisph {

bool ParticleGrid::cellRange(const Box& box, std::array<long, 3>& lo, std::array<long, 3>& hi) const
{
    for (int a = 0; a < 3; ++a) {
        // Infinite bounds clamp to the grid; floor of a huge quotient must not overflow.
        const double n = double(dims_[a]);
        const double l = std::clamp(std::floor((box.lo[a] - origin_[a]) / cell_), -1.0, n);
        const double h = std::clamp(std::floor((box.hi[a] - origin_[a]) / cell_), -1.0, n);
        lo[a] = std::max(0L, long(l));
        hi[a] = std::min(dims_[a] - 1, long(h));
        if (!(box.lo[a] <= box.hi[a]) || lo[a] > hi[a]) return false;
    }
    return true;
}

ParticleGrid::ParticleGrid(const ParticleSet& set, ParticleType type, double cellSize, const std::vector<Box>& region)
    : set_(&set), cell_(cellSize)
{
    if (!(cellSize > 0)) throw std::invalid_argument("ParticleGrid: cell size must be positive");
    const std::int32_t wanted = std::int32_t(type);
    std::size_t count = 0;
    Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    Vec3 hi = -lo;
    for (std::size_t i = 0; i < set.size(); ++i) {
        if (set.type[i] != wanted) continue;
        const Vec3 x = set.position(i);
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) continue;
        ++count;
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], x[a]);
            hi[a] = std::max(hi[a], x[a]);
        }
    }
    cellStart_.assign(2, 0);
    if (count == 0) return;
    origin_ = lo;

    // Keep the number of cells proportional to the particles: a lone particle far away
    // would otherwise ask for an enormous, nearly empty grid.
    const double maxCells = 8.0 * double(count) + 64.0;
    for (;;) {
        double cells = 1;
        for (int a = 0; a < 3; ++a) cells *= std::floor((hi[a] - lo[a]) / cell_) + 1;
        if (cells <= maxCells) break;
        cell_ *= 1.5;
    }
    for (int a = 0; a < 3; ++a) dims_[a] = long(std::floor((hi[a] - lo[a]) / cell_)) + 1;
    const std::size_t nCells = std::size_t(dims_[0] * dims_[1] * dims_[2]);

    // The cells a region wants.
    std::vector<char> wantedCell;
    if (!region.empty()) {
        wantedCell.assign(nCells, 0);
        for (const Box& b : region) {
            std::array<long, 3> cl, ch;
            if (!cellRange(b, cl, ch)) continue;
            for (long k = cl[2]; k <= ch[2]; ++k)
                for (long j = cl[1]; j <= ch[1]; ++j)
                    for (long i = cl[0]; i <= ch[0]; ++i)
                        wantedCell[std::size_t((k * dims_[1] + j) * dims_[0] + i)] = 1;
        }
    }

    std::vector<std::size_t> members;
    std::vector<std::size_t> cellOf;
    members.reserve(region.empty() ? count : 1024);
    cellOf.reserve(members.capacity());
    cellStart_.assign(nCells + 1, 0);
    for (std::size_t i = 0; i < set.size(); ++i) {
        if (set.type[i] != wanted) continue;
        const Vec3 x = set.position(i);
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) continue;
        long c[3];
        for (int a = 0; a < 3; ++a) c[a] = std::min(dims_[a] - 1, long(std::floor((x[a] - origin_[a]) / cell_)));
        const std::size_t cell = std::size_t((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
        if (!wantedCell.empty() && !wantedCell[cell]) continue;
        members.push_back(i);
        cellOf.push_back(cell);
        ++cellStart_[cell + 1];
    }
    for (std::size_t c = 0; c < nCells; ++c) cellStart_[c + 1] += cellStart_[c];
    sorted_.resize(members.size());
    std::vector<std::size_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (std::size_t m = 0; m < members.size(); ++m) sorted_[fill[cellOf[m]]++] = members[m];
}

std::vector<std::size_t> ParticleGrid::bodies(double link) const
{
    if (sorted_.empty()) return {};
    if (!(cell_ * std::sqrt(3.0) <= link)) return {};
    const std::size_t nCells = cellStart_.size() - 1;
    UnionFind cells(nCells);
    const long reach = long(std::ceil(link / cell_));
    const double link2 = link * link;
    auto linked = [&](std::size_t a, std::size_t b) {
        for (std::size_t s = cellStart_[a]; s < cellStart_[a + 1]; ++s) {
            const std::size_t p = sorted_[s];
            for (std::size_t t = cellStart_[b]; t < cellStart_[b + 1]; ++t) {
                const std::size_t q = sorted_[t];
                const Vec3 d{set_->x[p] - set_->x[q], set_->y[p] - set_->y[q], set_->z[p] - set_->z[q]};
                if (dot(d, d) <= link2) return true;
            }
        }
        return false;
    };
    for (long k = 0; k < dims_[2]; ++k)
        for (long j = 0; j < dims_[1]; ++j)
            for (long i = 0; i < dims_[0]; ++i) {
                const std::size_t a = std::size_t((k * dims_[1] + j) * dims_[0] + i);
                if (cellStart_[a] == cellStart_[a + 1]) continue;
                // The cells after this one within reach: each pair of cells once.
                for (long dk = 0; dk <= reach; ++dk)
                    for (long dj = (dk == 0 ? 0 : -reach); dj <= reach; ++dj)
                        for (long di = (dk == 0 && dj == 0 ? 1 : -reach); di <= reach; ++di) {
                            const long ii = i + di, jj = j + dj, kk = k + dk;
                            if (ii < 0 || jj < 0 || ii >= dims_[0] || jj >= dims_[1] || kk >= dims_[2]) continue;
                            const std::size_t b = std::size_t((kk * dims_[1] + jj) * dims_[0] + ii);
                            if (cellStart_[b] == cellStart_[b + 1]) continue;
                            if (cells.find(a) != cells.find(b) && linked(a, b)) cells.unite(a, b);
                        }
            }
    // A body is named by the first particle of its first cell.
    std::vector<std::size_t> label(sorted_.size());
    for (std::size_t c = 0; c < nCells; ++c)
        for (std::size_t s = cellStart_[c]; s < cellStart_[c + 1]; ++s) label[s] = sorted_[cellStart_[cells.find(c)]];
    return label;
}

} // namespace pcisph
