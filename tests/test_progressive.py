"""viewer.progressive, the accumulation path_tracing and bidirectional share, on a tiny program whose
samples numpy knows: sample ``k`` of pixel ``(x, y)`` (GL's rows, from the bottom) is
``(k + 1, x + 2y + k mod 3 / 2, area of triangle 0 · (k mod 2))``, folded in as the demos' shaders fold.
"""

from __future__ import annotations

import numpy as np
import pytest

from viewer.gl import GLResources, Target
from viewer.light_transport import build_room, triangle_texture_data
from viewer.progressive import Accumulator, Display, ProgressivePass

KNOWN = """#version 330 core
#include "path_tracing/scene.glsl"
uniform sampler2D u_prev_mean;
uniform sampler2D u_prev_sq;
uniform float u_count;
uniform int u_batch;
uniform vec2 u_size;
layout(location = 0) out vec4 out_mean;
layout(location = 1) out vec4 out_sq;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    float area = texelFetch(u_triangles, ivec2(3, 0), 0).w;
    vec3 sum = vec3(0.0);
    vec3 sum_sq = vec3(0.0);
    for (int k = int(u_count); k < int(u_count) + u_batch; ++k) {
        vec3 x = vec3(float(k + 1), float(pixel.x + 2 * pixel.y) + 0.5 * float(k % 3), area * float(k % 2));
        sum += x;
        sum_sq += x * x;
    }
    float n = u_count + float(u_batch);
    float w = float(u_batch) / n;
    out_mean = vec4(mix(texelFetch(u_prev_mean, pixel, 0).rgb, sum / float(u_batch), w), n);
    out_sq = vec4(mix(texelFetch(u_prev_sq, pixel, 0).rgb, sum_sq / float(u_batch), w), 1.0);
}
"""
SHOW = """#version 330 core
in vec2 v_uv;
uniform sampler2D u_image;
uniform float u_gain;
out vec4 color;
void main() { color = vec4(texture(u_image, v_uv).rgb * u_gain, 1.0); }
"""
SCENE = build_room({"scene": "cornell"})
AREA = float(triangle_texture_data(SCENE)[0, 3, 3])
SIZE = (5, 4)


def samples(size: tuple[int, int], n: int) -> np.ndarray:
    """``(n, h, w, 3)``: every sample numpy expects, top row first (as ``Accumulator.read``)."""
    w, h = size
    k = np.arange(n)[:, None, None]
    y, x = np.mgrid[h - 1:-1:-1, 0:w]  # GL row h − 1 is the image's top row
    shape = (n, h, w)
    return np.stack([np.broadcast_to(k + 1.0, shape), np.broadcast_to(x + 2 * y + 0.5 * (k % 3), shape),
                     np.broadcast_to(AREA * (k % 2), shape)], axis=-1).astype(np.float64)


class Known(ProgressivePass):
    limit = 3  # samples per pixel one pass may hold

    def batch_limit(self, uniforms):
        return self.limit


@pytest.fixture
def known(ctx, shaders, tmp_path):
    (tmp_path / "known.frag").write_text(KNOWN)
    (tmp_path / "show.frag").write_text(SHOW)
    gl = GLResources(ctx, shaders)
    p = Known(gl, str(tmp_path / "known.frag"))
    p.load(SCENE, "room")
    try:
        yield gl, p, tmp_path
    finally:
        gl.release_all()


def test_the_running_mean_of_passes_is_the_mean_of_all_samples(known):
    """Passes of B = 3, 3, 3, 1 samples: the mean, the variance of one sample and N of all ten; more
    samples continue the estimate."""
    gl, p, _ = known
    assert (p.triangle_count, p.emitter_count, p.group_count) == (
        len(SCENE["corners"]), len(SCENE["areas"]), len(SCENE["groups"]))
    acc = Accumulator(gl)
    acc.reset(SIZE, "a")
    for n in (10, 13):
        p.complete(acc, n, {})
        x = samples(SIZE, n)
        got = acc.read()
        assert acc.count == got["n"] == n and acc.row == 0 and acc.traced == n * SIZE[0] * SIZE[1]
        np.testing.assert_allclose(got["image"], x.mean(axis=0), rtol=1e-5)
        np.testing.assert_allclose(got["var"], x.var(axis=0, ddof=1), rtol=1e-3, atol=1e-3)


