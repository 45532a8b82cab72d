"""GL side of the path tracer: the scene as a float texture and uniforms, and progressive accumulation.

An :class:`Accumulator` holds two pairs of RGBA32F targets (the running mean of the radiance, with
the sample count in alpha, and the running mean of its square) that ``shaders/path_tracing/trace.frag``
ping-pongs: each pass reads one pair and writes the other, ``mean_N = mean_{N−B} + (x̄_B − mean_{N−B}) B/N``.
The window adds one pass a frame; headless callers add passes until the requested count. The checks
read the very targets the window displays.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import moderngl
import numpy as np

from demos.path_tracing.reference import ESTIMATORS
from viewer.camera import OrbitCamera
from viewer.gl import GLResources, Program
from viewer.light_transport import scene_uniforms, triangle_texture_data  # the layout scene.glsl reads

_TRI = np.array([[-1.0, -1.0], [3.0, -1.0], [-1.0, 3.0]], dtype="f4")
PATHS_PER_DRAW = 1 << 19  # headless: paths in one draw call (llvmpipe has no watchdog; keep calls short)
# llvmpipe (gallivm) silently ends any loop after 65535 iterations in one invocation: the triangle loop
# runs (bounces + 1) times per path (twice with NEE) and the emitter search once per bounce, so a pass
# may hold only so many paths per pixel.
LOOP_LIMIT = 60000


def max_batch(triangles: int, emitters: int, max_bounces: int) -> int:
    """The most paths per pixel one pass may trace before llvmpipe's loop limiter cuts a loop short."""
    per_path = (int(max_bounces) + 1) * max(int(triangles), int(emitters), 1)
    return max(1, LOOP_LIMIT // per_path)


def camera_uniforms(camera: OrbitCamera, size: tuple[int, int]) -> dict[str, Any]:
    vp = camera.projection(size[0] / max(size[1], 1)) @ camera.view()
    return {"u_inv_vp": np.linalg.inv(vp), "u_eye": tuple(float(x) for x in camera.eye)}


def trace_uniforms(values: Mapping[str, Any], window: tuple[int, int] = (1, 1 << 20),
                   estimator: str | None = None) -> dict[str, Any]:
    """The estimator's uniforms from the parameter values (``estimator`` overrides ``values``)."""
    return {"u_estimator": ESTIMATORS.index(estimator or values["estimator"]),
            "u_max_bounces": int(values["max_bounces"]), "u_rr": bool(values["rr"]),
            "u_rr_start": int(values["rr_start"]), "u_window": tuple(int(w) for w in window),
            "u_seed": int(values["seed"]) & 0xFFFFFFFF}


class Tracer:
    """``trace.frag`` with the scene bound; :meth:`add` runs one pass into an :class:`Accumulator`."""

    def __init__(self, gl: GLResources) -> None:
        self.gl = gl
        self.program: Program = gl.program("common/blit.vert", "path_tracing/trace.frag")
        self.vao = gl.vertex_array(self.program, [(gl.buffer(_TRI), "2f", "in_position")])
        self.triangles: moderngl.Texture | None = None
        self.scene_key: Any = None

    def load(self, scene: Mapping[str, np.ndarray], key: Any) -> None:
        """Upload ``scene`` (once per ``key``)."""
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
        self.scene_key = key

    def add(self, acc: Accumulator, batch: int, uniforms: Mapping[str, Any],
            rows: tuple[int, int] | None = None) -> None:
        """One pass of ``batch`` paths per pixel into ``acc``; with ``rows = (r0, r1)`` (from the top)
        only that band of the pass, which completes when its last band is traced."""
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


class Accumulator:
    """Two pairs of RGBA32F targets ``(mean + count, mean of squares)`` of one view, ping-ponged."""

    def __init__(self, gl: GLResources) -> None:
        self.gl = gl
        self.size: tuple[int, int] = (0, 0)
        self.pairs: list[tuple[moderngl.Texture, moderngl.Texture, moderngl.Framebuffer]] = []
        self.front = 0
        self.count = 0
        self.key: Any = None
        self.seconds = 0.0  # tracing time spent on the current estimate
        self.traced = 0  # paths traced for it
        self.row = 0  # the window traces a pass in bands of rows: the next band starts here (from the top)
        self.row_rate = 0.0  # rows per second of the last band

    def reset(self, size: tuple[int, int], key: Any) -> None:
        """Start again (a parameter, the camera or the size changed)."""
        size = (max(1, int(size[0])), max(1, int(size[1])))
        if size != self.size:
            self._release()
            for _ in range(2):
                texs = [self.gl.texture(size, 4, dtype="f4") for _ in range(2)]
                for t in texs:  # the trace reads texels exactly; the display upscales smoothly
                    t.filter = (moderngl.LINEAR, moderngl.LINEAR)
                    t.repeat_x = t.repeat_y = False
                self.pairs.append((texs[0], texs[1], self.gl.framebuffer(texs)))
            self.size = size
        for _, _, fbo in self.pairs:
            fbo.clear(0.0, 0.0, 0.0, 0.0)
        self.front, self.count, self.key, self.seconds, self.row, self.traced = 0, 0, key, 0.0, 0, 0

    @property
    def mean_texture(self) -> moderngl.Texture:
        """The last complete pass's means."""
        return self.pairs[self.front][0]

    @property
    def pending_texture(self) -> moderngl.Texture:
        """The pass being traced in bands: its rows above ``row`` are newer than :attr:`mean_texture`'s."""
        return self.pairs[1 - self.front][0]

    def finish(self) -> None:
        """Wait for the traced pixels (a 1-pixel read; ``ctx.finish`` can under-report on llvmpipe)."""
        for _, _, fbo in self.pairs:
            fbo.read(viewport=(0, 0, 1, 1), components=4, dtype="f4")

    def read(self) -> dict[str, Any]:
        """``{"image": mean (h, w, 3), "var": variance of one sample (h, w, 3), "n": N}``, float64, top row first."""
        w, h = self.size
        mean, sq = (np.frombuffer(t.read(), dtype=np.float32).reshape(h, w, 4)[::-1, :, :3].astype(np.float64)
                    for t in self.pairs[self.front][:2])
        n = max(self.count, 1)
        var = np.maximum(sq - mean * mean, 0.0) * (n / max(n - 1, 1))
        return {"image": mean, "var": var, "n": n}

    def release(self) -> None:
        self._release()
        self.size = (0, 0)

    def _release(self) -> None:
        for a, b, fbo in self.pairs:
            self.gl.release(fbo)
            self.gl.release(a)
            self.gl.release(b)
        self.pairs = []
