"""An off-screen render window: EGL or OSMesa when this VTK has them, else the display of
$DISPLAY, else a private Xvfb that is started here and stopped again on exit, on an error and
on SIGINT, SIGTERM or SIGHUP (and killed by the kernel if this process dies any other way).

PCISPH_RENDER_WINDOW=egl|osmesa|display|xvfb picks one (for tests and for a broken EGL).
"""

import ctypes
import ctypes.util
import os
import shutil
import signal
import subprocess
import sys

_xvfb = None           # the Popen of our Xvfb
_saved_display = None
_handlers_installed = False


class OffscreenError(Exception):
    pass


def _display_works(name):
    """True when an X display answers (VTK aborts the process on a display that does not)."""
    if not name:
        return False
    lib = ctypes.util.find_library("X11")
    if lib is None:
        return False
    x11 = ctypes.CDLL(lib)
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    d = x11.XOpenDisplay(name.encode())
    if not d:
        return False
    x11.XCloseDisplay(d)
    return True


def _die_with_parent():
    """In the Xvfb child before exec: SIGTERM when renderParticles ends, however it ends."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        PR_SET_PDEATHSIG = 1
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    except OSError:
        pass
    os.setpgrp()  # a Ctrl-C at the terminal reaches renderParticles, which stops Xvfb itself


def stop_xvfb():
    global _xvfb
    x, _xvfb = _xvfb, None
    if x is None:
        return
    if x.poll() is None:
        x.terminate()
        try:
            x.wait(timeout=5)
        except subprocess.TimeoutExpired:
            x.kill()
            x.wait()
    if _saved_display is None:
        os.environ.pop("DISPLAY", None)
    else:
        os.environ["DISPLAY"] = _saved_display
    print("Stopped Xvfb (pid %d)" % x.pid, flush=True)


def _on_signal(number, frame):
    stop_xvfb()
    signal.signal(number, signal.SIG_DFL)
    os.kill(os.getpid(), number)


def _install_handlers():
    global _handlers_installed
    if _handlers_installed:
        return
    import atexit
    atexit.register(stop_xvfb)
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, _on_signal)
    _handlers_installed = True


def start_xvfb(width, height):
    """Starts Xvfb on a free display (Xvfb picks it: -displayfd) and points DISPLAY at it."""
    global _xvfb, _saved_display
    exe = shutil.which("Xvfb")
    if exe is None:
        raise OffscreenError("no display and no Xvfb to render off-screen: install Debian's xvfb "
                             "(. bin/tools/setupFunctions; pcisphInstallMissing xvfb)")
    _install_handlers()
    read_end, write_end = os.pipe()
    screen = "%dx%dx24" % (max(width, 1280), max(height, 1024))
    _xvfb = subprocess.Popen([exe, "-displayfd", str(write_end), "-screen", "0", screen, "-nolisten", "tcp",
                              "-noreset"], pass_fds=(write_end,), stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, preexec_fn=_die_with_parent)
    os.close(write_end)
    number = b""
    with os.fdopen(read_end, "rb") as r:
        while not number.endswith(b"\n"):
            chunk = r.read(1)
            if not chunk:
                break
            number += chunk
    if not number.strip().isdigit():
        err = b""
        if _xvfb.poll() is None:
            stop_xvfb()
        else:
            err = _xvfb.stderr.read()
            _xvfb = None
        raise OffscreenError("Xvfb did not start: " + err.decode(errors="replace").strip()[-400:])
    _saved_display = os.environ.get("DISPLAY")
    os.environ["DISPLAY"] = ":" + number.decode().strip()
    print("Started Xvfb on display %s (pid %d)" % (os.environ["DISPLAY"], _xvfb.pid), flush=True)


def _opengl_module():
    import vtkmodules.vtkRenderingOpenGL2 as gl
    return gl


def make_render_window(width, height):
    """An off-screen vtkRenderWindow of width x height and the words that say which one."""
    gl = _opengl_module()
    import vtkmodules.vtkRenderingCore  # noqa: F401 (the rendering factories)
    wanted = os.environ.get("PCISPH_RENDER_WINDOW", "")
    if wanted not in ("", "egl", "osmesa", "display", "xvfb"):
        raise OffscreenError("PCISPH_RENDER_WINDOW=%s: expected egl, osmesa, display or xvfb" % wanted)
    choice, window = None, None
    if wanted in ("", "egl") and hasattr(gl, "vtkEGLRenderWindow"):
        choice, window = "EGL", gl.vtkEGLRenderWindow()
        if not window.SupportsOpenGL():  # built with EGL, but no EGL device here
            if wanted == "egl":
                raise OffscreenError("PCISPH_RENDER_WINDOW=egl: EGL gives no OpenGL context here")
            choice, window = None, None
    elif wanted == "egl":
        raise OffscreenError("PCISPH_RENDER_WINDOW=egl: this VTK has no EGL render window")
    if window is None and wanted in ("", "display") and _display_works(os.environ.get("DISPLAY")):
        choice = "the display " + os.environ["DISPLAY"]
    elif wanted == "display":
        raise OffscreenError("PCISPH_RENDER_WINDOW=display: no X display answers at DISPLAY=%s"
                             % os.environ.get("DISPLAY", ""))
    if window is None and choice is None and wanted in ("", "osmesa") and hasattr(gl, "vtkOSOpenGLRenderWindow"):
        choice, window = "OSMesa", gl.vtkOSOpenGLRenderWindow()
    elif wanted == "osmesa":
        raise OffscreenError("PCISPH_RENDER_WINDOW=osmesa: this VTK has no OSMesa render window")
    if window is None and choice is None:
        start_xvfb(width, height)
        choice = "Xvfb " + os.environ["DISPLAY"]
    if window is None:
        from vtkmodules.vtkRenderingCore import vtkRenderWindow
        window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(width, height)
    window.SetMultiSamples(0)
    return window, choice
