// ParallelSolver's downloads: each rank's own particles (no halo copies) from its step's
// solver, gathered on rank 0 for the diagnostics there; a rank's piece of a write, and what
// its function objects sample, are its own.
#include "parallel/ParallelSolver.hpp"

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "parallel/ParticlePacking.hpp"
#include "sph/HaloExchange.hpp"

namespace pcisph {

void ParallelSolver::gatherOnMaster(const ParticleSet& ps, ParticleSet& out) const
{
    std::vector<std::size_t> all(ps.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    std::vector<std::vector<char>> send(std::size_t(comm_.size()));
    send[0] = packParticles(ps, all);
    const std::vector<std::vector<char>> received = comm_.exchange(send);
    out = emptyLike(ps);
    if (!comm_.master()) return;
    for (const std::vector<char>& r : received) unpackParticles(r, out);
}

void ParallelSolver::download(ParticleSet& out) const
{
    ParticleSet all;
    now_.solver->download(all);
    gatherOnMaster(ownedOf(all), out);
    logRanks();
}

void ParallelSolver::downloadOwned(ParticleSet& out) const
{
    ParticleSet all;
    now_.solver->download(all);
    out = ownedOf(all);
    logRanks();
}

namespace {

/// The owned particles of a copy of a step's solver.
class OwnedTransfer final : public ParticleTransfer
{
public:
    explicit OwnedTransfer(std::unique_ptr<ParticleTransfer> all) : all_(std::move(all)) {}
    void complete(ParticleSet& out) override
    {
        ParticleSet all;
        all_->complete(all);
        out = ownedOf(all);
    }

private:
    std::unique_ptr<ParticleTransfer> all_;
};

} // namespace

std::unique_ptr<ParticleTransfer> ParallelSolver::downloadOwnedLater(const ParticleRequest& request)
{
    return std::make_unique<OwnedTransfer>(now_.solver->downloadLater(request));
}

void ParallelSolver::downloadOwnedBoundaryForces(BoundaryForces& out) const
{
    BoundaryForces all;
    now_.solver->downloadBoundaryForces(all);
    out = ownedOf(all);
}

void ParallelSolver::gatherFluidOnMaster(ParticleSet& out) const
{
    ParticleSet all;
    now_.solver->download(all);
    std::vector<std::size_t> fluid;
    for (std::size_t i = 0; i < all.size(); ++i)
        if (all.type[i] == std::int32_t(ParticleType::fluid) && !isHaloId(all.id[i])) fluid.push_back(i);
    std::vector<std::vector<char>> send(std::size_t(comm_.size()));
    send[0] = packPositions(all, fluid);
    const std::vector<std::vector<char>> received = comm_.exchange(send);
    out = emptyLike(all);
    logRanks();
    if (!comm_.master()) return;
    for (const std::vector<char>& r : received) unpackPositions(r, ParticleType::fluid, out);
}

void ParallelSolver::download(const ParticleRequest& request, ParticleSet& out) const
{
    ParticleSet mine;
    now_.solver->download(request, mine);
    gatherOnMaster(ownedOf(mine), out);
}

void ParallelSolver::downloadBoundaryForces(BoundaryForces& out) const
{
    // This rank's own boundary particles (its halo copies, with negative ids, see only part
    // of their fluid), packed as id, position, pressure and viscous force; rank 0 gets all.
    BoundaryForces mine;
    now_.solver->downloadBoundaryForces(mine);
    std::vector<std::vector<char>> send(std::size_t(comm_.size()));
    send[0] = packBoundaryForces(mine);
    const std::vector<std::vector<char>> received = comm_.exchange(send);
    out = BoundaryForces{};
    if (!comm_.master()) return;
    for (const std::vector<char>& r : received) unpackBoundaryForces(r, out);
}

void ParallelSolver::removedInLastStep(ParticleSet& leftDomain, ParticleSet& enteredWalls) const
{
    ParticleSet left, inWalls;
    now_.solver->removedInLastStep(left, inWalls);
    gatherOnMaster(ownedOf(left), leftDomain);
    gatherOnMaster(ownedOf(inWalls), enteredWalls);
}

} // namespace pcisph
