"""CPU references (plain numpy, float64): implicit fields, marching squares, marching cubes.

Lecture section 2, implicit representation: "store a grid of values approximating the function;
the surface is found where interpolated values equal zero" (here: equal ``iso``). Along a cell
edge from corner ``p0`` (value ``v0``) to ``p1`` (value ``v1``) the crossing is at

    t = (iso − v0) / (v1 − v0),     p = p0 + t (p1 − p0).

The domain is the cube ``[-1, 1]^3``; a field is below iso inside the surface.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.marching_cubes.tables import (
    CUBE_CORNERS,
    CUBE_EDGES,
    CUBE_TABLE,
    CUBE_TRIANGLE_COUNT,
    SQUARE_CORNERS,
    SQUARE_EDGES,
    SQUARE_TABLE,
)

CAMERA = {"yaw": 35.0, "pitch": 25.0, "distance": 4.6, "target": (0.0, 0.0, 0.0)}  # the demo's home view
FIELDS = ("metaballs", "torus", "sphere", "gyroid", "marschner_lobb")
BLOB_SCALE = 0.18      # s in exp(-|p - c|² / s): one blob alone has radius sqrt(s ln 2) ≈ 0.35 at iso 0
SPHERE_RADIUS = 0.6
TORUS_RADII = (0.55, 0.25)  # R (ring, in the xy plane), r (tube)
GYROID_K = 1.25 * np.pi
ML_ALPHA, ML_FM = 0.25, 3.0  # Marschner–Lobb: alpha and f_M (3 instead of 6: visible at 32³)


def field_value(name: str, points: np.ndarray, centres: np.ndarray | None = None) -> np.ndarray:
    """The implicit function f at ``points`` ``(..., 3)`` float64; returns ``(...)`` float64.

    metaballs: ``f = 0.5 − Σ_i exp(−|p − c_i|² / s)`` (blobs merge when closer than ≈ 1);
    sphere: ``f = |p| − R``; torus: ``f = sqrt((sqrt(x² + y²) − R)² + z²) − r``;
    gyroid: ``f = (sin kx cos ky + sin ky cos kz + sin kz cos kx) / 2``;
    marschner_lobb: ``f = 0.5 − ML(p)``, ``ML = (1 − sin(πz/2) + α(1 + cos(2π f_M cos(πρ/2)))) / (2(1 + α))``
    with ``ρ = sqrt(x² + y²)``.
    """
    p = np.asarray(points, dtype=np.float64)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    if name == "metaballs":
        c = np.asarray(centres, dtype=np.float64).reshape(-1, 3)
        d2 = ((p[..., None, :] - c) ** 2).sum(axis=-1)
        return 0.5 - np.exp(-d2 / BLOB_SCALE).sum(axis=-1)
    if name == "sphere":
        return np.sqrt(x * x + y * y + z * z) - SPHERE_RADIUS
    if name == "torus":
        big, small = TORUS_RADII
        return np.sqrt((np.sqrt(x * x + y * y) - big) ** 2 + z * z) - small
    if name == "gyroid":
        k = GYROID_K
        return 0.5 * (np.sin(k * x) * np.cos(k * y) + np.sin(k * y) * np.cos(k * z)
                      + np.sin(k * z) * np.cos(k * x))
    if name == "marschner_lobb":
        rho = np.sqrt(x * x + y * y)
        ml = (1 - np.sin(np.pi * z / 2) + ML_ALPHA * (1 + np.cos(2 * np.pi * ML_FM * np.cos(np.pi * rho / 2)))) \
            / (2 * (1 + ML_ALPHA))
        return 0.5 - ml
    raise ValueError(f"unknown field {name!r}; one of {', '.join(FIELDS)}")


def centres(values: Any) -> np.ndarray:
    """The metaball centres in use, ``c1..c4`` of the demo's values cut to ``blobs``: ``(blobs, 3)`` float64."""
    return np.array([values.c1, values.c2, values.c3, values.c4][: values.blobs], dtype=np.float64)


def grid_points(resolution: int) -> np.ndarray:
    """``(n + 1,)`` float64 sample positions ``-1 + 2i/n`` along each axis of ``[-1, 1]``."""
    return -1.0 + 2.0 * np.arange(resolution + 1) / resolution


def sample_field(name: str, resolution: int, centres: np.ndarray | None = None) -> np.ndarray:
    """The grid of values: ``(n + 1, n + 1, n + 1)`` float64 indexed ``[i, j, k]`` = (x, y, z)."""
    g = grid_points(resolution)
    pts = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1)
    return field_value(name, pts, centres)


