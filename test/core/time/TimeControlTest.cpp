// Tests of TimeControl: drift-free times and names, landing on write times and endTime,
// every writeControl, purgeWrite, startFrom, stopAt, runTimeModifiable and every bad input.
#define BOOST_TEST_MODULE core_TimeControl
#include <boost/test/unit_test.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "core/error/InputError.hpp"
#include "core/time/TimeControl.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

namespace {

const char* const header = "FoamFile\n{\n    format      ascii;\n    class       dictionary;\n"
                           "    object      controlDict;\n}\n\n";

void writeControlDict(const fs::path& caseDir, const std::string& body)
{
    fs::create_directories(caseDir / "system");
    std::ofstream(caseDir / "system" / "controlDict") << header << body;
}

/// A fresh case with a controlDict and the given time directories (a "*" suffix: the
/// directory holds a particles.vtu).
fs::path makeCase(const std::string& name, const std::string& body, std::vector<std::string> times = {"0*"})
{
    const fs::path dir = fs::path(PCISPH_BINARY_DIR) / "test" / "scratch" / "time" / name;
    fs::remove_all(dir);
    writeControlDict(dir, body);
    for (std::string t : times) {
        const bool particles = !t.empty() && t.back() == '*';
        if (particles) t.pop_back();
        fs::create_directories(dir / t);
        if (particles) std::ofstream(dir / t / "particles.vtu") << "<VTKFile/>\n";
    }
    return dir;
}

/// Pushes the controlDict's mtime forward so that a re-read notices the edit even within
/// the file system's time resolution.
void touchLater(const fs::path& caseDir, int seconds)
{
    const fs::path f = caseDir / "system" / "controlDict";
    fs::last_write_time(f, fs::last_write_time(f) + std::chrono::seconds(seconds));
}

std::string inputError(const std::function<void()>& f)
{
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    BOOST_FAIL("no InputError");
    return {};
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Runs the loop as pcisphFoam does; returns the names written and the steps taken.
struct Run
{
    std::vector<std::string> written;
    std::vector<double> writtenValues;
    std::vector<double> steps;
};
template <class Wanted> Run runLoop(TimeControl& t, Wanted wanted, int maxSteps = 100000)
{
    Run r;
    while (t.running() && maxSteps-- > 0) {
        const double dt = t.limitDeltaT(wanted(t));
        t.advance(dt);
        r.steps.push_back(dt);
        if (t.writeTime()) {
            r.written.push_back(t.timeName());
            r.writtenValues.push_back(t.value());
        }
    }
    return r;
}

const std::string standardBody =
    "application pcisphFoam;\nstartFrom latestTime;\nstartTime 0;\nstopAt endTime;\n"
    "endTime 0.05;\ndeltaT 0.003;\nwriteControl adjustableRunTime;\n"
    "writeInterval 0.01;\npurgeWrite 0;\ntimeFormat general;\ntimePrecision 6;\n"
    "runTimeModifiable yes;\nadjustTimeStep yes;\nmaxCo 0.3;\nmaxDeltaT 0.004;\n"
    "functions\n{\n    probes1 { type probes; fields (p); probeLocations ((0 0 0)); }\n}\n";

} // namespace

BOOST_AUTO_TEST_SUITE(names)

BOOST_AUTO_TEST_CASE(formatsAsOpenFoam)
{
    BOOST_TEST(formatTimeName(0.1) == "0.1");
    BOOST_TEST(formatTimeName(0.1 + 0.2) == "0.3"); // 0.30000000000000004
    BOOST_TEST(formatTimeName(1e-5) == "1e-05");
    BOOST_TEST(formatTimeName(0) == "0");
    BOOST_TEST(formatTimeName(12.5) == "12.5");
    BOOST_TEST(formatTimeName(1234567.0) == "1.23457e+06");
    BOOST_TEST(formatTimeName(0.1, "fixed", 3) == "0.100");
    BOOST_TEST(formatTimeName(-1e-20, "fixed", 4) == "0.0000");
    BOOST_TEST(formatTimeName(0.1, "scientific", 3) == "1.000e-01");
    BOOST_TEST(formatTimeName(0.123456789, "general", 9) == "0.123456789");
    BOOST_CHECK_THROW(formatTimeName(0.1, "engineering", 6), InputError);
}

BOOST_AUTO_TEST_CASE(thousandStepsOfTenMicrosecondsNameExactlyPointOne)
{
    const fs::path dir = makeCase("thousandSteps", "startFrom startTime;\nstartTime 0;\nendTime 0.1;\ndeltaT 1e-4;\n"
                                                   "writeControl timeStep;\nwriteInterval 250;\nadjustTimeStep no;\n");
    TimeControl t(dir);
    BOOST_TEST(t.timeName() == "0");
    double summed = 0;
    std::vector<std::string> written;
    while (t.running()) {
        const double dt = t.limitDeltaT(1e-4);
        BOOST_REQUIRE(dt == 1e-4); // lands anyway: the step is never changed
        t.advance(dt);
        summed += dt;
        // The time is computed from the count, not summed.
        BOOST_REQUIRE(t.value() == double(t.timeIndex()) * 1e-4 || t.value() == 0.1);
        BOOST_REQUIRE(t.timeName().size() <= 6);
        if (t.writeTime()) written.push_back(t.timeName());
    }
    BOOST_TEST(t.timeIndex() == 1000);
    BOOST_TEST(t.timeName() == "0.1");
    BOOST_TEST(formatTimeName(summed, "general", 15) != "0.1"); // what summing would have given
    BOOST_TEST(written == std::vector<std::string>({"0.025", "0.05", "0.075", "0.1"}),
               boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(fixedAndScientificDirectoryNames)
{
    const fs::path dir = makeCase("fixedNames",
                                  "startFrom startTime;\nstartTime 0;\nendTime 0.2;\ndeltaT 0.05;\n"
                                  "writeControl timeStep;\nwriteInterval 2;\ntimeFormat fixed;\ntimePrecision 3;\n");
    TimeControl t(dir);
    const Run r = runLoop(t, [](const TimeControl&) { return 0.05; });
    BOOST_TEST(r.written == std::vector<std::string>({"0.100", "0.200"}), boost::test_tools::per_element());

    const fs::path sci = makeCase(
        "scientificNames", "startFrom startTime;\nstartTime 0;\nendTime 0.2;\ndeltaT 0.05;\n"
                           "writeControl timeStep;\nwriteInterval 2;\ntimeFormat scientific;\ntimePrecision 2;\n");
    TimeControl s(sci);
    const Run rs = runLoop(s, [](const TimeControl&) { return 0.05; });
    BOOST_TEST(rs.written == std::vector<std::string>({"1.00e-01", "2.00e-01"}), boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(precisionGrowsWhenTwoWriteTimesWouldShareAName)
{
    const fs::path dir = makeCase("precision",
                                  "startFrom startTime;\nstartTime 0.1;\nendTime 0.103;\ndeltaT 0.001;\n"
                                  "writeControl timeStep;\nwriteInterval 1;\ntimePrecision 2;\n",
                                  {"0.1*"});
    TimeControl t(dir);
    std::ostringstream out;
    auto* old = std::cout.rdbuf(out.rdbuf());
    const Run r = runLoop(t, [](const TimeControl&) { return 0.001; });
    std::cout.rdbuf(old);
    BOOST_TEST(r.written == std::vector<std::string>({"0.101", "0.102", "0.103"}), boost::test_tools::per_element());
    BOOST_TEST(t.timePrecision() == 3);
    BOOST_TEST(has(out.str(), "Increased the timePrecision from 2 to 3"), out.str());
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(writing)

BOOST_AUTO_TEST_CASE(adjustableRunTimeLandsExactlyOnEveryWriteTimeWithoutSlivers)
{
    const fs::path dir = makeCase("adjustable", standardBody);
    TimeControl t(dir);
    BOOST_TEST(t.writeControl() == "adjustableRunTime");
    // A solver whose stable step wanders between 0.0027 and 0.0035.
    int i = 0;
    const Run r = runLoop(t, [&](const TimeControl&) { return 0.0031 + 0.0004 * std::sin(0.7 * i++); });
    BOOST_TEST(r.written == std::vector<std::string>({"0.01", "0.02", "0.03", "0.04", "0.05"}),
               boost::test_tools::per_element());
    // Exactly the decimal times, not nearly: 0.03, not 3 * 0.01 = 0.030000000000000002.
    for (std::size_t k = 0; k < r.writtenValues.size(); ++k) BOOST_TEST(r.writtenValues[k] == std::stod(r.written[k]));
    for (double dt : r.steps) {
        BOOST_TEST(dt <= 0.0035 * 1.01);
        BOOST_TEST(dt >= 0.0027 / 2); // no sliver steps
    }
    BOOST_TEST(t.value() == 0.05);
    BOOST_TEST(!t.running());
}

BOOST_AUTO_TEST_CASE(limitDeltaTStretchesOrSplitsInsteadOfASliver)
{
    std::string body = standardBody;
    body.replace(body.find("maxDeltaT 0.004;"), 16, "maxDeltaT 1;");
    const fs::path dir = makeCase("sliver", body);
    TimeControl t(dir);
    BOOST_TEST(t.nextWriteTime() == 0.01);
    BOOST_TEST(t.limitDeltaT(0.01 / 1.005) == 0.01);                // 0.5% short: stretched to land
    BOOST_TEST(t.limitDeltaT(0.0025) == 0.0025);                    // four whole steps: unchanged
    BOOST_TEST(std::abs(t.limitDeltaT(0.0035) - 0.01 / 3) < 1e-15); // 2.86 steps: three equal ones
    BOOST_TEST(std::abs(t.limitDeltaT(0.006) - 0.005) < 1e-15);     // 1.67 steps: two halves, no sliver
    BOOST_TEST(t.limitDeltaT(0.02) == 0.01);                        // never past the write time
    t.advance(0.004);
    t.advance(0.004);
    BOOST_TEST(std::abs(t.limitDeltaT(0.004) - 0.002) < 1e-15); // the rest, 0.002, in one step
    t.advance(t.limitDeltaT(0.004));
    BOOST_TEST(t.value() == 0.01);
    BOOST_TEST(t.writeTime());

    const fs::path capped = makeCase("maxDeltaT", standardBody);
    TimeControl c(capped);
    BOOST_TEST(c.limitDeltaT(0.02) == 0.01 / 3); // maxDeltaT 0.004 first, then three equal steps
}

BOOST_AUTO_TEST_CASE(endTimeIsLandedOnWithRunTime)
{
    const fs::path dir = makeCase("runTime", "startFrom startTime;\nstartTime 0;\nendTime 0.3;\ndeltaT 0.03;\n"
                                             "writeControl runTime;\nwriteInterval 0.1;\n");
    TimeControl t(dir);
    const Run r = runLoop(t, [](const TimeControl&) { return 0.03; });
    // runTime writes at the step nearest each write time; endTime is always written.
    BOOST_TEST(r.written == std::vector<std::string>({"0.09", "0.21", "0.3"}), boost::test_tools::per_element());

    const fs::path odd = makeCase("endLanding", "startFrom startTime;\nstartTime 0;\nendTime 0.1;\ndeltaT 0.03;\n"
                                                "writeControl runTime;\nwriteInterval 1;\n");
    TimeControl e(odd);
    const Run re = runLoop(e, [](const TimeControl&) { return 0.03; });
    BOOST_TEST(e.value() == 0.1);
    BOOST_TEST(re.steps.size() == 4u); // 0.1/0.03 = 3.33: four equal steps of 0.025
    BOOST_TEST(re.written == std::vector<std::string>({"0.1"}), boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(timeStepWriteControlCountsSteps)
{
    const fs::path dir = makeCase("timeStep", "startFrom startTime;\nstartTime 0;\nendTime 1;\ndeltaT 0.1;\n"
                                              "writeControl timeStep;\nwriteInterval 3;\n");
    TimeControl t(dir);
    std::vector<long> at;
    while (t.running()) {
        t.advance(t.limitDeltaT(0.1));
        if (t.writeTime()) at.push_back(t.timeIndex());
    }
    BOOST_TEST(at == std::vector<long>({3, 6, 9, 10}), boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(clockTimeWritesByWallClock)
{
    const fs::path dir = makeCase("clockTime", "startFrom startTime;\nstartTime 0;\nendTime 1;\ndeltaT 0.001;\n"
                                               "writeControl clockTime;\nwriteInterval 0.05;\n");
    TimeControl t(dir);
    t.advance(0.001);
    BOOST_TEST(!t.writeTime());
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(60);
    while (std::chrono::steady_clock::now() < until) {}
    t.advance(0.001);
    BOOST_TEST(t.writeTime());
    BOOST_TEST(t.elapsedClockTime() >= 0.06);
    BOOST_TEST(t.elapsedCpuTime() > 0.0);
}

BOOST_AUTO_TEST_CASE(purgeWriteKeepsTheNewestTimesOfThisRun)
{
    std::string body = standardBody;
    body.replace(body.find("purgeWrite 0;"), 13, "purgeWrite 2;");
    const fs::path dir = makeCase("purge", body);
    TimeControl t(dir);
    std::vector<std::vector<std::string>> purged;
    while (t.running()) {
        t.advance(t.limitDeltaT(0.0025));
        if (!t.writeTime()) continue;
        std::vector<std::string> names;
        for (const auto& p : t.purgeList()) {
            BOOST_TEST(p.parent_path() == dir);
            names.push_back(p.filename().string());
        }
        purged.push_back(names);
    }
    using V = std::vector<std::string>;
    BOOST_REQUIRE_EQUAL(purged.size(), 5u);
    BOOST_TEST(purged[0] == V{}, boost::test_tools::per_element());
    BOOST_TEST(purged[1] == V{}, boost::test_tools::per_element());
    BOOST_TEST(purged[2] == V{"0.01"}, boost::test_tools::per_element());
    BOOST_TEST(purged[3] == V{"0.02"}, boost::test_tools::per_element());
    BOOST_TEST(purged[4] == V{"0.03"}, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(starting)

BOOST_AUTO_TEST_CASE(startFromLatestFirstAndStartTime)
{
    const fs::path dir = makeCase("latest", standardBody, {"0*", "0.02*", "0.03", "constant", "system"});
    TimeControl latest(dir);
    // 0.03 holds no particles (an interrupted write): the restart is from 0.02.
    BOOST_TEST(latest.startTimeName() == "0.02");
    BOOST_TEST(latest.startTime() == 0.02);
    BOOST_TEST(latest.value() == 0.02);
    BOOST_TEST(latest.timeName() == "0.02");
    BOOST_TEST(latest.nextWriteTime() == 0.03);
    BOOST_TEST(latest.application() == "pcisphFoam");
    BOOST_TEST(latest.controlDict().isDict("functions"));
    BOOST_TEST(latest.controlDict().subDict("functions").isDict("probes1"));

    std::string first = standardBody;
    first.replace(first.find("latestTime"), 10, "firstTime");
    writeControlDict(dir, first);
    BOOST_TEST(TimeControl(dir).startTimeName() == "0");

    std::string start = standardBody;
    start.replace(start.find("latestTime;\nstartTime 0;"), 24, "startTime;\nstartTime 0.03;");
    writeControlDict(dir, start);
    BOOST_TEST(TimeControl(dir).startTimeName() == "0.03");
}

BOOST_AUTO_TEST_CASE(listsNumericDirectoriesInNumericOrder)
{
    const fs::path dir = makeCase("listing", standardBody,
                                  {"10", "2*", "0.5", "0*", "1e-3", "constant", "postProcessing"});
    std::ofstream(dir / "5") << "a file, not a time directory";
    const auto dirs = listTimeDirectories(dir);
    std::vector<std::string> names;
    for (const auto& d : dirs) names.push_back(d.name);
    BOOST_TEST(names == std::vector<std::string>({"0", "1e-3", "0.5", "2", "10"}), boost::test_tools::per_element());
    BOOST_TEST(dirs[1].value == 1e-3);
    const auto withParticles = listParticleTimes(dir);
    BOOST_REQUIRE_EQUAL(withParticles.size(), 2u);
    BOOST_TEST(withParticles[1].name == "2");
    BOOST_TEST(holdsParticles(dir, dirs[0]));
    BOOST_TEST(!holdsParticles(dir, dirs[2]));
    BOOST_CHECK_THROW(listTimeDirectories(dir / "noSuchCase"), InputError);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(stopping)

BOOST_AUTO_TEST_CASE(writeNowAndNoWriteNow)
{
    const fs::path dir = makeCase("stops", standardBody);
    TimeControl a(dir);
    a.advance(a.limitDeltaT(0.003));
    a.requestWriteNow();
    BOOST_TEST(a.running());
    a.advance(a.limitDeltaT(0.003));
    BOOST_TEST(a.writeTime());
    BOOST_TEST(!a.running());

    TimeControl b(dir);
    b.advance(b.limitDeltaT(0.003));
    b.requestStopNow();
    BOOST_TEST(!b.running());

    std::string body = standardBody;
    body.replace(body.find("stopAt endTime;"), 15, "stopAt nextWrite;");
    writeControlDict(dir, body);
    TimeControl c(dir);
    const Run r = runLoop(c, [](const TimeControl&) { return 0.003; });
    BOOST_TEST(r.written == std::vector<std::string>({"0.01"}), boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(runTimeModificationRereadsAndKeepsOldSettingsOnABrokenEdit)
{
    const fs::path dir = makeCase("modify", standardBody);
    TimeControl t(dir);
    BOOST_TEST(!t.readIfModified());
    t.advance(t.limitDeltaT(0.003));

    // The user moves endTime and writeInterval of the running job.
    std::string body = standardBody;
    body.replace(body.find("endTime 0.05;"), 13, "endTime 0.08;");
    body.replace(body.find("writeInterval 0.01;"), 19, "writeInterval 0.02;");
    writeControlDict(dir, body);
    touchLater(dir, 2);
    BOOST_TEST(t.readIfModified());
    BOOST_TEST(t.endTime() == 0.08);
    BOOST_TEST(t.writeInterval() == 0.02);
    BOOST_TEST(!t.readIfModified()); // read once per change
    const Run r = runLoop(t, [](const TimeControl&) { return 0.003; });
    BOOST_TEST(r.written == std::vector<std::string>({"0.02", "0.04", "0.06", "0.08"}),
               boost::test_tools::per_element());

    // A broken edit: reported, the old settings kept.
    TimeControl u(dir);
    std::string broken = body;
    broken.replace(broken.find("writeControl adjustableRunTime;"), 31, "writeControl sometimes;");
    broken.replace(broken.find("endTime 0.08;"), 13, "endTime 9;");
    writeControlDict(dir, broken);
    touchLater(dir, 4);
    std::ostringstream err;
    auto* old = std::cerr.rdbuf(err.rdbuf());
    const bool changed = u.readIfModified();
    std::cerr.rdbuf(old);
    BOOST_TEST(!changed);
    BOOST_TEST(u.endTime() == 0.08);
    BOOST_TEST(u.writeControl() == "adjustableRunTime");
    BOOST_TEST(has(err.str(), "sometimes"), err.str());
    BOOST_TEST(has(err.str(), "controlDict"), err.str());
    BOOST_TEST(has(err.str(), "keeping the previous settings"), err.str());

    // stopAt writeNow in the file: the next step is written and the run stops.
    std::string writeNow = body;
    writeNow.replace(writeNow.find("stopAt endTime;"), 15, "stopAt writeNow;");
    writeControlDict(dir, writeNow);
    touchLater(dir, 6);
    BOOST_TEST(u.readIfModified());
    BOOST_TEST(u.running());
    u.advance(u.limitDeltaT(0.003));
    BOOST_TEST(u.writeTime());
    BOOST_TEST(!u.running());
}

BOOST_AUTO_TEST_CASE(runTimeModifiableOffIgnoresEdits)
{
    std::string body = standardBody;
    body.replace(body.find("runTimeModifiable yes;"), 22, "runTimeModifiable no;");
    const fs::path dir = makeCase("notModifiable", body);
    TimeControl t(dir);
    body.replace(body.find("endTime 0.05;"), 13, "endTime 0.08;");
    writeControlDict(dir, body);
    touchLater(dir, 2);
    BOOST_TEST(!t.readIfModified());
    BOOST_TEST(t.endTime() == 0.05);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(badInput)

BOOST_AUTO_TEST_CASE(missingControlDict)
{
    const fs::path dir = makeCase("noControlDict", standardBody);
    fs::remove(dir / "system" / "controlDict");
    const std::string what = inputError([&] { TimeControl t(dir); });
    BOOST_TEST(has(what, "missing controlDict"), what);
    BOOST_TEST(has(what, (dir / "system" / "controlDict").string()), what);
}

BOOST_AUTO_TEST_CASE(wrongWordNamesFileLineAndTheAllowedWords)
{
    std::string body = standardBody;
    body.replace(body.find("writeControl adjustableRunTime;"), 31, "writeControl sometimes;");
    const fs::path dir = makeCase("sometimes", body);
    const std::string what = inputError([&] { TimeControl t(dir); });
    BOOST_TEST(has(what, "sometimes"), what);
    BOOST_TEST(has(what, "controlDict line 14"), what); // the header takes 7 lines
    BOOST_TEST(has(what, "adjustableRunTime"), what);
    BOOST_TEST(has(what, "cpuTime"), what);
}

BOOST_AUTO_TEST_CASE(unknownKeywordIsAnError)
{
    std::string body = standardBody;
    body.replace(body.find("endTime 0.05;"), 13, "endtime 0.05;");
    const fs::path dir = makeCase("endtime", body);
    const std::string what = inputError([&] { TimeControl t(dir); });
    BOOST_TEST(has(what, "unknown keyword 'endtime'"), what);
    BOOST_TEST(has(what, "controlDict line 12"), what);
    BOOST_TEST(has(what, "endTime"), what);
}

BOOST_AUTO_TEST_CASE(missingStartTimeDirectory)
{
    std::string body = standardBody;
    body.replace(body.find("latestTime;\nstartTime 0;"), 24, "startTime;\nstartTime 0.5;");
    const fs::path dir = makeCase("noStartDir", body, {"0*", "0.25*"});
    const std::string what = inputError([&] { TimeControl t(dir); });
    BOOST_TEST(has(what, "no time directory for startTime 0.5"), what);
    BOOST_TEST(has(what, "controlDict line 10"), what);
    BOOST_TEST(has(what, "0 0.25"), what);

    const fs::path empty = makeCase("noTimes", standardBody, {});
    const std::string none = inputError([&] { TimeControl t(empty); });
    BOOST_TEST(has(none, "no time directory"), none);
}

BOOST_AUTO_TEST_CASE(badNumbers)
{
    const std::vector<std::pair<std::string, std::string>> cases{
        {"deltaT 0.003;", "deltaT -1;"},
        {"writeInterval 0.01;", "writeInterval 0;"},
        {"purgeWrite 0;", "purgeWrite -2;"},
        {"maxCo 0.3;", "maxCo 0;"},
        {"timePrecision 6;", "timePrecision 40;"},
        {"endTime 0.05;", "endTime soon;"},
        {"runTimeModifiable yes;", "runTimeModifiable perhaps;"}};
    for (const auto& [from, to] : cases) {
        std::string body = standardBody;
        body.replace(body.find(from), from.size(), to);
        const fs::path dir = makeCase("badNumber", body);
        const std::string key = to.substr(0, to.find(' '));
        const std::string what = inputError([&] { TimeControl t(dir); });
        BOOST_TEST(has(what, key), what);
        BOOST_TEST(has(what, "controlDict line"), what);
    }
    // writeControl timeStep counts whole steps.
    std::string body = standardBody;
    body.replace(body.find("writeControl adjustableRunTime;"), 31, "writeControl timeStep;");
    body.replace(body.find("writeInterval 0.01;"), 19, "writeInterval 2.5;");
    const fs::path dir = makeCase("fractionalSteps", body);
    const std::string what = inputError([&] { TimeControl t(dir); });
    BOOST_TEST(has(what, "whole number of steps"), what);
    // functions must be a dictionary.
    const fs::path f = makeCase("functionsWord", "endTime 1;\ndeltaT 0.1;\nwriteInterval 1;\nfunctions none;\n");
    const std::string fw = inputError([&] { TimeControl t(f); });
    BOOST_TEST(has(fw, "functions must be a dictionary"), fw);
    // Required keys.
    const fs::path m = makeCase("noDeltaT", "endTime 1;\nwriteInterval 1;\n");
    const std::string md = inputError([&] { TimeControl t(m); });
    BOOST_TEST(has(md, "deltaT"), md);
}

BOOST_AUTO_TEST_SUITE_END()
