"""GL side of the bidirectional path tracer: ``shaders/bidirectional/bdpt.frag`` with the scene bound, and
progressive accumulation into float targets.

An :class:`Accumulator` holds two pairs of RGBA32F targets (the running mean of the radiance, the sample
count in alpha, and the running mean of its square) that the shader ping-pongs: each pass reads one pair
and writes the other, ``mean_N = mean_{N−B} + (x̄_B − mean_{N−B}) B/N``. The window adds one band of rows
of a one-sample pass per frame; headless callers add whole passes up to the requested count. The
checks read the very targets the window displays.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import moderngl
import numpy as np

from demos.bidirectional.reference import HEURISTICS, s_max_of
from viewer.camera import OrbitCamera
from viewer.gl import GLResources, Program
from viewer.light_transport import scene_uniforms, triangle_texture_data

_TRI = np.array([[-1.0, -1.0], [3.0, -1.0], [-1.0, 3.0]], dtype="f4")
PATHS_PER_DRAW = 1 << 17  # headless: samples in one draw call (llvmpipe has no watchdog; keep calls short)
LOOP_LIMIT = 60000  # llvmpipe ends any loop after 65535 iterations in one invocation
ALL = (-1, -1)


def max_batch(triangles: int, groups: int, max_length: int) -> int:
    """Samples per pixel one pass may hold. llvmpipe's limiter counts every loop iteration of the invocation:
    a sample casts about ``k (k + 3) / 2`` rays of ``groups + triangles`` iterations and makes ``k (k + 1) / 2``
    connections whose MIS weight loops about ``2k`` times (``4k`` here, to be safe)."""
    k = int(max_length)
    per_sample = k * (k + 3) // 2 * (int(triangles) + int(groups)) + k * (k + 1) // 2 * 4 * k
    return max(1, LOOP_LIMIT // max(per_sample, 1))


def camera_uniforms(camera: OrbitCamera, size: tuple[int, int]) -> dict[str, Any]:
    vp = camera.projection(size[0] / max(size[1], 1)) @ camera.view()
    return {"u_inv_vp": np.linalg.inv(vp), "u_eye": tuple(float(x) for x in camera.eye)}


def trace_uniforms(values: Mapping[str, Any], only: tuple[int, int] = ALL, weighted: bool = True,
                   estimator: str | None = None) -> dict[str, Any]:
    """The sampler's uniforms: path length, strategies (``estimator`` overrides the values'), heuristic."""
    p = {**dict(values), "estimator": estimator or values["estimator"]}
    return {"u_max_length": int(values["max_length"]), "u_s_max": s_max_of(p),
            "u_heuristic": HEURISTICS.index(values["heuristic"]), "u_only": tuple(int(x) for x in only),
            "u_weighted": bool(weighted), "u_seed": int(values["seed"]) & 0xFFFFFFFF}


class Sampler:
    """``bdpt.frag`` with a scene uploaded; :meth:`add` runs one pass into an :class:`Accumulator`."""

    def __init__(self, gl: GLResources) -> None:
        self.gl = gl
        self.program: Program = gl.program("common/blit.vert", "bidirectional/bdpt.frag")
        self.vao = gl.vertex_array(self.program, [(gl.buffer(_TRI), "2f", "in_position")])
        self.triangles: moderngl.Texture | None = None
        self.scene_key: Any = None
        self.count = self.groups = 0

    def load(self, scene: Mapping[str, np.ndarray], key: Any) -> None:
        if key == self.scene_key:
            return
        data = triangle_texture_data(scene)
        if self.triangles is not None:
            self.gl.release(self.triangles)
        self.triangles = self.gl.texture((4, len(data)), 4, data.tobytes(), dtype="f4")
        self.triangles.filter = (moderngl.NEAREST, moderngl.NEAREST)
        u = scene_uniforms(scene)
        for name in ("u_kind", "u_emitters", "u_groups"):
            self.program.write_array(name, u.pop(name), dtype="i4")
        for name in ("u_albedo", "u_ks", "u_gloss", "u_emission", "u_emit_cdf", "u_group_lo", "u_group_hi"):
            self.program.write_array(name, u.pop(name))
        self.program.set(**u)
        self.scene_key, self.count, self.groups = key, len(data), len(scene["groups"])

    def add(self, acc: Accumulator, batch: int, uniforms: Mapping[str, Any], rows: tuple[int, int] | None = None
            ) -> None:
        """One pass of ``batch`` samples per pixel; with ``rows = (r0, r1)`` (from the top) one band of it."""
        ctx = self.gl.ctx
        previous = ctx.fbo
        src, dst = acc.pairs[acc.front], acc.pairs[1 - acc.front]
        w, h = acc.size
        dst[2].use()
        ctx.viewport = (0, 0, w, h)
        ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST)
        if rows is not None:
            ctx.scissor = (0, h - rows[1], w, rows[1] - rows[0])
        self.triangles.use(0)
        src[0].use(1)
        src[1].use(2)
        self.program.set(u_triangles=0, u_prev_mean=1, u_prev_sq=2, u_count=float(acc.count), u_batch=int(batch),
                         u_size=(float(w), float(h)), **uniforms)
        self.vao.render(moderngl.TRIANGLES)
        ctx.scissor = None
        acc.row = 0 if rows is None else rows[1]
        if acc.row in (0, h):
            acc.front, acc.row = 1 - acc.front, 0
            acc.count += int(batch)
        if previous is not None:
            previous.use()

    def complete(self, acc: Accumulator, spp: int, uniforms: Mapping[str, Any]) -> None:
        """Trace ``acc`` up to ``spp`` samples per pixel now, in whole passes."""
        pixels = acc.size[0] * acc.size[1]
        cap = max_batch(self.count, self.groups, uniforms["u_max_length"])
        cap = max(1, min(cap, PATHS_PER_DRAW // max(pixels, 1)))
        t0, start = time.perf_counter(), acc.count
        while acc.count < spp:
            self.add(acc, min(cap, spp - acc.count), uniforms)
        if acc.count > start:
            acc.finish()
            acc.traced += (acc.count - start) * pixels
            acc.seconds += time.perf_counter() - t0

    def advance(self, acc: Accumulator, spp: int, uniforms: Mapping[str, Any], budget: float) -> None:
        """The window's step: the next band of rows of a one-sample pass, sized to ``budget`` seconds."""
        if acc.count >= spp:
            return
        w, h = acc.size
        rows = int(budget * acc.row_rate) if acc.row_rate > 0 else (h if w * h <= 2048 else 1)
        rows = max(1, min(rows, h - acc.row))
        t0 = time.perf_counter()
        self.add(acc, 1, uniforms, rows=(acc.row, acc.row + rows))
        acc.finish()
        dt = time.perf_counter() - t0
        speed = rows / max(dt, 1e-6)
        acc.row_rate = speed if acc.row_rate == 0 else 0.5 * (acc.row_rate + speed)
        acc.traced += rows * w
        acc.seconds += dt


