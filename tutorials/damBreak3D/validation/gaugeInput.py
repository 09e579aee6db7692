# gaugeInput: the inputs of the 3D validation report: the MARIN record (a CSV) and the
# case's probes and interfaceHeight outputs, with their gauges found by location.
import math
import os
import re

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
RECORD_NAME = os.path.join("validation", "spheric-test2-marin-record-part.csv")
RECORD_COLUMNS = ("t", "P1", "P2", "P3", "P4", "H2", "H4")

# Gauges and sensors of shared/validation/spheric-test2-geometry.csv, m.
HEIGHT_GAUGES = {"H2": (0.992, 0.5), "H4": (2.638, 0.5)}
PRESSURE_SENSORS = {"P1": (0.8245, 0.471, 0.021), "P2": (0.8245, 0.471, 0.061),
                    "P3": (0.8245, 0.471, 0.101), "P4": (0.8245, 0.471, 0.141)}
POSITION_TOLERANCE = 1e-3  # m: a header location this close to a gauge is that gauge


class InputProblem(Exception):
    """Bad or missing input, with the file and line where there is one."""


def project_root():
    return os.environ.get("PCISPH_PROJECT_DIR") or os.path.normpath(os.path.join(HERE, "..", "..", ".."))


def default_record():
    return os.path.normpath(os.path.join(project_root(), "..", "shared", RECORD_NAME))


def read_record(path):
    """Columns t, P1-P4, H2, H4 of the record as arrays; '#' lines are comments."""
    names, rows = None, []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            cells = [c.strip() for c in line.split(",")]
            if names is None:
                missing = [c for c in RECORD_COLUMNS if c not in cells]
                if missing or cells[0] != "t":
                    raise InputProblem("%s line %d: expected the header '%s', got '%s'"
                                       % (path, lineno, ",".join(RECORD_COLUMNS), line))
                names = cells
                continue
            if len(cells) != len(names):
                raise InputProblem("%s line %d: %d values for the %d columns of the header"
                                   % (path, lineno, len(cells), len(names)))
            try:
                values = [float(c) for c in cells]
            except ValueError:
                raise InputProblem("%s line %d: expected %d numbers, got '%s'" % (path, lineno, len(names), line))
            if not all(math.isfinite(v) for v in values):
                raise InputProblem("%s line %d: expected finite numbers, got '%s'" % (path, lineno, line))
            if rows and values[0] <= rows[-1][0]:
                raise InputProblem("%s line %d: time %g does not increase (previous %g)"
                                   % (path, lineno, values[0], rows[-1][0]))
            rows.append(values)
    if names is None or len(rows) < 2:
        raise InputProblem("%s: expected the header '%s' and rows of data" % (path, ",".join(RECORD_COLUMNS)))
    data = np.array(rows)
    return {c: data[:, names.index(c)] for c in RECORD_COLUMNS}


def read_function_file(path):
    """(header locations, times, values) of a probes or height.dat file of pcisphFoam."""
    points, rows = [], []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                m = re.match(r"#\s*(Probe|Location)\s+\d+\s*\(([^)]*)\)", line)
                if m:
                    try:
                        points.append(tuple(float(v) for v in m.group(2).split()))
                    except ValueError:
                        raise InputProblem("%s line %d: expected '(x y z)', got '%s'" % (path, lineno, line))
                continue
            try:
                values = [float(v) for v in line.split()]
            except ValueError:
                raise InputProblem("%s line %d: expected numbers (nan for a dry point), got '%s'"
                                   % (path, lineno, line))
            if rows and len(values) != len(rows[0]):
                raise InputProblem("%s line %d: %d values, the rows above have %d"
                                   % (path, lineno, len(values), len(rows[0])))
            if rows and values[0] <= rows[-1][0]:
                raise InputProblem("%s line %d: time %g does not increase" % (path, lineno, values[0]))
            rows.append(values)
    if not rows:
        raise InputProblem("%s: no rows of data" % path)
    data = np.array(rows)
    return points, data[:, 0], data[:, 1:]


