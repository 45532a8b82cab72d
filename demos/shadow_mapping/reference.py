"""CPU references for shadows (lecture sections 5 and 6), plain numpy float64, no GL.

Two independent answers to "is this visible point lit?":

1. **Shadow mapping** (section 6): render depth from the light (:func:`render_shadow_map`,
   through the shared rasteriser ``viewer.raster``), then compare each point's light-space depth
   with the stored one (:func:`shadow_map_visibility`), with the same bias rule and the same
   texel lookup as ``shaders/shadow_mapping/shadow.glsl``.
2. **Shadow rays** (section 5): from every point a ray towards the light, intersected with every
   triangle by Möller–Trumbore (:func:`shadow_rays`, through the shared ray tools
   ``viewer.rays.moller_trumbore`` and ``viewer.rays.ray_triangle_intersect``, re-exported here).
   This is the exact answer for the triangle mesh.

Conventions: points are ``(n, 3)`` float64 world positions; a point's *ray depth* is how far
along the light's ray it lies, in scene units: the axial ``z = -(B_L p)_z`` for the directional
light (parallel rays), the distance ``|B_L p|`` to the light for the spot light.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from viewer.rays import moller_trumbore, ray_triangle_intersect
from viewer.transforms import frustum_from_fov, look_at, orthographic, perspective, transform_points

__all__ = [
    "TAN_CLAMP_COS",
    "acne_share",
    "encode_mask",
    "ground_checker",
    "light_direction",
    "light_matrices",
    "light_space",
    "light_up",
    "linear_depth",
    "moller_trumbore",
    "ray_depth",
    "ray_triangle_intersect",
    "render_shadow_map",
    "shade",
    "shadow_map_visibility",
    "shadow_rays",
    "slope_scaled_bias",
    "spot_cone",
    "texel_secant",
    "texel_size",
]

#: below this cosine the slope term stops growing: tan θ is capped at 1/0.2 = 5
TAN_CLAMP_COS = 0.2


# --- the light's camera --------------------------------------------------------------------------

def light_up(position: Sequence[float], target: Sequence[float]) -> np.ndarray:
    """The ``up`` vector for the light's ``look_at``: +y, or +x when the light looks (almost) straight
    along y (``|w_y| > 0.99`` with ``w = normalize(position - target)``), where +y would be parallel."""
    w = np.asarray(position, dtype=np.float64) - np.asarray(target, dtype=np.float64)
    w = w / np.linalg.norm(w)
    return np.array([1.0, 0.0, 0.0]) if abs(w[1]) > 0.99 else np.array([0.0, 1.0, 0.0])


def light_matrices(kind: str, position: Sequence[float], target: Sequence[float], near: float, far: float,
                   extent: float, fov: float) -> tuple[np.ndarray, np.ndarray]:
    """The light's view ``B_L = look_at(position, target, up)`` and projection ``P_L``, ``(4, 4)`` float64.

    ``kind == "directional"``: parallel rays, so an orthographic box
    ``P_L = orthographic(-extent, extent, -extent, extent, near, far)``;
    ``kind == "spot"``: rays from a point, so a square perspective frustum
    ``P_L = perspective(l, r, b, t, near, far)`` with ``t = near tan(fov/2)``, ``r = t``.
    """
    view = look_at(position, target, light_up(position, target))
    if kind == "directional":
        proj = orthographic(-extent, extent, -extent, extent, near, far)
    elif kind == "spot":
        proj = perspective(*frustum_from_fov(fov, 1.0, near), near, far)
    else:
        raise ValueError(f"unknown light kind {kind!r}; expected 'directional' or 'spot'")
    return view, proj


def light_direction(kind: str, position: Sequence[float], target: Sequence[float],
                    points: np.ndarray) -> np.ndarray:
    """Unit vectors ``L`` from each point towards the light, ``(n, 3)`` float64.

    Directional: the same ``L = normalize(position - target)`` everywhere; spot:
    ``L = normalize(position - p)``.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    pos = np.asarray(position, dtype=np.float64)
    if kind == "directional":
        d = pos - np.asarray(target, dtype=np.float64)
        return np.broadcast_to(d / np.linalg.norm(d), p.shape).copy()
    d = pos - p
    return d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)


