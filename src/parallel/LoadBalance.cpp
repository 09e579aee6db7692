// LoadBalance: the imbalance of the fluid counts, checked at the interval.
#include "parallel/LoadBalance.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

namespace pcisph {

double imbalanceOf(const std::vector<std::int64_t>& counts)
{
    if (counts.empty()) return 0;
    const double total = double(std::accumulate(counts.begin(), counts.end(), std::int64_t(0)));
    if (total <= 0) return 0;
    const double mean = total / double(counts.size());
    return double(*std::max_element(counts.begin(), counts.end())) / mean - 1;
}

bool LoadBalance::due(long stepIndex, std::int64_t fluidCount, Communicator& comm)
{
    if (!settings_.balance || stepIndex % settings_.balanceInterval != 0) return false;
    counts_ = comm.allGather(fluidCount);
    imbalance_ = imbalanceOf(counts_);
    return imbalance_ > settings_.maxImbalance;
}

std::string LoadBalance::logLine() const
{
    std::ostringstream os;
    os << "Balance  : fluid per rank";
    for (std::int64_t c : counts_) os << ' ' << c;
    os << ", " << int(100 * imbalance_ + 0.5) << "% above the mean (maxImbalance "
       << int(100 * settings_.maxImbalance + 0.5) << "%): subdomain bounds moved";
    return os.str();
}

} // namespace pcisph
