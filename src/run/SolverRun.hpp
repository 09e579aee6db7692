// SolverRun: the time loop of pcisphFoam, as OpenFOAM's Time and solver loop are: each
// loop() re-reads a modified controlDict, takes one guarded step, advances the time, logs the
// step, and then does what is due at the new time: the function objects (with the particles
// they need copied from the solver), the write of the time directory, a stop signal.
// finish() completes what runs in the background and prints where the wall time went.
#pragma once

#include <chrono>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

#include "core/particles/ParticleRegions.hpp"
#include "core/particles/ParticleSet.hpp"
#include "core/time/TimeControl.hpp"
#include "run/GuardedStep.hpp"
#include "run/RunSummary.hpp"
#include "run/TimeWriter.hpp"
#include "sampling/FunctionObjectList.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/TimeStepControl.hpp"

namespace pcisph {

/// What one rank of a parallel run adds to the loop.
struct RankLoop
{
    /// Rank 0: it looks for controlDict's changes and runs the function objects.
    bool master = true;
    /// This rank's "stop now" made every rank's: true if any rank's is (collective).
    std::function<bool(bool)> anyRank;
    /// This rank's own particles: its piece of a write.
    std::function<void(ParticleSet&)> downloadPiece;
    /// The start particles' regions, by id, the same on every rank (a rank's `particles`
    /// start empty): the pieces written carry them. Empty: those of `particles`.
    ParticleRegions regions;
    /// The function objects on every rank: each samples its own particles and `combine`
    /// (collective) combines the ranks' values, rank 0 writes (FunctionObjectList::distribute).
    CombineRanks combine;
    /// This rank's own particles of a request, the copy completing later (not collective).
    std::function<std::unique_ptr<ParticleTransfer>(const ParticleRequest&)> downloadOwnedLater;
    /// This rank's own boundary forces (not collective).
    std::function<void(BoundaryForces&)> downloadOwnedBoundaryForces;
    /// Every rank's fluid on rank 0, the others none (collective): for surgeFront.
    std::function<void(ParticleSet&)> gatherFluid;
};

class SolverRun
{
public:
    /// A run of `solver` from the start time of `runTime`; `particles` holds the start
    /// particles (checked for a crowded neighbour list here) and is reused for the writes.
    /// Installs the stop signals (StopSignals) and prints "Starting time loop". `started`
    /// is when the application started, for the wall-time summary. Everything passed in
    /// outlives the run.
    SolverRun(TimeControl& runTime, const SphSettings& settings, ParticleSolver& solver, FunctionObjectList& functions,
              TimeWriter& writer, ParticleSet& particles, std::chrono::steady_clock::time_point started,
              std::ostream& log);
    /// The same for one rank of a parallel run: every rank takes the same steps, downloads
    /// and writes (`writer` is the rank's parallel one: it writes the rank's piece, which
    /// rank.downloadPiece gives), each rank samples its own particles (rank.combine and the
    /// downloads of `rank`), rank 0 alone writes the rows and logs.
    SolverRun(TimeControl& runTime, const SphSettings& settings, ParticleSolver& solver, FunctionObjectList& functions,
              TimeWriter& writer, RankLoop rank, ParticleSet& particles, std::chrono::steady_clock::time_point started,
              std::ostream& log);
    SolverRun(const SolverRun&) = delete;
    SolverRun& operator=(const SolverRun&) = delete;

    /// Takes one step and does what is due after it; false when the run is over (endTime,
    /// stopAt, a stop signal: then no step is taken). A failed write stops the run with an
    /// error saying which times are complete; so does a step that cannot go on
    /// (GuardedStep), after writing the last good state.
    bool loop();

    /// After the loop: says why a stopAt ended it early, waits for the function objects and
    /// the writes in the background (their errors thrown as loop()'s are), and prints the
    /// summary and "End".
    void finish();

private:
    /// Writes the particles as the time directory of now (a parallel run: the rank's own
    /// particles): on a host thread of its own while the solver goes on (inBackground),
    /// else before returning. A failed write, also one in the background found at the next
    /// write, stops the run with what it wrote intact.
    void writeState(ParticleSet& state, bool inBackground);
    /// Calls a writer's step (write, poll, finish); a WriteError stops the run with
    /// stoppedAfterFailedWrite's words.
    void guardWrite(const std::function<void()>& writerStep, const std::string& timeName);
    /// The function objects due now, on `particles` when they were copied for the write,
    /// else on the particles they ask for, in the background.
    void sample(bool particlesCopied, long timeIndex, bool writeTime);
    /// The same on a rank of a parallel run: the rank's own particles and boundary forces
    /// for the objects sampled in stages, every rank's fluid on rank 0 for surgeFront.
    void sampleOnRanks(long timeIndex, bool writeTime);
    /// runTime_.readIfModified(); in a parallel run rank 0 looks, and the other ranks read
    /// the file when it found it modified, so that all take the same steps.
    bool readControlDictIfModified();
    /// What a failed write tells the user: where the run stopped and which times are safe.
    std::string stoppedAfterFailedWrite(const std::string& timeName) const;

    TimeControl& runTime_;
    const SphSettings& settings_;
    ParticleSolver& solver_;
    FunctionObjectList& functions_;
    TimeWriter& writer_;
    bool master_ = true;                              ///< rank 0 of a parallel run, or the serial run
    std::function<bool(bool)> anyRank_;               ///< a parallel run's
    std::function<void(ParticleSet&)> downloadPiece_; ///< a parallel run's
    /// A parallel run's: the rank's own particles and forces, the fluid on rank 0.
    std::function<std::unique_ptr<ParticleTransfer>(const ParticleRequest&)> downloadOwnedLater_;
    std::function<void(BoundaryForces&)> downloadOwnedBoundaryForces_;
    std::function<void(ParticleSet&)> gatherFluid_;
    ParticleSet& particles_;
    std::ostream& log_;
    TimeStepControl dtControl_;
    GuardedStep guardedStep_;
    /// Host copy for the function objects that need every particle (a parallel run's: the
    /// fluid gathered on rank 0), reused from step to step and handed to the sampling thread.
    ParticleSet sampled_;
    long writtenIndex_ = 0; ///< time index of the newest write; the start time is on disk
    bool stopped_ = false;  ///< a stop signal ended the loop
    RunSummary summary_;
    /// The regions of the start time's particles, by id, for the times written.
    ParticleRegions regions_;
};

} // namespace pcisph
