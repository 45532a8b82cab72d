"""Photon mapping (lecture section 6) in plain numpy: photon distribution, photon maps, the estimate.

**Photon distribution.** ``N`` photons leave the square light, each at a uniform point ``x_e`` of it,
in a cosine-weighted direction (the emitter is Lambertian), each carrying ``Φ_p = Φ / N`` (RGB),
so the emitted photons sum to the light's power ``Φ``. A photon is traced through the scene:

- at the specular sphere it is reflected or refracted (Fresnel picks one; the power is unchanged);
- at a Lambert surface it is **stored** (position, power), then survives Russian roulette with
  probability ``P = max(ρ)`` and goes on in a cosine-weighted direction with power ``Φ_p ρ / P``
  (so every stored photon of a white room has the same power, as the lecture asks);
- it ends when absorbed, when it leaves through the open front, or after ``BOUNCES`` vertices.

Each stored hit has a *kind*: ``DIRECT`` (L D: the first surface the photon met, computed by
shadow rays in the estimate instead), ``CAUSTIC`` (L S+ D: the caustic map), ``GLOBAL`` (after at
least one diffuse bounce: the global map). Specular vertices (``SPECULAR``) and the emission
(``EMITTED``) are kept in the records for the pictures, not stored in a map.

**Radiance estimate** from the nearest ``n`` photons of ``x`` (found in a k-d tree, :mod:`kdtree`),
assuming the surface locally flat so the sphere of radius ``r`` (the n-th distance) projects to a
disc ``ΔA = π r²``:  ``L_r(x, ω) ≈ Σ_{p=1..n} f_r(x, ω_p, ω) ΔΦ_p / ΔA``, with ``f_r = ρ/π`` (Lambert).

Records are ``(count, RECORDS, 8)`` float64: per vertex ``(x, y, z, kind, Φ_r, Φ_g, Φ_b, surface)``;
unused vertices have kind ``NONE`` (−1).
"""

from __future__ import annotations

import numpy as np

from demos.photon_mapping import scene
from demos.photon_mapping.kdtree import KdTree, brute_force_knn, build_kdtree, knn
from demos.photon_mapping.scene import (
    BACKGROUND,
    CAMERA_DEFAULTS,
    ID_LIGHT,
    ID_SPECULAR,
    LIGHT_CENTRE,
    LIGHT_HALF,
    light_radiance,
)
from viewer.random import rand

__all__ = [
    "BACKGROUND",
    "BOUNCES",
    "CAMERA_DEFAULTS",
    "CAUSTIC",
    "DIRECT",
    "EMITTED",
    "GLOBAL",
    "NONE",
    "RECORDS",
    "SPECULAR",
    "KdTree",
    "brute_force_knn",
    "build_kdtree",
    "emitted_power",
    "knn",
    "photon_map",
    "radiance_estimate",
    "rectangle_irradiance",
    "trace_photons",
]

NONE, DIRECT, CAUSTIC, GLOBAL, SPECULAR, EMITTED = -1, 0, 1, 2, 3, 4
BOUNCES = 6  # surface vertices traced per photon
RECORDS = BOUNCES + 1  # the emission and the vertices
KIND_NAMES = {DIRECT: "direct (L D)", CAUSTIC: "caustic (L S+ D)", GLOBAL: "global (L …D D)"}


