"""Ray tracing in a fragment shader (lecture 5): primary rays, ray–triangle intersection (the watertight
test of Woop, Benthin and Wald by default, the lecture's Möller–Trumbore as an option), shadow rays,
mirrors, and a uniform grid walked with 3D-DDA.

The triangles live in an RGBA32F texture (one row per triangle), the grid in two float textures
(per cell ``first, count``; the triangle ids cell after cell) — OpenGL 3.3, no storage buffers.
A right click picks a pixel; its rays (primary, shadow, reflected) are drawn in the scene.
``show = edge_rays`` aims every pixel's ray exactly at a shared edge or vertex (:mod:`demos.ray_tracing.edges`)
and marks the rays that slip through the surface.

CPU references: :mod:`demos.ray_tracing.reference`, :mod:`demos.ray_tracing.grid`.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import moderngl
import numpy as np

from demos.ray_tracing.checks import CHECKS, check_camera
from demos.ray_tracing.edges import Aim, aim_at_edges
from demos.ray_tracing.grid import Grid, build_grid
from demos.ray_tracing.notes import NOTES, STORIES
from demos.ray_tracing.reference import pixel_ray, ray_path
from demos.ray_tracing.scene import CAMERA, Scene, build_scene, scene_topology, triangle_table
from demos.ray_tracing.views import depth_range
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Updates
from viewer.draw import Dots, ScaledPass, ThickLines
from viewer.gl import Program, VertexArray
from viewer.params import Bool, Choice, Float, Int, Schema, Values, Vec
from viewer.rays import METHODS, generate_rays

SHOW = ("shaded", "normals", "depth", "triangle_tests", "triangle_id", "edge_rays")
RAW_HITS, RAW_TESTS, EDGE_RAYS, RAW_RAYS = 5, 6, 7, 8  # trace.frag: u_show
_SHOW_CODE = {name: k for k, name in enumerate(SHOW[:5])} | {"edge_rays": EDGE_RAYS}
SHADED = {"show": "shaded"}  # where the shading coefficients do anything (the other views ignore them)
TABLE_WIDTH = 1024  # intersect.glsl: TABLE_WIDTH
RAY_COLORS = {"primary": (1.0, 1.0, 1.0, 1.0), "reflected": (0.3, 0.95, 1.0, 1.0),
              "shadow_lit": (1.0, 0.85, 0.2, 1.0), "shadow_blocked": (1.0, 0.25, 0.25, 1.0)}


def table_texture_data(values: np.ndarray, components: int) -> tuple[np.ndarray, tuple[int, int]]:
    """Pack ``(k, components)`` rows into a ``TABLE_WIDTH``-wide float32 texture (row-major, zero padded)."""
    v = np.asarray(values, dtype=np.float32).reshape(-1, components)
    rows = max(1, -(-len(v) // TABLE_WIDTH))
    out = np.zeros((rows * TABLE_WIDTH, components), dtype=np.float32)
    out[:len(v)] = v
    return out, (TABLE_WIDTH, rows)


@lru_cache(maxsize=4)
def grid_for(resolution: int) -> Grid:
    """The uniform grid of the demo's scene at ``resolution`` (cached: the scene never changes)."""
    return build_grid(build_scene().corners, resolution)


