// ParticleExchange: migration and halos over a Communicator.
#include "parallel/ParticleExchange.hpp"

#include <cstring>
#include <stdexcept>

#include "parallel/ParticlePacking.hpp"

namespace pcisph {

std::vector<Vec3> positionsOf(const ParticleSet& ps, bool fluidOnly)
{
    std::vector<Vec3> out;
    out.reserve(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (!fluidOnly || ps.isFluid(i)) out.push_back(Vec3{ps.x[i], ps.y[i], ps.dimension == 3 ? ps.z[i] : 0.f});
    return out;
}

std::size_t migrate(ParticleSet& owned, const Decomposition& decomposition, Communicator& comm,
                    std::vector<std::int64_t>* key)
{
    const int self = comm.rank();
    const std::size_t ranks = std::size_t(comm.size());
    std::vector<std::vector<std::size_t>> leaving(ranks);
    std::vector<std::size_t> staying;
    staying.reserve(owned.size());
    for (std::size_t i = 0; i < owned.size(); ++i) {
        const int r = decomposition.rankOf(Vec3{owned.x[i], owned.y[i], owned.dimension == 3 ? owned.z[i] : 0.f});
        if (r == self) staying.push_back(i);
        else leaving[std::size_t(r)].push_back(i);
    }
    std::vector<std::vector<char>> send(ranks);
    std::size_t left = 0;
    for (std::size_t r = 0; r < ranks; ++r) {
        send[r] = packParticles(owned, leaving[r], key);
        left += leaving[r].size();
    }
    const std::vector<std::vector<char>> received = comm.exchange(send);

    ParticleSet kept;
    kept.time = owned.time;
    kept.dp = owned.dp;
    kept.h = owned.h;
    kept.dimension = owned.dimension;
    std::vector<std::int64_t> keptKey;
    std::vector<std::int64_t>* keyOut = key ? &keptKey : nullptr;
    unpackParticles(packParticles(owned, staying, key), kept, keyOut);
    for (std::size_t r = 0; r < ranks; ++r)
        if (int(r) != self) unpackParticles(received[r], kept, keyOut);
    owned = std::move(kept);
    if (key) *key = std::move(keptKey);
    return left;
}

HaloPlan::HaloPlan(const ParticleSet& owned, const Decomposition& decomposition, double radius, Communicator& comm,
                   ParticleSet& halo, const std::vector<std::int64_t>* ownedKey, std::vector<std::int64_t>* haloKey)
    : send_(std::size_t(comm.size()))
{
    std::vector<int> near;
    for (std::size_t i = 0; i < owned.size(); ++i) {
        decomposition.ranksNear(Vec3{owned.x[i], owned.y[i], owned.dimension == 3 ? owned.z[i] : 0.f}, radius,
                                comm.rank(), near);
        for (int r : near) send_[std::size_t(r)].push_back(i);
    }
    std::vector<std::vector<char>> send(send_.size());
    for (std::size_t r = 0; r < send_.size(); ++r) send[r] = packParticles(owned, send_[r], ownedKey);
    const std::vector<std::vector<char>> received = comm.exchange(send);
    halo = ParticleSet();
    halo.time = owned.time;
    halo.dp = owned.dp;
    halo.h = owned.h;
    halo.dimension = owned.dimension;
    if (haloKey) haloKey->clear();
    for (std::size_t r = 0; r < received.size(); ++r)
        if (int(r) != comm.rank()) unpackParticles(received[r], halo, ownedKey ? haloKey : nullptr);
    haloCount_ = halo.size();
}

std::vector<float> HaloPlan::refresh(const std::vector<float>& owned, int components, Communicator& comm) const
{
    const std::size_t c = std::size_t(components);
    std::vector<float> sendValues;
    sendValues.reserve(sentCount() * c);
    for (std::size_t r = 0; r < send_.size(); ++r) {
        if (int(r) == comm.rank()) continue;
        for (std::size_t i : send_[r])
            sendValues.insert(sendValues.end(), owned.begin() + long(i * c), owned.begin() + long((i + 1) * c));
    }
    return exchange(sendValues, components, comm);
}

std::vector<float> HaloPlan::exchange(const std::vector<float>& sendValues, int components, Communicator& comm) const
{
    const std::size_t c = std::size_t(components);
    std::vector<std::vector<char>> send(send_.size());
    std::size_t from = 0;
    for (std::size_t r = 0; r < send_.size(); ++r) {
        if (int(r) == comm.rank()) continue;
        const std::size_t bytes = send_[r].size() * c * sizeof(float);
        if ((from + send_[r].size()) * c > sendValues.size())
            throw std::runtime_error("fewer halo values than the plan sends");
        send[r].resize(bytes);
        if (bytes > 0) std::memcpy(send[r].data(), sendValues.data() + from * c, bytes);
        from += send_[r].size();
    }
    if (from * c != sendValues.size()) throw std::runtime_error("more halo values than the plan sends");
    const std::vector<std::vector<char>> received = comm.exchange(send);
    std::vector<float> halo(haloCount_ * c);
    std::size_t bytes = 0;
    for (std::size_t r = 0; r < received.size(); ++r) {
        if (int(r) == comm.rank() || received[r].empty()) continue; // memcpy takes no null pointer
        if (bytes + received[r].size() > halo.size() * sizeof(float))
            throw std::runtime_error("a halo refresh larger than the halo");
        std::memcpy(reinterpret_cast<char*>(halo.data()) + bytes, received[r].data(), received[r].size());
        bytes += received[r].size();
    }
    if (bytes != halo.size() * sizeof(float)) throw std::runtime_error("a halo refresh smaller than the halo");
    return halo;
}

std::size_t HaloPlan::sentCount() const
{
    std::size_t n = 0;
    for (const auto& s : send_) n += s.size();
    return n;
}

} // namespace pcisph
