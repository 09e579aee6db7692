// NeighbourSearch through the solver: lists against an O(N^2) brute force (random and
// lattice sets in 2D and 3D, periodic wrap, boundary particles skipping boundary
// neighbours, an overflowing list that must regrow instead of dropping neighbours), the
// list's layout and the slots each lane reads; the reorder of the fluid alone against a
// full one; the removal of particles that leave the domain or enter a wall.
#define BOOST_TEST_MODULE sphNeighbours
#include "SphTestSupport.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "sph/SolverInspection.hpp"
#include "sph/physics/ParticleView.hpp"

using namespace pcisph;
using namespace pcisph::test;

BOOST_TEST_GLOBAL_FIXTURE(RequireBackend);

namespace {

using Lists = std::map<std::int64_t, std::set<std::int64_t>>;

/// The reference: every j != i within 2h (minimum image along periodic axes, period = the
/// domain length); boundary particles keep only fluid neighbours. Pairs within 1e-5 of the
/// support radius are ambiguous in float and left out of the comparison (`ambiguous`).
Lists bruteForce(const ParticleSet& ps, const SphSettings& s,
                 std::set<std::pair<std::int64_t, std::int64_t>>& ambiguous)
{
    const float support2 = float(2 * s.h()) * float(2 * s.h());
    Lists ref;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        ref[ps.id[i]];
        for (std::size_t j = 0; j < ps.size(); ++j) {
            if (i == j) continue;
            if (!ps.isFluid(i) && !ps.isFluid(j)) continue;
            float d[3] = {ps.x[i] - ps.x[j], ps.y[i] - ps.y[j], ps.z[i] - ps.z[j]};
            for (int a = 0; a < 3; ++a)
                if (s.periodic[a]) {
                    const float L = float(s.domainMax[a] - s.domainMin[a]);
                    d[a] -= L * std::rint(d[a] / L);
                }
            const float r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if (std::abs(r2 - support2) < 1e-5f * support2) ambiguous.insert({ps.id[i], ps.id[j]});
            else if (r2 < support2) ref[ps.id[i]].insert(ps.id[j]);
        }
    }
    return ref;
}

void compareWithBruteForce(ParticleSolver& solver, const SphSettings& s, std::size_t expectedPairs = 0)
{
    auto* inspect = dynamic_cast<SolverInspection*>(&solver);
    BOOST_REQUIRE(inspect);
    const auto lists = inspect->neighbourLists();
    ParticleSet ps;
    solver.download(ps);
    std::set<std::pair<std::int64_t, std::int64_t>> ambiguous;
    const Lists ref = bruteForce(ps, s, ambiguous);
    BOOST_TEST(lists.size() == ref.size());
    std::size_t pairs = 0, mismatches = 0;
    for (const auto& [id, nb] : lists) {
        std::set<std::int64_t> got(nb.begin(), nb.end());
        BOOST_TEST(got.size() == nb.size()); // no duplicates
        std::set<std::int64_t> expected = ref.at(id);
        for (auto it = got.begin(); it != got.end();) it = ambiguous.count({id, *it}) ? got.erase(it) : std::next(it);
        pairs += expected.size();
        if (got != expected && ++mismatches <= 5)
            BOOST_ERROR("particle " << id << ": " << got.size() << " neighbours, brute force " << expected.size());
    }
    BOOST_TEST(mismatches == 0u);
    if (expectedPairs) BOOST_TEST(pairs == expectedPairs);
    BOOST_TEST(pairs > 0u);
}

ParticleSet randomSet(int dimension, std::size_t n, double size, double boundaryFraction, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, size), b(0, 1);
    ParticleSet ps;
    ps.dimension = dimension;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 x{u(rng), u(rng), dimension == 3 ? u(rng) : 0};
        ps.push_back(x, {}, 0, 1000, b(rng) < boundaryFraction ? ParticleType::boundary : ParticleType::fluid,
                     std::int64_t(i) * 3 + 11);
    }
    return ps;
}

} // namespace

BOOST_AUTO_TEST_CASE(randomSets2Dand3D)
{
    for (int dim : {2, 3})
        for (int cellsPerSupport : {1, 2, 3}) {
            BOOST_TEST_INFO_SCOPE("dimension " << dim << ", cellsPerSupport " << cellsPerSupport);
            const double dp = 0.02;
            SphSettings s = testSettings(dim, dp);
            s.cellsPerSupport = cellsPerSupport;
            ParticleSet ps = randomSet(dim, dim == 2 ? 1500 : 3000, dim == 2 ? 0.5 : 0.25, 0.3, 42 + dim);
            auto solver = makeParticleSolver(backendUnderTest(), s, ps);
            compareWithBruteForce(*solver, s);
        }
}

