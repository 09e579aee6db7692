// Fuzz target: the dictionary reader through files and #include. The input is written to a
// case folder as system/controlDict and also as every file it might include (system/included,
// constant/included, etc/caseDicts/included), so "#include "controlDict"" or two files that
// include each other give #include cycles; then Dictionary::read and the look-ups.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "DictionaryExercise.hpp"

namespace fs = std::filesystem;

namespace {

struct FuzzCase
{
    fs::path root, caseDir, controlDict;
    std::vector<fs::path> copies; // where the input is written besides controlDict
    pcisph::DictionaryReadOptions expanded, verbatim;
};

void writeFile(const fs::path& file, const char* data, std::size_t size)
{
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(data, std::streamsize(size));
    if (!out) std::abort(); // the fuzzer's own temporary folder is broken
}

const FuzzCase& fuzzCase()
{
    // Kept to the end of the process (not destroyed), so that the clean-up at exit can use it.
    static const FuzzCase* const c = [] {
        auto* fp = new FuzzCase;
        FuzzCase& f = *fp;
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/pcisphFuzzInclude.XXXXXX";
        if (!::mkdtemp(pattern.data())) std::abort();
        f.root = pattern;
        f.caseDir = f.root / "case";
        const fs::path etc = f.root / "etc";
        for (const fs::path& dir :
             {f.caseDir / "system", f.caseDir / "constant", etc / "caseDicts" / "functions" / "probes"})
            fs::create_directories(dir);
        f.controlDict = f.caseDir / "system" / "controlDict";
        f.copies = {f.caseDir / "system" / "included", f.caseDir / "constant" / "included",
                    etc / "caseDicts" / "included"};
        // A function object file for #includeFunc, in OpenFOAM's layout.
        const std::string probes = "type probes;\nfields (p U);\nprobeLocations ((0 0 0));\n"
                                   "writeControl timeStep;\nwriteInterval 1;\n";
        writeFile(etc / "caseDicts" / "functions" / "probes" / "probes", probes.data(), probes.size());
        f.expanded.etcDirs = {etc};
        f.expanded.caseDir = f.caseDir;
        f.verbatim = f.expanded;
        f.verbatim.expand = false;
        return fp;
    }();
    static const bool cleanUp = [] {
        std::atexit([] {
            std::error_code ec;
            fs::remove_all(c->root, ec);
        });
        return true;
    }();
    (void)cleanUp;
    return *c;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const FuzzCase& c = fuzzCase();
    const char* bytes = reinterpret_cast<const char*>(data);
    writeFile(c.controlDict, bytes, size);
    for (const fs::path& copy : c.copies) writeFile(copy, bytes, size);
    for (const pcisph::DictionaryReadOptions* opts : {&c.expanded, &c.verbatim}) {
        pcisph::Dictionary d;
        try {
            d = pcisph::Dictionary::read(c.controlDict, *opts);
        } catch (const pcisph::InputError&) {
            continue;
        }
        pcisph::fuzz::exerciseParsed(d, *opts);
    }
    return 0;
}
