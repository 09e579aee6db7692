// Tests of the function objects as a user meets them: controlDict entries, OpenFOAM file
// layouts, write controls, restarts, #includeFunc templates and bad input.
#define BOOST_TEST_MODULE functionObjects
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "LatticeCases.hpp"
#include "PostProcessingFile.hpp"
#include "TempCase.hpp"
#include "sampling/FunctionObjectList.hpp"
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

const std::string threeFunctions = R"(
    gauges
    {
        type            probes;
        fields          (p U rho);
        probeLocations  ((0.37 0.1 0) (0.5 0 0) (0.37 0.9 0));
    }
    heights
    {
        type            interfaceHeight;
        locations       ((0.37 0.1 0) (0.81 0 0));
    }
    front
    {
        type            surgeFront;
        writeControl    timeStep;
        writeInterval   1;
    }
)";

/// A context whose particle file has the regions water, tank and obstacle (indices 0, 1, 2):
/// particle id k is in region k % 3.
SampleContext withRegions(SampleContext c)
{
    ParticleSet ps;
    for (int k = 0; k < 9; ++k) {
        ps.push_back({}, {}, 0.f, 1000.f, ParticleType::boundary, k);
        ps.region.push_back(k % 3);
    }
    ps.regionNames = {"water", "tank", "obstacle"};
    c.regions = std::make_shared<const ParticleRegions>(ParticleRegions::of(ps));
    return c;
}

} // namespace

BOOST_AUTO_TEST_CASE(forces_want_the_boundary_forces_of_their_patches_alone)
{
    TempCase tc;
    const SampleContext c = withRegions(context(3, 0.02));
    FunctionObjectList one(controlDict("    loads { type forces; patches (obstacle); writeControl timeStep; }"), tc.dir,
                           "0", c);
    // ids 2, 5, 8 are the obstacle's (region k % 3 == 2)
    BOOST_TEST(one.boundaryForceIds() == (std::vector<std::uint8_t>{0, 0, 1, 0, 0, 1, 0, 0, 1}));
    FunctionObjectList two(controlDict("    a { type forces; patches (obstacle); writeControl timeStep; }\n"
                                       "    b { type forces; patches (water); writeControl timeStep; }"),
                           tc.dir, "0", c);
    BOOST_TEST(two.boundaryForceIds() == (std::vector<std::uint8_t>{1, 0, 1, 1, 0, 1, 1, 0, 1}));
    FunctionObjectList none(controlDict("    h { type surgeFront; writeControl timeStep; }"), tc.dir, "0", c);
    BOOST_TEST(none.boundaryForceIds().empty());
}

