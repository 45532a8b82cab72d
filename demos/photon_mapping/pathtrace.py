"""The reference view's path tracer (``shaders/photon_mapping/pathtrace.frag``) on the CPU, with its seeds.

Each sample ``k`` of pixel ``(x, y)`` (GL's y up) draws from ``s = pcg(x + pcg(y + pcg(seed + pcg(k))))``
in the shader's order: the jitter (2), then per bounce a specular choice (1) or the light sample
(2), the roulette (1) and a cosine direction (2). Lambert vertices add next-event estimation

    L_direct = (ρ/π) L_e cos θ_x cos θ_y / |x − y|² · A · V(x, y)

(one uniform point y of the square light), the light met by a camera or specular ray adds
``β L_e``, and Russian roulette continues with ``P = max ρ`` and ``β ← β ρ / P``. Vectorised over
all paths in float64: the GPU's picture equals it to float32 rounding (a path that grazes an edge
may branch apart).
"""

from __future__ import annotations

import numpy as np

from demos.photon_mapping import scene
from viewer.random import pcg, rand

DEPTH = 8  # pathtrace.frag's u_depth


def _rand(s: np.ndarray, rows: np.ndarray) -> np.ndarray:
    s[rows], u = rand(s[rows])
    return u


def light_sample(p: np.ndarray, n: np.ndarray, rho: np.ndarray, le: float, u: np.ndarray, v: np.ndarray,
                 spheres: bool) -> np.ndarray:
    """Next-event estimation at Lambert points ``p, n, rho (m, 3)`` from one light point per ``(u, v)``: ``(m, 3)``."""
    lx, lz = scene.LIGHT_CENTRE
    y = np.stack([lx + (2 * u - 1) * scene.LIGHT_HALF, np.ones(len(u)), lz + (2 * v - 1) * scene.LIGHT_HALF], 1)
    to = y - p
    r2 = np.sum(to * to, axis=1)
    r = np.sqrt(r2)
    wi = to / r[:, None]
    cx = np.maximum(np.sum(wi * n, axis=1), 0.0)
    cy = np.maximum(wi[:, 1], 0.0)
    t, ids, _ = scene.intersect(p + scene.EPS * n, wi, spheres=spheres)
    blocked = ((ids == scene.ID_SPECULAR) | (ids == scene.ID_DIFFUSE)) & (t < r)
    e = rho / np.pi * (le * cx * cy / np.maximum(r2, 1e-12) * scene.LIGHT_AREA)[:, None]
    return np.where(blocked[:, None], 0.0, e)


def path_trace(inv_vp: np.ndarray, eye: np.ndarray, size: tuple[int, int], le: float, spp: int, seed: int,
               glass: bool = True, spheres: bool = True) -> np.ndarray:
    """The reference picture ``(h, w, 3)`` float64, top row first, as ``pathtrace.frag`` computes it."""
    w, h = size
    yy, xx = np.mgrid[h - 1:-1:-1, 0:w]
    xs, ys = np.repeat(xx.ravel(), spp), np.repeat(yy.ravel(), spp)
    k = np.tile(np.arange(spp), w * h)
    with np.errstate(over="ignore"):
        s = pcg(xs.astype(np.uint32) + pcg(ys.astype(np.uint32) + pcg(
            np.uint32(seed) + pcg(k.astype(np.uint32)))))
    m = len(s)
    every = np.arange(m)
    jx = _rand(s, every)
    jy = _rand(s, every)
    ndc = 2.0 * (np.stack([xs, ys], 1) + np.stack([jx, jy], 1)) / np.array([w, h], dtype=float) - 1.0
    q = np.c_[ndc, -np.ones(m), np.ones(m)] @ np.asarray(inv_vp, dtype=float).T
    eye = np.asarray(eye, dtype=float)
    d = q[:, :3] / q[:, 3:] - eye
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    o = np.broadcast_to(eye, d.shape).copy()
    beta = np.ones((m, 3))
    count = np.ones(m, dtype=bool)
    total = np.zeros((m, 3))
    alive = every
    for _ in range(DEPTH):
        if not len(alive):
            break
        t, ids, n = scene.intersect(o[alive], d[alive], spheres=spheres)
        hit = ids >= 0
        alive, t, ids, n = alive[hit], t[hit], ids[hit], n[hit]
        p = o[alive] + t[:, None] * d[alive]
        light = ids == scene.ID_LIGHT
        lit = alive[light & count[alive]]
        total[lit] += beta[lit] * le
        spec = ids == scene.ID_SPECULAR
        rows = alive[spec]
        if len(rows):
            dn = scene.specular_bounce(d[rows], n[spec], _rand(s, rows), glass)
            side = np.where(np.sum(dn * n[spec], axis=1) > 0, 1.0, -1.0)
            o[rows] = p[spec] + scene.EPS * side[:, None] * n[spec]
            d[rows] = dn
            count[rows] = True
        diff = ~spec & ~light
        rows, pd, nd = alive[diff], p[diff], n[diff]
        rho = scene.albedo(ids[diff])
        if len(rows):
            u = _rand(s, rows)
            v = _rand(s, rows)
            total[rows] += beta[rows] * light_sample(pd, nd, rho, le, u, v, spheres)
            keep = rho.max(axis=1)
            go = _rand(s, rows) < keep
            rows, pd, nd, rho, keep = rows[go], pd[go], nd[go], rho[go], keep[go]
            beta[rows] *= rho / keep[:, None]
            u1 = _rand(s, rows)
            u2 = _rand(s, rows)
            d[rows] = scene.cosine_direction(nd, u1, u2)
            o[rows] = pd + scene.EPS * nd
            count[rows] = False
        alive = np.sort(np.concatenate([alive[spec], rows]))
    return total.reshape(h, w, spp, 3).mean(axis=2)
