"""The transfer-function demo: GPU ray casting of a 3D texture with an editable transfer function.

GL objects: the scalar volume (R32F 3D texture), the pre-classified associated-colour volume
(RGBA32F 3D texture, built on the CPU by :func:`classify_voxels` when classification is
``pre``), the transfer function tabulated at 4096 values ``i / 4095`` (RGBA32F 4096×1, read
LINEAR at the texel centres, see :func:`tf_lut`), one full-screen triangle for the ray caster
and the editor's overlay triangles. All are rebuilt lazily in
:meth:`TransferFunctionDemo._sync` when the parameters they depend on change, so presets,
stories and the editor only ever change parameter values.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.transfer_function.checks import CHECKS
from demos.transfer_function.editor import (
    editor_geometry,
    editor_layout,
    hit_color_node,
    hit_opacity_node,
)
from demos.transfer_function.gpu_sides import SHOW, SHOW_CODE, GpuSides
from demos.transfer_function.notes import NOTES, STORIES
from demos.transfer_function.presets import DEFAULT_COLORS, DEFAULT_OPACITY, PRESET_NAMES
from demos.transfer_function.reference import (
    CAMERA,
    GRADIENT_REF,
    LIGHT,
    REFERENCE_STEP,
    classify_voxels,
    tf_lut,
    value_histogram,
)
from demos.transfer_function.scene import cast_settings, effective_nodes, volume_of
from demos.transfer_function.skipping import (
    LUT_SIZE,
    MACRO_CELL,
    MacroGrid,
    empty_cells,
    heat_colors,
    heat_max,
    minmax_grid,
)
from demos.transfer_function.volumes import FROG_TISSUES, Volume
from demos.transfer_function.words import editor_words, volume_title
from viewer.demo import Demo, Frame, Updates
from viewer.draw import Lines, ScaledPass, ortho_2d
from viewer.labels import Labels
from viewer.params import Bool, Choice, Color, File, Float, Int, ParamError, Points, Schema, Values

HIST_BINS = 128
MAX_NODES = 64
MOUSE_LEFT, MOUSE_RIGHT = 0, 1  # glfw's button numbers


VOLUMES = ("frog", "marschner_lobb", "synthetic", "file")
VOLUME_SUFFIXES = (".vti", ".vtk", ".mhd", ".mha", ".nrrd", ".nhdr", ".nii", ".nii.gz", ".dcm")


_BOX_EDGES = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)]



class TransferFunctionDemo(GpuSides, Demo):
    id = "transfer_function"
    title = "Volume rendering: ray casting and transfer functions"
    section = "8. Volume rendering"
    topics = ("volume rendering equation", "ray casting", "sampling and reconstruction", "transfer function",
              "pre-/post-interpolative classification", "ray integral", "front-to-back compositing",
              "back-to-front compositing", "opacity correction", "early ray termination")
    uses_camera = True
    camera_defaults = CAMERA
    default_size = (960, 540)
    checks = CHECKS
    interactive_step = 2.0  # the largest step growth while interacting (1: keep Δs)
    notes = NOTES

    schema = Schema((
        Choice("volume", "frog", "The scalar volume: the frog's labelled scan (pyvista), the Marschner-Lobb "
               "test signal, a synthetic field, or file: the file named by volume_file", choices=VOLUMES,
               group="volume"),
        File("volume_file", "", "Your own volume for volume=file (.vti, .mhd, .nrrd, ... anything pyvista "
             "reads as a uniform grid)", suffixes=VOLUME_SUFFIXES, group="volume", when={"volume": "file"}),
        Int("resolution", 128, "Largest side of the volume on the GPU in voxels (scans are downsampled, "
            "analytic volumes generated at this size)", lo=8, hi=128, unit="voxels", group="volume"),
        Choice("tf_preset", "auto", "Transfer function: a preset (auto: one that suits the volume), or "
               "custom (the two node lists; editing a preset's nodes switches to custom)", choices=PRESET_NAMES,
               group="transfer function"),
        Points("opacity_nodes", DEFAULT_OPACITY, "Custom opacity nodes (value, alpha), value normalised to "
               "[0, 1]; any order (sorted by value)", dim=2, lo=0.0, hi=1.0, min_count=1, max_count=MAX_NODES,
               group="transfer function", when={"tf_preset": "custom"}),
        Points("color_nodes", DEFAULT_COLORS, "Custom colour nodes (value, r, g, b); any order", dim=4,
               lo=0.0, hi=1.0, min_count=1, max_count=MAX_NODES, group="transfer function",
               when={"tf_preset": "custom"}),
        Choice("classification", "pre", "pre: classify voxels, then interpolate; post: interpolate the "
               "scalar, then classify", choices=("pre", "post"), group="transfer function"),
        Choice("reconstruction", "trilinear", "Reconstruction filter between voxels",
               choices=("trilinear", "nearest"), group="sampling"),
        Float("step", REFERENCE_STEP, "Ray step Δs in world units (the volume's longest side is 1)",
              lo=0.001, hi=0.1, step=0.0005, unit="world", log=True, group="sampling"),
        Bool("opacity_correction", True, "alpha' = 1 - (1 - alpha)^(Δs/Δs0) with Δs0 = 0.005", group="sampling"),
        Choice("compositing", "front_to_back", "Order of the compositing recurrence",
               choices=("front_to_back", "back_to_front"), group="compositing"),
        Float("termination", 0.99, "Early ray termination: front-to-back stops once the opacity reaches "
              "this (1 = never early)", lo=0.05, hi=1.0, step=0.01, group="compositing",
              when={"compositing": "front_to_back"}),
        Bool("shading", True, "Gradient (central differences) shading with a head light", group="compositing"),
        Bool("skipping", True, "Empty-space skipping: walk the macro cells by 3D-DDA and jump over those where the "
             "transfer function's opacity is 0 over the cell's [min, max] (front-to-back; same image, fewer "
             "samples)", group="skipping"),
        Int("macro_cell", MACRO_CELL, "Voxels per macro-cell side B of the min-max grid", lo=2, hi=32,
            unit="voxels", group="skipping"),
        Choice("show", "volume", "volume: the ray-cast picture; skipped_cells: how many empty macro cells each "
               "ray skipped (heat map)", choices=SHOW, group="skipping"),
        Color("background", (0.09, 0.09, 0.11), "Background behind the volume", group="view"),
        Bool("show_editor", True, "Show the transfer-function editor inset", group="view"),
        Bool("show_box", True, "Outline the volume's box", group="view"),
        Float("render_scale", 1.0, "Rays per pixel side: cast at this fraction of the view's resolution and "
              "upscale (the window lowers it by itself while you drag, then refines to 1)", lo=0.25, hi=1.0,
              step=0.05, group="view"),
    ))

    stories = STORIES  # each step is self-contained (defaults + its own parameters)

    @classmethod
    def validate(cls, values: Values) -> None:
        """A file source needs ``volume_file``; the rest is range-checked or clamped (nodes in any
        order are sorted; zero opacity renders the background)."""
        if values.volume == "file" and not values.volume_file:
            raise ParamError("volume=file reads the file named by volume_file, which is empty "
                             "(e.g. --set volume=file --set volume_file=scan.vti)")

    # --- GL ----------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.prog = gl.program("transfer_function/fullscreen.vert", "transfer_function/raycast.frag")
        self.tri = gl.buffer(np.array([[-1.0, -1.0], [3.0, -1.0], [-1.0, 3.0]], dtype="f4"))
        self.vao = gl.vertex_array(self.prog, [(self.tri, "2f", "in_position")])
        self.lines = Lines(gl, capacity=16384)
        self.scaled = ScaledPass(gl)
        self.labels = Labels(gl)
        self._scale = 1.0  # the last frame's label scale: the editor's layout (and its hooks) follow it
        self.lut = gl.texture((LUT_SIZE, 1), 4, dtype="f4")
        self.lut.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.lut.repeat_x = self.lut.repeat_y = False
        self.volume_tex: moderngl.Texture3D | None = None
        self.classified_tex: moderngl.Texture3D | None = None
        self.macro_tex: moderngl.Texture3D | None = None  # 1 per empty macro cell
        self.macro: MacroGrid | None = None
        self.volume: Volume | None = None
        self.histogram = np.zeros(HIST_BINS, dtype=np.int64)
        self._keys: dict[str, Any] = {}
        self._drag: tuple[str, int] | None = None
        self._edit: tuple[np.ndarray, np.ndarray] | None = None  # the nodes the editor's last update set
        self._sync()

    def _texture3d(self, data: np.ndarray, components: int) -> moderngl.Texture3D:
        nz, ny, nx = data.shape[:3]
        tex = self.gl.texture3d((nx, ny, nz), components, np.ascontiguousarray(data, dtype="f4").tobytes(),
                                dtype="f4")
        tex.repeat_x = tex.repeat_y = tex.repeat_z = False  # CLAMP_TO_EDGE
        return tex

    def _sync(self) -> None:
        """Rebuild what the current parameters need and the GPU lacks (volume, LUT, pre-classified volume)."""
        v = self.values
        vol_key = (v.volume, v.resolution, v.volume_file if v.volume == "file" else "")
        if self._keys.get("volume") != vol_key:
            vol = volume_of(v)
            if self.volume_tex is not None:
                self.gl.release(self.volume_tex)
                self.volume_tex = None
            self.volume_tex = self._texture3d(vol.data, 1)
            self.volume = vol
            self.histogram = value_histogram(vol.data, HIST_BINS)
            self._keys["volume"] = vol_key
        opacity, colors = effective_nodes(v)
        tf_key = (opacity.tobytes(), colors.tobytes())
        if self._keys.get("tf") != tf_key:
            self.lut.write(tf_lut(opacity, colors, LUT_SIZE).astype("f4").tobytes())
            self._keys["tf"] = tf_key
        if v.classification == "pre" and self._keys.get("classified") != (vol_key, tf_key):
            if self.classified_tex is not None:
                self.gl.release(self.classified_tex)
                self.classified_tex = None
            self.classified_tex = self._texture3d(classify_voxels(self.volume.data, opacity, colors), 4)
            self._keys["classified"] = (vol_key, tf_key)
        if self._keys.get("macro") != (vol_key, v.macro_cell):  # the min-max grid: when the volume changes
            self.macro = minmax_grid(self.volume.data, v.macro_cell)
            self._keys["macro"] = (vol_key, v.macro_cell)
        if self._keys.get("empty") != (vol_key, v.macro_cell, tf_key):  # which cells are empty: per TF
            if self.macro_tex is not None:
                self.gl.release(self.macro_tex)
            self.macro_tex = self._texture3d(empty_cells(self.macro, opacity).astype(np.float32), 1)
            self.macro_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._keys["empty"] = (vol_key, v.macro_cell, tf_key)
        filt = moderngl.LINEAR if v.reconstruction == "trilinear" else moderngl.NEAREST
        for tex in (self.volume_tex, self.classified_tex):
            if tex is not None:
                tex.filter = (filt, filt)

    def changed(self, names: set[str]) -> None:
        """A preset or story replaced the nodes: forget a drag in progress, then rebuild lazily.

        The editor's own updates (what its hooks returned, applied by the session) keep the drag."""
        edit, self._edit = self._edit, None
        if names & {"tf_preset", "opacity_nodes", "color_nodes"} and not self._is_edit(edit):
            self._drag = None

    def _is_edit(self, edit: tuple[np.ndarray, np.ndarray] | None) -> bool:
        """Whether the current nodes are the ones the editor's last update set."""
        v = self.values
        return (edit is not None and v.tf_preset == "custom"
                and np.array_equal(np.asarray(v.opacity_nodes, dtype=np.float64), edit[0])
                and np.array_equal(np.asarray(v.color_nodes, dtype=np.float64), edit[1]))

    def _cast(self, view: np.ndarray, proj: np.ndarray, vp: tuple[int, int, int, int], show: int,
              skipping: bool, lod: float = 1.0) -> None:
        """One pass of the ray caster into the bound target's viewport ``vp`` (step ``lod Δs``)."""
        ctx, s = self.ctx, cast_settings(self.values)
        ctx.viewport = vp
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.BLEND)
        self.volume_tex.use(0)
        (self.classified_tex if s["classification"] == "pre" else self.volume_tex).use(1)
        self.lut.use(2)
        self.macro_tex.use(3)
        nx, ny, nz = self.volume.dims
        voxel_world = (s["box_max"] - s["box_min"]) / np.array([nx, ny, nz], dtype=np.float64)
        self.prog.set(
            u_volume=0, u_classified=1, u_tf=2, u_macro=3,
            u_inv_view_proj=np.linalg.inv(proj @ view), u_eye=np.linalg.inv(view)[:3, 3],
            u_viewport=np.array(vp, dtype=np.float64), u_box_min=s["box_min"], u_box_max=s["box_max"],
            u_classification=1 if s["classification"] == "pre" else 0,
            u_compositing=0 if s["compositing"] == "front_to_back" else 1,
            u_step=float(s["step"]) * lod, u_ref_step=REFERENCE_STEP, u_opacity_correction=bool(s["opacity_correct"]),
            u_termination=float(s["termination"]), u_shading=bool(s["shading"]),
            u_background=np.asarray(s["background"], dtype=np.float64),
            u_voxel_tex=1.0 / np.array([nx, ny, nz], dtype=np.float64), u_voxel_world=voxel_world,
            u_light=np.asarray(LIGHT, dtype=np.float64), u_gradient_ref=GRADIENT_REF,
            u_skipping=bool(skipping), u_show=show, u_show_max=heat_max(self.macro.res),
            u_macro_res=tuple(int(r) for r in self.macro.res),
            u_macro_size=self.macro.world_size(s["box_min"], s["box_max"], (nx, ny, nz)),
        )
        self.vao.render(moderngl.TRIANGLES)

    def _lod(self, frame: Frame) -> float:
        """While the window lowers the render scale (the user is interacting) the step grows with the
        pixels, ``Δs / √scale`` up to ``interactive_step Δs`` (VTK's automatic sample distances);
        opacity correction keeps the look, and the converged frame (scale 1) uses ``Δs`` itself."""
        scale = self.scaled.scale
        if getattr(frame, "budget", 1.0) >= 1.0 or scale >= 1.0:
            return 1.0
        return float(min(self.interactive_step, 1.0 / np.sqrt(scale)))

    def render(self, frame: Frame) -> None:
        self._sync()
        vw, vh = frame.view_size
        vp = self.scaled.begin(frame, self.values.render_scale)
        cam = frame.camera
        view, proj = cam.view(), cam.projection(vw / max(vh, 1))
        self._cast(view, proj, vp, SHOW_CODE[self.values.show], self.values.skipping, self._lod(frame))
        self.scaled.end(frame)
        s = cast_settings(self.values)
        if self.values.show_box:
            self._draw_box(proj @ view, s["box_min"], s["box_max"])
        self.labels.begin(frame)
        self._scale = self.labels.scale
        rect = frame.rect
        if self.values.show == "skipped_cells":  # the bar first: the title keeps clear of it
            rect = self.labels.colorbar(rect, heat_colors(), 0.0, heat_max(self.macro.res),
                                        "empty macro cells skipped per ray")
        volume_title(self.labels, rect, self.values, self.volume)
        if self.values.show_editor:
            self.ctx.viewport = frame.rect  # the labels leave the viewport on their last rect
            self._draw_editor((vw, vh))
            editor_words(self.labels, frame.rect, editor_layout((vw, vh), self._scale), self.volume)

    def _draw_box(self, mvp: np.ndarray, bmin: np.ndarray, bmax: np.ndarray) -> None:
        corners = np.array([[(bmin, bmax)[(c >> a) & 1][a] for a in range(3)] for c in range(8)])
        segs = np.array([[corners[a], corners[b]] for a, b in _BOX_EDGES]).reshape(-1, 3)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.lines.draw(mvp, segs, (0.7, 0.72, 0.8, 0.35))
        self.ctx.disable(moderngl.BLEND)

    def _draw_editor(self, size: tuple[int, int]) -> None:
        opacity, colors = effective_nodes(self.values)
        key = (size, self._scale, opacity.tobytes(), colors.tobytes(), self._drag, self._keys.get("volume"))
        if self._keys.get("editor", (None,))[0] != key:  # the same editor as last frame: its triangles too
            lay = editor_layout(size, self._scale)
            self._keys["editor"] = (key, editor_geometry(lay, self.histogram, opacity, colors, self._drag))
        pos, col = self._keys["editor"][1]
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.lines.draw(ortho_2d(0.0, size[0], size[1], 0.0), pos, col, mode=moderngl.TRIANGLES)
        self.ctx.disable(moderngl.BLEND)

    # --- the editor's mouse handling ---------------------------------------------------------------
    def _nodes_update(self, opacity: np.ndarray, colors: np.ndarray) -> Updates:
        """Edits always land in the custom nodes (a preset being edited is copied there first)."""
        opacity, colors = np.asarray(opacity, dtype=np.float64), np.asarray(colors, dtype=np.float64)
        self._edit = (opacity, colors)
        return {"tf_preset": "custom", "opacity_nodes": opacity, "color_nodes": colors}

    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """Inside the editor: right button deletes a node, left picks one or adds an opacity node."""
        if not self.values.show_editor:
            return None
        lay = editor_layout(size, self._scale)
        if not lay.inside(x, y):
            return None
        opacity, colors = (np.array(a) for a in effective_nodes(self.values))
        i = hit_opacity_node(lay, opacity, x, y)
        j = hit_color_node(lay, colors, x, y) if i is None else None
        if button == MOUSE_RIGHT:
            if i is not None and len(opacity) > 1:
                return self._nodes_update(np.delete(opacity, i, axis=0), colors)
            if j is not None and len(colors) > 1:
                return self._nodes_update(opacity, np.delete(colors, j, axis=0))
            return {}
        if button != MOUSE_LEFT:
            return {}
        if i is not None:
            self._drag = ("opacity", i)
        elif j is not None:
            self._drag = ("color", j)
        elif lay.inside(x, y, lay.plot, margin=4.0) and len(opacity) < MAX_NODES:
            self._drag = ("opacity", len(opacity))
            return self._nodes_update(np.vstack([opacity, lay.to_node(x, y)]), colors)
        return {}

    def mouse_drag(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """The dragged node follows the mouse: one nodes update per event."""
        if self._drag is None:
            return None
        lay = editor_layout(size, self._scale)
        value, alpha = lay.to_node(x, y)
        opacity, colors = (np.array(a) for a in effective_nodes(self.values))
        kind, i = self._drag
        if kind == "opacity" and i < len(opacity):
            opacity[i] = (value, alpha)
        elif kind == "color" and i < len(colors):
            colors[i, 0] = value
        else:
            self._drag = None
            return None
        return self._nodes_update(opacity, colors)

    def mouse_release(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        was = self._drag is not None
        self._drag = None
        return {} if was else None

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """The volume and what one ray does with it (for the UI)."""
        vol = self.volume
        if vol is None:
            return {}
        bmin, bmax = vol.box()
        diag = float(np.linalg.norm(bmax - bmin))
        out = {"volume": vol.name, "voxels (nx, ny, nz)": vol.dims, "value range": vol.value_range,
               "box": (bmin.tolist(), bmax.tolist()), "max samples per ray": int(np.ceil(diag / self.values.step)),
               "dragging": self._drag}
        if self.macro is not None and self.macro_tex is not None:
            out["macro cells (x, y, z)"] = tuple(int(r) for r in self.macro.res)
        if self.values.volume == "frog":
            out["tissues (label: name)"] = FROG_TISSUES
        return out

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The samples along the pixel's ray: values, classification, compositing, the skipped cells."""
        from demos.transfer_function.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera, self._scale)


DEMO = TransferFunctionDemo
