"""Texture mapping: texture coordinates, perspective-correct vs affine interpolation, a uv sphere,
and projective texturing from a slide projector; with the triangles drawn in texture space.

Lecture section 7 (texturing) with section 4's barycentric interpolation.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.texture_mapping.checks import CHECKS
from demos.texture_mapping.frame import frustum_segments, inset_uv, probe_footprint
from demos.texture_mapping.inset import PROBE, Inset, Rect, sized
from demos.texture_mapping.scene import matrices, mesh_of, texture_image, texture_key, uv_range
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Step, Story, Updates
from viewer.draw import Dots, ThickLines, ortho_2d
from viewer.labels import Labels
from viewer.params import Bool, Choice, File, Float, Int, ParamError, Schema, Values, Vec
from viewer.render import render_in_view

VIEW_OFFSET = (29, 17)  # the frame checks draw into a view this far into a larger target
MIN_LABELLED_HEIGHT = 200  # px: views shorter than this get no labels
BG = (0.06, 0.07, 0.09)
MODES = {"perspective": 0, "affine": 1, "uv_colour": 2}
PROJECTOR = {"scene": "projector"}  # where the projector's parameters do anything
INTERPOLATION_NAMES = {"perspective": "perspective-correct interpolation", "affine": "affine interpolation",
                       "uv_colour": "(u, v) shown as red, green"}


NOTES = r"""
**Texture coordinates** $(u, v)$ are stored per vertex and interpolated over each triangle; the
fragment looks the texture up at the interpolated $(u, v)$. The view *screen* is what the
camera sees; the inset *texture space* shows the triangles' vertices at their $(u, v)$ over the
texture and, for the clicked pixel (the *probe*), where it lands in the texture and its **pixel
footprint**: the square of `footprint_px` screen pixels around the probe, mapped into texture
space.

**Barycentric interpolation** (section 4): with $\lambda_i = A_i / A$ measured in the window,

$$u_{affine} = \sum_i \lambda_i u_i$$

is what `noperspective` does — the PS1 look: on a tilted quad the checker lines bend along the
diagonal, because each triangle is interpolated linearly on screen while depth varies.
Perspective projection divides by $w$, so only $u/w$, $v/w$ and $1/w$ are linear on screen:

$$u = \frac{\sum_i \lambda_i\, u_i / w_i}{\sum_i \lambda_i / w_i}$$

