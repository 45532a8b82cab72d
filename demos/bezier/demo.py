"""The bezier demo: a 2D editor for Bézier curves, B-splines and interpolating splines, and a 3D
bicubic Bézier surface.

Every curve and the surface are evaluated on the GPU from their control data (uniform arrays:
control points, knots, spline coefficients) in ``shaders/bezier/*.vert``; the CPU only decides
*what* is drawn (:mod:`demos.bezier.scene`) and draws the construction overlays (polygons, de
Casteljau / de Boor levels, hull, basis plots). The checks capture the shaders' positions by
transform feedback and compare them with :mod:`demos.bezier.reference` and
:mod:`demos.bezier.reference_spline`.

The mouse edits the points (:mod:`demos.bezier.editing`: drag, add, delete; in surface mode
pick and drag a net point); the hooks return the updates, the session applies them.
The parameters are declared in :mod:`demos.bezier.schema`.
"""

from __future__ import annotations

import time
from typing import Any

import moderngl
import numpy as np

from demos.bezier import editing, scene, words
from demos.bezier import reference as cpu
from demos.bezier import reference_spline as splines
from demos.bezier.checks import CHECKS
from demos.bezier.overlays import BACKGROUND, POINT, T_POINT, Overlays
from demos.bezier.schema import SCHEMA, validate
from demos.bezier.text import NOTES, STORIES
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Updates
from viewer.draw import grid_lines, ortho_2d
from viewer.gl import capture
from viewer.params import ParamError, Values


