// Tests of a probe's time filter (`timeAverage`): the time-weighted window mean on its
// own, and through the probes of a controlDict as the run calls them step by step.
#define BOOST_TEST_MODULE timeAverage
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "LatticeCases.hpp"
#include "PostProcessingFile.hpp"
#include "TempCase.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sampling/TimeAverage.hpp"
#include "sph/ParticleSolver.hpp"

using namespace pcisph;
using namespace pcisph::test;
namespace fs = std::filesystem;

namespace {

Dictionary controlDict(const std::string& functions)
{
    return Dictionary::parse("application pcisphFoam;\nendTime 1;\n\nfunctions\n{\n" + functions + "\n}\n",
                             "system/controlDict");
}

/// Probes of p at a point inside a resting layer, rows every 0.01 s, the mean over 5 ms.
const std::string filteredProbe = R"(
    filtered
    {
        type            probes;
        fields          (p);
        probeLocations  ((0.25 0.1 0));
        writeControl    adjustableRunTime;
        writeInterval   0.01;
        timeAverage     0.005;
    }
)";

/// The layer with every fluid particle's pressure set to p (Pa).
ParticleSet withPressure(ParticleSet ps, double p)
{
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.type[i] == std::int32_t(ParticleType::fluid)) ps.p[i] = float(p);
    return ps;
}

/// Runs the steps t = i dt, i = 1..n, as the time loop does: sample only when due.
/// Returns the steps at which the list asked for particles.
std::vector<long> run(FunctionObjectList& functions, const ParticleSet& layer, long n, double dt,
                      const std::function<double(long)>& pressure)
{
    std::vector<long> sampled;
    for (long i = 1; i <= n; ++i) {
        const double t = double(i) * dt;
        if (!functions.due(i, t, false)) continue;
        sampled.push_back(i);
        BOOST_TEST(!functions.request(i, t, false).everyParticle()); // boxes around the gauge only
        functions.execute(withPressure(layer, pressure(i)), i, t, false);
    }
    functions.finish();
    return sampled;
}

} // namespace

BOOST_AUTO_TEST_CASE(a_constant_stays_constant)
{
    TimeAverage avg(0.005);
    double t = 0;
    for (int i = 0; i < 40; ++i) { // uneven steps
        const double dt = 0.0003 + 0.0002 * (i % 3);
        avg.add(t, t + dt, {4.25, -1.0});
        t += dt;
        const auto m = avg.mean(t);
        BOOST_TEST(m[0] == 4.25, boost::test_tools::tolerance(1e-12));
        BOOST_TEST(m[1] == -1.0, boost::test_tools::tolerance(1e-12));
    }
}

