// Tests of the smoothing kernels: normalisation in 2D and 3D, the derivative against finite
// differences, antisymmetric gradients, compact support, names.
#define BOOST_TEST_MODULE sphKernels
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>

#include "sph/kernels/SmoothingKernel.hpp"

using namespace pcisph;

namespace {

const KernelType allKernels[] = {KernelType::LiuQuartic, KernelType::cubicSpline, KernelType::WendlandC2};

/// int W dV over the support by Simpson's rule on the radius (2 pi r dr or 4 pi r^2 dr).
double integral(const SmoothingKernel& k)
{
    const int n = 4000;
    const double R = k.support(), dr = R / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
        const double r = i * dr;
        const double shell = k.dimension == 2 ? 2 * M_PI * r : 4 * M_PI * r * r;
        const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * k.W(float(r)) * shell;
    }
    return sum * dr / 3;
}

/// Brute-force Cartesian sum of W over a fine grid of cells (checks the shape, not only
/// the radial integral).
double gridIntegral(const SmoothingKernel& k)
{
    const double R = k.support();
    const int n = k.dimension == 2 ? 400 : 80;
    const double d = 2 * R / n;
    double sum = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < (k.dimension == 3 ? n : 1); ++c) {
                const double x = -R + (a + 0.5) * d, y = -R + (b + 0.5) * d;
                const double z = k.dimension == 3 ? -R + (c + 0.5) * d : 0;
                sum += k.W(float(std::sqrt(x * x + y * y + z * z)));
            }
    return sum * (k.dimension == 2 ? d * d : d * d * d);
}

} // namespace

BOOST_AUTO_TEST_CASE(eachKernelIntegratesToOne)
{
    for (KernelType t : allKernels)
        for (int dim : {2, 3})
            for (float h : {0.0115f, 1.0f}) {
                const SmoothingKernel k(t, dim, h);
                BOOST_TEST_INFO(kernelTypeName(t) << " " << dim << "D h = " << h);
                BOOST_TEST(std::abs(integral(k) - 1) < 1e-3);
                BOOST_TEST(std::abs(gridIntegral(k) - 1) < 1e-3);
            }
}

BOOST_AUTO_TEST_CASE(liuQuarticUsesTheCorrected3DConstant)
{
    // a_3 = 315 / (208 pi h^3); the paper's 305 would integrate to 305/315 = 0.968.
    const SmoothingKernel k(KernelType::LiuQuartic, 3, 2.0f);
    BOOST_TEST(k.W(0) == float(315.0 / (208 * M_PI * 8) * 2.0 / 3.0), boost::test_tools::tolerance(1e-6f));
    const SmoothingKernel k2(KernelType::LiuQuartic, 2, 2.0f);
    BOOST_TEST(k2.W(0) == float(15.0 / (7 * M_PI * 4) * 2.0 / 3.0), boost::test_tools::tolerance(1e-6f));
}

/// derivative(r) against the central difference of f over r in [0.05h, 1.95h], within
/// 2e-3 of scale, for every kernel in 2D and 3D (h = 1 m).
template <class F, class D, class S> void matchesCentralDifferences(F f, D derivative, S scale)
{
    for (KernelType t : allKernels)
        for (int dim : {2, 3}) {
            const SmoothingKernel k(t, dim, 1.0f);
            for (double r = 0.05; r < 1.95; r += 0.05) {
                const double e = 1e-3;
                const double fd = (double(f(k, float(r + e))) - f(k, float(r - e))) / (2 * e);
                BOOST_TEST_INFO(kernelTypeName(t) << " " << dim << "D r = " << r);
                BOOST_TEST(std::abs(derivative(k, float(r)) - fd) < 2e-3 * std::abs(scale(k)));
            }
        }
}

BOOST_AUTO_TEST_CASE(derivativeMatchesFiniteDifferences)
{
    matchesCentralDifferences([](const SmoothingKernel& k, float r) { return k.W(r); },
                              [](const SmoothingKernel& k, float r) { return k.dWdr(r); },
                              [](const SmoothingKernel& k) { return k.W(0); });
    for (KernelType t : allKernels)
        for (int dim : {2, 3}) BOOST_TEST(SmoothingKernel(t, dim, 1.0f).dWdr(0) == 0.f);
}

BOOST_AUTO_TEST_CASE(secondDerivativeMatchesFiniteDifferencesOfTheFirst)
{
    matchesCentralDifferences([](const SmoothingKernel& k, float r) { return k.dWdr(r); },
                              [](const SmoothingKernel& k, float r) { return k.d2Wdr2(r); },
                              [](const SmoothingKernel& k) { return k.d2Wdr2(0); });
    for (KernelType t : allKernels)
        for (int dim : {2, 3}) BOOST_TEST(SmoothingKernel(t, dim, 1.0f).d2Wdr2(2.f) == 0.f);
}

BOOST_AUTO_TEST_CASE(compactSupportAndMonotone)
{
    for (KernelType t : allKernels)
        for (int dim : {2, 3}) {
            const SmoothingKernel k(t, dim, 0.5f);
            BOOST_TEST(k.support() == 1.0f);
            BOOST_TEST(k.W(1.0f) == 0.f);
            BOOST_TEST(k.W(1.5f) == 0.f);
            BOOST_TEST(std::abs(k.W(0.9999f)) < 1e-6 * k.W(0));
            // Monotone over the support, except the Liu quartic's small negative lobe: dW/dr
            // changes sign at r = 1.8h, and W >= -0.0024 W(0).
            const float turn = t == KernelType::LiuQuartic ? 0.9f : 2.0f;
            for (float r = 0.01f; r < 1.0f; r += 0.01f) {
                BOOST_TEST_INFO(kernelTypeName(t) << " " << dim << "D r = " << r);
                if (r < turn - 1e-4f) {
                    BOOST_TEST(k.W(r) <= k.W(r - 0.01f));
                    BOOST_TEST(k.dWdr(r) <= 0.f);
                } else BOOST_TEST(k.dWdr(r) >= 0.f);
                BOOST_TEST(k.W(r) >= -0.0024f * k.W(0));
            }
        }
}

BOOST_AUTO_TEST_CASE(gradientIsAntisymmetric)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.2f, 1.2f);
    for (KernelType t : allKernels) {
        const SmoothingKernel k(t, 3, 1.0f);
        for (int n = 0; n < 200; ++n) {
            const float xi[3] = {u(rng), u(rng), u(rng)}, xj[3] = {u(rng), u(rng), u(rng)};
            float rij[3], rji[3];
            for (int a = 0; a < 3; ++a) {
                rij[a] = xi[a] - xj[a];
                rji[a] = xj[a] - xi[a];
            }
            const float r = std::sqrt(rij[0] * rij[0] + rij[1] * rij[1] + rij[2] * rij[2]);
            const float rr = std::sqrt(rji[0] * rji[0] + rji[1] * rji[1] + rji[2] * rji[2]);
            for (int a = 0; a < 3; ++a) {
                const float gi = k.dWdr(r) * rij[a] / r;   // grad_i W_ij
                const float gj = k.dWdr(rr) * rji[a] / rr; // grad_j W_ji
                BOOST_TEST(gi == -gj);
            }
        }
    }
}

BOOST_AUTO_TEST_CASE(namesRoundTripAndUnknownNamesAreRejected)
{
    for (KernelType t : allKernels) BOOST_TEST(int(kernelTypeFromName(kernelTypeName(t))) == int(t));
    BOOST_CHECK_THROW(kernelTypeFromName("gaussian"), InputError);
}
