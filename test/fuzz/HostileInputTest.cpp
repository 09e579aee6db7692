// Hostile input, one case at a time: truncated, empty, wrong-typed, huge and deeply nested
// dictionaries, #include cycles, $variable recursion, a directory for a file, and broken
// particles.vtu and particles.vtu.series files (HostileParticleFileTest.cpp). Each must give a
// pcisph::InputError that names the file, in bounded time and memory, never a crash. Every case
// runs in a child process with limits on time and address space (HostileInput.hpp).
#define BOOST_TEST_MODULE fuzz_HostileInput
#include <boost/test/unit_test.hpp>

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "HostileInput.hpp"
#include "VtuSamples.hpp"
#include "core/dictionary/Dictionary.hpp"
#include "core/error/InputError.hpp"

namespace fs = std::filesystem;
using namespace pcisph;
using namespace pcisph::hostile;

namespace {

const std::string header =
    "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n    object controlDict;\n}\n";

/// A realistic controlDict, to be cut at every offset.
const std::string controlDict = header + R"(
application     pcisphFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         1.5;
deltaT          1e-4;
writeControl    adjustableRunTime;
writeInterval   0.05;
purgeWrite      0;
timeFormat      general;
timePrecision   6;
runTimeModifiable yes;
adjustTimeStep  on;
maxCo           0.2;
/* block
   comment */
gauges          ((0.1 0.2 0) (0.3 0.2 0));
functions
{
    probes
    {
        type            probes;
        fields          (p U);
        probeLocations  ( (0.5 0.1 0) );
        name            "probe \"one\"";
    }
    height { type interfaceHeight; locations $..gauges; }
}
)";

/// Reads `file` and looks up every keyword the solver would, as each type.
void readAndLookUp(const fs::path& file)
{
    const Dictionary d = Dictionary::read(file);
    (void)d.toString();
    for (const std::string& k : d.keywords()) {
        if (d.isDict(k)) continue;
        try {
            (void)d.get<double>(k);
        } catch (const InputError&) {
        }
        try {
            (void)d.get<std::vector<Vec3>>(k);
        } catch (const InputError&) {
        }
        try {
            (void)d.get<std::string>(k);
        } catch (const InputError&) {
        }
    }
}

} // namespace

// =============================================================================================
BOOST_AUTO_TEST_SUITE(dictionaries)

BOOST_AUTO_TEST_CASE(missingFileAndDirectoryAreInputErrorsNamingThePath)
{
    const fs::path dir = scratch("missing");
    const fs::path missing = dir / "system" / "controlDict";
    requireInputErrorNaming(isolated([&] { Dictionary::read(missing); }), missing.string());
    fs::create_directories(dir / "constant" / "g");
    const fs::path asDir = dir / "constant" / "g";
    requireInputErrorNaming(isolated([&] { Dictionary::read(asDir); }), asDir.string());
}

BOOST_AUTO_TEST_CASE(emptyFileHasNoKeywordsAndALookupNamesTheFile)
{
    const fs::path dir = scratch("empty");
    for (const std::string& text :
         {std::string(), std::string("\n\n   \t\n"), std::string("// only a comment\n/* and another */\n")}) {
        const fs::path file = writeText(dir / "system" / "controlDict", text);
        requireInputErrorNaming(isolated([&] { (void)Dictionary::read(file).get<double>("deltaT"); }), file.string());
    }
}

BOOST_AUTO_TEST_CASE(truncatedAtEveryOffsetIsValidOrAnInputError)
{
    const fs::path dir = scratch("truncated");
    const fs::path file = dir / "system" / "controlDict";
    // One child for all the cuts: it stops at the first that does anything but parse or throw
    // an InputError naming the file.
    const Outcome o = isolated(
        [&] {
            for (std::size_t n = 0; n < controlDict.size(); ++n) {
                writeText(file, controlDict.substr(0, n));
                try {
                    readAndLookUp(file);
                } catch (const InputError& e) {
                    if (std::string(e.what()).find(file.string()) == std::string::npos)
                        throw std::runtime_error("cut at " + std::to_string(n) +
                                                 ": message without the file: " + e.what());
                } catch (const std::exception& e) {
                    throw std::runtime_error("cut at " + std::to_string(n) + ": " + e.what());
                }
            }
        },
        120);
    BOOST_TEST_MESSAGE("  " << describe(o));
    BOOST_CHECK_MESSAGE(o.kind == Outcome::returned, describe(o));
    // The obvious cuts give the obvious errors.
    writeText(file, controlDict.substr(0, controlDict.find("probeLocations")));
    requireInputErrorNaming(isolated([&] { Dictionary::read(file); }), file.string());
    writeText(file, header + "deltaT 1e-4");
    requireInputErrorNaming(isolated([&] { Dictionary::read(file); }), file.string());
    writeText(file, header + "name \"unterminated;\n");
    requireInputErrorNaming(isolated([&] { Dictionary::read(file); }), file.string());
    writeText(file, header + "/* unterminated comment\n");
    requireInputErrorNaming(isolated([&] { Dictionary::read(file); }), file.string());
    writeText(file, header.substr(0, header.size() / 2));
    requireInputErrorNaming(isolated([&] { Dictionary::read(file); }), file.string());
}

