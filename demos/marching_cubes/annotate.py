"""The words in the marching cubes demo's views, through :class:`viewer.labels.Labels`: the views'
titles ("marching squares", "marching cubes", "case table"), the slice plot's axes, legends, the
case number in each cell of a coarse grid and the corner numbers of the case cube.

Rects are GL's ``(x, y, w, h)`` (bottom-left origin); label positions are pixels from a rect's top-left.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from viewer.labels import DIM, NO_BOX, Labels

Rect = tuple[int, int, int, int]
CONTOUR = (1.0, 0.55, 0.15)
EXACT = (0.3, 0.9, 1.0)
INSIDE = (0.25, 0.45, 1.0)
OUTSIDE = (0.92, 0.92, 0.95)
CROSSING = (1.0, 0.9, 0.2)
SLICE = (0.3, 0.9, 1.0)
PLOT_RANGE = (-1.04, 1.04)  # the slice plot spans x, y in this range
BG = (0.08, 0.09, 0.12)
PANEL_BG = (0.11, 0.12, 0.16)
EXACT_RES = 200  # the "exact" analytic contour: marching squares at 200² cells (≤ 0.01 off)
# 16 dim case colours for the cells (0 and 15, no crossing, stay dark)
CASE_COLORS = np.array([[0.12, 0.13, 0.17]] + [
    [0.20 + 0.18 * ((c * 5) % 3), 0.18 + 0.12 * ((c * 7) % 4), 0.22 + 0.11 * ((c * 3) % 5)] for c in range(1, 15)
] + [[0.16, 0.22, 0.38]], dtype=np.float64)


def panels(view: str, size: tuple[int, int]) -> list[tuple[str, Rect]]:
    """The panels of ``view`` in a view of ``size``, as GL rects from its bottom-left: ``split`` puts
    the slice ("squares") left of the mesh ("cubes") in a wide view and above it in a tall one."""
    w, h = size
    if view == "split" and h > w:
        half = h // 2
        return [("squares", (0, h - half, w, half)), ("cubes", (0, 0, w, h - half))]
    if view == "split":
        half = w // 2
        return [("squares", (0, 0, half, h)), ("cubes", (half, 0, w - half, h))]
    return [(view, (0, 0, w, h))]


def top_band(rect: Rect) -> Rect:
    """The top of ``rect``, no taller than a 16:9 view as wide: text sized by it stays readable and
    fits in a tall, narrow view (the labels' size follows the rect's height)."""
    x, y, w, h = rect
    b = min(h, max(int(w * 0.5625), 1))
    return (x, y + h - b, w, b)


def bottom_band(rect: Rect) -> Rect:
    """The bottom of ``rect``, as :func:`top_band`."""
    x, y, w, h = rect
    return (x, y, w, min(h, max(int(w * 0.5625), 1)))


def title(labels: Labels, rect: Rect, text: str, subtitle: str) -> int:
    """The view's title (and subtitle) along its top; returns the height it took."""
    return labels.title(top_band(rect), text, subtitle)


def below_title(rect: Rect, title_h: int) -> Rect:
    """``rect`` less its top ``title_h`` pixels (where the title is)."""
    x, y, w, h = rect
    return (x, y, w, max(h - title_h, 1))


def row_legend(labels: Labels, rect: Rect, entries: Sequence[tuple[str, Sequence[float]]], px: int,
               dry: bool = False) -> int:
    """Legend entries side by side along the bottom of ``rect``, wrapped into rows; returns the
    height used. ``dry``: measure only."""
    if not labels.enabled or not entries:
        return 0
    line = labels.size("Mg", px)[1]
    rows: list[list[tuple[str, Sequence[float], int]]] = [[]]
    used = 0
    for name, color in entries:
        text = f"■ {name}"
        w = labels.size(text, px)[0] + 4
        if rows[-1] and used + w > rect[2] - 8:
            rows.append([])
            used = 0
        rows[-1].append((text, color, w))
        used += w
    if not dry:
        for i, row in enumerate(rows):
            x = (rect[2] - sum(w for _, _, w in row)) / 2
            for text, color, w in row:
                labels.text(rect, text, x, rect[3] - (len(rows) - i) * line - 2, px, color, box=NO_BOX)
                x += w
    return len(rows) * line + 4


