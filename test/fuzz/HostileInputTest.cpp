// Hostile input, one case at a time: truncated, empty, wrong-typed, huge and deeply nested
// dictionaries, #include cycles, $variable recursion, a directory for a file, and broken
// particles.vtu and particles.vtu.series files. Each must give a pcisph::InputError that names the file, in bounded
// time and memory, never a crash. Every case runs in a child process with limits on time and
// address space, so that a crash or a runaway allocation fails that case alone.
#define BOOST_TEST_MODULE fuzzHostileInput
#include <boost/test/unit_test.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include "VtuSamples.hpp"
#include "core/dictionary/Dictionary.hpp"
#include "core/error/InputError.hpp"
#ifdef PCISPH_FUZZ_HAVE_IO
#include "io/ParticleFile.hpp"
#endif

namespace fs = std::filesystem;
using namespace pcisph;

namespace {

// ---- running a case in a child process ---------------------------------------------------

/// How a case ended.
struct Outcome
{
    enum Kind { returned, inputError, otherException, badAlloc, crashed, timedOut } kind = crashed;
    std::string message;   ///< what() of the exception, or the signal
    double seconds = 0;    ///< wall time of the child
    long peakRssMb = 0;    ///< the child's peak resident memory
};

std::string describe(const Outcome& o)
{
    static const char* const names[] = {"returned normally", "InputError", "another exception",
                                        "std::bad_alloc (memory limit)", "crashed", "timed out"};
    std::ostringstream s;
    s << names[o.kind];
    if (!o.message.empty()) s << ": " << o.message;
    s << " [" << o.seconds << " s, peak " << o.peakRssMb << " MB]";
    return s.str();
}

/// Runs fn in a forked child limited to `seconds` of wall time and `memoryMb` of address space.
Outcome isolated(const std::function<void()>& fn, int seconds = 30, long memoryMb = 3072)
{
    int fds[2];
    BOOST_REQUIRE(::pipe(fds) == 0);
    std::fflush(nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    BOOST_REQUIRE(pid >= 0);
    if (pid == 0) {
        ::close(fds[0]);
        // The test framework's handlers would report a crash as its own; the default ends
        // the child by the signal, which the parent names.
        for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM}) std::signal(sig, SIG_DFL);
        rlimit as{rlim_t(memoryMb) << 20, rlim_t(memoryMb) << 20};
        ::setrlimit(RLIMIT_AS, &as);
        ::alarm(unsigned(seconds)); // SIGALRM ends a hang
        char kind = Outcome::returned;
        std::string message;
        try {
            fn();
        } catch (const InputError& e) {
            kind = Outcome::inputError;
            message = e.what();
        } catch (const std::bad_alloc& e) {
            kind = Outcome::badAlloc;
            message = e.what();
        } catch (const std::exception& e) {
            kind = Outcome::otherException;
            message = std::string(typeid(e).name()) + ": " + e.what();
        } catch (...) {
            kind = Outcome::otherException;
            message = "an exception not derived from std::exception";
        }
        std::string out = kind + message;
        for (std::size_t done = 0; done < out.size();) {
            const ssize_t k = ::write(fds[1], out.data() + done, out.size() - done);
            if (k <= 0) break;
            done += std::size_t(k);
        }
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string got;
    char buf[4096];
    for (ssize_t k; (k = ::read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, std::size_t(k));
    ::close(fds[0]);
    int status = 0;
    rusage usage{};
    ::wait4(pid, &status, 0, &usage);
    Outcome o;
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.peakRssMb = usage.ru_maxrss / 1024;
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        o.kind = sig == SIGALRM ? Outcome::timedOut : Outcome::crashed;
        o.message = std::string("signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")" +
                    (sig == SIGSEGV ? ": a bad pointer or a stack overflow" : "");
    } else if (got.empty()) {
        o.kind = Outcome::crashed;
        o.message = "the child exited with status " + std::to_string(WEXITSTATUS(status)) +
                    " before reporting";
    } else {
        o.kind = Outcome::Kind(got[0]);
        o.message = got.substr(1);
    }
    return o;
}

/// The case must end in an InputError whose message names `file`.
void requireInputErrorNaming(const Outcome& o, const std::string& file)
{
    BOOST_TEST_MESSAGE("  " << describe(o));
    BOOST_CHECK_MESSAGE(o.kind == Outcome::inputError, "expected an InputError, got " << describe(o));
    if (o.kind == Outcome::inputError)
        BOOST_CHECK_MESSAGE(o.message.find(file) != std::string::npos,
                            "the message does not name '" << file << "': " << o.message);
}

/// A small file must not make the reader touch much memory (the address-space limit turns
/// a huge allocation into std::bad_alloc; this catches the large ones that succeed).
void requireBoundedMemory(const Outcome& o, long limitMb)
{
    BOOST_CHECK_MESSAGE(o.peakRssMb <= limitMb, "peak memory " << o.peakRssMb << " MB for a small file (limit "
                                                               << limitMb << " MB): " << describe(o));
}

/// The case must end normally or in an InputError naming `file` (input that may be valid).
void requireNoFailure(const Outcome& o, const std::string& file)
{
    BOOST_TEST_MESSAGE("  " << describe(o));
    BOOST_CHECK_MESSAGE(o.kind == Outcome::returned || o.kind == Outcome::inputError,
                        "expected success or an InputError, got " << describe(o));
    if (o.kind == Outcome::inputError)
        BOOST_CHECK_MESSAGE(o.message.find(file) != std::string::npos,
                            "the message does not name '" << file << "': " << o.message);
}

// ---- files ------------------------------------------------------------------------------------

/// A fresh, empty folder below the build tree for one test.
fs::path scratch(const std::string& name)
{
    fs::path dir = fs::path(PCISPH_BINARY_DIR) / "test" / "scratch" / "fuzz" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

fs::path writeText(const fs::path& file, const std::string& text)
{
    fs::create_directories(file.parent_path());
    fuzz::writeBytes(file, text);
    return file;
}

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
        try { (void)d.get<double>(k); } catch (const InputError&) {}
        try { (void)d.get<std::vector<Vec3>>(k); } catch (const InputError&) {}
        try { (void)d.get<std::string>(k); } catch (const InputError&) {}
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
    for (const std::string& text : {std::string(), std::string("\n\n   \t\n"),
                                    std::string("// only a comment\n/* and another */\n")}) {
        const fs::path file = writeText(dir / "system" / "controlDict", text);
        requireInputErrorNaming(isolated([&] { (void)Dictionary::read(file).get<double>("deltaT"); }),
                                file.string());
    }
}

BOOST_AUTO_TEST_CASE(truncatedAtEveryOffsetIsValidOrAnInputError)
{
    const fs::path dir = scratch("truncated");
    const fs::path file = dir / "system" / "controlDict";
    // One child for all the cuts: it stops at the first that does anything but parse or throw
    // an InputError naming the file.
    const Outcome o = isolated([&] {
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
    }, 120);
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
    requireInputErrorNaming(isolated([&] { (void)Dictionary::read(file).subDict("deltaT"); }),
                            file.string());
    requireInputErrorNaming(
        isolated([&] { (void)Dictionary::read(file).getWord("adjust", {"yes", "no"}); }),
        file.string());
    requireInputErrorNaming(
        isolated([&] { (void)Dictionary::read(file).getInRange<double>("big", 0, 1); }),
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
        "a $b;\nb $a;\n",                 // b is not defined before a
        "a $a;\n",                        // refers to itself
        "a 1;\na $a;\nb $b;\n",           // a redefinition is fine, b is not
        "d { e $d; }\n",                  // a dictionary that holds itself
        "d { e { f $..e; } }\n",          // scoped, to the entry being defined
        "d { $d; }\n",                    // merged into itself
        "a ${a};\n",                      // braced form
        "x { y 1; }\nx { $x; z $x; }\n",  // merged with itself
        "a \"$a\";\n#include \"$a\"\n",   // in a string and a file name
    };
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const fs::path file = writeText(dir / "system" / ("case" + std::to_string(i)), cases[i]);
        BOOST_TEST_MESSAGE("case " << i << ": " << cases[i]);
        // a redefined $a is valid; the rest must be errors. None may crash or loop.
        if (i == 2 || i == 7 || i == 8)
            requireNoFailure(isolated([&] { readAndLookUp(file); }), file.string());
        else
            requireInputErrorNaming(isolated([&] { readAndLookUp(file); }), file.string());
    }
}

