"""The picture the window shows, on the CPU: where the inset and the light's frustum lie, the shadow map
pass 1 stores, and the colour of every visible point (pass 2 with Lambert's diffuse term).

Shared by the demo's ``render`` (the layout), its ``explain`` and the displayed-path checks (the CPU
side of ``frame_*`` in :mod:`demos.shadow_mapping.checks`). Plain numpy; no GL.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from demos.shadow_mapping.light import Light, light_of
from demos.shadow_mapping.reference import (
    ground_checker,
    light_direction,
    linear_depth,
    render_shadow_map,
    shade,
    shadow_map_visibility,
    spot_cone,
)
from demos.shadow_mapping.scene import build_scene
from viewer.params import Values

Rect = tuple[int, int, int, int]

BACKGROUND = (0.11, 0.12, 0.15)  # the view's clear colour
PANEL = (0.06, 0.06, 0.08)  # the inset panel's background
BORDER = (0.95, 0.85, 0.25)  # the yellow frame around the map
NO_SURFACE = (0.10, 0.13, 0.25)  # inset.frag's colour where the map holds the far plane
NDC_CORNERS = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], dtype=np.float64)
BOX_EDGES = [(0, 1), (2, 3), (0, 2), (1, 3), (4, 5), (6, 7), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)]


def inset_side(w: int, h: int) -> int:
    """The map's side in the inset: ``min(0.4 h, 0.3 w)`` px (no inset below 16 px)."""
    return int(min(0.4 * h, 0.3 * w))


def inset_rects(rect: Rect, side: int, band: int = 0, bar_w: int = 0, title_w: int = 0) -> tuple[Rect, Rect, Rect]:
    """The inset's ``panel``, the yellow ``border`` and the ``map`` viewport, GL's ``(x, y, w, h)`` in the
    target: top right of ``rect``, a title band of ``band`` px, a colour bar ``bar_w`` px wide, and a
    panel at least ``title_w`` px wide (all 0 without labels)."""
    x0, y0, w, h = rect
    pw = max(side + 8 + bar_w, title_w)
    panel = (x0 + w - pw - 8, y0 + h - band - side - 16, pw, band + side + 8)
    border = (panel[0], panel[1], side + 8, side + 8)
    return panel, border, (border[0] + 4, border[1] + 4, side, side)


def depth_range(light: Light) -> tuple[float, float]:
    """Light-space depth of the scene's nearest and farthest vertex, clamped to ``[near, far]`` (the
    inset's grey ramp and its colour bar)."""
    view, _ = light.matrices()
    z = -(build_scene().positions @ view[:3, :3].T + view[:3, 3])[:, 2]
    lo, hi = float(np.clip(z.min(), light.near, light.far)), float(np.clip(z.max(), light.near, light.far))
    return lo, max(hi, lo + 1e-3)


def frustum_segments(light: Light) -> np.ndarray:
    """The light's frustum (box) edges, ``(12, 2, 3)`` float64 world: NDC corners through ``(P_L B_L)^{-1}``."""
    view, proj = light.matrices()
    corners = np.hstack([NDC_CORNERS, np.ones((8, 1))]) @ np.linalg.inv(proj @ view).T
    corners = corners[:, :3] / corners[:, 3:4]
    return np.array([[corners[a], corners[b]] for a, b in BOX_EDGES])


def overlay_points(values: Values, view_proj: np.ndarray, size: tuple[int, int], reach: float = 1.5
                   ) -> np.ndarray:
    """Discs ``(n, 3)`` (x, y from the view's top-left, radius; px) that cover what the light's frustum
    lines, its axis and its dot may draw (none when the frustum is not drawn)."""
    h = size[1]
    if not values.show_frustum:
        return np.zeros((0, 3))
    light = light_of(values)
    segs = np.concatenate([frustum_segments(light), [[light.position, light.target]]])
    t = np.linspace(0.0, 1.0, 400)[:, None]
    pts = np.concatenate([np.concatenate([a + t * (b - a) for a, b in segs]), [light.position]])
    c = np.hstack([pts, np.ones((len(pts), 1))]) @ view_proj.T
    radii = np.full(len(pts), reach + 1.5 * h / 540)  # lines 2 px wide at 540 px high
    radii[-1] = reach + 7.0 * h / 540  # the light's dot, 14 px
    front = c[:, 3] > 1e-6
    x = (c[front, 0] / c[front, 3] + 1) / 2 * size[0]
    y = (1 - c[front, 1] / c[front, 3]) / 2 * h
    return np.stack([x, y, radii[front]], axis=1)


