"""Hot reload, headless and in-process: the real watcher, the real registry and shader library, a
tiny demo (tests/data/reload_demo) copied into a temporary folder and edited while frames are
pumped. Checks pixels, kept parameters, errors as ``file:line`` of the edited file (an included
GLSL file, a Python SyntaxError, an exception in render or setup), recovery over several
edit/fix cycles, and a flat count of live GL objects over 100 reloads."""

from __future__ import annotations

import ctypes
import gc
import os
import shutil
import sys
import time
import uuid
import weakref
from pathlib import Path

import numpy as np
import pytest

from viewer.demo import Frame
from viewer.gl import Target, collect_gl_garbage, home_framebuffer, release_failed_programs
from viewer.registry import Registry
from viewer.reloading import HotReload
from viewer.session import LiveDemo
from viewer.shaders import ShaderLibrary
from viewer.watch import FileWatcher, is_watched_name

DATA = Path(__file__).resolve().parent / "data" / "reload_demo"

pytestmark = pytest.mark.timeout(120)


class Env:
    """A copied demo package + shader folder, a LiveDemo on it and the real watcher."""

    def __init__(self, root: Path, ctx) -> None:
        self.ctx = ctx
        home_framebuffer(ctx)  # made once per context on first need; not a per-reload object
        self.package = f"cglab_reload_{uuid.uuid4().hex[:10]}"
        # the package sits in its own folder on sys.path: a bare "shaders" folder next to it would
        # shadow cglab's own shaders package as a namespace package
        shutil.copytree(DATA / "pkg", root / "pkgs" / self.package)
        shutil.copytree(DATA / "shaders", root / "shaders")
        self.module = root / "pkgs" / self.package / "tiny.py"
        self.tint = root / "shaders" / "common" / "tint.glsl"
        self.frag = root / "shaders" / "tiny" / "tiny.frag"
        self.live = LiveDemo(ctx, Registry(package=self.package), ShaderLibrary(root / "shaders"))
        assert self.live.load("tiny"), self.live.fault
        self.hot = HotReload(self.live, FileWatcher(self.live.roots))
        self.hot.watcher.start()
        self.target = Target(ctx, (16, 16))

    def pixel(self) -> tuple[int, int, int] | None:
        """The centre pixel of a fresh frame, or None when the demo could not draw."""
        frame = Frame(ctx=self.ctx, target=self.target.fbo, size=self.target.size, camera=self.live.camera)
        frame.use()
        self.target.fbo.clear(0, 0, 0, 1)
        if not self.live.render(frame):
            return None
        return tuple(int(c) for c in self.target.read()[8, 8])

    def edit(self, path: Path, old: str, new: str) -> None:
        text = path.read_text()
        assert old in text, f"{old!r} not in {path.name}"
        path.write_text(text.replace(old, new, 1))

    def wait_reload(self, timeout: float = 5.0) -> list:
        """Pump frames until the watcher delivered a change and the live demo applied it."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            got = self.hot.pump()
            if got:
                return got
            time.sleep(0.003)
        raise AssertionError("no reload within the timeout")

    def close(self) -> None:
        self.hot.close()
        self.live.close()
        self.target.release()


@pytest.fixture
def env(tmp_path, ctx):
    old_gc = ctx.gc_mode
    ctx.gc_mode = "context_gc"
    (tmp_path / "pkgs").mkdir()
    sys.path.insert(0, str(tmp_path / "pkgs"))
    e = Env(tmp_path, ctx)
    try:
        yield e
    finally:
        e.close()
        sys.path.remove(str(tmp_path / "pkgs"))
        for name in [m for m in sys.modules if m == e.package or m.startswith(e.package + ".")]:
            del sys.modules[name]
        collect_gl_garbage(ctx)
        ctx.gc_mode = old_gc


def line_of(path: Path, start: str) -> int:
    """1-based number of the first line of ``path`` that starts (after indentation) with ``start``."""
    for i, line in enumerate(path.read_text().splitlines(), start=1):
        if line.strip().startswith(start):
            return i
    raise AssertionError(f"no line starting with {start!r} in {path}")


def set_green(path: Path, green: object) -> None:
    lines = path.read_text().splitlines(keepends=True)
    lines[line_of(path, "GREEN = ") - 1] = f"GREEN = {green}\n"
    path.write_text("".join(lines))


def close_to(px, rgb, tol: int = 2) -> bool:
    return px is not None and all(abs(a - round(b * 255)) <= tol for a, b in zip(px, rgb, strict=True))


def test_shader_edit_recompiles_in_place_and_keeps_values(env):
    assert close_to(env.pixel(), (0.5, 0.25, 0.5))
    assert env.live.set_values({"red": 1.0}) is None
    demo = env.live.demo
    env.edit(env.tint, "vec3(1.0, 1.0, 0.5)", "vec3(1.0, 1.0, 1.0)")
    recs = env.wait_reload()
    assert [r.kind for r in recs] == ["shader"] and recs[0].ok, recs
    assert "tint.glsl" in recs[0].what
    assert env.live.demo is demo, "a shader edit recompiles programs; it does not rebuild the demo"
    assert close_to(env.pixel(), (1.0, 0.25, 1.0))
    assert env.live.values["red"] == 1.0


def test_broken_include_reports_the_included_file_and_recovers(env, ctx):
    import gc

    before = env.pixel()
    gc.collect()  # what earlier tests in this worker left (dropped objects, programs of failed
    collect_gl_garbage(ctx)  # compiles: a mutation test's) is freed now, not during this census
    release_failed_programs(ctx)
    census, limit = _gl_census(ctx)
    for cycle, blue in enumerate((0.2, 0.6, 0.9, 0.4)):
        env.edit(env.tint, "return vec3(", "return undefined_name + vec3(")
        recs = env.wait_reload()
        assert not recs[-1].ok
        fault = env.live.fault
        assert fault is not None and fault.stage == "shader", fault
        assert fault.location == "shaders/common/tint.glsl:3", fault
        assert "undefined_name" in fault.message, fault
        assert env.pixel() == before, "the last good program keeps drawing"
        text = env.tint.read_text().replace("return undefined_name + vec3(", "return vec3(")
        env.tint.write_text(text.replace(text[text.index("vec3(1.0, 1.0, "):text.index(");")],
                                         f"vec3(1.0, 1.0, {blue}"))
        recs = env.wait_reload()
        assert recs[-1].ok, recs
        assert env.live.fault is None, f"cycle {cycle}: error state stuck after the fix"
        before = env.pixel()
        assert close_to(before, (0.5, 0.25, blue)), (cycle, before)
    gc.collect()
    collect_gl_garbage(ctx)
    assert _gl_census(ctx, limit)[0] == census, "failed compiles must not leak programs or shaders"


def test_python_syntax_error_keeps_last_good_version_and_recovers(env):
    env.live.set_values({"red": 0.8})
    first = env.live.demo
    green_line = line_of(env.module, "GREEN = ")
    for cycle, green in enumerate((0.1, 0.3, 0.7)):
        good = env.pixel()
        text = env.module.read_text()
        env.module.write_text(text.replace("\nGREEN = ", "\nGREEN = 1 +* ", 1))
        recs = env.wait_reload()
        assert recs[-1].kind == "module" and not recs[-1].ok
        fault = env.live.fault
        assert fault.stage == "import" and fault.message.startswith("SyntaxError"), fault
        assert fault.location == f"{env.package}/tiny.py:{green_line}", fault
        assert env.pixel() == good, "the old instance keeps running"
        set_green(env.module, green)
        recs = env.wait_reload()
        assert recs[-1].ok and env.live.fault is None, (cycle, recs, env.live.fault)
        assert close_to(env.pixel(), (0.8, green, 0.5)), cycle
        assert env.live.values["red"] == 0.8, "parameters survive the reload"
    assert env.live.demo is not first, "a module reload builds a new instance"


def test_exception_in_render_after_a_reload_keeps_the_last_good_version(env):
    """The blanked-view bug: an edit that imports and sets up fine but raises in ``render`` (e.g.
    ``self.values`` -> ``self.valuez``) used to reload "ok" and then show nothing. The reloaded
    instance is on probation until it draws a frame; failing that, the last good one draws on."""
    k_line = line_of(env.module, "k = v.gain")
    good = env.pixel()
    first = env.live.demo
    for cycle in range(3):
        env.edit(env.module, "k = v.gain * (0.5 if v.dim else 1.0)", "k = v.gain * (0.5 if v.dim else 1.0) / 0")
        recs = env.wait_reload()
        assert recs[-1].ok, "the module imports and sets up fine; only render fails"
        assert env.pixel() == good, "the last good version keeps drawing"
        fault = env.live.fault
        assert fault.stage == "render" and fault.message.startswith("ZeroDivisionError"), fault
        assert fault.location == f"{env.package}/tiny.py:{k_line}", fault
        assert "Traceback" in fault.detail
        assert not env.live.paused and env.live.demo is first, "the old instance is back"
        assert env.live.records[-1].ok is False and "last good version" in env.live.records[-1].message
        assert env.pixel() == good
        env.edit(env.module, " / 0", f" * {1.0 - 0.1 * cycle}")
        env.wait_reload()
        assert close_to(env.pixel(), (0.5 * (1 - 0.1 * cycle), 0.25 * (1 - 0.1 * cycle), 0.5 * (1 - 0.1 * cycle)))
        assert env.live.fault is None and not env.live.paused
        first = env.live.demo
        env.edit(env.module, f" * {1.0 - 0.1 * cycle}", "")
        env.wait_reload()
        good = env.pixel()
        first = env.live.demo


def test_exception_in_render_without_a_good_version_pauses(env):
    """With nothing good to fall back to (a parameter the code cannot draw), the demo pauses."""
    env.edit(env.module, "k = v.gain * (0.5 if v.dim else 1.0)", "k = v.gain * (0.5 if v.dim else 1.0) / v.gain")
    env.wait_reload()
    assert env.pixel() is not None
    assert env.live.set_values({"gain": 0.0}) is None
    assert env.pixel() is None and env.live.paused and env.live.fault.stage == "render"
    assert env.live.set_values({"gain": 0.5}) is None, "a parameter change lets it try again"
    assert env.pixel() is not None and env.live.fault is None


def test_a_shared_framework_module_reloads_the_demo_that_uses_it(tmp_path, ctx):
    """Shared code lives in the framework (viewer/), not in another demo: saving a shared module
    re-imports it and rebuilds the running demo on it; any other framework file says "restart"."""
    (tmp_path / "pkgs").mkdir()
    fw = tmp_path / "pkgs" / f"fw_{uuid.uuid4().hex[:8]}"
    fw.mkdir()
    (fw / "__init__.py").write_text("")
    (fw / "palette.py").write_text("RED = 0.5\n")
    (fw / "core.py").write_text("X = 1\n")
    package = f"cglab_shared_{uuid.uuid4().hex[:8]}"
    shutil.copytree(DATA / "pkg", tmp_path / "pkgs" / package)
    shutil.copytree(DATA / "shaders", tmp_path / "shaders")
    tiny = tmp_path / "pkgs" / package / "tiny.py"
    text = tiny.read_text().replace("GREEN = 0.25\n", f"GREEN = 0.25\nfrom {fw.name} import palette\n")
    tiny.write_text(text.replace("u_color=(v.red * k,", "u_color=(palette.RED * k,"))
    sys.path.insert(0, str(tmp_path / "pkgs"))
    home_framebuffer(ctx)
    live = LiveDemo(ctx, Registry(package=package), ShaderLibrary(tmp_path / "shaders"),
                    framework_dir=fw, shared_modules=frozenset({f"{fw.name}.palette"}))
    target = Target(ctx, (8, 8))
    try:
        assert live.load("tiny"), live.fault

        def red() -> int:
            frame = Frame(ctx=ctx, target=target.fbo, size=target.size, camera=live.camera)
            assert live.render(frame)
            return int(target.read()[4, 4, 0])

        assert red() == 128
        (fw / "palette.py").write_text("RED = 1.0\n")
        recs = live.apply([fw / "palette.py"])
        assert recs and recs[-1].ok, recs
        assert red() == 255, "the demo was rebuilt on the edited shared module"
        (fw / "core.py").write_text("X = 2\n")
        recs = live.apply([fw / "core.py"])
        assert recs and not recs[0].ok and "restart" in recs[0].message, recs
        assert red() == 255 and live.fault is None, "a framework file only logs; the demo runs on"
    finally:
        target.release()
        live.close()
        sys.path.remove(str(tmp_path / "pkgs"))
        for name in [m for m in sys.modules if m.startswith((package, fw.name))]:
            del sys.modules[name]


def test_exception_in_setup_keeps_the_old_instance(env):
    old = env.live.demo
    good = env.pixel()
    n_objects = len(old.gl)
    setup = "    def setup(self) -> None:\n"
    raise_line = line_of(env.module, "def setup") + 1
    env.edit(env.module, setup, setup + "        raise ValueError('no')\n")
    recs = env.wait_reload()
    assert not recs[-1].ok
    fault = env.live.fault
    assert fault.stage == "setup" and fault.location == f"{env.package}/tiny.py:{raise_line}", fault
    assert env.live.demo is old and env.pixel() == good and len(old.gl) == n_objects
    env.edit(env.module, "        raise ValueError('no')\n", "")
    env.wait_reload()
    assert env.live.fault is None and env.live.demo is not old
    assert env.pixel() == good


def test_shader_fix_after_failed_module_reload_applies_the_module_too(env):
    """A module edit whose setup fails on a broken shader must come in once the shader is fixed."""
    env.edit(env.tint, "return vec3(", "return oops + vec3(")
    env.wait_reload()
    assert env.live.fault.stage == "shader"
    env.edit(env.module, "GREEN = 0.25", "GREEN = 0.75")
    env.wait_reload()
    assert env.live.fault.stage == "setup" and env.live.fault.location == "shaders/common/tint.glsl:3"
    env.edit(env.tint, "return oops + vec3(", "return vec3(")
    recs = env.wait_reload()
    assert recs[-1].kind == "module" and recs[-1].ok
    assert close_to(env.pixel(), (0.5, 0.75, 0.5))


def test_schema_change_carries_every_value_that_still_fits(env):
    assert env.live.set_values({"red": 0.9, "gain": 0.3, "dim": True}) is None
    text = env.module.read_text()
    text = text.replace("import Bool, Float, Schema", "import Bool, Float, Int, Schema")
    text = text.replace('Float("gain", 1.0, "Multiplies every channel", lo=0.0, hi=1.0)',
                        'Int("gain", 1, "Multiplies every channel", lo=0, hi=4)')
    text = text.replace('Bool("dim", False, "Halve the colour")', 'Bool("dark", False, "Halve the colour")')
    text = text.replace("v.dim", "v.dark")
    env.module.write_text(text)
    recs = env.wait_reload()
    assert recs[-1].ok, env.live.fault
    v = env.live.values
    assert v["red"] == 0.9 and v["gain"] == 1 and v["dark"] is False and "dim" not in list(v)
    assert "gain" in recs[-1].message


def test_rapid_same_size_edits_are_each_picked_up(env):
    """Edits within one second that keep the file size must not re-import stale bytecode."""
    for green in ("0.35", "0.45", "0.55", "0.65"):
        set_green(env.module, green)
        env.wait_reload()
        assert close_to(env.pixel(), (0.5, float(green), 0.5)), green


def _gl_census(ctx, probe_limit: int = 0) -> tuple[dict[str, int], int]:
    """Live GL object names of each kind, asked of the driver (``glIs*`` over every id in use, at least up
    to ``probe_limit``), and the highest id asked about."""
    egl = ctypes.CDLL("libEGL.so.1")
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    # a program deleted while current lives on until another is made current: unbind first
    ctypes.CFUNCTYPE(None, ctypes.c_uint)(egl.eglGetProcAddress(b"glUseProgram"))(0)
    create_shader = ctypes.CFUNCTYPE(ctypes.c_uint, ctypes.c_uint)(egl.eglGetProcAddress(b"glCreateShader"))
    delete_shader = ctypes.CFUNCTYPE(None, ctypes.c_uint)(egl.eglGetProcAddress(b"glDeleteShader"))
    shader = create_shader(0x8B31)  # a fresh name: above every program and shader name in use
    delete_shader(shader)
    # every kind has its own names: a fresh one of each, or an old texture above the buffers' and shaders'
    # names (left by an earlier test in this worker) is missed by the first count and found by the second
    probe = ctx.buffer(reserve=4)
    fbo = ctx.simple_framebuffer((1, 1))  # a renderbuffer (its colour) and the framebuffer itself
    tex = ctx.texture((1, 1), 4)
    limit = max(probe.glo, shader, fbo.glo, *(a.glo for a in fbo.color_attachments), tex.glo, probe_limit) + 256
    for obj in (probe, fbo, *fbo.color_attachments, fbo.depth_attachment, tex):
        obj.release()
    out = {}
    for name in ("glIsBuffer", "glIsTexture", "glIsProgram", "glIsShader", "glIsVertexArray",
                 "glIsFramebuffer", "glIsRenderbuffer", "glIsSampler"):
        fn = ctypes.CFUNCTYPE(ctypes.c_ubyte, ctypes.c_uint)(egl.eglGetProcAddress(name.encode()))
        out[name] = sum(fn(i) for i in range(1, limit))
    return out, limit


def test_hundred_reloads_leave_the_gl_object_count_flat(env, ctx):
    first = weakref.ref(env.live.demo)
    assert env.pixel() is not None
    text = env.module.read_text()
    env.module.write_text(text.replace("GREEN = 0.25", "GREEN = 0.26"))  # one reload before counting: what
    env.live.apply([env.tint])  # is made once on first use (a cache) is not a leak; a leak grows with each
    assert env.live.apply([env.module])[-1].ok
    assert env.pixel() is not None  # the new instance's first frame: the old one is let go
    gc.collect()
    collect_gl_garbage(ctx)
    baseline, baseline_limit = _gl_census(ctx)
    n_res = len(env.live.instance.gl)
    for i in range(100):
        env.module.write_text(text.replace("GREEN = 0.25", f"GREEN = {0.25 + (i % 7) / 100:.2f}"))
        if i % 10 == 5:  # and a shader edit now and then
            env.tint.write_text(env.tint.read_text().replace("0.5", "0.6") if i % 20 == 5
                                else env.tint.read_text().replace("0.6", "0.5"))
            env.live.apply([env.tint])
        recs = env.live.apply([env.module])
        assert recs and recs[-1].ok, (i, env.live.fault)
        if i % 10 == 0:
            assert env.pixel() is not None
    assert env.pixel() is not None
    gc.collect()
    collect_gl_garbage(ctx)
    assert len(ctx.objects) == 0
    assert len(env.live.instance.gl) == n_res
    after, _ = _gl_census(ctx, probe_limit=baseline_limit)
    assert after == baseline, f"GL objects grew over 100 reloads: {baseline} -> {after}"
    assert first() is None, "the first instance is still referenced after 100 reloads"


# --- the watcher on its own ---------------------------------------------------------------------

@pytest.fixture
def watched(tmp_path):
    (tmp_path / "a.frag").write_text("one\n")
    (tmp_path / "m.py").write_text("x = 1\n")
    w = FileWatcher([tmp_path])
    w.start()
    yield tmp_path, w
    w.stop()


def _settle(w: FileWatcher, seconds: float = 0.3) -> list[Path]:
    """Everything the watcher reports within ``seconds``."""
    end = time.monotonic() + seconds
    got: list[Path] = []
    while time.monotonic() < end:
        got += w.poll()
        time.sleep(0.005)
    return got


def test_watcher_reports_a_real_change_once(watched):
    root, w = watched
    (root / "a.frag").write_text("two\n")
    assert w.wait(3.0) == [root / "a.frag"]
    assert _settle(w) == []


def test_watcher_ignores_touch_and_identical_content(watched):
    root, w = watched
    os.utime(root / "a.frag", None)
    (root / "m.py").write_text("x = 1\n")
    assert _settle(w, 0.4) == []


def test_watcher_coalesces_a_burst_of_writes(watched):
    root, w = watched
    for i in range(5):
        with open(root / "a.frag", "a") as f:  # several writes, no close between some of them
            f.write(f"line {i}\n")
            f.flush()
    assert _settle(w, 0.5) == [root / "a.frag"]


def test_watcher_handles_atomic_save_by_rename(watched):
    root, w = watched
    tmp = root / ".a.frag.tmp1234"
    tmp.write_text("renamed in\n")
    os.replace(tmp, root / "a.frag")
    assert _settle(w, 0.4) == [root / "a.frag"]


def test_watcher_handles_vims_backup_dance(watched):
    root, w = watched
    (root / "4913").write_text("")  # vim probes whether it may create files
    (root / "4913").unlink()
    os.rename(root / "m.py", root / "m.py~")  # backup by rename, then write a new file
    time.sleep(0.08)  # longer than the debounce: the watcher sees the file missing for a while
    (root / "m.py").write_text("x = 2\n")
    (root / "m.py~").unlink()
    got = _settle(w, 0.6)
    assert got == [root / "m.py"], got


def test_polling_fallback_sees_changes(tmp_path):
    (tmp_path / "a.glsl").write_text("one\n")
    with FileWatcher([tmp_path], polling=True, poll_interval=0.05) as w:
        assert w.backend == "polling"
        time.sleep(0.1)
        (tmp_path / "a.glsl").write_text("two\n")
        assert w.wait(3.0) == [tmp_path / "a.glsl"]


@pytest.mark.parametrize(("name", "watched_name"), [
    ("x.py", True), ("x.frag", True), ("x.glsl", True), (".x.py.swp", False), ("x.py~", False),
    ("4913", False), ("#x.py#", False), (".#x.py", False), ("x.pyc", False), ("x.txt", False)])
def test_watched_names(name, watched_name):
    assert is_watched_name(Path("/d") / name) is watched_name
    assert not is_watched_name(Path("/d/__pycache__/x.py"))


def test_unknown_shader_and_unrelated_files_do_not_disturb_the_demo(env):
    demo = env.live.demo
    other = env.tint.parent.parent / "other" / "x.frag"
    other.parent.mkdir()
    other.write_text("#version 330 core\nbroken\n")
    assert env.live.apply([other]) == []
    assert env.live.fault is None and env.live.demo is demo
    assert np.asarray(env.pixel()).size == 3


def test_other_demos_edit_is_picked_up_when_switching_to_it(env):
    swatch = env.module.with_name("swatch.py")
    demo = env.live.demo
    env.edit(swatch, 'title = "Swatch"', 'title = "Swatch, edited"')
    end = time.monotonic() + 5
    while "swatch" not in env.live.stale_ids and time.monotonic() < end:
        assert env.hot.pump() == [], "the running demo is not rebuilt for another demo's file"
        time.sleep(0.003)
    assert "swatch" in env.live.stale_ids and env.live.demo is demo
    assert env.live.load("swatch") and env.live.demo_cls.title == "Swatch, edited"
    assert env.live.load("tiny")


def test_demo_that_fails_to_import_opens_broken_and_comes_up_when_fixed(env):
    good = env.module.read_text()
    env.module.write_text(good.replace("class TinyDemo(Demo):", "class TinyDemo(Demo)"))
    env.wait_reload()
    assert env.live.load("swatch")
    assert not env.live.load("tiny")  # switching to the broken demo: the error, no instance
    assert env.live.demo is None and env.live.fault.stage == "import"
    assert env.pixel() is None
    env.module.write_text(good)
    recs = env.wait_reload()
    assert recs[-1].ok and env.live.demo_cls.id == "tiny"
    assert close_to(env.pixel(), (0.5, 0.25, 0.5))


def test_failing_info_is_shown_without_pausing_and_failing_changed_pauses(env):
    env.edit(env.module, "    def render(self, frame: Frame) -> None:",
             "    def info(self):\n        return {'x': 1 / 0}\n\n"
             "    def changed(self, names):\n        if 'dim' in names:\n            raise KeyError('dim')\n\n"
             "    def render(self, frame: Frame) -> None:")
    env.wait_reload()
    assert env.live.call("info", default=None, pause=False) is None
    assert env.live.fault.stage == "callback" and "info()" in env.live.fault.message
    assert not env.live.paused and env.pixel() is not None
    assert env.live.set_values({"dim": True}) is None
    assert env.live.paused and "changed()" in env.live.fault.message
    assert env.pixel() is None
    assert env.live.set_values({"red": 0.7}) is None  # a later change lets it try again
    assert not env.live.paused and env.pixel() is not None


def test_reload_now_rebuilds_the_demo_from_disk(env):
    demo = env.live.demo
    env.live.set_values({"red": 0.6})
    assert env.live.reload_now()
    assert env.live.demo is not demo and env.live.values["red"] == 0.6
    assert env.live.records[-1].kind == "module"


def test_shader_edit_reaches_the_old_instance_while_the_module_is_broken(env):
    env.edit(env.module, "\nGREEN = ", "\nGREEN = 1 +* ")
    env.wait_reload()
    assert env.live.fault.stage == "import"
    env.edit(env.tint, "vec3(1.0, 1.0, 0.5)", "vec3(1.0, 1.0, 1.0)")
    end = time.monotonic() + 5
    while not close_to(env.pixel(), (0.5, 0.25, 1.0)) and time.monotonic() < end:
        env.hot.pump()
        time.sleep(0.005)
    assert close_to(env.pixel(), (0.5, 0.25, 1.0)), "the running (old) instance recompiled the edited shader"
    assert env.live.fault.stage == "import", "the Python error is still shown"


def test_shared_helper_edit_marks_every_demo_stale(env):
    helper = env.module.with_name("_shared.py")
    helper.write_text("X = 1\n")
    env.live.load("swatch")
    env.live.load("tiny")
    helper.write_text("X = 2\n")
    recs = env.live.apply([helper])
    assert recs and recs[-1].kind == "module" and recs[-1].ok
    assert "swatch" in env.live.stale_ids


def test_a_bad_mesh_file_in_setup_says_to_pick_another_file(ctx, shaders, tmp_path):
    """A corrupt mesh is the user's input, not code to fix: the fault says what to do about it."""
    from viewer.errors import INPUT_HINT

    bad = tmp_path / "broken.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\n")  # a header cut short
    live = LiveDemo(ctx, Registry(), shaders)
    try:
        values = Registry().load("shading").schema.defaults()
        values.update({"mesh": "file", "mesh_file": str(bad)})
        assert not live.load("shading", values)
        fault = live.fault
        assert fault.stage == "setup" and "broken.ply" in fault.message, fault
        assert fault.hint == INPUT_HINT and "Pick another file" in fault.hint
        assert live.set_values({"mesh": "uv_sphere"}) is None  # the user picks another mesh ...
        assert live.demo is not None and live.fault is None, "... and the demo starts with it"
    finally:
        live.close()
