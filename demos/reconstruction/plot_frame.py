"""The CPU reference of the kernel / step-response plot as the window draws it: the plot box's two
backgrounds, its grid and axes, and every filter's curve (the CPU's kernels at ``curve.vert``'s
x's) as ``common/thick_lines.geom`` draws lines: per segment a screen-space quad
``max(width, 1)`` pixels wide with square caps of half the width, later segments over earlier
ones. A pixel is covered when its centre is inside a quad; on the border of an axis-aligned quad (grid
and axes) the rasteriser's tie rule keeps the left and bottom sides; elsewhere a tie may fall
either way (the check allows a small share of pixels to differ). Markers (dots) and words are ignored.
"""

from __future__ import annotations

import numpy as np

from demos.reconstruction import reference as ref
from demos.reconstruction import scene

PLOT_BG, NEG_BG = (0.11, 0.115, 0.13), (0.19, 0.10, 0.10)  # demo.py's plot backgrounds
GRID, AXES = (0.24, 0.25, 0.29), (0.6, 0.62, 0.68)


def _curve_x(xr: tuple[float, float]) -> np.ndarray:
    dx = (xr[1] - xr[0]) / scene.CURVE_POINTS
    return xr[0] + (np.arange(scene.CURVE_POINTS) + 0.5) * dx


def _stamp(img: np.ndarray, a: np.ndarray, b: np.ndarray, width: float, color) -> None:
    """Draw segments ``a → b`` ``(k, 2)`` (pixels, y up from the box's bottom-left) into ``img`` (y up)."""
    h, w = img.shape[:2]
    half = 0.5 * max(width, 1.0)
    for p, q in zip(a, b, strict=True):
        d = q - p
        length = float(np.hypot(*d))
        u = d / length if length > 1e-4 else np.array([1.0, 0.0])
        n = np.array([-u[1], u[0]])
        lo = np.floor(np.minimum(p, q) - half - 1).astype(int)
        hi = np.ceil(np.maximum(p, q) + half + 1).astype(int)
        i0, j0, i1, j1 = max(lo[0], 0), max(lo[1], 0), min(hi[0], w), min(hi[1], h)
        if i0 >= i1 or j0 >= j1:
            continue
        jj, ii = np.mgrid[j0:j1, i0:i1] + 0.5
        if u[0] == 0.0 or u[1] == 0.0:  # an axis-aligned quad: the tie rule keeps its left and bottom sides
            c0, c1 = np.minimum(p, q) - half, np.maximum(p, q) + half
            inside = (ii >= c0[0]) & (ii < c1[0]) & (jj >= c0[1]) & (jj < c1[1])
        else:
            rx, ry = ii - 0.5 * (p[0] + q[0]), jj - 0.5 * (p[1] + q[1])
            inside = (np.abs(rx * u[0] + ry * u[1]) < 0.5 * length + half) & (np.abs(rx * n[0] + ry * n[1]) < half)
        img[j0:j1, i0:i1][inside] = color


def plot_reference(values, size: tuple[int, int]) -> dict[str, np.ndarray]:
    """The frame with the plot box drawn by the CPU (top row first); all but the box is ignored, and
    so are the pixels near the plot's markers and under the frame's words."""
    from demos.reconstruction.frame import overlay_alpha

    w, h = size
    img = np.zeros((h, w, 3))
    ignore = np.ones((h, w), bool)
    p = scene.panel(values.view, size, "plot")
    if p is None:
        return {"image": img, "ignore": ignore}
    bx, by, bw, bh = p.body
    s = max(h / 720.0, 0.35)
    step = values.plot == "step response"
    xr, yr = (scene.STEP_X, scene.STEP_Y) if step else (scene.KERNEL_X, scene.KERNEL_Y)

    def px(x, y):
        return np.stack([(np.asarray(x, float) - xr[0]) / (xr[1] - xr[0]) * bw,
                         (np.asarray(y, float) - yr[0]) / (yr[1] - yr[0]) * bh], axis=-1)

    box = np.empty((bh, bw, 3))
    box[:] = PLOT_BG
    y0 = round((0 - yr[0]) / (yr[1] - yr[0]) * bh)
    box[:max(y0, 0)] = NEG_BG
    for t in scene.ticks(*xr, 1.0):
        _stamp(box, px([t], [yr[0]]), px([t], [yr[1]]), 1.0 * s, GRID)
    for t in scene.ticks(*yr, 0.5):
        _stamp(box, px([xr[0]], [t]), px([xr[1]], [t]), 1.0 * s, GRID)
    _stamp(box, px([xr[0], 0.0], [0.0, yr[0]]), px([xr[1], 0.0], [0.0, yr[1]]), 1.5 * s, AXES)
    if step:
        _stamp(box, px([xr[0]], [1.0]), px([xr[1]], [1.0]), 1.0 * s, AXES)
    order = [n for n in ref.FILTER_NAMES if n not in (values.filter, values.compare)]
    order += list(dict.fromkeys((values.compare, values.filter)))
    xs = _curve_x(xr)
    for name in order:
        f = ref.filter_of(values, name)[0]
        ys = ref.step_response(f, xs) if step else f(xs)
        q = px(xs, ys)
        _stamp(box, q[:-1], q[1:], (3.5 if name in (values.filter, values.compare) else 1.8) * s,
               ref.FILTER_COLORS[name])
    img[by:by + bh, bx:bx + bw] = box[::-1]
    ignore[by:by + bh, bx:bx + bw] = False
    marks = _markers(values, step, xr)
    if len(marks):
        q = px(marks[:, 0], marks[:, 1])
        jj, ii = np.mgrid[0:bh, 0:bw] + 0.5
        near = (np.hypot(ii[..., None] - q[:, 0], (bh - jj)[..., None] - q[:, 1]) < 4.5 * s + 2.5).any(-1)
        ignore[by:by + bh, bx:bx + bw] |= near
    return {"image": img, "ignore": ignore | overlay_alpha(values, size)}


def _markers(values, step: bool, xr) -> np.ndarray:
    """Where ``_draw_plot`` puts its dots: the step's samples, or the kernels' negative lobes."""
    if step:
        xs = ref.STEP_SAMPLES[(ref.STEP_SAMPLES > xr[0]) & (ref.STEP_SAMPLES < xr[1])]
        return np.stack([xs, (xs > 0).astype(float)], axis=1)
    out = []
    xs = np.linspace(0.0, 3.2, 1601)
    for name in ("mitchell", "lanczos"):
        k = ref.filter_of(values, name)[0](xs)
        i = int(np.argmin(k))
        if k[i] < -1e-9:
            out += [[-xs[i], k[i]], [xs[i], k[i]]]
    return np.array(out).reshape(-1, 2)