BOOST_AUTO_TEST_CASE(forces_sum_the_patches_in_openfoams_layout)
{
    TempCase tc;
    const SampleContext c = withRegions(context(3, 0.02));
    FunctionObjectList functions(
        controlDict("    loads { type forces; patches (obstacle); CofR (1 0 0); writeControl timeStep; }"), tc.dir, "0",
        c);
    BOOST_TEST(functions.readsBoundaryForces());
    const ParticleRequest request = functions.request(1, 0.1, false);
    BOOST_TEST(!request.particles); // no particle copied for the forces alone
    BOOST_TEST(request.boundaryForces);
    auto f = std::make_shared<BoundaryForces>();
    // ids 2 and 5 are on the obstacle, 1 on the tank.
    f->id = {2, 1, 5};
    f->position = {{1, 1, 0}, {0, 0, 0}, {2, 0, 0}};
    f->pressure = {{3, 0, 0}, {100, 100, 100}, {0, 4, 0}};
    f->viscous = {{0, 0.5, 0}, {7, 7, 7}, {0, 0, 0.25}};
    functions.setBoundaryForces(f);
    functions.execute(ParticleSet(), 1, 0.1, false);
    const auto force = PostProcessingFile::read(tc.file("force.dat", "loads"));
    const auto moment = PostProcessingFile::read(tc.file("moment.dat", "loads"));
    BOOST_TEST(force.comments.at(0) == " Force");
    BOOST_TEST(moment.comments.at(0) == " Moment");
    BOOST_TEST(force.comments.at(1).find("CofR") != std::string::npos);
    BOOST_TEST(force.comments.at(1).find("(1 0 0)") != std::string::npos);
    BOOST_TEST(force.comments.back().find("(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t"
                                          "(viscous_x viscous_y viscous_z)") != std::string::npos);
    BOOST_REQUIRE(force.rows.size() == 1u);
    BOOST_TEST(force.times.at(0) == 0.1);
    // total, pressure, viscous: the obstacle's two particles only.
    const std::vector<double> expectForce{3, 4.5, 0.25, 3, 4, 0, 0, 0.5, 0.25};
    BOOST_TEST(force.rows.at(0) == expectForce, boost::test_tools::per_element());
    // Arms from CofR: (0 1 0) and (1 0 0). Pressure: (0 1 0) x (3 0 0) + (1 0 0) x (0 4 0) =
    // (0 0 -3) + (0 0 4); viscous: (0 1 0) x (0 0.5 0) + (1 0 0) x (0 0 0.25) = (0 -0.25 0).
    const std::vector<double> expectMoment{0, -0.25, 1, 0, 0, 1, 0, -0.25, 0};
    BOOST_TEST(moment.rows.at(0) == expectMoment, boost::test_tools::per_element());
    BOOST_TEST(force.rowText.at(0).find("\t(3 4.5 0.25)\t(3 4 0)\t(0 0.5 0.25)") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(files_are_in_openfoams_layouts)
{
    TempCase tc;
    const SampleContext c = context(2, 0.02);
    const double depth = 0.3, width = 1.0;
    const ParticleSet layer = restingLayer(c, width, depth);
    FunctionObjectList functions(controlDict(threeFunctions), tc.dir, "0", c);
    BOOST_TEST(functions.size() == 3u);
    BOOST_TEST(!fs::exists(tc.dir / "postProcessing")); // nothing before the first row
    for (long step = 1; step <= 3; ++step) {
        BOOST_TEST(functions.due(step, 0.1 * step, false));
        functions.execute(layer, step, 0.1 * step, false);
    }

    // probes: one file per field
    const auto p = PostProcessingFile::read(tc.file("p", "gauges"));
    BOOST_REQUIRE(p.points.size() == 3u);
    BOOST_TEST(p.points[0] == (Vec3{0.37, 0.1, 0}));
    BOOST_TEST(p.points[2] == (Vec3{0.37, 0.9, 0}));
    BOOST_TEST(p.comments.back().find("Time") != std::string::npos);
    BOOST_TEST(p.comments[3].find("Probe") != std::string::npos); // the "# Probe 0 1 2" row
    BOOST_TEST(p.times == (std::vector<double>{0.1, 0.2, 0.3}), boost::test_tools::per_element());
    for (const auto& row : p.rows) {
        BOOST_REQUIRE(row.size() == 3u);
        // deep probe: hydrostatic within the pressure change over h
        BOOST_TEST(std::abs(row[0] - c.rho0 * 9.81 * (depth - 0.1)) < c.rho0 * 9.81 * c.h);
        // the wall probe (on the floor) is wet
        BOOST_TEST(row[1] > c.rho0 * 9.81 * (depth - 2 * c.h));
        // the probe in the air is dry: nan, written as such
        BOOST_TEST(std::isnan(row[2]));
    }
    BOOST_TEST(p.rowText[0].find("nan") != std::string::npos);
    BOOST_TEST(p.rowText[0].find("-nan") == std::string::npos);

    const auto U = PostProcessingFile::read(tc.file("U", "gauges"));
    BOOST_REQUIRE(U.rows.size() == 3u);
    BOOST_TEST(U.rows[0].size() == 9u);
    BOOST_TEST(U.rowText[0].find('(') != std::string::npos);
    BOOST_TEST(std::abs(U.rows[0][0]) < 1e-9);
    BOOST_TEST(std::isnan(U.rows[0][6]));
    const auto rho = PostProcessingFile::read(tc.file("rho", "gauges"));
    BOOST_TEST(std::abs(rho.rows[0][0] - c.rho0) < 0.01 * c.rho0);

    // interfaceHeight: hB and hL per location
    const auto h = PostProcessingFile::read(tc.file("height.dat", "heights"));
    BOOST_REQUIRE(h.points.size() == 2u);
    BOOST_TEST(h.points[1] == (Vec3{0.81, 0, 0}));
    BOOST_REQUIRE(h.rows.size() == 3u);
    BOOST_REQUIRE(h.rows[0].size() == 4u);
    BOOST_TEST(std::abs(h.rows[0][0] - depth) < 0.5 * c.dp);
    BOOST_TEST(std::abs(h.rows[0][2] - depth) < 0.5 * c.dp);
    BOOST_TEST(std::abs(h.rows[0][1] - (h.rows[0][0] + 0.5 * c.dp - 0.1)) < 1e-6);
    BOOST_TEST(h.comments.back().find("hB0 hL0 hB1 hL1") != std::string::npos);
    const auto pos = PostProcessingFile::read(tc.file("position.dat", "heights"));
    BOOST_TEST(pos.rows[0].size() == 6u);

    // surgeFront: t front columnHeight
    const auto f = PostProcessingFile::read(tc.file("front.dat", "front"));
    BOOST_REQUIRE(f.rows.size() == 3u);
    BOOST_REQUIRE(f.rows[0].size() == 2u);
    BOOST_TEST(std::abs(f.rows[0][0] - width) < 1e-6);
    BOOST_TEST(std::abs(f.rows[0][1] - depth) < 1e-6);
    BOOST_TEST(f.comments.back().find("Time front columnHeight") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(rows_sampled_beside_the_steps_equal_rows_sampled_in_the_loop)
{
    // pcisphFoam samples the gauges on a host thread while it takes the next step: the
    // rows, one per step from that step's set, are the ones the loop itself would write.
    TempCase inLoop, beside;
    const SampleContext c = context(2, 0.02);
    const std::string gauges = R"(
        gauges { type probes; fields (p U rho); probeLocations ((0.37 0.1 0) (0.5 0 0)); }
        heights { type interfaceHeight; locations ((0.37 0.1 0) (0.81 0 0)); }
    )";
    TempCase filled; // the set filled on the sampling thread, as a copy from the device is
    // A copy from the solver that completes on the sampling thread, noting which thread.
    class RecordingTransfer final : public ParticleTransfer
    {
    public:
        RecordingTransfer(ParticleSet set, std::vector<std::thread::id>& threads)
            : set_(std::move(set)), threads_(threads)
        {
        }
        void complete(ParticleSet& out) override
        {
            threads_.push_back(std::this_thread::get_id()); // one job at a time
            out = set_;
        }

    private:
        ParticleSet set_;
        std::vector<std::thread::id>& threads_;
    };
    FunctionObjectList a(controlDict(gauges), inLoop.dir, "0", c);
    FunctionObjectList b(controlDict(gauges), beside.dir, "0", c);
    FunctionObjectList e(controlDict(gauges), filled.dir, "0", c);
    ParticleSet buffer;
    std::vector<std::thread::id> fillThreads;
    for (long step = 1; step <= 12; ++step) {
        const ParticleSet layer = restingLayer(c, 1.0, 0.2 + 0.01 * double(step)); // rising water
        a.execute(layer, step, 0.1 * double(step), false);
        buffer = layer; // the caller's buffer, refilled each step as pcisphFoam's is
        b.executeInBackground(buffer, step, 0.1 * double(step), false);
        e.executeInBackground(std::make_unique<RecordingTransfer>(layer, fillThreads), step, 0.1 * double(step), false);
    }
    b.finish();
    e.finish();
    BOOST_TEST(fillThreads.size() == 12u);
    BOOST_TEST((fillThreads.front() != std::this_thread::get_id()));
    auto text = [](const fs::path& f) {
        std::ifstream in(f);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    };
    for (const auto& [name, object] : {std::pair{"p", "gauges"},
                                       {"U", "gauges"},
                                       {"rho", "gauges"},
                                       {"height.dat", "heights"},
                                       {"position.dat", "heights"}}) {
        BOOST_TEST_CONTEXT(name)
        {
            BOOST_TEST(text(beside.file(name, object)) == text(inLoop.file(name, object)));
            BOOST_TEST(text(filled.file(name, object)) == text(inLoop.file(name, object)));
            BOOST_TEST(PostProcessingFile::read(beside.file(name, object)).rows.size() == 12u);
        }
    }
    const auto h = PostProcessingFile::read(beside.file("height.dat", "heights"));
    BOOST_TEST(std::abs(h.rows.back()[0] - 0.32) < 0.5 * c.dp); // the last step's depth

    // A row that cannot be written stops the run at the next call or at finish(), once.
    TempCase blocked;
    fs::create_directories(blocked.dir / "postProcessing");
    std::ofstream(blocked.dir / "postProcessing" / "gauges") << "a file where the folder goes\n";
    FunctionObjectList d(controlDict(gauges), blocked.dir, "0", c);
    buffer = restingLayer(c, 1.0, 0.2);
    d.executeInBackground(buffer, 1, 0.1, false);
    BOOST_CHECK_THROW(d.finish(), std::runtime_error);
    BOOST_CHECK_NO_THROW(d.finish());
}

BOOST_AUTO_TEST_CASE(write_controls_choose_the_rows)
{
    TempCase tc;
    const SampleContext c = context(2, 0.05);
    const ParticleSet layer = restingLayer(c, 0.5, 0.2);
    FunctionObjectList functions(controlDict(R"(
        everyThird { type surgeFront; writeControl timeStep; writeInterval 3; }
        tenthSecond { type surgeFront; writeControl runTime; writeInterval 0.1; }
        landing { type surgeFront; writeControl adjustableRunTime; writeInterval 0.25; }
        everyOtherWrite { type surgeFront; writeControl writeTime; writeInterval 2; }
        late { type surgeFront; timeStart 0.4; timeEnd 0.45; }
        off { type surgeFront; enabled no; }
    )"),
                                 tc.dir, "0", c);
    BOOST_TEST(functions.names() ==
                   (std::vector<std::string>{"everyThird", "tenthSecond", "landing", "everyOtherWrite", "late"}),
               boost::test_tools::per_element());
    BOOST_TEST(functions.nextSampleTime(0.0) == 0.25);
    BOOST_TEST(functions.nextSampleTime(0.25) == 0.5);
    BOOST_TEST(!functions.due(1, 0.03, false)); // none is due at the first step
    // 20 steps of 0.03 s, writing every 5th step
    std::vector<long> dueSteps;
    for (long step = 1; step <= 20; ++step) {
        const double t = 0.03 * step;
        const bool write = step % 5 == 0;
        if (functions.due(step, t, write)) {
            dueSteps.push_back(step);
            functions.execute(layer, step, t, write);
        }
    }
    auto times = [&](const std::string& name) { return PostProcessingFile::read(tc.file("front.dat", name)).times; };
    auto near = [](std::vector<double> a, std::vector<double> b) {
        if (a.size() != b.size()) return false;
        for (std::size_t i = 0; i < a.size(); ++i)
            if (std::abs(a[i] - b[i]) > 1e-9) return false;
        return true;
    };
    BOOST_TEST(near(times("everyThird"), {0.09, 0.18, 0.27, 0.36, 0.45, 0.54}));
    BOOST_TEST(near(times("tenthSecond"), {0.12, 0.21, 0.30, 0.42, 0.51, 0.60}));
    BOOST_TEST(near(times("landing"), {0.27, 0.51}));
    BOOST_TEST(near(times("everyOtherWrite"), {0.30, 0.60}));
    BOOST_TEST(near(times("late"), {0.42, 0.45}));
    BOOST_TEST(!fs::exists(tc.dir / "postProcessing" / "off"));
    // steps where nothing was due were skipped entirely (the solver downloads nothing)
    BOOST_TEST(dueSteps.size() < 20u);
}

BOOST_AUTO_TEST_CASE(no_functions_means_nothing_due)
{
    TempCase tc;
    const Dictionary dict = Dictionary::parse("application pcisphFoam;\nendTime 1;\n", "system/controlDict");
    FunctionObjectList functions(dict, tc.dir, "0", context(2, 0.05));
    BOOST_TEST(functions.empty());
    BOOST_TEST(!functions.due(1, 0.1, true));
    BOOST_TEST(!FunctionObjectList().due(0, 0, true));
    functions.execute(restingLayer(context(2, 0.05), 0.5, 0.2), 1, 0.1, true);
    BOOST_TEST(!fs::exists(tc.dir / "postProcessing"));
}

BOOST_AUTO_TEST_CASE(a_restart_writes_a_new_start_time_folder)
{
    TempCase tc;
    const SampleContext c = context(2, 0.05);
    const ParticleSet layer = restingLayer(c, 0.5, 0.2);
    {
        FunctionObjectList first(controlDict(threeFunctions), tc.dir, "0", c);
        for (long step = 1; step <= 4; ++step) first.execute(layer, step, 0.1 * step, false);
    }
    const std::string before = [&] {
        std::ifstream in(tc.file("front.dat", "front"));
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }();
    FunctionObjectList second(controlDict(threeFunctions), tc.dir, "0.2", c);
    for (long step = 1; step <= 2; ++step) second.execute(layer, step, 0.2 + 0.1 * step, false);
    const auto old = PostProcessingFile::read(tc.file("front.dat", "front", "0"));
    const auto restarted = PostProcessingFile::read(tc.file("front.dat", "front", "0.2"));
    BOOST_TEST(old.times.size() == 4u);
    BOOST_TEST(restarted.times.size() == 2u);
    BOOST_TEST(std::abs(restarted.times.front() - 0.3) < 1e-12);
    std::ifstream in(tc.file("front.dat", "front"));
    std::stringstream ss;
    ss << in.rdbuf();
    BOOST_TEST(ss.str() == before); // the first run's file is untouched
    BOOST_TEST(fs::exists(tc.file("p", "gauges", "0.2")));
    BOOST_TEST(fs::exists(tc.file("height.dat", "heights", "0.2")));
}

BOOST_AUTO_TEST_CASE(bad_input_names_file_and_line_and_writes_nothing)
{
    struct Case
    {
        std::string functions, expect;
        int line;
    };
    // Line numbers: "application" is line 1, "functions" line 4, "{" line 5, the text from line 6.
    const std::vector<Case> cases{
        {"a { type probs; fields (p); probeLocations ((0 0 0)); }", "probs", 6},
        {"a\n{\n type probes;\n fields (p);\n probeLocation ((0 0 0));\n}", "probeLocation", 10},
        {"a { type probes; fields (p T); probeLocations ((0 0 0)); }", "'T'", 6},
        {"a { type probes; fields (p); probeLocations (); }", "probeLocations", 6},
        {"a { type probes; fields (p); }", "probeLocations", 6},
        {"a { type interfaceHeight; locations ((0 0 0)); direction (0 0 0); }", "direction", 6},
        {"a { type surgeFront; writeControl sometimes; }", "sometimes", 6},
        {"a { type surgeFront; writeControl runTime; }", "writeInterval", 6},
        {"a { type surgeFront; linkDistance -1; }", "linkDistance", 6},
        {"a { type surgeFront; dryThreshold 0.3; }", "dryThreshold", 6},
        {"a { type probes; fields (p); probeLocations ((0 0 0)); dryThreshold 2; }", "dryThreshold", 6},
        {"a 1;", "function object", 6},
        {"a { type forces; patches (obstacl); }", "no region 'obstacl'", 6},
        {"a\n{\n type forces;\n patches ();\n}", "patches", 9},
        {"a { type forces; patches (obstacle); rhoInf 1000; }", "rhoInf", 6},
        {"a { type forces; patches (obstacle); CofR (0 0); }", "CofR", 6},
    };
    for (const Case& k : cases) {
        TempCase tc;
        BOOST_TEST_CONTEXT(k.functions)
        {
            bool thrown = false;
            try {
                FunctionObjectList list(controlDict("\n" + k.functions), tc.dir, "0", withRegions(context(2, 0.05)));
            } catch (const InputError& e) {
                thrown = true;
                const std::string what = e.what();
                BOOST_TEST(what.find("system/controlDict") != std::string::npos, what);
                BOOST_TEST(what.find(k.expect) != std::string::npos, what);
                BOOST_TEST(e.line() == k.line + 1, what);
            }
            BOOST_TEST(thrown);
            BOOST_TEST(!fs::exists(tc.dir / "postProcessing"));
        }
    }
}

BOOST_AUTO_TEST_CASE(include_func_templates_give_working_function_objects)
{
    TempCase tc;
    {
        std::ofstream cd(tc.dir / "system" / "controlDict");
        cd << "FoamFile { format ascii; class dictionary; object controlDict; }\n"
              "application pcisphFoam;\n"
              "functions\n{\n"
              "    #includeFunc surgeFront\n"
              "    #includeFunc interfaceHeight(locations=((0.2 0.05 0)))\n"
              "    #includeFunc probes(p, probeLocations=((0.2 0.05 0)))\n"
              "}\n";
    }
    DictionaryReadOptions options;
    options.etcDirs = {fs::path(PCISPH_SOURCE_DIR) / "etc"};
    options.caseDir = tc.dir;
    const Dictionary dict = Dictionary::read(tc.dir / "system" / "controlDict", options);
    const SampleContext c = context(2, 0.05);
    FunctionObjectList functions(dict, tc.dir, "0", c);
    BOOST_REQUIRE(functions.size() == 3u);
    BOOST_TEST(functions.names()[0] == "surgeFront");
    functions.execute(restingLayer(c, 0.5, 0.2), 1, 0.01, false);
    const auto front = PostProcessingFile::read(tc.file("front.dat", "surgeFront"));
    BOOST_TEST(std::abs(front.rows.at(0).at(0) - 0.5) < 1e-6);
    const auto heights = PostProcessingFile::read(tc.dir / "postProcessing" / functions.names()[1] / "0" /
                                                  "height.dat");
    BOOST_TEST(std::abs(heights.rows.at(0).at(0) - 0.2) < 0.5 * c.dp);
    const auto p = PostProcessingFile::read(tc.dir / "postProcessing" / functions.names()[2] / "0" / "p");
    BOOST_TEST(p.points.size() == 1u);
    BOOST_TEST(!fs::exists(tc.dir / "postProcessing" / functions.names()[2] / "0" / "U"));
}

BOOST_AUTO_TEST_CASE(the_forces_template_gives_a_working_function_object)
{
    TempCase tc;
    std::ofstream(tc.dir / "system" / "controlDict")
        << "FoamFile { format ascii; class dictionary; object controlDict; }\n"
           "application pcisphFoam;\n"
           "functions\n{\n    #includeFunc forces(patches=(obstacle tank), CofR=(1 0 0))\n}\n";
    DictionaryReadOptions options;
    options.etcDirs = {fs::path(PCISPH_SOURCE_DIR) / "etc"};
    options.caseDir = tc.dir;
    FunctionObjectList functions(Dictionary::read(tc.dir / "system" / "controlDict", options), tc.dir, "0",
                                 withRegions(context(2, 0.05)));
    BOOST_REQUIRE(functions.size() == 1u);
    auto f = std::make_shared<BoundaryForces>();
    f->id = {0, 1, 2}; // water, tank, obstacle
    f->position = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    f->pressure = {{100, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    f->viscous = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    functions.setBoundaryForces(f);
    functions.execute(ParticleSet(), 1, 0.01, false);
    const auto force = PostProcessingFile::read(tc.dir / "postProcessing" / functions.names()[0] / "0" / "force.dat");
    BOOST_TEST(force.rows.at(0).at(0) == 3.0); // the two patches, not the water
    BOOST_TEST(force.comments.at(1).find("(1 0 0)") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(the_tutorials_function_objects_are_valid)
{
    const fs::path tutorials = fs::path(PCISPH_SOURCE_DIR) / "tutorials";
    std::size_t objects = 0;
    for (const auto& entry : fs::directory_iterator(tutorials)) {
        const fs::path cd = entry.path() / "system" / "controlDict";
        if (!fs::exists(cd)) continue;
        BOOST_TEST_CONTEXT(cd)
        {
            TempCase tc;
            DictionaryReadOptions options;
            options.caseDir = entry.path();
            const Dictionary dict = Dictionary::read(cd, options);
            const int dim = entry.path().filename().string().find("3D") != std::string::npos ? 3 : 2;
            // The regions of the case's blockParticlesDict, for the forces' patches.
            const Dictionary blocks = Dictionary::read(entry.path() / "system" / "blockParticlesDict", options);
            ParticleSet named;
            const Dictionary& regions = blocks.isDict("regions") ? blocks.subDict("regions") : blocks;
            for (const std::string& k : regions.keywords())
                if (regions.isDict(k)) named.regionNames.push_back(k);
            named.push_back({}, {}, 0.f, 1000.f, ParticleType::boundary, 0);
            named.region.push_back(0);
            SampleContext c = context(dim, 0.01);
            c.regions = std::make_shared<const ParticleRegions>(ParticleRegions::of(named));
            FunctionObjectList list(dict, tc.dir, "0", c);
            objects += list.size();
        }
    }
    BOOST_TEST(objects >= 3u);
}
