// ParticleGrid: counting sort of one particle type into cells.
#include "sampling/ParticleGrid.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace pcisph {

ParticleGrid::ParticleGrid(const ParticleSet& set, ParticleType type, double cellSize)
    : set_(&set), cell_(cellSize)
{
    if (!(cellSize > 0)) throw std::invalid_argument("ParticleGrid: cell size must be positive");
    const std::int32_t wanted = std::int32_t(type);
    std::vector<std::size_t> members;
    members.reserve(set.size());
    Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
    Vec3 hi = -lo;
    for (std::size_t i = 0; i < set.size(); ++i) {
        if (set.type[i] != wanted) continue;
        const Vec3 x = set.position(i);
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) continue;
        members.push_back(i);
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], x[a]);
            hi[a] = std::max(hi[a], x[a]);
        }
    }
    cellStart_.assign(2, 0);
    if (members.empty()) return;
    origin_ = lo;

    // Keep the number of cells proportional to the particles: a lone particle far away
    // would otherwise ask for an enormous, nearly empty grid.
    const double maxCells = 8.0 * double(members.size()) + 64.0;
    for (;;) {
        double cells = 1;
        for (int a = 0; a < 3; ++a) cells *= std::floor((hi[a] - lo[a]) / cell_) + 1;
        if (cells <= maxCells) break;
        cell_ *= 1.5;
    }
    for (int a = 0; a < 3; ++a) dims_[a] = long(std::floor((hi[a] - lo[a]) / cell_)) + 1;

    const std::size_t nCells = std::size_t(dims_[0] * dims_[1] * dims_[2]);
    std::vector<std::size_t> cellOf(members.size());
    cellStart_.assign(nCells + 1, 0);
    for (std::size_t m = 0; m < members.size(); ++m) {
        const Vec3 x = set.position(members[m]);
        long c[3];
        for (int a = 0; a < 3; ++a)
            c[a] = std::min(dims_[a] - 1, long(std::floor((x[a] - origin_[a]) / cell_)));
        cellOf[m] = std::size_t((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
        ++cellStart_[cellOf[m] + 1];
    }
    for (std::size_t c = 0; c < nCells; ++c) cellStart_[c + 1] += cellStart_[c];
    sorted_.resize(members.size());
    std::vector<std::size_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (std::size_t m = 0; m < members.size(); ++m) sorted_[fill[cellOf[m]]++] = members[m];
}

} // namespace pcisph
