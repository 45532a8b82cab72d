"""Primitives of the acceleration structures: their boxes, centroids and ray tests, in 2D and 3D.

Every structure sees a primitive only through :func:`bounds` (its axis-aligned box and centroid)
and through one ray test, so the builders and the traversal are the same code in 2D (segments,
the lecture's figures) and 3D (triangles of a mesh). The triangle test is :data:`TRIANGLE_TEST`:
the watertight test of Woop, Benthin and Wald (as the shader, which includes the ray-tracing demo's
GLSL of it), so a ray through an edge two triangles share never slips between them.
"""

from __future__ import annotations

import numpy as np

from viewer.rays import moller_trumbore, watertight

#: the ray–triangle test every 3D structure uses: ``f(o, d, p0, p1, p2) -> (t, b1, b2, det)``
TRIANGLE_TEST = watertight
#: rays passing this close to a triangle's edge (barycentric) are decided by the watertight test itself
WATERTIGHT_BAND = 1e-6
#: a direction component below this is "parallel" to that axis (the shader uses the same number)
PARALLEL = 1e-12
#: "infinity" of the slab test and the traversal (the shader uses the same number)
BIG = 1e30


def f32_down(x: np.ndarray) -> np.ndarray:
    """The largest float32 value ``≤ x`` (as float64): box corners rounded outward for the GPU."""
    x = np.asarray(x, dtype=np.float64)
    y = x.astype(np.float32)
    y = np.where(y.astype(np.float64) > x, np.nextafter(y, np.float32(-np.inf)), y)
    return y.astype(np.float64)


def f32_up(x: np.ndarray) -> np.ndarray:
    """The smallest float32 value ``≥ x`` (as float64)."""
    return -f32_down(-np.asarray(x, dtype=np.float64))