BOOST_AUTO_TEST_CASE(exponentialVariableExpansionIsBounded)
{
    // Each level doubles the previous one: 2^40 tokens from 1 kB of text ("billion laughs").
    std::string text = "a0 (x x);\n";
    for (int i = 1; i <= 40; ++i)
        text += "a" + std::to_string(i) + " ($a" + std::to_string(i - 1) + " $a" +
                std::to_string(i - 1) + ");\n";
    const fs::path file = writeText(scratch("laughs") / "system" / "controlDict", text);
    requireInputErrorNaming(isolated([&] { readAndLookUp(file); }, 30, 2048), file.string());
    // The same with dictionaries merged into dictionaries.
    std::string dicts = "d0 { x 1; y 2; }\n";
    for (int i = 1; i <= 40; ++i)
        dicts += "d" + std::to_string(i) + " { a { $d" + std::to_string(i - 1) + "; } b { $d" +
                 std::to_string(i - 1) + "; } }\n";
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
        try { (void)d.get<std::vector<double>>("a"); } catch (const InputError&) {}
        const Dictionary copy = d;
        (void)copy.valueText("a");
    }), file.string());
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
    const Outcome o = isolated([&] {
        const Dictionary d = Dictionary::read(file);
        const auto values = d.get<std::vector<double>>("values");
        if (values.size() != n || values[1234567] != 567)
            throw std::runtime_error("the list read back wrong: " + std::to_string(values.size()) + " values");
    }, 60, 3072);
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
        requireInputErrorNaming(isolated([&] { Dictionary::parse(text, "system/sphSolution"); }),
                                "system/sphSolution");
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

