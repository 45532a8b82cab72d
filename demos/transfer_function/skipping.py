"""Empty-space skipping (Krüger–Westermann): a min–max macro-cell grid walked by 3D-DDA, plain numpy.

The volume is cut into macro cells of ``B³`` voxels. Each cell stores the least and the largest
value its samples can reconstruct: trilinear interpolation at texel coordinate ``x`` (``u N``)
blends voxels ``⌊x - ½⌋`` and ``⌊x - ½⌋ + 1``, so for ``x`` in the cell's ``[c B, (c + 1) B]`` it reads
voxels ``c B - 1 … (c + 1) B``: the range is **padded by one voxel** on every side (clamped to the
volume, as ``CLAMP_TO_EDGE``). Whatever the classification, a sample there has opacity 0 when the
transfer function's opacity is 0 over the whole cell's ``[min, max]`` (post-interpolative: the
interpolated value lies in ``[min, max]``; pre-interpolative: the 8 voxels' opacities are 0), so
the cell is **empty** iff ``max_{v ∈ [min, max]} α(v) = 0`` — rebuilt when the transfer function
changes (the min–max grid only when the volume does).

The ray then walks the cells it crosses in order with the 3D-DDA of Amanatides & Woo — the uniform
grid of the ray-tracing demo (lecture 5), reused: start in the cell of ``o + t_entry d``; per axis
``step_a = sign(d_a)``, ``t_max,a`` = where the ray crosses that cell's next face
``(lo_a + (c_a + [step_a > 0]) s_a - o_a) / d_a`` and ``Δt_a = s_a / |d_a|``; the cell is left at
``t_out = min_a t_max,a``, then step to the neighbour across that face (ties: x, y, z) and add
``Δt_a``. The samples ``t_k = t_entry + (k + ½) Δs`` with ``t_k < t_out`` are those
``k < k_end = ⌈(t_out - t_entry)/Δs - ½⌉``; in an empty cell they are skipped (``k ← max(k, k_end)``),
otherwise taken as without skipping, so the image does not change. Mirrors
``shaders/transfer_function/skip.glsl`` and the walk it includes, ``shaders/common/dda.glsl``, line by line.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from demos.transfer_function.reference import piecewise_linear, sort_nodes

LUT_SIZE = 4096  # entries of the GPU's transfer-function table (demo.py uploads it at this size)
MACRO_CELL = 8  # voxels per macro-cell side by default
BIG = 1e30  # "infinity" of the traversal (the shader's too)
_GRIDS: dict[tuple[int, int, int], tuple[np.ndarray, MacroGrid]] = {}  # read-only volumes' grids

__all__ = ["BIG", "LUT_SIZE", "MACRO_CELL", "MacroGrid", "MacroWalk", "cells_skipped", "empty_cells",
           "macro_walk", "max_opacity", "minmax_grid", "skipped_samples"]


@dataclass(frozen=True)
class MacroGrid:
    """Macro cells of ``cell`` voxels a side over a ``(nz, ny, nx)`` volume.

    ``res (3,)`` cells along x, y, z (``⌈n / B⌉``; the last may reach past the volume);
    ``vmin``, ``vmax`` ``(cz, cy, cx)``: the least and largest voxel value cell ``[k, j, i]`` can
    reconstruct (its voxels padded by one on every side).
    """

    cell: int
    res: np.ndarray
    vmin: np.ndarray
    vmax: np.ndarray

    def world_size(self, box_min: Sequence[float], box_max: Sequence[float], dims: Sequence[int]) -> np.ndarray:
        """One macro cell in world units: ``B`` voxels, ``B (box_max - box_min) / (nx, ny, nz)`` ``(3,)``."""
        return self.cell * (np.asarray(box_max, float) - np.asarray(box_min, float)) / np.asarray(dims, float)


def _dilate(a: np.ndarray, op) -> np.ndarray:
    """``op`` (min or max) over each voxel's 3×3×3 neighbourhood, clamped at the border."""
    for axis in range(3):
        p = np.concatenate([a.take([0], axis), a, a.take([-1], axis)], axis=axis)
        n = a.shape[axis]
        a = op(op(p.take(range(0, n), axis), p.take(range(1, n + 1), axis)), p.take(range(2, n + 2), axis))
    return a


def minmax_grid(volume: np.ndarray, cell: int = MACRO_CELL, pad: int = 1) -> MacroGrid:
    """The min–max grid of ``volume`` ``(nz, ny, nx)``: per cell the min and max over its voxels
    ``c B - pad … (c + 1) B - 1 + pad`` per axis (``pad = 1``: what trilinear reconstruction reaches).

    A 3×3×3 min (max) filter first widens every voxel by one, then each ``B³`` block reduces it.
    """
    if cell < 1:
        raise ValueError(f"a macro cell holds at least one voxel per side, got {cell}")
    key = (id(volume), cell, pad)
    hit = _GRIDS.get(key)
    if hit is not None and hit[0] is volume:  # the same array (held here, so its id is not reused)
        return hit[1]
    grid = _minmax_grid(np.asarray(volume, dtype=np.float32), cell, pad)
    if isinstance(volume, np.ndarray) and not volume.flags.writeable:
        if len(_GRIDS) >= 4:
            _GRIDS.pop(next(iter(_GRIDS)))
        _GRIDS[key] = (volume, grid)
    return grid


