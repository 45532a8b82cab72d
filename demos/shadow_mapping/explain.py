"""Explain a pixel of the shadow-mapping view: the camera ray's point, that point in the light's space,
the depth the map stores there, the slope-scaled bias and the comparison of every PCF tap, the exact
answer by a shadow ray, and Lambert's colour — or, in the inset, the map's texel and its grey.

Worked with the CPU references (:mod:`demos.shadow_mapping.reference` and the CPU picture of
:mod:`demos.shadow_mapping.frame`, the same one the displayed-path checks use): the point is the
nearest hit of the ray through the pixel centre (as the rasteriser samples the pixel centre), the map
is the CPU's own pass 1. Pixels on silhouettes and creases, under the frustum's lines, or where a
texel boundary, a depth comparison or a checker line is within float32 reach are marked as edges.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.shadow_mapping import frame as fr
from demos.shadow_mapping.light import light_of
from demos.shadow_mapping.reference import (
    CHECKER_CELL,
    ground_checker,
    light_direction,
    light_space,
    linear_depth,
    ray_depth,
    ray_triangle_intersect,
    slope_scaled_bias,
    spot_cone,
    texel_secant,
    texel_size,
)
from demos.shadow_mapping.scene import OBJECT_NAMES, build_scene
from viewer.explain import ExplainStep, Explanation
from viewer.rays import nearest_hit

TOLERANCE = 2.5 / 255  # the frame_* checks' tolerance
Rect = tuple[int, int, int, int]


def _inside(rect: Rect, gx: float, gy: float) -> bool:
    return rect[0] <= gx < rect[0] + rect[2] and rect[1] <= gy < rect[1] + rect[3]


def _camera_rays(camera: Any, size: tuple[int, int], pixel: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The eye and unit directions through the pixel's centre and its four corners, ``(5, 3)``."""
    w, h = size
    view, proj = camera.view(), camera.projection(w / max(h, 1))
    inv = np.linalg.inv(proj @ view)
    offs = np.array([[0.5, 0.5], [0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    x = 2.0 * (pixel[0] + offs[:, 0]) / w - 1.0
    y = 1.0 - 2.0 * (pixel[1] + offs[:, 1]) / h
    q = np.stack([x, y, -np.ones(5), np.ones(5)], axis=1) @ inv.T
    eye = np.linalg.inv(view)[:3, 3]
    d = q[:, :3] / q[:, 3:4] - eye
    return eye, d / np.linalg.norm(d, axis=1, keepdims=True)


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int], camera: Any,
                  inset: tuple[tuple[int, int], Rect, Rect] | None = None) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``; ``inset`` is
    the last frame's ``(size, panel, map)`` layout (the demo's ``_draw_inset``), else the unlabelled one."""
    w, h = size
    gx, gy = pixel[0] + 0.5, h - pixel[1] - 0.5  # the pixel centre, GL's bottom-left origin
    side = fr.inset_side(w, h)
    if values.show_map and side >= 16:
        if inset is not None and tuple(inset[0]) == (w, h):
            panel, map_vp = inset[1], inset[2]
        else:
            panel, _, map_vp = fr.inset_rects((0, 0, w, h), side)
        if _inside(panel, gx, gy):
            return _explain_inset(values, pixel, gx, gy, panel, map_vp)
    return _explain_scene(values, pixel, size, camera)


def _explain_inset(values, pixel: tuple[int, int], gx: float, gy: float, panel: Rect, map_vp: Rect) -> Explanation:
    light = light_of(values)
    if not _inside(map_vp, gx, gy):
        border = (map_vp[0] - 4, map_vp[1] - 4, map_vp[2] + 8, map_vp[3] + 8)
        step = ExplainStep("the inset's frame", "", {"shows": "the yellow frame around the shadow map"})
        if _inside(border, gx, gy):
            return Explanation(tuple(pixel), (step,), np.array(fr.BORDER))
        return Explanation(tuple(pixel), (ExplainStep("the inset's panel", "", {"shows": "title and colour bar"}),),
                           None, note="the inset's title and colour bar")
    res = int(values.map_size)
    uv = np.array([(gx - map_vp[0]) / map_vp[2], (gy - map_vp[1]) / map_vp[3]])
    f = uv * res
    texel = np.floor(f).astype(int)
    d = float(fr.depth_map(values)[res - 1 - texel[1], texel[0]])
    lo, hi = fr.depth_range(light)
    steps = [ExplainStep("the inset: shadow map, light's view — the texel under the pixel",
                         r"(i, j) = \lfloor uv \cdot \mathrm{res} \rfloor",
                         {"uv": uv, "res": res, "texel (i, j)": texel}),
             ExplainStep("pass 1 stored the nearest window depth there", r"d_{map} \in [0, 1]", {"d_map": d})]
    value = fr.inset_grey(values, uv[None])[0]
    if d >= 1.0:
        steps.append(ExplainStep("nothing was drawn there: the far plane (navy)", "", {"RGB": value}))
    else:
        z = float(linear_depth(np.array(d), light.kind, light.near, light.far))
        formula = (r"z = n + d\,(f - n)" if light.kind == "directional"
                   else r"z = \frac{2 f n}{(f + n) - (2d - 1)(f - n)}")
        steps.append(ExplainStep("back to the depth along the light's axis", formula,
                                 {"n, f": (light.near, light.far), "z": z}))
        steps.append(ExplainStep("grey from the scene's nearest to its farthest depth (the colour bar)",
                                 r"g = 0.15 + 0.85\,\frac{z - z_{lo}}{z_{hi} - z_{lo}}",
                                 {"z_lo, z_hi": (lo, hi), "RGB": value}))
    tie = bool(np.min(np.abs(f - np.round(f))) < 1e-3)
    return Explanation(tuple(pixel), tuple(steps), value, tolerance=TOLERANCE, edge=tie)


def _explain_scene(values, pixel: tuple[int, int], size: tuple[int, int], camera: Any) -> Explanation:
    w, h = size
    scene = build_scene()
    light = light_of(values)
    eye, dirs = _camera_rays(camera, size, pixel)
    hits = nearest_hit(np.repeat(eye[None], 5, axis=0), dirs, scene.corners, camera.near, camera.far,
                       scene.object_ranges)
    view_proj = camera.projection(w / max(h, 1)) @ camera.view()
    discs = fr.overlay_points(values, view_proj, size)
    under_lines = bool(len(discs)) and bool(np.any(np.hypot(discs[:, 0] - pixel[0] - 0.5,
                                                            discs[:, 1] - pixel[1] - 0.5) <= discs[:, 2]))
    faces = scene.face_labels()
    labels = np.where(hits.hit, faces[np.maximum(hits.triangle, 0)], -1)
    edge = under_lines or bool(np.any(labels != labels[0]))
    ray = ExplainStep("the camera ray through the pixel centre", r"r(t) = o + t\,d",
                      {"o": eye, "d": dirs[0]})
    if not hits.hit[0]:
        return Explanation(tuple(pixel), (ray, ExplainStep("it misses every triangle: the background", "",
                                                           {"RGB": np.array(fr.BACKGROUND)})),
                           np.array(fr.BACKGROUND), tolerance=TOLERANCE, edge=edge)
    tri = int(hits.triangle[0])
    b = np.array([1.0 - hits.b1[0] - hits.b2[0], hits.b1[0], hits.b2[0]])
    p = eye + hits.t[0] * dirs[0]
    idx = scene.triangles[tri]
    n = b @ scene.normals[idx]
    n = n / np.linalg.norm(n)
    albedo = b @ scene.colors[idx]
    obj = int(np.searchsorted([r[0] for r in scene.object_ranges], tri, side="right") - 1)
    steps = [ExplainStep(ray.label, ray.formula, ray.values | {"t": float(hits.t[0]), "hits": OBJECT_NAMES[obj],
                                                               "p": p, "N": n})]
    if values.shadows:
        tap_steps, ties = _shadow_test(values, p, n)
        steps += tap_steps
        edge = edge or ties
        steps.append(_shadow_ray(values, p, tri, scene, float(fr.surface_colors(values, p[None], n[None],
                                                                               albedo[None])[1][0])))
    else:
        steps.append(ExplainStep("shadow test off: every point is lit", "V = 1", {}))
    colour, vis = fr.surface_colors(values, p[None], n[None], albedo[None])
    l_vec = light_direction(light.kind, light.position, light.target, p[None])[0]
    n_dot_l = float(n @ l_vec)
    checker = float(ground_checker(p[None], n[None])[0])
    cone = float(spot_cone(light.kind, light.position, light.target, light.fov, p[None])[0])
    cell = p[[0, 2]] / CHECKER_CELL
    if checker != 1.0 or (n[1] > 0.99 and abs(p[1]) < 1e-3):
        edge = edge or bool(np.min(np.abs(cell - np.round(cell))) < 1e-4)
    steps.append(ExplainStep("Lambert's diffuse term, with the shadow test as the light's visibility V",
                             r"I = k_d\,\big(i_a + i_d \max(N \cdot L, 0)\, V\, \mathrm{cone}\big)",
                             {"L": l_vec, "N·L": n_dot_l, "V": float(vis[0]), "cone": cone,
                              "checker factor": checker, "k_d": albedo * checker, "i_a, i_d": (0.16, 0.95)}))
    steps.append(ExplainStep("the displayed colour", r"c = I^{1/1.15}", {"RGB": colour[0]}))
    return Explanation(tuple(pixel), tuple(steps), colour[0], tolerance=TOLERANCE, edge=edge,
                       overlays=(("point", (pixel[0] + 0.5, pixel[1] + 0.5)),))


def _shadow_ray(values, p: np.ndarray, tri: int, scene: Any, vis: float) -> ExplainStep:
    """The exact answer: the shadow ray from ``p`` towards the light and what blocks it (Woop–Benthin–Wald)."""
    light = light_of(values)
    d = light_direction(light.kind, light.position, light.target, p[None])
    t_max = np.inf if light.kind == "directional" else float(np.linalg.norm(np.subtract(light.position, p)))
    hit, t, blocker = ray_triangle_intersect(p[None], d, scene.corners, 1e-5, t_max, scene.object_ranges,
                                             np.array([tri]))
    out: dict[str, Any] = {"L": d[0]}
    if hit[0]:
        first = [r[0] for r in scene.object_ranges]
        out |= {"blocked by": OBJECT_NAMES[int(np.searchsorted(first, int(blocker[0]), side="right") - 1)],
                "at t": float(t[0])}
    else:
        out["shadow ray"] = "reaches the light"
    if hit[0] and vis > 0:
        out["the map"] = "lets light through: a leak (peter-panning, or a PCF tap off the shadow)"
    elif not hit[0] and vis < 1:
        out["the map"] = "shadows it: acne (too little bias), or a PCF tap in a nearby shadow"
    else:
        out["the map"] = "agrees"
    return ExplainStep("the exact answer: a shadow ray towards the light (section 5)",
                       r"r(t) = p + t\,L,\quad \text{lit} \iff \text{no hit before the light}", out)


def _shadow_test(values, p: np.ndarray, n: np.ndarray) -> tuple[list[ExplainStep], bool]:
    """The steps of shadow.glsl for one point, and whether any decision is a float32 tie."""
    light = light_of(values)
    view, proj = light.matrices()
    res = int(values.map_size)
    uv, z, r = (a[0] for a in light_space(p[None], view, proj))
    rho = float(ray_depth(light.kind, np.array(z), np.array(r)))
    eye_l = (view @ np.append(p, 1.0))[:3]
    clip = proj @ np.append(eye_l, 1.0)
    steps = [ExplainStep("the point in the light's space (pass 2)",
                         r"p_L = P_L B_L\,p,\quad uv = \tfrac{1}{2}\,(p_{L,xy} / p_{L,w} + 1)",
                         {"B_L p": eye_l, "p_L": clip, "uv": uv})]
    inside = bool(np.all((uv >= 0) & (uv <= 1)) and light.near <= z <= light.far)
    if not inside:
        steps.append(ExplainStep("outside the light's frustum: the map knows nothing, counted lit",
                                 r"uv \notin [0, 1]^2 \;\lor\; z \notin [n, f]",
                                 {"z": float(z), "n, f": (light.near, light.far), "V": 1.0}))
        return steps, False
    f = uv * res
    centre = np.floor(f).astype(int)
    rho_formula = r"\rho = z = -(B_L p)_z" if light.kind == "directional" else r"\rho = |B_L p|"
    steps.append(ExplainStep("its texel and its depth along the light's ray", r"(i, j) = \lfloor uv \cdot \mathrm{res}"
                             r" \rfloor,\quad " + rho_formula, {"res": res, "texel (i, j)": centre, "rho": rho}))
    n_dot_l = float(n @ light_direction(light.kind, light.position, light.target, p[None])[0])
    texel = float(texel_size(light.kind, np.array(rho), res, light.extent, light.fov))
    k = int(values.pcf)
    bias = float(slope_scaled_bias(np.array(n_dot_l), np.array(texel), values.bias_constant, values.bias_slope, k))
    c = min(max(n_dot_l, 0.0), 1.0)
    steps.append(ExplainStep("slope-scaled bias", r"\text{bias} = b_{const} + b_{slope}\,(k + 1)\,\Delta\,\tan\theta,"
                             r"\quad \tan\theta = \frac{\sqrt{1 - c^2}}{\max(c, 0.2)}",
                             {"N·L": n_dot_l, "tan theta": float(np.sqrt(1 - c * c) / max(c, 0.2)),
                              "texel size Delta": texel, "k": k, "bias": bias}))
    depth = fr.depth_map(values)[::-1]
    lit, margins, rows = 0, [], []
    for dj in range(-k, k + 1):
        for di in range(-k, k + 1):
            i = int(np.clip(centre[0] + di, 0, res - 1))
            j = int(np.clip(centre[1] + dj, 0, res - 1))
            z_map = float(linear_depth(np.array(depth[j, i]), light.kind, light.near, light.far))
            rho_map = z_map * float(texel_secant(light.kind, np.array(i), np.array(j), res, light.fov))
            sees = rho - bias <= rho_map
            lit += sees
            margins.append(abs(rho - bias - rho_map))
            rows.append((i, j, rho_map, sees))
    i, j, rho_map, sees = rows[len(rows) // 2]
    steps.append(ExplainStep("the depth the map stores at the centre texel", r"\rho_{map} = z(d_{map})\,\sec\varphi",
                             {"d_map": float(depth[j, i]), "rho_map": rho_map}))
    steps.append(ExplainStep("the comparison with bias", r"\text{lit} \iff \rho - \text{bias} \le \rho_{map}",
                             {"rho - bias": rho - bias, "rho_map": rho_map, "centre tap": "lit" if sees else "shadow"}))
    taps = (2 * k + 1) ** 2
    if k:
        steps.append(ExplainStep(f"percentage-closer filtering: {2 * k + 1}×{2 * k + 1} taps",
                                 r"V = \frac{\#\{\text{taps lit}\}}{(2k + 1)^2}",
                                 {"rho_map of the taps": np.array([row[2] for row in rows]), "taps lit": lit,
                                  "V": lit / taps}))
    tie = bool(min(margins) < 1e-4 * (1.0 + rho)) or bool(np.min(np.abs(f - np.round(f))) < 1e-3)
    return steps, tie
