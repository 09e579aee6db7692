// BlockParticles: geometry to the initial particle set (the blockParticles utility): fluid
// regions filled on one global lattice, boundary regions as static layers in the solid.
//
// Lattice convention
// - One global lattice: nodes at origin + (i, j, k) dp for integers i, j, k (origin default
//   (0 0 0)); in 2D k = 0 and z = 0.
// - A fluid region takes the lattice nodes of its closed shape (with a tolerance of 1e-4 dp),
//   so a box [0, L] takes L/dp + 1 nodes per row; the nodes on a wall's surface belong to
//   the wall, so a box [0, L] against a wall at 0 gets exactly L/dp fluid nodes per row and
//   its mass rho0 N dp^D equals rho0 times its volume. (A free face at L keeps its nodes:
//   each particle stands for the cell of size dp around it, and the wall's first layer
//   owns the half cell next to the surface.)
// - Boundary particles are placed first, region by region. A box boundary puts `layers`
//   planes on each wall face at face, face -+ dp, ... into the solid (outside the box for
//   `solid outside`, inside for `solid inside`), tangentially on the lattice nodes of the
//   box; edges and corners are filled, and lattice nodes within dp/2 of a face plane are
//   left to the face. So the first layer lies on the surface even when the face is not on
//   the lattice. Where the layers of opposite faces meet (more layers than half the box:
//   a solid obstacle) each face keeps its surface layer and the deeper layers give way.
//   Any other shape takes the lattice nodes within dp/2 of its surface,
//   projected onto the surface (the first layer), then thinned so that no two lie closer
//   than dp/2, plus the lattice nodes in the solid whose depth lies in [dp/2,
//   (layers-1) dp] and that are at least dp/2 from every surface particle.
// - A boundary particle closer than dp/2 to one of an earlier boundary region is dropped
//   (where a tank's floor and an obstacle standing on it meet, the floor wins).
// - A fluid node is dropped when it lies inside any solid, closer than dp/2 to a solid's
//   surface (a wall plane, an obstacle's face) or closer than dp to any boundary particle
//   (a node exactly dp away stays: the lattice's spacing, which a wall off the lattice
//   would otherwise shorten to as little as dp/2, compressing the fluid there by up to
//   30% at the start); a node inside several fluid regions belongs to the first of them.
// - Ids run 0..N-1: fluid first, then boundary; within each, regions in dictionary order;
//   within a region, lattice order (ascending z, then y, then x).
// - Every particle records its region (ParticleSet::region, an index into regionNames, the
//   regions in dictionary order).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/Vec3.hpp"
#include "core/particles/ParticleSet.hpp"
#include "geometry/Shape.hpp"

namespace pcisph {

class Dictionary;

/// What a region is for.
enum class RegionRole { fluid, boundary };

/// Which side of a boundary region's surface is solid.
enum class SolidSide {
    inside, ///< an obstacle: the layers go into the shape
    outside ///< a tank: the layers go outside the shape
};

/// One named region of blockParticlesDict.
struct Region
{
    std::string name;
    std::shared_ptr<const Shape> shape;
    RegionRole role = RegionRole::fluid;
    Vec3 U;                   ///< initial velocity, m/s (fluid)
    bool hydrostatic = false; ///< initialPressure hydrostatic (fluid)
    int layers = 4;           ///< boundary layers
    SolidSide solid = SolidSide::inside;
    /// Box wall faces xmin xmax ymin ymax zmin zmax (boundary boxes).
    std::array<bool, 6> faces{true, true, true, true, true, true};
    int line = 0; ///< line of the region in the dictionary, for messages
};

/// Everything blockParticles needs, read from the case or built by a program.
struct BlockSpec
{
    int dimension = 3;
    double dp = 0;                ///< lattice spacing, m
    Vec3 origin;                  ///< a lattice node, m
    double hByDp = 1.15;          ///< smoothing length over dp (system/sphSchemes)
    std::optional<Bounds> domain; ///< particles must lie in it, when given
    std::vector<Region> regions;

    double rho0 = 1000;             ///< rest density, kg/m3
    Vec3 g{0, 0, -9.81};            ///< gravity, m/s2
    bool haveG = false;             ///< whether constant/g was read
    bool wcsph = false;             ///< the solver is WCSPH: hydrostatic density from Tait
    double soundSpeed = 0;          ///< c0, m/s; 0: 10 sqrt(2 |g| H) per region
    std::string file;               ///< the dictionary, for messages
    std::vector<std::string> notes; ///< defaults taken for absent case files (printed)
};

/// Reads <caseDir>/system/blockParticlesDict (or `dictFile`, relative to the case, when not
/// empty), with rho0 from
/// constant/transportProperties, g from constant/g, hByDp from system/sphSchemes and the
/// solver from system/sphSolution (all optional but g for hydrostatic regions). Bad input
/// throws InputError naming the file, line and region.
BlockSpec readBlockSpec(const std::string& caseDir, const std::string& dictFile = "");

/// The optional `domain { min (..); max (..); }` of a blockParticlesDict (for
/// checkParticles); bad values throw InputError naming the file and line.
std::optional<Bounds> readBlockDomain(const std::string& dictFile);

/// Particles and counts of one region.
struct RegionReport
{
    std::string name;
    RegionRole role;
    std::size_t count = 0;
    double volume = 0; ///< the shape's volume (area in 2D), m^D
};

struct BlockResult
{
    ParticleSet particles;
    std::vector<RegionReport> regions;
    std::vector<std::string> warnings;
};

/// Builds the particle set of a spec (convention above). Throws InputError naming the
/// region, the spec's file and the region's line for an empty region or one outside the
/// domain.
BlockResult generateParticles(const BlockSpec& spec);

/// Lattice nodes (self included) within 2h of a node of an infinite lattice: the
/// neighbours of an interior particle (21 in 2D, 57 in 3D for hByDp 1.15).
int expectedNeighbours(int dimension, double hByDp);

/// Memory the solver needs, bytes: about 200 per particle plus the neighbour list of
/// 4 (maxN + 1) per particle with maxN = 1.5 x expectedNeighbours.
double solverMemoryBytes(std::size_t particles, int dimension, double hByDp);

/// The summary blockParticles prints: counts per region and role, bounding box, dp, h,
/// particle mass, expected neighbours, memory and the mass check of every fluid region.
void printSummary(std::ostream& os, const BlockSpec& spec, const BlockResult& result);

} // namespace pcisph
