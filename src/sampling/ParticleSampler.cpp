// ParticleSampler: Shepard-corrected kernel interpolation, the dry test with wall
// renormalisation, free-surface heights along lines, and the dam-break surge front.
#include "sampling/ParticleSampler.hpp"
#include "sampling/UnionFind.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcisph {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// The smallest fluid-accessible fraction of a support that wetness divides by: a point
/// deep inside a wall would otherwise turn a stray fluid particle into "wet".
constexpr double minFreeFraction = 0.1;

Vec3 normalised(Vec3 v) { return v / norm(v); }

using OnLine = LineNeighbours::OnLine;

/// sum_j W(|x - x_j|) over the particles of `near` (sorted by s) within the support of the
/// point at s on the line. Points come in increasing s: `first` is the first particle
/// not yet left behind, kept between calls.
double kernelSumOnLine(const std::vector<OnLine>& near, std::size_t& first, double s, double support,
                       const SmoothingKernel& kernel)
{
    while (first < near.size() && near[first].s < s - support) ++first;
    const double support2 = support * support;
    double sum = 0;
    for (std::size_t j = first; j < near.size() && near[j].s <= s + support; ++j) {
        const double ds = s - near[j].s;
        const double r2 = near[j].across2 + ds * ds;
        if (r2 <= support2) sum += kernel.W(float(std::sqrt(r2)));
    }
    return sum;
}

} // namespace

ParticleSampler::ParticleSampler(const ParticleSet& particles, const SampleContext& context,
                                 const std::vector<Box>& region)
    : particles_(&particles), context_(context), kernel_(context.smoothingKernel()), mass_(context.mass()),
      support_(kernel_.support()), cellVolume_(std::pow(context.dp, context.dimension)),
      fluid_(particles, ParticleType::fluid, support_, region),
      boundary_(particles, ParticleType::boundary, support_, region)
{
}

Box ParticleSampler::columnBox(Vec3 location, Vec3 up, double radius)
{
    constexpr double inf = std::numeric_limits<double>::infinity();
    up = normalised(up);
    int axis = -1;
    for (int a = 0; a < 3; ++a)
        if (std::abs(std::abs(up[a]) - 1) < 1e-12) axis = a;
    Box b{{-inf, -inf, -inf}, {inf, inf, inf}};
    if (axis < 0) return b;
    for (int a = 0; a < 3; ++a)
        if (a != axis) {
            b.lo[a] = location[a] - radius;
            b.hi[a] = location[a] + radius;
        }
    return b;
}

Box ParticleSampler::pointBox(Vec3 x) const
{
    const Vec3 r{support_, support_, support_};
    Box b{inPlane(x) - r, inPlane(x) + r};
    if (context_.dimension == 2) {
        b.lo.z = -std::numeric_limits<double>::infinity();
        b.hi.z = std::numeric_limits<double>::infinity();
    }
    return b;
}

Vec3 ParticleSampler::inPlane(Vec3 x) const
{
    if (context_.dimension == 2) x.z = 0;
    return x;
}

Vec3 ParticleSampler::up() const
{
    const double g = norm(context_.g);
    if (g > 0) return -context_.g / g;
    return context_.dimension == 2 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
}

PointSample ParticleSampler::sample(Vec3 x, double dryThreshold) const
{
    return pointSample(pointSums(x), dryThreshold);
}

PointSums ParticleSampler::pointSums(Vec3 x) const
{
    x = inPlane(x);
    const ParticleSet& ps = *particles_;
    PointSums s;
    fluid_.forEachWithin(x, support_, [&](std::size_t j, double r) {
        // A zero or negative density in a file would give an infinite volume; take rho0.
        const double rhoJ = ps.rho[j] > 0 ? double(ps.rho[j]) : context_.rho0;
        const double vw = mass_ / rhoJ * double(kernel_.W(float(r)));
        s.kernelSum += vw;
        s.p += vw * ps.p[j];
        s.rho += vw * ps.rho[j];
        s.U = s.U + vw * ps.velocity(j);
    });
    boundary_.forEachWithin(x, support_,
                            [&](std::size_t, double r) { s.boundarySum += cellVolume_ * double(kernel_.W(float(r))); });
    return s;
}

