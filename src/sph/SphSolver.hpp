// SphSolver<Backend>: PCISPH (Solenthaler & Pajarola 2009, as in physics.md) and WCSPH on
// any Thrust backend. Written once; each backend instantiates it in its own translation
// unit (src/backends/omp/instantiate.cpp, src/backends/cuda/instantiate.cu). The Backend
// type supplies Vector<T>, policy(), synchronize(), description() and Timer.
//
// Choices the paper leaves open (see also the functors of sph/physics/SphFunctors.hpp):
// - Mass: m = rho0 / sum_j W_ij over a full lattice neighbourhood (self included), so an
//   interior lattice particle has rho0 exactly (massCalibration volume: m = rho0 dp^D).
// - Convergence: the error is taken over fluid particles only, as |rho* - rho0| / rho0
//   where the particle carries pressure and the compression alone where p is clamped at
//   zero (a free surface: its density deficit is the truncated kernel, not an error).
//   Boundary particles get pressure but do not decide convergence; a wall that is pushed
//   into shows as compression of the fluid beside it, which does.
// - The pressure force uses the densities at the start of the step (eq. 1 at the current
//   positions), p from the predicted densities; p starts at 0 every step (physics.md).
// - Particles outside the domain are compacted away right after the step that took them
//   there (they sort behind every cell), so the grid never sees them.
// - NaN particles are not removed: they stay in cell 0 (no neighbour finds them) and are
//   reported by StepReport::finite and badParticles().
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <thrust/binary_search.h>
#include <thrust/copy.h>
#include <thrust/count.h>
#include <thrust/extrema.h>
#include <thrust/fill.h>
#include <thrust/for_each.h>
#include <thrust/functional.h>
#include <thrust/gather.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>
#include <thrust/reduce.h>
#include <thrust/scan.h>
#include <thrust/sort.h>
#include <thrust/transform.h>
#include <thrust/transform_reduce.h>

#include "sph/ParticleSolver.hpp"
#include "sph/SolverInspection.hpp"
#include "sph/SolverSetup.hpp"
#include "sph/neighbours/NeighbourFunctors.hpp"
#include "sph/physics/SphFunctors.hpp"

namespace pcisph {

/// Whether a position lies in one of `count` axis-aligned boxes lo[b] .. hi[b], held in
/// device memory. (Boxes held by value, 1 kB in the functor that every thread of the
/// selection holds, made the selection cost 0.45 ms of a 2.7 ms step at 1.2M particles on
/// an H100: doc/performance.md, change 22.)
struct InsideRegion
{
    const Real4* lo;
    const Real4* hi;
    int count;
    PCISPH_HD bool operator()(const Real4& x) const
    {
        for (int b = 0; b < count; ++b)
            if (x.x >= lo[b].x && x.x <= hi[b].x && x.y >= lo[b].y && x.y <= hi[b].y && x.z >= lo[b].z &&
                x.z <= hi[b].z)
                return true;
        return false;
    }
};

/// One particle as the function objects get it (download of a request), packed for one copy.
struct SampledParticle
{
    Real4 x, v;
    float p, rho;
    int type;
    long long id;
};

/// Particle i packed. With skipped.list set (PCISPH), a boundary particle with no fluid
/// neighbours, which the correction skipped, shows p = 0 and its density rho: its p and
/// rho* were left as they were.
struct PackSampledParticle
{
    ParticleView pv;
    const long long* id;
    NeighbourView skipped;
    PCISPH_HD SampledParticle operator()(int i) const
    {
        const bool wasSkipped = skipped.list != nullptr && pv.type[i] != fluidType && skipped.count(i) == 0;
        return SampledParticle{pv.x[i], pv.v[i], wasSkipped ? 0.f : pv.p[i], wasSkipped ? pv.rho[i] : pv.rhoPred[i],
                               pv.type[i], id[i]};
    }
};

/// Packs the particles that a selection of indices names, index[k] for k < *count (the
/// selection's count, in device memory); the first thread also copies the count to
/// hostCount (host memory that the device writes).
struct PackSelected
{
    PackSampledParticle pack;
    const int* index;
    const int* count;
    SampledParticle* out;
    int* hostCount;
    PCISPH_HD void operator()(int k, SingleLane) const
    {
        const int m = *count;
        if (k == 0) *hostCount = m;
        if (k < m) out[k] = pack(index[k]);
    }
};

template <class Backend>
class SphSolver final : public ParticleSolver, public SolverInspection
{
    template <class T> using Vec = typename Backend::template Vector<T>;

public:
    SphSolver(const SphSettings& settings, const ParticleSet& initial)
        : s_(settings)
    {
        checkSettings(s_, initial);
        grid_ = makeCellGrid(s_, initial);
        while (fluidKeyBits_ > 1 && (grid_.totalCells() - 1) >> (fluidKeyBits_ - 1) == 0) --fluidKeyBits_;
        const SmoothingKernel kernel(s_.kernel, s_.dimension, float(s_.h()));
        proto_ = latticePrototype(kernel, s_.dimension, s_.dp);
        m_ = calibratedMass(s_, proto_);
        c0_ = soundSpeedOf(s_, initial);
        k_ = makeConstants(s_, m_, c0_, proto_);
        width_ = initialListWidth(proto_);
        upload(initial);

        // Boundary base density, once, from all boundary neighbours (paper §5.4).
        pendingRemoval_ = true; // the given domain may exclude some initial particles
        reorder();
        buildNeighbourList(true);
        thrust::for_each(Backend::policy(), first(), last(),
                         ComputeBoundaryBaseDensity{view(), neighbours(), grid_, k_});

        // The state at the start time: densities, accelerations, speeds for stableDeltaT.
        buildNeighbourList(false, true);
        thrust::copy(Backend::policy(), rho_.begin(), rho_.begin() + n_, rhoPred_.begin());
        Backend::forEachParticle(0, nFluid(), ComputeNonPressureAcceleration{view(), neighbours(), grid_, k_});
        thrust::fill(Backend::policy(), aPressure_.begin(), aPressure_.end(), Real4{0, 0, 0, 0});
        const StepStats st = stepStats();
        maxSpeed_ = std::sqrt(double(st.maxSpeed2));
        maxAcc_ = std::sqrt(double(st.maxAcc2));
        maxOtherAcc_ = std::sqrt(double(st.maxOtherAcc2));
    }

