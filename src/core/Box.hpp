// Box: an axis-aligned box of space, m; what samplers ask the solver for and what grids
// bin by. Host only.
#pragma once

#include "core/Vec3.hpp"

namespace pcisph {

/// An axis-aligned box [lo, hi], m; bounds may be infinite.
struct Box
{
    Vec3 lo, hi;

    constexpr bool contains(Vec3 x) const
    {
        return x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y && x.z >= lo.z && x.z <= hi.z;
    }
};

} // namespace pcisph
