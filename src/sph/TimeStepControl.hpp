// TimeStepControl: the adaptive time step of pcisphFoam: CFL and force limits from the
// solver, maxDeltaT, and for PCISPH the iteration feedback of Ihmsen et al. (2010): grow dt
// while few iterations are needed, shrink it when the density error did not converge.
#pragma once

#include <algorithm>
#include <cmath>

namespace pcisph {

class TimeStepControl
{
public:
    struct Settings
    {
        bool adjustTimeStep = false; ///< off: the fixed deltaT of controlDict
        double deltaT = 1e-3;        ///< the fixed (or first) step, s
        double maxCo = 0.4;          ///< Courant number on h and the largest speed
        double maxDeltaT = 1e30;     ///< s
        bool iterationFeedback = true; ///< PCISPH only
        int minIterations = 3;
        int maxIterations = 18;
        /// The step never shrinks below deltaT * minDeltaTFraction; a step that does not
        /// converge there stops the run.
        double minDeltaTFraction = 1e-3;
        /// Steps that do not converge shrink the step to deltaT * convergenceFloorFraction
        /// at the least.
        double convergenceFloorFraction = 0.1;
    };

    explicit TimeStepControl(const Settings& s) : s_(s), feedbackDeltaT_(s.deltaT) {}

    /// The step to try next, given the solver's stable step (CFL and force criteria, s).
    double next(double stableDeltaT) const
    {
        if (!s_.adjustTimeStep) return s_.deltaT;
        // feedbackDeltaT_ starts at deltaT: the controlDict's step is the first one tried.
        double dt = std::min({stableDeltaT, s_.maxDeltaT, feedbackDeltaT_});
        return std::max(dt, minDeltaT());
    }

    /// After a step of dt that took `iterations` and converged (or not): adapts the
    /// feedback limit. Returns false when the step must be retried with a smaller dt
    /// (not converged, adaptive, and dt still above the minimum).
    bool accept(double dt, int iterations, bool converged)
    {
        if (!s_.adjustTimeStep || !s_.iterationFeedback) return true;
        if (!converged) {
            // A smaller step helps a density error that grew from a too large step; it does
            // not cure one that comes from the particle arrangement (a pair closer than the
            // lattice spacing): below convergenceFloor() the step is taken unconverged, as
            // the fixed-step PCISPH of the paper does at maxIterations.
            if (dt > convergenceFloor() * (1 + 1e-9)) {
                feedbackDeltaT_ = std::max(0.5 * dt, convergenceFloor());
                return false;
            }
            feedbackDeltaT_ = std::max(feedbackDeltaT_, dt);
            return true;
        }
        // Few iterations: the step can grow; many: shrink before convergence is lost.
        const int low = s_.minIterations + 1;
        const int high = std::max(low + 1, int(0.75 * s_.maxIterations));
        if (iterations <= low) feedbackDeltaT_ = std::max(feedbackDeltaT_, dt) * 1.05;
        else if (iterations >= high) feedbackDeltaT_ = dt * 0.9;
        else feedbackDeltaT_ = std::max(feedbackDeltaT_, dt);
        return true;
    }

    /// A step of dt blew up (NaN or a diverging density error): the next try takes half.
    void reject(double dt) { feedbackDeltaT_ = std::max(0.5 * dt, minDeltaT()); }

    /// Non-convergence shrinks the step down to this (s); only a blow-up goes further.
    double convergenceFloor() const { return s_.deltaT * s_.convergenceFloorFraction; }

    /// Whether dt is already the smallest step allowed.
    bool atMinimum(double dt) const { return dt <= minDeltaT() * (1 + 1e-9); }
    double minDeltaT() const { return s_.deltaT * s_.minDeltaTFraction; }
    const Settings& settings() const { return s_; }

private:
    Settings s_;
    double feedbackDeltaT_;
};

} // namespace pcisph
