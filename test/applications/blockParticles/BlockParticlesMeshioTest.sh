#!/bin/sh
# meshio opens the particles blockParticles writes for every tutorial, with its arrays and
# one vertex per particle: BlockParticlesMeshioTest.sh BLOCKPARTICLES TUTORIALS WORKDIR
set -e
app=$1 tutorials=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
for t in damBreak2D damBreak3D hydrostaticTank2D; do
    mkdir -p "$work/$t"
    cp -r "$tutorials/$t/system" "$tutorials/$t/constant" "$work/$t/"
    "$app" -case "$work/$t" > "$work/$t/log.blockParticles" 2>&1 || { cat "$work/$t/log.blockParticles"; exit 1; }
    /usr/bin/python3 - "$work/$t/0/particles.vtu" <<'PY'
import sys
import meshio
import numpy as np
m = meshio.read(sys.argv[1])
n = len(m.points)
assert n > 1000, n
for name in ("U", "p", "rho", "type", "id"):
    assert name in m.point_data, name
    assert len(m.point_data[name]) == n, name
assert np.array_equal(m.point_data["id"].ravel(), np.arange(n)), "ids are not 0..N-1"
assert sum(len(c.data) for c in m.cells if c.type == "vertex") == n
types = m.point_data["type"].ravel()
first_boundary = int(np.argmax(types == 1))
assert (types[:first_boundary] == 0).all() and (types[first_boundary:] == 1).all(), "fluid first"
print(sys.argv[1], n, "particles,", first_boundary, "fluid")
PY
done
rm -rf "$work"
