// The start particles: read, then checked against the case before the first step.
#include "run/StartParticles.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include "core/dictionary/Dictionary.hpp"
#include "core/error/InputError.hpp"
#include "io/ParticleFile.hpp"
#include "io/ParticlePieces.hpp"
#include "run/ParticleDiagnostics.hpp"

namespace fs = std::filesystem;

namespace pcisph {

ParticleSet readStartParticles(const TimeControl& runTime)
{
    // particles.vtu, or a parallel run's particles.pvtu and its pieces, on any number of ranks.
    const fs::path file = particleFileIn(runTime.caseDir() / runTime.startTimeName());
    ParticleSet particles = readParticleFile(file);
    const std::string name = (fs::path(runTime.startTimeName()) / file.filename()).string();
    if (particles.dimension != 2 && particles.dimension != 3)
        throw InputError(name, 0, "field data 'dimension' is " + std::to_string(particles.dimension),
                         "expected 2 or 3");
    if (!(particles.dp > 0)) throw InputError(name, 0, "field data 'dp' is not a positive spacing");
    if (particles.count(ParticleType::fluid) == 0)
        throw InputError(name, 0, "no fluid particles", "nothing to simulate");
    const auto bad = nonFiniteParticles(particles, particles.size());
    if (!bad.empty())
        throw InputError(name, 0,
                         "NaN or Inf in " + std::to_string(bad.size()) + " particle" + (bad.size() == 1 ? "" : "s"),
                         "the first:" + describe(bad, 5));

    // The generator's dictionary, when the case has one, must describe the same lattice.
    const fs::path genFile = runTime.caseDir() / "system" / "blockParticlesDict";
    if (fs::exists(genFile)) {
        const Dictionary gen = Dictionary::read(genFile);
        if (gen.found("dimension") && gen.get<int>("dimension") != particles.dimension)
            gen.error("dimension", "dimension " + std::to_string(gen.get<int>("dimension")) + " disagrees with " +
                                       name + " (dimension " + std::to_string(particles.dimension) +
                                       "); run blockParticles again");
        if (gen.found("dp") && std::abs(gen.get<double>("dp") - particles.dp) > 1e-6 * particles.dp)
            gen.error("dp", "dp disagrees with " + name + " (dp " + std::to_string(particles.dp) +
                                "); run blockParticles again");
    }
    return particles;
}

} // namespace pcisph
