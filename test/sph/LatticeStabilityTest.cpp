// The lattice's stability under pressure (sph/LatticeStability.hpp): M(k) against the force
// on a particle of a displaced lattice summed pair by pair from the kernel's gradient, the
// eigenvalue solution against a known matrix, and which kernel and h come apart.
#define BOOST_TEST_MODULE sphLatticeStability
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "sph/LatticeStability.hpp"

using namespace pcisph;

namespace {

LatticeStability stabilityOf(KernelType type, int dimension, double hByDp, double dp = 0.02)
{
    const SmoothingKernel kernel(type, dimension, float(hByDp * dp));
    return latticeStability(kernel, latticePrototype(kernel, dimension, dp));
}

} // namespace

BOOST_AUTO_TEST_CASE(theLowestEigenvalueIsThatOfARotatedDiagonal)
{
    // diag(3, -1, 2) turned by 30 degrees about z, then about x
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
    const double d[3] = {3, -1, 2};
    const double R[3][3] = {{c, -s, 0}, {s * c, c * c, -s}, {s * s, c * s, c}};
    double a[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            a[i][j] = 0;
            for (int k = 0; k < 3; ++k) a[i][j] += R[i][k] * d[k] * R[j][k];
        }
    BOOST_TEST(lowestSymmetricEigenvalue(a, 3) == -1.0, boost::test_tools::tolerance(1e-12));
    const double b[3][3] = {{2, 1, 0}, {1, 2, 0}, {0, 0, 0}};
    BOOST_TEST(lowestSymmetricEigenvalue(b, 2) == 1.0, boost::test_tools::tolerance(1e-12));
}

// A wave u_j = eps u cos(k . x_j) of the lattice: the sum over pairs of grad_i W at the
// displaced positions, for the particle at the origin, is eps M(k) u to first order in eps
// (its pressure force -(2 m p / rho^2) times that).
BOOST_AUTO_TEST_CASE(theStiffnessIsTheForceOnAParticleOfADisplacedWave)
{
    const double dp = 0.02, eps = 1e-3 * dp;
    for (KernelType type : {KernelType::LiuQuartic, KernelType::cubicSpline, KernelType::WendlandC2})
        for (int dimension : {2, 3})
            for (double hByDp : {1.15, 1.42}) {
                const SmoothingKernel kernel(type, dimension, float(hByDp * dp));
                const LatticePrototype proto = latticePrototype(kernel, dimension, dp);
                const Vec3 k = Vec3{1.0, 0.5, dimension == 3 ? 0.25 : 0.0} * (M_PI / dp);
                const Vec3 u = Vec3{0.3, -0.8, dimension == 3 ? 0.52 : 0.0} / 1.0;
                double m[3][3];
                latticeStiffness(kernel, proto, k, m);
                Vec3 gradient; // sum_j grad_i W(x_i' - x_j'), x_i at the origin, x_i - x_j = offset
                for (const Vec3& x : proto.offsets) {
                    const Vec3 d = x + eps * (1 - std::cos(dot(k, -1.0 * x))) * u;
                    const double r = norm(d);
                    gradient = gradient + (double(kernel.dWdr(float(r))) / r) * d;
                }
                const Vec3 expected{eps * (m[0][0] * u.x + m[0][1] * u.y + m[0][2] * u.z),
                                    eps * (m[1][0] * u.x + m[1][1] * u.y + m[1][2] * u.z),
                                    eps * (m[2][0] * u.x + m[2][1] * u.y + m[2][2] * u.z)};
                BOOST_TEST_INFO(kernelTypeName(type) << " " << dimension << "D hByDp " << hByDp);
                BOOST_TEST(norm(gradient - expected) < 0.01 * norm(expected));
            }
}

// The tutorial's h (1.15 dp): both kernels' cubic lattices come apart, the Liu quartic's
// twice as fast (the ratio of the growth measured in sph_StillColumn); Wendland C2's is
// stable at 1.42 dp, where the Liu quartic's is not.
BOOST_AUTO_TEST_CASE(whichKernelAndHComeApartUnderPressure)
{
    const double dp = 0.02, rho = 1000, p = 3600;
    const LatticeStability liu = stabilityOf(KernelType::LiuQuartic, 3, 1.15, dp);
    const LatticeStability wendland = stabilityOf(KernelType::WendlandC2, 3, 1.15, dp);
    BOOST_TEST(!liu.stable());
    BOOST_TEST(!wendland.stable());
    const double m = rho * dp * dp * dp;
    BOOST_TEST_MESSAGE("growth at " << p << " Pa, dp " << dp << ": LiuQuartic " << liu.growthRate(m, rho, p)
                                    << " 1/s, WendlandC2 " << wendland.growthRate(m, rho, p) << " 1/s");
    const double ratio = liu.growthRate(m, rho, p) / wendland.growthRate(m, rho, p);
    BOOST_TEST(ratio > 1.8);
    BOOST_TEST(ratio < 2.3);
    // sigma ~ sqrt(p) / dp
    const LatticeStability fine = stabilityOf(KernelType::WendlandC2, 3, 1.15, dp / 2);
    BOOST_TEST(fine.growthRate(m / 8, rho, 4 * p) == 4 * wendland.growthRate(m, rho, p),
               boost::test_tools::tolerance(1e-4));
    BOOST_TEST(stabilityOf(KernelType::WendlandC2, 3, 1.42, dp).stable());
    BOOST_TEST(!stabilityOf(KernelType::LiuQuartic, 3, 1.42, dp).stable());
    BOOST_TEST(stabilityOf(KernelType::WendlandC2, 3, 1.42, dp).growthRate(m, rho, p) == 0.0);
}
