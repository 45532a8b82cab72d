"""Where the mipmap view's insets go: the strip "mip pyramid" (bottom left) and the inset "pixel
footprint" (top right), in pixels of the view (GL's bottom-left origin, relative to the view).

One function per inset, used by the drawing (:mod:`demos.mipmap.overlays`), by the CPU picture of
the frame (:mod:`demos.mipmap.frame`) and by "explain this pixel", so all three agree on which
pixel shows what. The word bands (``band``, ``legend_h``, ``min_pw``) are 0 without labels.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

Rect = tuple[int, int, int, int]


@dataclass(frozen=True)
class PyramidLayout:
    """``rects[k]``: where level ``k`` is drawn; ``lods[k]``: the lod it is drawn at; ``panel``: the strip."""

    rects: tuple[Rect, ...]
    lods: tuple[float, ...]
    panel: Rect


def pyramid_layout(size: tuple[int, int], tex_size: tuple[int, int], n_levels: int, band: int = 0,
                   min_pw: int = 0) -> PyramidLayout:
    """Level 0 at the bottom left, levels 1.. stacked to its right, in a panel ``band`` taller for its title.

    Level ``k`` is drawn at ``lod = k + max(0, log2((w_0 >> k) / rect width))``: coarser where the
    strip has fewer pixels than the level has texels (a strip drawn from level k alone would alias).
    """
    w, h = size
    tw, th = tex_size
    side = max(int(h * 0.24), 16)
    lw0 = int(side * tw / th)
    if lw0 * 1.5 > 0.6 * w:
        lw0 = int(0.4 * w)
        side = max(int(lw0 * th / tw), 8)
    ox, oy = 8, 8
    rects = [(ox, oy, lw0, side)]
    y = oy + side
    for k in range(1, n_levels):
        lh, lw = max(side >> k, 1), max(lw0 >> k, 1)
        y -= lh
        rects.append((ox + lw0 + 4, y, lw, lh))
    lods = tuple(k + max(0.0, float(np.log2(max(tw >> k, 1) / r[2]))) for k, r in enumerate(rects))
    pw = max(lw0 + lw0 // 2 + 10, min_pw)
    return PyramidLayout(tuple(rects), lods, (ox - 3, oy - 3, pw, side + 6 + band))


@dataclass(frozen=True)
class FootprintLayout:
    """``panel``: the inset; ``rect``: its texture window, showing ``uv_rect`` (u0, v0, u1, v1) at
    ``lod`` (``None`` where the probe sees the sky); ``r``: half the window in texels."""

    panel: Rect
    rect: Rect
    uv_rect: tuple[float, float, float, float] | None = None
    lod: float = 0.0
    r: float = 0.0


def footprint_layout(size: tuple[int, int], fp: dict[str, Any], tex_size: tuple[int, int], band: int = 0,
                     legend_h: int = 0, min_pw: int = 0) -> FootprintLayout:
    """The inset at the top right: a square window on the texture around the probed pixel's uv
    (``fp``: :func:`demos.mipmap.ground.pixel_footprint`), wide enough for the footprint, the L×L
    square and the ripmap rectangle, at an integer lod that keeps its texels visible."""
    w, h = size
    side = max(int(min(0.42 * h, 0.34 * w)), 32)
    pw = max(side + 6, min_pw)
    panel = (w - pw - 5, h - side - 11 - band - legend_h, pw, side + 6 + band + legend_h)
    rect = (panel[0] + (pw - side) // 2, panel[1] + legend_h + 3, side, side)
    if not fp["hit"]:
        return FootprintLayout(panel, rect)
    tw, th = tex_size
    dx = np.array([fp["du_dx"], fp["dv_dx"]])
    dy = np.array([fp["du_dy"], fp["dv_dy"]])
    reach = max(np.abs(dx).sum() + np.abs(dy).sum(), fp["L"], 2.0 ** fp["D_u"], 2.0 ** fp["D_v"])
    r = max(0.75 * reach, 6.0)
    u, v = fp["uv"]
    uv_rect = (u - r / tw, v - r / th, u + r / tw, v + r / th)
    lod = float(max(0.0, np.floor(np.log2(2 * r / side)))) if 2 * r > side else 0.0
    return FootprintLayout(panel, rect, uv_rect, lod, float(r))


def footprint_shapes(fp: dict[str, Any]) -> dict[str, np.ndarray]:
    """The inset's three shapes in texels around the probe's uv, as closed ``(5, 2)`` polygons: the
    footprint parallelogram ``±½ dx ± ½ dy``, the mip filter's L×L square, the ripmap's 2^D_u × 2^D_v."""
    dx = np.array([fp["du_dx"], fp["dv_dx"]])
    dy = np.array([fp["du_dy"], fp["dv_dy"]])
    c = [-0.5 * dx - 0.5 * dy, 0.5 * dx - 0.5 * dy, 0.5 * dx + 0.5 * dy, -0.5 * dx + 0.5 * dy]

    def box(hu: float, hv: float) -> np.ndarray:
        return np.array([[-hu, -hv], [hu, -hv], [hu, hv], [-hu, hv], [-hu, -hv]])

    return {"footprint": np.array([*c, c[0]]), "mip": box(0.5 * fp["L"], 0.5 * fp["L"]),
            "ripmap": box(0.5 * 2.0 ** fp["D_u"], 0.5 * 2.0 ** fp["D_v"])}