def overlay_mask(values: Values, view_proj: np.ndarray, size: tuple[int, int], reach: float = 1.5) -> np.ndarray:
    """Pixels the frustum's lines, the light's axis and its dot may cover, ``(h, w)`` bool, top row first."""
    w, h = size
    mask = np.zeros((h, w), dtype=bool)
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    for px, py, r in overlay_points(values, view_proj, size, reach):
        if -r <= px <= w + r and -r <= py <= h + r:
            x0, x1 = max(int(px - r), 0), min(int(px + r) + 1, w)
            y0, y1 = max(int(py - r), 0), min(int(py + r) + 1, h)
            mask[y0:y1, x0:x1] |= (xs[y0:y1, x0:x1] - px) ** 2 + (ys[y0:y1, x0:x1] - py) ** 2 <= r * r
    return mask


@lru_cache(maxsize=4)
def _depth_map(light: Light, resolution: int) -> np.ndarray:
    scene = build_scene()
    view, proj = light.matrices()
    depth = render_shadow_map(scene.positions, scene.triangles, view, proj, resolution)
    depth.setflags(write=False)
    return depth


def depth_map(values: Values) -> np.ndarray:
    """Pass 1 on the CPU for these values: ``(res, res)`` window depth, top row first (cached)."""
    return _depth_map(light_of(values), int(values.map_size))


def inset_grey(values: Values, uv: np.ndarray) -> np.ndarray:
    """inset.frag at map coordinates ``uv (n, 2)`` (bottom-left origin): texel ``⌊uv · res⌋``, its
    depth ``z = linear_depth(d)`` as grey ``0.15 + 0.85 (z - lo) / (hi - lo)`` (navy where ``d = 1``);
    ``(n, 3)`` float64."""
    light = light_of(values)
    depth = depth_map(values)[::-1]  # row 0 = bottom, as GL textures
    res = depth.shape[0]
    ij = np.clip(np.floor(np.asarray(uv, dtype=np.float64) * res).astype(np.int64), 0, res - 1)
    d = depth[ij[:, 1], ij[:, 0]]
    lo, hi = depth_range(light)
    g = 0.15 + 0.85 * np.clip((linear_depth(d, light.kind, light.near, light.far) - lo) / max(hi - lo, 1e-6), 0, 1)
    return np.where((d >= 1.0)[:, None], np.asarray(NO_SURFACE), np.repeat(g[:, None], 3, axis=1))


def surface_colors(values: Values, world: np.ndarray, normal: np.ndarray, albedo: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """scene.frag for visible points ``world``, unit ``normal``, ``albedo`` (each ``(n, 3)``): the displayed
    colour ``(n, 3)`` and the shadow test's visibility ``V (n,)`` (1 where the test is off)."""
    light = light_of(values)
    view, proj = light.matrices()
    n_dot_l = np.einsum("ij,ij->i", normal, light_direction(light.kind, light.position, light.target, world))
    if values.shadows:
        vis = shadow_map_visibility(world, normal, depth_map(values), light.kind, light.position, light.target,
                                    view, proj, light.near, light.far, light.extent, light.fov,
                                    values.bias_constant, values.bias_slope, int(values.pcf))
    else:
        vis = np.ones(len(world))
    k_d = albedo * ground_checker(world, normal)[:, None]
    cone = spot_cone(light.kind, light.position, light.target, light.fov, world)
    return shade(k_d, n_dot_l, vis, cone), vis
