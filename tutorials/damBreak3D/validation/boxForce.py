# boxForce: the force of the water on the box, F_x of the forces function object on the
# region obstacle (postProcessing/<name>/<startTime>/force.dat), for the 3D validation report:
# its rows, the peak of the rows and of their 5 ms centred mean, and the figure.
import os
import re

import numpy as np

from gaugeInput import InputProblem, outputs
from gaugeMeasures import PEAK_WINDOW, peak

PATCH = "obstacle"


def read_force_file(path):
    """(patches, times, total, pressure, viscous) of a force.dat: rows
    't (total) (pressure) (viscous)', each vector '(x y z)' in N."""
    patches, rows = None, []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                m = re.match(r"#\s*patches\s*:\s*(.*)$", line)
                if m:
                    patches = m.group(1).split()
                continue
            try:
                values = [float(v) for v in line.replace("(", " ").replace(")", " ").split()]
            except ValueError:
                values = []
            if len(values) != 10:
                raise InputProblem("%s line %d: expected 't (total) (pressure) (viscous)', got '%s'"
                                   % (path, lineno, line))
            if rows and values[0] <= rows[-1][0]:
                raise InputProblem("%s line %d: time %g does not increase" % (path, lineno, values[0]))
            rows.append(values)
    if not rows:
        raise InputProblem("%s: no rows of data" % path)
    data = np.array(rows)
    return patches or [], data[:, 0], data[:, 1:4], data[:, 4:7], data[:, 7:10]


def box_force(case):
    """{"t", "fx", "pressure", "viscous", "files"} of the forces output on the obstacle alone,
    its start-time folders joined (a later folder's rows replace the earlier ones from its
    first time on); None when the case has none."""
    for name, files in outputs(case, "force.dat").items():
        patches, t, total, pressure, viscous = read_force_file(files[0])
        if patches != [PATCH]:
            continue
        for f in files[1:]:
            _, t2, total2, p2, v2 = read_force_file(f)
            keep = t < t2[0]
            t = np.concatenate([t[keep], t2])
            total, pressure, viscous = (np.concatenate([a[keep], b]) for a, b in
                                        ((total, total2), (pressure, p2), (viscous, v2)))
        return {"t": t, "fx": total[:, 0], "pressure": pressure[:, 0], "viscous": viscous[:, 0],
                "files": [os.path.relpath(f, case) for f in files]}
    return None


def largest(v):
    """The index of the value of largest magnitude."""
    return int(np.argmax(np.abs(v)))


def force_section(force):
    """The report's lines on F_x: the largest row and the largest 5 ms centred mean, with
    their times (not judged: the record has no force)."""
    if force is None:
        return ["", "## Force on the box", "",
                "No forces output on the region `%s` (the tutorial's `forces` function object): "
                "not reported." % PATCH]
    t, fx = force["t"], force["fx"]
    i = largest(fx)
    sign = 1.0 if fx[i] >= 0 else -1.0   # the water pushes the box towards -x
    mean_peak, mean_time = peak(t, sign * fx, PEAK_WINDOW, t[-1])
    mean_peak = None if mean_peak is None else sign * mean_peak
    lines = ["", "## Force on the box", "",
             "F_x, the force of the water on the box (`%s`, the region `%s`) along the flow's direction, "
             "t = %.4f..%.3f s: the pressure part and the viscous part of the walls' terms in each step. "
             "Not judged: the record has no force." % ("`, `".join(force["files"]), PATCH, t[0], t[-1]), "",
             "| quantity | value | time (s) |", "|---|---|---|",
             "| F_x peak, the row of largest magnitude (N) | %.1f | %.4f |" % (fx[i], t[i]),
             "| F_x peak, 5 ms centred mean of largest magnitude (N) | %s | %s |" % (
                 "n/a" if mean_peak is None else "%.1f" % mean_peak,
                 "n/a" if mean_time is None else "%.4f" % mean_time),
             "| its viscous part at the largest row (N) | %.2f | %.4f |" % (force["viscous"][i], t[i])]
    return lines


def force_figure(out, name, force):
    """BASE-force.png: F_x over the run with its peak marked; False without matplotlib or force."""
    if force is None:
        return False
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    t, fx = force["t"], force["fx"]
    i = largest(fx)
    fig, ax = plt.subplots(figsize=(11, 3.8))
    ax.plot(t, fx, "-", color="tab:red", lw=0.6, label="F_x, total")
    ax.plot(t, force["pressure"], "-", color="tab:blue", lw=0.4, alpha=0.6, label="F_x, pressure part")
    ax.plot([t[i]], [fx[i]], "ko", ms=4, label="peak %.0f N at %.3f s" % (fx[i], t[i]))
    ax.set_title("Force of the water on the box along x")
    ax.set_xlabel("time from gate release (s)")
    ax.set_ylabel("F_x (N)")
    ax.set_xlim(0, max(6.0, float(t[-1])))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, name + "-force.png"), dpi=100)
    plt.close(fig)
    return True
