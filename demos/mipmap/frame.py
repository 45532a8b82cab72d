"""The mipmap view as the CPU sees it: each pixel of the frame ``MipmapDemo.render`` draws (labels
off), the tolerance the GPU is held to there, and whether it is an edge (plane outline, lines).

Used by the displayed-frame checks and by "explain this pixel", for any set of pixels
``(col, row)`` of a view of ``size`` (row 0 at the top). The ground follows lecture section 7:
the exact uv of the plane's projective mapping, the derivatives, ``L``, ``D = log2 L`` and the
filter. The GPU's ``dFdx``/``dFdy`` are differences inside a 2×2 quad, and which quad a pixel is
in depends on where the view sits in the window, so the CPU brackets them: ``[D_lo, D_hi]`` spans
``D`` of every one-pixel difference of the exact uv around the pixel (fine and coarse, either
pairing). A colour that depends on D (trilinear, levels, the D ramp) is held to the largest change
of the CPU colour over that bracket (widened by the driver's λ error, ≤ 0.05) plus 8-bit rounding.
"""

from __future__ import annotations

from functools import lru_cache
from types import SimpleNamespace
from typing import Any

import numpy as np

from demos.mipmap.ground import SKY, Ground, uv_homography
from demos.mipmap.layout import FootprintLayout, PyramidLayout, footprint_layout, footprint_shapes, pyramid_layout
from demos.mipmap.reference import LEVEL_COLORS, build_pyramid, d_ramp, mip_level, sample_trilinear
from demos.mipmap.scene import ground_of, probe_footprint, probe_pixel, texture_image
from viewer.params import Values
from viewer.textures import sample_bilinear, sample_nearest

PANEL = np.array([0.05, 0.05, 0.07])  # the insets' background (overlays.PANEL)
TOL = 3.0 / 255.0  # a sampler's 8-bit weights and the 8-bit frame
LAMBDA_ERROR = 0.05  # the driver's λ against log2 of its own derivatives (d_query_lod measures ≤ 0.043)
LEVEL8 = np.floor(LEVEL_COLORS * 255 + 0.5) / 255  # the level texture stores 8-bit colours


def luminance(c: np.ndarray) -> np.ndarray:
    """``Y = 0.299 R + 0.587 G + 0.114 B`` (ground.frag, inset.frag)."""
    return np.asarray(c) @ np.array([0.299, 0.587, 0.114])


@lru_cache(maxsize=4)
def _pyramid(key: tuple) -> tuple[np.ndarray, ...]:
    return tuple(build_pyramid(_image(key)))


def _image(key: tuple) -> np.ndarray:
    texture, texture_file, tex_size, squares = key
    return texture_image(SimpleNamespace(texture=texture, texture_file=texture_file, tex_size=tex_size,
                                         squares=squares))


def pyramid_of(values: Values) -> tuple[np.ndarray, ...]:
    """The texture's box pyramid (cached per texture)."""
    return _pyramid((values.texture, values.texture_file, values.tex_size, values.squares))


