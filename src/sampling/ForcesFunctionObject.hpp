// ForcesFunctionObject: `type forces;` (OpenFOAM's forces function object): the force and
// moment of the fluid on the boundary particles of named blockParticlesDict regions
// (`patches`), about `CofR`, in postProcessing/<name>/<startTime>/force.dat and moment.dat,
// rows "t (total) (pressure) (viscous)". The forces per boundary particle come from the
// solver (ParticleSolver::downloadBoundaryForces), handed over before each row.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sampling/FunctionObject.hpp"

namespace pcisph {

/// Sums over the boundary particles of the patches: N, and N m about CofR (per unit depth in
/// 2D).
struct ForceAndMoment
{
    Vec3 pressureForce, viscousForce;
    Vec3 pressureMoment, viscousMoment;
};

class ForcesFunctionObject final : public FunctionObject
{
public:
    /// Keys: patches (region names), CofR (m, default (0 0 0)) and the common ones. An
    /// unknown patch name, or a particle file without regions, is an InputError naming the
    /// file and the line of `patches`.
    ForcesFunctionObject(const std::string& name, const Dictionary& dict, const std::filesystem::path& caseDir,
                         const std::string& startTimeName, const SampleContext& context);

    bool readsParticles() const override { return false; }
    bool readsBoundaryForces() const override { return true; }
    void setBoundaryForces(std::shared_ptr<const BoundaryForces> f) override { forces_ = std::move(f); }
    /// The particles of its patches.
    bool markBoundaryForceIds(std::vector<std::uint8_t>& wantedById) const override;

    /// One stage: the sums (ForceAndMoment) over the forces handed over last
    /// (setBoundaryForces): a rank's own boundary particles in a parallel run.
    void sampleStage(int stage, const ParticleSampler& sampler, const std::vector<PartialValues>& combined,
                     PartialValues& out) override;
    /// The row of `time` from the sums of every rank.
    void complete(const std::vector<PartialValues>& combined, double time, bool row) override;
    /// Reads no particles: no boxes, and true (not "every particle").
    bool addRegion(std::vector<Box>&) const override { return true; }

    /// The sums over the patches of a set of boundary forces.
    ForceAndMoment integrate(const BoundaryForces& forces) const;
    /// The sums of the last row written.
    const ForceAndMoment& last() const { return last_; }

protected:
    void writeHeader(const std::string& fileName, std::ostream& os) const override;

private:
    std::vector<std::string> patches_;
    std::vector<bool> inPatch_; ///< by region index
    std::shared_ptr<const ParticleRegions> regions_;
    Vec3 CofR_;
    std::shared_ptr<const BoundaryForces> forces_;
    ForceAndMoment last_;
};

} // namespace pcisph
