"""The 2D view, drawn with Pillow (no GL): the segment scene, the structure node by node, one ray
walked through it, and the SAH cost curve of the node being split.

Everything shown comes from :mod:`demos.acceleration.reference` (``build_2d`` and the logged walk
of the ray), so the picture is the CPU reference itself.
"""

from __future__ import annotations

import numpy as np

from demos.acceleration.overlay import BOX, DIM, TEXT, font, text_box, text_px
from demos.acceleration.reference import LABELS, Structure
from demos.acceleration.scene import ray_2d, scene_structure_2d, segments_2d

BG = (18, 20, 26)
DEPTH_COLORS = [(90, 130, 230), (110, 190, 150), (150, 120, 235), (70, 170, 190), (175, 140, 215), (110, 150, 110)]
VISITED = (80, 200, 255)
REJECTED = (255, 140, 60)
TESTED = (255, 230, 80)
HIT = (255, 80, 80)
SEGMENT = (200, 204, 214)
AXIS_NAMES = "xy"


def label_2d(kind: str) -> str:
    return LABELS["quadtree" if kind == "octree" else kind]


def structure_for(v) -> Structure:
    kind = v.structure
    res = int(v.grid_res) if kind == "grid" else int(v.hybrid_res) if kind == "hybrid" else None
    return scene_structure_2d(kind, int(v.seed), int(v.segments), res)


def shown_nodes(s: Structure, v) -> tuple[np.ndarray, int | None]:
    """Tree nodes to draw and the split being shown (``None`` when the tree is finished)."""
    tree = s.tree if s.grid is None else s.grid.tree
    if tree is None or not tree.nodes:
        return np.zeros(0, np.int64), None
    step = int(v.build_step)
    if s.grid is None and step >= 0 and tree.splits:
        k = min(step, len(tree.splits) - 1)
        n = 1 + sum(len(sp.children) for sp in tree.splits[:k])
        return np.arange(n), k
    return np.flatnonzero(tree.depth <= int(v.depth)), None


class _NoWords:
    """An ``ImageDraw`` that draws every shape but no text, for ``--no-labels`` (``cglab shot``, checks)."""

    def __init__(self, draw) -> None:
        self._draw = draw

    def __getattr__(self, name: str):
        return getattr(self._draw, name)

    def rectangle(self, xy, fill=None, outline=None, width=1) -> None:
        if fill != BOX:  # a text box's background goes with its words
            self._draw.rectangle(xy, fill=fill, outline=outline, width=width)

    def text(self, *args, **kwargs) -> None:
        return None


