"""The sampling demo's four panels and the words in them: "sample set ξ" (with the D* box),
"disk warps" (points and density heat maps with a colour bar), "hemisphere warps, seen from
above" (coloured by height, with a colour bar) and "Monte-Carlo RMS error vs N" (log-log axes,
legend, the N^(−1/2) reference).

:class:`PanelDrawing` is mixed into :class:`~demos.sampling.demo.SamplingDemo`: it draws from the
demo's per-frame ``data``/``mc`` with its line, dot and heat-map programs. Every margin kept for
words is computed whether labels are on or off, so ``--no-labels`` gives the same layout bare.
"""

from __future__ import annotations

import moderngl
import numpy as np

from demos.sampling import layout as geo
from viewer.demo import Frame
from viewer.draw import ortho_2d
from viewer.labels import DIM, NO_BOX, Rect

BACKGROUND = (0.05, 0.05, 0.07)
PANEL = (0.10, 0.11, 0.14)
NAIVE = (1.0, 0.38, 0.32, 1.0)
RIGHT = (0.42, 0.92, 0.52, 1.0)
UNIFORM = (1.0, 0.62, 0.2, 1.0)
COSINE = (0.3, 0.85, 1.0, 1.0)
OUTLINE = (0.75, 0.78, 0.85, 1.0)
GRID = (0.28, 0.3, 0.36, 1.0)
BOX = (1.0, 0.88, 0.2, 1.0)
REFERENCE = (0.6, 0.6, 0.65, 1.0)
HORIZON, POLE = np.array([0.25, 0.35, 0.95]), np.array([1.0, 0.92, 0.35])
MAX_RATIO = 3.0  # the heat maps' brightest colour: 3 × the uniform density
SUPER = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
# heat.frag's inferno (polynomial fit by Matt Zucker), for the colour bar
_INFERNO = np.array([[0.0002189403691192265, 0.001651004631001012, -0.01948089843709184],
                     [0.1065134194856116, 0.5639564367884091, 3.932712388889277],
                     [11.60249308247187, -3.972853965665698, -15.9423941062914],
                     [-41.70399613139459, 17.43639888205313, 44.35414519872813],
                     [77.162935699427, -33.40235894210092, -81.80730925738993],
                     [-71.31942824499214, 32.62606426397723, 73.20951985803202],
                     [25.13112622477341, -12.24266895238567, -23.07032500287172]])


def inferno(t: np.ndarray) -> np.ndarray:
    """heat.frag's colour map at ``t`` ``(n,)`` in [0, 1]: ``(n, 3)``."""
    t = np.asarray(t, dtype=np.float64)[:, None]
    return np.clip(sum(_INFERNO[k] * t ** k for k in range(7)), 0.0, 1.0)


def decade(d: int) -> str:
    """The tick text of ``10^d``: ``1``, ``10``, ``0.1``, ``0.01``, ``1e−3`` (a real minus sign)."""
    return {0: "1", 1: "10", 2: "100", -1: "0.1", -2: "0.01"}.get(d, f"1e{d}".replace("-", "−"))


def height_colors(z: np.ndarray) -> np.ndarray:
    """The hemisphere dots' colour for height ``z = cos θ`` ``(n,)``: blue at the horizon, yellow at the pole."""
    z = np.clip(np.asarray(z, dtype=np.float64).reshape(-1, 1), 0, 1)
    return (1 - z) * HORIZON + z * POLE


def _circle(n: int = 128) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n + 1)
    return np.stack([np.cos(t), np.sin(t)], axis=1)



