"""SPHERIC Test 2 (3D dam break), the first endTime seconds: usage checkDamBreak3D.py CASE ENDTIME

1. Mass: the water's mass at the end (fluid particles x particle mass) equals its mass at the
   start less the particles that the solver's log says left the domain or were removed inside
   walls; nothing else may appear or vanish.
2. The reservoir gauge H4 (x = 2.638 m, 0.646 m behind the gate at x = 1.992 m) falls.
   Released at rest, a column of depth h0 = 0.55 m empties through a rarefaction wave that runs
   back into the reservoir at c0 = sqrt(g h0) = 2.32 m/s: it reaches H4 at t = 0.646 / c0 =
   0.28 s, and by the ideal dam break (Ritter) the depth there is (2 c0 - x/t)^2 / (9 g) with
   x = -0.646 m: 0.444 m at t = 0.4 s, a fall of 0.106 m. The run lasts 0.4 s so that the
   fall is more than twice the particle spacing at the tutorial's coarse dp (0.04 m), and the
   check asks for a fall of at least minFall = 0.05 m: H4 falls by more than a particle
   spacing, which the gauge resolves, with room for the coarse lattice (the simulated column
   starts to slump at its corner before the wave arrives, so its fall leads Ritter's).
"""
import json
import math
import os
import re
import sys

import meshio

case, endTime = sys.argv[1], float(sys.argv[2])
g, h0 = 9.81, 0.55
gateX, h4X = 1.992, 2.638
minFall = 0.05  # m
failures = []


def check(ok, message):
    print(("ok   - " if ok else "FAIL - ") + message)
    if not ok:
        failures.append(message)


# ---- 1. mass --------------------------------------------------------------------------------
log = open(os.path.join(case, "log.pcisphFoam")).read()
mass = re.search(r"particle mass ([0-9.eE+-]+) kg", log)
startFluid = re.search(r"Particles: (\d+) fluid", log)
if not mass or not startFluid:
    sys.exit("FAIL - log.pcisphFoam has no 'particle mass ... kg' or 'Particles: N fluid' line")
m = float(mass.group(1))
leftDomain = sum(int(k) for k in re.findall(r", (\d+) left the domain", log))
inWalls = sum(int(k) for k in re.findall(r", (\d+) removed from inside walls", log))

series = json.load(open(os.path.join(case, "particles.vtu.series")))["files"]
first, last = series[0], series[-1]
check(abs(last["time"] - endTime) < 1e-9, f"the last particle file is at t = {endTime} (found {last['time']})")


def fluidCount(entry):
    return int((meshio.read(os.path.join(case, entry["name"])).point_data["type"] == 0).sum())


n0, n1 = fluidCount(first), fluidCount(last)
check(n0 == int(startFluid.group(1)),
      f"{first['name']} holds the {startFluid.group(1)} fluid particles the log starts with (found {n0})")
m0, m1, mLost = n0 * m, n1 * m, (leftDomain + inWalls) * m
print(f"water: {m0:.3f} kg at t = {first['time']}, {m1:.3f} kg at t = {last['time']}; "
      f"{leftDomain} particles left the domain, {inWalls} removed inside walls ({mLost:.3f} kg)")
check(n1 + leftDomain + inWalls == n0,
      f"mass conserved: {m1:.3f} kg + {mLost:.3f} kg removed = {m1 + mLost:.3f} kg, start {m0:.3f} kg")

# ---- 2. H4 falls ----------------------------------------------------------------------------
heights = os.path.join(case, "postProcessing", "waterHeights", "0", "height.dat")
rows = [list(map(float, l.split())) for l in open(heights) if l.strip() and not l.startswith("#")]
locations = [l for l in open(heights) if l.startswith("# Location")]
column = next((i for i, l in enumerate(locations) if abs(float(l.split("(")[1].split()[0]) - h4X) < 1e-6), None)
if column is None or not rows:
    sys.exit(f"FAIL - {heights} has no rows or no location at x = {h4X}")
hB = 1 + 2 * column  # columns: time, then hB and hL of each location
t0, hStart = rows[0][0], rows[0][hB]
t1, hEnd = rows[-1][0], rows[-1][hB]
c0 = math.sqrt(g * h0)
ritter = (2 * c0 + (h4X - gateX) / t1) ** 2 / (9 * g) if t1 * c0 > h4X - gateX else h0
print(f"H4: {hStart:.4f} m at t = {t0:.4g} s, {hEnd:.4f} m at t = {t1:.4g} s "
      f"(ideal dam break: {h0} m falling to {ritter:.4f} m)")
check(t1 >= endTime - 0.01, f"height.dat reaches t = {endTime} s (last row at {t1:.4g} s)")
check(abs(hStart - h0) < 2 * 0.04, f"H4 starts near the column's depth {h0} m (within 2 dp): {hStart:.4f} m")
check(hStart - hEnd >= minFall,
      f"H4 falls by at least {minFall} m by t = {t1:.4g} s: {hStart - hEnd:.4f} m")

sys.exit(1 if failures else 0)
