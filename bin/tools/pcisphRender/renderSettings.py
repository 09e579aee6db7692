"""system/renderDict: what renderParticles draws and how; every entry has a default.

    field       U;              // U (its magnitude) | p | rho | type
    range       auto;           // auto (from the initial state) | (min max)
    colourMap   water;          // water | coolToWarm | rainbow | grey
    fluid       yes;            // draw the fluid particles
    walls       translucent;    // hidden | translucent | opaque: the boundary particles
    wallOpacity 0.3;            // of translucent walls, 0 to 1
    pointSize   1.5;            // particle diameter on the picture, in dp (1.5: a
                                //   lattice's discs overlap, the water has no holes)
    imageSize   auto;           // auto (1280 wide, the height of the domain's shape) | (w h)
    background  (1 1 1);        // RGB, 0 to 1
    colourBar   yes;
    timeLabel   yes;
    frameRate   10;             // frames a second of -animate
    camera
    {
        view        auto;       // auto (front in 2D, iso in 3D) | front | back | side | top | iso
        position    (x y z);    // optional: with focalPoint, replaces view
        focalPoint  (x y z);    // optional: default the centre of the domain
        up          (0 0 1);    // optional: default against gravity
        projection  parallel;   // parallel | perspective (default parallel, perspective for iso)
        zoom        1;          // > 1 closer
    }
"""

from . import foamDict
from .foamDict import DictError

FIELDS = ("U", "p", "rho", "type")
COLOUR_MAPS = ("water", "coolToWarm", "rainbow", "grey")
WALLS = ("hidden", "translucent", "opaque")
VIEWS = ("auto", "front", "back", "side", "top", "iso")
PROJECTIONS = ("parallel", "perspective")
TOP_KEYS = ("field", "range", "colourMap", "fluid", "walls", "wallOpacity", "pointSize", "imageSize",
            "background", "colourBar", "timeLabel", "frameRate", "camera")
CAMERA_KEYS = ("view", "position", "focalPoint", "up", "projection", "zoom")


class Settings:
    def __init__(self):
        self.field = "U"
        self.range = None          # (min, max), or None: from the initial state
        self.colourMap = "water"
        self.fluid = True
        self.walls = "translucent"
        self.wallOpacity = 0.3
        self.pointSize = 1.5
        self.imageSize = None      # (w, h), or None: from the domain
        self.background = (1.0, 1.0, 1.0)
        self.colourBar = True
        self.timeLabel = True
        self.frameRate = 10.0
        self.view = "auto"
        self.position = None
        self.focalPoint = None
        self.up = None
        self.projection = None     # None: parallel, perspective for iso
        self.zoom = 1.0


def _fail(entry, expected):
    shown = " ".join(_flat(entry.value)) if entry.value else "nothing"
    hint = " (a ';' missing after '%s'?)" % _flat(entry.value[:1])[0] if len(entry.value) > 1 else ""
    raise DictError(entry.file, entry.line, "'%s %s;': expected %s%s" % (entry.keyword, shown, expected, hint))


def _flat(items):
    out = []
    for v in items:
        out.append("(" + " ".join(_flat(v)) + ")" if isinstance(v, list) else str(v))
    return out


def _entry(d, key):
    e = d.get(key)
    if isinstance(e, foamDict.Dict):
        raise DictError(e.file, e.line, "'%s' must be an entry, not a dictionary" % key)
    return e


def _word(e, choices):
    if len(e.value) != 1 or isinstance(e.value[0], list) or e.value[0] not in choices:
        _fail(e, "one of " + ", ".join(choices))
    return str(e.value[0])


def _number(e, low=None, high=None, positive=False):
    what = "a number" + (" above 0" if positive else "") + \
        (" from %g to %g" % (low, high) if low is not None else "")
    if len(e.value) != 1 or isinstance(e.value[0], list):
        _fail(e, what)
    try:
        x = float(e.value[0])
    except ValueError:
        _fail(e, what)
    if x != x or (positive and x <= 0) or (low is not None and not low <= x <= high):
        _fail(e, what)
    return x


def _switch(e):
    words = {"yes": True, "on": True, "true": True, "no": False, "off": False, "false": False}
    if len(e.value) != 1 or isinstance(e.value[0], list) or str(e.value[0]) not in words:
        _fail(e, "yes or no")
    return words[str(e.value[0])]


