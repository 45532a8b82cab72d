"""The CPU reference of the displayed frame's two GPU panels, at the place the window draws them
(:func:`scene.layout`): the chromaticity diagram's fill (``diagram.frag``) and the HDR panel
(``quad.vert`` + ``hdr.frag``), per pixel centre; shared by the explain inspector and the
``frame_*`` checks.

- Diagram: the pixel centre's chromaticity ``t = (p − rect.xy)/rect.wh``,
  ``(x, y) = mix(range, t)``, then :func:`reference.diagram_color`; inside the locus polygon only.
- HDR: the scene texture sampled as ``GL_LINEAR`` with ``CLAMP_TO_EDGE`` at the pixel centre's
  ``uv`` (:func:`viewer.textures.sample_bilinear` on clamped ``uv``), then exposure, tone map and
  the sRGB transfer function; the zebra stripes by the pixel's place in the panel.

Lines and dots drawn over the fill (locus outline and tails, Planckian locus, gamut triangles,
white points, the spectra's chromaticities, the fit comparison) are not reproduced:
:func:`diagram_overlay` gives the pixels they may cover.
"""

from __future__ import annotations

import numpy as np

from demos.color import reference as ref
from demos.color.scene import (
    XY_RANGE,
    Rect,
    comparison_geometry,
    layout,
    locus_fan,
    spectra_xyz,
    static_geometry,
    text_scale,
)


def frame_layout(size: tuple[int, int], scale: float = 1.0):
    """The panels as ``render`` lays them out for a view of ``size`` (GL rects from its bottom-left)."""
    return layout(size, text_scale(size, scale))


def plot_xy(rect: Rect, gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """Chromaticity ``(..., 2)`` at window points ``(gx, gy)`` (GL's y up) of the diagram plot ``rect``."""
    x0, x1, y0, y1 = XY_RANGE
    tx, ty = (np.asarray(gx, float) - rect[0]) / rect[2], (np.asarray(gy, float) - rect[1]) / rect[3]
    return np.stack([x0 + tx * (x1 - x0), y0 + ty * (y1 - y0)], axis=-1)


def inside_locus(values, xy: np.ndarray) -> np.ndarray:
    """Where ``xy`` lies inside the filled locus polygon of the observer (the fan the fill draws)."""
    poly = locus_fan(values.cmf)[1:-1].astype(np.float64)
    return ref.point_in_polygon(xy[..., 0], xy[..., 1], poly)


def _polylines(values) -> list[tuple[np.ndarray, float]]:
    """The lines drawn over the fill, ``(points (n, 2) in xy, width px at scale 1)``."""
    s = static_geometry(values.cmf)
    out = [(s["locus_outline"], 1.5)] + [(t, 1.5) for t in s["locus_tails"]]
    comparing = bool(values.compare_fit) and values.cmf in ("cie1931", "wyman2013")
    if comparing:
        c = comparison_geometry()
        out += [(c["locus"]["wyman2013"], 2.5), (c["locus"]["cie1931"], 1.5)]
        if values.show_planckian:
            out.append((c["planckian"]["wyman2013"], 4.0))
        out += [(g, 2.5) for g in c["gaps"]]
    if values.show_planckian:
        out.append((s["planckian"], 2.0))
    if values.show_gamuts:
        out += [(s["cie_triangle"], 2.5), (s["srgb_triangle"], 2.5)]
    return out


def _dots(values) -> list[tuple[np.ndarray, float]]:
    """The dots drawn over the fill, ``(centres (n, 2) in xy, diameter px at scale 1)``."""
    out = []
    if bool(values.compare_fit) and values.cmf in ("cie1931", "wyman2013"):
        c = comparison_geometry()
        out += [(c["fit_points"], 8.0), (c["table_points"], 8.0)]
    if values.show_gamuts:
        out.append((np.array([ref.D65, ref.E_WHITE]), 9.0))
    pts = [ref.xyz_to_xy(xyz) for key, xyz in spectra_xyz(values).items()
           if getattr(values, f"show_{key}")]
    pts = [p for p in pts if np.all(np.isfinite(p))]
    if pts:
        out.append((np.array(pts), 15.0))
    return out


def _shapes(values, rect: Rect, scale: float) -> tuple[list[tuple[np.ndarray, np.ndarray, float]], list]:
    """The overlays in pixels from ``rect``'s bottom-left: segments ``(a, b, reach)`` and dots ``(c, reach)``."""
    x0, x1, y0, y1 = XY_RANGE
    to_px = np.array([rect[2] / (x1 - x0), rect[3] / (y1 - y0)])
    segs = []
    for pts, width in _polylines(values):
        q = (np.asarray(pts, float).reshape(-1, 2) - (x0, y0)) * to_px
        segs.append((q[:-1], q[1:], 0.5 * width * scale + 1.5))
    dots = [((np.asarray(pts, float) - (x0, y0)) * to_px, 0.5 * size * scale + 1.5) for pts, size in _dots(values)]
    return segs, dots


def diagram_overlay(values, rect: Rect, scale: float, gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """True where a line or dot drawn over the fill may cover the window points ``(gx, gy)`` (a few)."""
    p = np.stack([np.asarray(gx, float) - rect[0], np.asarray(gy, float) - rect[1]], -1).reshape(-1, 1, 2)
    near = np.zeros(len(p), bool)
    segs, dots = _shapes(values, rect, scale)
    for a, b, reach in segs:
        ab = b - a
        t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0.0, 1.0)
        near |= np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=-1) < reach
    for c, reach in dots:
        near |= np.linalg.norm(p - c, axis=-1).min(axis=-1) < reach
    return near.reshape(np.shape(gx))


