// ParticleSet: the host copy of a particle set, structure of arrays, as in a particles.vtu.
// The solver keeps its own arrays on the backend; this is what files, generators and
// function objects exchange.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/Vec3.hpp"

namespace pcisph {

/// Particle roles stored in the `type` array.
enum class ParticleType : std::int32_t { fluid = 0, boundary = 1 };

struct ParticleSet
{
    // Field data
    double time = 0;   ///< s
    double dp = 0;     ///< initial lattice spacing, m
    double h = 0;      ///< smoothing length, m
    int dimension = 3; ///< 2 or 3; in 2D z is 0

    // Point data, one entry per particle
    std::vector<float> x, y, z;     ///< position, m
    std::vector<float> ux, uy, uz;  ///< velocity U, m/s
    std::vector<float> p;           ///< pressure, Pa
    std::vector<float> rho;         ///< density, kg/m3
    std::vector<std::int32_t> type; ///< ParticleType
    std::vector<std::int64_t> id;   ///< identity, stable across the times of a run
    /// The blockParticlesDict region of each particle, an index into regionNames; optional:
    /// empty, or one entry per particle (resize, reserve and push_back leave it alone).
    std::vector<std::int32_t> region;
    std::vector<std::string> regionNames; ///< the regions' names, in dictionary order

    bool hasRegions() const { return !regionNames.empty() && region.size() == size(); }

    std::size_t size() const { return x.size(); }
    bool empty() const { return x.empty(); }

    void reserve(std::size_t n)
    {
        for (auto* v : {&x, &y, &z, &ux, &uy, &uz, &p, &rho}) v->reserve(n);
        type.reserve(n);
        id.reserve(n);
    }

    void resize(std::size_t n)
    {
        for (auto* v : {&x, &y, &z, &ux, &uy, &uz, &p, &rho}) v->resize(n);
        type.resize(n);
        id.resize(n);
    }

    /// Appends one particle; the id is the caller's.
    void push_back(Vec3 position, Vec3 velocity, float pressure, float density, ParticleType t, std::int64_t identity)
    {
        x.push_back(float(position.x));
        y.push_back(float(position.y));
        z.push_back(float(position.z));
        ux.push_back(float(velocity.x));
        uy.push_back(float(velocity.y));
        uz.push_back(float(velocity.z));
        p.push_back(pressure);
        rho.push_back(density);
        type.push_back(static_cast<std::int32_t>(t));
        id.push_back(identity);
    }

    /// Appends the particles of other (its field data is not copied, except into an empty set).
    void append(const ParticleSet& other)
    {
        if (empty()) {
            time = other.time;
            dp = other.dp;
            h = other.h;
            dimension = other.dimension;
        }
        // Whether this set carries regions, asked before its size grows.
        const bool regions = hasRegions() || (empty() && regionNames.empty());
        for (auto field : {&ParticleSet::x, &ParticleSet::y, &ParticleSet::z, &ParticleSet::ux, &ParticleSet::uy,
                           &ParticleSet::uz, &ParticleSet::p, &ParticleSet::rho})
            (this->*field).insert((this->*field).end(), (other.*field).begin(), (other.*field).end());
        if (regions && other.hasRegions() && (regionNames.empty() || regionNames == other.regionNames)) {
            regionNames = other.regionNames;
            region.insert(region.end(), other.region.begin(), other.region.end());
        } else {
            region.clear();
            regionNames.clear();
        }
        type.insert(type.end(), other.type.begin(), other.type.end());
        id.insert(id.end(), other.id.begin(), other.id.end());
    }

    /// The particles [first, first + n) as a set of their own, with this one's field data
    /// and, where it has them, their regions.
    ParticleSet slice(std::size_t first, std::size_t n) const
    {
        ParticleSet out;
        out.time = time;
        out.dp = dp;
        out.h = h;
        out.dimension = dimension;
        auto take = [first, n](const auto& from, auto& to) {
            to.assign(from.begin() + std::ptrdiff_t(first), from.begin() + std::ptrdiff_t(first + n));
        };
        take(x, out.x);
        take(y, out.y);
        take(z, out.z);
        take(ux, out.ux);
        take(uy, out.uy);
        take(uz, out.uz);
        take(p, out.p);
        take(rho, out.rho);
        take(type, out.type);
        take(id, out.id);
        if (hasRegions()) {
            take(region, out.region);
            out.regionNames = regionNames;
        }
        return out;
    }

    Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
    Vec3 velocity(std::size_t i) const { return {ux[i], uy[i], uz[i]}; }
    bool isFluid(std::size_t i) const { return type[i] == std::int32_t(ParticleType::fluid); }

    std::size_t count(ParticleType t) const
    {
        std::size_t n = 0;
        for (auto v : type) n += (v == std::int32_t(t));
        return n;
    }
};

} // namespace pcisph
