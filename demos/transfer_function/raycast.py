"""The CPU ray caster of the transfer-function demo (lecture section 8), plain vectorised numpy.

Rays through the pixel centres and the slab method, reconstruction of the volume as GL's
filters do it (trilinear, nearest, ``CLAMP_TO_EDGE``), central-difference gradients and
gradient shading, and the per-pixel loop that classifies and composites every sample with the
recurrences of :mod:`demos.transfer_function.reference` (whose docstring states the
conventions: volumes ``(nz, ny, nx)``, texture coordinates, colours not premultiplied).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from demos.transfer_function.reference import (
    ALPHA_EPS,
    GRADIENT_REF,
    LIGHT,
    MAX_STEPS,
    REFERENCE_STEP,
    classify_voxels,
    opacity_correction,
    over_background,
    over_front_to_back,
    to_uint8,
    transfer_function,
    under_back_to_front,
)
from demos.transfer_function.skipping import (
    MACRO_CELL,
    MacroGrid,
    MacroWalk,
    cells_skipped,
    empty_cells,
    heat,
    heat_max,
    macro_walk,
    minmax_grid,
    skipped_samples,
)
from viewer.rays import generate_rays  # the lecture's primary rays, shared with ray_tracing

__all__ = [
    "generate_rays", "gradient", "ray_box", "ray_cast", "ray_samples", "sample", "sample_count",
    "sample_nearest", "sample_trilinear", "shade", "skip_counts",
]


# --- sampling and reconstruction -----------------------------------------------------------------

def _texel_coords(volume: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, tuple[int, int, int]]:
    p = np.asarray(points, dtype=np.float64)
    if p.shape[-1] != 3:
        raise ValueError(f"points must be (..., 3) texture coordinates (u, v, w), got shape {p.shape}")
    if volume.ndim not in (3, 4):
        raise ValueError(f"volume must be (nz, ny, nx) or (nz, ny, nx, c), got shape {volume.shape}")
    nz, ny, nx = volume.shape[:3]
    return p, (nx, ny, nz)


def sample_trilinear(volume: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Trilinear reconstruction as GL's ``LINEAR`` filter with ``CLAMP_TO_EDGE``.

    ``points`` ``(..., 3)`` are texture coordinates ``(u, v, w)``. Per axis, ``s = u N - 0.5``
    (texel centres at ``(i + 0.5)/N``), ``i_0 = ⌊s⌋``, ``f = s - i_0``, indices clamped to
    ``[0, N - 1]``; the value is ``Σ`` over the 8 corners of ``Π (1 - f or f) · V[k, j, i]``.
    Returns ``points.shape[:-1]`` (or ``+ (c,)`` for a channelled volume) float64.
    """
    vol = np.asarray(volume)
    p, dims = _texel_coords(vol, points)
    idx, frac = [], []
    for axis, n in enumerate(dims):
        s = p[..., axis] * n - 0.5
        i0 = np.floor(s)
        frac.append(s - i0)
        i0 = i0.astype(np.int64)
        idx.append((np.clip(i0, 0, n - 1), np.clip(i0 + 1, 0, n - 1)))
    (x0, x1), (y0, y1), (z0, z1) = idx
    fx, fy, fz = frac
    if vol.ndim == 4:
        fx, fy, fz = fx[..., None], fy[..., None], fz[..., None]

    def v(z: np.ndarray, y: np.ndarray, x: np.ndarray) -> np.ndarray:  # the corners only, in float64
        return vol[z, y, x].astype(np.float64)

    def lerp(a: np.ndarray, b: np.ndarray, t: np.ndarray) -> np.ndarray:
        return a * (1.0 - t) + b * t

    c00 = lerp(v(z0, y0, x0), v(z0, y0, x1), fx)
    c10 = lerp(v(z0, y1, x0), v(z0, y1, x1), fx)
    c01 = lerp(v(z1, y0, x0), v(z1, y0, x1), fx)
    c11 = lerp(v(z1, y1, x0), v(z1, y1, x1), fx)
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz)


