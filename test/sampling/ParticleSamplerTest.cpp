// Tests of the kernel sampling: Shepard interpolation, the dry test, wall probes, interface
// heights, the surge front with splashes, and the cell grid against brute force.
#define BOOST_TEST_MODULE sampling
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "LatticeCases.hpp"
#include "sampling/ParticleSampler.hpp"
#include "sph/SolverSetup.hpp"

using namespace pcisph;
using namespace pcisph::test;

namespace {
double linearField(Vec3 x) { return 100 + 2000 * x.x - 3000 * x.y + 500 * x.z; }
} // namespace

BOOST_AUTO_TEST_CASE(grid_finds_what_brute_force_finds)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    ParticleSet ps;
    for (int i = 0; i < 2000; ++i)
        ps.push_back({u(rng), u(rng), u(rng)}, {}, 0, 1000, i % 3 ? ParticleType::fluid : ParticleType::boundary, i);
    ps.push_back({50, 0, 0}, {}, 0, 1000, ParticleType::fluid, 2000); // a runaway particle
    const ParticleGrid grid(ps, ParticleType::fluid, 0.1);
    for (int q = 0; q < 50; ++q) {
        const Vec3 x{1.2 * u(rng), 1.2 * u(rng), 1.2 * u(rng)};
        const double r = 0.05 + 0.2 * std::abs(u(rng));
        std::set<std::size_t> found, expected;
        grid.forEachWithin(x, r, [&](std::size_t j, double d) {
            BOOST_TEST(std::abs(d - norm(ps.position(j) - x)) < 1e-12);
            found.insert(j);
        });
        for (std::size_t j = 0; j < ps.size(); ++j)
            if (ps.isFluid(j) && norm(ps.position(j) - x) <= r) expected.insert(j);
        BOOST_TEST(found == expected);
    }
}

BOOST_AUTO_TEST_CASE(bodies_by_cells_are_the_bodies_by_pairs)
{
    // Points scattered near the density where clusters join up, in 2D and 3D: the bodies
    // the grid finds cell by cell are exactly those of linking every pair within `link`.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (int dimension : {2, 3}) {
        const double link = dimension == 2 ? 0.03 : 0.09;
        ParticleSet ps;
        for (int i = 0; i < 1500; ++i)
            ps.push_back({u(rng), u(rng), dimension == 3 ? u(rng) : 0.0}, {}, 0, 1000, ParticleType::fluid, i);
        const ParticleGrid grid(ps, ParticleType::fluid, link / std::sqrt(3.0) * (1 - 1e-9));
        const std::vector<std::size_t> label = grid.bodies(link);
        BOOST_REQUIRE(label.size() == ps.size());
        // Brute force: disjoint sets over every pair.
        std::vector<std::size_t> parent(ps.size());
        for (std::size_t i = 0; i < ps.size(); ++i) parent[i] = i;
        auto find = [&](std::size_t i) {
            while (parent[i] != i) i = parent[i] = parent[parent[i]];
            return i;
        };
        for (std::size_t i = 0; i < ps.size(); ++i)
            for (std::size_t j = i + 1; j < ps.size(); ++j)
                if (norm(ps.position(i) - ps.position(j)) <= link) parent[find(i)] = find(j);
        // The same partition: equal labels exactly where the roots are equal.
        const auto& members = grid.members();
        std::map<std::size_t, std::size_t> rootOfLabel, labelOfRoot;
        for (std::size_t m = 0; m < members.size(); ++m) {
            const std::size_t r = find(members[m]);
            BOOST_TEST(rootOfLabel.emplace(label[m], r).first->second == r);
            BOOST_TEST(labelOfRoot.emplace(r, label[m]).first->second == label[m]);
        }
        BOOST_TEST_MESSAGE(dimension << "D: " << labelOfRoot.size() << " bodies");
        BOOST_TEST(labelOfRoot.size() > 20u);   // many bodies ...
        BOOST_TEST(labelOfRoot.size() < 1000u); // ... most of them of several points
    }
    // Cells larger than link / sqrt(3): no labels, the caller links pair by pair.
    ParticleSet two;
    two.push_back({0, 0, 0}, {}, 0, 1000, ParticleType::fluid, 0);
    two.push_back({1, 0, 0}, {}, 0, 1000, ParticleType::fluid, 1);
    BOOST_TEST(ParticleGrid(two, ParticleType::fluid, 0.1).bodies(0.1).empty());
}

