// Writes small ASCII STL surfaces for the geometry tests.
#pragma once

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/Vec3.hpp"

namespace pcisph::test {

/// Writes the surface of the box [lo, hi] as 12 outward triangles; `dropLast` leaves the
/// last `dropLast` triangles out (an open surface).
inline void writeStlBox(const std::string& file, Vec3 lo, Vec3 hi, int dropLast = 0)
{
    const Vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                       {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    // Faces as quads, counter-clockwise seen from outside.
    const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
    std::vector<std::array<int, 3>> tris;
    for (const auto& q : quads) {
        tris.push_back({q[0], q[1], q[2]});
        tris.push_back({q[0], q[2], q[3]});
    }
    tris.resize(tris.size() - dropLast);
    const std::filesystem::path parent = std::filesystem::path(file).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    std::ofstream os(file);
    os.precision(17);
    os << "solid box\n";
    for (const auto& t : tris) {
        const Vec3 n = cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]);
        const Vec3 u = n / norm(n);
        os << "facet normal " << u.x << ' ' << u.y << ' ' << u.z << "\n outer loop\n";
        for (int k : t) os << "  vertex " << c[k].x << ' ' << c[k].y << ' ' << c[k].z << "\n";
        os << " endloop\nendfacet\n";
    }
    os << "endsolid box\n";
}

/// Writes triangles (outward, counter-clockwise seen from outside) as an ASCII STL.
inline void writeStl(const std::string& file, const std::vector<std::array<Vec3, 3>>& tris)
{
    const std::filesystem::path parent = std::filesystem::path(file).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    std::ofstream os(file);
    os.precision(17);
    os << "solid s\n";
    for (const auto& t : tris) {
        const Vec3 n = cross(t[1] - t[0], t[2] - t[0]);
        const Vec3 u = n / norm(n);
        os << "facet normal " << u.x << ' ' << u.y << ' ' << u.z << "\n outer loop\n";
        for (const Vec3& v : t) os << "  vertex " << v.x << ' ' << v.y << ' ' << v.z << "\n";
        os << " endloop\nendfacet\n";
    }
    os << "endsolid s\n";
}

/// The polygon (x y) (counter-clockwise, star-shaped about its first vertex) extruded over
/// z in [z0, z1], as triangles.
inline std::vector<std::array<Vec3, 3>> extrudedPolygon(const std::vector<std::array<double, 2>>& v, double z0,
                                                        double z1)
{
    std::vector<std::array<Vec3, 3>> t;
    const std::size_t n = v.size();
    auto at = [&](std::size_t i, double z) { return Vec3{v[i % n][0], v[i % n][1], z}; };
    for (std::size_t i = 1; i + 1 < n; ++i) {
        t.push_back({at(0, z1), at(i, z1), at(i + 1, z1)}); // top, normal +z
        t.push_back({at(0, z0), at(i + 1, z0), at(i, z0)}); // bottom, normal -z
    }
    for (std::size_t i = 0; i < n; ++i) {
        t.push_back({at(i, z0), at(i + 1, z0), at(i + 1, z1)});
        t.push_back({at(i, z0), at(i + 1, z1), at(i, z1)});
    }
    return t;
}

} // namespace pcisph::test
