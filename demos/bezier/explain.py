"""Explain a pixel of the bezier view: the pixel in world coordinates, the nearest point of the drawn
curve and its parameter, the lecture's construction there (the de Casteljau pyramid of a Bézier
curve, de Boor's levels of a B-spline, the spline piece or the barycentric polynomial), and the
colour of the thick lines that cover the pixel.

Worked with the CPU references at the mesh's ``t = i/N`` and :mod:`.displayed` (the same quads
``thick_lines.geom`` draws, blended as the GPU does), so the final colour is what the window shows.
Pixels on a quad's side, under a dot or a 1-pixel axis line are edges (the displayed checks ignore
them too); the basis inset, the title band and surface mode are explained by their numbers only.
"""

from __future__ import annotations

import numpy as np

from demos.bezier import displayed as dp
from demos.bezier import reference as cpu
from demos.bezier import reference_spline as splines
from demos.bezier import scene
from viewer.explain import ExplainStep, Explanation
from viewer.params import Values

CASTELJAU = (r"\beta_i^{(0)} = P_i,\quad \beta_i^{(j)} = \beta_i^{(j-1)} (1 - t) + \beta_{i+1}^{(j-1)} t,\quad "
             r"B(t) = \beta_0^{(n)}")
DE_BOOR = (r"d_j^{(r)} = (1 - \alpha_{j,r})\, d_{j-1}^{(r-1)} + \alpha_{j,r}\, d_j^{(r-1)},\quad "
           r"\alpha_{j,r} = \frac{u - t_j}{t_{j+p+1-r} - t_j}")
SPLINE = r"S_j(x) = a_j + b_j h + c_j h^2 + d_j h^3,\quad h = x - x_j"
POLY = r"p(x) = \frac{\sum_j w_j y_j / (x - x_j)}{\sum_j w_j / (x - x_j)}"
BLEND = r"c \leftarrow \alpha C + (1 - \alpha)\, c \quad \text{(each covering quad, 8 bits)}"
QUAD = (r"|(p - m)\cdot \hat d| \le \tfrac{|b - a|}{2} + \tfrac{w}{2},\quad "
        r"|(p - a)\cdot \hat d^{\perp}| \le \tfrac{w}{2}")


def _nearest_on_polyline(q: np.ndarray, pts: np.ndarray, t: np.ndarray) -> tuple[float, float, np.ndarray]:
    """The parameter ``t*`` of the polyline ``pts (k, 2)`` (vertices at ``t``) nearest ``q`` (pixels),
    the distance in pixels, and the nearest point."""
    a, b = pts[:-1], pts[1:]
    d = b - a
    s = np.clip(((q - a) * d).sum(1) / np.maximum((d * d).sum(1), 1e-12), 0.0, 1.0)
    foot = a + s[:, None] * d
    dist = np.hypot(*(foot - q).T)
    k = int(np.argmin(dist))
    return float(t[k] + s[k] * (t[k + 1] - t[k])), float(dist[k]), foot[k]


def _construction(values: Values, item: scene.CurveItem, u: float) -> ExplainStep:
    """The lecture's evaluation of ``item`` at its mesh parameter ``u`` (in [0, 1])."""
    if item.kind == "bezier":
        levels = cpu.de_casteljau_levels(item.control, u)
        vals = {f"level {j}": lv for j, lv in enumerate(levels[:-1])}
        vals["B(t) = beta_0^(n)"] = levels[-1]
        return ExplainStep(f"de Casteljau's pyramid at t = {u:.4g} (degree {len(item.control) - 1})", CASTELJAU, vals)
    if item.kind == "bspline":
        x = float(item.param(u))
        levels, _ = splines.de_boor_levels(item.control, item.knots, item.p, x)
        vals = {f"level {r}": lv for r, lv in enumerate(levels[:-1])}
        vals["C(u) = d^(p)"] = levels[-1]
        return ExplainStep(f"de Boor's levels at u = {x:.4g} (degree p = {item.p})", DE_BOOR, vals)
    x = float(item.param(u))
    if item.kind == "spline":
        nodes = item.extra["x"]
        j = int(np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, len(nodes) - 2))
        a, b, c, d = item.extra["coef"][j]
        h = x - nodes[j]
        return ExplainStep(f"the spline piece j = {j} at x = {x:.4g}", SPLINE,
                           {"x_j": nodes[j], "(a, b, c, d)": np.array([a, b, c, d]), "h": h,
                            "S_j(x)": a + h * (b + h * (c + h * d))})
    y = float(item.ref(np.array([u]))[0, 1])
    return ExplainStep(f"the degree-{len(item.extra['x']) - 1} interpolating polynomial at x = {x:.4g}", POLY,
                       {"weights w_j": item.extra["weights"], "p(x)": y})