BOOST_AUTO_TEST_CASE(lattice_mass_gives_rest_density)
{
    for (int dim : {2, 3}) {
        const SampleContext c = context(dim, 0.02);
        const ParticleSet ps = fluidBlock(c, dim == 2 ? 12 : 8, [](Vec3) { return 0.0; });
        ParticleSet summed = ps;
        sumDensities(summed, c);
        // the centre particle has a full neighbourhood
        const long n = dim == 2 ? 12 : 8;
        const std::size_t centre = dim == 2 ? std::size_t((n / 2) * (n + 1) + n / 2)
                                            : std::size_t(((n / 2) * (n + 1) + n / 2) * (n + 1) + n / 2);
        BOOST_TEST(std::abs(summed.rho[centre] - c.rho0) < 1e-3);
        // and the mass is close to rho0 dp^D (the lattice sum approximates the integral)
        BOOST_TEST(std::abs(c.mass() / (c.rho0 * std::pow(c.dp, dim)) - 1) < 0.03);
    }
}

BOOST_AUTO_TEST_CASE(shepard_interpolates_linear_fields_on_a_lattice)
{
    for (int dim : {2, 3}) {
        const SampleContext c = context(dim, 0.01);
        const long n = dim == 2 ? 20 : 10;
        const ParticleSet ps = fluidBlock(c, n, linearField);
        const ParticleSampler sampler(ps, c);
        const double mid = 0.5 * n * c.dp, dp = c.dp;
        // Nodes, cell centres and edge midpoints: the neighbourhood is symmetric about the
        // point, so the Shepard sum is exact for a linear field (to float storage).
        std::vector<Vec3> symmetric{
            {mid, mid, 0}, {mid + dp / 2, mid + dp / 2, 0}, {mid + dp / 2, mid, 0}, {mid - dp, mid + 2 * dp, 0}};
        if (dim == 3)
            for (Vec3& x : symmetric) x.z = mid + (x.x > mid ? dp / 2 : 0);
        for (const Vec3& x : symmetric) {
            const PointSample s = sampler.sample(x);
            BOOST_TEST_CONTEXT("dim " << dim << " at " << x)
            {
                BOOST_TEST(s.wet);
                BOOST_TEST(std::abs(s.kernelSum - 1) < 0.05);
                BOOST_TEST(std::abs(s.p - linearField(x)) < 1e-3);
                BOOST_TEST(std::abs(s.U.x - linearField(x)) < 1e-3);
                BOOST_TEST(std::abs(s.U.y - 2 * linearField(x)) < 2e-3);
                BOOST_TEST(std::abs(s.rho - c.rho0) < 1e-3);
            }
        }
        // Anywhere inside: the lattice sums are not symmetric about the point, and the error
        // stays within 2 % of the change over one spacing (0.6 Pa here; about 0.45 seen).
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-2 * dp, 2 * dp);
        for (int q = 0; q < 40; ++q) {
            Vec3 x{mid + u(rng), mid + u(rng), dim == 3 ? mid + u(rng) : 0.0};
            const PointSample s = sampler.sample(x);
            BOOST_TEST(std::abs(s.p - linearField(x)) < 0.02 * 3000 * dp);
        }
    }
}

