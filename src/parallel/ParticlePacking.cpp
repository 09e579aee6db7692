// ParticlePacking: particle records for messages between ranks.
#include "parallel/ParticlePacking.hpp"

#include <cstring>
#include <stdexcept>

#include "sph/HaloExchange.hpp"

namespace pcisph {

namespace {

/// Writes values one after another from `at`, into room made beforehand.
struct BytesOut
{
    char* at;
    template <class T> void operator()(const T& value)
    {
        std::memcpy(at, &value, sizeof(value));
        at += sizeof(value);
    }
};

/// Reads them back in the same order from `at`.
struct BytesIn
{
    const char* at;
    template <class T> void operator()(T& value)
    {
        std::memcpy(&value, at, sizeof(value));
        at += sizeof(value);
    }
};

} // namespace

std::vector<char> packParticles(const ParticleSet& ps, const std::vector<std::size_t>& indices,
                                const std::vector<std::int64_t>* key)
{
    const std::size_t record = packedParticleBytes + (key ? sizeof(std::int64_t) : 0);
    std::vector<char> bytes(indices.size() * record);
    BytesOut put{bytes.data()};
    for (std::size_t i : indices) {
        for (const std::vector<float>* f : {&ps.x, &ps.y, &ps.z, &ps.ux, &ps.uy, &ps.uz, &ps.p, &ps.rho}) put((*f)[i]);
        put(ps.type[i]);
        put(ps.id[i]);
        if (key) put((*key)[i]);
    }
    return bytes;
}

void unpackParticles(const std::vector<char>& bytes, ParticleSet& ps, std::vector<std::int64_t>* key)
{
    const std::size_t record = packedParticleBytes + (key ? sizeof(std::int64_t) : 0);
    if (bytes.size() % record != 0)
        throw std::runtime_error("a particle message of " + std::to_string(bytes.size()) +
                                 " bytes is not a whole number of particles");
    const std::size_t n = bytes.size() / record;
    const std::size_t first = ps.size();
    ps.resize(first + n);
    if (key) key->resize(first + n);
    BytesIn get{bytes.data()};
    for (std::size_t i = first; i < first + n; ++i) {
        for (std::vector<float>* f : {&ps.x, &ps.y, &ps.z, &ps.ux, &ps.uy, &ps.uz, &ps.p, &ps.rho}) get((*f)[i]);
        get(ps.type[i]);
        get(ps.id[i]);
        if (key) get((*key)[i]);
    }
}

std::vector<char> packPositions(const ParticleSet& ps, const std::vector<std::size_t>& indices)
{
    std::vector<char> bytes(indices.size() * packedPositionBytes);
    BytesOut put{bytes.data()};
    for (std::size_t i : indices) {
        for (const std::vector<float>* f : {&ps.x, &ps.y, &ps.z}) put((*f)[i]);
        put(ps.id[i]);
    }
    return bytes;
}

void unpackPositions(const std::vector<char>& bytes, ParticleType type, ParticleSet& ps)
{
    if (bytes.size() % packedPositionBytes != 0)
        throw std::runtime_error("a position message of " + std::to_string(bytes.size()) +
                                 " bytes is not a whole number of particles");
    const std::size_t n = bytes.size() / packedPositionBytes;
    const std::size_t first = ps.size();
    ps.resize(first + n);
    BytesIn get{bytes.data()};
    for (std::size_t i = first; i < first + n; ++i) {
        for (std::vector<float>* f : {&ps.x, &ps.y, &ps.z}) get((*f)[i]);
        get(ps.id[i]);
        ps.type[i] = std::int32_t(type);
    }
}

BoundaryForces ownedOf(const BoundaryForces& forces)
{
    BoundaryForces out;
    for (std::size_t i = 0; i < forces.size(); ++i) {
        if (isHaloId(forces.id[i])) continue;
        out.id.push_back(forces.id[i]);
        out.position.push_back(forces.position[i]);
        out.pressure.push_back(forces.pressure[i]);
        out.viscous.push_back(forces.viscous[i]);
    }
    return out;
}

std::vector<char> packBoundaryForces(const BoundaryForces& forces)
{
    std::vector<char> bytes;
    auto put = [&](const auto& value) {
        const char* b = reinterpret_cast<const char*>(&value);
        bytes.insert(bytes.end(), b, b + sizeof(value));
    };
    for (std::size_t i = 0; i < forces.size(); ++i) {
        if (forces.id[i] < 0) continue;
        put(forces.id[i]);
        for (const Vec3* v : {&forces.position[i], &forces.pressure[i], &forces.viscous[i]})
            for (int a = 0; a < 3; ++a) put((*v)[a]);
    }
    return bytes;
}

void unpackBoundaryForces(const std::vector<char>& bytes, BoundaryForces& out)
{
    BytesIn get{bytes.data()};
    while (get.at < bytes.data() + bytes.size()) {
        std::int64_t id = 0;
        get(id);
        out.id.push_back(id);
        for (std::vector<Vec3>* v : {&out.position, &out.pressure, &out.viscous}) {
            Vec3 x;
            for (int a = 0; a < 3; ++a) {
                double c = 0;
                get(c);
                x[a] = c;
            }
            v->push_back(x);
        }
    }
}

ParticleSet emptyLike(const ParticleSet& ps)
{
    ParticleSet out;
    out.time = ps.time;
    out.dp = ps.dp;
    out.h = ps.h;
    out.dimension = ps.dimension;
    return out;
}

ParticleSet ownedOf(const ParticleSet& ps)
{
    std::vector<std::size_t> keep;
    keep.reserve(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (!isHaloId(ps.id[i])) keep.push_back(i);
    ParticleSet out = emptyLike(ps);
    unpackParticles(packParticles(ps, keep), out);
    return out;
}

} // namespace pcisph
