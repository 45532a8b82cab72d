"""viewer/ui/reuse.py: a frame that keeps the panels' pixels shows what a full redraw shows."""

from __future__ import annotations

import numpy as np
import pytest

from viewer.gl import Target, read_framebuffer
from viewer.ui.reuse import PanelReuse

pytestmark = pytest.mark.timeout(90)


def _window(app) -> np.ndarray:
    """The whole window as last drawn (the back buffer still holds it: that is what reuse relies on)."""
    return read_framebuffer(app.ctx.screen, (0, 0, *app.layout.fb_size))


def _kept_then_full(drv) -> tuple[np.ndarray, np.ndarray, str]:
    app = drv.app
    assert app.panels.state == "on", "Xvfb + llvmpipe copies the back buffer on swap: the probe must pass"
    drv.frames(3)
    assert app.panels.last.reuse, f"a still UI keeps its pixels, not {app.panels.last.why!r}"
    kept, why = _window(app), app.panels.last.why
    app.panels.enabled = False
    try:
        drv.frames(1)
        assert not app.panels.last.reuse
        full = _window(app)
    finally:
        app.panels.enabled = True
    return kept, full, why


@pytest.mark.parametrize("mode", ["panels", "reference view (F3)", "large theme (F2)", "lecture mode (Tab)",
                                  "story caption"])
def test_a_frame_that_keeps_the_panels_equals_a_full_redraw(drv, mode):
    app = drv.app
    if mode == "reference view (F3)":
        app.reference.open = True
    elif mode == "large theme (F2)":
        app.do("theme")
    elif mode == "lecture mode (Tab)":
        app.hide_ui = True
    elif mode == "story caption":
        app.lecture.start(app.live, "steps")
    try:
        drv.frames(6)
        kept, full, _ = _kept_then_full(drv)
    finally:
        app.reference.open = app.hide_ui = False
        app.lecture.start(app.live, None)
        if app.ui.high_contrast:
            app.do("theme")
        drv.frames(2)
    differ = np.abs(kept.astype(int) - full.astype(int)).max(axis=-1) > 0
    assert differ.sum() <= 1, f"{differ.sum()} pixels differ (1 allowed: the probe's marker pixel)"


def test_a_notice_over_the_view_is_drawn_on_each_kept_frame_without_piling_up(drv):
    """The notice's list lies inside the view: it is drawn over the fresh view every frame (a
    half-transparent window drawn twice over the same pixels would darken)."""
    app = drv.app
    app.ui.notify("saved /tmp/x.png")
    drv.frames(2)
    kept, full, _ = _kept_then_full(drv)
    assert app.panels.last.why != "across the view's edge"
    differ = np.abs(kept.astype(int) - full.astype(int)).max(axis=-1) > 0
    assert differ.sum() <= 1
    app.ui.notices.clear()


def test_a_changed_panel_alone_is_drawn_again_and_equals_a_full_redraw(drv):
    """Change a slider's value: only the controls' sidebar is cleared and drawn again (the notes'
    sidebar and the menu bar keep their pixels), and the window equals a full redraw."""
    app = drv.app
    name = next(iter(app.live.values.keys()))
    drv.frames(4)
    value = app.live.values[name]
    app.live.set_values({name: _other(value)})
    drv.frames(1)
    last = app.panels.last
    assert last.why == "partial" and last.repaint == (0,), last  # region 0: the left sidebar
    partial = _window(app)
    full = _full(drv)
    assert (np.abs(partial.astype(int) - full.astype(int)).max(axis=-1) > 0).sum() <= 1
    app.live.set_values({name: value})


def test_a_frozen_signature_would_show_stale_pixels(drv, monkeypatch):
    """With the hash blind to the lists' content (a planted bug) a changed slider keeps its old number
    on screen: what the tests above compare would differ."""
    import zlib

    import viewer.ui.reuse as reuse

    app = drv.app
    name = next(iter(app.live.values.keys()))
    monkeypatch.setattr(reuse, "signature", lambda d, lists: zlib.crc32(repr(tuple(lists)).encode()))  # the bug
    drv.frames(3)
    value = app.live.values[name]
    app.live.set_values({name: _other(value)})
    drv.frames(2)
    assert app.panels.last.why == "kept"  # blind: kept although the panel changed
    stale = _window(app)
    monkeypatch.undo()
    drv.frames(1)
    assert app.panels.last.why == "partial"
    fresh = _window(app)
    assert (np.abs(stale.astype(int) - fresh.astype(int)).max(axis=-1) > 0).sum() > 20
    app.live.set_values({name: value})


def _other(value):
    if isinstance(value, bool):
        return not value
    if isinstance(value, int | float):
        return (0.9 if value < 0.5 else 0.1) if isinstance(value, float) else value + 1
    raise AssertionError(f"the tiny demo's first parameter is {value!r}")


def test_the_probe_turns_reuse_on_only_when_the_marker_survives(ctx):
    target = Target(ctx, (8, 8))
    try:
        kept = PanelReuse(software=True)
        for _ in range(3):  # an FBO keeps its pixels: as a copying swap does
            kept.plant_marker(ctx, target.fbo)
            kept.check_marker(target.fbo)
        assert kept.state == "on"
        flipped = PanelReuse(software=True)
        flipped.plant_marker(ctx, target.fbo)
        target.fbo.clear(0.0, 0.0, 0.0, 1.0)  # a swap that hands back another buffer
        flipped.check_marker(target.fbo)
        assert flipped.state == "off"
        assert PanelReuse(software=False).state == "off"  # GPUs flip: never probed
    finally:
        target.release()


def test_a_still_ui_is_not_built_again_until_input_or_a_change(drv, monkeypatch):
    """No input and nothing the panels show changed: the frame skips imgui's frame and the panels'
    Python (viewer/ui/pacing.py ``_ui_still``). A pointer move or a changed value builds it again."""
    app = drv.app
    builds = []
    new_frame = app.window.new_frame
    monkeypatch.setattr(app.window, "new_frame", lambda: (builds.append(1), new_frame())[1])
    drv.frames(10)
    assert len(builds) < 10, "a still UI was built on every frame"
    assert (np.abs(_window(app).astype(int) - _full(drv).astype(int)).max(axis=-1) > 0).sum() <= 1
    drv.frames(6)
    builds.clear()
    drv.io.add_mouse_pos_event(700.0, 300.0)
    drv.frames(1)
    assert builds, "input waiting for imgui must build the UI"
    drv.frames(8)
    builds.clear()
    name = next(iter(app.live.values.keys()))
    value = app.live.values[name]
    app.live.set_values({name: _other(value)})
    drv.frames(1)
    assert builds, "a changed value must build the UI (its slider shows the number)"
    app.live.set_values({name: value})


def _full(drv) -> np.ndarray:
    app = drv.app
    app.panels.enabled = False
    try:
        drv.frames(1)
        return _window(app)
    finally:
        app.panels.enabled = True
