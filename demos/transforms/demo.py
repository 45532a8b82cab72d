"""The transforms demo: the lecture's T, R_x, R_y, R_z, scaling, R = R_z R_y R_x, Rodrigues,
quaternion slerp and the normal matrix, on a block letter F (or a sphere for normals).

The model matrix of every view is built in GLSL from the parameters (``shaders/transforms/model.glsl``)
and used by the program the window draws with; the overlays (frames, rings, paths, normals) are
drawn from the CPU reference, so a broken shader shows as an F that leaves its own frame.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.transforms import reference as ref
from demos.transforms import scene
from demos.transforms.checks import (
    CHECKS,
    check_rows,
    check_times,
    matrix_from_capture,
    perpendicular_rows,
    world_and_normals,
)
from demos.transforms.overlays import Overlays
from demos.transforms.text import NOTES, STORIES
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame
from viewer.gl import capture
from viewer.labels import Labels
from viewer.params import Bool, Choice, Float, ParamError, Schema, Values, Vec
from viewer.render import render_in_view

OFFSET = (29, 17)  # px: where the displayed-frame check puts the view inside a larger framebuffer
_ANGLES = {"mode": ("order", "euler", "normals")}
_DEG = "deg"


class TransformsDemo(Demo):
    id = "transforms"
    title = "Geometric transformations: order, Euler angles, Rodrigues, slerp, normals"
    section = "3. Geometric transformation"
    topics = ("translation", "rotation about x, y, z", "scaling", "R = Rz Ry Rx", "Euler angles", "gimbal lock",
              "Rodrigues' formula", "quaternions", "slerp", "normal matrix", "local, world and view frames")
    uses_camera = True
    camera_defaults = scene.CAMERA_DEFAULTS
    notes = NOTES
    stories = STORIES
    checks = CHECKS

    schema = Schema((
        Choice("mode", "order", "What is shown: T·R·S vs S·R·T, Euler angles, Rodrigues, slerp vs Euler, normals",
               choices=scene.MODES, group="mode"),
        Float("theta_z", 30.0, "θz: rotation about z (applied last in R = Rz Ry Rx)", lo=-180, hi=180, unit=_DEG,
              group="rotation", when=_ANGLES),
        Float("theta_y", 25.0, "θy: rotation about y (±90° is gimbal lock)", lo=-180, hi=180, unit=_DEG,
              group="rotation", when=_ANGLES),
        Float("theta_x", 40.0, "θx: rotation about x (applied first)", lo=-180, hi=180, unit=_DEG,
              group="rotation", when=_ANGLES),
        Vec("translate", (1.8, 0.4, 0.0), "T(Δx, Δy, Δz): the translation of the order mode", dim=3, lo=-3, hi=3,
            group="order", when={"mode": "order"}),
        Vec("scale", (1.5, 0.7, 1.0), "S(sx, sy, sz): the scaling of the order mode", dim=3, lo=0.1, hi=3,
            group="order", when={"mode": "order"}),
        Vec("axis", (1.0, 0.3, 0.6), "k: the rotation axis (normalised; not zero)", dim=3, lo=-1, hi=1,
            group="axis_angle", when={"mode": "axis_angle"}),
        Float("angle", 120.0, "θ: the angle about k", lo=-360, hi=360, unit=_DEG, group="axis_angle",
              when={"mode": "axis_angle"}),
        Vec("from_angles", (0.0, 0.0, 0.0), "Start orientation a = (θz, θy, θx)", dim=3, lo=-180, hi=180,
            unit=_DEG, group="interpolate", when={"mode": "interpolate"}),
        Vec("to_angles", (150.0, 60.0, 120.0), "End orientation b = (θz, θy, θx)", dim=3, lo=-180, hi=180,
            unit=_DEG, group="interpolate", when={"mode": "interpolate"}),
        Float("t", 0.5, "t: interpolation parameter, 0 = a, 1 = b", lo=0.0, hi=1.0, step=0.01, group="interpolate",
              when={"mode": "interpolate"}),
        Vec("stretch", (2.2, 0.5, 1.0), "Non-uniform scale of the sphere: M = Rz Ry Rx · S(stretch)", dim=3,
            lo=0.1, hi=4, group="normals", when={"mode": "normals"}),
        Bool("show_rings", True, "Draw the three gimbal rings (inner x, middle y, outer z)", group="overlays",
             when={"mode": "euler"}),
        Bool("show_normals", True, "Draw the transformed normals as short lines", group="overlays",
             when={"mode": "normals"}),
        Bool("show_frames", True, "Draw the local frame (axes through M), the world axes and grid, and "
             "the view frame (corner)", group="overlays"),
    ))

    @classmethod
    def validate(cls, values: Values) -> None:
        if values.mode == "axis_angle" and np.linalg.norm(values.axis) < 1e-6:
            raise ParamError("axis (0, 0, 0) has no direction: Rodrigues' formula needs a non-zero axis k")

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.prog = gl.program("transforms/surface.vert", "transforms/surface.frag")
        self.capture_prog = gl.program("transforms/surface.vert", varyings=["v_world", "v_normal", "v_tangent"])
        self.meshes = {"letter": scene.letter_f(), "sphere": scene.uv_sphere()}
        self.vaos = {}
        for name, mesh in self.meshes.items():
            vbo = gl.buffer(mesh.rows())
            self.vaos[name] = gl.vertex_array(self.prog, [(vbo, "3f 3f 3f 3f", "in_position", "in_normal",
                                                           "in_tangent", "in_color")])
        self.capture_vbo = gl.buffer(reserve=64 * 48, dynamic=True)
        self.capture_vao = gl.vertex_array(self.capture_prog, [(self.capture_vbo, "3f 3f 3f 3f", "in_position",
                                                                "in_normal", "in_tangent", "in_color")])
        self.capture_capacity = 64
        self.labels = Labels(gl)
        self.overlays = Overlays(gl, self.labels)

    def model_uniforms(self, **override: Any) -> dict[str, Any]:
        v = self.values
        u = {"u_mode": scene.MODE_CODE[v.mode], "u_translate": v.translate,
             "u_angles": (v.theta_z, v.theta_y, v.theta_x), "u_scale": v.scale, "u_stretch": v.stretch,
             "u_axis": v.axis, "u_angle": v.angle, "u_from": v.from_angles, "u_to": v.to_angles, "u_t": v.t,
             "u_ghost": 0}
        u.update(override)
        return u

    def draw_object(self, view: int, vp: np.ndarray, **override: Any) -> None:
        """The mode's mesh in ``view``, through the GLSL model matrix, into the bound viewport."""
        self.prog.set(**self.model_uniforms(u_view=view, **override), u_view_proj=vp,
                      u_light=tuple(scene.LIGHT_DIR), u_ambient=scene.AMBIENT, u_diffuse=scene.DIFFUSE)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.vaos[scene.mesh_for(self.values.mode)].render(moderngl.TRIANGLES)

    def render(self, frame: Frame) -> None:
        v = self.values
        rect = frame.rect
        views = scene.split(rect, scene.view_count(v.mode))
        frame.clear(rect, scene.DIVIDER if len(views) > 1 else scene.BACKGROUND)
        self.labels.begin(frame)
        self.overlays.scale = max(rect[3], 1) / 540
        for k, r in enumerate(views):
            frame.clear(r, scene.BACKGROUND)
            self.ctx.viewport = r
            cam = frame.camera
            vp = cam.projection(r[2] / max(r[3], 1)) @ cam.view()
            if v.show_frames:
                self.overlays.ground(vp, r)
            if v.mode == "axis_angle":  # where the F started (θ = 0), dimmed
                self.draw_object(k, vp, u_angle=0.0, u_ghost=1)
            self.draw_object(k, vp)
            self.overlays.mode_overlays(v, k, vp, r)
            if v.show_frames:
                self.overlays.local_frame(scene.model_matrix(v, k), vp, r)
                self.overlays.view_frame(cam, r)
            self.overlays.titles(v, k, r, self.info_lines(k))
        self.ctx.viewport = rect
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)

    def info_lines(self, view: int) -> list[str]:
        """The second and later title lines of ``view``: what the numbers are right now."""
        v = self.values
        if v.mode == "euler":
            z, y, x = np.degrees(ref.euler_zyx(scene.model_matrix(v, 0)))
            lines = [f"decomposed from R: θz = {z:.1f}°, θy = {y:.1f}°, θx = {x:.1f}°"]
            if ref.gimbal_locked(np.radians(v.theta_y), 1e-4):
                sign, kept = ("−", v.theta_z - v.theta_x) if y > 0 else ("+", v.theta_z + v.theta_x)
                lines.append(f"GIMBAL LOCK: only θz {sign} θx = {kept:.1f}° is defined; θx set to 0")
            return lines
        if v.mode == "axis_angle":
            k = np.asarray(v.axis) / max(np.linalg.norm(v.axis), 1e-12)
            return [f"k = ({k[0]:.2f}, {k[1]:.2f}, {k[2]:.2f}), θ = {v.angle:.0f}°"]
        if v.mode == "interpolate":
            return [f"t = {v.t:.2f}   a = ({', '.join(f'{a:.0f}' for a in v.from_angles)})°"
                    f"   b = ({', '.join(f'{a:.0f}' for a in v.to_angles)})°"]
        if v.mode == "normals":
            off = self.normal_error_deg(view)
            return [f"worst normal off the true one by {off:.1f}°"]
        return []

    def normal_error_deg(self, view: int) -> float:
        """Largest angle (degrees) between this view's transformed normals and the correct ones (CPU)."""
        mesh = self.meshes["sphere"] if hasattr(self, "meshes") else scene.uv_sphere()
        used = mesh.normals @ scene.normal_transform(self.values, view).T
        right = mesh.normals @ ref.normal_matrix(scene.model_matrix(self.values, view)).T
        cos = (used * right).sum(-1) / (np.linalg.norm(used, axis=-1) * np.linalg.norm(right, axis=-1))
        return float(np.degrees(np.arccos(np.clip(cos.min(), -1.0, 1.0))))

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The view's M, the point under ``pixel`` through M, its normal by (M⁻¹)ᵀ, Lambert's colour."""
        from demos.transforms.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        v = self.values
        out: dict[str, Any] = {"mode": v.mode}
        for k, title in enumerate(scene.VIEW_TITLES[v.mode]):
            M = scene.model_matrix(v, k)
            out[title] = {"M": np.round(M, 4), "normal matrix (M⁻¹)ᵀ": np.round(ref.normal_matrix(M), 4)}
        if v.mode == "euler":
            z, y, x = np.degrees(ref.euler_zyx(scene.model_matrix(v, 0)))
            out["decomposition (θz, θy, θx) deg"] = (round(float(z), 3), round(float(y), 3), round(float(x), 3))
            out["gimbal lock"] = bool(ref.gimbal_locked(np.radians(v.theta_y), 1e-4))
        if v.mode == "axis_angle":
            out["quaternion (x, y, z, w)"] = np.round(ref.quat_from_matrix(scene.model_matrix(v, 0)), 4)
        if v.mode == "interpolate":
            a, b = np.radians(v.from_angles), np.radians(v.to_angles)
            out["q_a (x, y, z, w)"] = np.round(ref.quat_zyx(*a), 4)
            out["q_b (x, y, z, w)"] = np.round(ref.quat_zyx(*b), 4)
        if v.mode == "normals":
            out["worst normal error (deg), N vs M"] = (self.normal_error_deg(0), self.normal_error_deg(1))
        out["view size (px)"] = tuple(size)
        return out

    # --- checks: the GPU sides ---------------------------------------------------------------
    def _capture(self, rows: np.ndarray, **uniforms: Any) -> np.ndarray:
        """Run the window's vertex shader on ``rows`` (mesh layout) with transform feedback:
        ``(n, 9)`` float64 world position, normal, tangent."""
        n = len(rows)
        if n > self.capture_capacity:
            self.gl.release(self.capture_vao)
            self.gl.release(self.capture_vbo)
            self.capture_vbo = self.gl.buffer(reserve=n * 48, dynamic=True)
            self.capture_vao = self.gl.vertex_array(self.capture_prog, [(self.capture_vbo, "3f 3f 3f 3f",
                                                                         "in_position", "in_normal", "in_tangent",
                                                                         "in_color")])
            self.capture_capacity = n
        self.capture_vbo.write(np.ascontiguousarray(rows, dtype="f4").tobytes())
        self.capture_prog.set(**self.model_uniforms(**uniforms), u_view_proj=np.eye(4))
        return capture(self.capture_vao, n, 9)

    def captured_view(self, run: CheckRun, view: int) -> np.ndarray:
        rows = check_rows(run.values)
        return np.vstack([self._capture(rows, u_view=view, u_t=t) for t in check_times(run.values)])

    def capture_view0(self, run: CheckRun) -> np.ndarray:
        return world_and_normals(self.captured_view(run, 0))

    def capture_view1(self, run: CheckRun) -> np.ndarray:
        return world_and_normals(self.captured_view(run, 1))

    def euler_of_gpu_matrix(self, run: CheckRun) -> np.ndarray:
        """The GLSL rotation (captured) decomposed by the CPU's euler_zyx: ``(3,)`` radians."""
        M = matrix_from_capture(self.captured_view(run, 0))
        return np.array(ref.euler_zyx(M), dtype=np.float64)

    def normal_tangent_cosines(self, run: CheckRun, view: int) -> np.ndarray:
        out = self._capture(perpendicular_rows(), u_view=view)
        n, t = out[:, 3:6], out[:, 6:9]
        return np.abs((n * t).sum(-1)) / (np.linalg.norm(n, axis=-1) * np.linalg.norm(t, axis=-1))

    def max_cos_view0(self, run: CheckRun) -> np.ndarray:
        return np.array([self.normal_tangent_cosines(run, 0).max()])

    def max_cos_view1(self, run: CheckRun) -> np.ndarray:
        return np.array([self.normal_tangent_cosines(run, 1).max()])

    def pixels(self, run: CheckRun, view: int) -> np.ndarray:
        """The object of ``view`` as the window draws it (same program, same uniforms), no overlays,
        the check camera; ``(h, w, 3)`` uint8."""
        cam: OrbitCamera = scene.check_camera()
        w, h = run.size
        with self.gl.offscreen(run.size) as t:
            t.clear((*scene.BACKGROUND, 1.0))
            self.draw_object(view, cam.projection(w / h) @ cam.view())
            self.ctx.disable(moderngl.DEPTH_TEST)
            return t.read()

    def displayed_views(self, run: CheckRun) -> np.ndarray:
        """The frame as the window draws it (object, ghost and overlays), ``render`` into a sub-view
        offset by ``OFFSET`` inside a larger framebuffer, the check camera, no labels; the views side
        by side (or stacked), top row first, ``(h, w, 3)`` uint8."""
        w, h = run.size
        ox, oy = OFFSET
        img = render_in_view(self.ctx, self, run.size, OFFSET, scene.check_camera())
        crops = [img[h - (y - oy) - vh:h - (y - oy), x - ox:x - ox + vw]
                 for x, y, vw, vh in scene.split((ox, oy, w, h), scene.view_count(run.values.mode))]
        return np.hstack(crops) if len(crops) == 1 or crops[0].shape[0] == crops[1].shape[0] else np.vstack(crops)

    def pixels_view0(self, run: CheckRun) -> np.ndarray:
        return self.pixels(run, 0)

    def pixels_view1(self, run: CheckRun) -> np.ndarray:
        return self.pixels(run, 1)
