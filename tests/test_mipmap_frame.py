"""The mipmap view's CPU picture (demos/mipmap/frame.py), its layouts and its explanation: no GL."""

from __future__ import annotations

import numpy as np
import pytest

from demos.mipmap import MipmapDemo
from demos.mipmap.checks import WithinPixelTolerance
from demos.mipmap.explain import explain_pixel
from demos.mipmap.frame import _spread, frame_pixels, ground_at, level_picked
from demos.mipmap.ground import SKY, pixel_footprint
from demos.mipmap.layout import footprint_layout, footprint_shapes, pyramid_layout
from demos.mipmap.reference import LEVEL_COLORS, d_ramp
from demos.mipmap.scene import ground_of, probe_footprint
from viewer.demo import Demo

SIZE = (480, 320)


def values(**kw):
    v = MipmapDemo.schema.defaults()
    v.update(kw)
    return v


def test_d_ramp_is_palette_glsl():
    c = LEVEL_COLORS
    out = d_ramp(np.array([-6.0, -1.5, 0.0, 2.25, 7.9, 8.0, 11.0]), 8)
    assert np.allclose(out[0], 1.0) and np.allclose(out[1], 0.5 * c[0] + 0.5)
    assert np.allclose(out[2], c[0]) and np.allclose(out[3], 0.75 * c[2] + 0.25 * c[3])
    assert np.allclose(out[4], 0.1 * c[7] + 0.9 * c[8]) and np.allclose(out[5], c[8]) and np.allclose(out[6], c[8])
    assert d_ramp(np.zeros((2, 3)), 8).shape == (2, 3, 3)


def test_level_picked_is_gl_nearest_mipmap_nearest():
    lam = np.array([-2.0, 0.4, 0.5, 0.51, 1.5, 1.51, 7.9, 30.0])
    assert level_picked(lam, 8).tolist() == [0, 0, 0, 1, 1, 2, 8, 8]


def test_spread_of_a_piecewise_linear_function_is_found_at_its_ends_and_knots():
    def tent(d):
        return np.abs(d - np.round(d))[..., None]  # knots at the integers and the half-integers

    dev, wide = _spread(lambda d: np.minimum(d, 3.0)[..., None], np.array([2.5]), np.array([2.0]), np.array([3.5]), 8)
    assert dev[0] == pytest.approx(0.5) and not wide[0]
    _, wide = _spread(tent, np.array([1.0]), np.array([0.0]), np.array([6.0]), 8)
    assert wide[0]  # more knots than are tried: left out as an edge


def test_pyramid_layout_halves_each_level_and_picks_a_lod_that_fits():
    lay = pyramid_layout(SIZE, (256, 256), 9)
    (x0, y0, w0, h0), (x1, y1, w1, h1) = lay.rects[:2]
    assert (w1, h1) == (w0 // 2, h0 // 2) and x1 == x0 + w0 + 4 and y1 + h1 == y0 + h0
    assert lay.lods[0] == pytest.approx(np.log2(256 / w0)) and lay.lods[8] == pytest.approx(8.0)
    px, py, pw, ph = lay.panel
    assert all(px <= r[0] and r[0] + r[2] <= px + pw and py <= r[1] and r[1] + r[3] <= py + ph for r in lay.rects)


def test_footprint_layout_centres_the_window_on_the_probe():
    v = values()
    fp = probe_footprint(v, SIZE)
    lay = footprint_layout(SIZE, fp, (256, 256))
    u0, v0, u1, v1 = lay.uv_rect
    assert ((u0 + u1) / 2, (v0 + v1) / 2) == pytest.approx(fp["uv"])
    assert lay.lod == int(lay.lod) and lay.panel[0] + lay.panel[2] == SIZE[0] - 5
    shapes = footprint_shapes(fp)
    assert np.abs(shapes["mip"]).max() == pytest.approx(fp["L"] / 2)  # the L×L square


def test_ground_at_matches_the_exact_footprint_and_brackets_d():
    v = values(yaw=30.0, pitch=20.0)
    cols, rows = np.array([100, 300, 200]), np.array([250, 200, 120])
    g = ground_at(v, SIZE, cols, rows)
    for i in range(3):
        fp = pixel_footprint(ground_of(v), SIZE, (int(cols[i]), int(rows[i])), (256, 256))
        assert g["D"][i] == pytest.approx(fp["D"]) and g["L"][i] == pytest.approx(fp["L"])
        assert g["D_lo"][i] <= g["D"][i] <= g["D_hi"][i] < g["D"][i] + 0.2
    down = ground_at(values(pitch=89.0), SIZE, np.array([240]), np.array([160]))
    assert down["D_hi"][0] - down["D_lo"][0] < 1e-3  # looking straight down the mapping is affine


def test_frame_pixels_know_the_sky_the_ground_and_the_insets():
    v = values(filter="levels")
    f = frame_pixels(v, SIZE, np.array([240, 240, 20, 470]), np.array([5, 200, 300, 5]))
    assert f["part"].tolist() == [0, 1, 3, 5]  # sky, ground, level 0 of the strip, the inset's panel
    assert np.allclose(f["color"][0], SKY) and f["level"][2] == 0


def test_within_pixel_tolerance_counts_only_compared_pixels():
    ref = {"image": np.zeros((2, 2, 3)), "tol": np.full((2, 2), 0.1), "edge": np.array([[True, False], [False, False]]),
           "ignore": np.array([[False, True], [False, False]])}
    gpu = np.zeros((2, 2, 3))
    gpu[0, 0] = gpu[0, 1] = 1.0  # an edge and an ignored pixel: not counted
    m = WithinPixelTolerance(0.0)
    assert m.evaluate(gpu, ref).passed
    gpu[1, 1] = 0.2
    assert m.evaluate(gpu, ref).value == pytest.approx(0.5) and not m.evaluate(gpu, ref).passed


def test_explain_gives_the_lectures_steps_for_a_ground_pixel():
    v = values()
    e = explain_pixel(v, (240, 200), SIZE)
    labels = " | ".join(s.label for s in e.steps)
    for word in ("texture coordinates", "derivatives", "L", "level of detail", "two levels", "trilinear"):
        assert word in labels
    fp = pixel_footprint(ground_of(v), SIZE, (240, 200), (256, 256))
    step = next(s for s in e.steps if s.formula == r"D = \log_2 L")
    assert step.values["D"] == pytest.approx(fp["D"]) and e.value is not None and 0 < e.tolerance < 0.1
    sky = explain_pixel(v, (240, 3), SIZE)
    assert np.allclose(sky.value, SKY)
    aniso = explain_pixel(values(filter="anisotropic"), (240, 200), SIZE)
    assert aniso.value is None and aniso.steps and aniso.note


def test_the_demo_explains():
    assert MipmapDemo.explain is not Demo.explain
