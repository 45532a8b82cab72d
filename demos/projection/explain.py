"""Explain a pixel of the projection demo: the point under it through local → world → view → clip →
NDC → window, then the colour it is lit with.

Which sub-view the pixel is in comes from the layout ``render`` uses (:func:`~demos.projection.
picture.view_layout`, :func:`~demos.projection.picture.inset_rect`,
:func:`~demos.projection.picture.plot_rect`). The point under a pixel is the face's corners
weighted by the perspective-correct barycentrics the shared rasteriser (:mod:`viewer.raster`)
finds at the pixel's centre, so taking it through the pipeline lands on that centre again. In
the inset the camera is the studied one (``P B_v M``); in the world view, the orbit camera.
The depth plot explains ``z_w(d)`` at the pixel's column. Pixels on a face's boundary, under a
1-px line or a dot's rim are marked as edges, as the checks leave them out.
"""

from __future__ import annotations

import numpy as np

from demos.projection.picture import (
    CURVE_COLOR,
    FILL,
    INSET_BG,
    KEY,
    boundary,
    curve_coverage,
    inset_picture,
    inset_rect,
    plot_limits,
    plot_rect,
    scene_mesh,
    view_layout,
    window_depth,
)
from demos.projection.reference import pipeline, study_lrbt, study_matrices
from demos.projection.world import WORLD_BG, world_picture
from viewer.explain import ExplainStep, Explanation
from viewer.params import Values

TOLERANCE = 2.5 / 255  # the inset and world checks' interior tolerance
Rect = tuple[int, int, int, int]


def _inside(rect: Rect, gx: float, gy: float) -> bool:
    return rect[0] <= gx < rect[0] + rect[2] and rect[1] <= gy < rect[1] + rect[3]


def _face_normal(tri: int, model: np.ndarray) -> np.ndarray:
    """``n = mat3(M) n_local`` of scene triangle ``tri``, normalised."""
    _, nrm, _ = scene_mesh()
    n = model[:3, :3] @ nrm[3 * tri]
    return n / np.linalg.norm(n)


def _pipeline_steps(p: np.ndarray, model: np.ndarray, view: np.ndarray, proj: np.ndarray,
                    size: tuple[int, int], camera: str) -> list[ExplainStep]:
    """The lecture's stages of the local point ``p`` through ``P B_v M`` and a viewport of ``size``."""
    st = pipeline(p[None, :], model, view, proj, size)
    return [
        ExplainStep("local (model) coordinates of the point under the pixel",
                    r"p = \sum_i \lambda'_i P_i", {"p": st["local"][0]}),
        ExplainStep("world coordinates: the model matrix", r"p_{world} = M\,p,\quad M = T\,R_y",
                    {"p_world": st["world"][0]}),
        ExplainStep(f"eye (view) coordinates: {camera}'s view matrix",
                    r"p_{eye} = B_v\,p_{world},\quad B_v = R^T T^{-1}", {"p_eye": st["eye"][0]}),
        ExplainStep(f"clip coordinates: {camera}'s projection matrix", r"p_{clip} = P\,p_{eye}",
                    {"p_clip": st["clip"][0], "P": proj}),
        ExplainStep("normalised device coordinates: the perspective divide",
                    r"p_{ndc} = p_{clip}.xyz / p_{clip}.w", {"p_ndc": st["ndc"][0]}),
        ExplainStep("window coordinates: the viewport",
                    r"x_w = (x_{ndc} + 1)\,\tfrac{w}{2},\; y_w = (y_{ndc} + 1)\,\tfrac{h}{2},\; "
                    r"z_w = \tfrac{z_{ndc} + 1}{2}",
                    {"(x_w, y_w, z_w)": st["window"][0], "viewport (w, h)": size}),
    ]


def _lighting_step(n: np.ndarray, color: np.ndarray, value: np.ndarray) -> ExplainStep:
    key, fill = max(float(n @ KEY), 0.0), max(float(n @ FILL), 0.0)
    return ExplainStep("the face's colour under the scene's two fixed lights",
                       r"c = c_{face}\,(0.25 + 0.65\,\max(N \cdot K, 0) + 0.2\,\max(N \cdot F, 0))",
                       {"N": n, "N·K": key, "N·F": fill, "c_face": color, "c": value})


