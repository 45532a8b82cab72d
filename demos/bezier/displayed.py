"""What the 2D editor of the bezier view shows, on the CPU (no GL): every thick polyline the demo
draws (the curves from the CPU references at the mesh's ``t = i/N``, the control polygon, the de
Casteljau / de Boor levels, the hull), in draw order, composited over the background as the GPU
blends them; the dots and 1-pixel lines drawn over them are masked.

A thick line is what ``common/thick_lines.geom`` makes of each segment :math:`a b` (window
pixels): the rectangle :math:`\\{p : |(p - m) \\cdot \\hat d| \\le \\tfrac{|b - a|}{2} + \\tfrac{w}{2},\\;
|(p - a) \\cdot \\hat d^\\perp| \\le \\tfrac{w}{2}\\}` with ``m`` the midpoint, :math:`\\hat d` the unit
direction (``(1, 0)`` for a zero-length segment) and ``w = max(width, 1)`` — square caps of half the
width. A pixel centre covered by ``k`` quads of a stroke of colour ``(C, α)`` is blended ``k`` times,
:math:`c \\leftarrow \\alpha C + (1 - \\alpha) c`, rounded to 8 bits each time (an RGBA8 target).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from demos.bezier import reference as cpu
from demos.bezier import reference_spline as splines
from demos.bezier import scene
from demos.bezier.overlays import BACKGROUND, HULL_EDGE, HULL_FILL, POLYGON, level_colors
from viewer.params import Values

EDGE_PX = 0.05   # pixel centres this close to a quad's side may go either way (snapping: 1/256 px)
AA_PX = 1.5      # margin around dots and 1-pixel lines (pixels)


@dataclass
class Picture:
    """The editor's strokes ``(points (k, 2) world, rgba, width px, name)`` in draw order, the hull fill
    (``None`` or ``(points, rgba)``), the dots ``(centres (k, 2) world, diameter px)`` and the
    1-pixel lines ``(k, 2, 2)`` world; ``layout`` maps world to pixels."""

    layout: scene.Layout
    strokes: list[tuple[np.ndarray, tuple[float, ...], float, str]] = field(default_factory=list)
    fill: tuple[np.ndarray, tuple[float, ...]] | None = None
    dots: list[tuple[np.ndarray, float]] = field(default_factory=list)
    thin: list[np.ndarray] = field(default_factory=list)


def _box(mode: str) -> np.ndarray:
    box = [[[-1, -1], [1, -1]], [[1, -1], [1, 1]], [[1, 1], [-1, 1]], [[-1, 1], [-1, -1]], [[-1, 0], [1, 0]],
           [[0, -1], [0, 1]]]
    return np.asarray(box, dtype=np.float64)


def picture(values: Values, size: tuple[int, int]) -> Picture:
    """What ``demo._render_2d`` draws in the editor for ``values`` at view ``size`` (2D modes)."""
    v = values
    s = scene.view_scale(size)
    pic = Picture(scene.layout(v.mode, size, v.show_basis), thin=[_box(v.mode)])
    add = pic.strokes.append
    if v.mode == "bezier":
        pts = scene.effective_points(v)
        piecewise = v.joins != "off"
        elevated = not piecewise and not v.subdivide and scene.elevation(v) > 0
        if v.show_hull:
            _hull(pic, pts, s)
        if v.show_polygon:
            faint = not piecewise and (v.subdivide or elevated)
            add((pts, (*POLYGON[:3], 0.45) if faint else POLYGON, 2.0 * s, "control polygon"))
    elif v.mode == "bspline":
        c, knots, p = scene.bspline_setup(v)
        if v.show_hull:
            _hull(pic, c, s)
        if v.show_polygon:
            add((c, POLYGON, 2.0 * s, "control polygon"))
    elif v.show_function:
        x = np.linspace(-1.0, 1.0, 401)
        add((np.stack([x, splines.runge(x)], 1), scene.FUNCTION, 2.0 * s, "Runge's function"))
    t = scene.check_params(v.segments)
    for item in scene.curve_items(v):
        pos = item.ref(t)
        add((pos, item.color, item.width * s, item.role))
        if v.show_samples and item.kind == "bezier":
            pic.dots.append((pos, 7.0 * s))
    if v.mode == "bezier":
        _bezier_after(pic, v, s)
    elif v.mode == "bspline":
        c, knots, p = scene.bspline_setup(v)
        u = knots[p] + (knots[len(c)] - knots[p]) * v.t
        levels, _ = splines.de_boor_levels(c, knots, p, u)
        if v.show_levels:
            cols = level_colors(len(levels))
            add((levels[0], (1.0, 1.0, 1.0, 0.9), 3.0 * s, "the p + 1 active points"))
            for j, lv in enumerate(levels[1:-1]):
                add((lv, tuple(cols[j + 1]), 2.0 * s, f"de Boor level {j + 1}"))
                pic.dots.append((lv, 9.0 * s))
        pic.dots.append((c, 20.0 * s))
        pic.dots.append((levels[-1], 17.0 * s))
    else:
        pic.dots.append((np.asarray(v.nodes, dtype=np.float64), 13.0 * s))
    return pic


def _hull(pic: Picture, pts: np.ndarray, s: float) -> None:
    hull = cpu.convex_hull(pts)
    if len(hull) >= 3:
        pic.fill = (hull, HULL_FILL)
    pic.strokes.append((np.vstack([hull, hull[:1]]), HULL_EDGE, 2.0 * s, "convex hull"))


def _bezier_after(pic: Picture, v: Values, s: float) -> None:
    """Overlays.bezier(before=False): elevated polygon, the levels at t, the halves, the points."""
    pts = scene.effective_points(v)
    add = pic.strokes.append
    if v.joins != "off":
        segs = cpu.piecewise_segments(pts, v.piece_degree) if len(pts) > v.piece_degree else []
        m = len(segs)
        if m and v.show_levels:
            k = min(int(v.t * m), m - 1)
            _levels(pic, segs[k], v.t * m - k, False, s)
    else:
        if not v.subdivide and scene.elevation(v) > 0:
            raised = cpu.elevate(pts, scene.elevation(v))
            add((raised, scene.ELEVATED, 2.0 * s, "elevated polygon"))
            pic.dots.append((raised, 10.0 * s))
        if v.show_levels:
            _levels(pic, pts, v.t, v.subdivide, s)
        if v.subdivide:
            for half, col in zip(cpu.subdivide(pts, v.t), (scene.LEFT, scene.RIGHT), strict=True):
                add((half, col, 2.5 * s, "half polygon"))
                pic.dots.append((half, 10.0 * s))
    pic.dots.append((pts, 17.0 * s))  # the control points (14 px) and B(t) (17 px): mask the larger


def _levels(pic: Picture, pts: np.ndarray, t: float, faint: bool, s: float) -> None:
    levels = cpu.de_casteljau_levels(pts, float(np.clip(t, 0.0, 1.0)))
    cols = level_colors(len(levels) - 1)
    if faint:
        cols[:, 3] = 0.35
    for j, lv in enumerate(levels[1:-1]):
        pic.strokes.append((lv, tuple(cols[j]), 2.0 * s, f"de Casteljau level {j + 1}"))
        pic.dots.append((lv, 9.0 * s))
    pic.dots.append((levels[-1], 17.0 * s))


def to_window(pic: Picture, p: np.ndarray) -> np.ndarray:
    """World ``(..., 2)`` to view pixels, GL's bottom-left origin (continuous; centres at +½)."""
    ex, ey, ew, eh = pic.layout.editor
    x0, x1, y0, y1 = pic.layout.world
    q = np.asarray(p, dtype=np.float64)
    return np.stack([ex + (q[..., 0] - x0) / (x1 - x0) * ew, ey + (q[..., 1] - y0) / (y1 - y0) * eh], axis=-1)


