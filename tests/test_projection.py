"""The projection demo's CPU reference, and its GPU checks seen to fail when the shader is wrong."""

from __future__ import annotations

import numpy as np
import pytest

from demos.projection import (
    DEMO,
    look_at,
    perspective,
    pipeline,
    study_matrices,
    viewport,
    window_coords,
)
from demos.projection.checks import CHECK_CASES
from viewer.check_run import run_check
from viewer.params import ParamError
from viewer.render import instantiate, render_image
from viewer.shaders import ShaderLibrary


def test_pipeline_stages_follow_the_lecture():
    v = DEMO.schema.defaults()
    m = study_matrices(v)
    st = pipeline(np.array([[0.0, 0.5, 0.0]]), m["model"], m["view"], m["projection"], (200, 100))
    # the target is on the optical axis: centre of the window, in front of the camera
    assert st["eye"][0, :2] == pytest.approx([0, 0], abs=1e-12) and st["eye"][0, 2] < 0
    assert st["ndc"][0, :2] == pytest.approx([0, 0], abs=1e-12)
    assert st["window"][0, :2] == pytest.approx([100, 50])
    assert 0 < st["window"][0, 2] < 1
    np.testing.assert_allclose(st["clip"][0, :3] / st["clip"][0, 3], st["ndc"][0])


def test_point_on_near_plane_corner_maps_to_window_corner():
    p = perspective(-0.6, 0.6, -0.4, 0.4, 1.0, 7.0)
    eye_pt = np.array([[0.6, 0.4, -1.0]])
    st = pipeline(eye_pt, np.eye(4), np.eye(4), p, (320, 240))
    assert st["window"][0] == pytest.approx([320, 240, 0])


def test_depth_precision_is_hyperbolic():
    n, f = 0.1, 100.0
    p = perspective(-1, 1, -1, 1, n, f)
    d = np.array([n, 2 * n, 10 * n, f])
    clip = np.stack([np.zeros(4), np.zeros(4), -d, np.ones(4)], axis=1) @ p.T
    z = clip[:, 2] / clip[:, 3]
    assert z == pytest.approx((f + n) / (f - n) - 2 * f * n / ((f - n) * d))
    assert z[2] > 0.8  # 90 % of the range is gone by ten times the near distance


def test_window_coords_shape():
    v = DEMO.schema.defaults()
    assert window_coords(v, np.zeros((5, 3)), (64, 48)).shape == (5, 3)


@pytest.mark.parametrize(("overrides", "fragment"), [
    ({"near": 5.0, "far": 2.0}, "far (2) must be greater than near (5)"),
    ({"left": 1.0, "right": -1.0}, "right (-1) must be greater than left (1)"),
    ({"bottom": 1.0, "top": 0.5}, "top (0.5) must be greater than bottom (1)"),
    ({"eye": (0.0, 0.5, 0.0)}, "eye and target coincide"),
    ({"up": (0.0, 0.0, 0.0)}, "up is parallel"),
])
def test_validate_rejects_impossible_cameras(overrides, fragment):
    v = DEMO.schema.defaults()
    v.update(overrides)
    with pytest.raises(ParamError, match=fragment.replace("(", r"\(").replace(")", r"\)")):
        DEMO.validate(v)


def test_shot_shows_the_scene(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        img = render_image(ctx, inst.demo, (480, 270))
    finally:
        inst.release()
    assert img.shape == (270, 480, 3)
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 15  # not a blank frame (flat-shaded faces)
    r, g = img[..., 0].astype(int), img[..., 1].astype(int)
    red = (r > 100) & (r > 2 * g)
    assert red[:, 300:].sum() > 300  # the red cube fills part of the inset (what the camera sees)
    assert red[:, :290].sum() > 100  # and is in the world view


def test_look_at_and_viewport_exported():
    assert look_at((0, 0, 5), (0, 0, 0), (0, 1, 0))[2, 3] == pytest.approx(-5)
    assert viewport(0, 0, 2, 2)[0, 3] == 1


def test_checks_fail_when_the_glsl_matrix_is_wrong(ctx, broken_shaders, tmp_path):
    """Flip one sign in the GLSL perspective matrix: every perspective check must fail with PNGs."""
    f = broken_shaders / "common" / "transforms.glsl"
    text = f.read_text()
    assert "m[2][0] = (r + l) / (r - l);" in text
    f.write_text(text.replace("m[2][0] = (r + l) / (r - l);", "m[2][0] = -(r + l) / (r - l);"))
    lib = ShaderLibrary(broken_shaders)
    by_name = {c.name: c for c in DEMO.checks}
    for name in ("clip_offcentre", "markers_offcentre"):
        r = run_check(ctx, DEMO, by_name[name], lib, artifacts=tmp_path / "art")
        assert not r.passed and not r.error, (name, r.value, r.error)
        assert {p.name for p in r.artifacts} == {"reference.png", "gpu.png", "diff.png"}
        assert all(p.stat().st_size > 0 for p in r.artifacts)
    # the symmetric default frustum does not see that term (r + l = 0): the check is exact, not lucky
    assert run_check(ctx, DEMO, by_name["clip_default"], lib).passed


def test_checks_fail_when_the_orthographic_matrix_is_wrong(ctx, broken_shaders):
    f = broken_shaders / "common" / "transforms.glsl"
    f.write_text(f.read_text().replace("m[2][2] = -2.0 / (f - n);", "m[2][2] = 2.0 / (f - n);"))
    r = run_check(ctx, DEMO, {c.name: c for c in DEMO.checks}["clip_ortho"], ShaderLibrary(broken_shaders))
    assert not r.passed and r.value > 1e-3


def test_check_cases_cover_off_centre_and_orthographic():
    assert any(p.get("mode") == "orthographic" for p in CHECK_CASES.values())
    assert any(p.get("left", -1) + p.get("right", 1) != 0 for p in CHECK_CASES.values())
