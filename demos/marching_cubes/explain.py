"""Explain a pixel of the marching cubes views, worked by the CPU reference.

- *marching squares*: the cell under the pixel, its four corner values ``v_i``, the case
  ``Σ 2^i [v_i < iso]``, the crossings ``t = (iso − v_0)/(v_1 − v_0)`` on its edges and the
  contour segment; the colour is the case's colour (the cell fill the slice panel draws).
- *marching cubes* / *case table*: the triangle under the pixel (CPU marching cubes, the same
  triangles the GPU's geometry shader emits up to float32 rounding), its face normal ``N``, the
  facing, ``N · L`` and the Lambert shade ``base (k_a + k_d max(N·L, 0))``, then the wireframe's
  ``smoothstep`` where it is on.

Pixels under the lines, dots and contours drawn over the panels, and pixels next to a triangle
boundary, are marked ``edge`` (the checks hold them to no tolerance either).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from demos.marching_cubes import annotate, shading
from demos.marching_cubes.reference import (
    box_segments,
    case_triangles,
    centres,
    edge_interpolate,
    grid_points,
    marching_cubes,
    marching_squares,
    sample_field,
    sample_slice,
)
from demos.marching_cubes.tables import SQUARE_CORNERS, SQUARE_EDGES, SQUARE_TABLE
from viewer.explain import ExplainStep, Explanation

TOL = 2 / 255  # the view checks' interior tolerance
CASE = r"\mathrm{case} = \sum_i 2^i\,[v_i < iso]"
CROSS = r"t = \frac{iso - v_0}{v_1 - v_0},\quad p = p_0 + t\,(p_1 - p_0)"
LAMBERT = r"c = c_{base}\,(k_a + k_d \max(N \cdot L, 0))"


def _segment_distance(p: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """Distance from ``p (2,)`` to each segment ``(s, 2, 2)``: ``(s,)``."""
    if len(seg) == 0:
        return np.full(0, np.inf)
    a, b = seg[:, 0], seg[:, 1]
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=-1)


def _key(values) -> tuple:
    return (values.field, values.resolution, values.iso, values.blobs, values.c1, values.c2, values.c3,
            values.c4)


@lru_cache(maxsize=8)
def _triangles(key: tuple) -> np.ndarray:
    field, n, iso, blobs, *cs = key
    verts, tris = marching_cubes(sample_field(field, n, np.array(cs[:blobs], float)), iso, 2.0 / n,
                                 (-1.0, -1.0, -1.0))
    return verts[tris]


@lru_cache(maxsize=4)
def _view(kind: str, key: tuple, case: int, size: tuple[int, int], mvp: bytes, wire: bool, width: float,
          origin: tuple[int, int]) -> shading.MeshView:
    tris = case_triangles(case) if kind == "case" else _triangles(key)
    return shading.mesh_view(tris, np.frombuffer(mvp).reshape(4, 4), size, annotate.BG, wire, width, origin)


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int], camera,
                  shown: dict | None = None, scale: float = 1.0) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``.

    ``shown``: the panel rects the last render drew at this size (from the view's bottom-left);
    without it, they are laid out as ``render`` does with labels off (no titles)."""
    _w, h = size
    fx, fy = pixel[0] + 0.5, h - pixel[1] - 0.5  # the pixel's centre, GL's y up
    rects = dict(shown or {})
    origin = rects.pop("origin", (0, 0))
    rects.pop("size", None)
    if not rects:
        for kind, r in annotate.panels(values.view, size):
            rects[kind] = annotate.squares_plot(_NoLabels, r, values.show_exact)[0] if kind == "squares" else r
    for kind, (rx, ry, rw, rh) in rects.items():
        if rx <= fx < rx + rw and ry <= fy < ry + rh:
            local = (fx - rx, fy - ry)
            if kind == "squares":
                return _squares(values, pixel, (rx, ry, rw, rh), local, scale)
            return _mesh(values, kind, pixel, (rw, rh), local, camera, (origin[0] + rx, origin[1] + ry), scale)
    return Explanation(tuple(pixel), (ExplainStep("outside every panel", "", {"view": values.view}),), None,
                       note="the panel's background, titles or margins: nothing computed here")


class _NoLabels:
    enabled = False


