"""Explain a pixel of the sampling demo: which panel and sub-view it is in, which sample (or warp,
or histogram bin) is under it, and the lecture's computation that gives its colour.

Worked with the CPU references only (``reference.py``, ``metropolis.py``) and the demo's own layout
(:mod:`demos.sampling.layout`, :mod:`demos.sampling.mh_view`), for the frame without labels (words
drawn over a view are not explained). The sample sets are seeded, so the CPU has the very samples
the GPU warps; a pixel is explained as the topmost dot covering it (fill or outline ring), else the
heat-map bin or the panel's background. Pixels within about a pixel of a dot's rim, of a drawn line
or of a bin edge are marked ``edge`` (rasterisation decides them), and so are bins that a point
within 1e-5 of a bin edge may fill differently in float32 (the histogram checks ignore those too).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.sampling import layout as geo
from demos.sampling.panels import (
    BACKGROUND,
    BOX,
    MAX_RATIO,
    NAIVE,
    PANEL,
    RIGHT,
    height_colors,
    inferno,
)
from demos.sampling.reference import (
    WARPS,
    ambiguous_bins,
    density_histogram,
    halton,
    sample_set,
    star_discrepancy,
)
from viewer.explain import ExplainStep, Explanation

DOT_FILL = np.array([0.92, 0.94, 1.0])
OUTLINE_DOT = np.array([0.04, 0.04, 0.06])
WARP_TEX = {"disk_naive": (r"r = \xi_1,\; \theta = 2\pi\xi_2", "r", NAIVE),
            "disk_uniform": (r"r = \sqrt{\xi_1},\; \theta = 2\pi\xi_2", "r^2", RIGHT)}
HEMI_TEX = {"hemisphere_uniform": r"z = \xi_1,\; \phi = 2\pi\xi_2,\; (x, y) = \sqrt{1 - \xi_1^2}\,(\cos\phi, \sin\phi)",
            "hemisphere_cosine": r"\sin\theta = \sqrt{\xi_1},\; \phi = 2\pi\xi_2,\; z = \sqrt{1 - \xi_1}"}


def gl_point(pixel: tuple[int, int], view_h: int) -> np.ndarray:
    """The pixel's centre in GL window coordinates (bottom-left origin)."""
    return np.array([pixel[0] + 0.5, view_h - pixel[1] - 0.5])


def to_pixels(rect, xlim, ylim, pts: np.ndarray) -> np.ndarray:
    """World points ``(n, 2)`` drawn with ``ortho_2d(*xlim, *ylim)`` into ``rect``: window pixels."""
    p = np.asarray(pts, dtype=np.float64).reshape(-1, 2)
    return np.stack([rect[0] + (p[:, 0] - xlim[0]) / (xlim[1] - xlim[0]) * rect[2],
                     rect[1] + (p[:, 1] - ylim[0]) / (ylim[1] - ylim[0]) * rect[3]], 1)