def _vector(e, n, what, check=None):
    if len(e.value) != 1 or not isinstance(e.value[0], list) or len(e.value[0]) != n \
            or any(isinstance(v, list) for v in e.value[0]):
        _fail(e, what)
    try:
        v = tuple(float(x) for x in e.value[0])
    except ValueError:
        _fail(e, what)
    if any(x != x for x in v) or (check and not check(v)):
        _fail(e, what)
    return v


def _check_keys(d, allowed, where):
    for key in d.keys():
        if key not in allowed:
            item = d.get(key)
            raise DictError(item.file, item.line, "unknown entry '%s' in %s; expected one of %s"
                            % (key, where, ", ".join(allowed)))


def read(file):
    """The settings of `file` (a missing file: every default); DictError for a bad entry."""
    s = Settings()
    import os
    if not os.path.exists(file):
        return s
    d = foamDict.read(file)
    _check_keys(d, TOP_KEYS, "renderDict")
    if _entry(d, "field"):
        s.field = _word(_entry(d, "field"), FIELDS)
    e = _entry(d, "range")
    if e:
        if len(e.value) == 1 and e.value[0] == "auto":
            s.range = None
        else:
            s.range = _vector(e, 2, "auto or (min max) with min < max", lambda v: v[0] < v[1])
    if _entry(d, "colourMap"):
        s.colourMap = _word(_entry(d, "colourMap"), COLOUR_MAPS)
    if _entry(d, "fluid"):
        s.fluid = _switch(_entry(d, "fluid"))
    if _entry(d, "walls"):
        s.walls = _word(_entry(d, "walls"), WALLS)
    if _entry(d, "wallOpacity"):
        s.wallOpacity = _number(_entry(d, "wallOpacity"), 0.0, 1.0)
    if _entry(d, "pointSize"):
        s.pointSize = _number(_entry(d, "pointSize"), positive=True)
    e = _entry(d, "imageSize")
    if e:
        if len(e.value) == 1 and e.value[0] == "auto":
            s.imageSize = None
        else:
            v = _vector(e, 2, "auto or (width height) in pixels, whole numbers from 16 to 8192",
                        lambda v: all(x == int(x) and 16 <= x <= 8192 for x in v))
            s.imageSize = (int(v[0]), int(v[1]))
    if _entry(d, "background"):
        s.background = _vector(_entry(d, "background"), 3, "(r g b), each from 0 to 1",
                               lambda v: all(0 <= x <= 1 for x in v))
    if _entry(d, "colourBar"):
        s.colourBar = _switch(_entry(d, "colourBar"))
    if _entry(d, "timeLabel"):
        s.timeLabel = _switch(_entry(d, "timeLabel"))
    if _entry(d, "frameRate"):
        s.frameRate = _number(_entry(d, "frameRate"), positive=True)
    cam = d.get("camera")
    if cam is not None:
        if not isinstance(cam, foamDict.Dict):
            raise DictError(cam.file, cam.line, "'camera' must be a dictionary { view iso; ... }")
        _check_keys(cam, CAMERA_KEYS, "camera")
        if _entry(cam, "view"):
            s.view = _word(_entry(cam, "view"), VIEWS)
        if _entry(cam, "position"):
            s.position = _vector(_entry(cam, "position"), 3, "a point (x y z)")
        if _entry(cam, "focalPoint"):
            s.focalPoint = _vector(_entry(cam, "focalPoint"), 3, "a point (x y z)")
        if _entry(cam, "up"):
            s.up = _vector(_entry(cam, "up"), 3, "a direction (x y z), not zero",
                           lambda v: any(x != 0 for x in v))
        if _entry(cam, "projection"):
            s.projection = _word(_entry(cam, "projection"), PROJECTIONS)
        if _entry(cam, "zoom"):
            s.zoom = _number(_entry(cam, "zoom"), positive=True)
        if s.position is not None and s.focalPoint is not None and s.position == s.focalPoint:
            e = _entry(cam, "position")
            raise DictError(e.file, e.line, "the camera's position is its focalPoint: expected another point")
    return s
