// One particle as the host gets it (downloads, samplers, removed particles): packed on the
// device for one copy, and turned into a ParticleSet on the host.
#pragma once

#include <cstddef>
#include <vector>

#include "core/particles/ParticleSet.hpp"
#include "sph/physics/ParticleView.hpp"

namespace pcisph {

/// Whether a position lies in one of `count` axis-aligned boxes lo[b] .. hi[b], held in
/// device memory: boxes held by value would be a large functor that every thread of the
/// selection copies.
struct InsideRegion
{
    const Real4* lo;
    const Real4* hi;
    int count;
    PCISPH_HD bool operator()(const Real4& x) const
    {
        for (int b = 0; b < count; ++b)
            if (x.x >= lo[b].x && x.x <= hi[b].x && x.y >= lo[b].y && x.y <= hi[b].y && x.z >= lo[b].z &&
                x.z <= hi[b].z)
                return true;
        return false;
    }
};

/// One particle as the function objects get it, packed for one copy.
struct SampledParticle
{
    Real4 x, v;
    float p, rho;
    int type;
    long long id;
};

/// Particle i packed. With skipped.list set (PCISPH), a boundary particle with no fluid
/// neighbours, which the correction skipped, shows p = 0 and its density rho: its p and
/// rho* were left as they were.
struct PackSampledParticle
{
    ParticleView pv;
    const long long* id;
    NeighbourView skipped;
    PCISPH_HD SampledParticle operator()(int i) const
    {
        const bool wasSkipped = skipped.list != nullptr && pv.type[i] != fluidType && skipped.count(i) == 0;
        return SampledParticle{pv.x[i],    pv.v[i], wasSkipped ? 0.f : pv.p[i], wasSkipped ? pv.rho[i] : pv.rhoPred[i],
                               pv.type[i], id[i]};
    }
};

/// Packs the particles that a selection of indices names, index[k] for k < *count (the
/// selection's count, in device memory); the first thread also copies the count to
/// hostCount (host memory that the device writes).
struct PackSelected
{
    PackSampledParticle pack;
    const int* index;
    const int* count;
    SampledParticle* out;
    int* hostCount;
    PCISPH_HD void operator()(int k, SingleLane) const
    {
        const int m = *count;
        if (k == 0) *hostCount = m;
        if (k < m) out[k] = pack(index[k]);
    }
};

/// What a ParticleSet of the case carries besides its particles.
struct ParticleFormat
{
    int dimension = 3;
    double dp = 0; ///< m
    double h = 0;  ///< m
};

/// out: the m packed particles, in the case's format (in 2D, z and uz are 0).
inline void toParticleSet(const SampledParticle* packed, std::size_t m, const ParticleFormat& format, ParticleSet& out)
{
    out.resize(m);
    out.dimension = format.dimension;
    out.dp = format.dp;
    out.h = format.h;
    const bool d3 = format.dimension == 3;
    for (std::size_t k = 0; k < m; ++k) {
        const SampledParticle& q = packed[k];
        out.x[k] = q.x.x;
        out.y[k] = q.x.y;
        out.z[k] = d3 ? q.x.z : 0.f;
        out.ux[k] = q.v.x;
        out.uy[k] = q.v.y;
        out.uz[k] = d3 ? q.v.z : 0.f;
        out.p[k] = q.p;
        out.rho[k] = q.rho;
        out.type[k] = q.type;
        out.id[k] = q.id;
    }
}

} // namespace pcisph
