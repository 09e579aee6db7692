// HaloRefresh: halo values through a HaloPlan, staged in host buffers.
#include "parallel/HaloRefresh.hpp"

#include <algorithm>
#include <cstring>

namespace pcisph {

HaloRefresh::HaloRefresh(const HaloPlan& plan, const ParticleSet& owned, const ParticleSet& halo, Communicator& comm)
    : plan_(plan), comm_(comm), ownedAt_(owned.size(), -1), haloAt_(halo.size(), -1)
{
    ownedIndex_.reserve(owned.size());
    for (std::size_t i = 0; i < owned.size(); ++i) ownedIndex_.emplace(owned.id[i], i);
    haloIndex_.reserve(halo.size());
    for (std::size_t i = 0; i < halo.size(); ++i) haloIndex_.emplace(halo.id[i], i);
}

void HaloRefresh::reordered(const std::vector<std::int64_t>& id)
{
    std::fill(ownedAt_.begin(), ownedAt_.end(), -1);
    std::fill(haloAt_.begin(), haloAt_.end(), -1);
    for (std::size_t k = 0; k < id.size(); ++k) {
        if (isHaloId(id[k])) {
            const auto it = haloIndex_.find(haloIdOf(id[k]));
            if (it != haloIndex_.end()) haloAt_[it->second] = long(k);
        } else {
            const auto it = ownedIndex_.find(id[k]);
            if (it != ownedIndex_.end()) ownedAt_[it->second] = long(k);
        }
    }
}

void HaloRefresh::refresh(std::vector<float>& values, int components)
{
    const std::size_t c = std::size_t(components);
    // A particle the solver removed (it left the domain) sends zeros: no owned particle
    // of another rank has it as a neighbour any more once that rank removed it too.
    std::vector<float> owned(ownedAt_.size() * c, 0.f);
    for (std::size_t i = 0; i < ownedAt_.size(); ++i)
        if (ownedAt_[i] >= 0)
            std::memcpy(owned.data() + i * c, values.data() + std::size_t(ownedAt_[i]) * c, c * sizeof(float));
    const std::vector<float> halo = plan_.refresh(owned, components, comm_);
    for (std::size_t i = 0; i < haloAt_.size(); ++i)
        if (haloAt_[i] >= 0)
            std::memcpy(values.data() + std::size_t(haloAt_[i]) * c, halo.data() + i * c, c * sizeof(float));
}

} // namespace pcisph
