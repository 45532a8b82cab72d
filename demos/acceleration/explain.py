"""Explain a pixel of the acceleration demo.

- **3D view**: the primary ray through the pixel (from the float64 ray basis, as trace.frag), its walk
  through the chosen structure (nodes or cells visited, triangle tests, against brute force's ``n``),
  the nearest hit by the watertight test, the shadow ray towards the light and what blocked it, and
  the shading ``c (0.15 + 0.85 V max(N·L, 0))`` — or the heat of the counter shown. The view is traced at
  ``render_scale`` and upscaled bilinearly, so up to four traced rays blend into the pixel (each stored
  in 8 bits, as the pass's texture); the one nearest the pixel centre is walked through. Pixels where
  a walk came within ``EDGE_EPS`` of an edge or ``BOX_EPS`` of a box tie, or under the title and colour
  bar, are marked as edges.
- **2D view**: drawn by the CPU reference itself (Pillow), so its colour is the reference's by
  construction; the steps say where the pixel lies in the structure (the nodes that contain it, or its
  cell), which segments that leaf or cell holds and whether the walked ray visited it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.acceleration.checks import BOX_EPS
from demos.acceleration.overlay import text_px
from demos.acceleration.reference import EDGE_EPS, LABELS
from demos.acceleration.scene import ray_2d
from demos.acceleration.shade import ray_basis, shade_rays
from viewer.explain import ExplainStep, Explanation

TOLERANCE = 2.5 / 255  # 8-bit colour and the bilinear upscale's 8-bit weights


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int], camera: Any,
                  overlay: np.ndarray | None = None, picture_2d: np.ndarray | None = None) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``; ``overlay`` is
    the 3D view's RGBA title layer, ``picture_2d`` the 2D view's image (as render draws them)."""
    if values.view == "2d":
        return _explain_2d(values, pixel, size, picture_2d)
    return _explain_3d(values, pixel, size, camera, overlay)


def _taps(values, pixel: tuple[int, int], size: tuple[int, int]) -> tuple[tuple[int, int], list, list]:
    """The traced view's size, its pixels (column, row from the bottom) and their bilinear weights."""
    w, h = size
    s = min(float(values.render_scale), 1.0)
    low = (max(1, round(w * s)), max(1, round(h * s)))
    if not (s < 1.0 and low != (w, h)):
        return size, [(pixel[0], h - 1 - pixel[1])], [1.0]
    u = (pixel[0] + 0.5) / w * low[0] - 0.5
    v = (h - pixel[1] - 0.5) / h * low[1] - 0.5
    i0, j0 = int(np.floor(u)), int(np.floor(v))
    taps, weights = [], []
    for dj, wv in ((0, 1 - (v - j0)), (1, v - j0)):
        for di, wu in ((0, 1 - (u - i0)), (1, u - i0)):
            taps.append((min(max(i0 + di, 0), low[0] - 1), min(max(j0 + dj, 0), low[1] - 1)))
            weights.append(wu * wv)
    return low, taps, weights


