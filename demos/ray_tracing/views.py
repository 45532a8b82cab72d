"""What each of the ray tracer's views shows, on the CPU, per primary ray — the colours trace.frag writes
for ``show = normals, depth, triangle_tests, triangle_id, edge_rays`` (``shaded`` is
:func:`demos.ray_tracing.reference.trace_rays`) — and the window's frame in an offset view for the
displayed-path checks. Used by :mod:`demos.ray_tracing.checks` and :mod:`demos.ray_tracing.explain`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.ray_tracing.reference import background
from demos.ray_tracing.scene import Scene
from viewer.compare import label_colors

RELIEF_DIR = np.array([0.3, 1.0, 0.5]) / np.linalg.norm([0.3, 1.0, 0.5])  # trace.frag: relief's light
LEAK_FAR = np.array([1.0, 0.0, 1.0])  # an aimed ray that went through and saw the far side
LEAK_NONE = np.array([0.0, 1.0, 1.0])  # ... and saw nothing
OFFSET = (11, 6)  # px: the checks' view sits this far inside a larger target, as the window's sub-view


def depth_range(scene: Scene, eye: np.ndarray) -> tuple[float, float]:
    """The depth view's range: from 0.6 × the nearest corner of the scene's box to its farthest corner
    (every hit lies inside the box, so no hit is farther)."""
    lo, hi = scene.bounds
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    dist = np.linalg.norm(corners - np.asarray(eye, dtype=np.float64), axis=1)
    return max(float(dist.min()) * 0.6, 0.0), float(dist.max())


def facing_normals(scene: Scene, triangle: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The geometric normals of ``triangle (n,)`` flipped to face the rays ``d (n, 3)``: ``(n, 3)``."""
    n = scene.normals()[np.maximum(triangle, 0)]
    return np.where((np.sum(n * d, axis=1) > 0.0)[:, None], -n, n)


def heat(x: np.ndarray) -> np.ndarray:
    """Black → red → yellow → white: ``clamp((3x, 3x - 1, 3x - 2), 0, 1)``, ``(n, 3)``."""
    x = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)[:, None]
    return np.clip(np.hstack([3 * x, 3 * x - 1, 3 * x - 2]), 0.0, 1.0)


def view_colors(show: str, scene: Scene, d: np.ndarray, t: np.ndarray, triangle: np.ndarray,
                eye: np.ndarray, tests: np.ndarray | None = None, labels: np.ndarray | None = None) -> np.ndarray:
    """trace.frag's colour for primary rays ``d (n, 3)`` with nearest hits ``t, triangle (n,)``
    (``triangle < 0``: a miss), in [0, 1], ``(n, 3)``:

    - ``normals``: ``0.5 + 0.5 N`` (facing normal); ``depth``: ``0.1 + 0.9 (1 - clamp((t - near) / (far - near)))``;
    - ``triangle_id``: the id's label colour; ``triangle_tests``: ``heat(log(1 + tests) / log(1 + m))``
      dimmed by ``0.7 + 0.3 |N·L_relief|`` (misses too, undimmed);
    - ``edge_rays``: leaked rays magenta / cyan, the rest clay ``(1 or 0.6) (0.3 + 0.6 |N·L_relief|)`` by
      whether the aimed ray stopped at its point (``labels`` 1) or was not aimed (0).
    Misses show the background gradient (except in the tests view).
    """
    d = np.asarray(d, dtype=np.float64).reshape(-1, 3)
    hit = np.asarray(triangle) >= 0
    n = facing_normals(scene, np.asarray(triangle), d)
    relief = np.abs(n @ RELIEF_DIR)
    out = background(d)
    if show == "triangle_tests":
        dim = np.where(hit, 0.7 + 0.3 * relief, 1.0)
        return dim[:, None] * heat(np.log1p(np.asarray(tests, dtype=np.float64)) / np.log1p(scene.count))
    if show == "normals":
        col = 0.5 + 0.5 * n
    elif show == "depth":
        near, far = depth_range(scene, eye)
        g = 1.0 - np.clip((np.asarray(t) - near) / (far - near), 0.0, 1.0)
        col = np.repeat((0.1 + 0.9 * g)[:, None], 3, axis=1)
    elif show == "triangle_id":
        col = label_colors(np.asarray(triangle)).astype(np.float64) / 255.0
    elif show == "edge_rays":
        lab = np.asarray(labels)
        col = np.where((lab == 1)[:, None], 1.0, 0.6) * (0.3 + 0.6 * relief)[:, None]
        col = np.where((lab == 2)[:, None], LEAK_FAR, np.where((lab == 3)[:, None], LEAK_NONE, col))
        return np.where((hit | (lab >= 2))[:, None], col, out)
    else:
        raise ValueError(f"view_colors: no CPU colour for show = {show!r}")
    return np.where(hit[:, None], col, out)


def offset_frame(run: Any, camera: Any = None, **overrides: Any) -> np.ndarray:
    """The demo's own ``render`` (the window's programs and uniforms, no labels) with ``overrides`` on its
    values, from ``camera`` (default: the demo's starting one), into a view offset by ``OFFSET`` inside a
    larger target (:func:`viewer.render.render_in_view`): ``(h, w, 3)`` uint8, top row first."""
    from viewer.render import render_in_view

    saved = run.demo.values
    run.demo.values = saved.with_(**overrides)
    try:
        return render_in_view(run.ctx, run.demo, run.size, OFFSET, camera)
    finally:
        run.demo.values = saved
