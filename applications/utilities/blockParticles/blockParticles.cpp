// blockParticles: the initial particle set of a case (0/particles.vtu) from the geometry in
// system/blockParticlesDict, the analogue of OpenFOAM's blockMesh + setFields.

#include <iostream>

#include "core/args/ArgList.hpp"
#include "geometry/BlockParticles.hpp"
#include "io/ParticleFile.hpp"

using namespace pcisph;

static const char* const usage =
    R"(Reads system/blockParticlesDict (rho0 from constant/transportProperties, g from constant/g,
hByDp from system/sphSchemes, the solver from system/sphSolution, each optional except g
for hydrostatic regions) and writes 0/particles.vtu and particles.vtu.series.

  dimension 2;                 // 2: the x-y plane, z = 0
  dp        0.01;              // lattice spacing, m
  origin    (0 0 0);           // optional: a lattice node
  domain    { min (-1 -1 -1); max (2 2 2); }   // optional: particles must lie inside
  soundSpeed 20;               // optional, WCSPH hydrostatic density: c0, m/s
  regions
  {
      water { type box; role fluid; min (0 0 0); max (0.5 0.5 0);
              U (0 0 0); initialPressure hydrostatic; }
      tank  { type box; role boundary; min (0 0 0); max (1 1 0);
              faces (xmin xmax ymin); solid outside; layers 4; }
      wedge { type polygon; role boundary; vertices ((0.6 0) (0.7 0) (0.7 0.1)); }
  }

Shapes (type): box (min, max); sphere (centre, radius; a circle in 2D); cylinder
(point1, point2, radius; in 2D a rectangle, or a circle for an axis along z); polygon
(vertices in order; in 3D also axis x|y|z and extent (lo hi): the vertices are the two
other coordinates in axis order, extruded over extent along axis); stl (file, relative to
the case, a closed surface; 3D only). In 2D points may be written (x y).
Roles: fluid (U, initialPressure zero|hydrostatic) or boundary (layers N, default 4;
solid inside|outside, default inside; boxes also faces (xmin xmax ymin ymax zmin zmax),
default all).

Lattice convention:
  - one lattice, nodes at origin + (i j k) dp; a fluid region takes the nodes of its
    closed shape; the nodes on a wall belong to the wall, so a box [0,L] against a wall at
    0 gets L/dp particles per row and mass rho0 N dp^D = rho0 x volume;
  - boundary layers lie in the solid, the first on the surface itself: a box face's planes
    at face, face -+ dp, ...; other shapes: lattice nodes within dp/2 of the surface
    projected onto it, plus the lattice nodes in the solid down to (layers-1) dp deep;
  - a boundary particle closer than dp/2 to one of an earlier boundary region is dropped;
    a fluid node inside a solid or closer than dp to a boundary particle is dropped (a
    wall off the lattice leaves a gap under dp rather than compressed fluid); a node
    inside several fluid regions belongs to the first;
  - initialPressure hydrostatic: p = rho0 |g| depth below the region's top along -g; with
    solver WCSPH, rho = rho0 (1 + p/B)^(1/7), B = rho0 c0^2/7, c0 = soundSpeed or
    10 sqrt(2 |g| H) (H the region's height); otherwise p = 0, rho = rho0. Boundary
    particles: p 0, rho rho0, U 0, type 1;
  - ids 0..N-1: fluid, then boundary; regions in dictionary order; each in lattice order
    (ascending z, then y, then x). The same input gives the same bytes.

Examples:
  blockParticles                      # the case in the current folder
  blockParticles -case tutorials/damBreak2D -dryRun   # summary only, nothing written
)";

int main(int argc, char** argv)
{
    return runApplication("blockParticles", [&]() -> int {
        ArgList args("blockParticles", "particles of a case from the geometry in system/blockParticlesDict", usage);
        args.addBoolOption("dryRun", "print the summary without writing any file");
        args.addOption("dict", "FILE",
                       "the dictionary to read instead of system/blockParticlesDict (relative to the case)");
        if (!args.parse(argc, argv)) return 0;
        args.printBanner(std::cout);

        const BlockSpec spec = readBlockSpec(args.caseDir().string(), args.getOrDefault("dict", ""));
        std::cout << "Reading " << spec.file << "\n\n";
        const BlockResult result = generateParticles(spec);
        printSummary(std::cout, spec, result);

        if (args.found("dryRun")) {
            std::cout << "\n-dryRun: nothing written\n\nEnd\n";
            return 0;
        }
        const auto file = args.caseDir() / "0" / "particles.vtu";
        std::cout << "\nWriting " << file.string() << "\n";
        writeParticles(file, result.particles);
        ParticleSeries series = ParticleSeries::read(args.caseDir());
        series.add("0", 0.0);
        series.write(args.caseDir());
        std::cout << "\nEnd\n";
        return 0;
    });
}
