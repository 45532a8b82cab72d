"""The projection demo's GL side: a world view of the scene with the studied camera's frustum,
the inset of what that camera sees, and the depth-precision plot.

The studied camera's matrices are built in GLSL (``shaders/projection/study.glsl``) from the
parameters, never handed the CPU's, so the checks compare two independent computations.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.projection.checks import CHECKS
from demos.projection.picture import Rect, inset_rect, plot_limits, plot_rect, sized, view_layout
from demos.projection.reference import (
    MARKER_POINTS,
    SCENE_CUBES,
    check_points,
    cube_triangles,
    pipeline,
    study_matrices,
    visible_markers,
)
from demos.projection.world import CAMERA_DEFAULTS, FRUSTUM_EDGES, NDC_CORNERS
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Step, Story
from viewer.draw import Dots, Lines, grid_lines, ortho_2d
from viewer.gl import capture
from viewer.labels import Labels
from viewer.params import Bool, Choice, Float, ParamError, Schema, Values, Vec
from viewer.render import render_in_view

MIN_LABELLED_HEIGHT = 200  # px: views shorter than this get no labels
OFFSET = (37, 23)  # px: where the checks put the demo's view inside a larger framebuffer, as the window does

# where the frustum parameters act: the l, r, b, t planes, or fov and aspect (both projections use
# them: orthographic makes a box of the same near-plane rectangle)
_PLANES = {"frustum": "planes"}
_FOV = {"frustum": "fov"}

class ProjectionDemo(Demo):
    id = "projection"
    title = "Perspective and orthographic projection"
    section = "4. Projection-based graphics"
    topics = ("pinhole camera", "coordinate spaces", "model-view", "perspective projection",
              "orthographic projection", "viewport", "depth precision")
    uses_camera = True
    checks = CHECKS
    camera_defaults = CAMERA_DEFAULTS
    notes = r"""
A point travels **local → world → view → clip → NDC → window**:

$$p_{world} = M\,p,\quad p_{eye} = B_v\,p_{world},\quad p_{clip} = P\,p_{eye},\quad
p_{ndc} = p_{clip}.xyz / p_{clip}.w$$

The view matrix is $B_v = T^{-1} R^T$ read as "undo the camera's translation, then its
rotation": `look_at(eye, target, up)` builds $R^T$ from the camera basis.

**Perspective** (a frustum with the near plane spanning $l..r$, $b..t$ at depth $-n$):

$$P = \begin{pmatrix} \frac{2n}{r-l} & 0 & \frac{r+l}{r-l} & 0 \\ 0 & \frac{2n}{t-b} & \frac{t+b}{t-b} & 0 \\
0 & 0 & \frac{-(f+n)}{f-n} & \frac{-2fn}{f-n} \\ 0 & 0 & -1 & 0 \end{pmatrix}$$

**Orthographic** (a box; sizes do not depend on distance):

$$P = \begin{pmatrix} \frac{2}{r-l} & 0 & 0 & -\frac{r+l}{r-l} \\ 0 & \frac{2}{t-b} & 0 & -\frac{t+b}{t-b} \\
0 & 0 & \frac{-2}{f-n} & -\frac{f+n}{f-n} \\ 0 & 0 & 0 & 1 \end{pmatrix}$$

NDC $[-1, 1]^3$ maps to the window by the viewport: $x_w = (x_{ndc} + 1)\,w/2$,
$y_w = (y_{ndc} + 1)\,h/2$, depth $z_w = (z_{ndc} + 1)/2$.

