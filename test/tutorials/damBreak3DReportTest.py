#!/usr/bin/python3
# The 3D validation report (tutorials/damBreak3D/validation/report): the MARIN record file
# as it parses, and the report on a synthetic case and record whose onsets, means, peak and
# medians are known, judged at dp 0.01, 0.02 and another dp; bad and missing records.
import importlib.machinery
import importlib.util
import os
import shutil
import subprocess
import tempfile
import unittest

SOURCE = os.environ.get("PCISPH_SOURCE_DIR") or os.path.normpath(
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
REPORT = os.path.join(SOURCE, "tutorials", "damBreak3D", "validation", "report")
RECORD_NAME = "spheric-test2-marin-record-part.csv"


def load_report_module():
    loader = importlib.machinery.SourceFileLoader("damBreak3DReport", REPORT)
    spec = importlib.util.spec_from_loader(loader.name, loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def real_record():
    for path in (os.environ.get("PCISPH_MARIN_RECORD"),
                 os.path.join(SOURCE, "..", "shared", "validation", RECORD_NAME)):
        if path and os.path.isfile(path):
            return path
    return None


# ---- the synthetic record and case ---------------------------------------------------
# Record every 5 ms, ours every 10 ms: plateaus wide enough that the windows the test
# reads lie inside them, so each mean is the plateau's value.

def record_row(t):
    p1 = 0.0 if t < 0.4025 else 10000.0 if t < 0.4175 else 2000.0   # peak 10 kPa at 0.410 s
    h2 = 0.0 if t < 0.3525 else 0.21 if t < 1.1975 else 0.25         # onset 0.355 s
    return [t, p1, 1000.0, 1000.0, 100.0, h2, 0.30]


def ours_pressures(t, p3_after_restart=1200.0):
    if t < 0.435:
        p1 = float("nan")                                              # dry until 0.43 s
    else:
        p1 = 12000.0 if t < 0.465 else 2000.0                          # peak 12 kPa at 0.450 s
    p3 = p3_after_restart if t >= 3.0 else 1200.0
    return [p1, 1500.0, p3, float("nan")] + [float("nan")] * 4        # P4 always dry


def ours_heights(t):
    h2 = 0.0 if t < 0.355 else 0.20                                   # onset 0.360 s
    return [0.0, 0.005, h2, h2 + 0.005, 0.0, 0.005, 0.32, 0.325]


HEIGHT_HEADER = ("# Interface height above the boundary (hB) and above the location (hL), m\n"
                 "# Direction (0 0 1)\n# Location 0 (0.496 0.5 0)\n# Location 1 (0.992 0.5 0)\n"
                 "# Location 2 (1.488 0.5 0)\n# Location 3 (2.638 0.5 0)\n"
                 "# Time hB0 hL0 hB1 hL1 hB2 hL2 hB3 hL3\n")
PROBES = ["(0.8245 0.471 0.021)", "(0.8245 0.471 0.061)", "(0.8245 0.471 0.101)", "(0.8245 0.471 0.141)",
          "(0.8035 0.471 0.161)", "(0.7635 0.471 0.161)", "(0.7235 0.471 0.161)", "(0.6835 0.471 0.161)"]
PROBE_HEADER = "".join("# Probe %d %s\n" % (i, p) for i, p in enumerate(PROBES)) + \
    "#        Probe" + "".join("%15d" % i for i in range(8)) + "\n#         Time\n"


def write_record(path, bad_line=None, bad_header=False):
    with open(path, "w") as f:
        f.write("# synthetic record\n# time from gate release\n")
        f.write("t,P1,P2,P3,P4,H2\n" if bad_header else "t,P1,P2,P3,P4,H2,H4\n")
        for i in range(1241):                                         # 0 .. 6.2 s
            f.write(",".join("%.10g" % v for v in record_row(0.005 * i)) + "\n")
    if bad_line is not None:
        with open(path) as f:
            lines = f.readlines()
        lines[bad_line - 1] = "0.05,12.5,abc,3,4,0.1,0.3\n"
        with open(path, "w") as f:
            f.writelines(lines)


def write_rows(path, header, times, values):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(header)
        for t in times:
            f.write("%14.10g" % t + "".join(" %14.8g" % v for v in values(t)) + "\n")


FORCE_HEADER = ("# Force\n# CofR                : (0.744 0.4965 0)\n# patches             : obstacle\n#\n"
                "# Time        \t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)"
                "\t(viscous_x viscous_y viscous_z)\n")


def ours_force(t):
    """F_x on the box (N): -100, the impact -1500 at 0.44 and 0.46 s and -2000 at 0.45 s."""
    if abs(t - 0.45) < 1e-9:
        return -2000.0
    return -1500.0 if abs(t - 0.44) < 1e-9 or abs(t - 0.46) < 1e-9 else -100.0


def write_force(path, times):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(FORCE_HEADER)
        for t in times:
            fx = ours_force(t)
            f.write("%14.10g\t(%g 0 3)\t(%g 0 3)\t(0.25 0 0)\n" % (t, fx, fx - 0.25))


def write_case(case, end=6.0, dp_line="dp          0.01;", force=True):
    """Our run every 10 ms from 0.01 s, its pressures restarted at 3 s (the first folder's
    P3 after 3 s is wrong, to be replaced by the restart's)."""
    n = int(round(end / 0.01))
    times = [0.01 * (i + 1) for i in range(n)]
    write_rows(os.path.join(case, "postProcessing", "waterHeights", "0", "height.dat"), HEIGHT_HEADER,
               times, ours_heights)
    p = os.path.join(case, "postProcessing", "pressureSensors")
    if end > 3.0:
        write_rows(os.path.join(p, "0", "p"), PROBE_HEADER, [t for t in times if t < 4.0],
                   lambda t: ours_pressures(t, p3_after_restart=99999.0))
        write_rows(os.path.join(p, "3", "p"), PROBE_HEADER, [t for t in times if t >= 3.0 - 1e-9], ours_pressures)
    else:
        write_rows(os.path.join(p, "0", "p"), PROBE_HEADER, times, ours_pressures)
    if force:
        write_force(os.path.join(case, "postProcessing", "forces", "0", "force.dat"), times)
    os.makedirs(os.path.join(case, "system"), exist_ok=True)
    with open(os.path.join(case, "system", "blockParticlesDict"), "w") as f:
        f.write("FoamFile\n{\n    object blockParticlesDict;\n}\n// dp 0.3;\n/* dp 0.2; */\n"
                "regions\n{\n    water\n    {\n        dp 0.5;\n    }\n}\n%s // the spacing\n" % dp_line)


class Report:
    def __init__(self, test):
        self.dir = tempfile.mkdtemp(prefix="pcisph-report3D-")
        test.addCleanup(shutil.rmtree, self.dir)
        self.case = os.path.join(self.dir, "case")
        self.record = os.path.join(self.dir, RECORD_NAME)

    def run(self, *args, env=None, figures=False):
        """The report's exit status, stdout and stderr; figures only where asked, they are slow."""
        e = dict(os.environ, **(env or {}))
        r = subprocess.run(["/usr/bin/python3", REPORT, "-case", self.case] + list(args) +
                           ([] if figures else ["-figures", "no"]),
                           capture_output=True, text=True, env=e, timeout=60)
        return r.returncode, r.stdout, r.stderr

    def markdown(self):
        with open(os.path.join(self.case, "validation", "validation.md")) as f:
            return f.read()


class RecordFile(unittest.TestCase):
    def test_the_marin_record_parses_in_time_order(self):
        path = real_record()
        if path is None:
            self.skipTest("the MARIN record is not there (../shared/validation of the project's root)")
        record = load_report_module().read_record(path)
        self.assertEqual(sorted(record), sorted(["t", "P1", "P2", "P3", "P4", "H2", "H4"]))
        t = record["t"]
        self.assertEqual(len(t), 7395)
        self.assertTrue((t[1:] > t[:-1]).all())
        self.assertLess(t[0], 0.001)
        self.assertAlmostEqual(t[-1], 7.394, places=3)
        for c in record:
            self.assertEqual(len(record[c]), 7395)
        self.assertAlmostEqual(record["H4"][0], 0.5467, places=4)   # the reservoir at rest


class KnownCase(unittest.TestCase):
    def setUp(self):
        self.r = Report(self)
        write_record(self.r.record)
        write_case(self.r.case)

    def test_onsets_peak_means_and_medians_at_dp_001(self):
        rc, out, err = self.r.run("-record", self.r.record)
        self.assertEqual(rc, 0, err)
        md = self.r.markdown()
        self.assertIn("dp = 0.01 m (system/blockParticlesDict)", md)
        self.assertIn("| H2 above 1 cm | 0.360 | 0.355 | +5 | within 10 ms | met |", md)
        self.assertIn("| P1 above 500 Pa | 0.440 | 0.405 | +35 | within 10 ms | **not met** |", md)
        self.assertIn("| P1 5 ms-mean peak (kPa) | 12.00 | 10.00 | +20.0 % | within 15.0 % | **not met** |", md)
        self.assertIn("| time of the peak (s) | 0.450 | 0.410 | +40 ms | within 10 ms | **not met** |", md)
        self.assertIn("| H2 | 36 | 18 of 36 |", md)
        self.assertIn("| H4 | 36 | 36 of 36 |", md)
        self.assertIn("| 1.00 | 20.00 | 21.00 | -1.00 | -4.8 | met |", md)
        self.assertIn("| 1.50 | 20.00 | 25.00 | -5.00 | -20.0 | **not met** |", md)
        self.assertIn("| 0.25 | 0.00 | 0.00 | +0.00 | n/a | met |", md)
        self.assertIn("| 1.00 | 32.00 | 30.00 | +2.00 | +6.7 | met |", md)
        self.assertIn("| P1 | 2000 | 2000 | +0 | +0.0 | within 25.0 % or 300 Pa | met |", md)
        self.assertIn("| P2 | 1500 | 1000 | +500 | +50.0 | within 25.0 % or 300 Pa | **not met** |", md)
        self.assertIn("| P3 | 1200 | 1000 | +200 | +20.0 | within 25.0 % or 300 Pa | met |", md)  # the restart's
        self.assertIn("| P4 | 0 | 100 | -100 | -100.0 | within 25.0 % or 300 Pa | met |", md)   # dry: 0 Pa
        self.assertIn("Rows meeting their targets: 5 of 10.", md)
        self.assertIn("Medians over 2-6 s", md)
        self.assertNotIn("shorter", md)
        self.assertNotIn("png", md)   # -figures no
        self.assertIn("| H2 above 1 cm |", out)

    def test_the_force_on_the_box_has_its_peak_and_time(self):
        rc, _, err = self.r.run("-record", self.r.record)
        self.assertEqual(rc, 0, err)
        md = self.r.markdown()
        self.assertIn("## Force on the box", md)
        self.assertIn("`postProcessing/forces/0/force.dat`", md)
        self.assertIn("| F_x peak, the row of largest magnitude (N) | -2000.0 | 0.4500 |", md)
        self.assertIn("| F_x peak, 5 ms centred mean of largest magnitude (N) | -1937.5 | 0.4500 |", md)
        self.assertIn("| its viscous part at the largest row (N) | 0.25 | 0.4500 |", md)
        self.assertIn("Rows meeting their targets: 5 of 10.", md)   # not judged

    def test_a_case_without_the_forces_says_so(self):
        shutil.rmtree(os.path.join(self.r.case, "postProcessing", "forces"))
        rc, _, err = self.r.run("-record", self.r.record)
        self.assertEqual(rc, 0, err)
        self.assertIn("No forces output on the region `obstacle`", self.r.markdown())

    def test_a_malformed_force_row_names_the_file_and_line(self):
        path = os.path.join(self.r.case, "postProcessing", "forces", "0", "force.dat")
        with open(path, "a") as f:
            f.write("7.0\t(1 2)\n")
        rc, _, err = self.r.run("-record", self.r.record)
        self.assertEqual(rc, 2)
        self.assertIn("force.dat line 606", err)

    def test_dp_002_widens_the_bounds_and_another_dp_sets_none(self):
        rc, _, err = self.r.run("-record", self.r.record, "-dp", "0.02")
        self.assertEqual(rc, 0, err)
        md = self.r.markdown()
        self.assertIn("dp = 0.02 m (option -dp)", md)
        self.assertIn("| P1 above 500 Pa | 0.440 | 0.405 | +35 | within 15 ms | **not met** |", md)
        self.assertIn("| P1 5 ms-mean peak (kPa) | 12.00 | 10.00 | +20.0 % | within 22.5 % | met |", md)
        self.assertIn("| P2 | 1500 | 1000 | +500 | +50.0 | within 37.5 % or 450 Pa | **not met** |", md)
        self.assertIn("| 1.50 | 20.00 | 25.00 | -5.00 | -20.0 | **not met** |", md)

        rc, _, err = self.r.run("-record", self.r.record, "-dp", "0.04")
        self.assertEqual(rc, 0, err)
        md = self.r.markdown()
        self.assertIn("| H2 above 1 cm | 0.360 | 0.355 | +5 | no tolerance set | no tolerance set |", md)
        self.assertIn("no tolerance is set", md)
        self.assertNotIn("met |", md.replace("not met", ""))
        self.assertNotIn("e+", md)

    def test_the_output_folder_and_name_can_be_chosen_and_the_figures_are_linked(self):
        out = os.path.join(self.r.dir, "doc")
        rc, _, err = self.r.run("-record", self.r.record, "-o", out, "-name", "dp0.01-report", figures=True)
        self.assertEqual(rc, 0, err)
        with open(os.path.join(out, "dp0.01-report.md")) as f:
            md = f.read()
        for png in ("dp0.01-report-heights.png", "dp0.01-report-pressures.png", "dp0.01-report-force.png"):
            self.assertIn("](%s)" % png, md)
            self.assertGreater(os.path.getsize(os.path.join(out, png)), 10000)
        self.assertFalse(os.path.exists(os.path.join(self.r.case, "validation")))


class FilteredProbe(unittest.TestCase):
    def test_p1_filtered_in_the_run_is_shown_beside_the_raw(self):
        r = Report(self)
        write_record(r.record)
        write_case(r.case)
        # A second probes object of P1-P4 with timeAverage 0.005: its header's first line
        # says so; its P1 peaks at 11 kPa at 0.46 s.
        header = ("# Time average: the mean over the last 0.005 s of steps, each weighted by its time step; "
                  "p of a dry step 0\n" + "".join("# Probe %d %s\n" % (i, p) for i, p in enumerate(PROBES[:4])) +
                  "#        Probe" + "".join("%15d" % i for i in range(4)) + "\n#         Time\n")
        times = [0.01 * (i + 1) for i in range(600)]
        write_rows(os.path.join(r.case, "postProcessing", "pressureFiltered", "0", "p"), header, times,
                   lambda t: [11000.0 if 0.455 < t < 0.465 else 2000.0, 1500.0, 1200.0, 0.0])
        rc, _, err = r.run("-record", r.record, figures=True)
        self.assertEqual(rc, 0, err)
        md = r.markdown()
        # the raw probes still give the judged rows
        self.assertIn("| P1 5 ms-mean peak (kPa) | 12.00 | 10.00 | +20.0 % | within 15.0 % | **not met** |", md)
        self.assertIn("`postProcessing/pressureFiltered/0/p` (a probes object with `timeAverage 0.005`", md)
        self.assertIn("| P1 peak of the run's `timeAverage 0.005` probe (kPa) | 11.00 | 10.00 | +10.0 % | "
                      "for information |", md)
        self.assertIn("| its time (s) | 0.460 | 0.4", md)
        self.assertGreater(os.path.getsize(os.path.join(r.case, "validation", "validation-pressures.png")), 10000)


class ShortRun(unittest.TestCase):
    def test_a_run_shorter_than_the_comparison_is_compared_where_it_covers(self):
        r = Report(self)
        write_record(r.record)
        write_case(r.case, end=1.0)
        rc, _, err = r.run("-record", r.record)
        self.assertEqual(rc, 0, err)
        md = r.markdown()
        self.assertIn("The run is shorter than the comparison", md)
        self.assertIn("| H2 | 15 | 14 of 15 |", md)   # windows centred 0.25 .. 0.95 s
        self.assertIn("not compared, our run ends at 1.000 s", md)
        self.assertIn("| time of the peak (s) | 0.450 | 0.410 | +40 ms | within 10 ms | **not met** |", md)

    def test_a_run_that_ends_before_the_impact_is_not_judged_on_it(self):
        r = Report(self)
        write_record(r.record)
        write_case(r.case, end=0.3)
        rc, _, err = r.run("-record", r.record)
        self.assertEqual(rc, 0, err)
        md = r.markdown()
        self.assertIn("| H2 above 1 cm | not by 0.300 | not by 0.300 | n/a | within 10 ms | "
                      "not judged: the record's onset (0.355 s) is after the run's end |", md)
        self.assertIn("not judged: the run ends at 0.300 s, before the record's peak (0.410 s)", md)
        self.assertIn("| H2 | 1 | 1 of 1 |", md)   # the window centred at 0.25 s
        self.assertIn("Rows meeting their targets: 2 of 2; 8 not judged.", md)


class BadAndMissingRecords(unittest.TestCase):
    def setUp(self):
        self.r = Report(self)
        write_case(self.r.case)

    def test_a_malformed_row_names_the_file_and_line(self):
        write_record(self.r.record, bad_line=20)
        rc, _, err = self.r.run("-record", self.r.record)
        self.assertNotEqual(rc, 0)
        self.assertIn("%s line 20: expected 7 numbers" % self.r.record, err)
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertFalse(os.path.exists(os.path.join(self.r.case, "validation")))

    def test_a_bad_header_names_the_file_and_line(self):
        write_record(self.r.record, bad_header=True)
        rc, _, err = self.r.run("-record", self.r.record)
        self.assertNotEqual(rc, 0)
        self.assertIn("%s line 3: expected the header 't,P1,P2,P3,P4,H2,H4'" % self.r.record, err)

    def test_a_malformed_output_file_names_the_file_and_line(self):
        write_record(self.r.record)
        p = os.path.join(self.r.case, "postProcessing", "waterHeights", "0", "height.dat")
        with open(p, "a") as f:
            f.write("6.5 0 0.005 x\n")
        rc, _, err = self.r.run("-record", self.r.record)
        self.assertNotEqual(rc, 0)
        self.assertIn("height.dat line 608: expected numbers", err)

    def test_a_restart_with_other_columns_names_its_file(self):
        write_record(self.r.record)
        restart = os.path.join(self.r.case, "postProcessing", "pressureSensors", "3", "p")
        write_rows(restart, PROBE_HEADER.replace("# Probe 7 (0.6835 0.471 0.161)\n", ""), [3.0, 3.01],
                   lambda t: ours_pressures(t)[:7])
        rc, _, err = self.r.run("-record", self.r.record)
        self.assertNotEqual(rc, 0)
        self.assertIn("%s: other locations or columns" % restart, err)

    def test_a_missing_record_is_said_and_nothing_is_written(self):
        missing = os.path.join(self.r.dir, "nowhere", RECORD_NAME)
        rc, out, err = self.r.run("-record", missing)
        self.assertEqual(rc, 0, err)
        self.assertIn("no experimental record at %s" % missing, out)
        self.assertFalse(os.path.exists(os.path.join(self.r.case, "validation")))

    def test_the_default_record_is_beside_the_project_root(self):
        root = os.path.join(self.r.dir, "project")
        os.makedirs(root)
        rc, out, _ = self.r.run(env={"PCISPH_PROJECT_DIR": root})
        self.assertEqual(rc, 0)
        expected = os.path.join(self.r.dir, "shared", "validation", RECORD_NAME)
        self.assertIn("no experimental record at %s" % expected, out)
        os.makedirs(os.path.dirname(expected))
        write_record(expected)
        rc, _, err = self.r.run(env={"PCISPH_PROJECT_DIR": root})
        self.assertEqual(rc, 0, err)
        self.assertIn("| H2 above 1 cm | 0.360 | 0.355 |", self.r.markdown())


if __name__ == "__main__":
    unittest.main(verbosity=2)
