"""The lobe view: the 3D lobe of f_r(ωo, ωi) for the chosen light direction ωi (left), its polar
slice in the plane of incidence (top right) and the same slice as a graph of f_r against θo
(bottom right). The lobe is displaced in GLSL (``brdf/lobe.vert``); the slices are GLSL values
captured by transform feedback (``brdf/capture.vert``), so both pictures show the shader's BRDF.
"""

from __future__ import annotations

import moderngl
import numpy as np

from demos.brdf.overlay import DIM, Overlay, Text, fit, text_px
from demos.brdf.passes import material_uniforms
from demos.brdf.reference import Material, direction, evaluate, mirror_direction
from viewer.demo import Frame
from viewer.draw import ThickLines, ortho_2d
from viewer.gl import GLResources, capture, clip

LOBE_RES = (64, 128)  # θ rows × φ columns of the hemisphere mesh
SLICE_N = 361
PANEL = (0.10, 0.11, 0.14)
GRID = (0.30, 0.32, 0.38, 1.0)
AXIS = (0.78, 0.80, 0.86, 1.0)
LIGHT = (1.0, 0.86, 0.3, 1.0)
MIRROR = (0.55, 0.85, 1.0, 1.0)
CURVE = (1.0, 0.55, 0.25, 1.0)
NORMAL = (0.92, 0.94, 1.0, 1.0)


def local_to_world(p: np.ndarray) -> np.ndarray:
    """Local (x, y, z = normal) to world (x, z, −y): the surface normal points up (y)."""
    p = np.asarray(p, dtype=np.float64)
    return np.stack([p[..., 0], p[..., 2], -p[..., 1]], axis=-1)


