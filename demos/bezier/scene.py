"""What the bezier demo shows, decided on the CPU without GL: layout, the curves to draw, picking.

The demo's render, its transform-feedback capture (GPU side of the checks) and the CPU side of
the checks all read :func:`curve_items`, so the checks compare exactly the curves on screen.
Each :class:`CurveItem` carries the control data the GPU evaluates from (control points, knots,
spline coefficients) and ``ref``, the CPU reference of the same curve; for subdivided and
elevated curves ``ref`` evaluates the *original* control points, so a check also proves that
subdivision and elevation leave the curve unchanged.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from demos.bezier import reference as cpu
from demos.bezier import reference_spline as splines

MAX_CTRL = 32  # GLSL control-point arrays (llvmpipe miscomputes local arrays over 32; control.glsl)
MAX_P = 7  # highest B-spline degree
MAX_NODES = 32  # interpolation nodes
CAMERA = {"yaw": 35.0, "pitch": 32.0, "distance": 5.2, "target": (0.0, 0.15, 0.0)}  # the surface view's orbit camera

# --- defaults ------------------------------------------------------------------------------------

DEFAULT_POINTS = ((-0.85, -0.55), (-0.55, 0.6), (-0.05, 0.75), (0.15, -0.65), (0.6, -0.5), (0.85, 0.55))
LINEAR_POINTS = ((-0.7, -0.45), (0.7, 0.45))
QUADRATIC_POINTS = ((-0.8, -0.55), (0.0, 0.75), (0.8, -0.55))
CUBIC_POINTS = ((-0.85, -0.55), (-0.45, 0.7), (0.45, 0.7), (0.85, -0.55))
DEGREE10_POINTS = tuple((float(x), float(y)) for x, y in zip(
    np.linspace(-0.9, 0.9, 11), (-0.5, 0.6, -0.2, 0.8, 0.1, -0.7, 0.3, 0.9, -0.6, 0.5, -0.3), strict=True))
PIECEWISE_POINTS = ((-0.9, -0.4), (-0.75, 0.35), (-0.45, 0.55), (-0.25, 0.05), (-0.1, -0.35), (0.15, -0.6),
                    (0.3, -0.1), (0.45, 0.5), (0.7, 0.6), (0.9, 0.2))


def runge_nodes(count: int = 11) -> tuple[tuple[float, float], ...]:
    """``count`` equispaced nodes of Runge's function ``1 / (1 + 25 x²)`` on ``[-1, 1]``."""
    x = np.linspace(-1.0, 1.0, count)
    return tuple((float(a), float(b)) for a, b in zip(x, splines.runge(x), strict=True))


RUNGE_SLOPE = 50.0 / 676.0  # f'(-1) = -f'(1) for f(x) = 1 / (1 + 25 x²)


def default_net() -> tuple[tuple[float, float, float], ...]:
    """A 4×4 net ``k_ij`` in row-major order (``i`` along ``u`` = x, ``j`` along ``v`` = z)."""
    heights = np.array([[0.0, 0.25, 0.25, 0.0],
                        [0.2, 0.9, -0.3, 0.15],
                        [0.1, -0.4, 0.8, 0.3],
                        [0.0, 0.3, 0.2, -0.2]])
    xs = np.linspace(-1.2, 1.2, 4)
    return tuple((float(xs[i]), float(heights[i, j]), float(xs[j])) for i in range(4) for j in range(4))


# --- layout ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Layout:
    """Where things go in a view of ``size`` pixels (GL convention: origin bottom-left).

    ``editor``: pixel rect ``(x, y, w, h)`` of the 2D editor; ``world``: ``(x0, x1, y0, y1)``
    shown in it (aspect kept); ``inset``: pixel rect of the basis-function plot or ``None``.
    """

    size: tuple[int, int]
    editor: tuple[int, int, int, int]
    world: tuple[float, float, float, float]
    inset: tuple[int, int, int, int] | None

    def to_world(self, x: float, y_top: float) -> np.ndarray:
        """Mouse pixel (origin top-left of the view) to world ``(2,)``."""
        ex, ey, ew, eh = self.editor
        x0, x1, y0, y1 = self.world
        y = self.size[1] - y_top  # bottom-left origin
        return np.array([x0 + (x - ex) / ew * (x1 - x0), y0 + (y - ey) / eh * (y1 - y0)])

    def to_pixels(self, p: np.ndarray) -> np.ndarray:
        """World ``(n, 2)`` to mouse pixels (origin top-left) ``(n, 2)``."""
        ex, ey, ew, eh = self.editor
        x0, x1, y0, y1 = self.world
        q = np.asarray(p, dtype=np.float64).reshape(-1, 2)
        px = ex + (q[:, 0] - x0) / (x1 - x0) * ew
        py = ey + (q[:, 1] - y0) / (y1 - y0) * eh
        return np.stack([px, self.size[1] - py], axis=1)


