// PhaseTimer<Backend>: runs the phases of a step, times them when timing is on (the
// backend's Timer: CUDA events on the GPU, std::chrono on the CPU), and reports a failure
// of the backend inside a phase as DeviceError naming the phase.
#pragma once

#include <array>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/error/RunErrors.hpp"
#include "sph/StepPhase.hpp"

namespace pcisph {

template <class Backend> class PhaseTimer
{
public:
    /// particleCount: the solver's particle count, named by an out-of-memory error.
    explicit PhaseTimer(const int& particleCount) : particleCount_(particleCount) {}

    void setEnabled(bool on) { enabled_ = on; }

    /// Runs f as `phase`; Backend::checkPhase after it names a failed launch (or, with the
    /// backend's own check switched on, a fault) by the phase. Errors leave as DeviceError.
    template <class F> void run(Phase phase, F&& f)
    {
        const char* name = phaseName(phase);
        try {
            if (enabled_) timer_.start();
            f();
            Backend::checkPhase(name);
            if (enabled_) ms_[std::size_t(phase)] += timer_.stopMs();
        } catch (const DeviceError&) {
            throw;
        } catch (const std::bad_alloc&) {
            throw DeviceError(name, "out of memory with " + std::to_string(particleCount_) + " particles");
        } catch (const std::runtime_error& e) {
            throw DeviceError(name, e.what());
        }
    }

    /// Milliseconds per phase since the last reset, in step order.
    std::vector<std::pair<std::string, double>> times() const
    {
        std::vector<std::pair<std::string, double>> t;
        for (std::size_t i = 0; i < phaseCount; ++i) t.emplace_back(phaseName(Phase(i)), ms_[i]);
        return t;
    }
    void reset() { ms_.fill(0); }

private:
    const int& particleCount_;
    bool enabled_ = false;
    std::array<double, phaseCount> ms_{};
    typename Backend::Timer timer_;
};

} // namespace pcisph
