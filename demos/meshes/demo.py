"""The meshes demo: the lecture's face-vertex tables, Loop and Catmull–Clark levels, QEM collapses.

One 3D view (the session's orbit camera) of the current mesh, shaded one colour per face by
``shaders/meshes/surface.*``, with the cage, wireframe and edges drawn over it, and the words
(title, live numbers, legend, colour bar, the lecture's tables) drawn by :mod:`demos.meshes.overlay`
through :class:`viewer.labels.Labels`. A subdivision
level ≥ 1 is evaluated on the GPU from its stencils (``shaders/meshes/stencil.vert``, transform
feedback) and those positions are what is drawn.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.meshes import reference as ref
from demos.meshes import scene
from demos.meshes.checks import CHECKS, check_camera
from demos.meshes.notes import NOTES, STORIES
from demos.meshes.overlay import Overlay, table_hits
from demos.meshes.scene import split_rect
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Updates
from viewer.draw import Dots, ThickLines
from viewer.gl import capture, clip
from viewer.labels import Labels
from viewer.params import Bool, Choice, Int, ParamError, Schema, Values

TEX_WIDTH = 1024  # stencil.vert: u_width
MAX_FACES = 70_000  # more than this (nut at Loop level 4: 268k) is refused: seconds per change on llvmpipe
SUBDIVIDED = ("loop", "catmull_clark")


def expected_faces(values: Values) -> int:
    """How many faces the values' level would have (checked before anything is built)."""
    if values.mode not in SUBDIVIDED:
        return 0
    name = values.loop_mesh if values.mode == "loop" else values.cc_mesh
    _, f = ref.source_mesh(name)
    level = int(values.level)
    if values.mode == "loop" or level == 0:
        return len(f) * 4 ** level
    return sum(len(p) for p in f) * 4 ** (level - 1)


