"""marching_cubes: the 3D panels' shading reference, the layout, the view checks seen to fail, explain."""

from __future__ import annotations

import numpy as np

from demos.marching_cubes import DEMO, annotate, shading
from demos.marching_cubes.reference import CAMERA, case_triangles
from viewer.camera import OrbitCamera
from viewer.check_run import run_check


def test_face_normal_and_two_sided_lambert():
    tri = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    n = shading.face_normals(tri)
    np.testing.assert_allclose(n, [[0, 0, 1]])
    light = shading.LIGHT_DIR / np.linalg.norm(shading.LIGHT_DIR)
    ndotl, diffuse, color = shading.lambert(n, np.array([True]))
    assert np.isclose(ndotl[0], light[2]) and np.isclose(diffuse[0], light[2])
    np.testing.assert_allclose(color[0], shading.OUTSIDE_COLOR * (shading.K_A + shading.K_D * light[2]))
    ndotl, diffuse, color = shading.lambert(n, np.array([False]))  # the inside: N flipped, away from L
    assert ndotl[0] < 0 and diffuse[0] == 0
    np.testing.assert_allclose(color[0], shading.INSIDE_COLOR * shading.K_A)


def test_front_facing_is_counter_clockwise_on_screen():
    ccw = np.array([[[0.0, 0, 0, 1], [1, 0, 0, 1], [0, 1, 0, 1]]])
    assert shading.front_facing(ccw)[0] and not shading.front_facing(ccw[:, ::-1])[0]


def test_perspective_bary_sums_to_one_and_hits_the_corners():
    clip = np.array([[[-0.5, -0.5, 0.0, 1.0], [1.0, -1.0, 0.0, 2.0], [0.0, 1.5, 0.0, 3.0]]])
    size = (100, 80)
    ndc = clip[0, :, :2] / clip[0, :, 3:]
    win = (ndc + 1) / 2 * np.array(size)
    lam = shading.perspective_bary(clip, size, win[None, :, 0], win[None, :, 1])[0]
    np.testing.assert_allclose(lam, np.eye(3), atol=1e-12)
    mid = shading.perspective_bary(clip, size, np.array([[50.0]]), np.array([[40.0]]))[0, 0]
    assert np.isclose(mid.sum(), 1.0)


def test_wire_edge_is_one_on_an_edge_and_zero_inside():
    clip = np.array([[[-1.0, -1, 0, 1], [1, -1, 0, 1], [-1, 1, 0, 1]]])  # a right triangle over the view
    size = (64, 64)
    edge, _lam, d = shading.wire_edge(np.repeat(clip, 2, 0), size, (0, 0), np.array([0, 16]), np.array([63, 40]),
                                     1.0)
    # the corner pixel's centre is half a pixel from two edges: smoothstep(0, 1, 1/2) = 1/2; the other is far inside
    assert np.isclose(edge[0], 0.5) and edge[1] == 0.0
    np.testing.assert_allclose(d[1], [1 / 32, 1 / 64, 1 / 64], rtol=1e-9)  # |dλ/dx| + |dλ/dy| per pixel


def test_panels_split_wide_and_tall():
    assert annotate.panels("split", (400, 200)) == [("squares", (0, 0, 200, 200)), ("cubes", (200, 0, 200, 200))]
    assert annotate.panels("split", (200, 400)) == [("squares", (0, 200, 200, 200)), ("cubes", (0, 0, 200, 200))]
    assert annotate.panels("case", (300, 200)) == [("case", (0, 0, 300, 200))]


def test_view_checks_fail_on_planted_shading_bugs(ctx, broken_shaders):
    """k_d × 1.1 fails the split view; the wire's colour 0.08 → 0.088 fails the wireframe views."""
    by = {c.name: c for c in DEMO.checks}
    lib = broken_shaders.edit("marching_cubes/mesh.frag", "vec3 c = base * (0.25 + 0.75 * diffuse);",
                              "vec3 c = base * (0.25 + 0.825 * diffuse);")
    r = run_check(ctx, DEMO, by["view_split_metaballs"], lib)
    assert not r.passed and not r.error and r.value > 0.005, (r.value, r.error)
    broken_shaders.edit("marching_cubes/mesh.frag", "0.825 * diffuse", "0.75 * diffuse")  # undo the first
    lib = broken_shaders.edit("marching_cubes/mesh.frag", "c = mix(c, vec3(0.08, 0.08, 0.1), edge);",
                              "c = mix(c, vec3(0.088, 0.08, 0.1), edge);")
    for name in ("view_wireframe_torus", "view_case_7"):
        r = run_check(ctx, DEMO, by[name], lib)
        assert not r.passed and not r.error, (name, r.value, r.error)


def test_explain_gives_the_cell_case_and_the_lambert_terms(ctx, shaders):
    from viewer.render import instantiate, render_image

    inst = instantiate(ctx, DEMO, shaders)
    try:
        cam = OrbitCamera(**CAMERA)
        render_image(ctx, inst.demo, (480, 320), camera=cam, labels=False)
        sq = inst.demo.explain((120, 150), (480, 320), cam)
        labels = [s.label for s in sq.steps]
        assert any("case" in s for s in labels) and sq.value is not None
        mesh = inst.demo.explain((360, 160), (480, 320), cam)
        lam = next(s for s in mesh.steps if s.label.startswith("Lambert"))
        assert {"N · L", "c"} <= set(lam.values) and np.allclose(mesh.value, lam.values["c"])
        bg = inst.demo.explain((250, 10), (480, 320), cam)
        assert bg.value is None and bg.steps
    finally:
        inst.release()


def test_case_triangles_lie_on_edge_midpoints():
    t = case_triangles(1)
    assert t.shape == (1, 3, 3) and set(np.abs(t).reshape(-1)) <= {0.0, 1.0}
