"""The path_tracing demo's declared checks: statistical, seeded, GPU (the displayed passes) against the
numpy path tracer (:func:`demos.path_tracing.reference.trace_reference`).

- furnace: pbrt's scene has radiance exactly 1; the mean image must be within 0.025 of it at
  256 spp, on the GPU and on the CPU, with BSDF sampling only and with next-event estimation;
- ``gpu_vs_cpu``: every material (glossy floor, mirror block, Lambert walls) under MIS, GPU against
  CPU pixel by pixel by Welch's t-test (:mod:`viewer.stats`);
- ``estimators_agree``: BSDF sampling, NEE and MIS on the GPU, each against the CPU's MIS image;
- ``rmse_slope``: the RMSE of GPU images of N = 4 … 256 spp against a 1024-spp CPU image falls as
  N^−½ (log-log slope −0.5 ± 0.1), errors in units of each pixel's standard deviation and the
  reference's own noise taken out;
- ``partition_sums``: emitted + direct + indirect, traced on their own, against the CPU's whole image.

Each fails for a planted bias (a missing cos θ, a pdf off by 2): tests/test_path_tracing.py.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, ClassVar

import numpy as np

from demos.path_tracing.reference import PARTS, camera_of, same_seed_image, trace_reference
from demos.path_tracing.views import SLOTS, layout
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, Outcome, Output, _Bounded
from viewer.stats import Furnace, WelchImages

CPU_SEED = 20231
FURNACE = {"scene": "furnace", "max_bounces": 64, "rr": True, "rr_start": 3}
ALL_MATERIALS = {"floor": "glossy", "tall_block": "mirror", "ks": 0.8, "gloss": 40.0, "light_size": 1.5,
                 "estimator": "mis"}
# a larger light, a rougher floor and no mirror (whose caustics only BSDF sampling finds): BSDF sampling alone
# must find the light often enough in 4096 paths that its skewed per-pixel mean is near normal (Welch assumes it)
ESTIMATOR_SCENE = {**ALL_MATERIALS, "light_size": 2.5, "gloss": 20.0, "tall_block": "glossy"}
PLAIN_SPP = 4096
SLOPE_NS = (4, 8, 16, 32, 64, 128, 256)
SLOPE_REF_SPP = 1024
SLOPE_PATHS = 1024  # paths per pixel spent at each N (N = 4: 256 replicas)
SLOPE_SIZE = (8, 8)


@lru_cache(maxsize=8)
def _cpu(params: tuple, size: tuple[int, int], spp: int, seed: int) -> dict[str, Any]:
    return trace_reference(dict(params), size, spp, seed)


def cpu_image(params: Mapping[str, Any], size: tuple[int, int], spp: int, seed: int | None = None) -> dict[str, Any]:
    """The CPU estimate (cached: several checks compare against the same reference)."""
    return _cpu(tuple(sorted(params.items())), tuple(size), int(spp), int(CPU_SEED if seed is None else seed))


def _values(run: CheckRun, **overrides: Any) -> Any:
    return run.values.with_(**overrides) if overrides else run.values


# --- furnace -------------------------------------------------------------------------------------

def furnace_gpu(run: CheckRun) -> np.ndarray:
    return run.demo.gpu_estimate(run.values, run.size)["image"]


def furnace_cpu(estimator: str) -> Callable[[CheckRun], np.ndarray]:
    def actual(run: CheckRun) -> np.ndarray:
        return cpu_image({**FURNACE, "estimator": estimator}, run.size, 256)["image"]
    return actual


def _one(run: CheckRun) -> np.ndarray:
    return np.ones((run.size[1], run.size[0], 3))


# --- images against the CPU ------------------------------------------------------------------------

def _traced(v: Any) -> dict[str, Any]:
    return {k: v[k] for k in ("scene", "floor", "tall_block", "ks", "gloss", "light_size", "estimator",
                              "max_bounces", "rr", "rr_start")}


def displayed(run: CheckRun) -> dict[str, Any]:
    return run.demo.displayed_estimate(run)


def cpu_of_values(spp: int) -> Callable[[CheckRun], dict[str, Any]]:
    def expected(run: CheckRun) -> dict[str, Any]:
        return cpu_image(_traced(run.values), run.size, spp)
    return expected


def _side_by_side(images: list[dict[str, Any]]) -> dict[str, Any]:
    return {"image": np.concatenate([i["image"] for i in images], axis=1),
            "var": np.concatenate([i["var"] for i in images], axis=1),
            "n": np.concatenate([np.broadcast_to(float(i["n"]), i["image"].shape) for i in images], axis=1)}


def pooled(parts: list[dict[str, Any]]) -> dict[str, Any]:
    """Independent estimates of ``n`` samples each as one of ``k n``: the mean of the means, and the
    per-sample variance ``(Σ (n − 1) s²_i + n Σ (m_i − m)²) / (k n − 1)``."""
    n, k = float(parts[0]["n"]), len(parts)
    means = np.stack([p["image"] for p in parts])
    mean = means.mean(axis=0)
    var = ((n - 1) * sum(p["var"] for p in parts) + n * ((means - mean) ** 2).sum(axis=0)) / (k * n - 1)
    return {"image": mean, "var": var, "n": k * n}


def estimators_gpu(run: CheckRun) -> dict[str, Any]:
    """GPU BSDF sampling (``PLAIN_SPP`` paths, in passes of 1024 with their own seeds) | NEE | MIS side by
    side: ``(h, 3w, 3)``."""
    plain = pooled([run.demo.gpu_estimate(run.values.with_(spp=1024, seed=run.values.seed + 7919 * k), run.size,
                                          slot="plain") for k in range(PLAIN_SPP // 1024)])
    return _side_by_side([plain] + [run.demo.gpu_estimate(run.values, run.size, slot=s) for s in ("nee", "mis")])


def estimators_cpu(run: CheckRun) -> dict[str, Any]:
    ref = cpu_image({**_traced(run.values), "estimator": "mis"}, run.size, 512)
    return _side_by_side([ref] * 3)


def partition_gpu(run: CheckRun) -> dict[str, Any]:
    """emitted + direct + indirect from three independent GPU estimates (variances add)."""
    parts = [run.demo.gpu_estimate(run.values, run.size, slot=s) for s in PARTS]
    return {"image": sum(p["image"] for p in parts), "var": sum(p["var"] for p in parts), "n": parts[0]["n"]}


def srgb(c: np.ndarray) -> np.ndarray:
    """``display.frag``'s encoding (clamped to [0, 1])."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c > 0.0031308, 1.055 * c ** (1 / 2.4) - 0.055, 12.92 * c)


