"""The magnified view of the rasterization demo on the CPU (demos/rasterization/displayed.py)."""

from __future__ import annotations

import numpy as np

from demos.rasterization import DEMO
from demos.rasterization import displayed as dp
from demos.rasterization.reference import bresenham
from demos.rasterization.scene import LABEL_A, grid_rect
from demos.rasterization.story import SQUARE


def _values(**kw):
    v = DEMO.schema.defaults()
    v.update(kw)
    return v


def test_edge_view_colours_the_sign_and_exact_zeros():
    v = _values(**SQUARE, show="E0")  # E_0 runs along y = 2.5: zero on row j = 2
    tex, unsure = dp.cells_texture(v)
    H = tex.shape[0]
    assert np.allclose(tex[H - 1 - 2, 5, :3], dp.E_COLOURS[2])   # on the edge
    assert np.allclose(tex[H - 1 - 5, 5, :3], dp.E_COLOURS[0])   # above it: inside (E < 0)
    assert np.allclose(tex[H - 1 - 0, 5, :3], dp.E_COLOURS[1])   # below it: outside
    assert not unsure.any() and (tex[..., 3] == 1).all()


def test_depth_view_is_the_label_times_the_nearness():
    v = _values(show="depth", show_b=False, depth_a=(0.5, 0.5, 0.5))
    tex, _ = dp.cells_texture(v)
    covered = tex[..., 3] == 1
    assert covered.any()
    assert np.allclose(tex[covered, :3], np.asarray(LABEL_A) * (0.12 + 1.08 * 0.5))


def test_gl_line_cells_leave_out_the_last_cell():
    v = _values(show_line=True, line=[[0.5, 1.5], [7.5, 4.5]])
    cells = dp.gl_line_cells(v)
    assert len(cells) == len(bresenham(0, 1, 7, 4)) - 1 and cells[-1].tolist() != [7, 4]
    lines = dp.lines_texture(v.with_(line_mode="gl"))
    assert not lines[..., 0].any() and lines[..., 1].sum() == len(cells)


def test_magnified_cells_show_the_checker_and_the_label():
    v = _values(show_b=False)
    size = (400, 280)
    out = dp.magnified(v, size)
    gx, gy, gw, _ = grid_rect(v, size)
    cell = gw / 24
    # the centre-ish of cell (0, 15) (top-left, empty) and of a cell inside A
    for (i, j), want in (((0, 15), dp.EMPTY[1]), ((9, 5), np.asarray(LABEL_A))):
        x = int(gx + (i + 0.2) * cell)
        y = int(size[1] - 1 - (gy + (j + 0.2) * cell))
        assert not out["ignore"][y, x], (i, j)
        assert np.allclose(out["image"][y, x], want)
    assert out["ignore"][0, 0]  # outside the grid


def test_bresenham_insets_and_gl_frames_where_the_shader_draws_them():
    v = _values(show_triangles=False, show_line=True, grid_w=8, grid_h=6, line=[[0.5, 1.5], [7.5, 4.5]])
    size = (400, 280)
    out = dp.magnified(v, size)
    gx, gy, gw, _ = grid_rect(v, size)
    cell = gw / 8

    def at(i: int, j: int, fx: float, fy: float) -> np.ndarray:
        return out["image"][int(size[1] - 1 - (gy + (j + fy) * cell)), int(gx + (i + fx) * cell)]

    assert np.allclose(at(0, 1, 0.5, 0.5), dp.BRESENHAM)  # first cell: inset square
    assert np.allclose(at(0, 1, 0.1, 0.5), dp.GL_FRAME)   # and GL's frame
    assert np.allclose(at(7, 4, 0.5, 0.5), dp.BRESENHAM)  # last cell: Bresenham's only
    assert not np.allclose(at(7, 4, 0.1, 0.5), dp.GL_FRAME)
