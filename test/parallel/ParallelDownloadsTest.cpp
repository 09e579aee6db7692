// ParallelSolver's downloads for the function objects of pcisphFoam -parallel, on 2 or 3
// ranks (TankCase): each rank's own particles of a request and its own boundary forces hold
// no halo copy and together are the serial run's, each particle once; the fluid gathered on
// rank 0 is the serial run's fluid; and the function objects sampled on every rank (each
// rank its own particles, the values combined through the communicator, rank 0 writing)
// give the serial run's rows where a probe, an interface line and the walls' forces straddle
// a subdomain face, whose other side every rank's solver holds as halo copies.
#define BOOST_TEST_MODULE parallel_ParallelDownloads
#include <boost/test/unit_test.hpp>

#include "MpiTestSession.hpp"
#include "TankCase.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/dictionary/Dictionary.hpp"
#include "core/particles/ParticleRegions.hpp"
#include "parallel/ParallelSolver.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sampling/SampleContext.hpp"
#include "sph/ParticleSolver.hpp"

using namespace pcisph;

namespace {

namespace fs = std::filesystem;
using test::MpiFixture;
using test::world;

constexpr int sampledSteps = 4; ///< the last steps of the run, each with a row

/// Every rank's ids on rank 0, sorted (the others get none).
std::vector<std::int64_t> idsOnMaster(const std::vector<std::int64_t>& mine)
{
    Communicator& comm = world();
    std::vector<std::vector<char>> send(std::size_t(comm.size()));
    send[0].resize(mine.size() * sizeof(std::int64_t));
    std::copy_n(reinterpret_cast<const char*>(mine.data()), send[0].size(), send[0].data());
    std::vector<std::int64_t> all;
    for (const std::vector<char>& r : comm.exchange(send)) {
        const std::size_t first = all.size();
        all.resize(first + r.size() / sizeof(std::int64_t));
        std::copy_n(r.data(), r.size(), reinterpret_cast<char*>(all.data() + first));
    }
    std::sort(all.begin(), all.end());
    return all;
}

/// Where rank 0's subdomain ends and rank 1's begins along x: midway between rank 0's
/// rightmost own fluid particle and rank 1's leftmost, m.
double firstCut(const ParallelSolver& solver)
{
    Communicator& comm = world();
    ParticleSet own;
    solver.downloadOwned(own);
    constexpr double inf = std::numeric_limits<double>::infinity();
    double right = -inf, left = inf;
    for (std::size_t i = 0; i < own.size(); ++i) {
        if (own.type[i] != std::int32_t(ParticleType::fluid)) continue;
        right = std::max(right, double(own.x[i]));
        left = std::min(left, double(own.x[i]));
    }
    const double rank0Right = comm.max(comm.rank() == 0 ? right : -inf);
    const double rank1Left = comm.min(comm.rank() == 1 ? left : inf);
    return 0.5 * (rank0Right + rank1Left);
}

/// The regions of the tank: `water` (the fluid) and `walls`, by id.
std::shared_ptr<const ParticleRegions> regions()
{
    const ParticleSet ps = test::tank();
    std::vector<std::int32_t> byId(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) byId[std::size_t(ps.id[i])] = ps.type[i];
    return std::make_shared<const ParticleRegions>(std::vector<std::string>{"water", "walls"}, std::move(byId));
}

/// A probe and an interface line on the cut, and the force on every wall, every step.
Dictionary controlDict(double cut)
{
    std::ostringstream f;
    f.precision(17);
    f << "application pcisphFoam;\nendTime 1;\nfunctions\n{\n"
      << "    gauges { type probes; fields (p U rho); probeLocations ((" << cut << " 0.1 0) (" << cut << " 0.3 0)); }\n"
      << "    heights { type interfaceHeight; locations ((" << cut << " 0.1 0)); }\n"
      << "    wallForces { type forces; patches (walls); CofR (1 0 0); }\n}\n";
    return Dictionary::parse(f.str(), "system/controlDict");
}

/// A case folder every rank names alike (rank 0's random number), removed at the end.
struct SharedCase
{
    fs::path dir;
    SharedCase()
    {
        std::random_device rd;
        const std::int64_t n = world().allGather(std::int64_t(rd() % 1000000000u))[0];
        dir = fs::temp_directory_path() / ("pcisph-parallelDownloads-" + std::to_string(n));
        if (world().master()) fs::create_directories(dir / "system");
        world().barrier();
    }
    ~SharedCase()
    {
        world().barrier();
        if (world().master()) fs::remove_all(dir);
    }
};

/// The numbers of a function object's file, a row each (comment lines left out; vectors'
/// brackets dropped).
std::vector<std::vector<double>> rows(const fs::path& file)
{
    std::ifstream in(file);
    BOOST_REQUIRE_MESSAGE(in, "no file " << file);
    std::vector<std::vector<double>> out;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::replace(line.begin(), line.end(), '(', ' ');
        std::replace(line.begin(), line.end(), ')', ' ');
        std::istringstream words(line);
        std::vector<double> row;
        for (std::string w; words >> w;) row.push_back(std::strtod(w.c_str(), nullptr));
        out.push_back(row);
    }
    return out;
}