def trace_photons(count: int, seed: int, power: float, glass: bool = True, spheres: bool = True) -> np.ndarray:
    """Emit and trace ``count`` photons of a light of power ``power`` (W) under ``seed``, exactly as
    ``shaders/photon_mapping/photons.vert`` does: ``(count, RECORDS, 8)`` float64 records (module docstring).

    Random numbers per photon, in order: 2 for the point on the light, 2 for the direction; then per
    vertex 1 at a specular surface (Fresnel) or 3 at a diffuse one (roulette, direction).
    """
    rec = np.zeros((count, RECORDS, 8))
    rec[:, :, 3] = NONE
    rec[:, :, 7] = -1
    s = scene.photon_states(count, seed)
    s, u1 = rand(s)
    s, u2 = rand(s)
    lx, lz = LIGHT_CENTRE
    o = np.stack([lx + (2.0 * u1 - 1.0) * LIGHT_HALF, np.ones(count), lz + (2.0 * u2 - 1.0) * LIGHT_HALF], axis=1)
    s, u3 = rand(s)
    s, u4 = rand(s)
    down = np.tile([0.0, -1.0, 0.0], (count, 1))
    d = scene.cosine_direction(down, u3, u4)
    phi = np.full((count, 3), power / max(count, 1))
    rec[:, 0, :3], rec[:, 0, 3], rec[:, 0, 4:7], rec[:, 0, 7] = o, EMITTED, phi, ID_LIGHT
    alive = np.ones(count, dtype=bool)
    diffuse_before = np.zeros(count, dtype=bool)
    specular_before = np.zeros(count, dtype=bool)
    for b in range(1, RECORDS):
        idx = np.flatnonzero(alive)
        if not len(idx):
            break
        t, ids, n = scene.intersect(o[idx], d[idx], spheres=spheres)
        hit = np.isfinite(t) & (ids != ID_LIGHT) & (ids >= 0)
        alive[idx[~hit]] = False
        idx, t, ids, n = idx[hit], t[hit], ids[hit], n[hit]
        p = o[idx] + t[:, None] * d[idx]
        rec[idx, b, :3], rec[idx, b, 4:7], rec[idx, b, 7] = p, phi[idx], ids
        spec = ids == ID_SPECULAR
        # specular vertex: one random number, a new direction, the power unchanged
        si = idx[spec]
        s[si], u = rand(s[si])
        dn = scene.specular_bounce(d[si], n[spec], u, glass)
        side = np.where(np.sum(dn * n[spec], axis=1) > 0.0, 1.0, -1.0)
        o[si] = p[spec] + (scene.EPS * side)[:, None] * n[spec]
        d[si] = dn
        rec[si, b, 3] = SPECULAR
        specular_before[si] = True
        # diffuse vertex: stored, then Russian roulette with P = max(ρ), then a cosine bounce
        di, nd, pd = idx[~spec], n[~spec], p[~spec]
        rec[di, b, 3] = np.where(diffuse_before[di], GLOBAL, np.where(specular_before[di], CAUSTIC, DIRECT))
        rho = scene.albedo(ids[~spec])
        keep_p = rho.max(axis=1)
        s[di], ur = rand(s[di])
        s[di], ua = rand(s[di])
        s[di], ub = rand(s[di])
        survive = ur < keep_p
        alive[di[~survive]] = False
        di, nd, pd, rho, keep_p, ua, ub = (x[survive] for x in (di, nd, pd, rho, keep_p, ua, ub))
        phi[di] = phi[di] * rho / keep_p[:, None]
        d[di] = scene.cosine_direction(nd, ua, ub)
        o[di] = pd + scene.EPS * nd
        diffuse_before[di] = True
    return rec


def emitted_power(records: np.ndarray) -> np.ndarray:
    """``Σ Φ_p`` over the emission records, RGB ``(3,)`` float64: equals the light's ``Φ`` (each is ``Φ/N``)."""
    r = np.asarray(records, dtype=np.float64)
    return r[:, 0, 4:7].sum(axis=0)