def draw_2d(size: tuple[int, int], v, words: bool = True) -> np.ndarray:
    """The 2D view at ``size`` ``(w, h)``: ``(h, w, 3)`` uint8; ``words`` off leaves out the titles,
    ticks and legends (``frame.labels``)."""
    from PIL import Image, ImageDraw

    w, h = size
    px = text_px(h)
    img = Image.new("RGB", (w, h), BG)
    if w < 16 or h < 16:
        return np.asarray(img)
    s = structure_for(v)
    seg = segments_2d(int(v.seed), int(v.segments))
    top = int(px * 2.2)
    side = max(8, min(h - top - 2 * px, int(w * 0.58)))
    x0, y0 = int(px * 2.2), top

    def P(p):  # unit square (y up) -> pixels
        p = np.asarray(p, dtype=np.float64)
        return np.stack([x0 + p[..., 0] * side, y0 + (1 - p[..., 1]) * side], axis=-1)

    nodes, step = shown_nodes(s, v)
    tree = s.tree if s.grid is None else s.grid.tree
    walk = None
    if v.show_ray and step is None:
        o, d = ray_2d(v.ray_origin, v.ray_angle)
        walk = s.walk(o[None], d[None], log=True)
    layer = Image.new("RGBA", (w, h), (0, 0, 0, 0))
    ld = ImageDraw.Draw(layer)
    draw = ImageDraw.Draw(img) if words else _NoWords(ImageDraw.Draw(img))
    draw.rectangle([x0, y0, x0 + side, y0 + side], outline=(70, 74, 86))
    lw = max(1, px // 9)
    tested, rejected, visited = set(), [], []
    if walk is not None:
        for kind, _, what, passed in walk.events:
            if kind == "test":
                tested.add(what)
            elif kind == "cell":
                visited.append(("cell", what))
            elif passed:
                visited.append(("node", what))
            else:
                rejected.append(what)
    if s.grid is not None:
        clo, chi = s.grid.cell_boxes()
        for kind, c in visited:
            if kind == "cell":
                a, b = P(clo[c]), P(chi[c])
                ld.rectangle([a[0], b[1], b[0], a[1]], fill=(*VISITED, 45))
        g = s.grid
        for i in range(int(g.res[0]) + 1):
            x = P([g.lo[0] + i * g.cell[0], 0])[0]
            draw.line([x, P([0, g.lo[1]])[1], x, P([0, g.hi[1]])[1]], fill=(110, 116, 132), width=lw)
        for j in range(int(g.res[1]) + 1):
            y = P([0, g.lo[1] + j * g.cell[1]])[1]
            draw.line([P([g.lo[0], 0])[0], y, P([g.hi[0], 0])[0], y], fill=(110, 116, 132), width=lw)
    if tree is not None:
        for kind, k in visited:
            if kind == "node" and tree.code[k] < 0:
                a, b = P(tree.lo[k]), P(tree.hi[k])
                ld.rectangle([a[0], b[1], b[0], a[1]], fill=(*VISITED, 60))
        for k in nodes:
            a, b = P(tree.lo[k]), P(tree.hi[k])
            col = DEPTH_COLORS[int(tree.depth[k]) % len(DEPTH_COLORS)]
            draw.rectangle([a[0], b[1], b[0], a[1]], outline=col, width=lw)
        for kind, k in visited:
            if kind == "node":
                a, b = P(tree.lo[k]), P(tree.hi[k])
                ld.rectangle([a[0], b[1], b[0], a[1]], outline=(*VISITED, 255), width=2 * lw)
        for k in rejected:
            a, b = P(tree.lo[k]), P(tree.hi[k])
            ld.rectangle([a[0], b[1], b[0], a[1]], outline=(*REJECTED, 255), width=2 * lw)
    img.paste(Image.alpha_composite(img.convert("RGBA"), layer).convert("RGB"))
    draw = ImageDraw.Draw(img) if words else _NoWords(ImageDraw.Draw(img))
    pts = P(seg)
    hit_id = int(walk.triangle[0]) if walk is not None else -1
    for i, (p, q) in enumerate(pts):
        col = HIT if i == hit_id else TESTED if i in tested else SEGMENT
        draw.line([tuple(p), tuple(q)], fill=col, width=max(2, px // 5) if col != SEGMENT else max(1, px // 7))
    if walk is not None:
        o, d = ray_2d(v.ray_origin, v.ray_angle)
        t_end = float(walk.t[0]) if hit_id >= 0 else 2.0
        a, b = P(o), P(o + min(t_end, 2.0) * d)
        draw.line([tuple(a), tuple(b)], fill=(255, 255, 255), width=max(2, px // 6))
        r = max(3, px // 3)
        draw.ellipse([a[0] - r, a[1] - r, a[0] + r, a[1] + r], fill=(255, 255, 255))
        if hit_id >= 0:
            draw.ellipse([b[0] - r, b[1] - r, b[0] + r, b[1] + r], fill=HIT)
    _axes(draw, x0, y0, side, px)
    fnt = font(px)
    title = f"2D: {label_2d(v.structure)} over {len(seg)} segments"
    draw.text((x0, px * 0.5), title, fill=TEXT, font=fnt)
    col_x = x0 + side + px * 2
    lines = _stats(s, walk, step)
    _, bh = text_box(draw, col_x, y0, lines, px)
    if tree is not None and tree.splits and s.grid is None:
        k = step if step is not None else 0
        sp = tree.splits[k]
        _plot(draw, col_x, int(y0 + bh + px * 1.5), w - col_x - px, int(y0 + side - (y0 + bh + px * 1.5)), sp, px,
              label_2d(v.structure))
        if step is not None:
            a, b = P(sp.lo), P(sp.hi)
            draw.rectangle([a[0], b[1], b[0], a[1]], outline=(255, 255, 255), width=max(2, px // 5))
            _cut(draw, P, sp, px)
    return np.asarray(img)


def _cut(draw, P, sp, px) -> None:
    """The chosen split of the story's node: a dashed white line (two for a quadtree)."""
    axes = range(2) if sp.axis >= 2 else [sp.axis]
    for a in axes:
        pos = float(sp.position[a] if sp.axis >= 2 else sp.position[0])
        p0, p1 = sp.lo.copy(), sp.hi.copy()
        p0[a] = p1[a] = pos
        a0, a1 = P(p0), P(p1)
        n = 14
        for i in range(0, n, 2):
            q0 = a0 + (a1 - a0) * i / n
            q1 = a0 + (a1 - a0) * (i + 1) / n
            draw.line([tuple(q0), tuple(q1)], fill=(255, 255, 255), width=max(2, px // 5))


def _axes(draw, x0, y0, side, px) -> None:
    fnt = font(int(px * 0.8))
    for f in (0.0, 0.5, 1.0):
        x, y = x0 + f * side, y0 + (1 - f) * side
        draw.line([x, y0 + side, x, y0 + side + px // 3], fill=DIM)
        draw.text((x - px * 0.4, y0 + side + px * 0.4), f"{f:g}", fill=DIM, font=fnt)
        draw.line([x0 - px // 3, y, x0, y], fill=DIM)
        draw.text((x0 - px * 1.9, y - px * 0.5), f"{f:g}", fill=DIM, font=fnt)
    draw.text((x0 + side + px * 0.6, y0 + side + px * 0.4), "x", fill=TEXT, font=fnt)
    draw.text((x0 - px * 1.9, y0 + px * 0.5), "y", fill=TEXT, font=fnt)


def _stats(s: Structure, walk, step) -> list[tuple[str, tuple]]:
    out = [(f"nodes/cells: {s.node_count()}   SAH cost: {s.sah_cost():.2f}", TEXT)]
    if step is not None:
        sp = s.tree.splits[step]
        where = "centre" if sp.axis >= 2 else f"{AXIS_NAMES[sp.axis]} = {sp.position[0]:.3f}"
        out += [(f"build step {step + 1} of {len(s.tree.splits)}: split node {sp.node} (depth {sp.depth})", TEXT),
                (f"{sp.count} segments -> {' + '.join(map(str, sp.children))}, cut at {where}", DIM)]
    elif walk is not None:
        hit = int(walk.triangle[0])
        nv, nt = int(walk.nodes_visited[0]), int(walk.primitive_tests[0])
        out += [(f"ray: {nv} node{'s' * (nv != 1)} visited, {nt} test{'s' * (nt != 1)}", TEXT),
                ("hit segment " + str(hit) if hit >= 0 else "no hit", HIT if hit >= 0 else DIM),
                ("cyan: node visited (box hit)", VISITED), ("orange: visited, box missed", REJECTED),
                ("yellow: segment tested", TESTED), ("red: the hit", HIT)]
    return out


def _plot(draw, x, y, w, h, sp, px, kind) -> None:
    """SAH cost over the candidate cuts of ``sp``'s node along its axis; the chosen cut and the leaf cost."""
    if w < 4 * px or h < 4 * px:
        return
    fnt = font(int(px * 0.8))
    cost = np.asarray(sp.curve_cost, dtype=np.float64)
    xs = np.asarray(sp.curve_x, dtype=np.float64)
    ok = np.isfinite(cost)
    draw.text((x, y), f"SAH cost of cutting node {sp.node} along {AXIS_NAMES[sp.curve_axis]}", fill=TEXT,
              font=font(px))
    y += int(px * 1.6)
    h -= int(px * 1.6)
    left, bottom = x + px * 2.6, y + h - px * 1.8
    right, top = x + w - px * 0.5, y + px * 0.3
    draw.line([left, top, left, bottom, right, bottom], fill=DIM)
    if not ok.any():
        draw.text((left + px, top + px), "(no valid cut)", fill=DIM, font=fnt)
        return
    lo_c, hi_c = 0.0, max(float(cost[ok].max()), sp.leaf_cost) * 1.08
    lo_x, hi_x = float(sp.lo[sp.curve_axis]), float(sp.hi[sp.curve_axis])
    span = max(hi_x - lo_x, 1e-9)

    def Q(a, c):
        return left + (a - lo_x) / span * (right - left), bottom - (c - lo_c) / (hi_c - lo_c) * (bottom - top)

    pts = [Q(a, c) for a, c in zip(xs[ok], cost[ok], strict=True)]
    if len(pts) > 1:
        draw.line(pts, fill=(120, 220, 140), width=max(1, px // 6))
    for p in pts:
        draw.ellipse([p[0] - 2, p[1] - 2, p[0] + 2, p[1] + 2], fill=(120, 220, 140))
    ly = Q(lo_x, sp.leaf_cost)[1]
    for i in range(0, 20, 2):
        draw.line([left + (right - left) * i / 20, ly, left + (right - left) * (i + 1) / 20, ly], fill=DIM)
    draw.text((right - fnt.getlength("leaf cost N"), ly - px * 1.1), "leaf cost N", fill=DIM, font=fnt)
    if sp.axis == sp.curve_axis or sp.axis < 2:
        pos = float(sp.position[0] if sp.axis < 2 else sp.position[sp.curve_axis])
        cx = Q(pos, 0)[0]
        draw.line([cx, top, cx, bottom], fill=(255, 255, 255), width=max(1, px // 6))
        draw.text((min(cx + 3, right - px * 6), top), f"{kind} cut", fill=TEXT, font=fnt)
    for f in (0.0, 0.5, 1.0):
        c = lo_c + f * (hi_c - lo_c)
        yy = Q(lo_x, c)[1]
        draw.text((x, yy - px * 0.5), f"{c:.0f}", fill=DIM, font=fnt)
        a = lo_x + f * span
        draw.text((Q(a, 0)[0] - px, bottom + px * 0.3), f"{a:.2f}", fill=DIM, font=fnt)
    draw.text((right - fnt.getlength(f"cut position {AXIS_NAMES[sp.curve_axis]}"), bottom + px * 0.3 + px),
              f"cut position {AXIS_NAMES[sp.curve_axis]}", fill=TEXT, font=fnt)
    draw.text((left + px * 0.3, top), "cost", fill=TEXT, font=fnt)
