"""The ray tracer's views on the CPU (what trace.frag shows per ray), the exact shared-edge rays of the
checks, and the pixel explanations."""

from __future__ import annotations

import numpy as np

from demos.ray_tracing import DEMO, Material, build_scene, trace
from demos.ray_tracing.checks import check_camera, exact_edge_rays, expected_exact_edge_hits
from demos.ray_tracing.explain import _taps
from demos.ray_tracing.reference import trace_rays
from demos.ray_tracing.views import depth_range, heat, view_colors
from viewer.compare import label_colors
from viewer.rays import generate_rays


class _Run:
    def __init__(self, **values):
        self.values = DEMO.schema.defaults().with_(**values)
        self.size = (64, 64)


def test_depth_range_brackets_every_hit():
    scene = build_scene()
    eye = np.array([4.0, 3.0, 5.0])
    near, far = depth_range(scene, eye)
    lo, _ = scene.bounds
    assert 0 < near < far and np.isclose(far, np.linalg.norm(np.array([lo[0], lo[1], lo[2]]) - eye))
    assert far >= np.linalg.norm(scene.corners.reshape(-1, 3) - eye, axis=1).max()


def test_heat_ramp():
    assert heat(np.array([0.0, 1 / 3, 2 / 3, 1.0, 2.0])).tolist() == [
        [0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1], [1, 1, 1]]


def test_view_colors_of_known_rays():
    scene = build_scene()
    d = np.array([[0.0, -1.0, 0.0], [0.0, 1.0, 0.0]])  # down onto the ground (triangle 0), up into the sky
    tri, t = np.array([0, -1]), np.array([5.0, -1.0])
    eye = np.array([-2.9, 5.0, -2.9])
    assert np.allclose(view_colors("normals", scene, d, t, tri, eye)[0], [0.5, 1.0, 0.5])
    ids = view_colors("triangle_id", scene, d, t, tri, eye)
    assert np.allclose(ids[0] * 255, label_colors(np.array([0]))[0]) and np.allclose(ids[1], [0.2, 0.25, 0.34])
    tests = view_colors("triangle_tests", scene, d, t, tri, eye, tests=np.array([188, 0]))
    assert np.allclose(tests[1], 0.0) and np.allclose(tests[0], 0.7 + 0.3 * (1.0 / np.linalg.norm([0.3, 1, 0.5])))
    labels = view_colors("edge_rays", scene, d, t, tri, eye, labels=np.array([2, 3]))
    assert np.allclose(labels, [[1, 0, 1], [0, 1, 1]])


def test_trace_rays_is_trace_for_the_camera_rays():
    scene, mat = build_scene(), Material()
    view, proj = check_camera((24, 16))
    image = trace(scene, view, proj, (24, 16), (2.5, 4.5, 2.0), 1, True, mat)["image"]
    eye, d = generate_rays(view, proj, (24, 16))
    colors, _ = trace_rays(scene, eye, d.reshape(-1, 3), (2.5, 4.5, 2.0), 1, True, mat)
    assert np.array_equal(colors.reshape(16, 24, 3), image)


def test_exact_edge_rays_tie_to_the_lowest_index_and_skip_the_grid():
    o, _ = exact_edge_rays()
    rows = expected_exact_edge_hits(_Run())
    ground = rows[:, 0] >= 0
    assert np.all(rows[ground, 1] == 5000)  # t = 5 exactly: straight down from y = 5 onto y = 0
    assert rows[0, 0] == 0  # the corner (-3, -3): triangles 0 and 1 share it, the lower wins
    outside = (np.abs(o[:, 0]) > 3.1) | (np.abs(o[:, 2]) > 3.1)
    assert np.all(rows[outside, 2] == 0) and np.all(rows[outside, 0] == -1)
    brute = expected_exact_edge_hits(_Run(use_grid=False))
    assert np.array_equal(brute[:, :2], rows[:, :2]) and np.all(brute[:, 2] == build_scene().count)


def test_bilinear_taps_of_the_upscaled_view():
    values = DEMO.schema.defaults()
    low, taps, weights = _taps(values, (100, 50), (480, 320))
    assert low == (240, 160) and np.isclose(sum(weights), 1.0) and len(taps) == 4
    assert sorted(weights) == [0.0625, 0.1875, 0.1875, 0.5625]
    assert _taps(values.with_(render_scale=1.0), (100, 50), (480, 320)) == ((480, 320), [(100, 50)], [1.0])


def test_explain_walks_the_ray_and_agrees_with_the_picture(ctx, shaders):
    from viewer.explain import pixel_of
    from viewer.render import instantiate, render_image

    inst = instantiate(ctx, DEMO, shaders)
    try:
        cam = DEMO.new_camera()
        img = render_image(ctx, inst.demo, (160, 120), camera=cam, labels=False)
        e = inst.demo.explain((60, 80), (160, 120), cam)
        labels = [s.label for s in e.steps]
        assert "primary ray" in labels[1] and any("3D-DDA" in x for x in labels)
        assert any("nearest hit (watertight)" in x for x in labels) and any(x.startswith("Phong") for x in labels)
        assert any("shadow ray" in x for x in labels) and e.agrees(pixel_of(img, (60, 80)))
    finally:
        inst.release()
