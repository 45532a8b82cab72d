"""Keep the panels' pixels while the UI does not change: only the demo's view is redrawn.

On software OpenGL (Mesa's llvmpipe) rasterising Dear ImGui's lists costs a third of a frame at
1280×720 (about 4 ms for 3–4 thousand small triangles, plus 1 ms to submit them), and most frames
draw exactly the lists of the frame before: the user is watching the view, not the sliders.
Mesa's software rasteriser keeps the back buffer in a private image that a swap *copies* to the
window, so after the swap the back buffer still holds the last frame. A frame may then skip the
UI when

* its draw lists (vertices, indices, commands, clip rectangles, textures) hash to the lists last
  drawn, and no texture shown in them has new pixels (``generations``);
* no list draws over the view (a tooltip, a notice, the inspector's crosshair): the view is cleared;
* the back buffer is known to survive a swap (:meth:`PanelReuse.check_marker`): never assumed, the
  first frames plant a marker pixel before the swap and read it back after; a driver that flips
  or exchanges buffers (most GPUs) fails that and keeps drawing everything;
* the last full frame is less than ``max_age_s`` old (anything missed heals within a second).

The demo cannot spoil the kept pixels: :meth:`viewer.demo.Frame.use` scissors it to its view.
"""

from __future__ import annotations

import ctypes
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import moderngl

PROBE_FRAMES = 3  # markers that must survive a swap before the panels are kept
MARKER = (0, 0, 1, 1)  # the framebuffer's bottom-left pixel (the left panel's corner)


def _marker_value(k: int) -> int:
    return 40 + (k * 67) % 200  # a different grey each frame: an old buffer cannot pass for the new one


@dataclass
class Decision:
    reuse: bool
    why: str  # "kept", or what forced a full frame (for the bench and the tests)
    overlay: tuple[int, ...] = ()  # with ``reuse``: the lists inside the view, drawn over it every frame


class PanelReuse:
    """Decides, each frame, whether the UI is drawn or its pixels are kept; owns the marker probe."""

    def __init__(self, software: bool, max_age_s: float = 1.0) -> None:
        self.state = "probing" if software else "off"  # "probing" -> "on" | "off"
        self.max_age_s = max_age_s
        self.enabled = True  # the bench and the tests turn it off to compare
        self._signature: int | None = None  # of the panels' lists last drawn in full
        self._drawn_at = -1e9
        self._marker: int | None = None  # the grey planted before the last swap
        self._passed = 0
        self.kept = self.full = 0  # frames of each kind (the bench reports the share)
        self.last = Decision(False, "no frame yet")

    # --- the decision ------------------------------------------------------------------------
    def decide(self, draw_data: Any, view: Sequence[float], generations: tuple, now: float,
               force: bool = False) -> Decision:
        """``view``: the demo's view ``(x, y, w, h)`` in imgui's coordinates; ``generations``: counters of
        textures shown in the UI whose pixels change in place.

        The lists are sorted by where they draw: inside the view (a notice, the crosshair: drawn over
        the freshly drawn view every frame), outside it (the panels: kept while they hash the same),
        or across its edge (a tooltip, an open menu: everything is drawn)."""
        if not self.enabled or self.state != "on":
            return self._full("reuse off", None, now)
        inside, outside, across = classify(draw_data, view)
        sig = signature(draw_data, outside, (*generations, *view))  # a moved view: its old pixels are stale
        why = ("forced" if force else "across the view's edge" if across
               else "ui changed" if sig is None or sig != self._signature
               else "refresh" if now - self._drawn_at > self.max_age_s else "kept")
        if why != "kept":
            return self._full(why, None if across else sig, now)
        self.kept += 1
        self.last = Decision(True, why, tuple(inside))
        return self.last

    def still(self) -> Decision:
        """A frame that did not build the UI (nothing changed): the last decision holds, counted as kept."""
        self.kept += 1
        return self.last

    def _full(self, why: str, sig: int | None, now: float) -> Decision:
        self.full += 1
        self._signature, self._drawn_at = sig, now
        self.last = Decision(False, why)
        return self.last

    # --- the probe: does the back buffer survive a swap? --------------------------------------------
    def check_marker(self, screen: moderngl.Framebuffer) -> None:
        """Before anything is drawn this frame: is last frame's marker still in the back buffer?"""
        if self.state != "probing" or self._marker is None:
            return
        from viewer.gl import read_framebuffer

        got = read_framebuffer(screen, MARKER)[0, 0]
        if tuple(int(c) for c in got) == (self._marker,) * 3:
            self._passed += 1
            if self._passed >= PROBE_FRAMES:
                self.state = "on"
        else:
            self.state = "off"
        self._marker = None

    def plant_marker(self, ctx: moderngl.Context, screen: moderngl.Framebuffer) -> None:
        """Just before the swap (after the UI): write this frame's grey into the marker pixel."""
        if self.state != "probing":
            return
        self._marker = _marker_value(self._passed)
        grey = self._marker / 255.0
        screen.use()
        previous = ctx.scissor
        ctx.scissor = MARKER
        screen.clear(grey, grey, grey, 1.0, viewport=MARKER)
        ctx.scissor = previous


