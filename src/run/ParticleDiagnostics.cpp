// ParticleDiagnostics: ids and positions of the particles behind a numerical failure.
#include "run/ParticleDiagnostics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace pcisph {

namespace {

ParticleNote noteOf(const ParticleSet& ps, std::size_t i, std::string what)
{
    return ParticleNote{ps.id[i], ps.position(i), ps.velocity(i), std::move(what)};
}

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// The indices of the maxCount largest scores, largest first (ties: the lower index).
std::vector<std::size_t> largest(const std::vector<double>& score, std::size_t maxCount)
{
    std::vector<std::size_t> order(score.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    const std::size_t k = std::min(maxCount, order.size());
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(k), order.end(), [&](std::size_t a, std::size_t b) {
        return score[a] > score[b] || (score[a] == score[b] && a < b);
    });
    order.resize(k);
    return order;
}

} // namespace

std::string percent(double fraction)
{
    std::ostringstream os;
    os.precision(3);
    os << 100 * fraction << '%';
    return os.str();
}

std::vector<ParticleNote> nonFiniteParticles(const ParticleSet& ps, std::size_t maxCount)
{
    std::vector<ParticleNote> out;
    for (std::size_t i = 0; i < ps.size() && out.size() < maxCount; ++i) {
        std::string what;
        auto check = [&](bool ok, const char* name) {
            if (!ok) what += (what.empty() ? "" : ", ") + std::string(name);
        };
        check(finite(ps.position(i)), "position");
        check(finite(ps.velocity(i)), "velocity");
        check(std::isfinite(ps.rho[i]), "density");
        check(std::isfinite(ps.p[i]), "pressure");
        if (!what.empty()) out.push_back(noteOf(ps, i, what + " not finite"));
    }
    return out;
}

std::vector<ParticleNote> largestDensityErrors(const ParticleSet& ps, double rho0, std::size_t maxCount)
{
    std::vector<double> error(ps.size(), -1);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i)) {
            // As the solver measures it: where the pressure is clamped at zero (a free
            // surface) only compression counts, a density deficit there is no error.
            const double d = double(ps.rho[i]) - rho0;
            const double e = (ps.p[i] > 0 ? std::abs(d) : std::max(d, 0.0)) / rho0;
            // A non-finite density is the worst error there is.
            error[i] = std::isfinite(e) ? e : HUGE_VAL;
        }
    std::vector<ParticleNote> out;
    for (std::size_t i : largest(error, maxCount))
        if (error[i] >= 0)
            out.push_back(noteOf(ps, i, "density " + std::to_string(ps.rho[i]) + " kg/m3, error " + percent(error[i])));
    return out;
}

std::vector<ParticleNote> mostCrowded(const ParticleSet& ps, double radius, std::size_t maxCount)
{
    // Cells of the radius: every neighbour lies in the 3^D cells around a particle.
    struct CellHash
    {
        std::size_t operator()(const std::array<long long, 3>& c) const
        {
            return std::size_t(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
        }
    };
    const double inv = 1 / radius;
    std::unordered_map<std::array<long long, 3>, std::vector<std::size_t>, CellHash> cells;
    std::vector<std::array<long long, 3>> cellOf(ps.size());
    std::vector<bool> usable(ps.size(), false);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const Vec3 x = ps.position(i);
        if (!finite(x) || std::abs(x.x * inv) > 1e15 || std::abs(x.y * inv) > 1e15 || std::abs(x.z * inv) > 1e15)
            continue;
        cellOf[i] = {(long long)std::floor(x.x * inv), (long long)std::floor(x.y * inv),
                     (long long)std::floor(x.z * inv)};
        cells[cellOf[i]].push_back(i);
        usable[i] = true;
    }
    const int dz = ps.dimension == 3 ? 1 : 0;
    const double r2 = radius * radius;
    std::vector<double> count(ps.size(), -1);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (!usable[i]) continue;
        const Vec3 xi = ps.position(i);
        int n = 0;
        for (long long a = -1; a <= 1; ++a)
            for (long long b = -1; b <= 1; ++b)
                for (long long c = -dz; c <= dz; ++c) {
                    auto it = cells.find({cellOf[i][0] + a, cellOf[i][1] + b, cellOf[i][2] + c});
                    if (it == cells.end()) continue;
                    for (std::size_t j : it->second) {
                        const Vec3 d = ps.position(j) - xi;
                        n += (j != i && dot(d, d) < r2);
                    }
                }
        count[i] = n;
    }
    std::vector<ParticleNote> out;
    for (std::size_t i : largest(count, maxCount))
        if (count[i] >= 0) out.push_back(noteOf(ps, i, std::to_string(int(count[i])) + " neighbours"));
    return out;
}

std::vector<ParticleNote> missingParticles(const ParticleSet& before, const ParticleSet& after)
{
    const std::unordered_set<std::int64_t> kept(after.id.begin(), after.id.end());
    std::vector<ParticleNote> out;
    for (std::size_t i = 0; i < before.size(); ++i)
        if (!kept.count(before.id[i])) out.push_back(noteOf(before, i, ""));
    return out;
}

std::string describe(const std::vector<ParticleNote>& notes, std::size_t maxLines)
{
    std::ostringstream os;
    for (std::size_t i = 0; i < notes.size() && i < maxLines; ++i) {
        const ParticleNote& n = notes[i];
        os << "\n    id " << n.id << " at " << n.position << ", U " << n.velocity << " m/s";
        if (!n.what.empty()) os << ": " << n.what;
    }
    if (notes.size() > maxLines) os << "\n    ... and " << notes.size() - maxLines << " more";
    return os.str();
}

} // namespace pcisph
