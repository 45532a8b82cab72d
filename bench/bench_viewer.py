"""Viewer benchmarks: figures, not pass/fail.

    .venv/bin/python bench/bench_viewer.py [--edits 10] [--frames 120]

Measures, on whatever machine runs it (starting a private Xvfb when there is no DISPLAY):

- cold start to first frame: ``cglab run projection`` (windowed) from process spawn to the
  "first frame" line it prints after its first swap, and ``cglab shot projection`` (headless)
  from spawn to exit;
- shader-edit-to-new-frame and module-edit-to-new-frame latency through the real watcher in the
  real window: a copy of the projection demo and of ``shaders/`` in a temporary folder is edited
  (one constant each time) and the time from the write to the end of the first frame drawn
  with the new code is taken (median over ``--edits`` edits);
- frame time of the projection demo at 1280×720 with the full UI against a bare glfw +
  moderngl window drawing the same demo with no imgui at all (over its whole window, and into
  the app's view rectangle), with the UI still (its pixels kept) and redrawn every frame; both
  windows live in this process and their frames alternate, so load from other processes
  affects both alike;
- peak memory (``resource.getrusage``) of this process and of the ``cglab`` children.

Goals (from the issue): first frame ≤ 1.0 s, shader reload ≤ 100 ms median, module reload
≤ 300 ms median, UI overhead ≤ 5 ms per frame at 720p on llvmpipe; issue 16: full UI ÷ bare ≤ 1.25.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from viewer.xvfb import start_xvfb  # noqa: E402  (after the path insert for an uninstalled checkout)


def _cglab() -> list[str]:
    exe = Path(sys.executable).with_name("cglab")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "viewer"]


def ensure_display() -> subprocess.Popen | None:
    """Use $DISPLAY, or start a private Xvfb (Debian's xvfb) for the windowed parts."""
    if os.environ.get("DISPLAY"):
        return None
    try:
        proc, display = start_xvfb(base=500)
    except FileNotFoundError as exc:
        sys.exit(f"no DISPLAY and {exc}")
    os.environ["DISPLAY"] = display
    return proc


def user_env() -> dict[str, str]:
    """The environment a user's shell has: bytecode caching on (some sandboxes and CI images set
    PYTHONDONTWRITEBYTECODE, which makes every start compile cglab's ~60 modules, ~0.1-0.3 s)."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def cold_start_windowed(runs: int, workdir: Path) -> tuple[list[float], list[float]]:
    """Seconds from spawn to the first frame; and the app's own figure (App() to first frame). One
    start first, not counted, writes the bytecode caches a user's second start finds."""
    spawn_to_frame, in_app = [], []
    for i in range(runs + 1):
        t0 = time.perf_counter()
        proc = subprocess.Popen([*_cglab(), "run", "projection", "--frames", "2", "--shots-dir", str(workdir)],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=workdir,
                                env=user_env())
        for line in proc.stdout:
            if "first frame" in line and i > 0:
                spawn_to_frame.append(time.perf_counter() - t0)
                m = re.search(r"first frame (\d+) ms", line)
                if m:
                    in_app.append(int(m.group(1)) / 1000)
                break
        proc.wait(60)
    return spawn_to_frame, in_app


def cold_start_headless(runs: int, workdir: Path) -> list[float]:
    out = []
    for i in range(runs):
        t0 = time.perf_counter()
        subprocess.run([*_cglab(), "shot", "projection", "--out", str(workdir / f"shot{i}.png")],
                       check=True, capture_output=True, cwd=workdir, timeout=120, env=user_env())
        out.append(time.perf_counter() - t0)
    return out


def copy_demos(root: Path) -> tuple[Path, Path]:
    """Every demo and every shader, copied so they can be edited; returns (projection's scene module, shaders).

    The copy is a package named ``demos`` first on ``sys.path`` (demo packages import their
    modules as ``demos.<id>.…``), so this process loads and watches the copy, never the checkout."""
    pkgs = root / "pkgs"
    pkgs.mkdir(parents=True)
    shutil.copytree(REPO / "demos", pkgs / "demos", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(REPO / "shaders", root / "shaders", ignore=shutil.ignore_patterns("__pycache__", "*.py"))
    if "demos" in sys.modules:
        raise SystemExit("benchmark: 'demos' was imported before the copy; import order changed")
    sys.path.insert(0, str(pkgs))
    return pkgs / "demos" / "projection" / "reference.py", root / "shaders"


def edit_latency(app, path: Path, edits: int, kind: str) -> list[float]:
    """Append a numbered comment to ``path`` ``edits`` times (a save the watcher sees, whatever the
    file holds today); seconds from each write until a frame drawn with the reloaded code is done."""
    text = path.read_text()
    comment = "#" if path.suffix == ".py" else "//"
    lat = []
    for i in range(edits):
        for _ in range(5):  # settle between edits
            app.step()
        n = len(app.live.records)
        path.write_text(f"{text}\n{comment} benchmark edit {i}\n")
        t0 = time.perf_counter()
        deadline = t0 + 10
        while time.perf_counter() < deadline:
            app.step()
            app.ctx.screen.read(viewport=(0, 0, 1, 1))  # the frame is really drawn
            if len(app.live.records) > n:
                rec = app.live.records[-1]
                if rec.kind == kind and rec.ok:
                    lat.append(time.perf_counter() - t0)
                else:
                    print(f"  {kind} reload failed: {rec.line()}")
                break
        time.sleep(0.02)
    path.write_text(text)
    return lat


def frame_times(app, frames: int, in_view: bool = False, before=None) -> tuple[list[float], list[float]]:
    """Alternate frames of the full app and of a bare glfw + moderngl window drawing the same demo:
    over the whole window, or (``in_view``) into the app's view rectangle, the same pixels the app's
    demo draws, so that the difference is the UI alone."""
    import glfw
    import moderngl

    from viewer.demo import Frame
    from viewer.render import instantiate

    win = glfw.create_window(1280, 720, "bare", None, None)
    glfw.make_context_current(win)
    glfw.swap_interval(0)
    bare_ctx = moderngl.create_context(require=330)
    inst = instantiate(bare_ctx, app.live.demo_cls, app.live.shaders, app.live.values.copy())
    camera = app.live.demo_cls.new_camera()
    full, bare = [], []
    try:
        for i in range(frames + 10):
            glfw.make_context_current(win)
            t = time.perf_counter()
            glfw.poll_events()
            fb = glfw.get_framebuffer_size(win)
            bare_ctx.screen.use()
            bare_ctx.screen.clear(0.07, 0.075, 0.09, 1.0, depth=1.0)
            vp = app.layout.view_viewport() if in_view else None
            inst.demo.render(Frame(ctx=bare_ctx, target=bare_ctx.screen, size=fb, camera=camera,
                                   time=time.perf_counter(), viewport=vp))
            glfw.swap_buffers(win)
            bare_ctx.screen.read(viewport=(0, 0, 1, 1))
            if i >= 10:
                bare.append(time.perf_counter() - t)
            glfw.make_context_current(app.window.handle)
            if before is not None:
                before(i)
            t = time.perf_counter()
            app.step()
            app.ctx.screen.read(viewport=(0, 0, 1, 1))
            if i >= 10:
                full.append(time.perf_counter() - t)
    finally:
        glfw.make_context_current(win)
        inst.release()
        bare_ctx.release()
        glfw.destroy_window(win)
        glfw.make_context_current(app.window.handle)
    return full, bare


def ui_frame_times(app, frames: int) -> None:
    """The full app against the bare window: with the UI still (its pixels kept, viewer/ui/reuse.py),
    and with the UI drawn every frame (what a frame costs while the user works the panels), the bare
    window drawing the demo over the whole window and into the app's view rectangle."""
    panels = app.panels
    io = app.imgui.get_io()

    def scroll(side: str):  # the pointer over a sidebar, the wheel turning: that sidebar changes each frame
        def before(i: int) -> None:
            r = getattr(app.layout, side)
            io.add_mouse_pos_event(r.x + r.w / 2, r.y + r.h / 2)
            io.add_mouse_wheel_event(0.0, -1.0 if i % 6 < 3 else 1.0)
        return before

    regimes = (("UI still (panels' pixels kept)", True, None),
               ("the controls (left) scrolled every frame", True, scroll("left")),
               ("the notes (right) scrolled every frame", True, scroll("right")),
               ("UI drawn in full every frame", False, None))
    for what, enabled, before in regimes:
        panels.enabled = enabled
        for in_view in (False, True):
            counts0 = (panels.kept, panels.partial, panels.full)
            full, bare = frame_times(app, frames, in_view, before)
            mf, mb = statistics.median(full), statistics.median(bare)
            now = (panels.kept, panels.partial, panels.full)
            kept, part, whole = (a - b for a, b in zip(now, counts0, strict=True))
            where = "bare draws into the view's rectangle" if in_view else "bare draws over the whole window"
            print(f"  {what}, {where}:")
            print(f"    full UI (panels, notes, menu): {ms(full)}; frames kept {kept}, one region redrawn {part}, "
                  f"all {whole} (probe: {panels.state})")
            print(f"    bare glfw + moderngl:          {ms(bare)}")
            print(f"    ratio full / bare: {mf / mb:.2f}; UI overhead {(mf - mb) * 1000:.1f} ms per frame")
    panels.enabled = True


def convergence(app, demo: str, orbit_frames: int = 20) -> tuple[float, float]:
    """Orbit ``demo`` as a drag would for ``orbit_frames`` frames, stop, and time until the frame budget's
    full-resolution frame is on screen; returns (seconds to converge, median ms of the orbit frames)."""
    app.switch(demo)
    for _ in range(5):
        app.step()
    orbit = []
    for _ in range(orbit_frames):
        app.orbit_step()
        t = time.perf_counter()
        app.step()
        app.ctx.screen.read(viewport=(0, 0, 1, 1))
        orbit.append(time.perf_counter() - t)
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 30:
        app.step()
        app.ctx.screen.read(viewport=(0, 0, 1, 1))
        if app.budget.refined:
            break
    return time.perf_counter() - t0, statistics.median(orbit) * 1000


def ms(xs: list[float]) -> str:
    if not xs:
        return "n/a"
    lo, hi = min(xs) * 1000, max(xs) * 1000
    return f"median {statistics.median(xs) * 1000:.1f} ms (min {lo:.1f}, max {hi:.1f}, n={len(xs)})"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--edits", type=int, default=10)
    ap.add_argument("--frames", type=int, default=120)
    ap.add_argument("--starts", type=int, default=5)
    args = ap.parse_args()
    xvfb = ensure_display()
    tmp = Path(tempfile.mkdtemp(prefix="cglab-bench-"))
    try:
        print(f"cglab viewer benchmark, {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f}, "
              f"DISPLAY={os.environ['DISPLAY']}")
        print("\n[cold start] (goal: first frame <= 1.0 s)")
        spawn, in_app = cold_start_windowed(args.starts, tmp)
        print(f"  cglab run projection, spawn -> first frame:  {ms(spawn)}")
        print(f"    of which App() -> first frame (in-app):     {ms(in_app)}")
        print(f"  cglab shot projection (headless), spawn -> exit: {ms(cold_start_headless(args.starts, tmp))}")

        module, shader_root = copy_demos(tmp)
        from viewer.app import App, AppConfig

        app = App(AppConfig(demo="projection", size=(1280, 720), vsync=False,
                            shader_root=shader_root, shots_dir=tmp / "shots", presets_dir=tmp / "presets"))
        try:
            for _ in range(10):
                app.step()
            print(f"\n[hot reload through the real watcher ({app.hot.watcher.backend}), in the window]")
            frag = shader_root / "projection" / "scene.frag"
            lat = edit_latency(app, frag, args.edits, "shader")
            print(f"  shader edit -> new frame (goal <= 100 ms):  {ms(lat)}")
            lat = edit_latency(app, module, args.edits, "module")
            print(f"  module edit -> new frame (goal <= 300 ms):  {ms(lat)}")

            print(f"\n[frame time at 1280x720, projection demo; {args.frames} alternating frames each]"
                  " (goal: full / bare <= 1.25)")
            ui_frame_times(app, args.frames)
            app.hide_ui = True
            hidden, bare2 = frame_times(app, max(args.frames // 2, 20))
            print(f"  panels hidden (lecture mode):   {ms(hidden)}  vs bare {ms(bare2)}")
            app.hide_ui = False
            print("\n[frame budget at 1280x720: orbit as a drag does, stop, time to the full-resolution frame]"
                  " (goals: >= 20 fps orbiting, converged <= 1.5 s)")
            for demo in ("transfer_function", "ray_tracing"):
                runs = [convergence(app, demo) for _ in range(3)]
                print(f"  {demo:18s} orbit median {statistics.median(r[1] for r in runs):6.1f} ms per frame, "
                      f"converged {statistics.median(r[0] for r in runs):.2f} s after the last input "
                      f"(runs: {', '.join(f'{r[0]:.2f}' for r in runs)})")
        finally:
            app.close()
        peak_self = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        peak_child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
        print("\n[peak memory (max RSS)]")
        print(f"  this process (window, UI, projection demo, reloads): {peak_self:.0f} MiB")
        print(f"  largest cglab child (run / shot):                    {peak_child:.0f} MiB")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
        if xvfb is not None:
            xvfb.terminate()
    return 0


if __name__ == "__main__":
    sys.exit(main())
