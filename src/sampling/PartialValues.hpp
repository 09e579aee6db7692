// PartialValues: what a function object computes from one rank's particles in a parallel
// run, in the form in which the ranks' values combine into those of all the particles:
// element-wise sums and maxima over the ranks.
#pragma once

#include <functional>
#include <vector>

namespace pcisph {

/// The values of one stage of a function object's row: each sum is over the particles at
/// hand (a rank's own: the ranks' sums add up to the sum over all of them), each maximum
/// over them (a minimum enters as the maximum of its negation). In a serial run they are
/// the values of all the particles already.
struct PartialValues
{
    std::vector<double> sums;
    std::vector<double> maxima;
};

/// Combines every rank's values, element by element, in place: sums added, maxima taken.
/// Collective: every rank calls it, with vectors of the same lengths; rank 0 at least gets
/// the result.
using CombineRanks = std::function<void(PartialValues&)>;

} // namespace pcisph
