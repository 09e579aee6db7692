// ParticleCheck: the checks of checkParticles through a cell grid of cell size 2h.
#include "geometry/ParticleCheck.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>

#include "geometry/PointGrid.hpp"

namespace pcisph {

namespace {
bool finite(const ParticleSet& ps, std::size_t i)
{
    return std::isfinite(ps.x[i]) && std::isfinite(ps.y[i]) && std::isfinite(ps.z[i]) && std::isfinite(ps.ux[i]) &&
           std::isfinite(ps.uy[i]) && std::isfinite(ps.uz[i]) && std::isfinite(ps.p[i]) && std::isfinite(ps.rho[i]);
}
} // namespace

CheckReport checkParticles(const ParticleSet& ps, const CheckOptions& opt)
{
    CheckReport r;
    const std::size_t n = ps.size();
    r.dpValid = ps.dp > 0 && ps.h > 0;
    r.minDistance = -1;
    const double big = std::numeric_limits<double>::max();
    r.bounds = {{big, big, big}, {-big, -big, -big}};
    const double gMag = norm(opt.g);
    const Vec3 down = gMag > 0 ? opt.g / gMag : Vec3{};
    double lowest = big, highest = -big;

    std::vector<bool> good(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (ps.type[i] == std::int32_t(ParticleType::fluid)) ++r.fluid;
        else if (ps.type[i] == std::int32_t(ParticleType::boundary)) ++r.boundary;
        else ++r.other;
        good[i] = finite(ps, i);
        if (!good[i]) {
            if (r.nonFinite.size() < opt.maxListed) r.nonFinite.push_back(i);
            ++r.nonFiniteCount;
            continue;
        }
        const Vec3 p = ps.position(i);
        for (int a = 0; a < 3; ++a) {
            r.bounds.min[a] = std::min(r.bounds.min[a], p[a]);
            r.bounds.max[a] = std::max(r.bounds.max[a], p[a]);
        }
        if (opt.domain) {
            const double tol = 1e-3 * ps.dp;
            bool out = false;
            for (int a = 0; a < ps.dimension; ++a)
                out = out || p[a] < opt.domain->min[a] - tol || p[a] > opt.domain->max[a] + tol;
            if (out) {
                if (r.outOfDomain.size() < opt.maxListed) r.outOfDomain.push_back(i);
                ++r.outOfDomainCount;
            }
        }
        if (ps.isFluid(i)) {
            const double depth = dot(p, down);
            lowest = std::min(lowest, depth);
            highest = std::max(highest, depth);
        }
    }
    if (r.fluid > 0 && highest >= lowest) r.fluidHeight = highest - lowest;
    if (!r.dpValid || n == 0) return r;

    const double support = 2 * ps.h;
    const double cell = std::max(support, ps.dp);
    r.overlapDistance = 0.5 * ps.dp - 1e-3 * ps.dp;
    PointGrid grid(cell);
    for (std::size_t i = 0; i < n; ++i)
        if (good[i]) grid.add(ps.position(i), i);
    double minD = big;
    for (std::size_t i = 0; i < n; ++i) {
        if (!good[i]) continue;
        int count = 0;
        grid.forEachWithin(ps.position(i), cell, [&](std::size_t j, double d) {
            if (d < support) ++count;
            if (j <= i) return; // each pair once
            if (d < minD) minD = d, r.minPair = {i, j};
            if (d < r.overlapDistance) {
                if (r.overlaps.size() < opt.maxListed) r.overlaps.push_back({i, j});
                ++r.overlapCount;
            }
        });
        if (ps.isFluid(i)) ++r.fluidNeighbours[count];
        else ++r.boundaryNeighbours[count];
    }
    if (minD < big) r.minDistance = minD;
    if (r.fluidHeight > 0 && gMag > 0) r.dtEstimate = 0.4 * ps.h / std::sqrt(2 * gMag * r.fluidHeight);
    return r;
}

namespace {
void printParticle(std::ostream& os, const ParticleSet& ps, std::size_t i)
{
    os << "id " << ps.id[i] << " (" << ps.x[i] << ' ' << ps.y[i] << ' ' << ps.z[i] << ")";
}

void printHistogram(std::ostream& os, const char* what, const std::map<int, std::size_t>& h)
{
    os << "Neighbours within 2h (self included), " << what << " particles:\n";
    if (h.empty()) {
        os << "    none\n";
        return;
    }
    std::size_t maxCount = 0, total = 0;
    double sum = 0;
    for (const auto& [k, c] : h) maxCount = std::max(maxCount, c), total += c, sum += double(k) * double(c);
    os << "    min " << h.begin()->first << ", mean " << sum / double(total) << ", max " << h.rbegin()->first << "\n";
    for (const auto& [k, c] : h) {
        const int bar = int(std::lround(40.0 * double(c) / double(maxCount)));
        os << "    " << std::setw(4) << k << " " << std::setw(10) << c << " " << std::string(std::max(bar, 1), '#')
           << "\n";
    }
}
} // namespace

void printCheckReport(std::ostream& os, const ParticleSet& ps, const CheckReport& r)
{
    int failed = 0;
    os << "Particles: " << ps.size() << " (fluid " << r.fluid << ", boundary " << r.boundary;
    if (r.other) os << ", other types " << r.other;
    os << ")\n";
    os << "dp " << ps.dp << " m, h " << ps.h << " m, dimension " << ps.dimension << ", time " << ps.time << " s\n";
    if (!r.dpValid) {
        os << "***Error: dp and h in the file's field data must be positive\n";
        ++failed;
    }
    if (ps.size() > r.nonFiniteCount) os << "Bounding box " << r.bounds.min << " " << r.bounds.max << "\n";
    if (r.minDistance >= 0) {
        os << "Minimum particle distance " << r.minDistance << " m (" << r.minDistance / ps.dp << " dp) between ";
        printParticle(os, ps, r.minPair.first);
        os << " and ";
        printParticle(os, ps, r.minPair.second);
        os << "\n";
    }
    if (r.overlapCount) {
        ++failed;
        os << "***Error: " << r.overlapCount << " particle pairs closer than dp/2 = " << 0.5 * ps.dp << " m:\n";
        for (const auto& [i, j] : r.overlaps) {
            os << "    ";
            printParticle(os, ps, i);
            os << " and ";
            printParticle(os, ps, j);
            os << ": " << norm(ps.position(i) - ps.position(j)) << " m\n";
        }
    }
    if (r.nonFiniteCount) {
        ++failed;
        os << "***Error: " << r.nonFiniteCount << " particles with NaN or infinite values:\n";
        for (auto i : r.nonFinite) {
            os << "    ";
            printParticle(os, ps, i);
            os << " U (" << ps.ux[i] << ' ' << ps.uy[i] << ' ' << ps.uz[i] << ") p " << ps.p[i] << " rho " << ps.rho[i]
               << "\n";
        }
    }
    if (r.outOfDomainCount) {
        ++failed;
        os << "***Error: " << r.outOfDomainCount << " particles outside the domain:\n";
        for (auto i : r.outOfDomain) {
            os << "    ";
            printParticle(os, ps, i);
            os << "\n";
        }
    }
    printHistogram(os, "fluid", r.fluidNeighbours);
    printHistogram(os, "boundary", r.boundaryNeighbours);
    if (r.dtEstimate > 0)
        os << "Fluid height along g H = " << r.fluidHeight << " m; CFL time step estimate "
           << "0.4 h / sqrt(2 |g| H) = " << r.dtEstimate << " s\n";
    else os << "CFL time step estimate: no fluid height along g\n";
    if (failed) os << "\nFailed " << failed << " check(s)\n";
    else os << "\nParticles OK.\n";
}

} // namespace pcisph
