"""Shadow mapping: depth from the light, then a depth comparison per fragment (lecture 6, with 5).

Pass 1 renders the scene from the light (orthographic box for a directional light, perspective
frustum for a spot light) into a depth texture; pass 2 renders it from the orbit camera and
compares each fragment's light-space depth with the map. The inset "shadow map, light's view"
(top right, with a colour bar of the depth it shows) shows the map; the light's frustum is drawn
in the scene.

CPU references: :mod:`demos.shadow_mapping.reference` (the same algorithm through the shared
rasteriser, and the exact answer by shadow rays with Möller–Trumbore).
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.shadow_mapping.checks import CHECKS, PETER_PANNING_BIAS, check_camera
from demos.shadow_mapping.frame import BACKGROUND, BORDER, PANEL, depth_range, frustum_segments, inset_rects, inset_side
from demos.shadow_mapping.light import SPOT_LIGHT, Light, light_of
from demos.shadow_mapping.scene import CAMERA, Scene, build_scene
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Step, Story
from viewer.draw import Dots, Lines, ThickLines
from viewer.labels import Labels, text_px, tick_text
from viewer.params import Bool, Choice, Float, Int, ParamError, Schema, Values, Vec

MIN_LABELLED_HEIGHT = 200  # px: views shorter than this get no labels
MAP_SIZES = ("64", "128", "256", "512", "1024", "2048")

MAP_TITLE = "shadow map, light's view"
Rect = tuple[int, int, int, int]


def sized(rect: Rect, h: int) -> Rect:
    """``rect`` with the same top-left corner and height ``h`` (Labels sizes text by a rect's height:
    the words of the small inset get the whole frame's size)."""
    return (rect[0], rect[1] + rect[3] - h, rect[2], h)




class ShadowMappingDemo(Demo):
    id = "shadow_mapping"
    title = "Shadow mapping"
    section = "6. Illumination"  # shadow mapping; the shadow rays it is checked against are in 5. Ray-based graphics
    topics = ("shadow", "shadow mapping", "depth map", "shadow acne", "peter-panning", "slope-scaled bias",
              "percentage-closer filtering", "shadow rays", "ray-triangle intersection")
    uses_camera = True
    camera_defaults = CAMERA
    checks = CHECKS
    notes = r"""
**Shadow**: the absence of light due to occlusion — a point is in shadow when the light's rays
do not reach it because another object is in the way.

**Shadow rays** (section 5): from each visible point $p$ cast $r(t) = p + t\,L$ towards the light;
if it hits anything before the light, $p$ is in shadow. For a triangle, Möller–Trumbore solves
$o + t d = (1-b_1-b_2)p_0 + b_1 p_1 + b_2 p_2$ by Cramer's rule with $e_1 = p_1 - p_0$,
$e_2 = p_2 - p_0$, $s = o - p_0$:

$$\begin{bmatrix} t \\ b_1 \\ b_2 \end{bmatrix} = \frac{1}{(d \times e_2)\cdot e_1}
\begin{bmatrix} (s \times e_1)\cdot e_2 \\ (d \times e_2)\cdot s \\ (s \times e_1)\cdot d \end{bmatrix},
\quad b_1, b_2 \ge 0,\ b_1 + b_2 \le 1.$$

This is the exact answer the checks compare against — but it costs a ray per pixel.

**Shadow mapping** (section 6): *render the scene from the light's point of view and store the
depth in a texture*; everything the light sees is lit, everything it cannot see is in shadow.

1. Pass 1: depth from the light. Directional light → orthographic box; spot light →
   perspective frustum (drawn in yellow in the scene; the inset *shadow map, light's view*
   shows the map, its colour bar the depth from the light; navy: no surface, the far plane).
2. Pass 2: for each fragment, $p_L = P_L B_L p$ gives the texel $\lfloor uv \cdot res \rfloor$
   with $uv = (p_L.xy / p_L.w + 1)/2$ and the depth $z = -(B_L p)_z$. It is lit when
   $z - \text{bias} \le z_{map}$ (both as distances along the light's axis, in scene units).

**Bias.** A texel of world size $\Delta$ covers a patch of surface whose light depth varies
by about $\Delta\tan\theta$, $\cos\theta = N\cdot L$. Without a bias, the deeper half of each
patch lies behind the depth its texel stored: *shadow acne*. Too much bias lets light leak
under objects, which seem to float: *peter-panning*. This demo uses a slope-scaled bias counted
in texels,

$$\text{bias} = b_{const} + b_{slope}\,(k + 1)\,\Delta\,\tan\theta,\qquad
\tan\theta = \frac{\sqrt{1 - c^2}}{\max(c, 0.2)},\ c = \operatorname{clamp}(N\cdot L, 0, 1),$$

with $\Delta = 2\,\text{extent}/res$ (box) or $\Delta = 2 z \tan(\text{fov}/2)/res$ (frustum),
and $k$ the PCF radius (a tap $k$ texels away sees the surface $k$ texels farther on).
$b_{slope} \approx 1$ removes acne at any resolution; $b_{const}$ is in scene units.

**Aliasing** — a texel of the map covers many pixels: jagged shadow edges. Raise the
resolution, or filter: **PCF** (percentage-closer filtering) averages the *comparison* over
$(2k+1)^2$ neighbouring texels (`pcf = 1`: 3×3, `pcf = 2`: 5×5), which softens the edge.
"""

    schema = Schema((
        Choice("light", "directional", "Directional light (orthographic light projection) or spot light "
               "(perspective light projection)", choices=("directional", "spot"), group="light"),
        Vec("light_position", (-4.5, 6.5, 4.0), "Where the light's camera sits (world)", dim=3, lo=-20,
            hi=20, group="light"),
        Vec("light_target", (0.0, 0.0, 0.0), "Where the light's camera looks (world)", dim=3, lo=-20,
            hi=20, group="light"),
        Float("light_near", 2.0, "Near plane of the light's projection (distance along its axis)",
              lo=0.05, hi=50, step=0.05, log=True, group="light"),
        Float("light_far", 16.0, "Far plane of the light's projection (> near)", lo=0.1, hi=200, step=0.1,
              log=True, group="light"),
        Float("light_extent", 6.0, "Directional light: half side of the orthographic box", lo=0.5, hi=20,
              step=0.05, group="light", when={"light": "directional"}),
        Float("spot_fov", 70.0, "Spot light: opening angle of its frustum", lo=10, hi=150, unit="deg",
              group="light", when={"light": "spot"}),
        Choice("map_size", "1024", "Shadow-map resolution (texels per side)", choices=MAP_SIZES,
               group="shadow map"),
        # the shadow test is the only reader of the bias and the PCF kernel (the inset shows raw depth)
        Float("bias_constant", 0.005, "Constant depth bias b_const", lo=0.0, hi=1.0, step=0.001,
              unit="scene units", group="shadow map", when={"shadows": True}),
        Float("bias_slope", 1.5, "Slope-scaled bias b_slope, times (pcf + 1)·texel size·tan θ", lo=0.0,
              hi=5.0, step=0.05, unit="texels", group="shadow map", when={"shadows": True}),
        Int("pcf", 1, "Percentage-closer filtering: 0 = one tap, 1 = 3×3, 2 = 5×5", lo=0, hi=2,
            group="shadow map", when={"shadows": True}),
        Bool("shadows", True, "Apply the shadow test (off: every point is lit)", group="view"),
        Bool("show_frustum", True, "Draw the light's frustum (box) in the scene", group="view"),
        Bool("show_map", True, "Show the light's depth map in an inset", group="view"),
    ))

    stories = {
        "artifacts": Story("Shadow acne, peter-panning, aliasing — and their fixes", (
            Step("Shadow acne: with zero bias each texel stores the depth of one point of its patch of "
                 "surface; the deeper half of the patch then shadows itself — stripes and moiré on every "
                 "lit surface, worst where the light grazes.",
                 {"bias_constant": 0.0, "bias_slope": 0.0, "pcf": 0, "map_size": "1024"}),
            Step("Peter-panning: a big constant bias (0.7) removes the acne, but now shadows start too "
                 "far from their objects — light leaks under the pillar and eats into the ring's shadow; "
                 "the objects seem to float.",
                 {"bias_constant": PETER_PANNING_BIAS, "bias_slope": 0.0, "pcf": 0, "map_size": "1024"}),
            Step("Aliasing: a 128×128 map — one texel covers several pixels, so shadow edges become "
                 "staircases (the inset shows how coarse the map is).",
                 {"bias_constant": 0.005, "bias_slope": 1.5, "pcf": 0, "map_size": "128"}),
            Step("Fix 1 — slope-scaled bias at 1024: a tiny constant plus b_slope·Δ·tan θ gives grazing "
                 "surfaces the bias they need and flat-on ones almost none: no acne, and the shadows "
                 "touch their objects again.",
                 {"bias_constant": 0.005, "bias_slope": 1.5, "pcf": 0, "map_size": "1024"}),
            Step("Fix 2 — PCF: average the comparison over 5×5 texels; even a 256×256 map gets soft "
                 "edges instead of staircases (the slope bias grows with the kernel: k + 1 = 3).",
                 {"bias_constant": 0.005, "bias_slope": 1.5, "pcf": 2, "map_size": "256"}),
            Step("Fix 3 — resolution: 2048×2048 with 3×3 PCF: crisp, smooth edges and contact shadows.",
                 {"bias_constant": 0.005, "bias_slope": 1.5, "pcf": 1, "map_size": "2048"}),
        )),
        "spot": Story("A spot light: perspective shadow maps", (
            Step("A spot light is a camera with a perspective frustum: its rays spread from one point, "
                 "so a shadow grows with its distance from the occluder; outside the cone there is no light.",
                 SPOT_LIGHT | {"map_size": "1024", "pcf": 1}),
            Step("Texels grow with the distance from the light (Δ = 2 z tan(fov/2) / res): with a 256 map "
                 "the far shadows are blockier than the near ones.",
                 SPOT_LIGHT | {"map_size": "256", "pcf": 0}),
            Step("Bring the light closer and widen the cone: the shadows stretch (perspective), and the "
                 "same map spreads over a larger area.",
                 SPOT_LIGHT | {"light_position": (-1.5, 3.2, 1.8), "spot_fov": 110.0, "light_near": 0.5,
                               "map_size": "1024", "pcf": 1}),
        )),
    }

    @classmethod
    def validate(cls, values: Values) -> None:
        """Cross-parameter rules the ranges alone cannot state."""
        if values.light_far <= values.light_near:
            raise ParamError(f"light_far ({values.light_far:g}) must be greater than light_near "
                             f"({values.light_near:g}): the light's depth range would be empty")
        if np.linalg.norm(np.subtract(values.light_position, values.light_target)) < 1e-4:
            raise ParamError("light_position and light_target coincide: the light's viewing direction "
                             "is undefined")

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.scene: Scene = build_scene()
        self.depth_prog = gl.program("shadow_mapping/depth.vert", "shadow_mapping/depth.frag")
        self.scene_prog = gl.program("shadow_mapping/scene.vert", "shadow_mapping/scene.frag")
        self.mask_prog = gl.program("shadow_mapping/scene.vert", "shadow_mapping/mask.frag")
        self.inset_prog = gl.program("shadow_mapping/inset.vert", "shadow_mapping/inset.frag")
        self.vbo = gl.buffer(self.scene.vertex_data())
        self.ibo = gl.buffer(self.scene.triangles.astype("i4"))
        layout = [(self.vbo, "3f 3f 3f", "in_position", "in_normal", "in_color")]
        self.depth_vao = gl.vertex_array(self.depth_prog, layout, self.ibo)
        self.scene_vao = gl.vertex_array(self.scene_prog, layout, self.ibo)
        self.mask_vao = gl.vertex_array(self.mask_prog, layout, self.ibo)
        self.inset_vao = gl.vertex_array(self.inset_prog, [])
        self.lines = Lines(gl)
        self.thick = ThickLines(gl)
        self.dots = Dots(gl)
        self.labels = Labels(gl)
        self.map_texture: moderngl.Texture | None = None
        self.map_fbo: moderngl.Framebuffer | None = None
        self._map_res = 0
        self._inset: tuple[tuple[int, int], Rect, Rect] | None = None  # the last frame's inset (_draw_inset)

    def _ensure_map(self, res: int) -> None:
        """(Re)create the depth texture and its framebuffer when the resolution changes."""
        if self._map_res == res:
            return
        if self.map_fbo is not None:
            self.gl.release(self.map_fbo)
            self.gl.release(self.map_texture)
        tex = self.gl.depth_texture((res, res))
        tex.compare_func = ""  # sample raw depths: the comparison is written in shadow.glsl
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        tex.repeat_x = tex.repeat_y = False
        self.map_texture, self.map_fbo, self._map_res = tex, self.gl.framebuffer(depth_attachment=tex), res

    def _uniforms(self) -> dict[str, Any]:
        """The light and shadow-test uniforms, shared by every program (``set_shared``: each takes the
        ones it declares; the depth pass only needs the light's camera)."""
        v = self.values
        return light_of(v).uniforms() | {"u_bias_constant": v.bias_constant, "u_bias_slope": v.bias_slope,
                                         "u_pcf": int(v.pcf), "u_shadows": bool(v.shadows),
                                         "u_ground_half": self.scene.ground_half}

    def render_depth_map(self) -> None:
        """Pass 1: the scene's depth from the light into ``map_texture`` (both faces, no colour)."""
        res = int(self.values.map_size)
        self._ensure_map(res)
        self.depth_prog.set_shared(**self._uniforms())
        self.map_fbo.use()
        self.ctx.viewport = (0, 0, res, res)
        self.map_fbo.clear(depth=1.0)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.disable(moderngl.CULL_FACE)
        self.depth_vao.render()

    def render(self, frame: Frame) -> None:
        ctx = self.ctx
        w, h = frame.view_size
        x0, y0 = (frame.viewport or (0, 0, w, h))[:2]
        self.render_depth_map()
        frame.use()
        rect = (x0, y0, w, h)
        frame.clear(rect, BACKGROUND)
        self._inset = None
        ctx.enable(moderngl.DEPTH_TEST)
        view_proj = frame.camera.projection(w / max(h, 1)) @ frame.camera.view()
        self.map_texture.use(location=0)
        self.scene_prog.set_shared(**self._uniforms()).set(u_view_proj=view_proj, u_shadow_map=0)
        self.scene_vao.render()
        light = light_of(self.values)
        if self.values.show_frustum:
            self._draw_light(view_proj, light)
        labels = self.labels.begin(frame)
        # a thumbnail (the goldens' 192×108) shows the bare picture: words at a readable size would cover it
        self.labels.enabled = self.labels.enabled and frame.rect[3] >= MIN_LABELLED_HEIGHT
        self._light_label(rect, view_proj, light)
        side = inset_side(w, h)
        title_rect = rect
        if self.values.show_map and side >= 16:
            panel = self._draw_inset(frame, rect, side, light)
            title = labels.size("camera's view", labels.px(rect, 1.15))[0]
            if panel[0] - x0 < title + 16:  # a narrow view: the title goes under the inset
                title_rect = (x0, y0, w, max(panel[1] - y0 - 4, 1))
            elif panel[0] < x0 + (w + title) / 2 + 8:  # centred in what the inset leaves
                title_rect = (x0, y0, panel[0] - x0, h)
        labels.title(sized(title_rect, h), "camera's view",
                     "shadow test on" if self.values.shadows else "shadow test off (every point lit)")
        ctx.viewport = rect

    def _light_label(self, rect: Rect, view_proj: np.ndarray, light: Light) -> None:
        """"light" beside the light's dot, when the frustum is drawn and the dot is in the view."""
        c = view_proj @ np.append(np.asarray(light.position, dtype=np.float64), 1.0)
        if not self.values.show_frustum or c[3] <= 1e-9:
            return
        x, y = (c[0] / c[3] + 1) / 2 * rect[2], (1 - c[1] / c[3]) / 2 * rect[3]
        if 0 <= x <= rect[2] and 0 <= y <= rect[3]:
            self.labels.text(rect, "light", x + 10, y, anchor="cl")

    def _draw_inset(self, frame: Frame, rect: Rect, side: int, light: Light) -> Rect:
        """The map in the top-right corner: a title band, the map in a yellow frame and a colour bar
        of the depth it shows (grey from the nearest to the farthest scene point); returns the
        panel's rect."""
        ctx, labels = self.ctx, self.labels
        h = rect[3]
        lo, hi = depth_range(light)
        res = int(self.values.map_size)
        subtitle = f"{res}×{res} texels"
        title_px, sub_px = labels.px(rect, 1.15), labels.px(rect, 0.85)
        band = (labels.size(MAP_TITLE, title_px)[1] + labels.size(subtitle, sub_px)[1] + 4) if labels.enabled else 0
        # the colour bar's words at the frame's size (Labels sizes them by the panel's height)
        scale = text_px(h) / text_px(side + 8)
        tick_w = max(labels.size(tick_text(v), sub_px)[0] for v in (lo, hi))
        bar_w = (labels.size("0", sub_px)[1] + sub_px + tick_w + 16) if labels.enabled else 0
        title_w = labels.size(MAP_TITLE, title_px)[0] + 8 if labels.enabled else 0
        panel, border, map_vp = inset_rects(rect, side, band, bar_w, title_w)
        pw = panel[2]
        # for explain: the view's size and (panel, map) relative to the view's bottom-left corner
        self._inset = ((rect[2], rect[3]), *((r[0] - rect[0], r[1] - rect[1], r[2], r[3]) for r in (panel, map_vp)))
        frame.clear(panel, PANEL)
        frame.clear(border, BORDER)
        ctx.viewport = map_vp
        ctx.disable(moderngl.DEPTH_TEST)
        self.map_texture.use(location=0)  # labels drawn before bind their own textures to unit 0
        self.inset_prog.set_shared(**self._uniforms()).set(u_shadow_map=0, u_depth_range=(lo, hi))
        self.inset_vao.render(moderngl.TRIANGLE_STRIP, vertices=4)
        labels.title(sized(panel, h), MAP_TITLE, subtitle)
        if bar_w:
            bar_rect = (border[0] + side + 8, border[1], pw - side - 8, side + 8)
            labels.scale *= scale
            grey = np.repeat(0.15 + 0.85 * np.linspace(0.0, 1.0, 32)[:, None], 3, axis=1)
            name = "depth from the light (scene units)"
            if labels.size(name, labels.px(bar_rect, 0.85))[0] > side - 16:
                name = "depth (scene units)" if labels.size("depth (scene units)", labels.px(bar_rect, 0.85))[0] \
                    <= side - 16 else "depth"
            labels.colorbar((border[0], border[1], pw, side + 8), grey, lo, hi, name)
            labels.scale /= scale
        return panel

    def _draw_light(self, view_proj: np.ndarray, light: Light) -> None:
        """The light's frustum (box) as yellow lines: NDC corners through ``(P_L B_L)^{-1}``."""
        segs = frustum_segments(light).reshape(-1, 3)
        colors = np.tile([1.0, 0.85, 0.2, 1.0], (len(segs), 1))
        colors[16:] = (1.0, 0.6, 0.15, 1.0)  # the edges along the light's axis
        vw, vh = self.ctx.viewport[2:]
        scale = vh / 540  # line widths and dot sizes keep their proportion from thumbnail to 1080p
        self.thick.draw(view_proj, segs, colors, 2.0 * scale, (vw, vh), moderngl.LINES)
        self.thick.draw(view_proj, np.array([light.position, light.target]), (1.0, 0.95, 0.5, 0.9), 1.5 * scale,
                        (vw, vh), moderngl.LINES)
        self.dots.draw(view_proj, np.array([light.position]), (1.0, 1.0, 0.7, 1.0), 14.0 * scale)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """The light's matrices and the map's texel size (for the UI)."""
        try:
            self.validate(self.values)
        except ParamError as exc:
            return {"error": str(exc)}
        light = light_of(self.values)
        view, proj = light.matrices()
        res = int(self.values.map_size)
        if light.kind == "directional":
            texel = 2 * light.extent / res
        else:
            dist = float(np.linalg.norm(np.subtract(light.position, light.target)))
            texel = 2 * dist * np.tan(np.radians(light.fov) / 2) / res
        return {"light_view": view, "light_projection": proj, "texel_size_at_target": texel}

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The camera ray's point, its place in the light's map, the stored depth, the biased comparison
        (each PCF tap), the exact shadow ray and Lambert's colour — or the inset's texel — for ``pixel``."""
        from demos.shadow_mapping.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera, self._inset)

    # --- checks: the GPU side --------------------------------------------------------------------
    def shadow_mask(self, run: CheckRun) -> np.ndarray:
        """The shadow test alone for every pixel of the check camera's view, ``(h, w, 1)`` uint8, top row
        first: 0 background, ``64 + round(191 V)`` on surfaces (``mask.frag``)."""
        self.render_depth_map()
        view, proj = check_camera(run.size)
        with self.gl.offscreen(run.size) as target:
            self.ctx.enable(moderngl.DEPTH_TEST)
            self.map_texture.use(location=0)
            self.mask_prog.set_shared(**self._uniforms()).set(u_view_proj=proj @ view, u_shadow_map=0)
            self.mask_vao.render()
            return target.read(components=1)


DEMO = ShadowMappingDemo