def _quads(a: np.ndarray, b: np.ndarray, width: float, px: np.ndarray, py: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray]:
    """How many of the segments' quads cover each pixel centre, and whether one is within
    ``EDGE_PX`` of its side. ``a, b``: ``(k, 2)`` window pixels."""
    count = np.zeros(px.shape, dtype=np.int64)
    unsure = np.zeros(px.shape, dtype=bool)
    w = max(width, 1.0)
    grid = px.ndim == 2 and px.shape[0] > 1 and np.all(px[0] == px[-1]) and np.all(py[:, 0] == py[:, -1])
    for (ax, ay), (bx, by) in zip(a, b, strict=True):
        dx, dy = bx - ax, by - ay
        length = float(np.hypot(dx, dy))
        ux, uy = (dx / length, dy / length) if length > 1e-4 else (1.0, 0.0)
        half_l, half_w = 0.5 * length + 0.5 * w, 0.5 * w
        lo_x, hi_x = min(ax, bx) - w, max(ax, bx) + w
        lo_y, hi_y = min(ay, by) - w, max(ay, by) + w
        if grid:  # a (rows, cols) grid of centres: take the segment's bounding box by index
            ci = np.nonzero((px[0] > lo_x) & (px[0] < hi_x))[0]
            ri = np.nonzero((py[:, 0] > lo_y) & (py[:, 0] < hi_y))[0]
            if not len(ci) or not len(ri):
                continue
            near = (slice(ri[0], ri[-1] + 1), slice(ci[0], ci[-1] + 1))
        else:
            near = (px > lo_x) & (px < hi_x) & (py > lo_y) & (py < hi_y)
            if not near.any():
                continue
        qx, qy = px[near], py[near]
        along = np.abs((qx - 0.5 * (ax + bx)) * ux + (qy - 0.5 * (ay + by)) * uy)
        across = np.abs((qx - ax) * -uy + (qy - ay) * ux)
        inside = (along < half_l) & (across < half_w)
        count[near] += inside
        unsure[near] |= (np.abs(along - half_l) < EDGE_PX) & (across < half_w + EDGE_PX)
        unsure[near] |= (np.abs(across - half_w) < EDGE_PX) & (along < half_l + EDGE_PX)
    return count, unsure


