// HaloFields: a solver's arrays through a HaloExchange. The whole array is staged on the
// host, its halo entries overwritten with the owners' values and copied back; the largest
// value over the owned particles alone (the copies' values may come from a truncated
// neighbourhood before their refresh) is reduced over all ranks.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include <thrust/copy.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/transform_reduce.h>

#include "sph/HaloExchange.hpp"
#include "sph/HostDevice.hpp"
#include "sph/particles/ParticleArrays.hpp"

namespace pcisph {

/// values[i] for particles with an owned id, else 0.
struct OwnedValue
{
    const float* values;
    const long long* id;
    PCISPH_HD float operator()(int i) const { return id[i] >= 0 ? values[i] : 0.f; }
};

struct LargerOf
{
    PCISPH_HD float operator()(float a, float b) const { return a > b ? a : b; }
};

template <class Backend> class HaloFields
{
public:
    explicit HaloFields(ParticleArrays<Backend>& particles) : particles_(particles) {}

    /// After a reorder: the exchange learns where each particle now is.
    void reordered(HaloExchange& exchange)
    {
        const int n = particles_.count;
        std::vector<long long> id(static_cast<std::size_t>(n));
        thrust::copy(particles_.id.begin(), particles_.id.begin() + n, id.begin());
        exchange.reordered(std::vector<std::int64_t>(id.begin(), id.end()));
    }

    /// The halo entries of `field` (T: floats only, e.g. float, Real4) become the owners'.
    template <class Vector> void refresh(HaloExchange& exchange, Vector& field)
    {
        using T = typename Vector::value_type;
        static_assert(sizeof(T) % sizeof(float) == 0, "a field of floats");
        const int n = particles_.count;
        std::vector<T> host(static_cast<std::size_t>(n));
        thrust::copy(field.begin(), field.begin() + n, host.begin());
        std::vector<float> flat(host.size() * (sizeof(T) / sizeof(float)));
        std::memcpy(flat.data(), host.data(), flat.size() * sizeof(float));
        exchange.refresh(flat, int(sizeof(T) / sizeof(float)));
        std::memcpy(host.data(), flat.data(), flat.size() * sizeof(float));
        thrust::copy(host.begin(), host.end(), field.begin());
    }

    /// The largest of values[0, n) over the owned particles of every rank.
    double ownedMax(HaloExchange& exchange, const float* values, int n)
    {
        const float local = thrust::transform_reduce(
            Backend::policy(), thrust::counting_iterator<int>(0), thrust::counting_iterator<int>(n),
            OwnedValue{values, thrust::raw_pointer_cast(particles_.id.data())}, 0.f, LargerOf{});
        return exchange.globalMax(local);
    }

private:
    ParticleArrays<Backend>& particles_;
};

} // namespace pcisph