PointSample ParticleSampler::pointSample(const PointSums& sums, double dryThreshold)
{
    PointSample s;
    s.kernelSum = sums.kernelSum;
    s.boundarySum = sums.boundarySum;
    s.wetness = s.kernelSum / std::max(1.0 - s.boundarySum, minFreeFraction);
    s.wet = s.kernelSum > 0 && s.wetness >= dryThreshold;
    if (s.wet) {
        s.p = sums.p / s.kernelSum;
        s.rho = sums.rho / s.kernelSum;
        s.U = sums.U / s.kernelSum;
    } else {
        s.p = s.rho = nan;
        s.U = {nan, nan, nan};
    }
    return s;
}

double ParticleSampler::liquidFraction(Vec3 x) const
{
    x = inPlane(x);
    double fluidW = 0, boundaryW = 0;
    fluid_.forEachWithin(x, support_, [&](std::size_t, double r) { fluidW += kernel_.W(float(r)); });
    boundary_.forEachWithin(x, support_, [&](std::size_t, double r) { boundaryW += kernel_.W(float(r)); });
    const double free = std::max(1.0 - cellVolume_ * boundaryW, minFreeFraction);
    return std::min(1.0, cellVolume_ * fluidW / free);
}

InterfaceHeight ParticleSampler::interfaceHeight(Vec3 location, Vec3 up) const
{
    location = inPlane(location);
    LineNeighbours near = lineNeighbours(location, up);
    const LinePoints points = linePoints(near.extent, context_.dp, support_);
    std::vector<double> fluidW, boundaryW;
    lineSums(near, points, fluidW, boundaryW);
    return interfaceFrom(location, up, points, fluidW.data(), boundaryW.data(), cellVolume_);
}

LineNeighbours ParticleSampler::lineNeighbours(Vec3 location, Vec3 up) const
{
    location = inPlane(location);
    up = normalised(up);
    const ParticleSet& ps = *particles_;
    const double dp = context_.dp;

    // Where the line starts: the top of the cell of the highest wall particle below the
    // location (the first layer lies on the wall surface and owns the half cell above it,
    // see BlockParticles.hpp), else the bottom of the whole set.
    // Particles near the line: s along it from the location, and their distance from it.
    auto alongAndAcross = [&](std::size_t i, double& s) {
        const Vec3 d = inPlane(ps.position(i)) - location;
        s = dot(d, up);
        return norm(d - s * up);
    };
    LineNeighbours near;
    LineExtent& e = near.extent;
    boundary_.forEachInCellsOf(columnBox(location, up, dp), [&](std::size_t b) {
        double s;
        if (alongAndAcross(b, s) > dp) return;
        e.lowest = std::min(e.lowest, s);
        // At or below the location; a location on the wall's surface counts it even when
        // the float positions put the first layer a hair above.
        if (s <= 0.25 * dp) e.wall = std::max(e.wall, s);
    });
    // The top of the water near the line: nothing is integrated above it. The particles
    // within 2h of the line, sorted along it (lineSums), are all the liquid fraction reads:
    // each point of the integral then visits the few within 2h of it along the line.
    fluid_.forEachInCellsOf(columnBox(location, up, support_), [&](std::size_t j) {
        double s;
        const double across = alongAndAcross(j, s);
        if (across > support_) return;
        e.lowest = std::min(e.lowest, s);
        e.top = std::max(e.top, s);
        near.fluid.push_back({s, across * across});
    });
    boundary_.forEachInCellsOf(columnBox(location, up, support_), [&](std::size_t b) {
        double s;
        const double across = alongAndAcross(b, s);
        if (across <= support_) near.boundary.push_back({s, across * across});
    });
    return near;
}

LinePoints ParticleSampler::linePoints(const LineExtent& e, double dp, double support)
{
    LinePoints points;
    const double top = e.top + support;
    double start = e.wall;
    if (std::isfinite(start)) start += 0.5 * dp;
    else start = std::isfinite(e.lowest) ? std::min(e.lowest, 0.0) : 0.0;
    points.start = start;
    // The integral of the liquid fraction, trapezoidal in steps of at most dp/4 (the
    // fraction varies over h, so this resolves the surface to well under dp/10).
    if (top > start) {
        points.intervals = std::max(1L, long(std::ceil((top - start) / (0.25 * dp))));
        points.step = (top - start) / double(points.intervals);
    }
    return points;
}

