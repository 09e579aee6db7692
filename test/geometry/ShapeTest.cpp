// Shapes: signed distances, closest points, bounds and volumes against hand-computed
// values; the STL cube against the analytic box; open STL surfaces rejected.
#define BOOST_TEST_MODULE geometry_Shape
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <random>

#include "StlTestUtil.hpp"
#include "geometry/Shape.hpp"

using namespace pcisph;

namespace {
constexpr double pi = 3.14159265358979323846;
void checkClose(Vec3 a, Vec3 b, double tol = 1e-12)
{
    BOOST_TEST(norm(a - b) < tol, "got " << a << ", expected " << b);
}
} // namespace

BOOST_AUTO_TEST_CASE(boxDistanceAndClosestPoint)
{
    const BoxShape box({0, 0, 0}, {2, 1, 1}, 3);
    BOOST_TEST(box.signedDistance({1, 0.5, 0.5}) == -0.5, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(box.signedDistance({3, 0.5, 0.5}) == 1.0, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(box.signedDistance({3, 2, 0.5}) == std::sqrt(2.0), boost::test_tools::tolerance(1e-12));
    checkClose(box.closestPoint({1.9, 0.5, 0.5}), {2, 0.5, 0.5});
    checkClose(box.closestPoint({3, 2, 0.5}), {2, 1, 0.5});
    BOOST_TEST(box.volume() == 2.0, boost::test_tools::tolerance(1e-12));
    // 2D ignores z.
    const BoxShape rect({0, 0, 0}, {2, 1, 0}, 2);
    BOOST_TEST(rect.signedDistance({1, 0.25, 7}) == -0.25, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(rect.volume() == 2.0, boost::test_tools::tolerance(1e-12));
    BOOST_CHECK_THROW(BoxShape({0, 0, 0}, {1, 0, 1}, 3), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(sphereAndCircle)
{
    const SphereShape s({1, 1, 1}, 0.5, 3);
    BOOST_TEST(s.signedDistance({1, 1, 2}) == 0.5, boost::test_tools::tolerance(1e-12));
    checkClose(s.closestPoint({1, 1, 3}), {1, 1, 1.5});
    BOOST_TEST(s.volume() == 4.0 / 3.0 * pi * 0.125, boost::test_tools::tolerance(1e-12));
    const SphereShape c({1, 1, 0}, 0.5, 2);
    BOOST_TEST(c.volume() == pi * 0.25, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(c.signedDistance({1, 1.25, 3}) == -0.25, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(cylinder)
{
    const CylinderShape c({0, 0, 0}, {0, 0, 2}, 0.5, 3);
    BOOST_TEST(c.signedDistance({0, 0, 1}) == -0.5, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(c.signedDistance({0.2, 0, 1.9}) == -0.1, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(c.signedDistance({1.5, 0, 3}) == std::sqrt(2.0), boost::test_tools::tolerance(1e-12));
    checkClose(c.closestPoint({0.2, 0, 1.9}), {0.2, 0, 2});
    checkClose(c.closestPoint({1, 0, 1}), {0.5, 0, 1});
    BOOST_TEST(c.volume() == pi * 0.25 * 2, boost::test_tools::tolerance(1e-12));
    const Bounds b = c.bounds();
    checkClose(b.min, {-0.5, -0.5, 0});
    checkClose(b.max, {0.5, 0.5, 2});
    // 2D: axis in the plane gives a rectangle, axis along z a circle.
    const CylinderShape r({0, 0, 0}, {2, 0, 0}, 0.5, 2);
    BOOST_TEST(r.volume() == 2.0, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(r.signedDistance({1, 0.4, 0}) == -0.1, boost::test_tools::tolerance(1e-12));
    const CylinderShape z({1, 1, -1}, {1, 1, 1}, 0.5, 2);
    BOOST_TEST(z.volume() == pi * 0.25, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(polygonTriangle)
{
    // The paper's obstacle: legs of 5 m, the 45-degree face toward -x.
    const PolygonShape t({{50, 0}, {55, 0}, {55, 5}}, 2);
    BOOST_TEST(t.area() == 12.5, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(t.signedDistance({54, 1, 0}) == -1.0, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(t.signedDistance({50, 1, 0}) == std::sqrt(0.5), boost::test_tools::tolerance(1e-12));
    checkClose(t.closestPoint({50, 1, 0}), {50.5, 0.5, 0});
    // Clockwise vertices give the same shape.
    const PolygonShape cw({{55, 5}, {55, 0}, {50, 0}}, 2);
    BOOST_TEST(cw.signedDistance({54, 1, 0}) == -1.0, boost::test_tools::tolerance(1e-12));
    // Extruded along y from 0 to 2: vertices are (x z).
    const PolygonShape w({{0, 0}, {1, 0}, {1, 1}}, 3, 1, 0, 2);
    BOOST_TEST(w.volume() == 1.0, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(w.signedDistance({0.9, 1, 0.5}) == -0.1, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(w.signedDistance({0.9, 1.95, 0.5}) == -0.05, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(w.signedDistance({0.9, 3, 0.5}) == 1.0, boost::test_tools::tolerance(1e-12));
    checkClose(w.closestPoint({0.9, 1.95, 0.5}), {0.9, 2, 0.5});
    BOOST_CHECK_THROW(PolygonShape({{0, 0}, {1, 1}, {2, 2}}, 2), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(stlCubeMatchesBox)
{
    const auto file = std::filesystem::temp_directory_path() / "pcisph_shape_cube.stl";
    test::writeStlBox(file.string(), {0.2, 0.1, 0}, {1.2, 0.6, 0.5});
    const StlShape stl(file.string());
    const BoxShape box({0.2, 0.1, 0}, {1.2, 0.6, 0.5}, 3);
    BOOST_TEST(stl.volume() == box.volume(), boost::test_tools::tolerance(1e-6));
    checkClose(stl.bounds().min, box.bounds().min, 1e-7);
    checkClose(stl.bounds().max, box.bounds().max, 1e-7);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.5, 1.7);
    for (int i = 0; i < 300; ++i) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        BOOST_TEST(stl.signedDistance(p) == box.signedDistance(p), boost::test_tools::tolerance(1e-5));
        BOOST_TEST(norm(stl.closestPoint(p) - box.closestPoint(p)) < 1e-6);
    }
    std::filesystem::remove(file);
}

BOOST_AUTO_TEST_CASE(nonConvexStlMatchesExtrudedPolygon)
{
    // An L-shaped prism: concave edges and vertices, where a normal-based sign can fail.
    const std::vector<std::array<double, 2>> l{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    const auto file = std::filesystem::temp_directory_path() / "pcisph_shape_l.stl";
    test::writeStl(file.string(), test::extrudedPolygon(l, 0, 1));
    const StlShape stl(file.string());
    std::vector<PolygonShape::Point2> v;
    for (const auto& p : l) v.push_back({p[0], p[1]});
    const PolygonShape prism(v, 3, 2, 0, 1);
    BOOST_TEST(stl.volume() == 3.0, boost::test_tools::tolerance(1e-9));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.5, 2.5), w(-0.5, 1.5);
    int wrongSign = 0;
    for (int i = 0; i < 3000; ++i) {
        const Vec3 p{u(rng), u(rng), w(rng)};
        const double a = stl.signedDistance(p), b = prism.signedDistance(p);
        BOOST_TEST(std::abs(a) == std::abs(b), boost::test_tools::tolerance(1e-6));
        wrongSign += (a < 0) != (b < 0);
    }
    // Near the concave edge x = y = 1 and the concave corner points.
    for (double d : {0.01, 0.1, 0.3})
        for (double z : {0.0, 0.5, 1.0, 1.2, -0.2}) {
            const Vec3 in{1 - d, 1 - d, z}, out{1 + d, 1 + d, z};
            wrongSign += (stl.signedDistance(in) < 0) != (prism.signedDistance(in) < 0);
            wrongSign += (stl.signedDistance(out) < 0) != (prism.signedDistance(out) < 0);
        }
    BOOST_TEST(wrongSign == 0);
    std::filesystem::remove(file);
}

BOOST_AUTO_TEST_CASE(openStlRejected)
{
    const auto file = std::filesystem::temp_directory_path() / "pcisph_shape_open.stl";
    test::writeStlBox(file.string(), {0, 0, 0}, {1, 1, 1}, 2);
    try {
        StlShape stl(file.string());
        BOOST_FAIL("an open surface was accepted");
    } catch (const std::invalid_argument& e) {
        const std::string m = e.what();
        BOOST_TEST(m.find("not closed") != std::string::npos, m);
        BOOST_TEST(m.find(file.string()) != std::string::npos, m);
    }
    std::filesystem::remove(file);
    BOOST_CHECK_THROW(StlShape("/nonexistent/surface.stl"), std::invalid_argument);
}
