"""The window test harness: a fake clock, a driver that acts as a user (real pointer moves, imgui's
input queue), the EGL/GLX context juggling, and the app the ``env``/``drv`` fixtures of conftest.py open
(on the tiny demos of tests/data/reload_demo). ``tests/test_app.py`` says why the tests drive
the real window this way."""

from __future__ import annotations

from pathlib import Path

import numpy as np

DATA = Path(__file__).resolve().parent / "data" / "reload_demo"


class FakeClock:
    """The app's clock (``AppConfig.clock``): tests move time on instead of sleeping against throttles."""

    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> None:
        self.now += seconds


class Driver:
    """Drives the app the way a user does, one real frame at a time."""

    def __init__(self, app) -> None:
        from imgui_bundle import imgui

        self.app = app
        self.imgui = imgui
        self.io = imgui.get_io()

    @property
    def probe(self):
        return self.app.ui.probe

    def frames(self, n: int = 1) -> None:
        for _ in range(n):
            self.app.step()

    def move(self, x: float, y: float) -> None:
        self.app.window.glfw.set_cursor_pos(self.app.window.handle, x, y)
        self.io.add_mouse_pos_event(x, y)
        self.frames(1)

    def click(self, key: str, button: int = 0) -> None:
        self.move(*self.probe.center(key))
        self.io.add_mouse_button_event(button, True)
        self.frames(1)
        self.io.add_mouse_button_event(button, False)
        self.frames(2)

    def drag(self, start: tuple[float, float], delta: tuple[float, float], button: int = 0, steps: int = 6) -> None:
        x, y = start
        self.move(x, y)
        self.io.add_mouse_button_event(button, True)
        self.frames(1)
        for i in range(1, steps + 1):
            self.move(x + delta[0] * i / steps, y + delta[1] * i / steps)
        self.io.add_mouse_button_event(button, False)
        self.frames(2)

    def key(self, key, *mods) -> None:
        for m in mods:
            self.io.add_key_event(m, True)
        self.io.add_key_event(key, True)
        self.frames(1)
        self.io.add_key_event(key, False)
        for m in mods:
            self.io.add_key_event(m, False)
        self.frames(1)

    def view_pixels(self) -> np.ndarray:
        """The 3D view of the frame just shown (read from the back buffer after a fresh draw)."""
        from viewer.ui.capture import read_pixels

        app = self.app
        app.step()
        app._render_view(app.layout, kept=True)  # the view only: the panels' pixels stay as drawn
        return read_pixels(app.ctx.screen, app.layout.view_viewport())


class _EGLCurrent:
    """Park the session's headless EGL context while the window's GLX context is current.

    glvnd allows one current context per thread; making the GLX context current while the
    EGL one still is fails with an X error (BadAccess on X_GLXMakeCurrent), which ends the
    process. The EGL context is released here and made current again after the window closed,
    so the tests that run later on the shared headless context find it as they left it.
    """

    EGL_DRAW, EGL_READ = 0x3059, 0x305A

    def __init__(self) -> None:
        import ctypes

        self.egl = None
        try:
            egl = ctypes.CDLL("libEGL.so.1")
        except OSError:
            return
        for name in ("eglGetCurrentDisplay", "eglGetCurrentContext", "eglGetCurrentSurface"):
            getattr(egl, name).restype = ctypes.c_void_p
        egl.eglGetCurrentSurface.argtypes = [ctypes.c_int]
        egl.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
        self.egl = egl
        self.saved = None

    def __enter__(self) -> _EGLCurrent:
        egl = self.egl
        if egl is not None and egl.eglGetCurrentContext():
            self.saved = (egl.eglGetCurrentDisplay(), egl.eglGetCurrentSurface(self.EGL_DRAW),
                          egl.eglGetCurrentSurface(self.EGL_READ), egl.eglGetCurrentContext())
            egl.eglMakeCurrent(self.saved[0], None, None, None)
        return self

    def __exit__(self, *exc: object) -> None:
        if self.saved is not None:
            self.egl.eglMakeCurrent(*self.saved)


class _WindowCurrent:
    """The window's GL context current for a block (setup, each test, teardown), the session's
    EGL context parked meanwhile: other tests in the same process (pytest-xdist mixes files) make
    that one current again before each of theirs."""

    def __init__(self, app=None) -> None:
        self.app = app

    def __enter__(self) -> _WindowCurrent:
        self.parked = _EGLCurrent().__enter__()
        if self.app is not None:
            self.app.window.glfw.make_context_current(self.app.window.handle)
        return self

    def __exit__(self, *exc: object) -> None:
        if self.app is not None:
            self.app.window.glfw.make_context_current(None)
        self.parked.__exit__()
