"""CPU references for mipmapping (lecture section 7), plain numpy, vectorised.

Texture convention (the same as a GL texture uploaded from the array): an image is ``(h, w, c)``;
row ``j`` covers ``v ∈ [j/h, (j+1)/h)`` and column ``i`` covers ``u ∈ [i/w, (i+1)/w)``, so texel
centres sit at ``((i + 0.5)/w, (j + 0.5)/h)``; coordinates wrap (``GL_REPEAT``). Pyramid and
ripmap levels are float32 in ``[0, 1]``; samples come back as float64.

Derivatives ``du/dx, dv/dx, du/dy, dv/dy`` are in **texels per pixel** wherever a level of
detail is computed (multiply uv-per-pixel by the texture's ``w`` and ``h``).

The ground plane's projective uv mapping (the demo's scene, exact footprints per pixel) is
:mod:`demos.mipmap.ground`. The single-level samplers (``GL_NEAREST``, ``GL_LINEAR``) and
``as_float_image`` are shared with the texture-mapping demo and live in :mod:`viewer.textures`;
the mip filters here blend them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from viewer.textures import as_float_image, sample_bilinear

# one colour per mip level: the same list as shaders/mipmap/palette.glsl
LEVEL_COLORS = np.array([
    (0.90, 0.10, 0.10), (0.95, 0.55, 0.10), (0.95, 0.90, 0.15), (0.35, 0.85, 0.20),
    (0.10, 0.75, 0.65), (0.15, 0.55, 0.95), (0.45, 0.30, 0.90), (0.85, 0.30, 0.85),
    (0.95, 0.60, 0.70), (0.60, 0.45, 0.30), (0.70, 0.70, 0.70), (0.40, 0.40, 0.40),
    (0.95, 0.95, 0.95), (0.20, 0.20, 0.20)])

def level_color(k: int) -> tuple[float, float, float]:
    """Level ``k``'s colour (the last one for every level beyond the list)."""
    return tuple(float(c) for c in LEVEL_COLORS[min(max(k, 0), len(LEVEL_COLORS) - 1)])


def d_ramp(d: np.ndarray, q: float) -> np.ndarray:
    """``palette.glsl``'s ``d_ramp`` on the CPU (the D view and its colour bar): D ``(...)`` → RGB ``(..., 3)``.

    ``D < 0`` (magnification): level 0's colour fades to white, ``mix(c_0, 1, clamp(-D/3, 0, 1))``;
    ``D ≥ 0``: ``d = min(D, q)``, ``k = ⌊d⌋``, ``mix(c_k, c_{k+1}, d - k)`` (held at ``c_q`` past ``q``).
    """
    d = np.asarray(d, dtype=np.float64)
    n = len(LEVEL_COLORS) - 1
    t = np.clip(-d / 3.0, 0.0, 1.0)[..., None]
    below = (1 - t) * LEVEL_COLORS[0] + t
    dd = np.minimum(np.maximum(d, 0.0), q)
    k = np.floor(dd).astype(np.int64)
    f = (dd - k)[..., None]
    above = (1 - f) * LEVEL_COLORS[np.clip(k, 0, n)] + f * LEVEL_COLORS[np.clip(k + 1, 0, n)]
    return np.where((d < 0)[..., None], below, above)


# --- textures --------------------------------------------------------------------------------

def checkerboard(size: int, squares: int, light: Sequence[int] = (236, 236, 230),
                 dark: Sequence[int] = (28, 30, 40)) -> np.ndarray:
    """A ``squares × squares`` checkerboard of ``size × size`` texels: ``(size, size, 3)`` uint8.

    Texel ``(i, j)`` is light when ``⌊i s / size⌋ + ⌊j s / size⌋`` is even (``s = squares``).
    The default colours have even channel sums, so every 2×2 box mean of the pyramid is a whole
    8-bit value and an RGBA8 driver stores the exact means (no rounding drift down the chain).
    """
    if size < 1 or squares < 1 or size % squares:
        raise ValueError(f"checkerboard: size {size} must be a positive multiple of squares {squares}")
    cell = (np.arange(size) * squares) // size
    even = ((cell[:, None] + cell[None, :]) % 2) == 0
    return np.where(even[..., None], np.asarray(light, np.uint8), np.asarray(dark, np.uint8))


