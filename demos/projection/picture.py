"""What the projection demo's frame shows, worked on the CPU: the layout of its sub-views, the inset
"what the camera sees" through the studied camera, and the depth-precision curve.

The inset is the scene taken through the lecture's pipeline (``clip = P B_v M p``, then
``ndc = clip.xyz / clip.w`` and the viewport of the inset) and rasterised by the shared software
rasteriser :mod:`viewer.raster` (edge functions, depth test, perspective-correct barycentrics);
each fragment is lit as ``shaders/projection/scene.frag`` lights it. The curve is the polyline
``(d, z_w(d))``, ``z_w = (z_ndc + 1)/2``, drawn as the quads ``common/thick_lines.geom`` makes of
each segment (width ``u_width`` pixels, square caps of half the width). No GL.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demos.projection.reference import SCENE_CUBES, cube_triangles, study_lrbt, study_matrices
from viewer.params import Values
from viewer.raster import Raster, rasterize

Rect = tuple[int, int, int, int]

WORLD_BG = (0.11, 0.12, 0.15)  # the world view's clear colour
SIDE_BG = (0.06, 0.06, 0.08)  # the right (or lower) column's clear colour, behind the plot
INSET_BG = (0.16, 0.17, 0.21)  # the inset's clear colour
MARKER_COLOR = (1.0, 0.85, 0.1)  # the followed point in the inset (marker.frag, u_encode_id = 0)
MARKER_SIZE = 11.0  # px: the inset marker's gl_PointSize
CURVE_COLOR = (0.35, 0.8, 1.0)  # depth_plot.vert's v_color
CURVE_SAMPLES = 256  # vertices of the curve's line strip (in_t = 0..1)
KEY = np.array([0.5, 0.9, 0.4]) / np.linalg.norm([0.5, 0.9, 0.4])  # scene.frag's two fixed lights
FILL = np.array([-0.6, 0.3, -0.5]) / np.linalg.norm([-0.6, 0.3, -0.5])


def sized(rect: Rect, h: int) -> Rect:
    """``rect`` with the same top-left corner and height ``h``: :class:`~viewer.labels.Labels` sizes
    text by the rect's height, so the words of a small sub-view get the whole frame's size."""
    return (rect[0], rect[1] + rect[3] - h, rect[2], h)


def view_layout(rect: Rect, show_plot: bool) -> tuple[Rect, Rect, Rect, Rect]:
    """``(world, side, inset_area, plot_area)`` rectangles (GL's bottom-left origin) inside ``rect``.

    A wide view puts the world view on the left (62 %) and the inset above the plot on the right;
    a tall one (the window between its panels) puts the world view on top and the inset beside
    the plot below it, so the camera's picture keeps a useful size either way. ``plot_area`` holds
    the plot with its title, ticks and axis names.
    """
    x0, y0, w, h = rect
    if w >= 1.2 * h:
        ww = int(w * 0.62)
        world, side = (x0, y0, ww, h), (x0 + ww, y0, w - ww, h)
        inset = (x0 + ww, y0 + h // 2, w - ww, h - h // 2) if show_plot else side
        plot = (x0 + ww, y0, w - ww, h // 2)
    else:
        hb = int(h * 0.42)
        world, side = (x0, y0 + hb, w, h - hb), (x0, y0, w, hb)
        inset = (x0, y0, w // 2, hb) if show_plot else side
        plot = (x0 + w // 2, y0, w - w // 2, hb)
    return world, side, inset, plot


def inset_rect(values: Values, inset_area: Rect, title_h: int = 0) -> Rect:
    """The studied camera's picture: its own aspect ``(r - l)/(t - b)``, centred in ``inset_area``
    under a title ``title_h`` pixels high, 8 px of margin each side."""
    l, r, b, t = study_lrbt(values)
    aspect = (r - l) / (t - b) if (r > l and t > b) else 1.0
    ax, ay, aw, ah = inset_area
    ah = max(ah - title_h + 8, 1)
    iw, ih = max(aw - 16, 1), max(ah - 16, 1)
    iw, ih = (iw, max(int(iw / aspect), 1)) if iw / aspect <= ih else (max(int(ih * aspect), 1), ih)
    return (ax + (aw - iw) // 2, ay + (ah - ih) // 2, iw, ih)


def plot_rect(plot_area: Rect, frame_h: int, title_h: int = 0, line: int = 2, left: int = 8) -> Rect:
    """The depth plot's axes rectangle inside ``plot_area``: ``left`` px for the tick numbers, a title
    ``title_h`` and a text ``line`` high above, two lines of tick numbers and axis name below
    (without labels: ``line`` 2 and ``left`` 8, small margins)."""
    area = sized(plot_area, frame_h)
    area_h = plot_area[3]
    top = title_h + line + 6
    bottom = area[1] + area[3] - area_h
    return (area[0] + left, bottom + 2 * line + 6, area[2] - left - 16, area_h - top - 2 * line - 6)


def plot_limits(values: Values) -> tuple[tuple[float, float], tuple[float, float]]:
    """The plot's ``(xlim, ylim)``: eye distance ``d`` in ``[-0.02 f, 1.02 f]``, ``z_w`` in ``[-0.05, 1.05]``."""
    far = max(values.far, values.near * 1.0001)
    return (-0.02 * far, 1.02 * far), (-0.05, 1.05)


# --- the inset ----------------------------------------------------------------------------------

def scene_mesh() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The scene's vertices as drawn: positions ``(n, 3)``, normals ``(n, 3)``, colours ``(n, 3)`` float64
    (every three rows a triangle, in draw order)."""
    rows = np.vstack([cube_triangles(*c) for c in SCENE_CUBES]).astype(np.float64)
    return rows[:, :3], rows[:, 3:6], rows[:, 6:9]


def lit(normal: np.ndarray, color: np.ndarray) -> np.ndarray:
    """scene.frag's backdrop lighting: ``c (0.25 + 0.65 max(n·K, 0) + 0.2 max(n·F, 0))``, ``n`` normalised."""
    n = normal / np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-30)
    key = np.maximum(n @ KEY, 0.0)
    fill = np.maximum(n @ FILL, 0.0)
    return color * (0.25 + 0.65 * key + 0.2 * fill)[..., None]