BOOST_AUTO_TEST_CASE(a_dry_probe_is_nan_never_zero)
{
    const SampleContext c = context(2, 0.01);
    const ParticleSet ps = fluidBlock(c, 20, linearField);
    const ParticleSampler sampler(ps, c);
    const double top = 20 * c.dp;
    // Far away: no particle in the support at all.
    const PointSample far = sampler.sample({0.1, top + 3 * c.h, 0});
    BOOST_TEST(!far.wet);
    BOOST_TEST(far.kernelSum == 0);
    BOOST_TEST(std::isnan(far.p));
    BOOST_TEST(std::isnan(far.rho));
    BOOST_TEST(std::isnan(far.U.x));
    // Just above the surface: a few particles reach, but the kernel sum is under the
    // threshold, so it is dry too (not an average of the few particles).
    const PointSample spray = sampler.sample({0.1, top + 1.5 * c.h, 0});
    BOOST_TEST(spray.kernelSum > 0);
    BOOST_TEST(spray.kernelSum < 0.5);
    BOOST_TEST(std::isnan(spray.p));
    // The threshold is the user's.
    const PointSample lenient = sampler.sample({0.1, top + 1.5 * c.h, 0}, spray.kernelSum / 2);
    BOOST_TEST(lenient.wet);
    BOOST_TEST(std::isfinite(lenient.p));
    // Inside the top layer it is wet.
    BOOST_TEST(sampler.sample({0.1, top, 0}).wet);
}

BOOST_AUTO_TEST_CASE(a_probe_on_a_wall_is_wet_under_water_and_dry_in_air)
{
    for (int dim : {2, 3}) {
        const SampleContext c = context(dim, 0.02);
        const double width = dim == 2 ? 1.0 : 0.4, depth = dim == 2 ? 0.4 : 0.2;
        const ParticleSet ps = restingLayer(c, width, depth);
        const ParticleSampler sampler(ps, c);
        auto at = [&](double x, double height) { return dim == 2 ? Vec3{x, height, 0} : Vec3{x, width / 2, height}; };
        BOOST_TEST_CONTEXT("dim " << dim)
        {
            // On the floor under the water: half the support is wall, the fluid kernel sum
            // alone is about 0.5 (a plain threshold would call it dry); the wetness is about
            // 0.8 (0.82 in 2D, 0.78 in 3D on this lattice), well above the threshold.
            const PointSample floor = sampler.sample(at(width / 2, 0));
            BOOST_TEST(floor.kernelSum < 0.6);
            BOOST_TEST(floor.boundarySum > 0.4);
            BOOST_TEST(floor.wetness > 0.7);
            BOOST_TEST(floor.wet);
            // Its pressure is the Shepard average of the fluid next to the wall: between the
            // hydrostatic pressures at the wall and at 2h above it.
            const double g = 9.81, rho0 = c.rho0;
            BOOST_TEST(floor.p < rho0 * g * depth);
            BOOST_TEST(floor.p > rho0 * g * (depth - 2 * c.h));
            // On the floor beyond the water (more than 2h from it): dry, though the wall is there.
            const PointSample dry = sampler.sample(at(width + 2 * c.dp + 2 * c.h, 0));
            BOOST_TEST(dry.boundarySum > 0.4);
            BOOST_TEST(!dry.wet);
            BOOST_TEST(std::isnan(dry.p));
        }
    }
}

BOOST_AUTO_TEST_CASE(interface_height_of_a_resting_layer_is_its_depth)
{
    for (int dim : {2, 3}) {
        const double dp = dim == 2 ? 0.02 : 0.04;
        const SampleContext c = context(dim, dp);
        const double width = dim == 2 ? 1.0 : 0.6, depth = dim == 2 ? 0.3 : 0.24;
        const ParticleSet ps = restingLayer(c, width, depth);
        const ParticleSampler sampler(ps, c);
        const Vec3 up = sampler.up();
        for (double locHeight : {0.0, 0.1, depth + 0.2}) {
            const Vec3 loc = dim == 2 ? Vec3{0.37, locHeight, 0} : Vec3{0.29, 0.31, locHeight};
            const InterfaceHeight ih = sampler.interfaceHeight(loc, up);
            BOOST_TEST_CONTEXT("dim " << dim << " location " << loc)
            {
                // within dp/10 on these lattices (0.09 dp in 2D, 0.01 dp in 3D seen)
                BOOST_TEST(std::abs(ih.hB - depth) < 0.25 * dp);
                // hB counts from dp/2 above the floor's first layer (the top of its cell)
                BOOST_TEST(std::abs(ih.hL - (ih.hB + 0.5 * dp - locHeight)) < 1e-9);
                BOOST_TEST(std::abs(dot(ih.position, up) - (ih.hB + 0.5 * dp)) < 1e-9);
            }
        }
        // A location on the floor's surface, a rounding error below it: the same floor.
        const Vec3 onFloor = dim == 2 ? Vec3{0.37, -1e-6, 0} : Vec3{0.29, 0.31, -1e-6};
        BOOST_TEST(std::abs(sampler.interfaceHeight(onFloor, up).hB - depth) < 0.25 * dp);
        // A dry spot beyond the water: no height.
        const Vec3 beyond = dim == 2 ? Vec3{width + 0.07, 0.1, 0} : Vec3{width + 0.07, 0.3, 0.1};
        BOOST_TEST(sampler.interfaceHeight(beyond, up).hB < 0.05 * dp);
    }
}

