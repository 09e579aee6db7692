// ParticleExchange: the particles that move between ranks. migrate() hands each particle to
// the rank whose subdomain holds it (after a step, after a rebalance, and to scatter the
// particles one rank read); HaloPlan sends the copies of the particles that lie within the
// kernel support of another rank's subdomain, and then, along the same routes, the values
// that change during a step (predicted positions, pressures), in the halo's order.
#pragma once

#include <cstddef>
#include <vector>

#include "core/particles/ParticleSet.hpp"
#include "parallel/Communicator.hpp"
#include "parallel/Decomposition.hpp"

namespace pcisph {

/// Sends the particles of `owned` that belong to another rank (Decomposition::rankOf) to
/// it, removes them from `owned` and appends the ones the other ranks send; the order of
/// the particles that stay is kept. `key` (one a particle of owned, when given) travels
/// with the particles. Returns the number that left this rank.
std::size_t migrate(ParticleSet& owned, const Decomposition& decomposition, Communicator& comm,
                    std::vector<std::int64_t>* key = nullptr);

/// Positions of a set (z is 0 in 2D), m; the fluid's alone when fluidOnly.
std::vector<Vec3> positionsOf(const ParticleSet& ps, bool fluidOnly);

class HaloPlan
{
public:
    HaloPlan() = default;

    /// Sends to every other rank copies of the particles of `owned` closer than `radius`
    /// (m, the kernel support) to its subdomain, and fills `halo` with those the others
    /// send this rank (by source rank, each in the order of its owned set); with ownedKey
    /// (one a particle of owned) haloKey gets the halo's.
    HaloPlan(const ParticleSet& owned, const Decomposition& decomposition, double radius, Communicator& comm,
             ParticleSet& halo, const std::vector<std::int64_t>* ownedKey = nullptr,
             std::vector<std::int64_t>* haloKey = nullptr);

    /// A field of the owned particles, `components` floats a particle in owned order, sent
    /// along the plan's routes: the halo's values, in the halo's order.
    std::vector<float> refresh(const std::vector<float>& owned, int components, Communicator& comm) const;

    /// The same with only the values that travel: `sendValues` holds `components` floats for
    /// each particle of sends(), rank by rank (this rank's own list skipped), in order.
    std::vector<float> exchange(const std::vector<float>& sendValues, int components, Communicator& comm) const;

    std::size_t haloCount() const { return haloCount_; }
    /// The owned particles (indices at the plan's making) sent to each rank.
    const std::vector<std::vector<std::size_t>>& sends() const { return send_; }
    /// Copies sent to other ranks (a particle near two subdomains counts twice).
    std::size_t sentCount() const;

private:
    std::vector<std::vector<std::size_t>> send_; ///< owned indices, by destination rank
    std::size_t haloCount_ = 0;
};

} // namespace pcisph
