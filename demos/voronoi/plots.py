"""The voronoi demo's two plots, with their titles, axes and legends: the minimum angle after each
flip step, and every angle of the triangulation sorted, before the flips and now.

Each plot's rect keeps margins for its words (:func:`plot_area`) whether labels are on or off, so
``cglab shot --no-labels`` draws the same curves in the same places.
"""

from __future__ import annotations

import numpy as np

from demos.voronoi.reference import SiteState, triangle_angles
from viewer.draw import Dots, ThickLines, ortho_2d
from viewer.gl import clip
from viewer.labels import Labels, Rect, nice_ticks, text_px

GREY, YELLOW, WHITE = (0.55, 0.57, 0.62, 1.0), (1.0, 0.85, 0.1, 1.0), (1.0, 1.0, 1.0, 0.9)
PANEL = (0.11, 0.12, 0.15)
GRID = (0.3, 0.32, 0.38, 1.0)
TOP_SCALES = (5.0, 10.0, 20.0, 30.0, 45.0)  # the min-angle axis ends at the smallest that fits, else 60°


def plot_area(labels: Labels, rect: Rect) -> Rect:
    """The curves' area inside a plot's ``rect`` (GL), leaving room for title, ticks and axis names."""
    px = labels.px(rect, 0.85)
    title = labels.px(rect, 1.15) * 1.35 + 6
    left, bottom, right, top = round(px * 3.2), round(px * 3.0), round(px * 1.2), round(title + px * 1.5)
    return rect[0] + left, rect[1] + bottom, max(rect[2] - left - right, 8), max(rect[3] - top - bottom, 8)


def top_scale(st: SiteState) -> float:
    """The minimum-angle axis's end: 5°, 10°, 20°, 30°, 45° or 60°, the smallest that fits."""
    ok = bool(np.isfinite(st.min_angles).all())
    return next((m for m in TOP_SCALES if ok and st.min_angles.max() * 1.1 <= m), 60.0)


class Plots:
    """Draws the two plots of one demo instance into GL rects of the current target."""

    def __init__(self, ctx, wide: ThickLines, dots: Dots, labels: Labels) -> None:
        self.ctx, self.wide, self.dots, self.labels = ctx, wide, dots, labels

    def _panel(self, rect: Rect, xlim, ylim, yticks) -> tuple[Rect, np.ndarray]:
        """Clear the plot's rect, draw its horizontal grid lines; returns the curves' area and mvp."""
        self.ctx.viewport = rect
        previous = clip(self.ctx, rect)
        self.ctx.clear(*PANEL, 1.0, viewport=self.ctx.scissor)
        self.ctx.scissor = previous
        area = plot_area(self.labels, rect)
        self.ctx.viewport = area
        mvp = ortho_2d(*xlim, *ylim)
        grid = [[[xlim[0], g], [xlim[1], g]] for g in yticks]
        self.wide.segments(mvp, np.asarray(grid, dtype=np.float64), GRID, 1.0, area[2:])
        return area, mvp

    def draw(self, st: SiteState, rect: Rect, k: int, triangles: np.ndarray) -> None:
        """Top: minimum angle (0..60°) after 0..f flips; bottom: sorted angles, before and now."""
        x, y, w, h = rect
        gap = max(8, h // 20)
        top = (x, y + (h + gap) // 2, w, (h - gap) // 2)
        bottom = (x, y, w, (h - gap) // 2)
        # words sized for the whole panel, not for each half (Labels sizes text by the rect's height)
        base = self.labels.scale
        self.labels.scale = base * text_px(round(0.7 * h)) / text_px(top[3])
        try:
            self._min_angle(st, top, k)
            self._sorted(st, bottom, k, triangles)
        finally:
            self.labels.scale = base

    def _min_angle(self, st: SiteState, rect: Rect, k: int) -> None:
        f = len(st.tri.flips)
        ymax = top_scale(st)
        xlim, ylim = (-0.03 * max(f, 1), 1.03 * max(f, 1)), (-0.05 * ymax, 1.05 * ymax)
        yticks = np.linspace(0, ymax, 6)
        area, mvp = self._panel(rect, xlim, ylim, yticks)
        self._min_angle_words(rect, area, xlim, ylim, yticks, f, min(k, f))
        if not np.isfinite(st.min_angles).all():
            return
        xs = np.arange(f + 1, dtype=np.float64)
        ys = st.min_angles
        if f:
            steps = np.stack([np.stack([xs[:-1], ys[:-1]], 1), np.stack([xs[1:], ys[:-1]], 1)], 1)
            risers = np.stack([np.stack([xs[1:], ys[:-1]], 1), np.stack([xs[1:], ys[1:]], 1)], 1)
            self.wide.segments(mvp, np.concatenate([steps, risers]), YELLOW, 2.5, area[2:])
        j = min(k, f)
        self.wide.segments(mvp, np.array([[[xs[j], 0.0], [xs[j], ymax]]]), WHITE, 2.0, area[2:])
        self.dots.draw(mvp, np.array([[xs[j], ys[j]]]), YELLOW, 11.0, (0, 0, 0, 1), ring_px=2.0, ring_fraction=0.0)
        self.labels.legend(area, [("min angle after j flips", YELLOW[:3]), (f"flip_step = {j}", WHITE[:3])],
                           corner="tl")

    def _min_angle_words(self, rect: Rect, area: Rect, xlim, ylim, yticks, f: int, j: int) -> None:
        lb = self.labels
        lb.title(rect, "minimum angle per flip step")
        xticks = [t for t in lb_ticks(f) if t <= f]
        lb.axes(rect, area, xlim, ylim, "flips done (0: the sweep triangulation)", "min angle (°)",
                xticks=xticks, yticks=yticks)
        self.ctx.viewport = area

    def _sorted(self, st: SiteState, rect: Rect, k: int, triangles: np.ndarray) -> None:
        now = np.sort(np.degrees(triangle_angles(st.points, triangles)).ravel())
        n = max(len(now), len(st.initial_angles), 2)
        xlim, ylim = (-0.03 * (n - 1) + 1, 1.03 * (n - 1) + 1), (-9.0, 189.0)
        yticks = np.arange(0.0, 181.0, 30.0)
        area, mvp = self._panel(rect, xlim, ylim, yticks)
        for ang, col, width in ((st.initial_angles, GREY, 2.0), (now, YELLOW, 2.5)):
            if len(ang) > 1:
                pts = np.stack([np.arange(1, len(ang) + 1, dtype=np.float64), ang], 1)
                self.wide.segments(mvp, np.stack([pts[:-1], pts[1:]], 1), col, width, area[2:])
        lb = self.labels
        lb.legend(area, [("before the flips", GREY[:3]), (f"now, after {k} flips", YELLOW[:3])], corner="tl")
        lb.title(rect, "all angles, sorted ascending")
        lb.axes(rect, area, xlim, ylim, "rank of the angle (1 = smallest)", "angle (°)",
                xticks=[t for t in lb_ticks(n) if 1 <= t <= n] or [1], yticks=yticks[::2])


def lb_ticks(n: int) -> list[float]:
    """Integer tick values for an axis from 0 to ``n`` (about five)."""
    t = nice_ticks(0.0, float(max(n, 1)), 5)
    return [float(v) for v in t if float(v).is_integer()] or [0.0]
