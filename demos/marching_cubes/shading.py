"""The CPU reference of the 3D views (``mesh.vert`` → ``mesh.geom`` → ``mesh.frag``): the
marching-cubes triangles rasterised with :func:`viewer.raster.rasterize`, each shaded flat with
two-sided Lambert plus ambient, and the optional wireframe overlay.

Lecture (illumination, Lambert's law): ``I = k_a + k_d max(N · L, 0)`` times the surface colour,
with ``N`` the face normal ``(b − a) × (c − a) / |…|`` — the table winds triangles counter-clockwise
seen from where ``f > iso``, so ``N`` points along ``∇f``, out of the surface. A back face (the
inside of the surface, seen through a hole or a cut) is drawn blue with ``N`` flipped.

Wireframe: with ``λ`` the (perspective-correct) barycentrics of the pixel,
``a = smoothstep(0, fwidth(λ) · line_px, λ)`` per coordinate, ``edge = 1 − min(a)`` and
``c = mix(c, WIRE, edge)``; ``fwidth = |∂λ/∂x| + |∂λ/∂y|`` is taken, as the GPU does, as the
difference to the neighbouring pixel of the same 2 × 2 quad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

OUTSIDE_COLOR = np.array([0.95, 0.62, 0.28])  # front faces: the outside of the surface
INSIDE_COLOR = np.array([0.35, 0.55, 0.95])   # back faces: its inside
K_A, K_D = 0.25, 0.75                         # ambient and diffuse weights
LIGHT_DIR = np.array([0.4, 0.8, 0.45])        # L before normalising (world space, a head light above)
WIRE_COLOR = np.array([0.08, 0.08, 0.10])


def face_normals(tris: np.ndarray) -> np.ndarray:
    """``N = (b − a) × (c − a) / |(b − a) × (c − a)|`` of triangles ``(t, 3, 3)``: ``(t, 3)`` float64."""
    t = np.asarray(tris, dtype=np.float64)
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def front_facing(clip: np.ndarray) -> np.ndarray:
    """Triangles ``(t, 3, 4)`` in clip space: True where counter-clockwise in window space (GL's front)."""
    ndc = clip[..., :2] / clip[..., 3:4]
    e1, e2 = ndc[:, 1] - ndc[:, 0], ndc[:, 2] - ndc[:, 0]
    return e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] > 0