def _uv(H: np.ndarray, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    s = np.stack([x, y, np.ones_like(x)], axis=-1) @ H.T
    with np.errstate(divide="ignore", invalid="ignore"):
        return s[..., :2] / s[..., 2:3], s[..., 2]


def covered(g: Ground, H: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The plane is hit in front of the eye, inside its extent, between near and far (as ground_uv)."""
    uv, den = _uv(H, x, y)
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = 1.0 / den
        return ((den > 0) & (np.abs(uv[..., 0] * g.period[0]) <= g.extent)
                & (np.abs(uv[..., 1] * g.period[1]) <= g.extent) & (depth <= g.far) & (depth >= g.near))


def ground_at(values: Values, size: tuple[int, int], cols: np.ndarray, rows: np.ndarray) -> dict[str, Any]:
    """The lecture's footprint at pixels ``(cols, rows)``: ``p`` (window x, y), ``uv``, ``deriv``
    (du/dx, dv/dx, du/dy, dv/dy in texels per pixel), ``lx``, ``ly``, ``L``, ``D`` (exact) and the
    bracket ``D_lo, D_hi`` of the quad differences; ``covered`` and ``outline`` (a neighbour differs)."""
    g = ground_of(values)
    h = size[1]
    img_h, img_w = texture_image(values).shape[:2]
    tex = np.array([img_w, img_h], dtype=np.float64)
    H = uv_homography(g, size)
    x = np.asarray(cols, np.float64) + 0.5
    y = (h - 1 - np.asarray(rows, np.float64)) + 0.5
    uv, den = _uv(H, x, y)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.stack([(H[0, 0] - uv[..., 0] * H[2, 0]) / den, (H[1, 0] - uv[..., 1] * H[2, 0]) / den,
                      (H[0, 1] - uv[..., 0] * H[2, 1]) / den, (H[1, 1] - uv[..., 1] * H[2, 1]) / den], -1)
    d = d * np.array([*tex, *tex])
    lx, ly = np.hypot(d[..., 0], d[..., 1]), np.hypot(d[..., 2], d[..., 3])
    D = mip_level(d[..., 0], d[..., 1], d[..., 2], d[..., 3])
    near = {(a, b): _uv(H, x + a, y + b)[0] * tex for a in (-1, 0, 1) for b in (-1, 0, 1)}
    lxs = [np.hypot(*np.moveaxis(near[(a + 1, b)] - near[(a, b)], -1, 0)) for a in (-1, 0) for b in (-1, 0, 1)]
    lys = [np.hypot(*np.moveaxis(near[(a, b + 1)] - near[(a, b)], -1, 0)) for a in (-1, 0, 1) for b in (-1, 0)]
    # min over the pairs of max(lx_i, ly_j) is max(min lx, min ly) (and likewise the max): D is monotone in L
    with np.errstate(invalid="ignore", divide="ignore"):
        lo = np.log2(np.maximum(np.min(lxs, axis=0), np.min(lys, axis=0)))
        hi = np.log2(np.maximum(np.max(lxs, axis=0), np.max(lys, axis=0)))
    lo, hi = np.nan_to_num(lo, nan=-np.inf), np.nan_to_num(hi, nan=np.inf)
    cov = covered(g, H, x, y)
    outline = np.zeros_like(cov)
    for a in (-1, 0, 1):
        for b in (-1, 0, 1):
            outline |= covered(g, H, x + a, y + b) != cov
    return {"p": np.stack([x, y], -1), "uv": uv, "deriv": d, "lx": lx, "ly": ly, "L": np.maximum(lx, ly),
            "D": D, "D_lo": np.minimum(lo, D), "D_hi": np.maximum(hi, D),
            "covered": cov, "outline": outline, "q": int(np.log2(max(img_w, img_h))), "H": H}


def _spread(fn, D: np.ndarray, lo: np.ndarray, hi: np.ndarray, q: int) -> tuple[np.ndarray, np.ndarray]:
    """``max |fn(D') - fn(D)|`` over ``D'`` in ``[lo, hi]`` for ``fn`` piecewise linear in D with knots
    at the integers (trilinear, the D ramp): the ends and the knots inside. Returns it and where the
    bracket holds more knots than are tried (towards the horizon: left out as edges)."""
    lo, hi = np.clip(lo, -4.0, q + 1.0), np.clip(hi, -4.0, q + 1.0)
    c0 = fn(D)
    pts = [lo, hi, np.clip(np.full_like(lo, float(q)), lo, hi)]
    pts += [np.clip(np.floor(lo) + m, lo, hi) for m in (1, 2, 3)]
    dev = np.max([np.max(np.abs(fn(p) - c0), axis=-1) for p in pts], axis=0)
    return dev, (np.minimum(hi, q) - np.maximum(lo, -3.0)) > 3.0


def level_picked(lam: np.ndarray, q: int) -> np.ndarray:
    """``GL_NEAREST_MIPMAP_NEAREST``'s level (magnification filter NEAREST, so c = 0): ``clamp(⌈λ + ½⌉ - 1, 0, q)``."""
    return np.clip(np.ceil(np.nan_to_num(lam, nan=0.0, posinf=99, neginf=-99) + 0.5) - 1, 0, q).astype(np.int64)


def ground_colour(values: Values, gnd: dict[str, Any], has_aniso: bool = True) -> dict[str, np.ndarray]:
    """The ground's colour at the pixels of ``gnd`` (:func:`ground_at`) for ``values.filter``, with
    ``tol`` (per pixel) and ``ambiguous`` (the bracket straddles a level the GPU may or may not pick)."""
    f = values.filter
    uv, D, lo, hi, q = gnd["uv"], gnd["D"], gnd["D_lo"], gnd["D_hi"], gnd["q"]
    n = D.shape
    pyr = pyramid_of(values)
    drift = 0.0 if (values.texture == "checker" or values.storage == "float32") else 5.0 / 255.0
    amb = np.zeros(n, dtype=bool)
    out: dict[str, np.ndarray] = {}

    def tri(dd: np.ndarray) -> np.ndarray:
        return sample_trilinear(pyr, uv, np.nan_to_num(dd, nan=0.0))

    if f == "nearest":
        c, tol = sample_nearest(pyr[0], uv), np.full(n, 1.5 / 255)
        t = uv * np.array([pyr[0].shape[1], pyr[0].shape[0]])
        amb = (np.abs(t - np.round(t)) < 2e-3).any(axis=-1)  # float32 uv may pick the neighbour
    elif f == "bilinear":
        c, tol = sample_bilinear(pyr[0], uv), np.full(n, TOL)
    elif f in ("trilinear", "anisotropic"):
        if f == "anisotropic" and has_aniso:  # the driver's samples along the footprint: not GL's to define
            return {"color": np.zeros((*n, 3)), "tol": np.zeros(n), "ambiguous": np.ones(n, bool), "none": True}
        c = tri(D)
        dev, amb = _spread(tri, D, lo - LAMBDA_ERROR, hi + LAMBDA_ERROR, q)
        tol = TOL + drift + dev
        out.update(levels=_levels(D, q))
    elif f == "levels":
        k = level_picked(D, q)
        amb = level_picked(lo - LAMBDA_ERROR, q) != level_picked(hi + LAMBDA_ERROR, q)
        shade = 0.55 + 0.45 * luminance(tri(D))
        c = LEVEL8[np.minimum(k, len(LEVEL8) - 1)] * shade[..., None]
        dev, wide = _spread(lambda dd: luminance(tri(dd))[..., None], D, lo - LAMBDA_ERROR, hi + LAMBDA_ERROR, q)
        tol, amb = TOL + drift + 0.45 * dev, amb | wide
        out.update(level=k, shade=shade)
    else:  # "D": the ramp of D from dFdx/dFdy (no driver λ)
        c = d_ramp(D, q)
        dev, amb = _spread(lambda dd: d_ramp(dd, q), D, lo - 0.01, hi + 0.01, q)
        tol = 2.5 / 255 + dev
    out.update(color=c, tol=tol, ambiguous=amb)
    return out


def _levels(D: np.ndarray, q: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    dc = np.clip(np.nan_to_num(D, nan=0.0, neginf=0.0, posinf=q), 0.0, q)
    d0 = np.minimum(np.floor(dc), q).astype(np.int64)
    return d0, np.minimum(d0 + 1, q), dc - d0


def layouts(values: Values, size: tuple[int, int], drawn: dict[str, Any] | None = None,
            ) -> tuple[PyramidLayout | None, FootprintLayout | None]:
    """The insets' layouts: those the last frame drew at this size (``drawn``), else without labels."""
    drawn = drawn if drawn and drawn.get("size") == tuple(size) else {}
    img_h, img_w = texture_image(values).shape[:2]
    n = int(np.log2(max(img_w, img_h))) + 1
    pyr = drawn.get("pyramid") or pyramid_layout(size, (img_w, img_h), n)
    fp = drawn.get("footprint") or footprint_layout(size, probe_footprint(values, size), (img_w, img_h))
    return (pyr if values.show_pyramid else None), (fp if values.show_footprint else None)


def _inside(rect: tuple[int, int, int, int], x: np.ndarray, y: np.ndarray) -> np.ndarray:
    rx, ry, rw, rh = rect
    return (x >= rx) & (x < rx + rw) & (y >= ry) & (y < ry + rh)


def segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from points ``p (n, 2)`` to the segment ``a b``."""
    ab = b - a
    t = np.clip(((p - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=-1)


def polyline_distance(p: np.ndarray, poly: np.ndarray) -> np.ndarray:
    return np.min([segment_distance(p, poly[i], poly[i + 1]) for i in range(len(poly) - 1)], axis=0)


def frame_pixels(values: Values, size: tuple[int, int], cols: np.ndarray, rows: np.ndarray,
                 drawn: dict[str, Any] | None = None, has_aniso: bool = True) -> dict[str, np.ndarray]:
    """What the frame shows at pixels ``(cols, rows)`` (1-D int arrays): ``color (n, 3)``, ``tol (n,)``,
    ``edge (n,)`` (lines, outlines, level changes: no tolerance), ``valid (n,)`` (the CPU knows the
    colour) and ``part (n,)``: 0 sky, 1 ground, 2 ripmap half, 3 pyramid strip level, 4 footprint window,
    5 inset background, 6 the colour bar of a labelled frame; ``level (n,)``: the pyramid level drawn
    there (-1 elsewhere)."""
    w, h = size
    cols, rows = np.asarray(cols), np.asarray(rows)
    x, y = cols.astype(np.int64), (h - 1 - rows).astype(np.int64)  # GL pixel (bottom-left origin)
    pc = np.stack([x + 0.5, y + 0.5], -1)
    gnd = ground_at(values, size, cols, rows)
    gc = ground_colour(values, gnd, has_aniso)
    cov = gnd["covered"]
    color = np.where(cov[:, None], gc["color"], np.asarray(SKY))
    tol = np.where(cov, gc["tol"], 1.0 / 255)
    edge = gnd["outline"] | (cov & gc["ambiguous"])
    valid = ~(cov & bool(gc.get("none", False)))
    part = np.where(cov, 1, 0)
    level = np.full(len(cols), -1)
    if values.compare == "ripmap":
        half = w // 2
        right = x >= half
        color[right & cov] = ripmap_colour(values, gnd, right & cov)
        tol[right] = 1.5 / 255
        valid |= right
        edge |= np.abs(x + 0.5 - half) < 1.5
        part[right & cov] = 2
    col, row = probe_pixel(values, size)
    px, py = col + 0.5, h - row - 0.5
    for a, b in (((px - 9, py), (px - 3, py)), ((px + 3, py), (px + 9, py)), ((px, py - 9), (px, py - 3)),
                 ((px, py + 3), (px, py + 9))):
        edge |= segment_distance(pc, np.array(a, float), np.array(b, float)) < 1.5
    if values.filter == "anisotropic" and not has_aniso:  # the red frame: the extension is missing
        edge |= (pc[:, 0] < 3) | (pc[:, 0] > w - 3) | (pc[:, 1] < 3) | (pc[:, 1] > h - 3)
    pyr_lay, fp_lay = layouts(values, size, drawn)
    pyr = pyramid_of(values)
    for lay, kind in ((pyr_lay, "pyramid"), (fp_lay, "footprint")):
        if lay is None:
            continue
        ins = _inside(lay.panel, x, y)
        color[ins], tol[ins], edge[ins], valid[ins], part[ins] = PANEL, 1.0 / 255, False, True, 5
        if kind == "pyramid":
            _strip(values, lay, pyr, x, y, pc, color, tol, edge, part, level)
        elif lay.uv_rect is not None:
            _window(values, size, lay, pyr, x, y, pc, color, tol, edge, part)
    bar = (drawn or {}).get("colorbar") if (drawn or {}).get("size") == tuple(size) else None
    if bar is not None:  # the labelled frame's colour bar (levels, D): words and a legend, not the lecture's maths
        ins = _inside(bar, x, y)
        valid[ins], part[ins] = False, 6
    return {"color": color, "tol": tol, "edge": edge, "valid": valid, "part": part, "level": level,
            "ground": gnd, "ground_colour": gc}


def strip_colour(values: Values, pyr, k: int, lod: float, uv: np.ndarray) -> np.ndarray:
    """Level ``k`` of the strip: trilinear at ``lod``; with ``filter`` levels or D tinted by level k's
    colour, ``mix(c, c_k (0.4 + 0.6 Y(c)), 0.6)`` (inset.frag)."""
    c = sample_trilinear(pyr, uv, np.full(len(uv), lod))
    if values.filter in ("levels", "D"):
        tint = LEVEL_COLORS[min(k, len(LEVEL_COLORS) - 1)]
        c = 0.4 * c + 0.6 * tint * (0.4 + 0.6 * luminance(c))[:, None]
    return c


def _strip(values, lay: PyramidLayout, pyr, x, y, pc, color, tol, edge, part, level) -> None:
    for k, rect in enumerate(lay.rects):
        rx, ry, rw, rh = rect
        outline = np.array([[rx - 0.5, ry - 0.5], [rx + rw + 0.5, ry - 0.5], [rx + rw + 0.5, ry + rh + 0.5],
                            [rx - 0.5, ry + rh + 0.5], [rx - 0.5, ry - 0.5]])
        ins = _inside(rect, x, y)
        if ins.any():
            uv = np.stack([(pc[ins, 0] - rx) / rw, (pc[ins, 1] - ry) / rh], -1)
            color[ins], tol[ins], part[ins], level[ins] = strip_colour(values, pyr, k, lay.lods[k], uv), TOL, 3, k
        near = _inside((rx - 3, ry - 3, rw + 6, rh + 6), x, y)
        if near.any():
            edge[near] |= polyline_distance(pc[near], outline) < 1.5


def window_uv(lay: FootprintLayout, pc: np.ndarray) -> np.ndarray:
    """uv of the footprint window at window pixel centres ``pc``: ``mix(uv0, uv1, v_pos)``."""
    rx, ry, rw, rh = lay.rect
    u0, v0, u1, v1 = lay.uv_rect
    s = np.stack([(pc[:, 0] - rx) / rw, (pc[:, 1] - ry) / rh], -1)
    return np.array([u0, v0]) + s * np.array([u1 - u0, v1 - v0])


def _window(values, size, lay: FootprintLayout, pyr, x, y, pc, color, tol, edge, part) -> None:
    ins = _inside(lay.rect, x, y)
    if not ins.any():
        return
    k = min(int(lay.lod), len(pyr) - 1)  # an integer lod: level lod (lod 0: the magnification filter)
    uv = window_uv(lay, pc[ins])
    color[ins], tol[ins], part[ins] = sample_nearest(pyr[k], uv), 1.5 / 255, 4
    t = uv * np.array([pyr[k].shape[1], pyr[k].shape[0]])
    amb = (np.abs(t - np.round(t)) < 0.03).any(axis=-1)
    rx, ry, rw, rh = lay.rect
    r = lay.r
    fp = probe_footprint(values, size)

    def to_px(s: np.ndarray) -> np.ndarray:
        return np.stack([rx + (s[:, 0] + r) / (2 * r) * rw, ry + (s[:, 1] + r) / (2 * r) * rh], -1)

    p = pc[ins]
    for poly in footprint_shapes(fp).values():
        amb |= polyline_distance(p, to_px(poly)) < 1.5
    amb |= np.linalg.norm(p - to_px(np.zeros((1, 2)))[0], axis=-1) < 4.0
    edge[ins] = amb


def ripmap_colour(values: Values, gnd: dict[str, Any], sel: np.ndarray) -> np.ndarray:
    """The CPU ripmap half: :func:`reference.sample_ripmap` at the exact footprint (as render_ripmap)."""
    from demos.mipmap.reference import sample_ripmap

    img = texture_image(values)
    rip = _ripmap((values.texture, values.texture_file, values.tex_size, values.squares))
    d = gnd["deriv"][sel] * (rip[0][0].shape[1] / img.shape[1])
    return sample_ripmap(rip, gnd["uv"][sel], d[:, 0], d[:, 1], d[:, 2], d[:, 3])


@lru_cache(maxsize=2)
def _ripmap(key: tuple) -> list:
    from demos.mipmap.scene import ripmap_of

    return ripmap_of(_image(key))


def frame_image(values: Values, size: tuple[int, int], has_aniso: bool = True) -> dict[str, np.ndarray]:
    """The whole frame: ``image (h, w, 3)``, ``tol``, ``edge``, ``ignore`` ``(h, w)``, top row first."""
    w, h = size
    rows, cols = np.mgrid[0:h, 0:w]
    f = frame_pixels(values, size, cols.reshape(-1), rows.reshape(-1), None, has_aniso)
    return {"image": f["color"].reshape(h, w, 3), "tol": f["tol"].reshape(h, w), "edge": f["edge"].reshape(h, w),
            "ignore": ~f["valid"].reshape(h, w), "part": f["part"].reshape(h, w)}
