"""The words in the meshes demo's picture, drawn by :class:`viewer.labels.Labels` into the frame.

The title, the live numbers and the legend of the mesh view, the labels of the lecture mesh's
vertices, the colour bar of the collapse costs, and in the ``lecture`` mode the two printed
tables with the derived vertex→face lists beside them (wrong entries red, missing ones blue).
:func:`table_hits` gives the tables' clickable rows without drawing anything, so the mouse hooks
work with labels off too.

Coordinates: rects are ``(x, y, w, h)`` in view pixels from the view's top-left (as the mouse's),
except ``frame`` rects, which are GL's bottom-left ``(x, y, w, h)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from demos.meshes import reference as ref
from viewer.labels import BOX, NO_BOX, Labels

TEXT = (0.91, 0.92, 0.94)
DIM = (0.63, 0.65, 0.71)
RED = (1.0, 0.41, 0.41)
BLUE = (0.47, 0.67, 1.0)
GREEN = (0.43, 0.84, 0.51)
VERTEX_LABEL = (1.0, 0.94, 0.67)
HILITE = (0.27, 0.24, 0.12)
SMALL = 240  # views less tall than this (at scale 1) show only their title
Rect = tuple[float, float, float, float]
Run = tuple[str, Sequence[float]]
READABLE = 8  # px: smaller table text cannot be read on a projector (nor on a laptop)
_ROWS = 1 + 1 + 10 + 1.4 + 1 + 8 + 1.6  # table lines: heading, column heads, 10 vertices, gap, heading, 8, key


def table_metrics(table: Rect) -> tuple[float, int]:
    """``(row step, text px)`` of the tables in ``table``."""
    _, _, w, h = table
    step = h / _ROWS
    return step, int(max(6, min(step / 1.35, w / 36)))


def table_hits(table: Rect) -> list[tuple[tuple[float, float, float, float], dict[str, int]]]:
    """The clickable rows ``[((x0, y0, x1, y1), updates), ...]`` of the tables in ``table``."""
    x0, y0, w, _ = table
    step, px = table_metrics(table)
    pad = max(3, px // 2)
    hits = []
    y = y0 + pad * 0.5 + 2 * step
    for k in range(len(ref.LECTURE_VERTICES)):
        hits.append(((x0, y, x0 + w, y + step), {"vertex": k, "face": -1}))
        y += step
    y += step * 1.4
    half = w / 2
    for j in range(len(ref.LECTURE_FACES)):
        cx, cy = x0 + (j // 8) * half, y + (j % 8) * step
        hits.append(((cx, cy, cx + half, cy + step), {"face": j, "vertex": -1}))
    return hits


def _fmt(value: Any) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.3g}"
    return "-" if value is None else str(value)


class Overlay:
    """Draws the words of one frame (:meth:`draw`); ``frame`` rects are GL's, positions top-left."""

    def __init__(self, labels: Labels) -> None:
        self.labels = labels

    def _runs(self, rect, x: float, y: float, runs: Sequence[Run], px: int, box=NO_BOX) -> tuple[float, int]:
        """Coloured pieces of text one after another from ``(x, y)``; returns the end x and line height."""
        h = 0
        for text, color in runs:
            w, h = self.labels.text(rect, text, x, y, px, color, "tl", box)
            x += w
        return x, h

    def _width(self, runs: Sequence[Run], px: int) -> float:
        return float(sum(self.labels.size(t, px)[0] for t, _ in runs))

    def _pack(self, items: Sequence[Sequence[Run]], px: int, width: float) -> list[list[Run]]:
        """Items (each a list of runs) packed into lines no wider than ``width`` pixels."""
        lines: list[list[Run]] = [[]]
        used = 0.0
        for runs in items:
            w = self._width(runs, px)
            if lines[-1] and used + w > width:
                lines.append([])
                used = 0.0
            lines[-1] += list(runs)
            used += w
        return [ln for ln in lines if ln]

    def number_lines(self, frame: Any, view: Any, width: float) -> list[list[Run]]:
        """The live numbers and the legend packed into lines of a mesh view ``width`` pixels wide
        (none with labels off or in a thumbnail)."""
        lab, rect = self.labels, frame.rect
        if not lab.enabled or rect[3] < SMALL * lab.scale:
            return []
        px = self.px(rect)
        pad = max(2, px // 3)
        items = [[(f"{k} =", DIM), (_fmt(v) + "  ", TEXT)] for k, v in view.info.items()]
        lines = self._pack(items, px, width - 2 * pad)
        return lines + self._pack([[(f"■ {name}  ", color)] for name, color in view.legend], px, width - 2 * pad)

    def px(self, rect: Any, k: float = 1.0) -> int:
        """Text size for the view ``rect``: by its height, but no larger than a 16:9 view as wide
        would have (a tall, narrow window keeps a thumbnail's text)."""
        return self.labels.px((0, 0, rect[2], min(rect[3], int(rect[2] * 0.5625))), k)

    def strip(self, frame: Any, lines: list[list[Run]]) -> int:
        """The height in pixels the ``lines`` take at the bottom of the mesh view."""
        if not lines:
            return 0
        px = self.px(frame.rect)
        return self.labels.size("Mg", px)[1] * len(lines) + max(2, px // 3)

    def draw(self, frame: Any, view: Any, values: Any, vertex_labels: list[tuple[str, float, float]],
             table: Rect | None, mesh: Rect, numbers: list[list[Run]]) -> None:
        """Every word of the frame: vertex labels, the title, the ``numbers`` lines (live numbers
        and legend, under the ``mesh`` view) and the tables."""
        lab = self.labels
        rect = frame.rect
        if table is not None:
            self._tables(frame, table, int(values.vertex), int(values.face))
        if not lab.enabled:
            return
        px = self.px(rect)
        if rect[3] >= SMALL * lab.scale:
            for text, x, y in vertex_labels:
                lab.text(rect, text, x + 5, y - 2, int(px * 0.9), VERTEX_LABEL, "bl")
        tpx = int(px * 1.25)
        while tpx > 7 and lab.size(view.title, tpx)[0] > mesh[2]:  # shrink to fit a narrow view
            tpx -= 1
        lab.text(rect, view.title, 0, 0, tpx, TEXT)
        line_h = lab.size("Mg", px)[1]
        y = mesh[1] + mesh[3]
        for ln in numbers:
            self._runs(rect, 0, y, ln, px, BOX)
            y += line_h

    def colorbar(self, frame: Any, mesh_gl: tuple[int, int, int, int], view: Any) -> tuple[int, int, int, int]:
        """The collapse-cost colour bar along the right of the mesh view; returns the rest (GL rect)."""
        if view.colorbar is None or frame.rect[3] < SMALL * self.labels.scale:
            return mesh_gl
        colors, lo, hi, quantity = view.colorbar
        return self.labels.colorbar(mesh_gl, colors, lo, hi, quantity)

    def _tables(self, frame: Any, table: Rect, vertex: int, face: int) -> None:
        """Both printed tables in ``table`` (view pixels, top-left origin)."""
        lab = self.labels
        fx, fy, _, fh = frame.rect
        x0, y0, w, h = table

        def fill(x: float, y: float, rw: float, rh: float, color) -> None:
            frame.clear((int(fx + x), int(fy + fh - y - rh), max(int(rw), 1), max(int(rh), 1)), color)

        fill(x0, y0, w, h, ref.PANEL)
        step, px = table_metrics(table)
        pad = max(3, px // 2)
        hits = table_hits(table)
        for (a, b, c, d), updates in hits:
            if updates["vertex"] == vertex >= 0 or updates["face"] == face >= 0:
                fill(a + 1, b - 1, c - a - 2, d - b - 1, HILITE)
        if not lab.enabled:
            return
        rect = frame.rect
        if px < READABLE:  # a tiny view (panels open on a small screen): say how to read them instead
            hint = lab.px((0, 0, w, int(w * 0.5625)), 0.9)
            lines = ["The tables are too small here:", "Tab hides the panels", "(or enlarge the window)"]
            hint = min(lab.fit(line, hint, w - 8, 0.6)[1] for line in lines)
            for i, line in enumerate(lines):
                line, _ = lab.fit(line, hint, w - 8, 1.0)  # at the smallest size, drop words rather than clip
                lab.text(rect, line, x0 + w / 2, y0 + h / 2 + (i - 1) * hint * 1.4, hint, TEXT, "cc", NO_BOX)
            return
        bold = int(px * 1.1)
        y = y0 + pad * 0.5
        lab.text(rect, "Vertex list: printed faces  |  derived from the face list", x0 + pad, y, bold, TEXT,
                 box=NO_BOX)
        y += step
        col = [x0 + pad]
        for sample in ("v0 ", ".5,.5,0 ", "f00 f00 f00 f00 f00 "):
            col.append(col[-1] + lab.size(sample, px)[0])
        for cx, head in zip(col, ("", "x,y,z", "printed", "derived"), strict=True):
            lab.text(rect, head, cx, y, px, DIM, box=NO_BOX)
        rows = ref.lecture_table()
        for row, ((_, ry, _, _), _) in zip(rows, hits, strict=False):
            k = row.vertex
            xyz = ",".join(f"{c:g}".replace("0.5", ".5") for c in ref.LECTURE_VERTICES[k])
            lab.text(rect, f"v{k}", col[0], ry, px, TEXT, box=NO_BOX)
            lab.text(rect, xyz, col[1], ry, px, DIM, box=NO_BOX)
            self._runs(rect, col[2], ry, [(f"f{j}", RED if j in row.extra else TEXT) for j in row.printed], px)
            self._runs(rect, col[3], ry, [(f"f{j}", BLUE if j in row.missing else (GREEN if row.agrees else TEXT))
                                          for j in row.derived], px)
        face_hits = hits[len(rows):]
        y = face_hits[0][0][1] - step
        lab.text(rect, "Face list (the one source of truth)", x0 + pad, y, bold, TEXT, box=NO_BOX)
        contains = set(ref.vertex_faces(ref.LECTURE_FACES)[vertex]) if vertex >= 0 else set()
        for j, (tri, ((cx, cy, _, _), _)) in enumerate(zip(ref.LECTURE_FACES.tolist(), face_hits, strict=True)):
            end, _ = self._runs(rect, cx + pad, cy, [(f"f{j}", GREEN if j in contains else TEXT)], px)
            self._runs(rect, max(end, cx + pad + lab.size("f00 ", px)[0]), cy,
                       [(" ".join(f"v{t}" for t in tri), DIM)], px)
        y = face_hits[7][0][3] + step * 0.3
        key = [("red", RED), (": printed, but the face lacks the vertex", DIM), ("   blue", BLUE),
               (": missing from the print", DIM)]
        kpx = px
        while kpx > 7 and self._width(key, kpx) > w - 2 * pad:
            kpx -= 1
        self._runs(rect, x0 + pad, y, key, kpx)

