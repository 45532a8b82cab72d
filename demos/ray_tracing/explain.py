"""Explain a pixel of the ray tracer: the primary ray through it, the grid cells walked and the triangle
tests made, the nearest hit (t, b1, b2 of the chosen ray–triangle test), and — in the shaded view —
at each hit the shadow ray and what blocked it, Phong's three terms and the mirror's bounce.

Worked with the CPU references (:func:`demos.ray_tracing.reference.trace_rays`, float64, the same
test as the shader; :mod:`demos.ray_tracing.views` for the other views). The view is traced at
``render_scale`` of its pixels and upscaled bilinearly (:class:`viewer.draw.ScaledPass`), so a pixel
blends up to four traced rays: the explanation traces those four (each stored in 8 bits, as the
pass's texture), blends them with the same weights, and walks through the one nearest the pixel
centre. Pixels where a ray passes within ``EDGE_EPS`` of a triangle edge, or under the probe's drawn
rays, are marked as edges (the checks set them aside too).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.ray_tracing.checks import material_of
from demos.ray_tracing.grid import build_grid, grid_nearest_hit
from demos.ray_tracing.reference import EDGE_EPS, OFFSET, T_MIN, background, pixel_ray, ray_path, trace_rays
from demos.ray_tracing.scene import build_scene
from demos.ray_tracing.views import facing_normals, view_colors
from viewer.explain import ExplainStep, Explanation
from viewer.rays import nearest_hit, reflect

TOLERANCE = 2.5 / 255  # the shaded checks' 2/255, and the bilinear upscale's 8-bit weights


def _object(scene: Any, tri: int) -> str:
    first = [r[0] for r in scene.object_ranges]
    return scene.names[int(np.searchsorted(first, tri, side="right") - 1)]


def _taps(values, pixel: tuple[int, int], size: tuple[int, int]) -> tuple[tuple[int, int], list, list]:
    """The traced view's size and the (column, row from the top) pixels with the bilinear weights the
    upscale gives ``pixel``: one pixel with weight 1 at full resolution."""
    w, h = size
    s = min(float(values.render_scale), 1.0)
    low = (max(1, round(w * s)), max(1, round(h * s)))
    if not (s < 1.0 and low != (w, h)):
        return size, [tuple(pixel)], [1.0]
    lw, lh = low
    u = (pixel[0] + 0.5) / w * lw - 0.5
    v = (h - pixel[1] - 0.5) / h * lh - 0.5  # GL rows from the bottom
    i0, j0 = int(np.floor(u)), int(np.floor(v))
    fu, fv = u - i0, v - j0
    taps, weights = [], []
    for dj, wv in ((0, 1 - fv), (1, fv)):
        for di, wu in ((0, 1 - fu), (1, fu)):
            i, j = min(max(i0 + di, 0), lw - 1), min(max(j0 + dj, 0), lh - 1)
            taps.append((i, lh - 1 - j))
            weights.append(wu * wv)
    return low, taps, weights


def _under_probe(values, view: np.ndarray, proj: np.ndarray, size: tuple[int, int], pixel: tuple[int, int],
                 scene: Any) -> bool:
    """Whether the probe's drawn rays (3 px lines at 540 px high) or their dots may cover ``pixel``."""
    if not values.show_rays:
        return False
    w, h = size
    probe = (min(int(values.probe[0] * w), w - 1), min(int(values.probe[1] * h), h - 1))
    o, d = pixel_ray(view, proj, size, probe)
    path = ray_path(scene, o, d, values.light_position, int(values.bounces), bool(values.shadows),
                    method=values.intersection)
    k = h / 540
    t = np.linspace(0.0, 1.0, 300)[:, None]
    pts = [np.asarray(a) + t * (np.asarray(b) - np.asarray(a)) for _, a, b in path]
    dots = [b for kind, _, b in path if kind in ("primary", "reflected")] + [values.light_position]
    pts = np.vstack([*pts, np.asarray(dots, dtype=np.float64)])
    radius = np.concatenate([np.full(len(pts) - len(dots), 1.5 * k), np.full(len(dots) - 1, 5.0 * k), [8.0 * k]])
    c = np.hstack([pts, np.ones((len(pts), 1))]) @ (proj @ view).T
    front = c[:, 3] > 1e-9
    x = (c[front, 0] / c[front, 3] + 1) / 2 * w
    y = (1 - c[front, 1] / c[front, 3]) / 2 * h
    return bool(np.any(np.hypot(x - pixel[0] - 0.5, y - pixel[1] - 0.5) <= radius[front] + 1.5))


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int], camera: Any) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    scene = build_scene()
    w, h = size
    view, proj = camera.view(), camera.projection(w / max(h, 1))
    low, taps, weights = _taps(values, pixel, size)
    rays = [pixel_ray(view, proj, low, p) for p in taps]
    o = np.array([r[0] for r in rays])
    d = np.array([r[1] for r in rays])
    method = values.intersection
    steps: list[ExplainStep] = []
    main = int(np.argmax(weights))
    if len(taps) > 1:
        steps.append(ExplainStep(f"traced at {low[0]}×{low[1]} (render_scale) and upscaled bilinearly: this pixel "
                                 "blends four traced rays", r"c = \sum_k w_k\, c_k",
                                 {"traced pixels (column, row)": np.array(taps), "weights w_k": np.array(weights),
                                  "explained below": f"the ray of {taps[main]}"}))
    show = values.show
    prim = nearest_hit(o, d, scene.corners, 0.0, margins=True, groups=scene.object_ranges, method=method)
    fragile = bool(np.any(prim.margin < EDGE_EPS))
    if show == "shaded":
        colors, frag = trace_rays(scene, o, d, values.light_position, int(values.bounces), bool(values.shadows),
                                  material_of(values), method)
        fragile = fragile or bool(frag.any())
    elif show == "edge_rays":
        colors = None
    else:
        tests = None
        if show == "triangle_tests":
            tests = (grid_nearest_hit(build_grid(scene.corners, int(values.grid_res)), scene.corners, o, d, 0.0,
                                      method=method)[2] if values.use_grid else np.full(len(o), scene.count))
        colors = view_colors(show, scene, d, np.where(prim.hit, prim.t, -1.0), prim.triangle, o[0], tests)
    steps += _primary_steps(values, scene, o[main], d[main], method)
    value = None
    if colors is not None:
        stored = np.round(np.clip(colors, 0.0, 1.0) * 255.0) / 255.0 if len(taps) > 1 else colors
        value = np.asarray(weights) @ stored
        if show == "shaded" and prim.hit[main]:
            steps += _shading_steps(values, scene, o[main], d[main], method)
        elif show != "shaded":
            steps.append(ExplainStep(f"the '{show}' view's colour of this ray", "", {"RGB": colors[main]}))
        steps.append(ExplainStep("the pixel's colour", "", {"RGB": value}))
    edge = fragile or _under_probe(values, view, proj, size, pixel, scene)
    return Explanation(tuple(pixel), tuple(steps), value, tolerance=TOLERANCE, edge=edge,
                       note="" if value is not None else "the edge view aims the GPU's own hits at shared edges: "
                       "compare the numbers",
                       overlays=(("point", (pixel[0] + 0.5, pixel[1] + 0.5)),))


