"""The picture of one particle set: splats of the particles' size (vtkPointGaussianMapper)
coloured by a field, translucent walls, a colour bar and the time, framed on the domain.

Particles hidden behind others are left out before VTK draws: the picture is split into
cells of half a particle's radius on screen and only the nearest two fluid particles of a
cell are drawn (particles under 4 pixels across their radius: cells of a radius, the
nearest one), and of the walls the nearest in front of the fluid. A particle further back
in a cell lies under those, so the picture is the same, and a 3D set of a million
particles draws a fraction of them. PCISPH_RENDER_CULL=0 draws every particle (to compare).
"""

import math
import os

import numpy

from . import offscreen

# Colour maps: (value 0..1, r, g, b).
COLOUR_MAPS = {
    "water": [(0.0, 0.03, 0.19, 0.47), (0.45, 0.10, 0.45, 0.82), (0.8, 0.45, 0.78, 0.97), (1.0, 0.86, 0.96, 1.0)],
    "coolToWarm": [(0.0, 0.23, 0.30, 0.75), (0.5, 0.87, 0.87, 0.87), (1.0, 0.71, 0.02, 0.15)],
    "rainbow": [(0.0, 0.0, 0.0, 1.0), (0.25, 0.0, 1.0, 1.0), (0.5, 0.0, 1.0, 0.0), (0.75, 1.0, 1.0, 0.0),
                (1.0, 1.0, 0.0, 0.0)],
    "grey": [(0.0, 0.1, 0.1, 0.1), (1.0, 0.9, 0.9, 0.9)],
}
WALL_COLOUR = (0.45, 0.45, 0.48)
OVERLAY_PIXELS = 64          # the strip below the particles for the colour bar and the time
TITLES = {"U": "|U| (m/s)", "p": "p (Pa)", "rho": "rho (kg/m3)", "type": "type (0 fluid, 1 boundary)"}

# A disc of the particle's radius with the shading of a sphere lit from the viewer.
SPLAT_SHADER = """//VTK::Color::Impl
float dist2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);
if (dist2 > 1.0) { discard; }
float shade = 0.6 + 0.4 * sqrt(1.0 - dist2);
ambientColor *= shade;
diffuseColor *= shade;
"""


def _unit(v):
    v = numpy.asarray(v, dtype=float)
    return v / numpy.linalg.norm(v)


class Frame:
    """The camera's axes and the default range of a case, from its initial particle set."""

    def __init__(self, settings, reference, gravity):
        pts = reference.points
        self.lo, self.hi = pts.min(axis=0).astype(float), pts.max(axis=0).astype(float)
        self.dimension = reference.dimension
        self.dp = reference.dp if reference.dp > 0 else self._spacing(reference)
        g = numpy.asarray(gravity, dtype=float)
        self.upAxis = int(numpy.argmax(numpy.abs(g))) if numpy.any(g) else (1 if self.dimension == 2 else 2)
        self.g = float(numpy.linalg.norm(g)) if numpy.any(g) else 9.81
        fluid = reference.type == 0
        self.range = settings.range or self._default_range(settings.field, reference, fluid)

    def _spacing(self, reference):
        extent = numpy.maximum(self.hi - self.lo, 1e-12)[: reference.dimension]
        return float((numpy.prod(extent) / max(len(reference.points), 1)) ** (1.0 / reference.dimension))

    def _default_range(self, field, reference, fluid):
        if field == "type":
            return (0.0, 1.0)
        if not numpy.any(fluid):
            return (0.0, 1.0)
        height = float(numpy.ptp(reference.points[fluid, self.upAxis])) + self.dp
        rho0 = float(numpy.median(reference.rho[fluid])) or 1000.0
        if field == "U":
            return (0.0, math.sqrt(2.0 * self.g * height))
        if field == "p":
            return (0.0, rho0 * self.g * height)
        return (0.98 * rho0, 1.02 * rho0)

    def view(self, name):
        """(direction from the focal point to the camera, up) of a named view."""
        up = numpy.zeros(3)
        up[self.upAxis] = 1.0
        if self.dimension == 2:
            normal = 2 if self.upAxis != 2 else 0
            across = 3 - self.upAxis - normal
        else:
            across = 0 if self.upAxis != 0 else 1
            normal = 3 - self.upAxis - across
        e = numpy.eye(3)
        if name == "auto":
            name = "front" if self.dimension == 2 else "iso"
        if self.dimension == 2:
            front = e[normal]
        else:
            front = -e[normal]
        if name == "front":
            return front, up
        if name == "back":
            return -front, up
        if name == "side":
            return e[across], up
        if name == "top":
            return up, -front
        return _unit(front + e[across] + 0.9 * up), up


