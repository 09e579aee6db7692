// SolverInspection: a view into a solver's internals for tests and diagnostics (neighbour
// lists, their width); every backend's solver implements it next to ParticleSolver.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace pcisph {

class SolverInspection
{
public:
    virtual ~SolverInspection() = default;

    /// Rebuilds the neighbour lists from the current positions (with the automatic
    /// regrowth) and returns, for every particle, its id and the ids of its neighbours
    /// (self excluded; boundary particles list fluid neighbours only), in list order.
    virtual std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> neighbourLists() = 0;
    /// max_n, the count slot included.
    virtual int neighbourListWidth() const = 0;
    /// Sets max_n (e.g. too small, to test the regrowth); at least 2.
    virtual void setNeighbourListWidth(int width) = 0;
    /// Whether the last neighbour-list build had to grow the list.
    virtual bool neighbourListGrew() const = 0;
};

} // namespace pcisph
