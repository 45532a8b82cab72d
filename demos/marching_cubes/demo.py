"""The marching cubes demo: marching squares on a slice (2D) and marching cubes on the GPU (3D).

Views, by their titles: "marching squares" (the slice), "marching cubes" (the GPU's mesh) and
"case table" (one of the 256 cube cases); ``split`` shows the first two side by side in a wide
view and one above the other in a tall one.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.marching_cubes import annotate
from demos.marching_cubes.checks import CHECKS
from demos.marching_cubes.notes import NOTES, STORIES
from demos.marching_cubes.reference import (
    CAMERA,
    FIELDS,
    box_segments,
    case_triangles,
    centres,
    grid_points,
    marching_squares,
    sample_slice,
    square_cases,
)
from demos.marching_cubes.shading import line_px
from demos.marching_cubes.tables import CUBE_CORNERS, CUBE_TABLE, CUBE_TRIANGLE_COUNT, SQUARE_TABLE
from viewer.demo import Demo, Frame
from viewer.draw import Dots, Lines, ThickLines, ortho_2d
from viewer.gl import VertexArray, capture
from viewer.labels import Labels
from viewer.params import Bool, Choice, Float, Int, ParamError, Schema, Values, Vec

BG = annotate.BG
PANEL_BG = annotate.PANEL_BG
FIELD_VIEWS = ("split", "squares", "cubes")  # the views that extract the field's iso surface
METABALLS = {"field": "metaballs", "view": FIELD_VIEWS}  # where the metaball parameters matter
EXACT_RES = annotate.EXACT_RES


class MarchingCubesDemo(Demo):
    id = "marching_cubes"
    title = "Implicit surfaces: marching squares and marching cubes"
    section = "2. Geometric representation & modeling"
    topics = ("implicit representation", "isosurface", "marching squares", "marching cubes",
              "linear interpolation", "metaballs")
    uses_camera = True
    camera_defaults = CAMERA
    checks = CHECKS
    notes = NOTES
    stories = STORIES

    schema = Schema((
        Choice("field", "metaballs", "The implicit function f whose iso surface is extracted",
               choices=FIELDS, group="field", when={"view": FIELD_VIEWS}),
        Int("resolution", 16, "Grid cells per axis over [-1, 1] (samples: resolution + 1)", lo=2, hi=64,
            group="field", when={"view": FIELD_VIEWS}),
        Float("iso", 0.0, "Iso value: the surface is where f = iso (inside: f < iso)", lo=-0.4, hi=0.4,
              step=0.005, group="field", when={"view": FIELD_VIEWS}),
        Int("blobs", 3, "Number of metaballs", lo=2, hi=4, group="metaballs", when=METABALLS),
        Vec("c1", (-0.45, 0.0, 0.0), "Centre of metaball 1", dim=3, lo=-1, hi=1, group="metaballs", when=METABALLS),
        Vec("c2", (0.45, 0.1, 0.0), "Centre of metaball 2", dim=3, lo=-1, hi=1, group="metaballs", when=METABALLS),
        Vec("c3", (0.0, -0.5, 0.2), "Centre of metaball 3", dim=3, lo=-1, hi=1, group="metaballs",
            when=METABALLS | {"blobs": (3, 4)}),
        Vec("c4", (0.1, 0.5, -0.3), "Centre of metaball 4", dim=3, lo=-1, hi=1, group="metaballs",
            when=METABALLS | {"blobs": 4}),
        Float("slice", 0.0, "z of the slice the 2D marching squares panel shows", lo=-1, hi=1, step=0.01,
              group="view", when={"view": FIELD_VIEWS}),
        Choice("view", "split", "split: 2D slice + 3D mesh; squares / cubes: one panel; case: one cube case",
               choices=("split", "squares", "cubes", "case"), group="view"),
        Bool("wireframe", False, "Draw the triangle edges over the 3D mesh", group="view",
             when={"view": ("split", "cubes")}),
        Bool("show_cases", True, "Colour each 2D cell by its case (0..15)", group="view",
             when={"view": ("split", "squares")}),
        Bool("show_exact", True, "Draw the exact contour of the analytic field in the 2D panel", group="view",
             when={"view": ("split", "squares")}),
        Int("case", 1, "The cube case (0..255) the case view shows: bit i set = corner i inside", lo=0, hi=255,
            group="view", when={"view": "case"}),
    ))

    @classmethod
    def validate(cls, values: Values) -> None:
        """Metaballs on top of each other are fine; every range is already enforced. The iso value
        must be crossed by nothing degenerate: at most it gives an empty surface, which is valid."""
        if values.resolution < 2:
            raise ParamError("resolution must be at least 2 cells per axis")

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.field_prog = gl.program("marching_cubes/field.vert", varyings=["out_value"])
        self.cubes_prog = gl.program("marching_cubes/cells.vert", "marching_cubes/cubes.geom",
                                     varyings=["out_position"])
        self.squares_prog = gl.program("marching_cubes/cells.vert", "marching_cubes/squares.geom",
                                       varyings=["out_position"])
        self.mesh_prog = gl.program("marching_cubes/mesh.vert", "marching_cubes/mesh.geom", "marching_cubes/mesh.frag")
        self.field_vao = gl.vertex_array(self.field_prog, [])
        self.cubes_vao = gl.vertex_array(self.cubes_prog, [])
        self.squares_vao = gl.vertex_array(self.squares_prog, [])
        table = CUBE_TABLE.reshape(256, -1).astype("i4")
        self.table_tex = gl.texture((table.shape[1], 256), 1, table.tobytes(), dtype="i4")
        self.table_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.squares_prog.write_array("u_square_table", SQUARE_TABLE.reshape(-1), dtype="i4")
        self.lines = Lines(gl)
        self.thick = ThickLines(gl)
        self.dots = Dots(gl)
        self.labels = Labels(gl)
        self._mesh_key: tuple | None = None
        self._mesh_vbo: moderngl.Buffer | None = None
        self._mesh_vao = None
        self._mesh_vertices = 0
        self._case_vbo = gl.buffer(reserve=5 * 3 * 12, dynamic=True)
        self._case_vao = gl.vertex_array(self.mesh_prog, [(self._case_vbo, "3f", "in_position")])

    def _field_uniforms(self, prog) -> None:
        v = self.values
        c = np.zeros((4, 3))
        c[: v.blobs] = centres(v)
        prog.set(u_field=FIELDS.index(v.field), u_blobs=v.blobs)
        prog.write_array("u_centres", c.reshape(-1))

    # --- GPU passes (the mesh drawn and what the checks read back) -------------------------------
    def gpu_field(self) -> np.ndarray:
        """Sample f at the ``(n+1)^3`` grid points in a vertex shader: ``((n+1)^3,)`` float64, x fastest."""
        n = self.values.resolution
        self._field_uniforms(self.field_prog)
        self.field_prog.set(u_resolution=n)
        return capture(self.field_vao, (n + 1) ** 3, 1).reshape(-1)

    def _primitives(self, vao: VertexArray, vertices: int, components: int) -> int:
        """How many primitives ``vao``'s geometry shader emits for ``vertices`` points.

        The geometry shaders emit a variable count, which :func:`viewer.gl.capture` needs up front:
        a first pass counts them (GL_PRIMITIVES_GENERATED counts what is generated, also when
        nothing fits the 0-row capture buffer), the second pass captures exactly that many.
        """
        query = self.ctx.query(primitives=True)
        with query:
            capture(vao, vertices, components, rows=0)
        return int(query.primitives)

    def gpu_triangles(self) -> np.ndarray:
        """Marching cubes on the GPU: field → 3D texture → geometry shader per cell → transform
        feedback. Returns the triangles ``(t, 3, 3)`` float64 (the mesh the 3D panel draws)."""
        v = self.values
        n = v.resolution
        tex = self.gl.texture3d((n + 1, n + 1, n + 1), 1, self.gpu_field().astype("f4").tobytes(), dtype="f4")
        try:
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            tex.use(0)
            self.table_tex.use(1)
            self._field_uniforms(self.cubes_prog)
            self.cubes_prog.set(u_values=0, u_table=1, u_iso=v.iso, u_cells=n, u_dims=3)
            tris = self._primitives(self.cubes_vao, n ** 3, 3)
            return capture(self.cubes_vao, n ** 3, 3, rows=3 * tris).reshape(-1, 3, 3)
        finally:
            self.gl.release(tex)

    def gpu_segments(self) -> np.ndarray:
        """Marching squares on the GPU on the slice: ``(s, 2, 2)`` float64 segments."""
        v = self.values
        n = v.resolution
        self._field_uniforms(self.squares_prog)
        self.squares_prog.set(u_iso=v.iso, u_slice=v.slice, u_cells=n, u_dims=2)
        count = self._primitives(self.squares_vao, n * n, 2)
        return capture(self.squares_vao, n * n, 2, rows=2 * count).reshape(-1, 2, 2)

    def _mesh(self) -> None:
        v = self.values
        key = (v.field, v.resolution, v.iso, v.blobs, v.c1, v.c2, v.c3, v.c4)
        if key == self._mesh_key:
            return
        if self._mesh_vbo is not None:
            self.gl.release(self._mesh_vao)
            self.gl.release(self._mesh_vbo)
            self._mesh_vbo = self._mesh_vao = None
        tris = self.gpu_triangles()
        self._mesh_vertices = 3 * len(tris)
        if len(tris):
            self._mesh_vbo = self.gl.buffer(tris.astype("f4"))
            self._mesh_vao = self.gl.vertex_array(self.mesh_prog, [(self._mesh_vbo, "3f", "in_position")])
        self._mesh_key = key

    # --- drawing -------------------------------------------------------------------------------
    def render(self, frame: Frame) -> None:
        x0, y0, w, h = frame.rect
        frame.clear((x0, y0, w, h), BG)
        self.labels.begin(frame)
        self.thick.scale = self.dots.scale = max(h / 540, 0.25)
        self._shown = {"size": (w, h), "origin": (x0, y0)}  # where each panel drew (for explain)
        draw = {"squares": self._draw_squares, "cubes": self._draw_cubes, "case": self._draw_case}
        for kind, (px, py, pw, ph) in annotate.panels(self.values.view, (w, h)):
            draw[kind](frame, (x0 + px, y0 + py, pw, ph))
        self.ctx.disable(moderngl.DEPTH_TEST)
        frame.use()

    def _record(self, frame: Frame, kind: str, rect: tuple[int, int, int, int]) -> None:
        x0, y0 = frame.rect[:2]
        self._shown[kind] = (rect[0] - x0, rect[1] - y0, rect[2], rect[3])

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The cell, its corner values and case (slice), or the triangle, N, L and Lambert (3D)."""
        from demos.marching_cubes.explain import explain_pixel

        shown = getattr(self, "_shown", {})
        return explain_pixel(self.values, pixel, size, camera, shown if shown.get("size") == tuple(size) else None,
                             max(size[1] / 540, 0.25))

    def _draw_squares(self, frame: Frame, rect: tuple[int, int, int, int]) -> None:
        ctx = self.ctx
        frame.clear(rect, PANEL_BG)
        v = self.values
        n = v.resolution
        top = annotate.title(self.labels, rect, "marching squares",
                             f"the slice z = {v.slice:.2f}: {n}×{n} cells, iso {v.iso:g}")
        sq, _ = annotate.squares_plot(self.labels, annotate.below_title(rect, top), v.show_exact)
        self._record(frame, "squares", sq)
        side = sq[2]
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        ctx.viewport = sq
        vp = (side, side)
        mvp = ortho_2d(*annotate.PLOT_RANGE, *annotate.PLOT_RANGE)
        g = grid_points(n)
        cent = centres(v)
        f2 = sample_slice(v.field, n, v.slice, cent)
        cases = square_cases(f2, v.iso) if v.show_cases else None
        if cases is not None:
            ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
            x_lo, x_hi, y_lo, y_hi = g[ii], g[ii + 1], g[jj], g[jj + 1]
            quads = np.stack([np.stack(p, -1) for p in ((x_lo, y_lo), (x_hi, y_lo), (x_hi, y_hi),
                                                        (x_lo, y_lo), (x_hi, y_hi), (x_lo, y_hi))], axis=2)
            cols = np.repeat(annotate.CASE_COLORS[cases.reshape(-1)], 6, axis=0)
            self.lines.draw(mvp, quads.reshape(-1, 2), cols, mode=moderngl.TRIANGLES)
        ticks = np.array([[[t, -1.0], [t, 1.0]] for t in g] + [[[-1.0, t], [1.0, t]] for t in g])
        self.thick.segments(mvp, ticks, (0.42, 0.45, 0.55, 1.0), 1.0, vp)
        if v.show_exact:
            fine = sample_slice(v.field, EXACT_RES, v.slice, cent)
            exact = marching_squares(fine, v.iso, 2.0 / EXACT_RES, (-1.0, -1.0))
            self.thick.segments(mvp, exact, (0.3, 0.9, 1.0, 0.9), 1.5, vp)
        seg = marching_squares(f2, v.iso, 2.0 / n, (-1.0, -1.0))
        self.thick.segments(mvp, seg, (1.0, 0.55, 0.15, 1.0), 4.0, vp)
        dot_px = float(np.clip(side / (n + 1) * 0.35 / self.dots.scale, 2.0, 14.0))
        if n <= 32:
            xx, yy = np.meshgrid(g, g, indexing="ij")
            inside = (f2 < v.iso).reshape(-1)
            cols = np.where(inside[:, None], [0.25, 0.45, 1.0, 1.0], [0.92, 0.92, 0.95, 1.0])
            self.dots.draw(mvp, np.stack([xx.reshape(-1), yy.reshape(-1)], -1), cols, dot_px)
        if len(seg):
            self.dots.draw(mvp, seg.reshape(-1, 2), (1.0, 0.9, 0.2, 1.0), max(dot_px * 0.8, 3.0))
        ctx.disable(moderngl.BLEND)
        annotate.squares_words(self.labels, annotate.below_title(rect, top), sq, v.show_exact, cases, g)

    def _camera_mvp(self, frame: Frame, w: int, h: int) -> np.ndarray:
        return frame.camera.projection(w / max(h, 1)) @ frame.camera.view()

    def _draw_cubes(self, frame: Frame, rect: tuple[int, int, int, int]) -> None:
        ctx = self.ctx
        frame.clear(rect, BG)
        self._mesh()
        v = self.values
        top = annotate.title(self.labels, rect, "marching cubes", f"{v.resolution}³ cells, "
                             f"{self._mesh_vertices // 3} triangles from the GPU, iso {v.iso:g}")
        rect = annotate.below_title(rect, top)
        self._record(frame, "cubes", rect)
        _x, _y, w, h = rect
        mvp = self._camera_mvp(frame, w, h)
        ctx.viewport = rect
        ctx.enable(moderngl.DEPTH_TEST)
        if self._mesh_vao is not None:
            self.mesh_prog.set(u_mvp=mvp, u_wireframe=int(self.values.wireframe),
                               u_line_px=line_px(h))
            self._mesh_vao.render(moderngl.TRIANGLES, vertices=self._mesh_vertices)
        self.thick.segments(mvp, box_segments(), (0.55, 0.6, 0.7, 1.0), 2.0, (w, h))
        s = self.values.slice
        plane = np.array([[-1, -1, s], [1, -1, s], [1, 1, s], [-1, 1, s], [-1, -1, s]], dtype=np.float64)
        self.thick.draw(mvp, plane, (0.3, 0.9, 1.0, 1.0), 1.5, (w, h))
        ctx.disable(moderngl.DEPTH_TEST)
        if self.values.view == "split":
            self.labels.legend(annotate.bottom_band(rect), [(f"the slice z = {s:.2f}", annotate.SLICE)], corner="bl")

    def _draw_case(self, frame: Frame, rect: tuple[int, int, int, int]) -> None:
        ctx = self.ctx
        frame.clear(rect, BG)
        case = self.values.case
        inside = np.array([(case >> i) & 1 for i in range(8)], dtype=bool)
        corners = ", ".join(str(i) for i in np.flatnonzero(inside)) or "none"
        count = int(CUBE_TRIANGLE_COUNT[case])
        top = annotate.title(self.labels, rect, "case table", f"case {case} = {case:08b}₂: corners inside "
                             f"{corners}; {count} triangle{'s' * (count != 1)}")
        rect = annotate.below_title(rect, top)
        self._record(frame, "case", rect)
        _x, _y, w, h = rect
        mvp = self._camera_mvp(frame, w, h)
        ctx.viewport = rect
        ctx.enable(moderngl.DEPTH_TEST)
        tris = case_triangles(self.values.case)
        if len(tris):
            self._case_vbo.write(tris.astype("f4").tobytes())
            self.mesh_prog.set(u_mvp=mvp, u_wireframe=1, u_line_px=line_px(h, case_view=True))
            self._case_vao.render(moderngl.TRIANGLES, vertices=3 * len(tris))
        self.thick.segments(mvp, box_segments(), (0.7, 0.74, 0.82, 1.0), 2.5, (w, h))
        cols = np.where(inside[:, None], [0.25, 0.45, 1.0, 1.0], [0.92, 0.92, 0.95, 1.0])
        self.dots.draw(mvp, -1.0 + 2.0 * CUBE_CORNERS, cols, 22.0)
        ctx.disable(moderngl.DEPTH_TEST)
        annotate.corner_words(self.labels, rect, mvp, -1.0 + 2.0 * CUBE_CORNERS, inside, 22.0 * self.dots.scale)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        v = self.values
        return {"cells": v.resolution ** 3, "triangles (GPU)": self._mesh_vertices // 3,
                "case": f"{v.case} = {v.case:08b}b, {int(CUBE_TRIANGLE_COUNT[v.case])} triangles"}


DEMO = MarchingCubesDemo
