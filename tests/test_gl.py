"""GL resources owned by a demo instance, programs that recompile in place, and VAOs that follow."""

from __future__ import annotations

from pathlib import Path

import moderngl
import numpy as np
import pytest

from viewer.gl import GLResources, Target
from viewer.shaders import ShaderError, ShaderLibrary

VERT = "#version 330 core\nin vec2 in_pos;\nvoid main() { gl_Position = vec4(in_pos, 0.0, 1.0); }\n"
FRAG = '#version 330 core\n#include "color.glsl"\nout vec4 c;\nvoid main() { c = vec4(COLOR, 1.0); }\n'


@pytest.fixture
def lib(tmp_path: Path) -> ShaderLibrary:
    (tmp_path / "t").mkdir()
    (tmp_path / "t" / "a.vert").write_text(VERT)
    (tmp_path / "t" / "a.frag").write_text(FRAG)
    (tmp_path / "t" / "color.glsl").write_text("#define COLOR vec3(1.0, 0.0, 0.0)\n")
    (tmp_path / "t" / "b.frag").write_text("#version 330 core\nout vec4 c;\nvoid main() { c = vec4(0, 0, 1, 1); }\n")
    return ShaderLibrary(tmp_path)


def _draw(ctx, gl: GLResources, prog) -> np.ndarray:
    quad = gl.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4"))
    vao = gl.vertex_array(prog, [(quad, "2f", "in_pos")])
    target = Target(ctx, (4, 4))
    target.fbo.use()
    ctx.viewport = (0, 0, 4, 4)
    vao.render(moderngl.TRIANGLE_STRIP)
    img = target.read()
    target.release()
    return img, vao


def test_release_all_frees_every_object(ctx, lib):
    before = len(ctx.objects) if hasattr(ctx, "objects") else None
    gl = GLResources(ctx, lib)
    prog = gl.program("t/a.vert", "t/a.frag")
    gl.buffer(reserve=64)
    gl.texture((4, 4), 4)
    gl.framebuffer([gl.renderbuffer((4, 4))])
    assert len(gl) == 5
    img, _ = _draw(ctx, gl, prog)
    assert img[0, 0].tolist() == [255, 0, 0]
    gl.release_all()
    assert len(gl) == 0 and prog.mgl is None
    if before is not None:
        assert len(ctx.objects) == before


def test_shader_edit_in_an_include_recompiles_only_its_users(ctx, lib, tmp_path):
    gl = GLResources(ctx, lib)
    red = gl.program("t/a.vert", "t/a.frag")
    blue = gl.program("t/a.vert", "t/b.frag")
    _, vao = _draw(ctx, gl, red)
    include = tmp_path / "t" / "color.glsl"
    include.write_text("#define COLOR vec3(0.0, 1.0, 0.0)\n")
    done = gl.reload_shaders([include])
    assert done == [red] and red.generation == 2 and blue.generation == 1
    target = Target(ctx, (4, 4))
    target.fbo.use()
    vao.render(moderngl.TRIANGLE_STRIP)  # the same handle: its VAO is rebuilt for the new program
    assert target.read()[0, 0].tolist() == [0, 255, 0]
    target.release()
    gl.release_all()


def test_broken_edit_keeps_the_last_good_program(ctx, lib, tmp_path):
    gl = GLResources(ctx, lib)
    prog = gl.program("t/a.vert", "t/a.frag")
    good = prog.mgl
    include = tmp_path / "t" / "color.glsl"
    include.write_text("#define COLOR vec3(0.0, 1.0)\n")
    with pytest.raises(ShaderError) as err:
        gl.reload_shaders([include])
    assert prog.mgl is good and prog.generation == 1
    assert "a.frag:4:" in str(err.value)  # the macro is expanded on the line that uses it
    include.write_text("#define COLOR vec3(0.0, 0.0, 1.0)\n")
    gl.reload_shaders([include])
    assert prog.generation == 2
    img, _ = _draw(ctx, gl, prog)
    assert img[0, 0].tolist() == [0, 0, 255]
    gl.release_all()


