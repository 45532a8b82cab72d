"""The markdown of a demo's notes: parsed once, drawn in the window and written as HTML.

The notes use a small part of markdown — paragraphs, ``#`` headings, ``-`` and ``1.`` lists,
``**bold**`` and ``*italic*`` — plus ``$inline$`` and ``$$display$$`` LaTeX. :func:`parse` and
:func:`tokens` are shared by the window (:mod:`viewer.ui.notes_view`, formulas as typeset
images) and the gallery (:func:`to_html`, formulas as MathML, which browsers render natively).
"""

from __future__ import annotations

import html
import re
import textwrap
from dataclasses import dataclass
from functools import lru_cache

from viewer.typeset import TypesetError, split_display, to_mathml

_TOKEN = re.compile(r"\$\$(.+?)\$\$|(?<![\\$])\$([^$\n]+?)\$|\*\*|\*|[^\s$*]+|\s+", re.S)


@dataclass
class Block:
    kind: str  # paragraph | heading | item | display
    text: str
    level: int = 0  # heading level, or list item's number (0 for "-")


def parse(markdown: str) -> list[Block]:
    """The notes' markdown as blocks (display formulas split at top-level ``\\qquad``)."""
    blocks: list[Block] = []
    text = textwrap.dedent(markdown).strip("\n")
    for chunk in re.split(r"(\$\$.+?\$\$)", text, flags=re.S):
        if chunk.startswith("$$"):
            for part in split_display(" ".join(chunk[2:-2].split())):
                blocks.append(Block("display", part))
            continue
        para: list[str] = []

        def flush(para: list[str] = para) -> None:
            if para:
                blocks.append(Block("paragraph", " ".join(para)))
                para.clear()

        for line in chunk.splitlines():
            s = line.strip()
            m_item = re.match(r"^(?:[-*]|(\d+)\.)\s+(.*)$", s)
            if not s:
                flush()
            elif s.startswith("#"):
                flush()
                level = len(s) - len(s.lstrip("#"))
                blocks.append(Block("heading", s[level:].strip(), level))
            elif m_item and not s.startswith("**"):
                flush()
                blocks.append(Block("item", m_item.group(2), int(m_item.group(1) or 0)))
            elif blocks and blocks[-1].kind == "item" and not para and line.startswith((" ", "\t")):
                blocks[-1].text += " " + s  # a list item continued on the next line
            else:
                para.append(s)
        flush()
    return blocks


@lru_cache(maxsize=1024)
def tokens(text: str) -> tuple[tuple[str, str], ...]:
    """``(kind, value)`` for one paragraph: ``word``, ``space``, ``math``, ``bold``, ``italic``
    (cached: the window lays the notes out every frame)."""
    out = []
    for m in _TOKEN.finditer(text):
        tok = m.group(0)
        if m.group(2) is not None:
            out.append(("math", m.group(2)))
        elif m.group(1) is not None:
            out.append(("math", m.group(1)))
        elif tok == "**":
            out.append(("bold", tok))
        elif tok == "*":
            out.append(("italic", tok))
        elif tok.isspace():
            out.append(("space", " "))
        else:
            out.append(("word", tok))
    return tuple(out)


def _inline_html(text: str) -> str:
    out, bold, italic = [], False, False
    for kind, value in tokens(text):
        if kind == "bold":
            out.append("</b>" if bold else "<b>")
            bold = not bold
        elif kind == "italic":
            out.append("</i>" if italic else "<i>")
            italic = not italic
        elif kind == "math":
            try:
                out.append(to_mathml(value))
            except TypesetError as exc:
                out.append(f"<code title='{html.escape(str(exc))}'>{html.escape(value)}</code>")
        else:
            out.append(html.escape(value))
    out += ["</i>"] * italic + ["</b>"] * bold
    return "".join(out)


def to_html(markdown: str) -> str:
    """The notes as an HTML fragment with every formula as MathML."""
    parts: list[str] = []
    in_list = ""
    for block in parse(markdown):
        tag = "ol" if block.kind == "item" and block.level else "ul" if block.kind == "item" else ""
        if in_list and tag != in_list:
            parts.append(f"</{in_list}>")
            in_list = ""
        if tag and not in_list:
            parts.append(f"<{tag}>")
            in_list = tag
        if block.kind == "display":
            try:
                parts.append(f"<p class='display'>{to_mathml(block.text, display=True)}</p>")
            except TypesetError as exc:
                parts.append(f"<pre title='{html.escape(str(exc))}'>{html.escape(block.text)}</pre>")
        elif block.kind == "heading":
            level = min(block.level + 2, 6)
            parts.append(f"<h{level}>{_inline_html(block.text)}</h{level}>")
        elif block.kind == "item":
            parts.append(f"<li>{_inline_html(block.text)}</li>")
        else:
            parts.append(f"<p>{_inline_html(block.text)}</p>")
    if in_list:
        parts.append(f"</{in_list}>")
    return "\n".join(parts)
