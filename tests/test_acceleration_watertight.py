"""The acceleration demo's watertight triangle test (the ray-tracing demo's GLSL, included) and its pixel
explanations."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from demos.acceleration import DEMO, build
from demos.acceleration.explain import _taps
from demos.acceleration.overlay import heat
from demos.acceleration.primitives import TRIANGLE_TEST, triangle_test
from demos.acceleration.scene import ground_triangles
from viewer.paths import SHADER_ROOT
from viewer.rays import watertight
from viewer.shaders import ShaderLibrary


def test_the_shader_tests_triangles_with_the_ray_tracing_demos_watertight_glsl():
    src = (SHADER_ROOT / "acceleration" / "triangle.glsl").read_text()
    assert '#include "ray_tracing/triangle.glsl"' in src and "watertight(r, id, t, b1, b2)" in src
    files = ShaderLibrary(SHADER_ROOT).assemble("acceleration/trace.frag").files
    assert Path(SHADER_ROOT / "ray_tracing" / "triangle.glsl").resolve() in {Path(f).resolve() for f in files}


def test_rays_through_shared_ground_edges_never_slip_through():
    tri = ground_triangles()
    xs, zs = np.unique(tri[:, :, 0]), np.unique(tri[:, :, 2])
    gx, gz = np.meshgrid(np.concatenate([xs, (xs[1:] + xs[:-1]) / 2]), np.concatenate([zs, (zs[1:] + zs[:-1]) / 2]))
    o = np.stack([gx.ravel(), np.full(gx.size, 2.0), gz.ravel()], axis=1)  # vertices, edge midpoints, centres
    d = np.tile([0.0, -1.0, 0.0], (len(o), 1))
    for kind in ("bvh_sah", "grid", "kdtree"):
        hits = build(kind, tri).intersect(o, d)
        assert TRIANGLE_TEST is watertight and (hits.triangle >= 0).all(), kind  # 0 leaks
        assert np.allclose(hits.t, 2.0 - tri[0, 0, 1])


def test_triangle_test_is_watertight_near_edges_and_moller_trumbore_elsewhere():
    tri = np.array([[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]])
    o = np.array([[0.25, 0.25, 1.0], [0.5, 0.5, 1.0], [0.9, 0.9, 1.0]])
    d = np.tile([0.0, 0.0, -1.0], (3, 1))
    t, inside, margin = triangle_test(tri, o, d, np.zeros(3, dtype=np.int64))
    assert inside.tolist() == [True, True, False] and np.allclose(t[:2], 1.0)
    assert np.isclose(margin[0], 0.25) and margin[1] < 1e-12


def test_heat_and_bilinear_taps():
    assert heat(np.array([0.0, 1.0])).tolist() == [[0, 0, 0], [1, 1, 1]]
    values = DEMO.schema.defaults().with_(view="3d")
    low, taps, weights = _taps(values, (10, 20), (480, 320))
    assert low == (240, 160) and len(taps) == 4 and np.isclose(sum(weights), 1.0)


def test_explain_in_both_views(ctx, shaders):
    from viewer.explain import pixel_of
    from viewer.render import instantiate, render_image

    for view, pixel in (("3d", (60, 50)), ("2d", (40, 40))):
        inst = instantiate(ctx, DEMO, shaders, DEMO.schema.defaults().with_(view=view))
        try:
            cam = DEMO.new_camera()
            img = render_image(ctx, inst.demo, (160, 120), camera=cam, labels=False)
            e = inst.demo.explain(pixel, (160, 120), cam)
            assert e.steps and e.value is not None and e.agrees(pixel_of(img, pixel)), (view, e)
            labels = " / ".join(s.label for s in e.steps)
            assert ("walk through" in labels and "watertight" in labels) if view == "3d" else "unit square" in labels
        finally:
            inst.release()
