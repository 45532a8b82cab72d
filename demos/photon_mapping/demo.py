"""The photon-mapping demo: photons traced on the GPU, k-d trees on the CPU, the radiance estimate.

Views: ``photons`` (the GPU's photons as points over the scene, coloured by their RGB power, and a
few photon paths), ``estimate`` (the photon-map picture), ``radius`` (the search radius r of the n-th
photon per pixel), ``reference`` (the same scene path-traced on the GPU), or all four (``grid``).

The estimate is the CPU reference itself (``estimate.py``: the lecture's k-d tree search over the
GPU's photons), computed at ``render_scale`` of the view and uploaded as a texture: the k-d tree is
the algorithm the lecture teaches and the one the checks test, so the picture shows exactly the
checked numbers; a GPU gather over a uniform grid would be a second, unchecked implementation.
"""

from __future__ import annotations

import itertools
from typing import Any

import moderngl
import numpy as np

from demos.photon_mapping import estimate as est
from demos.photon_mapping import reference as ref
from demos.photon_mapping import scene
from demos.photon_mapping.checks import CHECKS
from demos.photon_mapping.estimate import radius_range
from demos.photon_mapping.notes import NOTES
from demos.photon_mapping.stories import STORIES
from demos.photon_mapping.views import RAMP, Passes
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.demo import Demo, Frame
from viewer.draw import ThickLines
from viewer.gl import clip
from viewer.labels import Labels
from viewer.params import Bool, Choice, Float, Int, Schema, Values

VIEWS = ("grid", "photons", "estimate", "radius", "reference")
SHOW = ("maps", "all", "global", "caustic", "direct", "emitted")
SHOW_KINDS = {"maps": (ref.GLOBAL, ref.CAUSTIC), "all": (ref.DIRECT, ref.CAUSTIC, ref.GLOBAL),
              "global": (ref.GLOBAL,), "caustic": (ref.CAUSTIC,), "direct": (ref.DIRECT,), "emitted": (ref.EMITTED,)}
_PHOTONS = {"view": ("grid", "photons")}
_ESTIMATE = {"view": ("grid", "estimate", "radius")}
_SCALED = {"view": ("grid", "estimate", "radius", "reference")}


def fitted_title(labels: Labels, rect: tuple[int, int, int, int], titles: tuple[str, ...], subtitle: str) -> int:
    """The first of ``titles`` (longest first) that fits ``rect``'s width, with ``subtitle`` if it fits
    too (thumbnails get the short words, never text spilling into the next view); returns its height."""
    if not labels.enabled:
        return 0
    fits = lambda text, k: labels.size(text, labels.px(rect, k))[0] <= rect[2] - 4  # noqa: E731
    title = next((t for t in titles if fits(t, 1.15)), titles[-1])
    return labels.title(rect, title, subtitle if fits(subtitle, 0.85) else "")


def panels(view: str, rect: tuple[int, int, int, int]) -> dict[str, tuple[int, int, int, int]]:
    """The GL rects of the panels ``view`` shows in ``rect``: the grid's four, or one."""
    x, y, w, h = rect
    if view != "grid":
        return {view: rect}
    hw, hh = w // 2, h // 2
    return {"photons": (x, y + h - hh, hw, hh), "estimate": (x + hw, y + h - hh, w - hw, hh),
            "radius": (x, y, hw, h - hh), "reference": (x + hw, y, w - hw, h - hh)}


TITLES = {"full": "direct light by shadow rays + caustic map + global map", "all": "every stored photon",
          "global": "global map only", "caustic": "caustic map only"}


