"""Explain a pixel of the meshes view, worked by the CPU reference (:mod:`demos.meshes.frame`).

The polygon under the pixel (the face-vertex table's row: its vertex indices and positions), the
triangle of it that covers the pixel and the barycentrics, the face normal ``n``, the head light
``l``, ``|n · l|`` and the flat two-sided Lambert ``base · (k_a + k_d |n · l|)`` with the base
colour's meaning (surface, the selected vertex's derived / wrong / missing faces, the next
collapse). At a subdivision level ≥ 1 the GPU draws its own stencil-evaluated positions (equal to
the CPU's to float32 rounding), so a pixel on a triangle boundary is marked ``edge``, as are the
pixels the cage, wireframe, cost edges and dots drawn over the surface may cover.
"""

from __future__ import annotations

import numpy as np

from demos.meshes import frame as fr
from demos.meshes import reference as ref
from demos.meshes import scene
from viewer.explain import ExplainStep, Explanation

TOL = 2 / 255  # the view checks' interior tolerance
LAMBERT = r"c = \mathrm{clamp}\big(c_{base}\,(k_a + k_d\,\lvert n \cdot l \rvert),\ 0,\ 1\big)"
MEANING = {tuple(c): name for name, c in ref.COLORS.items()}
WHAT = {"surface": "the surface", "selected": "the selected face / vertex", "derived":
        "a face derived for the selected vertex that the printed table lists too", "wrong":
        "a face the printed row lists that does not contain the vertex", "missing":
        "a face containing the vertex that the printed row misses", "collapse": "a face of the next QEM collapse"}


_CACHE: dict[tuple, tuple] = {}


def _raster(values, camera, rect: tuple, vp: np.ndarray) -> tuple:
    """The view, its CPU raster in ``rect`` and the triangles' shades (the last one kept: a grid of
    pixels of one frame rasterises once)."""
    key = (repr(sorted(values.to_json().items())), rect, np.ascontiguousarray(vp, float).tobytes())
    if key not in _CACHE:
        _CACHE.clear()
        view = scene.build_view(values)
        _CACHE[key] = (view, fr.mesh_raster(view, vp, rect[2:]), fr.triangle_shades(view, camera))
    return _CACHE[key]


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int], camera,
                  rect: tuple[int, int, int, int] | None = None) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``;
    ``rect``: the mesh rect the last render drew at this size (else the labels-off layout)."""
    w, h = size
    mesh, table = scene.split_rect(w, h, values.mode, 0)
    rect = tuple(rect or mesh)
    mx, my, mw, mh = rect
    x, y = pixel
    if not (mx <= x < mx + mw and my <= y < my + mh):
        where = "the lecture's printed tables" if table is not None else "outside the 3D view"
        return Explanation(tuple(pixel), (ExplainStep(where, "", {"mode": values.mode}),), None,
                           note=f"{where}: no shading computed here")
    vp = fr.view_projection(camera, (mw, mh))
    view, raster, colors = _raster(values, camera, rect, vp)
    col, row = x - mx, y - my
    cx, cy = col + 0.5, row + 0.5
    steps = [ExplainStep("the view: the orbit camera's projection and view (the model matrix is I)",
                         r"p_{clip} = P\,V\,p_{world}", {"eye": camera.eye, "mesh view (w, h)": (mw, mh)})]
    near = float(fr.overlay_distance(view, vp, (mw, mh), np.array([cx]), np.array([cy]))[0]) > 0
    ids = raster.tri_id[max(row - 1, 0):row + 2, max(col - 1, 0):col + 2]
    edge = bool(near or (ids != ids.flat[0]).any())
    tri = int(raster.tri_id[row, col])
    if tri < 0:
        steps.append(ExplainStep("no triangle covers the pixel's centre: the background", "",
                                 {"overlay here": near}))
        return Explanation(tuple(pixel), tuple(steps), None, edge=edge, note="the background")
    face = int(view.tri_face[tri])
    poly = np.asarray(view.faces[face]).reshape(-1)
    corners = view.vertices[view.triangles[tri]]
    lam = raster.bary[row, col]
    steps.append(ExplainStep("the face under the pixel: its row of the face-vertex table",
                             r"f_j = (v_{i_0}, v_{i_1}, \dots)",
                             {"face j": face, "vertex indices": ", ".join(str(int(i)) for i in poly),
                              "triangle of it": tri, "V_0": corners[0], "V_1": corners[1], "V_2": corners[2]}))
    steps.append(ExplainStep("the point under the pixel (perspective-correct barycentrics)",
                             r"p = \lambda'_0 V_0 + \lambda'_1 V_1 + \lambda'_2 V_2", {"lambda'": lam,
                                                                                       "p": lam @ corners}))
    if view.stencil is not None:
        steps.append(ExplainStep(f"level {int(values.level)} of {values.mode}: every vertex a weighted sum of "
                                 "the previous level's (the GPU evaluates W V; the CPU's are drawn here)",
                                 r"V^{k+1} = W\,V^{k}", {"vertices": len(view.vertices),
                                                         "non-zeros of W": len(view.stencil.weights)}))
    n = ref.face_normals(view.vertices, view.triangles[tri:tri + 1])[0]
    light = ref.light_direction(camera.eye, camera.view())
    base = scene.triangle_colors(view)[tri]
    ndotl = float(n @ light)
    steps.append(ExplainStep("the face normal and the head light (up and right of the eye)",
                             r"n = \frac{(V_1 - V_0) \times (V_2 - V_0)}{\lVert (V_1 - V_0) \times (V_2 - V_0)"
                             r"\rVert}", {"n": n, "l": light, "n · l": ndotl}))
    meaning = WHAT.get(MEANING.get(tuple(np.round(base, 6)), "surface"), "the surface")
    value = colors[tri]
    steps.append(ExplainStep("flat two-sided Lambert (the inside of an open mesh is lit too)", LAMBERT,
                             {"c_base": base, "meaning": meaning, "k_a, k_d": np.array([ref.AMBIENT, ref.DIFFUSE]),
                              "|n · l|": abs(ndotl), "c": value}))
    return Explanation(tuple(pixel), tuple(steps), np.asarray(value, float), tolerance=TOL, edge=edge)