def bounds(prims: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``lo, hi, centroid``, each ``(n, D)`` float64, of primitives ``(n, k, D)`` (k corners each:
    3 for a triangle, 2 for a segment). The centroid is the mean of the corners — the lecture's
    "each primitive is represented by its centroid"."""
    p = np.asarray(prims, dtype=np.float64)
    return p.min(axis=1), p.max(axis=1), p.mean(axis=1)


def area(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The SAH's measure of a box: its surface area in 3D, ``2(xy + yz + zx)``; its perimeter in 2D,
    ``2(x + y)`` (the chance a random line meets a convex set is proportional to it). ``(...,)``."""
    e = np.maximum(np.asarray(hi, dtype=np.float64) - lo, 0.0)
    if e.shape[-1] == 2:
        return 2.0 * (e[..., 0] + e[..., 1])
    return 2.0 * (e[..., 0] * e[..., 1] + e[..., 1] * e[..., 2] + e[..., 2] * e[..., 0])


def triangle_test(tri: np.ndarray, o: np.ndarray, d: np.ndarray, ids: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rays ``o + t d`` (``(m, 3)``) against triangles ``tri[ids]``: ``t (m,)``, ``inside (m,)`` bool
    (``b1 ≥ 0, b2 ≥ 0, b1 + b2 ≤ 1``, edges included) and ``margin (m,)`` = ``|min(b1, b2, 1 - b1 - b2)|``
    of Möller–Trumbore's barycentrics, which exist for misses too (how close the ray passes to an edge,
    where float32 may decide differently; ``inf`` if parallel).

    The verdict is the watertight test's (:data:`TRIANGLE_TEST`): it decides every pair whose ray passes
    within :data:`WATERTIGHT_BAND` of an edge; farther from the edges float64 Möller–Trumbore cannot
    disagree with it, and costs a third as much, so it answers those (``t`` equal to rounding)."""
    p0, p1, p2 = tri[ids, 0], tri[ids, 1], tri[ids, 2]
    t, b1, b2, _ = moller_trumbore(o, d, p0, p1, p2)
    with np.errstate(invalid="ignore"):
        inside = (b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1)
        margin = np.abs(np.minimum(np.minimum(b1, b2), 1.0 - b1 - b2))
        near = ~(margin >= WATERTIGHT_BAND)  # nan (parallel) too
    if near.any():
        tw, w1, w2, _ = TRIANGLE_TEST(o[near], d[near], p0[near], p1[near], p2[near])
        with np.errstate(invalid="ignore"):
            inside[near] = (w1 >= 0) & (w2 >= 0) & (w1 + w2 <= 1)
        t = t.copy()
        t[near] = tw
    return t, inside, np.where(np.isfinite(margin), margin, np.inf)


def segment_test(seg: np.ndarray, o: np.ndarray, d: np.ndarray, ids: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """2D rays against segments ``p + s (q - p)``, ``s ∈ [0, 1]``: with ``e = q - p``, ``w = p - o`` and
    ``a × b = a_x b_y - a_y b_x``, ``t = (w × e) / (d × e)``, ``s = (w × d) / (d × e)``. Returns ``t``,
    ``inside`` (``0 ≤ s ≤ 1``) and ``margin = min(s, 1 - s)`` as :func:`triangle_test`."""
    p, q = seg[ids, 0], seg[ids, 1]
    e = q - p
    w = p - o

    def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]

    den = cross(d, e)
    ok = np.abs(den) > 1e-12 * np.linalg.norm(e, axis=1) * np.linalg.norm(d, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(ok, cross(w, e) / np.where(ok, den, 1.0), np.nan)
        s = np.where(ok, cross(w, d) / np.where(ok, den, 1.0), np.nan)
        inside = (s >= 0) & (s <= 1)
        margin = np.abs(np.minimum(s, 1.0 - s))
    return t, inside, np.where(np.isfinite(margin), margin, np.inf)


def box_test(o: np.ndarray, d: np.ndarray, lo: np.ndarray, hi: np.ndarray, t_lo: np.ndarray, t_hi: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Slab test of rays ``(m, D)`` against boxes ``[lo, hi]`` ``(m, D)`` within ``[t_lo, t_hi]``.

    Per axis the ray is inside the slab for ``t`` between ``(lo - o)/d`` and ``(hi - o)/d``
    (a ray parallel to an axis, ``|d_a| < PARALLEL``, is inside for every ``t`` or none);
    ``t0 = max(t_lo, entries)``, ``t1 = min(t_hi, exits)`` and the ray meets the box when
    ``t0 <= t1`` — *less or equal*, so a flat box (a planar, axis-aligned leaf) is still hit.
    Returns ``hit (m,)`` bool, ``t0``, ``t1`` and ``margin`` ``(m,)``: how far the deciding entry is from
    the nearest exit of *another* slab (and the deciding exit from the farthest entry of another slab),
    the gap rounding would have to close to flip the answer (a flat slab's entry and exit are the same
    number in any precision, so they never count as a near tie).
    """
    m, dim = o.shape
    flat = np.abs(d) < PARALLEL
    safe = np.where(flat, 1.0, d)
    ta = (lo - o) / safe
    tb = (hi - o) / safe
    near = np.where(flat, -BIG, np.minimum(ta, tb))
    far = np.where(flat, BIG, np.maximum(ta, tb))
    outside = (flat & ((o < lo) | (o > hi))).any(axis=1)
    entries = np.concatenate([near, np.asarray(t_lo, dtype=np.float64).reshape(-1, 1) + np.zeros((m, 1))], axis=1)
    exits = np.concatenate([far, np.asarray(t_hi, dtype=np.float64).reshape(-1, 1) + np.zeros((m, 1))], axis=1)
    rows = np.arange(m)
    ie, ix = entries.argmax(axis=1), exits.argmin(axis=1)
    t0, t1 = entries[rows, ie], exits[rows, ix]
    other_x = np.where(np.arange(dim + 1)[None, :] == ie[:, None], np.inf, exits).min(axis=1)
    other_e = np.where(np.arange(dim + 1)[None, :] == ix[:, None], -np.inf, entries).max(axis=1)
    margin = np.where(outside, np.inf, np.minimum(np.abs(other_x - t0), np.abs(t1 - other_e)))
    return (t0 <= t1) & ~outside, t0, t1, margin
