"""Explain a pixel of the transforms demo: the view it is in, that view's model matrix, the surface
point under the pixel (local → world by M), its normal by the normal matrix N = (M⁻¹)ᵀ (or by M
itself in the normals mode's second view, the mistake it shows), the camera's P B_v to the window,
and Lambert's colour c (k_a + k_d max(n̂·L, 0)).

The view comes from the layout ``render`` uses (:func:`demos.transforms.scene.split`); the point
is the face's corners weighted by the perspective-correct barycentrics that the shared rasteriser
(:mod:`viewer.raster`) finds at the pixel's centre, with the reference's matrices (as the pixel
checks). Pixels near the overlays (grid, axes, frames, rings, paths, normals) and along face or
silhouette boundaries are marked as edges, as the checks leave them out.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from demos.transforms import reference as ref
from demos.transforms import scene
from demos.transforms.overlays import ARC_POINT, AXIS_TIP, GRID_Y, RING_RADII, _circle
from viewer.compare import edge_mask
from viewer.explain import ExplainStep, Explanation
from viewer.raster import rasterize

TOLERANCE = 2 / 255  # the pixel checks' interior tolerance
MATRIX_FORMULA = {
    ("order", 0): r"M = T\,R\,S", ("order", 1): r"M = S\,R\,T",
    ("euler", 0): r"M = R_z(\theta_z)\,R_y(\theta_y)\,R_x(\theta_x)",
    ("axis_angle", 0): r"R = I + \sin\theta\,K + (1 - \cos\theta)\,K^2",
    ("interpolate", 0): r"M = R_{zyx}((1 - t)\,\theta_a + t\,\theta_b)",
    ("interpolate", 1): r"q = \frac{\sin((1-t)\Omega)}{\sin\Omega} q_a + \frac{\sin(t\Omega)}{\sin\Omega} q_b",
    ("normals", 0): r"M = R_z R_y R_x\,S", ("normals", 1): r"M = R_z R_y R_x\,S",
}


def _strips(v: Any, view: int, cam) -> list[tuple[np.ndarray, float]]:
    """The overlays as world polylines ``(k, 3)`` with their width in pixels (before scaling)."""
    out: list[tuple[np.ndarray, float]] = []
    M = scene.model_matrix(v, view)
    if v.show_frames:
        ticks = np.arange(-3.0, 3.0 + 1e-9, 0.5)
        for t in ticks:
            out += [(np.array([[t, GRID_Y, -3.0], [t, GRID_Y, 3.0]]), 1.0),
                    (np.array([[-3.0, GRID_Y, t], [3.0, GRID_Y, t]]), 1.0)]
        out += [(np.array([[0, 0, 0], 2.2 * np.eye(3)[i]]), 1.5) for i in range(3)]
        out += [(np.array([M[:3, 3], M[:3, 3] + 0.9 * M[:3, i]]), 3.0) for i in range(3)]
    if v.mode == "euler" and v.show_rings:
        z, y, x = np.radians((v.theta_z, v.theta_y, v.theta_x))
        c, zero = _circle(), np.zeros(97)
        frames = (ref.rotation_zyx(z, y, x), ref.rotation_z(z) @ ref.rotation_y(y), ref.rotation_z(z))
        planes = (np.stack([zero, c[:, 0], c[:, 1]], -1), np.stack([c[:, 0], zero, c[:, 1]], -1),
                  np.stack([c[:, 0], c[:, 1], zero], -1))
        out += [(ref.transform_points(frames[i], RING_RADII[i] * planes[i]), 3.0) for i in range(3)]
    elif v.mode == "axis_angle":
        k = np.asarray(v.axis, float) / max(np.linalg.norm(v.axis), 1e-12)
        arc = ref.axis_angle(k, np.linspace(0, 1, 97) * np.radians(v.angle)) @ np.append(ARC_POINT, 1.0)
        out += [(np.array([-1.7 * k, 1.7 * k]), 2.5), (arc[:, :3], 2.0)]
    elif v.mode == "interpolate":
        ts = np.linspace(0.0, 1.0, 81)
        for method in (0, 1):
            Ms = np.array([scene.model_matrix(v, method, float(t)) for t in ts])
            out += [(AXIS_TIP * Ms[:, :3, i], 7.0 if method == view else 1.5) for i in range(3)]
        for t in (0.0, 1.0):
            Mt = scene.model_matrix(v, view, t)
            out += [(np.array([Mt[:3, 3], Mt[:3, 3] + 0.9 * Mt[:3, i]]), 3.0) for i in range(3)]
    elif v.mode == "normals" and v.show_normals:
        mesh = scene.uv_sphere(16, 8)
        p = ref.transform_points(M, mesh.positions)
        n = mesh.normals @ scene.normal_transform(v, view).T
        n = n / np.linalg.norm(n, axis=-1, keepdims=True)
        out += [(np.array([a, b]), 1.5) for a, b in zip(p, p + 0.3 * n, strict=True)]
    return out


def _overlay_mask(v: Any, view: int, cam, size: tuple[int, int], scale: float) -> np.ndarray:
    """``(h, w)`` bool, top row first: pixels the overlays may cover."""
    w, h = size
    vp = cam.projection(w / max(h, 1)) @ cam.view()
    ys, xs = np.mgrid[0:h, 0:w]
    px, py = xs + 0.5, (h - 1 - ys) + 0.5
    mask = np.zeros((h, w), dtype=bool)
    for pts, width in _strips(v, view, cam):
        c = np.hstack([pts, np.ones((len(pts), 1))]) @ vp.T
        if (c[:, 3] <= 1e-6).any():
            return np.ones((h, w), dtype=bool)  # an overlay reaches behind the eye: trust nothing
        s = (c[:, :2] / c[:, 3:4] + 1.0) * (np.array([w, h]) / 2.0)
        reach = max(width * scale, 1.0) / 2 + 1.5
        for a, b in itertools.pairwise(s):
            lo, hi = np.minimum(a, b) - reach, np.maximum(a, b) + reach
            box = (px >= lo[0]) & (px <= hi[0]) & (py >= lo[1]) & (py <= hi[1])
            if not box.any():
                continue
            ab = b - a
            t = np.clip(((px[box] - a[0]) * ab[0] + (py[box] - a[1]) * ab[1]) / max(float(ab @ ab), 1e-12), 0, 1)
            d = np.hypot(px[box] - a[0] - t * ab[0], py[box] - a[1] - t * ab[1])
            mask[box] |= d <= reach
    if v.show_frames:  # the view-frame gizmo in the bottom-left corner
        g = int(min(w, h) * 0.2)
        if g >= 24:
            mask[h - 6 - g - 2:, :6 + g + 2] = True
    return mask


_CACHE: dict[str, Any] = {}


def view_picture(v: Any, view: int, cam, size: tuple[int, int], scale: float) -> dict[str, Any]:
    """The view's object (and the axis-angle mode's ghost at θ = 0) rasterised with the reference's
    matrices and shaded; ``edge`` face or silhouette boundaries and the overlays."""
    key = repr((sorted((k, str(v[k])) for k in v), view, cam.to_json(), tuple(size), scale))
    if key in _CACHE:
        return _CACHE[key]
    mesh = scene.uv_sphere() if scene.mesh_for(v.mode) == "sphere" else scene.letter_f()
    w, h = size
    vp = cam.projection(w / max(h, 1)) @ cam.view()
    Ms = [scene.model_matrix(v, view)]
    dims = [1.0]
    if v.mode == "axis_angle":
        Ms.insert(0, ref.axis_angle(v.axis, 0.0))
        dims.insert(0, 0.45)
    pos, nrm, col, loc = [], [], [], []
    for M, dim in zip(Ms, dims, strict=True):
        N = scene.normal_transform(v, view) if dim == 1.0 else ref.normal_matrix(M)
        pos.append(ref.transform_points(M, mesh.positions))
        nrm.append(mesh.normals @ N.T)
        col.append(dim * mesh.colors)
        loc.append(mesh.positions)
    world = np.vstack(pos)
    clip = np.hstack([world, np.ones((len(world), 1))]) @ vp.T
    r = rasterize(clip, np.arange(len(world)).reshape(-1, 3), size,
                  {"normal": np.vstack(nrm), "color": np.vstack(col), "local": np.vstack(loc)})
    img = np.empty((h, w, 3))
    img[:] = scene.BACKGROUND
    img[r.covered] = scene.shade(r.attrs["color"][r.covered], r.attrs["normal"][r.covered])
    n_tri = len(mesh.positions) // 3
    if scene.mesh_for(v.mode) == "letter":
        _, face = np.unique(mesh.normals[::3].round(6), axis=0, return_inverse=True)
        face = face.reshape(-1)
        labels = np.where(r.tri_id >= 0, face[np.maximum(r.tri_id, 0) % n_tri] + 100 * (r.tri_id // n_tri), -1)
    else:
        labels = r.covered.astype(np.int8)
    edge = edge_mask(labels) | _overlay_mask(v, view, cam, size, scale)
    out = {"image": img, "raster": r, "edge": edge, "n_tri": n_tri, "ghost": len(Ms) == 2}
    if len(_CACHE) > 6:
        _CACHE.clear()
    _CACHE[key] = out
    return out


def explain_pixel(values: Any, pixel: tuple[int, int], size: tuple[int, int], camera) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    v = values
    w, h = size
    gx, gy = pixel[0] + 0.5, (h - 1 - pixel[1]) + 0.5
    px = (int(pixel[0]), int(pixel[1]))
    views = scene.split((0, 0, w, h), scene.view_count(v.mode))
    hit = [k for k, r in enumerate(views) if r[0] <= gx < r[0] + r[2] and r[1] <= gy < r[1] + r[3]]
    if not hit:
        return Explanation(px, (ExplainStep("between the views: the divider", "", {"RGB": np.asarray(scene.DIVIDER)}),),
                           np.asarray(scene.DIVIDER, float), tolerance=TOLERANCE)
    k = hit[0]
    r = views[k]
    col, row = int(gx - r[0]), r[3] - 1 - int(gy - r[1])
    pic = view_picture(v, k, camera, (r[2], r[3]), h / 540)
    title = scene.VIEW_TITLES[v.mode][k]
    M = scene.model_matrix(v, k)
    steps = [ExplainStep(f"the pixel is in the view '{title}': its model matrix",
                         MATRIX_FORMULA.get((v.mode, k), "M"), {"M": M})]
    edge = bool(pic["edge"][row, col])
    ras = pic["raster"]
    value = pic["image"][row, col]
    if not ras.covered[row, col]:
        steps.append(ExplainStep("no surface covers the pixel's centre: the background", "",
                                 {"RGB": np.asarray(scene.BACKGROUND)}))
        return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)
    tri = int(ras.tri_id[row, col])
    if pic["ghost"] and tri < pic["n_tri"]:
        M = ref.axis_angle(v.axis, 0.0)
        steps.append(ExplainStep("the dimmed F where the rotation started (θ = 0)", r"c = 0.45\,c_{F}", {"M": M}))
    wrong = v.mode == "normals" and k == 1
    N = M[:3, :3] if wrong else ref.normal_matrix(M)
    p = ras.attrs["local"][row, col]
    world = ref.transform_points(M, p[None, :])[0]
    n_world = ras.attrs["normal"][row, col]
    n_hat = n_world / np.linalg.norm(n_world)
    vp = camera.projection(r[2] / max(r[3], 1)) @ camera.view()
    clip = vp @ np.append(world, 1.0)
    ndc = clip[:3] / clip[3]
    L = scene.LIGHT_DIR
    c_obj = ras.attrs["color"][row, col]
    steps += [
        ExplainStep("the surface point under the pixel (local coordinates)", r"p = \sum_i \lambda'_i P_i",
                    {"p": p, "barycentrics λ'": ras.bary[row, col]}),
        ExplainStep("to world space by the model matrix", r"p_{world} = M\,p", {"p_world": world}),
        ExplainStep("the normal by M itself (the mistake: not perpendicular after a non-uniform scale)"
                    if wrong else "the normal by the normal matrix",
                    r"n_{world} = M\,n" if wrong else r"n_{world} = (M^{-1})^T n",
                    {"N": N, "n_world (normalised)": n_hat}),
        ExplainStep("through the camera to the window", r"p_{clip} = P\,B_v\,p_{world},\; "
                    r"x_w = (x_{ndc} + 1)\tfrac{w}{2},\; y_w = (y_{ndc} + 1)\tfrac{h}{2}",
                    {"p_clip": clip, "(x_w, y_w)": (ndc[:2] + 1) * np.array([r[2], r[3]]) / 2}),
        ExplainStep("Lambert's diffuse term with ambient", r"c = c_{obj}\,(k_a + k_d \max(\hat n \cdot L, 0))",
                    {"c_obj": c_obj, "n·L": float(n_hat @ L), "k_a, k_d": (scene.AMBIENT, scene.DIFFUSE), "c": value}),
    ]
    return Explanation(px, tuple(steps), value, tolerance=TOLERANCE, edge=edge)
