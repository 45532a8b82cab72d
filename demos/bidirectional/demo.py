"""The bidirectional demo: a progressive GLSL bidirectional path tracer (the strategies ``(s, t)`` with ``t ≥ 2``, MIS)
beside the path tracer, in a Cornell box whose light faces the ceiling.

Every picture is ``shaders/bidirectional/bdpt.frag`` accumulated into float targets
(:mod:`demos.bidirectional.passes`, :mod:`viewer.progressive`), shown with an exposure and sRGB
(``path_tracing/display.frag``).
An estimate restarts whenever anything it depends on changes; raising ``spp`` continues it. ``cglab shot``
traces all ``spp`` samples in its one ``render`` call; the window adds a band of rows per frame.

``compare_at = time`` gives the path tracer the samples BDPT's time buys: ``N_path = round(N · r)`` with
``r = t_BDPT / t_path`` the time per sample of each. The window measures ``r`` on its GPU from the two
accumulators' own pass timings; ``cglab shot`` and the checks (no clock in a golden image) use the
constant :data:`TIME_RATIO`, measured (see there).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.bidirectional.checks import CHECKS
from demos.bidirectional.notes import NOTES
from demos.bidirectional.passes import Accumulator, Sampler, camera_uniforms, trace_uniforms
from demos.bidirectional.reference import ESTIMATORS, HEURISTICS
from demos.bidirectional.stories import STORIES
from demos.bidirectional.views import VIEWS, Slot, layout, slots
from viewer.camera import OrbitCamera
from viewer.demo import Demo, Frame
from viewer.labels import DIM, Labels
from viewer.light_transport import CAMERA_DEFAULTS, build_room
from viewer.params import Bool, Choice, Float, Int, Schema, Values
from viewer.progressive import FRAME_BUDGET, Display, rate

SCENES = ("indirect", "cornell", "caustic", "furnace")
COMPARE_AT = ("samples", "time")
# t_BDPT / t_path per sample (headless pictures use it, so that they stay deterministic): measured on llvmpipe
# (2 shared cores), default scene (indirect, k = 5, power), 80×45 at 64 spp each, seeds 1..5 after a warm-up:
# 1.32 … 2.40, median 1.97 (the caustic scene: 1.57 … 1.74, median 1.63)
TIME_RATIO = 2.0
MAX_TIME_SPP = 4096
TRACED = ("scene", "light_drop", "max_length", "heuristic", "estimator", "weighted", "seed", "render_scale")


def rmse_estimate(est: dict[str, Any]) -> float:
    """The relative RMSE of an unbiased estimate against the converged image, from its own samples:
    ``E[(x̄ − L)²] = σ²/N``, so ``relRMSE ≈ √(mean over pixels of (s²/N) / (x̄² + 0.01))`` (as the checks)."""
    return float(np.sqrt(np.mean(est["var"] / max(est["n"], 1) / (est["image"] ** 2 + 0.01))))


class BidirectionalDemo(Demo):
    id = "bidirectional"
    title = "Bidirectional path tracing: light and camera subpaths, the strategies (s, t ≥ 2), MIS"
    section = "6. Illumination"
    topics = ("bidirectional path tracing", "light subpath", "camera subpath", "connection strategies",
              "multiple importance sampling", "power heuristic", "balance heuristic", "indirect light",
              "path tracing", "furnace test", "Cornell box")
    notes = NOTES
    checks = CHECKS
    stories = STORIES
    uses_camera = True
    camera_defaults = CAMERA_DEFAULTS
    default_size = (960, 540)

    schema = Schema((
        Choice("view", "image", "image: the estimate; strategies: every (s, t) on its own (Veach's figure); "
               "compare: path tracing and BDPT at the same samples per pixel", choices=VIEWS, group="view"),
        Choice("compare_at", "samples", "compare view: samples: both N spp; time: BDPT N spp, the path tracer "
               "the samples BDPT's time buys (measured in the window, a fixed measured ratio in shots)",
               choices=COMPARE_AT, group="view", when={"view": "compare"}),
        Choice("scene", "indirect", "indirect: the Cornell box with its light turned to face the ceiling; cornell: "
               "the published box; caustic: the light faces a mirror tray that throws it onto the ceiling; "
               "furnace: albedo 0.5, emission 0.5 (L = 1)", choices=SCENES, group="scene"),
        Float("light_drop", 0.08, "How far under the ceiling the upturned (or tray) light hangs (m)", lo=0.01,
              hi=0.3, step=0.01, group="scene", when={"scene": ("indirect", "caustic")}),
        Choice("estimator", "bdpt", "bdpt: every strategy s = 0 … k−1; path: s ≤ 1 only (the path tracer with "
               "NEE and MIS)", choices=ESTIMATORS, group="estimator", when={"view": ("image", "strategies")}),
        Choice("heuristic", "power", "MIS weights: power w = p_s² / Σ p_i², balance w = p_s / Σ p_i, uniform "
               "w = 1 / #strategies", choices=HEURISTICS, group="estimator"),
        Bool("weighted", True, "strategies view: show w_{s,t} C_{s,t} (they sum to the image), or the "
             "unweighted C_{s,t} (each alone estimates all paths of its length)", group="estimator",
             when={"view": "strategies"}),
        Int("max_length", 5, "k: scene vertices of the longest path (k − 1 bounces)", lo=1, hi=8, group="estimator"),
        Int("spp", 16, "N: samples per pixel (the window adds one per pass; a shot traces all N)", lo=1, hi=256,
            group="estimator"),
        Int("seed", 1, "Seed of the random streams", lo=0, hi=100000, group="estimator"),
        Float("exposure", 1.0, "Radiance × exposure is shown (sRGB, clipped at 1)", lo=0.05, hi=20.0, log=True,
              group="view"),
        Float("cell_gain", 4.0, "strategies view: each cell is shown × this on top of the exposure (a cell holds "
              "only its share of the light)", lo=1.0, hi=64.0, log=True, group="view", when={"view": "strategies"}),
        Float("render_scale", 0.5, "Trace at this fraction of the view's resolution", lo=0.25, hi=1.0, step=0.05,
              group="view"),
    ))

    # --- GL --------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.sampler = Sampler(gl)
        self.display = Display(gl, "path_tracing/display.frag")
        self.labels = Labels(gl)
        self.slots: dict[str, Accumulator] = {}

    def estimate(self, values: Values, camera: OrbitCamera, size: tuple[int, int], slot: Slot,
                 progressive: bool = False, budget: float = FRAME_BUDGET, target: int | None = None,
                 hold: bool = False) -> Accumulator:
        """The accumulated estimate of ``slot`` at ``size`` (tracing pixels): restarted when anything it depends
        on changed, then advanced — to ``target`` (default ``spp``) now, or (``progressive``) by one band of rows
        within ``budget``. ``hold``: a count past a moving target is kept (unless ``spp`` was lowered)."""
        target = int(values.spp if target is None else target)
        scene_key = (values.scene, values.light_drop)
        if self.sampler.scene_key != scene_key:
            self.sampler.load(build_room({"scene": values.scene, "light_drop": values.light_drop}), scene_key)
        key = repr((tuple(values[k] for k in TRACED), sorted(camera.to_json().items()), slot,
                    self.sampler.program.generation))
        acc = self.slots.get(slot.name)
        if acc is None:
            acc = self.slots[slot.name] = Accumulator(self.gl)
        if acc.key != key or acc.size != tuple(size) or values.spp < acc.asked or (acc.count > target and not hold):
            acc.reset(size, key)
        acc.asked, acc.target = int(values.spp), target
        weighted = values.weighted or slot.only == (-1, -1)
        uniforms = {**camera_uniforms(camera, acc.size),
                    **trace_uniforms(values, slot.only, weighted, slot.estimator)}
        if progressive:
            self.sampler.advance(acc, target, uniforms, budget)
        else:
            self.sampler.complete(acc, target, uniforms)
        return acc

    def gpu_estimate(self, values: Values, size: tuple[int, int], slot: Slot | None = None,
                     camera: OrbitCamera | None = None) -> dict[str, Any]:
        """For the checks: ``{"image", "var", "n"}`` of ``slot`` (the image view's by default) at ``values.spp``."""
        return self.estimate(values, camera or self.new_camera(), size, slot or Slot("image", "")).read()

    def displayed_estimate(self, run: Any, name: str = "image") -> dict[str, Any]:
        """A slot's estimate after a normal frame at the check's size (what the window shows)."""
        run.render()
        return self.slots[name].read()

    def linear_image(self, size: tuple[int, int], camera: OrbitCamera) -> np.ndarray:
        return self.gpu_estimate(self.values, size, camera=camera)["image"].astype(np.float32)

    def pending(self) -> bool:
        return any(a.count < a.target or a.row > 0 for a in self.slots.values()) or not self.slots

    def time_ratio(self, measured: bool) -> tuple[float, bool]:
        """``r = t_BDPT / t_path`` per sample: from the compare view's accumulators when ``measured`` and both
        have timed passes, else :data:`TIME_RATIO`; and whether it was measured."""
        b, p = self.slots.get("bdpt"), self.slots.get("path")
        if measured and b is not None and p is not None and b.traced and p.traced and b.seconds and p.seconds:
            return (b.seconds / b.traced) / (p.seconds / p.traced), True
        return TIME_RATIO, False

    def targets(self, shown: tuple[Slot, ...], measured: bool) -> list[tuple[int, bool]]:
        """Each slot's samples per pixel and whether it holds a count past it (the equal-time path tracer's
        target moves with the measured ratio): ``N`` each, or ``round(N r)`` for the path tracer at equal time."""
        v = self.values
        if v.view != "compare" or v.compare_at != "time":
            return [(v.spp, False)] * len(shown)
        r, _ = self.time_ratio(measured)
        n_path = int(min(max(round(v.spp * r), 1), MAX_TIME_SPP))
        return [(n_path, True) if s.name == "path" else (v.spp, False) for s in shown]

    # --- drawing ---------------------------------------------------------------------------------
    def render(self, frame: Frame) -> None:
        v = self.values
        progressive = getattr(frame.target, "glo", None) == 0  # the window's screen
        labels = self.labels.begin(frame)
        frame.clear(frame.rect, (0.0, 0.0, 0.0))
        shown_slots = slots(v.view, v.max_length)
        for name in [n for n in self.slots if n not in {s.name for s in shown_slots}]:
            self.slots.pop(name).release()
        budget = FRAME_BUDGET / len(shown_slots)
        shown = []
        for slot, rect, (target, hold) in zip(shown_slots, layout(v.view, v.max_length, frame.rect),
                                              self.targets(shown_slots, progressive), strict=True):
            size = (max(1, round(rect[2] * v.render_scale)), max(1, round(rect[3] * v.render_scale)))
            shown.append((slot, rect, self.estimate(v, frame.camera, size, slot, progressive, budget, target, hold)))
        self._measured = progressive
        gain = v.cell_gain if v.view == "strategies" else 1.0
        for slot, rect, acc in shown:
            self.display.show(acc, rect, u_exposure=float(v.exposure * gain))
            self._title(labels, rect, slot, acc)
        self._footer(labels, frame.rect, [acc for _, _, acc in shown])
        self.ctx.viewport = frame.rect

    def _title(self, labels: Labels, rect: tuple[int, int, int, int], slot: Slot, acc: Accumulator) -> None:
        v = self.values
        if slot.only != (-1, -1):
            k = slot.only[0] + slot.only[1] - 1
            title = slot.title + (f" (k={k})" if rect[2] > 150 else "")
        elif slot.title:
            title = slot.title
        else:
            est = "bidirectional path tracing" if v.estimator == "bdpt" else "path tracing (s ≤ 1)"
            title = {"furnace": "The furnace: L = 1 − 0.5^k", "cornell": "The Cornell box",
                     "caustic": "A mirror tray under the light: a caustic on the ceiling"}.get(
                v.scene, "Light facing the ceiling: indirect light") + ", " + est
        title, px = _fit(labels, rect, title, 1.0)
        labels.text(rect, title, rect[2] / 2, 3, px, anchor="tc")
        sub = ""
        if v.view == "compare" and acc.count:
            sub = f"relative RMSE ≈ {rmse_estimate(acc.read()):.3f}"
            if v.compare_at == "time":
                sub = f"N = {acc.count} spp, " + sub
            other = self.slots.get("path")
            if slot.name == "bdpt" and other is not None and other.count:
                ratio = rmse_estimate(other.read()) / max(rmse_estimate(acc.read()), 1e-12)
                sub += f" (path tracing's / this = {ratio:.2f})"
        elif v.scene == "furnace" and acc.count and slot.only == (-1, -1):
            sub = f"mean L = {float(acc.read()['image'].mean()):.4f} (1 − 0.5^{v.max_length} = " \
                  f"{1 - 0.5 ** v.max_length:.4f})"
        if sub:
            sub, px2 = _fit(labels, rect, sub, 0.85)
            labels.text(rect, sub, rect[2] / 2, 5 + labels.size(title, px)[1], px2, anchor="tc")

    def _footer(self, labels: Labels, rect: tuple[int, int, int, int], accs: list[Accumulator]) -> None:
        v = self.values
        n = min(a.count for a in accs)
        line = f"N = {n} spp" + (" each" if len(accs) > 1 else "") + (f" of {v.spp}" if n < v.spp else "")
        if v.view == "compare" and v.compare_at == "time":
            r, measured = self.time_ratio(getattr(self, "_measured", False))
            line = f"equal time: path tracing N·r spp, r = t_BDPT / t_path = {r:.2f} " + \
                ("(measured here)" if measured else "(fixed, llvmpipe)")
        detail = f"k ≤ {v.max_length} vertices, {v.heuristic} heuristic" + \
            (f", cells × {v.cell_gain:g}" if v.view == "strategies" else "") + \
            (", unweighted C(s,t)" if v.view == "strategies" and not v.weighted else "") + \
            f" · traced {accs[0].size[0]}×{accs[0].size[1]}" + (" each" if len(accs) > 1 else "")
        detail, px = _fit(labels, rect, detail, 0.85)
        line, _ = labels.fit(line, px, rect[2] - 12, 1.0)
        if v.view == "strategies":  # in the grid's empty top-right corner (rows k, columns s < k)
            title = "Strategies (s, t): rows k = s + t − 1 vertices, columns s light vertices" + \
                ("" if v.weighted else " — unweighted")
            title, tpx = _fit(labels, (0, 0, rect[2] // 2, rect[3]), title, 1.0)
            labels.text(rect, title, rect[2] - 6, 6, tpx, anchor="tr")
            y = 8 + labels.size(title, tpx)[1]
            labels.text(rect, line, rect[2] - 6, y, px, anchor="tr")
            labels.text(rect, detail, rect[2] - 6, y + labels.size(line, px)[1], px, DIM, anchor="tr")
            return
        labels.text(rect, line, 6, rect[3] - 6, px, anchor="bl")
        labels.text(rect, detail, 6, rect[3] - 6 - labels.size(line, px)[1], px, DIM, anchor="bl")

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera: OrbitCamera) -> Any:
        """The sub-view, strategy, camera ray and first vertex under ``pixel``, and the CPU's estimate there."""
        from demos.bidirectional.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera)

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        out: dict[str, Any] = {"samples per second": rate(list(self.slots.values()))}
        for name, acc in self.slots.items():
            out[f"{name}: spp"] = acc.count
        return out


def _fit(labels: Labels, rect: tuple[int, int, int, int], text: str, k: float) -> tuple[str, int]:
    """``text`` and its size (``k`` × the view's, shrunk to 0.6× at most, then shortened with "…") to fit
    ``rect``'s width (:meth:`viewer.labels.Labels.fit`)."""
    return labels.fit(text, labels.px(rect, k), rect[2] - 8, 0.6)


DEMO = BidirectionalDemo