def explain_pixel(values: Values, pixel: tuple[int, int], size: tuple[int, int]) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    _w, h = size
    if values.mode == "surface":
        net = scene.effective_net(values)
        return Explanation(tuple(pixel), (ExplainStep(
            "the bicubic surface S(u, v) = sum_i sum_j B_i^3(u) B_j^3(v) k_ij (not explained per pixel)",
            r"S(u, v) = \sum_i \sum_j B_i^3(u)\, B_j^3(v)\, k_{ij}", {"k_00": net[0, 0], "k_33": net[3, 3]}),),
            None, note="surface mode: the normals and positions are checked by capture, not per pixel")
    pic = dp.picture(values, size)
    c = np.array([pixel[0] + 0.5, (h - 1 - pixel[1]) + 0.5])  # GL's window position of the centre
    ex, ey, ew, eh = pic.layout.editor
    if not (ex < c[0] < ex + ew and ey < c[1] < ey + eh):
        where = "the basis-function inset" if pic.layout.inset is not None and c[0] >= ex + ew else "the title band"
        return Explanation(tuple(pixel), (ExplainStep(f"outside the editor: {where}", "",
                                                      {"view size": size}),), None,
                           note="this pixel shows no curve of the editor")
    q = pic.layout.to_world(pixel[0] + 0.5, pixel[1] + 0.5)
    steps = [ExplainStep("the pixel centre in the editor's world coordinates", r"q = (x_0, y_0) + "
                         r"\frac{p - o}{(w, h)} (x_1 - x_0, y_1 - y_0)", {"pixel (x, y)": tuple(pixel), "q": q})]
    t = scene.check_params(values.segments)
    items = scene.curve_items(values)
    overlays: list[tuple[str, object]] = []
    best = None
    for item in items:
        pts = dp.to_window(pic, item.ref(t))
        u, dist, foot = _nearest_on_polyline(c, pts, t)
        if best is None or dist < best[1]:
            best = (item, dist, u, foot)
    if best is not None:
        item, dist, u, foot = best
        steps.append(ExplainStep(f"the nearest point of the drawn {item.role} (mesh of N = {values.segments} "
                                 "segments)", r"t^* = \arg\min_t |q - B(t)|",
                                 {"t*": u, "distance (px)": dist, "half width (px)": 0.5 * item.width *
                                  scene.view_scale(size)}))
        steps.append(_construction(values, item, u))
        overlays.append(("segment", ((pixel[0] + 0.5, pixel[1] + 0.5), (float(foot[0]), h - float(foot[1])))))
        overlays.append(("point", (float(foot[0]), h - float(foot[1]))))
    px, py = np.array([c[0]]), np.array([c[1]])
    covering = []
    for pts, _rgba, width, name in pic.strokes:
        wp = dp.to_window(pic, pts)
        count, _ = dp._quads(wp[:-1], wp[1:], width, px, py)
        if count[0]:
            covering.append(f"{name} ({int(count[0])} quad{'s' if count[0] > 1 else ''})")
    colour, ignore, _ = dp.shade(pic, px, py)
    steps.append(ExplainStep("the thick lines covering the pixel centre (square caps), in draw order", QUAD,
                             {"covered by": ", ".join(covering) if covering else "nothing: the background"}))
    steps.append(ExplainStep("the colour: each covering quad blended over the background", BLEND,
                             {"RGB": colour[0]}))
    edge = bool(ignore[0])
    return Explanation(tuple(pixel), tuple(steps), colour[0], edge=edge, tolerance=1.5 / 255,
                       overlays=tuple(overlays),
                       note="on a line's side, a dot or an axis line: no tolerance" if edge else "")