def sample_slice(name: str, resolution: int, z: float, centres: np.ndarray | None = None) -> np.ndarray:
    """The slice ``z = const`` of the field on the grid: ``(n + 1, n + 1)`` float64 ``[i, j]`` = (x, y)."""
    g = grid_points(resolution)
    xx, yy = np.meshgrid(g, g, indexing="ij")
    return field_value(name, np.stack([xx, yy, np.full_like(xx, z)], axis=-1), centres)


def edge_interpolate(p0: np.ndarray, p1: np.ndarray, v0: np.ndarray, v1: np.ndarray, iso: float) -> np.ndarray:
    """Crossing point on the edge ``p0 → p1``: ``p0 + t (p1 − p0)`` with ``t = (iso − v0)/(v1 − v0)``.

    ``p0, p1``: ``(n, d)`` float64; ``v0, v1``: ``(n,)`` float64 with iso between them (v0 ≠ v1).
    """
    v0 = np.asarray(v0, dtype=np.float64)
    v1 = np.asarray(v1, dtype=np.float64)
    t = (iso - v0) / (v1 - v0)
    return np.asarray(p0, dtype=np.float64) + t[..., None] * (np.asarray(p1) - np.asarray(p0))


def square_cases(field2d: np.ndarray, iso: float) -> np.ndarray:
    """Case index ``Σ 2^i [v_i < iso]`` of every cell: ``(n, m)`` int for a ``(n + 1, m + 1)`` grid."""
    f = np.asarray(field2d, dtype=np.float64)
    corners = [f[:-1, :-1], f[1:, :-1], f[1:, 1:], f[:-1, 1:]]  # SQUARE_CORNERS order
    return sum((c < iso).astype(np.int64) << i for i, c in enumerate(corners))


