"""The UI drawn once and composited while it does not change (issue 16: UI overhead ≤ 1.25×).

On software OpenGL (llvmpipe) rasterising Dear ImGui's draw lists costs more than building them:
at 1280×720 the panels, the notes and their typeset formulas take about 9 ms a frame to draw
and 2–3 ms to build. Most frames draw exactly the UI the last one drew (the student drags in the
3D view, a progressive image refines, the window sits still). So :class:`UICache` renders the
draw data into a texture only when it changed, and otherwise composites that texture:

- *changed* means a different **signature**: every draw list's vertices, indices and commands
  (clip rectangle, texture, offsets, counts) hashed, with the framebuffer size and a ``key`` the
  app passes for texture *contents* that change under the same texture name (a formula image or
  the reference view's pictures re-uploaded). A texture imgui itself wants created, updated or
  destroyed (the font atlas growing) always draws.
- the cache holds premultiplied colour: imgui's blend ``(SRC_ALPHA, ONE_MINUS_SRC_ALPHA)`` for
  colour and ``(ONE, ONE_MINUS_SRC_ALPHA)`` for alpha, into a cleared ``(0, 0, 0, 0)`` target,
  leaves ``C = Σ c_i a_i Π_{j>i}(1 − a_j)`` and ``A = 1 − Π(1 − a_i)``; compositing it with
  ``(ONE, ONE_MINUS_SRC_ALPHA)`` gives ``C + (1 − A) · dst``, what drawing the lists over the
  frame directly gives (up to one 8-bit rounding per layer).
- however long nothing changes, the UI is drawn afresh at least every ``refresh`` seconds.
"""

from __future__ import annotations

import ctypes
import hashlib
import time
from typing import Any

import moderngl
import numpy as np

VERTEX = 20  # sizeof(ImDrawVert): pos (2 floats), uv (2 floats), col (u32)

_VS = """
#version 330 core
in vec2 in_pos;
out vec2 v_uv;
void main() { v_uv = in_pos * 0.5 + 0.5; gl_Position = vec4(in_pos, 0.0, 1.0); }
"""
_FS = """
#version 330 core
uniform sampler2D u_ui;
in vec2 v_uv;
out vec4 f_color;
void main() { f_color = texture(u_ui, v_uv); }
"""


def signature(draw_data: Any, key: Any = None, index_size: int = 2) -> bytes:
    """A digest of everything the draw data would draw (vertices, indices, commands) and ``key``."""
    h = hashlib.blake2b(digest_size=16)
    size, scale = draw_data.display_size, draw_data.framebuffer_scale
    h.update(repr((size.x, size.y, scale.x, scale.y, key)).encode())
    for i in range(draw_data.cmd_lists_count):
        dl = draw_data.cmd_lists[i]
        vtx, idx = dl.vtx_buffer, dl.idx_buffer
        h.update(ctypes.string_at(vtx.data_address(), vtx.size() * VERTEX))
        h.update(ctypes.string_at(idx.data_address(), idx.size() * index_size))
        cmds = dl.cmd_buffer
        for j in range(cmds.size()):
            c = cmds[j]
            r = c.clip_rect
            ref = c.tex_ref  # an atlas texture by its data (its name may not exist yet), an image by its name
            tex = ref._tex_id or (ref._tex_data.unique_id if ref._tex_data is not None else 0)
            h.update(repr((r.x, r.y, r.z, r.w, tex, c.elem_count, c.idx_offset, c.vtx_offset)).encode())
    return h.digest()


def covered_rects(draw_data: Any) -> list[tuple[int, int, int, int]]:
    """Where the UI draws: per draw list (one per imgui window) the union of its commands' clip
    rectangles, as GL rects ``(x, y, w, h)`` in framebuffer pixels (bottom-left origin). Only these
    are composited, so the 3D view between the panels costs nothing."""
    sx, sy = draw_data.framebuffer_scale.x, draw_data.framebuffer_scale.y
    ox, oy = draw_data.display_pos.x, draw_data.display_pos.y
    fb_h = draw_data.display_size.y * sy
    out = []
    for i in range(draw_data.cmd_lists_count):
        cmds = draw_data.cmd_lists[i].cmd_buffer
        x0 = y0 = float("inf")
        x1 = y1 = float("-inf")
        for j in range(cmds.size()):
            c = cmds[j]
            if c.elem_count == 0:
                continue
            r = c.clip_rect
            x0, y0, x1, y1 = min(x0, r.x), min(y0, r.y), max(x1, r.z), max(y1, r.w)
        if x1 <= x0 or y1 <= y0:
            continue
        left, right = int((x0 - ox) * sx), int(np.ceil((x1 - ox) * sx))
        top, bottom = int((y0 - oy) * sy), int(np.ceil((y1 - oy) * sy))
        out.append((left, int(fb_h) - bottom, right - left, bottom - top))
    return out


