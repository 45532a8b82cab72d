"""Acceleration structures (lecture 5): a 2D view of grids, quadtrees, k-d trees, BVHs and a grid of
trees with one ray walked through them and the SAH build story; a 3D view that ray traces a real
mesh through the same structures in a fragment shader, with heat maps of the per-ray counters.

The GPU reads a structure as float textures (``demos.acceleration.gpu``); ``traverse.glsl`` walks
it with a fixed-size stack (trees) or 3D-DDA (grids). CPU twins: ``demos.acceleration.reference``.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import moderngl
import numpy as np

from demos.acceleration.checks import CHECKS, check_camera, resolution_of
from demos.acceleration.gpu import tables
from demos.acceleration.notes import NOTES, STORIES
from demos.acceleration.overlay import overlay_3d
from demos.acceleration.reference import KINDS, LABELS
from demos.acceleration.scene import CAMERA, GROUND_CELLS, LIGHT, MESHES, scene_structure, scene_triangles
from demos.acceleration.shade import ray_basis, title_3d
from demos.acceleration.view2d import draw_2d
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Updates
from viewer.draw import ScaledPass
from viewer.params import Bool, Choice, Float, Int, Schema, Values, Vec
from viewer.rays import generate_rays

STRUCTURES = (*KINDS, "brute_force")
SHOW = ("shaded", "nodes", "tests")
_SHOW_CODE = {"shaded": 0, "nodes": 1, "tests": 2}
RAW_PRIMARY, RAW_SHADOW = 3, 4
_2D = {"view": "2d"}
_3D = {"view": "3d"}
_TABLE_SIZE = (64, 48)


@lru_cache(maxsize=4)
def cost_table(mesh: str, grid_res: int, hybrid_res: int) -> dict[str, str]:
    """Per structure on the CPU, primary rays of the check camera at 64×48: build time, GPU memory,
    mean nodes visited and triangle tests per ray, SAH cost (the info panel's table)."""
    size = _TABLE_SIZE
    eye, d = generate_rays(*check_camera(size), size)
    d = d.reshape(-1, 3)
    out = {"structure": "build ms | KiB | nodes/ray | tests/ray | SAH"}
    for kind in STRUCTURES:
        s = scene_structure(mesh, kind, grid_res if kind == "grid" else hybrid_res if kind == "hybrid" else None)
        h = s.intersect(np.broadcast_to(eye, d.shape), d)
        out[LABELS[kind]] = (f"{1e3 * s.build_seconds:.0f} | {s.memory_bytes() / 1024:.0f} | "
                             f"{h.nodes_visited.mean():.1f} | {h.primitive_tests.mean():.1f} | {s.sah_cost():.1f}")
    return out


class AccelerationDemo(Demo):
    id = "acceleration"
    title = "Acceleration structures"
    section = "5. Ray-based graphics"
    topics = ("acceleration structures", "uniform grid", "quad-tree", "octree", "k-d tree", "coordinate cycling",
              "bounding volume hierarchy", "BVH", "surface area heuristic", "SAH", "hybrid grid of trees",
              "ray traversal", "Havran")
    uses_camera = True
    camera_defaults = CAMERA
    checks = CHECKS
    notes = NOTES
    stories = STORIES

    schema = Schema((
        Choice("view", "2d", "2d: the lecture's figures (segments, the structure node by node, one ray); "
               "3d: a mesh ray traced on the GPU through the same structure", choices=("2d", "3d"), group="view"),
        Choice("structure", "bvh_sah", "The acceleration structure (octree is a quadtree in 2D; brute force "
               "tests every primitive)", choices=STRUCTURES, group="structure"),
        Int("grid_res", 12, "Cells of the uniform grid along the scene's longest side", lo=1, hi=48,
            group="structure", when={"structure": "grid"}),
        Int("hybrid_res", 3, "Cells of the hybrid's coarse grid along the longest side (each cell holds a BVH)",
            lo=1, hi=12, group="structure", when={"structure": "hybrid"}),
        Int("seed", 3, "Random seed of the 2D scene", lo=0, hi=99, group="2d", when=_2D),
        Int("segments", 60, "Segments in the 2D scene", lo=4, hi=200, group="2d", when=_2D),
        Int("depth", 20, "Draw tree nodes down to this depth (0 = the root only)", lo=0, hi=20, group="2d",
            when=_2D),
        Int("build_step", -1, "Build story: show the tree after this many splits and the SAH curve of the next "
            "node to split (-1 = the finished tree)", lo=-1, hi=200, group="2d",
            when=_2D | {"structure": ("octree", "kdtree", "bvh_median", "bvh_sah")}),
        Bool("show_ray", True, "Walk one ray through the 2D structure (left click: origin, right click: aim)",
             group="2d", when=_2D | {"build_step": -1}),
        Vec("ray_origin", (0.03, 0.62), "Where the 2D ray starts (unit square)", dim=2, lo=0.0, hi=1.0, group="2d",
            when=_2D | {"show_ray": True, "build_step": -1}),
        Float("ray_angle", -14.0, "Direction of the 2D ray, degrees from +x", lo=-180.0, hi=180.0, group="2d",
              when=_2D | {"show_ray": True, "build_step": -1}),
        Choice("mesh", "airplane", "The 3D mesh (pyvista's bundled PLY files) over a ground of 128 triangles",
               choices=tuple(MESHES), group="3d", when=_3D),
        Choice("show", "shaded", "What each pixel shows: the shaded scene (with shadow rays), or the primary "
               "ray's nodes visited or triangle tests as a heat map", choices=SHOW, group="3d", when=_3D),
        Int("heat_max", 32, "The count shown white in the heat maps", lo=1, hi=3000, group="3d",
            when=_3D | {"show": ("nodes", "tests")}),
        Float("render_scale", 0.5, "Rays per pixel side: trace at this fraction of the view's resolution and "
              "upscale (llvmpipe is slow at 1.0)", lo=0.25, hi=1.0, step=0.05, group="3d", when=_3D),
    ))

    @classmethod
    def validate(cls, values: Values) -> None:
        """Every combination in range is renderable."""

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.prog = gl.program("acceleration/fullscreen.vert", "acceleration/trace.frag")
        quad = gl.buffer(np.array([[-1.0, -1.0], [3.0, -1.0], [-1.0, 3.0]], dtype=np.float32))
        self.vao = gl.vertex_array(self.prog, [(quad, "2f", "in_position")])
        self.blit = gl.program("common/blit.vert", "common/blit.frag")
        self.blit_vao = gl.vertex_array(self.blit, [(quad, "2f", "in_position")])
        self.scaled = ScaledPass(gl)
        self._tex: dict[str, moderngl.Texture] = {}
        self._key: tuple | None = None
        self._overlay: tuple[tuple, moderngl.Texture] | None = None
        self._image: np.ndarray | None = None

    def _texture(self, name: str, data: np.ndarray) -> moderngl.Texture:
        if name in self._tex:
            self.gl.release(self._tex[name])
        h, w, c = data.shape
        tex = self.gl.texture((w, h), c, np.ascontiguousarray(data, dtype=np.float32).tobytes(), dtype="f4")
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self._tex[name] = tex
        return tex

    def _upload(self, structure: str) -> dict[str, Any]:
        """Textures of the mesh and of ``structure`` (rebuilt when either changes); the grid uniforms."""
        v = self.values
        res = resolution_of(v, structure)
        key = (v.mesh, structure, res)
        if self._key != key:
            tri = scene_triangles(v.mesh)
            data = np.zeros((len(tri), 3, 4), dtype=np.float32)
            data[:, :, :3], data[:, :, 3] = tri, 1.0
            self._texture("triangles", data)
            t = tables(scene_structure(v.mesh, structure, res))
            self._texture("nodes", t.nodes)
            self._texture("items", t.items)
            self._texture("cells", t.cells)
            self._key, self._tables = key, t
        return {"u_mode": self._tables.mode, "u_grid_res": self._tables.res, "u_grid_lo": self._tables.lo,
                "u_cell_size": self._tables.cell}

    def _trace(self, view: np.ndarray, proj: np.ndarray, rect: tuple[int, int, int, int], show: int,
               structure: str | None = None) -> None:
        v = self.values
        grid = self._upload(structure or v.structure)
        for k, name in enumerate(("triangles", "nodes", "items", "cells")):
            self._tex[name].use(location=k)
        self.prog.set(u_triangles=0, u_nodes=1, u_items=2, u_cells=3, **grid,
                      u_ray_basis=ray_basis(view, proj), u_eye=np.linalg.inv(view)[:3, 3],
                      u_viewport=tuple(float(x) for x in rect), u_show=int(show), u_light=np.asarray(LIGHT),
                      u_shadows=1, u_mesh_count=len(scene_triangles(v.mesh)) - 2 * GROUND_CELLS ** 2,
                      u_heat_max=float(v.heat_max))
        self.ctx.viewport = rect
        self.ctx.disable(moderngl.DEPTH_TEST)
        self.vao.render(moderngl.TRIANGLES, vertices=3)

    def render(self, frame: Frame) -> None:
        x0, y0, w, h = frame.rect
        frame.use()
        frame.clear((x0, y0, w, h), (0.07, 0.08, 0.10))
        v = self.values
        if v.view == "2d":
            def make() -> np.ndarray:
                img = draw_2d((w, h), v, frame.labels)
                return np.dstack([img, np.full(img.shape[:2], 255, np.uint8)])

            self._blit(frame, ("2d", w, h, frame.labels, tuple(map(str, v.items()))), make)
            return
        view, proj = frame.camera.view(), frame.camera.projection(w / max(h, 1))
        rect = self.scaled.begin(frame, v.render_scale)
        self._trace(view, proj, rect, _SHOW_CODE[v.show])
        self.scaled.end(frame)
        if not frame.labels:  # the title and the colour bar are words (--no-labels, the checks)
            return
        title, bar = title_3d(v)
        key = ("3d", w, h, tuple(map(str, title)), bar)
        self._blit(frame, key, lambda: overlay_3d((w, h), title, bar))

    def _blit(self, frame: Frame, key: tuple, make) -> None:
        w, h = frame.rect[2:]
        if self._overlay is None or self._overlay[0] != key:
            img = make()
            if self._overlay is not None:
                self.gl.release(self._overlay[1])
            tex = self.gl.texture((w, h), 4, np.ascontiguousarray(img[::-1]).tobytes())
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._overlay = (key, tex)
            self._image = img  # the 2D picture or the 3D view's title layer (RGBA, top row first), for explain
        frame.use()
        self.ctx.enable(moderngl.BLEND)
        self.ctx.disable(moderngl.DEPTH_TEST)
        self._overlay[1].use(0)
        self.blit.set(u_image=0)
        self.blit_vao.render(moderngl.TRIANGLES)
        self.ctx.disable(moderngl.BLEND)

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """3D: the primary ray's walk through the structure, its hit, the shadow ray and the shading (or the
        counter's heat); 2D: where the pixel lies in the structure (:mod:`demos.acceleration.explain`)."""
        from demos.acceleration.explain import explain_pixel

        img = self._image if self._overlay is not None and self._overlay[0][0] == self.values.view else None
        return explain_pixel(self.values, pixel, size, camera, overlay=img, picture_2d=img)

    # --- input and live numbers ----------------------------------------------------------------
    def _unit(self, x: float, y: float, size: tuple[int, int]) -> tuple[float, float] | None:
        """A view pixel as a point of the 2D panel's unit square (None outside it); as view2d lays it out."""
        from demos.acceleration.overlay import text_px

        w, h = size
        px = text_px(h)
        side = max(8, min(h - int(px * 2.2) - 2 * px, int(w * 0.58)))
        u, t = (x - int(px * 2.2)) / side, 1.0 - (y - int(px * 2.2)) / side
        return (u, t) if 0.0 <= u <= 1.0 and 0.0 <= t <= 1.0 else None

    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """2D view: left click puts the ray's origin there, right click aims the ray at the point."""
        if self.values.view != "2d":
            return None
        p = self._unit(x, y, size)
        if p is None:
            return None
        if button == 0:
            return {"ray_origin": p, "show_ray": True, "build_step": -1}
        o = self.values.ray_origin
        return {"ray_angle": float(np.degrees(np.arctan2(p[1] - o[1], p[0] - o[0]))), "show_ray": True,
                "build_step": -1}

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """3D: build time, memory, mean nodes and tests per ray and SAH cost of every structure (CPU)."""
        v = self.values
        if v.view == "2d":
            from demos.acceleration.view2d import structure_for

            s = structure_for(v)
            return {"nodes or cells": s.node_count(), "SAH cost": round(s.sah_cost(), 3),
                    "build ms": round(1e3 * s.build_seconds, 2)}
        return {"triangles": len(scene_triangles(v.mesh)),
                **cost_table(v.mesh, int(v.grid_res), int(v.hybrid_res))}

    # --- checks: the GPU side --------------------------------------------------------------------
    def _read(self, run: CheckRun, show: int, structure: str | None = None) -> np.ndarray:
        """One pass of the tracer at the check camera into an RGBA32F target, ``(h, w, 4)`` top row first."""
        with self.gl.offscreen(run.size, dtype="f4", depth=False) as target:
            self._trace(*check_camera(run.size), target.rect, show, structure)
            return target.read(components=4)

    def gpu_ids(self, run: CheckRun, structure: str | None = None) -> np.ndarray:
        """The triangle each primary ray hits (-1 for none), ``(h, w)`` int64."""
        return np.rint(self._read(run, RAW_PRIMARY, structure)[..., 1]).astype(np.int64)

    def gpu_t(self, run: CheckRun) -> np.ndarray:
        """The hit distance of every primary ray (-1 on a miss), ``(h, w)`` float64."""
        return self._read(run, RAW_PRIMARY)[..., 0].astype(np.float64)

    def gpu_counters(self, run: CheckRun) -> np.ndarray:
        """``(nodes visited, triangle tests)`` of every primary ray, ``(h, w, 2)`` int64."""
        return np.rint(self._read(run, RAW_PRIMARY)[..., 2:4]).astype(np.int64)

    def gpu_shadow_labels(self, run: CheckRun) -> np.ndarray:
        """0 no hit, 1 lit, 2 in shadow (the shadow ray towards the light is blocked), ``(h, w)`` int64."""
        return np.rint(self._read(run, RAW_SHADOW)[..., 0]).astype(np.int64)


DEMO = AccelerationDemo