/// The rows of the ranks as the serial run's: the same times, NaN where it has NaN, and
/// each value within 1e-6 of the largest magnitude of its column. The ranks add each sum's
/// terms in another order (a rank's part, then the ranks' parts), which moves a double
/// sum of a few hundred terms by some 1e-14 of its size; printed with 8 significant digits,
/// that can change the last digit, 1e-7 of the value at most. A rank's particles left out or
/// counted twice move a value by a large part of itself.
void expectRowsAsSerial(const fs::path& serial, const fs::path& ranks)
{
    const auto a = rows(serial), b = rows(ranks);
    BOOST_REQUIRE_EQUAL(a.size(), b.size());
    BOOST_REQUIRE_EQUAL(a.size(), std::size_t(sampledSteps));
    for (std::size_t r = 0; r < a.size(); ++r) {
        BOOST_REQUIRE_EQUAL(a[r].size(), b[r].size());
        BOOST_TEST(a[r][0] == b[r][0]); // the time
        for (std::size_t c = 1; c < a[r].size(); ++c) {
            double scale = 0;
            for (const auto& row : a)
                if (std::isfinite(row[c])) scale = std::max(scale, std::abs(row[c]));
            BOOST_TEST(std::isnan(a[r][c]) == std::isnan(b[r][c]));
            if (std::isnan(a[r][c])) continue;
            BOOST_TEST_CONTEXT(serial.filename() << " row " << r << " column " << c)
            BOOST_TEST(std::abs(a[r][c] - b[r][c]) <= 1e-6 * scale);
        }
    }
}

} // namespace

BOOST_TEST_GLOBAL_FIXTURE(MpiFixture);

