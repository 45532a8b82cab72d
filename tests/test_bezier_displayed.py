"""The bezier editor's thick lines on the CPU (demos/bezier/displayed.py), the surface normal
reference, and "explain this pixel" (demos/bezier/explain.py)."""

from __future__ import annotations

import numpy as np

from demos.bezier import DEMO, scene
from demos.bezier import displayed as dp
from demos.bezier import reference as cpu
from demos.bezier.checks import collapsed_net
from demos.bezier.explain import explain_pixel


def _values(**kw):
    v = DEMO.schema.defaults()
    v.update(kw)
    return v


def test_surface_normal_is_unit_and_up_on_the_default_net():
    net = scene.effective_net(_values(mode="surface"))
    uv = scene.surface_grid(8)
    n = cpu.surface_normal(net, uv[:, 0], uv[:, 1])
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0)
    su, sv = cpu.bezier_surface_derivatives(net, uv[:, 0], uv[:, 1])
    assert np.allclose((n * su).sum(1), 0.0, atol=1e-12) and np.allclose((n * sv).sum(1), 0.0, atol=1e-12)
    assert n[len(n) // 2, 1] > 0  # u along x, v along z: the front side faces +y


def test_surface_normal_falls_back_at_a_collapsed_corner():
    net = np.asarray(collapsed_net(), dtype=np.float64).reshape(4, 4, 3)
    n = cpu.surface_normal(net, np.array([0.0, 0.5]), np.array([0.0, 0.5]))
    assert n[0].tolist() == [0.0, 1.0, 0.0]
    assert not np.allclose(n[1], [0.0, 1.0, 0.0])


def test_a_zero_length_segment_is_a_square_and_joins_overlap():
    px, py = np.meshgrid(np.arange(20) + 0.5, np.arange(20) + 0.5)
    a = np.array([[10.0, 10.0]])
    count, _ = dp._quads(a, a, 4.0, px, py)  # a 4 × 4 square around (10, 10)
    assert count.sum() == 16 and count[8:12, 8:12].all()
    pts = np.array([[2.0, 10.0], [10.0, 10.0], [10.0, 18.0]])  # an L: the caps overlap at the corner
    count, _ = dp._quads(pts[:-1], pts[1:], 4.0, px, py)
    assert count.max() == 2 and count[9, 9] == 2


def test_blending_twice_darkens_a_translucent_line():
    c = np.zeros((3, 3))
    out = dp._blend(c, (1.0, 1.0, 1.0, 0.5), np.array([0, 1, 2]))
    assert np.allclose(out[:, 0], [0.0, round(127.5) / 255, round((0.5 + 0.5 * 128 / 255) * 255) / 255])


def test_the_curve_is_drawn_where_the_reference_puts_it():
    v = _values(show_polygon=False, show_levels=False)
    size = (480, 320)
    pic = dp.picture(v, size)
    mid = dp.to_window(pic, cpu.de_casteljau(scene.effective_points(v), np.array([0.3])))
    col, ignore, strokes = dp.shade(pic, mid[:, 0], mid[:, 1])
    assert strokes[0] == 1 and not ignore[0] and np.allclose(col[0], scene.CURVE[:3], atol=1 / 255)


def test_explain_gives_the_de_casteljau_pyramid_at_the_nearest_t():
    v = _values()
    size = (480, 320)
    pic = dp.picture(v, size)
    t0 = 0.3
    p = dp.to_window(pic, cpu.de_casteljau(scene.effective_points(v), np.array([t0])))[0]
    pixel = (int(p[0]), int(size[1] - p[1]))
    e = explain_pixel(v, pixel, size)
    near = next(s for s in e.steps if s.label.startswith("the nearest point"))
    assert abs(near.values["t*"] - t0) < 0.01 and near.values["distance (px)"] < 1.0
    pyramid = next(s for s in e.steps if s.label.startswith("de Casteljau"))
    t = near.values["t*"]
    assert np.allclose(pyramid.values["B(t) = beta_0^(n)"], cpu.de_casteljau(scene.effective_points(v), t))
    assert len(pyramid.values) == len(v.points)  # levels 0..n-1 and the apex B(t)


def test_explain_outside_the_editor_and_in_surface_mode_has_steps():
    e = explain_pixel(_values(), (470, 160), (480, 320))
    assert e.value is None and e.steps and "inset" in e.steps[0].label
    e = explain_pixel(_values(mode="surface"), (240, 160), (480, 320))
    assert e.value is None and e.steps and e.note