BOOST_AUTO_TEST_CASE(wrongTypedValuesAreInputErrorsNamingTheFile)
{
    const fs::path dir = scratch("wrongType");
    const fs::path file = writeText(dir / "system" / "controlDict", header + R"(
deltaT      abc;
endTime     (1 2);
adjust      maybe;
n           1.5;
big         1e100;
huge        99999999999999999999;
v           (1 2);
vs          ((1 2 3) (4 5));
w           1 2 3;
sub         { a 1; }
)");
    const auto get = [&](auto tag, const char* key) {
        using T = decltype(tag);
        return isolated([&, key] { (void)Dictionary::read(file).get<T>(key); });
    };
    requireInputErrorNaming(get(double(), "deltaT"), file.string());
    requireInputErrorNaming(get(double(), "endTime"), file.string());
    requireInputErrorNaming(get(bool(), "adjust"), file.string());
    requireInputErrorNaming(get(int(), "n"), file.string());
    requireInputErrorNaming(get(int(), "big"), file.string());
    requireInputErrorNaming(get(long(), "huge"), file.string());
    requireInputErrorNaming(get(Vec3(), "v"), file.string());
    requireInputErrorNaming(get(std::vector<Vec3>(), "vs"), file.string());
    requireInputErrorNaming(get(double(), "w"), file.string());
    requireInputErrorNaming(get(double(), "sub"), file.string());
    requireInputErrorNaming(get(std::string(), "sub"), file.string());
    requireInputErrorNaming(isolated([&] { (void)Dictionary::read(file).subDict("deltaT"); }), file.string());
    requireInputErrorNaming(isolated([&] {
                                (void)Dictionary::read(file).getWord("adjust", {"yes", "no"});
                            }),
                            file.string());
    requireInputErrorNaming(isolated([&] { (void)Dictionary::read(file).getInRange<double>("big", 0, 1); }),
                            file.string());
}

BOOST_AUTO_TEST_CASE(garbageBytesAreAnInputError)
{
    const fs::path dir = scratch("garbage");
    std::string bytes;
    for (int i = 0; i < 4096; ++i) bytes += char((i * 7919 + 13) % 256);
    const fs::path file = writeText(dir / "system" / "controlDict", bytes);
    requireNoFailure(isolated([&] { readAndLookUp(file); }), file.string());
    const fs::path nul = writeText(dir / "system" / "nul", std::string("deltaT 1\0e-4;\n", 14));
    requireNoFailure(isolated([&] { readAndLookUp(nul); }), nul.string());
}

