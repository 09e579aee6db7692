// ParticleSampler: kernel interpolation of particle fields at arbitrary points with Shepard
// correction, the dry test, free-surface heights along lines and the surge front of a dam
// break, all on a host particle set.
//
// Definitions (V_j = m / rho_j, W_j = W(|x - x_j|), sums over fluid particles j):
//   kernel sum   S(x)   = sum_j V_j W_j                 (about 1 inside the fluid)
//   value        f(x)   = sum_j f_j V_j W_j / S(x)      (Shepard: exact for constants, and
//                                                        for linear fields on a full lattice)
//   boundary sum B(x)   = sum_b dp^D W_b over boundary particles b
//   wetness      w(x)   = S(x) / max(1 - B(x), 0.1)
// A point is dry when w(x) < dryThreshold (default 0.5) and then every value is NaN.
// Away from walls B = 0 and w = S. Walls: a point on a wall (the MARIN pressure sensors sit
// on the box faces) has at most half a support of fluid, S ~ 0.2 (3D) to 0.5 (2D) even
// under deep water, since the wall's first layer lies on its surface and owns the half
// cell in front of it; the boundary particles fill the rest (S + B ~ 1), so w ~ 1 there.
// The floor 0.1 keeps a stray drop near a point inside a wall from making it wet; it also
// makes a point exactly in a concave corner of two walls read dry (w ~ 0.35 in 3D): put
// such a probe half a spacing off the corner. The fluid fraction of
// the part of the support that is not wall is what the threshold is compared with, so no
// probe has to be marked or moved: its value is the Shepard average of the fluid particles
// within 2h, on the fluid side of the wall. A boundary particle's volume is the lattice cell
// it stands for, dp^D (its density carries the wall pressure, not its volume).
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "core/Vec3.hpp"
#include "core/particles/ParticleSet.hpp"
#include "sampling/ParticleGrid.hpp"
#include "sampling/SampleContext.hpp"
#include "sph/kernels/SmoothingKernel.hpp"

namespace pcisph {

/// Kernel-interpolated fields at one point.
struct PointSample
{
    double kernelSum = 0;   ///< S(x), dimensionless
    double boundarySum = 0; ///< B(x), dimensionless
    double wetness = 0;     ///< w(x), dimensionless
    bool wet = false;       ///< w(x) >= dryThreshold
    double p = 0;           ///< Pa, NaN when dry
    double rho = 0;         ///< kg/m3, NaN when dry
    Vec3 U;                 ///< m/s, NaN when dry
};

/// The sums sample() reads at a point, over the fluid particles j within the support (V_j =
/// m / rho_j) and the boundary particles b: sums over any partition of the particles add up
/// to those over all of them (the ranks of a parallel run each add their own).
struct PointSums
{
    double kernelSum = 0;   ///< sum_j V_j W_j
    double p = 0;           ///< sum_j p_j V_j W_j, Pa
    double rho = 0;         ///< sum_j rho_j V_j W_j, kg/m3
    Vec3 U;                 ///< sum_j U_j V_j W_j, m/s
    double boundarySum = 0; ///< sum_b dp^D W_b
};

/// Where the particles near the line of interfaceHeight() lie along it (s from the
/// location, m): the highest boundary particle within dp of the line at or below the
/// location (wall), the lowest particle near it, the highest fluid particle within 2h of it.
/// Each is a maximum or a minimum over the particles: -inf or +inf when there is none.
struct LineExtent
{
    double wall = -std::numeric_limits<double>::infinity();
    double lowest = std::numeric_limits<double>::infinity();
    double top = -std::numeric_limits<double>::infinity();
};

/// The points at which interfaceHeight() integrates the liquid fraction along its line: from
/// `start` (s from the location, m) in `intervals` steps of `step` (m); none when the line
/// holds no water.
struct LinePoints
{
    double start = 0;
    double step = 0;
    long intervals = 0;
    std::size_t count() const { return intervals > 0 ? std::size_t(intervals) + 1 : 0; }
    double at(long i) const { return i == 0 ? start : start + double(i) * step; }
};

/// The particles within 2h of an interface line, by their place along it (s, m) and their
/// squared distance from it (m2), and the line's extent from them.
struct LineNeighbours
{
    struct OnLine
    {
        double s, across2;
        bool operator<(const OnLine& o) const { return s < o.s; }
    };
    std::vector<OnLine> fluid, boundary;
    LineExtent extent;
};

/// Free-surface height along a line (OpenFOAM's interfaceHeight).
struct InterfaceHeight
{
    double hB = 0; ///< height of the free surface above the boundary below the location, m
    double hL = 0; ///< height above the location itself (negative below it), m
    Vec3 position; ///< the interface point on the line, m
};

/// Settings of the surge front of a 2D dam break.
struct SurgeFrontSettings
{
    Vec3 direction{1, 0, 0}; ///< direction of the flow (normalised when used)
    Vec3 origin{0, 0, 0};    ///< front and height are measured from here, m
    double linkDistance = 0; ///< fluid particles closer than this belong to one body, m (0: the kernel support 2h)
    double stripWidth = 0;   ///< width of the strip next to the wall for the column height, m (0: 2h)
};

/// Front position and column height of a collapsing column.
struct SurgeFront
{
    double front = 0;         ///< largest coordinate of the main body along the direction, m
    double columnHeight = 0;  ///< highest point of the main body in the strip at the wall, m
    std::size_t mainBody = 0; ///< particles in the main body
    std::size_t detached = 0; ///< fluid particles in other bodies (splashes), ignored
};

class ParticleSampler
{
public:
    /// Builds cell grids (cell edge 2h) of the fluid and the boundary particles. The set must
    /// outlive the sampler. With a `region`, only the particles near its boxes are binned;
    /// then every sample point, with its support, and every interface line, with 2h around
    /// it, must lie inside the boxes (columnBox() gives a line's). surgeFront needs all.
    ParticleSampler(const ParticleSet& particles, const SampleContext& context, const std::vector<Box>& region = {});

