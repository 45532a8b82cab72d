"""The path tracer's views: which estimates a view shows (its slots), their layout, and progress.

A *slot* is one accumulated estimate shown in one sub-view: the ``image`` view has one, ``partition``
four (the whole, and the lecture's emitted ``P(p̄1)``, direct ``P(p̄2)`` and indirect ``Σ P(p̄i)``, each
traced on its own with a window on the path length, so their sum is an independent estimate of the
whole), ``estimators`` three (BSDF sampling, NEE, MIS at the same sample count).

Progress (:mod:`viewer.progressive`): headless callers (``cglab shot``, the gallery, the checks) trace
every slot to ``spp`` in one ``render``; the window adds one band of rows of one pass per frame, sized to
a frame budget, so it stays responsive while the estimate refines (the rows already traced this pass are
shown over the previous pass).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from demos.path_tracing.passes import Accumulator, Tracer
from demos.path_tracing.reference import ALL_LENGTHS, PARTS
from viewer.progressive import FRAME_BUDGET, rate

__all__ = ["FRAME_BUDGET", "SLOTS", "VIEWS", "Slot", "advance", "layout", "rate"]

VIEWS = ("image", "partition", "estimators")


@dataclass(frozen=True)
class Slot:
    name: str
    title: str
    window: tuple[int, int] = ALL_LENGTHS
    estimator: str | None = None  # None: the panel's estimator


SLOTS: dict[str, tuple[Slot, ...]] = {
    "image": (Slot("image", ""),),
    "partition": (Slot("whole", "L = all paths"), Slot("emitted", "P(p̄₁): emitted", PARTS["emitted"]),
                  Slot("direct", "P(p̄₂): direct", PARTS["direct"]),
                  Slot("indirect", "P(p̄₃) + P(p̄₄) + …: indirect", PARTS["indirect"])),
    "estimators": (Slot("plain", "BSDF sampling", estimator="plain"),
                   Slot("nee", "light sampling (NEE)", estimator="nee"),
                   Slot("mis", "MIS (power heuristic)", estimator="mis")),
}


def layout(view: str, rect: tuple[int, int, int, int]) -> list[tuple[int, int, int, int]]:
    """GL rects (bottom-left origin) of the view's sub-views inside ``rect``, in :data:`SLOTS` order."""
    x, y, w, h = rect
    if view == "partition":
        hw, hh = w // 2, h // 2
        return [(x, y + h - hh, hw, hh), (x + hw, y + h - hh, w - hw, hh), (x, y, hw, h - hh),
                (x + hw, y, w - hw, h - hh)]
    if view == "estimators":
        cw = w // 3
        return [(x + i * cw, y, cw if i < 2 else w - 2 * cw, h) for i in range(3)]
    return [rect]


def advance(tracer: Tracer, acc: Accumulator, spp: int, uniforms: Mapping[str, Any], budget: float) -> float:
    """The window's step, :meth:`viewer.progressive.ProgressivePass.advance` (for ``bench/``)."""
    return tracer.advance(acc, spp, uniforms, budget)
