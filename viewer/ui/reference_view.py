"""The reference view: a demo's declared GPU-vs-CPU check run live, shown as three pictures.

It calls :func:`viewer.checks.evaluate` — the same comparison ``cglab check`` and pytest run —
with either the live values (what is on screen now) or the check's own parameters (the defaults
plus ``check.params``, exactly what ``cglab check`` runs), and shows the CPU reference, the GPU
output and the diff heat map side by side with the metric, its threshold and the verdict.
It re-evaluates when the values change or the code is reloaded, at most every
``max(min_interval, 3 × the last evaluation's time)``, between frames on the GL thread; a slow
check (over ``slow`` seconds) waits until the values have been still for ``quiet`` seconds, so a
dragged slider is not interrupted by evaluations, and one over ``manual`` seconds (it would stall
the window) runs again only when asked.
"""

from __future__ import annotations

import itertools
import time
from typing import Any

import moderngl
import numpy as np
from imgui_bundle import imgui

from viewer import buffer_plot, compare
from viewer.check_run import check_values, evaluate
from viewer.checks import Check, CheckResult
from viewer.errors import python_fault
from viewer.gl import home_framebuffer, release_failed_programs
from viewer.params import ParamError
from viewer.session import LiveDemo
from viewer.shaders import ShaderError
from viewer.ui.context import UIContext, tooltip
from viewer.ui.layout import Layout

MODES = ("live values", "check's parameters")
IMAGE_LABELS = ("CPU reference", "GPU output", "diff heat map")
POINT_LABELS = ("CPU reference: positions", "GPU over the CPU's rings", "error per element")


def _image(out: Any) -> np.ndarray:
    return np.asarray(out["image"] if isinstance(out, dict) else out)


