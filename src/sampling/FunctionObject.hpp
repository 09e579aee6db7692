// FunctionObject: one entry of controlDict `functions`: its time control, its output folder
// and files, and the row it writes from a sampled particle set, computed in stages whose
// values add up over any partition of the particles (the ranks of a parallel run).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/dictionary/Dictionary.hpp"
#include "sampling/PartialValues.hpp"
#include "sampling/ParticleSampler.hpp"
#include "sampling/WriteControl.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

class FunctionObject
{
public:
    /// Reads the keys every type shares (type, libs, enabled, writeControl, writeInterval,
    /// timeStart, timeEnd); output goes to caseDir/postProcessing/<name>/<startTimeName>/.
    FunctionObject(const std::string& name, const Dictionary& dict, const std::filesystem::path& caseDir,
                   const std::string& startTimeName);
    virtual ~FunctionObject() = default;

    /// probes | interfaceHeight | surgeFront | forces, reads the type's keys and checks that no key
    /// is unknown. InputError naming the file and line for an unknown type or a bad key.
    static std::unique_ptr<FunctionObject> make(const std::string& name, const Dictionary& dict,
                                                const std::filesystem::path& caseDir, const std::string& startTimeName,
                                                const SampleContext& context);

    const std::string& name() const { return name_; }
    bool enabled() const { return enabled_; }
    WriteControl& control() { return control_; }
    const WriteControl& control() const { return control_; }
    const std::filesystem::path& outputDir() const { return dir_; }

    /// Writes the row of `time` from the sampled state: its stages one after the other on
    /// the sampler's particles, then complete().
    virtual void write(const ParticleSampler& sampler, double time) { evaluateStages(sampler, time, true); }

    /// A row in stages that each rank of a parallel run takes on its own particles: stage s
    /// computes the PartialValues of the particles at hand from those and from the values of
    /// the stages before, combined over the ranks (combined[0..s-1]); once the last stage's
    /// values are combined, rank 0 writes the row from them (complete). The number of stages;
    /// 0 for an object that cannot be split so (it reads every rank's particles at once, and
    /// a parallel run gathers them on rank 0 for its write()).
    virtual int stages() const { return 1; }
    virtual void sampleStage(int stage, const ParticleSampler& sampler, const std::vector<PartialValues>& combined,
                             PartialValues& out) = 0;
    /// The row of `time` (row true) or the accumulation of a step that writes none (row
    /// false, see accumulate) from the combined values of every stage.
    virtual void complete(const std::vector<PartialValues>& combined, double time, bool row) = 0;

    /// The window before each row whose every step the object reads (s; a probe's
    /// timeAverage); 0 when it reads the steps of its rows alone.
    virtual double sampleLead() const { return 0; }
    /// Reads a step that writes no row (one within sampleLead() before a row): the stages,
    /// then complete() with row false.
    virtual void accumulate(const ParticleSampler& sampler, double time) { evaluateStages(sampler, time, false); }
    /// Whether the object reads a step whose row is not due: a row within sampleLead().
    bool accumulating(double time) const { return sampleLead() > 0 && control_.rowWithin(time, sampleLead()); }
    /// Adds the boxes whose particles write() reads (point or line plus the kernel
    /// support) and returns true; false when it needs every particle.
    virtual bool addRegion(std::vector<Box>& boxes) const = 0;

    /// Whether write() reads particles (all but forces), and whether it reads the force of
    /// the fluid on the boundary particles (forces), which the list hands over first with
    /// setBoundaryForces.
    virtual bool readsParticles() const { return true; }
    virtual bool readsBoundaryForces() const { return false; }
    virtual void setBoundaryForces(std::shared_ptr<const BoundaryForces>) {}
    /// Marks the ids of the boundary particles whose forces write() integrates
    /// (wantedById[id] = 1, grown as needed); false when it cannot tell (then all are read).
    virtual bool markBoundaryForceIds(std::vector<std::uint8_t>& wantedById) const
    {
        (void)wantedById;
        return false;
    }

    /// The keys every type accepts.
    static const std::vector<std::string>& commonKeys();

protected:
    /// The output file, opened (truncated, folder made) and given its header at first use.
    std::ofstream& file(const std::string& fileName);
    /// The header of a file, written when it is opened.
    virtual void writeHeader(const std::string& fileName, std::ostream& os) const = 0;
    /// Ends a row and flushes it, so a crash or a reader mid-run sees whole rows.
    void endRow(std::ostream& os);
    /// The stages on the particles of one sampler, each stage's values taken as combined,
    /// then complete(): a serial run's row.
    void evaluateStages(const ParticleSampler& sampler, double time, bool row);

private:
    std::string name_;
    bool enabled_ = true;
    WriteControl control_;
    std::filesystem::path dir_;
    std::map<std::string, std::unique_ptr<std::ofstream>> files_;
};

/// Row formatting shared by the function objects: times with 10 significant digits,
/// values with 8 (float data), NaN as "nan" (never "-nan").
void writeTimeValue(std::ostream& os, double t);
void writeScalar(std::ostream& os, double v);
void writeVector(std::ostream& os, Vec3 v);

} // namespace pcisph
