"""The uniform grid acceleration structure (lecture 5, "Ray-mesh intersection"), plain numpy.

"Partition space into equal sized volumes ("voxels"); each grid cell contains primitives that
overlap the voxel (very cheap to construct); walk the ray through the volume in order (think:
3D line rasterization); only consider intersections with primitives in voxels the ray intersects."

:func:`build_grid` records, per cell, the triangles whose bounding box overlaps it (a superset of
those that touch it: more tests, never a different answer). :func:`grid_nearest_hit` walks each
ray through the cells with the 3D-DDA of Amanatides & Woo, exactly as ``shaders/ray_tracing/
intersect.glsl`` does (its walk: ``shaders/common/dda.glsl``, which the acceleration and transfer-function
demos walk too), and counts the ray–triangle tests (watertight or Möller–Trumbore).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from viewer.rays import triangle_test

#: "infinity" of the traversal (the shader uses the same number)
BIG = 1e30
#: cells are padded by this share of a cell on every side when triangles are binned
BIN_PAD = 1e-4
#: the grid's box is the scene's box grown by this much (scene units) on every side
BOX_PAD = 1e-2


@dataclass(frozen=True)
class Grid:
    """A uniform grid over ``[lo, lo + res · cell]``.

    ``lo (3,)``, ``cell (3,)`` float64 (the size of one voxel); ``res (3,)`` int64 cells per axis;
    ``first (C,)``, ``count (C,)`` int64 with ``C = res_x res_y res_z``: cell ``c = x + res_x (y + res_y z)``
    holds ``items[first[c] : first[c] + count[c]]`` (triangle indices, ascending).
    """

    lo: np.ndarray
    cell: np.ndarray
    res: np.ndarray
    first: np.ndarray
    count: np.ndarray
    items: np.ndarray

    @property
    def hi(self) -> np.ndarray:
        return self.lo + self.res * self.cell


def grid_shape(lo: np.ndarray, hi: np.ndarray, resolution: int) -> np.ndarray:
    """Cells per axis: ``resolution`` along the longest side, proportionally fewer (≥ 1) along the others,
    so voxels are close to cubes. ``(3,)`` int64."""
    ext = np.asarray(hi, dtype=np.float64) - np.asarray(lo, dtype=np.float64)
    return np.maximum(1, np.round(resolution * ext / ext.max())).astype(np.int64)


def build_grid(corners: np.ndarray, resolution: int) -> Grid:
    """Bin the triangles ``corners (m, 3, 3)`` float64 into a uniform grid over their (padded) box.

    A triangle goes into every cell its axis-aligned bounding box overlaps (cells padded by
    ``BIN_PAD`` of a cell, so a hit point on a cell face belongs to both cells).
    """
    tri = np.asarray(corners, dtype=np.float64).reshape(-1, 3, 3)
    lo = tri.reshape(-1, 3).min(axis=0) - BOX_PAD
    hi = tri.reshape(-1, 3).max(axis=0) + BOX_PAD
    res = grid_shape(lo, hi, resolution)
    cell = (hi - lo) / res
    a = np.clip(np.floor((tri.min(axis=1) - lo) / cell - BIN_PAD), 0, res - 1).astype(np.int64)
    b = np.clip(np.floor((tri.max(axis=1) - lo) / cell + BIN_PAD), 0, res - 1).astype(np.int64)
    cells, ids = [], []
    for k in range(len(tri)):
        x, y, z = np.meshgrid(*(np.arange(a[k, i], b[k, i] + 1) for i in range(3)), indexing="ij")
        c = (x + res[0] * (y + res[1] * z)).ravel()
        cells.append(c)
        ids.append(np.full(len(c), k))
    cells_all = np.concatenate(cells) if cells else np.zeros(0, np.int64)
    ids_all = np.concatenate(ids) if ids else np.zeros(0, np.int64)
    order = np.lexsort((ids_all, cells_all))
    n_cells = int(np.prod(res))
    count = np.bincount(cells_all, minlength=n_cells).astype(np.int64)
    first = np.concatenate([[0], np.cumsum(count)[:-1]]).astype(np.int64)
    return Grid(lo, cell, res, first, count, ids_all[order].astype(np.int64))


def grid_nearest_hit(grid: Grid, corners: np.ndarray, origins: np.ndarray, directions: np.ndarray,
                     t_min: float = 0.0, t_max: float | np.ndarray = BIG, method: str = "watertight"
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The nearest hit of every ray, walking the grid with 3D-DDA; vectorised over rays in lockstep.

    Per ray ``o + t d`` (``(n, 3)`` float64): clip to the grid's box (slab test) within
    ``(t_min, t_max)``; start in the cell of ``o + t_0 d``; per axis ``step = sign(d)``,
    ``t_max,a`` = where the ray crosses the cell's next face, ``Δt_a = cell_a / |d_a|``. In each cell
    test its triangles (``method``: watertight or Möller–Trumbore, :data:`viewer.rays.METHODS`; keep
    ``t_min < t < best``, on a tie the lower index, so the order of the cells does not matter); stop
    once ``best ≤ t_exit`` of the cell (the hit lies in a cell already visited) or the ray leaves the
    box; otherwise step to the neighbour across the nearest face (ties: x before y before z) and add
    ``Δt`` there.

    Returns ``t (n,)`` (``inf`` on a miss), ``triangle (n,)`` int64 (-1), and ``tests (n,)`` int64:
    how many triangle tests the ray needed; plus ``cells (n,)`` int64: how many cells it visited.
    """
    test = triangle_test(method)
    tri = np.asarray(corners, dtype=np.float64).reshape(-1, 3, 3)
    o = np.asarray(origins, dtype=np.float64).reshape(-1, 3)
    d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    n = len(o)
    lo, hi, res, size = grid.lo, grid.hi, grid.res, grid.cell
    t_hi = np.broadcast_to(np.asarray(t_max, dtype=np.float64), (n,)).copy()
    flat = np.abs(d) < 1e-12
    safe = np.where(flat, 1.0, d)
    ta, tb = (lo - o) / safe, (hi - o) / safe
    outside = flat & ((o < lo) | (o > hi))
    t0 = np.maximum(np.where(flat, -BIG, np.minimum(ta, tb)).max(axis=1), t_min)
    t1 = np.minimum(np.where(flat, BIG, np.maximum(ta, tb)).min(axis=1), t_hi)
    active = (t0 <= t1) & ~outside.any(axis=1)
    p = o + t0[:, None] * d
    cell = np.clip(np.floor((p - lo) / size), 0, res - 1).astype(np.int64)
    step = np.where(flat, 0, np.where(d > 0, 1, -1)).astype(np.int64)
    boundary = lo + (cell + (step > 0)) * size
    tmax = np.where(flat, BIG, (boundary - o) / safe)
    tdelta = np.where(flat, BIG, size / np.abs(safe))
    best_t = t_hi.copy()
    best_id = np.full(n, -1, dtype=np.int64)
    tests = np.zeros(n, dtype=np.int64)
    cells = np.zeros(n, dtype=np.int64)
    rows = np.arange(n)
    for _ in range(int(res.sum()) + 3):
        if not active.any():
            break
        r = rows[active]
        c = cell[r, 0] + res[0] * (cell[r, 1] + res[1] * cell[r, 2])
        first, count = grid.first[c], grid.count[c]
        tests[r] += count
        cells[r] += 1
        for k in range(int(count.max()) if len(count) else 0):
            m = count > k
            rk = r[m]
            ids = grid.items[first[m] + k]
            t, b1, b2, _ = test(o[rk], d[rk], tri[ids, 0], tri[ids, 1], tri[ids, 2])
            with np.errstate(invalid="ignore"):
                better = (t < best_t[rk]) | ((t == best_t[rk]) & (ids < best_id[rk]))
                hit = (b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1) & (t > t_min) & better
            best_t[rk[hit]] = t[hit]
            best_id[rk[hit]] = ids[hit]
        t_exit = tmax[r].min(axis=1)
        done = (best_t[r] <= t_exit) | (t_exit >= t1[r])
        axis = np.argmin(tmax[r], axis=1)
        cell[r, axis] += step[r, axis]
        left = (cell[r, axis] < 0) | (cell[r, axis] >= res[axis])
        tmax[r, axis] += tdelta[r, axis]
        active[r[done | left]] = False
    hit = best_id >= 0
    return np.where(hit, best_t, np.inf), best_id, tests, cells