def test_set_skips_optimised_out_uniforms_and_writes_matrices(ctx, lib, tmp_path):
    (tmp_path / "t" / "m.vert").write_text(
        "#version 330 core\nuniform mat4 u_m;\nuniform float u_optimised_out;\nin vec2 in_pos;\n"
        "void main() { gl_Position = u_m * vec4(in_pos, 0.0, 1.0); }\n")
    gl = GLResources(ctx, lib)
    prog = gl.program("t/m.vert", "t/b.frag")
    m = np.eye(4)
    m[0, 3] = 0.25
    prog.set(u_m=m, u_optimised_out=3.0)
    got = np.frombuffer(prog.mgl["u_m"].read(), dtype="f4").reshape(4, 4).T
    np.testing.assert_allclose(got, m, atol=1e-7)
    gl.release_all()


UNIFORM_FRAG = "#version 330 core\nuniform vec3 u_color;\nuniform float u_unused;\nout vec4 c;\n" \
               "void main() { c = vec4(u_color, 1.0); }\n"


def test_a_misspelled_uniform_is_an_error_headless_and_a_warning_in_the_window(ctx, tmp_path, caplog):
    (tmp_path / "u").mkdir()
    (tmp_path / "u" / "a.vert").write_text(VERT)
    (tmp_path / "u" / "a.frag").write_text(UNIFORM_FRAG)
    (tmp_path / "u" / "b.frag").write_text(FRAG.replace('#include "color.glsl"\n', "uniform float u_gain;\n")
                                           .replace("vec4(COLOR, 1.0)", "vec4(u_gain)"))
    from viewer.gl import UniformError

    gl = GLResources(ctx, ShaderLibrary(tmp_path))
    prog = gl.program("u/a.vert", "u/a.frag")
    other = gl.program("u/a.vert", "u/b.frag")
    prog.set(u_color=(1.0, 0.0, 0.0), u_unused=2.0)  # declared (one optimised away): fine
    with pytest.raises(UniformError, match="u_colour"):
        prog.set(u_colour=(1.0, 0.0, 0.0))
    with pytest.raises(UniformError, match="u_angel"):
        prog.write_array("u_angel", np.zeros(3))
    prog.set_shared(u_color=(0.0, 1.0, 0.0), u_gain=0.5)  # u_gain belongs to a sibling: skipped here
    other.set_shared(u_color=(0.0, 1.0, 0.0), u_gain=0.5)
    with pytest.raises(UniformError):
        prog.set_shared(u_gian=0.5)  # no program of the demo declares it: still a typo
    gl.release_all()
    lenient = GLResources(ctx, ShaderLibrary(tmp_path, strict=False))
    prog = lenient.program("u/a.vert", "u/a.frag")
    with caplog.at_level("WARNING", logger="cglab.gl"):
        prog.set(u_colour=(1.0, 0.0, 0.0))
        prog.set(u_colour=(1.0, 0.0, 0.0))
    assert sum("u_colour" in r.message for r in caplog.records) == 1, "warned once, not every frame"
    lenient.release_all()


def test_offscreen_reads_top_row_first_and_always_releases(ctx, lib):
    gl = GLResources(ctx, lib)
    prog = gl.program("t/a.vert", "t/b.frag")
    tri = gl.buffer(np.array([-1, 0, 1, 0, -1, 1, 1, 1], dtype="f4"))  # the top half of the view
    vao = gl.vertex_array(prog, [(tri, "2f", "in_pos")])
    n = len(gl)
    with gl.offscreen((4, 4), dtype="f4") as t:
        vao.render(moderngl.TRIANGLE_STRIP)
        img, depth = t.read(4), t.read_depth()
    assert img.dtype == np.float32 and img.shape == (4, 4, 4)
    assert img[0, 0].tolist() == [0, 0, 1, 1] and img[3, 0].tolist() == [0, 0, 0, 0], "row 0 is the top"
    assert depth.shape == (4, 4) and np.allclose(depth[3], 1.0)
    with pytest.raises(RuntimeError), gl.offscreen((4, 4)) as t:
        raise RuntimeError("a failing draw")
    assert len(gl) == n, "the offscreen targets were released, also when the block raised"
    gl.release_all()


