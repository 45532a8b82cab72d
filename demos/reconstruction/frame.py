"""The CPU reference of the image panels as the window shows them: each panel's reconstruction
(:func:`reference.reconstruct_content`, pbrt's weighted average) sampled the way ``show.frag``
samples its texture into the panel's body (``GL_NEAREST`` at 1:1 or larger, ``GL_LINEAR`` with
``CLAMP_TO_EDGE`` in a smaller thumbnail), then clamped or false-coloured; shared by the explain
inspector and the ``frame_*`` checks.

The texture is the reconstruction with its first row at the bottom (``recon.frag`` writes image
row ``r`` at ``gl_FragCoord.y = OUT − r − ½``), ``v_uv`` is 0..1 over the body.
"""

from __future__ import annotations

from functools import lru_cache
from types import SimpleNamespace

import numpy as np

from demos.reconstruction import reference as ref
from demos.reconstruction import scene


def _key(values) -> tuple:
    return (values.factor, values.samples, values.seed, values.sigma, values.g_radius, values.B, values.C, values.a)


@lru_cache(maxsize=8)
def _reconstruction(key: tuple, row: str, name: str) -> tuple[np.ndarray, np.ndarray]:
    names = ("factor", "samples", "seed", "sigma", "g_radius", "B", "C", "a")
    v = SimpleNamespace(**dict(zip(names, key, strict=True)), filter=name)  # what reconstruct_content reads
    img, wsum = ref.reconstruct_content(v, row, name, return_weights=True)
    img.setflags(write=False)
    wsum.setflags(write=False)
    return img, wsum


def reconstruction(values, row: str, name: str) -> tuple[np.ndarray, np.ndarray]:
    """``(I (OUT, OUT, 3), Σ f (OUT, OUT))`` float64, top row first, of content ``row`` with filter ``name``."""
    return _reconstruction(_key(values), row, name)


def panel_content(values, p: scene.Panel) -> tuple[str, str]:
    """The content (row) and the filter (column) of image panel ``p``."""
    return (values.row1, values.row2)[p.row], (values.filter, values.compare)[p.col]


def sample_texture(values, p: scene.Panel, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The texture at ``uv (..., 2)`` (0 at the body's bottom-left) as ``show.frag`` reads it:
    ``(rgb (..., 3), Σ f (...))``."""
    from viewer.textures import sample_bilinear, sample_nearest

    img, wsum = reconstruction(values, *panel_content(values, p))
    level = np.concatenate([img, wsum[..., None]], axis=-1)[::-1]  # the texture: first row at the bottom
    n = ref.OUT
    if p.body[2] >= n:  # magnified or 1:1: NEAREST
        t = sample_nearest(level, np.clip(uv, 0.0, 1.0 - 1e-9))
    else:  # a thumbnail: LINEAR, clamped to the edge texels
        t = sample_bilinear(level, np.clip(uv, 0.5 / n, 1 - 0.5 / n))
    return t[..., :3], t[..., 3]


def displayed(values, rgb: np.ndarray, wsum: np.ndarray) -> np.ndarray:
    """``show.frag``'s display of sampled values: ``clamp(I, 0, 1)`` or the false colours."""
    if values.display == "clamp":
        return np.clip(rgb, 0.0, 1.0)
    return ref.false_colour(rgb, wsum)


def image_panels(values, size: tuple[int, int]) -> list[scene.Panel]:
    return [p for p in scene.layout(values.view, size) if p.name == "image"]


def overlay_alpha(values, size: tuple[int, int]) -> np.ndarray:
    """Where the words drawn with Pillow over the frame cover it: ``(h, w)`` bool (stats from the CPU images)."""
    from demos.reconstruction.overlay import draw_overlay

    stats = {}
    for p in image_panels(values, size):
        img, wsum = reconstruction(values, *panel_content(values, p))
        out = (img.min(axis=-1) < 0.0) | (img.max(axis=-1) > 1.0)
        stats[(p.row, p.col)] = tuple(round(x, 4) for x in (float(img.min()), float(img.max()), float(out.mean()),
                                                             float((wsum == 0.0).mean())))
    return draw_overlay(size, values, stats)[..., 3] > 0


def frame_reference(values, size: tuple[int, int]) -> dict[str, np.ndarray]:
    """The image panels' pixels where the window draws them (top row first); everything else ignored."""
    w, h = size
    img = np.zeros((h, w, 3))
    ignore = np.ones((h, w), bool)
    for p in image_panels(values, size):
        bx, by, bw, bh = p.body
        jj, ii = np.mgrid[0:bh, 0:bw]
        uv = np.stack([(ii + 0.5) / bw, 1.0 - (jj + 0.5) / bh], axis=-1)  # row 0 of the body is its top
        rgb, wsum = sample_texture(values, p, uv)
        img[by:by + bh, bx:bx + bw] = displayed(values, rgb, wsum)
        ignore[by:by + bh, bx:bx + bw] = False
    ignore |= overlay_alpha(values, size)
    return {"image": img, "ignore": ignore}