BOOST_AUTO_TEST_CASE(an_alternating_signal_gives_its_time_weighted_mean)
{
    // Steps alternate 1 ms at 1000 and 3 ms at 3000: the mean over whole periods is
    // (1 * 1000 + 3 * 3000) / 4 = 2500, not the plain mean of the rows (2000).
    TimeAverage avg(0.008);
    double t = 0;
    for (int i = 0; i < 20; ++i) {
        const bool shortStep = i % 2 == 0;
        const double dt = shortStep ? 0.001 : 0.003;
        avg.add(t, t + dt, {shortStep ? 1000.0 : 3000.0});
        t += dt;
    }
    BOOST_TEST(avg.mean(t)[0] == 2500.0, boost::test_tools::tolerance(1e-9));
    // Equal steps: the plain mean.
    TimeAverage equal(0.004);
    for (int i = 0; i < 10; ++i) equal.add(0.001 * i, 0.001 * (i + 1), {i % 2 ? 1.0 : -1.0});
    BOOST_TEST(equal.mean(0.01)[0] == 0.0, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(the_window_cuts_the_step_it_starts_in_and_leaves_out_dry_steps)
{
    TimeAverage avg(0.005);
    avg.add(0.000, 0.004, {10.0}); // (0, 4 ms]: 1 ms of it in (3, 8] ms
    avg.add(0.004, 0.008, {20.0}); // all 4 ms inside
    BOOST_TEST(avg.mean(0.008)[0] == (1 * 10.0 + 4 * 20.0) / 5, boost::test_tools::tolerance(1e-12));
    // A step wholly before the window has no weight; one that is dry (NaN) is left out.
    avg.add(0.008, 0.010, {std::nan("")});
    BOOST_TEST(avg.mean(0.010)[0] == 20.0, boost::test_tools::tolerance(1e-12));
    avg.add(0.010, 0.016, {std::nan("")});
    BOOST_TEST(std::isnan(avg.mean(0.016)[0]));       // dry over the whole window
    BOOST_TEST(TimeAverage(0.005).mean(1.0).empty()); // nothing added: no components
}

BOOST_AUTO_TEST_CASE(filtered_probes_read_only_the_window_before_each_row)
{
    TempCase tc;
    const SampleContext c = context(2, 0.02);
    const ParticleSet layer = restingLayer(c, 0.5, 0.3);
    FunctionObjectList functions(controlDict(filteredProbe), tc.dir, "0", c);
    // Steps of 1 ms; rows at 10 and 20 ms, each the mean over the 5 ms before: steps 5..10
    // and 15..20 are read (step 5 and 15 only open the window: their own interval ends at
    // its start), none other.
    const std::vector<long> sampled = run(functions, layer, 20, 0.001, [](long) { return 1500.0; });
    BOOST_TEST(sampled == (std::vector<long>{5, 6, 7, 8, 9, 10, 15, 16, 17, 18, 19, 20}),
               boost::test_tools::per_element());
    const auto p = PostProcessingFile::read(tc.file("p", "filtered"));
    BOOST_TEST(p.times == (std::vector<double>{0.01, 0.02}), boost::test_tools::per_element());
    BOOST_REQUIRE(p.rows.size() == 2u);
    for (const auto& row : p.rows) BOOST_TEST(row.at(0) == 1500.0, boost::test_tools::tolerance(1e-6));
    BOOST_TEST(p.comments.at(0).find("Time average") != std::string::npos);
    BOOST_TEST(p.points.size() == 1u); // the probes' layout otherwise unchanged
}

BOOST_AUTO_TEST_CASE(filtered_probes_give_the_mean_of_a_signal_that_jumps_every_step)
{
    TempCase tc;
    const SampleContext c = context(2, 0.02);
    const ParticleSet layer = restingLayer(c, 0.5, 0.3);
    FunctionObjectList functions(controlDict(filteredProbe + R"(
    raw
    {
        type            probes;
        fields          (p);
        probeLocations  ((0.25 0.1 0));
        writeControl    adjustableRunTime;
        writeInterval   0.01;
    })"),
                                 tc.dir, "0", c);
    // 1000 and 3000 Pa on alternate steps; the window (5, 10] ms holds steps 6..10: three at
    // 1000 (6, 8, 10) and two at 3000.
    run(functions, layer, 10, 0.001, [](long i) { return i % 2 == 0 ? 1000.0 : 3000.0; });
    const auto filtered = PostProcessingFile::read(tc.file("p", "filtered"));
    const auto raw = PostProcessingFile::read(tc.file("p", "raw"));
    BOOST_REQUIRE(filtered.rows.size() == 1u);
    BOOST_REQUIRE(raw.rows.size() == 1u);
    BOOST_TEST(filtered.rows[0][0] == (3 * 1000.0 + 2 * 3000.0) / 5, boost::test_tools::tolerance(1e-6));
    BOOST_TEST(raw.rows[0][0] == 1000.0, boost::test_tools::tolerance(1e-6));
}

BOOST_AUTO_TEST_CASE(a_dry_step_counts_as_zero_pressure_and_a_window_dry_throughout_is_nan)
{
    TempCase tc;
    const SampleContext c = context(2, 0.02);
    const ParticleSet layer = restingLayer(c, 0.5, 0.3);
    ParticleSet air = layer; // the floor alone: every probe dry
    air.resize(0);
    for (std::size_t i = 0; i < layer.size(); ++i)
        if (layer.type[i] == std::int32_t(ParticleType::boundary))
            air.push_back(layer.position(i), {0, 0, 0}, 0.f, layer.rho[i], ParticleType::boundary, layer.id[i]);
    FunctionObjectList functions(controlDict(R"(
    filtered
    {
        type            probes;
        fields          (p U);
        probeLocations  ((0.25 0.1 0));
        writeControl    adjustableRunTime;
        writeInterval   0.01;
        timeAverage     0.005;
    })"),
                                 tc.dir, "0", c);
    // Steps of 1 ms: wet at 2000 Pa on even steps, dry on odd ones, up to 10 ms; then dry.
    for (long i = 1; i <= 20; ++i) {
        const double t = double(i) * 0.001;
        if (!functions.due(i, t, false)) continue;
        functions.execute(i <= 10 && i % 2 == 0 ? withPressure(layer, 2000.0) : air, i, t, false);
    }
    functions.finish();
    const auto p = PostProcessingFile::read(tc.file("p", "filtered"));
    const auto U = PostProcessingFile::read(tc.file("U", "filtered"));
    BOOST_REQUIRE(p.rows.size() == 2u);
    // (5, 10] ms: wet at 6, 8, 10, dry at 7, 9: (3 x 2000 + 2 x 0) / 5
    BOOST_TEST(p.rows[0][0] == 1200.0, boost::test_tools::tolerance(1e-6));
    BOOST_TEST(std::abs(U.rows.at(0).at(0)) < 1e-9); // U over the wet steps alone: at rest
    BOOST_TEST(std::isnan(p.rows[1][0]));            // (15, 20] ms: dry throughout
    BOOST_TEST(std::isnan(U.rows.at(1).at(0)));
}

BOOST_AUTO_TEST_CASE(a_bad_time_average_names_file_and_line)
{
    for (const std::string value : {"-0.005", "0", "fast", "(0.005)"}) {
        BOOST_TEST_CONTEXT(value)
        {
            TempCase tc;
            bool thrown = false;
            try {
                FunctionObjectList list(controlDict("\na\n{\n type probes;\n fields (p);\n probeLocations ((0 0 "
                                                    "0));\n timeAverage " +
                                                    value + ";\n}"),
                                        tc.dir, "0", context(2, 0.05));
            } catch (const InputError& e) {
                thrown = true;
                const std::string what = e.what();
                BOOST_TEST(what.find("system/controlDict") != std::string::npos, what);
                BOOST_TEST(what.find("timeAverage") != std::string::npos, what);
                BOOST_TEST(e.line() == 12, what);
            }
            BOOST_TEST(thrown);
            BOOST_TEST(!fs::exists(tc.dir / "postProcessing"));
        }
    }
}