BOOST_AUTO_TEST_CASE(interface_height_follows_the_depth)
{
    // Two depths side by side: each line sees its own.
    const SampleContext c = context(2, 0.02);
    ParticleSet ps = restingLayer(c, 1.0, 0.2);
    const ParticleSet deep = restingLayer(c, 1.0, 0.5);
    ParticleSet both;
    both.dimension = 2;
    both.dp = c.dp;
    both.h = c.h;
    for (std::size_t i = 0; i < deep.size(); ++i)
        if (deep.position(i).x > 0.5 || !deep.isFluid(i))
            both.push_back(deep.position(i), {}, deep.p[i], deep.rho[i], ParticleType(deep.type[i]), deep.id[i]);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i) && ps.position(i).x <= 0.5)
            both.push_back(ps.position(i), {}, ps.p[i], ps.rho[i], ParticleType::fluid, ps.id[i]);
    sumDensities(both, c);
    const ParticleSampler sampler(both, c);
    BOOST_TEST(std::abs(sampler.interfaceHeight({0.2, 0.05, 0}, {0, 1, 0}).hB - 0.2) < 0.01);
    BOOST_TEST(std::abs(sampler.interfaceHeight({0.8, 0.05, 0}, {0, 1, 0}).hB - 0.5) < 0.01);
}

namespace {
/// A 2D collapsing column, frozen: a wedge of water on the floor against the left wall
/// (x = 0), height H at the wall falling to 0 at x = L, on the lattice of spacing dp.
ParticleSet wedge(const SampleContext& c, double H, double L)
{
    ParticleSet ps;
    ps.dimension = 2;
    ps.dp = c.dp;
    ps.h = c.h;
    std::int64_t id = 0;
    const double dp = c.dp;
    for (long i = 1; i * dp <= L + 1e-9; ++i)
        for (long j = 1; j * dp <= H * (1 - (i - 1) * dp / L) + 1e-9; ++j)
            ps.push_back({i * dp, j * dp, 0}, {}, 0, 1000, ParticleType::fluid, id++);
    for (long i = -3; i * dp <= 2 * L; ++i)
        for (long j = -3; j <= 0; ++j) ps.push_back({i * dp, j * dp, 0}, {}, 0, 1000, ParticleType::boundary, id++);
    return ps;
}
} // namespace

BOOST_AUTO_TEST_CASE(surge_front_ignores_a_detached_splash)
{
    const SampleContext c = context(2, 0.25);
    ParticleSet ps = wedge(c, 20, 40);
    double front = 0, height = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i)) front = std::max(front, double(ps.x[i]));
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i) && ps.x[i] < 0.6) height = std::max(height, double(ps.y[i]));
    const std::size_t body = ps.count(ParticleType::fluid);

    SurgeFrontSettings settings;
    {
        const SurgeFront s = ParticleSampler(ps, c).surgeFront(settings);
        BOOST_TEST(std::abs(s.front - front) < 1e-6);
        BOOST_TEST(std::abs(s.columnHeight - height) < 1e-6);
        BOOST_TEST(s.detached == 0u);
        BOOST_TEST(s.mainBody == body);
    }
    // A splash of 12 particles 2 m ahead of the front and a drop 3 m above the column, each
    // in its own clump: a naive maximum would report both.
    std::int64_t id = 100000;
    for (int k = 0; k < 12; ++k)
        ps.push_back({front + 2 + 0.2 * (k % 4), 0.5 + 0.2 * (k / 4), 0}, {}, 0, 1000, ParticleType::fluid, id++);
    ps.push_back({0.25, height + 3, 0}, {}, 0, 1000, ParticleType::fluid, id++);
    ps.push_back({0.5, height + 3.2, 0}, {}, 0, 1000, ParticleType::fluid, id++);
    const SurgeFront s = ParticleSampler(ps, c).surgeFront(settings);
    BOOST_TEST(std::abs(s.front - front) < 1e-6);
    BOOST_TEST(std::abs(s.columnHeight - height) < 1e-6);
    BOOST_TEST(s.detached == 14u);
    BOOST_TEST(s.mainBody == body);

    // Linked to the body (a tongue of particles 1.2 dp apart reaching the splash), the
    // splash is part of the front.
    for (double x = front + 1.2 * c.dp; x < front + 2; x += 1.2 * c.dp)
        ps.push_back({x, c.dp, 0}, {}, 0, 1000, ParticleType::fluid, id++);
    const SurgeFront joined = ParticleSampler(ps, c).surgeFront(settings);
    BOOST_TEST(joined.front > front + 2.5);
    BOOST_TEST(joined.detached == 2u);
}