def _visible(img: np.ndarray, min_side: int = 96) -> np.ndarray:
    """Upscale tiny images (buffers, a few positions) by whole pixels so each element shows."""
    h, w = img.shape[:2]
    ry = max(1, min_side // max(h, 1))
    rx = max(1, min_side // max(w, 1))
    return np.repeat(np.repeat(img, ry, axis=0), rx, axis=1) if ry > 1 or rx > 1 else img


def heat_limit(metric: Any, expected: Any) -> float | None:
    """The per-element error the check tolerates, to scale the heat map (white = tolerance):
    ``tol`` of an image comparison, the limit of a distance, ``limit × scale`` of a relative error,
    1 for a label mismatch; ``None`` when the metric has no per-element bound."""
    from viewer.checks import Agreement, Differs, ImageClose, MaxDistance, MaxRelativeError

    if isinstance(metric, (ImageClose, Differs)):
        return float(metric.tol)
    if isinstance(metric, MaxDistance):
        return float(metric.limit)
    if isinstance(metric, Agreement):
        return 1.0
    if isinstance(metric, MaxRelativeError):
        scale = metric.scale
        if scale is None:
            arr = _image(expected)
            try:
                scale = float(np.nanmax(np.abs(np.asarray(arr, dtype=np.float64)))) if np.size(arr) else 1.0
            except (TypeError, ValueError):
                return None
        return float(metric.limit) * (scale or 1.0)
    return None


class ReferenceView:
    def __init__(self, min_interval: float = 0.25, slow: float = 0.05, quiet: float = 0.35,
                 manual: float = 1.0) -> None:
        self.open = False
        self.manual = manual  # an evaluation slower than this (s) re-runs only on request
        self._run_now = False
        self.slow = slow  # an evaluation slower than this (s) ...
        self.quiet = quiet  # ... runs only after the values stayed unchanged this long (s)
        self._last_seconds = 0.0
        self._pending_key: tuple | None = None
        self._changed_at = 0.0
        self.check_index = 0
        self.mode = 0
        self.min_interval = min_interval
        self.result: CheckResult | None = None
        self.evaluations = 0
        self._textures: list[moderngl.Texture] = []
        self.generation = 0  # counts the pictures' uploads (the UI's draw lists do not show new pixels)
        self.labels = IMAGE_LABELS  # what the three pictures show
        self.heat_max = 0.0  # the largest error in the heat map
        self.heat_limit: float | None = None  # the error shown as white: the check's tolerance
        self._metric: Any = None
        self._key: tuple | None = None
        self._due = 0.0
        self._demo = ""

    def checks(self, live: LiveDemo) -> tuple[Check, ...]:
        return live.demo_cls.checks if live.demo_cls is not None else ()

    # --- evaluation (GL thread, between frames) ----------------------------------------------------
    def update(self, ctx: moderngl.Context, live: LiveDemo, now: float | None = None) -> bool:
        """Re-evaluate if open, something changed and the throttle allows; True if it ran."""
        if live.demo_id != self._demo:
            self._demo, self.check_index, self.result = live.demo_id, 0, None
            self._due, self._last_seconds, self._run_now = 0.0, 0.0, False  # a new demo: evaluate at once
            self._release()
        checks = self.checks(live)
        if not self.open or not checks or live.values is None:
            return False
        self.check_index = min(self.check_index, len(checks) - 1)
        key = (live.demo_id, id(live.demo_cls), self.check_index, self.mode,
               live.generation if self.mode == 0 else (id(live.demo_cls), live.reload_generation))
        now = time.monotonic() if now is None else now
        if key != self._pending_key:
            self._pending_key, self._changed_at = key, now
        if key == self._key or now < self._due:
            return False
        if self._last_seconds > self.manual and not self._run_now:
            return False  # a check this slow stalls the window: it runs when asked ("Evaluate")
        if self._last_seconds > self.slow and now - self._changed_at < self.quiet and not self._run_now:
            return False  # a slow check waits until the slider stops moving, so dragging stays smooth
        self._run_now = False
        self._key = key
        t0 = time.perf_counter()
        self._run(ctx, live, checks[self.check_index])
        took = time.perf_counter() - t0
        self._last_seconds = took
        self._due = now + max(self.min_interval, 3.0 * took)
        self.evaluations += 1
        return True

    def _run(self, ctx: moderngl.Context, live: LiveDemo, check: Check) -> None:
        cls = live.demo_cls
        m = check.metric
        res = CheckResult(cls.id, check.name, m.name, m.op, m.threshold, None, False, check.why)
        t0 = time.perf_counter()
        try:
            if self.mode == 0:
                values = live.values.copy()
                cls.validate(values)
            else:
                values = check_values(cls, check)
            ev = evaluate(ctx, cls, check, live.shaders, values)
            res.value, res.passed = ev.outcome.value, ev.outcome.passed
            if ev.gl_error != "GL_NO_ERROR":
                res.passed, res.error = False, f"GL error after the check: {ev.gl_error}"
            self._metric = m
            self._upload(ctx, ev.expected, ev.actual, ev.outcome.heat)
        except ParamError as exc:
            res.error = f"values not valid for this check: {exc}"
            self._release()
        except Exception as exc:  # a broken check is shown, not raised
            if isinstance(exc, ShaderError):
                release_failed_programs(ctx)
            res.error = python_fault("check", exc, live.roots).headline()
            self._release()
        finally:
            home_framebuffer(ctx).use()
        res.seconds = time.perf_counter() - t0
        self.result = res

    def _upload(self, ctx: moderngl.Context, expected: Any, actual: Any, heat: np.ndarray | None) -> None:
        e, a = _image(expected), _image(actual)
        self._release()
        if buffer_plot.is_point_buffer(e) and e.shape == a.shape:
            self._upload_points(ctx, e, a, expected)
            return
        self.labels = IMAGE_LABELS
        imgs = [compare.as_image(e), compare.as_image(a)]
        if heat is None and e.shape == a.shape:
            try:
                heat = (compare.pixel_error(a, e) if a.ndim == 3
                        else np.abs(a.astype(np.float64) - e).reshape(len(e), -1))
            except (TypeError, ValueError):
                heat = None
        if heat is not None:
            h = np.asarray(heat, dtype=np.float64)
            self.heat_max = float(np.nanmax(h)) if h.size else 0.0
            self.heat_limit = heat_limit(self._metric, expected)
            imgs.append(compare.heat_map(h if h.ndim == 2 else h.reshape(len(h), -1), self.heat_limit))
        self._textures_from(ctx, imgs)

    def _upload_points(self, ctx: moderngl.Context, e: np.ndarray, a: np.ndarray, expected: Any) -> None:
        """A buffer of positions: the CPU's points, the GPU's over them, and the error per element
        (:mod:`viewer.buffer_plot`), instead of grey stripes of numbers."""
        err = buffer_plot.element_error(e, a)
        finite = err[np.isfinite(err)]
        self.heat_max = float(finite.max()) if finite.size else float("inf")
        self.heat_limit = heat_limit(self._metric, expected)
        self.labels = POINT_LABELS
        self._textures_from(ctx, [buffer_plot.points_plot(e), buffer_plot.points_plot(e, a),
                                  buffer_plot.error_bars(err, self.heat_limit)])

    def _textures_from(self, ctx: moderngl.Context, imgs: list[np.ndarray]) -> None:
        for img in imgs:
            img = np.ascontiguousarray(_visible(img)[..., :3], dtype=np.uint8)
            tex = ctx.texture((img.shape[1], img.shape[0]), 3, img.tobytes(), alignment=1)
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._textures.append(tex)
        self.generation += 1

    def _heat_bar(self, ui: UIContext) -> None:
        """The heat map's colour bar: black 0 → red → yellow → white at the tolerance."""
        dl = imgui.get_window_draw_list()
        x, y = imgui.get_cursor_screen_pos()
        w, h = min(imgui.get_content_region_avail().x, ui.px(360)), ui.px(10)
        stops = [(0.0, (0, 0, 0)), (1 / 3, (255, 0, 0)), (2 / 3, (255, 255, 0)), (1.0, (255, 255, 255))]
        for (t0, c0), (t1, c1) in itertools.pairwise(stops):
            col0 = imgui.get_color_u32(imgui.ImVec4(*(c / 255 for c in c0), 1.0))
            col1 = imgui.get_color_u32(imgui.ImVec4(*(c / 255 for c in c1), 1.0))
            dl.add_rect_filled_multi_color((x + w * t0, y), (x + w * t1, y + h), col0, col1, col1, col0)
        imgui.dummy((w, h))
        limit = self.heat_limit or self.heat_max
        imgui.text_colored(ui.dim_color, "0")
        imgui.same_line(w - imgui.calc_text_size(f"{limit:.3g}").x)
        imgui.text_colored(ui.dim_color, f"{limit:.3g}")

    def _release(self) -> None:
        for tex in self._textures:
            tex.release()
        self._textures = []

    def close(self) -> None:
        self._release()

    # --- drawing -----------------------------------------------------------------------------------------
    def dock_height(self, ui: UIContext, view_h: float) -> float:
        """How tall the docked panel under the 3D view is: room for the verdict and the three pictures."""
        return max(ui.px(230), 0.42 * view_h)

    def draw(self, ui: UIContext, layout: Layout, live: LiveDemo) -> None:
        """The panel docked under the 3D view (only while open), in the band the layout reserved."""
        checks = self.checks(live)
        if not self.open:
            return
        band = layout.dock
        if band is None:  # no room was reserved (a test calling draw directly): along the view's bottom
            view = layout.view
            band = type(view)(view.x, view.y + view.h * 0.55, view.w, view.h * 0.45)
        imgui.set_next_window_pos((band.x, band.y), imgui.Cond_.always)
        imgui.set_next_window_size((band.w, band.h), imgui.Cond_.always)
        imgui.set_next_window_bg_alpha(1.0)
        title = "Reference view: the CPU reference, the GPU output and their difference (F3)"
        wf = imgui.WindowFlags_
        visible, still_open = imgui.begin(title, True, wf.no_saved_settings | wf.no_move | wf.no_resize
                                          | wf.no_collapse)
        if not still_open:
            self.open = False
        if visible:
            self._contents(ui, live, checks)
        imgui.end()

    def _contents(self, ui: UIContext, live: LiveDemo, checks: tuple[Check, ...]) -> None:
        if not checks:
            imgui.text_disabled("this demo declares no checks")
            return
        names = [c.name.replace("_", " ") for c in checks]
        imgui.push_item_width(ui.px(220))
        changed, idx = imgui.combo("check", self.check_index, names)
        ui.track("ref:check")
        imgui.pop_item_width()
        if changed:
            self.check_index, self._due, self._run_now = idx, 0.0, True
        for i, label in enumerate(MODES):
            if i:
                imgui.same_line()
            if imgui.radio_button(label, self.mode == i):
                self.mode, self._due, self._run_now = i, 0.0, True
            ui.track(f"ref:mode:{i}")
        tooltip("live values: what is on screen now; check's parameters: exactly what `cglab check` runs")
        res = self.result
        if res is None:
            imgui.text_disabled("evaluating...")
            return
        if res.error:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ui.error_color, res.error)
            imgui.pop_text_wrap_pos()
        if res.value is not None:
            verdict = "pass" if res.passed else "FAIL"
            imgui.text_colored(ui.ok_color if res.passed else ui.error_color,
                               f"{res.metric} = {res.value:.4g}   (needs {res.op} {res.threshold:g})   {verdict}")
            ui.track("ref:verdict")
        imgui.text_colored(ui.dim_color, f"{checks[self.check_index].what}, {res.seconds * 1000:.0f} ms")
        if res.seconds > self.manual:
            imgui.same_line()
            if imgui.small_button("Evaluate again"):
                self._run_now, self._key, self._due = True, None, 0.0
            ui.track("ref:evaluate")
            tooltip("this check is slow, so it does not follow every change by itself")
        self._pictures(ui)
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(ui.dim_color, f"why this threshold: {res.why}")
        imgui.pop_text_wrap_pos()

    def _pictures(self, ui: UIContext) -> None:
        if not self._textures:
            return
        avail = imgui.get_content_region_avail().x
        n = len(self._textures)
        side = max((avail - imgui.get_style().item_spacing.x * (n - 1)) / n, ui.px(48))
        labels = self.labels
        if imgui.begin_table("pictures", n, imgui.TableFlags_.sizing_stretch_same):
            imgui.table_next_row()
            for i in range(n):
                imgui.table_next_column()
                imgui.text(labels[i])
            imgui.table_next_row()
            for i, tex in enumerate(self._textures):
                imgui.table_next_column()
                w, h = tex.size
                k = min(side / w, ui.px(260) / h)
                imgui.image(imgui.ImTextureRef(tex.glo), (w * k, h * k))
                ui.track(f"ref:image:{i}")
            imgui.end_table()
        if n == 3 and self.labels is POINT_LABELS:
            limit = self.heat_limit
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ui.dim_color, "green rings: where the CPU reference puts each element; orange "
                               "dots: where the GPU put it (x, y after the divide by w). Bars: the error of "
                               "each element, the white line at " + (f"{limit:.3g} = the check's tolerance"
                                                                    if limit else "the largest error")
                               + f" (largest {self.heat_max:.3g})")
            imgui.pop_text_wrap_pos()
        elif n == 3:
            self._heat_bar(ui)
            limit = self.heat_limit
            text = (f"heat map: black = no error, white = {limit:.3g} = the check's tolerance per element "
                    f"(largest error {self.heat_max:.3g}); a passing check never looks bright"
                    if limit else f"heat map: black = no error, white = {self.heat_max:.3g} (the largest error)"
                    if self.heat_max > 0 else "heat map: all black, the two sides agree exactly")
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(ui.dim_color, text)
            imgui.pop_text_wrap_pos()