def segment_distance(p: np.ndarray, pts: np.ndarray, pairs: bool = False) -> float:
    """Distance from ``p`` to a polyline ``(n, 2)`` (or to segments ``(2k, 2)`` when ``pairs``), pixels."""
    pts = np.asarray(pts, dtype=np.float64)
    if len(pts) < 2:
        return float("inf")
    a, b = (pts[0::2], pts[1::2]) if pairs else (pts[:-1], pts[1:])
    ab = b - a
    t = np.clip(((p - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-12), 0.0, 1.0)
    return float(np.min(np.hypot(*(p - (a + t[:, None] * ab)).T)))


def near_line(p: np.ndarray, pts: np.ndarray, width: float, scale: float, pairs: bool = False) -> bool:
    """True where a :class:`ThickLines` line ``width`` px (× ``scale``, square caps) may cover ``p``."""
    return segment_distance(p, pts, pairs) <= 0.71 * max(width * scale, 1.0) + 1.0


def topmost_dot(p: np.ndarray, centres: np.ndarray, size: float, ring_fraction: float = 0.3
                ) -> tuple[int, str, bool]:
    """The last-drawn dot covering ``p`` (``common/dots.frag``: ``r ≤ R`` drawn, ring where
    ``r > R − 0.3 R``): ``(index or −1, "fill" | "ring" | "", edge)``; ``edge`` when some dot's rim or
    ring boundary is within a pixel of ``p``."""
    r = np.hypot(*(np.asarray(centres, dtype=np.float64) - p).T)
    big = 0.5 * size
    inner = big - ring_fraction * big
    edge = bool(np.any(np.abs(r - big) < 1.0) | np.any(np.abs(r - inner) < 1.0))
    hit = np.nonzero(r <= big)[0]
    if len(hit) == 0:
        return -1, "", edge
    i = int(hit[-1])
    return i, ("ring" if r[i] > inner else "fill"), edge


def dot_size(values: Any, n: int) -> float:
    """The panels' dot diameter before the view scale (``PanelDrawing._dot``)."""
    return float(values.dot_size * (1.0 if n <= 256 else (256 / n) ** 0.35))


def sample_xi(values: Any, n: int, seed: int) -> np.ndarray:
    """The CPU's copy of a sample set ξ (Halton from ``reference.halton``, the GPU's is the same)."""
    return halton(n) if values.pattern == "halton" else sample_set(values.pattern, n, seed)


def _result(pixel, steps, value, edge=False, note="", overlays=()) -> Explanation:
    return Explanation(tuple(pixel), tuple(steps), None if value is None else np.asarray(value, dtype=np.float64),
                       edge=edge, note=note, overlays=tuple(overlays))


def explain_pixel(values: Any, pixel: tuple[int, int], size: tuple[int, int]) -> Explanation:
    """The computation behind ``pixel`` (x, y from the top-left) of a view of ``size`` (w, h)."""
    w, h = size
    p = gl_point(pixel, h)
    for name, inner, label_scale in geo.panels(values.panel, (0, 0, w, h)):
        if geo.locate(inner, pixel, h) is not None:
            px, scale = geo.label_px(label_scale), max(h, 1) / 540
            if name == "metropolis":
                from demos.sampling.explain_mh import explain_metropolis

                return explain_metropolis(values, pixel, p, inner, px, scale)
            fn = {"points": _points, "disk": _disk, "hemisphere": _hemisphere, "convergence": _convergence}[name]
            return fn(values, pixel, p, inner, px, scale)
    step = ExplainStep("between the panels", "", {"pixel (GL)": p})
    return _result(pixel, [step], BACKGROUND, note="the background between the panels")


def _background(pixel, steps, value, edge, what: str) -> Explanation:
    steps.append(ExplainStep("nothing drawn here: " + what, "", {"RGB": value}))
    return _result(pixel, steps, value, edge)


def _points(values, pixel, p, rect, px, scale) -> Explanation:
    """The sample set in the unit square: the ξ under the pixel, the nearest sample, the D* box."""
    sq, lim = geo.points_square(rect, px, scale), geo.SQUARE_LIM
    xi = sample_xi(values, values.n_samples, values.seed)
    uv = (p - sq[:2]) / sq[2] * (lim[1] - lim[0]) + lim[0]
    d, (a, b) = star_discrepancy(xi)
    steps = [ExplainStep("the point of the unit square under the pixel", r"(\xi_1, \xi_2)", {"(ξ1, ξ2)": uv})]
    centres = to_pixels(sq, lim, lim, xi)
    k = int(np.argmin(np.hypot(*(centres - p).T)))
    steps.append(ExplainStep(f"the nearest sample of the {values.pattern} set", r"x_i = (\xi_{i,1}, \xi_{i,2})",
                             {"i": k, "x_i": xi[k], "distance (px)": float(np.hypot(*(centres[k] - p)))}))
    inside = bool(0 <= uv[0] < a and 0 <= uv[1] < b)
    count = int(np.sum((xi[:, 0] < a) & (xi[:, 1] < b)))
    steps.append(ExplainStep("the anchored box that attains the star discrepancy",
                             r"D^*_N = \sup_b \left|\frac{\#\{x_i \in b\}}{N} - \lambda(b)\right|",
                             {"box corner (v1, v2)": (a, b), "D*": d, "#{x_i in b}/N": count / len(xi),
                              "lambda(b)": a * b, "pixel inside the box": inside}))
    i, part, edge = topmost_dot(p, centres, dot_size(values, len(xi)) * scale)
    if not (0 <= (p[0] - sq[0]) < sq[2] and 0 <= (p[1] - sq[1]) < sq[3]) and i < 0:
        return _background(pixel, steps, PANEL, edge, "outside the unit square")
    lines = [to_pixels(sq, lim, lim, np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]))]
    if values.show_box:
        lines.append(to_pixels(sq, lim, lim, np.array([[0, 0], [a, 0], [a, b], [0, b], [0, 0]])))
    on_line = any(near_line(p, ln, 3.0, scale) for ln in lines)
    if values.pattern in ("stratified", "regular"):
        m = int(np.sqrt(len(xi))) or 1
        t = to_pixels(sq, lim, lim, np.stack([np.arange(1, m) / m] * 2, 1))
        on_line |= bool(m <= 32 and len(t) and (np.min(np.abs(t[:, 0] - p[0])) < 1.5
                                                 or np.min(np.abs(t[:, 1] - p[1])) < 1.5))
    if i >= 0:
        colour = DOT_FILL if part == "fill" else OUTLINE_DOT
        steps.append(ExplainStep(f"sample {i} is drawn here ({part})", "", {"x_i": xi[i], "RGB": colour}))
        return _result(pixel, steps, colour, edge)
    if values.show_box and on_line and near_line(p, lines[-1], 3.0, scale):
        steps.append(ExplainStep("the D* box's outline", "", {"RGB": BOX[:3]}))
    return _background(pixel, steps, PANEL, edge or on_line, "no sample covers the pixel")


