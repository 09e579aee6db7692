// ParallelSolver: the ParticleSolver of one rank of a parallel run (pcisphFoam -parallel).
// The rank owns the particles of its subdomain (Decomposition); each step it
//   1. hands the particles that left its subdomain in the last step to their new ranks
//      (migrate), after building the subdomains again when the balance is due;
//   2. receives halo copies of the other ranks' particles within the kernel support of its
//      subdomain (HaloPlan), appended behind its own with negative ids (haloIdOf);
//   3. takes the serial solver's step on both, the copies read-only: the solver refreshes
//      their values from the owners where a pass reads them (HaloRefresh: densities, x*,
//      p each PCISPH iteration, the accelerations) and every rank iterates on the largest
//      density error of all ranks;
//   4. keeps its own particles (and the copies, for the next step when nothing changed rank).
// The step's report, the stable time step and the particle counts are those of all ranks.
// The downloads gather the particles on rank 0 (the others get none), for the function
// objects and the diagnostics there; downloadOwned gives a rank its own, the piece it writes. When no particle changed
// rank and the halos are the same, the step's solver goes on as it is; otherwise it is set up afresh from the owned
// particles (positions, velocities; p starts at 0 every step and the densities are recomputed).
//
// The same sums as a serial run's, in the same order: the subdomains' bounds are faces of
// the solver's cells (Decomposition::snapToCells), so all the particles of a cell are on
// one rank, and every particle carries a key that orders it as the serial solver's arrays
// do (its place in the start file; after each step its cell and its place among the
// rank's particles, as the solver's stable sort by cell leaves them). The step's solver
// gets its particles in key order, so its sort by cell puts every cell's particles, halo
// copies included, in the serial order: each neighbour sum adds the same terms in the same
// order, and the run gives the serial run's particles bit for bit.
#pragma once

#include <iosfwd>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/particles/ParticleSet.hpp"
#include "parallel/Communicator.hpp"
#include "parallel/DecomposeSettings.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/HaloRefresh.hpp"
#include "parallel/LoadBalance.hpp"
#include "parallel/ParticleExchange.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/neighbours/CellGrid.hpp"

namespace pcisph {

class ParallelSolver final : public ParticleSolver
{
public:
    /// `start`: the particles this rank read (rank 0 all of them, the others none), scattered
    /// here. settings must give the domain (the same cells on every rank). `log`: rank 0's
    /// log (nullptr on the others) for the balance and rank lines.
    ParallelSolver(Backend backend, const SphSettings& settings, const DecomposeSettings& decompose, Communicator& comm,
                   ParticleSet start, std::ostream* log);
    ~ParallelSolver() override;

    StepReport step(double dt) override;
    void download(ParticleSet& out) const override;
    void download(const ParticleRequest& request, ParticleSet& out) const override;
    void removedInLastStep(ParticleSet& leftDomain, ParticleSet& enteredWalls) const override;
    void keepBoundaryForces(bool on) override;
    void keepBoundaryForcesOf(std::vector<std::uint8_t> wantedById) override;
    /// Gathered on rank 0 (collective: every rank calls it), the others get none.
    void downloadBoundaryForces(BoundaryForces& out) const override;
    void evaluateBoundaryForces() override;
    double particleMass() const override { return local_->particleMass(); }
    std::size_t fluidCount() const override { return totalFluid_; }
    std::size_t boundaryCount() const override { return totalBoundary_; }
    std::string backendDescription() const override;
    double stableDeltaT(double maxCo) const override;
    void saveState() override;
    void restoreState() override;
    std::vector<BadParticle> badParticles(std::size_t maxCount) const override;
    void setPhaseTiming(bool on) override;
    std::vector<std::pair<std::string, double>> phaseTimes() const override;
    void resetPhaseTimes() override;
    double pcisphDelta() const override { return local_->pcisphDelta(); }