def sample_nearest(volume: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Nearest-neighbour reconstruction as GL's ``NEAREST`` filter: voxel ``⌊u N⌋`` clamped to ``[0, N-1]``.

    ``points`` ``(..., 3)`` texture coordinates; returns ``points.shape[:-1]`` (``+ (c,)``) float64.
    """
    vol = np.asarray(volume)
    p, dims = _texel_coords(vol, points)
    i, j, k = (np.clip(np.floor(p[..., a] * n).astype(np.int64), 0, n - 1) for a, n in enumerate(dims))
    return vol[k, j, i].astype(np.float64)


def sample(volume: np.ndarray, points: np.ndarray, reconstruction: str = "trilinear") -> np.ndarray:
    """:func:`sample_trilinear` or :func:`sample_nearest` by name."""
    if reconstruction == "trilinear":
        return sample_trilinear(volume, points)
    if reconstruction == "nearest":
        return sample_nearest(volume, points)
    raise ValueError(f"reconstruction must be 'trilinear' or 'nearest', got {reconstruction!r}")


def gradient(volume: np.ndarray, points: np.ndarray, voxel_world: Sequence[float],
             reconstruction: str = "trilinear") -> np.ndarray:
    """Central differences one voxel apart, in world units: ``(..., 3)`` float64.

    ``∂f/∂x ≈ (f(p + e_x/n_x) - f(p - e_x/n_x)) / (2 h_x)`` with texture offsets of one voxel
    and ``h`` = ``voxel_world`` ``(3,)``, the world size of a voxel along x, y, z.
    """
    p = np.asarray(points, dtype=np.float64)
    nz, ny, nx = volume.shape[:3]
    g = np.empty((*p.shape[:-1], 3))
    for axis, n in enumerate((nx, ny, nz)):
        off = np.zeros(3)
        off[axis] = 1.0 / n
        g[..., axis] = (sample(volume, p + off, reconstruction) - sample(volume, p - off, reconstruction)) \
            / (2.0 * voxel_world[axis])
    return g


def shade(color: np.ndarray, grad: np.ndarray, direction: np.ndarray,
          light: Sequence[float] = LIGHT, g0: float = GRADIENT_REF) -> np.ndarray:
    """Gradient shading with a head light (light and view along ``-direction``), two-sided.

    ``n = g / |g|``, ``d = |n · l|``, shaded colour ``c (k_a + k_d d) + k_s d^p``, blended with the
    unshaded colour by ``w = |g|^2 / (|g|^2 + g0^2)`` so homogeneous regions (no normal) stay
    unshaded and nothing jumps: ``c' = (1 - w) c + w (c (k_a + k_d d) + k_s d^p)``.
    ``color`` ``(..., 3)``, ``grad`` ``(..., 3)``, ``direction`` ``(..., 3)`` unit; returns ``(..., 3)``.
    """
    ka, kd, ks, shininess = light
    g2 = np.sum(grad * grad, axis=-1, keepdims=True)
    glen = np.sqrt(g2)
    n = grad / np.where(glen > 0, glen, 1.0)
    d = np.abs(np.sum(n * direction, axis=-1, keepdims=True))
    w = g2 / (g2 + g0 * g0)
    lit = color * (ka + kd * d) + ks * np.power(d, shininess)
    return (1.0 - w) * color + w * lit


# --- rays ----------------------------------------------------------------------------------------

def ray_box(origin: np.ndarray, direction: np.ndarray, box_min: Sequence[float], box_max: Sequence[float],
            ) -> tuple[np.ndarray, np.ndarray]:
    """Slab method: entry and exit parameters of rays ``o + t d`` in an axis-aligned box.

    Per axis ``t_a = (b_min - o)/d`` and ``t_b = (b_max - o)/d``; ``t_entry = max(max_axes min(t_a, t_b), 0)``
    (an eye inside the box starts at 0), ``t_exit = min_axes max(t_a, t_b)``; the ray misses when
    ``t_exit ≤ t_entry``. Direction components smaller than ``1e-12`` are replaced by ``±1e-12``
    (the GPU does the same) so no 0/0 occurs. ``origin`` ``(..., 3)`` or ``(3,)``, ``direction``
    ``(..., 3)``; returns two ``(...)`` float64 arrays.
    """
    o = np.asarray(origin, dtype=np.float64)
    d = np.asarray(direction, dtype=np.float64)
    d = np.where(np.abs(d) < 1e-12, np.where(d < 0, -1e-12, 1e-12), d)
    inv = 1.0 / d
    ta = (np.asarray(box_min, dtype=np.float64) - o) * inv
    tb = (np.asarray(box_max, dtype=np.float64) - o) * inv
    t_entry = np.maximum(np.max(np.minimum(ta, tb), axis=-1), 0.0)
    t_exit = np.min(np.maximum(ta, tb), axis=-1)
    return t_entry, t_exit


def sample_count(t_entry: np.ndarray, t_exit: np.ndarray, step: float) -> np.ndarray:
    """Samples at ``t_k = t_entry + (k + ½) Δs`` inside the box: ``n = ⌈(t_exit - t_entry)/Δs - ½⌉``
    (0 for a miss), at most :data:`MAX_STEPS`; ``(...)`` int64."""
    n = np.ceil((t_exit - t_entry) / step - 0.5)
    return np.clip(np.where(t_exit > t_entry, n, 0), 0, MAX_STEPS).astype(np.int64)


# --- the ray caster --------------------------------------------------------------------------------

class Caster:
    """Rays of one image and the classified sample ``k`` of any subset of them (shared by
    :func:`ray_cast` and :func:`ray_samples`)."""

    def __init__(self, volume: np.ndarray, view: np.ndarray, projection: np.ndarray, size: tuple[int, int],
                 box_min: Sequence[float], box_max: Sequence[float], step: float, opacity_nodes: np.ndarray,
                 color_nodes: np.ndarray, classification: str, reconstruction: str, opacity_correct: bool,
                 reference_step: float, shading: bool, classified: np.ndarray | None,
                 skipping: bool = False, macro_cell: int = MACRO_CELL,
                 rays: tuple[np.ndarray, np.ndarray] | None = None) -> None:
        if step <= 0:
            raise ValueError(f"step must be positive, got {step}")
        if classification not in ("post", "pre"):
            raise ValueError(f"classification must be 'post' or 'pre', got {classification!r}")
        self.vol = np.asarray(volume)
        self.bmin = np.asarray(box_min, dtype=np.float64)
        self.bmax = np.asarray(box_max, dtype=np.float64)
        self.eye, dirs = generate_rays(view, projection, size) if rays is None else rays  # or given rays
        dirs = dirs.reshape(-1, 3)
        t0, t1 = ray_box(self.eye, dirs, self.bmin, self.bmax)
        n = sample_count(t0, t1, step)
        self.n_pixels = len(dirs)
        self.hit = np.nonzero(n > 0)[0]
        self.d, self.t0, self.n = dirs[self.hit], t0[self.hit], n[self.hit]
        self.step, self.reference_step = step, reference_step
        self.opacity_nodes, self.color_nodes = opacity_nodes, color_nodes
        self.classification, self.reconstruction = classification, reconstruction
        self.opacity_correct, self.shading = opacity_correct, shading
        if classification == "pre" and classified is None:
            classified = classify_voxels(self.vol, opacity_nodes, color_nodes)
        self.classified = classified
        nz, ny, nx = self.vol.shape
        self.voxel_world = (self.bmax - self.bmin) / np.array([nx, ny, nz], dtype=np.float64)
        self.walk: MacroWalk | None = None  # empty-space skipping: the macro cells each ray walks
        self.skip = np.zeros((len(self.n), 0), bool)
        self.grid: MacroGrid | None = None
        if skipping:
            self.grid = grid = minmax_grid(self.vol, macro_cell)
            self.walk = macro_walk(grid, empty_cells(grid, opacity_nodes), self.bmin,
                                   grid.world_size(self.bmin, self.bmax, (nx, ny, nz)), self.eye, self.d,
                                   self.t0, self.n, step)
            self.skip = skipped_samples(self.walk, int(self.n.max()) if len(self.n) else 0)

    def front_to_back(self, termination: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Front-to-back compositing of every ray with early ray termination, skipping the samples of
        empty macro cells when the walk is on: colour ``(m, 3)``, opacity ``(m,)`` and the index of
        each ray's last sample taken ``(m,)`` (-1: none)."""
        n = self.n
        acc_c, acc_a = np.zeros((len(n), 3)), np.zeros(len(n))
        last = np.full(len(n), -1, np.int64)
        for k in range(int(n.max()) if len(n) else 0):
            live = (k < n) & (acc_a < termination)  # early ray termination
            if self.skip.shape[1]:
                live &= ~self.skip[:, k]  # empty-space skipping
            rays = np.nonzero(live)[0]
            if len(rays) == 0:
                if not np.any((k < n) & (acc_a < termination)):
                    break
                continue
            c, a = self.sample(k, rays)
            acc_c[rays], acc_a[rays] = over_front_to_back(acc_c[rays], acc_a[rays], c, a)
            last[rays] = k
        return acc_c, acc_a, last

    def sample(self, k: int, rays: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Colour ``(m, 3)`` and opacity ``(m,)`` of sample ``k`` (``t_k = t_entry + (k + ½) Δs``) of ``rays``."""
        t = self.t0[rays] + (k + 0.5) * self.step
        p = self.eye + t[:, None] * self.d[rays]
        tc = (p - self.bmin) / (self.bmax - self.bmin)
        if self.classification == "post":
            rgba = transfer_function(sample(self.vol, tc, self.reconstruction), self.opacity_nodes,
                                     self.color_nodes)
            c, a = rgba[:, :3], rgba[:, 3]
        else:
            assoc = sample(self.classified, tc, self.reconstruction)
            a = assoc[:, 3]
            ok = a > ALPHA_EPS
            c = np.where(ok[:, None], assoc[:, :3] / np.where(ok, a, 1.0)[:, None], 0.0)
        if self.opacity_correct:
            a = opacity_correction(a, self.step, self.reference_step)
        if self.shading:
            c = shade(c, gradient(self.vol, tc, self.voxel_world, self.reconstruction), self.d[rays])
        return c, a


def ray_cast(volume: np.ndarray, view: np.ndarray, projection: np.ndarray, size: tuple[int, int], *,
             box_min: Sequence[float], box_max: Sequence[float], step: float,
             opacity_nodes: np.ndarray, color_nodes: np.ndarray,
             classification: str = "post", compositing: str = "front_to_back",
             reconstruction: str = "trilinear", opacity_correct: bool = True,
             reference_step: float = REFERENCE_STEP, termination: float = 1.0, shading: bool = False,
             background: Sequence[float] = (0.0, 0.0, 0.0), classified: np.ndarray | None = None,
             skipping: bool = False, macro_cell: int = MACRO_CELL, as_float: bool = False) -> np.ndarray:
    """Direct volume rendering by ray casting: the discrete ray integral per pixel.

    The lecture's ray integral ``I(D) = I_0 T(s_0, D) + ∫ q(s) T(s, D) ds`` split into steps of
    ``Δs`` becomes ``I(D) = Σ_i c_i Π_{j>i} T_j``: each sample contributes its colour ``α_i c_i``,
    attenuated by the transparency ``T_j = 1 - α_j`` of the samples in front of it. Per pixel:

    1. ray from the eye through the pixel centre (:func:`generate_rays`), clipped to the box
       (:func:`ray_box`); samples at ``t_k = t_entry + (k + ½) Δs`` (:func:`sample_count`);
    2. texture coordinate ``(p - box_min) / (box_max - box_min)``;
    3. classification — ``post``: reconstruct the scalar (``reconstruction``), then
       :func:`transfer_function`; ``pre``: reconstruct the pre-classified associated RGBA volume
       (:func:`classify_voxels`, or ``classified``) and recover ``c = (α c)/α``;
    4. optional :func:`opacity_correction` for ``Δs ≠ Δs0`` and gradient :func:`shade`;
    5. :func:`over_front_to_back` sample by sample from the eye (stopping once the opacity
       reaches ``termination``) or :func:`under_back_to_front` from the back; finally over the
       background: ``C + (1 - A) bg``. With ``skipping`` (front-to-back only) the samples in empty
       macro cells of ``macro_cell³`` voxels are skipped (:mod:`~demos.transfer_function.skipping`):
       the same image, fewer samples.

    ``volume`` ``(nz, ny, nx)`` scalars in ``[0, 1]``; ``view``, ``projection`` ``(4, 4)``;
    ``size`` ``(w, h)``. Returns ``(h, w, 3)`` uint8 (rounded like an 8-bit framebuffer), or
    float64 in ``[0, 1]`` with ``as_float``.
    """
    if compositing not in ("front_to_back", "back_to_front"):
        raise ValueError(f"compositing must be 'front_to_back' or 'back_to_front', got {compositing!r}")
    rc = Caster(volume, view, projection, size, box_min, box_max, step, opacity_nodes, color_nodes,
                classification, reconstruction, opacity_correct, reference_step, shading, classified,
                skipping and compositing == "front_to_back", macro_cell)
    n = rc.n
    acc_c = np.zeros((len(n), 3))
    acc_a = np.zeros(len(n))
    n_max = int(n.max()) if len(n) else 0
    if compositing == "front_to_back":
        acc_c, acc_a, _ = rc.front_to_back(termination)
    else:
        for k in range(n_max - 1, -1, -1):
            rays = np.nonzero(k < n)[0]
            c, a = rc.sample(k, rays)
            acc_c[rays], acc_a[rays] = under_back_to_front(acc_c[rays], acc_a[rays], c, a)
    return _over_background(rc, acc_c, acc_a, background, size, as_float)


def ray_samples(volume: np.ndarray, view: np.ndarray, projection: np.ndarray, size: tuple[int, int], *,
                box_min: Sequence[float], box_max: Sequence[float], step: float,
                opacity_nodes: np.ndarray, color_nodes: np.ndarray, classification: str = "post",
                reconstruction: str = "trilinear", opacity_correct: bool = True,
                reference_step: float = REFERENCE_STEP, shading: bool = False,
                classified: np.ndarray | None = None, **_: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every classified sample of every ray, for compositing by :func:`composite_front_to_back` or
    :func:`composite_back_to_front`: colours ``(h w, n_max, 3)``, opacities ``(h w, n_max)``
    (0 past a ray's last sample and for rays that miss the box), ordered from the eye, and the
    pixel indices ``(m,)`` of the rays that hit. Same rays and samples as :func:`ray_cast`."""
    rc = Caster(volume, view, projection, size, box_min, box_max, step, opacity_nodes, color_nodes,
                classification, reconstruction, opacity_correct, reference_step, shading, classified)
    n_max = int(rc.n.max()) if len(rc.n) else 0
    colors = np.zeros((rc.n_pixels, n_max, 3))
    alphas = np.zeros((rc.n_pixels, n_max))
    for k in range(n_max):
        rays = np.nonzero(k < rc.n)[0]
        c, a = rc.sample(k, rays)
        colors[rc.hit[rays], k] = c
        alphas[rc.hit[rays], k] = a
    return colors, alphas, rc.hit


def skip_counts(volume: np.ndarray, view: np.ndarray, projection: np.ndarray, size: tuple[int, int], *,
                box_min: Sequence[float], box_max: Sequence[float], step: float, opacity_nodes: np.ndarray,
                color_nodes: np.ndarray, classification: str = "post", reconstruction: str = "trilinear",
                opacity_correct: bool = True, reference_step: float = REFERENCE_STEP, termination: float = 1.0,
                shading: bool = False, classified: np.ndarray | None = None, macro_cell: int = MACRO_CELL,
                **_: object) -> np.ndarray:
    """How many empty macro cells each pixel's ray skips (front-to-back, early termination as set),
    ``(h, w)`` int64 (0 where the ray misses the box): what ``show = skipped_cells`` draws."""
    rc = Caster(volume, view, projection, size, box_min, box_max, step, opacity_nodes, color_nodes,
                classification, reconstruction, opacity_correct, reference_step, shading, classified,
                True, macro_cell)
    _, acc_a, last = rc.front_to_back(termination)
    out = np.zeros(rc.n_pixels, np.int64)
    out[rc.hit] = cells_skipped(rc.walk, rc.n, last, acc_a >= termination)
    return out.reshape(size[1], size[0])


def skipped_cells_picture(counts: np.ndarray, hit: np.ndarray, res: Sequence[int],
                          background: Sequence[float]) -> np.ndarray:
    """What ``show = skipped_cells`` draws, ``(h, w, 3)`` in [0, 1]: ``heat(skipped / ⌈|res|⌉)`` (black →
    red → yellow → white) where the ray has samples (``hit``: n > 0), the background where it misses."""
    return np.where(hit[..., None], heat(counts / heat_max(res)), np.asarray(background, dtype=np.float64))


def hit_mask(view: np.ndarray, projection: np.ndarray, size: tuple[int, int], box_min: Sequence[float],
             box_max: Sequence[float], step: float, **_: object) -> np.ndarray:
    """Which pixels' rays take at least one sample of the box, ``(h, w)`` bool."""
    eye, dirs = generate_rays(view, projection, size)
    t0, t1 = ray_box(eye, dirs.reshape(-1, 3), np.asarray(box_min, float), np.asarray(box_max, float))
    return (sample_count(t0, t1, step) > 0).reshape(size[1], size[0])


def _over_background(rc: Caster, acc_c: np.ndarray, acc_a: np.ndarray, background: Sequence[float],
                     size: tuple[int, int], as_float: bool) -> np.ndarray:
    w, h = size
    bg = np.asarray(background, dtype=np.float64)
    img = np.broadcast_to(bg, (w * h, 3)).copy()
    img[rc.hit] = over_background(acc_c, acc_a, bg)
    img = np.clip(img, 0.0, 1.0).reshape(h, w, 3)
    return img if as_float else to_uint8(img)