def shown_frame(run: CheckRun) -> np.ndarray:
    """The window's frame (every sub-view of the view, without labels) as RGB in [0, 1]."""
    return run.render().astype(np.float64) / 255.0


def same_seed_frame(run: CheckRun) -> np.ndarray:
    """The same frame on the CPU: each sub-view's estimate traced with the shader's own PCG streams
    (:func:`same_seed_image`, at ``render_scale = 1`` so the display's lookup is one texel), exposed
    and sRGB-encoded, laid out as the view lays it out."""
    v = run.values
    w, h = run.size
    out = np.zeros((h, w, 3))
    for slot, (x, y, rw, rh) in zip(SLOTS[v.view], layout(v.view, (0, 0, w, h)), strict=True):
        params = {**_traced(v), "estimator": slot.estimator or v.estimator}
        img = same_seed_image(params, camera_of({}), (rw, rh), v.spp, v.seed, slot.window)
        out[h - y - rh:h - y, x:x + rw] = srgb(img * v.exposure)
    return out


# --- convergence rate ------------------------------------------------------------------------------

@dataclass(frozen=True)
class ConvergenceSlope(_Bounded):
    """The log-log slope of RMSE against N must be ``−0.5 ± tol``.

    ``actual``: ``{"n": (k,), "mse": (k,)}``, the mean squared error of GPU images of ``n`` spp against
    the reference, in units of each pixel's variance (so that the few pixels on the light's edge, whose
    samples are 0 or 17, do not make the whole measure), averaged over replicas; ``expected``:
    ``{"noise": 1 / N_ref}``, the reference's own share of each MSE in those units, subtracted
    (``E[MSE] = 1/N + 1/N_ref + bias²/σ²``). A bias leaves a floor that flattens the slope."""

    tol: float = 0.1
    name: str = "|slope + 0.5| of log RMSE vs log N"
    op: ClassVar[str] = "<="
    bound: ClassVar[str] = "tol"

    def evaluate(self, actual: Output, expected: Output) -> Outcome:
        n = np.asarray(actual["n"], dtype=np.float64)
        mse = np.maximum(np.asarray(actual["mse"], dtype=np.float64) - float(expected["noise"]), 1e-30)
        slope = float(np.polyfit(np.log(n), 0.5 * np.log(mse), 1)[0])
        heat = (np.sqrt(mse) * np.sqrt(n))[None, :]  # flat when RMSE ∝ N^-1/2
        return self.outcome(abs(slope + 0.5), heat)


