"""What the surface view of the bezier demo shows, on the CPU (no GL): the bicubic surface meshed on
the ``(N + 1)²`` grid, rasterised by :mod:`viewer.raster` (depth test, perspective-correct normals
and ``(u, v)``), shaded as ``surface.frag`` does:

.. math:: c = c_{side}\\,(0.25 + 0.75\\,|\\hat n \\cdot \\hat l|), \\qquad
          c' = \\mathrm{mix}(c, c_{line}, 0.7\\,\\ell),

with :math:`c_{side}` the front (counter-clockwise on screen) or back colour and :math:`\\ell` the
iso-parameter line factor :math:`1 - \\mathrm{clamp}(\\min(f_u, f_v) - \\tfrac12, 0, 1)`,
:math:`f = \\min(\\{g\\}, 1 - \\{g\\}) / \\mathrm{fwidth}(g)`, :math:`g = N (u, v)`. The GPU's
``fwidth`` (per 2 × 2 quad) is estimated from neighbouring pixels, so only pixels clearly on a line
(:math:`\\ell = 1`) or clearly off (:math:`\\ell = 0`) are compared; the silhouette, the net's
lines and points and the floor grid drawn over the surface are ignored.
"""

from __future__ import annotations

import numpy as np

from demos.bezier import reference as cpu
from demos.bezier import scene
from demos.bezier.overlays import BACKGROUND
from viewer.camera import OrbitCamera
from viewer.draw import grid_lines
from viewer.params import Values
from viewer.raster import rasterize

FRONT = np.array([0.95, 0.6, 0.25])
BACK = np.array([0.35, 0.55, 0.9])
LINE = np.array([0.08, 0.08, 0.1])
AA_PX = 1.5