@dataclass
class InsetPicture:
    """The inset on the CPU (arrays top row first, ``(ih, iw, …)``): ``image`` RGB, ``raster`` the
    scene's :class:`~viewer.raster.Raster` (``attrs["local"]`` the local point under each pixel),
    ``edge`` the boundaries of the cubes' faces (two triangles each), ``ignore`` pixels under the
    grid's 1-px lines, ``marker`` the followed point's window position in the inset (x, y, z_w; y up)
    or ``None`` when clipped."""

    image: np.ndarray
    raster: Raster
    edge: np.ndarray
    ignore: np.ndarray
    marker: np.ndarray | None


def segment_distance(px: np.ndarray, py: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from pixel centres ``(px, py)`` to the 2D segment ``a b``."""
    return _segment(px, py, a, b)[0]


def _segment(px: np.ndarray, py: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distance to the segment ``a b`` and the parameter ``t`` in [0, 1] of the nearest point."""
    ab = b - a
    t = np.clip(((px - a[0]) * ab[0] + (py - a[1]) * ab[1]) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    return np.hypot(px - (a[0] + t * ab[0]), py - (a[1] + t * ab[1])), t


def lines_mask(mvp: np.ndarray, segments: np.ndarray, size: tuple[int, int], reach: float,
               depth: np.ndarray | None = None) -> np.ndarray:
    """``(h, w)`` bool, top row first: pixels within ``reach`` px of any of the ``(k, 2, 3)`` world
    ``segments`` seen through ``mvp`` (each clipped to ``w > 0`` first, so nothing behind the eye)
    and, given the scene's window ``depth`` ``(h, w)``, not behind it (window depth is affine in
    screen space along a line, so ``z_w = z_a + t (z_b - z_a)``)."""
    w, h = size
    ys, xs = np.mgrid[0:h, 0:w]
    px, py = xs + 0.5, (h - 1 - ys) + 0.5
    mask = np.zeros((h, w), dtype=bool)
    for seg in np.asarray(segments, dtype=np.float64):
        c = np.hstack([seg, np.ones((2, 1))]) @ np.asarray(mvp, dtype=np.float64).T
        wa, wb = c[0, 3], c[1, 3]
        eps = 1e-6
        if wa <= eps and wb <= eps:
            continue
        if wa <= eps or wb <= eps:  # cut where w = eps
            s = (eps - wa) / (wb - wa)
            cut = c[0] + s * (c[1] - c[0])
            c = np.array([cut, c[1]]) if wa <= eps else np.array([c[0], cut])
        ndc = c[:, :3] / c[:, 3:4]
        ends = (ndc[:, :2] + 1.0) * (np.array([w, h]) / 2.0)
        dist, t = _segment(px, py, ends[0], ends[1])
        near = dist <= reach
        if depth is not None:
            z = 0.5 * (ndc[0, 2] + t * (ndc[1, 2] - ndc[0, 2])) + 0.5
            near &= z <= depth + 2e-3
        mask |= near
    return mask


def boundary(ids: np.ndarray) -> np.ndarray:
    """``(h, w)`` bool: pixels whose id differs from one of their 8 neighbours (or that sit on the border)."""
    p = np.pad(ids, 1, mode="edge")
    h, w = ids.shape
    out = np.zeros(ids.shape, dtype=bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            out |= p[1 + dy:1 + dy + h, 1 + dx:1 + dx + w] != ids
    return out


_CACHE: dict[str, InsetPicture] = {}


def inset_picture(values: Values, size: tuple[int, int]) -> InsetPicture:
    """What the inset of ``size`` (w, h) shows: the scene through ``P B_v M``, lit, on the inset's
    background; the grid's lines (CPU matrices, 1 px) are masked out, the marker drawn over all."""
    key = repr((sorted((k, str(values[k])) for k in values), tuple(size)))
    if key in _CACHE:
        return _CACHE[key]
    from viewer.draw import grid_lines

    m = study_matrices(values)
    pos, nrm, col = scene_mesh()
    local = np.hstack([pos, np.ones((len(pos), 1))])
    clip = local @ (m["projection"] @ m["view"] @ m["model"]).T
    normal = nrm @ m["model"][:3, :3].T  # v_normal = mat3(model) n
    r = rasterize(clip, np.arange(len(pos)).reshape(-1, 3), size,
                  attributes={"color": col, "normal": normal, "local": pos})
    image = np.tile(np.asarray(INSET_BG, dtype=np.float64), (size[1], size[0], 1))
    cov = r.covered
    image[cov] = lit(r.attrs["normal"][cov], r.attrs["color"][cov])
    study_vp = m["projection"] @ m["view"]
    ignore = lines_mask(study_vp, grid_lines(3.0, 0.5), size, 1.6, r.depth)
    marker = None
    pc = np.append(values.point, 1.0) @ (m["projection"] @ m["view"] @ m["model"]).T
    if pc[3] > 0 and np.all(np.abs(pc[:3]) <= pc[3]):
        ndc = pc[:3] / pc[3]
        marker = np.array([(ndc[0] + 1) * size[0] / 2, (ndc[1] + 1) * size[1] / 2, (ndc[2] + 1) / 2])
        ys, xs = np.mgrid[0:size[1], 0:size[0]]
        dist = np.hypot(xs + 0.5 - marker[0], (size[1] - 1 - ys) + 0.5 - marker[1])
        image[dist <= MARKER_SIZE / 2 - 1.5] = MARKER_COLOR
        ignore |= (dist > MARKER_SIZE / 2 - 1.5) & (dist <= MARKER_SIZE / 2 + 1.5)
        ignore[dist <= MARKER_SIZE / 2 - 1.5] = False
    pic = InsetPicture(image, r, boundary(np.where(r.tri_id >= 0, r.tri_id // 2, -1)), ignore, marker)
    if len(_CACHE) > 8:
        _CACHE.clear()
    _CACHE[key] = pic
    return pic


# --- the depth plot -----------------------------------------------------------------------------

def window_depth(values: Values, d: np.ndarray) -> np.ndarray:
    """``z_w = (z_ndc + 1)/2`` of the eye-space point ``(0, 0, -d)`` through the studied ``P``."""
    proj = study_matrices(values)["projection"]
    d = np.asarray(d, dtype=np.float64)
    c = np.stack([np.zeros_like(d), np.zeros_like(d), -d, np.ones_like(d)], axis=-1) @ proj.T
    return 0.5 * c[..., 2] / c[..., 3] + 0.5


def thick_strip(points: np.ndarray, size: tuple[int, int], width: float) -> tuple[np.ndarray, np.ndarray]:
    """``common/thick_lines.geom`` on the CPU for a strip of ``(k, 2)`` NDC points in a viewport of
    ``size``: each segment ``a b`` becomes the quad ``a - e ± n``, ``b + e ± n`` (``e`` along the
    segment, ``n`` across it, each half of ``max(width, 1)`` pixels). Returns clip positions
    ``(4 (k-1), 4)`` and triangles ``(2 (k-1), 3)`` (the strip's two triangles per quad)."""
    half = 0.5 * np.asarray(size, dtype=np.float64)
    s = np.asarray(points, dtype=np.float64) * half
    wid = max(float(width), 1.0)
    clip, tris = [], []
    for i in range(len(s) - 1):
        sa, sb = s[i], s[i + 1]
        d = sb - sa
        ln = float(np.hypot(*d))
        u = d / ln if ln > 1e-4 else np.array([1.0, 0.0])
        n = np.array([-u[1], u[0]]) * (0.5 * wid)
        e = u * (0.5 * wid)
        for c in (sa - e + n, sa - e - n, sb + e + n, sb + e - n):
            clip.append([*(c / half), 0.0, 1.0])
        k = 4 * i
        tris += [[k, k + 1, k + 2], [k + 1, k + 3, k + 2]]
    return np.asarray(clip), np.asarray(tris, dtype=np.int64)


def curve_points(values: Values) -> np.ndarray:
    """``(CURVE_SAMPLES, 2)`` NDC points of the curve in the plot rectangle: ``d = mix(n, f, t)``,
    ``(d, z_w(d))`` mapped by the plot's limits."""
    n, far = values.near, max(values.far, values.near * 1.0001)
    d = n + (far - n) * np.linspace(0.0, 1.0, CURVE_SAMPLES)
    (x0, x1), (y0, y1) = plot_limits(values)
    zw = window_depth(values, d)
    return np.stack([2 * (d - x0) / (x1 - x0) - 1, 2 * (zw - y0) / (y1 - y0) - 1], axis=-1)


def curve_coverage(values: Values, rect_size: tuple[int, int], width: float) -> np.ndarray:
    """``(h, w)`` bool, top row first: the pixels of the plot rectangle the curve covers."""
    clip, tris = thick_strip(curve_points(values), rect_size, width)
    return rasterize(clip, tris, rect_size).covered
