"""The CPU reference of the displayed frame: the view's triangles (CPU positions) rasterised by
:mod:`viewer.raster` into the mesh rect the window draws them in, each filled with the lecture's
two-sided Lambert ``base · (k_a + k_d |n · l|)`` (:func:`reference.shade_faces`).

Shared by the explain inspector (:mod:`demos.meshes.explain`) and the ``frame_*`` checks. With
labels off (as ``cglab shot --no-labels`` and the checks draw) the mesh rect is
:func:`scene.split_rect` with no strip for the live numbers and no colour bar. The overlays the
window draws over the surface (cage, wireframe, boundary and cost edges, dots) and the lecture's
tables are not part of the reference: :func:`overlay_mask` marks the pixels they may cover.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demos.meshes import reference as ref
from demos.meshes import scene

Rect = tuple[int, int, int, int]  # x, y, w, h in view pixels from the top-left


def line_scale(mesh_h: int) -> float:
    """The overlays' width factor ``render`` gives the lines and dots for a mesh view ``mesh_h`` tall."""
    return float(np.clip(mesh_h / 540, 0.35, 2.0))


def view_projection(camera, size: tuple[int, int]) -> np.ndarray:
    """``P · V`` of the orbit camera for a view of ``size`` (the model matrix is the identity)."""
    return camera.projection(size[0] / max(size[1], 1)) @ camera.view()


def _project(vp: np.ndarray, pts: np.ndarray, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """World points ``(n, 3)`` → pixels from the view's top-left ``(n, 2)`` and whether in front."""
    c = np.c_[pts, np.ones(len(pts))] @ vp.T
    w = np.where(np.abs(c[:, 3]) < 1e-9, 1e-9, c[:, 3])
    px = np.stack([(c[:, 0] / w + 1) * 0.5 * size[0], (1 - c[:, 1] / w) * 0.5 * size[1]], axis=1)
    return px, c[:, 3] > 1e-6


def overlay_distance(view: scene.MeshView, vp: np.ndarray, size: tuple[int, int], xs: np.ndarray,
                     ys: np.ndarray) -> np.ndarray:
    """For pixel centres ``(xs, ys)`` (view pixels from the top-left, any shape), the largest
    ``reach − distance`` over the drawn segments and dots (> 0: an overlay may cover the pixel)."""
    scale = line_scale(size[1])
    p = np.stack([np.asarray(xs, float), np.asarray(ys, float)], -1)[..., None, :]
    out = np.full(np.shape(xs), -np.inf)
    for segs, _colors, width in view.segments:
        if not len(segs):
            continue
        ends, front = _project(vp, np.asarray(segs, float).reshape(-1, 3), size)
        ends = ends.reshape(-1, 2, 2)[front.reshape(-1, 2).all(axis=1)]
        for chunk in np.array_split(ends, max(1, len(ends) // 64)):
            a, b = chunk[:, 0], chunk[:, 1]
            ab = b - a
            t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
            d = np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=-1, initial=np.inf)
            out = np.maximum(out, 0.5 * width * scale + 1.5 - d)
    for pts, _colors, size_px in view.points:
        if not len(pts):
            continue
        centres, front = _project(vp, np.asarray(pts, float), size)
        centres = centres[front]
        for chunk in np.array_split(centres, max(1, len(centres) // 64)):
            d = np.linalg.norm(p - chunk, axis=-1).min(axis=-1, initial=np.inf)
            out = np.maximum(out, 0.5 * size_px * scale + 1.5 - d)
    return out


@dataclass
class FrameReference:
    """``image`` (h, w, 3) in [0, 1], top row first; ``edge`` (triangle boundaries), ``ignore``
    (overlays and tables); the mesh ``rect``, its ``raster`` and ``vp``; ``colors`` per triangle."""

    image: np.ndarray
    edge: np.ndarray
    ignore: np.ndarray
    rect: Rect
    raster: object
    vp: np.ndarray
    colors: np.ndarray
    view: scene.MeshView


def mesh_raster(view: scene.MeshView, vp: np.ndarray, size: tuple[int, int]):
    """The view's triangles (CPU positions) through ``vp`` into ``size``: a :class:`viewer.raster.Raster`."""
    from viewer.raster import rasterize

    clip = np.c_[view.vertices, np.ones(len(view.vertices))] @ vp.T
    return rasterize(clip, view.triangles, size)


def triangle_shades(view: scene.MeshView, camera) -> np.ndarray:
    """``(t, 3)`` the colour of every triangle: ``base · (k_a + k_d |n · l|)`` clamped to [0, 1]."""
    return ref.shade_faces(ref.face_normals(view.vertices, view.triangles), scene.triangle_colors(view),
                           ref.light_direction(camera.eye, camera.view()))


def frame_reference(values, size: tuple[int, int], camera, rect: Rect | None = None,
                    overlays: bool = True) -> FrameReference:
    """The CPU's frame of ``values`` at ``size`` (labels off unless ``rect`` gives the mesh rect)."""
    from viewer.compare import edge_mask

    w, h = size
    mesh, table = scene.split_rect(w, h, values.mode, 0)
    rect = rect or mesh
    mx, my, mw, mh = rect
    view = scene.build_view(values)
    vp = view_projection(camera, (mw, mh))
    raster = mesh_raster(view, vp, (mw, mh))
    colors = triangle_shades(view, camera)
    img = np.empty((h, w, 3))
    img[:] = ref.BACKGROUND
    sub = np.empty((mh, mw, 3))
    sub[:] = ref.BACKGROUND
    sub[raster.covered] = colors[raster.tri_id[raster.covered]]
    img[my:my + mh, mx:mx + mw] = sub
    edge = np.zeros((h, w), bool)
    edge[my:my + mh, mx:mx + mw] = edge_mask(raster.tri_id)
    ignore = np.zeros((h, w), bool)
    if table is not None:
        tx, ty, tw, th = table
        ignore[ty:ty + th, tx:tx + tw] = True
    if overlays:
        yy, xx = np.mgrid[0:mh, 0:mw] + 0.5
        ignore[my:my + mh, mx:mx + mw] |= overlay_distance(view, vp, (mw, mh), xx, yy) > 0
    return FrameReference(img, edge, ignore, rect, raster, vp, colors, view)
