"""Shared fixtures: one headless GL context for the whole session (as moderngl's own suite does),
a check after every GL test that it left no GL error behind, and the window (``env``, ``drv``)."""

from __future__ import annotations

import os
import shutil
import sys
import uuid
from pathlib import Path

import pytest
from window_harness import DATA, Driver, FakeClock, _EGLCurrent, _WindowCurrent

from viewer.context import HeadlessContext, create_headless_context
from viewer.paths import SHADER_ROOT
from viewer.shaders import ShaderLibrary
from viewer.xvfb import start_xvfb

REPO = Path(__file__).resolve().parents[1]


def pytest_addoption(parser):
    parser.addoption("--update-golden", action="store_true", default=False,
                     help="accept the current renders as golden screenshots (look at them first)")


@pytest.fixture(scope="session")
def headless() -> HeadlessContext:
    hc = create_headless_context()
    yield hc


@pytest.fixture
def ctx(headless):
    """The session's moderngl context; fails the test if it leaves a GL error behind."""
    headless.make_current()  # a test may have created (and made current) a context of its own
    c = headless.ctx
    _ = c.error  # clear anything a previous test left
    yield c
    err = c.error
    assert err == "GL_NO_ERROR", f"test left a GL error: {err}"


@pytest.fixture(scope="session")
def shaders() -> ShaderLibrary:
    return ShaderLibrary(SHADER_ROOT)


class ShaderCopy(os.PathLike):
    """A private copy of ``shaders/`` to break on purpose: every GPU-vs-CPU check must be seen to fail."""

    def __init__(self, root: Path) -> None:
        self.root = root

    def __fspath__(self) -> str:
        return str(self.root)

    def __truediv__(self, other: str) -> Path:
        return self.root / other

    def edit(self, relpath: str, old: str, new: str, count: int = -1) -> ShaderLibrary:
        """Replace ``old`` (which must be there) by ``new`` in one file; a library over the copy."""
        f = self.root / relpath
        text = f.read_text()
        assert old in text, f"{relpath} no longer contains {old!r}: update the breakage test"
        f.write_text(text.replace(old, new, count))
        return ShaderLibrary(self.root)


@pytest.fixture
def broken_shaders(tmp_path) -> ShaderCopy:
    root = tmp_path / "shaders"
    shutil.copytree(SHADER_ROOT, root, ignore=shutil.ignore_patterns("__pycache__", "*.py"))
    return ShaderCopy(root)


@pytest.fixture(scope="session")
def xdisplay():
    """An X display for windowed tests: the existing one, or a private Xvfb started here."""
    if os.environ.get("DISPLAY"):
        yield os.environ["DISPLAY"]
        return
    try:
        proc, display = start_xvfb(base=100)
    except FileNotFoundError:
        pytest.skip("no DISPLAY and no Xvfb (apt-get install -y xvfb; .ci/run installs it)")
    os.environ["DISPLAY"] = display
    try:
        yield display
    finally:
        proc.terminate()
        proc.wait(5)
        os.environ.pop("DISPLAY", None)


# --- the window (tests/window_harness.py): one App per test module that asks for it -----------------
@pytest.fixture(scope="module")
def env(xdisplay, tmp_path_factory):
    root = tmp_path_factory.mktemp("appdemos")
    package = f"cglab_app_{uuid.uuid4().hex[:8]}"
    shutil.copytree(DATA / "pkg", root / "pkgs" / package)  # own folder: see tests/test_reload.py
    shutil.copytree(DATA / "shaders", root / "shaders")
    sys.path.insert(0, str(root / "pkgs"))
    from viewer.app import App, AppConfig
    from viewer.ui.probe import ItemProbe

    clock = FakeClock()
    config = AppConfig(demo="tiny", size=(1280, 720), vsync=False, shots_dir=root / "shots",
                       presets_dir=root / "presets", demo_package=package, shader_root=root / "shaders",
                       clock=clock)
    with _WindowCurrent() as guard:
        app = App(config, probe=ItemProbe())
        guard.app = app
        drv = Driver(app)
        drv.clock = clock
        drv.frames(4)  # the catalogue of demos is read on the third frame
    try:
        yield drv, root
    finally:
        parked = _EGLCurrent().__enter__()
        app.window.glfw.make_context_current(app.window.handle)
        app.close()  # destroys the window and its context: nothing is current afterwards
        parked.__exit__()
        sys.path.remove(str(root / "pkgs"))
        for name in [m for m in sys.modules if m.startswith(package)]:
            del sys.modules[name]


@pytest.fixture
def drv(env):
    d, _ = env
    with _WindowCurrent(d.app):
        app = d.app
        if app.live.demo_id != "tiny":
            app.switch("tiny")
        app.hide_ui = False
        app.reference.open = False
        app.lecture.start(app.live, None)
        app.live.replace_values(app.live.demo_cls.schema.defaults())
        d.frames(2)
        yield d
