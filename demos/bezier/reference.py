"""CPU references for section 2 of the lecture: Bézier curves and the bicubic Bézier surface.

Plain numpy, float64, vectorised over the parameter ``t``. Shapes: control ``points`` are
``(n + 1, d)`` (degree ``n``, dimension ``d``); a scalar ``t`` gives a ``(d,)`` point and a
``(k,)`` array gives ``(k, d)``. Nothing here touches GL. B-splines, cubic spline interpolation
and the interpolating polynomial are in :mod:`demos.bezier.reference_spline`.

Lecture formulas implemented here:

- Bézier curve, recursive definition: ``B_{P0}(t) = P0``,
  ``B_{P0..Pn}(t) = (1 - t) B_{P0..Pn-1}(t) + t B_{P1..Pn}(t)``.
- de Casteljau: ``β_i^(0) = β_i``, ``β_i^(j) = β_i^(j-1) (1 - t0) + β_{i+1}^(j-1) t0``,
  ``i = 0..n-j``, ``j = 1..n``; the point is ``β_0^(n)``.
- Bernstein form: ``B(t) = Σ_i C(n, i) (1 - t)^(n-i) t^i P_i``.
- Bézier surface of degree (n, m): ``S(u, v) = Σ_i Σ_j B_i^n(u) B_j^m(v) k_ij``.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "bernstein",
    "bernstein_basis",
    "bezier_derivative",
    "bezier_surface",
    "bezier_surface_derivatives",
    "convex_hull",
    "de_casteljau",
    "de_casteljau_levels",
    "elevate",
    "enforce_joins",
    "piecewise_segments",
    "polygon_size",
    "subdivide",
]


# --- helpers ------------------------------------------------------------------------------------

def _points(points: np.ndarray, min_count: int = 1, what: str = "points") -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2:
        raise ValueError(f"{what} must be (n + 1, d), got shape {p.shape}")
    if len(p) < min_count:
        raise ValueError(f"{what}: need at least {min_count} point(s), got {len(p)}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{what}: a coordinate is not finite")
    return p


def _params(t: float | np.ndarray) -> tuple[np.ndarray, bool]:
    """``t`` as a ``(k,)`` float64 array and whether it was a scalar."""
    arr = np.asarray(t, dtype=np.float64)
    if arr.ndim > 1:
        raise ValueError(f"t must be a scalar or a (k,) array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("t is not finite")
    return arr.reshape(-1), arr.ndim == 0


def polygon_size(points: np.ndarray) -> float:
    """Size of a control polygon (or net): the diagonal of its bounding box, ``max(·, 1e-12)``."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, np.asarray(points).shape[-1])
    return max(float(np.linalg.norm(p.max(axis=0) - p.min(axis=0))), 1e-12)


# --- Bézier curves -------------------------------------------------------------------------------

def de_casteljau_levels(points: np.ndarray, t: float | np.ndarray) -> list[np.ndarray]:
    """Every level of de Casteljau's construction at ``t``.

    ``β_i^(j) = β_i^(j-1) (1 - t) + β_{i+1}^(j-1) t``. Returns ``n + 1`` arrays; level ``j`` is
    ``(n + 1 - j, d)`` for a scalar ``t`` (``(k, n + 1 - j, d)`` for a ``(k,)`` array). Level 0
    is the control polygon, level ``n`` the curve point ``B(t)``.
    """
    p = _points(points)
    ts, scalar = _params(t)
    b = np.broadcast_to(p, (len(ts), *p.shape)).copy()
    w = ts[:, None, None]
    levels = [b]
    for _ in range(1, len(p)):
        b = b[:, :-1] * (1.0 - w) + b[:, 1:] * w
        levels.append(b)
    return [lv[0] for lv in levels] if scalar else levels


def de_casteljau(points: np.ndarray, t: float | np.ndarray) -> np.ndarray:
    """Bézier curve point(s) by de Casteljau's algorithm: ``B(t) = β_0^(n)``.

    ``points``: ``(n + 1, d)`` float64; ``t``: scalar → ``(d,)``, ``(k,)`` → ``(k, d)``.
    """
    p = _points(points)
    ts, scalar = _params(t)
    b = np.broadcast_to(p, (len(ts), *p.shape)).copy()
    w = ts[:, None, None]
    for _ in range(1, len(p)):
        b = b[:, :-1] * (1.0 - w) + b[:, 1:] * w
    out = b[:, 0]
    return out[0] if scalar else out