// =============================================================================================
#ifdef PCISPH_FUZZ_HAVE_IO
BOOST_AUTO_TEST_SUITE(particleFiles)

BOOST_AUTO_TEST_CASE(handWrittenAsciiFileReads)
{
    // The base of the variants below must itself be valid.
    const fs::path file = scratch("vtuAscii") / "particles.vtu";
    fuzz::writeBytes(file, fuzz::asciiVtu());
    const ParticleSet s = readParticles(file);
    BOOST_TEST(s.size() == 3u);
    BOOST_TEST(s.id[2] == 9);
    BOOST_TEST(s.dimension == 2);
}

BOOST_AUTO_TEST_CASE(emptyMissingDirectoryAndGarbageAreInputErrors)
{
    const fs::path dir = scratch("vtuBasic");
    const fs::path empty = dir / "empty.vtu";
    fuzz::writeBytes(empty, "");
    requireInputErrorNaming(isolated([&] { readParticles(empty); }), empty.string());
    const fs::path missing = dir / "missing.vtu";
    requireInputErrorNaming(isolated([&] { readParticles(missing); }), missing.string());
    fs::create_directories(dir / "0" / "particles.vtu");
    requireInputErrorNaming(isolated([&] { readParticles(dir / "0" / "particles.vtu"); }),
                            (dir / "0" / "particles.vtu").string());
    std::string bytes;
    for (int i = 0; i < 8192; ++i) bytes += char((i * 2654435761u) >> 13);
    const fs::path garbage = dir / "garbage.vtu";
    fuzz::writeBytes(garbage, bytes);
    requireInputErrorNaming(isolated([&] { readParticles(garbage); }), garbage.string());
    // Garbage between a believable start and end.
    const fs::path framed = dir / "framed.vtu";
    fuzz::writeBytes(framed, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n" +
                                 bytes + "\n</VTKFile>\n");
    requireInputErrorNaming(isolated([&] { readParticles(framed); }), framed.string());
}