def _segment_mask(a: np.ndarray, b: np.ndarray, reach: float, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Pixel centres within ``reach`` pixels of the segments ``a b`` ``(k, 2)`` (window pixels)."""
    hit = np.zeros(px.shape, dtype=bool)
    for p, q in zip(a, b, strict=True):
        d = q - p
        t = np.clip(((px - p[0]) * d[0] + (py - p[1]) * d[1]) / max(float(d @ d), 1e-12), 0.0, 1.0)
        hit |= np.hypot(px - p[0] - t * d[0], py - p[1] - t * d[1]) < reach
    return hit


def _window(mvp: np.ndarray, pts: np.ndarray, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """World points ``(k, 3)`` to window pixels ``(k, 2)`` (GL origin) and their clip ``w``."""
    c = np.hstack([pts, np.ones((len(pts), 1))]) @ mvp.T
    ndc = c[:, :2] / c[:, 3:4]
    return (ndc + 1.0) * 0.5 * np.asarray(size, dtype=np.float64), c[:, 3]


def _near_clipped(mvp: np.ndarray, segs: np.ndarray, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """1-pixel GL lines ``(k, 2, 3)`` clipped to the near plane (:math:`z_c + w_c \\ge 0`) as GL clips
    them, in window pixels: the two ends ``(m, 2)`` each."""
    c = np.concatenate([segs, np.ones((*segs.shape[:2], 1))], axis=-1) @ mvp.T
    d = c[..., 2] + c[..., 3]  # >= 0 inside the near plane
    keep = (d[:, 0] >= 0) | (d[:, 1] >= 0)
    c, d = c[keep], d[keep]
    t = np.clip(d[:, 0] / np.where(d[:, 0] != d[:, 1], d[:, 0] - d[:, 1], 1.0), 0.0, 1.0)[:, None]
    inside0, inside1 = d[:, 0] >= 0, d[:, 1] >= 0
    cut = c[:, 0] + t * (c[:, 1] - c[:, 0])
    c0 = np.where(inside0[:, None], c[:, 0], cut)
    c1 = np.where(inside1[:, None], c[:, 1], cut)
    half = 0.5 * np.asarray(size, dtype=np.float64)

    def win(q: np.ndarray) -> np.ndarray:
        return (q[:, :2] / np.maximum(q[:, 3:4], 1e-9) + 1.0) * half

    return win(c0), win(c1)


def displayed_surface(values: Values, size: tuple[int, int], camera: OrbitCamera) -> dict[str, np.ndarray]:
    """The view's expected pixels ``(h, w, 3)`` (top row first) and the pixels to ignore."""
    w, h = size
    n = int(values.mesh_uv)
    net = scene.effective_net(values)
    uv = scene.surface_grid(n)
    pos = cpu.bezier_surface(net, uv[:, 0], uv[:, 1])
    normal = cpu.surface_normal(net, uv[:, 0], uv[:, 1])
    mvp = camera.projection(w / max(h, 1)) @ camera.view()
    clip = np.hstack([pos, np.ones((len(pos), 1))]) @ mvp.T
    tris = scene.grid_triangles(n)
    r = rasterize(clip, tris, size, {"normal": normal, "uv": uv}, perspective_correct=True)
    win, _ = _window(mvp, pos, size)
    a, b, c = win[tris[:, 0]], win[tris[:, 1]], win[tris[:, 2]]
    front = ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])) > 0
    eye = camera.eye - np.asarray(camera.target)
    light = eye / max(np.linalg.norm(eye), 1e-9) + np.array([0.3, 0.8, 0.2])
    light /= np.linalg.norm(light)
    nrm = r.attrs["normal"]
    nrm = nrm / np.maximum(np.linalg.norm(nrm, axis=-1, keepdims=True), 1e-300)
    base = np.where(front[np.maximum(r.tri_id, 0)][..., None], FRONT, BACK)
    colour = base * (0.25 + 0.75 * np.abs(nrm @ light))[..., None]
    g = r.attrs["uv"] * n
    dist = np.minimum(g - np.floor(g), np.ceil(g) - g)  # to the nearest iso-line, in grid units
    gx = np.abs(np.diff(g, axis=1, append=g[:, -1:]))
    gy = np.abs(np.diff(g, axis=0, append=g[-1:]))
    fw = np.maximum(gx, np.roll(gx, 1, axis=1)) + np.maximum(gy, np.roll(gy, 1, axis=0))  # ≥ the GPU's fwidth
    fw_low = 0.5 * (gx + gy)
    on_line = (dist.min(axis=-1) < 0.25 * fw_low.min(axis=-1))
    off_line = (dist / np.maximum(fw, 1e-9)).min(axis=-1) > 2.0
    colour = np.where(on_line[..., None], colour + (LINE - colour) * 0.7, colour)
    image = np.where(r.covered[..., None], colour, np.asarray(BACKGROUND))
    cov = r.covered
    edge = cov & ~(np.roll(cov, 1, 0) & np.roll(cov, -1, 0) & np.roll(cov, 1, 1) & np.roll(cov, -1, 1))
    ignore = ~cov | edge | ~(on_line | off_line)
    rows, cols = np.mgrid[0:h, 0:w]
    px, py = cols + 0.5, (h - 1 - rows) + 0.5
    segs = [[net[i, j], net[i, j + 1]] for i in range(4) for j in range(3)]
    segs += [[net[i, j], net[i + 1, j]] for i in range(3) for j in range(4)]
    s = np.asarray(segs).reshape(-1, 3)
    sw, sz = _window(mvp, s, size)
    drawn = (sz[0::2] > 0) & (sz[1::2] > 0)  # thick_lines.geom drops a segment with an end behind the eye
    scale = scene.view_scale(size)
    ignore |= _segment_mask(sw[0::2][drawn], sw[1::2][drawn], 1.0 * scale + AA_PX, px, py)
    dots, dz = _window(mvp, net.reshape(16, 3), size)
    for q in dots[dz > 0]:
        ignore |= np.hypot(px - q[0], py - q[1]) < 9.5 * scale + AA_PX
    a, b = _near_clipped(mvp, grid_lines(2.0, 0.5, y=-0.9).reshape(-1, 2, 3), size)
    ignore |= _segment_mask(a, b, 0.5 + AA_PX, px, py)
    return {"image": image, "ignore": ignore}
