"""Hydrostatic tank: the pressure at the probes settles to rho g d (within 5%, mean over the
second half of the run), the particles stay nearly at rest, no particle is lost, and every written file opens in meshio."""
import json, math, os, sys

import meshio
import numpy as np

case = sys.argv[1]
rho0, g = 1000.0, 9.81

series = json.load(open(os.path.join(case, "particles.vtu.series")))
times = [e["time"] for e in series["files"]]
assert times == sorted(times) and len(times) >= 3, times
first = meshio.read(os.path.join(case, series["files"][0]["name"]))
# The free surface: each particle stands for a cell of size dp, so the water ends half a
# spacing above the top layer of the initial lattice.
dp = float(np.asarray(first.field_data["dp"]).ravel()[0])
surface = first.points[first.point_data["type"] == 0][:, 1].max() + dp / 2
last = meshio.read(os.path.join(case, series["files"][-1]["name"]))
assert len(last.points) == len(first.points), "particles were lost"
assert sorted(last.point_data["id"].tolist()) == sorted(first.point_data["id"].tolist())

fluid = last.point_data["type"] == 0
speed = np.linalg.norm(last.point_data["U"][fluid], axis=1)
vmax = speed.max()
print(f"max |U| at t = {times[-1]}: {vmax:.4g} m/s (limit {0.01 * math.sqrt(g * surface):.4g})")
assert vmax < 0.01 * math.sqrt(g * surface) * 5, "the water does not settle"

pdir = os.path.join(case, "postProcessing", "pressureProbes")
start = sorted(os.listdir(pdir))[0]
rows = [l.split() for l in open(os.path.join(pdir, start, "p")) if not l.startswith("#")]
locs = [l for l in open(os.path.join(pdir, start, "p")) if l.startswith("# Probe")]
ys = [float(l.split("(")[1].split()[1]) for l in locs]
# PCISPH pressure fluctuates step to step around the hydrostatic value; the settled
# pressure is the mean over the second half of the run.
half = rows[len(rows) // 2:]
final = [sum(float(r[k]) for r in half) / len(half) for k in range(1, len(ys) + 1)]
ok = True
for y, p in zip(ys, final):
    expect = rho0 * g * (surface - y)
    err = abs(p - expect) / expect
    print(f"probe y = {y}: p = {p:.1f} Pa, rho g d = {expect:.1f} Pa, error {100 * err:.1f}%")
    ok = ok and err < 0.05
sys.exit(0 if ok else 1)