def _disk(values, pixel, p, rect, px, scale) -> Explanation:
    """Disk warps: a warped sample (top) or a bin of the density histogram (bottom)."""
    lay = geo.disk_squares(rect, px, scale)
    for kind, (tex, u_name, _color) in WARP_TEX.items():
        sq = lay["points_" + kind]
        if _in(sq, p):
            return _disk_points(values, pixel, p, sq, kind, tex, u_name, scale)
        sq = lay["heat_" + kind]
        if _in(sq, p):
            return _disk_heat(values, pixel, p, sq, kind, tex, scale)
    return _background(pixel, [ExplainStep("the disk panel, between its views", "", {})], PANEL, False,
                       "between the views")


def _in(rect, p) -> bool:
    return bool(0 <= p[0] - rect[0] < rect[2] and 0 <= p[1] - rect[1] < rect[3])


def _disk_points(values, pixel, p, sq, kind, tex, u_name, scale) -> Explanation:
    lim = (-geo.DISK_LIM, geo.DISK_LIM)
    q = (p - sq[:2]) / sq[2] * (lim[1] - lim[0]) + lim[0]
    r, theta = float(np.hypot(*q)), float(np.mod(np.arctan2(q[1], q[0]), 2 * np.pi))
    xi1 = r if kind == "disk_naive" else r * r
    steps = [ExplainStep("the point of the disk under the pixel, in polar coordinates",
                         r"(x, y) = (r\cos\theta, r\sin\theta)", {"(x, y)": q, "r": r, "theta": theta}),
             ExplainStep("the ξ this warp sends there (the warp inverted)", tex,
                         {"xi1 = " + u_name: xi1, "xi2 = theta/2pi": theta / (2 * np.pi), "on the disk": r <= 1})]
    xi = sample_xi(values, values.n_samples, values.seed)
    pts = WARPS[kind](xi)[:, :2]
    centres = to_pixels(sq, lim, lim, pts)
    color = np.asarray(WARP_TEX[kind][2][:3])
    i, part, edge = topmost_dot(p, centres, dot_size(values, len(xi)) * 0.8 * scale)
    circle = to_pixels(sq, lim, lim, np.stack([np.cos(np.linspace(0, 2 * np.pi, 129)),
                                               np.sin(np.linspace(0, 2 * np.pi, 129))], 1))
    edge |= near_line(p, circle, 2.0, scale)
    if i >= 0:
        colour = color if part == "fill" else OUTLINE_DOT
        steps.append(ExplainStep(f"warped sample {i} is drawn here ({part})", tex,
                                 {"xi_i": xi[i], "warped (x, y)": pts[i], "RGB": colour}))
        return _result(pixel, steps, colour, edge)
    return _background(pixel, steps, PANEL, edge, "no warped sample covers the pixel")


def _disk_heat(values, pixel, p, sq, kind, tex, scale) -> Explanation:
    bins = int(values.bins)
    uv = (p - sq[:2]) / sq[2]
    col, row = np.clip(np.floor(uv * bins).astype(int), 0, bins - 1)
    hxi = sample_xi(values, values.hist_samples, values.seed + 1)
    warped = WARPS[kind](hxi)
    counts = density_histogram(warped, bins)
    count = float(counts[bins - 1 - row, col])
    expected = values.hist_samples * (2.0 / bins) ** 2 / np.pi
    ratio = count / expected
    colour = inferno(np.array([np.clip(ratio / MAX_RATIO, 0.0, 1.0)]))[0]
    q = uv * 2 - 1
    outside = bool(q @ q > 1.0)
    if outside:
        colour = 0.65 * np.array([0.07, 0.07, 0.09]) + 0.35 * colour
    steps = [ExplainStep("the histogram bin under the pixel (k × k bins over [−1, 1]²)",
                         r"(i, j) = \lfloor (x + 1)/2 \cdot k \rfloor", {"k": bins, "bin (column, row)": (col, row),
                                                                         "(x, y)": q}),
             ExplainStep(f"samples the warp sends into the bin ({values.hist_samples} ξ, seed {values.seed + 1})",
                         tex, {"count": count}),
             ExplainStep("density over the uniform disk's: count / (N · bin area / π)",
                         r"\frac{p(x, y)}{1/\pi} \approx \frac{\mathrm{count}}{N\,(2/k)^2/\pi}",
                         {"expected if uniform": expected, "ratio p·π": ratio}),
             ExplainStep("the colour: inferno(ratio / 3)" + (", dimmed outside the disk" if outside else ""), "",
                         {"RGB": colour})]
    f = uv * bins
    edge = bool(np.min(np.abs(f - np.round(f))) < 1e-3)  # the pixel centre on a bin edge (float rounding)
    edge |= bool(ambiguous_bins(warped, bins)[bins - 1 - row, col])
    edge |= abs(float(np.hypot(*q)) - 1.0) * sq[2] / 2 <= 0.71 * max(2.0 * scale, 1.0) + 1.0
    return _result(pixel, steps, colour, edge)