BOOST_AUTO_TEST_CASE(surge_front_of_the_initial_column_is_its_width)
{
    // The column of the paper: 25 x 25 m against the wall, on BlockParticles' lattice.
    const SampleContext c = context(2, 0.5);
    ParticleSet ps;
    ps.dimension = 2;
    std::int64_t id = 0;
    for (int i = 1; i <= 50; ++i)
        for (int j = 1; j <= 50; ++j) ps.push_back({i * 0.5, j * 0.5, 0}, {}, 0, 1000, ParticleType::fluid, id++);
    const SurgeFront s = ParticleSampler(ps, c).surgeFront({});
    BOOST_TEST(std::abs(s.front - 25) < 1e-6);
    BOOST_TEST(std::abs(s.columnHeight - 25) < 1e-6);
    // Flowing the other way (-x), measured from x = 25 + 0.5: the front is the wall side.
    SurgeFrontSettings left;
    left.direction = {-1, 0, 0};
    left.origin = {25.5, 0, 0};
    const SurgeFront l = ParticleSampler(ps, c).surgeFront(left);
    BOOST_TEST(std::abs(l.front - 25) < 1e-6);
}

BOOST_AUTO_TEST_CASE(lattice_mass_is_the_solvers_mass)
{
    // sampleGauges and the solver must use the same particle mass to the last bit, so that
    // the kernel sums (the dry test) agree.
    for (KernelType t : {KernelType::LiuQuartic, KernelType::cubicSpline, KernelType::WendlandC2})
        for (int dim : {2, 3}) {
            SphSettings s;
            s.dimension = dim;
            s.dp = 0.013;
            s.kernel = t;
            const SmoothingKernel k(t, dim, float(s.h()));
            BOOST_TEST(latticeParticleMass(k, s.dp, s.rho0) == calibratedMass(s, latticePrototype(k, dim, s.dp)));
        }
}

