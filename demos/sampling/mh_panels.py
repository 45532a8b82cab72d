"""The Metropolis panel (mixed into the demo): the 1D chain's trace with its burn-in greyed, its
histogram against the target density, the 2D target with the chain's path beside the chains'
2D histogram (one colour scale), and the acceptance rate against the proposal width σ.

The chains run in GLSL (:class:`demos.sampling.chains.MetropolisGPU`); what is drawn from them
is computed by :mod:`demos.sampling.mh_view`, which the pixel explanations share.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.sampling import mh_view as mv
from demos.sampling.chains import MetropolisGPU, bump_uniforms
from demos.sampling.metropolis import RANGE_2D
from viewer.demo import Frame
from viewer.draw import ortho_2d
from viewer.gl import clip
from viewer.labels import DIM, NO_BOX, Rect

PLOT_BG = (0.10, 0.11, 0.14)
OUTLINE = (0.75, 0.78, 0.85, 1.0)
GRID = (0.28, 0.3, 0.36, 1.0)
NAMES = {"symmetric": "symmetric random walk (Metropolis)", "hastings": "drifted walk, with the Hastings ratio",
         "no_hastings": "drifted walk WITHOUT the Hastings ratio (broken)"}


class MetropolisDrawing:
    """Mixed into the demo (``self.values``, ``gl``, ``lines``, ``dots``, ``labels``, ``scale``)."""

    def _mh_setup(self) -> None:
        self.mh_gpu = MetropolisGPU(self.gl)
        self.mh_heat = self.gl.program("sampling/heat.vert", "sampling/mh_heat.frag")
        self.mh_heat_vao = self.gl.vertex_array(self.mh_heat, [(self.quad_vbo, "2f", "in_pos")])
        self.mh_tex = self.gl.texture((mv.BINS_2D, mv.BINS_2D), 1, dtype="f4")
        self.mh_tex.filter = moderngl.NEAREST, moderngl.NEAREST
        self._mh_key: tuple | None = None
        self.mh: dict[str, Any] = {}

    def mh_chains(self, dim: int, values=None) -> np.ndarray:
        """The panel's GLSL chains for the 1D or 2D target: ``(n + 1, chains, dim)`` states."""
        states, _ = self.mh_gpu.run(**mv.run_args(values or self.values, dim))
        return states

    def _mh_update(self) -> None:
        v = self.values
        key = (np.asarray(v.bumps_1d).tobytes(), np.asarray(v.bumps_2d).tobytes(), v.proposal, v.width, v.drift,
               v.chain_steps, v.burn_in, v.n_chains, v.start, v.seed)
        if key == self._mh_key:
            return
        one, two = mv.summarize(self.mh_chains(1), v, 1), mv.summarize(self.mh_chains(2), v, 2)
        self.mh_tex.write(np.ascontiguousarray(two["counts2d"], dtype=np.float32).tobytes())
        self.mh, self._mh_key = {"1d": one, "2d": two, "peak": mv.density_peak_2d(v.bumps_2d)}, key

    def _metropolis(self, frame: Frame, rect: Rect) -> None:
        self._mh_update()
        self._frame = frame
        v = self.values
        lay = mv.mh_layout(rect, self.labels.px)
        self._mh_trace(lay, rect)
        self._mh_hist(lay, rect)
        self._mh_2d(lay, rect)
        self._mh_accept(lay, rect)
        extra = f", δ = {v.drift:g}σ" if v.proposal != "symmetric" else ""
        self.labels.title(rect, f"Metropolis–Hastings: {NAMES[v.proposal]}",
                          f"σ = {v.width:g}{extra}, {v.n_chains} chains × {v.chain_steps} steps, "
                          f"burn-in {v.burn_in}, X0 = {v.start:g}")

    def _plot_frame(self, plot: Rect, mvp: np.ndarray, xlim, ylim) -> tuple[int, int]:
        vp = self._use(plot)
        box = np.array([[xlim[0], ylim[0]], [xlim[1], ylim[0]], [xlim[1], ylim[1]], [xlim[0], ylim[1]],
                        [xlim[0], ylim[0]]])
        self.lines.draw(mvp, box, OUTLINE, 1.5, vp)
        return vp

    def _mh_trace(self, lay: dict, rect: Rect) -> None:
        v, s = self.values, self.mh["1d"]
        plot, (xlim, ylim) = lay["trace"], mv.trace_limits(v)
        mvp = ortho_2d(*xlim, *ylim)
        b = min(int(v.burn_in), int(v.chain_steps))
        if b > 0:  # the burn-in's background, greyed
            x, y, w, h = plot
            self._frame.clear((x, y, max(1, round(w * b / xlim[1])), h), mv.BURN_SHADE)
        vp = self._use(plot)
        t = np.arange(len(s["trace"]), dtype=np.float64)
        pts = np.stack([t, s["trace"][:, 0]], 1)
        if b > 0:
            self.lines.draw(mvp, pts[:b + 1], mv.BURNT, mv.TRACE_W, vp)
        self.lines.draw(mvp, pts[b:], mv.TRACE, mv.TRACE_W, vp)
        self._plot_frame(plot, mvp, xlim, ylim)
        self._name(lay["cell_trace"], rect, "trace of chain 0: X_i against step i")
        self.labels.axes(rect, plot, xlim, ylim, "step i (burn-in greyed)", "X_i")

    def _mh_hist(self, lay: dict, rect: Rect) -> None:
        v, s = self.values, self.mh["1d"]
        plot, xlim = lay["hist"], (-mv.RANGE, mv.RANGE)
        ylim = mv.hist_ylim(s, v.bumps_1d)
        x, y, w, h = plot
        for i, d in enumerate(s["density"]):  # the bars: exact flat fills
            x0, x1 = x + round(w * i / mv.BINS_1D), x + round(w * (i + 1) / mv.BINS_1D)
            top = round(h * d / ylim[1])
            if top > 0 and x1 - x0 > 1:
                self._frame.clear((x0 + 1, y, x1 - x0 - 1, min(top, h)), mv.BAR)
        mvp = ortho_2d(*xlim, *ylim)
        vp = self._use(plot)
        self.lines.draw(mvp, mv.target_curve(v.bumps_1d), mv.TARGET, mv.CURVE_W, vp)
        self._plot_frame(plot, mvp, xlim, ylim)
        self._name(lay["cell_hist"], rect, "histogram of X after burn-in vs the target")
        self.labels.axes(rect, plot, xlim, ylim, "x", "density")
        self.labels.legend(plot, [("chains' histogram", mv.BAR), ("target f(x)/Z", mv.TARGET[:3])])

    def _mh_heat(self, sq: Rect, mode: int) -> None:
        v, two = self.values, self.mh["2d"]
        rows, count = bump_uniforms(v.bumps_2d, 2)
        self._use(sq)
        self.mh_heat.write_array("u_bumps", rows)
        self.mh_tex.use(0)
        self.mh_heat.set(u_n_bumps=count, u_dim=2, u_mode=mode, u_span=RANGE_2D, u_log_z=mv.log_z(v.bumps_2d, 2),
                         u_scale=1.0 / self.mh["peak"], u_hist=0, u_bins=mv.BINS_2D, u_norm=float(two["norm"]))
        self.mh_heat_vao.render(moderngl.TRIANGLE_STRIP)

    def _mh_2d(self, lay: dict, rect: Rect) -> None:
        v, two = self.values, self.mh["2d"]
        mvp = ortho_2d(-RANGE_2D, RANGE_2D, -RANGE_2D, RANGE_2D)
        self._mh_heat(lay["target2d"], 0)
        vp = self._use(lay["target2d"])
        previous = clip(self.ctx, lay["target2d"])  # thick lines stay inside the square
        path = two["trace"][: int(v.burn_in) + mv.PATH_STEPS + 1]
        b = min(int(v.burn_in), len(path) - 1)
        if b > 0:
            self.lines.draw(mvp, path[:b + 1], mv.BURNT, mv.TRACE_W, vp)
        self.lines.draw(mvp, path[b:], mv.TRACE, mv.TRACE_W, vp)
        self.ctx.scissor = previous
        self._mh_heat(lay["hist2d"], 1)
        self._name(lay["half_target"], rect, "target f/Z, chain 0")
        self._name(lay["half_hist"], rect, "2D histogram")

    def _mh_accept(self, lay: dict, rect: Rect) -> None:
        v = self.values
        plot, xlim, ylim = lay["accept"], mv.ACCEPT_XLIM, mv.ACCEPT_YLIM
        mvp = ortho_2d(*xlim, *ylim)
        vp = self._use(plot)
        grid = [[[xlim[0], y], [xlim[1], y]] for y in (0.25, 0.5, 0.75)]
        self.lines.segments(mvp, np.asarray(grid, dtype=np.float64), GRID, 1.0, vp)
        ls = float(np.log10(v.width))
        self.lines.draw(mvp, np.array([[ls, 0.0], [ls, 1.0]]), mv.MARKER, 1.5, vp)
        lx = np.log10(mv.SWEEP)
        for key, color in (("1d", mv.SERIES_1D), ("2d", mv.SERIES_2D)):
            pts = np.stack([lx, self.mh[key]["acceptance"]], 1)
            self.lines.draw(mvp, pts, color, 2.0, vp)
            self.dots.draw(mvp, pts, color, 6.0)
        self._plot_frame(plot, mvp, xlim, ylim)
        self._name(lay["cell_accept"], rect, "acceptance rate vs proposal width σ")
        self.labels.axes(rect, plot, xlim, ylim, "σ (log scale)", "accepted", xticks=[],
                         yticks=[0, 0.25, 0.5, 0.75, 1])
        lb, px = self.labels, self.labels.px(rect, 0.85)
        ox, oy = plot[0] - rect[0], rect[1] + rect[3] - (plot[1] + plot[3])
        for d in (-1, 0, 1):
            lb.text(rect, ("0.1", "1", "10")[d + 1], ox + (d - xlim[0]) / (xlim[1] - xlim[0]) * plot[2],
                    oy + plot[3] + 2, px, DIM, "tc", NO_BOX)
        lb.legend(plot, [("1D target", mv.SERIES_1D[:3]), ("2D target", mv.SERIES_2D[:3]),
                         (f"σ = {v.width:g} (now)", mv.MARKER[:3])])
