"""The words in the picture: titles, axis labels, tick values and legends of the brdf views.

The views build a list of :class:`Text` items while they draw (positions in pixels of the view from
its top-left, as a person reads a picture); :class:`Overlay` draws them with the framework's
:class:`viewer.labels.Labels` into the frame, so they follow ``frame.scale`` (``cglab shot --scale 2``,
``--ui-scale``) and vanish with ``frame.labels`` off (``--no-labels``), as every demo's words do.
"""

from __future__ import annotations

from dataclasses import dataclass

from viewer.gl import GLResources
from viewer.labels import BOX, NO_BOX, Labels
from viewer.labels import text_px as _labels_px

WHITE = (235, 237, 242, 255)
DIM = (165, 170, 182, 255)
_HORIZONTAL = {"l": "l", "m": "c", "r": "r"}
_VERTICAL = {"a": "t", "t": "t", "m": "c", "s": "b", "b": "b", "d": "b"}


@dataclass(frozen=True)
class Text:
    """``text`` at pixel ``(x, y)`` of the view (origin top-left); ``anchor`` as Pillow's, horizontal then
    vertical ("la": left, ascender; "mm": centred; "rm": right-middle; "ms": centre-baseline); ``box``:
    a dark backing; ``color`` RGBA 0–255; ``width``: the most pixels it may take (0: any), the text
    shrinks to fit (down to 7 px) or is left out, so a thumbnail's titles never spill into the next view."""

    text: str
    x: float
    y: float
    px: int
    color: tuple[int, int, int, int] = WHITE
    anchor: str = "la"
    box: bool = False
    width: float = 0.0


def fit(items: list[Text], width: float) -> list[Text]:
    """``items`` limited to ``width`` pixels each (a sub-view's titles: its width less the margins)."""
    return [Text(t.text, t.x, t.y, t.px, t.color, t.anchor, t.box, max(float(width), 1.0)) for t in items]


def text_px(h: int, scale: float = 1.0) -> int:
    """Body text height for a view ``h`` pixels tall drawn at ``scale`` (:func:`viewer.labels.text_px`)."""
    return _labels_px(h, scale)


def labels_anchor(anchor: str) -> str:
    """Pillow's two-letter anchor (horizontal, vertical) as :meth:`Labels.text`'s (vertical, horizontal)."""
    return _VERTICAL.get(anchor[1:2], "t") + _HORIZONTAL.get(anchor[0:1], "l")


class Overlay:
    """Draws :class:`Text` items into the frame through :class:`~viewer.labels.Labels`."""

    def __init__(self, gl: GLResources) -> None:
        self.labels = Labels(gl)

    def draw(self, rect: tuple[int, int, int, int], items: list[Text] | tuple[Text, ...]) -> None:
        """Draw ``items`` over the view ``rect`` (x, y, w, h; GL's bottom-left origin); call
        ``self.labels.begin(frame)`` first (the demo does, once per frame)."""
        for t in items:
            px = max(int(t.px), 7)
            while t.width and px > 7 and self.labels.size(t.text, px)[0] > t.width:
                px = max(int(px * 0.85), 7)
            if t.width and self.labels.size(t.text, px)[0] > t.width:
                continue
            self.labels.text(rect, t.text, t.x, t.y, px, tuple(c / 255 for c in t.color[:3]),
                             labels_anchor(t.anchor), BOX if t.box else NO_BOX)
