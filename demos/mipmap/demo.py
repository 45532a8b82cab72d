"""Mipmapping: a textured ground plane receding to the horizon, filtered five ways.

Lecture section 7 (texturing): the pixel's footprint in texture space, the mipmap and its level
``D = log2 L``, trilinear filtering, the ripmap and anisotropic filtering. The CPU references
are in :mod:`demos.mipmap.reference` and :mod:`demos.mipmap.ground`; the GPU draws the plane
with GL's own samplers and computes ``D`` in GLSL from ``dFdx``/``dFdy`` (``shaders/mipmap/``).
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.mipmap.checks import CHECKS
from demos.mipmap.ground import SKY, Ground, render_ripmap, uv_homography
from demos.mipmap.notes import NOTES, STORIES
from demos.mipmap.overlays import draw_footprint, draw_labels, draw_pyramid
from demos.mipmap.reference import LEVEL_COLORS, pack_pyramid
from demos.mipmap.scene import (
    GRID_CELLS,
    d_region,
    ground_mesh,
    ground_of,
    probe_footprint,
    probe_pixel,
    rect_strip,
    ripmap_of,
    texture_image,
)
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Updates
from viewer.draw import Lines, ortho_2d
from viewer.gl import read_framebuffer
from viewer.labels import Labels
from viewer.params import Bool, Choice, File, Float, Int, ParamError, Schema, Values, Vec
from viewer.render import render_in_view
from viewer.textures import as_float_image

MIN_LABELLED_HEIGHT = 200  # px: views shorter than this get no labels
ANISO_EXT = "GL_EXT_texture_filter_anisotropic"
VIEW_OFFSET = (37, 23)  # checks draw into a view this far into a larger target (odd: quads shift)
FILTERS = ("nearest", "bilinear", "trilinear", "anisotropic", "levels", "D")


class MipmapDemo(Demo):
    id = "mipmap"
    title = "Mipmapping, trilinear and anisotropic filtering"
    section = "7. Texturing and image processing"
    topics = ("pixel footprint", "mipmap", "level of detail D", "trilinear filtering", "ripmap",
              "anisotropic filtering")
    default_size = (960, 540)
    notes = NOTES
    stories = STORIES
    checks = CHECKS

    schema = Schema((
        Choice("filter", "trilinear", "How the texture is filtered (levels/D: what the mipmap uses)",
               choices=FILTERS, group="filter"),
        Float("max_anisotropy", 16.0, "Anisotropic filtering: most samples along the footprint",
              lo=1.0, hi=16.0, step=1.0, group="filter", when={"filter": "anisotropic"}),
        Choice("texture", "checker", "Procedural checkerboard, pyvista's earth (2048×1024), or your image",
               choices=("checker", "earth", "file"), group="texture"),
        File("texture_file", "", "Your image for texture=file (PNG, JPEG, ...; resized to powers of two)",
             suffixes=(".png", ".jpg", ".jpeg", ".bmp", ".tga", ".tif", ".tiff", ".webp"), group="texture",
             when={"texture": "file"}),
        Int("tex_size", 256, "Checkerboard size in texels (a power of two)", lo=8, hi=2048,
            unit="texels", group="texture", when={"texture": "checker"}),
        Int("squares", 16, "Checkerboard squares per side (divides tex_size)", lo=1, hi=1024, group="texture",
            when={"texture": "checker"}),
        Choice("storage", "rgb8", "Texture storage: 8-bit levels (rounded) or float32 (exact means)",
               choices=("rgb8", "float32"), group="texture"),
        Float("period", 4.0, "World width of one texture repeat", lo=0.05, hi=100.0, log=True,
              unit="m", group="texture"),
        Float("height", 1.0, "Eye height above the ground", lo=0.05, hi=50.0, log=True, unit="m",
              group="camera"),
        Float("pitch", 12.0, "View direction below the horizon", lo=1.0, hi=89.0, unit="deg", group="camera"),
        Float("yaw", 0.0, "View direction about the vertical", lo=-180.0, hi=180.0, unit="deg", group="camera"),
        Float("fov", 60.0, "Vertical field of view", lo=10.0, hi=120.0, unit="deg", group="camera"),
        Vec("probe", (0.62, 0.37), "Probed pixel as a fraction of the view (x, y from the top-left)",
            dim=2, lo=0.0, hi=1.0, group="probe"),
        Bool("show_footprint", True, "Inset: the probed pixel's footprint in texture space", group="probe"),
        Bool("show_pyramid", True, "Inset: the mip pyramid, level 0 to 1×1", group="probe"),
        Choice("compare", "off", "Right half of the view: the CPU ripmap instead of the GPU filter",
               choices=("off", "ripmap"), group="probe"),
    ))

    @classmethod
    def validate(cls, values: Values) -> None:
        if values.texture == "file" and not values.texture_file:
            raise ParamError("texture=file reads the image named by texture_file, which is empty "
                             "(e.g. --set texture=file --set texture_file=photo.png)")
        if values.texture != "checker":
            return  # tex_size and squares do nothing then (their `when`), so they cannot be wrong
        n, s = values.tex_size, values.squares
        if n & (n - 1):
            raise ParamError(f"tex_size ({n}) must be a power of two (8, 16, ..., 2048) so that every "
                             "mip level halves exactly")
        if s > n or n % s:
            raise ParamError(f"squares ({s}) must divide tex_size ({n}) so that squares are whole texels")

    # --- GL ---------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.ground_prog = gl.program("mipmap/ground.vert", "mipmap/ground.frag")
        self.quad_vbo = gl.buffer(reserve=GRID_CELLS * 6 * 16, dynamic=True)
        self.ground_vao = gl.vertex_array(self.ground_prog, [(self.quad_vbo, "2f 2f", "in_xz", "in_uv")])
        self.has_query_lod = self.ctx.version_code >= 400
        self.dprobe_prog = gl.program("mipmap/ground.vert",
                                      "mipmap/dprobe_lod.frag" if self.has_query_lod else "mipmap/dprobe.frag")
        self.dprobe_vao = gl.vertex_array(self.dprobe_prog, [(self.quad_vbo, "2f 2f", "in_xz", "in_uv")])
        self.fetch_prog = gl.program("mipmap/fullscreen.vert", "mipmap/fetch.frag")
        self.inset_prog = gl.program("mipmap/fullscreen.vert", "mipmap/inset.frag")
        self.image_prog = gl.program("mipmap/fullscreen.vert", "mipmap/image.frag")
        self.fetch_vao = gl.vertex_array(self.fetch_prog, [])
        self.inset_vao = gl.vertex_array(self.inset_prog, [])
        self.image_vao = gl.vertex_array(self.image_prog, [])
        self.lines = Lines(gl)
        self.labels = Labels(gl)
        self.has_aniso = ANISO_EXT in self.ctx.extensions
        rep = {"repeat_x": True, "repeat_y": True}
        self.samplers = {
            "nearest": gl.sampler(filter=(moderngl.NEAREST, moderngl.NEAREST), **rep),
            "bilinear": gl.sampler(filter=(moderngl.LINEAR, moderngl.LINEAR), **rep),
            "trilinear": gl.sampler(filter=(moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR), **rep),
            "anisotropic": gl.sampler(filter=(moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR), **rep),
            "levels": gl.sampler(filter=(moderngl.NEAREST_MIPMAP_NEAREST, moderngl.NEAREST), **rep),
            "image": gl.sampler(filter=(moderngl.LINEAR, moderngl.LINEAR), repeat_x=False, repeat_y=False),
        }
        self.tex = self.level_tex = self.image_tex = None
        self._tex_key = self._mesh_key = None
        self._ripmap_cache: dict[str, Any] = {}
        self.drawn: dict[str, Any] = {}  # the last frame's inset layouts (explain reads them)
        self._upload_texture()

    def changed(self, names: set[str]) -> None:
        if names & {"texture", "texture_file", "tex_size", "squares", "storage"}:
            self._upload_texture()

    def _upload_mesh(self, g: Ground) -> None:
        """The plane as a graded grid of cells with uv made local per cell (see :func:`ground_mesh`)."""
        if g.period != self._mesh_key:
            self.quad_vbo.write(ground_mesh(g).tobytes())
            self._mesh_key = g.period

    def _upload_texture(self) -> None:
        """(Re)create the texture, its mipmaps (``build_mipmaps``: the driver's 2×2 box) and the
        level-colour texture, when the texture parameters changed."""
        v = self.values
        key = (v.texture, v.texture_file, v.tex_size, v.squares, v.storage)
        if key == self._tex_key:
            return
        for t in (self.tex, self.level_tex):
            if t is not None:
                self.gl.release(t)
        img = texture_image(v)
        h, w = img.shape[:2]
        if v.storage == "float32":
            self.tex = self.gl.texture((w, h), 3, as_float_image(img).tobytes(), dtype="f4")
        else:
            self.tex = self.gl.texture((w, h), 3, np.ascontiguousarray(img).tobytes())
        self.tex.build_mipmaps()
        self.levels_count = int(np.log2(max(w, h))) + 1
        self.level_tex = self.gl.texture((w, h), 3)
        self.level_tex.build_mipmaps()  # allocates every level; each is then filled with its colour
        for k in range(self.levels_count):
            lw, lh = max(w >> k, 1), max(h >> k, 1)
            c = (LEVEL_COLORS[min(k, len(LEVEL_COLORS) - 1)] * 255 + 0.5).astype(np.uint8)
            self.level_tex.write(np.tile(c, (lh, lw, 1)).tobytes(), level=k)
        self._tex_key = key
        self._ripmap_cache.clear()

    def _set_ground(self, prog, size: tuple[int, int], mode: int = 0,
                    origin: tuple[int, int] = (0, 0)) -> Ground:
        v = self.values
        g = ground_of(v)
        self._upload_mesh(g)
        w, h = size
        tw, th = self.tex.width, self.tex.height
        # the ground and the D-probe programs both come here; the probe lacks the filter's uniforms
        prog.set_shared(u_mvp=g.projection(w / h) @ g.view(),
                        u_tex_size=(float(tw), float(th)), u_max_level=float(self.levels_count - 1),
                        u_mode=mode, u_H=uv_homography(g, size), u_view_origin=(float(origin[0]), float(origin[1])),
                        u_tex=0, u_levels=1)
        return g

    def _bind(self, filter_name: str) -> None:
        self.tex.use(0)
        sampler = self.samplers[filter_name if filter_name in self.samplers else "trilinear"]
        if filter_name == "anisotropic" and self.has_aniso:  # without the extension: plain trilinear
            sampler.anisotropy = float(self.values.max_anisotropy)
        sampler.use(0)
        self.level_tex.use(1)
        self.samplers["levels"].use(1)

    def _unbind(self) -> None:
        for unit in (0, 1):
            self.samplers["levels"].clear(unit)

    def render(self, frame: Frame) -> None:
        ctx = self.ctx
        v = self.values
        w, h = frame.view_size
        x0, y0 = (frame.viewport or (0, 0, *frame.size))[:2]
        frame.clear((x0, y0, w, h), SKY)  # no depth test, no blending: the framework's reset state
        ctx.viewport = (x0, y0, w, h)
        mode = {"levels": 1, "D": 2}.get(v.filter, 0)
        self.drawn = {"size": (w, h), "labels": frame.labels and frame.rect[3] >= MIN_LABELLED_HEIGHT}
        self._set_ground(self.ground_prog, (w, h), mode, (x0, y0))
        self._bind(v.filter if mode == 0 else "trilinear")
        self.ground_vao.render()
        self._unbind()
        if v.compare == "ripmap":
            self._draw_ripmap_half(frame, (x0, y0, w, h))
        pix = ortho_2d(0, w, 0, h)
        ctx.viewport = (x0, y0, w, h)
        col, row = probe_pixel(v, (w, h))
        px, py = col + 0.5, h - row - 0.5
        cross = np.array([[px - 9, py, 0], [px - 3, py, 0], [px + 3, py, 0], [px + 9, py, 0],
                          [px, py - 9, 0], [px, py - 3, 0], [px, py + 3, 0], [px, py + 9, 0]])
        self.lines.draw(pix, cross, (1.0, 0.95, 0.2, 1.0))
        if v.filter == "anisotropic" and not self.has_aniso:
            self.lines.draw(pix, rect_strip(1, 1, w - 2, h - 2), (1.0, 0.1, 0.1, 1.0), moderngl.LINE_STRIP)
        view = (x0, y0, w, h)
        self.labels.begin(frame)
        # a thumbnail (the goldens' 192×108) shows the bare picture: words at a readable size would cover it
        self.labels.enabled = self.labels.enabled and frame.rect[3] >= MIN_LABELLED_HEIGHT
        strip = draw_pyramid(self, frame, view) if v.show_pyramid else None
        inset = draw_footprint(self, frame, view) if v.show_footprint else None
        draw_labels(self, frame, view, (px, py), strip, inset)
        ctx.viewport = view

    # --- the CPU ripmap half ---------------------------------------------------------------------
    def ripmap_image(self, size: tuple[int, int], first_column: int = 0) -> np.ndarray:
        """The view rendered on the CPU with the ripmap (:func:`ground.render_ripmap`, of :func:`scene.ripmap_of`),
        ``(h, w, 3)`` float64, top row first, sky left of ``first_column``. About 0.3 s for half a
        960×540 view on 2 cores (cached until the view changes)."""
        v = self.values
        key = (self._tex_key, v.height, v.pitch, v.yaw, v.fov, v.period, size, first_column)
        if self._ripmap_cache.get("key") == key:
            return self._ripmap_cache["image"]
        img = texture_image(v)
        if "rip" not in self._ripmap_cache:
            self._ripmap_cache["rip"] = ripmap_of(img)
        out = render_ripmap(self._ripmap_cache["rip"], ground_of(v), size, (img.shape[1], img.shape[0]),
                            first_column, SKY)
        self._ripmap_cache.update(key=key, image=out)
        return out

    def _draw_ripmap_half(self, frame: Frame, view: tuple[int, int, int, int]) -> None:
        x0, y0, w, h = view
        half = w // 2
        full = self.ripmap_image((w, h), first_column=half)
        right = np.ascontiguousarray(full[::-1, half:], dtype="f4")  # GL rows bottom first
        if self.image_tex is None or self.image_tex.size != (w - half, h):
            if self.image_tex is not None:
                self.gl.release(self.image_tex)
            self.image_tex = self.gl.texture((w - half, h), 3, dtype="f4")
        self.image_tex.write(right.tobytes())
        self.ctx.viewport = (x0 + half, y0, w - half, h)
        self.image_tex.use(2)
        self.samplers["image"].use(2)
        self.image_prog.set(u_image=2)
        self.image_vao.render(vertices=3)
        self.samplers["image"].clear(2)
        self.ctx.viewport = view
        self.lines.draw(ortho_2d(0, w, 0, h), np.array([[half, 0, 0], [half, h, 0]]), (1.0, 0.3, 0.9, 1.0))

    # --- input and live numbers ----------------------------------------------------------------
    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """Probe the clicked pixel (view pixels, origin top-left)."""
        w, h = size
        if not (0 <= x < w and 0 <= y < h):
            return None
        return {"probe": (min(max(x / w, 0.0), 1.0), min(max(y / h, 0.0), 1.0))}

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """The probed pixel's exact footprint and D, and what the driver offers."""
        try:
            self.validate(self.values)
        except ParamError as exc:
            return {"error": str(exc)}
        out = probe_footprint(self.values, size)
        out["anisotropic_filtering"] = (f"{ANISO_EXT}: max anisotropy {self.ctx.max_anisotropy:g}"
                                        if self.has_aniso else f"{ANISO_EXT} missing: anisotropic = trilinear")
        out["mip_levels"] = self.levels_count
        return out

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """uv, the derivatives, L, D and the filter's levels and weights at ``pixel`` (or the inset it is in)."""
        from demos.mipmap.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, self.drawn, self.has_aniso)

    # --- checks: GPU sides ----------------------------------------------------------------------
    def gpu_pyramid(self, run: CheckRun) -> np.ndarray:
        """Every level of the driver's ``build_mipmaps``, fetched by ``texelFetch`` into a float32
        target, packed as :func:`reference.pack_pyramid` does."""
        levels = []
        for k in range(self.levels_count):
            size = (max(self.tex.width >> k, 1), max(self.tex.height >> k, 1))
            with self.gl.offscreen(size, dtype="f4", depth=False) as target:
                self.tex.use(0)
                self.samplers["levels"].use(0)
                self.fetch_prog.set(u_tex=0, u_level=k)
                self.fetch_vao.render(vertices=3)
                self.samplers["levels"].clear(0)
                # fragment row y fetched texel row y: back to GL's order (bottom row first), as
                # texture arrays have row 0 at v = 0
                levels.append(target.read()[::-1])
        return pack_pyramid(levels)

    def _render_ground_f32(self, prog, vao, size: tuple[int, int], mode: int, filter_name: str) -> np.ndarray:
        """The ground alone in float32, drawn in a sub-view at ``VIEW_OFFSET`` of a larger target as the
        window draws into its view (``u_view_origin`` then matters: mode 3's exact derivatives)."""
        (ox, oy), (w, h) = VIEW_OFFSET, size
        with self.gl.offscreen((w + 2 * ox, h + 2 * oy), dtype="f4", depth=False) as target:
            self.ctx.viewport = (ox, oy, w, h)
            self._set_ground(prog, size, mode, (ox, oy))
            self._bind(filter_name)
            vao.render()
            self._unbind()
            return read_framebuffer(target.fbo, (ox, oy, w, h), 4, "f4")

    def gpu_frame(self, run: CheckRun) -> np.ndarray:
        """The frame exactly as the window draws it (``render``, labels off) into a view at
        ``VIEW_OFFSET`` of a larger framebuffer; ``(h, w, 3)`` float in [0, 1], top row first."""
        return render_in_view(self.ctx, self, run.size, VIEW_OFFSET).astype(np.float64) / 255.0

    def gpu_d(self, run: CheckRun) -> np.ndarray:
        """D from dFdx/dFdy in the fragment shader (float32 target), on the CPU's region."""
        out = self._render_ground_f32(self.dprobe_prog, self.dprobe_vao, run.size, 0, "trilinear")
        return np.where(d_region(run.values, run.size)["region"], out[..., 0], 0.0)

    def gpu_query_lod(self, run: CheckRun) -> np.ndarray:
        """The driver's own level of detail, ``textureQueryLod(...).y``, on the CPU's region."""
        if not self.has_query_lod:
            raise RuntimeError("textureQueryLod needs GLSL 4.00 (GL 4.0); this context is "
                               f"{self.ctx.version_code}")
        out = self._render_ground_f32(self.dprobe_prog, self.dprobe_vao, run.size, 0, "trilinear")
        return np.where(d_region(run.values, run.size)["region"], out[..., 1], 0.0)

    def gpu_query_lod_clamped(self, run: CheckRun) -> np.ndarray:
        """``textureQueryLod(...).x``: the level of detail the sampler uses (clamped), on the CPU's region."""
        if not self.has_query_lod:
            raise RuntimeError(f"textureQueryLod needs GLSL 4.00 (GL 4.0); this context is {self.ctx.version_code}")
        out = self._render_ground_f32(self.dprobe_prog, self.dprobe_vao, run.size, 0, "trilinear")
        return np.where(d_region(run.values, run.size)["region"], out[..., 2], 0.0)

    def gpu_filtered(self, run: CheckRun) -> np.ndarray:
        """The ground through the sampler of ``filter`` (nearest, bilinear), RGB float32."""
        return self._render_ground_f32(self.ground_prog, self.ground_vao, run.size, 0, run.values.filter)[..., :3]

    def gpu_trilinear(self, run: CheckRun) -> np.ndarray:
        """The hardware's trilinear filter (``LINEAR_MIPMAP_LINEAR``) at the exact D (textureLod)."""
        return self._render_ground_f32(self.ground_prog, self.ground_vao, run.size, 3, "trilinear")[..., :3]


DEMO = MipmapDemo