def diagram_overlay_mask(values, rect: Rect, scale: float) -> np.ndarray:
    """:func:`diagram_overlay` for every pixel of ``rect``: ``(h, w)`` bool, bottom row first; each
    segment and dot only tests the pixels of its own bounding box."""
    w, h = rect[2], rect[3]
    mask = np.zeros((h, w), bool)
    segs, dots = _shapes(values, rect, scale)
    items = [(a[k], b[k], r) for a, b, r in segs for k in range(len(a))] + \
            [(c[k], c[k], r) for c, r in dots for k in range(len(c))]
    for a, b, reach in items:
        lo = np.floor(np.minimum(a, b) - reach).astype(int)
        hi = np.ceil(np.maximum(a, b) + reach).astype(int)
        i0, j0 = max(lo[0], 0), max(lo[1], 0)
        i1, j1 = min(hi[0], w), min(hi[1], h)
        if i0 >= i1 or j0 >= j1:
            continue
        jj, ii = np.mgrid[j0:j1, i0:i1] + 0.5
        ab = b - a
        t = np.clip(((ii - a[0]) * ab[0] + (jj - a[1]) * ab[1]) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        d = np.hypot(ii - a[0] - t * ab[0], jj - a[1] - t * ab[1])
        mask[j0:j1, i0:i1] |= d < reach
    return mask


def hdr_uv(rect: Rect, gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """``v_uv`` (0 at the panel's bottom-left) at window points ``(gx, gy)`` of the HDR image ``rect``."""
    return np.stack([(np.asarray(gx, float) - rect[0]) / rect[2], (np.asarray(gy, float) - rect[1]) / rect[3]], -1)


def hdr_sample(uv: np.ndarray) -> np.ndarray:
    """The scene's radiance at ``uv`` as ``GL_LINEAR`` + ``CLAMP_TO_EDGE`` samples it: ``(..., 3)`` float64.
    The texture's first row is the scene's bottom row (it is uploaded flipped)."""
    from viewer.textures import sample_bilinear

    level = ref.hdr_scene()[::-1]
    h, w = level.shape[:2]
    clamped = np.stack([np.clip(uv[..., 0], 0.5 / w, 1 - 0.5 / w), np.clip(uv[..., 1], 0.5 / h, 1 - 0.5 / h)], -1)
    return sample_bilinear(level, clamped)


def hdr_pixels(values, radiance: np.ndarray, local: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """``srgb_encode(tonemap(2^EV L))`` and the zebra stripes at panel pixels ``local = (i, j)`` from its
    bottom-left: ``(..., 3)`` in [0, 1]."""
    exposed = ref.expose(radiance, values.ev)
    mapped = ref.tonemap(exposed, values.tonemap)
    out = ref.srgb_encode(mapped)
    if values.show_clipping:
        stripe = ((np.asarray(local[0]) + np.asarray(local[1])) % 8) < 4
        over, under = ref.clipping(exposed, mapped)
        out = np.where((over & stripe)[..., None], np.array([1.0, 0.1, 0.1]), out)
        out = np.where((under & stripe)[..., None], np.array([0.2, 0.4, 1.0]), out)
    return out


def frame_reference(values, size: tuple[int, int]) -> dict[str, np.ndarray]:
    """The CPU's diagram fill and HDR panel in a frame of ``size`` (top row first); everything else,
    and the pixels overlays may cover, in ``ignore``; the locus boundary (±1 px) is the ``edge``."""
    from viewer.compare import edge_mask

    w, h = size
    L = frame_layout(size)
    img = np.zeros((h, w, 3))
    ignore = np.ones((h, w), bool)
    edge = np.zeros((h, w), bool)
    scale = h / 540
    x, y, rw, rh = L.diagram_plot
    gy, gx = np.mgrid[y:y + rh, x:x + rw] + 0.5
    xy = plot_xy(L.diagram_plot, gx, gy)
    inside = inside_locus(values, xy)
    rows = slice(h - y - rh, h - y)
    cols = slice(x, x + rw)
    sub = np.zeros((rh, rw, 3))
    sub[inside] = ref.diagram_color(xy[inside], values.diagram_Y, values.fill, values.mark_out_of_gamut)
    img[rows, cols] = sub[::-1]
    ignore[rows, cols] = (~inside | diagram_overlay_mask(values, L.diagram_plot, scale))[::-1]
    edge[rows, cols] = edge_mask(inside, 1)[::-1]
    x, y, rw, rh = L.hdr_image
    jj, ii = np.mgrid[0:rh, 0:rw]
    uv = hdr_uv((0, 0, rw, rh), ii + 0.5, jj + 0.5)
    img[h - y - rh:h - y, x:x + rw] = hdr_pixels(values, hdr_sample(uv), (ii, jj))[::-1]
    ignore[h - y - rh:h - y, x:x + rw] = False
    return {"image": img, "ignore": ignore, "edge": edge}