    /// The particles (fluid and boundary) of each rank, and the largest share of the last
    /// step a rank spent in exchanges (waiting on the others included).
    const std::vector<std::int64_t>& particlesPerRank() const { return perRank_; }
    double exchangeShare() const { return exchangeShare_; }
    /// The share over the steps since the last resetExchangeShare, per rank (rank order).
    std::vector<double> exchangeSharePerRank() const;
    /// The same for the time spent handing particles to other ranks and setting the
    /// step's solver up afresh (migrate, rebalance, setUp), and for the serial solver's own
    /// step (the halo refreshes inside it included); the rest is this class's bookkeeping
    /// (the particles copied back each step, their keys and cells).
    std::vector<double> setUpSharePerRank() const;
    std::vector<double> solverStepSharePerRank() const;
    void resetExchangeShare();
    int ranks() const { return comm_.size(); }
    /// This rank's own particles (no halo copies), as they are now: the piece of a write.
    /// Not collective; on rank 0 it logs the rank line, as download does.
    void downloadOwned(ParticleSet& out) const;

private:
    /// The step's solver on the owned particles and their halo.
    void setUp();
    /// The owned particles back from the step's solver, with their keys for the next step
    /// (cellOf: each fluid particle's cell in this step, by id).
    void collectOwned(const std::unordered_map<std::int64_t, std::int64_t>& cellOf);
    /// The subdomains from where the fluid is now, and the particles to their ranks.
    void decomposeAndMigrate();
    /// The balance is due: new bounds, taken when they share the fluid more evenly.
    void rebalance();
    /// A rank's solver needs fluid: when a subdomain has none, the bounds are found again;
    /// when that leaves one empty too, every rank throws the same error.
    void keepFluidOnEveryRank();
    /// Whether, on every rank, no particle left the subdomain and the halo copies to send
    /// are the ones the step's solver has: then it goes on with the next step as it is (its
    /// copies moved as their owners did, bit for bit).
    bool routesUnchanged();
    /// (rank, id) of every copy the current plan sends, sorted.
    std::vector<std::pair<int, std::int64_t>> routesOf(const HaloPlan& plan) const;
    void countParticles();
    /// The particles of `ps` on rank 0 (appended in rank order), none on the others.
    void gatherOnMaster(const ParticleSet& ps, ParticleSet& out) const;
    /// The rank line of the log: particles per rank, exchange share (once a step).
    void logRanks() const;

    Backend backend_;
    SphSettings settings_;
    DecomposeSettings decompose_;
    Communicator& comm_;
    std::ostream* log_;
    Decomposition decomposition_;
    LoadBalance balance_;

    ParticleSet owned_, saved_;                ///< this rank's particles at the start of the step, and the saved state
    std::vector<std::int64_t> key_, savedKey_; ///< the serial order of each owned particle
    CellGrid grid_;                            ///< the solver's cells
    ParticleSet halo_;
    HaloPlan plan_;
    std::unique_ptr<HaloRefresh> refresh_;
    std::unique_ptr<ParticleSolver> local_;
    std::vector<std::pair<int, std::int64_t>> routes_; ///< the plan's copies, routesOf
    double haloRadius_ = 0;                            ///< m
    bool setUpDone_ = false;                           ///< local_ holds owned_ as it is now
    long steps_ = 0;
    mutable long loggedRanksAt_ = -1; ///< steps_ when logRanks last logged
    bool phaseTiming_ = false;
    bool keepBoundaryForces_ = false;
    std::vector<std::uint8_t> wantedById_; ///< keepBoundaryForcesOf, handed to each step's solver
    std::vector<std::pair<std::string, double>> phaseTotals_;

    std::size_t totalFluid_ = 0, totalBoundary_ = 0;
    std::vector<std::int64_t> perRank_;
    double exchangeShare_ = 0;
    double waitTotal_ = 0, stepTotal_ = 0;    ///< s, since resetExchangeShare
    double setUpTotal_ = 0, solverTotal_ = 0; ///< s, since resetExchangeShare
    std::vector<double> sharePerRank(double seconds) const;
};

} // namespace pcisph
