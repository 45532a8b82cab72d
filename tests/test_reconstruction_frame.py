"""reconstruction: the displayed panels' CPU references, their checks seen to fail, and explain."""

from __future__ import annotations

import numpy as np

from demos.reconstruction import DEMO, scene
from demos.reconstruction import frame as fr
from demos.reconstruction import reference as ref
from demos.reconstruction.plot_frame import _stamp
from viewer.check_run import run_check

CHECKS = {c.name: c for c in DEMO.checks}


def _values(**kw):
    v = DEMO.schema.defaults()
    v.update(kw)
    return v


def test_a_magnified_panel_shows_the_reconstruction_texel_by_texel():
    v = _values(view="images", display="clamp")
    p = next(p for p in scene.layout("images", (560, 640)) if p.name == "image")
    assert p.body[2] == ref.OUT
    img, _ = fr.reconstruction(v, *fr.panel_content(v, p))
    uv = np.array([[(10 + 0.5) / ref.OUT, 1 - (20 + 0.5) / ref.OUT]])  # texel (10, 20) from the top
    rgb, _ = fr.sample_texture(v, p, uv)
    np.testing.assert_allclose(rgb[0], img[20, 10])


def test_false_colour_display_marks_samples_out_of_reach():
    v = _values(display="out of range")
    out = fr.displayed(v, np.array([[0.5, 0.5, 0.5], [1.2, 0.5, 0.5]]), np.array([0.0, 1.0]))
    np.testing.assert_allclose(out[0], [1.0, 0.0, 1.0])  # Σ f = 0: magenta
    assert out[1, 0] > out[1, 2]  # > 1: red


def test_stamp_draws_a_square_capped_quad_with_the_tie_rule():
    img = np.zeros((10, 10, 3))
    _stamp(img, np.array([[2.0, 5.0]]), np.array([[6.0, 5.0]]), 2.0, (1.0, 1.0, 1.0))
    rows, cols = np.nonzero(img[..., 0])
    assert set(rows) == {4, 5} and set(cols) == set(range(1, 7))  # x in [1, 7), y in [4, 6)


def test_frame_checks_fail_when_the_thumbnails_are_not_filtered(ctx, shaders, monkeypatch):
    """NEAREST for a thumbnail (a python-side plant in Show.draw): only the frame check sees it."""
    from demos.reconstruction import passes

    def nearest(self, tex, rect, mode):  # Show.draw with NEAREST at every size
        self.gl.ctx.viewport = rect
        tex.filter = (passes.moderngl.NEAREST, passes.moderngl.NEAREST)
        tex.use(0)
        self.program.set(u_image=0, u_mode=int(mode))
        self.vao.render(passes.moderngl.TRIANGLES, vertices=3)

    monkeypatch.setattr(passes.Show, "draw", nearest)
    r = run_check(ctx, DEMO, CHECKS["frame_thumbnails"], shaders)
    assert not r.passed and not r.error and r.value > 0.1, (r.value, r.error)


def test_plot_checks_fail_when_lines_are_at_most_one_pixel(ctx, broken_shaders):
    lib = broken_shaders.edit("common/thick_lines.geom", "float width = max(u_width, 1.0);",
                              "float width = min(u_width, 1.0);")
    for name in ("plot_kernels", "plot_step_response"):
        r = run_check(ctx, DEMO, CHECKS[name], lib)
        assert not r.passed and not r.error and r.value > 0.005, (name, r.value, r.error)


def test_explain_gives_pbrts_weighted_average_and_the_display(ctx, shaders):
    from viewer.render import instantiate, render_image

    inst = instantiate(ctx, DEMO, shaders)
    try:
        render_image(ctx, inst.demo, (480, 320), labels=False)
        e = inst.demo.explain((300, 60), (480, 320), None)
        avg = next(s for s in e.steps if "weighted average" in s.label)
        np.testing.assert_allclose(avg.values["I"], avg.values["I (the whole image's reconstruction)"], atol=1e-12)
        assert e.value is not None and any("clamp" in s.label for s in e.steps)
        plot = inst.demo.explain((100, 80), (480, 320), None)
        assert plot.value is None and "mitchell" in plot.steps[0].values
    finally:
        inst.release()
