"""GL side of the bidirectional path tracer: ``shaders/bidirectional/bdpt.frag`` with the scene bound, its
uniforms, and how many samples one pass may hold.

The progressive accumulation itself (the ping-ponged RGBA32F targets of the running means
``mean_N = mean_{N−B} + (x̄_B − mean_{N−B}) B/N``, whole passes headless, a band of rows of a one-sample
pass per window frame) is :mod:`viewer.progressive`, shared with the path tracer. The checks read the
very targets the window displays.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from demos.bidirectional.reference import HEURISTICS, s_max_of
from viewer import progressive
from viewer.gl import GLResources
from viewer.progressive import LOOP_LIMIT, ProgressivePass, camera_uniforms

__all__ = ["ALL", "LOOP_LIMIT", "PATHS_PER_DRAW", "Accumulator", "Sampler", "camera_uniforms", "max_batch",
           "trace_uniforms"]

PATHS_PER_DRAW = 1 << 17  # headless: samples in one draw call (llvmpipe has no watchdog; keep calls short)
ALL = (-1, -1)


def max_batch(triangles: int, groups: int, max_length: int) -> int:
    """Samples per pixel one pass may hold. llvmpipe's limiter counts every loop iteration of the invocation:
    a sample casts about ``k (k + 3) / 2`` rays of ``groups + triangles`` iterations and makes ``k (k + 1) / 2``
    connections whose MIS weight loops about ``2k`` times (``4k`` here, to be safe)."""
    k = int(max_length)
    per_sample = k * (k + 3) // 2 * (int(triangles) + int(groups)) + k * (k + 1) // 2 * 4 * k
    return max(1, LOOP_LIMIT // max(per_sample, 1))


def trace_uniforms(values: Mapping[str, Any], only: tuple[int, int] = ALL, weighted: bool = True,
                   estimator: str | None = None) -> dict[str, Any]:
    """The sampler's uniforms: path length, strategies (``estimator`` overrides the values'), heuristic."""
    p = {**dict(values), "estimator": estimator or values["estimator"]}
    return {"u_max_length": int(values["max_length"]), "u_s_max": s_max_of(p),
            "u_heuristic": HEURISTICS.index(values["heuristic"]), "u_only": tuple(int(x) for x in only),
            "u_weighted": bool(weighted), "u_seed": int(values["seed"]) & 0xFFFFFFFF}


class Sampler(ProgressivePass):
    """``bdpt.frag`` with a scene uploaded; :meth:`add` runs one pass into an :class:`Accumulator`."""

    fragment = "bidirectional/bdpt.frag"
    paths_per_draw = PATHS_PER_DRAW
    first_band = 2048

    def batch_limit(self, uniforms: Mapping[str, Any]) -> int:
        return max_batch(self.triangle_count, self.group_count, uniforms["u_max_length"])


class Accumulator(progressive.Accumulator):
    """:class:`viewer.progressive.Accumulator`, and the targets ``demo.estimate`` traces it to."""

    def __init__(self, gl: GLResources) -> None:
        super().__init__(gl)
        self.asked = self.target = 0  # the spp asked for last, the count it is traced to
