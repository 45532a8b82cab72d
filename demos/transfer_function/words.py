"""The words in the transfer-function demo's picture, through :class:`viewer.labels.Labels`.

The volume view's title names the compositing order and the classification (and, under it, the
volume, the reconstruction filter and the step); the editor names its axes — value (in the
volume's own units) and opacity α — and, on the frog, the tissue of every label at its value
(:data:`~demos.transfer_function.volumes.FROG_TISSUES`; label ``l`` sits at ``l / 15``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.transfer_function.editor import EditorLayout
from demos.transfer_function.volumes import FROG_TISSUES, Volume
from viewer.labels import DIM, Labels, nice_ticks

COMPOSITING = {"front_to_back": "front-to-back compositing", "back_to_front": "back-to-front compositing"}
CLASSIFICATION = {"pre": "pre-interpolative classification", "post": "post-interpolative classification"}
TISSUE = (0.95, 0.9, 0.75)


def volume_title(labels: Labels, rect: tuple[int, int, int, int], values: Any, volume: Volume | None) -> None:
    """The ray-cast view's title: compositing and classification; the settings under it."""
    if not labels.enabled:
        return
    parts = [volume.name if volume is not None else values.volume, f"{values.reconstruction} reconstruction",
             f"Δs = {values.step:g}", f"opacity correction {'on' if values.opacity_correction else 'off'}"]
    if values.compositing == "front_to_back":
        parts.append(f"early termination at α ≥ {values.termination:g}")
        if values.skipping or values.show == "skipped_cells":
            parts.append(f"skipping {values.macro_cell}³")
    band = min(rect[3], max(int(rect[2] * 0.5625), 1))  # a tall, narrow view keeps a thumbnail's text
    labels.title((rect[0], rect[1] + rect[3] - band, rect[2], band),
                 f"ray casting: {COMPOSITING[values.compositing]}, {CLASSIFICATION[values.classification]}",
                 ", ".join(parts))


def _gl(rect: tuple[int, int, int, int], r: tuple[float, float, float, float]) -> tuple[int, int, int, int]:
    """A layout rect (view pixels from the top-left) as a GL rect inside the view ``rect``."""
    x, y, w, h = r
    return (round(rect[0] + x), round(rect[1] + rect[3] - y - h), round(w), round(h))


def editor_words(labels: Labels, rect: tuple[int, int, int, int], lay: EditorLayout, volume: Volume | None) -> None:
    """The editor's axes (value below the colour strip, opacity α left of the plot), its name, and
    the frog's tissue names standing at their values."""
    if not labels.enabled:
        return
    lo, hi = volume.value_range if volume is not None else (0.0, 1.0)
    if not hi > lo:
        lo, hi = 0.0, 1.0
    frog = volume is not None and volume.labels and hi == max(FROG_TISSUES)
    plot, strip = _gl(rect, lay.plot), _gl(rect, lay.strip)
    under = (plot[0], strip[1], plot[2], plot[1] + plot[3] - strip[1])  # the plot and the strip: the x axis
    xticks = np.arange(0, 16, 5 if lay.plot[2] < 330 * labels.scale else 1) if frog else nice_ticks(lo, hi, 5)
    labels.axes(rect, under, (lo, hi), (0.0, 1.0), "label (tissue)" if frog else "value", "", xticks=xticks,
                yticks=())
    labels.axes(rect, plot, (lo, hi), (0.0, 1.0), "", "opacity α", xticks=(), yticks=(0.0, 0.5, 1.0))
    px = labels.px(rect, 0.85)
    right = lay.panel[0] + lay.panel[2] - 6  # the name's right edge; "opacity α" ends left of it
    title, tpx = labels.fit("transfer function", px, right - (lay.plot[0] + labels.size("opacity α", px)[0] + 8), 0.7)
    labels.text(rect, title, right, lay.panel[1] + 4, tpx, DIM, "tr")
    if frog:
        tpx = int(np.clip(lay.plot[2] / 16 * 0.62, 7, labels.px(rect, 0.8)))
        names = {0: "air", **FROG_TISSUES}
        longest = max(names.values(), key=len)
        while tpx > 7 and labels.size(longest, tpx)[0] > lay.plot[3] - 2:  # names stand inside the plot
            tpx -= 1
        for label, name in names.items():
            x = float(lay.value_to_x(label / hi))
            labels.text(rect, name, x + 2 if label < hi else x - 2, lay.plot[1] + lay.plot[3] - 1, tpx, TISSUE,
                        "bl" if label < hi else "br", vertical=True)
