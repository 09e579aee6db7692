// ParticleStaging<Backend>: copies of particles to the host. The particles are packed on
// the device (SampledParticle) into a staging of their own and copied to host memory
// (pinned on the GPU) in one transfer: one copy of 56 bytes a particle instead of one copy
// an array into pageable memory. Two stagings take turns for the copies completed later
// (downloadLater), so the one a sampling thread still reads is not overwritten; a third
// serves the copies completed at once.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include <thrust/copy.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/iterator/transform_iterator.h>
#include <thrust/transform.h>

#include "core/Box.hpp"
#include "sph/ParticleSolver.hpp"
#include "sph/particles/ParticleArrays.hpp"
#include "sph/particles/SampledParticle.hpp"

namespace pcisph {

template <class Backend> class ParticleStaging
{
    template <class T> using Vec = typename Backend::template Vector<T>;

public:
    explicit ParticleStaging(const ParticleFormat& format) : format_(format) {}

    /// Every particle of `count`, packed by `pack`, at once.
    void downloadAll(const PackSampledParticle& pack, int count, ParticleSet& out)
    {
        stageAll(pack, count, synchronous_).completeInto(out, format_);
    }

    /// The particles inside `boxes` (positions x[0 .. count)), at once.
    void downloadWithin(const std::vector<Box>& boxes, const PackSampledParticle& pack, const Real4* x, int count,
                        ParticleSet& out)
    {
        stageWithin(boxes, pack, x, count, synchronous_).completeInto(out, format_);
    }

    /// The particles inside `boxes`, staged behind the work queued so far without a wait;
    /// the transfer completes on any thread, independently of the solver.
    std::unique_ptr<ParticleTransfer> transferWithin(const std::vector<Box>& boxes, const PackSampledParticle& pack,
                                                     const Real4* x, int count)
    {
        HostStaging& st = stageWithin(boxes, pack, x, count, alternating_[next_]);
        next_ = 1 - next_;
        return std::make_unique<StagedTransfer>(st, format_);
    }

private:
    /// The particles of one copy: selected and packed on the device, then copied to host
    /// memory by whichever thread completes it.
    struct HostStaging
    {
        Vec<SampledParticle> selected;
        typename Backend::template HostArray<SampledParticle> particles;
        typename Backend::template HostArray<int> count{1};
        typename Backend::Event ready; ///< the selection and its count are done

        /// Waits for the selection, copies it beside the solver's kernels, converts it.
        void completeInto(ParticleSet& out, const ParticleFormat& format)
        {
            ready.wait();
            const std::size_t n = std::size_t(count.data()[0]);
            Backend::copyToHostBeside(particles.data(), thrust::raw_pointer_cast(selected.data()), n);
            toParticleSet(particles.data(), n, format, out);
        }
    };

    /// A staging completed by whichever thread takes the transfer. It holds the staging and
    /// the format only: completing it needs nothing of the solver.
    class StagedTransfer final : public ParticleTransfer
    {
    public:
        StagedTransfer(HostStaging& st, const ParticleFormat& format) : staging_(st), format_(format) {}
        void complete(ParticleSet& out) override { staging_.completeInto(out, format_); }

    private:
        HostStaging& staging_;
        ParticleFormat format_;
    };

    /// n, or more where the room must grow: by a quarter at least, as the solver's arrays
    /// grow. A subdomain of a parallel run gains particles step after step, and each growth
    /// of device or pinned host memory waits for the device.
    static std::size_t roomFor(std::size_t n, std::size_t room)
    {
        return n <= room ? room : std::max(n, room + room / 4);
    }

    /// Room in st for `count` particles (selected and particles grow together).
    static void prepare(HostStaging& st, int count)
    {
        const std::size_t room = roomFor(std::size_t(count), st.selected.size());
        if (room == st.selected.size()) return;
        st.selected.resize(room);
        st.particles.reserve(room);
    }

    /// st: every particle, packed in the particles' order, behind its event.
    HostStaging& stageAll(const PackSampledParticle& pack, int count, HostStaging& st)
    {
        prepare(st, count);
        thrust::transform(Backend::policy(), thrust::counting_iterator<int>(0), thrust::counting_iterator<int>(count),
                          st.selected.begin(), pack);
        st.count.data()[0] = count;
        st.ready.record();
        return st;
    }

    /// st: the particles inside the boxes, selected and packed on the device in the
    /// particles' order, behind its event; queued, not waited for. The indices are selected
    /// first and only their particles packed: a select of the packed particles would move
    /// the 56-byte item of every particle.
    HostStaging& stageWithin(const std::vector<Box>& boxes, const PackSampledParticle& pack, const Real4* x, int count,
                             HostStaging& st)
    {
        prepare(st, count);
        selectedIndex_.resize(roomFor(std::size_t(count), selectedIndex_.size()));
        Backend::selectFlagged(thrust::counting_iterator<int>(0), thrust::make_transform_iterator(x, regionOf(boxes)),
                               count, raw(selectedIndex_), raw(selectedCount_));
        Backend::forEachParticleOnOneLane(
            0, count, PackSelected{pack, raw(selectedIndex_), raw(selectedCount_), raw(st.selected), st.count.data()});
        st.ready.record();
        return st;
    }

    /// The boxes (lo, hi) as the device tests them (in 2D every z is inside), copied to the
    /// device when they differ from the last ones (gauges keep theirs from step to step).
    InsideRegion regionOf(const std::vector<Box>& boxes)
    {
        const bool d3 = format_.dimension == 3;
        std::vector<Real4> loHi(2 * boxes.size());
        for (std::size_t b = 0; b < boxes.size(); ++b) {
            const auto& [lo, hi] = boxes[b];
            loHi[b] = makeReal4(float(lo.x), float(lo.y), d3 ? float(lo.z) : -1.f);
            loHi[boxes.size() + b] = makeReal4(float(hi.x), float(hi.y), d3 ? float(hi.z) : 1.f);
        }
        auto same = [](const Real4& a, const Real4& b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
        if (loHi.size() != regionHost_.size() || !std::equal(loHi.begin(), loHi.end(), regionHost_.begin(), same)) {
            regionDevice_.resize(loHi.size());
            thrust::copy(loHi.begin(), loHi.end(), regionDevice_.begin()); // after the queued work reads the old
            regionHost_ = loHi;
        }
        const Real4* lo = raw(regionDevice_);
        return InsideRegion{lo, lo + boxes.size(), int(boxes.size())};
    }

    ParticleFormat format_;
    std::array<HostStaging, 2> alternating_; ///< downloadLater's, used in turn
    int next_ = 0;
    HostStaging synchronous_; ///< download's
    /// The boxes of the last selection: lo then hi, on the host and on the device.
    std::vector<Real4> regionHost_;
    Vec<Real4> regionDevice_;
    /// stageWithin's selection: the indices of the particles inside the boxes, their count.
    Vec<int> selectedIndex_, selectedCount_{1};
};

} // namespace pcisph