class Scene:
    def __init__(self, settings, reference, gravity):
        from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkRenderer
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (the OpenGL factories)
        import vtkmodules.vtkRenderingFreeType  # noqa: F401 (text)

        self.s = settings
        self.frame = Frame(settings, reference, gravity)
        self.radius = 0.5 * settings.pointSize * self.frame.dp
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(*settings.background)
        self._place_camera()
        self.size = settings.imageSize or self._auto_size()
        overlay = settings.colourBar or settings.timeLabel
        bottom = OVERLAY_PIXELS / self.size[1] if overlay else 0.0
        self.renderer.SetViewport(0.0, bottom, 1.0, 1.0)
        if self.parallel:
            self._fit_parallel(self.size[0] / max(self.size[1] * (1 - bottom), 1))
        self.window, self.windowKind = offscreen.make_render_window(*self.size)
        self.window.AddRenderer(self.renderer)

        self.colours = vtkColorTransferFunction()
        for x, r, g, b in COLOUR_MAPS[settings.colourMap]:
            self.colours.AddRGBPoint(self.frame.range[0] + x * (self.frame.range[1] - self.frame.range[0]), r, g, b)
        self.fluid = self._splats(1.0)
        self.walls = self._splats(1.0)
        self.wallColour = WALL_COLOUR if settings.field != "type" else self.colours.GetColor(1.0)
        self.overlayRows = OVERLAY_PIXELS if overlay else 0
        self.label = None
        self.wallScales = None  # per wall particle, in radii, of the last visible()
        if overlay:
            self._overlay(bottom)
        self.grab = None

    # ---- camera ---------------------------------------------------------------------------

    def _place_camera(self):
        s, f = self.s, self.frame
        cam = self.renderer.GetActiveCamera()
        centre = (f.lo + f.hi) / 2
        focal = numpy.asarray(s.focalPoint if s.focalPoint is not None else centre, dtype=float)
        diagonal = float(numpy.linalg.norm(f.hi - f.lo)) or 1.0
        if s.position is not None:
            direction = _unit(numpy.asarray(s.position, dtype=float) - focal)
            up = numpy.asarray(s.up if s.up is not None else f.view("front")[1], dtype=float)
        else:
            direction, up = f.view(s.view)
            if s.up is not None:
                up = numpy.asarray(s.up, dtype=float)
        if abs(float(numpy.dot(_unit(up), direction))) > 0.999:  # up along the view: take another
            up = numpy.roll(direction, 1)
        iso = s.view == "iso" or (s.view == "auto" and f.dimension == 3)
        self.parallel = (s.projection or ("perspective" if iso and s.position is None else "parallel")) == "parallel"
        cam.SetFocalPoint(*focal)
        position = numpy.asarray(s.position, dtype=float) if s.position is not None else focal + 3 * diagonal * direction
        cam.SetPosition(*position)
        cam.SetViewUp(*up)
        cam.OrthogonalizeViewUp()
        cam.SetParallelProjection(self.parallel)
        bounds = self._bounds()
        if not self.parallel:
            cam.SetViewAngle(30.0)
            if s.position is None:
                self.renderer.ResetCamera(bounds)  # keeps the direction, fits the domain's sphere
                cam.Dolly(1.25)
            cam.Zoom(s.zoom)
        self.renderer.ResetCameraClippingRange(bounds)

    def _bounds(self):
        r = self.radius
        lo, hi = self.frame.lo - r, self.frame.hi + r
        return (lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])

    def _spans(self):
        """The domain's width and height on the screen plane (world units)."""
        cam = self.renderer.GetActiveCamera()
        up = _unit(cam.GetViewUp())
        normal = _unit(cam.GetDirectionOfProjection())
        right = numpy.cross(normal, up)
        b = self._bounds()
        corners = numpy.array([[x, y, z] for x in b[0:2] for y in b[2:4] for z in b[4:6]])
        return float(numpy.ptp(corners @ right)), float(numpy.ptp(corners @ up))

    def _auto_size(self):
        width = 1280
        w, h = self._spans()
        if not self.parallel:
            w, h = 16.0, 10.0
        height = int(round(width * h / max(w, 1e-12) * 1.06))
        overlay = OVERLAY_PIXELS if (self.s.colourBar or self.s.timeLabel) else 0
        height = min(max(height, 240), 1280) + overlay
        return (width, height + height % 2)

    def _fit_parallel(self, aspect):
        w, h = self._spans()
        scale = 0.5 * max(h, w / aspect) * 1.06
        self.renderer.GetActiveCamera().SetParallelScale(scale / self.s.zoom)

    # ---- actors ---------------------------------------------------------------------------

    def _splats(self, opacity):
        from vtkmodules.vtkCommonCore import vtkPoints
        from vtkmodules.vtkCommonDataModel import vtkPolyData
        from vtkmodules.vtkRenderingCore import vtkActor
        from vtkmodules.vtkRenderingOpenGL2 import vtkOpenGLPointGaussianMapper

        data = vtkPolyData()
        data.SetPoints(vtkPoints())
        mapper = vtkOpenGLPointGaussianMapper()
        mapper.SetInputData(data)
        mapper.SetScaleFactor(self.radius)
        mapper.SetSplatShaderCode(SPLAT_SHADER)
        mapper.SetTriangleScale(2.0)
        mapper.EmissiveOff()
        mapper.SetLookupTable(self.colours)
        mapper.UseLookupTableScalarRangeOn()
        mapper.SetScalarModeToUsePointData()
        actor = vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().SetOpacity(opacity)
        actor.GetProperty().SetColor(*WALL_COLOUR)
        actor.VisibilityOff()
        self.renderer.AddActor(actor)
        return data, mapper, actor

    def _overlay(self, height):
        from vtkmodules.vtkRenderingAnnotation import vtkScalarBarActor
        from vtkmodules.vtkRenderingCore import vtkRenderer, vtkTextActor

        overlay = vtkRenderer()
        overlay.SetViewport(0.0, 0.0, 1.0, height)
        overlay.SetBackground(*self.s.background)
        self.window.AddRenderer(overlay)
        dark = sum(self.s.background) / 3 > 0.5
        ink = (0.1, 0.1, 0.1) if dark else (0.95, 0.95, 0.95)
        if self.s.timeLabel:
            self.label = vtkTextActor()
            self.label.GetTextProperty().SetFontSize(22)
            self.label.GetTextProperty().SetColor(*ink)
            self.label.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
            self.label.SetPosition(0.02, 0.3)
            overlay.AddActor2D(self.label)
        if self.s.colourBar:
            bar = vtkScalarBarActor()
            bar.SetLookupTable(self.colours)
            bar.SetOrientationToHorizontal()
            bar.SetTitle("")
            title = vtkTextActor()
            title.SetInput(TITLES[self.s.field])
            title.GetTextProperty().SetFontSize(16)
            title.GetTextProperty().SetColor(*ink)
            title.GetTextProperty().SetJustificationToRight()
            title.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
            title.SetPosition(0.43, 0.5)
            overlay.AddActor2D(title)
            bar.SetNumberOfLabels(5)
            bar.UnconstrainedFontSizeOn()
            bar.SetTextPositionToPrecedeScalarBar()
            for prop in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
                prop.SetColor(*ink)
                prop.SetFontSize(14)
                prop.ShadowOff()
                prop.BoldOff()
                prop.ItalicOff()
            bar.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
            bar.SetPosition(0.45, 0.02)
            bar.SetPosition2(0.53, 0.96)
            overlay.AddActor2D(bar)

    # ---- one picture ----------------------------------------------------------------------

    def _project(self, points):
        """Pixel x, y and depth (0 near .. 1 far) of every point on the particle viewport."""
        cam = self.renderer.GetActiveCamera()
        vp = self.renderer.GetViewport()
        width = self.size[0] * (vp[2] - vp[0])
        height = self.size[1] * (vp[3] - vp[1])
        m = cam.GetCompositeProjectionTransformMatrix(width / height, -1, 1)
        matrix = numpy.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)], dtype=numpy.float32)
        clip = points @ matrix[:, :3].T
        clip += matrix[:, 3]
        w = clip[:, 3]
        return ((clip[:, 0] / w + 1) * (0.5 * width), (clip[:, 1] / w + 1) * (0.5 * height), clip[:, 2] / w,
                w, width, height)

    def _radius_pixels(self, height, w):
        """A particle's smallest radius on the screen, in pixels (perspective: the farthest's)."""
        cam = self.renderer.GetActiveCamera()
        if self.parallel:
            return self.radius * height / (2 * cam.GetParallelScale())
        far = float(numpy.max(w)) if len(w) else cam.GetDistance()
        return self.radius * height / (2 * far * math.tan(math.radians(cam.GetViewAngle() / 2)))

    def visible(self, points, kind):
        """Indices of the fluid and of the wall particles to draw."""
        fluid = numpy.flatnonzero(kind == 0)
        walls = numpy.flatnonzero(kind != 0) if self.s.walls != "hidden" else numpy.zeros(0, dtype=numpy.int64)
        if not self.s.fluid:
            fluid = fluid[:0]
        self.wallScales = None
        if len(points) < 20000 or os.environ.get("PCISPH_RENDER_CULL") == "0":
            return fluid, walls
        px, py, depth, w, width, height = self._project(points)
        radius = self._radius_pixels(height, w[(w > 0)])
        inside = (depth > -1) & (depth < 1) & (px > -radius) & (px < width + radius) & (py > -radius) & \
            (py < height + radius)
        # Depth in [0, 1) added to a cell's number orders a cell's particles nearest first.
        near = numpy.clip((depth + 1) * 0.5, 0, 0.999999).astype(numpy.float64)

        def nearest(indices, cell, count):
            indices = indices[inside[indices]]
            if len(indices) == 0:
                return indices
            nx = int(width / cell) + 3
            key = (numpy.floor(py[indices] / cell) + 1) * nx + numpy.floor(px[indices] / cell) + 1
            order = numpy.argsort(key + near[indices])
            k = key[order]
            first = numpy.ones(len(k), dtype=bool)
            first[1:] = k[1:] != k[:-1]
            keep = first.copy()
            for step in range(1, count):
                keep[step:] |= first[:-step] & (k[step:] == k[:-step])
            return indices[order[keep]]

        # Particles of 4 pixels or more: cells of half a radius, two a cell, so that what a
        # left-out particle showed is covered. Smaller: cells of a radius, one a cell (a
        # silhouette moves by at most a pixel).
        fine = radius >= 4
        cell, count = (max(radius / 2, 0.5), 2) if fine else (max(radius, 0.5), 1)
        if self.s.walls == "opaque":
            both = nearest(numpy.concatenate([fluid, walls]), cell, count)
            return both[kind[both] == 0], both[kind[both] != 0]
        shown_fluid = nearest(fluid, cell, count)
        if len(walls) == 0:
            return shown_fluid, walls
        # Translucent walls only mark where a wall covers (in front of the fluid or beside it):
        # one a cell of a radius. Inside a stretch of wall with no fluid near, one wall of each
        # 3 x 3 cells stands for the nine, drawn 2.9 times as large: a disc that covers the
        # nine wherever it lies in the middle one, and stays inside the stretch (its 5 x 5 a
        # cell inside the 7 x 7 that has to be dry).
        wall_cell = max(radius, 0.5)
        nx, ny = int(width / wall_cell) + 7, int(height / wall_cell) + 7
        cx = lambda i: (numpy.floor(px[i] / wall_cell).astype(numpy.int64) + 3).clip(0, nx - 1)
        cy = lambda i: (numpy.floor(py[i] / wall_cell).astype(numpy.int64) + 3).clip(0, ny - 1)
        front = numpy.full((ny, nx), numpy.inf)
        fy, fx = cy(shown_fluid), cx(shown_fluid)
        numpy.minimum.at(front, (fy, fx), depth[shown_fluid])
        walls = walls[inside[walls]]
        walls = walls[depth[walls] < front[cy(walls), cx(walls)]]
        walls = nearest(walls, wall_cell, 1)
        wy, wx = cy(walls), cx(walls)
        has_wall = numpy.zeros((ny, nx), dtype=bool)
        has_wall[wy, wx] = True
        wet = numpy.zeros((ny, nx), dtype=bool)
        wet[fy, fx] = True
        # A cell is dry wall when its 3 x 3 has a wall and no fluid (a disc of a radius reaches
        # into its neighbours, not always across them: hence a cell to spare at the border).
        dry = self._grow(has_wall) & ~self._grow(wet)
        table = numpy.zeros((ny + 1, nx + 1), dtype=numpy.int32)
        table[1:, 1:] = dry.cumsum(0).cumsum(1)
        window = numpy.zeros((ny, nx), dtype=numpy.int32)  # dry cells of the 7 x 7 about each
        window[3:-3, 3:-3] = table[7:, 7:] - table[:-7, 7:] - table[7:, :-7] + table[:-7, :-7]
        rows, cols = numpy.indices((ny, nx))
        middle = (window == 49) & has_wall & (rows % 3 == 1) & (cols % 3 == 1)
        stood_for = self._grow(middle)
        keep = middle[wy, wx] | ~stood_for[wy, wx]
        self.wallScales = numpy.where(middle[wy, wx], 2.9, 1.0)[keep].astype(numpy.float32)
        return shown_fluid, walls[keep]

    @staticmethod
    def _grow(cells):
        """The cells with one of `cells` in their 3 x 3 (the grid's border rows stay empty)."""
        out = numpy.zeros_like(cells)
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                out[1:-1, 1:-1] |= cells[1 + dy:cells.shape[0] - 1 + dy, 1 + dx:cells.shape[1] - 1 + dx]
        return out

    def _fill(self, splats, points, values, coloured, scales=None):
        """The particles of an actor, coloured by `values` or not, of radius `scales` radii
        each (None: one)."""
        from vtkmodules.util.numpy_support import numpy_to_vtk
        data, mapper, actor = splats
        data.GetPoints().SetData(numpy_to_vtk(numpy.ascontiguousarray(points, dtype=numpy.float32), deep=1))
        data.GetPointData().RemoveArray("scale")
        if scales is not None:
            radii = numpy_to_vtk(numpy.ascontiguousarray(scales, dtype=numpy.float32), deep=1)
            radii.SetName("scale")
            data.GetPointData().AddArray(radii)
            mapper.SetScaleArray("scale")
        else:
            mapper.SetScaleArray(None)
        if coloured:
            scalars = numpy_to_vtk(numpy.ascontiguousarray(values, dtype=numpy.float32), deep=1)
            scalars.SetName("colour")
            data.GetPointData().SetScalars(scalars)
            mapper.ScalarVisibilityOn()
        else:
            data.GetPointData().SetScalars(None)
            mapper.ScalarVisibilityOff()
        data.Modified()
        actor.SetVisibility(len(points) > 0)

    def _snapshot(self):
        """The window's pixels, rows bottom to top, as an (h, w, 3) uint8 array."""
        from vtkmodules.util.numpy_support import vtk_to_numpy
        from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

        if self.grab is None:
            self.grab = vtkWindowToImageFilter()
            self.grab.SetInput(self.window)
            self.grab.SetInputBufferTypeToRGB()
            self.grab.ReadFrontBufferOff()
            self.grab.ShouldRerenderOff()
        self.grab.Modified()
        self.grab.Update()
        width, height = self.size
        return vtk_to_numpy(self.grab.GetOutput().GetPointData().GetScalars()).reshape(height, width, 3).copy()

    def _translucent_walls(self):
        """The fluid's picture with the walls laid over it at wallOpacity: the fluid alone, then
        the walls alone against the fluid's depth (the walls in front of it or beside it) in
        white on black, which marks where they cover; there the wall's colour is laid on once.
        Blending every disc instead would darken where discs overlap, more so the finer the
        dp."""
        fluid_actor, wall_actor = self.fluid[2], self.walls[2]
        walls_shown = wall_actor.GetVisibility()
        wall_actor.VisibilityOff()
        self.window.Render()
        picture = self._snapshot()
        if not walls_shown:
            return picture
        fluid_shown = fluid_actor.GetVisibility()
        fluid_actor.VisibilityOff()
        wall_actor.VisibilityOn()
        wall_actor.GetProperty().SetColor(1.0, 1.0, 1.0)
        self.renderer.SetBackground(0.0, 0.0, 0.0)
        self.renderer.PreserveDepthBufferOn()
        try:
            self.window.Render()
            walls = self._snapshot()
        finally:
            self.renderer.PreserveDepthBufferOff()
            self.renderer.SetBackground(*self.s.background)
            wall_actor.GetProperty().SetColor(*WALL_COLOUR)
            fluid_actor.SetVisibility(fluid_shown)
        shade = walls.max(axis=2).astype(numpy.float32) / 255.0
        shade[: self.overlayRows] = 0.0
        covered = shade > 0.2
        colour = numpy.asarray(self.wallColour, dtype=numpy.float32) * 255.0
        alpha = self.s.wallOpacity
        blended = (1 - alpha) * picture[covered] + alpha * colour
        picture[covered] = numpy.clip(blended, 0, 255).astype(numpy.uint8)
        return picture

    def render(self, particles, label, file):
        """Draws `particles` and writes the picture to `file` (a temporary name, then renamed)."""
        from vtkmodules.util.numpy_support import numpy_to_vtk
        from vtkmodules.vtkCommonDataModel import vtkImageData
        from vtkmodules.vtkIOImage import vtkPNGWriter

        fluid, walls = self.visible(particles.points, particles.type)
        field = particles.field(self.s.field)
        translucent = self.s.walls == "translucent"
        self._fill(self.fluid, particles.points[fluid], field[fluid], True)
        self._fill(self.walls, particles.points[walls], field[walls], self.s.field == "type" and not translucent,
                   self.wallScales if translucent else None)
        if self.label is not None:
            self.label.SetInput("t = %s s" % label)
        if translucent:
            picture = self._translucent_walls()
        else:
            self.window.Render()
            picture = self._snapshot()
        image = vtkImageData()
        image.SetDimensions(self.size[0], self.size[1], 1)
        pixels = numpy_to_vtk(picture.reshape(-1, 3), deep=1)
        image.GetPointData().SetScalars(pixels)
        temporary = "%s.tmp%d.png" % (file, os.getpid())
        writer = vtkPNGWriter()
        writer.SetCompressionLevel(2)
        writer.SetFileName(temporary)
        writer.SetInputData(image)
        writer.Write()
        if writer.GetErrorCode() != 0 or not os.path.exists(temporary):
            if os.path.exists(temporary):
                os.unlink(temporary)
            raise OSError("cannot write %s" % file)
        os.replace(temporary, file)
        return len(fluid) + len(walls)

    def close(self):
        if getattr(self, "window", None) is not None:
            self.window.Finalize()
            self.window = None