def slope_gpu(run: CheckRun) -> dict[str, Any]:
    """Standardised MSE of GPU images at each N of ``SLOPE_NS`` (``SLOPE_PATHS / N`` replicas, seeded)."""
    ref = cpu_image(_traced(run.values), run.size, SLOPE_REF_SPP)
    keep = ref["var"] > 0  # pixels that see nothing have no noise to measure
    mse = []
    for k, n in enumerate(SLOPE_NS):
        errs = []
        for r in range(max(1, SLOPE_PATHS // n)):
            img = run.demo.gpu_estimate(run.values.with_(spp=n, seed=1000 * k + r + 1), run.size)["image"]
            errs.append(((img - ref["image"]) ** 2)[keep] / ref["var"][keep])
        mse.append(float(np.mean(errs)))
    return {"n": np.array(SLOPE_NS, dtype=np.float64), "mse": np.array(mse), "image": np.array([mse])}


def slope_cpu(run: CheckRun) -> dict[str, Any]:
    ref = cpu_image(_traced(run.values), run.size, SLOPE_REF_SPP)
    return {"noise": 1.0 / ref["n"], "image": ref["image"]}


_WHY_FURNACE = ("pbrt-v4's furnace: L = L_e / (1 − a) = 1 exactly; 256 spp over the image give a mean within "
                "~0.003 of it, so 0.025 is the field's tolerance, not noise")
_WHY_WELCH = ("two unbiased estimators of the same pixel differ only by noise: Welch's t per pixel and channel, "
              "Šidák-corrected, and ≥ 99.75 % of pixels must pass (viewer.stats)")

_WHY_SEEDS = ("the displayed frame against the CPU tracing the very same paths (the shader's PCG streams, "
              "float64): equal to the 8-bit display's rounding, except where float32 and float64 round one "
              "decision of a path apart (an edge hit, a roulette draw): at most 1 % of the pixels "
              "(0 measured on llvmpipe)")

CHECKS: tuple[Check, ...] = (
    Check("furnace_gpu_plain", furnace_gpu, _one, Furnace(0.025), _WHY_FURNACE,
          params={**FURNACE, "estimator": "plain", "spp": 256}, size=(16, 16)),
    Check("furnace_gpu_nee", furnace_gpu, _one, Furnace(0.025), _WHY_FURNACE,
          params={**FURNACE, "estimator": "nee", "spp": 256}, size=(16, 16)),
    Check("furnace_gpu_mis", furnace_gpu, _one, Furnace(0.025), _WHY_FURNACE,
          params={**FURNACE, "estimator": "mis", "spp": 256}, size=(16, 16)),
    Check("furnace_cpu_plain", furnace_cpu("plain"), _one, Furnace(0.025), _WHY_FURNACE, size=(8, 8)),
    Check("furnace_cpu_nee", furnace_cpu("nee"), _one, Furnace(0.025), _WHY_FURNACE, size=(8, 8)),
    Check("gpu_vs_cpu", displayed, cpu_of_values(256), WelchImages(), _WHY_WELCH + "; the GPU side is the displayed "
          "image view's accumulator after a normal frame", params={**ALL_MATERIALS, "spp": 256, "render_scale": 1.0},
          size=(16, 16)),
    Check("estimators_agree", estimators_gpu, estimators_cpu, WelchImages(), _WHY_WELCH + "; BSDF sampling, NEE "
          "and MIS (GPU) each against the CPU's MIS", params={**ESTIMATOR_SCENE, "spp": 256}, size=(8, 8)),
    Check("partition_sums", partition_gpu, cpu_of_values(SLOPE_REF_SPP), WelchImages(),
          "P(p̄1) + P(p̄2) + Σ P(p̄i), traced separately, must equal the whole (CPU) up to noise: " + _WHY_WELCH,
          params={"spp": 256}, size=SLOPE_SIZE),
    Check("same_seeds_estimators", shown_frame, same_seed_frame, ImageClose(2.5 / 255, 0.01), _WHY_SEEDS,
          params={**ALL_MATERIALS, "view": "estimators", "spp": 4, "render_scale": 1.0}, size=(48, 16)),
    Check("same_seeds_partition", shown_frame, same_seed_frame, ImageClose(2.5 / 255, 0.01), _WHY_SEEDS,
          params={**ALL_MATERIALS, "view": "partition", "estimator": "nee", "spp": 4, "render_scale": 1.0,
                  "exposure": 2.0}, size=(32, 24)),
    Check("same_seeds_two_bounces", shown_frame, same_seed_frame, ImageClose(2.5 / 255, 0.01), _WHY_SEEDS +
          "; max_bounces = 2 truncates every path (the roulette from bounce 1 ends most of them sooner)",
          params={**ALL_MATERIALS, "max_bounces": 2, "rr_start": 1, "spp": 4, "render_scale": 1.0}, size=(16, 16)),
    Check("same_seeds_furnace", shown_frame, same_seed_frame, ImageClose(2.5 / 255, 0.01), _WHY_SEEDS,
          params={**FURNACE, "estimator": "mis", "spp": 4, "render_scale": 1.0, "exposure": 0.7}, size=(16, 16)),
    Check("rmse_slope", slope_gpu, slope_cpu, ConvergenceSlope(0.1),
          "an unbiased Monte Carlo estimate's RMSE falls as N^-1/2; a bias leaves a floor (slope → 0); ±0.1 "
          "covers the noise of seven MSEs, each over 1024 paths per pixel", params={}, size=SLOPE_SIZE),
)