BOOST_AUTO_TEST_CASE(includeCyclesAreInputErrorsNamingTheFiles)
{
    const fs::path dir = scratch("includeCycle");
    // A file that includes itself.
    const fs::path self = writeText(dir / "system" / "controlDict", header + "a 1;\n#include \"controlDict\"\n");
    requireInputErrorNaming(isolated([&] { Dictionary::read(self); }), "controlDict");
    // Two files that include each other, reached through a relative path.
    writeText(dir / "system" / "first", "x 1;\n#include \"../constant/second\"\n");
    writeText(dir / "constant" / "second", "y 2;\n#include \"../system/first\"\n");
    const fs::path top = writeText(dir / "system" / "top", header + "#include \"first\"\n");
    requireInputErrorNaming(isolated([&] { Dictionary::read(top); }), "first");
    // #includeEtc of a file that includes itself by its absolute path.
    const fs::path etcDir = dir / "etc";
    const fs::path etcFile = etcDir / "caseDicts" / "loop";
    writeText(etcFile, "#include \"" + etcFile.string() + "\"\n");
    const fs::path viaEtc = writeText(dir / "system" / "viaEtc", "#includeEtc \"caseDicts/loop\"\n");
    DictionaryReadOptions opts;
    opts.etcDirs = {etcDir};
    requireInputErrorNaming(isolated([&] { Dictionary::read(viaEtc, opts); }), "loop");
    // A long chain without a cycle: fine, or a clear limit.
    for (int i = 0; i < 200; ++i)
        writeText(dir / "chain" / std::to_string(i),
                  "k" + std::to_string(i) + " " + std::to_string(i) + ";\n" +
                      (i + 1 < 200 ? "#include \"" + std::to_string(i + 1) + "\"\n" : ""));
    requireNoFailure(isolated([&] { Dictionary::read(dir / "chain" / "0"); }), "chain");
}

BOOST_AUTO_TEST_CASE(includeOfADirectoryOrADeviceIsAnInputError)
{
    const fs::path dir = scratch("includeDevice");
    fs::create_directories(dir / "system" / "sub");
    const fs::path ofDir = writeText(dir / "system" / "ofDir", "#include \"sub\"\n");
    requireInputErrorNaming(isolated([&] { Dictionary::read(ofDir); }), ofDir.string());
    // An endless file: read within bounded memory and time, or refused.
    const fs::path ofZero = writeText(dir / "system" / "ofZero", "#include \"/dev/zero\"\n");
    requireInputErrorNaming(isolated([&] { Dictionary::read(ofZero); }, 30, 2048), ofZero.string());
}

BOOST_AUTO_TEST_CASE(variableRecursionIsAnInputError)
{
    const fs::path dir = scratch("recursion");
    const std::vector<std::string> cases = {
        "a $b;\nb $a;\n",                // b is not defined before a
        "a $a;\n",                       // refers to itself
        "a 1;\na $a;\nb $b;\n",          // a redefinition is fine, b is not
        "d { e $d; }\n",                 // a dictionary that holds itself
        "d { e { f $..e; } }\n",         // scoped, to the entry being defined
        "d { $d; }\n",                   // merged into itself
        "a ${a};\n",                     // braced form
        "x { y 1; }\nx { $x; z $x; }\n", // merged with itself
        "a \"$a\";\n#include \"$a\"\n",  // in a string and a file name
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const fs::path file = writeText(dir / "system" / ("case" + std::to_string(i)), cases[i]);
        BOOST_TEST_MESSAGE("case " << i << ": " << cases[i]);
        // a redefined $a is valid; the rest must be errors. None may crash or loop.
        if (i == 2 || i == 7 || i == 8) requireNoFailure(isolated([&] { readAndLookUp(file); }), file.string());
        else requireInputErrorNaming(isolated([&] { readAndLookUp(file); }), file.string());
    }
}

BOOST_AUTO_TEST_CASE(exponentialVariableExpansionIsBounded)
{
    // Each level doubles the previous one: 2^40 tokens from 1 kB of text ("billion laughs").
    std::string text = "a0 (x x);\n";
    for (int i = 1; i <= 40; ++i)
        text += "a" + std::to_string(i) + " ($a" + std::to_string(i - 1) + " $a" + std::to_string(i - 1) + ");\n";
    const fs::path file = writeText(scratch("laughs") / "system" / "controlDict", text);
    requireInputErrorNaming(isolated([&] { readAndLookUp(file); }, 30, 2048), file.string());
    // The same with dictionaries merged into dictionaries.
    std::string dicts = "d0 { x 1; y 2; }\n";
    for (int i = 1; i <= 40; ++i)
        dicts += "d" + std::to_string(i) + " { a { $d" + std::to_string(i - 1) + "; } b { $d" + std::to_string(i - 1) +
                 "; } }\n";
    const fs::path dictFile = writeText(scratch("laughsDict") / "system" / "controlDict", dicts);
    requireInputErrorNaming(isolated([&] { readAndLookUp(dictFile); }, 30, 2048), dictFile.string());
}

