"""The projection demo's CPU picture (layout, inset, depth curve, frustum lines) and its explanations."""

from __future__ import annotations

import numpy as np
import pytest

from demos.projection import DEMO, study_matrices
from demos.projection.explain import explain_pixel
from demos.projection.picture import (
    FILL,
    KEY,
    curve_coverage,
    inset_picture,
    inset_rect,
    lit,
    thick_strip,
    view_layout,
    window_depth,
)
from demos.projection.world import frustum_corners, thick_segments
from viewer.raster import rasterize


def values(**kw):
    v = DEMO.schema.defaults()
    v.update(kw)
    return v


def test_inset_keeps_the_near_planes_aspect_and_fits_its_area():
    v = values(left=-1.0, right=1.0, bottom=-0.25, top=0.25)  # aspect 4
    area = (300, 160, 180, 160)
    x, y, w, h = inset_rect(v, area)
    assert w / h == pytest.approx(4.0, abs=0.05)
    assert area[0] <= x and x + w <= area[0] + area[2] and area[1] <= y


def test_layout_is_wide_or_tall():
    world, _side, inset, plot = view_layout((0, 0, 480, 320), True)
    assert world[2] == int(480 * 0.62) and inset[1] == 160 and plot[3] == 160
    world, _, _, _ = view_layout((0, 0, 300, 600), True)
    assert world[2] == 300 and world[1] > 0


@pytest.mark.parametrize("mode", ["perspective", "orthographic"])
def test_window_depth_is_0_at_near_and_1_at_far(mode):
    v = values(mode=mode, near=0.5, far=9.0)
    assert window_depth(v, np.array([0.5, 9.0])) == pytest.approx([0.0, 1.0], abs=1e-12)


def test_perspective_window_depth_is_the_lectures_hyperbola():
    v = values(near=1.0, far=7.0)
    d = np.array([1.5, 3.0, 6.0])
    n, f = 1.0, 7.0
    z_ndc = (f + n) / (f - n) - 2 * f * n / ((f - n) * d)
    assert window_depth(v, d) == pytest.approx((z_ndc + 1) / 2, abs=1e-12)


def test_a_thick_horizontal_segment_covers_its_rectangle_with_square_caps():
    clip, tris = thick_strip(np.array([[-0.5, 0.0], [0.5, 0.0]]), (100, 100), 2.0)
    cov = rasterize(clip, tris, (100, 100)).covered
    rows, cols = np.nonzero(cov)
    assert set(rows) == {49, 50} and cols.min() == 24 and cols.max() == 75  # 50 px + a 1-px cap each end


def test_thick_segments_drop_a_segment_with_an_end_behind_the_eye():
    a = np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]])
    b = np.array([[0.5, 0.0, 0.0, 1.0], [0.5, 0.0, 0.0, -1.0]])
    clip, tris, which = thick_segments(a, b, (64, 64), 3.0)
    assert which.tolist() == [0] and clip.shape == (4, 4) and tris.shape == (2, 3)


def test_frustum_corners_project_back_to_the_ndc_cube():
    v = values(frustum="fov", fov=50.0, aspect=1.3)
    m = study_matrices(v)
    c = np.hstack([frustum_corners(v), np.ones((8, 1))]) @ (m["projection"] @ m["view"]).T
    assert np.abs(c[:, :3] / c[:, 3:4]) == pytest.approx(np.ones((8, 3)), abs=1e-9)


def test_lighting_is_ambient_key_and_fill():
    c = np.array([0.5, 0.5, 0.5])
    assert lit(KEY[None, :] * 3.0, c[None, :])[0] == pytest.approx(c * (0.25 + 0.65 + 0.2 * max(KEY @ FILL, 0)))
    assert lit(-KEY[None, :], c[None, :])[0] == pytest.approx(c * (0.25 + 0.2 * max(-KEY @ FILL, 0)))


def test_the_curve_rises_from_near_to_far():
    cov = curve_coverage(values(), (160, 140), 2.0)
    rows, cols = np.nonzero(cov)
    left, right = rows[cols == cols.min()].mean(), rows[cols == cols.max()].mean()
    assert left > right + 100  # top row first: z_w = 0 at n (bottom), 1 at f (top)


def test_the_point_under_an_inset_pixel_lands_on_its_centre():
    v = values()
    size = (480, 320)
    _, _, inset_area, _ = view_layout((0, 0, *size), True)
    x, y, w, h = inset_rect(v, inset_area)
    pic = inset_picture(v, (w, h))
    rows, cols = np.nonzero(pic.raster.covered & ~pic.edge)
    r, c = rows[len(rows) // 2], cols[len(cols) // 2]
    pixel = (x + c, size[1] - (y + h) + r)
    e = explain_pixel(v, pixel, size, DEMO.new_camera())
    window = next(s for s in e.steps if s.label.startswith("window")).values["(x_w, y_w, z_w)"]
    assert window[:2] == pytest.approx([c + 0.5, h - 1 - r + 0.5], abs=1e-6)
    assert e.value == pytest.approx(pic.image[r, c]) and not e.edge


def test_every_sub_view_explains_something():
    v, cam = values(), DEMO.new_camera()
    for pixel in [(100, 160), (380, 60), (380, 250), (470, 300), (300, 5)]:
        e = explain_pixel(v, pixel, (480, 320), cam)
        assert e.steps
