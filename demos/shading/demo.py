"""The shading demo: flat, Gouraud and Phong shading of the Phong / Blinn–Phong reflection model.

Two views share one orbit camera (``frame.camera``), side by side in a wide view and one above
the other in a tall one, each with its own shading mode and reflection model and titled by them
("Gouraud · Phong model"); lights are points in world space. The GPU lights in GLSL
(``shaders/shading/``) from the same parameters the CPU reference (``reference.py``) reads.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.shading import reference as ref
from demos.shading.checks import CHECKS
from demos.shading.layout import view_rects
from demos.shading.reference import BACKGROUND, CAMERA_DEFAULTS, check_camera
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Step, Story
from viewer.draw import Lines
from viewer.labels import Labels
from viewer.params import Bool, Choice, Color, File, Float, Int, ParamError, Schema, Values, Vec
from viewer.render import render_in_view

MIN_LABELLED_HEIGHT = 200  # px: views shorter than this get no labels
DIVIDER = (0.28, 0.3, 0.36)
OFFSET = (31, 19)  # px: where the displayed-frame check puts the view inside a larger framebuffer
MODE_CODE = {"flat": 0, "gouraud": 1, "phong": 2}
LIGHT_CLEARANCE = 1.05  # meshes are scaled into the unit ball; a light must sit outside it
# Story lights for the 12-segment sphere seen from the home camera, placed along the mirror
# direction of V at a point: a triangle's centre (no vertex sees the highlight) or a vertex.
_MISS_LIGHT = (2.81, 5.09, 0.44)
_VERTEX_LIGHT = (2.63, 4.12, 3.40)
MODE_NAMES = {"flat": "Flat", "gouraud": "Gouraud", "phong": "Phong"}
REFLECTION_NAMES = {"phong": "Phong model", "blinn_phong": "Blinn–Phong model"}
MODE_WHERE = {"flat": "lit once per triangle", "gouraud": "lit at the vertices, colours interpolated",
              "phong": "normals interpolated, lit at every pixel"}


def view_title(mode: str, reflection: str) -> str:
    """A view's title: where the model is evaluated, then which model ("Gouraud · Phong model")."""
    return f"{MODE_NAMES[mode]} · {REFLECTION_NAMES[reflection]}"


def sized(rect: tuple[int, int, int, int], h: int) -> tuple[int, int, int, int]:
    """``rect`` with the same top-left corner and height ``h`` (Labels sizes text by a rect's height:
    the titles of stacked views get the whole frame's size)."""
    return (rect[0], rect[1] + rect[3] - h, rect[2], h)


