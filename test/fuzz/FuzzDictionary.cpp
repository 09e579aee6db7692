// Fuzz target: the dictionary parser (Dictionary::parse) on arbitrary text, with macros
// expanded and kept verbatim, then every typed look-up, edits and toString on what parses.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "DictionaryExercise.hpp"

namespace fs = std::filesystem;

namespace {

// An empty case folder and etc folder, so that #includeFunc and #includeEtc in the text find
// nothing of the machine's (relative #include paths still start at the working directory).
const pcisph::DictionaryReadOptions& readOptions(bool expand)
{
    // Kept to the end of the process (not destroyed), so that the clean-up at exit can use it.
    static const fs::path root = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/pcisphFuzzDict.XXXXXX";
        if (!::mkdtemp(pattern.data())) std::abort();
        fs::create_directories(fs::path(pattern) / "case" / "system");
        fs::create_directories(fs::path(pattern) / "etc");
        static const std::string* const kept = new std::string(pattern);
        std::atexit([] {
            std::error_code ec;
            fs::remove_all(*kept, ec);
        });
        return fs::path(pattern);
    }();
    static const pcisph::DictionaryReadOptions expanded = [] {
        pcisph::DictionaryReadOptions o;
        o.etcDirs = {root / "etc"};
        o.caseDir = root / "case";
        return o;
    }();
    static const pcisph::DictionaryReadOptions verbatim = [] {
        pcisph::DictionaryReadOptions o = expanded;
        o.expand = false;
        return o;
    }();
    return expand ? expanded : verbatim;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    for (bool expand : {true, false}) {
        const pcisph::DictionaryReadOptions& opts = readOptions(expand);
        pcisph::Dictionary d;
        try {
            d = pcisph::Dictionary::parse(text, "system/controlDict", opts);
        } catch (const pcisph::InputError&) {
            continue; // the clear error bad input must give
        }
        pcisph::fuzz::exerciseParsed(d, opts);
    }
    return 0;
}
