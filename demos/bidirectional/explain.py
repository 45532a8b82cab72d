"""Explain a pixel of the bidirectional demo: which sub-view and strategy it shows, the camera ray through
it and its first vertex (deterministic: the lecture's ray generation and Möller–Trumbore), then the Monte
Carlo estimate the CPU reference makes of the traced pixels under it, and how the display turns it into
a colour.

The estimate is **statistical**: the GPU's pixel is the mean of ``spp`` samples of its own random stream,
the CPU's the mean of ``CPU_SPP`` of another, so they agree only up to noise; ``tolerance`` is
``Z`` standard errors of their difference (from the CPU samples' variance, carried through the bilinear
upscaling and the exposure, then the interval mapped through the sRGB curve) plus 2/255 of rounding — the
checks' Welch test in one pixel.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.bidirectional.reference import camera_rays, pixel_estimates, s_max_of
from demos.bidirectional.views import layout, slots
from viewer.explain import ExplainStep, Explanation
from viewer.light_transport import SceneTracer, build_room

CPU_SPP = 48
Z = 5.0
NAMES = {"cornell": ("floor", "ceiling", "back wall", "green wall", "red wall", "light", "short block",
                     "tall block")}


def _surface(scene: str, tri: int) -> str:
    if scene == "furnace":
        return f"the furnace's sphere (triangle {tri})"
    quads = NAMES["cornell"]
    q = tri // 2
    return quads[q] if q < 6 else (quads[6] if tri < 22 else quads[7])


def _srgb(c: np.ndarray) -> np.ndarray:
    c = np.clip(c, 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def explain_pixel(values: Any, pixel: tuple[int, int], size: tuple[int, int], camera: Any) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size`` seen by ``camera``."""
    w, h = size
    rects = layout(values.view, values.max_length, (0, 0, w, h))
    shown = slots(values.view, values.max_length)
    gx, gy = pixel[0] + 0.5, h - pixel[1] - 0.5  # the fragment's centre, GL's y up
    index = next((i for i, (x, y, rw, rh) in enumerate(rects) if x <= gx < x + rw and y <= gy < y + rh), None)
    if index is None:
        return Explanation(tuple(pixel), (ExplainStep("outside every sub-view", "", {"pixel": pixel}),), None,
                           note="the strategies grid leaves this corner empty")
    rx, ry, rw, rh = rects[index]
    slot = shown[index]
    estimator = slot.estimator or values.estimator
    steps = [ExplainStep("the sub-view and what it estimates", r"L = \sum_{s,t} w_{s,t}\, C_{s,t}",
                         {"sub-view": slot.title or "image", "estimator": estimator,
                          "strategies": "all s ≤ k − 1, t ≥ 2" if estimator == "bdpt" else "s ≤ 1 (NEE + MIS)",
                          "only (s, t)": slot.only if slot.only != (-1, -1) else "every one",
                          "weighted": bool(values.weighted or slot.only == (-1, -1))})]
    tw, th = max(1, round(rw * values.render_scale)), max(1, round(rh * values.render_scale))
    u = (gx - rx) / rw * tw - 0.5
    v = (gy - ry) / rh * th - 0.5
    i0, j0 = int(np.floor(u)), int(np.floor(v))
    fu, fv = u - i0, v - j0
    cols = np.clip([i0, i0 + 1], 0, tw - 1)
    rows = np.clip([j0, j0 + 1], 0, th - 1)
    texels = [(c, r, (fu if a else 1 - fu) * (fv if b else 1 - fv)) for b, r in enumerate(rows)
              for a, c in enumerate(cols)]
    centre = (min(max(int(np.floor((gx - rx) / rw * tw)), 0), tw - 1),
              min(max(int(np.floor((gy - ry) / rh * th)), 0), th - 1))
    params = {"scene": values.scene, "light_drop": values.light_drop, "max_length": values.max_length,
              "heuristic": values.heuristic, "estimator": estimator, "camera": camera.to_json()}
    flat = (th - 1 - centre[1]) * tw + centre[0]
    o, d = camera_rays(camera, (tw, th), np.array([flat]), np.full((1, 2), 0.5))
    steps.append(ExplainStep("the camera ray through the traced pixel's centre",
                             r"q = (P V)^{-1} (x_{ndc}, y_{ndc}, -1, 1)^T,\quad r(t) = o + t\, \frac{q - o}{|q - o|}",
                             {"traced pixel (i, j)": (centre[0], th - 1 - centre[1]), "o": o[0], "d": d[0]}))
    tracer = SceneTracer(build_room(params))
    t, tri = tracer.nearest(o, d)
    if tri[0] >= 0:
        steps.append(ExplainStep("the first vertex z_1 (Möller–Trumbore, nearest t)",
                                 r"[t, b_1, b_2] = \frac{[s_2 \cdot e_2,\; s_1 \cdot s,\; s_2 \cdot d]}{s_1 \cdot e_1}",
                                 {"t (m)": float(t[0]), "z_1": o[0] + t[0] * d[0], "surface": _surface(values.scene,
                                  int(tri[0])), "normal": tracer.normal[tri[0]]}))
    else:
        steps.append(ExplainStep("the camera ray leaves the scene", "", {"t": "∞"}))
    flats = np.array([(th - 1 - r) * tw + c for c, r, _ in texels])
    weights = np.array([wt for _, _, wt in texels])
    only = slot.only if slot.only != (-1, -1) else None
    seed = 7919 * (pixel[0] + 1) + pixel[1]
    mean, var = pixel_estimates(params, (tw, th), flats, CPU_SPP, seed, only, values.weighted or only is None)
    L = weights @ mean
    var_l = (weights ** 2) @ var
    steps.append(ExplainStep("the Monte Carlo estimate (CPU, its own samples) of the traced pixels under it, "
                             "bilinearly upscaled", r"\hat L = \sum_i a_i \frac{1}{N} \sum_{n=1}^{N} L_{i,n}",
                             {"traced pixels (i, j)": [(int(c), int(th - 1 - r)) for c, r, _ in texels],
                              "weights a_i": weights, "N (CPU)": CPU_SPP, "L̂": L,
                              "standard error": np.sqrt(var_l / CPU_SPP),
                              "k ≤": values.max_length, "s_max": s_max_of(params)}))
    e = values.exposure * (values.cell_gain if values.view == "strategies" else 1.0)
    exposed = L * e
    value = _srgb(exposed)
    se = np.sqrt(var_l / CPU_SPP + var_l / max(values.spp, 1)) * e
    # Z standard errors either side, through the (concave, clipped) sRGB curve
    tol = float(np.max(np.maximum(_srgb(exposed + Z * se) - value, value - _srgb(np.maximum(exposed - Z * se, 0.0))))) \
        + 2.0 / 255
    steps.append(ExplainStep("display: exposure, clip to 1, sRGB", r"c = \mathrm{sRGB}(\min(L \cdot e, 1))",
                             {"exposure e": e, "L e": exposed, "c": value}))
    edge = values.view != "image" and (min(gx - rx, rx + rw - gx, gy - ry, ry + rh - gy) < 1.5)
    return Explanation(tuple(pixel), tuple(steps), value, tolerance=tol, edge=bool(edge),
                       overlays=(("point", (float(pixel[0]), float(pixel[1]))),))