class ShadingDemo(Demo):
    id = "shading"
    title = "Gouraud versus Phong shading"
    section = "6. Illumination"
    topics = ("Phong reflection model", "Blinn–Phong", "flat shading", "Gouraud shading", "Phong shading",
              "ambient, diffuse and specular terms", "point lights")
    uses_camera = True
    camera_defaults = CAMERA_DEFAULTS
    checks = CHECKS
    notes = r"""
**Phong reflection** at a point with unit normal $\hat N$, unit direction $\hat V$ to the viewer
and $\hat L_m$ to light $m$:

$$I_p = k_a\, i_a + \sum_{m \in \text{lights}} \left( k_d\, (\hat L_m \cdot \hat N)\, i_{m,d}
      + k_s\, (\hat R_m \cdot \hat V)^{\alpha}\, i_{m,s} \right),\qquad
  \hat R_m = 2 (\hat L_m \cdot \hat N)\,\hat N - \hat L_m$$

Ambient (constant), diffuse (Lambert: brightest facing the light) and specular (a highlight
around the mirror direction; larger $\alpha$ = smaller, sharper highlight). Here $k_a$ and
$k_d$ are multiplied by the base colour, each light's colour is its $i_d$ and $i_s$, and a
light below the surface ($\hat L \cdot \hat N \le 0$) adds nothing.

**Blinn–Phong** replaces the mirror term with the halfway vector:

$$H = \frac{L + V}{\lVert L + V \rVert}, \qquad (N \cdot H)^{\alpha'} \;\text{replaces}\; (R \cdot V)^{\alpha}$$

The angle between $N$ and $H$ is about half the angle between $R$ and $V$, so $\alpha' \approx 4\alpha$
gives a highlight of about the same size.

**Where the model is evaluated**

- *flat*: once per triangle (its centroid and its own normal) — facets show;
- *Gouraud*: at the vertices, colours interpolated across each triangle — a highlight smaller
  than a triangle is missed, or smeared into the triangle's shape, depending on where the
  vertices fall;
- *Phong*: normals interpolated, normalised and lit at every pixel — the highlight is round
  at any tessellation.

With finer tessellation Gouraud converges to Phong (at the cost of many more vertices).

Each view is titled by its mode and model ("Gouraud · Phong model"); the first view's choices
are `left_mode` and `left_reflection`, the second's `right_mode` and `right_reflection` (side by
side in a wide window, one above the other in a tall one).
"""

    schema = Schema((
        Choice("mesh", "uv_sphere", "Surface: a UV sphere, an icosphere, pyvista's airplane.ply, or your file",
               choices=("uv_sphere", "ico_sphere", "airplane", "file"), group="mesh"),
        File("mesh_file", "", "Your mesh for mesh=file (read with trimesh; centred and scaled into the unit ball)",
             suffixes=(".ply", ".obj", ".stl", ".off", ".glb", ".gltf"), group="mesh", when={"mesh": "file"}),
        Int("tessellation", 16, "UV sphere: segments around (rings = half as many)", lo=3, hi=256, group="mesh",
            when={"mesh": "uv_sphere"}),
        Int("subdivisions", 2, "Icosphere: subdivisions of the icosahedron (20·4^s faces)", lo=0, hi=6,
            group="mesh", when={"mesh": "ico_sphere"}),
        Choice("left_mode", "gouraud",
               "First view (left, or top when stacked): where the model is evaluated (face, vertex, pixel)",
               choices=ref.MODES, group="views"),
        Choice("left_reflection", "phong", "First view: Phong (R·V)^α or Blinn–Phong (N·H)^α'",
               choices=ref.REFLECTIONS, group="views"),
        Choice("right_mode", "phong", "Second view (right, or bottom when stacked): where the model is evaluated",
               choices=ref.MODES, group="views", when={"side_by_side": True}),
        Choice("right_reflection", "phong", "Second view: Phong or Blinn–Phong reflection",
               choices=ref.REFLECTIONS, group="views", when={"side_by_side": True}),
        Bool("side_by_side", True, "Show both views (off: the first view fills the window)", group="views"),
        Float("k_a", 0.12, "k_a: ambient reflection coefficient", lo=0.0, hi=1.0, step=0.01, group="material"),
        Float("k_d", 0.7, "k_d: diffuse reflection coefficient", lo=0.0, hi=1.0, step=0.01, group="material"),
        Float("k_s", 0.6, "k_s: specular reflection coefficient", lo=0.0, hi=1.0, step=0.01, group="material"),
        Float("shininess", 40.0, "α: Phong shininess exponent of (R·V)^α", lo=1.0, hi=512.0, log=True,
              group="material"),
        Float("shininess_blinn", 160.0, "α': Blinn–Phong exponent of (N·H)^α' (≈ 4α matches Phong)", lo=1.0,
              hi=2048.0, log=True, group="material"),
        Color("base_color", (0.82, 0.3, 0.2), "Base colour: k_a and k_d are multiplied by it", group="material"),
        Color("ambient", (0.55, 0.65, 1.0), "i_a: ambient light colour", group="lights"),
        Vec("light1_pos", (3.0, 4.0, 5.0), "Light 1 position (world)", dim=3, lo=-20, hi=20, group="lights"),
        Color("light1_color", (1.0, 1.0, 1.0), "Light 1 colour: its i_d and i_s", group="lights"),
        Vec("light2_pos", (-5.0, 1.0, -1.5), "Light 2 position (world)", dim=3, lo=-20, hi=20, group="lights"),
        Color("light2_color", (0.3, 0.38, 0.6), "Light 2 colour: its i_d and i_s", group="lights"),
        Bool("show_wireframe", False, "Overlay the triangle edges", group="overlays"),
        Bool("show_normals", False, "Overlay the normals used (vertex normals; face normals when flat)",
             group="overlays"),
        Bool("show_lights", True, "Mark the lights' positions", group="overlays"),
    ))

    stories = {
        "gouraud_vs_phong": Story("Gouraud versus Phong: the missed highlight", (
            Step("12 segments, the highlight inside a triangle: Gouraud lights only the vertices, "
                 "none of which sees the highlight, so it is gone. Phong lights every pixel.",
                 {"tessellation": 12, "show_wireframe": True, "light1_pos": _MISS_LIGHT}),
            Step("Move the light so that the mirror direction hits a vertex: now Gouraud shows a highlight, "
                 "smeared over that vertex's triangles into their shape.",
                 {"tessellation": 12, "show_wireframe": True, "light1_pos": _VERTEX_LIGHT}),
            Step("32 segments: the Gouraud highlight shrinks towards Phong's, but its edges still follow "
                 "the triangles.", {"tessellation": 32, "show_wireframe": True, "light1_pos": _VERTEX_LIGHT}),
            Step("128 segments (~100x the triangles of step 1): Gouraud has converged to Phong; per-vertex "
                 "lighting is only as good as the tessellation.", {"tessellation": 128, "light1_pos": _VERTEX_LIGHT}),
            Step("Flat (one colour per face) against Gouraud at 12 segments: interpolating "
                 "colours hides the facets everywhere but the silhouette.",
                 {"tessellation": 12, "left_mode": "flat", "right_mode": "gouraud", "show_normals": True}),
        )),
        "blinn_phong": Story("Phong versus Blinn–Phong", (
            Step("Both per pixel; Phong model (R·V)^α against Blinn–Phong model (N·H)^α' with α' = α = 40: "
                 "the halfway vector's "
                 "angle to N is about half of R's angle to V, so Blinn–Phong's highlight is much wider.",
                 {"left_mode": "phong", "right_reflection": "blinn_phong", "tessellation": 64,
                  "shininess": 40.0, "shininess_blinn": 40.0}),
            Step("α' = 4α = 160: now the two highlights are nearly the same size and shape.",
                 {"left_mode": "phong", "right_reflection": "blinn_phong", "tessellation": 64,
                  "shininess": 40.0, "shininess_blinn": 160.0}),
            Step("A light from behind and a low exponent (α = 2, α' = 8): Phong's (R·V)^α is still large "
                 "where L·N reaches 0, so its rim ends in a hard edge at the terminator; Blinn–Phong's "
                 "(N·H)^α' fades out before it.",
                 {"left_mode": "phong", "right_reflection": "blinn_phong", "tessellation": 64,
                  "shininess": 2.0, "shininess_blinn": 8.0, "k_d": 0.25, "k_s": 0.8,
                  "light1_pos": (-1.0, 3.0, -5.0), "light2_color": (0.0, 0.0, 0.0)}),
        )),
        "terms": Story("The terms of the Phong model", (
            Step("I = k_a i_a: ambient light alone is the same everywhere — no shape at all.",
                 {"side_by_side": False, "left_mode": "phong", "tessellation": 64, "k_a": 0.5, "k_d": 0.0,
                  "k_s": 0.0}),
            Step("+ Σ k_d (L·N) i_d: diffuse (Lambert) light shows the shape; where L·N ≤ 0 only ambient "
                 "remains.", {"side_by_side": False, "left_mode": "phong", "tessellation": 64, "k_s": 0.0}),
            Step("+ Σ k_s (R·V)^α i_s: the specular highlight, white like the light (k_s is not tinted).",
                 {"side_by_side": False, "left_mode": "phong", "tessellation": 64, "show_lights": True}),
            Step("α = 8: a low shininess spreads the highlight over a wide area (a rougher material).",
                 {"side_by_side": False, "left_mode": "phong", "tessellation": 64, "shininess": 8.0}),
            Step("The sum over lights: a warm key light and a blue fill light from the left.",
                 {"side_by_side": False, "left_mode": "phong", "tessellation": 64,
                  "light1_color": (1.0, 0.85, 0.6), "light2_pos": (-4.0, 1.5, 2.5),
                  "light2_color": (0.25, 0.45, 1.0)}),
        )),
        "real_mesh": Story("A real mesh: pyvista's airplane", (
            Step("Gouraud against Phong on airplane.ply: large flat triangles on the wings.",
                 {"mesh": "airplane", "k_s": 0.8, "shininess": 12.0, "light1_pos": (1.5, 5.0, 3.0)}),
            Step("Flat against Phong, triangle edges drawn: flat lights every triangle once, "
                 "at its centroid; Phong's per-pixel normals hide the facets.",
                 {"mesh": "airplane", "left_mode": "flat", "right_mode": "phong", "show_wireframe": True,
                  "k_s": 0.8, "shininess": 12.0, "light1_pos": (1.5, 5.0, 3.0)}),
        )),
    }

    @classmethod
    def validate(cls, values: Values) -> None:
        """A light inside the (normalised) mesh lights only the mesh's inside; mesh=file needs a file."""
        if values.mesh == "file" and not values.mesh_file:
            raise ParamError("mesh=file reads the file named by mesh_file, which is empty "
                             "(e.g. --set mesh=file --set mesh_file=bunny.ply)")
        for name in ("light1_pos", "light2_pos"):
            r = float(np.linalg.norm(values[name]))
            if r < LIGHT_CLEARANCE:
                raise ParamError(f"{name} {tuple(values[name])} is {r:.2f} from the centre: inside the mesh "
                                 f"(which fits in the unit ball); move it beyond {LIGHT_CLEARANCE}")

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        self.prog = self.gl.program("shading/surface.vert", "shading/surface.frag")
        self.lines = Lines(self.gl)
        self.labels = Labels(self.gl)
        self.vbo: moderngl.Buffer | None = None
        self.vao = None
        self.mesh_key: tuple | None = None
        self.mesh: ref.ShadingMesh | None = None
        self._ensure_mesh()

    def _ensure_mesh(self) -> ref.ShadingMesh:
        """(Re)build the vertex buffer when the mesh parameters changed: 3 vertices per triangle."""
        v = self.values
        key = (v.mesh, int(v.tessellation), int(v.subdivisions), v.mesh_file if v.mesh == "file" else "")
        if key == self.mesh_key and self.mesh is not None:
            return self.mesh
        mesh = ref.build_mesh(*key)
        f = mesh.faces.reshape(-1)
        per_face = np.repeat(np.arange(len(mesh.faces)), 3)
        data = np.hstack([mesh.vertices[f], mesh.normals[f], mesh.face_normals[per_face],
                          mesh.centroids[per_face]]).astype("f4")
        if self.vbo is not None:
            self.gl.release(self.vao)
            self.gl.release(self.vbo)
        self.vbo = self.gl.buffer(data)
        self.vao = self.gl.vertex_array(self.prog, [(self.vbo, "3f 3f 3f 3f", "in_position", "in_normal",
                                                     "in_face_normal", "in_centroid")])
        edges = np.unique(np.sort(mesh.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
        self.wire = mesh.vertices[edges]  # (e, 2, 3)
        lengths = np.linalg.norm(self.wire[:, 1] - self.wire[:, 0], axis=1)
        length = min(0.12, 1.2 * float(np.median(lengths)))  # short enough for a fine mesh's detail
        self.vertex_normal_lines = np.stack([mesh.vertices, mesh.vertices + length * mesh.normals], axis=1)
        self.face_normal_lines = np.stack([mesh.centroids, mesh.centroids + length * mesh.face_normals], axis=1)
        self.mesh_key, self.mesh = key, mesh
        return mesh

    def changed(self, names: set[str]) -> None:
        if names & {"mesh", "tessellation", "subdivisions"}:
            self._ensure_mesh()

    def _set_lighting(self, eye: np.ndarray, reflection: str) -> None:
        light = ref.lighting_from_values(self.values)
        self.prog.set(u_eye=np.asarray(eye, dtype=np.float64), u_k_a=light.k_a, u_k_d=light.k_d,
                      u_k_s=light.k_s, u_alpha=light.alpha, u_alpha_blinn=light.alpha_blinn, u_i_a=light.i_a,
                      u_reflection=1 if reflection == "blinn_phong" else 0)
        self.prog.write_array("u_light_pos", light.light_positions)
        self.prog.write_array("u_light_color", light.light_colors)

    def _draw_surface(self, camera: OrbitCamera, size: tuple[int, int], mode: str, reflection: str,
                      offset_fill: bool = False) -> np.ndarray:
        """Draw the mesh into the bound viewport; returns the view-projection matrix used."""
        self._ensure_mesh()
        vp = ref.view_projection(camera, size)
        self._set_lighting(camera.eye, reflection)
        self.prog.set(u_mvp=vp, u_mode=MODE_CODE[mode])
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.depth_func = "<"
        if offset_fill:
            self.ctx.polygon_offset = (1.0, 1.0)  # push the fill back so the wireframe wins the depth test
        self.vao.render(moderngl.TRIANGLES)
        if offset_fill:
            self.ctx.polygon_offset = (0.0, 0.0)
        return vp

    def _draw_overlays(self, vp: np.ndarray, mode: str) -> None:
        v = self.values
        ctx = self.ctx
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        if v.show_wireframe:
            self.lines.draw(vp, self.wire, (0.85, 0.9, 1.0, 0.45))
        if v.show_normals:
            segs = self.face_normal_lines if mode == "flat" else self.vertex_normal_lines
            self.lines.draw(vp, segs, (0.3, 0.95, 0.75, 0.85))
        if v.show_lights:
            ctx.disable(moderngl.DEPTH_TEST)
            ctx.enable(moderngl.PROGRAM_POINT_SIZE)
            pos = np.array([v.light1_pos, v.light2_pos], dtype=np.float64)
            halo = np.array([[*v.light1_color, 1.0], [*v.light2_color, 1.0]])
            self.lines.draw(vp, pos, (0.0, 0.0, 0.0, 1.0), moderngl.POINTS, 10.0)
            self.lines.draw(vp, pos, np.maximum(halo, 0.35), moderngl.POINTS, 7.0)
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)

    def render(self, frame: Frame) -> None:
        v = self.values
        x0, y0, w, h = frame.rect  # the 3D view: the whole target headless, between panels in the window
        views = [(v.left_mode, v.left_reflection)]
        if v.side_by_side:
            views.append((v.right_mode, v.right_reflection))
        frame.clear((x0, y0, w, h), DIVIDER if len(views) > 1 and max(w, h) >= 64 else BACKGROUND)
        labels = self.labels.begin(frame)
        # a thumbnail (the goldens' 192×108) shows the bare picture: words at a readable size would cover it
        self.labels.enabled = self.labels.enabled and frame.rect[3] >= MIN_LABELLED_HEIGHT
        # each view's title takes a band along its top, so it never covers the surface in a short,
        # wide view
        band = (labels.size("Gouraud · Phong model", labels.px(frame.rect, 1.15))[1]
                + labels.size(MODE_WHERE["gouraud"], labels.px(frame.rect, 0.85))[1] + 4) if labels.enabled else 0
        _gap, rects = view_rects((x0, y0, w, h), len(views), band)  # tall: one above the other, first on top
        for (mode, reflection), (rect, view) in zip(views, rects, strict=True):
            frame.clear(rect, BACKGROUND)
            self.ctx.viewport = view
            vp = self._draw_surface(frame.camera, (view[2], view[3]), mode, reflection, v.show_wireframe)
            self._draw_overlays(vp, mode)
            labels.title(sized(rect, h), view_title(mode, reflection), MODE_WHERE[mode])
            if v.show_lights:
                self._light_labels(view, vp, sized(view, h))
        self.ctx.viewport = (x0, y0, w, h)
        self.ctx.disable(moderngl.DEPTH_TEST)

    def _light_labels(self, view: tuple[int, int, int, int], vp: np.ndarray,
                      text_rect: tuple[int, int, int, int]) -> None:
        """"light 1" and "light 2" beside their markers, where they fall inside ``view``."""
        v = self.values
        for name, pos in (("light 1", v.light1_pos), ("light 2", v.light2_pos)):
            c = vp @ np.append(np.asarray(pos, dtype=np.float64), 1.0)
            if c[3] <= 1e-9:
                continue
            x, y = (c[0] / c[3] + 1) / 2 * view[2], (1 - c[1] / c[3]) / 2 * view[3]
            if 0 <= x <= view[2] and 0 <= y <= view[3]:
                right = x < view[2] * 0.8  # near the right edge: the name goes on the marker's left
                self.labels.text(text_rect, name, x + 8 if right else x - 8, y, None,
                                 anchor="cl" if right else "cr")

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """N, L, V, R (or H) and each term of I_p where this view's mode evaluates the model."""
        from demos.shading.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        mesh = self._ensure_mesh()
        return {"mesh": mesh.name, "vertices": len(mesh.vertices), "triangles": len(mesh.faces),
                "lit per frame (Gouraud)": f"{len(mesh.faces) * 3} vertex evaluations"}

    # --- checks: the GPU side ------------------------------------------------------------------
    def displayed_views(self, run: CheckRun) -> np.ndarray:
        """The frame as the window draws it: ``render`` into a sub-view offset by ``OFFSET`` inside a
        larger framebuffer (the window's view sits between its panels), the home camera, no labels;
        the views' surface rectangles side by side (top row first), ``(h, w, 3)`` uint8."""
        w, h = run.size
        ox, oy = OFFSET
        img = render_in_view(self.ctx, self, run.size, OFFSET, check_camera())
        n = 2 if run.values.side_by_side else 1
        crops = [img[h - (y - oy) - vh:h - (y - oy), x - ox:x - ox + vw]
                 for _, (x, y, vw, vh) in view_rects((ox, oy, w, h), n)[1]]
        return np.hstack(crops) if n == 2 and crops[0].shape[0] == crops[1].shape[0] else np.vstack(crops)

    def check_view(self, run: CheckRun) -> np.ndarray:
        """One view (the left mode and reflection), no overlays, the home camera; ``(h, w, 3)`` uint8."""
        with self.gl.offscreen(run.size) as target:
            target.clear(BACKGROUND)
            self._draw_surface(check_camera(), run.size, run.values.left_mode, run.values.left_reflection)
            self.ctx.disable(moderngl.DEPTH_TEST)
            return target.read()


DEMO = ShadingDemo