def _hemisphere(values, pixel, p, rect, px, scale) -> Explanation:
    """Hemisphere warps seen from above: the direction under the pixel and the sample drawn there."""
    lay = geo.hemisphere_squares(rect, px, scale)
    lim = (-geo.DISK_LIM, geo.DISK_LIM)
    for kind in ("hemisphere_uniform", "hemisphere_cosine"):
        sq = lay[kind]
        if not _in(sq, p):
            continue
        q = (p - sq[:2]) / sq[2] * (lim[1] - lim[0]) + lim[0]
        s2 = float(q @ q)
        z = float(np.sqrt(max(0.0, 1.0 - s2)))
        xi1 = z if kind == "hemisphere_uniform" else 1.0 - s2
        steps = [ExplainStep("the direction seen from above at the pixel (unit, z ≥ 0)",
                             r"\omega = (x, y, \sqrt{1 - x^2 - y^2})", {"(x, y)": q, "z = cos theta": z,
                                                                       "on the hemisphere": s2 <= 1.0}),
                 ExplainStep("the ξ1 this warp sends there", HEMI_TEX[kind], {"xi1": xi1})]
        xi = sample_xi(values, values.n_samples, values.seed)
        pts = WARPS[kind](xi)
        centres = to_pixels(sq, lim, lim, pts[:, :2])
        i, part, edge = topmost_dot(p, centres, dot_size(values, len(xi)) * 0.8 * scale)
        t = np.linspace(0, 2 * np.pi, 129)
        unit = np.stack([np.cos(t), np.sin(t)], 1)
        edge |= near_line(p, to_pixels(sq, lim, lim, unit), 2.5, scale)
        edge |= any(near_line(p, to_pixels(sq, lim, lim, unit * np.sin(np.radians(a))), 1.0, scale) for a in (30, 60))
        if i >= 0:
            colour = height_colors(pts[i:i + 1, 2])[0] if part == "fill" else OUTLINE_DOT
            steps.append(ExplainStep(f"sample {i} is drawn here ({part}), coloured by its height",
                                     r"c = (1 - z)\,c_{\mathrm{horizon}} + z\,c_{\mathrm{pole}}",
                                     {"xi_i": xi[i], "omega_i": pts[i], "RGB": colour}))
            return _result(pixel, steps, colour, edge)
        return _background(pixel, steps, PANEL, edge, "no sample covers the pixel")
    return _background(pixel, [ExplainStep("the hemisphere panel, between its views", "", {})], PANEL, False,
                       "between the views")


def _convergence(values, pixel, p, rect, px, scale) -> Explanation:
    """The RMS-error plot: the N under the pixel and both estimators' errors there (a plot: no colour)."""
    from demos.sampling.reference import convergence, integrand

    plot = geo.convergence_plot(rect, px)
    mc = convergence(values.integrand, values.power, values.seed, values.trials)
    n = mc["n"]
    u = (p[0] - plot[0]) / plot[2]
    lx = -0.3 + u * (np.log2(n[-1]) + 0.6)
    k = int(np.clip(np.round(lx), 0, len(n) - 1))
    _, exact = integrand(values.integrand, values.power)
    steps = [ExplainStep("the estimator at the N under the pixel",
                         r"F_N = \frac{1}{N}\sum_{i=1}^N \frac{f(X_i)}{p(X_i)}",
                         {"N": int(n[k]), "exact integral": exact}),
             ExplainStep(f"RMS error over {values.trials} seeded runs",
                         r"\sqrt{\tfrac{1}{T}\sum_t (F_N^{(t)} - F)^2}",
                         {"uniform p = 1/(2pi)": float(mc["uniform"][k]), "cosine p = cos(theta)/pi":
                          float(mc["cosine"][k])})]
    return _result(pixel, steps, None, note="a plot of the RMS error: compare the numbers, not the colour")