def squares_legend(show_exact: bool) -> list[tuple[str, tuple[float, float, float]]]:
    entries = [("contour", CONTOUR), ("crossings", CROSSING)]
    if show_exact:
        entries.append(("exact contour", EXACT))
    return [*entries, ("inside f < iso", INSIDE), ("outside", OUTSIDE)]


def squares_plot(labels: Labels, rect: Rect, show_exact: bool) -> tuple[Rect, int]:
    """Where the square slice plot goes in ``rect`` below its title, leaving room for the axes'
    words and the legend: ``(plot GL rect, legend height)``."""
    x, y, w, h = rect
    if not labels.enabled:
        side = max(min(w, h) - 2 * max(h // 20, 1), 1)
        return (x + (w - side) // 2, y + (h - side) // 2, side, side), 0
    px = labels.px(rect, 0.85)
    line = labels.size("0", px)[1]
    legend = row_legend(labels, rect, squares_legend(show_exact), labels.px(rect, 0.85), dry=True)
    left = labels.size("−1", px)[0] + 4
    top, bottom = line + 2, 2 * line + 4 + legend
    side = max(min(w - 2 * left - 8, h - top - bottom), 1)
    return (x + (w - side) // 2, y + bottom + (h - top - bottom - side) // 2, side, side), legend


def squares_words(labels: Labels, rect: Rect, plot: Rect, show_exact: bool, cases: np.ndarray | None,
                  grid: np.ndarray) -> None:
    """The slice plot's axes (x, y over [-1, 1]), its legend, and the case of each cell when the
    grid is coarse enough to read them."""
    if not labels.enabled:
        return
    labels.axes(rect, plot, PLOT_RANGE, PLOT_RANGE, "x", "y", xticks=(-1, 0, 1), yticks=(-1, 0, 1))
    row_legend(labels, rect, squares_legend(show_exact), labels.px(rect, 0.85))
    n = len(grid) - 1
    if cases is None or n > 8:
        return
    cell = plot[2] / (PLOT_RANGE[1] - PLOT_RANGE[0]) * (grid[1] - grid[0])
    px = int(np.clip(cell * 0.22, 7, labels.px(rect)))
    ox, oy = plot[0] - rect[0], rect[1] + rect[3] - (plot[1] + plot[3])
    for i in range(n):
        for j in range(n):
            cx = ox + (0.5 * (grid[i] + grid[i + 1]) - PLOT_RANGE[0]) / (PLOT_RANGE[1] - PLOT_RANGE[0]) * plot[2]
            cy = oy + (PLOT_RANGE[1] - 0.5 * (grid[j] + grid[j + 1])) / (PLOT_RANGE[1] - PLOT_RANGE[0]) * plot[3]
            labels.text(rect, str(int(cases[i, j])), cx - cell * 0.3, cy - cell * 0.3, px, DIM, "tl", NO_BOX)


def project(mvp: np.ndarray, points: np.ndarray, rect: Rect) -> np.ndarray:
    """World points ``(n, 3)`` to pixels from ``rect``'s top-left: ``(n, 2)``."""
    c = np.c_[points, np.ones(len(points))] @ mvp.T
    ndc = c[:, :2] / c[:, 3:4]
    return np.stack([(ndc[:, 0] + 1) * rect[2] / 2, (1 - ndc[:, 1]) * rect[3] / 2], axis=1)


def corner_words(labels: Labels, rect: Rect, mvp: np.ndarray, corners: np.ndarray, inside: np.ndarray,
                 dot_px: float) -> None:
    """Each cube corner's number beside its dot, and the legend."""
    if not labels.enabled:
        return
    px = labels.px(top_band(rect))
    for k, p in enumerate(project(mvp, corners, rect)):
        labels.text(rect, str(k), p[0] + dot_px * 0.5, p[1] - dot_px * 0.5, px, INSIDE if inside[k] else OUTSIDE,
                    "bl")
    labels.legend(bottom_band(rect), [("inside corner (bit set)", INSIDE), ("outside corner", OUTSIDE),
                                      ("triangles of the case", CONTOUR)], corner="bl")