def _minus(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> list[tuple[int, int, int, int]]:
    """The parts of rect ``a`` outside rect ``b`` (at most four rects; ``(x, y, w, h)``)."""
    ax0, ay0, ax1, ay1 = a[0], a[1], a[0] + a[2], a[1] + a[3]
    bx0, by0, bx1, by1 = b[0], b[1], b[0] + b[2], b[1] + b[3]
    if bx0 >= ax1 or bx1 <= ax0 or by0 >= ay1 or by1 <= ay0:
        return [a]
    out = []
    if by0 > ay0:
        out.append((ax0, ay0, ax1 - ax0, by0 - ay0))
    if by1 < ay1:
        out.append((ax0, by1, ax1 - ax0, ay1 - by1))
    y0, y1 = max(ay0, by0), min(ay1, by1)
    if bx0 > ax0:
        out.append((ax0, y0, bx0 - ax0, y1 - y0))
    if bx1 < ax1:
        out.append((bx1, y0, ax1 - bx1, y1 - y0))
    return out


def disjoint(rects: list[tuple[int, int, int, int]]) -> list[tuple[int, int, int, int]]:
    """The same area as ``rects`` in rects that do not overlap: a premultiplied texel composited
    twice would darken, so a tooltip over a panel must be drawn once."""
    out: list[tuple[int, int, int, int]] = []
    for r in rects:
        pieces = [r]
        for done in out:
            pieces = [p for q in pieces for p in _minus(q, done)]
        out.extend(p for p in pieces if p[2] > 0 and p[3] > 0)
    return out


def textures_settled(draw_data: Any) -> bool:
    """True when no texture the draw data uses waits for the backend (create / update / destroy)."""
    from imgui_bundle import imgui

    ok = imgui.ImTextureStatus.ok
    texs = draw_data.textures
    if texs is None:
        return True
    return all(texs[i].status == ok for i in range(texs.size()))


class UICache:
    """Draws imgui's draw data through a texture that is re-rendered only when the UI changed."""

    def __init__(self, ctx: moderngl.Context, refresh: float = 2.0, enabled: bool = True) -> None:
        self.ctx = ctx
        self.refresh = refresh
        self.enabled = enabled
        self.drawn = 0  # frames that rasterised the draw lists
        self.reused = 0  # frames that composited the cached texture
        self._sig: bytes | None = None
        self._rects: list[tuple[int, int, int, int]] = []
        self._at = 0.0
        self._tex: moderngl.Texture | None = None
        self._fbo: moderngl.Framebuffer | None = None
        self._prog = ctx.program(vertex_shader=_VS, fragment_shader=_FS)
        quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4"))
        self._vao = ctx.vertex_array(self._prog, [(quad, "2f", "in_pos")])
        self._quad = quad

    def _target(self, size: tuple[int, int]) -> moderngl.Framebuffer:
        if self._tex is None or self._tex.size != size:
            self._drop_target()
            self._tex = self.ctx.texture(size, 4)
            self._tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._fbo = self.ctx.framebuffer(color_attachments=[self._tex])
            self._sig = None
        assert self._fbo is not None
        return self._fbo

    def draw(self, draw_data: Any, render: Any, key: Any = None, now: float | None = None) -> bool:
        """Put the UI over the bound screen: ``render(draw_data)`` into the cache when it changed (then
        composite), else composite the cache. Returns True when the draw lists were rasterised."""
        screen = self.ctx.screen
        if not self.enabled:
            render(draw_data)
            self.drawn += 1
            return True
        now = time.monotonic() if now is None else now
        size = (max(int(draw_data.display_size.x * draw_data.framebuffer_scale.x), 1),
                max(int(draw_data.display_size.y * draw_data.framebuffer_scale.y), 1))
        fbo = self._target(size)
        settled = textures_settled(draw_data)
        sig = signature(draw_data, key) if settled else None
        fresh = sig is None or sig != self._sig or now - self._at >= self.refresh
        if fresh:
            fbo.use()
            fbo.clear(0.0, 0.0, 0.0, 0.0)
            render(draw_data)
            self._sig, self._at = sig, now
            self.drawn += 1
            self._rects = disjoint(covered_rects(draw_data))
        else:
            self.reused += 1
        screen.use()
        self._composite(size, self._rects)
        return fresh

    def _composite(self, size: tuple[int, int], rects: list[tuple[int, int, int, int]]) -> None:
        ctx = self.ctx
        assert self._tex is not None
        ctx.viewport = (0, 0, *size)
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA
        self._tex.use(0)
        self._prog["u_ui"] = 0
        for rect in rects:
            ctx.scissor = rect
            self._vao.render(moderngl.TRIANGLE_STRIP)
        ctx.scissor = None
        ctx.disable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA

    def invalidate(self) -> None:
        """Draw afresh on the next frame (a texture's contents changed behind the same name)."""
        self._sig = None

    def _drop_target(self) -> None:
        for obj in (self._fbo, self._tex):
            if obj is not None:
                obj.release()
        self._fbo = self._tex = None

    def release(self) -> None:
        self._drop_target()
        for obj in (self._vao, self._quad, self._prog):
            obj.release()