    // ---- ParticleSolver ------------------------------------------------------------------
    StepReport step(double dt) override
    {
        StepReport r;
        removed_.resize(0);
        removedInWall_.resize(0);
        timed(0, [&] { reorder(false); }); // p and rho* are recomputed by this step
        // The list and rho_i in one pass over the candidates.
        timed(1, [&] {
            r.neighbourListGrew = buildNeighbourList(false, true);
            if (lastInWall_ > 0)
            {
                // Fluid particles inside a wall (inWallShare): no pressure gets them out, and
                // their compression would stop every step from converging. They go before
                // the step, as particles that leave the domain do after it.
                pendingRemoval_ = true;
                r.removedInWalls = reorder(false, true);
                r.neighbourListGrew |= buildNeighbourList(false, true);
            }
        });
        timed(2, [&] {
            // The compression at the start of the step, which the list pass left in err_,
            // read at the step's end (no wait here; the passes that write err_ again are
            // queued after this reduction).
            startErrMax_.start(raw(err_), nFluid());
        });
        timed(3, [&] {
            // PCISPH's first prediction x*, v* (F^p = 0) comes out of the same pass (the
            // boundary particles' x* is where they are, set by reorder).
            const float predictDt = s_.solver == SolverMethod::PCISPH ? float(dt) : 0.f;
            Backend::forEachParticle(0, nFluid(),
                                     ComputeNonPressureAcceleration{view(), neighbours(), grid_, k_, predictDt});
        });
        timed(4, [&] {
            if (s_.solver == SolverMethod::PCISPH) pcisphIterations(dt, r);
            else wcsphPressure(r);
        });
        timed(5, [&] {
            const StepStats st = thrust::transform_reduce(Backend::policy(), first(), fluidEnd(),
                                                          IntegrateAndMeasure{view(), grid_, float(dt)},
                                                          StepStats{}, CombineStepStats{});
            r.maxSpeed = maxSpeed_ = std::sqrt(double(st.maxSpeed2));
            r.maxAcceleration = maxAcc_ = std::sqrt(double(st.maxAcc2));
            maxOtherAcc_ = std::sqrt(double(st.maxOtherAcc2));
            r.finite = st.nonFinite == 0;
            r.removedParticles = r.removedInWalls;
            if (st.outside > 0)
            {
                pendingRemoval_ = true;
                r.removedParticles += reorder();
            }
        });
        r.startDensityError = startErrMax_.value();
        r.neighbourListWidth = width_;
        r.meanNeighbours = lastMeanNeighbours_;
        r.maxNeighbours = lastMaxNeighbours_;
        return r;
    }

    void download(ParticleSet& out) const override
    {
        // Packed on the device into a staging of its own and copied to pinned host memory
        // in one transfer: at 1.2M particles, one copy of 56 bytes a particle instead of six
        // copies into pageable memory.
        auto* self = const_cast<SphSolver*>(this); // view() and the staging change
        self->stageAll(self->staging_[2]).completeInto(out, *this);
    }

    void download(const ParticleRequest& request, ParticleSet& out) const override
    {
        if (request.everyParticle())
        {
            download(out);
            return;
        }
        // Staged as downloadLater's copies are, in a staging of its own (so that the
        // pending ones stay), and completed at once.
        auto* self = const_cast<SphSolver*>(this); // view() and the staging change
        self->stageWithin(request.regions, self->staging_[2]).completeInto(out, *this);
    }

    std::unique_ptr<ParticleTransfer> downloadLater(const ParticleRequest& request) override
    {
        if (request.everyParticle()) return ParticleSolver::downloadLater(request);
        // No synchronisation here. Two stagings take turns, so the one the sampling thread
        // still reads is not overwritten.
        HostStaging& st = stageWithin(request.regions, staging_[nextStaging_]);
        nextStaging_ = 1 - nextStaging_;
        return std::make_unique<StagedTransfer>(st, *this);
    }

    void removedInLastStep(ParticleSet& leftDomain, ParticleSet& enteredWalls) const override
    {
        leftDomain = removed_;
        enteredWalls = removedInWall_;
    }

    double particleMass() const override { return m_; }
    std::size_t fluidCount() const override { return std::size_t(n_) - nBoundary_; }
    std::size_t boundaryCount() const override { return nBoundary_; }
    std::string backendDescription() const override { return Backend::description(); }

    double stableDeltaT(double maxCo) const override
    {
        const double h = s_.h();
        double dt = std::numeric_limits<double>::infinity();
        if (maxSpeed_ > 0) dt = std::min(dt, maxCo * h / maxSpeed_);
        // The force criterion on the accelerations an explicit step integrates: all of them
        // for WCSPH; for PCISPH the non-pressure ones. PCISPH's pressure acceleration is
        // solved for within the step, for its dt: it grows as the compression to remove
        // times h / dt^2, so limiting dt by it shortens the step, which raises it, which
        // shortens the step again (at an impact, down to nothing). The speeds it makes are
        // limited by the CFL condition.
        const double acc = s_.solver == SolverMethod::WCSPH ? maxAcc_ : maxOtherAcc_;
        if (acc > 0) dt = std::min(dt, 0.25 * std::sqrt(h / acc));
        if (s_.solver == SolverMethod::WCSPH) dt = std::min(dt, maxCo * h / (c0_ + maxSpeed_));
        // Explicit viscous diffusion (Morris et al. 1997): dt <= 0.125 h^2 / nu.
        if (s_.viscosity == ViscosityModel::laminar && s_.nu > 0) dt = std::min(dt, 0.125 * h * h / s_.nu);
        return dt;
    }