void ParticleSampler::lineSums(LineNeighbours& near, const LinePoints& points, std::vector<double>& fluidW,
                               std::vector<double>& boundaryW) const
{
    std::sort(near.fluid.begin(), near.fluid.end());
    std::sort(near.boundary.begin(), near.boundary.end());
    std::size_t fluidFirst = 0, boundaryFirst = 0;
    for (long i = 0; i < long(points.count()); ++i) {
        const double s = points.at(i);
        fluidW.push_back(kernelSumOnLine(near.fluid, fluidFirst, s, support_, kernel_));
        boundaryW.push_back(kernelSumOnLine(near.boundary, boundaryFirst, s, support_, kernel_));
    }
}

InterfaceHeight ParticleSampler::interfaceFrom(Vec3 location, Vec3 up, const LinePoints& points, const double* fluidW,
                                               const double* boundaryW, double cellVolume)
{
    up = normalised(up);
    // The liquid fraction at the line's point i, from the kernel sums there.
    auto fractionAt = [&](long i) {
        const double free = std::max(1.0 - cellVolume * boundaryW[i], minFreeFraction);
        return std::min(1.0, cellVolume * fluidW[i] / free);
    };
    double hB = 0;
    if (points.intervals > 0) {
        double previous = fractionAt(0);
        for (long i = 1; i <= points.intervals; ++i) {
            const double next = fractionAt(i);
            hB += 0.5 * (previous + next) * points.step;
            previous = next;
        }
    }
    InterfaceHeight result;
    result.hB = hB;
    result.hL = hB + points.start;
    result.position = location + result.hL * up;
    return result;
}

SurgeFront ParticleSampler::surgeFront(const SurgeFrontSettings& settings) const
{
    const ParticleSet& ps = *particles_;
    const double link = settings.linkDistance > 0 ? settings.linkDistance : 2.0 * context_.h;
    const double strip = settings.stripWidth > 0 ? settings.stripWidth : 2.0 * context_.h;
    const Vec3 dir = normalised(settings.direction);
    const Vec3 upward = up();

    SurgeFront result;
    const std::vector<std::size_t>& fluid = fluid_.members();
    if (fluid.empty()) {
        result.front = result.columnHeight = nan;
        return result;
    }

    // The body of each fluid particle (an index into ps): by cells of edge link / sqrt(3),
    // else, when a runaway splash made the grid's cells larger, particle by particle.
    const ParticleGrid byBodies(ps, ParticleType::fluid, link / std::sqrt(3.0) * (1 - 1e-9));
    const std::vector<std::size_t>& members = byBodies.members();
    std::vector<std::size_t> body(ps.size(), std::numeric_limits<std::size_t>::max());
    const std::vector<std::size_t> cellBodies = byBodies.bodies(link);
    if (!cellBodies.empty()) {
        for (std::size_t m = 0; m < members.size(); ++m) body[members[m]] = cellBodies[m];
    } else {
        UnionFind bodies(ps.size());
        for (std::size_t i : fluid) {
            fluid_.forEachWithin(ps.position(i), link, [&](std::size_t j, double) {
                if (j > i) bodies.unite(i, j);
            });
        }
        for (std::size_t i : fluid) body[i] = bodies.find(i);
    }
    std::vector<std::size_t> bodySize(ps.size(), 0);
    std::size_t mainRoot = body[fluid.front()];
    for (std::size_t i : fluid) {
        const std::size_t r = body[i];
        if (++bodySize[r] > bodySize[mainRoot] || (bodySize[r] == bodySize[mainRoot] && r < mainRoot)) mainRoot = r;
    }
    result.mainBody = bodySize[mainRoot];
    result.detached = fluid.size() - result.mainBody;

    double front = -std::numeric_limits<double>::infinity();
    double rear = std::numeric_limits<double>::infinity();
    for (std::size_t i : fluid) {
        if (body[i] != mainRoot) continue;
        const double s = dot(inPlane(ps.position(i)) - settings.origin, dir);
        front = std::max(front, s);
        rear = std::min(rear, s);
    }
    double height = -std::numeric_limits<double>::infinity();
    for (std::size_t i : fluid) {
        if (body[i] != mainRoot) continue;
        const Vec3 d = inPlane(ps.position(i)) - settings.origin;
        if (dot(d, dir) <= rear + strip) height = std::max(height, dot(d, upward));
    }
    result.front = front;
    result.columnHeight = height;
    return result;
}

} // namespace pcisph
