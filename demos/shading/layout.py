"""The shading demo's layout: where each view and its surface go in the frame (``render`` and the
explanations use the same function). No GL."""

from __future__ import annotations

Rect = tuple[int, int, int, int]


def view_rects(rect: Rect, n: int, band: int = 0) -> tuple[int, list[tuple[Rect, Rect]]]:
    """``(gap, [(view_rect, surface_rect), ...])`` for ``n`` views in ``rect`` (GL's bottom-left origin):
    side by side when wide, one above the other (the first on top) when tall, ``gap`` px apart; each
    surface leaves a title ``band`` along its view's top when the view is taller than three bands."""
    x0, y0, w, h = rect
    stacked = h > w
    span = h if stacked else w
    gap = 2 if n > 1 and span >= 64 else 0
    part = max((span - gap * (n - 1)) // n, 1)
    out = []
    for k in range(n):
        size_k = part if k < n - 1 else span - k * (part + gap)
        r = (x0, y0 + h - k * (part + gap) - size_k, w, size_k) if stacked else (x0 + k * (part + gap), y0, size_k, h)
        view = (r[0], r[1], r[2], max(r[3] - band, 1)) if r[3] > 3 * band else r
        out.append((r, view))
    return gap, out
