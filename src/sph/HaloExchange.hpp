// HaloExchange: what a solver that holds one subdomain's particles asks of the other ranks,
// without naming how they are reached (src/parallel implements it). The solver's particles
// are its own ones and halo copies of the other ranks' particles within the kernel support,
// read-only: each pass computes them too, and the exchange then overwrites the copies'
// values with their owners', so that the owned particles see what a serial run would.
// Host only: the values travel through host buffers.
#pragma once

#include <cstdint>
#include <vector>

namespace pcisph {

/// A halo copy's id in the solver: -1 - the owner's id (owned ids are >= 0).
constexpr std::int64_t haloIdOf(std::int64_t id) { return -1 - id; }
constexpr bool isHaloId(std::int64_t id) { return id < 0; }

class HaloExchange
{
public:
    virtual ~HaloExchange() = default;

    /// The solver's particles were reordered: `id` holds the id at each place (halo copies
    /// by haloIdOf).
    virtual void reordered(const std::vector<std::int64_t>& id) = 0;

    /// `values` holds `components` floats a particle, in the solver's order: the entries of
    /// the halo copies become their owners' values.
    virtual void refresh(std::vector<float>& values, int components) = 0;

    /// The largest of `value` over all ranks.
    virtual double globalMax(double value) = 0;
};

} // namespace pcisph