class RayTracingDemo(Demo):
    id = "ray_tracing"
    title = "Ray tracing"
    section = "5. Ray-based graphics"
    topics = ("ray tracing", "optical ray", "ray-triangle intersection", "Möller–Trumbore", "Cramer's rule",
              "shadow rays", "reflected rays", "ray-mesh intersection", "uniform grid", "3D-DDA")
    uses_camera = True
    camera_defaults = CAMERA
    checks = CHECKS
    notes = NOTES
    stories = STORIES

    schema = Schema((
        Choice("show", "shaded", "What each pixel shows: the shaded colour, the facing normal, the hit distance t, "
               "the number of triangle tests of its primary ray (log scale, white = all triangles), or the id of "
               "the triangle it sees", choices=SHOW, group="view"),
        Choice("intersection", "watertight", "The ray-triangle test of every ray (primary, shadow, reflected): "
               "watertight (Woop, Benthin, Wald 2013: a ray through an edge two triangles share hits one of "
               "them, or both) or the lecture's Möller-Trumbore (which lets about 1 in 10 such rays through)",
               choices=METHODS, group="rays"),
        Int("bounces", 1, "Mirror bounces: how many times a ray hitting a mirror is reflected, r = d - 2(d·n)n",
            lo=0, hi=3, group="rays"),
        Bool("shadows", True, "Cast a shadow ray from every hit towards the light (hard shadows)", group="rays"),
        Bool("use_grid", True, "Find the nearest hit by walking a uniform grid (3D-DDA) instead of testing "
             "every triangle", group="acceleration"),
        Int("grid_res", 8, "Grid cells along the scene's longest side (fewer along the others)", lo=1, hi=32,
            group="acceleration", when={"use_grid": True}),
        Vec("light_position", (2.5, 4.5, 2.0), "Where the point light is (world)", dim=3, lo=-10, hi=10,
            group="shading"),
        Float("ambient", 0.12, "Ambient coefficient k_a", lo=0.0, hi=1.0, step=0.01, group="shading",
              when=SHADED),
        Float("specular", 0.5, "Specular coefficient k_s of the Phong term", lo=0.0, hi=2.0, step=0.01,
              group="shading", when=SHADED),
        Float("shininess", 40.0, "Phong exponent n", lo=1.0, hi=256.0, log=True, group="shading", when=SHADED),
        Float("mirror_reflectance", 0.85, "Share ρ of a mirror's colour that comes from its reflected ray",
              lo=0.0, hi=1.0, step=0.01, group="shading", when=SHADED | {"bounces": (1, 2, 3)}),
        Bool("show_rays", True, "Draw the rays of the probed pixel (right click a pixel to probe it)",
             group="view"),
        Float("render_scale", 0.5, "Rays per pixel side: trace at this fraction of the view's resolution and "
              "upscale (llvmpipe needs ~0.4 s per 1280×720 frame at 1.0; 0.5 is 4× faster)", lo=0.25, hi=1.0,
              step=0.05, group="view"),
        Vec("probe", (0.3, 0.3), "The probed pixel, as a fraction of the view (x right, y down)", dim=2,
            lo=0.0, hi=1.0, group="view", when={"show_rays": True}),
    ))

    @classmethod
    def validate(cls, values: Values) -> None:
        """Every combination in range is renderable (a light inside an object only darkens the scene)."""

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.scene: Scene = build_scene()
        quad = np.array([[-1.0, -1.0], [3.0, -1.0], [-1.0, 3.0]], dtype=np.float32)
        self.vbo = gl.buffer(quad)
        self._programs: dict[tuple[str, bool], tuple[Program, VertexArray]] = {}
        self._program("watertight", False)
        data = self.scene.texture_data()
        self.tri_tex = gl.texture((4, self.scene.count), 4, data.tobytes(), dtype="f4")
        self.no_rays = gl.texture((1, 1), 4, np.zeros(4, dtype="f4").tobytes(), dtype="f4")
        for tex in (self.tri_tex, self.no_rays):
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.thick = ThickLines(gl)
        self.scaled = ScaledPass(self.gl)
        self.dots = Dots(gl)
        self.grid: Grid | None = None
        self._grid_res = -1
        self.cell_tex: moderngl.Texture | None = None
        self.item_tex: moderngl.Texture | None = None
        self._edge_key: tuple[Any, ...] | None = None
        self._edge_rays: tuple[moderngl.Texture, moderngl.Texture] | None = None
        self._edge_stats: dict[str, Any] = {}

    def _program(self, method: str, given_rays: bool) -> tuple[Program, VertexArray]:
        """The tracer and its vertex array for one ray-triangle test (``WATERTIGHT`` 1 or 0 in intersect.glsl)
        and for the camera's rays or rays given per pixel (``GIVEN_RAYS``, trace.frag), compiled on first use."""
        key = (method, given_rays)
        if key not in self._programs:
            prog = self.gl.program("ray_tracing/fullscreen.vert", "ray_tracing/trace.frag",
                                   defines={"WATERTIGHT": int(method == "watertight"), "GIVEN_RAYS": int(given_rays)})
            self._programs[key] = (prog, self.gl.vertex_array(prog, [(self.vbo, "2f", "in_position")]))
        return self._programs[key]

    def _ensure_grid(self) -> Grid:
        res = int(self.values.grid_res)
        if self.grid is not None and self._grid_res == res:
            return self.grid
        if self.cell_tex is not None:
            self.gl.release(self.cell_tex)
            self.gl.release(self.item_tex)
        grid = grid_for(res)
        cells, size = table_texture_data(np.stack([grid.first, grid.count], axis=1), 2)
        self.cell_tex = self.gl.texture(size, 2, cells.tobytes(), dtype="f4")
        items, isize = table_texture_data(grid.items, 1)
        self.item_tex = self.gl.texture(isize, 1, items.tobytes(), dtype="f4")
        for tex in (self.cell_tex, self.item_tex):
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.grid, self._grid_res = grid, res
        return grid

    def _trace(self, view: np.ndarray, proj: np.ndarray, rect: tuple[int, int, int, int], show: int,
               use_grid: bool | None = None, rays: tuple[moderngl.Texture, moderngl.Texture] | None = None,
               triangles: tuple[moderngl.Texture, int] | None = None, method: str | None = None,
               t_min: float = 0.0) -> None:
        """Draw the ray-traced view into the bound framebuffer's ``rect`` (x, y, w, h). ``rays``: the
        per-pixel ray textures of ``show`` 7 and 8; ``triangles``: another triangle table (linear search)."""
        v = self.values
        grid = self._ensure_grid()
        tri_tex, count = triangles if triangles is not None else (self.tri_tex, self.scene.count)
        tri_tex.use(location=0)
        self.cell_tex.use(location=1)
        self.item_tex.use(location=2)
        for k, tex in enumerate(rays if rays is not None else (self.no_rays, self.no_rays)):
            tex.use(location=3 + k)
        if triangles is not None:
            use_grid = False
        eye = np.linalg.inv(view)[:3, 3]
        prog, vao = self._program(method or v.intersection, show in (EDGE_RAYS, RAW_RAYS))
        prog.set(
            u_triangles=0, u_cells=1, u_cell_items=2, u_triangle_count=count,
            u_use_grid=int(v.use_grid if use_grid is None else use_grid),
            u_ray_origins=3, u_ray_dirs=4, u_ray_t_min=float(t_min),
            u_grid_res=tuple(int(x) for x in grid.res), u_grid_lo=grid.lo, u_cell_size=grid.cell,
            u_inv_view_proj=np.linalg.inv(proj @ view), u_eye=eye,
            u_viewport=tuple(float(x) for x in rect), u_show=int(show), u_bounces=int(v.bounces),
            u_shadows=int(bool(v.shadows)), u_light=np.asarray(v.light_position, dtype=np.float64),
            u_ambient=float(v.ambient), u_specular=float(v.specular), u_shininess=float(v.shininess),
            u_reflectance=float(v.mirror_reflectance), u_depth_range=depth_range(self.scene, eye),
            u_tests_scale=float(self.scene.count))
        self.ctx.viewport = rect
        self.ctx.disable(moderngl.DEPTH_TEST)
        vao.render(moderngl.TRIANGLES, vertices=3)

    def render(self, frame: Frame) -> None:
        x0, y0, w, h = frame.rect
        frame.use()
        frame.clear((x0, y0, w, h), (0.07, 0.08, 0.10))
        view, proj = frame.camera.view(), frame.camera.projection(w / max(h, 1))
        rect = self.scaled.begin(frame, self.values.render_scale)
        rays = None
        if self.values.show == "edge_rays":
            rays = self._aimed_rays(view, proj, rect[2:])
            rect = self.scaled.begin(frame, self.values.render_scale)  # the ray pass bound its own target
        self._trace(view, proj, rect, _SHOW_CODE[self.values.show], rays=rays)
        self.scaled.end(frame)
        if self.values.show_rays:
            self._draw_rays(view, proj, (w, h))
        self.ctx.viewport = (x0, y0, w, h)

    def _probe_pixel(self, size: tuple[int, int]) -> tuple[int, int]:
        w, h = size
        fx, fy = self.values.probe
        return min(int(fx * w), w - 1), min(int(fy * h), h - 1)

    def _draw_rays(self, view: np.ndarray, proj: np.ndarray, size: tuple[int, int]) -> None:
        """The probed pixel's rays as thick lines (white primary, cyan reflected, yellow shadow ray to the
        light, red where it is blocked), its hits as dots, and the light."""
        v = self.values
        o, d = pixel_ray(view, proj, size, self._probe_pixel(size))
        path = ray_path(self.scene, o, d, v.light_position, int(v.bounces), bool(v.shadows), method=v.intersection)
        mvp = proj @ view
        scale = size[1] / 540
        segs = np.array([[a, b] for _, a, b in path])
        colors = np.array([RAY_COLORS[k] for k, _, _ in path], dtype=np.float32)
        self.thick.segments(mvp, segs, colors, 3.0 * scale, size)
        hits = [b for k, _, b in path if k in ("primary", "reflected")]
        self.dots.draw(mvp, np.array([*hits, np.asarray(v.light_position)]),
                       np.array([(1.0, 1.0, 1.0, 1.0)] * len(hits) + [(1.0, 0.9, 0.3, 1.0)]),
                       np.array([10.0] * len(hits) + [16.0]) * scale)

    # --- rays aimed at shared edges (show = edge_rays) ----------------------------------------
    def aim_rays(self, view: np.ndarray, proj: np.ndarray, size: tuple[int, int]) -> tuple[np.ndarray, Aim]:
        """The GPU's primary hits at ``size`` (watertight, read back) turned into rays aimed at the nearest
        point of a shared edge or vertex (:func:`demos.ray_tracing.edges.aim_at_edges`): ``(eye, aim)``
        with ``aim``'s arrays per pixel, top row first."""
        with self.gl.offscreen(size, dtype="f4", depth=False) as target:
            self._trace(view, proj, target.rect, RAW_HITS, method="watertight")
            raw = target.read(components=4).reshape(-1, 4)
        eye, d = generate_rays(view, proj, size)
        d = d.reshape(-1, 3)
        seen = raw[:, 0] >= 0.0
        ids = np.where(seen, np.rint(raw[:, 1]), -1).astype(np.int64)
        points = eye + np.where(seen, raw[:, 0], 0.0)[:, None] * d
        return eye, aim_at_edges(self.scene.corners, scene_topology(), eye, points, ids, d)

    def ray_textures(self, origins: np.ndarray, directions: np.ndarray, size: tuple[int, int],
                     distance: np.ndarray | None = None, t_max: np.ndarray | None = None
                     ) -> tuple[moderngl.Texture, moderngl.Texture]:
        """Per-pixel rays of a ``size`` view as the two RGBA32F textures of ``show`` 7 and 8 (the caller
        releases them): ``(origin, t_max)`` and ``(direction, aim distance)``, arrays top row first."""
        w, h = size
        n = w * h
        o = np.zeros((n, 4), dtype=np.float32)
        o[:, :3] = np.broadcast_to(origins, (n, 3))
        o[:, 3] = 0.0 if t_max is None else t_max
        r = np.zeros((n, 4), dtype=np.float32)
        r[:, :3] = directions
        r[:, 3] = 0.0 if distance is None else distance
        texs = tuple(self.gl.texture(size, 4, a.reshape(h, w, 4)[::-1].tobytes(), dtype="f4") for a in (o, r))
        for tex in texs:
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        return texs  # type: ignore[return-value]

    def _aimed_rays(self, view: np.ndarray, proj: np.ndarray, size: tuple[int, int]
                    ) -> tuple[moderngl.Texture, moderngl.Texture]:
        """The edge view's ray textures, recomputed when the camera or the view's size changes."""
        key = (view.tobytes(), proj.tobytes(), tuple(size))
        if key != self._edge_key:
            if self._edge_rays is not None:
                for tex in self._edge_rays:
                    self.gl.release(tex)
            eye, aim = self.aim_rays(view, proj, size)
            self._edge_rays = self.ray_textures(eye, aim.direction, size, aim.distance)
            self._edge_key = key
            self._edge_stats = {"aimed rays": int((aim.kind > 0).sum())}
        if self._edge_stats.get("_key") != (key, self.values.intersection):  # the live count of leaks
            with self.gl.offscreen(size, dtype="f4", depth=False) as target:
                self._trace(view, proj, target.rect, RAW_RAYS, rays=self._edge_rays)
                labels = np.rint(target.read(components=4)[..., 2])
            self._edge_stats |= {"_key": (key, self.values.intersection), "leaks": int((labels >= 2).sum())}
        return self._edge_rays

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The primary ray, its nearest hit (t, b1, b2, the grid's cells and tests), the shadow ray and what
        blocked it, Phong's terms and each mirror bounce — blended as the upscaled view shows ``pixel``."""
        from demos.ray_tracing.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera)

    # --- input and live numbers ----------------------------------------------------------------
    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """Right click: probe that pixel (its rays are drawn); left and middle stay with the camera."""
        w, h = size
        if button != 1 or not (0 <= x < w and 0 <= y < h):
            return None
        return {"probe": (min(max(x / w, 0.0), 1.0), min(max(y / h, 0.0), 1.0))}

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """The scene's size and the grid's: cells, entries, triangles per non-empty cell."""
        grid = grid_for(int(self.values.grid_res))
        used = grid.count[grid.count > 0]
        out = {"triangles": self.scene.count, "grid cells": "×".join(str(int(r)) for r in grid.res),
               "grid entries": len(grid.items),
               "triangles per non-empty cell": round(float(used.mean()), 2) if len(used) else 0.0}
        if self.values.show == "edge_rays":  # of the last frame drawn
            out |= {k: v for k, v in self._edge_stats.items() if not k.startswith("_")}
        return out

    # --- checks: the GPU side --------------------------------------------------------------------
    def _read_float(self, run: CheckRun, show: int, use_grid: bool | None = None) -> np.ndarray:
        """One pass of the tracer at the check camera into an RGBA32F target, ``(h, w, 4)`` top row first."""
        with self.gl.offscreen(run.size, dtype="f4", depth=False) as target:
            self._trace(*check_camera(run.size), target.rect, show, use_grid)
            return target.read(components=4)

    def gpu_triangle_ids(self, run: CheckRun, use_grid: bool | None = None) -> np.ndarray:
        """The triangle each pixel's primary ray hits (-1 for none), ``(h, w)`` int64."""
        return np.rint(self._read_float(run, RAW_HITS, use_grid)[..., 1]).astype(np.int64)

    def gpu_depth(self, run: CheckRun) -> np.ndarray:
        """The hit distance ``t`` of every primary ray (-1 on a miss), ``(h, w)`` float64."""
        return self._read_float(run, RAW_HITS)[..., 0].astype(np.float64)

    def gpu_barycentrics(self, run: CheckRun) -> np.ndarray:
        """``(b1, b2)`` of every primary hit (0 on a miss), ``(h, w, 2)`` float64."""
        return self._read_float(run, RAW_HITS)[..., 2:4].astype(np.float64)

    def gpu_triangle_tests(self, run: CheckRun, use_grid: bool | None = None) -> np.ndarray:
        """How many triangle tests each primary ray made, ``(h, w)`` int64."""
        return np.rint(self._read_float(run, RAW_TESTS, use_grid)[..., 0]).astype(np.int64)

    def cast(self, origins: np.ndarray, directions: np.ndarray, corners: np.ndarray | None = None,
             t_min: float = 0.0, t_max: np.ndarray | None = None, distance: np.ndarray | None = None,
             method: str | None = None) -> dict[str, np.ndarray]:
        """Trace ``n`` given rays (``(n, 3)`` or ``(3,)`` origins) on the GPU through the shader's own
        ``nearest_hit`` — the scene's triangles (grid as set), or ``corners (m, 3, 3)`` by linear search:
        ``t (n,)`` float64 (-1 on a miss), ``triangle (n,)`` int64 (-1), ``label (n,)`` int64 (the leak
        label of rays aimed at ``distance``; 0 without), ``tests (n,)`` int64 (triangle tests made).
        ``t_max``: per ray (0 or ``None``: unbounded)."""
        d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
        n = len(d)
        w = min(n, TABLE_WIDTH)
        size = (w, -(-n // w))
        pad = size[0] * size[1] - n

        def padded(a: np.ndarray | None, shape: tuple[int, ...]) -> np.ndarray | None:
            if a is None:
                return None
            a = np.broadcast_to(np.asarray(a, dtype=np.float64), (n, *shape))
            return np.concatenate([a, np.zeros((pad, *shape))]) if pad else a

        rays = self.ray_textures(padded(origins, (3,)), padded(d, (3,)), size, padded(distance, ()),
                                 padded(t_max, ()))
        table = None
        if corners is not None:
            data = triangle_table(corners)
            table = (self.gl.texture((4, len(data)), 4, data.tobytes(), dtype="f4"), len(data))
            table[0].filter = (moderngl.NEAREST, moderngl.NEAREST)
        try:
            with self.gl.offscreen(size, dtype="f4", depth=False) as target:
                self._trace(*check_camera((64, 64)), target.rect, RAW_RAYS, rays=rays, triangles=table,
                            method=method, t_min=t_min)
                out = target.read(components=4).reshape(-1, 4)[:n].astype(np.float64)
        finally:
            for tex in (*rays, *(table[:1] if table else ())):
                self.gl.release(tex)
        return {"t": out[:, 0], "triangle": np.rint(out[:, 1]).astype(np.int64),
                "label": np.rint(out[:, 2]).astype(np.int64), "tests": np.rint(out[:, 3]).astype(np.int64)}

    def gpu_edge_labels(self, run: CheckRun) -> np.ndarray:
        """The edge view's leak labels (0 not aimed, 1 stopped at its point, 2 through to something behind,
        3 through to nothing) at the check camera: the GPU's primary hits aimed at shared edges and
        traced with the current ``intersection``, ``(h, w)`` int64."""
        view, proj = check_camera(run.size)
        rays = self._aimed_rays(view, proj, run.size)  # as the edge view draws them
        with self.gl.offscreen(run.size, dtype="f4", depth=False) as target:
            self._trace(view, proj, target.rect, RAW_RAYS, rays=rays)
            return np.rint(target.read(components=4)[..., 2]).astype(np.int64)

    def gpu_edge_leaks(self, run: CheckRun) -> np.ndarray:
        """How many of the edge view's aimed rays leak (labels 2 and 3), ``(1,)``."""
        return np.array([float((self.gpu_edge_labels(run) >= 2).sum())])

    def grid_cost_ratio(self, run: CheckRun) -> np.ndarray:
        """Mean triangle tests per primary ray with the grid over those of the linear search, ``(1,)``."""
        grid = self.gpu_triangle_tests(run, use_grid=True).mean()
        brute = self.gpu_triangle_tests(run, use_grid=False).mean()
        return np.array([grid / max(brute, 1.0)])


DEMO = RayTracingDemo
