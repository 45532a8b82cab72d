"""What the mipmap demo's parameters mean, shared by its GL passes and the CPU sides of its checks:
the texture, the camera over the ground, the probed pixel; and the ground plane's mesh. Plain
numpy, no GL (the earth and a user's image are decoded by :mod:`viewer.textures` on first use).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from demos.mipmap.ground import Ground, pixel_footprint, quad_d_region
from demos.mipmap.reference import build_pyramid, build_ripmap, checkerboard
from viewer.params import Values
from viewer.textures import earth_texture, image_texture


def texture_image(values: Values) -> np.ndarray:
    """The texture the parameters name: ``(h, w, 3)`` uint8, row 0 at ``v = 0``. A user's file is
    resized to powers of two (so every mip level halves exactly, as the CPU pyramid assumes)."""
    if values.texture == "earth":
        return earth_texture()
    if values.texture == "file":
        return image_texture(values.texture_file, power_of_two=True)
    return _checker(values.tex_size, values.squares)


@lru_cache(maxsize=4)
def _checker(size: int, squares: int) -> np.ndarray:
    """:func:`reference.checkerboard`, made once per size (0.7 s at 2048²) and read-only."""
    img = checkerboard(size, squares)
    img.flags.writeable = False
    return img


def texture_size(values: Values) -> tuple[int, int]:
    """``(w, h)`` in texels of level 0."""
    if values.texture == "checker":
        return values.tex_size, values.tex_size
    h, w = texture_image(values).shape[:2]
    return w, h


def ground_of(values: Values) -> Ground:
    """The camera and uv mapping: one texture repeat is ``period`` wide, its texels square."""
    w, h = texture_size(values)
    return Ground(height=values.height, pitch=values.pitch, yaw=values.yaw, fov=values.fov,
                  period=(values.period, values.period * h / w))


def probe_pixel(values: Values, size: tuple[int, int]) -> tuple[int, int]:
    """The probed pixel ``(column, row)``, row 0 at the top."""
    w, h = size
    fx, fy = values.probe
    return min(int(fx * w), w - 1), min(int(fy * h), h - 1)


def probe_footprint(values: Values, size: tuple[int, int]) -> dict[str, Any]:
    """The exact footprint of the probed pixel (:func:`demos.mipmap.ground.pixel_footprint`)."""
    return pixel_footprint(ground_of(values), size, probe_pixel(values, size), texture_size(values))


def d_region(values: Values, size: tuple[int, int], max_fd_error: float = 0.05) -> dict[str, np.ndarray]:
    """The exact ``D`` and the pixels the D checks compare (:func:`demos.mipmap.ground.quad_d_region`)."""
    return quad_d_region(ground_of(values), size, texture_size(values), max_fd_error)


def ripmap_of(img: np.ndarray) -> list[list[np.ndarray]]:
    """The ripmap the CPU half of ``compare=ripmap`` samples: of level 0, or of level 1 for an image
    over 512×1024 texels (the earth's starts at 1024×512 to stay near 25 MB)."""
    return build_ripmap(img if img.shape[0] * img.shape[1] <= 512 * 1024 else build_pyramid(img)[1])


# --- the ground plane's mesh -------------------------------------------------------------------

def grid_lines(extent: float = Ground.extent) -> np.ndarray:
    """Grid coordinates: every 16 m within 256 m of the eye, every 256 m beyond (to ``extent``)."""
    coarse = np.arange(256.0, extent + 1.0, 256.0)
    return np.unique(np.concatenate([-coarse[::-1], np.arange(-256.0, 256.0 + 1.0, 16.0), coarse]))


GRID_CELLS = (len(grid_lines()) - 1) ** 2


def ground_mesh(g: Ground) -> np.ndarray:
    """The plane ``|X|, |Z| ≤ extent`` as two triangles per grid cell: ``(6 n, 4)`` float32 rows
    ``X, Z, u, v``.

    ``uv = (X / period_u, -Z / period_v)`` minus a whole number of repeats per cell (invisible
    with ``GL_REPEAT``): interpolating uv values of ±500 across one huge quad costs float32
    about 0.05 texel on llvmpipe (bilinear errors of 10/255 at checker edges); per-cell uv stays
    small. A tensor grid has no T-junctions, so no cracks.
    """
    lines = grid_lines(g.extent)
    x0, z0 = np.meshgrid(lines[:-1], lines[:-1], indexing="ij")
    x1, z1 = np.meshgrid(lines[1:], lines[1:], indexing="ij")
    x0, z0, x1, z1 = (a.reshape(-1) for a in (x0, z0, x1, z1))
    pu, pv = g.period
    origin = np.stack([np.floor(x0 / pu), np.floor(-z1 / pv)], axis=-1)  # whole repeats per cell
    corners = [(x0, z0), (x1, z0), (x1, z1), (x0, z0), (x1, z1), (x0, z1)]
    rows = []
    for cx, cz in corners:
        uv = np.stack([cx / pu, -cz / pv], axis=-1) - origin
        rows.append(np.column_stack([cx, cz, uv]))
    return np.stack(rows, axis=1).reshape(-1, 4).astype(np.float32)


def rect_strip(x: float, y: float, w: float, h: float) -> np.ndarray:
    """A closed rectangle as a line strip ``(5, 3)`` float64 (z = 0)."""
    return np.array([[x, y, 0], [x + w, y, 0], [x + w, y + h, 0], [x, y + h, 0], [x, y, 0]], dtype=np.float64)