def signature(draw_data: Any, lists: Sequence[int], generations: tuple = ()) -> int | None:
    """A hash of everything imgui's renderer would draw of ``lists`` (indices into the draw data's lists),
    or None when it must draw anyway (a texture of the UI waits for an upload only the renderer makes)."""
    from imgui_bundle import imgui

    for tex in draw_data.textures or ():
        if tex.status != imgui.ImTextureStatus.ok:
            return None
    key = (tuple(draw_data.display_size), tuple(draw_data.framebuffer_scale), generations, tuple(lists))
    h = zlib.crc32(repr(key).encode())
    vsize, isize = imgui.VERTEX_SIZE, imgui.INDEX_SIZE
    for i in lists:
        cl = draw_data.cmd_lists[i]
        h = zlib.crc32(ctypes.string_at(cl.vtx_buffer.data_address(), cl.vtx_buffer.size() * vsize), h)
        h = zlib.crc32(ctypes.string_at(cl.idx_buffer.data_address(), cl.idx_buffer.size() * isize), h)
        cmds = cl.cmd_buffer
        for j in range(cmds.size()):
            c = cmds[j]
            r = c.clip_rect
            h = zlib.crc32(repr((c.elem_count, c.idx_offset, c.vtx_offset, c.get_tex_id(), r.x, r.y, r.z, r.w,
                                 c.user_callback_data_size)).encode(), h)
    return h


def classify(draw_data: Any, view: Sequence[float]) -> tuple[list[int], list[int], bool]:
    """``(inside, outside, across)``: the lists that draw only inside ``view`` (x, y, w, h in imgui's
    coordinates), those that draw only outside it, and whether any draws on both sides. A command
    draws within its clip rectangle; where that crosses the view's edge (the foreground list's clip
    is the whole window), the bounding box of the vertices it indexes decides."""
    inside: list[int] = []
    outside: list[int] = []
    across = False
    for i in range(draw_data.cmd_lists_count):
        cl = draw_data.cmd_lists[i]
        where = {_where(cl, cl.cmd_buffer[j], view) for j in range(cl.cmd_buffer.size())} - {None}
        if where == {"in"}:
            inside.append(i)
        elif where == {"out"} or not where:
            outside.append(i)
        else:
            across = True
    return inside, outside, across


def _where(cl: Any, c: Any, view: Sequence[float]) -> str | None:
    if c.elem_count == 0:
        return None
    r = c.clip_rect
    box = (r.x, r.y, r.z, r.w)
    side = _side(box, view)
    if side == "across":
        box = (max(box[0], (b := _vertex_box(cl, c))[0]), max(box[1], b[1]), min(box[2], b[2]), min(box[3], b[3]))
        side = _side(box, view)
    return side


def _side(box: tuple[float, float, float, float], view: Sequence[float]) -> str | None:
    x0, y0, x1, y1 = box
    vx, vy, vw, vh = view
    if x1 <= x0 or y1 <= y0:
        return None  # clipped away: draws nothing
    if x1 <= vx or x0 >= vx + vw or y1 <= vy or y0 >= vy + vh:
        return "out"
    if x0 >= vx and x1 <= vx + vw and y0 >= vy and y1 <= vy + vh:
        return "in"
    return "across"


def _vertex_box(cl: Any, c: Any) -> tuple[float, float, float, float]:
    """The bounding box of the vertices command ``c`` of list ``cl`` draws."""
    import numpy as np
    from imgui_bundle import imgui

    vsize, isize, pos = imgui.VERTEX_SIZE, imgui.INDEX_SIZE, imgui.VERTEX_BUFFER_POS_OFFSET
    itype = {2: np.uint16, 4: np.uint32}[isize]
    idx = np.frombuffer(ctypes.string_at(cl.idx_buffer.data_address() + c.idx_offset * isize, c.elem_count * isize),
                        itype).astype(np.int64) + c.vtx_offset
    n = cl.vtx_buffer.size()
    raw = np.frombuffer(ctypes.string_at(cl.vtx_buffer.data_address(), n * vsize), np.uint8).reshape(n, vsize)
    xy = raw[idx, pos:pos + 8].copy().view(np.float32)
    (x0, y0), (x1, y1) = xy.min(axis=0), xy.max(axis=0)
    return float(x0), float(y0), float(x1), float(y1)
