// HaloRefresh: halo values through a HaloPlan, staged in host buffers.
#include "parallel/HaloRefresh.hpp"

namespace pcisph {

HaloRefresh::HaloRefresh(const HaloPlan& plan, const ParticleSet& owned, const ParticleSet& halo, Communicator& comm)
    : plan_(plan), comm_(comm)
{
    ownedIndex_.reserve(owned.size());
    for (std::size_t i = 0; i < owned.size(); ++i) ownedIndex_.emplace(owned.id[i], i);
    haloIndex_.reserve(halo.size());
    for (std::size_t i = 0; i < halo.size(); ++i) haloIndex_.emplace(halo.id[i], i);
}

void HaloRefresh::reordered(const std::vector<std::int64_t>& id)
{
    std::vector<int> ownedAt(ownedIndex_.size(), -1);
    receiveSlots_.assign(haloIndex_.size(), -1);
    for (std::size_t k = 0; k < id.size(); ++k) {
        if (isHaloId(id[k])) {
            const auto it = haloIndex_.find(haloIdOf(id[k]));
            if (it != haloIndex_.end()) receiveSlots_[it->second] = int(k);
        } else {
            const auto it = ownedIndex_.find(id[k]);
            if (it != ownedIndex_.end()) ownedAt[it->second] = int(k);
        }
    }
    sendSlots_.clear();
    for (std::size_t r = 0; r < plan_.sends().size(); ++r) {
        if (int(r) == comm_.rank()) continue;
        for (std::size_t i : plan_.sends()[r]) sendSlots_.push_back(ownedAt[i]);
    }
    ++layoutVersion_;
}

std::vector<float> HaloRefresh::exchange(const std::vector<float>& sendValues, int components)
{
    return plan_.exchange(sendValues, components, comm_);
}

} // namespace pcisph
