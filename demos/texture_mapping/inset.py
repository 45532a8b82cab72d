"""The inset "texture space": the texture with the triangles at their (u, v), the probe's pixel
footprint mapped into it, and u and v axes, in a panel in the view's top-right corner."""

from __future__ import annotations

import moderngl
import numpy as np

from demos.texture_mapping.scene import uv_range
from viewer.demo import Frame
from viewer.draw import Dots, ThickLines, ortho_2d
from viewer.gl import GLResources, clip
from viewer.labels import Labels, tick_text
from viewer.params import Values

INSET_BG = (0.03, 0.03, 0.05)
MAX_INSET_EDGES = 3000
PROBE = (1.0, 0.55, 0.1)
EDGES = (0.35, 0.85, 1.0)
Rect = tuple[int, int, int, int]


def sized(rect: Rect, h: int) -> Rect:
    """``rect`` with the same top-left corner and height ``h`` (Labels sizes text by a rect's height:
    the inset's words get the whole frame's size)."""
    return (rect[0], rect[1] + rect[3] - h, rect[2], h)


class Inset:
    """Draws the panel; shares the demo's line, dot and label drawers."""

    def __init__(self, gl: GLResources, lines: ThickLines, dots: Dots, labels: Labels) -> None:
        self.ctx, self.lines, self.dots, self.labels = gl.ctx, lines, dots, labels
        self.drawn: dict = {}  # the last frame's panel and texture square, view-relative GL pixels
        self.image_prog = gl.program("texture_mapping/image.vert", "texture_mapping/image.frag")
        self.image_vbo = gl.buffer(reserve=6 * 8, dynamic=True)
        self.image_vao = gl.vertex_array(self.image_prog, [(self.image_vbo, "2f", "in_position")])

    def draw(self, frame: Frame, values: Values, tex: moderngl.Texture, tri_uv: np.ndarray, verts: np.ndarray,
             fp: np.ndarray | None) -> Rect:
        """The panel "texture space" in the top-right corner: the texture with the triangles at their
        (u, v) (``tri_uv`` ``(m, 3, 2)``, ``verts`` ``(n, 2)``), the probe's footprint ``fp`` (its
        centre, then the corners, ``(5, 2)``), u and v axes; returns the panel's rect."""
        x0, y0, w, h = frame.rect
        labels = self.labels
        side = max(8, int(min(0.42 * h, 0.4 * w)))
        margin = max(2, int(0.02 * h))
        R = uv_range(values)
        pad = 0.12 * R
        pad_px = int(side * pad / (R + 2 * pad))
        tick_px = labels.px(frame.rect, 0.85)
        line = labels.size("0", tick_px)[1]
        title_px, sub_px = labels.px(frame.rect, 1.15), labels.px(frame.rect, 0.85)
        subtitle = "(u, v) of the triangles' vertices"
        if labels.enabled:  # room for the title, the v ticks on the left and the u ticks and name below
            top = labels.size("texture space", title_px)[1] + labels.size(subtitle, sub_px)[1] + 4
            tick_w = max(labels.size(tick_text(t), tick_px)[0] for t in (0, R / 2, R))
            left = tick_w + labels.size("v", tick_px)[0] + 6 - pad_px
            bottom = 2 * line + 4 - pad_px
        else:
            top = left = bottom = tick_w = 0
        left, bottom = max(left, 0), max(bottom, 0)
        pw = max(side + left, labels.size(subtitle, sub_px)[0] + 8 if labels.enabled else 0)
        panel = (x0 + w - pw - margin, y0 + h - side - top - bottom - margin, pw, side + top + bottom)
        rect = (panel[0] + pw - side, panel[1] + bottom, side, side)  # the (u, v) square and its pad
        frame.clear(panel, INSET_BG)
        self.drawn = {"size": (w, h), "rect": (rect[0] - x0, rect[1] - y0, side, side),  # for explain
                      "panel": (panel[0] - x0, panel[1] - y0, panel[2], panel[3])}
        self.ctx.viewport = rect
        previous = clip(self.ctx, rect)  # projected vertices may fall outside the slide: keep them in the inset
        mvp = ortho_2d(-pad, R + pad, -pad, R + pad)
        quad = np.array([[0, 0], [R, 0], [R, R], [0, 0], [R, R], [0, R]], dtype="f4")
        self.image_vbo.write(quad.tobytes())
        tex.use(0)
        self.image_prog.set(u_mvp=mvp, u_texture=0, u_dim=0.55)
        self.image_vao.render(moderngl.TRIANGLES)
        edges = np.stack([tri_uv, np.roll(tri_uv, -1, axis=1)], axis=2).reshape(-1, 2, 2)
        edges = edges[np.isfinite(edges).all(axis=(1, 2))][:MAX_INSET_EDGES]
        box = np.array([[0, 0], [R, 0], [R, R], [0, R], [0, 0]], dtype=np.float64)
        self.lines.draw(mvp, box, (0.6, 0.6, 0.7, 1.0), 1.5, (side, side))
        if len(edges):
            self.lines.segments(mvp, edges, (*EDGES, 1.0), 1.5, (side, side))
        verts = verts[np.isfinite(verts).all(axis=1)]
        if len(verts) <= 400:
            self.dots.draw(mvp, verts, (*EDGES, 1.0), 7.0)
        if values.show_probe and fp is not None:
            self.lines.draw(mvp, np.vstack([fp[1:], fp[1:2]]), (*PROBE, 1.0), 2.0, (side, side))
            self.dots.draw(mvp, fp[:1], (*PROBE, 1.0), 9.0)
        self.ctx.scissor = previous
        text_rect = sized(panel, h)
        labels.title(text_rect, "texture space", subtitle)
        box_rect = (rect[0] + pad_px, rect[1] + pad_px, side - 2 * pad_px, side - 2 * pad_px)
        labels.axes(text_rect, box_rect, (0.0, R), (0.0, R), "u", "", xticks=(0, R / 2, R), yticks=(0, R / 2, R))
        labels.text(text_rect, "v", rect[0] - panel[0] + pad_px - tick_w - 4, top + side / 2, tick_px, anchor="cr")
        if values.show_probe and fp is not None and np.all(np.abs(fp[0]) <= 2 * R + 1):
            fx = (fp[0, 0] + pad) / (R + 2 * pad) * side + rect[0] - panel[0]
            fy = top + (1 - (fp[0, 1] + pad) / (R + 2 * pad)) * side
            if 0 <= fx <= pw and top <= fy <= top + side:
                right = fx < pw - side / 3
                labels.text(text_rect, "footprint", fx + (8 if right else -8), fy, tick_px, PROBE,
                            "cl" if right else "cr")
        frame.use()
        return panel
