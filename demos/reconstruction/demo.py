"""Image reconstruction: box, tent, Gaussian, Mitchell–Netravali and Lanczos filters; pbrt's
weighted average from regular or jittered samples; ×2/×4/×8 upsampling; negative lobes,
ringing, blur and clamping.

Lecture section 5 (image reconstruction). The CPU references are in
:mod:`demos.reconstruction.reference`; the GPU evaluates the same kernels
(``shaders/reconstruction/filters.glsl``) for the plots and the images.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.reconstruction import reference as ref
from demos.reconstruction import scene
from demos.reconstruction.checks import CHECKS, figures_of, interior, ramp_samples
from demos.reconstruction.notes import NOTES, STORIES
from demos.reconstruction.overlay import draw_overlay
from demos.reconstruction.passes import Curves, Reconstruction, Show
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Updates
from viewer.draw import Dots, ThickLines, ortho_2d
from viewer.params import Choice, Float, Int, Schema

IMAGES = ("all", "images")
PLOTS = ("all", "kernels")
PLOT_BG, NEG_BG = (0.11, 0.115, 0.13), (0.19, 0.10, 0.10)


def _uses(name: str) -> list[dict]:
    """``when`` of a filter parameter: the plots always show every filter; the images only ``filter``/``compare``."""
    return [{"view": PLOTS}, {"view": IMAGES, "filter": name}, {"view": IMAGES, "compare": name}]


class ReconstructionDemo(Demo):
    id = "reconstruction"
    title = "Image reconstruction: filters, ringing, blur and clamping"
    section = "5. Ray-based graphics"
    topics = ("reconstruction filter", "box", "tent", "Gaussian filter", "Mitchell–Netravali", "Lanczos",
              "negative lobes", "ringing", "blurring", "clamping", "upsampling")
    default_size = (1280, 720)
    notes = NOTES
    stories = STORIES
    checks = CHECKS

    schema = Schema((
        Choice("view", "all", "What to show: everything, the kernel plot, the (B, C) plane, or the images",
               choices=("all", "kernels", "bc_plane", "images"), group="view"),
        Choice("plot", "kernels", "The plot: the kernels f(x), or each filter's reconstruction of a step",
               choices=("kernels", "step response"), group="view", when={"view": PLOTS}),
        Choice("filter", "mitchell", "Filter of the left image column", choices=ref.FILTER_NAMES, group="filters"),
        Choice("compare", "gaussian", "Filter of the right image column", choices=ref.FILTER_NAMES,
               group="filters"),
        Float("sigma", 0.5, "Gaussian: standard deviation", lo=0.2, hi=1.5, unit="samples", group="filters",
              when=_uses("gaussian")),
        Float("g_radius", 1.5, "Gaussian: truncation radius (pbrt subtracts the value there)", lo=0.5, hi=3.0,
              unit="samples", group="filters", when=_uses("gaussian")),
        Float("B", 1.0 / 3.0, "Mitchell–Netravali B (1: the B-spline)", lo=0.0, hi=1.0, group="filters",
              when=[*_uses("mitchell"), {"view": "bc_plane"}]),
        Float("C", 1.0 / 3.0, "Mitchell–Netravali C (B = 0, C = ½: Catmull–Rom)", lo=0.0, hi=1.0,
              group="filters", when=[*_uses("mitchell"), {"view": "bc_plane"}]),
        Int("a", 2, "Lanczos: lobes a (support |x| < a)", lo=1, hi=3, group="filters", when=_uses("lanczos")),
        Choice("row1", "zone plate", "Image of the top row", choices=ref.CONTENTS, group="images",
               when={"view": IMAGES}),
        Choice("row2", "photo", "Image of the bottom row", choices=ref.CONTENTS, group="images",
               when={"view": IMAGES}),
        Choice("factor", "4", "Upsampling: output pixels per sample spacing (256 px from 128, 64 or 32 samples)",
               choices=tuple(str(f) for f in ref.FACTORS), group="images", when={"view": IMAGES}),
        Choice("samples", "grid", "Sample positions: cell centres, or one uniform in each cell (jittered)",
               choices=("grid", "jittered"), group="images", when={"view": IMAGES}),
        Int("seed", 1, "Seed of the jittered positions", lo=0, hi=9999, group="images",
            when={"view": IMAGES, "samples": "jittered"}),
        Choice("display", "clamp", "Clamp to [0, 1] as a display does, or show values outside in false colour",
               choices=("clamp", "out of range"), group="images", when={"view": IMAGES}),
    ))

    # --- GL ---------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.recon = Reconstruction(gl)
        self.show = Show(gl)
        self.curves = Curves(gl)
        self.lines = ThickLines(gl)
        self.dots = Dots(gl)
        self.blit_prog = gl.program("reconstruction/fullscreen.vert", "reconstruction/overlay.frag")
        self.blit_vao = gl.vertex_array(self.blit_prog, [])
        colors = np.asarray(ref.REGION_COLORS)[ref.bc_regions()[::-1]]  # rows bottom first (C = 0)
        self.regions_tex = gl.texture(colors.shape[1::-1], 3, np.ascontiguousarray(colors, dtype="f4").tobytes(),
                                      dtype="f4")
        self.regions_tex.filter = (moderngl.LINEAR, moderngl.LINEAR)  # smooths the cells' staircase
        self.regions_tex.repeat_x = self.regions_tex.repeat_y = False
        self.overlay_tex = None
        self._overlay_key = None
        self._drag = False

    def render(self, frame: Frame) -> None:
        v = self.values
        view = frame.rect
        w, h = frame.view_size
        frame.clear(view, ref.BACKGROUND)
        s = max(h / 720.0, 0.35)
        self.lines.scale = self.dots.scale = self.curves.scale = s
        stats = {}
        for p in scene.layout(v.view, (w, h)):
            if p.name == "plot":
                self._draw_plot(frame, p)
            elif p.name == "bc":
                self._draw_bc(frame, p)
            else:
                image = self.recon.image(v, (v.row1, v.row2)[p.row], (v.filter, v.compare)[p.col])
                frame.target.use()  # a new image was drawn into a framebuffer of its own
                self.show.draw(image.texture, scene.gl_rect(p.body, view), 0 if v.display == "clamp" else 1)
                stats[(p.row, p.col)] = image.stats
        self._draw_overlay(frame, stats)
        self.ctx.viewport = view

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """pbrt's weighted average behind an image pixel; the kernels' or (B, C)'s numbers elsewhere."""
        from demos.reconstruction.explain import explain_pixel

        return explain_pixel(self.values, pixel, size)

    def _plot_frame(self, frame: Frame, p: scene.Panel, xr, yr, xstep: float, ystep: float
                    ) -> tuple[np.ndarray, tuple[int, int, int, int]]:
        rect = scene.gl_rect(p.body, frame.rect)
        frame.clear(rect, PLOT_BG)
        y0 = round((0 - yr[0]) / (yr[1] - yr[0]) * rect[3])
        if y0 > 0:
            frame.clear((rect[0], rect[1], rect[2], y0), NEG_BG)
        self.ctx.viewport = rect
        mvp = ortho_2d(*xr, *yr)
        grid = [[[t, yr[0]], [t, yr[1]]] for t in scene.ticks(*xr, xstep)]
        grid += [[[xr[0], t], [xr[1], t]] for t in scene.ticks(*yr, ystep)]
        self.lines.segments(mvp, np.array(grid), (0.24, 0.25, 0.29, 1.0), 1.0, rect[2:])
        axes = np.array([[[xr[0], 0.0], [xr[1], 0.0]], [[0.0, yr[0]], [0.0, yr[1]]]])
        self.lines.segments(mvp, axes, (0.6, 0.62, 0.68, 1.0), 1.5, rect[2:])
        return mvp, rect

    def _draw_plot(self, frame: Frame, p: scene.Panel) -> None:
        v = self.values
        step = v.plot == "step response"
        xr, yr = (scene.STEP_X, scene.STEP_Y) if step else (scene.KERNEL_X, scene.KERNEL_Y)
        mvp, rect = self._plot_frame(frame, p, xr, yr, 1.0, 0.5)
        if step:
            self.lines.segments(mvp, np.array([[[xr[0], 1.0], [xr[1], 1.0]]]), (0.6, 0.62, 0.68, 1.0), 1.0,
                                rect[2:])
        order = [n for n in ref.FILTER_NAMES if n not in (v.filter, v.compare)] + list(dict.fromkeys((v.compare,
                                                                                                      v.filter)))
        for name in order:
            bold = name in (v.filter, v.compare)
            self.curves.draw(v, name, 1 if step else 0, xr, scene.CURVE_POINTS, mvp, ref.FILTER_COLORS[name],
                             3.5 if bold else 1.8, rect[2:])
        if step:
            xs = ref.STEP_SAMPLES[(ref.STEP_SAMPLES > xr[0]) & (ref.STEP_SAMPLES < xr[1])]
            self.dots.draw(mvp, np.stack([xs, (xs > 0).astype(float)], axis=1), (0.95, 0.95, 0.95, 1.0), 9.0)
            return
        xs = np.linspace(0.0, 3.2, 1601)
        for name in ("mitchell", "lanczos"):
            k = ref.filter_of(v, name)[0](xs)
            i = int(np.argmin(k))
            if k[i] < -1e-9:
                pts = np.array([[-xs[i], k[i]], [xs[i], k[i]]])
                self.dots.draw(mvp, pts, (*ref.FILTER_COLORS[name], 1.0), 9.0)

    def _draw_bc(self, frame: Frame, p: scene.Panel) -> None:
        v = self.values
        rect = scene.gl_rect(p.body, frame.rect)
        self.ctx.viewport = rect
        self.regions_tex.use(0)
        self.blit_prog.set(u_overlay=0)
        self.blit_vao.render(moderngl.TRIANGLES, vertices=3)
        mvp = ortho_2d(0, 1, 0, 1)
        grid = [[[t, 0], [t, 1]] for t in (0.25, 0.5, 0.75)] + [[[0, t], [1, t]] for t in (0.25, 0.5, 0.75)]
        self.lines.segments(mvp, np.array(grid, dtype=float), (0.42, 0.43, 0.47, 1.0), 1.0, rect[2:])
        self.lines.draw(mvp, np.array([[0.0, 0.5], [1.0, 0.0]]), (1.0, 0.94, 0.6, 1.0), 2.5, rect[2:])
        named = np.array([[1.0, 0.0], [0.0, 0.5], [1 / 3, 1 / 3]])
        self.dots.draw(mvp, named, (0.8, 0.82, 0.88, 1.0), 9.0)
        self.dots.draw(mvp, np.array([[v.B, v.C]]), (1.0, 1.0, 1.0, 1.0), 15.0, ring_px=2.5)

    def _draw_overlay(self, frame: Frame, stats: dict) -> None:
        """The words (titles, ticks, legends, ranges), unless the frame is drawn without labels
        (``cglab shot --no-labels``, the checks): they grow with the view, so ``--scale 2`` doubles them."""
        if not frame.labels:
            return
        w, h = frame.view_size
        rounded = {k: tuple(round(x, 4) for x in s) for k, s in stats.items()}
        key = ((w, h), tuple(sorted(self.values.to_json().items())), tuple(sorted(rounded.items())))
        if key != self._overlay_key:
            img = draw_overlay((w, h), self.values, rounded)
            if self.overlay_tex is not None:
                self.gl.release(self.overlay_tex)
            self.overlay_tex = self.gl.texture((w, h), 4, np.ascontiguousarray(img[::-1]).tobytes())
            self._overlay_key = key
        self.ctx.viewport = frame.rect
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.overlay_tex.use(0)
        self.blit_prog.set(u_overlay=0)
        self.blit_vao.render(moderngl.TRIANGLES, vertices=3)
        self.ctx.disable(moderngl.BLEND)

    # --- input: the (B, C) plane is clickable ----------------------------------------------------
    def _bc(self, x: float, y: float, size: tuple[int, int], anywhere: bool) -> Updates | None:
        p = scene.panel(self.values.view, size, "bc")
        if p is None or not (anywhere or p.contains(x, y)):
            return None
        b, c = scene.bc_at(p.body, x, y)
        return {"B": b, "C": c}

    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """A press in the (B, C) plane picks that (B, C) and starts a drag."""
        out = self._bc(x, y, size, anywhere=False)
        self._drag = out is not None
        return out

    def mouse_drag(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        return self._bc(x, y, size, anywhere=True) if self._drag else None

    def mouse_release(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        if not self._drag:
            return None
        self._drag = False
        return {}

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """The selected filters' ringing and blur figures, and where (B, C) lies."""
        v = self.values
        xs = np.linspace(-3.0, 3.0, 6001)
        out: dict[str, Any] = {}
        for name in dict.fromkeys((v.filter, v.compare)):
            over, under, width = ref.edge_figures(ref.step_response(ref.filter_of(v, name)[0], xs), xs)
            out[name] = {"overshoot": round(over, 4), "undershoot": round(under, 4), "width_10_90": round(width, 4)}
        fig = ref.bc_figures(np.array(v.B), np.array(v.C))
        out["B + 2C"] = round(v.B + 2 * v.C, 4)
        out["bc_ramp_ripple"] = round(float(fig["ripple"]), 5)
        return out

    # --- checks: GPU sides -------------------------------------------------------------------------
    def gpu_kernels(self, run: CheckRun) -> np.ndarray:
        """Every kernel as ``curve.vert`` computes it (mode 0), by transform feedback: ``(5, N)``."""
        return np.stack([self.curves.capture(run.values, n, 0, scene.KERNEL_X, scene.CURVE_POINTS)[:, 1]
                         for n in ref.FILTER_NAMES])

    def gpu_steps(self, run: CheckRun) -> np.ndarray:
        """Every step response as ``curve.vert`` computes it (mode 1): ``(5, N)``."""
        return np.stack([self.curves.capture(run.values, n, 1, scene.STEP_X, scene.CURVE_POINTS)[:, 1]
                         for n in ref.FILTER_NAMES])

    def gpu_image(self, run: CheckRun) -> np.ndarray:
        """The top-left image as displayed (the texture ``recon.frag`` wrote): ``(OUT, OUT, 4)`` = (I, Σ f)."""
        return self.recon.image(run.values, run.values.row1, run.values.filter).data.astype(np.float64)

    def gpu_sums(self, run: CheckRun) -> np.ndarray:
        """The same image as its two sums ``(Σ f L, Σ f)``: well conditioned where Σ f is near 0."""
        d = self.gpu_image(run)
        return np.concatenate([d[..., :3] * d[..., 3:], d[..., 3:]], axis=-1)

    def gpu_shown(self, run: CheckRun) -> np.ndarray:
        """The top-left image through ``show.frag`` (the display's mode), 1:1 into a float target."""
        v = run.values
        tex = self.recon.image(v, v.row1, v.filter).texture
        with self.gl.offscreen((ref.OUT, ref.OUT), dtype="f4", depth=False) as t:
            self.show.draw(tex, t.rect, 0 if v.display == "clamp" else 1)
            return t.read().astype(np.float64)

    def gpu_ramp(self, run: CheckRun) -> np.ndarray:
        """``recon.frag`` on the ramp samples ``L = (x_i, y_i, 0.7)``: the interior ``(I, Σ f)``."""
        vals, pos = ramp_samples(run.values)
        data = self.recon.image(run.values, "ramp", run.values.filter, vals, pos, tag="ramp").data
        return interior(data.astype(np.float64), run.values)

    def gpu_edge_figures(self, run: CheckRun) -> np.ndarray:
        """Overshoot, undershoot and 10–90 % width of the GPU image's edge (the square's left side)."""
        return figures_of(self.recon.image(run.values, "edge", run.values.filter).data.astype(np.float64), run.values)


DEMO = ReconstructionDemo
