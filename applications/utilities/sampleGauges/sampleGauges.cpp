// sampleGauges: evaluates the function objects of a case (probes, interfaceHeight,
// surgeFront, forces) on its written time directories, as OpenFOAM's postProcess does, with the
// same code the solver runs during the run.

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "core/args/ArgList.hpp"
#include "core/dictionary/Dictionary.hpp"
#include "core/error/InputError.hpp"
#include "core/time/TimeControl.hpp"
#include "io/ParticleFile.hpp"
#include "io/ParticlePieces.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/SolverSetup.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

static const char* const usage = R"(Usage: sampleGauges [-case DIR] [-dict FILE] [-func NAME[,NAME...]]
                    [-time RANGES | -latestTime] [-noZero]

Reads the function objects of system/controlDict (its `functions { ... }`), or of the
`functions` of another dictionary given by -dict (relative to the case), and evaluates
every one of them on each selected time directory's particles.vtu, whatever their
writeControl. Output goes to postProcessing/<name>/<first selected time>/ in the layouts
the solver writes during a run (probes: one file per field; interfaceHeight: height.dat
and position.dat; surgeFront: front.dat; forces: force.dat and moment.dat, from the
forces of the written state: its positions and pressures, the densities of its positions); as with OpenFOAM's postProcess, a folder of that
name from the run is overwritten. The particle mass and kernel come from the case
(system/sphSchemes, constant/transportProperties, constant/g) exactly as the solver takes
them, so the values equal the solver's at the same times.

Examples:
  sampleGauges                                   # every time, every function object
  sampleGauges -case tutorials/damBreak2D -func surgeFront
  sampleGauges -time '0.5:2' -dict system/gaugesDict
  sampleGauges -latestTime -func waterHeights,pressureSensors
)";

namespace {

/// -dict: a path relative to the case (OpenFOAM's convention), else as given.
fs::path dictionaryFile(const ArgList& args)
{
    if (!args.found("dict")) return args.caseDir() / "system" / "controlDict";
    const fs::path given = args.get("dict");
    if (given.is_absolute()) return given;
    std::error_code ec;
    if (fs::exists(args.caseDir() / given, ec)) return args.caseDir() / given;
    if (fs::exists(given, ec)) return given;
    throw InputError("-dict " + given.string() + ": no such file in the case " + args.caseDir().string() +
                     " or the current folder");
}

std::vector<std::string> splitNames(const std::string& list)
{
    std::vector<std::string> names;
    std::string name;
    std::istringstream in(list);
    while (std::getline(in, name, ',')) {
        const auto a = name.find_first_not_of(" \t"), b = name.find_last_not_of(" \t");
        if (a != std::string::npos) names.push_back(name.substr(a, b - a + 1));
    }
    if (names.empty()) throw InputError("-func expects a function object name");
    return names;
}

} // namespace

int main(int argc, char** argv)
{
    return runApplication("sampleGauges", [&]() -> int {
        ArgList args("sampleGauges", "evaluates the function objects of a case on its written times", usage);
        args.addOption("dict", "file", "read the functions from this dictionary (default system/controlDict)");
        args.addOption("func", "name", "only these function objects (comma-separated names)");
        args.addTimeSelectionOptions();
        if (!args.parse(argc, argv)) return 0;
        const fs::path& caseDir = args.caseDir();

        // ---- everything is read and checked before the first file is written
        const fs::path dictFile = dictionaryFile(args);
        DictionaryReadOptions options;
        options.caseDir = caseDir;
        const Dictionary dict = Dictionary::read(dictFile, options);
        if (!dict.found("functions"))
            throw InputError(dictFile.string(), 0, "no 'functions' dictionary",
                             "expected functions { name { type probes|interfaceHeight|surgeFront|forces; ... } }");

        std::vector<std::string> available;
        for (const TimeDirectory& t : listParticleTimes(caseDir)) available.push_back(t.name);
        const std::vector<std::string> times = args.selectTimes(available);
        if (times.empty())
            throw InputError("no time directory with particles.vtu selected in case " + caseDir.string() +
                             (available.empty() ? " (there are none: run blockParticles and pcisphFoam)" : ""));

        // particles.vtu, or a parallel run's particles.pvtu and its pieces.
        const ParticleSet first = readParticleFile(particleFileIn(caseDir / times.front()));
        const SphSettings settings = readSphSettings(caseDir, first.dimension, first.dp);
        const SmoothingKernel kernel(settings.kernel, settings.dimension, float(settings.h()));
        const double mass = calibratedMass(settings, latticePrototype(kernel, settings.dimension, settings.dp));

        SampleContext context = SampleContext::from(settings, mass);
        context.regions = std::make_shared<const ParticleRegions>(ParticleRegions::of(first));
        FunctionObjectList functions(dict, caseDir, times.front(), context);
        if (args.found("func")) functions.select(splitNames(args.get("func")));
        if (functions.empty())
            throw InputError(dictFile.string(), dict.lineOf("functions"), "no enabled function object in 'functions'");

        args.printBanner(std::cout);
        std::cout << "Function objects:";
        for (const std::string& n : functions.names()) std::cout << ' ' << n;
        std::cout << "\nKernel " << kernelTypeName(settings.kernel) << ", h = " << settings.h() << " m, particle mass "
                  << mass << " kg\n\n";

        // ---- one row per function object and time
        for (const std::string& name : times) {
            const ParticleSet particles = name == times.front() ? first
                                                                : readParticleFile(particleFileIn(caseDir / name));
            // The directory's name is the time (TimeControl names them drift-free from the step count).
            double t = 0;
            std::istringstream(name) >> t;
            std::cout << "Time = " << name << '\n';
            if (functions.readsBoundaryForces()) {
                // The forces of the written state, with the solver's own pair terms on the CPU.
                const std::unique_ptr<ParticleSolver> solver = makeParticleSolver(Backend::cpu, settings, particles);
                solver->evaluateBoundaryForces();
                auto forces = std::make_shared<BoundaryForces>();
                solver->downloadBoundaryForces(*forces);
                functions.setBoundaryForces(std::move(forces));
            }
            functions.executeAll(particles, t);
        }
        std::cout << "\nWrote postProcessing/<name>/" << times.front() << "/ of";
        for (const std::string& n : functions.names()) std::cout << ' ' << n;
        std::cout << "\nEnd\n";
        return 0;
    });
}
