"""What the voronoi view shows per pixel, on the CPU: the cell colour of the site square and where
the overlays (edges, circles, dots) are drawn over it. Shared by the displayed-path check and
"explain this pixel" (no GL).

A pixel ``(x, y)`` of the view (top-left origin) in the site square ``(X, Y, s, s)`` of
:func:`.scene.view_layout` has its centre at the site point

.. math:: p = \\left(\\frac{x + \\tfrac12 - X}{s},\\; 1 - \\frac{y + \\tfrac12 - Y}{s}\\right),

which is what ``domain_point()`` of ``shaders/voronoi/nearest.glsl`` computes from
``gl_FragCoord`` and the square's window rectangle. The cell of the nearest site
(:math:`R(S; s_i) = \\{p : |p - s_i| \\le |p - s_j|\\ \\forall j\\}`) is painted in its palette colour
(8 bits per channel, as the texture stores it), darkened away from the site as ``cells.frag``
does: :math:`c\\,(1 - u_{shade}\\, \\mathrm{smoothstep}(0, 0.35, |p - s_i|))`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demos.voronoi.reference import (
    SiteState,
    build_state,
    circle_polyline,
    circumcircle,
    min_angle_at,
    site_set,
    triangle_edges,
)
from demos.voronoi.scene import C_BACKGROUND, C_DOMAIN_DARK, C_MIN_ANGLE, view_layout
from viewer.params import Values

SHADE = 0.12        # u_shade of the cells pass (demo.render)
EMPTY_CELL = np.array([0.16, 0.17, 0.21])  # cells.frag with no sites
AA_PX = 1.5         # antialiasing / rounding margin around every overlay (pixels)


@dataclass
class Overlays:
    """The overlays of the site square in view pixels (top-left origin): segments ``(k, 2, 2)``
    with their half-widths ``(k,)``, discs ``(d, 2)`` with radii ``(d,)``, rings (a transparent
    dot's outline) ``(r, 2)`` with outer radii and ring widths, and the tinted smallest-angle
    triangle ``(3, 2)`` (or ``None``) with its alpha."""

    segments: np.ndarray
    half_widths: np.ndarray
    discs: np.ndarray
    disc_radii: np.ndarray
    rings: np.ndarray
    ring_radii: np.ndarray
    ring_widths: np.ndarray
    tint: np.ndarray | None
    tint_alpha: float


def current_step(values: Values, st: SiteState) -> int:
    """Flips shown: ``flip_step`` clamped to ``0..f`` (-1 → ``f``), as the demo does."""
    f = len(st.tri.flips)
    k = int(values.flip_step)
    return f if k < 0 else min(k, f)


def to_pixels(points: np.ndarray, square: tuple[int, int, int, int]) -> np.ndarray:
    """Site coordinates ``(..., 2)`` → view pixels (top-left origin, continuous)."""
    x, y, s, _ = square
    q = np.asarray(points, dtype=np.float64)
    return np.stack([x + q[..., 0] * s, y + (1.0 - q[..., 1]) * s], axis=-1)


def domain_point(pixel: tuple[float, float], square: tuple[int, int, int, int]) -> np.ndarray:
    """The site point ``p`` of a pixel's centre (see the module docstring)."""
    x, y, s, _ = square
    return np.array([(pixel[0] + 0.5 - x) / s, 1.0 - (pixel[1] + 0.5 - y) / s])


def overlays(values: Values, st: SiteState, square: tuple[int, int, int, int]) -> Overlays:
    """Every overlay ``demo._draw_domain`` draws, with the widths and sizes it uses."""
    s = square[2]
    lw = max(0.35, s / 540.0)
    ring = max(1.0, 2.0 * lw)
    show_voronoi = values.show in ("both", "voronoi")
    show_delaunay = values.show in ("both", "delaunay")
    cells = show_voronoi and values.show_cells and len(st.kept_points) > 0
    p = st.points
    k = current_step(values, st)
    tris = st.tri.after(k)
    segs: list[tuple[np.ndarray, float]] = []
    discs: list[tuple[np.ndarray, float]] = []
    rings: list[tuple[np.ndarray, float]] = []
    tint = None
    if show_delaunay and len(tris):
        segs.append((p[triangle_edges(tris)], (2.2 if cells else 1.8) * lw))
        if values.show_min_angle:
            t, corner = min_angle_at(p, tris)
            tint = p[tris[t]]
            segs.append((np.stack([tint, np.roll(tint, -1, axis=0)], axis=1), 3.0 * lw))
            rings.append((p[tris[t, corner]][None], 26.0 * lw))
        if values.circles == "all":
            centre, radius = circumcircle(p[tris[:, 0]], p[tris[:, 1]], p[tris[:, 2]])
            ok = np.isfinite(radius) & (radius < 20)
            for c, r in zip(centre[ok], radius[ok], strict=True):
                segs.append((circle_polyline(c, r), 1.3 * lw))
    if show_voronoi:
        lines = st.bisectors if not len(st.tri.triangles) else st.dual.lines(4.0)
        segs.append((lines, (3.0 if cells else 2.6) * lw))
        if len(st.tri.triangles):
            tri = st.tri.triangles
            centre, _ = circumcircle(p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]])
            discs.append((centre.reshape(-1, 2), (9.0 if cells else 10.0) * lw))
    if show_delaunay and values.circles == "flip" and k < len(st.tri.flips):
        _, _, a, b, c, d = (int(x) for x in st.tri.flips[k])
        for t3 in ((a, b, c), (b, a, d)):
            centre, radius = circumcircle(p[t3[0]], p[t3[1]], p[t3[2]])
            segs.append((circle_polyline(centre, float(radius)), 2.6 * lw))
        segs.append((p[[[a, b]]], 4.5 * lw))
        segs.append((p[[[c, d]]], 2.5 * lw))
        rings.append((p[[c, d]], 22.0 * lw))
    discs.append((st.kept_points, 11.0 * lw))
    box = np.array([[[0, 0], [1, 0]], [[1, 0], [1, 1]], [[1, 1], [0, 1]], [[0, 1], [0, 0]]], float)
    segs.append((box, max(1.0, 2.0 * lw)))

    def cat(items: list[tuple[np.ndarray, float]], shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
        arrs = [np.asarray(a, float).reshape(-1, *shape) for a, _ in items]
        sizes = [np.full(len(a), w) for a, (_, w) in zip(arrs, items, strict=True)]
        if not arrs:
            return np.zeros((0, *shape)), np.zeros(0)
        return np.concatenate(arrs), np.concatenate(sizes)

    seg, widths = cat(segs, (2, 2))
    disc, diameters = cat(discs, (2,))
    ring_c, ring_d = cat(rings, (2,))
    return Overlays(to_pixels(seg, square), 0.5 * widths, to_pixels(disc, square), 0.5 * diameters,
                    to_pixels(ring_c, square), 0.5 * ring_d, np.full(len(ring_c), ring),
                    None if tint is None else to_pixels(tint, square), 0.3 if cells else C_MIN_ANGLE[3])


def covered(ov: Overlays, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """True where a pixel centre ``(px, py)`` (arrays, view pixels) lies within ``AA_PX`` of an
    overlay line, dot or ring: there the picture shows the overlay, not the cell."""
    px, py = np.asarray(px, float), np.asarray(py, float)
    hit = np.zeros(np.broadcast(px, py).shape, dtype=bool)
    for (a, b), hw in zip(ov.segments, ov.half_widths, strict=True):
        d = b - a
        t = np.clip(((px - a[0]) * d[0] + (py - a[1]) * d[1]) / max(float(d @ d), 1e-12), 0.0, 1.0)
        hit |= np.hypot(px - a[0] - t * d[0], py - a[1] - t * d[1]) < hw + AA_PX
    for c, r in zip(ov.discs, ov.disc_radii, strict=True):
        hit |= np.hypot(px - c[0], py - c[1]) < r + AA_PX
    for c, r, w in zip(ov.rings, ov.ring_radii, ov.ring_widths, strict=True):
        e = np.hypot(px - c[0], py - c[1])
        hit |= (e < r + AA_PX) & (e > r - w - AA_PX)
    return hit


def in_triangle(tri: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Pixel centres inside the triangle ``(3, 2)`` (either winding)."""
    e = [(px - tri[i, 0]) * (tri[(i + 1) % 3, 1] - tri[i, 1]) - (py - tri[i, 1]) * (tri[(i + 1) % 3, 0] - tri[i, 0])
         for i in range(3)]
    return ((e[0] >= 0) & (e[1] >= 0) & (e[2] >= 0)) | ((e[0] <= 0) & (e[1] <= 0) & (e[2] <= 0))


def smoothstep(e0: float, e1: float, x: np.ndarray) -> np.ndarray:
    """GLSL's ``smoothstep``: :math:`t^2 (3 - 2t)`, :math:`t = \\mathrm{clamp}((x - e_0)/(e_1 - e_0), 0, 1)`."""
    t = np.clip((np.asarray(x, float) - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def stored_colours(st: SiteState) -> np.ndarray:
    """The cell colours as the RGBA8 texture stores them, back in [0, 1]: ``(k, 3)`` float64."""
    return np.round(np.clip(st.colours, 0.0, 1.0) * 255.0) / 255.0


def nearest_two(sites: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For points ``p (..., 2)``: the nearest site index (lowest index on an exact tie, as the
    shader's strict ``<``), and the nearest and second-nearest squared distances."""
    d = ((p[..., None, :] - sites) ** 2).sum(axis=-1)
    i = np.argmin(d, axis=-1)
    d1 = np.take_along_axis(d, i[..., None], axis=-1)[..., 0]
    d2 = np.partition(d, 1, axis=-1)[..., 1] if sites.shape[0] > 1 else np.full(d1.shape, np.inf)
    return i, d1, d2


def cell_colour(st: SiteState, values: Values, i: np.ndarray, d1: np.ndarray) -> np.ndarray:
    """The cells pass's colour for nearest site ``i`` at squared distance ``d1`` ``(..., 3)``."""
    if not (values.show in ("both", "voronoi") and values.show_cells and len(st.kept_points)):
        return np.broadcast_to(np.asarray(C_DOMAIN_DARK, float), (*np.shape(i), 3)).copy()
    return stored_colours(st)[i] * (1.0 - SHADE * smoothstep(0.0, 0.35, np.sqrt(d1)))[..., None]


def tinted(ov: Overlays, colour: np.ndarray, inside: np.ndarray) -> np.ndarray:
    """The smallest-angle triangle's fill blended over ``colour`` where ``inside``:
    :math:`\\alpha\\, c_{tint} + (1 - \\alpha)\\, c` (SRC_ALPHA, ONE_MINUS_SRC_ALPHA)."""
    a = ov.tint_alpha
    mixed = a * np.asarray(C_MIN_ANGLE[:3]) + (1.0 - a) * np.round(colour * 255.0) / 255.0
    return np.where(np.asarray(inside)[..., None], mixed, colour)


def displayed_square(values: Values, size: tuple[int, int]) -> dict[str, np.ndarray]:
    """The view's expected pixels ``(h, w, 3)`` float64 and the pixels to ignore: everything
    outside the site square (title band, plots, margins), under an overlay, or within
    ``AA_PX`` of a cell border (the overlays cover those anyway)."""
    w, h = size
    st = build_state(site_set(values))
    square, _ = view_layout(size)
    image = np.broadcast_to(np.asarray(C_BACKGROUND, float), (h, w, 3)).copy()
    ignore = np.ones((h, w), dtype=bool)
    x, y, s, _ = square
    py, px = np.mgrid[y:y + s, x:x + s].astype(np.float64) + 0.5
    p = np.stack([(px - x) / s, 1.0 - (py - y) / s], axis=-1)
    if len(st.kept_points):
        i, d1, d2 = nearest_two(st.kept_points, p)
        colour = cell_colour(st, values, i, d1)
        border = (np.sqrt(d2) - np.sqrt(d1)) * s < AA_PX
    else:
        colour = np.broadcast_to(np.asarray(C_DOMAIN_DARK, float), (*px.shape, 3)).copy()
        border = np.zeros(px.shape, dtype=bool)
    ov = overlays(values, st, square)
    if ov.tint is not None:
        colour = tinted(ov, colour, in_triangle(ov.tint, px, py))
    image[y:y + s, x:x + s] = colour
    ignore[y:y + s, x:x + s] = covered(ov, px, py) | border
    return {"image": image, "ignore": ignore}