def test_bands_of_rows_equal_one_whole_pass(known):
    """The window's way, one row a step within the budget: the count moves only when a pass's last band is
    traced, the newer rows are the pending target's, and the estimate is bit for bit the whole passes'."""
    gl, p, _ = known
    p.limit, p.first_band = 1, 0  # whole passes of one sample; the first band one row
    whole, bands = Accumulator(gl), Accumulator(gl)
    whole.reset(SIZE, "whole")
    bands.reset(SIZE, "bands")
    p.complete(whole, 3, {})
    w, h = SIZE
    for n in range(3):
        for r in range(h):
            assert (bands.count, bands.row) == (n, r)
            assert p.advance(bands, 3, {}, budget=1e-9) > 0.0  # rows = budget × rows per second: one
            if 0 < bands.row:
                top = bands.pending_texture.read()
                new = np.frombuffer(top, np.float32).reshape(h, w, 4)[::-1][:bands.row, :, 0]
                np.testing.assert_array_equal(new, (n + 2) / 2)  # channel 0: the mean of 1, 2, …, n + 1
    assert (bands.count, bands.row, bands.traced) == (3, 0, 3 * w * h)
    assert p.advance(bands, 3, {}, budget=1.0) == 0.0  # done
    np.testing.assert_array_equal(bands.read()["image"], whole.read()["image"])
    np.testing.assert_array_equal(bands.read()["var"], whole.read()["var"])
    np.testing.assert_allclose(bands.read()["image"], samples(SIZE, 3).mean(axis=0), rtol=1e-6)


def test_reset_clears_and_keeps_the_targets_of_the_same_size(known):
    gl, p, _ = known
    p.first_band = 0
    acc = Accumulator(gl)
    acc.reset(SIZE, "a")
    p.complete(acc, 4, {})
    p.advance(acc, 5, {}, budget=1e-9)
    assert (acc.count, acc.row) == (4, 1)
    held, owned = acc.pairs, len(gl)
    acc.reset(SIZE, "b")
    assert acc.pairs is held and len(gl) == owned
    assert (acc.count, acc.row, acc.traced, acc.seconds, acc.key) == (0, 0, 0, 0.0, "b")
    for pair in acc.pairs:
        for tex in pair[:2]:
            assert not np.frombuffer(tex.read(), np.float32).any()
    p.complete(acc, 2, {})  # and it starts again from sample 0
    np.testing.assert_allclose(acc.read()["image"], samples(SIZE, 2).mean(axis=0), rtol=1e-6)
    acc.reset((3, 2), "c")  # another size: new targets, the old ones released
    assert acc.size == (3, 2) and len(gl) == owned and acc.count == 0
    acc.release()
    assert len(gl) == owned - 6 and acc.size == (0, 0)


def test_display_shows_the_pending_rows_over_the_last_pass_inside_the_scissor(known, ctx):
    """Mid-pass: the rows traced this pass over the last complete pass, in the view's rect only; the
    scissor the window set (Frame.use) is put back, and nothing lands outside it."""
    gl, p, tmp_path = known
    p.limit, p.first_band = 1, 0
    acc = Accumulator(gl)
    acc.reset(SIZE, "a")
    p.complete(acc, 1, {})  # channel 0 = 1
    p.advance(acc, 2, {}, budget=1e-9)
    p.advance(acc, 2, {}, budget=1e-9)  # two rows of the second pass: channel 0 = 1.5
    assert (acc.count, acc.row) == (1, 2)
    show = Display(gl, str(tmp_path / "show.frag"))
    target = Target(ctx, (9, 8), dtype="f4", depth=False)
    try:
        target.use()
        ctx.scissor = None
        target.clear((-1.0, -1.0, -1.0, 1.0))
        view = (1, 1, 8, 6)  # the window's view (Frame.use's scissor), the sub-view inside it at (2, 2)
        ctx.scissor = view
        show.show(acc, (2, 2, *SIZE), u_gain=2.0)
        assert tuple(ctx.scissor) == view
        img = target.read()[..., 0]  # top row first: the sub-view is rows 2 … 5, columns 2 … 6
        expect = np.full((8, 9), -1.0)
        expect[2:6, 2:7] = 2.0
        expect[2:4, 2:7] = 3.0  # its top two rows are newer
        np.testing.assert_array_equal(img, expect)
    finally:
        ctx.scissor = None
        target.release()
