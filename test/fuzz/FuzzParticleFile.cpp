// Fuzz target: the particle-file reader (readParticles, VTK's XML reader behind it) on
// arbitrary bytes written to a temporary particles.vtu. Only pcisph::InputError may come out;
// what does read must be a consistent particle set.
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
const fs::path& particleFile()
{
    static const fs::path* const file = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/pcisphFuzzVtu.XXXXXX";
        if (!::mkdtemp(pattern.data())) std::abort();
        return new fs::path(fs::path(pattern) / "particles.vtu");
    }();
    static const bool cleanUp = [] {
        return std::atexit([] {
                   std::error_code ec;
                   fs::remove_all(file->parent_path(), ec);
               }) == 0;
    }();
    (void)cleanUp;
    return *file;
}

void check(bool ok, const char* what)
{
    if (!ok) {
        std::fprintf(stderr, "readParticles returned an inconsistent particle set: %s\n", what);
        std::abort();
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const fs::path& file = particleFile();
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
        if (!out) std::abort();
    }
    try {
        const pcisph::ParticleSet s = pcisph::readParticles(file);
        const std::size_t n = s.size();
        check(s.y.size() == n && s.z.size() == n && s.ux.size() == n && s.uy.size() == n && s.uz.size() == n &&
                  s.p.size() == n && s.rho.size() == n && s.type.size() == n && s.id.size() == n,
              "arrays of unequal length");
        check(s.dimension == 2 || s.dimension == 3, "dimension is neither 2 nor 3");
        for (std::size_t i = 0; i < n; ++i) check(s.type[i] >= 0, "a negative particle type");
    } catch (const pcisph::InputError& e) {
        const std::string what = e.what();
        check(what.find(file.string()) != std::string::npos, "an InputError that does not name the file");
    }
    return 0;
}