class BezierDemo(Demo):
    id = "bezier"
    title = "Bézier curves, B-splines and spline interpolation"
    section = "2. Geometric representation & modeling"
    topics = ("polynomial approximation", "Bézier curves", "Bernstein form", "de Casteljau", "subdivision",
              "degree elevation", "convex hull", "meshing in parameter space", "piecewise curves",
              "Bézier surface", "B-splines", "de Boor", "cubic spline interpolation", "Runge's phenomenon")
    uses_camera = True
    camera_defaults = scene.CAMERA
    notes = NOTES
    stories = STORIES

    schema = SCHEMA
    checks = CHECKS

    @classmethod
    def validate(cls, values: Values) -> None:
        """Combinations the ranges cannot rule out (:func:`demos.bezier.schema.validate`)."""
        validate(values)

    # --- GL ---------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        geom = ("common/thick_lines.geom", "common/thick_lines.frag")
        self.draw_progs = {"bezier": gl.program("bezier/curve.vert", *geom),
                           "bspline": gl.program("bezier/bspline.vert", *geom),
                           "interp": gl.program("bezier/interp.vert", *geom)}
        self.capture_progs = {"bezier": gl.program("bezier/curve.vert", varyings=["out_position"]),
                              "bspline": gl.program("bezier/bspline.vert", varyings=["out_position"]),
                              "interp": gl.program("bezier/interp.vert", varyings=["out_position"])}
        self.sample_prog = gl.program("bezier/curve.vert", "bezier/sample.frag")
        self.surface_prog = gl.program("bezier/surface.vert", "bezier/surface.frag")
        self.surface_capture = gl.program("bezier/surface.vert", varyings=["out_position"])
        self.normal_capture = gl.program("bezier/surface.vert", varyings=["v_normal"])
        self.overlays = Overlays(gl)
        self.thick, self.dots, self.lines = self.overlays.thick, self.overlays.dots, self.overlays.lines
        self._t_n = -1
        self._uv_n = -1
        self.labels = self.overlays.labels
        self._drag: tuple | None = None
        self._last_press: tuple[float, float, float] | None = None  # (time.monotonic(), x, y) of a left press
        self._camera: OrbitCamera | None = None

    def _t_vaos(self, n: int) -> dict[str, Any]:
        """VAOs over the parameter buffer ``in_t = i/n`` (float32), rebuilt when ``n`` changes."""
        if n != self._t_n:
            if self._t_n >= 0:
                for vao in self._tv.values():
                    self.gl.release(vao)
                self.gl.release(self._t_buf)
            self._t_buf = self.gl.buffer(scene.check_params(n).astype("f4"))
            progs = {f"draw_{k}": p for k, p in self.draw_progs.items()}
            progs |= {f"capture_{k}": p for k, p in self.capture_progs.items()}
            progs["samples"] = self.sample_prog
            self._tv = {k: self.gl.vertex_array(p, [(self._t_buf, "1f", "in_t")]) for k, p in progs.items()}
            self._t_n = n
        return self._tv

    def _uv_vaos(self, n: int) -> dict[str, Any]:
        """VAOs over the ``(n + 1)²`` surface grid and its triangle indices, rebuilt when ``n`` changes."""
        if n != self._uv_n:
            if self._uv_n >= 0:
                for obj in (*self._uv.values(), self._uv_buf, self._uv_idx):
                    self.gl.release(obj)
            self._uv_buf = self.gl.buffer(scene.surface_grid(n).astype("f4"))
            self._uv_idx = self.gl.buffer(scene.grid_triangles(n))
            self._uv = {"draw": self.gl.vertex_array(self.surface_prog, [(self._uv_buf, "2f", "in_uv")],
                                                     self._uv_idx),
                        "capture": self.gl.vertex_array(self.surface_capture, [(self._uv_buf, "2f", "in_uv")]),
                        "normals": self.gl.vertex_array(self.normal_capture, [(self._uv_buf, "2f", "in_uv")])}
            self._uv_n = n
        return self._uv

    @staticmethod
    def _program_key(item: scene.CurveItem) -> str:
        return "interp" if item.kind in ("spline", "polynomial") else item.kind

    @staticmethod
    def _set_item(prog, item: scene.CurveItem) -> None:
        """Upload what the shader evaluates from: control points, knots, coefficients."""
        prog.set(u_range=tuple(float(x) for x in item.range), u_color=tuple(float(c) for c in item.color))
        if item.kind in ("bezier", "bspline"):
            prog.write_array("u_ctrl", item.control)
            prog.set(u_count=len(item.control))
            if item.kind == "bspline":
                prog.write_array("u_knots", item.knots)
                prog.set(u_p=int(item.p))
        else:
            x = item.extra["x"]
            prog.set(u_kind=0 if item.kind == "spline" else 1, u_nodes=len(x))
            prog.write_array("u_x", x)
            if item.kind == "spline":
                prog.write_array("u_coef", item.extra["coef"])
            else:
                prog.write_array("u_y", item.extra["y"])
                prog.write_array("u_w", item.extra["weights"])

    # --- render ------------------------------------------------------------------------------------
    def render(self, frame: Frame) -> None:
        ctx = self.ctx
        w, h = frame.view_size
        x0, y0 = (frame.viewport or (0, 0, *frame.size))[:2]
        frame.clear((x0, y0, w, h), BACKGROUND)
        ctx.enable(moderngl.PROGRAM_POINT_SIZE | moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self._camera = frame.camera
        self.thick.scale = self.dots.scale = scene.view_scale((w, h))
        self.labels.begin(frame)
        try:
            if self.values.mode == "surface":
                self._render_surface(frame, (x0, y0, w, h))
            else:
                self._render_2d(frame, (x0, y0, w, h))
        finally:
            ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
            ctx.viewport = (x0, y0, w, h)

    def _render_2d(self, frame: Frame, view: tuple[int, int, int, int]) -> None:
        v = self.values
        L = scene.layout(v.mode, view[2:], v.show_basis)
        ex, ey, ew, eh = L.editor
        self.ctx.viewport = (view[0] + ex, view[1] + ey, ew, eh)
        mvp = ortho_2d(*L.world)
        vp = (ew, eh)
        self._backdrop(mvp, v.mode)
        items = scene.curve_items(v)
        if v.mode == "bezier":
            self.overlays.bezier(v, mvp, vp, before=True)
        elif v.mode == "bspline":
            self.overlays.bspline(v, mvp, vp, before=True)
        else:
            self.overlays.interp(v, mvp, vp)
        for item in items:
            self._draw_item(item, mvp, vp, v.segments)
        if v.mode == "bezier":
            self.overlays.bezier(v, mvp, vp, before=False)
        elif v.mode == "bspline":
            self.overlays.bspline(v, mvp, vp, before=False)
        else:
            nodes = np.asarray(v.nodes)
            self.dots.draw(mvp, nodes, POINT, 13.0)
        if L.inset is not None:
            self.overlays.basis_inset(v, frame, (view[0] + L.inset[0], view[1] + L.inset[1], *L.inset[2:]))
        column = (view[0], view[1], ew, view[3])
        editor = (view[0] + ex, view[1] + ey, ew, eh)
        words.editor_axes(self.labels, column, editor, L.world, v.mode == "interpolation")
        self.labels.title(column, *words.editor_title(v))
        if v.mode == "interpolation":
            words.interp_legend(self.labels, editor, v, items, scene.FUNCTION)

    def _backdrop(self, mvp: np.ndarray, mode: str) -> None:
        """Faint axes and the [-1, 1]² box the points live in."""
        box = np.array([[-1, -1, 0], [1, -1, 0], [1, -1, 0], [1, 1, 0], [1, 1, 0], [-1, 1, 0],
                        [-1, 1, 0], [-1, -1, 0], [-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0]], dtype=np.float64)
        if mode == "interpolation":
            box = np.vstack([box, [[-1.0, 1.0, 0.0], [1.0, 1.0, 0.0]]])
        self.lines.draw(mvp, box, (0.22, 0.24, 0.3, 1.0))

    def _draw_item(self, item: scene.CurveItem, mvp: np.ndarray, vp: tuple[int, int], n: int) -> None:
        key = self._program_key(item)
        prog = self.draw_progs[key]
        self._set_item(prog, item)
        prog.set(u_mvp=mvp, u_viewport=(float(vp[0]), float(vp[1])), u_width=float(item.width) * self.thick.scale)
        self._t_vaos(n)[f"draw_{key}"].render(moderngl.LINE_STRIP, vertices=n + 1)
        if self.values.show_samples and item.kind == "bezier":
            self._set_item(self.sample_prog, item)
            self.sample_prog.set(u_mvp=mvp, u_point_size=7.0 * self.dots.scale, u_color=(1.0, 1.0, 1.0, 1.0))
            self._t_vaos(n)["samples"].render(moderngl.POINTS, vertices=n + 1)

    def _render_surface(self, frame: Frame, view: tuple[int, int, int, int]) -> None:
        v = self.values
        ctx = self.ctx
        ctx.viewport = view
        cam = frame.camera
        w, h = view[2], view[3]
        mvp = cam.projection(w / max(h, 1)) @ cam.view()
        net = scene.effective_net(v)
        ctx.enable(moderngl.DEPTH_TEST)
        self.lines.draw(mvp, grid_lines(2.0, 0.5, y=-0.9), (0.25, 0.27, 0.33, 1.0))
        eye = cam.eye - np.asarray(cam.target)
        light = eye / max(np.linalg.norm(eye), 1e-9) + np.array([0.3, 0.8, 0.2])
        self.surface_prog.write_array("u_net", net.reshape(16, 3))
        self.surface_prog.set(u_mvp=mvp, u_light_dir=tuple(float(x) for x in light), u_mesh=float(v.mesh_uv))
        self._uv_vaos(v.mesh_uv)["draw"].render(moderngl.TRIANGLES)
        ctx.disable(moderngl.DEPTH_TEST)
        segs = [[net[i, j], net[i, j + 1]] for i in range(4) for j in range(3)]
        segs += [[net[i, j], net[i + 1, j]] for i in range(3) for j in range(4)]
        self.thick.draw(mvp, np.asarray(segs).reshape(-1, 3), (0.75, 0.8, 0.9, 0.75), 2.0, (w, h), moderngl.LINES)
        flat = net.reshape(16, 3)
        colors = np.tile(np.array(POINT, dtype=np.float32), (16, 1))
        sizes = np.full(16, 13.0)
        if 0 <= v.selected < 16:
            colors[v.selected] = T_POINT
            sizes[v.selected] = 19.0
        self.dots.draw(mvp, flat, colors, sizes)
        self.labels.title(view, *words.editor_title(v))

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The nearest curve point, the de Casteljau / de Boor construction there, the pixel's colour."""
        from demos.bezier.explain import explain_pixel

        return explain_pixel(self.values, pixel, size)

    # --- mouse (demos.bezier.editing computes the updates) -----------------------------------------
    def _surface_mvp(self, size: tuple[int, int]) -> np.ndarray:
        cam = self._camera if self._camera is not None else self.new_camera()
        return cam.projection(size[0] / max(size[1], 1)) @ cam.view()

    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """Pick (drag), add or delete a point; see :mod:`demos.bezier.editing` for the buttons."""
        if self.values.mode == "surface":
            updates, self._drag = editing.press_surface(self.values, self._surface_mvp(size), x, y, button, size)
            return updates
        add = False
        if button == editing.BUTTON_LEFT:  # a double-click on empty space adds a point, a single click does not
            now = time.monotonic()
            add = editing.is_double_click(self._last_press, now, x, y)
            self._last_press = None if add else (now, x, y)
        updates, self._drag = editing.press_2d(self.values, x, y, button, size, add=add)
        return updates

    def mouse_drag(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """Move the picked point to the mouse (clamped to the parameter's range)."""
        if self._drag is None:
            return None
        if self._drag[0] == "net":
            return editing.drag_surface(self.values, self._surface_mvp(size), self._drag, x, y, size)
        updates = editing.drag_2d(self.values, self._drag, x, y, size)
        if updates is None:
            self._drag = None
        return updates

    def mouse_release(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        used = self._drag is not None
        self._drag = None
        return {} if used else None

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """Degree, the point at t and the current errors, for the UI."""
        v = self.values
        try:
            self.validate(v)
        except ParamError as exc:
            return {"error": str(exc)}
        out: dict[str, Any] = {"mode": v.mode}
        if v.mode == "bezier":
            pts = scene.effective_points(v)
            out |= {"degree": len(pts) - 1, "B(t)": cpu.de_casteljau(pts, v.t)}
        elif v.mode == "bspline":
            c, knots, p = scene.bspline_setup(v)
            u = knots[p] + (knots[len(c)] - knots[p]) * v.t
            out |= {"degree": p, "knots": knots, "u": u, "C(u)": splines.de_boor(c, knots, p, u)}
        elif v.mode == "interpolation":
            out |= {"nodes": len(v.nodes), "polynomial degree": len(v.nodes) - 1}
        return out

    # --- checks: GPU sides -------------------------------------------------------------------------
    def capture_curves(self, run: CheckRun) -> np.ndarray:
        """Positions of every drawn curve at its mesh vertices ``in_t = i/N``, evaluated in the
        vertex shaders from the control data and captured by transform feedback: ``(k, 2)``."""
        n = run.values.segments
        vaos = self._t_vaos(n)
        out = []
        for item in scene.curve_items(run.values):
            key = self._program_key(item)
            self._set_item(self.capture_progs[key], item)
            out.append(capture(vaos[f"capture_{key}"], n + 1, 2))
        return np.vstack(out) if out else np.zeros((0, 2))

    def capture_surface(self, run: CheckRun) -> np.ndarray:
        """Surface positions at the ``(N + 1)²`` grid vertices, from the net in GLSL: ``(k, 3)``."""
        n = run.values.mesh_uv
        self.surface_capture.write_array("u_net", scene.effective_net(run.values).reshape(16, 3))
        return capture(self._uv_vaos(n)["capture"], (n + 1) ** 2, 3)

    def capture_normals(self, run: CheckRun) -> np.ndarray:
        """The vertex shader's normals ``v_normal`` (what surface.frag shades with) at the
        ``(N + 1)²`` grid vertices: ``(k, 3)``."""
        n = run.values.mesh_uv
        self.normal_capture.write_array("u_net", scene.effective_net(run.values).reshape(16, 3))
        return capture(self._uv_vaos(n)["normals"], (n + 1) ** 2, 3)
