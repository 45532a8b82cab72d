"""Words in the picture: titles, axis ticks and names, legends and colour bars drawn into the frame.

Labels go into the same framebuffer the window shows and ``cglab shot`` saves, so a screenshot
pasted into slides still says what it shows. Text is rasterised by Pillow (FreeType) from one
font file that ships in an installed package — DejaVu Sans from matplotlib (a dependency of
pyvista; it has θ, χ, λ, ⁻¹, →, ≤), else imgui-bundle's Roboto — so every machine draws the same
pixels, and cached as small textures drawn by ``shaders/common/label.*``.

Sizes follow the view: :func:`text_px` is readable on a 640×360 thumbnail and on a projector,
times ``frame.scale`` (``cglab shot --scale 2``, ``--ui-scale``). ``frame.labels`` off
(``--no-labels``) makes every call a no-op, for bare pictures.

Coordinates: ``rect`` is a sub-view in the target, GL's ``(x, y, w, h)`` with a bottom-left origin
(what ``frame.rect`` and ``frame.clear`` use); positions inside it are pixels from its *top-left*,
as a person reads a picture.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

from viewer.gl import GLResources

TEXT = (0.92, 0.93, 0.96)
DIM = (0.66, 0.69, 0.76)
BOX = (0.0, 0.0, 0.0, 0.55)
NO_BOX = (0.0, 0.0, 0.0, 0.0)
_MAX_CACHED = 256
LABEL_UNIT = 15  # the texture unit labels bind (high, so a demo's own units 0.. stay as it bound them)
Rect = tuple[int, int, int, int]


@lru_cache(maxsize=1)
def font_file() -> str | None:
    """DejaVu Sans from matplotlib's package, else Roboto from imgui-bundle's assets (``None``: Pillow's own)."""
    spec = importlib.util.find_spec("matplotlib")
    if spec is not None and spec.origin:
        path = Path(spec.origin).parent / "mpl-data" / "fonts" / "ttf" / "DejaVuSans.ttf"
        if path.is_file():
            return str(path)
    spec = importlib.util.find_spec("imgui_bundle")
    if spec is not None and spec.origin:
        path = Path(spec.origin).parent / "assets" / "fonts" / "Roboto" / "Roboto-Regular.ttf"
        if path.is_file():
            return str(path)
    return None


@lru_cache(maxsize=32)
def _font(px: int) -> Any:
    from PIL import ImageFont

    path = font_file()
    return ImageFont.truetype(path, px) if path else ImageFont.load_default(size=px)


def pil_font(px: int) -> Any:
    """The labels' font at ``px`` pixels as a Pillow font, for demos that draw text into an image
    of their own (at least 6 px)."""
    return _font(max(int(px), 6))


def text_px(view_h: int, scale: float = 1.0) -> int:
    """Body text size for a view ``view_h`` pixels tall drawn at ``scale``: 11 px on a 360-px
    thumbnail, up to 22 px, times the scale. ``view_h`` is the height in the scaled picture, so
    a 720-px view at ``--scale 2`` gets the text of a 360-px view, twice as large."""
    s = max(scale, 0.25)
    return round(float(np.clip(view_h / s / 30.0, 11.0, 22.0)) * s)


def text_image(text: str, px: int) -> np.ndarray:
    """``text`` as an ``(h, w)`` uint8 coverage image, top row first, on a line ``1.3 px`` high."""
    from PIL import Image, ImageDraw

    font = _font(max(int(px), 6))
    left, top, right, bottom = font.getbbox(text)
    pad = max(2, px // 4)
    ascent, descent = font.getmetrics()
    w, h = max(right - left, 1) + 2 * pad, max(ascent + descent, bottom - top) + 2
    img = Image.new("L", (w, h), 0)
    ImageDraw.Draw(img).text((pad - left, 1), text, font=font, fill=255)
    return np.asarray(img, dtype=np.uint8)


def nice_ticks(lo: float, hi: float, n: int = 5) -> np.ndarray:
    """Round tick values covering ``[lo, hi]``: steps of 1, 2 or 5 × 10^k, about ``n`` of them."""
    if not np.isfinite(lo) or not np.isfinite(hi) or hi <= lo:
        return np.array([lo])
    raw = (hi - lo) / max(n - 1, 1)
    mag = 10.0 ** np.floor(np.log10(raw))
    step = mag * min((s for s in (1.0, 2.0, 2.5, 5.0, 10.0) if s * mag >= raw), default=10.0)
    start = np.ceil(lo / step - 1e-9) * step
    ticks = np.arange(start, hi + step * 1e-9, step)
    return np.round(ticks, 12)


def tick_text(v: float) -> str:
    """A tick value as a person writes it: ``0.25``, ``1e-05``, ``-3``, with a real minus sign."""
    s = f"{v + 0.0:.4g}"  # + 0.0: no "−0"
    return s.replace("-", "−")


class Labels:
    """Draws text and colour bars into sub-views of the current frame (see the module docstring).

    Call :meth:`begin` once per frame with the :class:`~viewer.demo.Frame` (its scale and its
    ``labels`` switch); then ``text``, ``title``, ``legend``, ``axes`` and ``colorbar``.
    """

    def __init__(self, gl: GLResources) -> None:
        self.gl = gl
        self.program = gl.program("common/label.vert", "common/label.frag")
        quad = gl.buffer(np.array([[0, 0], [1, 0], [1, 1], [0, 0], [1, 1], [0, 1]], dtype="f4"))
        self.vao = gl.vertex_array(self.program, [(quad, "2f", "in_corner")])
        self._cache: dict[tuple[str, int, bool], tuple[moderngl.Texture, int, int]] = {}
        self._ramps: dict[bytes, moderngl.Texture] = {}
        self.scale = 1.0
        self.enabled = True

    def begin(self, frame: Any) -> Labels:
        """Take this frame's label scale and switch (``Frame.scale``, ``Frame.labels``)."""
        self.scale = float(getattr(frame, "scale", 1.0))
        self.enabled = bool(getattr(frame, "labels", True))
        return self

    def px(self, rect: Rect, k: float = 1.0) -> int:
        """The text size for ``rect`` times ``k`` (titles 1.15, ticks 0.85); a view rendered twice as
        large for ``--scale 2`` (or on a HiDPI framebuffer) gets text twice as large (:func:`text_px`)."""
        return max(round(text_px(rect[3], self.scale) * k), 7)

    # --- text ---------------------------------------------------------------------------------------
    def _texture(self, text: str, px: int, vertical: bool = False) -> tuple[moderngl.Texture, int, int]:
        key = (text, px, vertical)
        if key not in self._cache:
            if len(self._cache) >= _MAX_CACHED:
                self.gl.release(self._cache.pop(next(iter(self._cache)))[0])
            img = text_image(text, px)
            if vertical:  # reads bottom to top, as a y axis's name
                img = np.rot90(img)
            h, w = img.shape
            tex = self.gl.texture((w, h), 1, np.ascontiguousarray(img).tobytes())
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            tex.repeat_x = tex.repeat_y = False
            self._cache[key] = (tex, w, h)
        return self._cache[key]

    def size(self, text: str, px: int) -> tuple[int, int]:
        """``(w, h)`` in pixels of ``text`` at ``px`` (its box included)."""
        _, w, h = self._texture(text, px)
        return w, h

    def text(self, rect: Rect, text: str, x: float, y: float, px: int | None = None,
             color: Sequence[float] = TEXT, anchor: str = "tl", box: Sequence[float] = BOX,
             vertical: bool = False) -> tuple[int, int]:
        """Draw ``text`` at ``(x, y)`` px from ``rect``'s top-left; ``anchor`` is which point of the text
        sits there: ``t``/``c``/``b`` then ``l``/``c``/``r`` (``"tl"``, ``"cc"``, ``"br"``...);
        ``vertical`` turns it to read upwards. Returns the drawn ``(w, h)``; nothing is drawn (and
        ``(0, 0)`` returned) with labels off."""
        if not self.enabled or not text or rect[2] < 8 or rect[3] < 8:
            return 0, 0
        px = px or self.px(rect)
        tex, w, h = self._texture(text, px, vertical)
        vert, horiz = anchor[0], anchor[-1]
        left = x - (w / 2 if horiz == "c" else w if horiz == "r" else 0)
        top = y - (h / 2 if vert == "c" else h if vert == "b" else 0)
        ctx = self.gl.ctx
        ctx.viewport = rect
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        tex.use(LABEL_UNIT)
        self.program.set(u_text=LABEL_UNIT, u_mode=0, u_color=(*(float(c) for c in color[:3]), 1.0),
                         u_box=tuple(float(c) for c in box), u_viewport=(float(rect[2]), float(rect[3])),
                         u_rect=(float(round(left)), float(round(rect[3] - top - h)), float(w), float(h)))
        self.vao.render(moderngl.TRIANGLES)
        ctx.disable(moderngl.BLEND)
        return w, h

    def title(self, rect: Rect, text: str, subtitle: str = "", px: int | None = None) -> int:
        """The view's title centred along its top edge (and a dimmer subtitle under it); returns the
        height it took, so the caller can start its picture below it. ``px`` overrides the size
        (an inset titled at the size of the frame's text)."""
        if not self.enabled:
            return 0
        px = px or self.px(rect, 1.15)
        room = rect[2] - 8
        text, tpx = self.fit(text, px, room)
        _, h = self.text(rect, text, rect[2] / 2, 4, tpx, anchor="tc")
        if subtitle:
            subtitle, spx = self.fit(subtitle, max(int(px * 0.75), 7), room)
            _, h2 = self.text(rect, subtitle, rect[2] / 2, 4 + h, spx, DIM, anchor="tc")
            h += h2
        return h + 4

    def fit(self, text: str, px: int, width: float, smallest: float = 0.8) -> tuple[str, int]:
        """``text`` and a size at which it fits ``width`` pixels: the size shrunk down to ``smallest`` ×
        ``px`` (never below 7 px), then whole words dropped from the end for an ellipsis, so a title
        in a narrow sub-view neither overlaps its neighbour nor runs off the picture."""
        floor = max(round(px * smallest), 7)
        size = px
        while size > floor and self.size(text, size)[0] > width:
            size -= 1
        if self.size(text, size)[0] <= width:
            return text, size
        words = text.split(" ")
        while len(words) > 1:
            words.pop()
            short = " ".join(words).rstrip(",;:·—-") + "…"
            if self.size(short, size)[0] <= width:
                return short, size
        return words[0], size

    def legend(self, rect: Rect, entries: Sequence[tuple[str, Sequence[float]]], corner: str = "tr",
               px: int | None = None) -> None:
        """One line per series, stacked from ``corner`` (``tr``, ``tl``, ``br``, ``bl``): a swatch in the
        series' colour, then its name in the text colour (a dark series colour stays readable)."""
        if not self.enabled or not entries:
            return
        px = px or self.px(rect, 0.9)
        line = self.size("Mg", px)[1]
        for i, (label, color) in enumerate(entries):
            y = 6 + i * line if corner[0] == "t" else rect[3] - 6 - (len(entries) - i) * line
            name, swatch = f" {label}", "■"
            wn, ws = self.size(name, px)[0], self.size(swatch, px)[0]
            x = rect[2] - 6 - wn - ws if corner[1] == "r" else 6
            self.text(rect, swatch, x, y, px, color, anchor="tl")
            self.text(rect, name, x + ws, y, px, TEXT, anchor="tl")

    # --- plots ----------------------------------------------------------------------------------------
    def axes(self, rect: Rect, plot: Rect, xlim: tuple[float, float], ylim: tuple[float, float],
             xlabel: str = "", ylabel: str = "", xticks: Sequence[float] | None = None,
             yticks: Sequence[float] | None = None, px: int | None = None) -> None:
        """Tick values and axis names around ``plot`` (a sub-rect of ``rect``, both GL rects): x ticks
        under it, y ticks left of it, ``xlabel`` centred below, ``ylabel`` at the top-left. The caller
        draws the plot's lines; this draws the words."""
        if not self.enabled:
            return
        px = px or self.px(rect, 0.85)
        ox, oy = plot[0] - rect[0], rect[1] + rect[3] - (plot[1] + plot[3])  # plot's top-left in rect
        xt = nice_ticks(*xlim) if xticks is None else np.asarray(xticks, dtype=float)
        yt = nice_ticks(*ylim) if yticks is None else np.asarray(yticks, dtype=float)
        for v in xt:
            fx = (v - xlim[0]) / max(xlim[1] - xlim[0], 1e-300)
            self.text(rect, tick_text(v), ox + fx * plot[2], oy + plot[3] + 2, px, DIM, "tc", NO_BOX)
        for v in yt:
            fy = (v - ylim[0]) / max(ylim[1] - ylim[0], 1e-300)
            self.text(rect, tick_text(v), ox - 3, oy + (1 - fy) * plot[3], px, DIM, "cr", NO_BOX)
        if xlabel:
            self.text(rect, xlabel, ox + plot[2] / 2, oy + plot[3] + 2 + self.size("0", px)[1], px, anchor="tc")
        if ylabel:
            self.text(rect, ylabel, ox, oy - 2, px, anchor="bl")

    def colorbar_band(self, rect: Rect, lo: float, hi: float, where: str = "right",
                      ticks: Sequence[float] | None = None, px: int | None = None) -> int:
        """How many pixels :meth:`colorbar` takes from ``rect``'s right (or bottom) edge, before drawing it."""
        px = px or self.px(rect, 0.85)
        ts = nice_ticks(lo, hi) if ticks is None else np.asarray(ticks, dtype=float)
        line = self.size("0", px)[1]
        bar = max(int(px * 0.9), 8)
        if where == "bottom":
            return bar + 2 * line + 10
        return line + bar + max(self.size(tick_text(v), px)[0] for v in (lo, hi, *ts)) + 12

    def colorbar(self, rect: Rect, colors: np.ndarray, lo: float, hi: float, quantity: str,
                 where: str = "right", ticks: Sequence[float] | None = None, px: int | None = None) -> Rect:
        """A colour bar of ``colors`` (``(n, 3)`` float in [0, 1], low to high) along the ``right``
        (or ``bottom``) edge of ``rect``, with tick values and the quantity's name and unit. Returns
        what is left of ``rect`` for the picture (GL rect), so nothing draws under the bar."""
        if not self.enabled:
            return rect
        px = px or self.px(rect, 0.85)
        ts = nice_ticks(lo, hi) if ticks is None else np.asarray(ticks, dtype=float)
        tick_w = max(self.size(tick_text(v), px)[0] for v in (lo, hi, *ts))
        line = self.size("0", px)[1]
        bar = max(int(px * 0.9), 8)
        ctx = self.gl.ctx
        if where == "bottom":
            band = bar + 2 * self.size("0", px)[1] + 10
            bx, by, bw, bh = rect[0] + 12, rect[1] + self.size("0", px)[1] + 4, rect[2] - 24, bar
            rest = (rect[0], rect[1] + band, rect[2], max(rect[3] - band, 1))
        else:  # the quantity's name reads upwards beside the bar, the ticks on its right
            band = line + bar + tick_w + 12
            bx, by, bw, bh = rect[0] + rect[2] - bar - tick_w - 8, rect[1] + 12, bar, rect[3] - 24
            rest = (rect[0], rect[1], max(rect[2] - band, 1), rect[3])
        if bw < 4 or bh < 4:
            return rect
        ramp = self._ramp(np.asarray(colors, dtype=np.float32))
        ctx.viewport = (bx, by, bw, bh)
        ctx.disable(moderngl.DEPTH_TEST)
        ramp.use(LABEL_UNIT)
        self.program.set(u_text=LABEL_UNIT, u_mode=1 if where == "bottom" else 2, u_color=(1.0, 1.0, 1.0, 1.0),
                         u_box=NO_BOX, u_viewport=(float(bw), float(bh)), u_rect=(0.0, 0.0, float(bw), float(bh)))
        self.vao.render(moderngl.TRIANGLES)
        top_of_rect = rect[1] + rect[3]
        for v in ts:
            f = (v - lo) / max(hi - lo, 1e-300)
            if where == "bottom":
                self.text(rect, tick_text(v), bx - rect[0] + f * bw, top_of_rect - by + 2, px, DIM, "tc", NO_BOX)
            else:
                self.text(rect, tick_text(v), bx - rect[0] + bw + 3, top_of_rect - (by + f * bh), px, DIM, "cl",
                          NO_BOX)
        if where == "bottom":
            self.text(rect, quantity, rect[2] / 2, top_of_rect - by - bh - 2, px, anchor="bc")
        else:
            self.text(rect, quantity, bx - rect[0] - 3, top_of_rect - (by + bh / 2), px, anchor="cr", vertical=True)
        return rest

    def _ramp(self, colors: np.ndarray) -> moderngl.Texture:
        key = colors.tobytes()
        if key not in self._ramps:
            if len(self._ramps) > 16:
                self.gl.release(self._ramps.pop(next(iter(self._ramps))))
            rgba = np.concatenate([colors.reshape(-1, 3), np.ones((len(colors.reshape(-1, 3)), 1), np.float32)], 1)
            tex = self.gl.texture((len(rgba), 1), 4, np.ascontiguousarray(rgba).tobytes(), dtype="f4")
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = False
            self._ramps[key] = tex
        return self._ramps[key]
