// Laminar viscosity: start-up of plane Poiseuille flow (Morris et al. 1997), periodic in x,
// driven by a body force between no-slip walls at y = 0 and y = L, against the analytic
// series at the centreline.
#define BOOST_TEST_MODULE sphPoiseuille
#include "SphTestSupport.hpp"

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

namespace {

/// u(y, t) for a fluid at rest at t = 0 between walls at 0 and L, body force F (m/s2).
double poiseuille(double y, double t, double L, double nu, double F)
{
    double u = F / (2 * nu) * y * (L - y);
    for (int n = 0; n < 200; ++n) {
        const double k = 2 * n + 1;
        u -= 4 * F * L * L / (nu * std::pow(M_PI, 3) * k * k * k) * std::sin(M_PI * y * k / L) *
             std::exp(-k * k * M_PI * M_PI * nu * t / (L * L));
    }
    return u;
}

} // namespace

BOOST_AUTO_TEST_CASE(startUpOfPlanePoiseuilleFlow)
{
    const double dp = 1e-3;
    const int rows = 29, columns = 8, layers = 3;
    const double L = (rows + 1) * dp;    // walls (first boundary layer) at y = 0 and y = L
    const double nu = 1e-4, uMax = 0.01; // steady centreline speed F L^2 / (8 nu)
    const double F = 8 * nu * uMax / (L * L);
    const Channel2D channel(dp, columns, rows, layers, nu, F);
    auto solver = makeParticleSolver(backendUnderTest(), channel.settings, channel.particles);

    const double tScale = L * L / nu; // 9 s
    double t = 0;
    int checks = 0;
    for (double tCheck : {0.02 * tScale, 0.05 * tScale, 0.1 * tScale, 0.2 * tScale, 0.4 * tScale}) {
        while (t < tCheck - 1e-12) {
            const double dt = std::min(solver->stableDeltaT(0.4), tCheck - t);
            const StepReport r = solver->step(dt);
            BOOST_REQUIRE(r.finite);
            t += dt;
        }
        ParticleSet out;
        solver->download(out);
        double sum = 0, vy = 0;
        int n = 0;
        for (std::size_t i = 0; i < out.size(); ++i) {
            if (!out.isFluid(i)) continue;
            vy = std::max(vy, double(std::abs(out.uy[i])));
            if (std::abs(out.y[i] - 0.5 * L) < 0.5 * dp) {
                sum += out.ux[i];
                ++n;
            }
        }
        BOOST_REQUIRE(n > 0);
        const double u = sum / n, exact = poiseuille(0.5 * L, t, L, nu, F);
        BOOST_TEST_MESSAGE("t = " << t << " s: centreline " << u << " m/s, analytic " << exact);
        BOOST_TEST(std::abs(u - exact) < 0.05 * exact);
        BOOST_TEST(vy < 0.01 * exact); // the flow stays parallel
        ++checks;
    }
    BOOST_TEST(checks == 5);
}