    /// The box around the line through `location` along `up` within `radius` (m) of it,
    /// unbounded along the line when it runs along an axis, else unbounded everywhere.
    static Box columnBox(Vec3 location, Vec3 up, double radius);
    /// The box around a sample point within the kernel support of it (all z in 2D).
    Box pointBox(Vec3 x) const;

    /// The fields at x (in 2D, x.z is taken as 0): pointSample(pointSums(x)).
    PointSample sample(Vec3 x, double dryThreshold = 0.5) const;
    /// The sums over the set's particles near x that sample() reads.
    PointSums pointSums(Vec3 x) const;
    /// The fields from the sums of every particle near a point (of all ranks).
    static PointSample pointSample(const PointSums& sums, double dryThreshold);

    /// Liquid volume fraction at x in [0, 1]: sum_j dp^D W_j over fluid divided by
    /// max(1 - B(x), 0.1). Each particle counts with the lattice cell it stands for, not
    /// m/rho_j: the SPH density of a free-surface particle is low only for lack of
    /// neighbours, and with m/rho_j the fraction would overshoot below the surface; dp^D
    /// (rather than m/rho0) makes the mean over a lattice cell exactly 1.
    double liquidFraction(Vec3 x) const;

    /// The free surface on the line through `location` along `up` (unit vector). The line
    /// starts dp/2 above the highest boundary particle within dp of the line at or below
    /// the location (or less than dp/4 above it) (the wall's first layer lies on its surface and owns the half cell
    /// above it, so the fluid's cells begin there; else at the lowest particle near the
    /// line, or the location) and runs to 2h above the highest fluid particle within 2h of
    /// the line. hB is the integral of the liquid
    /// fraction along it, as OpenFOAM integrates alpha: the depth of water (its volume per
    /// unit area, spray included) above the wall. hL = hB minus the distance from the start
    /// to the location; position = start + hB up.
    InterfaceHeight interfaceHeight(Vec3 location, Vec3 up) const;
    /// interfaceHeight() in parts that sums and extremes over any partition of the particles
    /// combine into: the particles of the set near the line and its extent from them; the
    /// points of the integral from the extent of all the particles (dp the lattice spacing,
    /// support the kernel's, m); the kernel sums of the set's particles near the line at
    /// each point, sum_j W (fluid and boundary, one each a point, appended); the interface
    /// from the sums of all the particles (cellVolume dp^D). lineNeighbours takes `location`
    /// in the plane z = 0 in 2D, as interfaceHeight() does (interfaceFrom wants it so); each
    /// normalises `up`.
    LineNeighbours lineNeighbours(Vec3 location, Vec3 up) const;
    static LinePoints linePoints(const LineExtent& extent, double dp, double support);
    void lineSums(LineNeighbours& near, const LinePoints& points, std::vector<double>& fluidW,
                  std::vector<double>& boundaryW) const;
    static InterfaceHeight interfaceFrom(Vec3 location, Vec3 up, const LinePoints& points, const double* fluidW,
                                         const double* boundaryW, double cellVolume);

    /// Front and column height of the main body: fluid particles are linked when closer than
    /// linkDistance (default the kernel support 2h: a particle farther than that from every
    /// particle of the body no longer interacts with it; 1.5 dp, the lattice diagonal with
    /// some slack, cut the thin tongue at the tip of a 2D front into pieces and made the
    /// front jump back); the largest connected body is the main one, the others (splashes
    /// detached from it, the paper's rule) are ignored. front = max over the main body of
    /// (x - origin).direction; the wall is at the rearmost particle of the main body along
    /// the direction, and columnHeight = max of (x - origin).up over the main-body particles
    /// within stripWidth of it, up = -g/|g|. Particle centres: on the lattice of
    /// BlockParticles.hpp a column [0, a] x [0, H] against walls at 0 gives front a and
    /// height H at the start. NaN when there is no fluid.
    SurgeFront surgeFront(const SurgeFrontSettings& settings) const;

    const ParticleSet& particles() const { return *particles_; }
    const SampleContext& context() const { return context_; }
    double particleMass() const { return mass_; }
    /// -g/|g|; InputError-free: (0 1 0) in 2D and (0 0 1) in 3D when g is zero.
    Vec3 up() const;

private:
    Vec3 inPlane(Vec3 x) const;

    const ParticleSet* particles_;
    SampleContext context_;
    SmoothingKernel kernel_;
    double mass_;
    double support_;
    double cellVolume_; ///< dp^D, m^D
    ParticleGrid fluid_, boundary_;
};

} // namespace pcisph