def _squares(values, pixel, plot, local, scale) -> Explanation:
    """The slice panel: cell, corner values, case, crossings, colour."""
    n = values.resolution
    lo, hi = annotate.PLOT_RANGE
    side = plot[2]
    p = np.array([lo + local[0] / side * (hi - lo), lo + local[1] / side * (hi - lo)])  # slice (x, y)
    px_per_unit = side / (hi - lo)
    steps = [ExplainStep("the point of the slice under the pixel", r"p = (x, y, z_{slice})",
                         {"p": np.array([p[0], p[1], values.slice])})]
    if np.abs(p).max() >= 1.0:
        return Explanation(tuple(pixel), tuple(steps), None, note="outside the grid [-1, 1]²: the plot's margin")
    g = grid_points(n)
    cell_h = 2.0 / n
    i, j = (np.minimum(np.floor((p + 1.0) / cell_h), n - 1)).astype(int)
    f2 = sample_slice(values.field, n, values.slice, centres(values))
    corner_ij = np.array([i, j]) + SQUARE_CORNERS.astype(int)
    v = np.array([f2[a, b] for a, b in corner_ij])
    inside = v < values.iso
    case = int(sum(int(b) << k for k, b in enumerate(inside)))
    steps.append(ExplainStep("the cell (i, j) and its corners' values (the field sampled on the grid)",
                             r"v_i = f(x_i, y_i, z_{slice})",
                             {"cell (i, j)": (int(i), int(j)), "corners (x, y)": g[corner_ij],
                              "v_0..v_3": v, "iso": float(values.iso)}))
    steps.append(ExplainStep("the case: which corners are inside (f < iso)", CASE,
                             {"inside": "".join("1" if b else "0" for b in inside[::-1]) + " (corners 3..0)",
                              "case": case}))
    crossings = []
    for e in SQUARE_TABLE[case].reshape(-1):
        if e < 0:
            continue
        a, b = SQUARE_EDGES[e]
        t = (values.iso - v[a]) / (v[b] - v[a])
        q = edge_interpolate(g[corner_ij[a]][None], g[corner_ij[b]][None], v[a:a + 1], v[b:b + 1], values.iso)[0]
        crossings.append((int(e), float(t), q))
    if crossings:
        steps.append(ExplainStep("the crossings on the cell's edges (linear interpolation)", CROSS,
                                 {f"edge {e}: t, p": np.array([t, *q]) for e, t, q in crossings}))
    color = annotate.CASE_COLORS[case] if values.show_cases else np.array(annotate.PANEL_BG)
    steps.append(ExplainStep("the cell's fill: the case's colour" if values.show_cases else
                             "cells are not coloured by case (show_cases off): the panel's colour", "",
                             {"RGB": color}))
    edge = _squares_overlay(values, p, px_per_unit, g, f2, scale, cell_h)
    return Explanation(tuple(pixel), tuple(steps), np.asarray(color, float), tolerance=TOL, edge=edge)


@lru_cache(maxsize=4)
def _exact(field: str, z: float, iso: float, cs: tuple) -> np.ndarray:
    fine = sample_slice(field, annotate.EXACT_RES, z, np.array(cs, float).reshape(-1, 3))
    return marching_squares(fine, iso, 2.0 / annotate.EXACT_RES, (-1.0, -1.0))


def _squares_overlay(values, p, px_per_unit, g, f2, scale, cell_h) -> bool:
    """True where the grid lines, contours or dots drawn over the cells may cover the pixel."""
    margin = 1.5 / px_per_unit
    if np.min(np.abs(g[:, None] - p[None, :])) < 0.5 * scale / px_per_unit + margin:
        return True
    seg = marching_squares(f2, values.iso, cell_h, (-1.0, -1.0))
    if len(seg) and _segment_distance(p, seg).min() < 2.0 * scale / px_per_unit + margin:
        return True
    side = px_per_unit * (annotate.PLOT_RANGE[1] - annotate.PLOT_RANGE[0])
    dot_px = float(np.clip(side / len(g) * 0.35 / scale, 2.0, 14.0))
    if len(g) <= 33 and np.hypot(*(p - np.round((p + 1) / cell_h) * cell_h + 1)) < \
            0.5 * dot_px * scale / px_per_unit + margin:
        return True
    if len(seg) and np.linalg.norm(seg.reshape(-1, 2) - p, axis=1).min() < \
            0.5 * max(dot_px * 0.8, 3.0) * scale / px_per_unit + margin:
        return True
    if values.show_exact:
        cs = tuple(np.asarray(centres(values), float).reshape(-1).tolist())
        ex = _exact(values.field, float(values.slice), float(values.iso), cs)
        if len(ex) and _segment_distance(p, ex).min() < 0.75 * scale / px_per_unit + margin:
            return True
    return False


