// TimeAverage: the time-weighted mean of a sampled signal over the last `window` seconds,
// for a probe's `timeAverage` (doc/case-format.md, function objects).
#pragma once

#include <deque>
#include <vector>

namespace pcisph {

class TimeAverage
{
public:
    /// window: the length of the mean, s (> 0).
    explicit TimeAverage(double window);

    double window() const { return window_; }

    /// The values of one step, taken to hold over the step (t0, t1] (s, t0 < t1: the time of
    /// the step before and of this one). A NaN component (a dry probe) is left out of that
    /// component's mean. Steps older than any later window are dropped.
    void add(double t0, double t1, std::vector<double> values);

    /// The mean of each component over (time - window, time], each step weighted by the part
    /// of its interval inside the window; NaN for a component with no weight there (dry in
    /// every step of the window, or no step added).
    std::vector<double> mean(double time) const;

private:
    struct Step
    {
        double t0, t1;              ///< s
        std::vector<double> values; ///< one per component
    };
    double window_;
    std::deque<Step> steps_;
};

} // namespace pcisph