    /// The state before a step, for restoreState. Copying all of it took 0.09 ms of a 2.2 ms
    /// step at 1.2M particles (H100). When the step begins with the fluid's reorder (the
    /// usual case), that reorder leaves the fluid's positions, velocities and ids as they
    /// were in its scratch arrays, which nothing else writes: only the step's outputs
    /// (p, rho, rho*) are copied here, and the rest only if a restore or a second reorder
    /// within the step needs it (keepSavedState).
    void saveState() override
    {
        if (saved_.x.size() != x_.size()) saved_.allocate(x_.size());
        savedN_ = n_;
        savedBoundary_ = nBoundary_;
        savedMax_ = {maxSpeed_, maxAcc_, maxOtherAcc_};
        hasSaved_ = true;
        const bool fluidReorderNext = boundaryInPlace_ && !pendingRemoval_ && lastInWall_ == 0;
        if (fluidReorderNext)
        {
            auto save = [&](auto& a, auto& b) { thrust::copy(Backend::policy(), a.begin(), a.begin() + n_, b.begin()); };
            save(p_, saved_.p);
            save(rho_, saved_.rho);
            save(rhoPred_, saved_.rhoPred);
            savedIn_ = SavedIn::nextFluidReorder;
        }
        else
        {
            forEachStateArray([&](auto& a, auto& b) {
                thrust::copy(Backend::policy(), a.begin(), a.begin() + n_, b.begin());
            });
            savedIn_ = SavedIn::copy;
        }
    }

    void restoreState() override
    {
        if (!hasSaved_) return;
        keepSavedState();
        n_ = savedN_;
        nBoundary_ = savedBoundary_;
        boundaryInPlace_ = false; // the saved arrays are in the order of their time
        forEachStateArray([&](auto& a, auto& b) {
            thrust::copy(Backend::policy(), b.begin(), b.begin() + n_, a.begin());
        });
        maxSpeed_ = savedMax_[0];
        maxAcc_ = savedMax_[1];
        maxOtherAcc_ = savedMax_[2];
    }

    std::vector<BadParticle> badParticles(std::size_t maxCount) const override
    {
        ParticleSet ps;
        download(ps);
        std::vector<BadParticle> bad;
        for (std::size_t i = 0; i < ps.size() && bad.size() < maxCount; ++i)
        {
            std::string what;
            auto check = [&](bool ok, const char* name) {
                if (!ok) what += (what.empty() ? "" : ", ") + std::string(name) + " is not finite";
            };
            const Vec3 x = ps.position(i), v = ps.velocity(i);
            check(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z), "position");
            check(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z), "velocity");
            check(std::isfinite(ps.rho[i]), "density");
            check(std::isfinite(ps.p[i]), "pressure");
            if (!what.empty()) bad.push_back(BadParticle{ps.id[i], x, what});
        }
        return bad;
    }

    void setPhaseTiming(bool on) override { timing_ = on; }
    std::vector<std::pair<std::string, double>> phaseTimes() const override
    {
        static const char* names[] = {"hash+sort",           "neighbour list and density", "compression",
                                      "non-pressure forces", "pressure iterations", "integration"};
        std::vector<std::pair<std::string, double>> t;
        for (int i = 0; i < 6; ++i) t.emplace_back(names[i], phaseMs_[i]);
        return t;
    }
    void resetPhaseTimes() override { phaseMs_.fill(0); }
    double pcisphDelta() const override { return delta_; }

    // ---- SolverInspection ----------------------------------------------------------------
    std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> neighbourLists() override
    {
        reorder();
        buildNeighbourList(false);
        Backend::synchronize();
        const NeighbourView nb = neighbours();
        std::vector<int> list(NeighbourView::words(std::size_t(n_), width_));
        std::vector<long long> id(n_);
        thrust::copy(list_.begin(), list_.begin() + list.size(), list.begin());
        thrust::copy(id_.begin(), id_.begin() + n_, id.begin());
        std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> out(n_);
        for (int i = 0; i < n_; ++i)
        {
            out[i].first = id[i];
            const NeighbourView host{nb.width, list.data()};
            for (int s = 1; s <= host.count(i); ++s) out[i].second.push_back(id[list[host.slot(i, s)]]);
        }
        return out;
    }
    int neighbourListWidth() const override { return width_; }
    void setNeighbourListWidth(int width) override
    {
        width_ = std::max(2, width);
        list_ = Vec<int>(NeighbourView::words(std::size_t(capacity_), width_));
    }
    bool neighbourListGrew() const override { return lastGrew_; }

