"""The ``voronoi`` demo: Delaunay triangulation by edge flips, and its dual, the Voronoi diagram.

Layout of the view: the site square ``[0, 1]²`` (``y`` up) on the left; on the right, when there
is room, two plots: the minimum angle against the number of flips done, and the sorted angle
vector of the current triangulation against the initial one.

The CPU builds the triangulation (:mod:`.delaunay`) and the dual edges (:mod:`.voronoi`); the GPU
colours every pixel by its nearest site (``shaders/voronoi/nearest.glsl``), which is what the
checks compare with :func:`.voronoi.voronoi_labels`.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.voronoi.checks import CHECKS
from demos.voronoi.notes import NOTES, STORIES
from demos.voronoi.plots import Plots
from demos.voronoi.reference import (
    LAYOUTS,
    MAX_SITES,
    USES_N,
    USES_SEED,
    SiteState,
    build_state,
    circle_polyline,
    circumcircle,
    cocircular_edges,
    in_circle,
    min_angle_at,
    site_set,
    triangle_edges,
    voronoi_vertices,
)
from demos.voronoi.scene import (
    C_BACKGROUND,
    C_CIRCLE,
    C_CIRCLE_DARK,
    C_DELAUNAY,
    C_DELAUNAY_DARK,
    C_DOMAIN_DARK,
    C_FLIP_CIRCLE,
    C_ILLEGAL,
    C_MIN_ANGLE,
    C_NEW_EDGE,
    C_VORONOI,
    C_VORONOI_DARK,
    PICK_PX,
    square_column,
    view_layout,
)
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Updates
from viewer.draw import Dots, Lines, ThickLines, ortho_2d
from viewer.gl import clip
from viewer.labels import Labels
from viewer.params import Bool, Choice, Int, Points, Schema, Values, points_array

_DELAUNAY_SHOWN = {"show": ("both", "delaunay")}  # where the triangulation's overlays are drawn


class VoronoiDemo(Demo):
    id = "voronoi"
    title = "Delaunay triangulation by flips, and its dual Voronoi diagram"
    section = "2. Geometric representation & modeling"  # the lecture's "Mesh generation - Delaunay triangulation"
    topics = ("Delaunay triangulation", "empty circumcircle", "in-circle test", "edge flipping",
              "minimum angle", "Voronoi diagram", "half-space partition", "duality")
    notes = NOTES
    checks = CHECKS

    schema = Schema((
        Choice("layout", "random", "Site set: custom = the 'sites' list; the others are generated "
               "from n and seed (cocircular, collinear and duplicates are the hard cases)",
               choices=LAYOUTS, group="sites"),
        Int("n", 24, "Number of sites for the generated layouts (grid: a ceil(sqrt n)² lattice)",
            lo=1, hi=400, group="sites", when={"layout": USES_N}),
        Int("seed", 188, "Seed of the generated layouts (each layout draws from its own generator)",
            lo=0, hi=99999, group="sites", when={"layout": USES_SEED}),
        Points("sites", [[0.08, 0.20], [0.44, 0.08], [0.84, 0.28], [0.71, 0.53], [0.35, 0.54],
                         [0.13, 0.73], [0.53, 0.89], [0.92, 0.75], [0.59, 0.36], [0.24, 0.92]],
               "Sites (x, y) in the unit square [0, 1]², y up; used when layout = custom. "
               "Mouse: left adds/drags, right deletes", dim=2, lo=0.0, hi=1.0, max_count=MAX_SITES,
               group="sites", when={"layout": "custom"}),
        Int("flip_step", -1, "Show the triangulation after this many flips (0 = the initial sweep "
            "triangulation, -1 = all flips done: Delaunay)", lo=-1, hi=100000, group="flips"),
        Choice("show", "both", "Draw the Delaunay triangulation, the Voronoi diagram, or both",
               choices=("both", "delaunay", "voronoi"), group="view"),
        Choice("circles", "flip", "Circumcircles: of the next flip only, of every triangle, or none",
               choices=("flip", "all", "none"), group="view", when=_DELAUNAY_SHOWN),
        Bool("show_cells", True, "Colour the Voronoi cells (GPU nearest site per pixel)", group="view",
             when={"show": ("both", "voronoi")}),
        Bool("show_min_angle", True, "Highlight the triangle with the smallest angle", group="view",
             when=_DELAUNAY_SHOWN),
        Bool("show_plots", True, "Plot the minimum angle against flips and the sorted angles", group="view"),
    ))

    stories = STORIES

    @classmethod
    def validate(cls, values: Values) -> None:
        """Every combination of values is drawable: degenerate site sets are handled, not refused
        (duplicates are left out, collinear sites give no triangles, ``flip_step`` beyond the
        last flip shows the end), so there is no cross-parameter rule to enforce."""

    # --- derived state -------------------------------------------------------------------------
    def state(self) -> SiteState:
        """The triangulation etc. of the current sites, cached on the values that define them."""
        v = self.values
        key = (v.layout, v.n, v.seed, np.asarray(v.sites).tobytes() if v.layout == "custom" else b"")
        if getattr(self, "_state_key", None) != key:
            self._state = build_state(site_set(v))
            self._state_key = key
            self._uploaded = None
        return self._state

    def current_step(self) -> int:
        """Flips done in the shown triangulation: ``flip_step`` clamped to ``0..f`` (-1 → ``f``)."""
        f = len(self.state().tri.flips)
        k = self.values.flip_step
        return f if k < 0 else min(k, f)

    def current_triangles(self) -> np.ndarray:
        st, k = self.state(), self.current_step()
        if getattr(self, "_tris_of", None) is not st or self._tris_k != k:  # identity, not id(): ids are reused
            self._tris = st.tri.after(k)
            self._tris_of, self._tris_k = st, k
        return self._tris

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.cells_prog = gl.program("voronoi/fullscreen.vert", "voronoi/cells.frag")
        self.labels_prog = gl.program("voronoi/fullscreen.vert", "voronoi/labels.frag")
        self.fullscreen_cells = gl.vertex_array(self.cells_prog, [])
        self.fullscreen_labels = gl.vertex_array(self.labels_prog, [])
        self.site_tex = gl.texture((MAX_SITES, 1), 2, dtype="f4")
        self.colour_tex = gl.texture((MAX_SITES, 1), 4)
        for tex in (self.site_tex, self.colour_tex):
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.wide = ThickLines(gl)
        self.dots = Dots(gl)
        self.ring = 2.0  # outline width of the dots in pixels
        self.fill = Lines(gl, capacity=64)
        self.labels = Labels(gl)
        self.plots = Plots(self.ctx, self.wide, self.dots, self.labels)
        self._drag: int | None = None
        self._uploaded = None

    def _upload_sites(self) -> int:
        """Write the distinct sites and their colours to the textures; returns their count."""
        st = self.state()
        if self._uploaded is not st:
            n = min(len(st.kept_points), MAX_SITES)
            sites = np.zeros((MAX_SITES, 2), dtype=np.float32)
            sites[:n] = st.kept_points[:n]
            self.site_tex.write(sites.tobytes())
            cols = np.zeros((MAX_SITES, 4), dtype=np.uint8)
            cols[:n, :3] = np.round(np.clip(st.colours[:n], 0, 1) * 255).astype(np.uint8)
            cols[:, 3] = 255
            self.colour_tex.write(cols.tobytes())
            self._uploaded = st
        return min(len(st.kept_points), MAX_SITES)

    def _nearest_uniforms(self, program, view: tuple[int, int, int, int]) -> None:
        """The sites (texture unit 0), the cell colours (unit 1; only the cells program reads them)."""
        count = self._upload_sites()
        self.site_tex.use(location=0)
        self.colour_tex.use(location=1)
        program.set_shared(u_sites=0, u_colors=1, u_count=count, u_view=tuple(float(x) for x in view))

    def _dot(self, mvp: np.ndarray, points: np.ndarray, fill, size: float,
             outline: tuple[float, float, float, float]) -> None:
        """Round markers with an outline ring ``self.ring`` pixels wide."""
        self.dots.draw(mvp, points, fill, size, outline, ring_px=self.ring, ring_fraction=0.0)

    def render(self, frame: Frame) -> None:
        ctx = self.ctx
        st = self.state()
        v = self.values
        vx, vy, vw, vh = frame.viewport or (0, 0, *frame.size)
        square, panel = view_layout((vw, vh))

        def gl_rect(r: tuple[int, int, int, int]) -> tuple[int, int, int, int]:
            return (vx + r[0], vy + vh - r[1] - r[3], r[2], r[3])

        frame.use()
        outer = clip(ctx, (vx, vy, vw, vh))
        frame.target.clear(*C_BACKGROUND, 1.0, depth=1.0, viewport=(vx, vy, vw, vh))
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        dom = gl_rect(square)
        ctx.viewport = dom
        clip(ctx, dom)
        show_voronoi = v.show in ("both", "voronoi")
        show_delaunay = v.show in ("both", "delaunay")
        cells = show_voronoi and v.show_cells and len(st.kept_points) > 0
        if cells:
            self._nearest_uniforms(self.cells_prog, dom)
            self.cells_prog.set(u_shade=0.12)
            self.fullscreen_cells.render(moderngl.TRIANGLES, vertices=3)
        else:
            frame.target.clear(*C_DOMAIN_DARK, 1.0, viewport=dom)
        ctx.enable(moderngl.BLEND | moderngl.PROGRAM_POINT_SIZE)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self._draw_domain(st, dom, cells, show_delaunay, show_voronoi)
        ctx.scissor = outer
        self.labels.begin(frame).title(gl_rect(square_column(square)), *self._title())
        if panel is not None and v.show_plots:
            self.plots.draw(st, gl_rect(panel), self.current_step(), self.current_triangles())
        ctx.viewport = (vx, vy, vw, vh)
        ctx.disable(moderngl.BLEND)

    def _title(self) -> tuple[str, str]:
        """The site square's title (what it shows) and subtitle (the flip state)."""
        v, st = self.values, self.state()
        names = {"both": "Delaunay triangulation & Voronoi diagram",
                 "delaunay": "Delaunay triangulation", "voronoi": "Voronoi diagram"}
        f, k = len(st.tri.flips), self.current_step()
        title = names[v.show]
        if v.show != "voronoi" and k < f:
            title = "triangulation before Delaunay" if v.show == "delaunay" else "triangulation (not yet Delaunay)"
            return title, f"after {k} of {f} flips; red: the next illegal edge, green: its flip"
        if v.show == "voronoi" or not len(st.tri.triangles):
            return title, f"{len(st.kept_points)} sites"
        return title, f"{len(st.kept_points)} sites, all {f} flips done"

    def _draw_domain(self, st: SiteState, dom: tuple[int, int, int, int], cells: bool,
                     show_delaunay: bool, show_voronoi: bool) -> None:
        v = self.values
        mvp = ortho_2d(0.0, 1.0, 0.0, 1.0)
        size = dom[2:]
        scale = max(0.35, dom[2] / 540.0)  # line widths and dot sizes follow the square's size
        p = st.points
        tris = self.current_triangles()
        k = self.current_step()
        nxt = st.tri.flips[k] if k < len(st.tri.flips) else None
        lw = scale
        self.ring = max(1.0, 2.0 * lw)
        if show_delaunay and v.show_min_angle and len(tris):
            t, corner = min_angle_at(p, tris)
            tri3 = np.hstack([p[tris[t]], np.zeros((3, 1))])
            fill = C_MIN_ANGLE if not cells else (*C_MIN_ANGLE[:3], 0.3)
            self.fill.draw(mvp, tri3, fill, moderngl.TRIANGLES)
            min_tri = p[tris[t]]
            min_vertex = p[tris[t, corner]]
        if show_delaunay and len(tris):
            e = triangle_edges(tris)
            self.wide.segments(mvp, p[e], C_DELAUNAY if cells else C_DELAUNAY_DARK,
                               2.2 * lw if cells else 1.8 * lw, size)
        if v.circles == "all" and len(tris) and show_delaunay:
            centre, radius = circumcircle(p[tris[:, 0]], p[tris[:, 1]], p[tris[:, 2]])
            ok = np.isfinite(radius) & (radius < 20)
            circ = [circle_polyline(c, r) for c, r in zip(centre[ok], radius[ok], strict=True)]
            if circ:
                self.wide.segments(mvp, np.concatenate(circ), C_CIRCLE if cells else C_CIRCLE_DARK, 1.3 * lw, size)
        if show_voronoi:
            segs = st.bisectors if not len(st.tri.triangles) else st.dual.lines(4.0)
            verts = voronoi_vertices(p, st.tri.triangles)
            if cells:
                self.wide.segments(mvp, segs, C_VORONOI, 3.0 * lw, size)
                self._dot(mvp, verts, (1.0, 1.0, 1.0, 1.0), 9.0 * lw, C_VORONOI)
            else:
                self.wide.segments(mvp, segs, C_VORONOI_DARK, 2.6 * lw, size)
                self._dot(mvp, verts, C_VORONOI_DARK, 10.0 * lw, (1.0, 1.0, 1.0, 1.0))
        if show_delaunay and v.show_min_angle and len(tris):
            outline = np.stack([min_tri, np.roll(min_tri, -1, axis=0)], axis=1)
            self.wide.segments(mvp, outline, (1.0, 0.85, 0.0, 1.0), 3.0 * lw, size)
            self._dot(mvp, min_vertex[None], (0.0, 0.0, 0.0, 0.0), 26.0 * lw, (1.0, 0.85, 0.0, 1.0))
        if nxt is not None and v.circles == "flip" and show_delaunay:
            _, _, a, b, c, d = (int(x) for x in nxt)
            for tri3 in ((a, b, c), (b, a, d)):
                centre, radius = circumcircle(p[tri3[0]], p[tri3[1]], p[tri3[2]])
                self.wide.segments(mvp, circle_polyline(centre, float(radius)), C_FLIP_CIRCLE, 2.6 * lw, size)
            self.wide.segments(mvp, p[[[a, b]]], C_ILLEGAL, 4.5 * lw, size)
            self.wide.segments(mvp, p[[[c, d]]], C_NEW_EDGE, 2.5 * lw, size)
            self._dot(mvp, p[[c, d]], (0.0, 0.0, 0.0, 0.0), 22.0 * lw, C_FLIP_CIRCLE)
        sites = st.kept_points
        self._dot(mvp, sites, (0.08, 0.08, 0.10, 1.0), 11.0 * lw, (1.0, 1.0, 1.0, 1.0))
        frame_box = np.array([[[0, 0], [1, 0]], [[1, 0], [1, 1]], [[1, 1], [0, 1]], [[0, 1], [0, 0]]],
                             dtype=np.float64)
        self.wide.segments(mvp, frame_box, (0.5, 0.52, 0.58, 1.0), max(1.0, 2.0 * lw), size)
        self.ring = 2.0

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The nearest site, the runner-up, their bisector and the cell colour under ``pixel``."""
        from demos.voronoi.explain import explain_pixel

        return explain_pixel(self.values, pixel, size)

    # --- numbers for the UI ----------------------------------------------------------------------
    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """Site counts, messages, the flip state and the minimum angles (degrees)."""
        st = self.state()
        k = self.current_step()
        f = len(st.tri.flips)
        out: dict[str, Any] = {
            "sites": len(st.points), "distinct sites": len(st.kept_points),
            "triangles": len(st.tri.triangles), "flips": f, "flip_step shown": k,
            "messages": list(st.tri.messages),
        }
        if len(st.tri.triangles):
            out["min angle initial (deg)"] = float(st.min_angles[0])
            out["min angle now (deg)"] = float(st.min_angles[k])
            out["min angle Delaunay (deg)"] = float(st.min_angles[-1])
            out["co-circular edges (in_circle = 0, not flipped)"] = cocircular_edges(st.points, st.tri.triangles)
            out["voronoi vertices"] = len(st.tri.triangles)
            out["voronoi edges (finite + rays)"] = (len(st.dual.segments), len(st.dual.ray_origins))
        if k < f:
            _, _, a, b, c, d = (int(x) for x in st.tri.flips[k])
            p = st.points
            out["next flip"] = {"edge": (a, b), "becomes": (c, d),
                                "in_circle(a, b, c, d)": float(in_circle(p[a], p[b], p[c], p[d]))}
        return out

    # --- mouse: left adds / drags, right deletes --------------------------------------------------
    def _to_site(self, x: float, y: float, size: tuple[int, int]) -> tuple[np.ndarray, float, bool]:
        """View pixels (top-left origin) → site coordinates, pixels per unit, inside the square."""
        (sx, sy, s, _), _ = view_layout(size)
        pos = np.array([(x - sx) / s, 1.0 - (y - sy) / s])
        return pos, float(s), bool(np.all((pos >= 0) & (pos <= 1)))

    def _site_updates(self, pts: np.ndarray) -> Updates:
        """The updates that make ``pts`` the sites (clamped to the square), switching to ``custom``."""
        out: Updates = {"sites": np.clip(pts, 0.0, 1.0).reshape(-1, 2)}
        if self.values.layout != "custom":
            out["layout"] = "custom"
        return out

    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        pos, s, inside = self._to_site(x, y, size)
        if not inside:
            return None
        pts = points_array(site_set(self.values)).reshape(-1, 2)
        hit = None
        if len(pts):
            d = np.linalg.norm(pts - pos, axis=1) * s
            if d.min() <= PICK_PX:
                hit = int(np.argmin(d))
        if button == 1:  # right: delete
            return self._site_updates(np.delete(pts, hit, axis=0)) if hit is not None else {}
        if button != 0:
            return None
        updates: Updates = {}
        if hit is None:
            if len(pts) >= MAX_SITES:
                return {}
            pts = np.vstack([pts, pos])
            hit = len(pts) - 1
            updates = self._site_updates(pts)
        elif self.values.layout != "custom":  # grabbing a generated site: keep the set as custom sites
            updates = self._site_updates(pts)
        self._drag = hit
        return updates

    def mouse_drag(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        if self._drag is None:
            return None
        pos, _, _ = self._to_site(x, y, size)
        pts = points_array(self.values.sites).reshape(-1, 2)
        if self._drag >= len(pts):
            self._drag = None
            return None
        pts[self._drag] = np.clip(pos, 0.0, 1.0)
        return self._site_updates(pts)

    def mouse_release(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        was = self._drag is not None
        self._drag = None
        return {} if was else None

    # --- checks: the GPU side ----------------------------------------------------------------------
    def gpu_labels(self, run: CheckRun) -> np.ndarray:
        """The nearest-site index per pixel from the fragment shader (an R32I target, top row
        first): ``(h, w)`` int64 over the whole target = the unit square."""
        w, h = run.size
        with self.gl.offscreen((w, h), components=1, dtype="i4", depth=False) as target:
            self._nearest_uniforms(self.labels_prog, target.rect)
            self.fullscreen_labels.render(moderngl.TRIANGLES, vertices=3)  # covers every pixel
            labels = target.read()[..., 0]
        return labels.astype(np.int64)


DEMO = VoronoiDemo
