// badParticlesOf: the particles of a host copy whose state is not finite, for the error
// messages of a run that breaks down.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "core/particles/ParticleSet.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

/// The first maxCount particles of ps whose position, velocity, density or pressure is not
/// finite, each with what is not.
inline std::vector<BadParticle> badParticlesOf(const ParticleSet& ps, std::size_t maxCount)
{
    std::vector<BadParticle> bad;
    for (std::size_t i = 0; i < ps.size() && bad.size() < maxCount; ++i) {
        std::string what;
        auto check = [&](bool ok, const char* name) {
            if (!ok) what += (what.empty() ? "" : ", ") + std::string(name) + " is not finite";
        };
        const Vec3 x = ps.position(i), v = ps.velocity(i);
        check(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z), "position");
        check(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z), "velocity");
        check(std::isfinite(ps.rho[i]), "density");
        check(std::isfinite(ps.p[i]), "pressure");
        if (!what.empty()) bad.push_back(BadParticle{ps.id[i], x, what});
    }
    return bad;
}

} // namespace pcisph
