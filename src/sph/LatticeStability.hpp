// The stability of the prototype's lattice under a uniform pressure (doc/physics.md, section
// 2a). With the symmetric pressure force of eq. 11 and every particle at pressure p, a
// displacement wave u_j = u cos(k . x_j) of a square or cubic lattice feels
//     d2u/dt2 = -(2 m p / rho^2) M(k) u,   M(k) = sum_j (1 - cos(k . x_ij)) Hess W(x_ij),
// Hess W = W'' e e + (W'/r) (I - e e), e = x_ij / r. Where M(k) has a negative eigenvalue
// lambda, that wave grows as exp(sigma t), sigma = sqrt(2 m p |lambda|) / rho: the lattice
// comes apart under its own pressure, fastest where the pressure is highest, the density
// staying as it was (the wave is transverse, so neither PCISPH's correction nor a tighter
// tolerance stops it). Whether it does depends on the kernel and h / dp alone.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/Vec3.hpp"
#include "sph/SolverSetup.hpp"
#include "sph/kernels/SmoothingKernel.hpp"

namespace pcisph {

struct LatticeStability
{
    /// min over k of the lowest eigenvalue of M(k), 1/m^(D+2); >= 0 where the lattice is stable
    double lowestEigenvalue = 0;
    Vec3 waveVector; ///< the k where it is lowest, 1/m
    bool stable() const { return lowestEigenvalue >= 0; }
    /// sigma (1/s) of the fastest-growing wave at pressure p (Pa), particle mass m (kg) and
    /// density rho (kg/m3); 0 where the lattice is stable.
    double growthRate(double m, double rho, double p) const
    {
        return stable() || p <= 0 ? 0.0 : std::sqrt(2 * m * p * -lowestEigenvalue) / rho;
    }
};

/// The lowest eigenvalue of a symmetric 3 x 3 matrix (the trigonometric solution; a 2 x 2
/// one when its third row and column are zero).
inline double lowestSymmetricEigenvalue(const double a[3][3], int dimension)
{
    if (dimension == 2) {
        const double mean = 0.5 * (a[0][0] + a[1][1]), half = 0.5 * (a[0][0] - a[1][1]);
        return mean - std::sqrt(half * half + a[0][1] * a[0][1]);
    }
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double q = (a[0][0] + a[1][1] + a[2][2]) / 3;
    if (off == 0) return std::min({a[0][0], a[1][1], a[2][2]});
    const double p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) + (a[2][2] - q) * (a[2][2] - q) +
                      2 * off;
    const double p = std::sqrt(p2 / 6);
    double b[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) b[i][j] = (a[i][j] - (i == j ? q : 0)) / p;
    const double det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                       b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                       b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    const double r = std::clamp(det / 2, -1.0, 1.0);
    const double phi = std::acos(r) / 3;
    return q + 2 * p * std::cos(phi + 2 * 3.14159265358979323846 / 3); // the smallest of the three
}

/// M(k) of the prototype's lattice (1/m^(D+2)).
inline void latticeStiffness(const SmoothingKernel& kernel, const LatticePrototype& proto, Vec3 k, double m[3][3])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[i][j] = 0;
    for (const Vec3& x : proto.offsets) {
        const double r = norm(x);
        const double w = 1 - std::cos(dot(k, x));
        const double along = kernel.d2Wdr2(float(r)), across = kernel.dWdr(float(r)) / r;
        const double e[3] = {x.x / r, x.y / r, x.z / r};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) m[i][j] += w * ((along - across) * e[i] * e[j] + (i == j ? across : 0));
    }
}

/// The lowest eigenvalue of M(k) over a grid of 24 intervals a dimension of k in
/// [0, pi/dp]^D (the lattice's symmetry makes that the whole cell).
inline LatticeStability latticeStability(const SmoothingKernel& kernel, const LatticePrototype& proto)
{
    const int samples = 24;
    const double step = 3.14159265358979323846 / (samples * proto.dp);
    LatticeStability out;
    double largest = 0;
    for (int a = 0; a <= samples; ++a)
        for (int b = 0; b <= samples; ++b)
            for (int c = 0; c <= (proto.dimension == 3 ? samples : 0); ++c) {
                const Vec3 k{a * step, b * step, c * step};
                double m[3][3];
                latticeStiffness(kernel, proto, k, m);
                const double lowest = lowestSymmetricEigenvalue(m, proto.dimension);
                largest = std::max(largest, std::abs(m[0][0]) + std::abs(m[1][1]) + std::abs(m[2][2]));
                if (lowest < out.lowestEigenvalue) {
                    out.lowestEigenvalue = lowest;
                    out.waveVector = k;
                }
            }
    // Round-off of a stable lattice's zero at k = 0 and along its edges.
    if (out.lowestEigenvalue > -1e-6 * largest) out = LatticeStability{};
    return out;
}

} // namespace pcisph
