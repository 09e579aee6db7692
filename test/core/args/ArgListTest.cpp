// Tests of ArgList: OpenFOAM-style options, bad options named with a hint, -help, time
// selection, the banner and runApplication's one-message errors.
#define BOOST_TEST_MODULE core_ArgList
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include "core/args/ArgList.hpp"
#include "core/error/InputError.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

namespace {

/// argv from words; argv[0] is the program.
struct Argv
{
    explicit Argv(std::vector<std::string> words) : words_(std::move(words))
    {
        words_.insert(words_.begin(), "prog");
        for (auto& w : words_) ptrs_.push_back(w.data());
        ptrs_.push_back(nullptr);
    }
    int argc() const { return int(words_.size()); }
    char** argv() { return ptrs_.data(); }

private:
    std::vector<std::string> words_;
    std::vector<char*> ptrs_;
};

ArgList standard()
{
    ArgList args("someApp", "does something", "Examples:\n  someApp -case damBreak2D\n");
    args.addOption("backend", "cpu|cuda", "the backend");
    args.addOption("dict", "file", "the dictionary", "system/someDict");
    args.addBoolOption("noFunctionObjects", "do not run the function objects");
    args.addTimeSelectionOptions();
    return args;
}

bool parse(ArgList& args, std::vector<std::string> words)
{
    Argv a(std::move(words));
    return args.parse(a.argc(), a.argv());
}

std::string inputErrorOf(ArgList& args, std::vector<std::string> words)
{
    try {
        parse(args, std::move(words));
    } catch (const InputError& e) {
        return e.what();
    }
    BOOST_FAIL("no InputError");
    return {};
}

/// Captures std::cout or std::cerr while f runs.
template <class F> std::string captured(std::ostream& stream, F f)
{
    std::ostringstream buffer;
    auto* old = stream.rdbuf(buffer.rdbuf());
    try {
        f();
    } catch (...) {
        stream.rdbuf(old);
        throw;
    }
    stream.rdbuf(old);
    return buffer.str();
}

fs::path scratchCase()
{
    fs::path dir = fs::path(PCISPH_BINARY_DIR) / "test" / "scratch" / "args" / "case";
    fs::create_directories(dir);
    return dir;
}

const std::vector<std::string> times{"0", "0.1", "0.2", "0.5", "0.7", "1"};

std::vector<std::string> select(std::vector<std::string> words)
{
    ArgList args = standard();
    BOOST_REQUIRE(parse(args, std::move(words)));
    return args.selectTimes(times);
}

} // namespace

BOOST_AUTO_TEST_CASE(singleDashOptionsAndDefaults)
{
    const fs::path dir = scratchCase();
    ArgList args = standard();
    BOOST_REQUIRE(parse(args, {"-case", dir.string(), "-backend", "cpu", "-noFunctionObjects"}));
    BOOST_TEST(args.caseDir() == dir);
    BOOST_TEST(args.found("backend"));
    BOOST_TEST(args.get("backend") == "cpu");
    BOOST_TEST(args.found("noFunctionObjects"));
    BOOST_TEST(!args.found("latestTime"));
    BOOST_TEST(!args.found("dict"));
    BOOST_TEST(args.get("dict") == "system/someDict"); // the option's default
    BOOST_TEST(args.getOrDefault("time", "0:1") == "0:1");
    BOOST_TEST(args.name() == "someApp");
    BOOST_TEST(args.commandLine() == "someApp -case " + dir.string() + " -backend cpu -noFunctionObjects");

    ArgList plain = standard();
    BOOST_REQUIRE(parse(plain, {}));
    BOOST_TEST(plain.caseDir() == fs::path("."));
    BOOST_TEST(!plain.found("backend"));
    BOOST_CHECK_THROW(plain.get("backend"), InputError); // no default, not given
}

