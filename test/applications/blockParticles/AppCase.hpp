// Temporary case folders and runs of the built utilities for the application tests.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace pcisph::test {

namespace fs = std::filesystem;

inline std::string readText(const fs::path& file)
{
    std::ifstream is(file, std::ios::binary);
    std::ostringstream os;
    os << is.rdbuf();
    return os.str();
}

inline void writeText(const fs::path& file, const std::string& text)
{
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
}

/// A case folder below the temporary directory, removed at the end of the test.
struct AppCase
{
    fs::path dir;
    std::string out; ///< stdout and stderr of the last run

    explicit AppCase(const std::string& tag)
    {
        std::random_device rd;
        dir = fs::temp_directory_path() / ("pcisph-" + tag + "-" + std::to_string(rd()));
        fs::create_directories(dir / "system");
        writeText(dir / "constant" / "g", "FoamFile { format ascii; class uniformDimensionedVectorField; object g; }\n"
                                          "dimensions [0 1 -2 0 0 0 0];\nvalue (0 -9.81 0);\n");
        writeText(dir / "constant" / "transportProperties",
                  "FoamFile { format ascii; class dictionary; object transportProperties; }\n"
                  "rho0 [1 -3 0 0 0 0 0] 1000;\nnu [0 2 -1 0 0 0 0] 1e-06;\n");
    }
    ~AppCase() { fs::remove_all(dir); }

    /// Writes system/blockParticlesDict with a FoamFile header (the body starts on line 2).
    void dict(const std::string& body) const
    {
        writeText(dir / "system" / "blockParticlesDict",
                  "FoamFile { format ascii; class dictionary; object blockParticlesDict; }\n" + body);
    }

    /// Runs a utility of the build tree on this case; returns its exit status.
    int run(const std::string& app, const std::string& options = "")
    {
        const fs::path log = dir / ("log." + app);
        const std::string cmd = std::string("'") + PCISPH_BINARY_DIR + "/bin/" + app + "' -case '" + dir.string() +
                                "' " + options + " > '" + log.string() + "' 2>&1";
        const int status = std::system(cmd.c_str());
        out = readText(log);
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
};

} // namespace pcisph::test
