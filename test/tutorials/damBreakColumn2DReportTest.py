#!/usr/bin/python3
# The column tutorial's report (tutorials/damBreakColumn2D/validation/report) on synthetic
# runs whose errors are known: Martin & Moyce's own curves give no error, the same curves
# run 0.175 early in T give none once gate-corrected, a run off by a fixed factor gives that
# factor, and the tolerances and bad input set the exit status.
import math
import os
import shutil
import subprocess
import tempfile
import unittest

SOURCE = os.environ.get("PCISPH_SOURCE_DIR") or os.path.normpath(
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
HERE = os.path.join(SOURCE, "tutorials", "damBreakColumn2D", "validation")
REPORT = os.path.join(HERE, "report")
A, H0, G = 0.05715, 0.1143, 9.81
T_SCALE, TAU_SCALE = math.sqrt(2 * G / A), math.sqrt(G / A)


def data(name, x, y):
    rows = [l.strip().split(",") for l in open(os.path.join(HERE, name)) if l.strip() and not l.startswith("#")]
    i, j = rows[0].index(x), rows[0].index(y)
    return [float(r[i]) for r in rows[1:]], [float(r[j]) for r in rows[1:]]


FRONT = data("martin-moyce-1952-front-n2-2.csv", "T", "Z")
HEIGHT = data("martin-moyce-1952-height-n2-2.csv", "tau", "H")


def curve(points, s):
    """Their points joined by straight lines (from (0, 1) at rest), continued at the ends."""
    xs, ys = [0.0] + points[0], [1.0] + points[1]
    if s >= xs[-1]:
        return ys[-1] + (ys[-1] - ys[-2]) / (xs[-1] - xs[-2]) * (s - xs[-1])
    for k in range(1, len(xs)):
        if s <= xs[k]:
            return ys[k - 1] + (ys[k] - ys[k - 1]) * (s - xs[k - 1]) / (xs[k] - xs[k - 1])


class Case:
    def __init__(self, test):
        self.dir = tempfile.mkdtemp(prefix="pcisph-column-report-")
        test.addCleanup(shutil.rmtree, self.dir)

    def write_front(self, lead=0.0, factor=1.0, end=0.6):
        """Rows every 1 ms of their curves, run `lead` early in T, times `factor`."""
        times = [0.001 * (i + 1) for i in range(int(round(end / 0.001)))]
        # The row times are put on their points, so that the linear interpolation of the
        # report meets their values there.
        times += [(T - lead) / T_SCALE for T in FRONT[0] if T > lead]
        times += [(tau - lead / math.sqrt(2)) / TAU_SCALE for tau in HEIGHT[0] if tau > lead / math.sqrt(2)]
        times = sorted(set(round(t, 12) for t in times if 0 < t <= end))
        path = os.path.join(self.dir, "postProcessing", "surgeFront", "0", "front.dat")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write("# Time front columnHeight\n")
            for t in times:
                f.write("%.12g %.12g %.12g\n" % (t, factor * A * curve(FRONT, t * T_SCALE + lead),
                                                 factor * H0 * curve(HEIGHT, t * TAU_SCALE + lead / math.sqrt(2))))

    def run(self, *args):
        r = subprocess.run(["/usr/bin/python3", REPORT, "-case", self.dir] + list(args), capture_output=True,
                           text=True, timeout=60)
        return r.returncode, r.stdout, r.stderr

    def markdown(self):
        with open(os.path.join(self.dir, "validation.md")) as f:
            return f.read()


class KnownRuns(unittest.TestCase):
    def test_their_own_curves_have_no_error_unshifted(self):
        c = Case(self)
        c.write_front()
        rc, _, err = c.run()
        self.assertEqual(rc, 0, err)
        md = c.markdown()
        self.assertIn("| front Z(T), 15 points | 0.0% |", md)
        self.assertIn("| height H(tau), 17 points | 0.0% |", md)
        self.assertIn("Front: tolerance 0.05 on the unshifted mean relative error: passed.", md)
        self.assertIn("gate correction, attributed to the gate's removal in the experiment", md)
        self.assertGreater(os.path.getsize(os.path.join(c.dir, "validation.png")), 10000)

    def test_a_run_0175_early_has_no_error_once_gate_corrected(self):
        c = Case(self)
        c.write_front(lead=0.175)
        rc, _, err = c.run("-frontTolerance", "none", "-heightTolerance", "none")
        self.assertEqual(rc, 0, err)
        md = c.markdown()
        front = [l for l in md.splitlines() if l.startswith("| front Z(T)")][0].split("|")
        height = [l for l in md.splitlines() if l.startswith("| height H(tau)")][0].split("|")
        self.assertGreater(float(front[2].strip(" %")), 3.0)     # ahead of them, unshifted
        self.assertEqual(front[3].strip(), "0.0%")               # on them, gate-corrected
        self.assertEqual(height[3].strip(), "0.0%")
        self.assertIn("Front: no tolerance set.", md)
        self.assertNotIn("passed", md)

    def test_a_run_8_percent_ahead_fails_a_5_percent_tolerance_and_passes_10(self):
        c = Case(self)
        c.write_front(factor=1.08)
        rc, _, _ = c.run("-frontTolerance", "0.05", "-heightTolerance", "none")
        self.assertEqual(rc, 1)
        md = c.markdown()
        self.assertIn("| front Z(T), 15 points | 8.0% |", md)
        self.assertIn("front: mean relative error 8.0% > 5%", md)
        rc, _, err = c.run("-frontTolerance", "0.1", "-heightTolerance", "0.1")
        self.assertEqual(rc, 0, err)


class BadInput(unittest.TestCase):
    def test_no_front_dat_says_what_to_run(self):
        c = Case(self)
        rc, _, err = c.run()
        self.assertEqual(rc, 2)
        self.assertIn("surgeFront function object", err)

    def test_a_run_that_ends_early_says_so(self):
        c = Case(self)
        c.write_front(end=0.3)
        rc, _, err = c.run()
        self.assertEqual(rc, 2)
        self.assertIn("run longer", err)
        self.assertFalse(os.path.exists(os.path.join(c.dir, "validation.md")))

    def test_a_bad_row_names_the_file_and_line(self):
        c = Case(self)
        c.write_front()
        path = os.path.join(c.dir, "postProcessing", "surgeFront", "0", "front.dat")
        with open(path, "a") as f:
            f.write("0.7 x 0.01\n")
        rc, _, err = c.run()
        self.assertEqual(rc, 2)
        self.assertIn("front.dat line", err)
        self.assertIn("expected numbers", err)

    def test_a_bad_tolerance_is_refused(self):
        c = Case(self)
        c.write_front()
        rc, _, err = c.run("-frontTolerance", "-1")
        self.assertEqual(rc, 2)
        self.assertIn("tolerances", err)


if __name__ == "__main__":
    unittest.main(verbosity=2)
