"""Keep the UI's pixels while it does not change: only the demo's view (and what changed) is redrawn.

On software OpenGL (Mesa's llvmpipe) rasterising Dear ImGui's lists costs a third of a frame at
1280×720 (about 4 ms for 3–4 thousand small triangles, plus 1 ms to submit them), and most frames
draw exactly the lists of the frame before: the user is watching the view, not the sliders.
Mesa's software rasteriser keeps the back buffer in a private image that a swap *copies* to the
window, so after the swap the back buffer still holds the last frame. Each frame the lists are
sorted by where they draw (:meth:`PanelReuse.decide`):

* inside the view (a notice, the inspector's crosshair): drawn over the freshly drawn view;
* inside one region beside it (``Layout.regions``: a sidebar, the menu bar, F3's dock, the caption
  band): the region keeps its pixels while its lists (vertices, indices, commands, clip
  rectangles) hash the same; otherwise that region alone is cleared and drawn again;
* across an edge (a tooltip or an open menu over the view), a moved view, new pixels in a texture
  the UI shows (``generations``), or a frame a second after the last full one: everything is drawn.

Whether the back buffer survives a swap is never assumed: the first frames plant a marker pixel
before the swap and read it back after (:meth:`PanelReuse.check_marker`); a driver that flips or
exchanges buffers (most GPUs) fails that and keeps drawing everything. The demo cannot spoil the
kept pixels: :meth:`viewer.demo.Frame.use` scissors it to its view. When a build changed nothing
(``settled``) and no input waits, the window may skip building the UI at all
(``viewer.ui.pacing.Pacing._ui_still``) and draw the last build's lists inside the view again.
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
    reuse: bool  # the UI's pixels are kept: the view is cleared and drawn, and only ``overlay`` of the UI
    why: str  # "kept", "partial", or what forced a full frame (for the bench and the tests)
    overlay: tuple[int, ...] = ()  # with ``reuse``: the lists to draw (inside the view; of repainted regions)
    repaint: tuple[int, ...] = ()  # with ``reuse``: regions (``Layout.regions``) to clear before drawing


class PanelReuse:
    """Decides, each frame, whether the UI is drawn or its pixels are kept; owns the marker probe."""

    def __init__(self, software: bool, max_age_s: float = 1.0) -> None:
        self.state = "probing" if software else "off"  # "probing" -> "on" | "off"
        self.max_age_s = max_age_s
        self.enabled = True  # the bench and the tests turn it off to compare
        self._key: tuple | None = None  # what every region's pixels depend on (sizes, view, textures)
        self._sigs: dict[int, int] = {}  # each region's lists as last drawn
        self._drawn_at = -1e9
        self._marker: int | None = None  # the grey planted before the last swap
        self._passed = 0
        self.kept = self.full = self.partial = 0  # frames of each kind (the bench reports the shares)
        self.last = Decision(False, "no frame yet")
        self._inside: tuple[int, ...] = ()  # the last build's lists inside the view
        self._inside_sig: int | None = None
        self.settled = False  # the last build changed nothing, inside the view or out: it may be replayed

    # --- the decision ------------------------------------------------------------------------
    def decide(self, draw_data: Any, view: Sequence[float], regions: Sequence[Sequence[float]], generations: tuple,
               now: float, force: bool = False) -> Decision:
        """``view``: the demo's view ``(x, y, w, h)`` in imgui's coordinates; ``regions``: the UI's areas
        beside it (``Layout.regions``: sidebars, menu bar, dock, caption band); ``generations``: counters
        of textures shown in the UI whose pixels change in place.

        The lists are sorted by where they draw: inside the view (a notice, the crosshair: drawn over
        the freshly drawn view every frame), inside one region (kept while that region's lists hash
        the same; else the region alone is cleared and drawn again), or elsewhere (a tooltip or an
        open menu across the view's edge: everything is drawn)."""
        self.settled = False
        if not self.enabled or self.state != "on":
            return self._full("reuse off", now)
        inside, outside, across = classify(draw_data, view)
        inside_sig = signature(draw_data, inside)
        previous_inside, self._inside_sig, self._inside = self._inside_sig, inside_sig, tuple(inside)
        owners = None if across else assign(draw_data, outside, regions)
        if owners is None:
            return self._full("across the view's or a region's edge", now)
        key = (tuple(draw_data.display_size), tuple(draw_data.framebuffer_scale), generations, tuple(view),
               tuple(tuple(r) for r in regions))
        sigs = {r: signature(draw_data, lists) for r, lists in owners.items()}
        if any(v is None for v in sigs.values()):
            return self._full("a texture waits for its upload", now)
        why = ("forced" if force else "ui changed" if key != self._key
               else "refresh" if now - self._drawn_at > self.max_age_s else "")
        if why:
            return self._full(why, now, key, sigs)
        changed = tuple(r for r in range(len(regions)) if sigs.get(r) != self._sigs.get(r))
        self._sigs = sigs
        draw = tuple(sorted(inside + [i for r in changed for i in owners.get(r, [])]))
        if changed:
            self.partial += 1
            self.last = Decision(True, "partial", draw, changed)
        else:
            self.kept += 1
            self.last = Decision(True, "kept", draw)
            self.settled = inside_sig is not None and inside_sig == previous_inside
        return self.last

    def still(self) -> Decision:
        """A frame that did not build the UI (the last build was ``settled``): the panels' pixels are
        kept and the last build's lists inside the view are drawn again."""
        self.kept += 1
        return Decision(True, "kept", self._inside)

    def _full(self, why: str, now: float, key: tuple | None = None, sigs: dict[int, int] | None = None) -> Decision:
        self.full += 1
        self._key, self._sigs, self._drawn_at = key, sigs or {}, now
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


def signature(draw_data: Any, lists: Sequence[int]) -> int | None:
    """A hash of everything imgui's renderer would draw of ``lists`` (indices into the draw data's lists),
    or None when it must draw anyway (a texture of the UI waits for an upload only the renderer makes)."""
    from imgui_bundle import imgui

    for tex in draw_data.textures or ():
        if tex.status != imgui.ImTextureStatus.ok:
            return None
    h = zlib.crc32(repr(tuple(lists)).encode())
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


def assign(draw_data: Any, lists: Sequence[int], regions: Sequence[Sequence[float]]) -> dict[int, list[int]] | None:
    """Which region (``(x, y, w, h)``, imgui's coordinates) each of ``lists`` draws in: ``{region: [lists]}``,
    or None when one draws outside every region or across two. A list's box is the union of its
    commands' clip rectangles, or, where that fits no region, of the vertices they draw."""
    owners: dict[int, list[int]] = {}
    for i in lists:
        cl = draw_data.cmd_lists[i]
        cmds = [cl.cmd_buffer[j] for j in range(cl.cmd_buffer.size())]
        cmds = [c for c in cmds if c.elem_count > 0]
        if not cmds:
            continue
        r = _region_of(_union(_clip_box(c) for c in cmds), regions)
        if r is None:
            boxes = [_clip_box(c) for c in cmds]
            boxes = [(max(b[0], v[0]), max(b[1], v[1]), min(b[2], v[2]), min(b[3], v[3]))
                     for b, v in zip(boxes, (_vertex_box(cl, c) for c in cmds), strict=True)]
            r = _region_of(_union(b for b in boxes if b[2] > b[0] and b[3] > b[1]), regions)
        if r is None:
            return None
        owners.setdefault(r, []).append(i)
    return owners


def _clip_box(c: Any) -> tuple[float, float, float, float]:
    r = c.clip_rect
    return r.x, r.y, r.z, r.w


def _union(boxes: Any) -> tuple[float, float, float, float] | None:
    boxes = list(boxes)
    if not boxes:
        return None
    return (min(b[0] for b in boxes), min(b[1] for b in boxes), max(b[2] for b in boxes), max(b[3] for b in boxes))


def _region_of(box: tuple[float, float, float, float] | None, regions: Sequence[Sequence[float]]) -> int | None:
    if box is None:
        return None
    for k, (x, y, w, h) in enumerate(regions):
        if box[0] >= x and box[1] >= y and box[2] <= x + w and box[3] <= y + h:
            return k
    return None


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