def _primary_steps(values, scene: Any, o: np.ndarray, d: np.ndarray, method: str) -> list[ExplainStep]:
    steps = [ExplainStep("the primary ray through the pixel centre",
                         r"r(t) = o + t\,d,\quad d \propto (P V)^{-1}(x_{ndc}, y_{ndc}, -1, 1) - o", {"o": o, "d": d})]
    if values.use_grid:
        grid = build_grid(scene.corners, int(values.grid_res))
        _, _, tests, cells = grid_nearest_hit(grid, scene.corners, o[None], d[None], 0.0, method=method)
        steps.append(ExplainStep("the uniform grid, walked by 3D-DDA: only the triangles of the cells it crosses",
                                 r"t_{max,a} \mathrel{+}= \Delta t_a = \mathrm{cell}_a / |d_a|",
                                 {"grid cells": "×".join(str(int(r)) for r in grid.res), "cells walked": int(cells[0]),
                                  "triangle tests": int(tests[0]), "of (linear search)": scene.count}))
    hit = nearest_hit(o[None], d[None], scene.corners, 0.0, groups=scene.object_ranges, method=method)
    if not hit.hit[0]:
        steps.append(ExplainStep("it hits nothing: the background", r"\mathrm{mix}(c_{low}, c_{high}, "
                                 r"\tfrac{1}{2} + \tfrac{1}{2} d_y)", {"RGB": background(d[None])[0]}))
        return steps
    formula = (r"\begin{bmatrix} t \\ b_1 \\ b_2 \end{bmatrix} = \frac{1}{s_1 \cdot e_1}"
               r"\begin{bmatrix} s_2 \cdot e_2 \\ s_1 \cdot s \\ s_2 \cdot d \end{bmatrix}"
               if method == "moller_trumbore" else
               r"t = \frac{U A_z + V B_z + W C_z}{U + V + W},\; b_1 = \frac{V}{\det},\; b_2 = \frac{W}{\det}")
    tri = int(hit.triangle[0])
    steps.append(ExplainStep(f"the nearest hit ({'Möller–Trumbore' if method == 'moller_trumbore' else 'watertight'})",
                             formula, {"t": float(hit.t[0]), "b1": float(hit.b1[0]), "b2": float(hit.b2[0]),
                                       "triangle": tri, "object": _object(scene, tri)}))
    return steps