def _is_pow2(n: int) -> bool:
    return n >= 1 and (n & (n - 1)) == 0


# --- the pyramid -----------------------------------------------------------------------------

def box_reduce(level: np.ndarray, axis_u: bool = True, axis_v: bool = True) -> np.ndarray:
    """One 2×2 box-filter step: ``c'[j, i] = ¼ Σ_{a,b∈{0,1}} c[2j+a, 2i+b]``.

    A side that is already 1 texel (or not asked for with ``axis_u``/``axis_v``) is kept, so the
    box is 2×1 or 1×2 there, as ``glGenerateMipmap`` does for non-square power-of-two textures.
    ``level``: ``(h, w, c)`` float; returns ``(h', w', c)`` float32.
    """
    a = np.asarray(level, dtype=np.float64)
    h, w, c = a.shape
    fy = 2 if (axis_v and h > 1) else 1
    fx = 2 if (axis_u and w > 1) else 1
    return a.reshape(h // fy, fy, w // fx, fx, c).mean(axis=(1, 3)).astype(np.float32)


def build_pyramid(image: np.ndarray) -> list[np.ndarray]:
    """The mipmap (Williams 1983): level 0 is the image, level ``k+1`` the 2×2 box of level ``k``.

    ``c_{k+1}[j, i] = ¼ (c_k[2j, 2i] + c_k[2j, 2i+1] + c_k[2j+1, 2i] + c_k[2j+1, 2i+1])`` down to
    1×1 texel: ``q + 1`` levels with ``q = log2 max(w, h)``, level ``k`` being
    ``max(w >> k, 1) × max(h >> k, 1)``. ``image``: ``(h, w, c)`` uint8 or float with power-of-two
    sides; returns a list of ``(h_k, w_k, c)`` float32 in [0, 1]. This is ``glGenerateMipmap``'s
    filter for power-of-two textures (exact means; an RGBA8 driver rounds each stored level).
    """
    level = as_float_image(image)
    h, w = level.shape[:2]
    if not (_is_pow2(h) and _is_pow2(w)):
        raise ValueError(f"build_pyramid: the sides must be powers of two, got {w}×{h}")
    levels = [level]
    while level.shape[0] > 1 or level.shape[1] > 1:
        level = box_reduce(level)
        levels.append(level)
    return levels


def pack_pyramid(levels: Sequence[np.ndarray], gap: int = 0) -> np.ndarray:
    """Lay the levels out as one image: level 0 on the left, levels 1, 2, ... stacked to its right.

    Returns ``(h_0, w_0 + gap + w_1, c)`` float32 (unused area 0). Used for the inset strip and
    for the pyramid check's reference/GPU/diff pictures.
    """
    h0, w0, c = levels[0].shape
    w1 = levels[1].shape[1] if len(levels) > 1 else 0
    out = np.zeros((h0, w0 + (gap + w1 if w1 else 0), c), dtype=np.float32)
    out[:, :w0] = levels[0]
    y = 0
    for lvl in levels[1:]:
        hk, wk = lvl.shape[:2]
        out[y:y + hk, w0 + gap:w0 + gap + wk] = lvl
        y += hk + (gap if hk > 1 else 0)
    return out


# --- the level of detail ------------------------------------------------------------------------

def mip_level(du_dx: np.ndarray, dv_dx: np.ndarray, du_dy: np.ndarray, dv_dy: np.ndarray) -> np.ndarray:
    """The lecture's mipmap level, unclamped::

        D = log2 L,   L = max( sqrt((du/dx)² + (dv/dx)²), sqrt((du/dy)² + (dv/dy)²) )

    Derivatives in texels per pixel (any broadcastable float arrays); ``D < 0`` is magnification,
    ``D = -inf`` where the footprint is a point. Returns float64 of the broadcast shape.
    """
    lx = np.hypot(np.asarray(du_dx, np.float64), np.asarray(dv_dx, np.float64))
    ly = np.hypot(np.asarray(du_dy, np.float64), np.asarray(dv_dy, np.float64))
    with np.errstate(divide="ignore"):
        return np.log2(np.maximum(lx, ly))


def texel_derivatives(deriv: np.ndarray, tex_size: tuple[int, int]) -> np.ndarray:
    """uv-per-pixel derivatives ``(..., 4)`` (du/dx, dv/dx, du/dy, dv/dy) to texels per pixel."""
    w, h = tex_size
    return np.asarray(deriv, np.float64) * np.array([w, h, w, h], dtype=np.float64)


# --- mip filters (GL semantics) ------------------------------------------------------------------

def trilinear_weights(D: np.ndarray, max_level: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``D_c = clamp(D, 0, q)``, ``d₀ = ⌊D_c⌋``, ``d₁ = min(d₀ + 1, q)``, ``t = D_c - d₀``."""
    dc = np.clip(np.nan_to_num(np.asarray(D, np.float64), nan=0.0, neginf=0.0), 0.0, float(max_level))
    d0 = np.floor(dc).astype(np.int64)
    d0 = np.minimum(d0, max_level)
    d1 = np.minimum(d0 + 1, max_level)
    return d0, d1, dc - d0


def sample_trilinear(levels: Sequence[np.ndarray], uv: np.ndarray, D: np.ndarray) -> np.ndarray:
    """``GL_LINEAR_MIPMAP_LINEAR``: bilinear in levels ``d₀ = ⌊D⌋`` and ``d₀ + 1``, blended by ``frac D``::

        c = (1 - t) bilinear(level d₀, uv) + t bilinear(level d₀+1, uv),   t = D - d₀

    with ``D`` clamped to ``[0, q]`` first (``D ≤ 0``: magnification, level 0 only; ``D ≥ q``:
    the 1×1 level). ``uv``: ``(..., 2)``, ``D``: ``(...)``; returns ``(..., c)`` float64.
    """
    uv = np.asarray(uv, np.float64)
    q = len(levels) - 1
    d0, d1, t = trilinear_weights(np.broadcast_to(D, uv.shape[:-1]), q)
    out = np.zeros((*uv.shape[:-1], levels[0].shape[2]), dtype=np.float64)
    for k, level in enumerate(levels):
        wk = np.where(d0 == k, 1.0 - t, 0.0) + np.where(d1 == k, t, 0.0)
        sel = wk > 0
        if sel.any():
            out[sel] += wk[sel][:, None] * sample_bilinear(level, uv[sel])
    return out


def sample_mip_nearest(levels: Sequence[np.ndarray], uv: np.ndarray, D: np.ndarray) -> np.ndarray:
    """``GL_LINEAR_MIPMAP_NEAREST``: bilinear in the single level ``clamp(⌈D + ½⌉ - 1, 0, q)``."""
    uv = np.asarray(uv, np.float64)
    q = len(levels) - 1
    d = np.nan_to_num(np.broadcast_to(np.asarray(D, np.float64), uv.shape[:-1]), nan=0.0, neginf=0.0)
    k_of = np.clip(np.ceil(d + 0.5) - 1, 0, q).astype(np.int64)
    out = np.zeros((*uv.shape[:-1], levels[0].shape[2]), dtype=np.float64)
    for k, level in enumerate(levels):
        sel = k_of == k
        if sel.any():
            out[sel] = sample_bilinear(level, uv[sel])
    return out


# --- ripmap ------------------------------------------------------------------------------------

def build_ripmap(image: np.ndarray) -> list[list[np.ndarray]]:
    """The ripmap: every combination of halvings along u and v.

    ``rip[j][i]`` is ``max(w >> i, 1) × max(h >> j, 1)``: ``rip[0][i+1]`` is the 2×1 box (along
    u) of ``rip[0][i]`` and ``rip[j+1][i]`` the 1×2 box (along v) of ``rip[j][i]``; the diagonal
    ``rip[k][k]`` is the mipmap. Returns lists of ``(h_j, w_i, c)`` float32 (about 4× the image).
    """
    base = as_float_image(image)
    h, w = base.shape[:2]
    if not (_is_pow2(h) and _is_pow2(w)):
        raise ValueError(f"build_ripmap: the sides must be powers of two, got {w}×{h}")
    row = [base]
    while row[-1].shape[1] > 1:
        row.append(box_reduce(row[-1], axis_u=True, axis_v=False))
    rip = [row]
    while rip[-1][0].shape[0] > 1:
        rip.append([box_reduce(lvl, axis_u=False, axis_v=True) for lvl in rip[-1]])
    return rip


def ripmap_levels(du_dx: np.ndarray, dv_dx: np.ndarray, du_dy: np.ndarray, dv_dy: np.ndarray,
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Separate levels along u and v from the footprint's bounding box (texels per pixel)::

        D_u = log2 max(|du/dx|, |du/dy|),   D_v = log2 max(|dv/dx|, |dv/dy|)

    Unclamped float64 arrays of the broadcast shape.
    """
    lu = np.maximum(np.abs(np.asarray(du_dx, np.float64)), np.abs(np.asarray(du_dy, np.float64)))
    lv = np.maximum(np.abs(np.asarray(dv_dx, np.float64)), np.abs(np.asarray(dv_dy, np.float64)))
    with np.errstate(divide="ignore"):
        return np.log2(lu), np.log2(lv)


def sample_ripmap(rip: Sequence[Sequence[np.ndarray]], uv: np.ndarray, du_dx: np.ndarray,
                  dv_dx: np.ndarray, du_dy: np.ndarray, dv_dy: np.ndarray) -> np.ndarray:
    """Anisotropic lookup in the ripmap: bilinear in the four rip levels around ``(D_u, D_v)``::

        c = Σ_{a,b ∈ {0,1}} w_a(t_u) w_b(t_v) bilinear(rip[j₀+b][i₀+a], uv),   w_0(t) = 1-t, w_1(t) = t

    where ``i₀ = ⌊D_u⌋, t_u = frac D_u`` (and ``j₀, t_v`` from ``D_v``), after clamping ``D_u``
    to ``[0, q_u]`` and ``D_v`` to ``[0, q_v]`` (see :func:`ripmap_levels`). ``uv``: ``(..., 2)``,
    derivatives ``(...)`` in texels per pixel; returns ``(..., c)`` float64.
    """
    uv = np.asarray(uv, np.float64)
    shape = uv.shape[:-1]
    qv, qu = len(rip) - 1, len(rip[0]) - 1
    du, dv = ripmap_levels(du_dx, dv_dx, du_dy, dv_dy)
    i0, i1, tu = trilinear_weights(np.broadcast_to(du, shape), qu)
    j0, j1, tv = trilinear_weights(np.broadcast_to(dv, shape), qv)
    out = np.zeros((*shape, rip[0][0].shape[2]), dtype=np.float64)
    for j in range(qv + 1):
        wj = np.where(j0 == j, 1.0 - tv, 0.0) + np.where(j1 == j, tv, 0.0)
        if not (wj > 0).any():
            continue
        for i in range(qu + 1):
            wi = np.where(i0 == i, 1.0 - tu, 0.0) + np.where(i1 == i, tu, 0.0)
            wk = wi * wj
            sel = wk > 0
            if sel.any():
                out[sel] += wk[sel][:, None] * sample_bilinear(rip[j][i], uv[sel])
    return out


def footprint_average(level: np.ndarray, uv: np.ndarray, dx: np.ndarray, dy: np.ndarray,
                      n: int = 16) -> np.ndarray:
    """The ideal (box) filter: the mean texture over the pixel's footprint parallelogram.

    ``uv + (s - ½) dx + (t - ½) dy`` for ``s, t`` on an ``n × n`` grid of cell centres in [0, 1],
    sampled bilinearly; ``dx = (du/dx, dv/dx)`` and ``dy`` in uv per pixel, ``(..., 2)``.
    Returns ``(..., c)`` float64 (a ground truth for comparing filters).
    """
    uv = np.asarray(uv, np.float64)
    s = (np.arange(n) + 0.5) / n - 0.5
    acc = np.zeros((*uv.shape[:-1], level.shape[2]))
    for a in s:
        for b in s:
            acc += sample_bilinear(level, uv + a * np.asarray(dx) + b * np.asarray(dy))
    return acc / (n * n)
