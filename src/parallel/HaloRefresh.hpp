// HaloRefresh: the HaloExchange of one step of a parallel run: a HaloPlan's routes between
// the owned particles and the halo copies, and where the solver holds each after its
// reorders.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/particles/ParticleSet.hpp"
#include "parallel/Communicator.hpp"
#include "parallel/ParticleExchange.hpp"
#include "sph/HaloExchange.hpp"

namespace pcisph {

class HaloRefresh final : public HaloExchange
{
public:
    /// owned and halo: the sets the plan was made for (the solver's particles are they, in
    /// any order). Everything passed in outlives this.
    HaloRefresh(const HaloPlan& plan, const ParticleSet& owned, const ParticleSet& halo, Communicator& comm);

    void reordered(const std::vector<std::int64_t>& id) override;
    const std::vector<int>& sendSlots() const override { return sendSlots_; }
    const std::vector<int>& receiveSlots() const override { return receiveSlots_; }
    std::uint64_t layoutVersion() const override { return layoutVersion_; }
    std::vector<float> exchange(const std::vector<float>& sendValues, int components) override;
    double globalMax(double value) override { return comm_.max(value); }

private:
    const HaloPlan& plan_;
    Communicator& comm_;
    std::unordered_map<std::int64_t, std::size_t> ownedIndex_; ///< id -> place in the owned set
    std::unordered_map<std::int64_t, std::size_t> haloIndex_;  ///< id -> place in the halo set
    /// The solver's place of each value the plan sends (by destination rank, as
    /// HaloPlan::sends()) and of each halo copy (-1: removed by the solver).
    std::vector<int> sendSlots_, receiveSlots_;
    std::uint64_t layoutVersion_ = 0;
};

} // namespace pcisph
