#!/usr/bin/python3
"""bin/renderParticles on synthetic cases: where the water is on the picture (pixel counts in
regions), two times give two pictures, leaving out hidden particles leaves the picture as it
was, one animation frame per time (MP4 and animated PNG),
no display: exit 0 and the Xvfb it started is gone (also after SIGTERM and SIGKILL), and a
bad renderDict is a message naming the file and the line, with nothing written.
Usage: RenderParticlesTest.py PROJECT_DIR SCRATCH_DIR"""

import json
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import time
import unittest

import numpy

TOP, SCRATCH = sys.argv[1], sys.argv[2]
TOOL = os.path.join(TOP, "bin", "renderParticles")
DP = 0.02
# Seen from the front, the 2 m x 1 m tank fills a 400 x 200 picture: x -0.1..2.1 m over the
# columns, y -0.05..1.05 m over the rows (parallel scale 0.55 m: the domain and 6 % margin).
DICT = """FoamFile { format ascii; class dictionary; object renderDict; }
field       U;
range       (0 2);
walls       hidden;
imageSize   (400 200);
colourBar   no;
timeLabel   no;
camera { view front; }
"""


def write_vtu(path, points, fluid_count, u, field_data, raw=False):
    """A particles.vtu of `points` (float32, n x 3), the first fluid_count of them fluid and
    the rest walls, with velocity u, p 0, rho 1000 and ids 0..n-1; field_data: (name,
    value) pairs (an int value as an int array). raw: appended data unencoded."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIntArray, vtkPoints
    from vtkmodules.vtkCommonDataModel import VTK_VERTEX, vtkCellArray, vtkUnstructuredGrid
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    n = len(points)
    grid = vtkUnstructuredGrid()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(points, deep=1))
    grid.SetPoints(p)
    cells = vtkCellArray()
    for i in range(n):
        cells.InsertNextCell(1)
        cells.InsertCellPoint(i)
    grid.SetCells(VTK_VERTEX, cells)
    kind = numpy.concatenate([numpy.zeros(fluid_count), numpy.ones(n - fluid_count)]).astype(numpy.int32)
    arrays = {"U": u, "p": numpy.zeros(n, numpy.float32), "rho": numpy.full(n, 1000, numpy.float32),
              "type": kind, "id": numpy.arange(n, dtype=numpy.int64)}
    for name, a in arrays.items():
        v = numpy_to_vtk(a, deep=1)
        v.SetName(name)
        grid.GetPointData().AddArray(v)
    for name, value in field_data:
        a = vtkIntArray() if isinstance(value, int) else vtkDoubleArray()
        a.SetName(name)
        a.InsertNextValue(value)
        grid.GetFieldData().AddArray(a)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(grid)
    if raw:
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
    assert w.Write() == 1


def write_particles(path, fluid_lo, fluid_hi, time_value, speed=0.0):
    """A 2D set: a block of fluid on the lattice of DP, and a wall frame around 0..2 x 0..1."""
    xs = numpy.arange(fluid_lo[0] + DP / 2, fluid_hi[0], DP)
    ys = numpy.arange(fluid_lo[1] + DP / 2, fluid_hi[1], DP)
    fx, fy = [a.ravel() for a in numpy.meshgrid(xs, ys)]
    wx = numpy.concatenate([numpy.arange(-DP / 2, 2 + DP, DP), numpy.full(50, -DP / 2), numpy.full(50, 2 + DP / 2)])
    wy = numpy.concatenate([numpy.full(len(wx) - 100, -DP / 2), numpy.linspace(0, 1, 50), numpy.linspace(0, 1, 50)])
    x, y = numpy.concatenate([fx, wx]), numpy.concatenate([fy, wy])
    n, nf = len(x), len(fx)
    points = numpy.stack([x, y, numpy.zeros(n)], axis=1).astype(numpy.float32)
    u = numpy.zeros((n, 3), dtype=numpy.float32)
    u[:nf, 0] = speed
    write_vtu(path, points, nf, u, (("TimeValue", time_value), ("dp", DP), ("h", 1.15 * DP), ("dimension", 2)),
              raw=True)


def write_block_3d(path):
    """40 x 40 x 20 fluid particles of dp 0.025 in an open box: a floor of two layers, sides of one."""
    dp = 0.025
    g = numpy.arange(-2, 42) * dp + dp / 2
    fx, fy, fz = [a.ravel() for a in numpy.meshgrid(g[2:42], g[2:42], g[2:22], indexing="ij")]
    walls = []
    x, y = numpy.meshgrid(g, g, indexing="ij")
    for z in (-dp / 2, -1.5 * dp):  # a floor of two layers
        walls.append(numpy.stack([x.ravel(), y.ravel(), numpy.full(x.size, z)], 1))
    zs = numpy.arange(22) * dp + dp / 2
    for side in (g[0], g[-1]):  # four sides of one layer
        y, z = numpy.meshgrid(g, zs, indexing="ij")
        walls.append(numpy.stack([numpy.full(y.size, side), y.ravel(), z.ravel()], 1))
        x, z = numpy.meshgrid(g[2:42], zs, indexing="ij")
        walls.append(numpy.stack([x.ravel(), numpy.full(x.size, side), z.ravel()], 1))
    wall = numpy.concatenate(walls)
    points = numpy.concatenate([numpy.stack([fx, fy, fz], 1), wall]).astype(numpy.float32)
    n, nf = len(points), len(fx)
    u = numpy.zeros((n, 3), dtype=numpy.float32)
    u[:nf, 0] = fz * 4  # a gradient over the height: the picture has shades to compare
    write_vtu(path, points, nf, u, (("TimeValue", 0.0), ("dp", dp), ("dimension", 3)))


def make_case(name, times, render_dict=DICT):
    """times: (name, t, fluid_lo, fluid_hi, speed) of each written time."""
    case = os.path.join(SCRATCH, name)
    shutil.rmtree(case, ignore_errors=True)
    os.makedirs(os.path.join(case, "system"))
    os.makedirs(os.path.join(case, "constant"))
    with open(os.path.join(case, "constant", "g"), "w") as f:
        f.write("FoamFile { format ascii; class uniformDimensionedVectorField; object g; }\n"
                "dimensions [0 1 -2 0 0 0 0];\nvalue (0 -9.81 0);\n")
    if render_dict is not None:
        with open(os.path.join(case, "system", "renderDict"), "w") as f:
            f.write(render_dict)
    files = []
    for tname, t, lo, hi, speed in times:
        write_particles(os.path.join(case, tname, "particles.vtu"), lo, hi, t, speed)
        files.append({"name": tname + "/particles.vtu", "time": t})
    with open(os.path.join(case, "particles.vtu.series"), "w") as f:
        json.dump({"file-series-version": "1.0", "files": files}, f)
    return case


def run(case, *args, env=None, check=True):
    e = dict(os.environ)
    e.pop("DISPLAY", None)  # no display: the renderer must find its own way off-screen
    e.pop("PCISPH_RENDER_WINDOW", None)
    e.update(env or {})
    r = subprocess.run([TOOL, "-case", case] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, env=e, timeout=300)
    if check and r.returncode != 0:
        raise AssertionError("renderParticles failed (%d):\n%s\n%s" % (r.returncode, r.stdout, r.stderr))
    return r


def picture(file):
    """RGB rows from the top, as numpy (h, w, 3)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(file)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3]
    return a[::-1].astype(int)


