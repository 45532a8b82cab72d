"""Drawing a demo's notes: the markdown the notes use, with formulas as typeset images in the flow.

Why not imgui_md for the whole text: it shrinks an inline image that reaches the right edge to
the width left on the line (a formula at a line's end became unreadably small), and it cannot
set an image on the text's baseline. This small renderer covers what the notes use — paragraphs,
``#`` headings, ``-`` and ``1.`` lists, ``**bold**`` and ``*italic*``, ``$inline$`` and
``$$display$$`` formulas — and wraps words and formulas itself: a formula that does not fit on
the line moves to the next one whole, and a display formula wider than the panel is scaled down
at most to :data:`MIN_DISPLAY_SCALE` and otherwise scrolls sideways.
"""

from __future__ import annotations

from typing import Any

from imgui_bundle import imgui

from viewer.notes import Block, parse, tokens

MIN_DISPLAY_SCALE = 0.8


class NotesView:
    """Draws parsed notes with formula images from :class:`viewer.ui.formulas.FormulaImages`."""

    def __init__(self) -> None:
        self._parsed: tuple[str, list[Block]] | None = None

    def draw(self, markdown: str, formulas: Any, color: str) -> None:
        if self._parsed is None or self._parsed[0] != markdown:
            self._parsed = (markdown, parse(markdown))
        scale = imgui.get_io().display_framebuffer_scale.x or 1.0
        px = imgui.get_font_size() * scale
        for i, block in enumerate(self._parsed[1]):
            if block.kind == "display":
                self._display(formulas, block.text, px, color, scale)
            elif block.kind == "heading":
                self._flow(formulas, block.text, px, color, scale, bold=True)
            elif block.kind == "item":
                start = imgui.get_cursor_pos_x()
                imgui.text(f"{block.level}." if block.level else "-")
                imgui.same_line(0.0, imgui.calc_text_size("  ").x)
                indent = imgui.get_cursor_pos_x() - start  # continuation lines line up with the text
                imgui.indent(indent)
                imgui.same_line(start + indent, 0.0)
                self._flow(formulas, block.text, px, color, scale)
                imgui.unindent(indent)
            else:
                self._flow(formulas, block.text, px, color, scale)
            if i + 1 < len(self._parsed[1]):
                imgui.dummy((0.0, imgui.get_text_line_height() * 0.35))

    def _display(self, formulas: Any, tex: str, px: float, color: str, scale: float) -> None:
        got = formulas.image(tex, px, color, True)
        if got is None:
            imgui.text_disabled("…" if tex not in formulas.errors else f"{tex}  ({formulas.errors[tex]})")
            return
        tex_id, (w, h) = got
        w, h = w / scale, h / scale
        avail = imgui.get_content_region_avail().x
        k = min(1.0, max(avail / max(w, 1.0), MIN_DISPLAY_SCALE))
        if w * k > avail:  # still too wide: let it scroll sideways rather than shrink to nothing
            imgui.begin_child(f"##wide{hash(tex)}", (avail, h * k + imgui.get_style().scrollbar_size + 4),
                              0, imgui.WindowFlags_.horizontal_scrollbar)
            imgui.image(imgui.ImTextureRef(tex_id), (w * k, h * k))
            imgui.end_child()
        else:
            imgui.image(imgui.ImTextureRef(tex_id), (w * k, h * k))

    def _flow(self, formulas: Any, text: str, px: float, color: str, scale: float, bold: bool = False) -> None:
        from imgui_bundle import imgui_md

        right = imgui.get_cursor_screen_pos().x + imgui.get_content_region_avail().x
        left = imgui.get_cursor_screen_pos().x
        style = {"bold": bold, "italic": False}
        first = True
        pending_space = False
        space_w = imgui.calc_text_size(" ").x
        fonts: dict[tuple[bool, bool], Any] = {}  # imgui_md's font per (italic, bold), looked up once per call
        for kind, value in tokens(text):
            if kind in ("bold", "italic"):
                style[kind] = not style[kind]
                continue
            if kind == "space":
                pending_space = True
                continue
            if kind == "math":
                got = formulas.image(value, px, color, False)
                if got is None:
                    label = value if value in formulas.errors else "…"
                    w, draw = imgui.calc_text_size(label).x, ("text", label)
                else:
                    tex_id, (iw, ih) = got
                    w, draw = iw / scale, ("image", (tex_id, iw / scale, ih / scale))
            else:  # a word: measured and drawn in its font, pushed once
                spec = (style["italic"], style["bold"])
                font = fonts.get(spec)
                if font is None:
                    font = fonts[spec] = imgui_md.get_font(imgui_md.MarkdownFontSpec(*spec, 0))
                imgui.push_font(font.font, font.size)
                self._place(imgui.calc_text_size(value).x, first, pending_space, space_w, left, right)
                imgui.text_unformatted(value)
                imgui.pop_font()
                first, pending_space = False, False
                continue
            self._place(w, first, pending_space, space_w, left, right)
            first, pending_space = False, False
            if draw[0] == "image":
                tex_id, iw, ih = draw[1]
                imgui.image(imgui.ImTextureRef(tex_id), (iw, ih))
            else:
                imgui.text_disabled(draw[1])

    @staticmethod
    def _place(w: float, first: bool, pending_space: bool, space_w: float, left: float, right: float) -> None:
        """Continue the line after the previous item when the next one (``w`` wide) still fits."""
        if not first:
            x = imgui.get_item_rect_max().x + (space_w if pending_space else 0.0)
            if x + w <= right or x <= left:
                imgui.same_line(0.0, space_w if pending_space else 0.0)
