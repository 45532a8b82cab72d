"""What the magnified grid of the rasterization view shows, on the CPU (no GL): the small ``W × H``
cell pictures (:func:`cells_texture`, :func:`lines_texture`) and ``magnify.frag``'s compositing of
them per view pixel (:func:`magnified`), with the overlays drawn over it masked.

``magnify.frag``: the view pixel's centre in grid units is :math:`g = (x_f - o) / s_{cell}`
(``o`` the grid's bottom-left corner, ``s_cell = w_grid / W`` pixels per cell); the cell
:math:`c = \\mathrm{clamp}(\\lfloor g \\rfloor, 0, (W, H) - 1)`, :math:`f = g - c`; its colour is the
cell texel composited over the empty-cell checker, :math:`\\mathrm{mix}(e, c_{rgb}, a)`; a
Bresenham cell gets a yellow inset square where :math:`\\min(f, 1 - f) > 0.2`, a GL_LINES cell a
magenta frame where :math:`0.05 < \\min(f, 1 - f) < 0.15`.
"""

from __future__ import annotations

import numpy as np

from demos.rasterization import scene
from demos.rasterization.reference import bresenham, edge_values, line_mask, raster
from viewer.params import Values

EMPTY = (np.array([0.12, 0.13, 0.17]), np.array([0.145, 0.155, 0.20]))  # the checker, (c_x + c_y) even / odd
E_COLOURS = (np.array([0.16, 0.30, 0.62]), np.array([0.50, 0.17, 0.17]), np.array([0.85, 0.75, 0.15]))
BRESENHAM = np.array([1.0, 0.86, 0.2])
GL_FRAME = np.array([1.0, 0.3, 0.95])
SS_GREY = 0.93           # the resolved coverage's grey (passes.cells_image)
AA_PX = 1.5              # antialiasing / rounding margin around every overlay (pixels)
DEPTH_TIE = 1e-5         # two triangles' depths closer than this: the depth test may go either way
E_TIE = 1e-4             # |E_i| below this (and not exactly 0): float32 may flip its sign


def cells_texture(values: Values) -> tuple[np.ndarray, np.ndarray]:
    """The cell picture ``passes.cells_image`` draws for the current ``show``: ``(H, W, 4)``
    float64 RGBA, top row first, and the cells whose value float32 may decide either way."""
    W, H = scene.grid_size(values)
    tex = np.zeros((H, W, 4))
    unsure = np.zeros((H, W), dtype=bool)
    if not values.show_triangles:
        return tex, unsure
    show = values.show
    tris, deps = scene.triangles(values), scene.depths(values)
    if show in ("E0", "E1", "E2"):
        e = edge_values(tris[0], (W, H))[int(show[1])]
        tex[..., :3] = np.where((e < 0)[..., None], E_COLOURS[0], np.where((e > 0)[..., None], E_COLOURS[1],
                                                                           E_COLOURS[2]))
        tex[..., 3] = 1.0
        return tex, (np.abs(e) < E_TIE) & (e != 0)
    samples, pattern = scene.sampling(values)
    if show == "coverage" and samples > 1:
        cov = raster(tris, (W, H), samples=samples, pattern=pattern).coverage
        tex[..., :3] = SS_GREY * cov[..., None]
        tex[..., 3] = cov
        return tex, unsure
    r = raster(tris, (W, H), deps, scene.colors(values))
    labels = np.array([scene.LABEL_A, scene.LABEL_B])
    hit = r.tri_id >= 0
    if show == "barycentric":
        tex[..., :3] = r.attrs["color"]
    elif show == "depth":  # grid.frag: u_color * mix(0.12, 1.2, 1 - z_w)
        tex[..., :3] = labels[np.maximum(r.tri_id, 0)] * (0.12 + 1.08 * (1.0 - r.depth))[..., None]
    else:
        tex[..., :3] = labels[np.maximum(r.tri_id, 0)]
    tex[..., 3] = hit
    tex[~hit] = 0.0
    if len(tris) == 2:
        ra, rb = raster(tris[:1], (W, H), deps[:1]), raster(tris[1:], (W, H), deps[1:])
        unsure |= ra.covered & rb.covered & (np.abs(ra.depth - rb.depth) < DEPTH_TIE)
    return tex, unsure


def gl_line_cells(values: Values) -> np.ndarray:
    """GL_LINES' cells from end centre to end centre by the diamond-exit rule: in each step along
    the major axis the cell whose diamond the line crosses — Bresenham's cell away from midpoint
    ties — and not the last cell (the line ends inside its diamond). ``(n, 2)`` int64.

    Measured against llvmpipe for lines drawn left to right with ``|Δy| ≤ Δx`` (the default line
    among them); other directions and ties may differ there, so the check uses such a line."""
    return bresenham(*scene.line(values))[:-1]


def lines_texture(values: Values) -> np.ndarray:
    """``passes.lines_image``: ``(H, W, 2)`` bool, Bresenham's cells (r) and GL_LINES' cells (g)."""
    W, H = scene.grid_size(values)
    out = np.zeros((H, W, 2), dtype=bool)
    if values.show_line:
        if values.line_mode in ("bresenham", "both"):
            out[..., 0] = line_mask(bresenham(*scene.line(values)), (W, H))
        if values.line_mode in ("gl", "both"):
            out[..., 1] = line_mask(gl_line_cells(values), (W, H))
    return out