BOOST_AUTO_TEST_CASE(latticeSetsHaveTheLatticeCounts)
{
    // An interior lattice particle with hByDp = 1.15 has 20 neighbours in 2D and 56 in 3D
    // (doc/physics.md, sections 2-3); the default list width is 1.5 x that plus the count slot.
    for (int dim : {2, 3}) {
        const double dp = 0.01;
        SphSettings s = testSettings(dim, dp);
        ParticleSet ps;
        ps.dimension = dim;
        const int n = dim == 2 ? 20 : 10;
        addLattice(ps, dim, dp, n, n, n, {0.1, 0.2, 0.3}, ParticleType::fluid);
        auto solver = makeParticleSolver(backendUnderTest(), s, ps);
        compareWithBruteForce(*solver, s);
        auto* inspect = dynamic_cast<SolverInspection*>(solver.get());
        BOOST_TEST(inspect->neighbourListWidth() == (dim == 2 ? 31 : 85));
        const auto lists = inspect->neighbourLists();
        std::size_t maxCount = 0;
        for (const auto& l : lists) maxCount = std::max(maxCount, l.second.size());
        BOOST_TEST(maxCount == std::size_t(dim == 2 ? 20 : 56));
    }
}

BOOST_AUTO_TEST_CASE(boundaryParticlesSkipBoundaryNeighbours)
{
    const double dp = 0.01;
    for (int cellsPerSupport : {1, 2}) {
        BOOST_TEST_INFO_SCOPE("cellsPerSupport " << cellsPerSupport);
        SphSettings s = testSettings(2, dp);
        s.cellsPerSupport = cellsPerSupport;
        ParticleSet ps = tank2D(dp, 10, 8);
        auto solver = makeParticleSolver(backendUnderTest(), s, ps);
        compareWithBruteForce(*solver, s);
        auto* inspect = dynamic_cast<SolverInspection*>(solver.get());
        ParticleSet state;
        solver->download(state);
        std::map<std::int64_t, bool> fluid;
        for (std::size_t i = 0; i < state.size(); ++i) fluid[state.id[i]] = state.isFluid(i);
        std::size_t boundaryWithFluid = 0;
        for (const auto& [id, nb] : inspect->neighbourLists()) {
            if (fluid[id]) continue;
            for (auto j : nb) BOOST_TEST(fluid[j]);
            boundaryWithFluid += !nb.empty();
        }
        BOOST_TEST(boundaryWithFluid > 0u);
    }
}

BOOST_AUTO_TEST_CASE(periodicAxesWrap)
{
    for (int dim : {2, 3})
        for (int cellsPerSupport : {1, 2, 3}) {
            BOOST_TEST_INFO_SCOPE("dimension " << dim << ", cellsPerSupport " << cellsPerSupport);
            const double dp = 0.02;
            SphSettings s = testSettings(dim, dp);
            s.cellsPerSupport = cellsPerSupport;
            const double size = dim == 2 ? 0.4 : 0.2;
            s.periodic = {true, dim == 3, false};
            s.domainGiven = true;
            s.domainMin = {0, 0, 0};
            s.domainMax = {size, size, size};
            ParticleSet ps = randomSet(dim, dim == 2 ? 800 : 1500, size, 0.0, 7 + dim);
            auto solver = makeParticleSolver(backendUnderTest(), s, ps);
            compareWithBruteForce(*solver, s);

            // Pairs across the periodic boundary exist and are found.
            ParticleSet a;
            a.dimension = dim;
            a.push_back({0.001, 0.1, dim == 3 ? 0.1 : 0.0}, {}, 0, 1000, ParticleType::fluid, 1);
            a.push_back({size - 0.001, 0.1, dim == 3 ? 0.1 : 0.0}, {}, 0, 1000, ParticleType::fluid, 2);
            a.push_back({0.1, 0.1, dim == 3 ? 0.1 : 0.0}, {}, 0, 1000, ParticleType::fluid, 3);
            auto small = makeParticleSolver(backendUnderTest(), s, a);
            const auto lists = dynamic_cast<SolverInspection*>(small.get())->neighbourLists();
            for (const auto& [id, nb] : lists) {
                if (id == 1) BOOST_TEST((nb == std::vector<std::int64_t>{2}));
                if (id == 2) BOOST_TEST((nb == std::vector<std::int64_t>{1}));
                if (id == 3) BOOST_TEST(nb.empty());
            }
        }
}