def linear_depth(window_depth: np.ndarray, kind: str, near: float, far: float) -> np.ndarray:
    """Window depth ``d ∈ [0, 1]`` back to light-space depth ``z`` (distance along the light's axis).

    Orthographic: ``z_ndc = (2z - (f + n)) / (f - n)``, so ``z = n + d (f - n)``.
    Perspective: ``z_ndc = (f + n)/(f - n) - 2fn / ((f - n) z)``, so
    ``z = 2fn / ((f + n) - z_ndc (f - n))`` with ``z_ndc = 2d - 1``.
    """
    d = np.asarray(window_depth, dtype=np.float64)
    if kind == "directional":
        return near + d * (far - near)
    z_ndc = 2.0 * d - 1.0
    return 2.0 * far * near / ((far + near) - z_ndc * (far - near))


def light_space(points: np.ndarray, view: np.ndarray, proj: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shadow-map coordinates and light distances of world points.

    ``e = B_L p``, ``c = P_L e``: returns ``uv (n, 2) = (c_xy / c_w + 1) / 2`` in [0, 1]² (bottom-left
    origin, as GL textures), the axial depth ``z (n,) = -e_z`` (what the frustum's near/far bound)
    and the distance from the light's eye point ``r (n,) = |e|``.
    """
    eye = transform_points(view, points)
    clip = eye @ proj.T
    w = np.where(np.abs(clip[:, 3]) < 1e-300, 1e-300, clip[:, 3])
    uv = (clip[:, :2] / w[:, None] + 1.0) * 0.5
    return uv, -eye[:, 2], np.linalg.norm(eye[:, :3], axis=1)


def ray_depth(kind: str, z: np.ndarray, r: np.ndarray) -> np.ndarray:
    """How far along the light's ray a point lies: the axial ``z`` for the directional light (its rays
    are parallel to the axis), the distance ``r`` to the light's position for the spot light."""
    return np.asarray(z if kind == "directional" else r, dtype=np.float64)


def texel_secant(kind: str, i: np.ndarray, j: np.ndarray, resolution: int, fov: float) -> np.ndarray:
    """``sec φ`` of the ray through the centre of texel ``(i, j)`` (φ: its angle to the light's axis),
    so that ``z · sec φ`` is the distance along that ray: ``sqrt(1 + (x t)² + (y t)²)`` with
    ``x = 2 (i + 1/2) / res - 1``, ``y`` likewise and ``t = tan(fov/2)``; 1 for parallel rays."""
    if kind == "directional":
        return np.ones(np.shape(i))
    t = np.tan(np.radians(fov) / 2.0)
    x = (2.0 * (np.asarray(i) + 0.5) / resolution - 1.0) * t
    y = (2.0 * (np.asarray(j) + 0.5) / resolution - 1.0) * t
    return np.sqrt(1.0 + x * x + y * y)


def texel_size(kind: str, z: np.ndarray, resolution: int, extent: float, fov: float) -> np.ndarray:
    """World size ``Δ`` of one shadow-map texel at ray depth ``z`` (:func:`ray_depth`): ``2·extent / res``
    for the orthographic box, ``2 z tan(fov/2) / res`` for the spot light's frustum (texels grow with z)."""
    z = np.asarray(z, dtype=np.float64)
    if kind == "directional":
        return np.full(z.shape, 2.0 * extent / resolution)
    return 2.0 * z * np.tan(np.radians(fov) / 2.0) / resolution


def slope_scaled_bias(n_dot_l: np.ndarray, texel: np.ndarray, constant: float, slope: float,
                      pcf: int = 0) -> np.ndarray:
    """``bias = b_const + b_slope · (k + 1) · Δ · tan θ`` with ``cos θ = N·L`` (scene units of ray depth).

    A surface tilted by θ from the light changes its light depth by ``tan θ`` per unit of sideways
    distance, so across one texel of world size ``Δ`` (:func:`texel_size`) its depth varies by
    ``Δ tan θ``; a PCF tap ``k`` texels away (``k = pcf``) looks ``k`` texels farther. So ``b_slope``
    is counted in texels (about 1 removes acne) and ``b_const`` in scene units.
    ``tan θ = sqrt(1 - c²) / max(c, 0.2)`` with ``c = clamp(N·L, 0, 1)``: at most 5, reached at grazing
    light and on faces turned away (which Lambert leaves dark anyway), so the bias stays bounded.
    """
    c = np.clip(np.asarray(n_dot_l, dtype=np.float64), 0.0, 1.0)
    tan_theta = np.sqrt(1.0 - c * c) / np.maximum(c, TAN_CLAMP_COS)
    return constant + slope * (pcf + 1) * np.asarray(texel, dtype=np.float64) * tan_theta


# --- 1. shadow mapping -------------------------------------------------------------------------

def render_shadow_map(positions: np.ndarray, triangles: np.ndarray, view: np.ndarray, proj: np.ndarray,
                      resolution: int) -> np.ndarray:
    """Pass 1 on the CPU: the light's depth map, ``(res, res)`` float64 window depth in [0, 1]
    (1.0 where nothing was drawn), **top row first**, through the shared rasteriser.

    ``clip = P_L B_L p`` for every vertex; the rasteriser divides by ``w``, applies the viewport
    and keeps the nearest depth at each pixel centre (no culling: both faces are drawn, as on the GPU).
    """
    from viewer.raster import rasterize

    clip = transform_points(proj @ view, positions)
    r = rasterize(clip, np.asarray(triangles), (resolution, resolution), None,
                  perspective_correct=False, cull_back=False)
    return np.asarray(r.depth, dtype=np.float64)


def shadow_map_visibility(points: np.ndarray, normals: np.ndarray, depth_map: np.ndarray, kind: str,
                          position: Sequence[float], target: Sequence[float], view: np.ndarray,
                          proj: np.ndarray, near: float, far: float, extent: float, fov: float,
                          bias_constant: float, bias_slope: float, pcf: int) -> np.ndarray:
    """Pass 2 on the CPU: the share of shadow-map taps that see each point, ``(n,)`` float64 in [0, 1].

    For a point ``p`` with unit normal ``N``: ``(uv, z, r) = light_space(p)`` and its ray depth
    ``ρ = ray_depth(z, r)``. The centre texel is ``(i, j) = floor(uv · res)`` (GLSL ``texelFetch``,
    row ``j`` counted from the bottom); the taps are ``(i + di, j + dj)`` for ``|di|, |dj| ≤ pcf``,
    clamped to the map (percentage-closer filtering: ``(2·pcf + 1)²`` taps, 1 for ``pcf = 0``).
    A tap stores how far its ray got, ``ρ_map = linear_depth(map[tap]) · texel_secant(tap)``, and
    sees the point when ``ρ - bias ≤ ρ_map`` with
    ``bias = slope_scaled_bias(N·L, texel_size(ρ), bias_constant, bias_slope, pcf)``.
    (Comparing distances along rays, not axial depths, keeps a surface that faces a spot light
    free of acne off the axis too.) Points outside the light's frustum (``uv ∉ [0, 1]²`` or
    ``z ∉ [near, far]``) count as lit: the map knows nothing about them.

    ``depth_map``: ``(res, res)`` window depth, top row first (as :func:`render_shadow_map` returns).
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    n = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    res = depth_map.shape[0]
    z_map = linear_depth(depth_map[::-1], kind, near, far)  # row 0 = bottom, as GL textures
    uv, z, r = light_space(p, view, proj)
    rho = ray_depth(kind, z, r)
    n_dot_l = np.einsum("ij,ij->i", n, light_direction(kind, position, target, p))
    bias = slope_scaled_bias(n_dot_l, texel_size(kind, rho, res, extent, fov), bias_constant, bias_slope, pcf)
    inside = np.all((uv >= 0.0) & (uv <= 1.0), axis=1) & (z >= near) & (z <= far)
    centre = np.floor(np.where(np.isfinite(uv), uv, 0.0) * res).astype(np.int64)
    lit = np.zeros(len(p))
    offsets = range(-pcf, pcf + 1)
    for dj in offsets:
        for di in offsets:
            i = np.clip(centre[:, 0] + di, 0, res - 1)
            j = np.clip(centre[:, 1] + dj, 0, res - 1)
            rho_map = z_map[j, i] * texel_secant(kind, i, j, res, fov)
            lit += (rho - bias <= rho_map)
    visibility = lit / float((2 * pcf + 1) ** 2)
    return np.where(inside, visibility, 1.0)


# --- 2. shadow rays (Möller–Trumbore) ------------------------------------------------------------

def shadow_rays(points: np.ndarray, kind: str, position: Sequence[float], target: Sequence[float],
                corners: np.ndarray, groups: Sequence[tuple[int, int]] | None = None,
                skip: np.ndarray | None = None, t_min: float = 1e-5) -> np.ndarray:
    """The lecture's shadow rendering: a shadow ray from every point towards the light; a point whose
    ray hits another triangle first is in shadow. Returns ``lit (n,) bool``.

    Directional light: ``d = normalize(position - target)``, ``t ∈ (t_min, ∞)``; spot light:
    ``d = normalize(position - p)``, ``t ∈ (t_min, |position - p|)`` (occluders behind the light do
    not count). ``skip`` is the triangle each point lies on (so a point never shadows itself);
    ``corners``, ``groups`` as in :func:`ray_triangle_intersect`.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    d = light_direction(kind, position, target, p)
    if kind == "directional":
        t_max: float | np.ndarray = np.inf
    else:
        t_max = np.linalg.norm(np.asarray(position, dtype=np.float64) - p, axis=1)
    hit, _, _ = ray_triangle_intersect(p, d, corners, t_min, t_max, groups, skip)
    return ~hit


def acne_share(shadowed: np.ndarray, region: np.ndarray) -> float:
    """Share of ``region`` (points that are truly lit, facing the light) wrongly marked ``shadowed``:
    ``|shadowed ∩ region| / |region|`` (both bool arrays of one shape)."""
    region = np.asarray(region, dtype=bool)
    count = int(region.sum())
    return float((np.asarray(shadowed, dtype=bool) & region).sum()) / count if count else 0.0


def encode_mask(covered: np.ndarray, visibility: np.ndarray) -> np.ndarray:
    """The checks' one-channel image, ``(h, w, 1)`` uint8: 0 where nothing is drawn, else
    ``64 + round(191 V)`` (64 = fully shadowed, 255 = fully lit), as ``mask.frag`` writes it.

    ``covered``: ``(h, w)`` bool; ``visibility``: ``(h, w)`` float64 in [0, 1] (or bool lit).
    """
    v = np.asarray(visibility, dtype=np.float64)
    out = np.where(np.asarray(covered, dtype=bool), 64.0 + np.round(191.0 * v), 0.0)
    return out.astype(np.uint8)[..., None]


# --- 3. the picture: Lambert's diffuse term times the shadow test ------------------------------

AMBIENT = 0.16  #: k_a i_a of scene.frag
DIFFUSE = 0.95  #: i_d of scene.frag (k_d is the object's colour)
DISPLAY_GAMMA = 1.15  #: scene.frag writes colour^(1/1.15)
CHECKER_CELL = 0.5  #: side of the ground's checker cells (scene units)
CHECKER_DARK = 0.9  #: albedo factor of the darker cells


def spot_cone(kind: str, position: Sequence[float], target: Sequence[float], fov: float,
              points: np.ndarray) -> np.ndarray:
    """A spot light lights only its cone: ``smoothstep(cos(fov/2), cos(0.85 fov/2), c)`` with
    ``c = normalize(p - position) · normalize(target - position)``, ``(n,)`` float64; 1 for the
    directional light."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if kind == "directional":
        return np.ones(len(p))
    pos = np.asarray(position, dtype=np.float64)
    axis = np.asarray(target, dtype=np.float64) - pos
    axis = axis / np.linalg.norm(axis)
    d = p - pos
    c = (d @ axis) / np.maximum(np.linalg.norm(d, axis=1), 1e-300)
    half = np.radians(fov) / 2.0
    e0, e1 = np.cos(half), np.cos(0.85 * half)
    x = np.clip((c - e0) / (e1 - e0), 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def ground_checker(points: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """The ground's soft checker (so shadows read on a projector): albedo factor ``(n,)`` float64,
    1 off the ground (``N_y ≤ 0.99`` or ``|p_y| ≥ 10⁻³``); on it, cell ``⌊(x, z) / 0.5⌋`` is dark
    (0.9) when the sum of its indices is odd."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    on = (n[:, 1] > 0.99) & (np.abs(p[:, 1]) < 1e-3)
    cell = np.floor(p[:, [0, 2]] / CHECKER_CELL)
    odd = np.mod(cell[:, 0] + cell[:, 1], 2.0) >= 1.0
    return np.where(on & odd, CHECKER_DARK, 1.0)


def shade(albedo: np.ndarray, n_dot_l: np.ndarray, visibility: np.ndarray, cone: np.ndarray) -> np.ndarray:
    """The displayed colour, ``(n, 3)`` float64 in [0, 1]: the lecture's ambient and diffuse terms
    ``I = k_a i_a + k_d max(N·L, 0) i_d`` with the shadow test's visibility ``V`` (and the spot's cone)
    on the light's term: ``I = k_d (i_a + i_d max(N·L, 0) V cone)``, ``k_a = k_d`` the albedo,
    ``i_a = 0.16``, ``i_d = 0.95``; shown as ``I^(1/1.15)`` (scene.frag's display curve), at most 1
    as the 8-bit target stores it."""
    a = np.asarray(albedo, dtype=np.float64).reshape(-1, 3)
    light = AMBIENT + DIFFUSE * np.maximum(np.asarray(n_dot_l, dtype=np.float64), 0.0) \
        * np.asarray(visibility, dtype=np.float64) * np.asarray(cone, dtype=np.float64)
    return np.clip(np.clip(a * light.reshape(-1, 1), 0.0, None) ** (1.0 / DISPLAY_GAMMA), 0.0, 1.0)
