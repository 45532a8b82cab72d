"""Where the sampling demo's panels and their sub-views lie in the view (GL rects, bottom-left
origin), without GL: :meth:`SamplingDemo.render` draws with these rects and
:mod:`demos.sampling.explain` finds the sub-view under a pixel with the same ones.

``px(rect, k)`` is :meth:`viewer.labels.Labels.px` at the panel's label scale; ``scale`` is the
view height over 540 (line widths and margins).
"""

from __future__ import annotations

from collections.abc import Callable

from viewer.labels import text_px

Rect = tuple[int, int, int, int]
Px = Callable[[Rect, float], int]
ORDER = ("points", "disk", "hemisphere", "convergence")
SQUARE_LIM = (-0.03, 1.03)  # the sample-set square's axes
DISK_LIM = 1.06  # the disk and hemisphere squares show [−1.06, 1.06]²


def split(rect: Rect, cols: int, rows: int) -> list[Rect]:
    """Cells of ``rect`` row by row from the top (GL's bottom-left origin), each at least 1 px."""
    x, y, w, h = rect
    out = []
    for r in range(rows):
        for c in range(cols):
            x0, x1 = x + w * c // cols, x + w * (c + 1) // cols
            y1, y0 = y + h - h * r // rows, y + h - h * (r + 1) // rows
            out.append((x0, y0, max(1, x1 - x0), max(1, y1 - y0)))
    return out


def below(rect: Rect, top: int, bottom: int = 0, left: int = 0, right: int = 0) -> Rect:
    """``rect`` less margins (px) on each side, at least 1 px."""
    x, y, w, h = rect
    return (x + left, y + bottom, max(1, w - left - right), max(1, h - top - bottom))


def square_in(rect: Rect, margin: int) -> Rect:
    """The largest square inside ``rect`` less ``margin`` px on each side, centred."""
    x, y, w, h = rect
    s = max(1, min(w, h) - 2 * margin)
    return (x + (w - s) // 2, y + (h - s) // 2, s, s)


def label_px(scale: float) -> Px:
    """:meth:`Labels.px` for a labels scale (as the demo sets it before drawing a panel)."""
    return lambda rect, k=1.0: max(round(text_px(rect[3], scale) * k), 7)


def all_label_scale(size: tuple[int, int], frame_scale: float = 1.0) -> float:
    """The labels scale of the four-panel view: words sized for most of the view, not a quarter."""
    w, h = size
    return frame_scale * text_px(round(0.7 * min(h, w))) / text_px(max(h // 2, 1))


def panels(panel: str, view: Rect, frame_scale: float = 1.0) -> list[tuple[str, Rect, float]]:
    """``(name, inner rect, labels scale)`` of each panel shown in the ``view`` rect: all four in a
    2 × 2 grid, or one."""
    w, h = view[2], view[3]
    scale = max(h, 1) / 540
    m = max(1, int(3 * scale))
    if panel == "all":
        cells, ls = split(view, 2, 2), all_label_scale((w, h), frame_scale)
        names = ORDER
    else:
        cells, ls, names = [view], frame_scale, (panel,)
    return [(n, (x + m, y + m, max(1, cw - 2 * m), max(1, ch - 2 * m)), ls)
            for n, (x, y, cw, ch) in zip(names, cells, strict=True)]


def band(rect: Rect, px: Px, subtitle: bool = True) -> int:
    """Height kept at the top of ``rect`` for its title (and subtitle)."""
    return round(px(rect, 1.15) * 1.3 + (px(rect, 0.85) * 1.3 if subtitle else 0) + 6)


def bar_band(rect: Rect, px: Px) -> int:
    """Width kept at the right of ``rect`` for a colour bar (name, bar, ticks)."""
    return round(px(rect, 0.85) * 4.6) + 14


def name_height(rect: Rect, px: Px) -> int:
    return round(px(rect, 0.9) * 1.3) + 2


def points_square(rect: Rect, px: Px, scale: float) -> Rect:
    """The unit square of the sample-set panel (showing ``SQUARE_LIM``²)."""
    t = px(rect, 0.85)
    area = below(rect, band(rect, px) + round(t * 1.4), bottom=round(t * 2.8), left=round(t * 2.4))
    return square_in(area, max(2, int(4 * scale)))


def disk_squares(rect: Rect, px: Px, scale: float) -> dict[str, Rect]:
    """The disk panel's four squares: ``points_<kind>`` (±1.06) and ``heat_<kind>`` (±1), and the
    colour bar's band ``bar``."""
    bar = bar_band(rect, px)
    cells = split(below(rect, band(rect, px, subtitle=False), right=bar), 2, 2)
    out: dict[str, Rect] = {}
    for col, kind in enumerate(("disk_naive", "disk_uniform")):
        out["points_" + kind] = square_in(below(cells[col], name_height(rect, px)), max(2, int(3 * scale)))
        out["heat_" + kind] = square_in(below(cells[2 + col], name_height(rect, px)), max(2, int(3 * scale)))
    out["bar"] = (rect[0] + rect[2] - bar, cells[2][1], bar, cells[2][3])
    out["cells"] = cells  # type: ignore[assignment]
    return out


def hemisphere_squares(rect: Rect, px: Px, scale: float) -> dict[str, Rect]:
    """The hemisphere panel's two squares seen from above (±1.06) and the colour bar's band."""
    bar = bar_band(rect, px)
    cells = split(below(rect, band(rect, px, subtitle=False), right=bar), 2, 1)
    out = {kind: square_in(below(cell, name_height(rect, px)), max(2, int(6 * scale)))
           for cell, kind in zip(cells, ("hemisphere_uniform", "hemisphere_cosine"), strict=True)}
    out["bar"] = (rect[0] + rect[2] - bar, cells[0][1], bar, cells[0][3])
    out["cells"] = cells  # type: ignore[assignment]
    return out


def convergence_plot(rect: Rect, px: Px) -> Rect:
    """The log-log plot's rect in the convergence panel."""
    t = px(rect, 0.85)
    return below(rect, band(rect, px) + round(t * 1.4), bottom=round(t * 2.8), left=round(t * 3.4),
                 right=round(t * 2.0))


def locate(rect: Rect, pixel: tuple[int, int], view_h: int) -> tuple[float, float] | None:
    """``pixel`` (x, y from the view's top-left) as fractions ``(u, v)`` of ``rect`` measured at the
    pixel's centre from its bottom-left, or ``None`` outside it."""
    gx, gy = pixel[0] + 0.5, view_h - pixel[1] - 0.5
    u, v = (gx - rect[0]) / rect[2], (gy - rect[1]) / rect[3]
    return (u, v) if 0 <= u < 1 and 0 <= v < 1 else None
