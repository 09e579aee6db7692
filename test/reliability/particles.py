"""Particle files and case checks for the reliability tests (meshio through /usr/bin/python3).

    particles.py check CASE [--final TIME]      every time directory complete, series consistent
    particles.py compare A.vtu B.vtu [--tol M]  same ids, positions equal within M metres
Also imported by the tests' own scripts: read(), write(), check_case(), compare().
"""
import json
import os
import re
import sys

import numpy as np

if not hasattr(np, "string_"):  # Debian's meshio 5.0 reads it at import; NumPy 2 removed it
    np.string_ = np.bytes_
import meshio  # noqa: E402

TIME_NAME = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def read(path):
    """The particles of a .vtu as a dict of numpy arrays: x (N x 3), U, p, rho, type, id."""
    m = meshio.read(path)
    n = len(m.points)
    vertices = sum(len(c.data) for c in m.cells if c.type == "vertex")
    if vertices != n:
        raise ValueError(f"{path}: {vertices} vertex cells for {n} points")
    out = {"x": np.asarray(m.points, dtype=np.float64)}
    for name in ("U", "p", "rho", "type", "id"):
        if name not in m.point_data:
            raise ValueError(f"{path}: no point array {name}")
        a = np.asarray(m.point_data[name])
        if len(a) != n:
            raise ValueError(f"{path}: array {name} has {len(a)} values for {n} points")
        out[name] = a.reshape(n, 3) if name == "U" else a.ravel()
    return out


def write(path, particles, time=0.0, dp=0.02, h=0.023, dimension=2):
    """Writes a particle file pcisphFoam reads (meshio's binary VTU, plus the field data
    meshio does not write)."""
    n = len(particles["x"])
    mesh = meshio.Mesh(
        np.asarray(particles["x"], dtype=np.float32),
        [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
        point_data={
            "U": np.asarray(particles["U"], dtype=np.float32).reshape(n, 3),
            "p": np.asarray(particles["p"], dtype=np.float32),
            "rho": np.asarray(particles["rho"], dtype=np.float32),
            "type": np.asarray(particles["type"], dtype=np.int32),
            "id": np.asarray(particles["id"], dtype=np.int64),
        },
    )
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    meshio.write(path, mesh, file_format="vtu", binary=True, compression="zlib")
    field = "<FieldData>\n"
    for name, kind, value in (("TimeValue", "Float64", repr(float(time))), ("dp", "Float64", repr(float(dp))),
                              ("h", "Float64", repr(float(h))), ("dimension", "Int32", str(int(dimension)))):
        field += f'<DataArray type="{kind}" Name="{name}" NumberOfTuples="1" format="ascii">{value}</DataArray>\n'
    field += "</FieldData>\n"
    with open(path) as f:
        text = f.read()
    text = text.replace("<UnstructuredGrid>\n", "<UnstructuredGrid>\n" + field, 1)
    with open(path, "w") as f:
        f.write(text)


def time_dirs(case):
    """Numeric directory names of a case, oldest first."""
    names = [d for d in os.listdir(case) if TIME_NAME.match(d) and os.path.isdir(os.path.join(case, d))]
    return sorted(names, key=float)


def check_case(case):
    """Asserts what a killed run may leave: every time directory holds a complete, readable
    particles.vtu (and nothing half-written), the series lists only such files, oldest first,
    no temporary names, and the newest listed time is the newest directory. Returns
    (time names, series names, hidden leftovers)."""
    problems = []
    times = time_dirs(case)
    for t in times:
        f = os.path.join(case, t, "particles.vtu")
        if not os.path.isfile(f):
            problems.append(f"time directory {t} has no particles.vtu: {sorted(os.listdir(os.path.join(case, t)))}")
            continue
        try:
            p = read(f)
            if len(p["id"]) == 0:
                problems.append(f"{f}: no particles")
        except Exception as e:  # noqa: BLE001 - any failure to read is the finding
            problems.append(f"{f} does not open with meshio: {e}")
    series_file = os.path.join(case, "particles.vtu.series")
    listed = []
    if os.path.exists(series_file):
        with open(series_file) as f:
            series = json.load(f)
        listed = [e["name"] for e in series["files"]]
        stamps = [e["time"] for e in series["files"]]
        if stamps != sorted(stamps):
            problems.append(f"series not oldest first: {stamps}")
        for name in listed:
            if "tmp" in name or name.startswith(".") or "/." in name:
                problems.append(f"series lists a temporary name {name}")
            f = os.path.join(case, name)
            if not os.path.isfile(f):
                problems.append(f"series lists {name}, which does not exist")
                continue
            try:
                read(f)
            except Exception as e:  # noqa: BLE001
                problems.append(f"series lists {name}, which does not open with meshio: {e}")
        if times and listed and listed[-1] != times[-1] + "/particles.vtu":
            # Only the very newest time may be missing from the series (killed between the
            # rename of its folder and the series update); the restart lists it again.
            if len(times) < 2 or listed[-1] != times[-2] + "/particles.vtu":
                problems.append(f"series ends at {listed[-1]}, the newest time directories are {times[-2:]}")
    else:
        problems.append("no particles.vtu.series")
    hidden = sorted(d for d in os.listdir(case) if d.startswith("."))
    if problems:
        raise AssertionError(f"case {case}:\n  " + "\n  ".join(problems))
    return times, listed, hidden


def compare(a_path, b_path, tol=0.0):
    """Same particle ids; positions and velocities equal within tol (m, m/s) by id. Returns
    the largest position difference."""
    a, b = read(a_path), read(b_path)
    ia, ib = np.argsort(a["id"]), np.argsort(b["id"])
    if not np.array_equal(a["id"][ia], b["id"][ib]):
        only_a = np.setdiff1d(a["id"], b["id"])[:10]
        only_b = np.setdiff1d(b["id"], a["id"])[:10]
        raise AssertionError(f"particle ids differ: only in {a_path}: {only_a}, only in {b_path}: {only_b}")
    dx = np.abs(a["x"][ia] - b["x"][ib]).max()
    du = np.abs(a["U"][ia] - b["U"][ib]).max()
    if not (dx <= tol and du <= tol * 1e3):
        raise AssertionError(f"{a_path} and {b_path}: positions differ by up to {dx} m, velocities by {du} m/s "
                             f"(tolerance {tol} m)")
    return dx


def main(argv):
    if len(argv) >= 2 and argv[0] == "check":
        times, listed, hidden = check_case(argv[1])
        if "--final" in argv:
            final = argv[argv.index("--final") + 1]
            assert times and times[-1] == final, f"newest time {times[-1:]} is not {final}"
            assert hidden == [], f"hidden leftovers in the finished case: {hidden}"
        print(f"ok: {len(times)} time directories, {len(listed)} listed, newest {times[-1] if times else None}")
        return 0
    if len(argv) >= 3 and argv[0] == "compare":
        tol = float(argv[argv.index("--tol") + 1]) if "--tol" in argv else 0.0
        dx = compare(argv[1], argv[2], tol)
        print(f"ok: same particles, positions within {dx:.3g} m")
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
