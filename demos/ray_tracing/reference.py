"""CPU references for the ray tracer (lecture section 5 with the Phong model of section 6), numpy float64.

Per pixel, as ``shaders/ray_tracing/trace.frag``:

1. **primary ray** ``r(t) = o + t d`` from the focal point through the pixel centre
   (:func:`viewer.rays.generate_rays`);
2. **nearest hit** among all triangles (:func:`viewer.rays.nearest_hit`; linear search — the grid of
   :mod:`demos.ray_tracing.grid` gives the same answer faster) by the watertight test of Woop, Benthin
   and Wald (:func:`viewer.rays.watertight`: permute, shear, edge functions ``U, V, W`` with an exact
   sign) or, with ``method="moller_trumbore"``, by the lecture's Möller–Trumbore
   ``[t, b1, b2] = 1/((d×e2)·e1) [(s×e1)·e2, (d×e2)·s, (s×e1)·d]``;
3. **shading** at ``p = o + t d`` with the facing normal ``N`` (the geometric normal, flipped towards
   the viewer) — ambient + Lambert + Phong: ``I = k_a c + V (c max(N·L, 0) + k_s max(R·E, 0)^n)``
   with ``L`` towards the light, ``R = 2 (N·L) N - L``, ``E = -d``;
4. **shadow ray** from ``p + ε N`` towards the light: ``V = 0`` when it hits anything before the light;
5. **reflected ray** at a mirror: ``r = d - 2 (d·N) N`` from ``p + ε N``; the mirror's colour is
   ``(1 - ρ) I + ρ I_reflected`` while bounces are left (its own ``I`` once they are used up).

A ray that hits nothing sees the background ``mix(low, high, ½ + ½ d_y)``.

:func:`edge_ray_labels` is the CPU side of ``show = edge_rays``: rays aimed exactly at shared edges
and vertices (:mod:`demos.ray_tracing.edges`) and what they did.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from demos.ray_tracing.edges import Topology, aim_at_edges, leak_labels
from demos.ray_tracing.scene import Scene
from viewer.rays import generate_rays, nearest_hit, reflect

__all__ = [
    "BG_HIGH",
    "BG_LOW",
    "EDGE_EPS",
    "OFFSET",
    "T_MIN",
    "Material",
    "background",
    "edge_ray_labels",
    "phong",
    "pixel_ray",
    "primary_hits",
    "ray_path",
    "trace",
    "trace_rays",
]

#: secondary rays start this far off the surface along the facing normal (scene units)
OFFSET = 1e-3
#: hits closer than this along a secondary ray are ignored
T_MIN = 1e-4
#: pixels whose rays pass within this barycentric distance of a triangle edge are where float32 (GPU)
#: and float64 (CPU) may pick different triangles
EDGE_EPS = 1e-4
BG_LOW = np.array([0.07, 0.08, 0.10])
BG_HIGH = np.array([0.20, 0.25, 0.34])


@dataclass(frozen=True)
class Material:
    """The shading constants: ambient ``k_a``, specular ``k_s``, shininess ``n``, mirror reflectance ``ρ``."""

    ambient: float = 0.12
    specular: float = 0.5
    shininess: float = 40.0
    reflectance: float = 0.85


def background(d: np.ndarray) -> np.ndarray:
    """What a ray that hits nothing sees: ``mix(low, high, clamp(½ + ½ d_y, 0, 1))``, ``(n, 3)``."""
    k = np.clip(0.5 + 0.5 * np.asarray(d)[:, 1:2], 0.0, 1.0)
    return BG_LOW + (BG_HIGH - BG_LOW) * k


def phong(color: np.ndarray, n: np.ndarray, light_dir: np.ndarray, eye_dir: np.ndarray, visible: np.ndarray,
          mat: Material) -> np.ndarray:
    """``I = k_a c + V (c max(N·L, 0) + k_s max(R·E, 0)^n)``, ``R = 2 (N·L) N - L`` (white light);
    all ``(n, 3)`` unit vectors / colours, ``visible (n,)`` float (the shadow ray's answer)."""
    ndl = np.sum(n * light_dir, axis=1)
    r = 2.0 * ndl[:, None] * n - light_dir
    rde = np.maximum(np.sum(r * eye_dir, axis=1), 0.0)
    spec = np.where(ndl > 0.0, mat.specular * rde ** mat.shininess, 0.0)
    diffuse = color * np.maximum(ndl, 0.0)[:, None]
    return mat.ambient * color + visible[:, None] * (diffuse + spec[:, None])


def primary_hits(scene: Scene, view: np.ndarray, proj: np.ndarray, size: tuple[int, int],
                 method: str = "watertight") -> dict[str, np.ndarray]:
    """The nearest hit of every pixel's primary ray: ``t, b1, b2, margin (h, w)`` float64 (``t = -1``
    on a miss), ``triangle (h, w)`` int64 (-1), ``hit (h, w)`` bool."""
    w, h = size
    eye, d = generate_rays(view, proj, size)
    d = d.reshape(-1, 3)
    hits = nearest_hit(np.broadcast_to(eye, d.shape), d, scene.corners, 0.0, margins=True,
                       groups=scene.object_ranges, method=method)
    out = {"t": np.where(hits.hit, hits.t, -1.0), "triangle": hits.triangle, "b1": hits.b1, "b2": hits.b2,
           "margin": hits.margin, "hit": hits.hit}
    return {k: v.reshape(h, w) for k, v in out.items()}


def trace(scene: Scene, view: np.ndarray, proj: np.ndarray, size: tuple[int, int], light: Sequence[float],
          bounces: int, shadows: bool, mat: Material, method: str = "watertight") -> dict[str, np.ndarray]:
    """Whitted-style ray tracing of every pixel: ``image (h, w, 3)`` float64 in [0, 1] and
    ``fragile (h, w)`` bool — some ray of the pixel (primary, shadow or reflected) passed within
    :data:`EDGE_EPS` of a triangle edge, where float32 may decide differently. ``method``: the
    ray–triangle test of every ray (:data:`viewer.rays.METHODS`)."""
    w, h = size
    eye, dirs = generate_rays(view, proj, size)
    d = dirs.reshape(-1, 3)
    color, fragile = trace_rays(scene, np.broadcast_to(eye, d.shape), d, light, bounces, shadows, mat, method)
    return {"image": color.reshape(h, w, 3), "fragile": fragile.reshape(h, w)}


def trace_rays(scene: Scene, origins: np.ndarray, directions: np.ndarray, light: Sequence[float], bounces: int,
               shadows: bool, mat: Material, method: str = "watertight") -> tuple[np.ndarray, np.ndarray]:
    """:func:`trace` for given primary rays ``(n, 3)``: ``color (n, 3)`` in [0, 1] and ``fragile (n,)``."""
    d = np.array(directions, dtype=np.float64).reshape(-1, 3)
    n_px = len(d)
    o = np.array(np.broadcast_to(origins, d.shape), dtype=np.float64)
    lpos = np.asarray(light, dtype=np.float64)
    normals = scene.normals()
    color = np.zeros((n_px, 3))
    weight = np.ones(n_px)
    fragile = np.zeros(n_px, dtype=bool)
    alive = np.arange(n_px)
    for depth in range(int(bounces) + 1):
        if not len(alive):
            break
        hits = nearest_hit(o[alive], d[alive], scene.corners, 0.0 if depth == 0 else T_MIN, margins=True,
                           groups=scene.object_ranges, method=method)
        fragile[alive] |= hits.margin < EDGE_EPS
        miss = ~hits.hit
        color[alive[miss]] += weight[alive[miss], None] * background(d[alive[miss]])
        a = alive[hits.hit]
        tri = hits.triangle[hits.hit]
        p = o[a] + hits.t[hits.hit][:, None] * d[a]
        nrm = normals[tri]
        nrm = np.where((np.sum(nrm * d[a], axis=1) > 0.0)[:, None], -nrm, nrm)
        p_off = p + OFFSET * nrm
        to_light = lpos - p_off
        dist = np.linalg.norm(to_light, axis=1)
        ldir = to_light / np.maximum(dist, 1e-300)[:, None]
        visible = np.ones(len(a))
        if shadows:
            sh = nearest_hit(p_off, ldir, scene.corners, T_MIN, dist, margins=True, groups=scene.object_ranges,
                             method=method)
            visible = (~sh.hit).astype(np.float64)
            fragile[a] |= sh.margin < EDGE_EPS
        local = phong(scene.colors[tri], nrm, ldir, -d[a], visible, mat)
        bounce = scene.mirror[tri] & (depth < bounces)
        keep = np.where(bounce, 1.0 - mat.reflectance, 1.0)
        color[a] += (weight[a] * keep)[:, None] * local
        nxt = a[bounce]
        weight[nxt] *= mat.reflectance
        d[nxt] = reflect(d[nxt], nrm[bounce])
        o[nxt] = p_off[bounce]
        alive = nxt
    return np.clip(color, 0.0, 1.0), fragile


def pixel_ray(view: np.ndarray, proj: np.ndarray, size: tuple[int, int], pixel: tuple[int, int]
              ) -> tuple[np.ndarray, np.ndarray]:
    """The primary ray ``(o (3,), d (3,))`` of one pixel ``(column, row)``, row 0 at the top."""
    w, h = size
    i, j = pixel
    inv_vp = np.linalg.inv(proj @ view)
    ndc = np.array([2.0 * (i + 0.5) / w - 1.0, 2.0 * (h - 1 - j + 0.5) / h - 1.0, -1.0, 1.0])
    q = inv_vp @ ndc
    eye = np.linalg.inv(view)[:3, 3]
    d = q[:3] / q[3] - eye
    return eye, d / np.linalg.norm(d)


def ray_path(scene: Scene, origin: np.ndarray, direction: np.ndarray, light: Sequence[float], bounces: int,
             shadows: bool, miss_length: float = 3.0, method: str = "watertight"
             ) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """The rays one pixel traces, as in :func:`trace`: ``[(kind, start (3,), end (3,))]`` with kind
    ``primary`` / ``reflected`` (to the hit, or ``miss_length`` on when it misses), ``shadow_lit``
    (to the light) or ``shadow_blocked`` (to the occluder)."""
    o, d = np.asarray(origin, dtype=np.float64), np.asarray(direction, dtype=np.float64)
    lpos = np.asarray(light, dtype=np.float64)
    normals = scene.normals()
    out: list[tuple[str, np.ndarray, np.ndarray]] = []
    for depth in range(int(bounces) + 1):
        kind = "primary" if depth == 0 else "reflected"
        h = nearest_hit(o[None], d[None], scene.corners, 0.0 if depth == 0 else T_MIN, method=method)
        if not h.hit[0]:
            out.append((kind, o, o + miss_length * d))
            break
        tri = int(h.triangle[0])
        p = o + h.t[0] * d
        out.append((kind, o, p))
        n = normals[tri] if normals[tri] @ d <= 0 else -normals[tri]
        p_off = p + OFFSET * n
        if shadows:
            to_light = lpos - p_off
            dist = float(np.linalg.norm(to_light))
            ldir = to_light / max(dist, 1e-300)
            sh = nearest_hit(p_off[None], ldir[None], scene.corners, T_MIN, dist, method=method)
            out.append(("shadow_blocked", p, p_off + sh.t[0] * ldir) if sh.hit[0] else ("shadow_lit", p, lpos))
        if not (scene.mirror[tri] and depth < bounces):
            break
        d = reflect(d, n)
        o = p_off
    return out


def edge_ray_labels(scene: Scene, topology: Topology, view: np.ndarray, proj: np.ndarray, size: tuple[int, int],
                    primary: dict[str, np.ndarray], method: str = "watertight") -> np.ndarray:
    """The edge view on the CPU: each pixel's primary hit (``primary``, as :func:`primary_hits` gives it)
    becomes a ray from the eye aimed at the nearest point of a shared edge or vertex of its triangle
    (:func:`demos.ray_tracing.edges.aim_at_edges`), rounded to float32 as the GPU gets it, traced with
    ``method`` in float64; ``(h, w)`` int64 labels (:func:`demos.ray_tracing.edges.leak_labels`:
    0 not aimed, 1 stopped at its point, 2 and 3 leaked)."""
    w, h = size
    eye, d = generate_rays(view, proj, size)
    d = d.reshape(-1, 3)
    seen = primary["hit"].reshape(-1)
    points = eye + np.where(seen, primary["t"].reshape(-1), 0.0)[:, None] * d
    aim = aim_at_edges(scene.corners, topology, eye, points, primary["triangle"].reshape(-1), d)
    o32 = np.broadcast_to(eye.astype(np.float32).astype(np.float64), d.shape)
    d32 = aim.direction.astype(np.float32).astype(np.float64)
    hits = nearest_hit(o32, d32, scene.corners.astype(np.float32).astype(np.float64), 0.0,
                       groups=scene.object_ranges, method=method)
    return leak_labels(hits.hit, hits.t, aim.distance.astype(np.float32)).reshape(h, w)