BOOST_AUTO_TEST_CASE(overflowingListRegrows)
{
    const double dp = 0.01;
    SphSettings s = testSettings(3, dp);
    ParticleSet ps;
    ps.dimension = 3;
    addLattice(ps, 3, dp, 8, 8, 8, {0, 0, 0}, ParticleType::fluid);
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    auto* inspect = dynamic_cast<SolverInspection*>(solver.get());
    inspect->setNeighbourListWidth(5);
    compareWithBruteForce(*solver, s);
    BOOST_TEST(inspect->neighbourListGrew());
    BOOST_TEST(inspect->neighbourListWidth() > 57);

    // A step reports the growth too.
    inspect->setNeighbourListWidth(10);
    const StepReport r = solver->step(1e-4);
    BOOST_TEST(r.neighbourListGrew);
    BOOST_TEST(r.neighbourListWidth > 57);
    BOOST_TEST(r.maxNeighbours == 57); // self included
    const StepReport r2 = solver->step(1e-4);
    BOOST_TEST(!r2.neighbourListGrew);
}

// The list's layout: each slot of each particle has its own word inside words(), and the
// slots one lane of any number of lanes walks (laneSlots) are exactly the slots lane,
// lane + lanes, ... up to the count, in order, without slot 0.
BOOST_AUTO_TEST_CASE(everySlotHasItsOwnWordAndEachLaneWalksItsSlots)
{
    const int particles = 70; // two full tiles and a partial one
    const int width = 13;
    std::vector<int> words(NeighbourView::words(particles, width), -1);
    NeighbourView nb{width, words.data()};
    for (int i = 0; i < particles; ++i)
        for (int s = 0; s < width; ++s) {
            const std::size_t w = nb.slot(i, s);
            BOOST_TEST_REQUIRE(w < words.size());
            BOOST_TEST_REQUIRE(words[w] == -1); // no two slots share a word
            words[w] = s == 0 ? i % width : 1000 * i + s;
        }
    BOOST_TEST(nb.slot(33, 2) == nb.slot(32, 2) + 1); // neighbouring particles, neighbouring words
    struct Lane
    {
        int r;
        int size;
        int rank() const { return r; }
    };
    for (int i = 0; i < particles; ++i)
        for (int lanes = 1; lanes <= 32; lanes *= 2) {
            std::vector<int> seen;
            for (int lane = 0; lane < lanes; ++lane) {
                const LaneSlots ls = laneSlots(nb, i, Lane{lane, lanes});
                for (int row = ls.first; row <= ls.last; ++row) {
                    const int s = ls.at(row) - 1000 * i;
                    BOOST_TEST(s % lanes == lane);
                    seen.push_back(s);
                }
            }
            std::sort(seen.begin(), seen.end());
            std::vector<int> expected(static_cast<std::size_t>(nb.count(i)));
            for (std::size_t k = 0; k < expected.size(); ++k) expected[k] = int(k) + 1;
            BOOST_TEST(seen == expected, "particle " << i << ", " << lanes << " lanes");
        }
}
BOOST_AUTO_TEST_CASE(particleLeavingTheDomainIsRemovedAndCounted)
{
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp, 1e-6, {0, 0, 0});
    s.domainGiven = true;
    s.domainMin = {-0.1, -0.1, 0};
    s.domainMax = {0.3, 0.3, 0};
    ParticleSet ps;
    ps.dimension = 2;
    addLattice(ps, 2, dp, 8, 8, 1, {0, 0, 0}, ParticleType::fluid);
    ps.push_back({0.25, 0.05, 0}, {20, 0, 0}, 0, 1000, ParticleType::fluid, 1000); // flies out
    ps.push_back({0.5, 0.05, 0}, {0, 0, 0}, 0, 1000, ParticleType::fluid, 1001);   // starts outside
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    BOOST_TEST(solver->fluidCount() == 65u); // the one outside is dropped at the start
    std::int64_t removed = 0;
    for (int i = 0; i < 10; ++i) {
        const StepReport r = solver->step(1e-3);
        BOOST_TEST(r.finite);
        removed += r.removedParticles;
    }
    BOOST_TEST(removed == 1);
    BOOST_TEST(solver->fluidCount() == 64u);
    ParticleSet out;
    solver->download(out);
    BOOST_TEST(out.size() == 64u);
    for (auto id : out.id) BOOST_TEST(id < 64);
}