class MeshesDemo(Demo):
    id = "meshes"
    title = "Meshes: face-vertex tables, subdivision, simplification"
    section = "2. Geometric representation & modeling"
    topics = ("face-vertex representation", "half-edge structure", "manifold", "boundary edges",
              "Euler characteristic", "Loop subdivision", "Catmull–Clark subdivision", "stencils",
              "QEM simplification", "edge collapse")
    uses_camera = True
    camera_defaults = ref.CAMERA
    checks = CHECKS
    notes = NOTES
    stories = STORIES

    schema = Schema((
        Choice("mode", "lecture", "What to show: the lecture's tables, Loop levels, Catmull–Clark levels, or QEM "
               "collapses", choices=("lecture", "loop", "catmull_clark", "simplify"), group="view"),
        Int("vertex", 0, "Lecture mesh: the selected vertex (its printed and derived faces; -1 none; click a "
            "table row or right-click the mesh)", lo=-1, hi=9, group="lecture", when={"mode": "lecture"}),
        Int("face", -1, "Lecture mesh: the selected face (-1 none)", lo=-1, hi=15, group="lecture",
            when={"mode": "lecture"}),
        Choice("loop_mesh", "icosahedron", "Triangle mesh for Loop subdivision",
               choices=("icosahedron", "lecture_closed", "open_box", "nut"), group="subdivision",
               when={"mode": "loop"}),
        Choice("cc_mesh", "cube", "Polygon mesh for Catmull–Clark", choices=("cube", "pyramid", "open_cube",
               "lecture_closed"), group="subdivision", when={"mode": "catmull_clark"}),
        Int("level", 2, "Subdivision levels applied (each: Loop ×4 triangles, Catmull–Clark ×4 quads)", lo=0,
            hi=4, group="subdivision", when={"mode": SUBDIVIDED}),
        Bool("show_cage", True, "Draw the level-0 control cage over the surface", group="subdivision",
             when={"mode": SUBDIVIDED}),
        Bool("show_wireframe", True, "Draw the current level's edges", group="subdivision",
             when={"mode": SUBDIVIDED}),
        Bool("show_limit", False, "Loop: mark where every vertex goes in the limit", group="subdivision",
             when={"mode": "loop"}),
        Choice("simplify_mesh", "nut", "Mesh to simplify", choices=("nut", "ico_sphere"), group="simplify",
               when={"mode": "simplify"}),
        Int("target_faces", 100, "QEM stops at this many faces", lo=scene.QEM_FLOOR, hi=1046, group="simplify",
            when={"mode": "simplify"}),
        Int("collapses", 0, "Collapses done so far (capped where the target is reached)", lo=0, hi=1000,
            group="simplify", when={"mode": "simplify"}),
    ))

    @classmethod
    def validate(cls, values: Values) -> None:
        """A level whose mesh would exceed MAX_FACES is refused (seconds per change on llvmpipe)."""
        n = expected_faces(values)
        if n > MAX_FACES:
            raise ParamError(f"level {values.level} would make {n:,} faces (more than {MAX_FACES:,}); "
                             "choose a lower level or a smaller mesh")

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.surface = gl.program("meshes/surface.vert", "meshes/surface.frag")
        self.stencil_prog = gl.program("meshes/stencil.vert", varyings=["out_position"])
        self.labels = Labels(gl)
        self.overlay = Overlay(self.labels)
        self.lines = ThickLines(gl)
        self.dots = Dots(gl)
        self._objects: list[Any] = []
        self._key: tuple | None = None
        self.view: scene.MeshView | None = None
        self.drawn: np.ndarray | None = None  # the positions drawn (GPU-evaluated for a level >= 1)
        self._hits: list = []  # the lecture tables' clickable rows, view pixels (top-left origin)
        self._pick: tuple[np.ndarray, tuple[int, int, int, int]] | None = None

    def _free(self) -> None:
        for obj in self._objects:
            self.gl.release(obj)
        self._objects = []

    def evaluate_level(self, stencil: ref.Stencil, previous: np.ndarray) -> np.ndarray:
        """``W V`` on the GPU: ``(new, 3) float64`` captured from ``stencil.vert``."""
        gl = self.gl
        spans = stencil.spans()
        entries = np.stack([stencil.cols, stencil.weights], axis=1)
        tex = []
        for data, comps in ((entries, 2), (previous, 3)):
            rows = max(1, -(-len(data) // TEX_WIDTH))
            buf = np.zeros((rows * TEX_WIDTH, comps), dtype="f4")
            buf[:len(data)] = data
            t = gl.texture((TEX_WIDTH, rows), comps, buf.tobytes(), dtype="f4")
            t.filter = (moderngl.NEAREST, moderngl.NEAREST)
            tex.append(t)
        vbo = gl.buffer(spans.astype("i4"))
        vao = gl.vertex_array(self.stencil_prog, [(vbo, "2i", "in_span")])
        try:
            tex[0].use(0)
            tex[1].use(1)
            self.stencil_prog.set(u_weights=0, u_positions=1, u_width=TEX_WIDTH)
            return capture(vao, len(spans), 3)
        finally:
            for obj in (vao, vbo, *tex):
                gl.release(obj)

    def _ensure(self) -> scene.MeshView:
        v = self.values
        key = (repr(sorted(v.to_json().items())),)
        if key == self._key and self.view is not None:
            return self.view
        view = scene.build_view(v)
        drawn = view.vertices
        if view.stencil is not None:
            drawn = self.evaluate_level(view.stencil, view.previous)
        self._free()
        tris = view.triangles
        normals = ref.face_normals(drawn, tris)
        colors = scene.triangle_colors(view)
        data = np.hstack([drawn[tris].reshape(-1, 3), np.repeat(normals, 3, axis=0),
                          np.repeat(colors, 3, axis=0)]).astype("f4")
        self.vbo = self.gl.buffer(data)
        self.vao = self.gl.vertex_array(self.surface, [(self.vbo, "3f 3f 3f", "in_position", "in_normal",
                                                        "in_color")])
        self._objects = [self.vao, self.vbo]
        self.n_vertices = len(data)
        self.view, self.drawn, self._key = view, drawn, key
        return view

    def changed(self, names: set[str]) -> None:
        self._ensure()

    def draw_surface(self, camera, size: tuple[int, int], offset: bool = False) -> np.ndarray:
        """The shaded mesh into the bound viewport; returns the view-projection used."""
        self._ensure()
        vp = camera.projection(size[0] / max(size[1], 1)) @ camera.view()
        self.surface.set(u_mvp=vp, u_light=ref.light_direction(camera.eye, camera.view()),
                         u_ambient=ref.AMBIENT, u_diffuse=ref.DIFFUSE)
        self.ctx.enable(moderngl.DEPTH_TEST)
        if offset:
            self.ctx.polygon_offset = (1.0, 1.0)  # the fill steps back so edges on it win the depth test
        self.vao.render(moderngl.TRIANGLES, vertices=self.n_vertices)
        self.ctx.polygon_offset = (0.0, 0.0)
        return vp

    def render(self, frame: Frame) -> None:
        view = self._ensure()
        x0, y0, w, h = frame.rect
        frame.clear((x0, y0, w, h), ref.BACKGROUND)
        self.labels.begin(frame)
        mesh_w = split_rect(w, h, self.values.mode)[0][2]
        numbers = self.overlay.number_lines(frame, view, mesh_w)
        mesh, table = split_rect(w, h, self.values.mode, self.overlay.strip(frame, numbers))
        rect = self.overlay.colorbar(frame, (x0 + mesh[0], y0 + h - mesh[1] - mesh[3], mesh[2], mesh[3]), view)
        mx, my, mw, mh = rect[0] - x0, y0 + h - rect[1] - rect[3], rect[2], rect[3]
        self.ctx.viewport = rect
        previous = clip(self.ctx, rect)
        vp = self.draw_surface(frame.camera, (mw, mh), offset=True)
        self.lines.scale = self.dots.scale = float(np.clip(mh / 540, 0.35, 2.0))
        self.ctx.enable(moderngl.BLEND)
        for segs, colors, width in view.segments:
            if len(segs):
                self.lines.segments(vp, segs, colors, width, (mw, mh))
        if self.values.mode == "lecture":
            self.ctx.disable(moderngl.DEPTH_TEST)  # the lecture's vertices are labelled even when behind
        for pts, colors, size in view.points:
            self.dots.draw(vp, pts, colors, size)
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.ctx.scissor = previous
        self._pick = (vp, (mx, my, mw, mh))
        self._shown = ((w, h), (mx, my, mw, mh))  # the mesh rect drawn at this size (for explain)
        labels = []
        for text, p in view.labels:
            c = vp @ np.r_[p, 1.0]
            if c[3] > 1e-9:
                labels.append((text, mx + (c[0] / c[3] + 1) * 0.5 * mw, my + (1 - c[1] / c[3]) * 0.5 * mh))
        self._hits = table_hits(table) if table is not None else []
        self.overlay.draw(frame, view, self.values, labels, table, mesh, numbers)
        self.ctx.disable(moderngl.BLEND)
        self.ctx.viewport = (x0, y0, w, h)

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The face under ``pixel``, its normal, the head light and the flat Lambert shade."""
        from demos.meshes.explain import explain_pixel

        shown = getattr(self, "_shown", None)
        return explain_pixel(self.values, pixel, size, camera, shown[1] if shown and shown[0] == tuple(size) else None)

    # --- input ---------------------------------------------------------------------------------
    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """Left click on a table row selects it; right click on the lecture mesh picks a vertex or face."""
        if self.values.mode != "lecture":
            return None
        if self._hits:
            for (a, b, c, d), updates in self._hits:
                if a <= x < c and b <= y < d:
                    return dict(updates)
        if button != 2 or self._pick is None:
            return None
        vp, (mx, my, mw, mh) = self._pick
        v, f = ref.LECTURE_VERTICES, ref.LECTURE_FACES
        clip = np.c_[v, np.ones(len(v))] @ vp.T
        px = np.stack([mx + (clip[:, 0] / clip[:, 3] + 1) * 0.5 * mw, my + (1 - clip[:, 1] / clip[:, 3]) * 0.5 * mh], 1)
        d = np.linalg.norm(px - (x, y), axis=1)
        if d.min() < 10:
            return {"vertex": int(np.argmin(d)), "face": -1}
        face = pick_triangle(px, clip[:, 3], f, (x, y))
        return None if face < 0 else {"face": face, "vertex": -1}

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        view = self._ensure()
        out = dict(view.info)
        if view.stencil is not None:
            cpu = view.stencil.apply(view.previous)
            out["GPU level vs CPU (max |Δ|)"] = float(np.abs(self.drawn - cpu).max())
            out["stencil entries (nnz of W)"] = len(view.stencil.weights)
        return out

    # --- checks: the GPU side ------------------------------------------------------------------
    def check_positions(self, run: CheckRun) -> np.ndarray:
        """The last level's positions as the GPU evaluated them, ``(n, 3)``."""
        view = self._ensure()
        return self.evaluate_level(view.stencil, view.previous)

    def check_view(self, run: CheckRun) -> np.ndarray:
        """The shaded surface as the window draws it (same program and uniforms), check camera, no overlays."""
        with self.gl.offscreen(run.size) as target:
            target.clear((*ref.BACKGROUND, 1.0))
            self.draw_surface(check_camera(), run.size)
            self.ctx.disable(moderngl.DEPTH_TEST)
            return target.read()


def pick_triangle(px: np.ndarray, w: np.ndarray, faces: np.ndarray, at: tuple[float, float]) -> int:
    """The front-most triangle (smallest mean clip w) whose screen projection contains ``at``; -1 if none."""
    best, best_w = -1, np.inf
    for k, tri in enumerate(faces):
        if (w[tri] <= 0).any():
            continue
        a, b, c = px[tri]
        d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        if abs(d) < 1e-12:
            continue
        l1 = ((at[0] - a[0]) * (c[1] - a[1]) - (at[1] - a[1]) * (c[0] - a[0])) / d
        l2 = ((b[0] - a[0]) * (at[1] - a[1]) - (b[1] - a[1]) * (at[0] - a[0])) / d
        if l1 >= 0 and l2 >= 0 and l1 + l2 <= 1 and w[tri].mean() < best_w:
            best, best_w = k, float(w[tri].mean())
    return best
