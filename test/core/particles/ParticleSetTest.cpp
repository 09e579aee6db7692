// ParticleSet: slice copies a range of particles out with the set's field data, and the
// slices of a set appended in order give the set back.
#define BOOST_TEST_MODULE core_ParticleSet
#include <boost/test/unit_test.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "core/particles/ParticleSet.hpp"

using namespace pcisph;

namespace {

/// n particles whose every value tells its index (type alternates; regions optional).
ParticleSet numbered(std::size_t n, bool regions)
{
    ParticleSet ps;
    ps.time = 0.25;
    ps.dp = 0.01;
    ps.h = 0.013;
    ps.dimension = 2;
    for (std::size_t i = 0; i < n; ++i) {
        const double k = double(i);
        ps.push_back(Vec3{k, 10 + k, 0}, Vec3{20 + k, 30 + k, 0}, float(40 + k), float(1000 + k),
                     i % 2 ? ParticleType::boundary : ParticleType::fluid, std::int64_t(100 + i));
    }
    if (regions) {
        ps.regionNames = {"tank", "obstacle"};
        for (std::size_t i = 0; i < n; ++i) ps.region.push_back(std::int32_t(i % 2));
    }
    return ps;
}

} // namespace

BOOST_AUTO_TEST_CASE(a_slice_holds_the_particles_of_its_range)
{
    const ParticleSet ps = numbered(10, false);
    const ParticleSet s = ps.slice(3, 4);
    BOOST_TEST(s.size() == 4u);
    BOOST_TEST(s.time == ps.time);
    BOOST_TEST(s.dp == ps.dp);
    BOOST_TEST(s.h == ps.h);
    BOOST_TEST(s.dimension == 2);
    for (std::size_t i = 0; i < s.size(); ++i) {
        const std::size_t k = i + 3;
        BOOST_TEST(s.x[i] == ps.x[k]);
        BOOST_TEST(s.y[i] == ps.y[k]);
        BOOST_TEST(s.z[i] == ps.z[k]);
        BOOST_TEST(s.ux[i] == ps.ux[k]);
        BOOST_TEST(s.uy[i] == ps.uy[k]);
        BOOST_TEST(s.uz[i] == ps.uz[k]);
        BOOST_TEST(s.p[i] == ps.p[k]);
        BOOST_TEST(s.rho[i] == ps.rho[k]);
        BOOST_TEST(s.type[i] == ps.type[k]);
        BOOST_TEST(s.id[i] == ps.id[k]);
    }
    BOOST_TEST(!s.hasRegions());
    BOOST_TEST(ps.slice(10, 0).empty());
    BOOST_TEST(ps.slice(0, 10).id == ps.id, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(slices_appended_in_order_give_the_set_back_with_its_regions)
{
    const ParticleSet ps = numbered(9, true);
    ParticleSet back;
    for (std::size_t first : {0u, 2u, 7u}) back.append(ps.slice(first, first == 0 ? 2 : first == 2 ? 5 : 2));
    BOOST_TEST(back.size() == ps.size());
    BOOST_TEST(back.id == ps.id, boost::test_tools::per_element());
    BOOST_TEST(back.x == ps.x, boost::test_tools::per_element());
    BOOST_TEST(back.rho == ps.rho, boost::test_tools::per_element());
    BOOST_TEST(back.hasRegions());
    BOOST_TEST(back.region == ps.region, boost::test_tools::per_element());
    BOOST_TEST(back.regionNames == ps.regionNames, boost::test_tools::per_element());
    BOOST_TEST(back.time == ps.time);
}
