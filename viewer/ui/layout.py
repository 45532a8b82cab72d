"""Where things go: the menu bar, the two sidebars and the 3D view between them.

Rectangles are in window units (what Dear ImGui uses); the demo's viewport is in framebuffer
pixels, which differ on HiDPI displays (``fb_scale`` = framebuffer size / window size).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Rect:
    x: float
    y: float
    w: float
    h: float

    def contains(self, px: float, py: float) -> bool:
        return self.x <= px < self.x + self.w and self.y <= py < self.y + self.h


@dataclass(frozen=True)
class Layout:
    window: tuple[float, float]
    fb_size: tuple[int, int]
    top: float
    left: Rect | None
    right: Rect | None
    view: Rect
    caption: Rect | None = None  # the band under the view that a story caption takes (never over it)
    dock: Rect | None = None  # the band under the view for the reference view (F3), above the caption

    @property
    def fb_scale(self) -> tuple[float, float]:
        w, h = self.window
        return self.fb_size[0] / max(w, 1.0), self.fb_size[1] / max(h, 1.0)

    def view_viewport(self) -> tuple[int, int, int, int]:
        """The 3D view as a GL viewport ``(x, y, w, h)`` in framebuffer pixels, origin bottom-left."""
        return self.gl_rect(self.view)

    def regions(self) -> tuple[tuple[Rect, bool], ...]:
        """The UI's areas beside the view, each redrawn on its own when its lists change
        (:mod:`viewer.ui.reuse`): ``(rect, is_sidebar)`` for the sidebars (their background is the
        panels' colour), the menu bar, the reference dock and the caption band, those there are."""
        bars = [(r, True) for r in (self.left, self.right) if r is not None]
        top = [(Rect(0.0, 0.0, self.window[0], self.top), False)] if self.top > 0 else []
        return (*bars, *top, *((r, False) for r in (self.dock, self.caption) if r is not None))

    def gl_rect(self, r: Rect) -> tuple[int, int, int, int]:
        """``r`` (window units, top-left origin) as a GL rectangle in framebuffer pixels, bottom-left origin."""
        sx, sy = self.fb_scale
        x0 = round(r.x * sx)
        x1 = round((r.x + r.w) * sx)
        top = round(r.y * sy)
        bottom = round((r.y + r.h) * sy)
        x0, x1 = max(0, x0), min(self.fb_size[0], x1)
        top, bottom = max(0, top), min(self.fb_size[1], bottom)
        w, h = max(1, x1 - x0), max(1, bottom - top)
        return x0, self.fb_size[1] - top - h, w, h

    def view_size(self) -> tuple[int, int]:
        vp = self.view_viewport()
        return vp[2], vp[3]

    def to_view(self, px: float, py: float) -> tuple[float, float]:
        """Window position to the demo's coordinates: framebuffer pixels from the view's top-left."""
        sx, sy = self.fb_scale
        return (px - self.view.x) * sx, (py - self.view.y) * sy


def _bands(x: float, y: float, w: float, h: float, caption_h: float, dock_h: float
           ) -> tuple[Rect, Rect | None, Rect | None]:
    """The view, the reference dock and the caption, stacked top to bottom in ``(x, y, w, h)``."""
    cap = float(round(min(max(caption_h, 0.0), 0.45 * h)))  # whole units: imgui puts windows on whole pixels,
    dock = float(round(min(max(dock_h, 0.0), 0.5 * (h - cap))))  # so a band's window meets the view's edge
    view = Rect(x, y, w, max(h - cap - dock, 1.0))
    dock_rect = Rect(x, y + view.h, w, dock) if dock > 0 else None
    caption = Rect(x, y + h - cap, w, cap) if cap > 0 else None
    return view, dock_rect, caption


def compute_layout(window: tuple[float, float], fb_size: tuple[int, int], top: float, left_w: float,
                   right_w: float, hide_ui: bool, caption_h: float = 0.0, dock_h: float = 0.0) -> Layout:
    """Sidebars of the given widths (squeezed on small windows); everything hidden in lecture mode.

    ``caption_h`` reserves a band of that height under the view for a story caption (capped at
    45 % of the height) and ``dock_h`` one above it for the reference view (at most half of what
    is left): the view shrinks, so neither ever covers what it shows.
    """
    w, h = window
    if hide_ui:
        view, dock, caption = _bands(0.0, 0.0, w, h, caption_h, dock_h)
        return Layout(window, fb_size, 0.0, None, None, view, caption, dock)
    left_w, right_w = min(left_w, 0.3 * w), min(right_w, 0.32 * w)  # the view keeps at least 38 %
    room = max(w - 160.0, 0.0)  # and at least 160 units
    if left_w + right_w > room:
        k = room / max(left_w + right_w, 1.0)
        left_w, right_w = left_w * k, right_w * k
    left_w, right_w = float(round(left_w)), float(round(right_w))
    body = max(h - top, 1.0)
    left = Rect(0.0, top, left_w, body)
    right = Rect(w - right_w, top, right_w, body)
    view, dock, caption = _bands(left_w, top, max(w - left_w - right_w, 1.0), body, caption_h, dock_h)
    return Layout(window, fb_size, top, left, right, view, caption, dock)