BOOST_AUTO_TEST_CASE(deeplyNestedDictionaryIsAnInputErrorNotAStackOverflow)
{
    const int depth = 100000;
    std::string text;
    text.reserve(std::size_t(depth) * 6);
    for (int i = 0; i < depth; ++i) text += "a { ";
    text += "b 1; ";
    for (int i = 0; i < depth; ++i) text += "} ";
    const fs::path file = writeText(scratch("deep") / "system" / "controlDict", text);
    requireInputErrorNaming(isolated([&] { readAndLookUp(file); }), file.string());
    // Without the closing braces: the depth, not the end of the file, is the first problem.
    const fs::path open = writeText(scratch("deepOpen") / "system" / "controlDict",
                                    text.substr(0, std::size_t(depth) * 4));
    requireInputErrorNaming(isolated([&] { readAndLookUp(open); }), open.string());
}

BOOST_AUTO_TEST_CASE(deeplyNestedListIsValidOrAnInputError)
{
    const int depth = 100000;
    const std::string text = "a " + std::string(depth, '(') + "1" + std::string(depth, ')') + ";\n";
    const fs::path file = writeText(scratch("deepList") / "system" / "controlDict", text);
    requireNoFailure(isolated([&] {
                         const Dictionary d = Dictionary::read(file);
                         (void)d.toString();
                         try {
                             (void)d.get<std::vector<double>>("a");
                         } catch (const InputError&) {
                         }
                         const Dictionary copy = d;
                         (void)copy.valueText("a");
                     }),
                     file.string());
}

BOOST_AUTO_TEST_CASE(fiftyMegabytesOfNestedBracesEndQuickly)
{
    // 12.5 million levels in 50 MB.
    std::string text;
    text.reserve(50u << 20);
    while (text.size() < (50u << 20)) text += "a { ";
    const fs::path file = writeText(scratch("braces") / "system" / "controlDict", text);
    text.clear();
    text.shrink_to_fit();
    requireInputErrorNaming(isolated([&] { readAndLookUp(file); }, 30, 2048), file.string());
}

BOOST_AUTO_TEST_CASE(tenMillionElementListIsReadInBoundedTimeAndMemory)
{
    const std::size_t n = 10000000;
    std::string text = header + "values (";
    text.reserve(n * 8);
    for (std::size_t i = 0; i < n; ++i) text += std::to_string(i % 1000) + (i % 20 == 19 ? "\n" : " ");
    text += ");\n";
    const fs::path file = writeText(scratch("hugeList") / "system" / "controlDict", text);
    text.clear();
    text.shrink_to_fit();
    const Outcome o = isolated(
        [&] {
            const Dictionary d = Dictionary::read(file);
            const auto values = d.get<std::vector<double>>("values");
            if (values.size() != n || values[1234567] != 567)
                throw std::runtime_error("the list read back wrong: " + std::to_string(values.size()) + " values");
        },
        60, 3072);
    BOOST_TEST_MESSAGE("  " << describe(o));
    // Reading it is fine; refusing it with a clear error is fine too.
    BOOST_CHECK_MESSAGE(o.kind == Outcome::returned || o.kind == Outcome::inputError, describe(o));
    if (o.kind == Outcome::inputError)
        BOOST_CHECK_MESSAGE(o.message.find(file.string()) != std::string::npos, o.message);
}

BOOST_AUTO_TEST_CASE(parseOfTextNamesTheGivenName)
{
    for (const std::string& text : {std::string("a {"), std::string("a 1"), std::string("}"),
                                    std::string("a $undefinedVariable;"), std::string("#include")})
        requireInputErrorNaming(isolated([&] { Dictionary::parse(text, "system/sphSolution"); }), "system/sphSolution");
}

BOOST_AUTO_TEST_CASE(keptDictionaryReproducersAreInputErrors)
{
    // The inputs that once made the fuzz targets fail, read as files here too.
    for (const char* target : {"fuzzDictionary", "fuzzDictionaryInclude"}) {
        const fs::path dir = fs::path(PCISPH_SOURCE_DIR) / "test" / "fuzz" / "regressions" / target;
        if (!fs::is_directory(dir)) continue;
        for (const auto& entry : fs::directory_iterator(dir)) {
            const fs::path file = entry.path();
            BOOST_TEST_MESSAGE(file.filename().string());
            BOOST_TEST_CONTEXT(file.filename().string())
            {
                requireNoFailure(isolated([&] { readAndLookUp(file); }, 30, 2048), file.string());
            }
        }
    }
}

BOOST_AUTO_TEST_SUITE_END()
