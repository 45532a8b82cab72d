"""color: the displayed frame's CPU reference, its checks seen to fail, and explain."""

from __future__ import annotations

import numpy as np

from demos.color import DEMO
from demos.color import frame as fr
from demos.color import reference as ref
from demos.color.scene import XY_RANGE
from viewer.check_run import run_check


def _values(**kw):
    v = DEMO.schema.defaults()
    v.update(kw)
    return v


def test_hdr_sample_is_the_scene_at_texel_centres_and_clamps_at_the_border():
    scene = ref.hdr_scene()
    h, w = scene.shape[:2]
    uv = np.array([[(3 + 0.5) / w, 1 - (7 + 0.5) / h], [0.0, 1.0]])  # texel (3, 7) from the top; a corner
    got = fr.hdr_sample(uv)
    np.testing.assert_allclose(got[0], scene[7, 3], rtol=1e-6)
    np.testing.assert_allclose(got[1], scene[0, 0], rtol=1e-6)  # CLAMP_TO_EDGE: the top-left texel


def test_plot_xy_maps_the_plot_corners_to_the_xy_range():
    rect = (10, 20, 100, 200)
    xy = fr.plot_xy(rect, np.array([10.0, 110.0]), np.array([20.0, 220.0]))
    np.testing.assert_allclose(xy, [[XY_RANGE[0], XY_RANGE[2]], [XY_RANGE[1], XY_RANGE[3]]])


def test_overlay_mask_agrees_with_the_per_point_test():
    v = _values(compare_fit=True)
    rect = (0, 0, 120, 130)
    mask = fr.diagram_overlay_mask(v, rect, 0.5)
    jj, ii = np.mgrid[0:130:7, 0:120:7]
    point = fr.diagram_overlay(v, rect, 0.5, ii + 0.5, jj + 0.5)
    assert mask.any() and not mask.all()
    np.testing.assert_array_equal(mask[jj, ii], point)


def test_hdr_pixels_draw_zebra_stripes_by_the_panel_pixel():
    v = _values(show_clipping=True, tonemap="clamp", ev=0.0)
    bright = np.full((8, 3), 10.0)
    out = fr.hdr_pixels(v, bright, (np.arange(8), np.zeros(8, int)))
    np.testing.assert_allclose(out[:4], np.tile([1.0, 0.1, 0.1], (4, 1)))
    np.testing.assert_allclose(out[4:], np.ones((4, 3)))


def test_frame_checks_fail_when_the_sub_view_origin_is_added(ctx, broken_shaders):
    """gl_FragCoord − origin → + in the fill and in the zebra stripes: the diagram_* and hdr_* checks
    draw at the target's origin and pass; the frame checks see it."""
    by = {c.name: c for c in DEMO.checks}
    lib = broken_shaders.edit("color/diagram.frag", "(gl_FragCoord.xy - u_rect.xy)", "(gl_FragCoord.xy + u_rect.xy)")
    assert run_check(ctx, DEMO, by["diagram_brightest"], lib).passed
    r = run_check(ctx, DEMO, by["frame_default"], lib)
    assert not r.passed and not r.error and r.value > 0.1, (r.value, r.error)
    broken_shaders.edit("color/diagram.frag", "(gl_FragCoord.xy + u_rect.xy)", "(gl_FragCoord.xy - u_rect.xy)")
    lib = broken_shaders.edit("color/hdr.frag", "floor(gl_FragCoord.xy - u_origin)",
                              "floor(gl_FragCoord.xy + u_origin)")
    assert run_check(ctx, DEMO, by["hdr_clamp_over"], lib).passed
    r = run_check(ctx, DEMO, by["frame_fixed_Y_zebra"], lib)
    assert not r.passed and not r.error, (r.value, r.error)


def test_spectrum_ends_check_fails_with_full_end_weights(ctx, broken_shaders):
    lib = broken_shaders.edit("color/integrate.vert", "(i == 0 || i == 470)", "(i == 0 && i == 470)")
    r = run_check(ctx, DEMO, {c.name: c for c in DEMO.checks}["spectrum_ends"], lib)
    assert not r.passed and r.value > 0.5, (r.value, r.error)


def test_explain_walks_xy_to_srgb_and_the_hdr_pipeline(ctx, shaders):
    from viewer.render import instantiate, render_image

    inst = instantiate(ctx, DEMO, shaders)
    try:
        render_image(ctx, inst.demo, (480, 320), labels=False)
        e = inst.demo.explain((100, 150), (480, 320), None)
        labels = [s.label for s in e.steps]
        assert any("XYZ to linear sRGB" in s for s in labels) and e.value is not None
        L = fr.frame_layout((480, 320))
        x, y, w, h = L.hdr_image
        hdr = inst.demo.explain((x + w // 2, 320 - y - h // 2), (480, 320), None)
        assert any(s.label == "exposure" for s in hdr.steps) and hdr.value is not None
        x, y, w, h = L.spectra_plot
        spec = inst.demo.explain((x + w // 2, 320 - y - h // 2), (480, 320), None)
        assert spec.value is None and "lambda (nm)" in spec.steps[0].values
    finally:
        inst.release()