def _shading_steps(values, scene: Any, o: np.ndarray, d: np.ndarray, method: str) -> list[ExplainStep]:
    """Each hit along the ray: the shadow ray, Phong's terms and (at a mirror) the reflected ray."""
    mat = material_of(values)
    light = np.asarray(values.light_position, dtype=np.float64)
    steps: list[ExplainStep] = []
    weight = 1.0
    for depth in range(int(values.bounces) + 1):
        hit = nearest_hit(o[None], d[None], scene.corners, 0.0 if depth == 0 else T_MIN,
                          groups=scene.object_ranges, method=method)
        if not hit.hit[0]:
            steps.append(ExplainStep(f"bounce {depth}: the reflected ray hits nothing — the background",
                                     "", {"RGB": background(d[None])[0], "weight": weight}))
            break
        tri = int(hit.triangle[0])
        n = facing_normals(scene, np.array([tri]), d[None])[0]
        p = o + hit.t[0] * d + OFFSET * n
        to_light = light - p
        dist = float(np.linalg.norm(to_light))
        l_vec = to_light / dist
        shadow: dict[str, Any] = {"from p + eps N": p, "L": l_vec}
        visible = 1.0
        if values.shadows:
            sh = nearest_hit(p[None], l_vec[None], scene.corners, T_MIN, dist, groups=scene.object_ranges,
                             method=method)
            visible = 0.0 if sh.hit[0] else 1.0
            shadow |= ({"blocked by": _object(scene, int(sh.triangle[0])), "at t": float(sh.t[0])} if sh.hit[0]
                       else {"reaches the light": f"at t = {dist:.4g}"})
            where = "at the hit" if depth == 0 else f"bounce {depth}"
            steps.append(ExplainStep(f"{where}: the shadow ray towards the light",
                                     r"r(t) = p + t\,L,\; 0 < t < |l - p|", shadow | {"V": visible}))
        c = scene.colors[tri]
        ndl = float(n @ l_vec)
        r_vec = 2.0 * ndl * n - l_vec
        spec = mat.specular * max(float(r_vec @ -d), 0.0) ** mat.shininess if ndl > 0 else 0.0
        local = mat.ambient * c + visible * (c * max(ndl, 0.0) + spec)
        steps.append(ExplainStep(f"Phong at {_object(scene, tri)} (facing normal N, R = 2(N·L)N - L, E = -d)",
                                 r"I = k_a c + V\,\big(c \max(N\cdot L, 0) + k_s \max(R\cdot E, 0)^n\big)",
                                 {"N": n, "ambient k_a c": mat.ambient * c, "diffuse c (N·L)": c * max(ndl, 0.0),
                                  "specular k_s (R·E)^n": spec, "I": local}))
        if not (scene.mirror[tri] and depth < int(values.bounces)):
            break
        steps.append(ExplainStep("a mirror: the ray reflects, and the mirror shows (1 - rho) I + rho I_reflected",
                                 r"r = d - 2\,(d\cdot N)\,N", {"rho": mat.reflectance, "weight of I": weight *
                                                               (1 - mat.reflectance)}))
        weight *= mat.reflectance
        d = reflect(d[None], n[None])[0]
        o = p
    return steps