class PanelDrawing:
    """The four panels (mixed into the demo: ``self.values``, ``data``, ``mc``, ``lines``, ``dots``,
    ``labels``, ``heat_prog``, ``hist_tex``, ``scale``)."""

    def _band(self, rect: Rect, subtitle: bool = True) -> int:
        """Height kept at the top of ``rect`` for its title (and subtitle)."""
        return geo.band(rect, self.labels.px, subtitle)

    def _name(self, rect: Rect, panel: Rect, text: str, color=None) -> int:
        """A sub-view's name centred along its top, sized like the panel's words; its height."""
        px = self.labels.px(panel, 0.9)
        shown, size = self.labels.fit(text, px, rect[2] - 6)  # a narrow sub-view: smaller, then "…"
        self.labels.text(rect, shown, rect[2] / 2, 2, size, color[:3] if color else DIM, "tc")
        return round(px * 1.3) + 2

    def _panel(self, frame: Frame, inner: Rect, fn) -> None:
        frame.clear(inner, PANEL)
        fn(frame, inner)

    def _use(self, rect: Rect) -> tuple[int, int]:
        self.ctx.viewport = rect
        return rect[2], rect[3]

    def _dot(self, n: int) -> float:
        return float(self.values.dot_size * (1.0 if n <= 256 else (256 / n) ** 0.35))

    # --- sample set ---------------------------------------------------------------------------------
    def _points(self, frame: Frame, rect: Rect) -> None:
        """The sample set in the unit square, the strata of the grid patterns, the worst box."""
        lb = self.labels
        sq = geo.points_square(rect, lb.px, self.scale)
        vp = self._use(sq)
        lim = geo.SQUARE_LIM
        mvp = ortho_2d(*lim, *lim)
        v = self.values
        if v.pattern in ("stratified", "regular"):
            m = int(np.sqrt(len(self.data["xi"]))) or 1
            t = np.arange(1, m) / m
            zero, one = np.zeros_like(t), np.ones_like(t)
            vertical = np.stack([np.stack([t, zero], 1), np.stack([t, one], 1)], 1)
            horizontal = np.stack([np.stack([zero, t], 1), np.stack([one, t], 1)], 1)
            segs = np.concatenate([vertical, horizontal])
            if len(segs) and m <= 32:
                self.lines.segments(mvp, segs, GRID, 1.0, vp)
        square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], dtype=np.float64)
        self.lines.draw(mvp, square, OUTLINE, 2.0, vp)
        if v.show_box:
            a, b = self.data["box"]
            box = np.array([[0, 0], [a, 0], [a, b], [0, b], [0, 0]], dtype=np.float64)
            self.lines.draw(mvp, box, BOX, 3.0, vp)
        self.dots.draw(mvp, self.data["xi"], (0.92, 0.94, 1.0, 1.0), self._dot(len(self.data["xi"])))
        n = len(self.data["xi"])
        sub = f"star discrepancy D* = {self.data['discrepancy']:.4f}" + (" (yellow box)" if v.show_box else "")
        lb.title(rect, f"sample set ξ: {v.pattern}, N = {n}", sub)
        lb.axes(rect, sq, lim, lim, "ξ₁", "ξ₂", xticks=[0, 0.5, 1], yticks=[0, 0.5, 1])

    # --- disk warps -----------------------------------------------------------------------------------
    def _disk(self, frame: Frame, rect: Rect) -> None:
        """Wrong and right disk warps: points on top, density heat maps (÷ uniform) below."""
        v = self.values
        lay = geo.disk_squares(rect, self.labels.px, self.scale)
        cells = lay["cells"]
        expected = v.hist_samples * (2.0 / v.bins) ** 2 / np.pi
        names = []
        for col, (kind, color, name) in enumerate((("disk_naive", NAIVE, "wrong: r = ξ₁"),
                                                   ("disk_uniform", RIGHT, "right: r = √ξ₁"))):
            vp = self._use(lay["points_" + kind])
            mvp = ortho_2d(-geo.DISK_LIM, geo.DISK_LIM, -geo.DISK_LIM, geo.DISK_LIM)
            self.lines.draw(mvp, _circle(), OUTLINE, 2.0, vp)
            self.dots.draw(mvp, self.data[kind][:, :2], color, self._dot(len(self.data[kind])) * 0.8)
            vp = self._use(lay["heat_" + kind])
            self.hist_tex[kind].use(0)
            self.heat_prog.set(u_hist=0, u_bins=v.bins, u_expected=float(expected), u_max_ratio=MAX_RATIO)
            self.heat_vao.render(moderngl.TRIANGLE_STRIP)
            self.lines.draw(ortho_2d(-1, 1, -1, 1), _circle(), color, 2.0, vp)
            names.append((cells[col], cells[2 + col], name, color))
        self.labels.title(rect, "disk warps, θ = 2πξ₂")  # the histograms' sample count is in the info panel
        for top, bottom, name, color in names:
            self._name(top, rect, name, color)
            self._name(bottom, rect, "density p·π")
        self._colorbar(rect, lay["bar"], inferno(np.linspace(0, 1, 48)), 0.0, MAX_RATIO, "p(x, y) · π", [0, 1, 2, 3])

    def _colorbar(self, panel: Rect, band: Rect, colors, lo: float, hi: float, name: str, ticks) -> None:
        """A colour bar in ``band`` with words sized like the panel's (Labels sizes them by the rect)."""
        base = self.labels.scale
        self.labels.scale = base * self.labels.px(panel, 0.85) / max(self.labels.px(band, 0.85), 1)
        try:
            self.labels.colorbar(band, colors, lo, hi, name, ticks=ticks)
        finally:
            self.labels.scale = base

    def _name_height(self, panel: Rect) -> int:
        return geo.name_height(panel, self.labels.px)

    # --- hemisphere warps -----------------------------------------------------------------------------
    def _hemisphere(self, frame: Frame, rect: Rect) -> None:
        """Uniform and cosine-weighted hemisphere samples seen from above, coloured by height z = cos θ."""
        lay = geo.hemisphere_squares(rect, self.labels.px, self.scale)
        cells = lay["cells"]
        mvp = ortho_2d(-geo.DISK_LIM, geo.DISK_LIM, -geo.DISK_LIM, geo.DISK_LIM)
        rings = []
        for kind, color in (("hemisphere_uniform", UNIFORM), ("hemisphere_cosine", COSINE)):
            sq = lay[kind]
            vp = self._use(sq)
            for r in (np.sin(np.radians(30)), np.sin(np.radians(60))):  # θ = 30°, 60° rings
                self.lines.draw(mvp, _circle() * r, GRID, 1.0, vp)
            self.lines.draw(mvp, _circle(), color, 2.5, vp)
            p = self.data[kind]
            cols = np.hstack([height_colors(p[:, 2]), np.ones((len(p), 1))])
            self.dots.draw(mvp, p[:, :2], cols, self._dot(len(p)) * 0.8)
            rings.append(sq)
        lb = self.labels
        lb.title(rect, "hemisphere warps, seen from above")
        for cell, sq, name, color in zip(cells, rings, ("uniform, z = ξ₁", "cosine, sin θ = √ξ₁"),
                                         (UNIFORM, COSINE), strict=True):
            self._name(cell, rect, name, color)
            top = cell[1] + cell[3] - (sq[1] + sq[3])  # the square's top, px from the cell's top
            for deg in (30, 60, 90) if sq[2] >= 160 * self.labels.scale else ():
                r = np.sin(np.radians(deg)) / 1.06 * sq[2] / 2
                lb.text(cell, f"{deg}°", sq[0] - cell[0] + sq[2] / 2 + 2, top + sq[3] / 2 - r,
                        lb.px(rect, 0.7), DIM, "bl", NO_BOX)
        self._colorbar(rect, lay["bar"], height_colors(np.linspace(0, 1, 32)), 0.0, 1.0, "height z = cos θ",
                       [0, 0.5, 1])

    # --- convergence ------------------------------------------------------------------------------------
    def _convergence(self, frame: Frame, rect: Rect) -> None:
        """RMS error of F_N against N, log-log: x = log2 N, y = log10 error (floored at 1e-8)."""
        lb = self.labels
        px = lb.px(rect, 0.85)
        plot = geo.convergence_plot(rect, lb.px)
        vp = self._use(plot)
        n = self.mc["n"].astype(np.float64)
        lx = np.log2(n)
        curves = {k: np.log10(np.maximum(self.mc[k], 1e-8)) for k in ("uniform", "cosine")}
        lo = np.floor(min(c.min() for c in curves.values()))
        hi = np.ceil(max(c.max() for c in curves.values()))
        hi = max(hi, lo + 1)
        xlim, ylim = (-0.3, lx[-1] + 0.3), (lo - 0.1, hi + 0.1)
        mvp = ortho_2d(*xlim, *ylim)
        segs = [[[t, lo], [t, hi]] for t in np.arange(0, lx[-1] + 1e-9, 2)]
        segs += [[[0, d], [lx[-1], d]] for d in np.arange(lo, hi + 1e-9, 1)]
        self.lines.segments(mvp, np.asarray(segs, dtype=np.float64), GRID, 1.0, vp)
        frame_box = np.array([[0, lo], [lx[-1], lo], [lx[-1], hi], [0, hi], [0, lo]], dtype=np.float64)
        self.lines.draw(mvp, frame_box, OUTLINE, 1.5, vp)
        ref = curves["uniform"][0] - 0.5 * np.log10(n)  # the 1/√N slope through uniform's first point
        keep = ref >= lo
        if keep.sum() >= 2:
            self.lines.draw(mvp, np.stack([lx[keep], ref[keep]], 1), REFERENCE, 1.5, vp)
        for key, color in (("uniform", UNIFORM), ("cosine", COSINE)):
            pts = np.stack([lx, curves[key]], 1)
            self.lines.draw(mvp, pts, color, 3.0, vp)
            self.dots.draw(mvp, pts, color, 7.0)
        v = self.values
        m = f"{v.power:g}".translate(SUPER) if float(v.power).is_integer() else f"^{v.power:g} "
        f = ("f = cos θ" if v.power == 1 else f"f = cos{m}θ") if v.integrand == "cos_power" else "f = 1 − cos θ"
        lb.title(rect, "Monte-Carlo RMS error vs N", f"{f} on the hemisphere, {v.trials} seeded runs")
        lb.axes(rect, plot, xlim, ylim, "samples N (log scale)", "RMS error (log scale)", xticks=[], yticks=[])
        step = 2 if plot[2] >= 26 * px else 4
        ox, oy = plot[0] - rect[0], rect[1] + rect[3] - (plot[1] + plot[3])
        for t in np.arange(0, lx[-1] + 1e-9, step):
            lb.text(rect, f"{2 ** int(t)}", ox + (t - xlim[0]) / (xlim[1] - xlim[0]) * plot[2], oy + plot[3] + 2,
                    px, DIM, "tc", NO_BOX)
        every = 1 if plot[3] / max(hi - lo, 1) >= 1.5 * px else 2
        for d in np.arange(hi, lo - 1e-9, -every):
            lb.text(rect, decade(int(d)), ox - 3,
                    oy + (1 - (d - ylim[0]) / (ylim[1] - ylim[0])) * plot[3], px, DIM, "cr", NO_BOX)
        zero = bool(np.all(self.mc["cosine"] <= 1e-8))
        # bottom-left, above the 1e-8 floor: both curves fall from the top-left
        lift = round(plot[3] * 0.1)
        lb.legend((plot[0], plot[1] + lift, plot[2], plot[3] - lift),
                  [("uniform, p = 1/(2π)", UNIFORM[:3]),
                   ("cosine, p = cos θ/π" + (" (zero error)" if zero else ""), COSINE[:3]),
                   ("∝ N^(−1/2) reference", REFERENCE[:3])], corner="bl")