def _explain_3d(values, pixel: tuple[int, int], size: tuple[int, int], camera: Any,
                overlay: np.ndarray | None) -> Explanation:
    w, h = size
    view, proj = camera.view(), camera.projection(w / max(h, 1))
    basis, eye = ray_basis(view, proj), np.linalg.inv(view)[:3, 3]
    low, taps, weights = _taps(values, pixel, size)
    ndc = np.array([[2.0 * (i + 0.5) / low[0] - 1.0, 2.0 * (j + 0.5) / low[1] - 1.0, 1.0] for i, j in taps])
    d = ndc @ basis.T
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r = shade_rays(values, np.broadcast_to(eye, d.shape).copy(), d)
    walk, shadow, hit, colors = r["walk"], r["shadow"], r["hit"], r["colors"]
    fragile = bool(np.any((walk.margin < EDGE_EPS) | (walk.box_margin < BOX_EPS))) or bool(
        np.any(hit & ((shadow.margin < EDGE_EPS) | (shadow.box_margin < BOX_EPS))))
    stored = np.round(np.clip(colors, 0.0, 1.0) * 255.0) / 255.0 if len(taps) > 1 else colors
    value = np.asarray(weights) @ stored
    m = int(np.argmax(weights))
    steps: list[ExplainStep] = []
    if len(taps) > 1:
        steps.append(ExplainStep(f"traced at {low[0]}×{low[1]} (render_scale) and upscaled bilinearly",
                                 r"c = \sum_k w_k\, c_k", {"weights w_k": np.array(weights), "colours c_k": stored}))
    steps.append(ExplainStep("the primary ray through the pixel centre", r"r(t) = o + t\,d", {"o": eye, "d": d[m]}))
    steps.append(ExplainStep(f"its walk through the {LABELS[values.structure]}: nodes (cells) box-tested, "
                             "triangles tested", "",
                             {"nodes visited": int(walk.nodes_visited[m]),
                              "triangle tests": int(walk.primitive_tests[m]), "brute force tests": r["triangles"]}))
    if not hit[m]:
        steps.append(ExplainStep("it hits nothing: the background", "", {"RGB": colors[m]}))
    else:
        t_k = int(walk.triangle[m])
        steps.append(ExplainStep("the nearest hit (watertight: Woop, Benthin, Wald)",
                                 r"t = \frac{U A_z + V B_z + W C_z}{U + V + W}",
                                 {"t": float(walk.t[m]), "triangle": t_k,
                                  "surface": values.mesh if t_k < r["mesh_count"] else "ground"}))
        blocked = {"blocked by triangle": int(shadow.triangle[m]), "at t": float(shadow.t[m])} \
            if shadow.triangle[m] >= 0 else {"reaches the light": f"at t = {r['dist'][m]:.4g}"}
        steps.append(ExplainStep("the shadow ray towards the light (the same walk)", r"r(t) = p + t\,L",
                                 {"from p + eps N": r["p"][m], "nodes visited": int(shadow.nodes_visited[m]),
                                  "triangle tests": int(shadow.primitive_tests[m]), **blocked, "V": r["V"][m]}))
        if values.show == "shaded":
            steps.append(ExplainStep("Lambert with the shadow ray's visibility",
                                     r"c = c_{base}\,(0.15 + 0.85\,V \max(N\cdot L, 0))",
                                     {"N": r["N"][m], "L": r["L"][m], "N·L": float(r["N·L"][m]),
                                      "c_base": r["base"][m], "RGB": colors[m]}))
    if values.show != "shaded":
        steps.append(ExplainStep(f"the heat of the {values.show} counter", r"\mathrm{heat}(n / n_{max})",
                                 {"n_max": int(values.heat_max), "RGB": colors[m]}))
    steps.append(ExplainStep("the pixel's colour", "", {"RGB": value}))
    covered = overlay is not None and overlay.shape[:2] == (h, w) and overlay[pixel[1], pixel[0], 3] > 0
    return Explanation(tuple(pixel), tuple(steps), value, tolerance=TOLERANCE, edge=fragile or bool(covered),
                       overlays=(("point", (pixel[0] + 0.5, pixel[1] + 0.5)),))


def _explain_2d(values, pixel: tuple[int, int], size: tuple[int, int], picture: np.ndarray | None) -> Explanation:
    from demos.acceleration.view2d import draw_2d, structure_for

    w, h = size
    img = picture if picture is not None and picture.shape[:2] == (h, w) else draw_2d(size, values)
    value = np.asarray(img[pixel[1], pixel[0], :3], dtype=np.float64) / 255.0
    px = text_px(h)
    side = max(8, min(h - int(px * 2.2) - 2 * px, int(w * 0.58)))
    q = np.array([(pixel[0] + 0.5 - int(px * 2.2)) / side, 1.0 - (pixel[1] + 0.5 - int(px * 2.2)) / side])
    drawn = ExplainStep("the 2D view is drawn by the CPU reference itself (Pillow); the GPU shows the image",
                        "", {"RGB": value})
    if not (0.0 <= q[0] <= 1.0 and 0.0 <= q[1] <= 1.0):
        return Explanation(tuple(pixel), (ExplainStep("outside the scene's unit square", "", {"point": q}), drawn),
                           None, note="the title, the legend or the statistics beside the scene")
    s = structure_for(values)
    steps = [ExplainStep("the point of the unit square under the pixel", "p = (u, t)", {"p": q})]
    o, d = ray_2d(values.ray_origin, values.ray_angle)
    walk = s.walk(o[None], d[None], log=True) if values.show_ray else None
    seen = set() if walk is None else {(k, what) for k, _, what, passed in walk.events if passed and k != "test"}
    tree = s.tree if s.grid is None else s.grid.tree
    if s.grid is not None:
        cell = np.clip(np.floor((q - s.grid.lo) / s.grid.cell).astype(int), 0, s.grid.res - 1)
        c = int(cell[0] + s.grid.res[0] * cell[1])
        steps.append(ExplainStep("its grid cell", r"(i, j) = \lfloor (p - lo) / \mathrm{cell} \rfloor",
                                 {"cell (i, j)": cell, "segments listed": int(s.grid.count[c]),
                                  "the ray walks it": ("cell", c) in seen}))
    if tree is not None and tree.nodes:
        inside = np.flatnonzero(np.all((tree.lo <= q) & (q <= tree.hi), axis=1))
        path = inside[np.argsort(tree.depth[inside])]
        if len(path):
            leaf = int(path[-1])
            held = -int(tree.code[leaf]) - 1 if tree.code[leaf] < 0 else 0
            steps.append(ExplainStep("the nodes whose boxes contain p, root first", "",
                                     {"nodes": path, "depths": tree.depth[path], "deepest": leaf,
                                      "segments it holds": held, "the ray visits it": ("node", leaf) in seen}))
        else:
            steps.append(ExplainStep("no node's box contains p (empty space the tree leaves out)", "", {}))
    steps.append(drawn)
    return Explanation(tuple(pixel), tuple(steps), value, tolerance=0.5 / 255)
