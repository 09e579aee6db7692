// The lattice particle mass (an interior particle of a full lattice has density rho0) and
// the kernel of a run's settings.
#include "sampling/SampleContext.hpp"

#include <cmath>
#include <stdexcept>

#include "sph/kernels/SmoothingKernel.hpp"

namespace pcisph {

double latticeParticleMass(const SmoothingKernel& kernel, double dp, double rho0)
{
    if (!(dp > 0)) throw std::invalid_argument("latticeParticleMass: dp must be positive");
    const double support = kernel.support();
    const int n = int(std::ceil(support / dp));
    const int nz = kernel.dimension == 3 ? n : 0;
    double sumW = 0;
    // The same nodes, order and rounding as the solver's lattice prototype, so that both
    // give the same mass to the last bit.
    for (int k = -nz; k <= nz; ++k)
        for (int j = -n; j <= n; ++j)
            for (int i = -n; i <= n; ++i) {
                const double r = norm(Vec3{i * dp, j * dp, k * dp});
                if (r < support) sumW += kernel.W(float(r));
            }
    return rho0 / sumW;
}

SmoothingKernel SampleContext::smoothingKernel() const
{
    return SmoothingKernel(kernelTypeFromName(kernel), dimension, float(h));
}

double SampleContext::mass() const
{
    return particleMass > 0 ? particleMass : latticeParticleMass(smoothingKernel(), dp, rho0);
}

} // namespace pcisph