BOOST_AUTO_TEST_CASE(sampling_a_region_gives_the_same_values_as_sampling_everything)
{
    const SampleContext c = context(3, 0.04);
    ParticleSet ps = restingLayer(c, 0.6, 0.24);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> jitter(-0.004f, 0.004f);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i)) ps.x[i] += jitter(rng), ps.z[i] += jitter(rng), ps.p[i] += 100 * jitter(rng);
    const std::vector<Vec3> probes{{0.3, 0.3, 0.1}, {0.05, 0.5, 0.0}, {0.5, 0.2, 0.3}};
    const std::vector<Vec3> lines{{0.29, 0.31, 0.1}, {0.55, 0.1, 0}};
    const ParticleSampler all(ps, c);
    std::vector<Box> region;
    for (const Vec3& x : probes) region.push_back(all.pointBox(x));
    for (const Vec3& x : lines) region.push_back(ParticleSampler::columnBox(x, all.up(), 2 * c.h));
    const ParticleSampler some(ps, c, region);
    for (const Vec3& x : probes) {
        const PointSample a = all.sample(x), b = some.sample(x);
        BOOST_TEST(a.kernelSum == b.kernelSum);
        BOOST_TEST(a.boundarySum == b.boundarySum);
        BOOST_TEST((a.p == b.p || (std::isnan(a.p) && std::isnan(b.p))));
    }
    for (const Vec3& x : lines) {
        BOOST_TEST(all.interfaceHeight(x, all.up()).hB == some.interfaceHeight(x, all.up()).hB);
        BOOST_TEST(all.interfaceHeight(x, all.up()).hB > 0.2);
    }
    // and binned only a part of the set
    const ParticleGrid full(ps, ParticleType::fluid, 2 * c.h);
    const ParticleGrid part(ps, ParticleType::fluid, 2 * c.h, region);
    BOOST_TEST(part.size() < full.size() / 2);
    for (std::size_t i : full.members()) {
        bool inside = false;
        for (const Box& b : region) {
            const Vec3 x = ps.position(i);
            inside = inside || (x.x >= b.lo.x && x.x <= b.hi.x && x.y >= b.lo.y && x.y <= b.hi.y && x.z >= b.lo.z &&
                                x.z <= b.hi.z);
        }
        if (inside) {
            bool binned = false;
            part.forEachWithin(ps.position(i), 0.0, [&](std::size_t j, double) { binned = binned || j == i; });
            BOOST_TEST(binned);
        }
    }
}

BOOST_AUTO_TEST_CASE(probes_on_a_vertical_wall_see_the_water_beside_them)
{
    // 3D: water of depth 0.2 m against a wall at x = 0 on a floor at z = 0, as the MARIN
    // sensors sit on the box face. Probes on the wall face below the surface are wet with
    // the hydrostatic pressure of their height (within the change over 2h); above, dry.
    const SampleContext c = context(3, 0.02);
    const double dp = c.dp, depth = 0.2, width = 0.3;
    ParticleSet ps;
    ps.dimension = 3;
    ps.dp = dp;
    ps.h = c.h;
    std::int64_t id = 0;
    const long n = std::lround(width / dp), nd = std::lround(depth / dp);
    for (long k = 1; k <= nd; ++k)
        for (long j = 0; j <= n; ++j)
            for (long i = 1; i <= n; ++i)
                ps.push_back({i * dp, j * dp, k * dp}, {}, float(c.rho0 * 9.81 * (depth - k * dp)), float(c.rho0),
                             ParticleType::fluid, id++);
    for (long k = -3; k <= 2 * nd; ++k)
        for (long j = -4; j <= n + 4; ++j)
            for (long i = -3; i <= n + 4; ++i)
                if (k <= 0 || i <= 0)
                    ps.push_back({i * dp, j * dp, k * dp}, {}, 0, float(c.rho0), ParticleType::boundary, id++);
    sumDensities(ps, c);
    const ParticleSampler sampler(ps, c);
    for (double z : {0.05, 0.1, 0.15}) {
        const PointSample s = sampler.sample({0, width / 2, z});
        BOOST_TEST_CONTEXT("z " << z)
        {
            BOOST_TEST(s.kernelSum < 0.3); // a plain kernel-sum threshold would call it dry
            BOOST_TEST(s.wetness > 0.9);
            BOOST_TEST(s.wet);
            BOOST_TEST(std::abs(s.p - c.rho0 * 9.81 * (depth - z)) < c.rho0 * 9.81 * 2 * c.h);
        }
    }
    // Half a spacing above the corner of wall and floor, where nine tenths of the support
    // are wall: still wet (in the corner itself it reads dry, see ParticleSampler.hpp).
    const PointSample corner = sampler.sample({0, width / 2, dp / 2});
    BOOST_TEST(corner.boundarySum > 0.85);
    BOOST_TEST(corner.wet, "S " << corner.kernelSum << " B " << corner.boundarySum);
    BOOST_TEST(std::abs(corner.p - c.rho0 * 9.81 * depth) < c.rho0 * 9.81 * 2 * c.h);
    // On the wall above the water: dry.
    BOOST_TEST(!sampler.sample({0, width / 2, depth + 2 * c.h + dp}).wet);
    BOOST_TEST(std::isnan(sampler.sample({0, width / 2, depth + 2 * c.h + dp}).p));
}
