"""The colour demo's viewer side: three panels (chromaticity diagram, spectra, HDR), stories, input.

Layout (GL's bottom-left origin inside ``frame.rect``): the xy chromaticity diagram on the left;
on the right the spectra plot (top) and the HDR scene (bottom). In the spectra plot the left
button drags a node of the user spectrum (or adds one on empty space), the right button deletes
one (at least two stay). The colour-matching functions (``cmf``) are the tabulated CIE 1931 2°
observer by default; the 1964 10° table and the analytic Wyman–Sloan–Shirley fit are the others,
and ``compare_fit`` draws the fit against the 1931 table with the gap marked.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import moderngl
import numpy as np

from demos.color import reference as ref
from demos.color.annotate import Annotate
from demos.color.checks import CHECKS, LOCUS_CHECK_NM
from demos.color.notes import NOTES, STORIES
from demos.color.scene import (
    BG,
    CMF_COLORS,
    COL_BB,
    COL_CIE,
    COL_CUSTOM,
    COL_FIT,
    COL_GAP,
    COL_MONO,
    COL_SRGB,
    COL_TABLE,
    PANEL,
    SPEC_RANGE,
    TONEMAP_IDS,
    XY_RANGE,
    Rect,
    clamp_node,
    comparison_geometry,
    fit_gaps,
    layout,
    locus_fan,
    offset,
    pick_radius,
    spectra_xyz,
    static_geometry,
    text_scale,
)
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame, Updates
from viewer.draw import Dots, ThickLines, ortho_2d
from viewer.gl import capture, clip
from viewer.labels import Labels
from viewer.params import Bool, Choice, Float, ParamError, Points, Schema, Values, points_array

BUTTON_LEFT, BUTTON_RIGHT = 0, 1
CMF_UNIT = 1  # texture unit of the CMF tables (the HDR scene uses 0)


class ColorDemo(Demo):
    id = "color"
    title = "Colour: spectra, CIE XYZ, chromaticity, RGB and HDR"
    section = "6. Illumination"
    topics = ("power distribution of light", "colour-matching functions", "CIE 1931 XYZ", "CIE 1964 10° observer",
              "chromaticity",
              "CIE RGB", "sRGB", "blackbody", "high dynamic range", "exposure", "tone mapping")
    default_size = (960, 540)
    notes = NOTES
    stories = STORIES
    checks = CHECKS

    schema = Schema((
        Float("temperature", 6500.0, "Blackbody temperature T (Planck's law)", lo=1000.0, hi=40000.0,
              unit="K", log=True, group="spectra", when={"show_blackbody": True}),
        Choice("cmf", ref.DEFAULT_OBSERVER,
               "Colour-matching functions: the tabulated CIE 1931 2° observer, the CIE 1964 10° observer, or "
               "the analytic fit of Wyman, Sloan and Shirley 2013 (off by 0.235 in xy at 700 nm)",
               choices=ref.OBSERVERS, group="spectra"),
        Bool("compare_fit", False, "Draw the fit (red) against the CIE 1931 table (white): both loci, both "
             "Planckian loci, both CMF sets, the gap marked (yellow) at 380-410, 516 and 660-700 nm",
             group="diagram", when={"cmf": ("cie1931", "wyman2013")}),
        Float("wavelength", 550.0, "Wavelength of the monochromatic light", lo=380.0, hi=700.0, step=1.0,
              unit="nm", group="spectra", when={"show_monochromatic": True}),
        Points("custom", ((420.0, 0.15), (470.0, 0.6), (530.0, 0.35), (600.0, 0.9), (680.0, 0.2)),
               "User spectrum: (wavelength nm in 360..830, power in 0..1) nodes, linear between, 0 outside",
               dim=2, lo=0.0, hi=830.0, min_count=2, max_count=32, group="spectra", when={"show_custom": True}),
        Bool("show_blackbody", True, "Plot the blackbody and mark its chromaticity", group="spectra"),
        Bool("show_monochromatic", True, "Plot the monochromatic line and mark its chromaticity", group="spectra"),
        Bool("show_custom", True, "Plot the user spectrum and mark its chromaticity", group="spectra"),
        Bool("show_cmfs", True, "Draw the colour-matching functions x̄, ȳ, z̄ (scaled so z̄ peaks at 1)",
             group="spectra"),
        Choice("fill", "brightest", "Diagram fill: brightest colour of each chromaticity, or a fixed Y clipped at 1",
               choices=("brightest", "fixed Y"), group="diagram"),
        Float("diagram_Y", 0.35, "Luminance Y of the fill when fill = fixed Y", lo=0.01, hi=1.0, group="diagram",
              when={"fill": "fixed Y"}),
        Bool("mark_out_of_gamut", False, "Darken chromaticities that need a negative sRGB component",
             group="diagram"),
        Bool("show_gamuts", True, "Draw the sRGB (white) and CIE RGB (cyan) triangles and white points",
             group="diagram"),
        Bool("show_planckian", True, "Draw the Planckian locus (blackbodies from 1000 K to 40000 K)",
             group="diagram"),
        Float("ev", 0.0, "Exposure in stops: the HDR radiance is multiplied by 2^EV", lo=-12.0, hi=12.0,
              step=0.1, unit="EV", group="hdr"),
        Choice("tonemap", "reinhard", "Tone mapping: clamp (none), Reinhard L/(1+L), ACES filmic fit",
               choices=("clamp", "reinhard", "aces"), group="hdr"),
        Bool("show_clipping", False, "Zebra stripes where the display clips: red at 1, blue at 0", group="hdr"),
    ))

    @classmethod
    def validate(cls, values: Values) -> None:
        nodes = np.asarray(values.custom, dtype=np.float64).reshape(-1, 2)
        lam, power = nodes[:, 0], nodes[:, 1]
        if np.any(lam < ref.LAMBDA_MIN) or np.any(lam > ref.LAMBDA_MAX):
            bad = lam[(lam < ref.LAMBDA_MIN) | (lam > ref.LAMBDA_MAX)][0]
            raise ParamError(f"parameter 'custom': wavelength {bad:g} nm is outside "
                             f"{ref.LAMBDA_MIN:g}..{ref.LAMBDA_MAX:g} nm")
        if np.any(power > 1.0):
            raise ParamError(f"parameter 'custom': power {power[power > 1.0][0]:g} is outside 0..1")

    # --- GL ------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.diagram_prog = gl.program("color/diagram.vert", "color/diagram.frag")
        self.fans = {}
        for o in ref.OBSERVERS:  # one locus polygon per observer (a few hundred vertices each)
            fan = locus_fan(o)
            self.fans[o] = (gl.vertex_array(self.diagram_prog, [(gl.buffer(fan), "2f", "in_xy")]), len(fan))
        self.hdr_prog = gl.program("color/quad.vert", "color/hdr.frag")
        self.hdr_vao = gl.vertex_array(self.hdr_prog, [])
        scene = np.ascontiguousarray(ref.hdr_scene()[::-1], dtype=np.float32)  # GL's first row is the bottom
        self.hdr_tex = gl.texture(ref.HDR_SIZE, 3, scene.tobytes(), dtype="f4")
        self.hdr_tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.hdr_tex.repeat_x = self.hdr_tex.repeat_y = False
        self.convert_prog = gl.program("color/convert.vert", varyings=["out_color"])
        self.convert_vbo = gl.buffer(reserve=4096 * 12, dynamic=True)
        self.convert_vao = gl.vertex_array(self.convert_prog, [(self.convert_vbo, "3f", "in_color")])
        tables = np.stack([ref.cmf_table(o) for o in ref.TABLE_FILES]).astype(np.float32)  # (2, 471, 3)
        self.cmf_tex = gl.texture((tables.shape[1], tables.shape[0]), 3, tables.tobytes(), dtype="f4")
        self.cmf_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.integrate_prog = gl.program("color/integrate.vert", varyings=["out_xyz"])
        self.integrate_vbo = gl.buffer(reserve=2048 * 8, dynamic=True)
        self.integrate_vao = gl.vertex_array(self.integrate_prog, [(self.integrate_vbo, "1f 1f", "in_kind", "in_T")])
        self.lines = ThickLines(gl)
        self.dots = Dots(gl)
        self._drag: int | None = None
        self.annotate = Annotate(Labels(gl))
        self._scale = 1.0  # the last frame's label scale: the layout's text margins (and the hooks) follow it

    # --- drawing -------------------------------------------------------------------------------
    def draw_fill(self, rect: Rect, values: Values) -> None:
        """The locus fill into ``rect`` (window pixels; the viewport is set here)."""
        self.ctx.viewport = rect
        self.diagram_prog.set(u_mvp=ortho_2d(*XY_RANGE), u_rect=tuple(float(v) for v in rect),
                              u_xy_range=XY_RANGE, u_Y=float(values.diagram_Y),
                              u_brightest=int(values.fill == "brightest"), u_mark=int(values.mark_out_of_gamut))
        vao, n = self.fans[values.cmf]
        vao.render(moderngl.TRIANGLE_FAN, vertices=n)

    def draw_hdr(self, rect: Rect, values: Values) -> None:
        """The tone-mapped HDR scene into ``rect`` (window pixels)."""
        self.ctx.viewport = rect
        self.hdr_tex.use(0)
        self.hdr_prog.set(u_hdr=0, u_ev=float(values.ev), u_op=TONEMAP_IDS[values.tonemap],
                          u_clipping=int(values.show_clipping), u_origin=(float(rect[0]), float(rect[1])))
        self.hdr_vao.render(moderngl.TRIANGLE_STRIP, vertices=4)

    def render(self, frame: Frame) -> None:
        ctx = self.ctx
        x0, y0, w, h = frame.rect
        v = self.values
        self.annotate.labels.begin(frame)
        self._scale = self.annotate.labels.scale = text_scale((w, h), frame.scale)
        self._frame_scale = frame.scale
        L = layout((w, h), self._scale)
        frame.clear(frame.rect, BG)
        for r in (L.diagram, L.spectra, L.hdr):
            rr = offset(r, x0, y0)
            frame.clear((rr[0] + 1, rr[1] + 1, max(rr[2] - 2, 1), max(rr[3] - 2, 1)), PANEL)
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        scale = h / 540
        self.lines.scale = self.dots.scale = scale
        xyz = spectra_xyz(v)
        outer = tuple(ctx.scissor)
        try:
            for area, draw in ((L.diagram, lambda: self._diagram(offset(L.diagram_plot, x0, y0), v, xyz)),
                               (L.spectra, lambda: self._spectra(offset(L.spectra_plot, x0, y0), v)),
                               (L.hdr, lambda: self.draw_hdr(offset(L.hdr_image, x0, y0), v))):
                clip(ctx, offset(area, x0, y0))  # each plot's lines stay in its panel
                draw()
                ctx.scissor = outer
            self.annotate.draw(frame, L, v, {k: ref.xyz_to_xy(c) for k, c in xyz.items()})
        finally:
            ctx.scissor = outer
            ctx.disable(moderngl.BLEND)
            ctx.viewport = frame.rect

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """xy → XYZ → sRGB of the diagram's pixel, or exposure and tone curve of the HDR panel's."""
        from demos.color.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, getattr(self, "_frame_scale", 1.0))

    def _comparing(self, v: Values) -> bool:
        return bool(v.compare_fit) and v.cmf in ("cie1931", "wyman2013")

    def _diagram(self, rect: Rect, v: Values, xyz: dict[str, np.ndarray]) -> None:
        s = static_geometry(v.cmf)
        mvp = ortho_2d(*XY_RANGE)
        vp = (rect[2], rect[3])
        self.ctx.viewport = rect
        self.lines.segments(mvp, s["xy_grid"], (0.22, 0.23, 0.27, 1.0), 1.0, vp)
        self.lines.segments(mvp, s["xy_axes"], (0.55, 0.56, 0.6, 1.0), 1.5, vp)
        self.draw_fill(rect, v)
        self.lines.draw(mvp, s["locus_outline"], (0.85, 0.85, 0.88, 0.9), 1.5, vp)
        for tail in s["locus_tails"]:
            self.lines.draw(mvp, tail, (0.5, 0.5, 0.55, 0.9), 1.5, vp)
        comparing = self._comparing(v)
        if comparing:  # the fit (red) under the table (white): red shows only where they part
            c = comparison_geometry()
            if v.show_planckian:
                self.lines.draw(mvp, c["planckian"]["wyman2013"], COL_FIT, 4.0, vp)
            self.lines.draw(mvp, c["locus"]["wyman2013"], COL_FIT, 2.5, vp)
            self.lines.draw(mvp, c["locus"]["cie1931"], COL_TABLE, 1.5, vp)
        if v.show_planckian:
            self.lines.draw(mvp, s["planckian"], (0.08, 0.06, 0.05, 0.9), 2.0, vp)
        if comparing:
            self.lines.segments(mvp, c["gaps"], COL_GAP, 2.5, vp)
            self.dots.draw(mvp, c["fit_points"], COL_FIT, 8.0)
            self.dots.draw(mvp, c["table_points"], COL_TABLE, 8.0)
        if v.show_gamuts:
            self.lines.draw(mvp, s["cie_triangle"], COL_CIE, 2.5, vp)
            self.lines.draw(mvp, s["srgb_triangle"], COL_SRGB, 2.5, vp)
            self.dots.draw(mvp, np.array([ref.D65, ref.E_WHITE]), [(1, 1, 1, 1), (0.6, 0.6, 0.6, 1)], 9.0)
        pts, cols = [], []
        for key, show, col in (("blackbody", v.show_blackbody, COL_BB), ("monochromatic", v.show_monochromatic,
                                                                           COL_MONO), ("custom", v.show_custom,
                                                                                       COL_CUSTOM)):
            xy = ref.xyz_to_xy(xyz[key])
            if show and np.all(np.isfinite(xy)):
                pts.append(xy)
                cols.append(col)
        if pts:
            self.dots.draw(mvp, np.array(pts), np.array(cols), 15.0)

    def _spectra(self, rect: Rect, v: Values) -> None:
        s = static_geometry(v.cmf)
        mvp = ortho_2d(*SPEC_RANGE)
        vp = (rect[2], rect[3])
        self.ctx.viewport = rect
        self.lines.segments(mvp, s["spec_grid"], (0.22, 0.23, 0.27, 1.0), 1.0, vp)
        self.lines.segments(mvp, s["rainbow"], s["rainbow_colors"], 2.5, vp)
        if v.show_cmfs:
            if self._comparing(v):  # the fit in red under the table's curves (or the table under the fit's)
                other = "wyman2013" if v.cmf == "cie1931" else "cie1931"
                for curve in comparison_geometry()["cmf"][other]:
                    col = (*COL_FIT[:3], 0.6) if other == "wyman2013" else (*COL_TABLE[:3], 0.6)
                    self.lines.draw(mvp, curve, col, 4.0, vp)
            for i in range(3):
                self.lines.draw(mvp, s["cmf"][i], CMF_COLORS[i], 1.5, vp)
        lam = ref.WAVELENGTHS
        if v.show_blackbody:
            b = ref.planck(lam, v.temperature)
            self.lines.draw(mvp, np.stack([lam, b / b.max()], axis=1), COL_BB, 3.0, vp)
        if v.show_monochromatic:
            self.lines.draw(mvp, np.array([[v.wavelength, 0.0], [v.wavelength, 1.0]]), COL_MONO, 3.0, vp)
        if v.show_custom:
            nd = ref.sort_nodes(v.custom)
            curve = np.vstack([[nd[0, 0], 0.0], nd, [nd[-1, 0], 0.0]])
            self.lines.draw(mvp, curve, COL_CUSTOM, 3.0, vp)
            self.dots.draw(mvp, nd, COL_CUSTOM, 13.0)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """XYZ, xy, CIE RGB and sRGB of each spectrum; the HDR panel's clipped shares."""
        try:
            self.validate(self.values)
        except ParamError as exc:
            return {"error": str(exc)}
        out: dict[str, Any] = {}
        for key, xyz in spectra_xyz(self.values).items():
            xy = ref.xyz_to_xy(xyz)
            unit = xyz / xyz[1] if xyz[1] > 0 else xyz
            srgb = ref.xyz_to_srgb_linear(unit)
            out[key] = {"XYZ": np.round(xyz, 5), "xy": np.round(xy, 4),
                        "CIE RGB (Y=1)": np.round(ref.xyz_to_cie_rgb(unit), 4),
                        "linear sRGB (Y=1)": np.round(srgb, 4),
                        "negative": bool(np.any(srgb < 0))}
        v = self.values
        out["cmf"] = {"observer": ref.OBSERVER_TITLES[v.cmf], "k = 1/∫ȳ": round(ref.normalisation_k(v.cmf), 8)}
        if self._comparing(v):
            out["cmf"]["fit - CIE 1931 table, |Δxy|"] = {f"{lam:g} nm": round(d, 4) for lam, d in fit_gaps().items()}
        exposed = ref.expose(ref.hdr_scene(), v.ev)
        over, under = ref.clipping(exposed, ref.tonemap(exposed, v.tonemap))
        out["hdr"] = {"gain 2^EV": round(2.0 ** v.ev, 4), "overexposed %": round(100 * float(over.mean()), 2),
                      "underexposed %": round(100 * float(under.mean()), 2),
                      "scene range": f"{float(ref.hdr_scene().min()):.3g} .. {float(ref.hdr_scene().max()):.3g}"}
        return out

    # --- input: drag the user spectrum's nodes ------------------------------------------------
    def _to_plot(self, x: float, y: float, size: tuple[int, int]) -> tuple[np.ndarray, Rect]:
        r = layout(size, self._scale).spectra_plot
        gy = size[1] - y
        l0, l1, p0, p1 = SPEC_RANGE
        return np.array([l0 + (x - r[0]) / r[2] * (l1 - l0), p0 + (gy - r[1]) / r[3] * (p1 - p0)]), r

    def _node_pixels(self, size: tuple[int, int]) -> np.ndarray:
        r = layout(size, self._scale).spectra_plot
        l0, l1, p0, p1 = SPEC_RANGE
        nd = points_array(self.values.custom)
        px = r[0] + (nd[:, 0] - l0) / (l1 - l0) * r[2]
        py = size[1] - (r[1] + (nd[:, 1] - p0) / (p1 - p0) * r[3])
        return np.stack([px, py], axis=1)

    def mouse_press(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        """Left: pick a node to drag, or add one on empty space; right: delete one (two stay)."""
        q, r = self._to_plot(x, y, size)
        gy = size[1] - y
        if not (r[0] <= x <= r[0] + r[2] and r[1] <= gy <= r[1] + r[3]) or not self.values.show_custom:
            return None
        nd = points_array(self.values.custom)
        d = np.hypot(*(self._node_pixels(size) - (x, y)).T)
        i = int(np.argmin(d)) if len(d) and d.min() <= pick_radius(size) else None
        if button == BUTTON_LEFT:
            if i is None:
                if len(nd) >= self.schema.get("custom").max_count:
                    return {}
                self._drag = len(nd)
                return {"custom": np.vstack([nd, clamp_node(q)])}
            self._drag = i
            return {}
        if button == BUTTON_RIGHT and i is not None:
            return {"custom": np.delete(nd, i, axis=0)} if len(nd) > 2 else {}
        return None

    def mouse_drag(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        if self._drag is None:
            return None
        nd = points_array(self.values.custom)
        if self._drag >= len(nd):
            self._drag = None
            return None
        q, _ = self._to_plot(x, y, size)
        nd[self._drag] = clamp_node(q)
        return {"custom": nd}

    def mouse_release(self, x: float, y: float, button: int, size: tuple[int, int]) -> Updates | None:
        used = self._drag is not None
        self._drag = None
        return {} if used else None

    # --- GPU sides of the checks ------------------------------------------------------------
    def diagram_fill(self, run: CheckRun) -> np.ndarray:
        """The fill alone at the check's size over the whole target: ``(h, w, 3)`` uint8, top row first."""
        return self._offscreen(run.size, lambda rect: self.draw_fill(rect, run.values))

    def hdr_image(self, run: CheckRun) -> np.ndarray:
        """The HDR panel alone at the scene's own size: ``(h, w, 3)`` uint8, top row first."""
        return self._offscreen(run.size, lambda rect: self.draw_hdr(rect, run.values))

    def _offscreen(self, size: tuple[int, int], draw: Callable[[Rect], None]) -> np.ndarray:
        """What ``draw(rect)`` puts on the background at ``size``, no blending: ``(h, w, 3)`` uint8."""
        with self.gl.offscreen(size, depth=False) as target:
            target.clear(BG)
            self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
            draw(target.rect)
            return target.read()

    def convert(self, colors: np.ndarray, which: int) -> np.ndarray:
        """``(n, 3)`` colours through matrix ``which`` (0 XYZ→CIE RGB, 1 CIE RGB→XYZ, 2 XYZ→sRGB) in GLSL,
        captured by transform feedback: ``(n, 3)`` float64."""
        c = np.ascontiguousarray(colors, dtype=np.float32)
        self.convert_prog.set(u_which=which)
        self.convert_vbo.write(c.tobytes())
        return capture(self.convert_vao, len(c), 3)

    def _integrate(self, values: Values, records: np.ndarray) -> np.ndarray:
        """Run ``integrate.vert`` on ``records`` ``(n, 2)`` (kind, T or λ) with the CMFs of ``values.cmf``."""
        nd = ref.sort_nodes(values.custom)
        self.cmf_tex.use(CMF_UNIT)
        self.integrate_prog.set(u_k=ref.normalisation_k(values.cmf), u_node_count=len(nd), u_cmf_table=CMF_UNIT,
                                u_cmf=ref.OBSERVER_IDS[values.cmf])
        self.integrate_prog.write_array("u_nodes", nd)
        self.integrate_vbo.write(np.ascontiguousarray(records, dtype="f4").tobytes())
        return capture(self.integrate_vao, len(records), 3)

    def integrate_spectra(self, run: Any) -> np.ndarray:
        """XYZ of the blackbody at ``temperature`` and of the user spectrum, integrated in GLSL: ``(2, 3)``."""
        return self._integrate(run.values, np.array([[0.0, run.values.temperature], [1.0, 0.0]]))

    def spectral_locus(self, run: Any) -> np.ndarray:
        """``(x, y, Y)`` of monochromatic light at :data:`LOCUS_CHECK_NM`, evaluated in GLSL: ``(n, 3)``."""
        lam = LOCUS_CHECK_NM
        return self._integrate(run.values, np.column_stack([np.full(len(lam), 2.0), lam]))


DEMO = ColorDemo
