// Fuzz target: the particles.vtu.series reader (ParticleSeries::read, a small JSON reader) on
// arbitrary bytes written to a temporary case folder. Only pcisph::InputError may come out.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error/InputError.hpp"
#include "io/ParticleFile.hpp"

namespace fs = std::filesystem;

namespace {

// Kept to the end of the process (not destroyed), so that the clean-up at exit can use it.
const fs::path& caseDir()
{
    static const fs::path* const dir = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/pcisphFuzzSeries.XXXXXX";
        if (!::mkdtemp(pattern.data())) std::abort();
        return new fs::path(pattern);
    }();
    static const bool cleanUp = [] {
        return std::atexit([] {
                   std::error_code ec;
                   fs::remove_all(*dir, ec);
               }) == 0;
    }();
    (void)cleanUp;
    return *dir;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const fs::path& dir = caseDir();
    {
        std::ofstream out(dir / "particles.vtu.series", std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
        if (!out) std::abort();
    }
    try {
        pcisph::ParticleSeries s = pcisph::ParticleSeries::read(dir);
        // What reads can be edited and written back.
        s.add("0.5", 0.5);
        s.dropAfter(1e9);
        s.remove("0");
        s.write(dir / "written");
        (void)pcisph::ParticleSeries::read(dir / "written");
    } catch (const pcisph::InputError& e) {
        if (std::string(e.what()).find("particles.vtu.series") == std::string::npos) {
            std::fprintf(stderr, "an InputError that does not name the file: %s\n", e.what());
            std::abort();
        }
    }
    return 0;
}
