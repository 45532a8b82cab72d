"""The path_tracing demo: a progressive GLSL path tracer of the Cornell box and pbrt's furnace.

Every picture is ``shaders/path_tracing/trace.frag`` accumulated into float targets
(:mod:`demos.path_tracing.passes`, :mod:`viewer.progressive`), shown with an exposure and sRGB; the
views and the window's progress are in :mod:`demos.path_tracing.views`. The estimate restarts whenever anything it
depends on changes (scene, materials, estimator, bounces, roulette, seed, camera, size, shader);
raising ``spp`` continues it. ``cglab shot`` traces all ``spp`` samples in its one ``render`` call.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.path_tracing.checks import CHECKS
from demos.path_tracing.notes import NOTES
from demos.path_tracing.passes import Accumulator, Tracer, camera_uniforms, trace_uniforms
from demos.path_tracing.reference import ALL_LENGTHS, ESTIMATORS
from demos.path_tracing.scene import CAMERA_DEFAULTS, SCENES, build_scene
from demos.path_tracing.stories import STORIES
from demos.path_tracing.views import FRAME_BUDGET, SLOTS, VIEWS, Slot, layout, rate
from viewer.camera import OrbitCamera
from viewer.demo import Demo, Frame
from viewer.labels import DIM, Labels
from viewer.params import Bool, Choice, Float, Int, Schema, Values
from viewer.progressive import Display

_CORNELL = {"scene": "cornell"}
_SHINY = [{"scene": "cornell", "floor": ("glossy", "mirror")}, {"scene": "cornell", "tall_block": ("glossy", "mirror")}]
_GLOSSY = [{"scene": "cornell", "floor": "glossy"}, {"scene": "cornell", "tall_block": "glossy"}]
TRACED = ("scene", "floor", "tall_block", "ks", "gloss", "light_size", "estimator", "max_bounces", "rr", "rr_start",
          "seed", "render_scale")


class PathTracingDemo(Demo):
    id = "path_tracing"
    title = "Path tracing: the light transport equation, NEE, MIS and Russian roulette"
    section = "6. Illumination"
    topics = ("rendering equation", "light transport equation", "path tracing", "global illumination",
              "direct and indirect light", "next-event estimation", "multiple importance sampling",
              "Russian roulette", "Monte Carlo noise", "furnace test", "Cornell box")
    notes = NOTES
    checks = CHECKS
    uses_camera = True
    camera_defaults = CAMERA_DEFAULTS
    default_size = (960, 540)

    schema = Schema((
        Choice("view", "image", "image: the estimate; partition: emitted + direct + indirect = the whole; "
               "estimators: BSDF sampling, NEE and MIS side by side", choices=VIEWS, group="view"),
        Choice("scene", "cornell", "The published Cornell box, or pbrt's furnace (inside a sphere of albedo 0.5 "
               "emitting 0.5: radiance exactly 1)", choices=SCENES, group="scene"),
        Choice("floor", "lambert", "The floor's material", choices=("lambert", "glossy", "mirror"), group="scene",
               when=_CORNELL),
        Choice("tall_block", "lambert", "The tall block's material", choices=("lambert", "mirror", "glossy"),
               group="scene", when=_CORNELL),
        Float("ks", 0.8, "k_s: the reflectance of the mirror / the glossy lobe's share", lo=0.0, hi=1.0, step=0.01,
              group="scene", when=_SHINY),
        Float("gloss", 60.0, "n: the glossy Phong lobe's exponent (larger = sharper)", lo=1.0, hi=5000.0, log=True,
              group="scene", when=_GLOSSY),
        Float("light_size", 1.0, "The light's size (1 = the published 130 × 105 mm); its power is kept",
              lo=0.25, hi=3.0, step=0.05, group="scene", when=_CORNELL),
        Choice("estimator", "mis", "plain: BSDF sampling only; nee: a shadow ray to the light at every vertex; "
               "mis: both, power heuristic", choices=ESTIMATORS, group="estimator",
               when={"view": ("image", "partition")}),
        Int("max_bounces", 8, "Paths end after this many bounces (0: only what the camera sees emitted)",
            lo=0, hi=64, group="estimator"),
        Bool("rr", True, "Russian roulette: continue with q = min(max β, 0.95), divide β by q", group="estimator"),
        Int("rr_start", 3, "Russian roulette from this bounce on", lo=1, hi=16, group="estimator",
            when={"rr": True}),
        Int("spp", 16, "N: paths per pixel (the window adds one per pixel per pass; a shot traces all N)",
            lo=1, hi=1024, group="estimator"),
        Int("seed", 1, "Seed of the random streams (sample k of a pixel is the same in every pass)", lo=0,
            hi=100000, group="estimator"),
        Float("exposure", 1.0, "Radiance × exposure is shown (sRGB, clipped at 1)", lo=0.05, hi=20.0, log=True,
              group="view"),
        Float("render_scale", 0.5, "Trace at this fraction of the view's resolution (1: every pixel; 0.5: a "
              "quarter of the paths, shown smoothly upscaled — llvmpipe traces ~0.3 M paths/s)",
              lo=0.25, hi=1.0, step=0.05, group="view"),
    ))
    stories = STORIES

    # --- GL --------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.tracer = Tracer(gl)
        self.display = Display(gl, "path_tracing/display.frag")
        self.labels = Labels(gl)
        self.slots: dict[str, Accumulator] = {}
        self.scene: dict[str, np.ndarray] | None = None

    def _scene(self, values: Values) -> dict[str, np.ndarray]:
        key = tuple(values[k] for k in ("scene", "floor", "tall_block", "ks", "gloss", "light_size"))
        if self.scene is None or self.tracer.scene_key != key:
            self.scene = build_scene(values)
            self.tracer.load(self.scene, key)
        return self.scene

    def estimate(self, values: Values, camera: OrbitCamera, size: tuple[int, int], slot: Slot,
                 progressive: bool = False, budget: float = FRAME_BUDGET) -> Accumulator:
        """The accumulated estimate of ``slot`` for ``values`` seen by ``camera`` at ``size`` (tracing
        size, pixels): restarted when anything it depends on changed, then advanced — to ``spp`` now, or
        (``progressive``) by one band of rows within ``budget`` seconds."""
        self._scene(values)
        key = (tuple(values[k] for k in TRACED), tuple(sorted(camera.to_json().items(), key=lambda kv: kv[0])),
               slot, self.tracer.program.generation)
        key = repr(key)
        acc = self.slots.get(slot.name)
        if acc is None:
            acc = self.slots[slot.name] = Accumulator(self.gl)
        if acc.key != key or acc.size != tuple(size) or acc.count > values.spp:
            acc.reset(size, key)
        uniforms = {**camera_uniforms(camera, acc.size), **trace_uniforms(values, slot.window, slot.estimator)}
        if progressive:
            self.tracer.advance(acc, values.spp, uniforms, budget)
        else:
            self.tracer.complete(acc, values.spp, uniforms)
        return acc

    def gpu_estimate(self, values: Values, size: tuple[int, int], slot: str = "image",
                     camera: OrbitCamera | None = None) -> dict[str, Any]:
        """For the checks: ``{"image", "var", "n"}`` of the slot named ``slot`` (any view's), traced
        to ``values.spp`` by the displayed path."""
        found = next(s for view in SLOTS.values() for s in view if s.name == slot)
        return self.estimate(values, camera or self.new_camera(), size, found).read()

    def displayed_estimate(self, run: Any) -> dict[str, Any]:
        """The image view's estimate after a normal frame at the check's size (what the window shows)."""
        run.render()
        return self.slots["image"].read()

    def linear_image(self, size: tuple[int, int], camera: OrbitCamera) -> np.ndarray:
        """The image view's estimate at ``size`` and ``spp``: ``(h, w, 3)`` float32, top row first."""
        return self.gpu_estimate(self.values, size, camera=camera)["image"].astype(np.float32)

    def pending(self) -> bool:
        """More passes to trace before ``spp``: the window keeps drawing (and sleeps once converged)."""
        return any(acc.count < self.values.spp or acc.row > 0 for acc in self.slots.values()) or not self.slots

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The estimator for ``pixel`` with the shader's seeds: its texels, path 0's vertices, the mean."""
        from demos.path_tracing.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera)

    # --- drawing ---------------------------------------------------------------------------------
    def render(self, frame: Frame) -> None:
        v = self.values
        progressive = getattr(frame.target, "glo", None) == 0  # the window's screen, not a headless target
        labels = self.labels.begin(frame)
        frame.clear(frame.rect, (0.0, 0.0, 0.0))
        slots = SLOTS[v.view]
        for name in [n for n in self.slots if n not in {s.name for s in slots}]:
            self.slots.pop(name).release()  # another view's estimates
        budget = FRAME_BUDGET / len(slots)
        shown = []
        for slot, rect in zip(slots, layout(v.view, frame.rect), strict=True):
            size = (max(1, round(rect[2] * v.render_scale)), max(1, round(rect[3] * v.render_scale)))
            shown.append((slot, rect, self.estimate(v, frame.camera, size, slot, progressive, budget)))
        speed = rate([acc for _, _, acc in shown])
        for slot, rect, acc in shown:
            self.display.show(acc, rect, u_exposure=float(v.exposure))
            self._title(labels, rect, slot, acc)
        self._footer(labels, frame.rect, [acc for _, _, acc in shown], speed if progressive else None)
        self.ctx.viewport = frame.rect

    def _title(self, labels: Labels, rect: tuple[int, int, int, int], slot: Slot, acc: Accumulator) -> None:
        """The sub-view's title, and the furnace's measured mean."""
        v = self.values
        title = slot.title or ("The furnace: albedo 0.5, L_e = 0.5 → L = 1" if v.scene == "furnace"
                               else "The Cornell box, path traced")
        px = _fit(labels, rect, title, 1.05)
        if px:
            labels.text(rect, title, rect[2] / 2, 4, px, anchor="tc")
        if v.scene == "furnace" and acc.count and slot.window == ALL_LENGTHS:
            text = f"mean L = {float(acc.read()['image'].mean()):.4f} (exact 1)"
            px2 = _fit(labels, rect, text, 0.9)
            if px2:
                labels.text(rect, text, rect[2] / 2, 6 + labels.size(title, px or px2)[1], px2, anchor="tc")

    def _footer(self, labels: Labels, rect: tuple[int, int, int, int], accs: list[Accumulator],
                speed: float | None) -> None:
        """N, the estimator and what was traced, once per view; samples per second only in the window
        (a shot's pixels must not depend on timing)."""
        v = self.values
        px = labels.px(rect, 0.9)
        n = min(a.count for a in accs)
        line = f"N = {n} spp" + (" each" if len(accs) > 1 else "") + (f" of {v.spp}" if n < v.spp else "")
        if speed:
            line += f" · {speed / 1e6:.3g} M samples/s"
        est = {"plain": "BSDF sampling", "nee": "NEE", "mis": "MIS"}[v.estimator]
        detail = (f"{est}, " if v.view != "estimators" else "") + f"≤ {v.max_bounces} bounces" + \
            (f", RR from {v.rr_start}" if v.rr else ", no RR") + f" · traced {accs[0].size[0]}×{accs[0].size[1]}" + \
            (" each" if len(accs) > 1 else "")
        px = _fit(labels, rect, detail, 0.9) or px
        labels.text(rect, line, 6, rect[3] - 6, px, anchor="bl")
        _, h = labels.size(line, px)
        labels.text(rect, detail, 6, rect[3] - 6 - h, px, DIM, anchor="bl")

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        accs = list(self.slots.values())
        out: dict[str, Any] = {"samples per second": rate(accs),
                               "tracing time (s)": sum(a.seconds for a in accs)}
        for name, acc in self.slots.items():
            out[f"{name}: spp"] = acc.count
        return out


def _fit(labels: Labels, rect: tuple[int, int, int, int], text: str, k: float) -> int | None:
    """The text size (``k`` × the view's, shrunk down to 7 px) at which ``text`` fits ``rect``'s width."""
    px = labels.px(rect, k)
    while px >= 7:
        if labels.size(text, px)[0] <= rect[2] - 8:
            return px
        px = int(px * 0.85)
    return None


DEMO = PathTracingDemo