def _minmax_grid(vol: np.ndarray, cell: int, pad: int) -> MacroGrid:
    lo, hi = vol, vol
    for _ in range(pad):
        lo, hi = _dilate(lo, np.minimum), _dilate(hi, np.maximum)
    res_zyx = [-(-n // cell) for n in vol.shape]
    widths = [(0, r * cell - n) for r, n in zip(res_zyx, vol.shape, strict=True)]
    shape = (res_zyx[0], cell, res_zyx[1], cell, res_zyx[2], cell)
    vmin = np.pad(lo, widths, mode="edge").reshape(shape).min(axis=(1, 3, 5))
    vmax = np.pad(hi, widths, mode="edge").reshape(shape).max(axis=(1, 3, 5))
    return MacroGrid(cell, np.array(res_zyx[::-1], dtype=np.int64), vmin, vmax)


def max_opacity(lo: np.ndarray, hi: np.ndarray, opacity_nodes: np.ndarray, lut_size: int = LUT_SIZE) -> np.ndarray:
    """The largest opacity the transfer function takes over ``[lo, hi]`` (any shape, element-wise).

    ``α`` is piecewise linear, so its maximum over an interval lies at an end or at a node inside:
    ``max(α(lo), α(hi), max_{lo ≤ x_i ≤ hi} α_i)``, clamped to ``[0, 1]``. The GPU reads ``α`` from a
    table of ``lut_size`` entries ``i/(L - 1)`` interpolated linearly, so the interval is first
    widened to the table entries around it, ``[⌊lo (L-1)⌋, ⌈hi (L-1)⌉] / (L - 1)``: a value in
    ``[lo, hi]`` blends only entries inside. (Air, ``[0, 0]``, stays ``[0, 0]``; a float32 trilinear
    blend of equal voxels that rounds past an entry reaches the next one with a weight ~1e-4, far
    below an 8-bit step.)
    """
    m = lut_size - 1
    a = np.clip(np.floor(np.asarray(lo, float) * m) / m, 0.0, 1.0)
    b = np.clip(np.ceil(np.asarray(hi, float) * m) / m, 0.0, 1.0)
    nodes = sort_nodes(opacity_nodes)
    best = np.maximum(piecewise_linear(a, nodes)[..., 0], piecewise_linear(b, nodes)[..., 0])
    for x, alpha in nodes[:, :2]:
        best = np.where((a <= x) & (x <= b), np.maximum(best, alpha), best)
    return np.clip(best, 0.0, 1.0)


def empty_cells(grid: MacroGrid, opacity_nodes: np.ndarray, lut_size: int = LUT_SIZE) -> np.ndarray:
    """Cells whose every sample is transparent: ``max_{[min, max]} α = 0``, ``(cz, cy, cx)`` bool."""
    return max_opacity(grid.vmin, grid.vmax, opacity_nodes, lut_size) <= 0.0


@dataclass(frozen=True)
class MacroWalk:
    """The macro cells each ray visits in order, ``(m, S)`` arrays over the walk's steps ``S``.

    ``cell (m, S, 3)`` int64 ``(i, j, k)``; ``valid`` the step lies on the walk (inside the grid);
    ``empty`` the cell is skipped; ``t_out`` where the ray leaves it; ``k_end`` the first sample
    index at or past ``t_out`` (capped at the ray's sample count ``n``).
    """

    cell: np.ndarray
    valid: np.ndarray
    empty: np.ndarray
    t_out: np.ndarray
    k_end: np.ndarray

    def k_begin(self) -> np.ndarray:
        """The sample index the walk is at when it enters each cell: ``max(0, k_end of the cells before)``."""
        ends = np.where(self.valid, self.k_end, 0)
        before = np.maximum.accumulate(ends, axis=1)
        return np.concatenate([np.zeros((len(ends), 1), np.int64), before[:, :-1]], axis=1).clip(0)


def macro_walk(grid: MacroGrid, empty: np.ndarray, box_min: Sequence[float], cell_world: np.ndarray,
               eye: np.ndarray, dirs: np.ndarray, t_entry: np.ndarray, n: np.ndarray, step: float) -> MacroWalk:
    """3D-DDA of the rays ``eye + t dirs`` (``(m, 3)``, from ``t_entry (m,)``) through the macro cells
    (``cell_world (3,)`` a side from ``box_min``), vectorised over rays in lockstep."""
    o = np.asarray(eye, dtype=np.float64)
    d = np.asarray(dirs, dtype=np.float64).reshape(-1, 3)
    lo = np.asarray(box_min, dtype=np.float64)
    res = grid.res
    m = len(d)
    flat = np.abs(d) < 1e-12
    safe = np.where(flat, 1.0, d)
    p = o + np.asarray(t_entry, float)[:, None] * d
    cell = np.clip(np.floor((p - lo) / cell_world), 0, res - 1).astype(np.int64)
    stp = np.where(flat, 0, np.where(d > 0, 1, -1)).astype(np.int64)
    tmax = np.where(flat, BIG, (lo + (cell + (stp > 0)) * cell_world - o) / safe)
    tdelta = np.where(flat, BIG, cell_world / np.abs(safe))
    steps = int(res.sum()) + 3
    out_cell = np.zeros((m, steps, 3), np.int64)
    valid = np.zeros((m, steps), bool)
    t_out = np.full((m, steps), BIG)
    live = np.ones(m, bool)
    rows = np.arange(m)
    for s in range(steps):
        r = rows[live]
        if len(r) == 0:
            break
        out_cell[r, s] = cell[r]
        valid[r, s] = True
        t_out[r, s] = tmax[r].min(axis=1)
        axis = np.argmin(tmax[r], axis=1)  # first of the least: x before y before z, as the shader
        cell[r, axis] += stp[r, axis]
        tmax[r, axis] += tdelta[r, axis]
        left = (cell[r, axis] < 0) | (cell[r, axis] >= res[axis])
        live[r[left]] = False
    k_end = np.minimum(np.ceil((t_out - np.asarray(t_entry, float)[:, None]) / step - 0.5),
                       np.asarray(n)[:, None]).astype(np.int64)
    i, j, k = out_cell[..., 0], out_cell[..., 1], out_cell[..., 2]
    is_empty = valid & np.asarray(empty)[k, j, i]
    return MacroWalk(out_cell, valid, is_empty, t_out, k_end)


def skipped_samples(walk: MacroWalk, n_max: int) -> np.ndarray:
    """Which samples the walk skips, ``(m, n_max)`` bool: ``k`` in ``[k_begin, k_end)`` of an empty cell."""
    k = np.arange(n_max)
    begin, end = walk.k_begin(), walk.k_end
    out = np.zeros((len(begin), n_max), bool)
    for s in range(begin.shape[1]):
        sel = walk.empty[:, s]
        if sel.any():
            out[sel] |= (k >= begin[sel, s, None]) & (k < end[sel, s, None])
    return out


def cells_skipped(walk: MacroWalk, n: np.ndarray, last_taken: np.ndarray, terminated: np.ndarray) -> np.ndarray:
    """How many empty cells each ray's walk skips before it stops, ``(m,)`` int64.

    The walk enters a cell while samples remain (``k_begin < n``) and the ray has not terminated:
    a ray that terminates stops after the cell holding its last sample ``last_taken`` (early ray
    termination ends the walk too). ``terminated (m,)`` bool, ``last_taken (m,)`` int (-1: none).
    """
    begin = walk.k_begin()
    visited = walk.valid & (begin < np.asarray(n)[:, None])
    holds = walk.valid & ~walk.empty & (begin <= last_taken[:, None]) & (last_taken[:, None] < walk.k_end)
    last_cell = np.where(holds.any(axis=1), np.argmax(holds, axis=1), walk.valid.shape[1])
    steps = np.arange(walk.valid.shape[1])[None, :]
    visited &= ~terminated[:, None] | (steps <= last_cell[:, None])
    return np.sum(visited & walk.empty, axis=1).astype(np.int64)


def heat(x: np.ndarray) -> np.ndarray:
    """The skipped-cells view's heat ramp at ``x`` in [0, 1] (clamped), black → red → yellow → white:
    ``(3x, 3x − 1, 3x − 2)`` clamped to [0, 1] (raycast.frag's ``heat``); ``x.shape + (3,)``."""
    x = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)[..., None]
    return np.clip(np.concatenate([3 * x, 3 * x - 1, 3 * x - 2], axis=-1), 0.0, 1.0)


def heat_colors(count: int = 64) -> np.ndarray:
    """The heat ramp at ``count`` evenly spaced points, ``(count, 3)`` (the view's colour bar)."""
    return heat(np.linspace(0.0, 1.0, count))


def heat_max(res: np.ndarray) -> float:
    """The count the skipped-cells view shows white: the grid's diagonal in cells, ``⌈|res|⌉`` (a ray
    crosses about that many cells on its longest way; more are clamped)."""
    return float(np.ceil(np.linalg.norm(np.asarray(res, dtype=np.float64))))
