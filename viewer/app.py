"""The interactive viewer: one window, the demo in the middle, imgui panels around it, hot reload.

The demo draws through the same path as every headless caller: a :class:`viewer.demo.Frame`
whose ``target`` is the window's framebuffer and whose ``viewport`` is the 3D view (the area
the panels leave free, in framebuffer pixels), handed to ``demo.render`` (via
:class:`viewer.session.LiveDemo`, which catches what it raises). Each frame:

1. poll window events, then apply settled file changes (:class:`viewer.session.HotReload`) and
   a due reference-view evaluation — GL work between frames, on this thread;
2. build the UI (menu bar, sidebars, overlays) and read keys and the mouse;
3. render the demo into the view, take screenshots / recording frames of the view;
4. draw the UI over it, take "with UI" screenshots, swap.

Exceptions from demo code and from panels are caught per frame, shown, and the loop goes on.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from viewer.ui.chrome import Chrome
from viewer.ui.pacing import CALM_FRAMES, IDLE_WAIT, Pacing  # noqa: F401  (re-exported)

log = logging.getLogger("cglab.app")

DEFAULT_DEMO = "projection"  # the lecture tour starts here; the first demo by section otherwise


@dataclass
class AppConfig:
    """Everything ``cglab run`` decides; tests and benchmarks build one directly."""

    demo: str | None = None
    story: str | None = None
    step: int = 1  # the story step to start at, from 1
    sets: list[str] = field(default_factory=list)
    preset: str | None = None
    ui_scale: float | None = None
    size: tuple[int, int] = (1280, 720)
    fullscreen: bool = False
    shots_dir: Path | None = None  # default: ./cglab-shots
    presets_dir: Path | None = None  # default: ./cglab-presets
    frames: int | None = None  # stop after this many frames (smoke tests, benchmarks)
    vsync: bool = True
    visible: bool = True
    watch: bool = True
    polling: bool = False
    debounce: float = 0.05
    high_contrast: bool = False
    hide_ui: bool = False
    reference: bool = False  # open with the reference view (F3)
    print_timing: bool = False
    demo_package: str = "demos"  # where demos are found (tests use a copied package)
    idle: bool = True  # sleep when nothing changes (False: draw every frame, as benchmarks do)
    orbit: bool = False  # orbit the camera every frame as a drag would (--orbit; interaction mode on)
    frame_stats: bool = False  # after --frames N: one JSON line of frame times, render scale and idle CPU
    shader_root: Path | None = None  # default: cglab's shaders/ (viewer.paths.SHADER_ROOT)
    clock: Callable[[], float] = time.monotonic  # seconds; tests inject a fake clock instead of sleeping

    @classmethod
    def from_args(cls, args: Any) -> AppConfig:
        def get(name: str, default: Any = None) -> Any:
            return getattr(args, name, default)

        frames = get("frames")
        return cls(demo=get("demo"), story=get("story"), step=get("step", 1) or 1, sets=list(get("sets") or []),
                   preset=get("preset"),
                   ui_scale=get("ui_scale"), size=tuple(get("size") or (1280, 720)),
                   fullscreen=bool(get("fullscreen", False)), high_contrast=bool(get("large", False)),
                   reference=bool(get("reference", False)), orbit=bool(get("orbit", False)),
                   frame_stats=bool(get("frame_stats", False)),
                   shots_dir=Path(get("shots_dir")) if get("shots_dir") else None,
                   frames=frames, vsync=frames is None, print_timing=frames is not None,
                   polling=bool(get("poll", False)))


class App(Chrome, Pacing):
    """The viewer; ``step()`` runs one frame, ``run()`` until the window closes."""

    def __init__(self, config: AppConfig, probe: Any = None) -> None:
        self.t_start = time.perf_counter()
        from imgui_bundle import imgui

        from viewer.paths import SHADER_ROOT
        from viewer.registry import Registry
        from viewer.reloading import HotReload
        from viewer.session import LiveDemo
        from viewer.shaders import ShaderLibrary
        from viewer.ui import theme
        from viewer.ui.capture import Recorder
        from viewer.ui.context import UIContext
        from viewer.ui.lecture import Lecture
        from viewer.ui.panels import Catalog, NotesPanel
        from viewer.ui.params_panel import ParamsPanel
        from viewer.ui.presets import PresetPanel
        from viewer.ui.reference_view import ReferenceView
        from viewer.ui.view_input import ViewInput
        from viewer.window import Window

        self.imgui = imgui
        self.config = config
        cwd = Path.cwd()
        self.shots_dir = Path(config.shots_dir or cwd / "cglab-shots")
        self.registry = Registry(package=config.demo_package)
        demo_id, start = self._resolve_start()  # usage errors end here, before a window opens
        self.window = Window(config.size, "cglab", config.fullscreen, config.vsync, config.visible)
        self.ctx = self.window.ctx
        self.live = LiveDemo(self.ctx, self.registry, ShaderLibrary(config.shader_root or SHADER_ROOT, strict=False))
        self.ui = UIContext(probe=probe, high_contrast=config.high_contrast, clock=config.clock)
        self.ui.fonts = theme.load_fonts()
        self._apply_theme()
        self.catalog = Catalog(self.registry)
        self.lecture = Lecture()
        self.params = ParamsPanel()
        self.notes = NotesPanel()
        self.presets = PresetPanel(Path(config.presets_dir or cwd / "cglab-presets"))
        self.reference = ReferenceView()
        self.reference.open = config.reference
        self.view_input = ViewInput()
        from viewer.ui.budget import FrameBudget
        from viewer.ui.inspector import Inspector

        self.inspector = Inspector()
        self.budget = FrameBudget()
        from viewer.context import renderer_family
        from viewer.ui.reuse import PanelReuse

        self.panels = PanelReuse(software=renderer_family(self.ctx) in ("llvmpipe", "softpipe"))
        self.recorder = Recorder(self.shots_dir)
        self.hide_ui = config.hide_ui
        self.show_help = False
        self.tab_request: str | None = None  # select this inspector tab on the next frame
        self.left_w, self.right_w = 340.0, 400.0
        self.frame_index = 0
        self.frame_ms = 0.0
        self.last_frame_ms = 0.0
        self.shown_frame_ms, self._shown_at, self.shown_scale = 0.0, -1.0, 1.0
        self.first_frame_s: float | None = None
        self.ui_fault: str = ""
        self.last_shot: Path | None = None
        self._shot: str | None = None
        self._record_held = False
        self._stale_seen: frozenset[str] = frozenset()
        self.clock = config.clock
        self._t0 = self.clock()
        self._calm = 0  # frames drawn since anything changed (the window sleeps after CALM_FRAMES)
        self._last_state: tuple = ()
        self._built_key: tuple = ()  # what the panels showed when the UI was last built (Pacing._ui_still)
        self._built_at = 0.0
        self._draw_data: Any = None
        self.hot = None
        self.layout = None
        try:
            self._start_demo(demo_id, start)
            self.hot = HotReload.create(self.live, config.debounce, config.polling, background=True) \
                if config.watch else None  # (the first frame does not wait for the watcher)
        except BaseException:
            self.live.close()
            self.window.close()
            raise

    # --- start -------------------------------------------------------------------------------------
    def _resolve_start(self) -> tuple[str | None, Any]:
        """The demo and its start state (:func:`viewer.session.resolve`, as ``cglab shot``); ``start`` is
        None for a demo that exists but does not import (it opens broken, and fixing its file brings it up)."""
        from viewer.registry import DemoError
        from viewer.start import resolve

        cfg = self.config
        demo_id = cfg.demo
        if demo_id is None and not cfg.preset:
            ids = self.registry.ids()
            demo_id = DEFAULT_DEMO if DEFAULT_DEMO in ids else (ids or [None])[0]
        try:
            start = resolve(self.registry, demo_id, cfg.sets, cfg.preset, cfg.story, cfg.step)
        except DemoError as exc:
            if exc.__cause__ is None or demo_id is None:
                raise  # an unknown demo: a usage error for the CLI
            return demo_id, None
        return start.demo_cls.id, start

    def _start_demo(self, demo_id: str | None, start: Any) -> None:
        if start is None:
            if demo_id is not None:
                self.live.load(demo_id)
            return
        self.live.load(start.demo_cls.id, start.values, start.camera)
        if start.story is not None:
            self.lecture.resume_at(start.story, start.step)

    def _apply_theme(self) -> None:
        from viewer.ui.theme import apply_theme, dpi_factor

        dpi = dpi_factor(self.window.content_scale, self.window.fb_scale)
        self.ui.scale = dpi * (self.config.ui_scale or 1.0)
        apply_theme(self.ui.high_contrast, self.ui.scale)

    # --- one frame ----------------------------------------------------------------------------------
    def step(self) -> None:
        imgui = self.imgui
        t0 = time.perf_counter()
        self.window.poll()
        if self.hot is not None:
            for rec in self.hot.pump():
                self.ui.notify(rec.line())
        stale = frozenset(self.live.stale_ids)
        if (self.frame_index == 2 and not self.catalog.complete) or (stale and stale != self._stale_seen):
            self._stale_seen = stale  # another demo's file changed: re-read titles and sections
            self._guarded("catalog", self.catalog.refresh, in_frame=False)
        self._guarded("reference", self.reference.update, self.ctx, self.live, self.clock(), in_frame=False)
        if self._ui_still():  # the panels' pixels are kept and nothing they show changed: the view only
            self._render_view(self.layout, kept=True)
            self.window.draw_ui(self._draw_data, self.panels.still().overlay)  # last build's lists are valid
        else:
            self._build_and_draw()
        self.window.swap()
        self._note_activity(imgui.get_io())
        self.frame_index += 1
        self._frame_done(t0)

    def _build_and_draw(self) -> None:
        """Build the UI (imgui's frame), then draw the view and whatever of the UI must be drawn."""
        self.window.new_frame()
        if self.ui.probe is not None:
            self.ui.probe.new_frame()
        from viewer.ui.keys import pressed_actions, record_key_held

        io = self.imgui.get_io()
        for action in pressed_actions(io):
            self._guarded(f"key {action}", self.do, action)
        self._record_key(record_key_held(io))
        layout = self._draw_ui()
        if not self._guarded("inspector", self._inspect_click, layout):
            self._guarded("mouse", self.view_input.update, layout, self.live)
        self._guarded("explain", self.inspector.update, self.live, layout.view_size(), in_frame=False)
        draw_data = self._draw_data = self.window.end_ui()
        view, regions = layout.view, [(r.x, r.y, r.w, r.h) for r, _ in layout.regions()]
        kept = self.panels.decide(draw_data, (view.x, view.y, view.w, view.h), regions, self._ui_generations(),
                                  self.clock(), force=self._shot == "ui")
        self._render_view(layout, kept.reuse)
        if kept.repaint:  # these regions' lists changed: their background again, then their lists
            self._clear_panels(layout, kept.repaint)
        self.window.draw_ui(draw_data, kept.overlay if kept.reuse else None)
        self.panels.plant_marker(self.ctx, self.ctx.screen)
        if self._shot == "ui":
            self._take_shot(layout, with_ui=True)

    def _frame_done(self, t0: float) -> None:
        self.last_frame_ms = (time.perf_counter() - t0) * 1000
        self.frame_ms = self.last_frame_ms if self.frame_index == 1 else 0.9 * self.frame_ms + 0.1 * self.last_frame_ms
        now = self.clock()
        if now - self._shown_at >= 1.0 or self.frame_index == 1:  # the top bar's figure: once a second
            self.shown_frame_ms, self._shown_at = self.frame_ms, now  # (changing every frame, it is unreadable)
            self.shown_scale = self.budget.scale
        if self.first_frame_s is None:
            self.first_frame_s = time.perf_counter() - self.t_start
            if self.config.print_timing:
                print(f"cglab: first frame {self.first_frame_s * 1000:.0f} ms after the app started", flush=True)
            if self.hot is not None:
                self.hot.wait_started()  # from the second frame on, every save is seen

    def run(self) -> int:
        times: list[float] = []
        scales: list[float] = []
        try:
            while not self.window.should_close:
                if self.config.idle and self.config.frames is None and not self.busy() and not self.idle_step():
                    continue
                if self.config.orbit:
                    self.orbit_step()
                self.step()
                times.append(self.last_frame_ms)
                scales.append(self.budget.scale)
                if self.config.frames is not None and self.frame_index >= self.config.frames:
                    break
        except KeyboardInterrupt:
            pass
        if self.config.frame_stats:
            self._print_frame_stats(times, scales)
        if self.config.print_timing:
            print(f"cglab: {self.frame_index} frames, last {self.last_frame_ms:.1f} ms, "
                  f"average {self.frame_ms:.1f} ms", flush=True)
        return 0

    def close(self) -> None:
        if self.hot is not None:
            self.hot.close()
        self.recorder.stop()
        self.recorder.join()
        self.reference.close()
        self.live.close()
        self.window.close()

    # --- actions (keys, menus) -----------------------------------------------------------------------
    def do(self, action: str) -> None:
        live = self.live
        if action == "story_next":
            self._say(self.lecture.go(live, +1))
        elif action == "story_prev":
            self._say(self.lecture.go(live, -1))
        elif action in ("next_demo", "prev_demo"):
            nxt = self.catalog.neighbour(live.demo_id, +1 if action == "next_demo" else -1)
            if nxt:
                self.switch(nxt)
        elif action == "toggle_ui":
            self.hide_ui = not self.hide_ui
        elif action == "fullscreen":
            self.window.toggle_fullscreen()
        elif action == "theme":
            self.ui.high_contrast = not self.ui.high_contrast
            self._apply_theme()
        elif action == "reference":
            self.reference.open = not self.reference.open
        elif action == "reload":
            live.reload_now()
        elif action == "screenshot":
            self._shot = "view"
        elif action == "screenshot_ui":
            self._shot = "ui"
        elif action == "inspect":
            self.inspector.toggle()
            if self.inspector.active:
                self.tab_request = "Explain"
        elif action == "camera_reset":
            live.camera.reset()
        elif action == "help":
            self.show_help = not self.show_help
        elif action == "close_help":
            self.show_help = False

    def switch(self, demo_id: str) -> None:
        """Switch demo (picker, N/P): the old one's GL objects are released, the new one starts fresh."""
        self.lecture.start(self.live, None)
        self.view_input.mode = None
        self.live.load(demo_id)

    def _say(self, text: str | None) -> None:
        if text:
            self.ui.notify(text)

    def _guarded(self, what: str, fn: Any, *args: Any, in_frame: bool = True) -> Any:
        """Run a UI step; an exception is shown (and imgui's window stack repaired), never fatal.

        ``in_frame``: between ``new_frame`` and ``render`` (imgui's state can be saved and restored).
        """
        imgui = self.imgui
        state = None
        if in_frame:
            state = imgui.internal.ErrorRecoveryState()
            imgui.internal.error_recovery_store_state(state)
        try:
            return fn(*args)
        except Exception as exc:  # a UI bug must not take the lecture down
            if state is not None:
                try:
                    imgui.internal.error_recovery_try_to_recover_state(state)
                except Exception:
                    log.debug("imgui state recovery failed", exc_info=True)
            from viewer.errors import python_fault

            self.ui_fault = f"{what}: {python_fault('ui', exc, self.live.roots).headline()}"
            log.exception("%s failed", what)
            return None

    # --- recording and screenshots ---------------------------------------------------------------------
    def _record_key(self, held: bool) -> None:
        rec = self.recorder
        if held and not self._record_held and not rec.active:
            rec.start(self.live.demo_id)
            self._record_held = True
        elif not held and self._record_held:
            self._record_held = False
            rec.stop()

    def _take_shot(self, layout: Any, with_ui: bool) -> None:
        from viewer.ui.capture import read_pixels, save_png, stamp

        self._shot = None
        vp = layout.view_viewport() if not with_ui else (0, 0, *layout.fb_size)
        try:
            img = read_pixels(self.ctx.screen, vp)
            path = save_png(self.shots_dir, stamp(self.live.demo_id) + ("-ui" if with_ui else ""), img)
        except OSError as exc:
            self.ui.notify(f"screenshot not written: {exc}")
            return
        self.last_shot = path
        self.ui.notify(f"saved {path}")

    # --- rendering ------------------------------------------------------------------------------------
    def _render_view(self, layout: Any, kept: bool = False) -> None:
        """Clear and draw the demo's view; ``kept``: the panels' pixels from the last frame are still in
        the back buffer and the UI is not drawn this frame (:mod:`viewer.ui.reuse`), so only the view
        is cleared."""
        from viewer.demo import Frame

        ctx = self.ctx
        fb = layout.fb_size
        screen = ctx.screen
        screen.use()
        ctx.scissor = None
        ctx.viewport = (0, 0, *fb)
        bg = self._background()
        vp = layout.view_viewport()
        if not kept:
            self.panels.check_marker(screen)
        screen.clear(*bg, 1.0, depth=1.0, viewport=vp if kept else None)
        label_scale = self.ui.scale * (1.25 if self.ui.high_contrast else 1.0) * layout.fb_scale[1]
        budget = self.budget.choose(self.clock(), self.last_frame_ms)
        frame = Frame(ctx=ctx, target=screen, size=fb, time=self.clock() - self._t0, camera=self.live.camera,
                      viewport=vp, scale=label_scale, budget=budget)
        frame.use()
        ok = self.live.render(frame)
        if ok and self.inspector.pin is not None:
            from viewer.gl import read_framebuffer

            def read(x: int, y: int) -> Any:
                return read_framebuffer(screen, (vp[0] + x, vp[1] + vp[3] - 1 - y, 1, 1))[0, 0]

            self.inspector.read_gpu(read, (vp[2], vp[3]))
        if not ok:
            ctx.scissor = vp
            screen.clear(0.16, 0.08, 0.08, 1.0, viewport=vp)
        ctx.scissor = None
        screen.use()
        ctx.viewport = (0, 0, *fb)
        if not kept:
            self._clear_panels(layout)
        if self._shot == "view":
            self._take_shot(layout, with_ui=False)
        if self.recorder.wants_frame():
            from viewer.ui.capture import read_pixels

            self.recorder.add(read_pixels(screen, vp))

    # --- the UI ------------------------------------------------------------------------------------------
    def _draw_ui(self) -> Any:
        from viewer.ui.keys import draw_help
        from viewer.ui.layout import compute_layout
        from viewer.ui.panels import draw_errors, draw_placeholder

        imgui = self.imgui
        top = 0.0
        if not self.hide_ui:
            top = self._guarded("menu", self._menu) or 0.0
        k = 1.25 if self.ui.high_contrast else 1.0
        io = imgui.get_io()  # sizes as the backend read them this frame (no extra X round trips)
        win, scale = io.display_size, io.display_framebuffer_scale
        fb = (max(round(win.x * scale.x), 1), max(round(win.y * scale.y), 1))
        window = (max(win.x, 1.0), max(win.y, 1.0))
        sides = (self.left_w * self.ui.scale * k, self.right_w * self.ui.scale * k)
        layout = compute_layout(window, fb, top, *sides, self.hide_ui)
        self.lecture._measure_text = self.lecture.caption_text(self.live)
        band = dock = 0.0
        if self.lecture._measure_text:  # a story step: its caption gets a band under the view
            band, _ = self.lecture.caption_height(self.ui, layout.view.w, 0.45 * layout.view.h)
        if self.reference.open:  # F3 docks under the view instead of floating over it
            dock = self.reference.dock_height(self.ui, layout.view.h)
        if band or dock:
            layout = compute_layout(window, fb, top, *sides, self.hide_ui, band, dock)
        self.layout = layout
        if not self.hide_ui:
            self._guarded("controls", self._left, layout)
            self._guarded("inspector", self._right, layout)
        self._guarded("reference view", self.reference.draw, self.ui, layout, self.live)
        self._guarded("caption", self.lecture.draw_caption, self.ui, layout, self.live)
        self._guarded("crosshair", self.inspector.draw_crosshair, layout)
        self._guarded("notices", self._draw_notices, layout)
        action = self._guarded("errors", draw_errors, self.ui, layout, self.live)
        if action == "retry":
            self.live.resume()
        elif action == "reload":
            self.live.reload_now()
        if self.live.demo is None or self.live.paused:
            self._guarded("placeholder", draw_placeholder, self.ui, layout, self.live)
        self.show_help = bool(self._guarded("help", draw_help, self.show_help))
        return layout


def run_app(args: Any) -> int:
    """``cglab run``: open the window on the chosen demo (and story) and run until it closes."""
    logging.basicConfig(level=logging.INFO, format="cglab: %(message)s", stream=sys.stderr)
    from viewer.window import WindowError

    config = AppConfig.from_args(args)
    try:
        app = App(config)
    except WindowError as exc:
        print(f"cglab: {exc}", file=sys.stderr)
        return 1
    try:
        return app.run()
    finally:
        app.close()
