"""The one render path: every demo draws the same picture into a view inside a larger target (as
in the window, between the panels) as into a target of its own, and nothing outside its view."""

from __future__ import annotations

import numpy as np
import pytest

from viewer.registry import Registry
from viewer.render import instantiate, render_around_view, render_image

DEMOS = Registry().all()
VIEW = (160, 96)


@pytest.mark.every_demo
@pytest.mark.parametrize("demo_cls", DEMOS, ids=[c.id for c in DEMOS])
def test_a_view_inside_a_larger_target_draws_the_same_picture(ctx, shaders, demo_cls):
    inst = instantiate(ctx, demo_cls, shaders)
    try:
        alone = render_image(ctx, inst.demo, VIEW)
        x, y = 120, 40  # the view's offset: the target is VIEW + 2 * offset
        big = render_around_view(ctx, inst.demo, VIEW, (x, y), labels=True, background=(1.0, 0.0, 1.0))
    finally:
        inst.release()
    top = y
    inside = big[top:top + VIEW[1], x:x + VIEW[0]]
    diff = np.abs(inside.astype(int) - alone.astype(int)).max(axis=-1)
    assert (diff > 2).mean() < 0.002, f"{(diff > 2).mean():.3%} of the view differs from a render of its own"
    outside = big.copy()
    outside[top:top + VIEW[1], x:x + VIEW[0]] = (255, 0, 255)
    assert (outside == (255, 0, 255)).all(axis=-1).all(), "the demo drew outside its view"


@pytest.mark.every_demo
@pytest.mark.parametrize("demo_cls", DEMOS, ids=[c.id for c in DEMOS])
def test_leaked_pipeline_state_does_not_change_the_picture(ctx, shaders, demo_cls):
    """The framework owns GL state: a previous demo (or check) that left BLEND, CULL_FACE, front
    faces flipped and a big point size on must not change what this one draws."""
    import moderngl

    inst = instantiate(ctx, demo_cls, shaders)
    try:
        clean = render_image(ctx, inst.demo, VIEW)
        ctx.enable(moderngl.BLEND | moderngl.CULL_FACE | moderngl.DEPTH_TEST)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        ctx.front_face = "cw"
        ctx.cull_face = "front"
        ctx.point_size = 9.0
        leaked = render_image(ctx, inst.demo, VIEW)
    finally:
        inst.release()
    assert np.array_equal(clean, leaked), "the demo's picture depends on state left by someone else"


def test_render_in_view_reads_back_the_offset_view(ctx, shaders):
    from viewer.render import render_in_view

    inst = instantiate(ctx, Registry().load("color"), shaders)
    try:
        own = render_image(ctx, inst.demo, (200, 120), camera=inst.demo.new_camera(), labels=False)
        offset = render_in_view(ctx, inst.demo, (200, 120), (37, 23), camera=inst.demo.new_camera())
        assert offset.shape == (120, 200, 3) and offset.dtype == np.uint8 and offset.max() > 50
        assert np.abs(offset.astype(int) - own).max() <= 1, "the offset view holds the picture, top row first"
    finally:
        inst.release()
