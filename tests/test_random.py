"""viewer/random.py: the numpy PCG equals the GLSL one (shaders/common/random.glsl), bit for bit."""

from __future__ import annotations

import moderngl
import numpy as np

from viewer.gl import Target
from viewer.paths import SHADER_ROOT
from viewer.random import pcg, rand, uniform24


def _pcg_int(v: int) -> int:
    """O'Neill's PCG hash written on Python integers, masked to 32 bits (an independent spelling)."""
    m = 0xFFFFFFFF
    state = (v * 747796405 + 2891336453) & m
    word = (((state >> ((state >> 28) + 4)) ^ state) * 277803737) & m
    return (word >> 22) ^ word


def test_pcg_matches_integer_arithmetic_and_wraps():
    vs = np.array([0, 1, 7, 2**31, 2**32 - 1, 123456789], dtype=np.uint32)
    assert [int(x) for x in pcg(vs)] == [_pcg_int(int(v)) for v in vs]
    s, u = rand(np.array([9], np.uint32))
    assert int(s[0]) == _pcg_int(9) and u[0] == (_pcg_int(9) >> 8) / 2**24
    assert 0.0 <= uniform24(np.uint32(2**32 - 1)) < 1.0


def test_pcg_against_the_glsl_hash(ctx):
    """The same hash evaluated from common/random.glsl in a vertex shader, by transform feedback."""
    body = (SHADER_ROOT / "common" / "random.glsl").read_text()
    vs = (np.arange(256, dtype=np.uint64) * 16777259 % 2**32).astype(np.uint32)
    prog = ctx.program(vertex_shader=f"#version 330 core\n{body}\nin uint in_v;\nout uint out_v;\n"
                                     "void main() { out_v = pcg(in_v); }\n", varyings=["out_v"])
    target = Target(ctx, (1, 1))  # a bound framebuffer (EGL here has no default one)
    target.use()
    src = ctx.buffer(vs.tobytes())
    dst = ctx.buffer(reserve=vs.nbytes)
    vao = ctx.vertex_array(prog, [(src, "u", "in_v")])
    try:
        vao.transform(dst, moderngl.POINTS, vertices=len(vs))
        assert np.array_equal(np.frombuffer(dst.read(), dtype=np.uint32), pcg(vs))
    finally:
        for o in (vao, src, dst, prog):
            o.release()
        target.release()
