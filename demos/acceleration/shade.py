"""The 3D view's pixels on the CPU: each primary ray's walk, its shadow ray and the colour trace.frag
writes for it (shaded, or the heat of a counter), and the title layer the view draws over them.

Shared by :mod:`demos.acceleration.explain` and the displayed-path checks (:mod:`demos.acceleration.checks`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.acceleration.overlay import DIM, TEXT, heat, overlay_3d
from demos.acceleration.reference import LABELS, OFFSET, T_MIN
from demos.acceleration.scene import GROUND_CELLS, LIGHT, scene_structure, scene_triangles

BG_LOW, BG_HIGH = np.array([0.07, 0.08, 0.10]), np.array([0.20, 0.25, 0.34])
MESH_COLOR, GROUND_COLOR = np.array([0.80, 0.82, 0.88]), np.array([0.55, 0.52, 0.46])


def resolution_of(values, kind: str) -> int | None:
    return int(values.grid_res) if kind == "grid" else int(values.hybrid_res) if kind == "hybrid" else None


def ray_basis(view: np.ndarray, proj: np.ndarray) -> np.ndarray:
    """``B (3, 3)`` with ``B (x, y, 1) = (P V)^{-1} (x, y, -1, 1) / w - eye`` (the unnormalised primary-ray
    direction of NDC ``(x, y)``, as :func:`viewer.rays.generate_rays`), in float64."""
    inv = np.linalg.inv(proj @ view)
    eye = np.linalg.inv(view)[:3, 3]

    def near(x: float, y: float) -> np.ndarray:
        q = inv @ np.array([x, y, -1.0, 1.0])
        return q[:3] / q[3] - eye

    c = near(0.0, 0.0)
    return np.stack([near(1.0, 0.0) - c, near(0.0, 1.0) - c, c], axis=1)


def title_3d(values) -> tuple[list[tuple[str, tuple]], tuple[str, float] | None]:
    """The 3D view's title lines and (for a heat map) its colour bar, as render draws them."""
    title = [(f"3D: {values.mesh}, {len(scene_triangles(values.mesh))} triangles, {LABELS[values.structure]}, GPU",
              TEXT)]
    bar = None
    if values.show != "shaded":
        what = "nodes visited" if values.show == "nodes" else "triangle tests"
        title.append((f"heat map: {what} per primary ray (0 … {values.heat_max})", DIM))
        bar = (what, float(values.heat_max))
    return title, bar


def title_mask(values, size: tuple[int, int]) -> np.ndarray:
    """Pixels the title layer covers (alpha > 0), ``(h, w)`` bool, top row first."""
    return overlay_3d(size, *title_3d(values))[..., 3] > 0


def shade_rays(values, o: np.ndarray, d: np.ndarray) -> dict[str, Any]:
    """trace.frag for primary rays ``o + t d`` (``(n, 3)``, unit ``d``) through the chosen structure:
    the walk and its shadow ray's walk (:class:`~demos.acceleration.traverse.Walk`), the facing normal
    ``N``, ``L``, the visibility ``V`` and the colour ``(n, 3)``: shaded ``c (0.15 + 0.85 V max(N·L, 0))``
    (``c`` the mesh's or the ground's), the background ``mix(low, high, ½ + ½ d_y)`` on a miss, or
    ``heat(count / heat_max)`` of the nodes visited or triangle tests."""
    kind = values.structure
    s = scene_structure(values.mesh, kind, resolution_of(values, kind))
    tri = scene_triangles(values.mesh)
    walk = s.walk(o, d)
    hit = walk.triangle >= 0
    k = np.maximum(walk.triangle, 0)
    n = np.cross(tri[k, 1] - tri[k, 0], tri[k, 2] - tri[k, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    n = np.where((np.sum(n * d, axis=1) > 0)[:, None], -n, n)
    p = o + np.where(hit, walk.t, 0.0)[:, None] * d + OFFSET * n
    to_light = np.asarray(LIGHT) - p
    dist = np.linalg.norm(to_light, axis=1)
    l_vec = to_light / dist[:, None]
    shadow = s.walk(p, l_vec, T_MIN, dist)  # trace.frag casts it from hits only: misses ignore it
    blocked = hit & (shadow.triangle >= 0)
    visible = np.where(blocked, 0.0, 1.0)
    mesh_count = len(tri) - 2 * GROUND_CELLS ** 2
    base = np.where((walk.triangle < mesh_count)[:, None], MESH_COLOR, GROUND_COLOR)
    ndl = np.sum(n * l_vec, axis=1)
    if values.show == "shaded":
        sky = BG_LOW + (BG_HIGH - BG_LOW) * np.clip(0.5 + 0.5 * d[:, 1:2], 0.0, 1.0)
        colors = np.where(hit[:, None], base * (0.15 + 0.85 * visible * np.maximum(ndl, 0.0))[:, None], sky)
    else:
        count = walk.nodes_visited if values.show == "nodes" else walk.primitive_tests
        colors = heat(count / float(values.heat_max))
    return {"walk": walk, "shadow": shadow, "hit": hit, "N": n, "L": l_vec, "p": p, "dist": dist, "V": visible,
            "base": base, "N·L": ndl, "colors": colors, "mesh_count": mesh_count, "triangles": len(tri)}
