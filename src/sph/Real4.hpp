// Real4: a 16-byte float vector (x y z, w spare) for particle positions, velocities and
// accelerations on the device: one aligned load per neighbour; host and device.
#pragma once

#include <cmath>

#include "sph/HostDevice.hpp"

namespace pcisph {

struct alignas(16) Real4
{
    float x, y, z, w;
};

PCISPH_HD inline Real4 makeReal4(float x, float y, float z) { return Real4{x, y, z, 0.f}; }
PCISPH_HD inline Real4 operator+(Real4 a, Real4 b) { return {a.x + b.x, a.y + b.y, a.z + b.z, 0.f}; }
PCISPH_HD inline Real4 operator-(Real4 a, Real4 b) { return {a.x - b.x, a.y - b.y, a.z - b.z, 0.f}; }
PCISPH_HD inline Real4 operator*(float s, Real4 a) { return {s * a.x, s * a.y, s * a.z, 0.f}; }
PCISPH_HD inline Real4& operator+=(Real4& a, Real4 b)
{
    a.x += b.x;
    a.y += b.y;
    a.z += b.z;
    return a;
}
PCISPH_HD inline float dot(Real4 a, Real4 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
PCISPH_HD inline bool isFinite(Real4 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

} // namespace pcisph
