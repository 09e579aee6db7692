// A synthetic case folder for the sampleGauges tests: the dictionaries the solver reads,
// three function objects, and runs of the sampleGauges binary.
#pragma once

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>

#include "../../sampling/LatticeCases.hpp"
#include "../../sampling/PostProcessingFile.hpp"

namespace pcisph::test {

namespace fs = std::filesystem;

const char* const header = "FoamFile { format ascii; class dictionary; object x; }\n";

inline void writeText(const fs::path& file, const std::string& text)
{
    fs::create_directories(file.parent_path());
    std::ofstream(file) << header << text;
}

/// A 2D case folder with the dictionaries the solver reads and three function objects.
struct SyntheticCase
{
    fs::path dir;
    explicit SyntheticCase(const std::string& tag)
    {
        std::random_device rd;
        dir = fs::temp_directory_path() / ("pcisph-sampleGauges-" + tag + std::to_string(rd()));
        writeText(dir / "system" / "controlDict", R"(
application pcisphFoam;
startFrom startTime; startTime 0; stopAt endTime; endTime 0.3; deltaT 0.05;
writeControl adjustableRunTime; writeInterval 0.1;
functions
{
    gauges { type probes; fields (p U); probeLocations ((0.37 0.1 0) (0.5 0 0) (0.9 0.8 0)); }
    heights { type interfaceHeight; locations ((0.37 0.1 0) (0.8 0 0)); }
    front { type surgeFront; }
}
)");
        writeText(dir / "system" / "sphSchemes", "kernel LiuQuartic; hByDp 1.15;\n");
        writeText(dir / "system" / "sphSolution", "solver PCISPH;\n");
        writeText(dir / "constant" / "transportProperties", "rho0 [1 -3 0 0 0 0 0] 1000; nu [0 2 -1 0 0 0 0] 1e-6;\n");
        writeText(dir / "constant" / "g", "dimensions [0 1 -2 0 0 0 0]; value (0 -9.81 0);\n");
    }
    ~SyntheticCase() { fs::remove_all(dir); }

    int run(const std::string& options) const
    {
        const std::string cmd = std::string(PCISPH_BINARY_DIR) + "/bin/sampleGauges -case " + dir.string() + " " +
                                options + " > " + (dir / "log.sampleGauges").string() + " 2>&1";
        const int rc = std::system(cmd.c_str());
        return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    }
    std::string log(const std::string& name = "log.sampleGauges") const
    {
        std::ifstream in(dir / name);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
};

/// The state of a fake collapse at time t: the layer sheared forward, a splash leaving it.
inline ParticleSet stateAt(const ParticleSet& layer, double t)
{
    ParticleSet s = layer;
    s.time = t;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (!s.isFluid(i)) continue;
        const float shear = float(0.4 * t * s.y[i]);
        s.x[i] += shear;
        s.ux[i] = float(0.4 * s.y[i]);
        s.p[i] *= float(1 + t);
    }
    return s;
}

inline std::map<double, std::string> rowsByTime(const fs::path& file)
{
    const auto f = PostProcessingFile::read(file);
    std::map<double, std::string> rows;
    for (std::size_t i = 0; i < f.times.size(); ++i) rows[f.times[i]] = f.rowText[i];
    return rows;
}

} // namespace pcisph::test
