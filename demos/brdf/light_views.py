"""The radiance view (a sphere under the sun or a uniform sky) and the area-light view (a floor and
a ball under a square or spherical light, two estimators side by side with their standard errors).

Each picture is an :class:`~demos.brdf.passes.EstimatePass` (float: mean, variance, coverage) shown
by :class:`~demos.brdf.passes.Display`; the numbers in the titles come from the same textures.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.brdf import scene
from demos.brdf.overlay import DIM, Text, fit, text_px
from demos.brdf.passes import Display, EstimatePass, material_uniforms
from demos.brdf.reference import BACKGROUND, Material
from viewer.camera import OrbitCamera
from viewer.demo import Frame
from viewer.draw import ThickLines
from viewer.labels import Labels

ESTIMATOR_CODE = {name: i for i, name in enumerate(scene.ESTIMATORS)}
ESTIMATOR_TITLE = {"points": "{k}×{k} point lights (the lecture's sum)", "area": "random points by area, N = {spp}",
                   "solid_angle": "random directions by solid angle, N = {spp}"}


def _camera_uniforms(cam: OrbitCamera, size: tuple[int, int]) -> dict[str, Any]:
    return {"u_inv_vp": np.linalg.inv(scene.view_projection(cam, size))}


def radiance_uniforms(v, m: Material, cam: OrbitCamera, size: tuple[int, int]) -> dict[str, Any]:
    """The uniforms of ``radiance.frag`` for the values ``v``."""
    return {**material_uniforms(m), **_camera_uniforms(cam, size), "u_radius": scene.SPHERE_RADIUS,
            "u_centre": scene.SPHERE_CENTRE,
            "u_light": 0 if v.light == "sun" else 1, "u_sun_dir": tuple(scene.sun_direction(v.theta_i, v.phi_i)),
            "u_sun_e": float(v.sun_e), "u_sky": float(v.sky), "u_spp": int(v.spp), "u_seed": int(v.seed)}


def area_uniforms(v, m: Material, cam: OrbitCamera, size: tuple[int, int], estimator: str) -> dict[str, Any]:
    """The uniforms of ``area.frag`` for the values ``v`` and one estimator."""
    c = (scene.LIGHT_CENTRE[0], float(v.light_height), scene.LIGHT_CENTRE[2])
    return {**material_uniforms(m), **_camera_uniforms(cam, size), "u_floor": scene.FLOOR_HALF,
            "u_occluder": bool(v.occluder), "u_ball": scene.BALL, "u_shape": scene.SHAPES.index(v.shape),
            "u_light_c": c, "u_light_s": float(v.light_size), "u_le": float(v.le),
            "u_estimator": ESTIMATOR_CODE[estimator], "u_k": int(v.k), "u_spp": int(v.spp), "u_seed": int(v.seed)}


def _grid(rect: tuple[int, int, int, int], cols: int, rows: int, gap: int) -> list[tuple[int, int, int, int]]:
    """Cells row by row from the top (GL's bottom-left origin)."""
    x, y, w, h = rect
    out = []
    for r in range(rows):
        for c in range(cols):
            x0, x1 = x + w * c // cols, x + w * (c + 1) // cols
            y1, y0 = y + h - h * r // rows, y + h - h * (r + 1) // rows
            out.append((x0 + gap, y0 + gap, max(1, x1 - x0 - 2 * gap), max(1, y1 - y0 - 2 * gap)))
    return out


def _top_left(frame: Frame, rect) -> tuple[float, float]:
    return rect[0] - frame.rect[0], frame.rect[1] + frame.rect[3] - (rect[1] + rect[3])


def _scaled(rect, scale: float) -> tuple[int, int]:
    """The estimate's pixel size for a view ``rect`` traced at ``scale`` of its resolution."""
    return max(1, round(rect[2] * scale)), max(1, round(rect[3] * scale))


def heat(t: np.ndarray) -> np.ndarray:
    """``display.frag``'s heat ramp (black → red → yellow → white) at ``t`` in [0, 1]: ``(n, 3)``."""
    t = np.clip(np.asarray(t, dtype=np.float64), 0, 1)
    return np.stack([np.clip(3 * t, 0, 1), np.clip(3 * t - 1, 0, 1), np.clip(3 * t - 2, 0, 1)], -1)


def standard_error(est: np.ndarray, spp: int) -> np.ndarray:
    """√(var/N) of the lit pixels (not the light itself) of an estimate ``(h, w, 4)``: ``(m,)``."""
    cov = est[..., 2] > 0.9
    return np.sqrt(np.maximum(est[..., 1][cov], 0.0) / max(spp, 1))


class LightViews:
    def __init__(self, gl, lines: ThickLines, labels: Labels) -> None:
        self.radiance = EstimatePass(gl, "brdf/radiance.frag")
        self.area = EstimatePass(gl, "brdf/area.frag")
        self.display = Display(gl)
        self.lines = lines
        self.labels = labels
        self.stats: dict[str, Any] = {}

    def _colour_bar(self, rect, vmax: float, px: int) -> None:
        """The heat map's colour bar along the bottom of ``rect`` (over the background below the
        scene), 0 to ``vmax``; ``px``: the view's text size. A thumbnail's cell has no room for one."""
        if rect[3] < 120:
            return
        self.labels.colorbar(rect, heat(np.linspace(0, 1, 64)), 0.0, vmax, "standard error √(Var/N)",
                             where="bottom", px=max(int(px * 0.8), 7))

    def draw_radiance(self, frame: Frame, v, m: Material) -> list[Text]:
        px = text_px(frame.rect[3], frame.scale)
        sky = v.light == "sky"
        cells = _grid(frame.rect, 2 if sky else 1, 1, 2)
        main = cells[0]
        size = _scaled(main, v.render_scale)
        tex = self.radiance.run("view", size, radiance_uniforms(v, m, frame.camera, size), reuse=True)
        self.display.draw(main, tex, 0, exposure=v.exposure, background=BACKGROUND)
        est = self.radiance.read("view")
        if not sky:  # an arrow towards the sun from the sphere's top
            cam = frame.camera
            mvp = cam.projection(main[2] / max(main[3], 1)) @ cam.view()
            c = np.asarray(scene.SPHERE_CENTRE)
            a = c + scene.SPHERE_RADIUS * 1.05 * scene.sun_direction(v.theta_i, v.phi_i)
            frame.ctx.viewport = main
            self.lines.draw(mvp, np.array([a, a + 0.7 * scene.sun_direction(v.theta_i, v.phi_i)]),
                            (1.0, 0.86, 0.3, 1.0), 3.0, main[2:])
        cov = est[..., 2] > 0.5
        mean = float(est[..., 0][cov].mean()) if cov.any() else 0.0
        self.stats = {"mean L_o over the sphere": mean}
        x0, y0 = _top_left(frame, main)
        if sky:
            title = (f"Uniform sky L = {v.sky:g}, N = {v.spp} samples per pixel",
                     "L_o = ∫ f_r L cos θi dωi ≈ (1/N) Σ f_r L cos θi / p")
        else:
            title = (f"Sun from θ = {v.theta_i:.0f}°, φ = {v.phi_i:.0f}°, E = {v.sun_e:g}",
                     "L_o = f_r(ωo, ωi) E cos θi")
        out = fit([Text(title[0], x0 + 8, y0 + 6, px, box=True),
               Text(title[1], x0 + 8, y0 + 6 + 1.4 * px, px, box=True),
               Text(f"material: {m['type']}   exposure ×{v.exposure:g}   mean L_o = {mean:.4g}",
                    x0 + 8, y0 + 6 + 2.8 * px, int(px * 0.85), DIM, box=True)], main[2] - 16)
        if sky:
            se = standard_error(est, v.spp)
            vmax = float(np.percentile(se, 99)) if se.size else 1.0
            vmax = vmax if vmax > 0 else 1.0
            self.display.draw(cells[1], tex, 1, vmax=vmax, spp=v.spp, background=BACKGROUND)
            self.stats["mean standard error"] = float(se.mean()) if se.size else 0.0
            x1, y1 = _top_left(frame, cells[1])
            note = ("Lambert: f_r cos θi / p = k_d for every sample: zero variance" if m["type"] == "lambert"
                    else "it falls as 1/√N: 4× the samples, half the noise")
            out += fit([Text(f"Standard error √(Var/N), mean {self.stats['mean standard error']:.3g}",
                         x1 + 8, y1 + 6, px, box=True),
                    Text(note, x1 + 8, y1 + 6 + 1.4 * px, int(px * 0.85), DIM, box=True)], cells[1][2] - 16)
            self._colour_bar(cells[1], vmax, px)
        return out

    def draw_area(self, frame: Frame, v, m: Material) -> list[Text]:
        px = text_px(frame.rect[3], frame.scale)
        cells = _grid(frame.rect, 2, 2, 2)
        ests, texs = {}, {}
        for side, est_name, cell in (("left", v.left, cells[0]), ("right", v.right, cells[1])):
            size = _scaled(cell, v.render_scale)
            texs[side] = self.area.run(side, size, area_uniforms(v, m, frame.camera, size, est_name), reuse=True)
            self.display.draw(cell, texs[side], 0, exposure=v.exposure, background=BACKGROUND)
            ests[side] = self.area.read(side)
        se = {s: standard_error(ests[s], v.spp if getattr(v, s) != "points" else 1) for s in ests}
        both = np.concatenate([se["left"], se["right"]])
        vmax = float(np.percentile(both[both > 0], 99)) if (both > 0).any() else 1.0
        out: list[Text] = []
        self.stats = {}
        for side, est_name, top, low in (("left", v.left, cells[0], cells[2]), ("right", v.right, cells[1], cells[3])):
            self.display.draw(low, texs[side], 1, vmax=vmax,
                              spp=v.spp if est_name != "points" else 1, background=BACKGROUND)
            x0, y0 = _top_left(frame, top)
            title = ESTIMATOR_TITLE[est_name].format(k=v.k, spp=v.spp)
            lit = ests[side][..., 0][ests[side][..., 2] > 0.9]  # lit surfaces, not the light itself
            out += fit([Text(title, x0 + 8, y0 + 6, px, box=True),
                        Text(f"{v.shape} light, L_e = {v.le:g}   mean L_o = {lit.mean() if lit.size else 0:.4g}",
                             x0 + 8, y0 + 6 + 1.4 * px, int(px * 0.85), DIM, box=True)], top[2] - 16)
            x1, y1 = _top_left(frame, low)
            mean_se = float(se[side].mean()) if se[side].size else 0.0
            self.stats[f"mean standard error ({side}: {est_name})"] = mean_se
            var1 = float(np.mean(ests[side][..., 1][ests[side][..., 2] > 0.9])) if lit.size else 0.0
            what = (("Deterministic: no variance.", "Its error is bias: bands in the penumbra") if est_name == "points"
                    else (f"Standard error √(Var/N), mean {mean_se:.3g}", f"variance of one sample, mean {var1:.3g}"))
            out += fit([Text(what[0], x1 + 8, y1 + 6, px, box=True),
                        Text(what[1], x1 + 8, y1 + 6 + 1.4 * px, int(px * 0.85), DIM, box=True)], low[2] - 16)
            self._colour_bar(low, vmax, px)
        return out