BOOST_AUTO_TEST_CASE(numbersAreChecked)
{
    ArgList args("app", "numbers");
    args.addOption("endTime", "t", "the end");
    args.addOption("n", "count", "a count");
    BOOST_REQUIRE(parse(args, {"-endTime", "2.5e-1", "-n", "12"}));
    BOOST_TEST(args.getDouble("endTime") == 0.25);
    BOOST_TEST(args.getLong("n") == 12);

    ArgList bad("app", "numbers");
    bad.addOption("endTime", "t", "the end");
    bad.addOption("n", "count", "a count");
    BOOST_REQUIRE(parse(bad, {"-endTime", "soon", "-n", "1.5"}));
    try {
        bad.getDouble("endTime");
        BOOST_FAIL("no error");
    } catch (const InputError& e) {
        BOOST_TEST(std::string(e.what()).find("option -endTime of app expects a number, got 'soon'") !=
                   std::string::npos);
    }
    BOOST_CHECK_THROW(bad.getLong("n"), InputError);
}

BOOST_AUTO_TEST_CASE(unknownOptionIsNamedWithASuggestionAndTheHelpHint)
{
    ArgList args = standard();
    const std::string what = inputErrorOf(args, {"-latestTme"});
    BOOST_TEST(what.find("unknown option '-latestTme' for someApp") != std::string::npos, what);
    BOOST_TEST(what.find("did you mean '-latestTime'?") != std::string::npos, what);
    BOOST_TEST(what.find("run 'someApp -help' for the usage") != std::string::npos, what);

    ArgList noGuess = standard();
    const std::string abbreviated = inputErrorOf(noGuess, {"-back", "cpu"}); // no abbreviations
    BOOST_TEST(abbreviated.find("'-back'") != std::string::npos, abbreviated);
}

BOOST_AUTO_TEST_CASE(missingValueAndStrayArgumentsAreErrors)
{
    ArgList a = standard();
    const std::string missing = inputErrorOf(a, {"-case"});
    BOOST_TEST(missing.find("'-case'") != std::string::npos, missing);
    BOOST_TEST(missing.find("-help") != std::string::npos, missing);

    ArgList b = standard();
    const std::string stray = inputErrorOf(b, {"damBreak2D"});
    BOOST_TEST(stray.find("unexpected argument 'damBreak2D'") != std::string::npos, stray);

    ArgList c = standard();
    const std::string noCase = inputErrorOf(c, {"-case", "/no/such/case"});
    BOOST_TEST(noCase.find("case directory '/no/such/case' does not exist") != std::string::npos, noCase);
}

BOOST_AUTO_TEST_CASE(positionalArguments)
{
    ArgList args("sphDictionary", "queries dictionaries");
    args.addArgument("FILE", "the dictionary file");
    args.addBoolOption("keywords", "list the keywords");
    BOOST_REQUIRE(parse(args, {"system/controlDict", "-keywords"}));
    BOOST_REQUIRE_EQUAL(args.arguments().size(), 1u);
    BOOST_TEST(args.arguments()[0] == "system/controlDict");
    BOOST_TEST(args.found("keywords"));

    ArgList none("sphDictionary", "queries dictionaries");
    none.addArgument("FILE", "the dictionary file");
    const std::string what = inputErrorOf(none, {"-case", "."});
    BOOST_TEST(what.find("sphDictionary expects FILE") != std::string::npos, what);
}

BOOST_AUTO_TEST_CASE(helpPrintsUsageAndStops)
{
    ArgList args = standard();
    bool go = true;
    const std::string out = captured(std::cout, [&] { go = parse(args, {"-help"}); });
    BOOST_TEST(!go);
    for (const char* part :
         {"Usage: someApp [OPTIONS]", "does something", "-backend <cpu|cuda>", "-case <dir>", "(default: .)",
          "-latestTime", "-time <ranges>", "-noFunctionObjects", "Examples:\n  someApp -case damBreak2D"})
        BOOST_TEST(out.find(part) != std::string::npos, "no '" << part << "' in\n" << out);
}