BOOST_AUTO_TEST_CASE(each_rank_samples_its_own_particles_and_the_rows_are_the_serial_run_s)
{
    Communicator& comm = world();
    SharedCase serialCase, parallelCase;

    std::unique_ptr<ParticleSolver> serial = makeParticleSolver(Backend::cpu, test::settings(), test::tank());
    ParallelSolver solver(Backend::cpu, test::settings(), test::cuts(comm.size(), false), comm,
                          comm.master() ? test::tank() : ParticleSet(), nullptr);
    serial->keepBoundaryForces(true);
    solver.keepBoundaryForces(true);
    for (int n = 0; n < test::steps - sampledSteps; ++n) {
        serial->step(test::dt);
        solver.step(test::dt);
    }

    const double cut = firstCut(solver);
    SampleContext context = SampleContext::from(test::settings(), solver.particleMass());
    context.regions = regions();
    FunctionObjectList serialList(controlDict(cut), serialCase.dir, "0", context);
    FunctionObjectList onRanks(controlDict(cut), parallelCase.dir, "0", context);
    onRanks.distribute(
        [&comm](PartialValues& v) {
            comm.sum(v.sums);
            comm.max(v.maxima);
        },
        comm.master());

    ParticleSet gathered;
    for (int n = 1; n <= sampledSteps; ++n) {
        serial->step(test::dt);
        solver.step(test::dt);
        const long index = test::steps - sampledSteps + n;
        const double time = double(index) * test::dt;
        onRanks.poll(); // the values of the step before, combined
        BOOST_TEST(!onRanks.gathers(index, time, false));

        // The serial run's rows, from its particles of the request.
        const ParticleRequest request = serialList.request(index, time, false);
        BOOST_REQUIRE(request.boundaryForces);
        auto serialForces = std::make_shared<BoundaryForces>();
        serial->downloadBoundaryForces(*serialForces);
        serialList.setBoundaryForces(serialForces);
        ParticleSet particles;
        serial->download(request, particles);
        serialList.execute(particles, index, time, false);

        // Each rank's own particles and forces of the same request: none a halo copy, and
        // together the serial run's, each once.
        auto forces = std::make_shared<BoundaryForces>();
        solver.downloadOwnedBoundaryForces(*forces);
        const std::vector<std::int64_t> forceIds = idsOnMaster(forces->id);
        ParticleSet own;
        solver.downloadOwnedLater(onRanks.request(index, time, false))->complete(own);
        const std::vector<std::int64_t> ownIds = idsOnMaster(own.id);
        BOOST_TEST(std::none_of(own.id.begin(), own.id.end(), [](std::int64_t id) { return id < 0; }));
        BOOST_TEST(std::none_of(forces->id.begin(), forces->id.end(), [](std::int64_t id) { return id < 0; }));
        if (comm.master()) {
            std::vector<std::int64_t> serialIds = particles.id, serialForceIds = serialForces->id;
            std::sort(serialIds.begin(), serialIds.end());
            std::sort(serialForceIds.begin(), serialForceIds.end());
            BOOST_TEST(ownIds == serialIds, boost::test_tools::per_element());
            BOOST_TEST(forceIds == serialForceIds, boost::test_tools::per_element());
        }
        // The probe's support straddles the cut: both sides of it hold its particles.
        std::int64_t near = 0;
        for (std::size_t i = 0; i < own.size(); ++i)
            if (std::hypot(own.x[i] - cut, own.y[i] - 0.1) < 2 * test::settings().h()) ++near;
        const std::vector<std::int64_t> nearPerRank = comm.allGather(near);
        BOOST_TEST(nearPerRank[0] > 0);
        BOOST_TEST(nearPerRank[1] > 0);

        onRanks.setBoundaryForces(forces);
        std::unique_ptr<ParticleTransfer> transfer = solver.downloadOwnedLater(onRanks.request(index, time, false));
        onRanks.executeOnRanks(std::move(transfer), gathered, index, time, false);
    }
    serialList.finish();
    onRanks.finish(); // the last step's values combined and written

    if (comm.master()) {
        for (const char* field : {"p", "U", "rho"})
            expectRowsAsSerial(serialCase.dir / "postProcessing/gauges/0" / field,
                               parallelCase.dir / "postProcessing/gauges/0" / field);
        for (const char* file : {"height.dat", "position.dat"})
            expectRowsAsSerial(serialCase.dir / "postProcessing/heights/0" / file,
                               parallelCase.dir / "postProcessing/heights/0" / file);
        for (const char* file : {"force.dat", "moment.dat"})
            expectRowsAsSerial(serialCase.dir / "postProcessing/wallForces/0" / file,
                               parallelCase.dir / "postProcessing/wallForces/0" / file);
    }
}

BOOST_AUTO_TEST_CASE(the_fluid_gathered_on_rank_0_is_the_serial_run_s)
{
    Communicator& comm = world();
    std::unique_ptr<ParticleSolver> serial = makeParticleSolver(Backend::cpu, test::settings(), test::tank());
    ParallelSolver solver(Backend::cpu, test::settings(), test::cuts(comm.size(), false), comm,
                          comm.master() ? test::tank() : ParticleSet(), nullptr);
    for (int n = 0; n < 8; ++n) {
        serial->step(test::dt);
        solver.step(test::dt);
    }
    ParticleSet fluid;
    solver.gatherFluidOnMaster(fluid);
    if (!comm.master()) {
        BOOST_TEST(fluid.size() == 0u);
        return;
    }
    ParticleSet all;
    serial->download(all);
    std::vector<std::pair<std::int64_t, Vec3>> expected, got;
    for (std::size_t i = 0; i < all.size(); ++i)
        if (all.type[i] == std::int32_t(ParticleType::fluid)) expected.emplace_back(all.id[i], all.position(i));
    for (std::size_t i = 0; i < fluid.size(); ++i) {
        BOOST_TEST(fluid.type[i] == std::int32_t(ParticleType::fluid));
        got.emplace_back(fluid.id[i], fluid.position(i));
    }
    const auto byId = [](const auto& a, const auto& b) { return a.first < b.first; };
    std::sort(expected.begin(), expected.end(), byId);
    std::sort(got.begin(), got.end(), byId);
    BOOST_REQUIRE_EQUAL(expected.size(), got.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        BOOST_TEST(got[i].first == expected[i].first);
        BOOST_TEST((got[i].second.x == expected[i].second.x && got[i].second.y == expected[i].second.y));
    }
}
