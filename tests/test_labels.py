"""Words in the picture (viewer/labels.py): drawn where asked, readable sizes, off when asked."""

from __future__ import annotations

import numpy as np
import pytest

from viewer.demo import Frame
from viewer.gl import GLResources
from viewer.labels import Labels, nice_ticks, text_px, tick_text


def test_nice_ticks_are_round_and_cover_the_range():
    assert nice_ticks(0.0, 1.0).tolist() == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert nice_ticks(380.0, 780.0).tolist() == [400.0, 500.0, 600.0, 700.0]
    assert nice_ticks(-3.0, 3.0).tolist() == [-2.0, 0.0, 2.0]
    assert tick_text(-0.5) == "−0.5" and tick_text(1e-5) == "1e−05"


def test_text_size_follows_the_view_and_the_scale():
    assert text_px(360) == 12 and text_px(1000) == 22 and text_px(100) == 11
    assert text_px(720, scale=2.0) == 2 * text_px(360), "--scale 2: the same layout twice as big"


@pytest.fixture
def drawn(ctx, shaders):
    gl = GLResources(ctx, shaders)
    labels = Labels(gl)
    yield gl, labels
    gl.release_all()


def test_a_title_lands_at_the_top_of_its_sub_view(ctx, drawn):
    gl, labels = drawn
    with gl.offscreen((320, 200)) as t:
        sub = (160, 0, 160, 200)  # the right half of the target
        labels.begin(Frame(ctx=ctx, target=t.fbo, size=(320, 200)))
        h = labels.title(sub, "Phong", "per pixel")
        img = t.read()
    lit = img.max(axis=-1) > 128
    rows, cols = np.nonzero(lit)
    assert rows.size and rows.max() < h + 2, "the title stays in its band at the top"
    assert cols.min() >= 160, "drawn inside its sub-view, not the other half"
    assert abs(cols.mean() - 240) < 20, "centred in the sub-view"


def test_labels_off_draw_nothing(ctx, drawn):
    gl, labels = drawn
    with gl.offscreen((160, 100)) as t:
        labels.begin(Frame(ctx=ctx, target=t.fbo, size=(160, 100), labels=False))
        labels.title((0, 0, 160, 100), "nothing")
        labels.text((0, 0, 160, 100), "nothing", 10, 10)
        rest = labels.colorbar((0, 0, 160, 100), np.array([[0, 0, 0], [1, 1, 1]]), 0.0, 1.0, "depth")
        img = t.read()
    assert not img.any() and rest == (0, 0, 160, 100)


def test_a_colour_bar_shows_its_ramp_and_leaves_the_rest(ctx, drawn):
    gl, labels = drawn
    with gl.offscreen((400, 240)) as t:
        labels.begin(Frame(ctx=ctx, target=t.fbo, size=(400, 240)))
        ramp = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
        rest = labels.colorbar((0, 0, 400, 240), ramp, 0.0, 10.0, "nodes visited")
        img = t.read().astype(int)
    assert rest[2] < 400 and rest[0] == 0 and rest[3] == 240, "the picture keeps the left part"
    bar = img[:, rest[2]:]
    reddish = (bar[..., 0] > 150) & (bar[..., 2] < 100)
    bluish = (bar[..., 2] > 150) & (bar[..., 0] < 100)
    assert reddish.any() and bluish.any()
    assert np.nonzero(reddish)[0].mean() < np.nonzero(bluish)[0].mean(), "high values at the top"


def test_a_legend_names_a_dark_series_in_the_text_colour(ctx, drawn):
    gl, labels = drawn
    dark = (0.1, 0.1, 0.5)
    with gl.offscreen((320, 120)) as t:
        labels.begin(Frame(ctx=ctx, target=t.fbo, size=(320, 120)))
        labels.legend((0, 0, 320, 120), [("a dark series", dark)], corner="tr")
        img = t.read().astype(int)
    bright = img.min(axis=-1) > 180  # the name: light grey on the box, readable whatever the series colour
    swatch = (img[..., 2] > 90) & (img[..., 0] < 60)
    assert bright.sum() > 40, "the series' name is drawn in the text colour"
    assert swatch.any(), "a swatch in the series' colour"
    assert np.nonzero(swatch)[1].max() < np.nonzero(bright)[1].min(), "the swatch sits before the name"
    assert np.nonzero(bright)[1].max() > 280, "right-aligned in the top-right corner"


def test_a_title_too_wide_for_its_view_shrinks_then_elides(ctx, drawn):
    gl, labels = drawn
    with gl.offscreen((400, 100)) as t:
        labels.begin(Frame(ctx=ctx, target=t.fbo, size=(400, 100)))
        long = "normals interpolated, lit at every pixel of the triangle"
        text, px = labels.fit(long, 16, 150)
        assert labels.size(text, px)[0] <= 150 and text.endswith("…") and px >= 13
        assert labels.fit("Phong", 16, 150) == ("Phong", 16), "a title that fits is left alone"
        sub = (0, 0, 150, 100)
        labels.title(sub, "Phong", long)
        img = t.read()
    assert not img[:, 152:].any(), "nothing spills out of a narrow sub-view"
