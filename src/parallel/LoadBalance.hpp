// LoadBalance: when the subdomains are found again (DecomposeSettings' balance). The ranks
// compare their fluid counts every balanceInterval steps (one reduction of one number a
// rank); when the largest exceeds the mean by more than maxImbalance, the decomposition is
// built again from the fluid's positions (Decomposition::build) and the particles that
// change rank migrate. A rebalance costs about as much as a few steps' halo exchanges:
// 60 reductions a level of cuts and the migration of the particles between the old and
// new bounds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "parallel/Communicator.hpp"
#include "parallel/DecomposeSettings.hpp"

namespace pcisph {

/// max(counts) / mean(counts) - 1: 0 for equal shares (and for no particles at all).
double imbalanceOf(const std::vector<std::int64_t>& counts);

class LoadBalance
{
public:
    explicit LoadBalance(const DecomposeSettings& settings) : settings_(settings) {}

    /// After step `stepIndex` (counted from 1) with `fluidCount` fluid particles on this
    /// rank: whether the decomposition is to be built again. The same answer on every rank.
    bool due(long stepIndex, std::int64_t fluidCount, Communicator& comm);

    /// The counts and imbalance of the last check, and the line the log prints for it.
    const std::vector<std::int64_t>& counts() const { return counts_; }
    double imbalance() const { return imbalance_; }
    std::string logLine() const;

private:
    DecomposeSettings settings_;
    std::vector<std::int64_t> counts_;
    double imbalance_ = 0;
};

} // namespace pcisph