def hemisphere_mesh(rows: int, cols: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit directions of the upper hemisphere on a (θ, φ) grid ``((rows+1)(cols+1), 3)`` and the
    triangle indices ``(2 rows cols, 3)``."""
    th = np.linspace(0, np.pi / 2, rows + 1)
    ph = np.linspace(0, 2 * np.pi, cols + 1)
    t, p = np.meshgrid(th, ph, indexing="ij")
    d = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = (i * (cols + 1) + j).ravel()
    b, c, e = a + 1, a + cols + 1, a + cols + 2
    return d, np.concatenate([np.stack([a, c, b], 1), np.stack([b, c, e], 1)])


def slice_directions(phi_i: float) -> tuple[np.ndarray, np.ndarray]:
    """Signed θo from −90° (light side) to 90° (mirror side) and the ωo ``(SLICE_N, 3)`` of the plane of incidence."""
    th = np.linspace(-90.0, 90.0, SLICE_N)
    t, p = np.radians(th), np.radians(phi_i)
    d = np.stack([-np.sin(t) * np.cos(p), -np.sin(t) * np.sin(p), np.cos(t)], 1)
    return th, d


def lobe_layout(rect: tuple[int, int, int, int]) -> tuple[tuple[int, int, int, int], ...]:
    """GL rects of the 3D lobe (left), the polar slice (top right) and the graph (bottom right) in ``rect``."""
    x, y, w, h = rect
    left = (x, y, max(1, int(w * 0.56)), h)
    right_w = w - left[2]
    return left, (x + left[2], y + h // 2, right_w, h - h // 2), (x + left[2], y, right_w, h // 2)


def polar_plot_rect(rect: tuple[int, int, int, int], px: int) -> tuple[int, int, int, int]:
    """The polar plot's GL rect (a half disc: x in [−1, 1], y in [0, 1]) inside the top-right panel ``rect``."""
    x, y, w, h = rect
    size = max(8, int(min(w * 0.42, h - 2.4 * px - 3.2 * px)))
    cx, cy = x + w // 2, y + int(2.8 * px)
    return (cx - size, cy, 2 * size, size)


def graph_plot_rect(rect: tuple[int, int, int, int], px: int) -> tuple[int, int, int, int]:
    """The graph's GL rect (θo from −90° to 90° across, f_r up) inside the bottom-right panel ``rect``."""
    x, y, w, h = rect
    ml, mb, mt, mr = int(4.2 * px), int(2.6 * px), int(2.4 * px), int(1.2 * px)
    return (x + ml, y + mb, max(8, w - ml - mr), max(8, h - mb - mt))


def graph_top(fmax: float) -> tuple[float, float]:
    """The graph's value axis: ``(step, top)`` round numbers above ``1.08 f_max``."""
    step = _nice(fmax * 1.08 / 4)
    return step, step * np.ceil(fmax * 1.08 / step)


class LobeView:
    def __init__(self, gl: GLResources, capture_in, lines: ThickLines, overlay: Overlay) -> None:
        self.gl = gl
        self.program = gl.program("brdf/lobe.vert", "brdf/lobe.frag", varyings=["v_lobe"])
        dirs, tris = hemisphere_mesh(*LOBE_RES)
        self.dirs = dirs
        vbo = gl.buffer(dirs.astype("f4"))
        ibo = gl.buffer(tris.astype("i4"))
        self.vao = gl.vertex_array(self.program, [(vbo, "3f", "in_dir")], ibo)
        self.capture_vao = gl.vertex_array(self.program, [(vbo, "3f", "in_dir")])
        self.n_index = tris.size
        self.capture_in = capture_in  # the demo's capture.vert input (wo, wi, u)
        self.lines, self.overlay = lines, overlay
        self._slice_key: tuple | None = None
        self._slice: tuple[np.ndarray, np.ndarray] | None = None

    # --- GPU values ------------------------------------------------------------------------
    def uniforms(self, m: Material, wi: np.ndarray) -> dict:
        f = evaluate(m, self.dirs, wi[None])
        fmax = float(f.max()) if f.size and f.max() > 0 else 1.0
        return {**material_uniforms(m), "u_wi": tuple(float(x) for x in wi), "u_scale": 1.0 / fmax}, fmax

    def capture_lobe(self, m: Material, wi: np.ndarray) -> np.ndarray:
        """The lobe's vertices as the shader places them: ``(n, 4)`` rows of local position and f."""
        u, _ = self.uniforms(m, wi)
        self.program.set(u_mvp=np.eye(4), **u)
        return capture(self.capture_vao, len(self.dirs), 4)

    def slice_values(self, m: Material, wi: np.ndarray, phi_i: float) -> tuple[np.ndarray, np.ndarray]:
        """``(θo in degrees, f_r)`` along the plane of incidence, from the GLSL ``brdf_eval``."""
        key = (tuple(sorted(m.items())), tuple(wi), phi_i)
        if key != self._slice_key:
            th, wo = slice_directions(phi_i)
            rows = np.hstack([wo, np.broadcast_to(wi, wo.shape), np.zeros((len(wo), 2))])
            n = self.capture_in.write(rows)
            self.capture_in.program.set(**material_uniforms(m))
            out = capture(self.capture_in.vao, n, 8)
            self._slice, self._slice_key = (th, out[:, 0]), key
        return self._slice

    # --- drawing ---------------------------------------------------------------------------
    def draw(self, frame: Frame, m: Material, theta_i: float, phi_i: float, scale: float) -> list[Text]:
        left, top, bottom = lobe_layout(frame.rect)
        wi = direction(theta_i, phi_i)
        texts = self._lobe(frame, left, m, wi, theta_i, phi_i, scale)
        th, f = self.slice_values(m, wi, phi_i)
        texts += self._polar(frame, top, th, f, theta_i, m, scale)
        texts += self._graph(frame, bottom, th, f, theta_i, m, scale)
        return texts

    def _lobe(self, frame: Frame, rect, m: Material, wi, theta_i, phi_i, scale) -> list[Text]:
        ctx = self.gl.ctx
        frame.clear(rect, PANEL[:3])
        ctx.viewport = rect
        previous = clip(ctx, rect)
        cam = frame.camera
        mvp = cam.projection(rect[2] / max(rect[3], 1)) @ cam.view()
        vp = (rect[2], rect[3])
        ring = np.array([[np.cos(a), 0, np.sin(a)] for a in np.linspace(0, 2 * np.pi, 97)])
        self.lines.draw(mvp, ring, GRID, 1.5, vp)
        self.lines.draw(mvp, ring * 0.5, GRID, 1.0, vp)
        self.lines.segments(mvp, np.array([[[-1, 0, 0], [1, 0, 0]], [[0, 0, -1], [0, 0, 1]]]), GRID, 1.0, vp)
        wiw, rw = local_to_world(wi) * 1.35, local_to_world(mirror_direction(wi)) * 1.35
        self.lines.draw(mvp, np.array([[0, 0, 0], [0, 1.3, 0]]), NORMAL, 2.5, vp)
        self.lines.draw(mvp, np.array([wiw, [0, 0, 0]]), LIGHT, 3.5, vp)
        self.lines.draw(mvp, np.array([[0, 0, 0], rw]), MIRROR, 2.0 if m["type"] != "mirror" else 5.0, vp)
        u, fmax = self.uniforms(m, wi)
        if m["type"] != "mirror":
            ctx.enable(moderngl.DEPTH_TEST)
            self.program.set(u_mvp=mvp, u_fmax=fmax, u_eye=tuple(float(c) for c in cam.eye), **u)
            self.vao.render(moderngl.TRIANGLES, vertices=self.n_index)
            ctx.disable(moderngl.DEPTH_TEST)
        ctx.scissor = previous
        px = text_px(frame.rect[3], frame.scale)

        def at(p, text, color):
            c = mvp @ np.r_[p, 1.0]
            if c[3] <= 1e-9:
                return []
            sx, sy = (c[0] / c[3] + 1) * 0.5 * rect[2], (1 - c[1] / c[3]) * 0.5 * rect[3]
            sx = float(np.clip(sx, 0.1 * rect[2], 0.88 * rect[2]))  # labels stay inside their panel
            sy = float(np.clip(sy, 0.12 * rect[3], 0.95 * rect[3]))
            return [Text(text, rect[0] - frame.rect[0] + sx, frame.rect[3] - (rect[1] - frame.rect[1]) - rect[3] + sy,
                         px, color, "mm", box=True)]

        what = ("δ: all light leaves along R" if m["type"] == "mirror"
                else f"radius ∝ f_r(ωo, ωi), max {fmax:.3g} sr⁻¹")
        out = fit([Text(f"3D lobe: light from θi = {theta_i:.0f}°, φi = {phi_i:.0f}°", 8, 6, px, box=True),
                   Text(what, 8, 6 + 1.4 * px, int(px * 0.9), DIM, box=True)], rect[2] - 16)
        out += at(np.array([0, 1.42, 0]), "N", NORMAL_T)
        out += at(wiw * 1.08, "ωi (light)", LIGHT_T)
        out += at(rw * 1.08, "R(ωi)", MIRROR_T)
        return out

    def _polar(self, frame: Frame, rect, th, f, theta_i, m: Material, scale) -> list[Text]:
        frame.clear((rect[0] + 2, rect[1] + 2, rect[2] - 4, rect[3] - 4), PANEL[:3])
        px = text_px(frame.rect[3], frame.scale)
        x, y, _w, h = rect
        plot = polar_plot_rect(rect, px)
        self.gl.ctx.viewport = plot
        mvp = ortho_2d(-1.0, 1.0, 0.0, 1.0)
        vp = (plot[2], plot[3])
        fmax = float(np.max(f)) if np.max(f) > 0 else 1.0
        a = np.radians(np.linspace(-90, 90, 91))
        arc = np.stack([np.sin(a), np.cos(a)], 1)
        for r in (0.25, 0.5, 0.75, 1.0):
            self.lines.draw(mvp, arc * r, GRID if r < 1 else AXIS, 1.0 if r < 1 else 1.5, vp)
        for deg in range(-90, 91, 30):
            t = np.radians(deg)
            self.lines.draw(mvp, np.array([[0, 0], [np.sin(t), np.cos(t)]]), GRID, 1.0, vp)
        t = np.radians(th)
        r = f / fmax
        tl, tr = np.radians(-theta_i), np.radians(theta_i)
        self.lines.draw(mvp, np.array([[np.sin(tl) * 1.0, np.cos(tl) * 1.0], [0, 0]]), LIGHT, 2.5, vp)
        self.lines.draw(mvp, np.array([[0, 0], [np.sin(tr), np.cos(tr)]]), MIRROR, 1.5, vp)
        if m["type"] != "mirror":
            self.lines.draw(mvp, np.stack([r * np.sin(t), r * np.cos(t)], 1), CURVE, 3.0, vp)
        fx, fy = frame.rect[0], frame.rect[1] + frame.rect[3]  # to view pixels, origin top-left

        def px_of(u, v):
            return plot[0] - fx + (u + 1) / 2 * plot[2], fy - (plot[1] + v * plot[3])

        out = fit([Text("Plane of incidence (polar): f_r(ωo, ωi) against θo", x - fx + 8, fy - (y + h) + 6, px,
                        box=True)], rect[2] - 16)
        small = int(px * 0.8)
        for deg in range(-90, 91, 30):
            tt = np.radians(deg)
            out.append(Text(f"{deg}°", *px_of(1.1 * np.sin(tt), 1.07 * np.cos(tt)), small, DIM, "mm"))
        for rr in (0.5, 1.0):
            out.append(Text(f"{rr * fmax:.3g}", *px_of(-rr, -0.03), small, DIM, "mt"))
        out.append(Text("f_r (sr⁻¹) on the rings", *px_of(-0.75, -0.03 - 1.2 * small / plot[3]), small, DIM, "mt"))
        out.append(Text("light side ← θo → mirror side", *px_of(0.55, -0.03), small, DIM, "mt"))
        return out if plot[3] >= 5 * px else out[:1]  # a thumbnail's plot has no room for its ticks

    def _graph(self, frame: Frame, rect, th, f, theta_i, m: Material, scale) -> list[Text]:
        frame.clear((rect[0] + 2, rect[1] + 2, rect[2] - 4, rect[3] - 4), PANEL[:3])
        px = text_px(frame.rect[3], frame.scale)
        x, y, _w, h = rect
        plot = graph_plot_rect(rect, px)
        self.gl.ctx.viewport = plot
        fmax = float(np.max(f)) if np.max(f) > 0 else 1.0
        step, top = graph_top(fmax)
        mvp = ortho_2d(-90, 90, 0, top)
        vp = (plot[2], plot[3])
        for deg in range(-90, 91, 30):
            self.lines.draw(mvp, np.array([[deg, 0], [deg, top]]), GRID, 1.0, vp)
        ticks = np.arange(0, top + step / 2, step)
        for v in ticks:
            self.lines.draw(mvp, np.array([[-90, v], [90, v]]), GRID, 1.0, vp)
        self.lines.draw(mvp, np.array([[-90, top], [-90, 0], [90, 0]]), AXIS, 1.5, vp)
        self.lines.draw(mvp, np.array([[-theta_i, 0], [-theta_i, top]]), LIGHT, 2.0, vp)
        self.lines.draw(mvp, np.array([[theta_i, 0], [theta_i, top]]), MIRROR, 1.5, vp)
        if m["type"] != "mirror":
            self.lines.draw(mvp, np.stack([th, f], 1), CURVE, 3.0, vp)
        fx, fy = frame.rect[0], frame.rect[1] + frame.rect[3]

        def px_of(u, v):
            return plot[0] - fx + (u + 90) / 180 * plot[2], fy - (plot[1] + v / top * plot[3])

        small = int(px * 0.8)
        out = fit([Text("The same slice: f_r against θo", x - fx + 8, fy - (y + h) + 6, px, box=True)], rect[2] - 16)
        out += [Text(f"{d}°", *px_of(d, 0), small, DIM, "mt") for d in range(-90, 91, 30)]
        out += [Text(f"{v:.3g}", plot[0] - fx - 4, px_of(0, v)[1], small, DIM, "rm") for v in ticks]
        out.append(Text("θo (negative: light side)", *px_of(0, 0), small, DIM, "ma"))
        out[-1] = Text(out[-1].text, out[-1].x, out[-1].y + 1.2 * px, small, DIM, "ma")
        out.append(Text("f_r (sr⁻¹)", plot[0] - fx + 6, fy - (plot[1] + plot[3]) + 4, small, DIM, "la", box=True))
        if m["type"] == "mirror":
            out.append(Text("a mirror's f_r is a delta at θo = θi: no finite value to plot", *px_of(0, top * 0.6),
                            px, WHITE_T, "mm", box=True))
        out.append(Text("light", *px_of(-theta_i, top), small, LIGHT_T, "mb"))
        out.append(Text("mirror", *px_of(theta_i, top), small, MIRROR_T, "mb"))
        return out if plot[3] >= 5 * px else out[:1]  # a thumbnail's plot has no room for its ticks


def _rgba8(c) -> tuple[int, int, int, int]:
    return tuple(round(255 * v) for v in c)


LIGHT_T, MIRROR_T, NORMAL_T, WHITE_T = _rgba8(LIGHT), _rgba8(MIRROR), _rgba8(NORMAL), _rgba8(NORMAL)


def _nice(v: float) -> float:
    """The next 'round' number ≥ v (1, 2, 2.5, 5 × 10^k), for axis tops."""
    if v <= 0:
        return 1.0
    e = 10 ** np.floor(np.log10(v))
    for s in (1, 2, 2.5, 5, 10):
        if s * e >= v * 0.999:
            return float(s * e)
    return float(10 * e)