class Accumulator:
    """Two pairs of RGBA32F targets ``(mean + count, mean of squares)``, ping-ponged."""

    def __init__(self, gl: GLResources) -> None:
        self.gl = gl
        self.size: tuple[int, int] = (0, 0)
        self.pairs: list[tuple[moderngl.Texture, moderngl.Texture, moderngl.Framebuffer]] = []
        self.front = self.count = self.row = self.traced = 0
        self.asked = self.target = 0  # the spp asked for last, the count it is traced to (demo.estimate)
        self.key: Any = None
        self.seconds = self.row_rate = 0.0

    def reset(self, size: tuple[int, int], key: Any) -> None:
        size = (max(1, int(size[0])), max(1, int(size[1])))
        if size != self.size:
            self._release()
            for _ in range(2):
                texs = [self.gl.texture(size, 4, dtype="f4") for _ in range(2)]
                for t in texs:
                    t.filter = (moderngl.LINEAR, moderngl.LINEAR)
                    t.repeat_x = t.repeat_y = False
                self.pairs.append((texs[0], texs[1], self.gl.framebuffer(texs)))
            self.size = size
        for _, _, fbo in self.pairs:
            fbo.clear(0.0, 0.0, 0.0, 0.0)
        self.front, self.count, self.key, self.seconds, self.row, self.traced = 0, 0, key, 0.0, 0, 0

    @property
    def mean_texture(self) -> moderngl.Texture:
        return self.pairs[self.front][0]

    @property
    def pending_texture(self) -> moderngl.Texture:
        return self.pairs[1 - self.front][0]

    def finish(self) -> None:
        """Wait for the traced pixels (a 1-pixel read; ``ctx.finish`` can under-report on llvmpipe)."""
        self.pairs[0][2].read(viewport=(0, 0, 1, 1), components=4, dtype="f4")

    def read(self) -> dict[str, Any]:
        """``{"image": mean (h, w, 3), "var": variance of one sample (h, w, 3), "n": N}``, float64, top row first."""
        w, h = self.size
        mean, sq = (np.frombuffer(t.read(), dtype=np.float32).reshape(h, w, 4)[::-1, :, :3].astype(np.float64)
                    for t in self.pairs[self.front][:2])
        n = max(self.count, 1)
        return {"image": mean, "var": np.maximum(sq - mean * mean, 0.0) * (n / max(n - 1, 1)), "n": n}

    def release(self) -> None:
        for a, b, fbo in self.pairs:
            self.gl.release(fbo)
            self.gl.release(a)
            self.gl.release(b)
        self.pairs, self.size = [], (0, 0)

    _release = release