def _in_polygon(poly: np.ndarray, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixel centres inside a convex CCW polygon (window pixels), and those within EDGE_PX of its sides."""
    inside = np.ones(px.shape, dtype=bool)
    near = np.zeros(px.shape, dtype=bool)
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        e = ((b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0])) / max(float(np.hypot(*(b - a))), 1e-12)
        inside &= e > 0
        near |= np.abs(e) < EDGE_PX
    return inside, near


def _blend(c: np.ndarray, rgba: tuple[float, ...], times: np.ndarray) -> np.ndarray:
    """``times`` blends of ``rgba`` over ``c`` (SRC_ALPHA, ONE_MINUS_SRC_ALPHA), 8-bit after each."""
    col, a = np.asarray(rgba[:3], dtype=np.float64), float(rgba[3])
    for k in range(1, int(times.max(initial=0)) + 1):
        sel = times >= k
        c[sel] = np.round((a * col + (1.0 - a) * c[sel]) * 255.0) / 255.0
    return c


def shade(pic: Picture, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """At pixel centres ``(px, py)`` (window pixels, GL origin): the colour ``(..., 3)``, the pixels
    to ignore (a quad's side, a dot, a 1-pixel line, outside the editor) and how many strokes cover."""
    ex, ey, ew, eh = pic.layout.editor
    c = np.broadcast_to(np.asarray(BACKGROUND, dtype=np.float64), (*px.shape, 3)).copy()
    ignore = ~((px > ex) & (px < ex + ew) & (py > ey) & (py < ey + eh))
    strokes = np.zeros(px.shape, dtype=np.int64)
    if pic.fill is not None:
        inside, near = _in_polygon(to_window(pic, pic.fill[0]), px, py)
        c = _blend(c, pic.fill[1], inside.astype(np.int64))
        ignore |= near
    for pts, rgba, width, _ in pic.strokes:
        w = to_window(pic, pts)
        count, unsure = _quads(w[:-1], w[1:], width, px, py)
        c = _blend(c, rgba, count)
        ignore |= unsure
        strokes += count > 0
    for centres, diameter in pic.dots:
        for q in to_window(pic, centres).reshape(-1, 2):
            ignore |= np.hypot(px - q[0], py - q[1]) < 0.5 * diameter + AA_PX
    for seg in pic.thin:
        w = to_window(pic, seg)
        for a, b in zip(w[:, 0], w[:, 1], strict=True):
            d = b - a
            t = np.clip(((px - a[0]) * d[0] + (py - a[1]) * d[1]) / max(float(d @ d), 1e-12), 0.0, 1.0)
            ignore |= np.hypot(px - a[0] - t * d[0], py - a[1] - t * d[1]) < 0.5 + AA_PX
    return c, ignore, strokes


def displayed_editor(values: Values, size: tuple[int, int]) -> dict[str, np.ndarray]:
    """The view's expected pixels ``(h, w, 3)`` (top row first) and the pixels to ignore; the basis
    inset, title band and margins are ignored (not this model's)."""
    w, h = size
    pic = picture(values, size)
    rows, cols = np.mgrid[0:h, 0:w]
    px, py = cols + 0.5, (h - 1 - rows) + 0.5
    c, ignore, _ = shade(pic, px.astype(np.float64), py.astype(np.float64))
    return {"image": c, "ignore": ignore}
