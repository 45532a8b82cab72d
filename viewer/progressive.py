"""Progressive Monte Carlo estimates on the GPU: the accumulation that path_tracing and bidirectional share.

A fragment program traces ``B`` samples per pixel in one pass and folds them into the running means of
the previous pass. An :class:`Accumulator` holds two pairs of RGBA32F targets — the running mean of the
radiance with the sample count ``N`` in alpha, and the running mean of its square — that the passes
ping-pong: each pass reads one pair and writes the other,

    mean_N = mean_{N−B} + (x̄_B − mean_{N−B}) B/N,        N = count + B

(``B = 1``: "blend 1/N"), the mean of squares likewise, so that a sample's variance is
``(sq − mean²) N/(N − 1)``. The program's side of it (``shaders/path_tracing/trace.frag``,
``shaders/bidirectional/bdpt.frag``): it reads ``u_prev_mean`` and ``u_prev_sq`` (texture units 1 and 2),
``u_count`` (``N − B``), ``u_batch`` (``B``), ``u_size`` (the targets' pixels) and the scene of
:mod:`viewer.light_transport` (``u_triangles`` on unit 0 and the material, object and emitter uniforms),
and writes ``out_mean`` (location 0) and ``out_sq`` (location 1).

- :class:`ProgressivePass`: the program with a scene uploaded (:meth:`~ProgressivePass.load`);
  :meth:`~ProgressivePass.add` runs one pass, or one band of rows of it; headless callers
  :meth:`~ProgressivePass.complete` an estimate in whole passes, the window
  :meth:`~ProgressivePass.advance`\\ s it by one band of rows a frame, sized to a frame budget. A demo
  subclasses it with its program and its :meth:`~ProgressivePass.batch_limit` (llvmpipe's loop limit).
- :class:`Display`: an accumulator's mean drawn into a view, the newer rows of the pass in progress
  over it. The checks read the very targets the window displays.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any

import moderngl
import numpy as np

from viewer.camera import OrbitCamera
from viewer.gl import GLResources, Program, VertexArray, clip
from viewer.light_transport import scene_uniforms, triangle_texture_data  # the layout scene.glsl reads

_TRI = np.array([[-1.0, -1.0], [3.0, -1.0], [-1.0, 3.0]], dtype="f4")  # one triangle over the viewport
FRAME_BUDGET = 0.045  # s of tracing per window frame
# llvmpipe (gallivm) silently ends any loop after 65535 iterations in one invocation: a pass may hold only
# so many samples per pixel (each demo's ``batch_limit``)
LOOP_LIMIT = 60000


def fullscreen(gl: GLResources, program: Program) -> VertexArray:
    """A vertex array of one triangle covering the viewport, for ``common/blit.vert`` programs."""
    return gl.vertex_array(program, [(gl.buffer(_TRI), "2f", "in_position")])


def camera_uniforms(camera: OrbitCamera, size: tuple[int, int]) -> dict[str, Any]:
    """The camera rays' uniforms: ``u_inv_vp`` (inverse of projection × view at ``size``'s aspect), ``u_eye``."""
    vp = camera.projection(size[0] / max(size[1], 1)) @ camera.view()
    return {"u_inv_vp": np.linalg.inv(vp), "u_eye": tuple(float(x) for x in camera.eye)}


def rate(accs: Sequence[Accumulator]) -> float:
    """Samples per second of the estimates ``accs`` (samples traced over tracing time)."""
    seconds = sum(a.seconds for a in accs)
    return sum(a.traced for a in accs) / seconds if seconds > 0 else 0.0


class Accumulator:
    """Two pairs of RGBA32F targets ``(mean + count, mean of squares)`` of one estimate, ping-ponged."""

    def __init__(self, gl: GLResources) -> None:
        self.gl = gl
        self.size: tuple[int, int] = (0, 0)
        self.pairs: list[tuple[moderngl.Texture, moderngl.Texture, moderngl.Framebuffer]] = []
        self.front = 0  # the pair holding the last complete pass
        self.count = 0  # N: samples per pixel in it
        self.key: Any = None
        self.seconds = 0.0  # tracing time spent on the current estimate
        self.traced = 0  # samples traced for it
        self.row = 0  # the window traces a pass in bands of rows: the next band starts here (from the top)
        self.row_rate = 0.0  # rows per second of the last band

    def reset(self, size: tuple[int, int], key: Any) -> None:
        """Start again (a parameter, the camera or the size changed)."""
        size = (max(1, int(size[0])), max(1, int(size[1])))
        if size != self.size:
            self._release()
            for _ in range(2):
                texs = [self.gl.texture(size, 4, dtype="f4") for _ in range(2)]
                for t in texs:  # the passes read texels exactly; the display upscales smoothly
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


class ProgressivePass:
    """A progressive program (``fragment``, over ``common/blit.vert``) with a scene bound; runs passes into
    an :class:`Accumulator`. Subclasses name the program and give :meth:`batch_limit`."""

    fragment = ""  # the program's fragment shader, under the shader root
    paths_per_draw = 1 << 17  # headless: samples in one draw call (llvmpipe has no watchdog; keep calls short)
    first_band = 4096  # the window's first band: the whole pass up to this many pixels, else one row

    def __init__(self, gl: GLResources, fragment: str | None = None) -> None:
        self.gl = gl
        self.program: Program = gl.program("common/blit.vert", fragment or self.fragment)
        self.vao = fullscreen(gl, self.program)
        self.triangles: moderngl.Texture | None = None
        self.scene_key: Any = None
        self.triangle_count = self.emitter_count = self.group_count = 0  # of the scene loaded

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
        self.triangle_count, self.emitter_count, self.group_count = (
            len(data), len(scene["areas"]), len(scene["groups"]))

    def batch_limit(self, uniforms: Mapping[str, Any]) -> int:
        """The most samples per pixel one pass of the loaded scene may hold with ``uniforms`` (the demo's
        count of loop iterations against :data:`LOOP_LIMIT`)."""
        raise NotImplementedError

    def add(self, acc: Accumulator, batch: int, uniforms: Mapping[str, Any],
            rows: tuple[int, int] | None = None) -> None:
        """One pass of ``batch`` samples per pixel into ``acc``; with ``rows = (r0, r1)`` (from the top)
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
        ctx.scissor = None  # the accumulator's own framebuffer's scissor
        acc.row = 0 if rows is None else rows[1]
        if acc.row in (0, h):
            acc.front, acc.row = 1 - acc.front, 0
            acc.count += int(batch)
        if previous is not None:
            previous.use()

    def complete(self, acc: Accumulator, spp: int, uniforms: Mapping[str, Any]) -> None:
        """Trace ``acc`` up to ``spp`` samples per pixel now (headless): whole passes, as many samples per
        pixel per draw as :meth:`batch_limit` and :attr:`paths_per_draw` allow."""
        pixels = acc.size[0] * acc.size[1]
        cap = max(1, min(self.batch_limit(uniforms), self.paths_per_draw // max(pixels, 1)))
        t0, start = time.perf_counter(), acc.count
        while acc.count < spp:
            self.add(acc, min(cap, spp - acc.count), uniforms)
        if acc.count > start:
            acc.finish()
            acc.traced += (acc.count - start) * pixels
            acc.seconds += time.perf_counter() - t0

    def advance(self, acc: Accumulator, spp: int, uniforms: Mapping[str, Any], budget: float) -> float:
        """The window's step: trace the next band of rows of the current pass (one sample per pixel) within
        ``budget`` seconds, at the rows per second of the bands before; returns the time spent."""
        if acc.count >= spp:
            return 0.0
        w, h = acc.size
        rows = int(budget * acc.row_rate) if acc.row_rate > 0 else (h if w * h <= self.first_band else 1)
        rows = max(1, min(rows, h - acc.row))
        t0 = time.perf_counter()
        self.add(acc, 1, uniforms, rows=(acc.row, acc.row + rows))
        acc.finish()
        dt = time.perf_counter() - t0
        speed = rows / max(dt, 1e-6)
        acc.row_rate = speed if acc.row_rate == 0 else 0.5 * (acc.row_rate + speed)
        acc.traced += rows * w
        acc.seconds += dt
        return dt


class Display:
    """Draws an :class:`Accumulator`'s means into a view through ``fragment`` (``u_image`` on unit 0)."""

    def __init__(self, gl: GLResources, fragment: str) -> None:
        self.gl = gl
        self.program: Program = gl.program("common/blit.vert", fragment)
        self.vao = fullscreen(gl, self.program)

    def show(self, acc: Accumulator, rect: tuple[int, int, int, int], **uniforms: Any) -> None:
        """The last complete pass into ``rect`` (GL pixels), and the rows of the pass in progress over it
        (they are newer), scissored with :func:`viewer.gl.clip` and the scissor put back."""
        ctx = self.gl.ctx
        ctx.viewport = rect
        ctx.disable(moderngl.BLEND | moderngl.DEPTH_TEST)
        self.program.set(u_image=0, **uniforms)
        acc.mean_texture.use(0)
        self.vao.render(moderngl.TRIANGLES)
        if acc.row > 0:
            top = round(rect[3] * acc.row / acc.size[1])
            previous = clip(ctx, (rect[0], rect[1] + rect[3] - top, rect[2], top))
            acc.pending_texture.use(0)
            self.vao.render(moderngl.TRIANGLES)
            ctx.scissor = previous