**Depth precision**: with perspective, $z_{ndc} = \frac{f+n}{f-n} - \frac{2fn}{(f-n)\,d}$ for
eye depth $d$ — hyperbolic, so most of the depth range is spent close to the near plane. The
plot *depth precision* shows the window depth $z_w = (z_{ndc} + 1)/2$ that the depth buffer
stores against $d$, with $n$ and $f$ marked. Push `near` towards 0 and watch the curve become a
step.
"""

    schema = Schema((
        Choice("mode", "perspective", "Perspective (frustum) or orthographic (box) projection",
               choices=("perspective", "orthographic"), group="projection"),
        Choice("frustum", "planes", "Give the frustum as l, r, b, t planes, or as fov and aspect",
               choices=("planes", "fov"), group="projection"),
        Float("left", -0.6, "l: left edge of the near plane (eye space)", lo=-10, hi=10, step=0.01,
              group="projection", when=_PLANES),
        Float("right", 0.6, "r: right edge of the near plane", lo=-10, hi=10, step=0.01, group="projection",
              when=_PLANES),
        Float("bottom", -0.4, "b: bottom edge of the near plane", lo=-10, hi=10, step=0.01, group="projection",
              when=_PLANES),
        Float("top", 0.4, "t: top edge of the near plane", lo=-10, hi=10, step=0.01, group="projection",
              when=_PLANES),
        Float("near", 1.0, "n: distance to the near plane (> 0)", lo=0.01, hi=50, step=0.01, log=True,
              group="projection"),
        Float("far", 7.0, "f: distance to the far plane (> n)", lo=0.05, hi=200, step=0.1, log=True,
              group="projection"),
        Float("fov", 45.0, "Vertical field of view when frustum=fov", lo=5, hi=170, unit="deg",
              group="projection", when=_FOV),
        Float("aspect", 1.5, "Width / height of the near plane when frustum=fov", lo=0.2, hi=5,
              group="projection", when=_FOV),
        Vec("eye", (4.0, 2.5, 5.0), "Camera position (world)", dim=3, lo=-50, hi=50, group="camera"),
        Vec("target", (0.0, 0.5, 0.0), "Point the camera looks at (world)", dim=3, lo=-50, hi=50, group="camera"),
        Vec("up", (0.0, 1.0, 0.0), "Up direction for look_at", dim=3, lo=-1, hi=1, group="camera"),
        Vec("model_translate", (0.0, 0.0, 0.0), "Model matrix: translation of the scene", dim=3, lo=-10,
            hi=10, group="model"),
        Float("model_yaw", 0.0, "Model matrix: rotation of the scene about y", lo=-180, hi=180, unit="deg",
              group="model"),
        Vec("point", (0.5, 1.0, 0.5), "The point followed through the pipeline (local coordinates)", dim=3,
            lo=-5, hi=5, group="model"),
        Bool("show_frustum", True, "Draw the studied camera's frustum in the world view", group="view"),
        Bool("show_depth_plot", True, "Plot window depth against eye distance for this near/far", group="view"),
    ))

    stories = {
        "tour": Story("From perspective to orthographic", (
            Step("A symmetric frustum: l = -r, b = -t. 'What the camera sees' is this camera's picture.", {}),
            Step("Off-centre frustum (r + l ≠ 0): the third column shifts the image — a "
                 "shifted lens, as in stereo or tiled displays.",
                 {"left": -0.2, "right": 1.0, "bottom": -0.1, "top": 0.7}),
            Step("The same frustum from fov and aspect: t = n tan(fov/2), r = t·aspect.",
                 {"frustum": "fov", "fov": 40.0, "aspect": 1.5}),
            Step("Same field of view, tiny near plane: depth precision is wasted, the window depth "
                 "jumps to ~1 right after n (the depth precision plot).",
                 {"frustum": "fov", "fov": 40.0, "aspect": 1.5, "near": 0.05, "far": 100.0}),
            Step("Orthographic: a box instead of a frustum; size no longer shrinks with distance.",
                 {"mode": "orthographic", "left": -2.5, "right": 2.5, "bottom": -1.6, "top": 1.6,
                  "near": 1.0, "far": 12.0}),
        )),
    }

    @classmethod
    def validate(cls, values: Values) -> None:
        """Cross-parameter rules the ranges alone cannot state."""
        if values.far <= values.near:
            raise ParamError(f"far ({values.far:g}) must be greater than near ({values.near:g})")
        if values.frustum == "planes":
            if values.right <= values.left:
                raise ParamError(f"right ({values.right:g}) must be greater than left ({values.left:g})")
            if values.top <= values.bottom:
                raise ParamError(f"top ({values.top:g}) must be greater than bottom ({values.bottom:g})")
        e, t = np.asarray(values.eye), np.asarray(values.target)
        if np.linalg.norm(e - t) < 1e-6:
            raise ParamError("eye and target coincide: the view direction is undefined")
        if np.linalg.norm(np.cross(values.up, e - t)) < 1e-6:
            raise ParamError("up is parallel to the view direction (or zero): look_at is undefined")

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.scene_prog = gl.program("projection/scene.vert", "projection/scene.frag")
        tris = np.vstack([cube_triangles(*c) for c in SCENE_CUBES])
        self.scene_vbo = gl.buffer(tris)
        self.scene_vao = gl.vertex_array(self.scene_prog, [(self.scene_vbo, "3f 3f 3f", "in_position",
                                                            "in_normal", "in_color")])
        self.frustum_prog = gl.program("projection/frustum.vert", "common/thick_lines.geom", "common/thick_lines.frag")
        segs = np.array([[NDC_CORNERS[a], NDC_CORNERS[b]] for a, b in FRUSTUM_EDGES]).reshape(-1, 3)
        colors = np.tile(np.array([1.0, 0.85, 0.2, 1.0]), (len(segs), 1))
        colors[16:] = (1.0, 0.6, 0.15, 1.0)  # edges along depth
        self.frustum_vbo = gl.buffer(np.hstack([segs, colors]).astype("f4"))
        self.frustum_vao = gl.vertex_array(self.frustum_prog, [(self.frustum_vbo, "3f 4f", "in_position",
                                                                "in_color")])
        self.marker_prog = gl.program("projection/marker.vert", "projection/marker.frag")
        self.marker_vbo = gl.buffer(reserve=64 * 16, dynamic=True)
        self.marker_vao = gl.vertex_array(self.marker_prog, [(self.marker_vbo, "3f 1f", "in_position", "in_id")])
        self.capture_prog = gl.program("projection/capture.vert", varyings=["out_clip"])
        self.capture_vbo = gl.buffer(reserve=4096 * 12, dynamic=True)
        self.capture_vao = gl.vertex_array(self.capture_prog, [(self.capture_vbo, "3f", "in_position")])
        self.plot_prog = gl.program("projection/depth_plot.vert", "common/thick_lines.geom", "common/thick_lines.frag")
        self.plot_vbo = gl.buffer(np.linspace(0, 1, 256).astype("f4"))
        self.plot_vao = gl.vertex_array(self.plot_prog, [(self.plot_vbo, "1f", "in_t")])
        self.lines = Lines(gl)
        self.dots = Dots(gl)
        self.labels = Labels(gl)
        self.grid = grid_lines(3.0, 0.5)

    def _study_uniforms(self) -> dict[str, Any]:
        v = self.values
        near, far = v.near, max(v.far, v.near * 1.0001)  # keep the shader finite while sliders cross
        return {
            "u_mode": 1 if v.mode == "orthographic" else 0,
            "u_from_fov": 1 if v.frustum == "fov" else 0,
            "u_lrbt": (v.left, v.right if v.right > v.left else v.left + 1e-3,
                       v.bottom, v.top if v.top > v.bottom else v.bottom + 1e-3),
            "u_near_far": (near, far),
            "u_fov": v.fov, "u_aspect": v.aspect,
            "u_eye": v.eye, "u_target": v.target, "u_up": v.up,
            "u_model_translate": v.model_translate, "u_model_yaw": v.model_yaw,
        }

    def _set_study(self, *programs) -> None:
        u = self._study_uniforms()
        for p in programs:
            p.set(**u)

    def render(self, frame: Frame) -> None:
        ctx = self.ctx
        x0, y0, w, h = frame.rect  # the 3D view: the whole target headless, between panels in the window
        self._set_study(self.scene_prog, self.frustum_prog, self.marker_prog, self.plot_prog)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.PROGRAM_POINT_SIZE)

        labels = self.labels.begin(frame)
        # a thumbnail (the goldens' 192×108) shows the bare picture: words at a readable size would cover it
        self.labels.enabled = self.labels.enabled and frame.rect[3] >= MIN_LABELLED_HEIGHT
        fh = frame.rect[3]  # one text size for every sub-view of this frame
        title_h = labels.size("what the camera sees", labels.px(frame.rect, 1.15))[1] + 4 if labels.enabled else 0
        world_vp, side, inset_area, plot_area = view_layout((x0, y0, w, h), self.values.show_depth_plot)
        ww, wh = world_vp[2], world_vp[3]
        frame.clear(world_vp, (0.11, 0.12, 0.15))
        vp = frame.camera.projection(ww / max(wh, 1)) @ frame.camera.view()
        self.scene_prog.set(u_world_view_proj=vp, u_study=0)
        self.scene_vao.render()
        self.lines.draw(vp, self.grid, (0.3, 0.32, 0.38, 1.0))
        axes = np.array([[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 1, 0], [0, 0, 0], [0, 0, 1]], dtype=np.float64)
        self.lines.draw(vp, axes, np.array([[1, .3, .3, 1]] * 2 + [[.3, 1, .3, 1]] * 2 + [[.4, .5, 1, 1]] * 2))
        m = study_matrices(self.values)
        world_point = (m["model"] @ np.append(self.values.point, 1.0))[:3]
        if self.values.show_frustum:
            # 2 px at 540 px high, scaled with the view so it reads on a projector and in a thumbnail
            self.frustum_prog.set(u_world_view_proj=vp, u_viewport=(float(ww), float(wh)), u_width=2.0 * h / 540)
            self.frustum_vao.render(moderngl.LINES)
            self.lines.draw(vp, np.array([self.values.eye, world_point]), (1.0, 0.85, 0.1, 0.9))
            self.dots.draw(vp, np.array([self.values.eye]), (1.0, 1.0, 1.0, 1.0), 12.0 * h / 540)
        self.dots.draw(vp, np.array([world_point]), (1.0, 0.85, 0.1, 1.0), 13.0 * h / 540)

        labels.title(sized(world_vp, fh), "world view", "the studied camera's frustum and the followed point")

        # inset: what the studied camera sees, with its own aspect ratio, centred in its area under
        # its title
        inset = inset_rect(self.values, inset_area, title_h)
        frame.clear(side, (0.06, 0.06, 0.08))
        frame.clear(inset, (0.16, 0.17, 0.21))
        self.scene_prog.set(u_study=1)
        self.scene_vao.render()
        study_vp = m["projection"] @ m["view"]  # the grid is scenery: CPU matrices are fine for it
        self.lines.draw(study_vp, self.grid, (0.3, 0.32, 0.38, 1.0))
        self.marker_prog.set(u_encode_id=0, u_point_size=11.0)
        self.marker_vbo.write(np.array([[*self.values.point, 0.0]], dtype="f4").tobytes())
        ctx.disable(moderngl.DEPTH_TEST)
        self.marker_vao.render(moderngl.POINTS, vertices=1)
        inset_title = "what the camera sees"
        if labels.enabled and labels.size(inset_title, labels.px(sized(inset_area, fh), 1.15))[0] > inset_area[2] - 8:
            inset_title = "camera's view"  # a narrow inset (the tall layout): the short name
        labels.title(sized(inset_area, fh), inset_title)
        ctx.viewport = (x0, y0, w, h)

        if self.values.show_depth_plot:
            self._depth_plot(frame, plot_area, title_h)
        ctx.viewport = (x0, y0, w, h)

    def _depth_plot(self, frame: Frame, area: Rect, title_h: int) -> None:
        """Window depth z_w = (z_ndc + 1) / 2 (what the depth buffer stores) against eye distance d
        in [0, far], n and f marked; the title, ticks and axis names take the margins of ``area``."""
        labels = self.labels
        n, far = self.values.near, max(self.values.far, self.values.near * 1.0001)
        plot_area = area
        area = sized(area, frame.rect[3])  # words at the frame's size
        px = labels.px(area, 0.85)  # the tick size axes() uses
        line = labels.size("0", px)[1] if labels.enabled else 2  # labels off: only a small margin
        left = labels.size("0.75", px)[0] + 6 if labels.enabled else 8
        rect = plot_rect(plot_area, frame.rect[3], title_h, line, left)
        if rect[2] < 8 or rect[3] < 8:  # tiny frames: no plot
            return
        xlim, ylim = plot_limits(self.values)
        self.ctx.viewport = rect
        plot = ortho_2d(*xlim, *ylim)
        frame_lines = np.array([[0, 0, 0], [far, 0, 0], [0, 0, 0], [0, 1, 0],
                                [0, 1, 0], [far, 1, 0], [0, 0.5, 0], [far, 0.5, 0],
                                [n, 0, 0], [n, 1, 0], [far, 0, 0], [far, 1, 0]], dtype=np.float64)
        colors = np.array([[.6, .6, .65, 1]] * 4 + [[.3, .3, .35, 1]] * 4 + [[1, .85, .2, 1]] * 2
                          + [[1, .6, .15, 1]] * 2)
        self.lines.draw(plot, frame_lines, colors)
        self.plot_prog.set(u_plot=plot, u_viewport=(float(rect[2]), float(rect[3])),
                           u_width=2.0 * frame.rect[3] / 540)
        self.plot_vao.render(moderngl.LINE_STRIP)
        labels.title(area, "depth precision")
        xlabel = "eye distance d (world units)"
        narrow = labels.size(xlabel, px)[0] / 2 > area[0] + area[2] - (rect[0] + rect[2] / 2) - 2
        if narrow:  # a narrow plot (tall layout): the short names
            xlabel = "eye distance d"
        labels.axes(area, rect, xlim, ylim, xlabel, "window depth z_w", yticks=(0.0, 0.5, 1.0))
        # the n and f lines named in the bottom-right corner, which the curve never reaches (it is
        # near 1 at f for both projections)
        corner = sized((rect[0], rect[1], rect[2], 2 * line + 16), frame.rect[3])
        near_name, far_name = ("", "") if narrow else ("near plane ", "far plane ")
        labels.legend(corner, [(f"{near_name}n = {n:g}", (1.0, 0.85, 0.2)),
                               (f"{far_name}f = {far:g}", (1.0, 0.6, 0.15))], corner="tr")

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The point under ``pixel`` through local → world → view → clip → NDC → window, and its colour."""
        from demos.projection.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """The matrices and the followed point at every stage, window coordinates in a ``size`` view."""
        try:
            self.validate(self.values)
        except ParamError as exc:
            return {"error": str(exc)}
        m = study_matrices(self.values)
        stages = pipeline(self.values.point, m["model"], m["view"], m["projection"], size)
        return {"matrices": m, "stages": {k: v[0] for k, v in stages.items()}}

    # --- checks: GPU sides ---------------------------------------------------------------------
    def displayed_frame(self, run: CheckRun) -> dict[str, np.ndarray]:
        """The frame as the window draws it: this demo's ``render`` into a sub-view offset by
        ``OFFSET`` px inside a larger framebuffer (the window's view sits between its panels), no
        labels. Returns the inset and the depth plot's rectangle, top row first, RGB uint8."""
        w, h = run.size
        ox, oy = OFFSET
        img = render_in_view(self.ctx, self, run.size, OFFSET)  # top row first

        def crop(rect: Rect) -> np.ndarray:
            x, y, rw, rh = rect
            return img[h - (y - oy) - rh:h - (y - oy), x - ox:x - ox + rw]

        world, _side, inset_area, plot_area = view_layout((ox, oy, w, h), self.values.show_depth_plot)
        return {"world": crop(world), "inset": crop(inset_rect(self.values, inset_area)),
                "plot": crop(plot_rect(plot_area, h))}

    def world_pixels(self, run: CheckRun) -> np.ndarray:
        """The world view of the displayed frame: the scene through the orbit camera, the frustum."""
        return self.displayed_frame(run)["world"]

    def inset_pixels(self, run: CheckRun) -> np.ndarray:
        """The inset "what the camera sees" of the displayed frame (scene.vert with u_study = 1)."""
        return self.displayed_frame(run)["inset"]

    def plot_pixels(self, run: CheckRun) -> np.ndarray:
        """The depth-precision plot's axes rectangle of the displayed frame (depth_plot.vert)."""
        return self.displayed_frame(run)["plot"]

    def capture_clip(self, run: CheckRun) -> np.ndarray:
        """Clip positions of the scene's vertices, computed in GLSL, captured by transform feedback."""
        pts = check_points()
        self._set_study(self.capture_prog)
        self.capture_vbo.write(pts.astype("f4").tobytes())
        return capture(self.capture_vao, len(pts), 4)

    def marker_centroids(self, run: CheckRun) -> np.ndarray:
        """Render a round marker per point into an id image and return each marker's pixel centroid
        (window pixels, bottom-left origin), ``(k, 2)`` float64."""
        pts = MARKER_POINTS[visible_markers(run.values, run.size)]
        w, h = run.size
        with self.gl.offscreen((w, h), depth=False) as target:
            self.ctx.enable(moderngl.PROGRAM_POINT_SIZE)
            self.ctx.disable(moderngl.DEPTH_TEST)
            self._set_study(self.marker_prog)
            self.marker_prog.set(u_encode_id=1, u_point_size=15.0)
            self.marker_vbo.write(np.hstack([pts, np.arange(len(pts))[:, None]]).astype("f4").tobytes())
            self.marker_vao.render(moderngl.POINTS, vertices=len(pts))
            img = target.read(components=4)  # top row first
        out = np.full((len(pts), 2), np.nan)
        rows, cols = np.nonzero(img[..., 0])
        labels = img[rows, cols, 0].astype(int) - 1
        for k in range(len(pts)):
            sel = labels == k
            if sel.any():  # row r (from the top) covers window y in [h - r - 1, h - r]
                out[k] = (cols[sel].mean() + 0.5, h - (rows[sel].mean() + 0.5))
        return out


DEMO = ProjectionDemo