def photon_map(records: np.ndarray, kinds: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The stored photons of ``kinds`` (e.g. ``(GLOBAL,)``): positions ``(m, 3)``, powers ``(m, 3)``
    and surface ids ``(m,)`` float64, in record order."""
    flat = np.asarray(records, dtype=np.float64).reshape(-1, 8)
    sel = np.isin(np.rint(flat[:, 3]).astype(np.int64), kinds)
    return flat[sel, :3], flat[sel, 4:7], flat[sel, 7]


def radiance_estimate(tree: KdTree, power: np.ndarray, points: np.ndarray, rho: np.ndarray, n: int,
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The lecture's estimate ``L_r(x) ≈ Σ_{p ≤ n} (ρ/π) ΔΦ_p / (π r²)`` at ``points (q, 3)`` of Lambert
    albedo ``rho (q, 3)``, from the photons of ``tree`` with RGB ``power (m, 3)``.

    ``r`` is the distance to the n-th nearest photon (``n`` clipped to the photons there are).
    Returns the radiance ``(q, 3)`` and ``r (q,)`` float64 (zeros and ``inf`` without photons).
    """
    q = len(points)
    if tree.size == 0 or q == 0:
        return np.zeros((q, 3)), np.full(q, np.inf)
    k = int(min(max(n, 1), tree.size))
    idx, dist = knn(tree, points, k)
    r = dist[:, -1]
    flux = power[idx].sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        area = np.pi * r * r
        est = np.where(area[:, None] > 0, (rho / np.pi) * flux / area[:, None], 0.0)
    return est, r


def rectangle_irradiance(points: np.ndarray, normals: np.ndarray, le: float,
                         light_centre: tuple[float, float] = LIGHT_CENTRE) -> np.ndarray:
    """Exact irradiance ``E(x)`` from the unoccluded square light of radiance ``le`` (Lambert's polygon
    formula): ``E = (L_e / 2) Σ_i γ_i  n · (r_i × r_{i+1}) / |r_i × r_{i+1}|``, ``r_i`` the unit vectors
    to the light's corners in order, ``γ_i`` the angle between consecutive ones. ``(q,)`` float64."""
    lx, lz = light_centre
    h = LIGHT_HALF
    corners = np.array([[lx - h, 1.0, lz - h], [lx + h, 1.0, lz - h], [lx + h, 1.0, lz + h], [lx - h, 1.0, lz + h]])
    p = np.asarray(points, dtype=np.float64)
    v = corners[None, :, :] - p[:, None, :]
    v = v / np.linalg.norm(v, axis=2, keepdims=True)
    total = np.zeros(len(p))
    for i in range(4):
        a, b = v[:, i], v[:, (i + 1) % 4]
        c = np.cross(a, b)
        gamma = np.arctan2(np.linalg.norm(c, axis=1), np.sum(a * b, axis=1))
        total += gamma * np.sum(normals * c, axis=1) / np.maximum(np.linalg.norm(c, axis=1), 1e-300)
    return 0.5 * le * np.abs(total)


def flat_patch_points(side: int = 12, half: float = 0.7) -> np.ndarray:
    """A ``side × side`` grid of floor points ``(side², 3)`` within ``half`` of the centre (away from the
    walls by more than any search radius the checks use)."""
    g = np.linspace(-half, half, side)
    x, z = np.meshgrid(g, g)
    return np.stack([x.ravel(), np.full(x.size, -1.0), z.ravel()], axis=1)


def flat_patch_error(records: np.ndarray, power: float, n: int, points: np.ndarray | None = None) -> float:
    """Relative RMSE of the estimate from the direct photons on the floor of the empty box against the
    exact ``L = ρ E / π``: ``√mean((L̂ − L)²) / mean(L)`` over :func:`flat_patch_points` (the green channel)."""
    pts = flat_patch_points() if points is None else points
    pos, pw, surf = photon_map(records, (DIRECT,))
    floor = surf == 0
    tree = build_kdtree(pos[floor])
    rho = np.tile(scene.WHITE, (len(pts), 1))
    est, _ = radiance_estimate(tree, pw[floor], pts, rho, n)
    normals = np.tile([0.0, 1.0, 0.0], (len(pts), 1))
    exact = scene.WHITE[1] / np.pi * rectangle_irradiance(pts, normals, light_radiance(power))
    return float(np.sqrt(np.mean((est[:, 1] - exact) ** 2)) / np.mean(exact))