CONTENT = {"bezier": (-1.08, 1.08, -1.08, 1.08), "bspline": (-1.08, 1.08, -1.08, 1.08),
           "interpolation": (-1.12, 1.12, -0.7, 2.2)}


TITLE_BAND = 0.105  # share of the view's height kept free above the editor for its title


def layout(mode: str, size: tuple[int, int], inset: bool) -> Layout:
    """Editor on the left (the whole view without an inset) under a title band, basis plot on the
    right third (in a tall view: a strip under the editor)."""
    w, h = max(int(size[0]), 1), max(int(size[1]), 1)
    ins = None
    ew = w
    if inset and mode in ("bezier", "bspline") and w > 1.25 * h:
        ew = int(w * 0.64)
        pad = max(8, h // 20)
        iw = w - ew - 2 * pad
        ih = min(int(h * 0.7), h - 2 * pad)
        ins = (ew + pad, pad, max(iw, 8), max(ih, 8))
    eh, ey = max(h - round(TITLE_BAND * h), 1), 0
    if inset and mode in ("bezier", "bspline") and w <= 1.25 * h:  # tall: the inset under the editor
        pad = max(6, h // 40)
        ih = int(h * 0.3)
        ins = (pad, pad, w - 2 * pad, ih)
        ey = ih + 2 * pad
        eh = max(eh - ey, 1)
    cx0, cx1, cy0, cy1 = CONTENT.get(mode, CONTENT["bezier"])
    s = min(ew / (cx1 - cx0), eh / (cy1 - cy0))
    hw, hh = ew / s / 2, eh / s / 2
    mx, my = (cx0 + cx1) / 2, (cy0 + cy1) / 2
    return Layout((w, h), (0, ey, ew, eh), (mx - hw, mx + hw, my - hh, my + hh), ins)


def view_scale(size: tuple[int, int]) -> float:
    """Line widths and point sizes are given for a 540-pixel-high view; this scales them."""
    return float(np.clip(size[1] / 540.0, 0.5, 2.5))


def nearest(pixels: np.ndarray, x: float, y: float, radius: float) -> int | None:
    """Index of the point of ``(n, 2)`` pixels nearest ``(x, y)`` within ``radius``, else ``None``."""
    if len(pixels) == 0:
        return None
    d = np.hypot(pixels[:, 0] - x, pixels[:, 1] - y)
    i = int(np.argmin(d))
    return i if d[i] <= radius else None


def insert_index(points: np.ndarray, q: np.ndarray) -> int:
    """Where a new control point ``q`` goes: where it lengthens the polygon least (ends included)."""
    p = np.asarray(points, dtype=np.float64)
    if len(p) < 2:
        return len(p)
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    detour = np.linalg.norm(p[:-1] - q, axis=1) + np.linalg.norm(p[1:] - q, axis=1) - seg
    best = int(np.argmin(detour)) + 1
    costs = {best: float(detour[best - 1]), 0: float(np.linalg.norm(p[0] - q)),
             len(p): float(np.linalg.norm(p[-1] - q))}
    return min(costs, key=costs.get)


# --- curves ------------------------------------------------------------------------------------

Ref = Callable[[np.ndarray], np.ndarray]


@dataclass
class CurveItem:
    """One curve the GPU draws, with the data its shader evaluates from and its CPU reference.

    ``kind``: ``bezier`` (``control`` ``(n + 1, 2)``), ``bspline`` (``control``, ``knots``, ``p``),
    ``spline`` or ``polynomial`` (``x``, ``coef`` / ``y``, ``weights``). The shader maps
    ``in_t ∈ [0, 1]`` to ``u = t0 + (t1 - t0) in_t`` with ``(t0, t1) = range``; ``ref(in_t)``
    is the CPU position ``(k, 2)`` float64 at the same ``in_t``.
    """

    kind: str
    role: str
    control: np.ndarray
    ref: Ref
    color: tuple[float, float, float, float]
    width: float = 4.0
    range: tuple[float, float] = (0.0, 1.0)
    knots: np.ndarray | None = None
    p: int = 0
    extra: dict[str, Any] = field(default_factory=dict)

    def param(self, t: np.ndarray) -> np.ndarray:
        t0, t1 = self.range
        return t0 + (t1 - t0) * np.asarray(t, dtype=np.float64)


CURVE = (1.0, 0.78, 0.18, 1.0)
LEFT = (0.25, 0.85, 1.0, 1.0)
RIGHT = (1.0, 0.38, 0.62, 1.0)
ELEVATED = (0.45, 0.95, 0.45, 1.0)
SEGMENTS = ((1.0, 0.78, 0.18, 1.0), (0.35, 0.8, 1.0, 1.0))
SUPPORT = (1.0, 0.35, 0.3, 1.0)
SPLINE = (0.3, 0.85, 1.0, 1.0)
POLY = (1.0, 0.45, 0.35, 1.0)
FUNCTION = (0.55, 0.58, 0.62, 0.8)  # Runge's function under the interpolants


def effective_points(values: Any) -> np.ndarray:
    """The control points as drawn: ``points`` with C1/G1 joins enforced when piecewise."""
    p = np.array(values.points, dtype=np.float64)
    if values.joins in ("C1", "G1") and len(p) >= values.piece_degree + 1:
        p = cpu.enforce_joins(p, values.piece_degree, values.joins)
    return p


def elevation(values: Any) -> int:
    """Degree elevation actually applied: ``elevate``, capped so ``n + 1 + k ≤ MAX_CTRL``."""
    return int(max(0, min(values.elevate, MAX_CTRL - len(values.points))))


def bspline_setup(values: Any) -> tuple[np.ndarray, np.ndarray, int]:
    """Control points, full knot vector and degree; ``p`` is lowered to ``len(points) - 1`` if needed."""
    c = np.array(values.points, dtype=np.float64)
    p = int(min(values.p, len(c) - 1))
    knots = splines.clamped_knots(len(c), p) if values.knots == "clamped" else splines.uniform_knots(len(c), p)
    return c, knots, p


def interp_nodes(values: Any) -> tuple[np.ndarray, np.ndarray] | None:
    """Nodes ``(x, y)`` of interpolation mode, or ``None`` when ``x`` is not strictly increasing."""
    n = np.array(values.nodes, dtype=np.float64)
    if len(n) < 2 or np.any(np.diff(n[:, 0]) <= 0):
        return None
    return n[:, 0], n[:, 1]


def _bezier_item(role: str, control: np.ndarray, color, curve_ref: Ref | None = None, width: float = 4.0) -> CurveItem:
    c = np.asarray(control, dtype=np.float64)
    return CurveItem("bezier", role, c, curve_ref if curve_ref is not None else (lambda t, c=c: cpu.de_casteljau(c, t)),
                     color, width)


def curve_items(values: Any) -> list[CurveItem]:
    """Every curve drawn in the current 2D mode (none in surface mode)."""
    mode = values.mode
    if mode == "bezier":
        return _bezier_items(values)
    if mode == "bspline":
        return _bspline_items(values)
    if mode == "interpolation":
        return _interp_items(values)
    return []


def _bezier_items(values: Any) -> list[CurveItem]:
    pts = effective_points(values)
    if values.joins != "off":
        segs = cpu.piecewise_segments(pts, values.piece_degree) if len(pts) > values.piece_degree else []
        return [_bezier_item(f"segment {s}", seg, SEGMENTS[s % 2]) for s, seg in enumerate(segs)]
    items = []
    if values.subdivide:
        t0 = float(values.t)
        left, right = cpu.subdivide(pts, t0)
        items.append(_bezier_item("left of t", left, LEFT, lambda t: cpu.de_casteljau(pts, t0 * np.asarray(t))))
        items.append(_bezier_item("right of t", right, RIGHT,
                                  lambda t: cpu.de_casteljau(pts, t0 + (1.0 - t0) * np.asarray(t))))
    elif elevation(values) > 0:
        items.append(_bezier_item("elevated", cpu.elevate(pts, elevation(values)), CURVE,
                                  lambda t: cpu.de_casteljau(pts, t)))
    else:
        items.append(_bezier_item("curve", pts, CURVE))
    return items


def _bspline_items(values: Any) -> list[CurveItem]:
    c, knots, p = bspline_setup(values)
    dom = (float(knots[p]), float(knots[len(c)]))

    def item(role: str, rng: tuple[float, float], color, width: float) -> CurveItem:
        it = CurveItem("bspline", role, c, lambda t: splines.de_boor(c, knots, p, it.param(t)), color, width,
                       rng, knots, p)
        return it

    items = [item("curve", dom, CURVE, 4.0)]
    s = values.selected
    if 0 <= s < len(c):
        # N_{s,p} is non-zero only on [t_s, t_{s+p+1}]: moving P_s changes only that part
        lo, hi = max(float(knots[s]), dom[0]), min(float(knots[s + p + 1]), dom[1])
        if hi > lo:
            items.append(item(f"support of P{s}", (lo, hi), SUPPORT, 7.0))
    return items


def _interp_items(values: Any) -> list[CurveItem]:
    nodes = interp_nodes(values)
    if nodes is None:
        return []
    x, y = nodes
    rng = (float(x[0]), float(x[-1]))
    items = []
    if values.show_polynomial:
        poly = splines.interpolating_polynomial(x, y)

        def ref_poly(t: np.ndarray) -> np.ndarray:
            xs = rng[0] + (rng[1] - rng[0]) * np.asarray(t, dtype=np.float64)
            return np.stack([xs, poly(xs)], axis=1)

        items.append(CurveItem("polynomial", f"degree-{len(x) - 1} polynomial", np.stack([x, y], 1), ref_poly,
                               POLY, 3.0, rng, extra={"x": x, "y": y, "weights": poly.weights}))
    if values.bc == "clamped":
        spl = splines.cubic_spline(x, y, "clamped", values.slope_start, values.slope_end)
    else:
        spl = splines.cubic_spline(x, y, "natural")

    def ref_spline(t: np.ndarray) -> np.ndarray:
        xs = rng[0] + (rng[1] - rng[0]) * np.asarray(t, dtype=np.float64)
        return np.stack([xs, spl(xs)], axis=1)

    items.append(CurveItem("spline", f"cubic spline ({values.bc})", np.stack([x, y], 1), ref_spline, SPLINE,
                           4.0, rng, extra={"x": x, "coef": spl.coefficients, "spline": spl}))
    return items


def effective_net(values: Any) -> np.ndarray:
    """The 4×4 net ``(4, 4, 3)``: ``net`` with ``selected_offset`` added to the selected point."""
    k = np.array(values.net, dtype=np.float64).reshape(4, 4, 3)
    s = values.selected
    if 0 <= s < 16:
        k[s // 4, s % 4] += np.asarray(values.selected_offset, dtype=np.float64)
    return k


def check_params(size: int) -> np.ndarray:
    """The parameter samples ``in_t = i / N``, ``i = 0..N``, as the float32 the GPU reads, in float64."""
    return (np.arange(size + 1, dtype=np.float64) / max(size, 1)).astype(np.float32).astype(np.float64)


def surface_grid(n: int) -> np.ndarray:
    """``(n + 1)²`` parameter pairs ``(u, v)`` on the grid ``u_i = i/n``, ``v_j = j/n`` (float32 values)."""
    g = check_params(n)
    u, v = np.meshgrid(g, g, indexing="ij")
    return np.stack([u.ravel(), v.ravel()], axis=1)


def grid_triangles(n: int) -> np.ndarray:
    """Indices ``(2 n², 3)`` int32 of the triangles of the ``(n + 1)²`` grid of :func:`surface_grid`."""
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a = (i * (n + 1) + j).ravel()
    b, c, d = a + n + 1, a + 1, a + n + 2
    # counter-clockwise seen from the side S_v × S_u points to (the front face)
    return np.stack([np.stack([a, c, b], 1), np.stack([c, d, b], 1)], 1).reshape(-1, 3).astype(np.int32)