(GL's default `smooth`). When the quad faces the camera all $w_i$ are equal and both agree.

**Sphere**: $(u, v) = (\text{longitude}/2\pi,\ \text{latitude}/\pi + \tfrac12)$; the seam $u = 0 \equiv 1$
has duplicated vertices, and the poles pinch a whole texture row into a point.

**2D texture mapping — the texture projection matrix**: a slide projector with view $V_p$ and
projection $P_p$ gives each world point $x$ the coordinates
$q = P_p V_p x$, $(u, v) = \tfrac12\, q_{xy}/q_w + \tfrac12$ (the bias matrix maps NDC $[-1, 1]^2$
onto the slide $[0, 1]^2$); the projected vertices map to texture coordinates.
"""


class TextureMappingDemo(Demo):
    id = "texture_mapping"
    title = "Texture mapping and perspective-correct interpolation"
    section = "7. Texturing and image processing"
    topics = ("texture coordinates", "uv visualisation", "perspective-correct interpolation",
              "affine interpolation", "uv sphere", "projective texturing", "pixel footprint")
    notes = NOTES
    checks = CHECKS

    schema = Schema((
        Choice("scene", "quad", "What is textured: a tilted quad, a cube, a uv sphere, or a floor, wall and cube "
               "lit by a slide projector", choices=("quad", "cube", "sphere", "projector"), group="scene"),
        Float("tilt", 60.0, "Quad: tilt away from the camera about x (0 = facing it)", lo=-85, hi=85,
              unit="deg", group="scene", when={"scene": "quad"}),
        Float("spin", 30.0, "Cube and sphere: rotation about y", lo=-180, hi=180, unit="deg", group="scene",
              when={"scene": ("cube", "sphere")}),
        Int("segments", 24, "Sphere: longitudes (latitudes are half as many)", lo=4, hi=96, group="scene",
            when={"scene": "sphere"}),
        Choice("interpolation", "perspective", "perspective: u = Σλu/w / Σλ/w (GL smooth); affine: u = Σλu "
               "(noperspective); uv_colour: (u, v)/R as red, green", choices=tuple(MODES), group="texture"),
        Choice("texture", "uv_grid", "Generated uv grid, pyvista's earth (2048×1024), or your image",
               choices=("uv_grid", "earth", "file"), group="texture"),
        File("texture_file", "", "Your image for texture=file (PNG, JPEG, ...)",
             suffixes=(".png", ".jpg", ".jpeg", ".bmp", ".tga", ".tif", ".tiff", ".webp"), group="texture",
             when={"texture": "file"}),
        Choice("filter", "linear", "GL_LINEAR (bilinear, texel centres) or GL_NEAREST; no mipmaps",
               choices=("linear", "nearest"), group="texture"),
        Choice("wrap", "repeat", "Outside [0, 1]: GL_REPEAT or GL_CLAMP_TO_EDGE", choices=("repeat", "clamp"),
               group="texture"),
        Int("repeat", 1, "Texture repeats across the quad, cube face or sphere (uv in [0, R])", lo=1, hi=16,
            group="texture", when={"scene": ("quad", "cube", "sphere")}),
        Int("squares", 8, "uv grid: checker squares per side", lo=1, hi=64, group="texture",
            when={"texture": "uv_grid"}),
        Float("cam_yaw", 0.0, "Viewing camera: yaw about the origin", lo=-180, hi=180, unit="deg", group="camera"),
        Float("cam_pitch", 0.0, "Viewing camera: pitch above the horizon", lo=-85, hi=85, unit="deg",
              group="camera"),
        Float("cam_distance", 2.6, "Viewing camera: distance from the origin", lo=1.8, hi=15, group="camera"),
        Float("fov", 50.0, "Viewing camera: vertical field of view", lo=10, hi=120, unit="deg", group="camera"),
        Float("projector_yaw", -60.0, "Slide projector: yaw about the origin", lo=-180, hi=180, unit="deg",
              group="projector", when=PROJECTOR),
        Float("projector_pitch", 25.0, "Slide projector: pitch above the horizon", lo=-85, hi=85, unit="deg",
              group="projector", when=PROJECTOR),
        Float("projector_distance", 4.0, "Slide projector: distance from the origin", lo=1.0, hi=15,
              group="projector", when=PROJECTOR),
        Float("projector_fov", 32.0, "Slide projector: field of view of its square frustum", lo=5, hi=120,
              unit="deg", group="projector", when=PROJECTOR),
        Vec("probe", (0.5, 0.5), "Probed pixel (click it), as a fraction of the view from the top-left", dim=2,
            lo=0.0, hi=1.0, group="probe"),
        Float("footprint_px", 12.0, "Side of the probed square of pixels whose footprint is drawn", lo=1, hi=64,
              unit="px", group="probe"),
        Bool("show_probe", True, "Show the probe and its footprint", group="probe"),
        Bool("show_inset", True, "Inset: the triangles' vertices in texture space", group="probe"),
    ))

    stories = {
        "tour": Story("Texture coordinates and perspective-correct interpolation", (
            Step("A uv grid on a quad facing the camera: (u, v) from the corners, interpolated over two "
                 "triangles (inset: the triangles in texture space).", {"tilt": 0.0}),
            Step("The same quad tilted 60° away: the far squares shrink, as they should.", {"tilt": 60.0}),
            Step("Affine interpolation u = Σλᵢuᵢ (GLSL noperspective): the checker lines bend at the "
                 "diagonal — each triangle is linear on screen, the PS1 look.",
                 {"tilt": 60.0, "interpolation": "affine", "repeat": 2}),
            Step("Perspective-correct: u = Σλᵢuᵢ/wᵢ / Σλᵢ/wᵢ (GL smooth) — straight lines again.",
                 {"tilt": 60.0, "interpolation": "perspective", "repeat": 2}),
            Step("(u, v) as colour on a cube: each face holds the whole [0, 1]².",
                 {"scene": "cube", "interpolation": "uv_colour", "cam_pitch": 25.0, "cam_distance": 3.4}),
            Step("A sphere with (u, v) = (longitude, latitude): the seam u = 0 ≡ 1 and the poles, where a "
                 "whole row of the texture meets in a point.",
                 {"scene": "sphere", "cam_pitch": 35.0, "spin": -20.0, "probe": (0.5, 0.22)}),
            Step("The earth on the sphere: an equirectangular image is exactly this (u, v).",
                 {"scene": "sphere", "texture": "earth", "cam_pitch": 20.0, "spin": 160.0}),
            Step("Projective texturing: a slide projector's P V is the texture projection matrix, "
                 "(u, v) = ½ q_xy / q_w + ½ (its frustum in yellow).",
                 {"scene": "projector", "cam_yaw": -25.0, "cam_pitch": 28.0, "cam_distance": 6.5,
                  "probe": (0.45, 0.6)}),
        )),
    }

    @classmethod
    def validate(cls, values: Values) -> None:
        if values.texture == "file" and not values.texture_file:
            raise ParamError("texture=file reads the image named by texture_file, which is empty "
                             "(e.g. --set texture=file --set texture_file=photo.png)")

    # --- GL ----------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.prog = gl.program("texture_mapping/scene.vert", "texture_mapping/scene.frag")
        self.lines = ThickLines(gl)
        self.dots = Dots(gl)
        self.labels = Labels(gl)
        self._mesh_key: tuple | None = None
        self._tex_key: tuple | None = None
        self.vbo = None
        self.vao = None
        self.tex = None
        self.inset = Inset(gl, self.lines, self.dots, self.labels)
        self.probe_uv: np.ndarray | None = None

    def _sync(self) -> None:
        """(Re)build the mesh buffer and the texture when the parameters they depend on changed."""
        v = self.values
        key = (v.scene, float(v.tilt), int(v.repeat), int(v.segments))
        if key != self._mesh_key:
            mesh = mesh_of(v)
            rows = np.hstack([mesh.positions[mesh.triangles].reshape(-1, 3),
                              mesh.uv[mesh.triangles].reshape(-1, 2)]).astype("f4")
            if self.vbo is not None:
                self.gl.release(self.vao)
                self.gl.release(self.vbo)
            self.vbo = self.gl.buffer(rows)
            self.vao = self.gl.vertex_array(self.prog, [(self.vbo, "3f 2f", "in_position", "in_uv")])
            self.n_vertices = len(rows)
            self._mesh_key = key
        tkey = texture_key(v)
        if tkey != self._tex_key:
            img = texture_image(v)
            if self.tex is not None:
                self.gl.release(self.tex)
            h, w = img.shape[:2]
            self.tex = self.gl.texture((w, h), 3, np.ascontiguousarray(img).tobytes(), alignment=1)
            self._tex_key = tkey
        f = moderngl.LINEAR if v.filter == "linear" else moderngl.NEAREST
        self.tex.filter = (f, f)
        rep = v.wrap == "repeat"
        self.tex.repeat_x = self.tex.repeat_y = rep

    def _draw_scene(self, size: tuple[int, int], output: int) -> None:
        v = self.values
        self._sync()
        m = matrices(v, size)
        self.tex.use(0)
        self.prog.set(u_model=m["model"], u_view_proj=m["proj"] @ m["view"],
                      u_projector=m["proj_proj"] @ m["proj_view"], u_interp=MODES[v.interpolation],
                      u_projective=int(v.scene == "projector"), u_output=output, u_repeat=uv_range(v),
                      u_texture=0)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        self.vao.render(moderngl.TRIANGLES, vertices=self.n_vertices)

    def render(self, frame: Frame) -> None:
        _, _, w, h = frame.rect
        frame.clear(frame.rect, BG)
        self.lines.scale = self.dots.scale = max(h, 1) / 540
        self._draw_scene((w, h), 0)
        v = self.values
        m = matrices(v, (w, h))
        self.ctx.disable(moderngl.DEPTH_TEST)
        if v.scene == "projector":
            segs = frustum_segments(v)  # the frustum drawn only to just past the scene
            eye = segs[-1, 0]
            self.ctx.enable(moderngl.DEPTH_TEST)
            self.lines.segments(m["proj"] @ m["view"], segs, (1.0, 0.85, 0.2, 1.0), 2.5, (w, h))
            self.ctx.disable(moderngl.DEPTH_TEST)
            self.dots.draw(m["proj"] @ m["view"], eye[None], (1.0, 0.85, 0.2, 1.0), 12.0)
        self.probe_uv = self._probe((w, h))
        self.labels.begin(frame)
        # a thumbnail (the goldens' 192×108) shows the bare picture: words at a readable size would cover it
        self.labels.enabled = self.labels.enabled and frame.rect[3] >= MIN_LABELLED_HEIGHT
        if v.scene == "projector":
            self._name_point(frame.rect, m["proj"] @ m["view"], eye, "slide projector")
        if v.show_probe:
            px, py = v.probe[0] * w, (1 - v.probe[1]) * h
            d = v.footprint_px / 2
            sq = np.array([[px - d, py - d], [px + d, py - d], [px + d, py + d], [px - d, py + d], [px - d, py - d]])
            self.lines.draw(ortho_2d(0, w, 0, h), sq, (*PROBE, 1.0), 2.0, (w, h))
            self.dots.draw(ortho_2d(0, w, 0, h), np.array([[px, py]]), (*PROBE, 1.0), 9.0)
        panel = self.inset.draw(frame, v, self.tex, *self._inset_uv(), self.probe_uv) if v.show_inset else None
        if v.show_probe:
            self._probe_labels(frame, panel)
        self._title(frame, panel)

    def _probe_labels(self, frame: Frame, panel: Rect | None) -> None:
        """The probe named beside its square with its (u, v), on the side that has room (not under
        the inset)."""
        v, labels = self.values, self.labels
        x0, y0, w, h = frame.rect
        px, y, d = v.probe[0] * w, v.probe[1] * h, v.footprint_px / 2
        fp = self.probe_uv
        name = f"probe, {v.footprint_px:g}×{v.footprint_px:g} px"
        where = "background" if fp is None else f"(u, v) = ({fp[0, 0]:.3f}, {fp[0, 1]:.3f})"
        px_t = labels.px(frame.rect)
        need = max(labels.size(name, px_t)[0], labels.size(where, px_t)[0])
        limit = w
        if panel is not None and y - labels.size("0", px_t)[1] < h - (panel[1] - y0):
            limit = panel[0] - x0  # the words would reach the inset's height
        right = px + d + 6 + need <= limit or (px + d + 6 + need <= w and px - d - 6 - need < 0)
        tx, side = (px + d + 6, "l") if right else (px - d - 6, "r")
        labels.text(frame.rect, name, tx, y, None, PROBE, "b" + side)
        labels.text(frame.rect, where, tx, y, None, anchor="t" + side)

    def _title(self, frame: Frame, panel: Rect | None) -> None:
        """"screen" and how (u, v) are interpolated, centred in what the inset leaves of the top."""
        x0, y0, w, h = frame.rect
        labels, sub = self.labels, INTERPOLATION_NAMES[self.values.interpolation]
        rect = frame.rect
        need = max(labels.size(sub, labels.px(rect, 0.85))[0], labels.size("screen", labels.px(rect, 1.15))[0])
        if panel is not None and panel[0] < x0 + (w + need) / 2 + 8:
            rect = (x0, y0, panel[0] - x0, h) if panel[0] - x0 >= need + 16 else (x0, y0, w, max(panel[1] - y0, 1))
        labels.title(sized(rect, h), "screen", sub)

    def _name_point(self, rect: Rect, mvp: np.ndarray, p: np.ndarray, name: str) -> None:
        """``name`` beside the world point ``p`` when it falls inside the view."""
        c = mvp @ np.append(np.asarray(p, dtype=np.float64), 1.0)
        if c[3] > 1e-9:
            x, y = (c[0] / c[3] + 1) / 2 * rect[2], (1 - c[1] / c[3]) / 2 * rect[3]
            if 0 <= x <= rect[2] and 0 <= y <= rect[3]:
                self.labels.text(rect, name, x + 10, y, anchor="cl")

    def _probe(self, size: tuple[int, int]) -> np.ndarray | None:
        """uv of the probed pixel's centre and its footprint's corners ``(5, 2)``, or ``None``."""
        return probe_footprint(self.values, size)

    def _inset_uv(self) -> tuple[np.ndarray, np.ndarray]:
        """Triangle corners in texture space ``(m, 3, 2)`` and the vertices ``(n, 2)``."""
        return inset_uv(self.values)

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The triangle, λ, λ', (u, v) and the texture lookup at ``pixel`` (or the inset's texel)."""
        from demos.texture_mapping.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, self.inset.drawn if self.values.show_inset else None)

    # --- input and info ------------------------------------------------------------------------
    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """Left click (or drag): probe that pixel, as a fraction of the view from the top-left."""
        if button != 0 or size[0] <= 0 or size[1] <= 0:
            return None
        return {"probe": (min(max(x / size[0], 0.0), 1.0), min(max(y / size[1], 0.0), 1.0))}

    def mouse_drag(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        return self.mouse_press(x, y, button, size)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """The probed pixel's (u, v) and the extent of its footprint in texture space."""
        fp = self._probe(size)
        if fp is None:
            return {"probe": "background"}
        span = fp[1:]
        return {"probe (u, v)": f"({fp[0, 0]:.4f}, {fp[0, 1]:.4f})",
                "footprint du, dv": f"{np.ptp(span[:, 0]):.4f}, {np.ptp(span[:, 1]):.4f}"}

    # --- GPU sides of the checks ---------------------------------------------------------------
    def _offscreen(self, run: CheckRun, output: int, dtype: str, components: int) -> np.ndarray:
        """The scene alone at ``run.size`` into a cleared RGBA target with depth, ``(h, w, components)``."""
        with self.gl.offscreen(run.size, dtype=dtype) as target:
            self._draw_scene(tuple(run.size), output)
            return target.read(components)

    def uv_image(self, run: CheckRun) -> np.ndarray:
        """The interpolated (u, v) per pixel from an RGBA32F target: ``(h, w, 2)`` float32, top row first."""
        return self._offscreen(run, 1, "f4", 4)[..., :2]

    def gpu_frame(self, run: CheckRun) -> np.ndarray:
        """The frame as the window draws it (``render``, labels off) into a view at ``VIEW_OFFSET`` of a
        larger framebuffer: ``(h, w, 3)`` float in [0, 1], top row first."""
        return render_in_view(self.ctx, self, run.size, VIEW_OFFSET).astype(np.float64) / 255.0

    def textured_image(self, run: CheckRun) -> np.ndarray:
        """The textured surface alone (no overlays): ``(h, w, 3)`` uint8, top row first."""
        return self._offscreen(run, 0, "f1", 3)


DEMO = TextureMappingDemo
