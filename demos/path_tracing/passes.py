"""GL side of the path tracer: ``shaders/path_tracing/trace.frag`` with the scene bound, its uniforms,
and how many paths one pass may hold.

The progressive accumulation itself (the ping-ponged RGBA32F targets of the running means
``mean_N = mean_{N−B} + (x̄_B − mean_{N−B}) B/N``, whole passes headless, bands of rows in the window)
is :mod:`viewer.progressive`, shared with the bidirectional demo. The checks read the very targets the
window displays.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from demos.path_tracing.reference import ESTIMATORS
from viewer.progressive import LOOP_LIMIT, Accumulator, ProgressivePass, camera_uniforms

__all__ = ["LOOP_LIMIT", "PATHS_PER_DRAW", "Accumulator", "Tracer", "camera_uniforms", "max_batch",
           "trace_uniforms"]

PATHS_PER_DRAW = 1 << 19  # headless: paths in one draw call (llvmpipe has no watchdog; keep calls short)


def max_batch(triangles: int, emitters: int, max_bounces: int) -> int:
    """The most paths per pixel one pass may trace before llvmpipe's loop limiter cuts a loop short: the
    triangle loop runs (bounces + 1) times per path (twice with NEE) and the emitter search once per bounce."""
    per_path = (int(max_bounces) + 1) * max(int(triangles), int(emitters), 1)
    return max(1, LOOP_LIMIT // per_path)


def trace_uniforms(values: Mapping[str, Any], window: tuple[int, int] = (1, 1 << 20),
                   estimator: str | None = None) -> dict[str, Any]:
    """The estimator's uniforms from the parameter values (``estimator`` overrides ``values``)."""
    return {"u_estimator": ESTIMATORS.index(estimator or values["estimator"]),
            "u_max_bounces": int(values["max_bounces"]), "u_rr": bool(values["rr"]),
            "u_rr_start": int(values["rr_start"]), "u_window": tuple(int(w) for w in window),
            "u_seed": int(values["seed"]) & 0xFFFFFFFF}


class Tracer(ProgressivePass):
    """``trace.frag`` with the scene bound; :meth:`add` runs one pass into an :class:`Accumulator`."""

    fragment = "path_tracing/trace.frag"
    paths_per_draw = PATHS_PER_DRAW
    first_band = 4096

    def batch_limit(self, uniforms: Mapping[str, Any]) -> int:
        return max_batch(self.triangle_count, self.emitter_count, uniforms["u_max_bounces"])
