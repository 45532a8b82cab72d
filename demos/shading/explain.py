"""Explain a pixel of the shading demo: N, L, V, R (or H) and each term of the Phong reflection model
``I_p = k_a i_a + Σ_m (k_d (L_m·N) i_d + k_s (R_m·V)^α i_s)`` where the view's mode evaluates it —
at the pixel (Phong), at the triangle's three vertices then interpolated (Gouraud, shown against
Phong's per-pixel value), or once at the triangle's centroid (flat).

The view comes from :func:`demos.shading.layout.view_rects` (as ``render``); the triangle and the
barycentrics under the pixel's centre from the CPU reference (:func:`demos.shading.reference.shade`,
the shared rasteriser). Silhouettes (every triangle boundary in flat mode), the lights' markers
and the wireframe/normal overlays when shown are marked as edges, as the checks leave them out.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.shading import reference as ref
from demos.shading.layout import view_rects
from viewer.explain import ExplainStep, Explanation

TOLERANCE = 2 / 255  # the mode checks' interior tolerance
DIVIDER = (0.28, 0.3, 0.36)
I_P = (r"I_p = k_a i_a + \sum_m \left(k_d (\hat L_m \cdot \hat N)\, i_d"
       r" + k_s (\hat R_m \cdot \hat V)^{\alpha} i_s\right)")
_CACHE: dict[str, Any] = {}


def view_picture(v: Any, mode: str, reflection: str, camera, size: tuple[int, int]) -> dict[str, Any]:
    """One view on the CPU: ``shaded`` (:class:`~demos.shading.reference.Shaded`), ``edge`` (silhouettes,
    every triangle boundary in flat mode, the lights' markers, the surface under shown overlays), ``mesh``."""
    key = repr((sorted((n, str(v[n])) for n in v), mode, reflection, camera.to_json(), tuple(size)))
    if key in _CACHE:
        return _CACHE[key]
    mesh = ref.mesh_from_values(v)
    vp = ref.view_projection(camera, size)
    s = ref.shade(mode, mesh, vp, camera.eye, ref.lighting_from_values(v), size, reflection, ref.BACKGROUND)
    edge = s.expected("triangle" if mode == "flat" else "coverage")["edge"].copy()
    w, h = size
    ys, xs = np.mgrid[0:h, 0:w]
    if v.show_lights:  # 10-px square markers on top of everything
        for p in (v.light1_pos, v.light2_pos):
            c = vp @ np.append(np.asarray(p, float), 1.0)
            if c[3] > 1e-9:
                x, y = (c[0] / c[3] + 1) * w / 2, (1 - c[1] / c[3]) * h / 2
                edge |= (np.abs(xs + 0.5 - x) <= 6.5) & (np.abs(ys + 0.5 - y) <= 6.5)
    if v.show_wireframe or v.show_normals:  # 1-px lines over the surface: every covered pixel may hold one
        edge |= s.raster.covered
    out = {"shaded": s, "edge": edge, "mesh": mesh}
    if len(_CACHE) > 6:
        _CACHE.clear()
    _CACHE[key] = out
    return out


def _terms(P: np.ndarray, N: np.ndarray, eye: np.ndarray, lit: ref.Lighting, reflection: str,
           where: str) -> tuple[list[ExplainStep], np.ndarray]:
    """N, V, and per light L, R (or H) and the diffuse and specular terms; the summed, clamped I_p."""
    N = ref.normalize(N)
    V = ref.normalize(eye - P)
    I = lit.k_a * lit.i_a
    steps = [ExplainStep(f"{where}: the unit normal and the direction to the viewer",
                         r"\hat N = N / \lVert N \rVert,\; \hat V = (E - P) / \lVert E - P \rVert",
                         {"P": P, "N": N, "V": V}),
             ExplainStep("ambient term", r"k_a\, i_a", {"k_a i_a": I.copy()})]
    for m, (pos, col) in enumerate(zip(lit.light_positions, lit.light_colors, strict=True), 1):
        L = ref.normalize(pos - P)
        LN = float(L @ N)
        if reflection == "blinn_phong":
            H = ref.normalize(L + V)
            base, name, alpha, vec = max(float(N @ H), 0.0), "N·H", lit.alpha_blinn, {"H": H}
            spec_f = r"k_s (\hat N \cdot \hat H)^{\alpha'} i_s,\; \hat H = \frac{L + V}{\lVert L + V \rVert}"
        else:
            R = 2 * LN * N - L
            base, name, alpha, vec = max(float(R @ V), 0.0), "R·V", lit.alpha, {"R": R}
            spec_f = r"k_s (\hat R \cdot \hat V)^{\alpha} i_s,\; \hat R = 2 (\hat L \cdot \hat N) \hat N - \hat L"
        if LN <= 0:
            steps.append(ExplainStep(f"light {m}: below the surface (L·N ≤ 0), adds nothing", "",
                                     {"L": L, "L·N": LN}))
            continue
        diffuse = lit.k_d * LN * col
        specular = lit.k_s * base ** alpha * col
        I = I + diffuse + specular
        steps.append(ExplainStep(f"light {m}: diffuse (Lambert) and specular terms",
                                 r"k_d (\hat L \cdot \hat N)\, i_d,\quad " + spec_f,
                                 {"L": L, "L·N": LN, **vec, name: base, "diffuse": diffuse, "specular": specular}))
    Ic = np.clip(I, 0.0, 1.0)
    steps.append(ExplainStep("the sum, clamped to [0, 1]", I_P, {"I_p": I, "clamped": Ic}))
    return steps, Ic


def explain_pixel(values: Any, pixel: tuple[int, int], size: tuple[int, int], camera) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    v = values
    w, h = size
    gx, gy = pixel[0] + 0.5, (h - 1 - pixel[1]) + 0.5
    px = (int(pixel[0]), int(pixel[1]))
    views = [(v.left_mode, v.left_reflection)] + ([(v.right_mode, v.right_reflection)] if v.side_by_side else [])
    _gap, rects = view_rects((0, 0, w, h), len(views))
    hit = [k for k, (r, _) in enumerate(rects) if r[0] <= gx < r[0] + r[2] and r[1] <= gy < r[1] + r[3]]
    if not hit:
        return Explanation(px, (ExplainStep("between the views: the divider", "", {"RGB": np.asarray(DIVIDER)}),),
                           np.asarray(DIVIDER, float), tolerance=TOLERANCE)
    k = hit[0]
    mode, reflection = views[k]
    _, view = rects[k]
    col, row = int(gx - view[0]), view[3] - 1 - int(gy - view[1])
    pic = view_picture(v, mode, reflection, camera, (view[2], view[3]))
    s, mesh = pic["shaded"], pic["mesh"]
    r = s.raster
    steps = [ExplainStep(f"the pixel is in view {k + 1}: {mode} shading of the {reflection.replace('_', '–')} model",
                         "", {"view pixel (x, y)": (col, view[3] - 1 - row)})]
    edge = bool(pic["edge"][row, col])
    value = s.image[row, col]
    if not r.covered[row, col]:
        steps.append(ExplainStep("no triangle covers the pixel's centre: the background", "",
                                 {"RGB": np.asarray(ref.BACKGROUND)}))
        return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)
    tri = int(r.tri_id[row, col])
    lam = r.bary[row, col]
    corners = mesh.faces[tri]
    steps.append(ExplainStep("the triangle under the pixel and its perspective-correct barycentrics",
                             r"\lambda'_i = \frac{\lambda_i / w_i}{\sum_j \lambda_j / w_j}",
                             {"triangle": tri, "λ'": lam}))
    lit, eye = ref.lighting_from_values(v), np.asarray(camera.eye, float)
    P = lam @ mesh.vertices[corners]
    if mode == "flat":
        more, c = _terms(mesh.centroids[tri], mesh.face_normals[tri], eye, lit, reflection,
                         "flat: once per triangle, at its centroid with the face normal")
        steps += more
    elif mode == "phong":
        more, c = _terms(P, lam @ mesh.normals[corners], eye, lit, reflection,
                         "Phong: at the pixel, P and N interpolated")
        steps += more
    else:
        C = np.clip(ref.illuminate(mesh.vertices[corners], mesh.normals[corners], eye, lit, reflection), 0, 1)
        c = lam @ C
        steps.append(ExplainStep("Gouraud: the model at the three vertices, the colours interpolated",
                                 r"C = \sum_i \lambda'_i\, C_i,\quad C_i = \mathrm{clamp}(I_p(P_i, N_i))",
                                 {"C_0": C[0], "C_1": C[1], "C_2": C[2], "C": c}))
        more, phong = _terms(P, lam @ mesh.normals[corners], eye, lit, reflection,
                             "for comparison, Phong's per-pixel evaluation here")
        steps += more
        steps.append(ExplainStep("Gouraud against Phong at this pixel", r"C - I_p", {"C - I_p": c - phong}))
    return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)
