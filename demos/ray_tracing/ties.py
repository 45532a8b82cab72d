"""The watertight test's exact tie-break, checked on its own (the check ``exact_tie_signs``).

An edge function ``a b − c d`` whose two float32 products round to the same number (a tie) has its sign
settled by ``exact_difference_sign`` in ``shaders/ray_tracing/triangle.glsl`` with 32-bit integers (GLSL
3.30 has no double). The scene's rays rarely tie, so a probe program (``edge_sign_probe.frag``, which
includes the same ``intersect.glsl`` the window's tracer does) evaluates it for inputs built to tie:
``d = fl(a b / c)`` nudged by one ulp either way. Reference: in float64 both products are exact (24-bit
mantissas, 48-bit products), so ``sign(a b − c d)`` is the exact sign.
"""

from __future__ import annotations

import numpy as np

from viewer.check_run import CheckRun

PROBE_SIZE = (256, 64)


def tie_inputs(seed: int = 4) -> np.ndarray:
    """``(n, 4)`` float32 rows ``(a, b, c, d)``: most tie (``c d`` rounds to ``a b``), an eighth do not,
    64 have ``d = 0``; magnitudes over 2^±20 and both signs."""
    rng = np.random.default_rng(seed)
    n = PROBE_SIZE[0] * PROBE_SIZE[1]
    a, b, c = (rng.uniform(0.5, 2.0, n) * 2.0 ** rng.integers(-20, 20, n) * rng.choice([-1, 1], n)
               for _ in range(3))
    a, b, c = (x.astype(np.float32) for x in (a, b, c))
    d = (a.astype(np.float64) * b / c).astype(np.float32)
    d = d + (rng.choice([-1, 0, 0, 0, 0, 0, 1], n) * np.spacing(np.abs(d))).astype(np.float32)
    d[: n // 8] = rng.uniform(-4, 4, n // 8).astype(np.float32)
    d[n // 8: n // 8 + 64] = 0.0
    return np.stack([a, b, c, d], axis=1).astype(np.float32)


def gpu_edge_signs(run: CheckRun) -> np.ndarray:
    """The probe's ``(n, 2)`` int64 rows: the watertight sign of ``a b − c d`` and the rounded comparison."""
    q = tie_inputs()
    gl = run.demo.gl
    prog = gl.program("ray_tracing/fullscreen.vert", "ray_tracing/edge_sign_probe.frag")
    tri = gl.buffer(np.array([[-1, -1], [3, -1], [-1, 3]], "f4"))
    vao = gl.vertex_array(prog, [(tri, "2f", "in_position")])
    tex = gl.texture(PROBE_SIZE, 4, q.tobytes(), dtype="f4")
    try:
        tex.use(location=0)
        prog.set(u_in=0)
        with gl.offscreen(PROBE_SIZE, dtype="f4", depth=False) as target:
            vao.render()
            out = target.read(components=4)[::-1].reshape(-1, 4)  # bottom row first, as uploaded
    finally:
        for obj in (tex, vao, tri, prog):
            gl.release(obj)
    return np.rint(out[:, :2]).astype(np.int64)


def expected_edge_signs(run: CheckRun) -> np.ndarray:
    """The exact sign of ``a b − c d`` (float64: exact products), and the sign of comparing the two products
    rounded to float32 (0 on a tie)."""
    a, b, c, d = tie_inputs().T
    exact = np.sign(a.astype(np.float64) * b - c.astype(np.float64) * d)
    rounded = np.sign((a * b).astype(np.float64) - (c * d).astype(np.float64))
    return np.stack([exact, rounded], axis=1).astype(np.int64)
