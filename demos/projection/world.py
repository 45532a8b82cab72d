"""The projection demo's world view worked on the CPU: the scene through the orbit camera and the
studied camera's frustum, whose corners are the NDC cube's taken back to world space,
``p_world = (P B_v)^{-1} p_ndc`` (then divided by its w), and drawn as ``common/thick_lines.geom``
draws each edge. The grid, the axes, the eye-to-point line (1-px lines) and the two dots are left
out of the comparison (masked); everything else is rasterised together by :mod:`viewer.raster`
with the depth test, as the GPU draws it. No GL.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demos.projection.picture import WORLD_BG, boundary, lines_mask, lit, scene_mesh
from demos.projection.reference import study_matrices
from viewer.camera import OrbitCamera
from viewer.params import Values
from viewer.raster import Raster, rasterize

CAMERA_DEFAULTS = {"yaw": 72.0, "pitch": 26.0, "distance": 13.5, "target": (0.9, 0.3, 1.2)}
NDC_CORNERS = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], dtype=np.float64)
FRUSTUM_EDGES = [(0, 1), (2, 3), (0, 2), (1, 3), (4, 5), (6, 7), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)]
FRUSTUM_COLORS = np.array([(1.0, 0.85, 0.2)] * 8 + [(1.0, 0.6, 0.15)] * 4)  # the last four along depth
AXES = np.array([[[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [0, 1, 0]], [[0, 0, 0], [0, 0, 1]]], dtype=np.float64)


def frustum_corners(values: Values) -> np.ndarray:
    """The frustum's eight corners in world space, ``(8, 3)``: ``(P B_v)^{-1}`` of the NDC cube's corners."""
    m = study_matrices(values)
    inv = np.linalg.inv(m["projection"] @ m["view"])
    h = np.hstack([NDC_CORNERS, np.ones((8, 1))]) @ inv.T
    return h[:, :3] / h[:, 3:4]


def thick_segments(a: np.ndarray, b: np.ndarray, size: tuple[int, int], width: float,
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``common/thick_lines.geom`` for segments with clip-space ends ``a``, ``b`` ``(k, 4)`` in a viewport
    of ``size``: a segment with an end at ``w <= 0`` is not drawn; the others become the quad
    ``s_a - e ± n``, ``s_b + e ± n`` in pixels (``e`` along, ``n`` across, each half the width), each
    corner taken back to clip space with its own end's ``z`` and ``w``. Returns clip corners
    ``(4 k', 4)``, triangles ``(2 k', 3)`` and the index of the segment each quad comes from ``(k',)``."""
    half = 0.5 * np.asarray(size, dtype=np.float64)
    wid = max(float(width), 1.0)
    clip, tris, which = [], [], []
    for i, (ca, cb) in enumerate(zip(np.asarray(a, float), np.asarray(b, float), strict=True)):
        if ca[3] <= 0.0 or cb[3] <= 0.0:
            continue  # behind the eye: not drawn
        sa, sb = ca[:2] / ca[3] * half, cb[:2] / cb[3] * half
        d = sb - sa
        ln = float(np.hypot(*d))
        u = d / ln if ln > 1e-4 else np.array([1.0, 0.0])
        n = np.array([-u[1], u[0]]) * (0.5 * wid)
        e = u * (0.5 * wid)
        k = len(clip)
        for corner, src in ((sa - e + n, ca), (sa - e - n, ca), (sb + e + n, cb), (sb + e - n, cb)):
            clip.append([*(corner / half * src[3]), src[2], src[3]])
        tris += [[k, k + 1, k + 2], [k + 1, k + 3, k + 2]]
        which.append(i)
    return np.asarray(clip, float).reshape(-1, 4), np.asarray(tris, np.int64).reshape(-1, 3), np.asarray(which, int)


@dataclass
class WorldPicture:
    """The world view on the CPU, ``(h, w, …)`` top row first: ``image`` RGB, ``raster`` of the scene's
    triangles followed by the frustum's quads (``tri_id >= n_scene`` is the frustum), ``edge`` the
    boundaries of faces and lines, ``ignore`` the 1-px lines and the dots, ``mvp`` the orbit camera's
    ``P V``."""

    image: np.ndarray
    raster: Raster
    n_scene: int
    edge: np.ndarray
    ignore: np.ndarray
    mvp: np.ndarray


_CACHE: dict[str, WorldPicture] = {}


def world_picture(values: Values, camera: OrbitCamera, size: tuple[int, int], frame_h: int) -> WorldPicture:
    """What the world view of ``size`` shows in a frame ``frame_h`` pixels high (line widths and dot
    sizes follow the frame's height as ``render`` draws them)."""
    key = repr((sorted((k, str(values[k])) for k in values), camera.to_json(), tuple(size), frame_h))
    if key not in _CACHE:
        if len(_CACHE) > 8:
            _CACHE.clear()
        _CACHE[key] = _world_picture(values, camera, size, frame_h)
    return _CACHE[key]


def _world_picture(values: Values, camera: OrbitCamera, size: tuple[int, int], frame_h: int) -> WorldPicture:
    w, h = size
    mvp = camera.projection(w / max(h, 1)) @ camera.view()
    m = study_matrices(values)
    pos, nrm, col = scene_mesh()
    clip = np.hstack([pos, np.ones((len(pos), 1))]) @ (mvp @ m["model"]).T
    normal = nrm @ m["model"][:3, :3].T
    tris = np.arange(len(pos)).reshape(-1, 3)
    n_scene = len(tris)
    colors = lit(normal, col)
    world_point = (m["model"] @ np.append(values.point, 1.0))[:3]
    if values.show_frustum:
        corners = np.hstack([frustum_corners(values), np.ones((8, 1))]) @ mvp.T
        ends = np.array(FRUSTUM_EDGES)
        qc, qt, which = thick_segments(corners[ends[:, 0]], corners[ends[:, 1]], size, 2.0 * frame_h / 540)
        clip = np.vstack([clip, qc])
        tris = np.vstack([tris, qt + len(pos)])
        colors = np.vstack([colors, np.repeat(FRUSTUM_COLORS[which], 4, axis=0)])
    local = np.vstack([pos, np.zeros((len(clip) - len(pos), 3))])  # the local point under a scene pixel
    r = rasterize(clip, tris, size, attributes={"color": colors, "local": local})
    image = np.tile(np.asarray(WORLD_BG, dtype=np.float64), (h, w, 1))
    image[r.covered] = r.attrs["color"][r.covered]
    lines = [_grid(), AXES]
    dots = [(world_point, 13.0 * frame_h / 540)]
    if values.show_frustum:
        lines.append(np.array([[values.eye, world_point]], dtype=np.float64))
        dots.append((np.asarray(values.eye, dtype=np.float64), 12.0 * frame_h / 540))
    ignore = lines_mask(mvp, np.vstack(lines), size, 1.6, r.depth)
    ys, xs = np.mgrid[0:h, 0:w]
    for p, d in dots:
        c = np.append(p, 1.0) @ mvp.T
        if c[3] > 0:
            x, y = (c[:2] / c[3] + 1.0) * (np.array([w, h]) / 2.0)
            ignore |= np.hypot(xs + 0.5 - x, (h - 1 - ys) + 0.5 - y) <= d / 2 + 1.5
    face = np.where(r.tri_id < 0, -1, np.where(r.tri_id < n_scene, r.tri_id // 2, n_scene + (r.tri_id - n_scene) // 2))
    return WorldPicture(image, r, n_scene, boundary(face), ignore, mvp)


def _grid() -> np.ndarray:
    from viewer.draw import grid_lines

    return grid_lines(3.0, 0.5)
