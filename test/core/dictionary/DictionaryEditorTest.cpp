// DictionaryEditor and sphDictionary tests: an edit changes only its entry (every other byte
// stays), bad edits change nothing, and OpenFOAM's foamDictionary still reads edited files.
#define BOOST_TEST_MODULE core_DictionaryEditor
#include <boost/test/unit_test.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>

#include "core/dictionary/Dictionary.hpp"
#include "core/dictionary/DictionaryEditor.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

namespace {

const std::string controlDict = R"(/*--------------------------------*- C++ -*----------------------------------*\
  pcisphFoam test case
\*---------------------------------------------------------------------------*/
FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      controlDict;
}
// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

application     pcisphFoam;

startFrom       startTime;   // or latestTime

startTime       0;

endTime         0.5;

deltaT          1e-4;

/* write every 0.05 s */
writeControl    adjustableRunTime;
writeInterval   0.05;

purgeWrite      0;
runTimeModifiable yes;
flagged;

functions
{
    probes1
    {
        type            probes;
        fields          (p U);
        probeLocations  ((0.1 0.1 0) (0.2 0.1 0));
    }
    front { type surgeFront; }
}

// ************************************************************************* //
)";

std::string replaced(const std::string& text, const std::string& from, const std::string& to)
{
    const auto at = text.find(from);
    BOOST_REQUIRE(at != std::string::npos);
    std::string s = text;
    s.replace(at, from.size(), to);
    return s;
}