def marching_squares(field2d: np.ndarray, iso: float, spacing: float = 1.0,
                     origin: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """Contour segments of ``field2d`` ``(n + 1, m + 1)`` (``[i, j]`` = x, y) at ``iso``: ``(s, 2, 2)`` float64.

    Each cell's corner signs pick one of 16 cases; the crossing points on its edges are found by
    linear interpolation, and the case's edge pairs are connected to form segments (vectorised
    over cells). Point coordinates are ``origin + spacing · (grid index + t)``.
    """
    f = np.asarray(field2d, dtype=np.float64)
    case = square_cases(f, iso)
    ci, cj = np.nonzero(case)
    ci, cj = ci[case[ci, cj] != 15], cj[case[ci, cj] != 15]
    rows = SQUARE_TABLE[case[ci, cj]]  # (c, 2, 2) edge pairs
    cell = np.stack([ci, cj], axis=1).astype(np.float64)
    out = []
    for s in range(2):
        sel = rows[:, s, 0] >= 0
        pts = []
        for end in range(2):
            e = rows[sel, s, end]
            a, b = SQUARE_EDGES[e, 0], SQUARE_EDGES[e, 1]
            ia, ib = (ci[sel, None] + SQUARE_CORNERS[a].astype(int)), (ci[sel, None] + SQUARE_CORNERS[b].astype(int))
            ja = cj[sel, None] + SQUARE_CORNERS[a][:, 1:].astype(int)
            jb = cj[sel, None] + SQUARE_CORNERS[b][:, 1:].astype(int)
            va, vb = f[ia[:, 0], ja[:, 0]], f[ib[:, 0], jb[:, 0]]
            pts.append(edge_interpolate(cell[sel] + SQUARE_CORNERS[a], cell[sel] + SQUARE_CORNERS[b], va, vb, iso))
        out.append(np.stack(pts, axis=1))
    seg = np.concatenate(out, axis=0) if out else np.zeros((0, 2, 2))
    return np.asarray(origin, dtype=np.float64) + spacing * seg


def cube_cases(field3d: np.ndarray, iso: float) -> np.ndarray:
    """Case index ``Σ 2^i [v_i < iso]`` (0..255) of every cell: ``(n, m, l)`` int."""
    f = np.asarray(field3d, dtype=np.float64)
    nx, ny, nz = (s - 1 for s in f.shape)
    case = np.zeros((nx, ny, nz), dtype=np.int64)
    for i, (dx, dy, dz) in enumerate(CUBE_CORNERS.astype(int)):
        case |= (f[dx:dx + nx, dy:dy + ny, dz:dz + nz] < iso).astype(np.int64) << i
    return case


def marching_cubes(field3d: np.ndarray, iso: float, spacing: float = 1.0,
                   origin: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """Isosurface of ``field3d`` ``(n + 1, m + 1, l + 1)`` at ``iso``: ``(vertices (v, 3) float64,
    triangles (t, 3) int64)``.

    Per cell the 8 corner signs pick one of 256 cases; the case's triangles connect crossing points
    on its edges, each found by ``t = (iso − v0)/(v1 − v0)``; all cells' triangles together form the
    isosurface. Vectorised over cells. Vertices are shared: a grid edge's crossing is one vertex,
    so a closed surface gives a closed mesh. Winding: counter-clockwise seen from where f > iso.
    """
    f = np.asarray(field3d, dtype=np.float64)
    dims = np.array(f.shape)
    case = cube_cases(f, iso)
    cells = np.argwhere((case != 0) & (case != 255))  # (c, 3)
    rows = CUBE_TABLE[case[tuple(cells.T)]]             # (c, 5, 3) edge indices
    sel = rows[:, :, 0] >= 0
    cell_of = np.repeat(cells[:, None, :], rows.shape[1], axis=1)[sel]  # (t, 3)
    tri_edges = rows[sel]                                                # (t, 3)
    if len(tri_edges) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    corner = CUBE_CORNERS.astype(np.int64)
    a = cell_of[:, :, None] * 0 + cell_of[:, None, :] + corner[CUBE_EDGES[tri_edges, 0]]  # (t, 3, 3)
    axis = np.argmax(corner[CUBE_EDGES[tri_edges, 1]] - corner[CUBE_EDGES[tri_edges, 0]], axis=-1)  # (t, 3)
    # a grid edge is (its lower grid point, its axis): one id per crossing, shared by its cells
    gid = (np.ravel_multi_index(tuple(a.reshape(-1, 3).T), tuple(dims)) * 3 + axis.reshape(-1))
    uniq, inverse = np.unique(gid, return_inverse=True)
    lower = np.stack(np.unravel_index(uniq // 3, tuple(dims)), axis=1)
    upper = lower + np.eye(3, dtype=np.int64)[uniq % 3]
    v0, v1 = f[tuple(lower.T)], f[tuple(upper.T)]
    verts = edge_interpolate(lower.astype(np.float64), upper.astype(np.float64), v0, v1, iso)
    return np.asarray(origin, dtype=np.float64) + spacing * verts, inverse.reshape(-1, 3).astype(np.int64)


def mesh_area_volume(vertices: np.ndarray, triangles: np.ndarray) -> tuple[float, float]:
    """Surface area ``Σ |(b − a) × (c − a)| / 2`` and enclosed volume ``Σ a · (b × c) / 6`` (divergence theorem)."""
    a, b, c = (vertices[triangles[:, k]] for k in range(3))
    cr = np.cross(b - a, c - a)
    return float(0.5 * np.linalg.norm(cr, axis=1).sum()), float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)


def boundary_edges(triangles: np.ndarray) -> int:
    """Number of directed edges without their opposite twin (0 for a closed, consistently wound mesh).

    A fan diagonal between two crossings on one ambiguous face can be shared by both cells of that
    face (an edge of 4 triangles, measured 4 of 10 000 edges in a random 11³ field): still closed,
    so it is not counted here."""
    t = np.asarray(triangles)
    e = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    fwd = {tuple(x) for x in e.tolist()}
    return sum((b, a) not in fwd for a, b in fwd)


def canonical_triangles(tris: np.ndarray, decimals: int = 4) -> np.ndarray:
    """``(m, 3, d)`` triangles in a canonical order: each rotated (winding kept) to start at its
    lexicographically smallest vertex, then all sorted; ``decimals`` rounds only the sort keys."""
    t = np.asarray(tris, dtype=np.float64)
    if len(t) == 0:
        return t.reshape(0, *t.shape[1:]) if t.ndim == 3 else np.zeros((0, 3, 3))
    m, k, d = t.shape
    flat = np.round(t, decimals).reshape(-1, d)
    rank = np.empty(len(flat), dtype=np.int64)
    rank[np.lexsort(flat.T[::-1])] = np.arange(len(flat))
    first = rank.reshape(m, k).argmin(axis=1)
    idx = (first[:, None] + np.arange(k)[None, :]) % k
    t = t[np.arange(len(t))[:, None], idx]
    key = np.round(t, decimals).reshape(len(t), -1)
    return t[np.lexsort(key.T[::-1])]


def box_segments(lo: float = -1.0, hi: float = 1.0) -> np.ndarray:
    """The 12 edges of the cube ``[lo, hi]^3``: ``(12, 2, 3)`` float64."""
    c = lo + (hi - lo) * CUBE_CORNERS
    return c[CUBE_EDGES]


def case_triangles(case: int) -> np.ndarray:
    """The triangles of one cube case in ``[-1, 1]^3`` with crossings at edge midpoints: ``(t, 3, 3)``."""
    mid = -1.0 + CUBE_CORNERS[CUBE_EDGES].sum(axis=1)  # 2 · midpoint − 1
    rows = CUBE_TABLE[case][: CUBE_TRIANGLE_COUNT[case]]
    return mid[rows]