def test_capture_returns_what_the_vertex_shader_wrote(ctx, tmp_path):
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "x.vert").write_text("#version 330 core\nin float in_x;\nout vec2 out_v;\n"
                                           "void main() { out_v = vec2(in_x, in_x * in_x); }\n")
    from viewer.gl import capture

    gl = GLResources(ctx, ShaderLibrary(tmp_path))
    prog = gl.program("c/x.vert", varyings=["out_v"])
    xs = np.array([0.0, 1.5, -2.0], dtype="f4")
    vao = gl.vertex_array(prog, [(gl.buffer(xs), "f", "in_x")])
    target = Target(ctx, (4, 4))  # a complete framebuffer, as a check has (a surfaceless context has none)
    target.use()
    out = capture(vao, vertices=3, components=2)
    target.release()
    assert out.dtype == np.float64 and out.tolist() == [[0, 0], [1.5, 2.25], [-2, 4]]
    gl.release_all()


def test_reset_state_undoes_what_a_demo_left(ctx):
    from viewer.gl import reset_state

    ctx.enable(moderngl.BLEND | moderngl.CULL_FACE)
    ctx.blend_func = moderngl.ONE, moderngl.ONE
    ctx.scissor = (0, 0, 1, 1)
    ctx.point_size = 7.0
    reset_state(ctx)
    target = Target(ctx, (2, 2))
    target.use()
    target.fbo.clear(0.2, 0.4, 0.6, 1.0)  # a clear ignores blend but not the scissor
    assert (target.read() == [51, 102, 153]).all(), "the scissor was reset"
    target.release()
    assert ctx.point_size == 1.0


POINT_VERT = ("#version 330 core\nin vec2 in_pos;\n"
              "void main() { gl_Position = vec4(in_pos, 0, 1); gl_PointSize = 31.0; }\n")
POINT_FRAG = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"


def _spill(ctx, restore) -> int:
    """A clear with no rectangle and a 31 px point on the corner of a 40×30 view at (20, 20) in an 80×70
    target, after a narrower clip was put back by ``restore``: how many pixels outside the view they
    lit. (llvmpipe clips a wide point to the viewport, other drivers need not; a clear is never clipped
    by the viewport, only by the scissor.)"""
    from viewer.demo import Frame
    from viewer.gl import clip

    target = Target(ctx, (80, 70))
    prog = ctx.program(vertex_shader=POINT_VERT, fragment_shader=POINT_FRAG)
    vbo = ctx.buffer(np.array([0.9, 0.9], dtype="f4"))  # near the view's top-right corner
    vao = ctx.vertex_array(prog, [(vbo, "2f", "in_pos")])
    try:
        target.fbo.use()
        ctx.scissor = None
        target.fbo.clear(0.0, 0.0, 0.0, 1.0)
        frame = Frame(ctx=ctx, target=target.fbo, size=(80, 70), viewport=(20, 20, 40, 30))
        frame.use()
        previous = clip(ctx, (30, 25, 10, 10))  # a demo's inset...
        restore(ctx, previous)  # ...and the scissor put back after it
        ctx.clear(0.2, 0.2, 0.2, 1.0)
        ctx.enable_only(moderngl.PROGRAM_POINT_SIZE)
        vao.render(moderngl.POINTS)
        img = target.read()
    finally:
        ctx.enable_only(moderngl.NOTHING)
        for obj in (vao, vbo, prog):
            obj.release()
        target.release()
    outside = img.copy()
    outside[70 - 50:70 - 20, 20:60] = 0  # rows top-first: the view is rows 20..49
    return int((outside > 0).any(axis=-1).sum())


def test_a_demo_cannot_draw_outside_its_view_once_clip_is_put_back(ctx):
    """``Frame.use`` scissors to the view; ``clip`` narrows and hands back what to restore, so a wide
    point on the view's edge stays inside. Putting ``None`` back instead (the old idiom) lets it
    spill onto the window's panels: this is the failure the test is there to catch."""
    assert _spill(ctx, lambda c, previous: setattr(c, "scissor", previous)) == 0
    assert _spill(ctx, lambda c, previous: setattr(c, "scissor", None)) == 80 * 70 - 40 * 30


def test_clip_intersects_with_the_current_scissor(ctx):
    from viewer.gl import clip

    target = Target(ctx, (50, 40))
    try:
        target.fbo.use()
        ctx.scissor = (10, 10, 20, 20)
        assert clip(ctx, (25, 0, 40, 15)) == (10, 10, 20, 20)
        assert tuple(ctx.scissor) == (25, 10, 5, 5)
        clip(ctx, (0, 30, 5, 5))  # disjoint: nothing may be drawn
        assert tuple(ctx.scissor)[2:] == (0, 0)
    finally:
        ctx.scissor = None
        target.release()