struct TempDir
{
    fs::path path;
    TempDir()
    {
        std::random_device rd;
        path = fs::temp_directory_path() / ("pcisphEditorTest-" + std::to_string(rd()) + std::to_string(rd()));
        fs::create_directories(path / "system");
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

std::string readFile(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Runs a shell command; returns its exit status and stdout (stderr into err if given).
int runCommand(const std::string& cmd, std::string& out)
{
    out.clear();
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return -1;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    const int status = ::pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string sphDictionary() { return std::string(PCISPH_BINARY_DIR) + "/bin/sphDictionary"; }

std::string foamDictionary()
{
    for (const char* p : {"/usr/bin/foamDictionary"})
        if (fs::exists(p) && fs::exists("/usr/share/openfoam/etc")) return p;
    return "";
}

} // namespace

BOOST_AUTO_TEST_CASE(setChangesOnlyTheValue)
{
    DictionaryEditor ed(controlDict, "system/controlDict");
    ed.set("endTime", "2");
    BOOST_TEST(ed.text() == replaced(controlDict, "endTime         0.5;", "endTime         2;"));
    // The comment after the value and the whole layout stay.
    DictionaryEditor ed2(controlDict, "system/controlDict");
    ed2.set("startFrom", "latestTime");
    BOOST_TEST(ed2.text() == replaced(controlDict, "startFrom       startTime;   // or latestTime",
                                      "startFrom       latestTime;   // or latestTime"));
    BOOST_TEST(Dictionary::parse(ed2.text()).get<std::string>("startFrom") == "latestTime");
}

BOOST_AUTO_TEST_CASE(setScopedEntries)
{
    DictionaryEditor ed(controlDict, "system/controlDict");
    ed.set("functions.probes1.fields", "(p)");
    BOOST_TEST(ed.text() == replaced(controlDict, "fields          (p U);", "fields          (p);"));
    DictionaryEditor ed2(controlDict, "system/controlDict");
    ed2.set("functions/front/type", "interfaceHeight");
    BOOST_TEST(ed2.text() == replaced(controlDict, "front { type surgeFront; }", "front { type interfaceHeight; }"));
    DictionaryEditor ed3(controlDict, "system/controlDict");
    ed3.set("flagged", "on");
    BOOST_TEST(ed3.text() == replaced(controlDict, "flagged;", "flagged on;"));
}

BOOST_AUTO_TEST_CASE(addMissingEntries)
{
    DictionaryEditor ed(controlDict, "system/controlDict");
    ed.set("functions.probes1.writeInterval", "10");
    BOOST_TEST(ed.text() == replaced(controlDict, "        probeLocations  ((0.1 0.1 0) (0.2 0.1 0));\n",
                                     "        probeLocations  ((0.1 0.1 0) (0.2 0.1 0));\n"
                                     "        writeInterval   10;\n"));
    // A new top-level entry goes after the last entry, before the closing banner.
    DictionaryEditor top(controlDict, "system/controlDict");
    top.set("maxCo", "0.4");
    BOOST_TEST(top.text() == replaced(controlDict, "    front { type surgeFront; }\n}\n",
                                      "    front { type surgeFront; }\n}\nmaxCo           0.4;\n"));
    // Missing parents are created; a one-line dictionary stays on its line.
    DictionaryEditor nested(controlDict, "system/controlDict");
    nested.set("functions.heights.locations", "((0 0 0))");
    nested.set("functions.front.writeControl", "timeStep");
    const auto d = Dictionary::parse(nested.text());
    BOOST_TEST(d.subDict("functions").subDict("heights").valueText("locations") == "( ( 0 0 0 ) )");
    BOOST_TEST(d.subDict("functions").subDict("front").get<std::string>("writeControl") == "timeStep");
    BOOST_TEST(nested.text().find("front { type surgeFront; writeControl    timeStep; }") != std::string::npos);
    BOOST_TEST(nested.text().find("    heights\n    {\n        locations       ((0 0 0));\n    }\n}\n") !=
               std::string::npos);
}

BOOST_AUTO_TEST_CASE(dictionaryValues)
{
    DictionaryEditor ed(controlDict, "system/controlDict");
    ed.set("functions.front", "{ type interfaceHeight; locations ((0 0 0)); }");
    BOOST_TEST(ed.text() == replaced(controlDict, "front { type surgeFront; }",
                                     "front { type interfaceHeight; locations ((0 0 0)); }"));
    ed.set("functions.front", "none");
    BOOST_TEST(Dictionary::parse(ed.text()).subDict("functions").get<std::string>("front") == "none");
    ed.set("endTime", "{ a 1; }");
    BOOST_TEST(Dictionary::parse(ed.text()).subDict("endTime").get<int>("a") == 1);
}

BOOST_AUTO_TEST_CASE(removeEntries)
{
    DictionaryEditor ed(controlDict, "system/controlDict");
    ed.remove("purgeWrite");
    BOOST_TEST(ed.text() == replaced(controlDict, "purgeWrite      0;\n", ""));
    DictionaryEditor ed2(controlDict, "system/controlDict");
    ed2.remove("functions.probes1");
    const auto d = Dictionary::parse(ed2.text());
    BOOST_TEST(d.subDict("functions").keywords() == (std::vector<std::string>{"front"}));
    BOOST_TEST(ed2.text().find("/* write every 0.05 s */") != std::string::npos);
    DictionaryEditor ed3(controlDict, "system/controlDict");
    ed3.remove("startFrom"); // its trailing comment goes with it
    BOOST_TEST(ed3.text() == replaced(controlDict, "startFrom       startTime;   // or latestTime\n", ""));
}

BOOST_AUTO_TEST_CASE(badEditsChangeNothing)
{
    DictionaryEditor ed(controlDict, "system/controlDict");
    auto message = [&](auto f) {
        try {
            f();
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    BOOST_TEST(message([&] { ed.set("endTime", "(1 2"); }).find("setting 'endTime' to '(1 2'") == 0u);
    BOOST_TEST(message([&] { ed.set("endTime", "1; writeNow yes"); }) ==
               "setting 'endTime' to '1; writeNow yes': bad value in system/controlDict; give one value, e.g. 0.5, "
               "(0 0 1) or { type x; }");
    BOOST_TEST(message([&] { ed.set("endTime.x", "1"); }) ==
               "'endTime' in 'endTime.x' is not a dictionary in system/controlDict line 19");
    BOOST_TEST(message([&] { ed.set("endTime", "\"open"); }).find("unterminated string") != std::string::npos);
    BOOST_TEST(message([&] { ed.remove("nothing"); }) == "no entry 'nothing' to remove in system/controlDict");
    BOOST_TEST(message([&] { ed.set("endTime", "#calc \"1+1\""); }).find("unsupported directive '#calc'") !=
               std::string::npos);
    BOOST_TEST(ed.text() == controlDict);
    BOOST_TEST(message([&] { DictionaryEditor::read("no/such/file"); }) ==
               "cannot open dictionary file (no such file or not readable) in no/such/file");
}

BOOST_AUTO_TEST_CASE(atomicWrite)
{
    TempDir t;
    const fs::path file = t.path / "system/controlDict";
    std::ofstream(file) << controlDict;
    fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    DictionaryEditor ed = DictionaryEditor::read(file);
    ed.set("deltaT", "2e-4");
    ed.write(file);
    BOOST_TEST(readFile(file) == replaced(controlDict, "deltaT          1e-4;", "deltaT          2e-4;"));
    BOOST_TEST(((fs::status(file).permissions() & fs::perms::all) ==
                (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read)));
    int files = 0;
    for (const auto& e : fs::directory_iterator(t.path / "system")) files += e.is_regular_file() ? 1 : 0;
    BOOST_TEST(files == 1); // no temporary left behind
}

BOOST_AUTO_TEST_CASE(sphDictionaryCommand)
{
    TempDir t;
    const fs::path file = t.path / "system/controlDict";
    std::ofstream(file) << controlDict;
    const std::string s = sphDictionary() + " ";
    const std::string f = " '" + file.string() + "'";
    std::string out;
    BOOST_TEST(runCommand(s + f + " -entry endTime -value", out) == 0);
    BOOST_TEST(out == "0.5\n");
    BOOST_TEST(runCommand(s + f + " -entry functions.probes1.fields", out) == 0);
    BOOST_TEST(out == "fields          ( p U );\n");
    BOOST_TEST(runCommand(s + f + " -entry functions -keywords", out) == 0);
    BOOST_TEST(out == "probes1\nfront\n");
    BOOST_TEST(runCommand(s + f + " -entry endTime -set 1.5", out) == 0);
    BOOST_TEST(runCommand(s + f + " -set 'functions/probes1/writeControl=timeStep'", out) == 0);
    BOOST_TEST(runCommand(s + f + " -entry purgeWrite -remove", out) == 0);
    std::string expected = replaced(controlDict, "endTime         0.5;", "endTime         1.5;");
    expected = replaced(expected, "purgeWrite      0;\n", "");
    expected = replaced(expected, "        probeLocations  ((0.1 0.1 0) (0.2 0.1 0));\n",
                        "        probeLocations  ((0.1 0.1 0) (0.2 0.1 0));\n        writeControl    timeStep;\n");
    BOOST_TEST(readFile(file) == expected);
    // -add of a dictionary into an existing one merges (foamDictionary's -add).
    BOOST_TEST(runCommand(s + f + " -entry functions.front -add '{ writeControl timeStep; }'", out) == 0);
    expected = replaced(expected, "front { type surgeFront; }", "front { type surgeFront; writeControl    timeStep; }");
    BOOST_TEST(readFile(file) == expected);
    // A bad edit: exit 1, one message on stderr naming the file, the file untouched.
    BOOST_TEST(runCommand(s + f + " -entry endTime -set '(1 2' 2>&1", out) == 1);
    BOOST_TEST(out.find("setting 'endTime' to '(1 2'") != std::string::npos);
    BOOST_TEST(out.find(file.string()) != std::string::npos);
    BOOST_TEST(readFile(file) == expected);
    BOOST_TEST(runCommand(s + " '" + (t.path / "system/missing").string() + "' -keywords 2>&1", out) == 1);
    BOOST_TEST(out.find("cannot open dictionary file") != std::string::npos);
    BOOST_TEST(runCommand(s + f + " -entry nothing -value 2>&1", out) == 1);
    BOOST_TEST(out.find("no entry 'nothing'") != std::string::npos);
    BOOST_TEST(runCommand(s + " -help", out) == 0);
    BOOST_TEST(out.find("Examples:") != std::string::npos);

    // OpenFOAM's own foamDictionary still reads the edited file and sees the edits.
    const std::string foam = foamDictionary();
    if (foam.empty()) {
        BOOST_TEST_MESSAGE("foamDictionary not installed: the OpenFOAM check is skipped");
        return;
    }
    const std::string env = "WM_PROJECT_DIR=/usr/share/openfoam ";
    BOOST_TEST(runCommand(env + foam + f + " -entry endTime -value 2>&1", out) == 0);
    BOOST_TEST(out == "1.5\n");
    BOOST_TEST(runCommand(env + foam + f + " -entry functions/probes1/writeControl -value 2>&1", out) == 0);
    BOOST_TEST(out == "timeStep\n");
    BOOST_TEST(runCommand(env + foam + f + " -keywords 2>&1", out) == 0);
    BOOST_TEST(out.find("purgeWrite") == std::string::npos);
    BOOST_TEST(out.find("runTimeModifiable") != std::string::npos);
}
