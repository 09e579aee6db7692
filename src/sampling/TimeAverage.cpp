// TimeAverage: a running window of steps and their time-weighted mean.
#include "sampling/TimeAverage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pcisph {

TimeAverage::TimeAverage(double window) : window_(window) {}

void TimeAverage::add(double t0, double t1, std::vector<double> values)
{
    if (!(t1 > t0)) return; // no time, no weight
    steps_.push_back(Step{t0, t1, std::move(values)});
    // A later window ends at t1 or after, so it starts after t1 - window.
    while (!steps_.empty() && steps_.front().t1 <= t1 - window_) steps_.pop_front();
}

std::vector<double> TimeAverage::mean(double time) const
{
    const std::size_t n = steps_.empty() ? 0 : steps_.back().values.size();
    std::vector<double> sum(n, 0.0), weight(n, 0.0);
    const double start = time - window_;
    for (const Step& s : steps_) {
        const double w = std::min(s.t1, time) - std::max(s.t0, start);
        if (!(w > 0)) continue;
        for (std::size_t c = 0; c < n && c < s.values.size(); ++c) {
            if (std::isnan(s.values[c])) continue;
            sum[c] += w * s.values[c];
            weight[c] += w;
        }
    }
    for (std::size_t c = 0; c < n; ++c)
        sum[c] = weight[c] > 0 ? sum[c] / weight[c] : std::numeric_limits<double>::quiet_NaN();
    return sum;
}

} // namespace pcisph
