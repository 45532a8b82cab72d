"""Explain a pixel of the voronoi view: the pixel's point in the site square, its distances to the
sites, the nearest site (its Voronoi region) and the runner-up, the half-plane of their bisector,
and the cell colour ``cells.frag`` paints there.

Worked with the CPU reference (:mod:`.displayed`, float64), so the final colour is the one the
GPU's cells pass shows. Pixels under an overlay (Delaunay or Voronoi edges, circles, dots) or
within 1.5 px of a cell border are marked as edges, as the displayed-path checks ignore them.
"""

from __future__ import annotations

import numpy as np

from demos.voronoi import displayed as dp
from demos.voronoi.reference import build_state, min_angle, site_set
from demos.voronoi.scene import view_layout
from viewer.explain import ExplainStep, Explanation
from viewer.params import Values

REGION = r"R(S; s_i) = \{\, p : |p - s_i| \le |p - s_j| \;\; \forall j \,\}"
POINT = r"p = \left(\frac{x + \frac{1}{2} - X}{s},\; 1 - \frac{y + \frac{1}{2} - Y}{s}\right)"
BISECTOR = r"\delta = \frac{|p - s_j|^2 - |p - s_i|^2}{2\,|s_i - s_j|}"
SHADE = r"c = c_i \left(1 - k_{shade}\, \mathrm{smoothstep}(0, 0.35, |p - s_i|)\right)"
TINT = r"c' = \alpha\, c_{\min\angle} + (1 - \alpha)\, c"


def _outside(pixel: tuple[int, int], size: tuple[int, int], what: str) -> Explanation:
    return Explanation(tuple(pixel), (ExplainStep(what, "", {"view size": size}),), None,
                       note="this pixel shows no cell of the site square")


def explain_pixel(values: Values, pixel: tuple[int, int], size: tuple[int, int]) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    square, panel = view_layout(size)
    x, y, s, _ = square
    if not (x <= pixel[0] < x + s and y <= pixel[1] < y + s):
        if panel is not None and values.show_plots and panel[0] <= pixel[0] < panel[0] + panel[2] \
                and panel[1] <= pixel[1] < panel[1] + panel[3]:
            return _outside(pixel, size, "the plots: minimum angle against flips, sorted angle vectors")
        return _outside(pixel, size, "outside the site square (margin or title band)")
    st = build_state(site_set(values))
    p = dp.domain_point(pixel, square)
    steps = [ExplainStep("the pixel centre in the site square [0, 1]² (y up)", POINT,
                         {"pixel (x, y)": tuple(pixel), "square (X, Y, s)": (x, y, s), "p": p})]
    sites = st.kept_points
    ov = dp.overlays(values, st, square)
    c = np.array([[pixel[0] + 0.5, pixel[1] + 0.5]])
    edge = bool(dp.covered(ov, c[:, 0], c[:, 1])[0])
    overlays: list[tuple[str, object]] = [("point", (pixel[0] + 0.5, pixel[1] + 0.5))]
    if len(sites):
        d = np.linalg.norm(sites - p, axis=1)
        order = np.argsort(d, kind="stable")
        i, d1, d2 = dp.nearest_two(sites, p)
        i = int(i)
        near = {f"|p - s_{int(j)}|": float(d[j]) for j in order[:4]}
        steps.append(ExplainStep(f"distances to the {len(sites)} distinct sites (the nearest four)",
                                 r"|p - s_j| = \sqrt{(p_x - s_{j,x})^2 + (p_y - s_{j,y})^2}", near))
        values_i: dict[str, object] = {"nearest site i": i, "s_i": sites[i], "|p - s_i|": float(np.sqrt(d1))}
        overlays += [("point", tuple(dp.to_pixels(sites[i], square))),
                     ("segment", (tuple(c[0]), tuple(dp.to_pixels(sites[i], square))))]
        if len(sites) > 1:
            j = int(order[1]) if int(order[0]) == i else int(order[0])
            delta = (d[j] ** 2 - d[i] ** 2) / (2.0 * np.linalg.norm(sites[i] - sites[j]))
            values_i |= {"runner-up j": j, "s_j": sites[j], "|p - s_j|": float(d[j])}
            steps.append(ExplainStep("the Voronoi region of the nearest site (ties: the lowest index)", REGION,
                                     values_i))
            steps.append(ExplainStep("the half-plane of the bisector of s_i s_j: distance of p from it",
                                     BISECTOR, {"delta (site units)": float(delta),
                                                "delta (pixels)": float(delta * s),
                                                "gap |p - s_j| - |p - s_i|": float(np.sqrt(d2) - np.sqrt(d1))}))
            overlays.append(("segment", (tuple(c[0]), tuple(dp.to_pixels(sites[j], square)))))
            edge |= bool((np.sqrt(d2) - np.sqrt(d1)) * s < dp.AA_PX)
        else:
            steps.append(ExplainStep("the Voronoi region of the only site: the whole plane", REGION, values_i))
        cells = values.show in ("both", "voronoi") and values.show_cells
        colour = dp.cell_colour(st, values, np.array(i), np.array(d1))
        if cells:
            steps.append(ExplainStep("the cell colour (neighbouring cells differ), darkened away from the site",
                                     SHADE, {"c_i (8-bit texel)": dp.stored_colours(st)[i],
                                             "k_shade": dp.SHADE, "c": colour}))
        else:
            steps.append(ExplainStep("cells not coloured: the square's dark ground", "", {"c": colour}))
    else:
        colour = dp.cell_colour(st, values, np.zeros((), int), np.zeros(()))
        steps.append(ExplainStep("no sites: no Voronoi region", "", {"c": colour}))
    if ov.tint is not None and bool(dp.in_triangle(ov.tint, c[:, 0], c[:, 1])[0]):
        colour = dp.tinted(ov, colour, np.array(True))
        steps.append(ExplainStep("inside the triangle with the smallest angle (tinted)", TINT,
                                 {"alpha": ov.tint_alpha, "min angle (deg)": float(min_angle(
                                     st.points, st.tri.after(dp.current_step(values, st)))), "c'": colour}))
    return Explanation(tuple(pixel), tuple(steps), np.asarray(colour, float), edge=edge,
                       tolerance=1.5 / 255, overlays=tuple(overlays),
                       note="an overlay (edge, circle or dot) or a cell border covers this pixel" if edge else "")
