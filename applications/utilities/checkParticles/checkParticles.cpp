// checkParticles: checks a particle set of a case (the analogue of checkMesh): counts,
// bounds, overlaps, neighbour counts, NaNs, out-of-domain particles, time step estimate.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "core/args/ArgList.hpp"
#include "core/dictionary/Dictionary.hpp"
#include "core/error/InputError.hpp"
#include "geometry/BlockParticles.hpp"
#include "geometry/ParticleCheck.hpp"
#include "io/ParticleFile.hpp"
#include "io/ParticlePieces.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

static const char* const usage =
    R"(Checks <time>/particles.vtu (default: the latest time) and prints: particle counts by
type, the bounding box, the minimum particle distance (pairs closer than dp/2 are errors),
neighbour-count histograms (within 2h, self included) of fluid and boundary particles,
NaN or infinite values, particles outside the `domain { min (..); max (..); }` of
system/blockParticlesDict when it has one, and the CFL time step estimate
0.4 h / sqrt(2 |g| H) with H the fluid height along g (g from constant/g).
Exits 1 when a check fails, listing the ids and positions of the wrong particles.

Examples:
  checkParticles                      # latest time of the case in the current folder
  checkParticles -case tutorials/damBreak2D -time 0
  blockParticles && checkParticles || exit 1   # in an Allrun script
)";

namespace {

std::vector<std::string> timeDirectories(const fs::path& caseDir)
{
    std::vector<std::pair<double, std::string>> times;
    for (const auto& e : fs::directory_iterator(caseDir)) {
        if (!e.is_directory() || !holdsParticleFile(e.path())) continue;
        const std::string name = e.path().filename().string();
        char* end = nullptr;
        const double t = std::strtod(name.c_str(), &end);
        if (end == name.c_str() + name.size() && !name.empty()) times.push_back({t, name});
    }
    std::sort(times.begin(), times.end());
    std::vector<std::string> names;
    for (const auto& t : times) names.push_back(t.second);
    return names;
}

} // namespace

int main(int argc, char** argv)
{
    return runApplication("checkParticles", [&]() -> int {
        ArgList args("checkParticles", "checks the particle set of a time directory", usage);
        args.addTimeSelectionOptions();
        if (!args.parse(argc, argv)) return 0;
        args.printBanner(std::cout);
        const fs::path caseDir = args.caseDir();

        const auto available = timeDirectories(caseDir);
        if (available.empty())
            throw InputError("no time directory with particles.vtu in case '" + caseDir.string() +
                             "' (run blockParticles first)");
        std::vector<std::string> times = args.selectTimes(available);
        if (!args.found("time") && !args.found("latestTime") && !times.empty()) times = {times.back()};
        if (times.empty()) throw InputError("option -time selects none of the times of the case");

        CheckOptions options;
        const fs::path gFile = caseDir / "constant" / "g";
        const bool haveG = fs::exists(gFile);
        if (haveG) options.g = Dictionary::read(gFile).get<Vec3>("value");
        const fs::path blockDict = caseDir / "system" / "blockParticlesDict";
        if (fs::exists(blockDict)) options.domain = readBlockDomain(blockDict.string());

        int failures = 0;
        for (const auto& t : times) {
            const fs::path file = particleFileIn(caseDir / t); // a parallel run's .pvtu too
            std::cout << "Time = " << t << "\nReading " << file.string() << "\n";
            const ParticleSet ps = readParticleFile(file);
            CheckOptions o = options;
            if (!haveG) o.g = ps.dimension == 2 ? Vec3{0, -9.81, 0} : Vec3{0, 0, -9.81};
            if (!haveG) std::cout << "constant/g not found: g = " << o.g << " for the estimate\n";
            const CheckReport report = checkParticles(ps, o);
            printCheckReport(std::cout, ps, report);
            std::cout << "\n";
            failures += !report.ok();
        }
        std::cout << "End\n";
        return failures ? 1 : 0;
    });
}
