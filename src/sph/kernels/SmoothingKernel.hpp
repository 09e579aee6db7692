// SmoothingKernel: the SPH kernels W(r) of doc/physics.md, eqs. 1-6 (Liu quartic with the corrected 3D
// constant, cubic spline, Wendland C2), all with support 2h, usable on the host and device.
#pragma once

#include <string>

#include "core/error/InputError.hpp"
#include "sph/HostDevice.hpp"

namespace pcisph {

/// The kernels offered in system/sphSchemes (keyword `kernel`).
enum class KernelType { LiuQuartic, cubicSpline, WendlandC2 };

/// "LiuQuartic" | "cubicSpline" | "WendlandC2"; anything else throws InputError listing them.
inline KernelType kernelTypeFromName(const std::string& name)
{
    if (name == "LiuQuartic") return KernelType::LiuQuartic;
    if (name == "cubicSpline") return KernelType::cubicSpline;
    if (name == "WendlandC2") return KernelType::WendlandC2;
    throw InputError("unknown kernel '" + name + "'; expected LiuQuartic, cubicSpline or WendlandC2");
}

/// The name as written in system/sphSchemes.
inline std::string kernelTypeName(KernelType t)
{
    switch (t) {
    case KernelType::LiuQuartic: return "LiuQuartic";
    case KernelType::cubicSpline: return "cubicSpline";
    case KernelType::WendlandC2: return "WendlandC2";
    }
    return "?";
}

/// A radial kernel W(r) in 2 or 3 dimensions with smoothing length h and support 2h.
/// Note: the Liu quartic (as published) dips slightly below zero for 1.7h < r < 2h
/// (minimum -0.24% of W(0) at r = 1.8h) and its dW/dr is positive for 1.8h < r < 2h.
/// W has units 1/m^D, dWdr 1/m^(D+1). Construct with the constructor so that the
/// normalisation is set.
struct SmoothingKernel
{
    KernelType type = KernelType::LiuQuartic;
    int dimension = 3;   ///< 2 or 3
    float h = 1;         ///< smoothing length, m
    float sigma = 0;     ///< normalisation a_D (1/m^D), set by the constructor
    float invH = 1;      ///< 1 / h, 1/m: multiplications, not divisions, per neighbour
    float gradSigma = 0; ///< sigma / h, 1/m^(D+1)

    SmoothingKernel() = default;

    PCISPH_HD SmoothingKernel(KernelType t, int dim, float smoothingLength)
        : type(t), dimension(dim), h(smoothingLength)
    {
        const float pi = 3.14159265358979f;
        const float hD = dim == 2 ? h * h : h * h * h;
        invH = 1.f / h;
        switch (t) {
        case KernelType::LiuQuartic:
            // doc/physics.md, eq. 2: a_2 = 15/(7 pi h^2), a_3 = 315/(208 pi h^3) (the paper's 305 is a typo)
            sigma = (dim == 2 ? 15.f / (7.f * pi) : 315.f / (208.f * pi)) / hD;
            break;
        case KernelType::cubicSpline:
            // Monaghan's M4 spline with support 2h
            sigma = (dim == 2 ? 10.f / (7.f * pi) : 1.f / pi) / hD;
            break;
        case KernelType::WendlandC2:
            // (1 - q/2)^4 (2q + 1), q = r/h in [0, 2]
            sigma = (dim == 2 ? 7.f / (4.f * pi) : 21.f / (16.f * pi)) / hD;
            break;
        }
        gradSigma = sigma / h;
    }

    /// The support radius 2h, m.
    PCISPH_HD float support() const { return 2.f * h; }

    /// The radius where |dW/dr| peaks, m: q = (19 - sqrt(91)) / 15 = 0.631 for the Liu
    /// quartic, 2/3 for the cubic spline, 1/2 for Wendland C2.
    PCISPH_HD float gradientPeakRadius() const
    {
        switch (type) {
        case KernelType::cubicSpline: return h * (2.f / 3.f);
        case KernelType::WendlandC2: return h * 0.5f;
        default: return h * ((19.f - sqrtf(91.f)) / 15.f);
        }
    }

    /// W(r), 1/m^D; zero for r >= 2h.
    PCISPH_HD float W(float r) const
    {
        switch (type) {
        case KernelType::cubicSpline: return W<KernelType::cubicSpline>(r);
        case KernelType::WendlandC2: return W<KernelType::WendlandC2>(r);
        default: return W<KernelType::LiuQuartic>(r);
        }
    }

    /// dW/dr, 1/m^(D+1); zero for r >= 2h and at r = 0. grad_i W_ij = dWdr(r) r_ij / r.
    PCISPH_HD float dWdr(float r) const
    {
        switch (type) {
        case KernelType::cubicSpline: return dWdr<KernelType::cubicSpline>(r);
        case KernelType::WendlandC2: return dWdr<KernelType::WendlandC2>(r);
        default: return dWdr<KernelType::LiuQuartic>(r);
        }
    }

    /// d2W/dr2, 1/m^(D+2); zero for r >= 2h. For the lattice's stability under pressure
    /// (sph/LatticeStability.hpp), on the host.
    float d2Wdr2(float r) const
    {
        const float q = r * invH;
        if (q >= 2.f) return 0.f;
        const float s = gradSigma * invH;
        switch (type) {
        case KernelType::cubicSpline: return q < 1.f ? s * (-3.f + 4.5f * q) : s * 1.5f * (2.f - q);
        case KernelType::WendlandC2: {
            const float t = 1.f - 0.5f * q;
            return s * t * t * (10.f * q - 5.f);
        }
        default: return s * (-9.f / 4.f + q * (19.f / 4.f - q * (15.f / 8.f)));
        }
    }

    /// W(r) of the kernel T (== type): for loops that chose T beforehand (withLoopTraits).
    template <KernelType T> PCISPH_HD float W(float r) const
    {
        const float q = r * invH;
        if (q >= 2.f) return 0.f;
        if constexpr (T == KernelType::LiuQuartic)
            return sigma * (2.f / 3.f + q * q * (-9.f / 8.f + q * (19.f / 24.f - q * (5.f / 32.f))));
        else if constexpr (T == KernelType::cubicSpline) {
            if (q < 1.f) return sigma * (1.f - 1.5f * q * q + 0.75f * q * q * q);
            const float s = 2.f - q;
            return sigma * 0.25f * s * s * s;
        } else {
            const float s = 1.f - 0.5f * q;
            return sigma * s * s * s * s * (2.f * q + 1.f);
        }
    }

    /// dW/dr of the kernel T (== type).
    template <KernelType T> PCISPH_HD float dWdr(float r) const
    {
        const float q = r * invH;
        if (q >= 2.f) return 0.f;
        const float s = gradSigma;
        if constexpr (T == KernelType::LiuQuartic) return s * q * (-9.f / 4.f + q * (19.f / 8.f - q * (5.f / 8.f)));
        else if constexpr (T == KernelType::cubicSpline) {
            if (q < 1.f) return s * q * (-3.f + 2.25f * q);
            const float t = 2.f - q;
            return -0.75f * s * t * t;
        } else {
            const float t = 1.f - 0.5f * q;
            return -5.f * s * q * t * t * t;
        }
    }
};

/// A kernel type as a type, for code specialised on it.
template <KernelType T> struct KernelTag
{
    static constexpr KernelType type = T;
};

} // namespace pcisph