def bernstein_basis(n: int, t: float | np.ndarray) -> np.ndarray:
    """Bernstein polynomials ``B_i^n(t) = C(n, i) (1 - t)^(n-i) t^i``: ``(n + 1,)`` or ``(k, n + 1)``."""
    if n < 0:
        raise ValueError(f"degree n must be ≥ 0, got {n}")
    ts, scalar = _params(t)
    i = np.arange(n + 1)
    binom = np.array([math.comb(n, k) for k in range(n + 1)], dtype=np.float64)
    out = binom * (1.0 - ts[:, None]) ** (n - i) * ts[:, None] ** i
    return out[0] if scalar else out


def bernstein(points: np.ndarray, t: float | np.ndarray) -> np.ndarray:
    """Bézier curve in Bernstein form: ``B(t) = Σ_i C(n, i) (1 - t)^(n-i) t^i P_i``.

    ``points``: ``(n + 1, d)``; ``t`` scalar → ``(d,)``, ``(k,)`` → ``(k, d)``.
    """
    p = _points(points)
    return bernstein_basis(len(p) - 1, t) @ p


def subdivide(points: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Split a Bézier curve at ``t`` into two curves of the same degree (de Casteljau).

    Left: ``β_0^(0), β_0^(1), ..., β_0^(n)`` (the curve on ``[0, t]``); right:
    ``β_0^(n), β_1^(n-1), ..., β_n^(0)`` (the curve on ``[t, 1]``). Both ``(n + 1, d)``.
    """
    if np.ndim(t) != 0:
        raise ValueError("subdivide takes a scalar t")
    levels = de_casteljau_levels(points, float(t))
    left = np.array([lv[0] for lv in levels])
    right = np.array([lv[-1] for lv in reversed(levels)])
    return left, right


def elevate(points: np.ndarray, times: int = 1) -> np.ndarray:
    """Degree elevation: the same curve with one more control point (``times`` times).

    ``Q_0 = P_0``, ``Q_{n+1} = P_n``, ``Q_i = (i / (n + 1)) P_{i-1} + (1 - i / (n + 1)) P_i``.
    ``(n + 1, d)`` → ``(n + 1 + times, d)``.
    """
    p = _points(points)
    if times < 0:
        raise ValueError(f"times must be ≥ 0, got {times}")
    for _ in range(times):
        n = len(p) - 1
        a = (np.arange(1, n + 1) / (n + 1))[:, None]
        inner = a * p[:-1] + (1.0 - a) * p[1:]
        p = np.vstack([p[:1], inner, p[-1:]])
    return p


def bezier_derivative(points: np.ndarray) -> np.ndarray:
    """Control points of the hodograph ``B'(t)``: ``n (P_{i+1} - P_i)``, ``(n, d)``."""
    p = _points(points, 2)
    return (len(p) - 1) * np.diff(p, axis=0)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull of ``(n, 2)`` points, counter-clockwise, by Andrew's monotone chain.

    Returns ``(h, 2)``: ``h ≥ 3`` for a proper polygon; 2 points when all are collinear, 1 when
    all coincide. The Bézier curve lies inside the hull of its control points.
    """
    p = _points(points, 1)
    if p.shape[1] != 2:
        raise ValueError(f"convex_hull is 2D, got {p.shape[1]}-d points")
    pts = np.unique(p, axis=0)  # sorted by x, then y
    if len(pts) <= 2:
        return pts

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    def chain(seq: np.ndarray) -> list[np.ndarray]:
        out: list[np.ndarray] = []
        for q in seq:
            while len(out) >= 2 and cross(out[-2], out[-1], q) <= 0:
                out.pop()
            out.append(q)
        return out

    lower, upper = chain(pts), chain(pts[::-1])
    hull = np.array(lower[:-1] + upper[:-1])
    return hull if len(hull) >= 2 else pts[[0, -1]]


def piecewise_segments(points: np.ndarray, degree: int) -> list[np.ndarray]:
    """Split a chain of control points into Bézier segments of ``degree`` sharing end points.

    Segment ``s`` is ``points[s·degree : s·degree + degree + 1]``; there are
    ``(len(points) - 1) // degree`` segments. Points left over at the end belong to no segment.
    """
    p = _points(points, 2)
    if degree < 1:
        raise ValueError(f"degree must be ≥ 1, got {degree}")
    m = (len(p) - 1) // degree
    return [p[s * degree: s * degree + degree + 1] for s in range(m)]


def enforce_joins(points: np.ndarray, degree: int, continuity: str, moved: int | None = None) -> np.ndarray:
    """Make a piecewise Bézier chain C0, C1 or G1 at its joints ``P_j``, ``j = degree, 2·degree, ...``.

    - ``C0``: the segments share ``P_j`` (true by construction; nothing moves).
    - ``C1``: equal derivatives ``degree (P_j - P_{j-1}) = degree (P_{j+1} - P_j)``, so the
      handles mirror: ``P_{j+1} = 2 P_j - P_{j-1}``.
    - ``G1``: equal tangent direction, own length: ``P_{j+1} = P_j + |P_{j+1} - P_j| · u`` with
      ``u = (P_j - P_{j-1}) / |P_j - P_{j-1}|`` (a zero-length handle leaves the joint as it is).

    The handle *after* the joint follows the one before, unless ``moved`` is the index of the
    handle after it (then the one before follows). Returns a new ``(n + 1, d)`` array.
    """
    if continuity not in ("C0", "C1", "G1"):
        raise ValueError(f"continuity must be C0, C1 or G1, got {continuity!r}")
    p = _points(points, 2).copy()
    m = (len(p) - 1) // degree
    if continuity == "C0" or degree < 2:  # degree-1 segments have no inner handles to align
        return p
    for s in range(1, m):
        j = s * degree
        a, b = j - 1, j + 1
        src, dst = (b, a) if moved == b else (a, b)
        if continuity == "C1":
            p[dst] = 2.0 * p[j] - p[src]
        else:
            d = p[j] - p[src]
            ln = float(np.linalg.norm(d))
            if ln > 1e-12:
                p[dst] = p[j] + float(np.linalg.norm(p[dst] - p[j])) * d / ln
    return p


# --- Bézier surface ------------------------------------------------------------------------------

def bezier_surface(net: np.ndarray, u: float | np.ndarray, v: float | np.ndarray) -> np.ndarray:
    """Tensor-product Bézier surface ``S(u, v) = Σ_i Σ_j B_i^n(u) B_j^m(v) k_ij``.

    ``net``: ``(n + 1, m + 1, d)`` control points ``k_ij`` (``i`` along ``u``). ``u`` and ``v``
    broadcast together: scalars give ``(d,)``, ``(k,)`` arrays give ``(k, d)`` (pairs
    ``(u_i, v_i)``), ``u[:, None], v[None, :]`` give a ``(ku, kv, d)`` grid. Evaluated by de
    Casteljau in ``u`` on each column of the net, then in ``v``.
    """
    k = np.asarray(net, dtype=np.float64)
    if k.ndim != 3 or k.shape[0] < 1 or k.shape[1] < 1:
        raise ValueError(f"net must be (n + 1, m + 1, d), got shape {k.shape}")
    uu, vv = np.broadcast_arrays(np.asarray(u, dtype=np.float64), np.asarray(v, dtype=np.float64))
    shape = uu.shape
    uf, vf = uu.reshape(-1), vv.reshape(-1)
    # de Casteljau in u over all columns at once: (k, n+1, m+1, d) -> (k, m+1, d)
    b = np.broadcast_to(k, (len(uf), *k.shape)).copy()
    w = uf[:, None, None, None]
    for _ in range(1, k.shape[0]):
        b = b[:, :-1] * (1.0 - w) + b[:, 1:] * w
    rows = b[:, 0]
    w = vf[:, None, None]
    for _ in range(1, k.shape[1]):
        rows = rows[:, :-1] * (1.0 - w) + rows[:, 1:] * w
    return rows[:, 0].reshape(*shape, k.shape[2])


def bezier_surface_derivatives(net: np.ndarray, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Partial derivatives ``∂S/∂u``, ``∂S/∂v`` (same shapes as :func:`bezier_surface`).

    ``∂S/∂u`` is the surface of the net ``n (k_{i+1,j} - k_ij)``, likewise for ``v``.
    """
    k = np.asarray(net, dtype=np.float64)
    du = (k.shape[0] - 1) * np.diff(k, axis=0)
    dv = (k.shape[1] - 1) * np.diff(k, axis=1)
    return bezier_surface(du, u, v), bezier_surface(dv, u, v)


def surface_normal(net: np.ndarray, u: np.ndarray, v: np.ndarray, eps: float = 1e-12) -> np.ndarray:
    r"""The unit normal :math:`\hat n = (S_v \times S_u) / |S_v \times S_u|` (the side ``u`` along
    ``x`` and ``v`` along ``z`` make ``+y``), ``(k, 3)`` float64; where :math:`|S_v \times S_u| \le`
    ``eps`` (a degenerate corner: a collapsed net edge) it is :math:`(0, 1, 0)`, as surface.vert does."""
    su, sv = bezier_surface_derivatives(net, u, v)
    n = np.cross(sv, su).reshape(-1, 3)
    length = np.linalg.norm(n, axis=1)
    out = np.tile(np.array([0.0, 1.0, 0.0]), (len(n), 1))
    ok = length > eps
    out[ok] = n[ok] / length[ok, None]
    return out