def outputs(case, file_name):
    """{function object name: [files of its start-time folders, in time order]}."""
    pp = os.path.join(case, "postProcessing")
    found = {}
    if os.path.isdir(pp):
        for name in sorted(os.listdir(pp)):
            folders = []
            if not os.path.isdir(os.path.join(pp, name)):
                continue
            for start in os.listdir(os.path.join(pp, name)):
                p = os.path.join(pp, name, start, file_name)
                try:
                    if os.path.isfile(p):
                        folders.append((float(start), p))
                except ValueError:
                    continue
            if folders:
                found[name] = [p for _, p in sorted(folders)]
    return found


def join_restarts(files):
    """The rows of the start-time folders' files; a later file's rows replace the earlier
    ones from its first time on."""
    points, times, values = read_function_file(files[0])
    for f in files[1:]:
        p2, t2, v2 = read_function_file(f)
        if p2 != points or v2.shape[1] != values.shape[1]:
            raise InputProblem("%s: other locations or columns than %s, the restart's earlier folder"
                               % (f, files[0]))
        keep = times < t2[0]
        times, values = np.concatenate([times[keep], t2]), np.concatenate([values[keep], v2])
    return points, times, values


def matching(points, position):
    for i, p in enumerate(points):
        if len(p) >= len(position) and all(abs(a - b) <= POSITION_TOLERANCE for a, b in zip(p, position)):
            return i
    return None


def time_average_of(path):
    """The window of a probes file written with timeAverage (its first header line says
    "# Time average: the mean over the last T s ..."), s; None for raw rows."""
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            m = re.match(r"#\s*Time average: the mean over the last\s+(\S+)\s+s", line)
            if m:
                try:
                    return float(m.group(1))
                except ValueError:
                    raise InputProblem("%s: expected a window in seconds in '%s'" % (path, line.strip()))
    return None


def series(case, file_name, wanted, kind, column_of, averaged=False, required=True):
    """From the one output whose header holds every wanted location, raw rows or (averaged)
    rows of a probes object with timeAverage: {gauge: (times, values with nan as 0)},
    {gauge: values as written}, its files relative to the case and its window (None for raw
    rows). None where none is there and it is not required."""
    candidates = []
    for name, files in outputs(case, file_name).items():
        window = time_average_of(files[0])
        if (window is not None) != averaged:
            continue
        points, times, values = join_restarts(files)
        index = {g: matching(points, pos) for g, pos in wanted.items()}
        if all(i is not None for i in index.values()):
            candidates.append((name, files, times, values, index, window))
    if not candidates:
        if not required:
            return None
        raise InputProblem("case %s: no postProcessing/<name>/<time>/%s of a %s function object with %s "
                           "(run pcisphFoam with the tutorial's system/controlDict)"
                           % (case, file_name, kind, ", ".join("%s at (%s)" % (g, " ".join("%g" % c for c in p))
                                                              for g, p in wanted.items())))
    if len(candidates) > 1:
        raise InputProblem("case %s: several %s outputs hold the gauges (%s)"
                           % (case, kind, ", ".join(c[0] for c in candidates)))
    name, files, times, values, index, window = candidates[0]
    out = {g: (times, np.nan_to_num(values[:, column_of(i)], nan=0.0)) for g, i in index.items()}
    raw = {g: values[:, column_of(i)] for g, i in index.items()}
    return out, raw, [os.path.relpath(f, case) for f in files], window


def case_spacing(case):
    """The top-level dp of system/blockParticlesDict, or None."""
    try:
        with open(os.path.join(case, "system", "blockParticlesDict")) as f:
            text = f.read()
    except OSError:
        return None
    text = re.sub(r"/\*.*?\*/", lambda m: " " + "\n" * m.group(0).count("\n"), text, flags=re.S)  # keeps lines
    text = re.sub(r"//[^\n]*", " ", text)
    depth = 0
    for token in re.finditer(r"[{}]|\bdp\s+([-+0-9.eE]+)\s*;", text):
        if token.group(0) == "{":
            depth += 1
        elif token.group(0) == "}":
            depth -= 1
        elif depth == 0:
            try:
                return float(token.group(1))
            except ValueError:
                raise InputProblem("%s line %d: dp is not a number: '%s' (or give -dp)"
                                   % (os.path.join(case, "system", "blockParticlesDict"),
                                      text.count("\n", 0, token.start()) + 1, token.group(1)))
    return None
