"""The mipmap view's overlays and their words: the pyramid strip "mip pyramid" (bottom left, each
level framed and numbered in its colour), the inset "pixel footprint" (top right, with a legend of
its three shapes), the view's title (the filter, or GPU and CPU halves with ``compare=ripmap``),
the probe's name, and a colour bar of the level colours (``filter=levels``) or of D (``filter=D``).

Functions of the :class:`~demos.mipmap.demo.MipmapDemo` whose GL objects they use (its texture,
samplers, ``inset_prog``, ``lines`` and ``labels``).
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.mipmap.layout import footprint_layout, footprint_shapes, pyramid_layout
from demos.mipmap.reference import d_ramp, level_color
from demos.mipmap.scene import probe_footprint, rect_strip
from viewer.demo import Frame
from viewer.draw import ortho_2d

Rect = tuple[int, int, int, int]
FOOTPRINT, MIP_SQUARE, RIP_RECT = (1.0, 0.95, 0.2), (0.2, 0.9, 1.0), (1.0, 0.3, 0.9)
PANEL = (0.05, 0.05, 0.07)
FILTER_TITLES = {"nearest": "nearest texel", "bilinear": "bilinear", "trilinear": "trilinear (mipmap)",
                 "anisotropic": "anisotropic", "levels": "the mip level the hardware picks",
                 "D": "level of detail D = log₂ L"}


def sized(rect: Rect, h: int) -> Rect:
    """``rect`` with the same top-left corner and height ``h`` (Labels sizes text by a rect's height:
    the words of the strip and the inset get the whole view's size)."""
    return (rect[0], rect[1] + rect[3] - h, rect[2], h)


def title_band(demo: Any, view: Rect, title: str, subtitle: str) -> int:
    """The height ``Labels.title`` takes for ``title`` and ``subtitle`` at ``view``'s size (0 with labels off)."""
    labels = demo.labels
    if not labels.enabled:
        return 0
    return labels.size(title, labels.px(view, 1.15))[1] + labels.size(subtitle, labels.px(view, 0.85))[1] + 4


def draw_texture_window(demo: Any, rect: Rect, uv_rect: tuple[float, ...], lod: float,
                        tint: tuple[float, float, float] | None = None, sampler: str = "levels") -> None:
    demo.ctx.viewport = rect
    demo.tex.use(0)
    demo.samplers[sampler].use(0)
    demo.inset_prog.set(u_tex=0, u_rect=uv_rect, u_lod=float(lod),
                        u_tint_color=tint if tint is not None else (1.0, 1.0, 1.0),
                        u_tint=0.6 if tint is not None else 0.0)
    demo.inset_vao.render(vertices=3)
    demo.samplers[sampler].clear(0)


def draw_pyramid(demo: Any, frame: Frame, view: Rect) -> Rect:
    """Bottom-left strip: level 0, then levels 1.. stacked to its right, each framed in its colour
    and numbered where it is tall enough; titled "mip pyramid". Returns the panel (GL rect)."""
    x0, y0, w, h = view
    labels = demo.labels
    tw, th = demo.tex.width, demo.tex.height
    n = demo.levels_count
    title, subtitle = "mip pyramid", f"levels 0 ({tw}×{th}) to {n - 1} (1×1)"
    band = title_band(demo, view, title, subtitle)
    min_pw = labels.size(subtitle, labels.px(view, 0.85))[0] + 6 if labels.enabled else 0
    lay = pyramid_layout((w, h), (tw, th), n, band, min_pw)
    demo.drawn["pyramid"] = lay
    rects = lay.rects
    panel = (x0 + lay.panel[0], y0 + lay.panel[1], lay.panel[2], lay.panel[3])
    frame.clear(panel, PANEL)
    tinted = demo.values.filter in ("levels", "D")
    for k, (rx, ry, rw, rh) in enumerate(rects):
        draw_texture_window(demo, (x0 + rx, y0 + ry, rw, rh), (0.0, 0.0, 1.0, 1.0), lay.lods[k],
                            level_color(k) if tinted else None, sampler="trilinear")
    demo.ctx.viewport = view
    pix = ortho_2d(0, w, 0, h)
    for k, (rx, ry, rw, rh) in enumerate(rects):
        demo.lines.draw(pix, rect_strip(rx - 0.5, ry - 0.5, rw + 1, rh + 1), (*level_color(k), 1.0),
                        moderngl.LINE_STRIP)
    labels.title(sized(panel, h), title, subtitle)
    px = labels.px(view, 0.85)
    line = labels.size("0", px)[1] if labels.enabled else 0
    for k, (rx, ry, rw, rh) in enumerate(rects):
        if rh >= line + 2 and rw >= line:
            labels.text(view, str(k), rx + 2, h - ry - rh + 1, px, level_color(k))
    return panel


def draw_footprint(demo: Any, frame: Frame, view: Rect) -> Rect:
    """Top-right inset "pixel footprint": the texture around the probed pixel's uv (texels visible)
    with its footprint parallelogram, the mip square L×L and the ripmap rectangle 2^D_u × 2^D_v,
    and a legend of the three under it. Returns the panel (GL rect)."""
    x0, y0, w, h = view
    labels = demo.labels
    fp = probe_footprint(demo.values, (w, h))
    title = "pixel footprint"
    subtitle = f"D = {fp['D']:.2f}, L = {fp['L']:.3g} texels" if fp["hit"] else "the probe sees the sky"
    entries = [("footprint of the pixel", FOOTPRINT), ("mip filter L×L", MIP_SQUARE),
               ("ripmap 2^D_u × 2^D_v", RIP_RECT)]
    band = title_band(demo, view, title, subtitle)
    legend_h = min_pw = 0
    if labels.enabled:
        lpx = labels.px(view, 0.9)
        legend_h = len(entries) * labels.size("Mg", lpx)[1] + 10
        min_pw = max(max(labels.size(f"■ {e}", lpx)[0] for e, _ in entries) + 12,
                     labels.size(subtitle, labels.px(view, 0.85))[0] + 8)
    lay = footprint_layout((w, h), fp, (demo.tex.width, demo.tex.height), band, legend_h, min_pw)
    demo.drawn["footprint"] = lay
    pw = lay.panel[2]
    panel = (x0 + lay.panel[0], y0 + lay.panel[1], pw, lay.panel[3])
    rect = (x0 + lay.rect[0], y0 + lay.rect[1], lay.rect[2], lay.rect[3])
    frame.clear(panel, PANEL)
    labels.title(sized(panel, h), title, subtitle)
    if fp["hit"]:
        labels.legend(sized((panel[0], panel[1], pw, legend_h), h), entries, corner="tl")
    if not fp["hit"]:
        return panel
    draw_texture_window(demo, rect, lay.uv_rect, lay.lod)
    demo.ctx.viewport = rect
    r = lay.r
    m = ortho_2d(-r, r, -r, r)
    shapes = footprint_shapes(fp)

    def strip(poly: np.ndarray) -> np.ndarray:
        return np.column_stack([poly, np.zeros(len(poly))])

    demo.lines.draw(m, strip(shapes["mip"]), (*MIP_SQUARE, 1.0), moderngl.LINE_STRIP)
    demo.lines.draw(m, strip(shapes["ripmap"]), (*RIP_RECT, 1.0), moderngl.LINE_STRIP)
    demo.lines.draw(m, strip(shapes["footprint"]), (*FOOTPRINT, 1.0), moderngl.LINE_STRIP)
    demo.lines.draw(m, np.array([[0.0, 0.0, 0.0]]), (*FOOTPRINT, 1.0), moderngl.POINTS, 5.0)
    return panel


def _title_in(demo: Any, rect: Rect, h: int, title: str, subtitle: str, inset: Rect | None) -> None:
    """``title`` centred along ``rect``'s top, in the part the inset leaves free (under the inset
    when nothing is left beside it)."""
    labels = demo.labels
    if not labels.enabled:
        return
    need = max(labels.size(title, labels.px(sized(rect, h), 1.15))[0],
               labels.size(subtitle, labels.px(sized(rect, h), 0.85))[0])
    x, y, w, rh = rect
    if inset is not None and inset[0] < x + (w + need) / 2 + 8 and inset[0] + inset[2] > x:
        if inset[0] - x >= need + 12:
            rect = (x, y, inset[0] - x, rh)
        else:
            rect = (x, y, w, max(inset[1] - y, 1))
    labels.title(sized(rect, h), title, subtitle)


def draw_labels(demo: Any, frame: Frame, view: Rect, probe: tuple[float, float], strip: Rect | None,
                inset: Rect | None) -> None:
    """The view's title(s), the probe's name and the colour bar of ``levels`` or ``D``."""
    v, labels = demo.values, demo.labels
    if not labels.enabled:
        return
    x0, y0, w, h = view
    name = FILTER_TITLES[v.filter]
    if v.filter == "anisotropic":
        name = (f"anisotropic, up to {v.max_anisotropy:g} samples" if demo.has_aniso
                else "anisotropic: extension missing, trilinear")
    if v.compare == "ripmap":
        half = w // 2
        _title_in(demo, (x0, y0, half, h), h, name, "GPU, the sampler", inset)
        _title_in(demo, (x0 + half, y0, w - half, h), h, "ripmap", "CPU reference, 2^D_u × 2^D_v", inset)
    else:
        _title_in(demo, view, h, name, "textured ground, seen from the eye", inset)
    inside = inset is not None and inset[0] - x0 - 80 <= probe[0] <= inset[0] + inset[2] - x0 \
        and inset[1] - y0 - 20 <= probe[1] <= inset[1] + inset[3] - y0
    if not inside:  # under the inset: the cross is hidden, so is its name
        labels.text(view, "probe", probe[0] + 12, h - probe[1], None, FOOTPRINT, "cl")
    if v.filter not in ("levels", "D"):
        return
    n = demo.levels_count
    if v.filter == "levels":
        colors = np.repeat(np.array([level_color(k) for k in range(n)]), 16, axis=0)
        lo, hi, names = -0.5, n - 0.5, ("mip level (the colour of each level)", "mip level")
        ticks = np.arange(0, n)
    else:
        lo, hi, names = -3.0, float(n - 1), ("level of detail D = log₂ L (below 0: magnified, level 0)",
                                             "D = log₂ L")
        colors = d_ramp(np.linspace(lo, hi, 256), n - 1)
        ticks = np.arange(-3, n)
    left = (strip[0] + strip[2] + 8) if strip is not None else x0 + 8
    right = x0 + w - 8
    if right - left < 120:
        return
    rect = (left, y0 + 4, right - left, h - 8)  # the bar sits at its bottom; tall: words at the view's size
    px = labels.px(rect, 0.85)
    line = labels.size("0", px)[1]
    band = max(int(px * 0.9), 8) + 2 * line + 10  # Labels.colorbar's bottom band
    quantity = names[0] if labels.size(names[0], px)[0] <= right - left - 8 else names[1]
    room = max(int((right - left - 24) / (2.2 * line)), 2)  # ticks that fit side by side
    if len(ticks) > room:
        ticks = ticks[::int(np.ceil(len(ticks) / room))]
    frame.clear((left, y0 + 4, right - left, band), PANEL)
    demo.drawn["colorbar"] = (left - x0, 4, right - left, band)  # view-relative, for explain
    labels.colorbar(rect, colors, lo, hi, quantity, where="bottom", ticks=ticks)
