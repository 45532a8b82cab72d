"""Metropolis–Hastings chains in GLSL: many independent chains in parallel, one per vertex of a
transform-feedback pass (``shaders/sampling/metropolis.vert``), 8 steps a pass.

Each pass writes, per chain, the 8 states it recorded and its count of accepted mutations (17
floats); the next pass reads the last state of that record back as its input (a second VAO over
the same buffer, ping-pong), so no state ever leaves the GPU between passes unless recorded.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from demos.sampling.metropolis import KIND_ID, MAX_BUMPS, bumps_array
from viewer.gl import GLResources

STEPS_PER_PASS = 8
RECORD = 2 * STEPS_PER_PASS + 1  # floats per chain and pass: 8 states (x, y), the accept count
VARYINGS = ("out_x01", "out_x23", "out_x45", "out_x67", "out_acc")


def bump_uniforms(bumps, dim: int) -> tuple[np.ndarray, int]:
    """The active bumps (``w > 0``) as ``u_bumps`` rows ``(μx, μy, s, w)`` ``(8, 4)`` and their count."""
    b = bumps_array(bumps, dim)
    b = b[b[:, -1] > 0][:MAX_BUMPS]
    rows = np.zeros((MAX_BUMPS, 4))
    rows[:len(b), :dim] = b[:, :dim]
    rows[:len(b), 2:] = b[:, dim:]
    return rows, len(b)


class MetropolisGPU:
    """Runs chains on the GPU with the reference's parameters (see :func:`metropolis.metropolis`)."""

    def __init__(self, gl: GLResources) -> None:
        self.gl = gl
        self.prog = gl.program("sampling/metropolis.vert", varyings=list(VARYINGS))

    def run(self, bumps, dim: int, widths: np.ndarray, n_steps: int, kind: str = "symmetric",
            drift: float = 0.0, seed: int = 1, x0: float = 0.0, record: bool = True
            ) -> tuple[np.ndarray, np.ndarray]:
        """``(states (n_steps + 1, n, dim) float64, accepted (n,) int)``, as the CPU reference returns
        them (``record=False``: only the last states ``(1, n, dim)``)."""
        ctx = self.gl.ctx
        sigma = np.asarray(widths, dtype=np.float32).reshape(-1)
        n, passes = len(sigma), max(1, math.ceil(int(n_steps) / STEPS_PER_PASS))
        rows, count = bump_uniforms(bumps, dim)
        self.prog.write_array("u_bumps", rows)
        self.prog.set(u_n_bumps=count, u_dim=dim, u_seed=int(seed), u_last=int(n_steps), u_kind=KIND_ID[kind],
                      u_drift=float(drift))
        init = np.zeros((n, RECORD), dtype=np.float32)
        init[:, RECORD - 3] = x0
        init[:, RECORD - 2] = x0 if dim == 2 else 0.0
        bufs = [ctx.buffer(init.tobytes()), ctx.buffer(reserve=n * RECORD * 4)]
        wbuf = ctx.buffer(sigma.tobytes())
        fmt = f"{(RECORD - 3) * 4}x 2f 1f"  # the record's last state (x, y) and the running accept count
        vaos = [ctx.vertex_array(self.prog.mgl, [(b, fmt, "in_x", "in_acc"), (wbuf, "1f", "in_width")],
                                 skip_errors=True) for b in bufs]
        chunks, data = [], init
        try:
            for p in range(passes):
                self.prog.set(u_step0=1 + STEPS_PER_PASS * p)
                src, dst = p % 2, 1 - p % 2
                vaos[src].transform(bufs[dst], moderngl.POINTS, vertices=n)
                if record or p == passes - 1:
                    data = np.frombuffer(bufs[dst].read(), dtype=np.float32).reshape(n, RECORD).astype(np.float64)
                    chunks.append(data[:, :-1].reshape(n, STEPS_PER_PASS, 2))
        finally:
            for obj in (*vaos, *bufs, wbuf):
                obj.release()
        accepted = np.rint(data[:, -1]).astype(np.int64)  # the last pass's running count: all steps
        if not record:
            return chunks[-1][:, (int(n_steps) - 1) % STEPS_PER_PASS, :dim][None], accepted
        x0s = np.full((1, n, dim), float(x0))
        states = np.concatenate(chunks, axis=1).transpose(1, 0, 2)[:int(n_steps), :, :dim]
        return np.concatenate([x0s, states]), accepted