def _mesh(values, kind, pixel, size, local, camera, origin, scale) -> Explanation:
    """The 3D panels: the triangle under the pixel, N, facing, N·L, the Lambert shade, the wireframe."""
    w, h = size
    mvp = camera.projection(w / max(h, 1)) @ camera.view()
    wire = kind == "case" or bool(values.wireframe)
    width = shading.line_px(h, case_view=kind == "case")
    view = _view(kind, _key(values), int(values.case), (w, h), np.ascontiguousarray(mvp, float).tobytes(), wire,
                 width, tuple(origin))
    col, row = int(local[0]), int(h - 1 - int(local[1]))
    tri = int(view.raster.tri_id[row, col])
    steps = [ExplainStep("the view: the orbit camera's projection and view matrices",
                         r"p_{clip} = P\,V\,p_{world}", {"eye": camera.eye, "aspect": w / max(h, 1)})]
    edge = _mesh_overlay(values, kind, view, mvp, (w, h), np.array(local), scale)
    if tri < 0:
        steps.append(ExplainStep("no triangle covers the pixel's centre", "", {"pixel in panel": (col, row)}))
        return Explanation(tuple(pixel), tuple(steps), None, edge=edge,
                           note="the background: the ray through this pixel meets no triangle")
    tris = case_triangles(int(values.case)) if kind == "case" else _triangles(_key(values))
    corners = tris[tri]
    bary = view.raster.bary[row, col]
    point = bary @ corners
    steps.append(ExplainStep("the triangle under the pixel (from marching cubes) and the point on it",
                             r"p = \lambda'_0 P_0 + \lambda'_1 P_1 + \lambda'_2 P_2",
                             {"triangle": tri, "P_0": corners[0], "P_1": corners[1], "P_2": corners[2],
                              "lambda'": bary, "p": point}))
    if kind != "case":
        n = values.resolution
        cell = np.clip(np.floor((point + 1.0) / (2.0 / n)), 0, n - 1).astype(int)
        steps.append(ExplainStep("the grid cell it came from", r"(i, j, k) = \lfloor (p + 1) / h \rfloor,\ h = 2/n",
                                 {"cell": tuple(int(c) for c in cell)}))
    normal = shading.face_normals(corners[None])[0]
    front = bool(view.front[tri])
    ndotl, diffuse, color = (x[0] for x in shading.lambert(normal[None], np.array([front])))
    steps.append(ExplainStep("the face normal (along grad f: out of the surface)",
                             r"N = \frac{(P_1 - P_0) \times (P_2 - P_0)}{\lVert (P_1 - P_0) \times (P_2 - P_0) \rVert}",
                             {"N": normal}))
    steps.append(ExplainStep("facing: counter-clockwise on screen is a front face (the outside, orange); "
                             "a back face is the inside (blue) with N flipped", "",
                             {"front face": front, "N used": normal if front else -normal}))
    light = shading.LIGHT_DIR / np.linalg.norm(shading.LIGHT_DIR)
    steps.append(ExplainStep("Lambert's law with ambient", LAMBERT,
                             {"L": light, "N · L": float(ndotl), "max(N · L, 0)": float(diffuse),
                              "k_a, k_d": np.array([shading.K_A, shading.K_D]),
                              "c_base": shading.OUTSIDE_COLOR if front else shading.INSIDE_COLOR, "c": color}))
    value = color
    if wire:
        e, _lam, d = (x[0] for x in shading.wire_edge(view.clip[tri][None], (w, h), origin, np.array([col]),
                                                     np.array([row]), width))
        value = color + (shading.WIRE_COLOR - color) * e
        steps.append(ExplainStep("the wireframe: distance to the edges in barycentrics, per pixel",
                                 r"a = \mathrm{smoothstep}(0, \mathrm{fwidth}(\lambda')\,w_{line}, \lambda'),\ "
                                 r"c \leftarrow \mathrm{mix}(c, c_{wire}, 1 - \min_i a_i)",
                                 {"fwidth(lambda')": d, "w_line (px)": width, "edge": float(e), "c": value}))
    return Explanation(tuple(pixel), tuple(steps), np.asarray(value, float), tolerance=TOL, edge=edge)


def _mesh_overlay(values, kind, view, mvp, size, local, scale) -> bool:
    """True on a triangle boundary or under the box, slice outline or corner dots drawn over the mesh."""
    w, h = size
    col, row = int(local[0]), int(h - 1 - int(local[1]))
    ids = view.raster.tri_id[max(row - 1, 0):row + 2, max(col - 1, 0):col + 2]
    if (ids != ids.flat[0]).any():
        return True
    p = np.array([local[0], h - local[1]])  # pixels from the panel's top-left
    segs = box_segments()
    widths = [2.5 if kind == "case" else 2.0] * len(segs)
    if kind != "case":
        s = float(values.slice)
        plane = np.array([[-1, -1, s], [1, -1, s], [1, 1, s], [-1, 1, s], [-1, -1, s]], dtype=np.float64)
        segs = np.concatenate([segs, np.stack([plane[:-1], plane[1:]], axis=1)])
        widths += [1.5] * 4
    pts = annotate.project(mvp, segs.reshape(-1, 3), (0, 0, w, h)).reshape(-1, 2, 2)
    d = _segment_distance(p, pts)
    if (d < 0.5 * np.array(widths) * scale + 1.5).any():
        return True
    if kind == "case":
        from demos.marching_cubes.tables import CUBE_CORNERS

        dots = annotate.project(mvp, -1.0 + 2.0 * CUBE_CORNERS, (0, 0, w, h))
        if np.linalg.norm(dots - p, axis=1).min() < 11.0 * scale + 2.0:
            return True
    return False