BOOST_AUTO_TEST_CASE(truncatedFilesAreInputErrors)
{
    const fs::path dir = scratch("vtuTruncated");
    const fs::path valid = dir / "valid.vtu";
    writeParticles(valid, fuzz::sampleParticles(200, 3));
    const std::string bytes = fuzz::readBytes(valid);
    const fs::path cut = dir / "cut.vtu";
    for (double fraction : {0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
        const std::string part = bytes.substr(0, std::size_t(fraction * double(bytes.size())));
        fuzz::writeBytes(cut, part);
        BOOST_TEST_MESSAGE("cut at " << part.size() << " of " << bytes.size() << " bytes");
        requireInputErrorNaming(isolated([&] { readParticles(cut); }), cut.string());
        // The end put back: the data blocks are short, the frame looks complete.
        fuzz::writeBytes(cut, part + "\n</AppendedData>\n</VTKFile>\n");
        requireInputErrorNaming(isolated([&] { readParticles(cut); }), cut.string());
    }
    for (std::size_t drop : {1u, 2u, 12u, 30u}) {
        fuzz::writeBytes(cut, bytes.substr(0, bytes.size() - drop));
        BOOST_TEST_MESSAGE("last " << drop << " bytes dropped");
        requireNoFailure(isolated([&] { readParticles(cut); }), cut.string());
    }
}

BOOST_AUTO_TEST_CASE(corruptedDataBlocksAreInputErrors)
{
    const fs::path dir = scratch("vtuCorrupted");
    const fs::path valid = dir / "valid.vtu";
    writeParticles(valid, fuzz::sampleParticles(50, 3));
    const std::string bytes = fuzz::readBytes(valid);
    const std::size_t data = bytes.find("<AppendedData");
    BOOST_REQUIRE(data != std::string::npos);
    const std::size_t start = bytes.find('_', data) + 1;
    const fs::path bad = dir / "bad.vtu";
    // Overwrite bytes of the binary section (block headers, then compressed data) one region
    // at a time with 0xff.
    for (std::size_t offset : {0u, 8u, 16u, 24u, 40u, 100u, 300u}) {
        if (start + offset + 8 >= bytes.size()) continue;
        std::string b = bytes;
        for (std::size_t k = 0; k < 8; ++k) b[start + offset + k] = char(0xff);
        fuzz::writeBytes(bad, b);
        BOOST_TEST_MESSAGE("0xff x 8 at data offset " << offset);
        // A header word VTK does not need (the size of a full block, with one block) may be
        // ignored; then the values must be the ones written (zlib checks the data itself).
        requireNoFailure(isolated([&] {
            const ParticleSet s = readParticles(bad);
            const ParticleSet want = fuzz::sampleParticles(50, 3);
            if (s.size() != want.size() || s.x != want.x || s.uz != want.uz || s.p != want.p ||
                s.rho != want.rho || s.type != want.type || s.id != want.id || s.time != want.time ||
                s.dp != want.dp || s.h != want.h || s.dimension != want.dimension)
                throw std::runtime_error("a corrupted file read without an error, with other values");
        }, 30, 2048), bad.string());
    }
    // Words of the first block header (UInt64: block count, block size, last block size, then
    // the compressed sizes) that claim huge sizes: an error, without the memory they claim.
    struct Word
    {
        std::size_t index;
        std::uint64_t value;
        const char* what;
    };
    for (const Word& w : {Word{1, 0, "block size 0"},
                          Word{0, std::uint64_t(1) << 27, "block count 2^27"},
                          Word{0, std::uint64_t(1) << 40, "block count 2^40"},
                          Word{2, std::uint64_t(1) << 33, "last block size 8 GB"},
                          Word{3, std::uint64_t(0x7800000000), "compressed size 480 GB"}}) {
        std::string b = bytes;
        for (std::size_t k = 0; k < 8; ++k) b[start + 8 * w.index + k] = char((w.value >> (8 * k)) & 0xff);
        fuzz::writeBytes(bad, b);
        BOOST_TEST_MESSAGE(w.what);
        BOOST_TEST_CONTEXT(w.what)
        {
            const Outcome o = isolated([&] { readParticles(bad); }, 30, 2048);
            requireInputErrorNaming(o, bad.string());
            requireBoundedMemory(o, 256);
        }
    }
}

BOOST_AUTO_TEST_CASE(arraysOfTheWrongSizeOrTypeAreInputErrors)
{
    const fs::path file = scratch("vtuArrays") / "particles.vtu";
    const std::string ascii = fuzz::asciiVtu();
    struct Variant
    {
        const char* what;
        std::string from, to;
    };
    const std::vector<Variant> variants = {
        {"p too short", ">0 10 20<", ">0 10<"},
        {"p too long", ">0 10 20<", ">0 10 20 30<"},
        {"p not numbers", ">0 10 20<", ">0 ten 20<"},
        {"p as Float64", R"(type="Float32" Name="p")", R"(type="Float64" Name="p")"},
        {"p as String", R"(type="Float32" Name="p")", R"(type="String" Name="p")"},
        {"a field-data array of an unknown type", R"(type="Float64" Name="h")", R"(type="Bogus" Name="h")"},
        {"a field-data String", R"(type="Float64" Name="h")", R"(type="String" Name="h")"},
        {"a point-data array of an unknown type", R"(type="Float32" Name="p")", R"(type="Bogus" Name="p")"},
        {"id as Int32", R"(type="Int64" Name="id")", R"(type="Int32" Name="id")"},
        {"type as Float32", R"(type="Int32" Name="type")", R"(type="Float32" Name="type")"},
        {"U with two components", R"(Name="U" NumberOfComponents="3")", R"(Name="U" NumberOfComponents="2")"},
        {"U with zero components", R"(Name="U" NumberOfComponents="3")", R"(Name="U" NumberOfComponents="0")"},
        {"U with a negative count", R"(Name="U" NumberOfComponents="3")", R"(Name="U" NumberOfComponents="-3")"},
        {"rho missing", R"(Name="rho")", R"(Name="density")"},
        {"points as Float64", R"(type="Float32" Name="Points")", R"(type="Float64" Name="Points")"},
        {"points too short", ">0 0 0 0.01 0 0 0.02 0 0<", ">0 0 0 0.01<"},
        {"negative type", ">0 1 0<", ">0 -1 0<"},
        {"cell type not a vertex", ">1 1 1<", ">1 3 1<"},
        {"offsets past the connectivity", ">1 2 3<", ">1 2 300000<"},
        {"fewer cells than points", R"(NumberOfCells="3")", R"(NumberOfCells="2")"},
        {"more points than data", R"(NumberOfPoints="3")", R"(NumberOfPoints="4")"},
        {"a huge point count", R"(NumberOfPoints="3")", R"(NumberOfPoints="100000000000")"},
        {"a large point count", R"(NumberOfPoints="3")", R"(NumberOfPoints="50000000")"},
        {"a huge cell count", R"(NumberOfCells="3")", R"(NumberOfCells="100000000000")"},
        {"a negative point count", R"(NumberOfPoints="3")", R"(NumberOfPoints="-3")"},
        {"dimension 5", R"(Name="dimension" NumberOfTuples="1" format="ascii">2<)",
         R"(Name="dimension" NumberOfTuples="1" format="ascii">5<)"},
        {"dp not finite", R"(Name="dp" NumberOfTuples="1" format="ascii">0.01<)",
         R"(Name="dp" NumberOfTuples="1" format="ascii">nan<)"},
        {"TimeValue missing", R"(Name="TimeValue")", R"(Name="Time")"},
        {"two TimeValues", R"(Name="TimeValue" NumberOfTuples="1" format="ascii">0.5<)",
         R"(Name="TimeValue" NumberOfTuples="2" format="ascii">0.5 0.6<)"},
        {"a PolyData file", R"(type="UnstructuredGrid" version)", R"(type="PolyData" version)"},
        {"an unknown byte order", R"(byte_order="LittleEndian")", R"(byte_order="Middle")"},
        {"an unknown header type", R"(header_type="UInt64")", R"(header_type="UInt13")"},
        {"binary data that is not base64", R"(Name="p" format="ascii">0 10 20<)",
         R"(Name="p" format="binary">!!!!<)"},
        {"appended data that is absent", R"(Name="p" format="ascii">0 10 20<)",
         R"(Name="p" format="appended" offset="99999"><)"},
        {"an unknown compressor", R"(header_type="UInt64")",
         R"(header_type="UInt64" compressor="vtkNoSuchCompressor")"},
        {"unbalanced XML", "</PointData>", ""},
        {"an XML entity bomb", "<?xml version=\"1.0\"?>",
         "<?xml version=\"1.0\"?>\n<!DOCTYPE VTKFile [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">"
         "<!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\"><!ENTITY d \"&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;\">"
         "<!ENTITY e \"&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;\"><!ENTITY f \"&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;\">"
         "<!ENTITY g \"&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;\"><!ENTITY h \"&g;&g;&g;&g;&g;&g;&g;&g;&g;&g;\">]>"},
    };
    for (const Variant& v : variants) {
        std::string text = fuzz::replace(ascii, v.from, v.to);
        if (std::string(v.what) == "an XML entity bomb")
            text = fuzz::replace(text, R"(Name="dp" NumberOfTuples="1" format="ascii">0.01<)",
                                 R"(Name="dp" NumberOfTuples="1" format="ascii">&h;<)");
        fuzz::writeBytes(file, text);
        BOOST_TEST_MESSAGE(v.what);
        BOOST_TEST_CONTEXT(v.what)
        {
            const Outcome o = isolated([&] { readParticles(file); }, 30, 2048);
            requireInputErrorNaming(o, file.string());
            requireBoundedMemory(o, 256);
        }
    }
}

BOOST_AUTO_TEST_CASE(keptParticleFileReproducersAreInputErrors)
{
    // The inputs that once made the fuzz target fail: an InputError naming the file, in bounded
    // time and memory.
    const fs::path dir = fs::path(PCISPH_SOURCE_DIR) / "test" / "fuzz" / "regressions" / "fuzzParticleFile";
    if (!fs::is_directory(dir)) return;
    const fs::path file = scratch("vtuKept") / "particles.vtu";
    for (const auto& entry : fs::directory_iterator(dir)) {
        fs::copy_file(entry.path(), file, fs::copy_options::overwrite_existing);
        BOOST_TEST_MESSAGE(entry.path().filename().string());
        BOOST_TEST_CONTEXT(entry.path().filename().string())
        {
            const Outcome o = isolated([&] { readParticles(file); }, 30, 2048);
            requireInputErrorNaming(o, file.string());
            requireBoundedMemory(o, 256);
        }
    }
}

BOOST_AUTO_TEST_CASE(oddButHarmlessFilesReadRightOrFailCleanly)
{
    // VTK may accept these; if the reader does, what it gives must be the file's values.
    const fs::path file = scratch("vtuOdd") / "particles.vtu";
    const std::string ascii = fuzz::asciiVtu();
    const auto check = [&](const ParticleSet& s) {
        if (s.size() != 3 || s.p[1] != 10.0f || s.rho[2] != 1002.0f || s.id[0] != 7)
            throw std::runtime_error("read without an error but with wrong values");
    };
    fuzz::writeBytes(file, fuzz::replace(ascii, ">0 1 2<", ">0 1 2000000000<"));
    BOOST_TEST_MESSAGE("connectivity out of range (particles do not use the cells)");
    requireNoFailure(isolated([&] { check(readParticles(file)); }), file.string());
    fuzz::writeBytes(file, fuzz::replace(ascii, R"(Name="p" format="ascii")", R"(Name="p" format="morse")"));
    BOOST_TEST_MESSAGE("an unknown format attribute");
    requireNoFailure(isolated([&] { check(readParticles(file)); }), file.string());
}

BOOST_AUTO_TEST_CASE(badSeriesFilesAreInputErrors)
{
    const fs::path dir = scratch("series");
    const fs::path file = dir / "particles.vtu.series";
    const std::string valid =
        R"({"file-series-version": "1.0", "files": [{"name": "0/particles.vtu", "time": 0}, )"
        R"({"name": "0.05/particles.vtu", "time": 0.05}]})";
    struct Variant
    {
        const char* what;
        std::string text;
    };
    const std::vector<Variant> variants = {
        {"empty", ""},
        {"truncated", valid.substr(0, valid.size() / 2)},
        {"not JSON", "particles: 0/particles.vtu 0\n"},
        {"a bad \\u escape", R"({"files": [{"name": "\uzzzz", "time": 0}]})"},
        {"a short \\u escape", R"({"files": [{"name": "\u1)"},
        {"a time that is a string", R"({"files": [{"name": "0/particles.vtu", "time": "0"}]})"},
        {"a time out of range", R"({"files": [{"name": "0/particles.vtu", "time": 1e999}]})"},
        {"files not a list", R"({"files": {"name": "0/particles.vtu"}})"},
        {"100000 nested lists", std::string(100000, '[')},
        {"100000 nested objects", [] {
             std::string t;
             for (int i = 0; i < 100000; ++i) t += "{\"a\":";
             return t;
         }()},
    };
    for (const Variant& v : variants) {
        fuzz::writeBytes(file, v.text);
        BOOST_TEST_MESSAGE(v.what);
        BOOST_TEST_CONTEXT(v.what)
        {
            requireInputErrorNaming(isolated([&] { (void)ParticleSeries::read(dir); }), file.string());
        }
    }
    fs::remove(file);
    fs::create_directories(file);
    BOOST_TEST_MESSAGE("a directory");
    requireInputErrorNaming(isolated([&] { (void)ParticleSeries::read(dir); }), file.string());
}

BOOST_AUTO_TEST_CASE(keptSeriesReproducersAreInputErrors)
{
    const fs::path dir = fs::path(PCISPH_SOURCE_DIR) / "test" / "fuzz" / "regressions" / "fuzzParticleSeries";
    if (!fs::is_directory(dir)) return;
    const fs::path caseDir = scratch("seriesKept");
    for (const auto& entry : fs::directory_iterator(dir)) {
        fs::copy_file(entry.path(), caseDir / "particles.vtu.series", fs::copy_options::overwrite_existing);
        BOOST_TEST_MESSAGE(entry.path().filename().string());
        BOOST_TEST_CONTEXT(entry.path().filename().string())
        {
            requireInputErrorNaming(isolated([&] { (void)ParticleSeries::read(caseDir); }),
                                    (caseDir / "particles.vtu.series").string());
        }
    }
}

BOOST_AUTO_TEST_SUITE_END()
#endif