def _scene_pixel(r, row: int, col: int, model, view, proj, size, camera: str) -> list[ExplainStep]:
    tri = int(r.tri_id[row, col])
    p = r.attrs["local"][row, col]
    steps = [ExplainStep("the face under the pixel (edge functions, depth test LESS)", "",
                         {"triangle": tri, "cube face": tri // 2, "barycentrics λ'": r.bary[row, col]})]
    return steps + _pipeline_steps(p, model, view, proj, size, camera)


def explain_pixel(values: Values, pixel: tuple[int, int], size: tuple[int, int], camera) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    w, h = size
    gx, gy = pixel[0] + 0.5, (h - 1 - pixel[1]) + 0.5  # the pixel's centre, GL's y up
    world, _side, inset_area, plot_area = view_layout((0, 0, w, h), values.show_depth_plot)
    inset = inset_rect(values, inset_area)
    plot = plot_rect(plot_area, h)
    m = study_matrices(values)
    px = tuple(int(v) for v in pixel)
    if _inside(inset, gx, gy):
        return _explain_inset(values, px, inset, gx, gy, m)
    if _inside(world, gx, gy):
        return _explain_world(values, px, world, gx, gy, m, camera, h)
    if values.show_depth_plot and _inside(plot, gx, gy):
        return _explain_plot(values, px, plot, gx, h)
    return Explanation(px, (ExplainStep("outside the three sub-views", "", {"sub-view": "margin"}),), None,
                       note="the margin around the inset and the plot")


def _explain_inset(values, px, inset: Rect, gx, gy, m) -> Explanation:
    iw, ih = inset[2], inset[3]
    col, row = int(gx - inset[0]), ih - 1 - int(gy - inset[1])
    pic = inset_picture(values, (iw, ih))
    l, r, b, t = study_lrbt(values)
    steps = [ExplainStep("the pixel is in the inset: what the studied camera sees", "",
                         {"inset pixel (x, y)": (col, ih - 1 - row), "l, r, b, t": (l, r, b, t),
                          "n, f": (values.near, values.far)})]
    edge = bool(pic.edge[row, col] or pic.ignore[row, col])
    value = pic.image[row, col]
    if pic.marker is not None and np.hypot(gx - inset[0] - pic.marker[0], gy - inset[1] - pic.marker[1]) <= 5.5:
        steps += _pipeline_steps(np.asarray(values.point, float), m["model"], m["view"], m["projection"],
                                 (iw, ih), "the studied camera")
        steps.append(ExplainStep("the followed point's marker (11 px, drawn over the scene)", "", {"RGB": value}))
        return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)
    if not pic.raster.covered[row, col]:
        steps.append(ExplainStep("no face covers the pixel's centre: the inset's background", "",
                                 {"RGB": np.asarray(INSET_BG)}))
        return Explanation(px, tuple(steps), np.asarray(INSET_BG, float), tolerance=TOLERANCE, edge=edge,
                           note="the grid is scenery (1-px lines)" if pic.ignore[row, col] else "")
    steps += _scene_pixel(pic.raster, row, col, m["model"], m["view"], m["projection"], (iw, ih),
                          "the studied camera")
    tri = int(pic.raster.tri_id[row, col])
    _, _, colors = scene_mesh()
    steps.append(_lighting_step(_face_normal(tri, m["model"]), colors[3 * tri], value))
    return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)


def _explain_world(values, px, world: Rect, gx, gy, m, camera, frame_h: int) -> Explanation:
    ww, wh = world[2], world[3]
    col, row = int(gx - world[0]), wh - 1 - int(gy - world[1])
    pic = world_picture(values, camera, (ww, wh), frame_h)
    value = pic.image[row, col]
    edge = bool(pic.edge[row, col] or pic.ignore[row, col])
    steps = [ExplainStep("the pixel is in the world view: the orbit camera looks at the scene and the "
                         "studied camera's frustum", "", {"world-view pixel (x, y)": (col, wh - 1 - row)})]
    tri = int(pic.raster.tri_id[row, col])
    if tri < 0:
        steps.append(ExplainStep("nothing covers the pixel's centre: the world view's background", "",
                                 {"RGB": np.asarray(WORLD_BG)}))
        return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)
    if tri >= pic.n_scene:
        steps.append(ExplainStep("an edge of the studied camera's frustum: NDC cube corners taken back to "
                                 "world space", r"p_{world} = (P\,B_v)^{-1} p_{ndc}", {"RGB": value}))
        return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)
    proj = camera.projection(ww / max(wh, 1))
    steps += _scene_pixel(pic.raster, row, col, m["model"], camera.view(), proj, (ww, wh), "the orbit camera")
    _, _, colors = scene_mesh()
    steps.append(_lighting_step(_face_normal(tri, m["model"]), colors[3 * tri], value))
    return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)


def _explain_plot(values, px, plot: Rect, gx, frame_h: int) -> Explanation:
    pw, ph = plot[2], plot[3]
    (x0, x1), (y0, y1) = plot_limits(values)
    d = x0 + (gx - plot[0]) / pw * (x1 - x0)
    n, f = values.near, values.far
    proj = study_matrices(values)["projection"]
    c = proj @ np.array([0.0, 0.0, -d, 1.0])
    zw = float(window_depth(values, np.array(d)))
    steps = [
        ExplainStep("the pixel is in the depth-precision plot: its column is the eye distance d", "",
                    {"d": d, "n": n, "f": f}),
        ExplainStep("the point (0, 0, -d) through the projection", r"p_{clip} = P\,(0, 0, -d, 1)^T",
                    {"p_clip": c}),
        ExplainStep("its NDC and window depth (what the depth buffer stores)",
                    r"z_{ndc} = \frac{f+n}{f-n} - \frac{2fn}{(f-n)\,d},\quad z_w = \frac{z_{ndc} + 1}{2}"
                    if values.mode == "perspective" else
                    r"z_{ndc} = \frac{2d - (f+n)}{f-n},\quad z_w = \frac{z_{ndc} + 1}{2}",
                    {"z_ndc": c[2] / c[3], "z_w": zw,
                     "curve at y (px from the plot's bottom)": (zw - y0) / (y1 - y0) * ph}),
    ]
    if not n <= d <= f:
        return Explanation(px, tuple(steps), None, note="outside [n, f]: the curve is drawn from n to f")
    cov = curve_coverage(values, (pw, ph), 2.0 * frame_h / 540)
    row, col = px[1] - (frame_h - plot[1] - ph), int(gx - plot[0])
    if not cov[row, col]:
        return Explanation(px, tuple(steps), None, note="the plot's background: compare the curve's height")
    steps.append(ExplainStep("the curve (a thick line strip) covers this pixel", "", {"RGB": np.asarray(CURVE_COLOR)}))
    return Explanation(px, tuple(steps), np.asarray(CURVE_COLOR, float), tolerance=TOLERANCE,
                       edge=bool(boundary(cov.astype(int))[row, col]))
