"""Pictures of buffer checks: positions drawn where the CPU and the GPU put them, and the error per element.

A check that compares a captured buffer (clip positions by transform feedback, curve points,
matrices' columns) has no image to show. The reference view (F3) draws such an ``(n, k)`` float
buffer, ``k`` in 2..4, as points instead of grey stripes of numbers: ``(x, y)`` for ``k`` = 2 or
3; for ``k`` = 4 homogeneous clip coordinates through the perspective divide
``(x_ndc, y_ndc) = (x_c / w_c, y_c / w_c)`` when every ``w_c > 0`` (else ``(x, y)``). Both sides share
one frame, so a GPU point off its CPU ring is an error a student can see; the third picture is
``e_i = max_k |a_ik − e_ik|`` per element as bars, with the check's tolerance as a line.
"""

from __future__ import annotations

import numpy as np

CPU = np.array([90, 220, 120], np.uint8)  # rings: where the CPU reference puts each element
GPU = np.array([255, 150, 40], np.uint8)  # dots: where the GPU put it
BACK = np.array([24, 26, 32], np.uint8)
AXIS = np.array([70, 74, 86], np.uint8)
LIMIT = np.array([235, 235, 240], np.uint8)


def is_point_buffer(a: np.ndarray) -> bool:
    """A float ``(n, k)`` buffer with ``k`` in 2..4 and at least two elements: drawable as points."""
    a = np.asarray(a)
    return a.ndim == 2 and a.dtype.kind == "f" and a.shape[0] >= 2 and 2 <= a.shape[1] <= 4


def positions(a: np.ndarray) -> np.ndarray:
    """``(n, 2)`` points of a buffer: the perspective divide of clip coordinates (``k`` = 4, all
    ``w > 0``), else its first two columns."""
    a = np.asarray(a, dtype=np.float64)
    if a.shape[1] == 4 and np.all(a[:, 3] > 0):
        return a[:, :2] / a[:, 3:4]
    return a[:, :2]


def _frame(*sets: np.ndarray) -> tuple[np.ndarray, float]:
    pts = np.concatenate([s[np.all(np.isfinite(s), axis=1)] for s in sets]) if sets else np.zeros((0, 2))
    if not len(pts):
        return np.zeros(2), 1.0
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    return (lo + hi) / 2, float(max((hi - lo).max(), 1e-12)) * 1.1  # equal scale on x and y


def _stamp(img: np.ndarray, px: np.ndarray, offsets: np.ndarray, color: np.ndarray) -> None:
    side_y, side_x = img.shape[:2]
    for dx, dy in offsets:
        x, y = px[:, 0] + dx, px[:, 1] + dy
        ok = (x >= 0) & (x < side_x) & (y >= 0) & (y < side_y)
        img[y[ok], x[ok]] = color


def _disc(r0: float, r1: float) -> np.ndarray:
    k = int(np.ceil(r1))
    d = np.array([(x, y) for y in range(-k, k + 1) for x in range(-k, k + 1)])
    dist = np.hypot(d[:, 0], d[:, 1])
    return d[(dist >= r0) & (dist <= r1)]


def points_plot(expected: np.ndarray, actual: np.ndarray | None = None, side: int = 256) -> np.ndarray:
    """An RGB uint8 ``(side, side)`` picture: the CPU's points as green rings and (when given) the
    GPU's as orange dots, in one frame with equal x and y scale, y up, on faint axes through 0."""
    e = positions(expected)
    a = positions(actual) if actual is not None else None
    centre, span = _frame(e, a) if a is not None else _frame(e)
    img = np.empty((side, side, 3), np.uint8)
    img[:] = BACK

    def to_px(p: np.ndarray) -> np.ndarray:
        p = p[np.all(np.isfinite(p), axis=1)]
        q = (p - centre) / span + 0.5
        return np.stack([q[:, 0] * (side - 1), (1 - q[:, 1]) * (side - 1)], axis=1).round().astype(int)

    zero = to_px(np.zeros((1, 2)))[0]
    if 0 <= zero[0] < side:
        img[:, zero[0]] = AXIS
    if 0 <= zero[1] < side:
        img[zero[1], :] = AXIS
    r = 4.0 if len(e) <= 64 else 2.5
    _stamp(img, to_px(e), _disc(r - 1.2, r), CPU)
    if a is not None:
        _stamp(img, to_px(a), _disc(0.0, max(r - 2.2, 1.0)), GPU)
    return img


def element_error(expected: np.ndarray, actual: np.ndarray) -> np.ndarray:
    """``e_i = max_k |a_ik − e_ik|`` per element (NaN where a side is not finite)."""
    d = np.abs(np.asarray(actual, np.float64) - np.asarray(expected, np.float64))
    return d.reshape(len(d), -1).max(axis=1)


def error_bars(err: np.ndarray, limit: float | None, size: tuple[int, int] = (256, 128)) -> np.ndarray:
    """An RGB uint8 ``(h, w)`` bar chart of the error per element: bars in the heat map's colours
    (red → yellow → white at ``limit``), a white line at ``limit`` (the check's tolerance) drawn at
    80 % of the height, so a passing check's bars stay under the line."""
    from viewer.compare import heat_map

    w, h = size
    err = np.nan_to_num(np.asarray(err, np.float64), nan=np.inf)
    top = limit if limit else (float(err[np.isfinite(err)].max()) if np.isfinite(err).any() else 1.0) or 1.0
    img = np.empty((h, w, 3), np.uint8)
    img[:] = BACK
    n = len(err)
    cols = np.minimum((np.arange(w) * n) // w, n - 1) if n else np.zeros(0, int)
    heights = np.clip(err[cols] / top * 0.8, 0.0, 1.0) if n else np.zeros(0)
    colours = heat_map(np.clip(err[cols], 0, top)[None, :], top)[0] if n else np.zeros((0, 3), np.uint8)
    colours = np.maximum(colours, 60)  # a zero-error bar still shows as a dim sliver
    for x in range(len(cols)):
        bar = max(round(float(heights[x]) * (h - 1)), 1)
        img[h - bar:, x] = colours[x]
    img[h - 1 - round(0.8 * (h - 1)), :] = LIMIT
    return img