class PhotonMappingDemo(Demo):
    id = "photon_mapping"
    title = "Photon mapping: photons, k-d trees and the radiance estimate"
    section = "6. Illumination"  # and 5. Ray-based graphics for its k-d tree (see topics)
    topics = ("photon distribution", "photon map", "k-d tree", "coordinate cycling", "k nearest neighbours",
              "radiance estimate", "caustics", "Russian roulette", "bias and noise")
    notes = NOTES
    checks = CHECKS
    stories = STORIES
    uses_camera = True
    camera_defaults = scene.CAMERA_DEFAULTS

    schema = Schema((
        Choice("view", "grid", "photons, the estimate, the search radius, the path-traced reference, or all four",
               choices=VIEWS, group="view"),
        Int("photons_log2", 14, "log₂ N: N = 2^k photons leave the light", lo=8, hi=16, group="photons"),
        Int("seed", 1, "Seed of the photons' random numbers (and of the reference's)", lo=0, hi=100000,
            group="photons"),
        Float("power", 25.0, "Φ: the light's power (its radiance L_e = Φ / (π A))", lo=1.0, hi=100.0, unit="W",
          group="photons"),
        Choice("sphere", "glass", "The specular sphere: glass (refracts, Fresnel) or a mirror",
               choices=("glass", "mirror"), group="photons"),
        Bool("objects", True, "The two spheres (off: the empty box, a flat diffuse floor)", group="photons"),
        Int("n", 50, "n: photons in the global-map (or all-photon) estimate", lo=1, hi=400, group="estimate",
            when={"view": ("grid", "estimate", "radius"), "mode": ("full", "all", "global")}),
        Int("n_caustic", 20, "n for the caustic map (its photons are few and concentrated)", lo=1, hi=400,
            group="estimate", when={"view": ("grid", "estimate", "radius"), "mode": ("full", "caustic")}),
        Choice("mode", "full", "full: direct by shadow rays + caustic + global map; all: every photon "
               "(direct light too); or one map", choices=est.MODES, group="estimate", when=_ESTIMATE),
        Choice("show", "maps", "Photons view: which photons (maps = global + caustic)", choices=SHOW,
               group="photons view", when=_PHOTONS),
        Int("paths", 0, "Draw the paths of the first k photons", lo=0, hi=200, group="photons view", when=_PHOTONS),
        Int("spp", 64, "Reference: paths per pixel", lo=1, hi=1024, group="reference",
            when={"view": ("grid", "reference")}),
        Float("render_scale", 0.25, "The estimate, radius and reference are computed at this fraction of the "
          "view's resolution", lo=0.1, hi=1.0, step=0.05, group="view", when=_SCALED),
        Float("exposure", 1.0, "Radiance × exposure is shown (sRGB, clipped at 1)", lo=0.1, hi=10.0, log=True,
          group="view", when={"view": ("grid", "estimate", "reference")}),
    ))

    def setup(self) -> None:
        self.passes = Passes(self.gl)
        self.labels = Labels(self.gl)
        self.lines = ThickLines(self.gl)
        self._photons: tuple | None = None  # (key, records)
        self._maps: tuple | None = None
        self._estimate: tuple | None = None
        self._reference: tuple | None = None
        self._points: tuple | None = None

    # --- what the views show (cached by the values they depend on) ---------------------------------
    def photon_key(self, v: Values | None = None) -> tuple:
        v = v or self.values
        return (v.photons_log2, v.seed, v.power, v.sphere, v.objects)

    def records(self, v: Values | None = None) -> np.ndarray:
        """The GPU's photon records of the current values (traced once per photon key)."""
        v = v or self.values
        key = self.photon_key(v)
        if self._photons is None or self._photons[0] != key:
            recs = self.passes.trace_photons(2 ** v.photons_log2, v.seed, v.power, v.sphere == "glass", v.objects)
            self._photons = (key, recs)
        return self._photons[1]

    def maps(self) -> est.Maps:
        key = self.photon_key()
        if self._maps is None or self._maps[0] != key:
            self._maps = (key, est.build_maps(self.records()))
        return self._maps[1]

    def estimate(self, size: tuple[int, int], camera: OrbitCamera) -> est.EstimateImage:
        v = self.values
        view, proj = camera.view(), camera.projection(size[0] / max(size[1], 1))
        key = (self.photon_key(), size, view.tobytes(), proj.tobytes(), v.n, v.n_caustic, v.mode)
        if self._estimate is None or self._estimate[0] != key:
            image = est.estimate_image(self.maps(), view, proj, size, v.power, v.n, v.n_caustic, v.mode,
                                       v.sphere == "glass", v.objects)
            self._estimate = (key, image)
        return self._estimate[1]

    def reference(self, size: tuple[int, int], camera: OrbitCamera) -> np.ndarray:
        v = self.values
        view, proj = camera.view(), camera.projection(size[0] / max(size[1], 1))
        key = (size, view.tobytes(), proj.tobytes(), v.spp, v.seed, v.power, v.sphere, v.objects,
               self.passes.trace.generation)
        if self._reference is None or self._reference[0] != key:
            img = self.passes.path_trace(size, view, proj, scene.light_radiance(v.power), v.spp, v.seed,
                                         v.sphere == "glass", v.objects)
            self._reference = (key, img)
        else:
            self.passes.upload("reference", self._reference[1])
        return self._reference[1]

    def linear_image(self, size: tuple[int, int], camera: OrbitCamera) -> np.ndarray:
        """The reference (view ``reference``) or the photon-map estimate at ``size``, linear float32."""
        if self.values.view == "reference":
            return self.reference(size, camera)
        return self.estimate(size, camera).radiance

    # --- drawing ----------------------------------------------------------------------------------
    def render(self, frame: Frame) -> None:
        v = self.values
        labels = self.labels.begin(frame)
        frame.clear(frame.rect, scene.BACKGROUND)
        self._areas = (tuple(frame.rect), {})
        for name, rect in panels(v.view, frame.rect).items():
            frame.use()
            self._panel(frame, labels, name, rect)
        frame.use()

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The radiance estimate (or the search radius) of the texel under ``pixel``, point by point."""
        from demos.photon_mapping.explain import explain_pixel

        held = getattr(self, "_areas", None)
        areas = held[1] if held is not None and held[0] == (0, 0, *size) else panels(self.values.view, (0, 0, *size))
        return explain_pixel(self, pixel, size, camera, areas)

    def _scaled(self, rect: tuple[int, int, int, int]) -> tuple[int, int]:
        s = self.values.render_scale
        return max(8, round(rect[2] * s)), max(6, round(rect[3] * s))

    def _panel(self, frame: Frame, labels: Labels, name: str, rect: tuple[int, int, int, int]) -> None:
        v = self.values
        x, y, w, h = rect
        n_total = 2 ** v.photons_log2
        if name == "photons":
            recs = self.records()
            kinds = SHOW_KINDS[v.show]
            stored = int(np.isin(np.rint(recs[:, :, 3]), (ref.GLOBAL, ref.CAUSTIC)).sum())
            top = fitted_title(labels, rect, (f"Photons: N = {n_total} emitted, {stored} stored in the maps",
                                              f"Photons: N = {n_total}", "Photons"),
                               f"showing: {v.show}; colour = RGB power Φ_p ÷ (Φ/N)")
            area = (x, y, w, max(h - top, 1))
            self._areas[1][name] = area
            self._draw_points(frame, recs, kinds, area)
            return
        if name in ("estimate", "radius"):
            top = fitted_title(labels, rect, ("Estimate: L ≈ Σ (ρ/π) Φ_p / (π r²)", "Estimate") if name == "estimate"
                               else ("Search radius r: distance to the n-th photon", "Radius r"), self._subtitle(name))
            area = (x, y, w, max(h - top, 1))
            self._areas[1][name] = area
            image = self.estimate(self._scaled(area), frame.camera)
            frame.use()
            if name == "estimate":
                self.passes.upload("estimate", image.radiance)
                self.passes.show("estimate", area, v.exposure)
            else:  # the colour bar goes over the dark margin right of the box
                hi = radius_range(image.radius)
                self.passes.upload("radius", image.radius)
                self.passes.show("radius", area, ramp=(0.0, hi), none=scene.BACKGROUND)
                if area[3] >= 80:  # a thumbnail has no room for a readable bar
                    labels.colorbar(area, RAMP, 0.0, hi, "r (m)")
            return
        top = fitted_title(labels, rect, (f"Path-traced reference: {v.spp} paths per pixel", "Reference"),
                           "next-event estimation; caustics only by chance (noisy)")
        area = (x, y, w, max(h - top, 1))
        self._areas[1][name] = area
        self.reference(self._scaled(area), frame.camera)
        frame.use()
        self.passes.show("reference", area, v.exposure)

    def _subtitle(self, name: str) -> str:
        v = self.values
        if name == "radius":
            shown = {"full": "global", "all": "all-photon", "global": "global", "caustic": "caustic"}[v.mode]
            return f"of the {shown} map, n = {v.n_caustic if v.mode == 'caustic' else v.n}"
        n = {"caustic": f"n_caustic = {v.n_caustic}", "full": f"n = {v.n}, n_caustic = {v.n_caustic}"}
        return f"{TITLES[v.mode]}; " + n.get(v.mode, f"n = {v.n}")

    def _draw_points(self, frame: Frame, recs: np.ndarray, kinds: tuple[int, ...], area: tuple) -> None:
        v = self.values
        key = (self.photon_key(), kinds)
        if self._points is None or self._points[0] != key:
            flat = recs.reshape(-1, 8)
            sel = np.isin(np.rint(flat[:, 3]).astype(np.int64), kinds)
            self.passes.upload_points(flat[sel, :3], flat[sel, 4:7])
            self._points = (key, int(sel.sum()))
        cam = frame.camera
        view, proj = cam.view(), cam.projection(area[2] / max(area[3], 1))
        unit = v.power / 2 ** v.photons_log2
        size_px = max(1.5, area[3] / 220.0) * max(frame.scale, 0.5)
        previous = clip(self.ctx, area)  # points and lines near the edge must not spill into the next view
        self.passes.draw_photons(area, view, proj, unit, size_px, v.objects, v.sphere == "glass")
        if v.paths:
            self._draw_paths(recs[: v.paths], proj @ view, area, frame.scale)
        self.ctx.scissor = previous

    def _draw_paths(self, recs: np.ndarray, mvp: np.ndarray, area: tuple, scale: float) -> None:
        segs, cols = [], []
        for r in recs:
            alive = np.rint(r[:, 3]) >= 0
            pts = r[alive, :3]
            segs += list(itertools.pairwise(pts))
            cols += [(1.0, 0.85, 0.3, 0.9)] * (len(pts) - 1)
        if not segs:
            return
        ctx = self.ctx
        ctx.viewport = area
        ctx.enable(moderngl.DEPTH_TEST)
        self.lines.scale = max(area[3] / 400.0, 0.5) * scale
        seg = np.asarray(segs, dtype=np.float64)
        colors = np.repeat(np.asarray(cols, dtype=np.float32), 2, axis=0)
        self.lines.draw(mvp, seg.reshape(-1, 3), colors, 1.5, (area[2], area[3]), mode=moderngl.LINES)
        ctx.disable(moderngl.DEPTH_TEST)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        recs = self.records() if self._photons is not None else None
        if recs is None:
            return {}
        kinds = np.rint(recs[:, :, 3]).astype(np.int64)
        return {"emitted": len(recs), **{name: int((kinds == k).sum()) for k, name in ref.KIND_NAMES.items()},
                "Σ Φ_p emitted (W)": float(ref.emitted_power(recs).mean())}

    # --- GPU sides of the checks -------------------------------------------------------------------
    def gpu_photons(self, run: CheckRun) -> np.ndarray:
        """The photon records the photons view draws, from ``photons.vert`` by transform feedback."""
        return self.records(run.values)


DEMO = PhotonMappingDemo
