"""The bidirectional demo's views: which estimates (slots) a view shows, and their layout.

- ``image``: the weighted sum ``Σ_{s,t} w_{s,t} C_{s,t}`` (or, with the path-tracer estimator, ``s ≤ 1``);
- ``strategies``: one sub-view per strategy ``(s, t)`` (Veach's thesis, figure 10.3): rows by the number
  of scene vertices ``k = s + t − 1``, columns by ``s``; each traced on its own with ``u_only = (s, t)``,
  weighted (the cells sum to the image) or not (each cell alone estimates all paths of its ``k``);
- ``compare``: the path tracer (``s ≤ 1``: NEE + MIS) and BDPT side by side at the same samples per pixel, or
  (``compare_at = time``) the path tracer at the samples BDPT's time buys (``demo.BidirectionalDemo.targets``).
"""

from __future__ import annotations

from dataclasses import dataclass

from demos.bidirectional.passes import ALL
from demos.bidirectional.reference import strategies

VIEWS = ("image", "strategies", "compare")


@dataclass(frozen=True)
class Slot:
    name: str
    title: str
    only: tuple[int, int] = ALL
    estimator: str | None = None  # None: the panel's


def slots(view: str, max_length: int) -> tuple[Slot, ...]:
    """The estimates ``view`` shows, in :func:`layout` order."""
    if view == "strategies":
        return tuple(Slot(f"s{s}t{t}", f"s={s}, t={t}", (s, t)) for s, t in strategies(max_length))
    if view == "compare":
        return (Slot("path", "path tracing (s ≤ 1: NEE + MIS)", estimator="path"),
                Slot("bdpt", "bidirectional (all s, t ≥ 2)", estimator="bdpt"))
    return (Slot("image", ""),)


def layout(view: str, max_length: int, rect: tuple[int, int, int, int]) -> list[tuple[int, int, int, int]]:
    """GL rects (bottom-left origin) of the view's sub-views inside ``rect``, in :func:`slots` order."""
    x, y, w, h = rect
    if view == "strategies":
        k_max = int(max_length)
        cw, ch = w // k_max, h // k_max
        return [(x + s * cw, y + h - k * ch, cw, ch) for s, t in strategies(k_max) for k in [s + t - 1]]
    if view == "compare":
        hw = w // 2
        return [(x, y, hw, h), (x + hw, y, w - hw, h)]
    return [rect]


def find(rects: list[tuple[int, int, int, int]], px: float, py: float, height: int) -> int | None:
    """The index of the rect holding the view pixel ``(px, py)`` (from the top-left of a view ``height`` tall)."""
    gy = height - py
    for i, (x, y, w, h) in enumerate(rects):
        if x <= px < x + w and y <= gy < y + h:
            return i
    return None