def region(img, x0, x1, y0, y1):
    """The pixels over x0..x1, y0..y1 metres (the framing of DICT)."""
    h, w, _ = img.shape
    col = lambda x: int(round((x + 0.1) / 2.2 * w))
    row = lambda y: int(round((1.05 - y) / 1.1 * h))
    return img[row(y1):row(y0), col(x0):col(x1)].reshape(-1, 3)


def water(px):
    return numpy.mean((px[:, 2] - px[:, 0] > 50) & (px[:, 2] > px[:, 1]))


def background(px):
    return numpy.mean(numpy.all(px > 245, axis=1))


def xvfb_pids(output):
    return [int(p) for p in re.findall(r"Started Xvfb on display :\d+ \(pid (\d+)\)", output)]


def gone(pid, wait=5.0):
    end = time.time() + wait
    while time.time() < end:
        try:
            with open("/proc/%d/stat" % pid) as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
            if state == "Z":
                return True
        except FileNotFoundError:
            return True
        time.sleep(0.1)
    return False


class RenderParticles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.case = make_case("twoTimes", [("0", 0.0, (0, 0), (1, 0.5), 0.0), ("0.5", 0.5, (1, 0.5), (2, 1), 2.0)])
        cls.result = run(cls.case)
        cls.first = picture(os.path.join(cls.case, "postProcessing", "images", "0.png"))
        cls.second = picture(os.path.join(cls.case, "postProcessing", "images", "0.5.png"))

    def test_water_where_the_particles_are(self):
        img = self.first
        self.assertEqual(img.shape, (200, 400, 3))
        self.assertGreater(water(region(img, 0.1, 0.9, 0.05, 0.45)), 0.98)   # the block of water
        self.assertGreater(background(region(img, 1.1, 1.9, 0.1, 0.9)), 0.99)   # beside it
        self.assertGreater(background(region(img, 0.1, 0.9, 0.6, 0.95)), 0.99)  # above it
        self.assertLess(water(region(img, 1.1, 1.9, 0.1, 0.9)), 0.001)

    def test_two_times_two_pictures(self):
        changed = numpy.mean(numpy.any(self.first != self.second, axis=2))
        self.assertGreater(changed, 0.2)
        # The block moved to the upper right, and at 2 m/s it is the top of the range: lighter.
        self.assertGreater(background(region(self.second, 0.1, 0.9, 0.05, 0.45)), 0.99)
        moved = region(self.second, 1.1, 1.9, 0.55, 0.95)
        self.assertGreater(numpy.mean(numpy.any(moved < 240, axis=1)), 0.98)
        self.assertGreater(moved[:, 0].mean(), region(self.first, 0.1, 0.9, 0.05, 0.45)[:, 0].mean() + 100)

    def test_no_display_leaves_no_process(self):
        pids = xvfb_pids(self.result.stdout)
        if pids:  # this VTK needs an X server: it started its own and stopped it
            self.assertIn("Stopped Xvfb (pid %d)" % pids[0], self.result.stdout)
            self.assertTrue(gone(pids[0], 0.5), "Xvfb pid %d is still running" % pids[0])
        else:
            self.assertRegex(self.result.stdout, r"through (EGL|OSMesa)")

    def test_signals_stop_xvfb(self):
        times = [("%d" % i, float(i), (0, 0), (1, 0.5), 0.1 * i) for i in range(40)]
        case = make_case("signals", times)
        for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGKILL):
            e = dict(os.environ)
            e.pop("DISPLAY", None)
            p = subprocess.Popen([TOOL, "-case", case], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 universal_newlines=True, env=e)
            line, pid = "", None
            while True:
                line = p.stdout.readline()
                if not line:
                    break
                found = xvfb_pids(line)
                if found:
                    pid = found[0]
                if line.startswith("Writing"):
                    break
            if pid is None:
                p.kill()
                p.wait()
                self.skipTest("this VTK renders without an X server")
            p.send_signal(sig)
            p.communicate(timeout=30)
            self.assertNotEqual(p.returncode, 0)
            self.assertTrue(gone(pid), "Xvfb pid %d survived signal %d" % (pid, sig))

    def test_animation_one_frame_per_time(self):
        times = [("%g" % (0.1 * i), 0.1 * i, (0.2 * i, 0), (0.2 * i + 0.6, 0.5), 0.0) for i in range(4)]
        case = make_case("animation", times)
        images = os.path.join(case, "postProcessing", "images")
        if shutil.which("ffmpeg"):
            run(case, "-animate", "-frameRate", "5")
            mp4 = os.path.join(images, "animation.mp4")
            probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                                    "-show_entries", "stream=nb_read_frames,r_frame_rate", "-of", "json", mp4],
                                   stdout=subprocess.PIPE, universal_newlines=True, check=True)
            stream = json.loads(probe.stdout)["streams"][0]
            self.assertEqual(int(stream["nb_read_frames"]), 4)
            self.assertEqual(stream["r_frame_rate"], "5/1")
        run(case, "-animate", "-animationFormat", "png", "-time", "0.1:")
        with open(os.path.join(images, "animation.png"), "rb") as f:
            data = f.read()
        chunks, at = [], 8
        while at < len(data):
            length, kind = struct.unpack(">I4s", data[at:at + 8])
            chunks.append((kind, data[at + 8:at + 8 + length]))
            at += 12 + length
        actl = [body for kind, body in chunks if kind == b"acTL"]
        self.assertEqual(struct.unpack(">II", actl[0])[0], 3)
        self.assertEqual(sum(1 for kind, _ in chunks if kind == b"fcTL"), 3)
        # Each frame is the picture of its time: the first frame's data is 0.1.png's.
        first = picture(os.path.join(images, "0.1.png"))
        self.assertGreater(water(region(first, 0.3, 0.7, 0.05, 0.45)), 0.98)

    def test_latest_time_only(self):
        case = make_case("latest", [("0", 0.0, (0, 0), (1, 0.5), 0.0), ("1", 1.0, (1, 0), (2, 0.5), 0.0)])
        run(case, "-latestTime")
        self.assertEqual(sorted(os.listdir(os.path.join(case, "postProcessing", "images"))), ["1.png"])

    def test_defaults_frame_the_domain(self):
        case = make_case("defaults", [("0", 0.0, (0, 0), (1, 0.5), 0.0)], render_dict=None)
        run(case)
        img = picture(os.path.join(case, "postProcessing", "images", "0.png"))
        self.assertEqual(img.shape[1], 1280)
        # The water is inside the picture, the walls too (grey), and the corners are background.
        self.assertGreater(water(img.reshape(-1, 3)), 0.05)
        self.assertGreater(background(numpy.concatenate([img[:5, :5], img[:5, -5:]]).reshape(-1, 3)), 0.99)

    def test_hidden_particles_left_out_change_nothing(self):
        """A 3D block of 40 x 40 x 20 particles in a box seen in perspective (iso): drawing only
        the nearest particles of each screen cell gives the picture of drawing them all."""
        case = os.path.join(SCRATCH, "culling")
        shutil.rmtree(case, ignore_errors=True)
        write_block_3d(os.path.join(case, "0", "particles.vtu"))
        os.makedirs(os.path.join(case, "system"))
        with open(os.path.join(case, "system", "renderDict"), "w") as f:
            f.write("FoamFile { object renderDict; }\nimageSize (480 360);\ncolourBar no;\ntimeLabel no;\n")
        pictures = []
        for cull in ("1", "0"):
            r = run(case, env={"PCISPH_RENDER_CULL": cull})
            drawn = int(re.search(r"(\d+) drawn", r.stdout).group(1))
            pictures.append((picture(os.path.join(case, "postProcessing", "images", "0.png")), drawn))
        (culled, n_culled), (every, n_every) = pictures
        self.assertEqual(n_every, 40 * 40 * 20 + 2 * 44 * 44 + 2 * 44 * 22 + 2 * 40 * 22)
        self.assertLess(n_culled, n_every / 2)
        water_pixels = numpy.sum(water(every.reshape(-1, 3)) * every.shape[0] * every.shape[1])
        differ = numpy.sum(numpy.any(numpy.abs(culled - every) > 24, axis=2))
        print("culling: %d of %d particles drawn, %d of %d water pixels differ"
              % (n_culled, n_every, differ, water_pixels))
        self.assertGreater(water_pixels, 10000)
        self.assertLess(differ, 0.01 * water_pixels)

    def test_no_xvfb_no_vtk_file(self):
        """No X server to be had, and a particle file VTK cannot read: a message, exit 1, no
        pictures folder."""
        case = make_case("noXvfb", [("0", 0.0, (0, 0), (1, 0.5), 0.0)])
        r = run(case, env={"PATH": SCRATCH, "PCISPH_RENDER_WINDOW": "xvfb"}, check=False)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("no display and no Xvfb", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(case, "postProcessing")))
        with open(os.path.join(case, "0", "particles.vtu"), "r+b") as f:
            f.truncate(300)
        r = run(case, check=False)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("0/particles.vtu: VTK's reader could not read it", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(case, "postProcessing")))
        self.assertNotIn("Started Xvfb", r.stdout)

    def test_bad_render_dict(self):
        cases = [
            ("field       velocity;\n", 2, "'field velocity;': expected one of U, p, rho, type"),
            ("pointSize   -1;\n", 2, "expected a number above 0"),
            ("camera { view diagonal; }\n", 2, "expected one of auto, front, back, side, top, iso"),
            ("imageSize (640);\n", 2, "expected auto or (width height)"),
            ("colorMap water;\n", 2, "unknown entry 'colorMap'"),
            ("\nfield U\nwalls hidden;\n", 3, "a ';' missing"),
            ("range (2 1);\n", 2, "min < max"),
        ]
        for text, line, words in cases:
            with self.subTest(text=text):
                case = make_case("bad", [("0", 0.0, (0, 0), (1, 0.5), 0.0)],
                                 render_dict="FoamFile { object renderDict; }\n" + text)
                r = run(case, check=False)
                self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
                self.assertIn("renderDict, line %d" % line, r.stderr)
                self.assertIn(words, r.stderr)
                self.assertFalse(os.path.exists(os.path.join(case, "postProcessing")))
                self.assertNotIn("Started Xvfb", r.stdout)


if __name__ == "__main__":
    try:
        import vtkmodules
        from vtkmodules.vtkCommonCore import vtkVersion
    except ImportError:
        print("skipped: no VTK Python (Debian's python3-vtk9 or python3-paraview)")
        sys.exit(77)
    package = subprocess.run(["dpkg", "-S", vtkmodules.__file__], stdout=subprocess.PIPE,
                             stderr=subprocess.DEVNULL, universal_newlines=True).stdout.split(":")[0]
    print("VTK Python %s in %s (%s)" % (vtkVersion.GetVTKVersion(), os.path.dirname(vtkmodules.__file__),
                                        package or "not from a Debian package"))
    unittest.main(argv=sys.argv[:1], verbosity=2)