BOOST_AUTO_TEST_CASE(stepsThatSortTheFluidAloneEqualStepsThatSortEverything)
{
    // A step sorts and moves only the fluid: the boundary keeps its place from the last full
    // sort. A restore makes the next step sort all particles again. Both orders are the
    // same (a stable sort by cell key of the same arrays), so the runs agree exactly.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    ParticleSet ps = tank2D(dp, 16, 8);
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.isFluid(i)) ps.ux[i] = 0.8f; // slosh: particles change cells
    auto fluidOnly = makeParticleSolver(backendUnderTest(), s, ps);
    auto fullSorts = makeParticleSolver(backendUnderTest(), s, ps);
    for (int i = 0; i < 60; ++i) {
        fluidOnly->step(1e-3);
        fullSorts->saveState();
        fullSorts->restoreState();
        fullSorts->step(1e-3);
    }
    ParticleSet a, b;
    fluidOnly->download(a);
    fullSorts->download(b);
    BOOST_TEST(a.id == b.id);
    BOOST_TEST(a.x == b.x);
    BOOST_TEST(a.uy == b.uy);
    BOOST_TEST(a.p == b.p);
    // The fluid moved across cells (2h = 2.6 dp), so the order changed along the way.
    double moved = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        moved = std::max(moved, double(std::abs(a.x[i] - ps.x[std::size_t(a.id[i])])));
    BOOST_TEST(moved > 3 * dp);
}

BOOST_AUTO_TEST_CASE(aFluidParticleInsideAWallIsRemovedAndNamed)
{
    // A tank at rest, with one fluid particle planted between the floor's surface layer
    // (y = 0) and the next (y = -dp): the static layers around it would keep it 18%
    // compressed for good, and every step from then on would miss maxDensityError.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    const int nx = 10, ny = 8;
    const ParticleSet clean = tank2D(dp, nx, ny);
    ParticleSet planted = clean;
    const std::int64_t trappedId = 9999;
    planted.push_back({4.5 * dp, -0.5 * dp, 0}, {}, 0.f, 1000.f, ParticleType::fluid, trappedId);

    auto reference = makeParticleSolver(backendUnderTest(), s, clean);
    auto solver = makeParticleSolver(backendUnderTest(), s, planted);
    BOOST_TEST(solver->fluidCount() == std::size_t(nx * ny + 1));

    const StepReport first = solver->step(1e-4);
    BOOST_TEST(first.removedParticles == 1);
    BOOST_TEST(first.removedInWalls == 1);
    BOOST_TEST(solver->fluidCount() == std::size_t(nx * ny));
    ParticleSet leftDomain, inWalls;
    solver->removedInLastStep(leftDomain, inWalls);
    BOOST_TEST(leftDomain.size() == 0u);
    BOOST_REQUIRE(inWalls.size() == 1u);
    BOOST_TEST(inWalls.id[0] == trappedId);
    BOOST_TEST(inWalls.y[0] < 0.f); // where it was: inside the floor

    // Its compression decides nothing: the steps converge as the clean tank's do.
    BOOST_TEST(first.converged);
    BOOST_TEST(first.maxDensityError < s.maxDensityError);
    for (int k = 0; k < 20; ++k) {
        const StepReport r = solver->step(1e-4);
        const StepReport c = reference->step(1e-4);
        BOOST_TEST(r.removedParticles == 0);
        BOOST_TEST(c.removedParticles == 0);
        BOOST_TEST(r.converged == c.converged);
    }
}

BOOST_AUTO_TEST_CASE(aFluidParticleCrowdedAgainstAWallStays)
{
    // Half a dp above the floor's surface layer, between it and the first fluid row: inside
    // the fluid's space, too close, but not in the wall. The pressure moves it; nothing is
    // removed.
    const double dp = 0.01;
    SphSettings s = testSettings(2, dp);
    ParticleSet ps = tank2D(dp, 10, 8);
    const std::int64_t crowdedId = 9998;
    ps.push_back({6.5 * dp, 0.5 * dp, 0}, {}, 0.f, 1000.f, ParticleType::fluid, crowdedId);
    auto solver = makeParticleSolver(backendUnderTest(), s, ps);
    for (int k = 0; k < 20; ++k) BOOST_TEST(solver->step(1e-4).removedParticles == 0);
    ParticleSet out;
    solver->download(out);
    bool kept = false;
    for (auto id : out.id) kept |= id == crowdedId;
    BOOST_TEST(kept);
}