def lambert(normals: np.ndarray, front: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two-sided Lambert + ambient per triangle: ``(N·L, diffuse, colour)``, ``N`` flipped on back faces.

    ``c = base (k_a + k_d max(N · L, 0))``, ``base`` the outside (front) or inside (back) colour.
    """
    light = LIGHT_DIR / np.linalg.norm(LIGHT_DIR)
    n = np.where(front[:, None], normals, -normals)
    ndotl = n @ light
    diffuse = np.maximum(ndotl, 0.0)
    base = np.where(front[:, None], OUTSIDE_COLOR, INSIDE_COLOR)
    return ndotl, diffuse, base * (K_A + K_D * diffuse)[:, None]


def line_px(height: int, case_view: bool = False) -> float:
    """The wireframe's width in pixels for a 3D view ``height`` pixels tall (what ``render`` passes)."""
    return max(1.0, (1.5 if case_view else 1.2) * height / 540)


@dataclass
class MeshView:
    """One 3D view of a mesh: ``raster`` (tri ids, barycentrics), per triangle ``clip`` (t, 3, 4),
    ``front``, ``color``; ``image`` (h, w, 3) top row first (``background`` where empty)."""

    raster: object
    clip: np.ndarray
    front: np.ndarray
    color: np.ndarray
    image: np.ndarray


def perspective_bary(clip: np.ndarray, size: tuple[int, int], x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Perspective-correct barycentrics ``λ'_i = (λ_i / w_i) / Σ_j λ_j / w_j`` of triangles
    ``clip (p, 3, 4)`` at window points ``x, y (p, k)`` (GL's y up, in the view's pixels): ``(p, k, 3)``.
    ``λ_i`` are the screen-space ones (the lecture's ``A_i / A``)."""
    w, h = size
    ndc = clip[..., :2] / clip[..., 3:4]
    wx, wy = (ndc[..., 0] + 1) * w / 2, (ndc[..., 1] + 1) * h / 2          # (p, 3)
    x0, x1, x2 = (wx[:, i:i + 1] for i in range(3))
    y0, y1, y2 = (wy[:, i:i + 1] for i in range(3))
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    lam = np.stack([((x1 - x) * (y2 - y) - (x2 - x) * (y1 - y)) / area,
                    ((x2 - x) * (y0 - y) - (x0 - x) * (y2 - y)) / area,
                    ((x0 - x) * (y1 - y) - (x1 - x) * (y0 - y)) / area], axis=-1)
    q = lam / clip[:, None, :, 3]
    return q / q.sum(axis=-1, keepdims=True)


def wire_edge(clip: np.ndarray, size: tuple[int, int], origin: tuple[int, int], col: np.ndarray,
              row: np.ndarray, width_px: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The wireframe's ``edge`` weight at pixels ``(col, row)`` ``(p,)`` (top row first) of triangles
    ``clip (p, 3, 4)``, in a view whose bottom-left sits at ``origin`` in the framebuffer:
    ``(edge (p,), λ' (p, 3), fwidth(λ') (p, 3))``.

    ``fwidth`` as the GPU takes it: differences across the pixel's 2 × 2 quad, which is aligned to
    the framebuffer (so ``origin`` matters), ``|λ(x_1) − λ(x_0)| + |λ(y_1) − λ(y_0)|``."""
    h = size[1]
    gx, gy = np.asarray(col), h - 1 - np.asarray(row)          # window pixel, y up
    fx, fy = origin[0] + gx, origin[1] + gy                     # framebuffer pixel
    qx, qy = fx - (fx & 1) - origin[0], fy - (fy & 1) - origin[1]  # the quad's first pixel (view coords)
    px = np.stack([gx + 0.5, qx + 0.5, qx + 1.5, gx + 0.5, gx + 0.5], axis=1)
    py = np.stack([gy + 0.5, gy + 0.5, gy + 0.5, qy + 0.5, qy + 1.5], axis=1)
    lam = perspective_bary(clip, size, px, py)                  # (p, 5, 3)
    d = np.abs(lam[:, 2] - lam[:, 1]) + np.abs(lam[:, 4] - lam[:, 3])
    t = np.clip(lam[:, 0] / np.maximum(d * width_px, 1e-300), 0.0, 1.0)
    a = t * t * (3.0 - 2.0 * t)
    return 1.0 - a.min(axis=1), lam[:, 0], d


def mesh_view(tris: np.ndarray, mvp: np.ndarray, size: tuple[int, int], background,
              wireframe: bool = False, width_px: float = 1.0, origin: tuple[int, int] = (0, 0)) -> MeshView:
    """Rasterise triangles ``(t, 3, 3)`` through ``mvp`` into a view of ``size`` and shade each pixel
    as ``mesh.frag`` does (flat two-sided Lambert, optional wireframe)."""
    from viewer.raster import rasterize

    tris = np.asarray(tris, dtype=np.float64).reshape(-1, 3, 3)
    clip = (np.c_[tris.reshape(-1, 3), np.ones(3 * len(tris))] @ np.asarray(mvp, dtype=np.float64).T)
    raster = rasterize(clip, np.arange(3 * len(tris)).reshape(-1, 3), size)
    clip = clip.reshape(-1, 3, 4)
    front = front_facing(clip) if len(tris) else np.zeros(0, bool)
    color = lambert(face_normals(tris), front)[2] if len(tris) else np.zeros((0, 3))
    img = np.empty((size[1], size[0], 3))
    img[:] = background
    cov = raster.covered
    img[cov] = color[raster.tri_id[cov]]
    if wireframe and cov.any():
        rows, cols = np.nonzero(cov)
        edge = wire_edge(clip[raster.tri_id[rows, cols]], size, origin, cols, rows, width_px)[0]
        img[rows, cols] += (WIRE_COLOR - img[rows, cols]) * edge[:, None]
    return MeshView(raster, clip, front, color, img)