def _segment_px(gx: np.ndarray, gy: np.ndarray, a: np.ndarray, b: np.ndarray, sx: float, sy: float) -> np.ndarray:
    """Distance in pixels from grid points ``(gx, gy)`` to the segment ``a b`` (grid units)."""
    ax, ay, bx, by = a[0] * sx, a[1] * sy, b[0] * sx, b[1] * sy
    px, py = gx * sx, gy * sy
    dx, dy = bx - ax, by - ay
    t = np.clip(((px - ax) * dx + (py - ay) * dy) / max(dx * dx + dy * dy, 1e-12), 0.0, 1.0)
    return np.hypot(px - ax - t * dx, py - ay - t * dy)


def overlay_mask(values: Values, gx: np.ndarray, gy: np.ndarray, view: tuple[int, int],
                 rect: tuple[int, int, int, int]) -> np.ndarray:
    """Where ``demo._overlay`` may draw over the cells at grid points ``(gx, gy)``: grid lines,
    centre or sample dots, triangle edges, the ideal line and its ends, the corner handles."""
    W, H = scene.grid_size(values)
    sx, sy = rect[2] / W, rect[3] / H
    cell_px = min(sx, sy)
    scale = view[1] / 540
    hit = np.minimum(np.abs(gx - np.round(gx)) * sx, np.abs(gy - np.round(gy)) * sy) < max(1.0, scale) / 2 + AA_PX
    if values.show_triangles and values.show_centres:
        samples, pattern = scene.sampling(values) if values.show == "coverage" else (1, "grid")
        from viewer.raster import sample_offsets

        offsets = sample_offsets(samples, pattern) if samples > 1 else np.zeros((1, 2))
        r = max(5.0, 0.42 * cell_px) / 2
        if samples > 1:
            r = max(3.0, (0.2 if samples == 4 else 0.13) * cell_px) / 2
        fx, fy = gx - np.floor(gx), gy - np.floor(gy)
        for o in offsets:
            hit |= np.hypot((fx - 0.5 - o[0]) * sx, (fy - 0.5 - o[1]) * sy) < r + AA_PX
    tris = scene.triangles(values)
    if values.show_triangles:
        for t in tris:
            for i in range(3):
                hit |= _segment_px(gx, gy, t[i], t[(i + 1) % 3], sx, sy) < 2.5 * scale + AA_PX
        handle = max(11.0 * scale, 0.5 * cell_px) / 2 + 2.0 * scale
        for p in tris.reshape(-1, 2):
            hit |= np.hypot((gx - p[0]) * sx, (gy - p[1]) * sy) < handle + AA_PX
    if values.show_line:
        x0, y0, x1, y1 = scene.line(values)
        a, b = np.array([x0 + 0.5, y0 + 0.5]), np.array([x1 + 0.5, y1 + 0.5])
        hit |= _segment_px(gx, gy, a, b, sx, sy) < 1.0 * scale + AA_PX
        end = max(9.0 * scale, 0.4 * cell_px) / 2 + 2.0 * scale
        for p in (a, b):
            hit |= np.hypot((gx - p[0]) * sx, (gy - p[1]) * sy) < end + AA_PX
    return hit


def magnified(values: Values, view: tuple[int, int], shown: tuple[float, float, float, float] | None = None
              ) -> dict[str, np.ndarray]:
    """The view's expected pixels ``(h, w, 3)`` float64 (``magnify.frag`` over the CPU cell
    pictures) and the pixels to ignore: outside the magnified grid, under an overlay, on an inset's
    or frame's boundary (within 1 px), or in a cell float32 may decide either way."""
    w, h = view
    W, H = scene.grid_size(values)
    rect = scene.grid_rect(values, view, shown)
    gx0, gy0, gw, gh = rect
    cell = gw / W
    image = np.zeros((h, w, 3))
    ignore = np.ones((h, w), dtype=bool)
    rows = np.arange(h)[:, None]
    cols = np.arange(w)[None, :]
    yb = h - 1 - rows  # GL's row, bottom-up
    inside = (cols >= gx0) & (cols < gx0 + gw) & (yb >= gy0) & (yb < gy0 + gh)
    g_x = (cols + 0.5 - gx0) / cell + 0 * rows
    g_y = (yb + 0.5 - gy0) / cell + 0 * cols
    cx = np.clip(np.floor(g_x), 0, W - 1).astype(int)
    cy = np.clip(np.floor(g_y), 0, H - 1).astype(int)
    fx, fy = g_x - cx, g_y - cy
    tex, unsure = cells_texture(values)
    texel = tex[H - 1 - cy, cx]
    empty = np.where((((cx + cy) & 1) == 0)[..., None], EMPTY[0], EMPTY[1])
    col = empty + (texel[..., :3] - empty) * np.clip(texel[..., 3:], 0.0, 1.0)
    lines = lines_texture(values)[H - 1 - cy, cx]
    edge = np.minimum(np.minimum(fx, 1 - fx), np.minimum(fy, 1 - fy))
    bits = {"bresenham": 1, "gl": 2, "both": 3}[values.line_mode] if values.show_line else 0
    near = np.zeros((h, w), dtype=bool)
    if bits & 1:
        col = np.where((lines[..., 0] & (edge > 0.2))[..., None], BRESENHAM, col)
        near |= lines[..., 0] & (np.abs(edge - 0.2) * cell < 1.0)
    if bits & 2:
        col = np.where((lines[..., 1] & (edge > 0.05) & (edge < 0.15))[..., None], GL_FRAME, col)
        near |= lines[..., 1] & ((np.abs(edge - 0.05) * cell < 1.0) | (np.abs(edge - 0.15) * cell < 1.0))
    image[:] = np.clip(col, 0.0, 1.0)
    ignore = ~inside | near | unsure[H - 1 - cy, cx] | overlay_mask(values, g_x, g_y, view, rect)
    return {"image": image, "ignore": ignore}