BOOST_AUTO_TEST_CASE(timeSelection)
{
    using V = std::vector<std::string>;
    BOOST_TEST(select({}) == times, boost::test_tools::per_element());
    BOOST_TEST(select({"-time", "0.1:0.5,0.7"}) == V({"0.1", "0.2", "0.5", "0.7"}), boost::test_tools::per_element());
    BOOST_TEST(select({"-time", ":0.1"}) == V({"0", "0.1"}), boost::test_tools::per_element());
    BOOST_TEST(select({"-time", "0.6:"}) == V({"0.7", "1"}), boost::test_tools::per_element());
    BOOST_TEST(select({"-time", "0.3"}) == V({"0.2"}), boost::test_tools::per_element()); // closest, as OpenFOAM
    BOOST_TEST(select({"-time", "0.50000000001"}) == V({"0.5"}), boost::test_tools::per_element());
    BOOST_TEST(select({"-latestTime"}) == V({"1"}), boost::test_tools::per_element());
    BOOST_TEST(select({"-noZero"}) == V({"0.1", "0.2", "0.5", "0.7", "1"}), boost::test_tools::per_element());
    BOOST_TEST(select({"-time", "0:0.1", "-noZero"}) == V({"0.1"}), boost::test_tools::per_element());
    BOOST_TEST(select({"-time", "0", "-latestTime"}) == V({"0", "1"}), boost::test_tools::per_element());

    ArgList onlyZero = standard();
    BOOST_REQUIRE(parse(onlyZero, {"-latestTime", "-noZero"}));
    BOOST_TEST(onlyZero.selectTimes({"0"}).empty());

    for (const char* bad : {"0.1:x", "abc", "0.1:0.2:0.3", ","}) {
        ArgList args = standard();
        BOOST_REQUIRE(parse(args, {"-time", bad}));
        try {
            args.selectTimes(times);
            BOOST_FAIL("no error for -time " << bad);
        } catch (const InputError& e) {
            BOOST_TEST(std::string(e.what()).find("option -time of someApp") != std::string::npos, e.what());
        }
    }
}

BOOST_AUTO_TEST_CASE(bannerNamesVersionBuildBackendsHostCaseAndPid)
{
    const fs::path dir = scratchCase();
    ArgList args = standard();
    BOOST_REQUIRE(parse(args, {"-case", dir.string()}));
    std::ostringstream os;
    args.printBanner(os);
    const std::string banner = os.str();
    char host[256] = "";
    ::gethostname(host, sizeof host - 1);
    for (const std::string& part : {std::string("pcisphFoam ") + PCISPH_VERSION, std::string("Build    : "),
                                    std::string("Backends : cpu (OpenMP)"), std::string("Exec     : someApp -case "),
                                    std::string("Host     : ") + host, "PID      : " + std::to_string(::getpid()),
                                    "Case     : " + fs::weakly_canonical(fs::absolute(dir)).string(),
                                    std::string("Date     : "), std::string("Time     : ")})
        BOOST_TEST(banner.find(part) != std::string::npos, "no '" << part << "' in\n" << banner);
#if defined(PCISPH_HAVE_CUDA)
    BOOST_TEST(banner.find("cuda") != std::string::npos);
#else
    BOOST_TEST(banner.find("cuda") == std::string::npos);
#endif
}

BOOST_AUTO_TEST_CASE(runApplicationTurnsErrorsIntoOneMessageAndExitCode)
{
    int code = -1;
    std::string err = captured(std::cerr, [&] {
        code = runApplication("someApp", []() -> int {
            throw InputError("system/controlDict", 21, "unknown keyword 'endtime'", "did you mean 'endTime'?");
        });
    });
    BOOST_TEST(code == 1);
    BOOST_TEST(err ==
               "\n--> someApp: unknown keyword 'endtime' in system/controlDict line 21; did you mean 'endTime'?\n\n");

    err = captured(std::cerr, [&] {
        code = runApplication("someApp",
                              []() -> int { throw std::runtime_error("cannot write 0/particles.vtu: disk full"); });
    });
    BOOST_TEST(code == 1);
    BOOST_TEST(err == "\n--> someApp: cannot write 0/particles.vtu: disk full\n\n");

    err = captured(std::cerr, [&] { code = runApplication("someApp", [] { return 3; }); });
    BOOST_TEST(code == 3);
    BOOST_TEST(err.empty());

    // A bad option through the whole path: parse inside runApplication.
    err = captured(std::cerr, [&] {
        code = runApplication("someApp", [] {
            ArgList args = standard();
            return parse(args, {"-bogus"}) ? 0 : 0;
        });
    });
    BOOST_TEST(code == 1);
    BOOST_TEST(err.find("--> someApp: unknown option '-bogus'") != std::string::npos, err);
}