private:
    /// Particle arrays that travel with the particles (reordered, saved, restored).
    struct State
    {
        Vec<Real4> x, v;
        Vec<float> p, rho, rhoPred, rhoBase;
        Vec<int> type;
        Vec<long long> id;
        void allocate(std::size_t n)
        {
            x.resize(n);
            v.resize(n);
            p.resize(n);
            rho.resize(n);
            rhoPred.resize(n);
            rhoBase.resize(n);
            type.resize(n);
            id.resize(n);
        }
    };

    /// Where saveState's state is: all of it in saved_ (copy); its outputs there and the
    /// rest still live, to be left in the scratch arrays by the next fluid reorder
    /// (nextFluidReorder); its outputs there and the rest in the scratch arrays (scratch).
    enum class SavedIn { copy, nextFluidReorder, scratch };

    /// Makes saved_ hold the whole saved state, before anything overwrites where it is.
    void keepSavedState()
    {
        if (!hasSaved_ || savedIn_ == SavedIn::copy) return;
        const bool inScratch = savedIn_ == SavedIn::scratch;
        auto keep = [&](const auto& from, auto& saved) {
            thrust::copy(Backend::policy(), from.begin(), from.begin() + savedN_, saved.begin());
        };
        // The fluid reorder permutes x, v and id only: type and rhoBase are as saved.
        keep(inScratch ? scratch4_ : x_, saved_.x);
        keep(inScratch ? scratchV_ : v_, saved_.v);
        keep(inScratch ? scratchL_ : id_, saved_.id);
        keep(type_, saved_.type);
        keep(rhoBase_, saved_.rhoBase);
        savedIn_ = SavedIn::copy;
    }

    /// Applies fn(solverArray, savedArray) to each array of the travelling state.
    template <class F> void forEachStateArray(F&& fn)
    {
        fn(x_, saved_.x);
        fn(v_, saved_.v);
        fn(p_, saved_.p);
        fn(rho_, saved_.rho);
        fn(rhoPred_, saved_.rhoPred);
        fn(rhoBase_, saved_.rhoBase);
        fn(type_, saved_.type);
        fn(id_, saved_.id);
    }

    void upload(const ParticleSet& ps)
    {
        capacity_ = n_ = int(ps.size());
        std::vector<Real4> x(n_), v(n_);
        std::vector<int> type(n_);
        std::vector<long long> id(n_);
        for (int i = 0; i < n_; ++i)
        {
            const bool fluid = ps.type[i] == fluidType;
            const float z = s_.dimension == 3 ? ps.z[i] : 0.f;
            x[i] = grid_.wrap(makeReal4(ps.x[i], ps.y[i], z));
            // Boundary particles are static: their velocity is zero (no slip).
            v[i] = fluid ? makeReal4(ps.ux[i], ps.uy[i], s_.dimension == 3 ? ps.uz[i] : 0.f)
                         : makeReal4(0, 0, 0);
            type[i] = ps.type[i];
            id[i] = ps.id[i];
        }
        nBoundary_ = std::size_t(std::count(type.begin(), type.end(), boundaryType));
        boundaryInPlace_ = false;
        allocate(std::size_t(n_));
        thrust::copy(x.begin(), x.end(), x_.begin());
        thrust::copy(v.begin(), v.end(), v_.begin());
        thrust::copy(type.begin(), type.end(), type_.begin());
        thrust::copy(id.begin(), id.end(), id_.begin());
        thrust::copy(ps.p.begin(), ps.p.end(), p_.begin());
        thrust::fill(Backend::policy(), rhoBase_.begin(), rhoBase_.end(), 0.f);
        thrust::fill(Backend::policy(), rhoWall_.begin(), rhoWall_.end(), 0.f);
    }

    void allocate(std::size_t n)
    {
        for (auto* a : {&x_, &v_, &xPred_, &aOther_, &aPressure_, &scratch4_, &scratchV_, &checked_.aPressure,
                         &closest_.aPressure})
            a->resize(n);
        for (auto* a : {&rho_, &rhoPred_, &p_, &rhoBase_, &rhoWall_, &err_, &scratchF_, &checked_.p, &closest_.p,
                         &closest_.rhoPred, &closest_.err})
            a->resize(n);
        for (auto* a : {&type_, &scratchI_, &index_}) a->resize(n);
        pressureTerm_.resize(n);
        id_.resize(n);
        scratchL_.resize(n);
        key_.resize(n);
        keyScratch_.resize(n);
        list_.resize(NeighbourView::words(n, width_));
        keyBegin_.resize(std::size_t(2 * grid_.totalCells() + 1));
    }

    thrust::counting_iterator<int> first() const { return thrust::counting_iterator<int>(0); }
    thrust::counting_iterator<int> last() const { return thrust::counting_iterator<int>(n_); }
    /// The fluid particles are [0, nFluid()) after every reorder (cellKeyOf).
    int nFluid() const { return n_ - int(nBoundary_); }
    thrust::counting_iterator<int> fluidEnd() const { return thrust::counting_iterator<int>(nFluid()); }

    template <class T> static T* raw(Vec<T>& v) { return thrust::raw_pointer_cast(v.data()); }

    ParticleView view()
    {
        ParticleView pv;
        pv.n = n_;
        pv.x = raw(x_);
        pv.v = raw(v_);
        pv.xPred = raw(xPred_);
        pv.aOther = raw(aOther_);
        pv.aPressure = raw(aPressure_);
        pv.rho = raw(rho_);
        pv.rhoPred = raw(rhoPred_);
        pv.p = raw(p_);
        pv.rhoBase = raw(rhoBase_);
        pv.rhoWall = raw(rhoWall_);
        pv.err = raw(err_);
        pv.pressureTerm = raw(pressureTerm_);
        pv.type = raw(type_);
        return pv;
    }

    NeighbourView neighbours() { return NeighbourView{width_, raw(list_)}; }

    /// Hash, radix sort by cell key (all fluid, then all boundary, each by cell), reorder the
    /// particle arrays, and the table of where each cell key starts. Returns the number of
    /// particles removed. The boundary particles never move: once sorted behind the fluid
    /// they keep their place, and a step sorts and moves the fluid alone (reorderFluid).
    /// All particles are sorted again after an upload or a restore, to carry p and rho*
    /// along (keepOutputs: they are read before the next step recomputes them, as by
    /// downloads and the state at the start), and to drop what is due to go
    /// (pendingRemoval_): the particles outside the domain and, with inWallRemoval, the
    /// fluid particles inside a wall (rhoWall of the list just built).
    int reorder(bool keepOutputs = true, bool inWallRemoval = false)
    {
        if (boundaryInPlace_ && !keepOutputs && !pendingRemoval_ && !inWallRemoval)
        {
            reorderFluid();
            return 0;
        }
        return reorderAll(keepOutputs, inWallRemoval);
    }

    /// The fluid part of reorder: keys of the fluid particles, sorted on the bits of a cell
    /// hash, the fluid's arrays gathered in scratch arrays whose boundary part is a copy of
    /// the live one (so that swapping them keeps it), the fluid's part of the key table.
    void reorderFluid()
    {
        if (savedIn_ == SavedIn::scratch) keepSavedState(); // the gathers below overwrite it
        auto pol = Backend::policy();
        const int nF = nFluid();
        thrust::for_each(pol, first(), fluidEnd(),
                         ComputeCellKey{grid_, raw(x_), raw(type_), raw(keyScratch_), raw(scratchI_)});
        Backend::sortPairs(raw(keyScratch_), raw(key_), raw(scratchI_), raw(index_), nF, fluidKeyBits_);
        auto gather = [&](auto& data, auto& scratch) {
            thrust::gather(pol, index_.begin(), index_.begin() + nF, data.begin(), scratch.begin());
            data.swap(scratch);
        };
        gather(x_, scratch4_);
        gather(v_, scratchV_);
        gather(id_, scratchL_);
        if (savedIn_ == SavedIn::nextFluidReorder) savedIn_ = SavedIn::scratch; // the arrays before the gathers
        // keyBegin[totalCells] is the first boundary particle, nF: it ends the fluid's scan.
        const auto cells = std::ptrdiff_t(grid_.totalCells());
        thrust::fill(pol, keyBegin_.begin(), keyBegin_.begin() + cells, n_);
        thrust::for_each(pol, first(), fluidEnd(), MarkKeyBegins{raw(key_), raw(keyBegin_)});
        const auto fluidKeys = keyBegin_.rbegin() + (std::ptrdiff_t(keyBegin_.size()) - cells - 1);
        thrust::inclusive_scan(pol, fluidKeys, keyBegin_.rend(), fluidKeys, thrust::minimum<int>());
    }

    int reorderAll(bool keepOutputs, bool inWallRemoval)
    {
        keepSavedState(); // the gathers below overwrite the scratch arrays
        auto pol = Backend::policy();
        thrust::for_each(pol, first(), last(),
                         ComputeCellKey{grid_, raw(x_), raw(type_), raw(keyScratch_), raw(scratchI_), inWallRemoval,
                                        raw(rhoWall_), k_.inWallDensity});
        Backend::sortPairs(raw(keyScratch_), raw(key_), raw(scratchI_), raw(index_), n_, 32);
        int nValid = n_, nInWall = 0;
        if (pendingRemoval_)
        {
            // inWallCell and removedCell are the largest keys: those particles sort to the end.
            nValid = int(thrust::lower_bound(pol, key_.begin(), key_.begin() + n_, inWallCell) -
                         key_.begin());
            nInWall = int(thrust::lower_bound(pol, key_.begin(), key_.begin() + n_, removedCell) -
                          key_.begin()) - nValid;
            pendingRemoval_ = false;
        }
        if (nValid < n_) keepRemoved(nValid, nInWall);
        auto gather = [&](auto& data, auto& scratch) {
            thrust::gather(pol, index_.begin(), index_.begin() + nValid, data.begin(), scratch.begin());
            data.swap(scratch);
        };
        gather(x_, scratch4_);
        gather(v_, scratchV_);
        if (keepOutputs)
        {
            gather(p_, scratchF_);
            gather(rhoPred_, scratchF_);
        }
        gather(rhoBase_, scratchF_);
        gather(type_, scratchI_);
        gather(id_, scratchL_);
        const int removed = n_ - nValid;
        if (removed > 0)
        {
            nBoundary_ = std::size_t(thrust::count(pol, type_.begin(), type_.begin() + nValid, boundaryType));
        }
        n_ = nValid;
        // keyBegin[k]: the first particle with a key >= k (n past the last), so that key k
        // holds [keyBegin[k], keyBegin[k + 1]).
        thrust::fill(pol, keyBegin_.begin(), keyBegin_.end(), n_);
        thrust::for_each(pol, first(), last(), MarkKeyBegins{raw(key_), raw(keyBegin_)});
        thrust::inclusive_scan(pol, keyBegin_.rbegin(), keyBegin_.rend(), keyBegin_.rbegin(),
                               thrust::minimum<int>());
        // The boundary part, in place from now on: copied into the scratch arrays the fluid
        // reorder swaps with, and as the boundary's x*, which is x.
        auto boundaryPart = [&](auto& from, auto& to) {
            thrust::copy(pol, from.begin() + nFluid(), from.begin() + n_, to.begin() + nFluid());
        };
        boundaryPart(x_, scratch4_);
        boundaryPart(v_, scratchV_);
        boundaryPart(id_, scratchL_);
        boundaryPart(x_, xPred_);
        boundaryInPlace_ = true;
        return removed;
    }

    /// The particles that sort behind nValid, copied before the arrays are compacted: the
    /// first nInWall (inside a wall) to removedInWall_, the others (outside the domain) to
    /// removed_ (added to what the step removed so far).
    void keepRemoved(int nValid, int nInWall)
    {
        const std::size_t m = std::size_t(n_ - nValid);
        if (removedPacked_.size() < m) removedPacked_.resize(m);
        thrust::transform(Backend::policy(), index_.begin() + nValid, index_.begin() + n_,
                          removedPacked_.begin(), packer());
        std::vector<SampledParticle> packed(m);
        thrust::copy(removedPacked_.begin(), removedPacked_.begin() + std::ptrdiff_t(m), packed.begin());
        const auto wallEnd = packed.begin() + nInWall;
        ParticleSet inWall, outside;
        toParticleSet(std::vector<SampledParticle>(packed.begin(), wallEnd), inWall);
        toParticleSet(std::vector<SampledParticle>(wallEnd, packed.end()), outside);
        removedInWall_.append(inWall);
        removed_.append(outside);
    }

    /// Builds the list; an overflow (detected on the device: a count above max_n - 1) grows
    /// max_n and rebuilds. Returns whether it grew. Also sets the neighbour statistics.
    /// With withDensity, the same pass sets rho_i, 1 / rho_i, rhoWall and the compression in
    /// err_ (ListDensity) and counts the fluid particles inside a wall (lastInWall_).
    bool buildNeighbourList(bool allBoundaryNeighbours, bool withDensity = false)
    {
        bool grew = false;
        ListDensity density;
        if (withDensity)
            density = ListDensity{raw(rho_), raw(v_), raw(rhoWall_), raw(rhoBase_), k_.kernel, k_.m, k_.W0, raw(err_),
                                  k_.rho0};
        for (;;)
        {
            // One thread a particle: each reads its candidates in order (with lanes the pass
            // took 1.21-1.57 ms a step instead of 0.77 on an H100 at dp 0.01, doc/performance.md).
            Backend::forEachParticleOnOneLane(0, n_,
                                              BuildNeighbourList{grid_, raw(x_), raw(type_), raw(keyBegin_), neighbours(),
                                                                 k_.support2, allBoundaryNeighbours, density});
            const NeighbourStats st = thrust::transform_reduce(
                Backend::policy(), first(), last(),
                NeighbourStatsOf{neighbours(), raw(type_), withDensity ? raw(rhoWall_) : nullptr, k_.inWallDensity},
                NeighbourStats{}, CombineNeighbourStats{});
            lastInWall_ = st.inWall;
            if (st.maxAll <= width_ - 1)
            {
                const std::size_t fluid = std::size_t(n_) - nBoundary_;
                lastMeanNeighbours_ = fluid > 0 ? double(st.sumFluid) / double(fluid) : 0;
                lastMaxNeighbours_ = st.maxFluid;
                // The boundary particles the PCISPH correction updates: those with fluid
                // neighbours (the statistics counted them).
                if (!allBoundaryNeighbours)
                {
                    nActiveBoundary_ = st.activeBoundary;
                    if (activeBoundary_.size() < nBoundary_) activeBoundary_.resize(nBoundary_);
                    Backend::selectFlagged(thrust::counting_iterator<int>(nFluid()),
                                           thrust::make_transform_iterator(thrust::counting_iterator<int>(nFluid()),
                                                                           HasNeighbours{neighbours()}),
                                           int(nBoundary_), raw(activeBoundary_), raw(activeCount_));
                }
                break;
            }
            width_ = int(std::ceil(1.25 * st.maxAll)) + 1;
            list_ = Vec<int>(NeighbourView::words(std::size_t(capacity_), width_));
            grew = true;
        }
        lastGrew_ = grew;
        return grew;
    }

    /// PCISPH's prediction-correction loop (physics.md). Iteration k predicts x*, rho* with
    /// the pressure force of p_{k-1}, measures the density error e_k and updates p_k from it.
    /// A step that converges goes on with p_k, as the method has it. A step that does not
    /// goes on with the pressure whose prediction came closest, from the second iteration
    /// on (the first one checks no pressure at all): the compression it hands to the next
    /// step is then the one the report gives. Going on with the last, unchecked update
    /// instead can leave more, and at a free surface that grows from one failed step to the
    /// next until no step converges.
    void pcisphIterations(double dt, StepReport& r)
    {
        if (dt != deltaDt_)
        {
            delta_ = pcisphDeltaOf(proto_, m_, s_.rho0, dt);
            deltaDt_ = dt;
        }
        const float eta = float(s_.maxDensityError);
        int iter = 0;
        float maxErr = 0;
        float closestErr = std::numeric_limits<float>::infinity();
        // x*, v* with F^p = 0 came out of the non-pressure pass; the later predictions come
        // out of the pressure-force pass. The buffers are swapped, never copied: p_ and
        // aPressure_ take the update, checked_ keeps the one before it, whose prediction is
        // in rhoPred_ and err_, and closest_ the iteration that came closest.
        bool more = true;
        while (more)
        {
            p_.swap(checked_.p); // the first iteration starts from p = 0
            // The largest density error is reduced in the prediction's own pass and read
            // while the pressure-force pass runs: the one result of an iteration the host
            // waits for. That pass predicts x* for a next iteration in any case (unused
            // after the last one).
            Backend::forEachParticleWithMax(
                0, nFluid() + nActiveBoundary_,
                PredictDensityAndUpdatePressure{view(), neighbours(), grid_, k_, float(delta_),
                                                iter == 0 ? nullptr : raw(checked_.p), nFluid(), raw(activeBoundary_)},
                errMax_);
            aPressure_.swap(checked_.aPressure);
            Backend::forEachParticle(0, nFluid(),
                                     ComputePressureAcceleration{view(), neighbours(), grid_, k_, float(dt)});
            maxErr = errMax_.value();
            ++iter;
            more = (maxErr > eta || iter < s_.minIterations) && iter < s_.maxIterations;
            if (more && iter >= 2 && maxErr < closestErr)
            {
                closestErr = maxErr;
                checked_.swap(closest_);
                rhoPred_.swap(closest_.rhoPred);
                err_.swap(closest_.err);
            }
        }
        r.converged = maxErr <= eta;
        if (!r.converged && iter >= 2)
        {
            if (maxErr < closestErr) // the last check came closest
            {
                p_.swap(checked_.p);
                aPressure_.swap(checked_.aPressure);
            }
            else
            {
                p_.swap(closest_.p);
                aPressure_.swap(closest_.aPressure);
                rhoPred_.swap(closest_.rhoPred);
                err_.swap(closest_.err);
                maxErr = closestErr;
            }
        }
        r.iterations = iter;
        r.maxDensityError = maxErr;
        if (!r.converged) worstParticle(r);
    }

    /// The fluid particle with the largest error of the last iteration (err_), with its
    /// position at the start of the step: only for a step that did not converge.
    void worstParticle(StepReport& r)
    {
        const auto it = thrust::max_element(Backend::policy(), err_.begin(), err_.begin() + nFluid());
        const std::ptrdiff_t i = it - err_.begin();
        const Real4 x = x_[std::size_t(i)];
        r.worstId = id_[std::size_t(i)];
        r.worstPosition = Vec3{x.x, x.y, s_.dimension == 3 ? x.z : 0.f};
    }

    void wcsphPressure(StepReport& r)
    {
        auto pol = Backend::policy();
        const float B = float(s_.rho0 * c0_ * c0_ / s_.gamma);
        thrust::for_each(pol, first(), last(), TaitPressure{view(), float(s_.rho0), B, float(s_.gamma)});
        r.maxDensityError =
            thrust::reduce(pol, err_.begin(), err_.begin() + nFluid(), 0.f, thrust::maximum<float>());
        r.converged = true;
        r.iterations = 0;
        Backend::forEachParticle(0, nFluid(), ComputePressureAcceleration{view(), neighbours(), grid_, k_});
    }

    StepStats stepStats()
    {
        return thrust::transform_reduce(Backend::policy(), first(), fluidEnd(), StepStatsOf{view(), grid_},
                                        StepStats{}, CombineStepStats{});
    }

    /// out sized for n particles of this case (its dimension, dp, h).
    void prepare(ParticleSet& out, std::size_t n) const
    {
        out.resize(n);
        out.dimension = s_.dimension;
        out.dp = s_.dp;
        out.h = s_.h();
    }
    /// Particle i of out from the device's float4 layout.
    void put(ParticleSet& out, std::size_t i, const Real4& x, const Real4& v, float p, float rho, int type,
             long long id) const
    {
        const bool d3 = s_.dimension == 3;
        out.x[i] = x.x;
        out.y[i] = x.y;
        out.z[i] = d3 ? x.z : 0.f;
        out.ux[i] = v.x;
        out.uy[i] = v.y;
        out.uz[i] = d3 ? v.z : 0.f;
        out.p[i] = p;
        out.rho[i] = rho;
        out.type[i] = type;
        out.id[i] = id;
    }
    void toParticleSet(const SampledParticle* packed, std::size_t m, ParticleSet& out) const
    {
        prepare(out, m);
        for (std::size_t k = 0; k < m; ++k)
        {
            const SampledParticle& q = packed[k];
            put(out, k, q.x, q.v, q.p, q.rho, q.type, q.id);
        }
    }
    void toParticleSet(const std::vector<SampledParticle>& packed, ParticleSet& out) const
    {
        toParticleSet(packed.data(), packed.size(), out);
    }

    /// The boxes (lo, hi) as the device tests them (in 2D every z is inside), copied to the
    /// device when they differ from the last ones (gauges keep theirs from step to step).
    InsideRegion regionOf(const std::vector<Box>& boxes)
    {
        std::vector<Real4> loHi(2 * boxes.size());
        for (std::size_t b = 0; b < boxes.size(); ++b)
        {
            const auto& [lo, hi] = boxes[b];
            loHi[b] = makeReal4(float(lo.x), float(lo.y), s_.dimension == 3 ? float(lo.z) : -1.f);
            loHi[boxes.size() + b] = makeReal4(float(hi.x), float(hi.y), s_.dimension == 3 ? float(hi.z) : 1.f);
        }
        auto same = [](const Real4& a, const Real4& b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
        if (loHi.size() != regionHost_.size() || !std::equal(loHi.begin(), loHi.end(), regionHost_.begin(), same))
        {
            regionDevice_.resize(loHi.size());
            thrust::copy(loHi.begin(), loHi.end(), regionDevice_.begin()); // after the queued work reads the old
            regionHost_ = loHi;
        }
        const Real4* lo = raw(regionDevice_);
        return InsideRegion{lo, lo + boxes.size(), int(boxes.size())};
    }

    /// Runs one phase of a step, timed when phase timing is on; an error of the backend
    /// (a CUDA fault, an allocation that fails) is reported with the phase's name.
    template <class F> void timed(int phase, F&& f)
    {
        static const char* names[] = {"hash+sort",           "neighbour list and density", "compression",
                                      "non-pressure forces", "pressure iterations", "integration"};
        try
        {
            if (timing_) timer_.start();
            f();
            Backend::checkPhase(names[phase]);
            if (timing_) phaseMs_[phase] += timer_.stopMs();
        }
        catch (const std::bad_alloc&)
        {
            throw std::runtime_error(std::string("out of memory in the '") + names[phase] +
                                     "' phase with " + std::to_string(n_) + " particles");
        }
        catch (const std::runtime_error& e)
        {
            const std::string what = e.what();
            if (what.find("' kernels: ") != std::string::npos) throw; // named already
            throw std::runtime_error(std::string("in the '") + names[phase] + "' phase: " + what);
        }
    }

    SphSettings s_;
    CellGrid grid_;
    SphConstants k_;
    LatticePrototype proto_;
    double m_ = 0, c0_ = 0;
    double delta_ = 0, deltaDt_ = -1;
    int n_ = 0, capacity_ = 0, width_ = 0;
    std::size_t nBoundary_ = 0;
    bool pendingRemoval_ = false;
    bool boundaryInPlace_ = false; // the boundary sorted behind the fluid (reorder)
    int fluidKeyBits_ = 32;        // bits that hold every fluid cell key
    bool lastGrew_ = false;
    int lastInWall_ = 0; // fluid particles inside a wall in the last list with density
    double lastMeanNeighbours_ = 0;
    int lastMaxNeighbours_ = 0;
    double maxSpeed_ = 0, maxAcc_ = 0, maxOtherAcc_ = 0;

    Vec<Real4> x_, v_, xPred_, aOther_, aPressure_, scratch4_, scratchV_;
    Vec<float> rho_, rhoPred_, p_, rhoBase_, rhoWall_, err_, scratchF_;
    /// A pressure and its force, kept during pcisphIterations (with the prediction they
    /// made, for the closest one).
    struct PressureIterate
    {
        Vec<float> p;         ///< Pa
        Vec<Real4> aPressure; ///< m/s2
        Vec<float> rhoPred, err;
        void swap(PressureIterate& o)
        {
            p.swap(o.p);
            aPressure.swap(o.aPressure);
        }
    };
    PressureIterate checked_; // the update before the latest
    PressureIterate closest_; // the update whose prediction came closest
    Vec<PressureTerm> pressureTerm_;
    Vec<int> type_, scratchI_, index_, list_, keyBegin_;
    Vec<int> activeBoundary_;  // the boundary particles with fluid neighbours, in order
    Vec<int> activeCount_{1};  // their count as the selection writes it (nActiveBoundary_ is read)
    int nActiveBoundary_ = 0;
    Vec<long long> id_, scratchL_;
    Vec<unsigned> key_, keyScratch_;

    State saved_;
    // Scratch of keepRemoved (the particles a step removes, packed): grown once, reused.
    Vec<SampledParticle> removedPacked_;
    /// Packs particles as the outputs show them (PackSampledParticle).
    PackSampledParticle packer()
    {
        return PackSampledParticle{view(), raw(id_), s_.solver == SolverMethod::PCISPH ? neighbours() : NeighbourView{}};
    }

    /// The particles inside some boxes: selected and packed on the device, then copied to
    /// host memory (pinned on the GPU) by whichever thread completes it.
    struct HostStaging
    {
        Vec<SampledParticle> selected;
        typename Backend::template HostArray<SampledParticle> particles;
        typename Backend::template HostArray<int> count{1};
        typename Backend::Event ready; ///< the selection and its count are done

        /// Waits for the selection, copies it beside the solver's kernels, converts it.
        void completeInto(ParticleSet& out, const SphSolver& solver)
        {
            ready.wait();
            const std::size_t n = std::size_t(count.data()[0]);
            Backend::copyToHostBeside(particles.data(), thrust::raw_pointer_cast(selected.data()), n);
            solver.toParticleSet(particles.data(), n, out);
        }
    };
    /// A staging completed by whichever thread takes the transfer.
    class StagedTransfer final : public ParticleTransfer
    {
    public:
        StagedTransfer(HostStaging& st, const SphSolver& solver) : st_(st), solver_(solver) {}
        void complete(ParticleSet& out) override { st_.completeInto(out, solver_); }

    private:
        HostStaging& st_;
        const SphSolver& solver_;
    };
    /// The boxes of the last selection: lo then hi, on the host and on the device.
    std::vector<Real4> regionHost_;
    Vec<Real4> regionDevice_;
    /// stageWithin's selection: the indices of the particles inside the boxes, their count.
    Vec<int> selectedIndex_, selectedCount_{1};
    /// downloadLater's two stagings, used in turn, and download(request)'s.
    std::array<HostStaging, 3> staging_;
    int nextStaging_ = 0;

    /// Room in st for every particle.
    void prepareStaging(HostStaging& st)
    {
        if (st.selected.size() < std::size_t(n_)) st.selected.resize(std::size_t(n_));
        st.particles.reserve(std::size_t(n_));
    }

    /// HostStaging st: the particles inside the boxes, selected and packed on the device
    /// in the particles' order, behind its event; queued, not waited for.
    HostStaging& stageWithin(const std::vector<Box>& boxes, HostStaging& st)
    {
        prepareStaging(st);
        if (selectedIndex_.size() < std::size_t(n_)) selectedIndex_.resize(std::size_t(n_));
        // The indices first, then only their particles packed: a select of the packed
        // particles themselves made the 56-byte item of every particle (0.07 ms a step at
        // 1.2M particles on an H100, doc/performance.md, change 22).
        Backend::selectFlagged(thrust::counting_iterator<int>(0),
                               thrust::make_transform_iterator(raw(x_), regionOf(boxes)), n_,
                               raw(selectedIndex_), raw(selectedCount_));
        Backend::forEachParticleOnOneLane(0, n_, PackSelected{packer(), raw(selectedIndex_), raw(selectedCount_),
                                                              raw(st.selected), st.count.data()});
        st.ready.record();
        return st;
    }

    /// HostStaging st: every particle, packed in the particles' order, behind its event.
    HostStaging& stageAll(HostStaging& st)
    {
        prepareStaging(st);
        thrust::transform(Backend::policy(), first(), last(), st.selected.begin(), packer());
        st.count.data()[0] = n_;
        st.ready.record();
        return st;
    }

    ParticleSet removed_, removedInWall_; // removedInLastStep
    SavedIn savedIn_ = SavedIn::copy;
    int savedN_ = 0;
    std::size_t savedBoundary_ = 0;
    std::array<double, 3> savedMax_{0, 0, 0};
    bool hasSaved_ = false;

    typename Backend::AsyncMax errMax_, startErrMax_;

    bool timing_ = false;
    std::array<double, 6> phaseMs_{0, 0, 0, 0, 0, 0};
    typename Backend::Timer timer_;
};

} // namespace pcisph
